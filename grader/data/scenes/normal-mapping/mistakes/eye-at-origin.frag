// mistake: eye-at-origin
// title: The view vector assumes the camera is at the origin (as in eye space), so it points into the cube and the highlight disappears
// hint: Positions here are in world space, not eye space, so the camera is not at (0, 0, 0). Use "vec3 v = normalize(eyePos - worldPos);".
// hint_hlsl: Positions here are in world space, not eye space, so the camera is not at (0, 0, 0). Use "float3 v = normalize(eyePos - worldPos);" with worldPos your TEXCOORD0 input.
// checks: specular
// requires: \bpow\s*\(
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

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
    vec3 nTS = texture(normalMap, uv).rgb * 2.0 - 1.0;
    vec3 n = normalize(TBN * nTS);

    vec3 l = normalize(lightPos - worldPos);
    // MISTAKE: camera assumed at the origin
    vec3 v = normalize(-worldPos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient  = kAmbient * albedo;
    vec3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
