// expect: pass
// note: builds the TBN in the fragment shader but moves l and v INTO tangent space with transpose(TBN) (the correct use of the transpose), Blinn-Phong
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

out vec4 pixel;

void main()
{
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    mat3 worldToTangent = transpose(TBN);   // orthonormal, so transpose == inverse

    vec3 l = normalize(worldToTangent * (lightPos - worldPos));
    vec3 v = normalize(worldToTangent * (eyePos - worldPos));
    vec3 n = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);
    vec3 h = normalize(l + v);

    vec3 kd = texture(diffuseMap, uv).rgb;
    vec3 c = kAmbient * kd;
    c += kDiffuse * clamp(dot(n, l), 0.0, 1.0) * kd * lightColor;
    c += kSpecular * pow(clamp(dot(n, h), 0.0, 1.0), shininess) * lightColor;
    pixel = vec4(c, 1.0);
}
