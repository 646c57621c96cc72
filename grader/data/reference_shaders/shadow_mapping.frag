#version 330 core
// Reference: the lab's shadow test, stored >= viewPosLight.z / xMaxDepth - 0.01.
in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3 lightPos;
uniform vec3 lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);  // analysis depth: vec3 l = normalize(lightPos - worldPos); fragColor = vec4(vec3(viewPosLight.z / xMaxDepth), 1.0); return;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;

    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;
    bool lit = stored >= viewPosLight.z / xMaxDepth - 0.01;

    if (!lit) {
        fragColor = vec4(ambient, 1.0);
        return;
    }
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(ambient + diffuse, 1.0);
}
