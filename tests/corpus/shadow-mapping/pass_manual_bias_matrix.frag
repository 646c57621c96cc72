// expect: pass
// note: bias matrix written out row by row with transpose(), then a manual divide by q and texture(); output shaded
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

out vec4 shaded;

void main()
{
    mat4 B = transpose(mat4(
        0.5, 0.0, 0.0, 0.5,
        0.0, 0.5, 0.0, 0.5,
        0.0, 0.0, 0.5, 0.5,
        0.0, 0.0, 0.0, 1.0));
    vec4 s = B * lightClipPos;
    s /= s.w;

    float shadowDepth = texture(shadowMap, s.xy).r;
    float myDepth = viewPosLight.z / xMaxDepth;

    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 result = kAmbient * albedo;
    if (shadowDepth >= myDepth - 0.01)
        result += kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    shaded = vec4(result, 1.0);
}
