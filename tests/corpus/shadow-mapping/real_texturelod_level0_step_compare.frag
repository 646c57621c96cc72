// expect: pass
// fails-exactly:
// diagnosis: none
// note: the lookup written textureLod(shadowMap, st, 0.0) (a depth map has no mip levels, so level 0 is what texture() reads) and the lab's test with step(): lit = step(depth - 0.01, stored); ambient + lit * diffuse
// source: public shadow shaders that read the depth map with an explicit level, e.g. "float closestDepth = textureLod(shadowMap, projCoords.xy, 0.0).r;" (cascaded/VSM samples), and pass_step_branchless's step() form; renamed projCoords -> st, .r -> .x, the lab's depth viewPosLight.z / xMaxDepth
#version 330 core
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
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = textureLod(shadowMap, st, 0.0).x;
    float lit = step(viewPosLight.z / xMaxDepth - 0.01, stored);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(ambient + lit * diffuse, 1.0);
}
