// expect: pass
// note: smaller bias 0.005, shadow test written the SPEC way round (stored < depth - bias => shadow), output outColor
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

out vec4 outColor;

void main()
{
    vec3 N = normalize(worldNormal);
    vec3 L = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ndc = lightClipPos.xyz / lightClipPos.w;
    vec2 st = ndc.xy * 0.5 + 0.5;
    float closest = texture(shadowMap, st).r;
    float current = viewPosLight.z / xMaxDepth;

    float lit = 1.0;
    if (closest < current - 0.005)
        lit = 0.0;

    vec3 c = kAmbient * albedo + lit * kDiffuse * max(dot(N, L), 0.0) * spot * albedo * lightColor;
    outColor = vec4(c, 1.0);
}
