// expect: pass
// note: split into helper functions (decode, lambert, blinn), specular gated by n.l, world space, output o_color
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightPos;
uniform vec3 eyePos;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 o_color;

vec3 decodeNormal(vec3 c)
{
    return normalize(c * 2.0 - 1.0);
}

vec3 toWorld(vec3 nTangent)
{
    vec3 T = normalize(worldTangent);
    vec3 B = normalize(worldBitangent);
    vec3 N = normalize(worldNormal);
    return normalize(nTangent.x * T + nTangent.y * B + nTangent.z * N);
}

float lambert(vec3 n, vec3 l)
{
    return max(dot(n, l), 0.0);
}

float blinn(vec3 n, vec3 l, vec3 v, float m)
{
    if (dot(n, l) <= 0.0)
        return 0.0;          // no highlight on the side facing away from the light
    vec3 h = normalize(l + v);
    return pow(max(dot(n, h), 0.0), m);
}

void main()
{
    vec3 n = toWorld(decodeNormal(texture(normalMap, uv).rgb));
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 c = kAmbient * albedo
           + kDiffuse * lambert(n, l) * albedo * lightColor
           + kSpecular * blinn(n, l, v, shininess) * lightColor;
    o_color = vec4(c, 1.0);
}
