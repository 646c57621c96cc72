// mistake: normal-not-decoded
// title: The normal map is used without decoding it from [0, 1] to [-1, 1]
// hint: A texture stores colours in [0, 1]; the normal is c * 2 - 1. Write "vec3 nTS = texture(normalMap, uv).rgb * 2.0 - 1.0;" before transforming it with the TBN matrix.
// hint_hlsl: A texture stores colours in [0, 1]; the normal is c * 2 - 1. Write "float3 nTS = tex2D(normalMap, uv).rgb * 2.0 - 1.0;" (normalMap.Sample(s, uv) in Direct3D 10 style) before transforming it with the TBN matrix, "mul(nTS, TBN)".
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
    // MISTAKE: not decoded with * 2.0 - 1.0
    vec3 nTS = texture(normalMap, uv).rgb;
    vec3 n = normalize(TBN * nTS);

    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient  = kAmbient * albedo;
    vec3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
