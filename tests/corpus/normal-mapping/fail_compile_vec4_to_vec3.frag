// expect: fail
// fails: compiles
// status: compile_error
// note: assigns texture() (a vec4) to a vec3 without .rgb, and uses an undeclared variable: the most common GLSL compile errors
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3  lightPos;
uniform vec3  eyePos;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main()
{
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = texture(normalMap, uv) * 2.0 - 1.0;
    n = normalize(TBN * n);

    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 color = kAmbient * albedo + kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    color += kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColr;
    fragColor = vec4(color, 1.0);
}
