// expect: pass
// note: shadow test in a helper function returning a visibility factor, multiplied into the diffuse term only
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

float visibility(vec4 clipPos, float distanceFromLight)
{
    vec3 proj = clipPos.xyz / clipPos.w;
    proj = proj * 0.5 + 0.5;
    float closest = texture(shadowMap, proj.xy).x;
    float current = distanceFromLight / xMaxDepth;
    return (closest >= current - 0.01) ? 1.0 : 0.0;
}

float spotFactor(vec3 p)
{
    return smoothstep(spotCosOuter, spotCosInner, dot(normalize(p - lightPos), lightDir));
}

void main()
{
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    float vis = visibility(lightClipPos, viewPosLight.z);
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spotFactor(worldPos) * albedo * lightColor;

    fragColor = vec4(ambient + vis * diffuse, 1.0);
}
