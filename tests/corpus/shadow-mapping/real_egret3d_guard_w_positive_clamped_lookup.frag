// expect: pass
// fails-exactly:
// diagnosis: none
// note: the lookup only where the point is in front of the light (w > 0), its coordinates clamped to [0,1] (what the clamp-to-edge sampler does anyway); points behind the light are left "lit" but the cone gives them no direct light. Lab's test and 0.01 otherwise
// source: github.com/mebiusashan/egret-3d shader/shadowMapping_fs.glsl ("if (varying_ShadowCoord.w > 0.0) { vec3 shadowDepth = varying_ShadowCoord.xyz / varying_ShadowCoord.w * 0.5 + 0.5; vec2 sample = clamp(shadowDepth.xy,0.0,1.0); float sampleDepth = texture2D(shadowMapTexture, sample).z; ...}"); renamed varying_ShadowCoord -> lightClipPos, shadowMapTexture -> shadowMap, .z -> .x, sample -> smp (reserved word in GLSL 4), its depth compare replaced by the lab's (its shadowColor multiply -> ambient only)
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
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    float shadow = 0.0;
    if (lightClipPos.w > 0.0) {
        vec3 shadowDepth = lightClipPos.xyz / lightClipPos.w * 0.5 + 0.5;
        vec2 smp = clamp(shadowDepth.xy, 0.0, 1.0);
        float sampleDepth = texture(shadowMap, smp).x;
        if (sampleDepth < viewPosLight.z / xMaxDepth - 0.01)
            shadow = 1.0;
    }
    fragColor = vec4(ambient + (1.0 - shadow) * diffuse, 1.0);
}
