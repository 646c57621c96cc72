// mistake: no-tbn-transform
// title: The tangent-space normal is lit with world-space light and view vectors (no TBN transform)
// hint: The normal map is in tangent space. Either bring it to world space, "n = normalize(mat3(T, B, N) * nTS);" with T, B, N the normalized worldTangent, worldBitangent, worldNormal, or do all the lighting in tangent space with lightDirTS and viewDirTS.
// hint_hlsl: The normal map is in tangent space. Either bring it to world space, "float3x3 TBN = float3x3(T, B, N); n = normalize(mul(nTS, TBN));" with T, B, N the normalized worldTangent, worldBitangent, worldNormal, or do all the lighting in tangent space with lightDirTS and viewDirTS.
// checks: normal_map, image_match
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
    // MISTAKE: tangent space, but l and v are world space
    vec3 n = normalize(nTS);

    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient  = kAmbient * albedo;
    vec3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
