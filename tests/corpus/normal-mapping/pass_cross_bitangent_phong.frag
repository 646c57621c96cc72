// expect: pass
// note: bitangent computed as cross(N, T) instead of using worldBitangent, Phong with a hand-written reflection 2(n.l)n - l, output result
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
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

out vec4 result;

void main()
{
    vec3 N = normalize(worldNormal);
    vec3 T = normalize(worldTangent);
    vec3 B = normalize(cross(N, T));

    vec3 mapN = texture(normalMap, uv).rgb * 2.0 - 1.0;
    vec3 n = normalize(mat3(T, B, N) * mapN);

    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    float nl = dot(n, l);
    vec3 r = 2.0 * nl * n - l;   // reflection of l about n (same as reflect(-l, n))

    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 col = albedo * kAmbient;
    col += albedo * lightColor * kDiffuse * max(nl, 0.0);
    col += lightColor * kSpecular * pow(max(dot(r, v), 0.0), shininess);

    result = vec4(col, 1.0);
}
