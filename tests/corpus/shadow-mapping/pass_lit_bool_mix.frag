// expect: pass
// note: the comparison kept in the handout's direction as a bool (lit = stored >= depth - bias) and applied with mix(); output col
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

out vec4 col;

void main()
{
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 full = ambient + kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    vec2 p = lightClipPos.xy / lightClipPos.w;
    float stored = texture(shadowMap, p * 0.5 + 0.5).x;
    float depth = viewPosLight.z / xMaxDepth;
    bool lit = stored >= depth - 0.01;

    col = vec4(mix(ambient, full, float(lit)), 1.0);
}
