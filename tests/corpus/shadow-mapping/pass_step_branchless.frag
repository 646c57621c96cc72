// expect: pass
// note: branch-free: step(depth - bias, stored) is 1 when lit, 0 in shadow; w divide done on a vec3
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
    vec3 n = normalize(worldNormal);
    vec3 toLight = lightPos - worldPos;
    vec3 l = normalize(toLight);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(-l, lightDir));

    vec3 lightNDC = lightClipPos.xyz / lightClipPos.w;
    float stored = texture(shadowMap, lightNDC.xy * 0.5 + 0.5).r;
    float lit = step(viewPosLight.z / xMaxDepth - 0.01, stored);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(ambient + lit * diffuse, 1.0);
}
