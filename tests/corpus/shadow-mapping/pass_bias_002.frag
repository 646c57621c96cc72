// expect: pass
// note: larger bias 0.02 (still far below occluder-to-receiver distances), test rearranged as depth - stored > bias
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

const float BIAS = 0.02;

void main()
{
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec2 coords = 0.5 * (lightClipPos.xy / lightClipPos.w) + vec2(0.5);
    float stored = texture(shadowMap, coords).x;
    float depth = viewPosLight.z / xMaxDepth;

    vec3 color = kAmbient * albedo;
    if (!(depth - stored > BIAS))
        color += kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(color, 1.0);
}
