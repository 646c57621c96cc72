// expect: pass
// note: early-return style: shadowed fragments write the ambient colour and return before the diffuse is computed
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

void main()
{
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 ambient = kAmbient * albedo;

    vec2 smUV = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float smDepth = texture(shadowMap, smUV).x;
    if (smDepth < viewPosLight.z / xMaxDepth - 0.01) {
        fragColor = vec4(ambient, 1.0);
        return;
    }

    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    fragColor = vec4(ambient + kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor, 1.0);
}
