// expect: pass
// note: depths compared in scene units: stored * xMaxDepth against viewPosLight.z - 0.25
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;
uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3  lightPos;
uniform vec3  lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
out vec4 fragColor;
void main() {
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;

    float stored = texture(shadowMap, st).x;
    bool shadowed = stored * xMaxDepth < viewPosLight.z - 0.25;
    fragColor = vec4(shadowed ? ambient : ambient + diffuse, 1.0);
}
