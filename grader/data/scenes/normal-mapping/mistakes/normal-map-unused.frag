// mistake: normal-map-unused
// title: The normal map is not used: the lighting still uses the interpolated vertex normal
// hint: Replace the interpolated normal by the one from the normal map in the diffuse and specular terms: "vec3 n = normalize(TBN * (texture(normalMap, uv).rgb * 2.0 - 1.0));".
// hint_hlsl: Replace the interpolated normal by the one from the normal map in the diffuse and specular terms: "float3 n = normalize(mul(tex2D(normalMap, uv).rgb * 2.0 - 1.0, TBN));" with TBN = float3x3(T, B, N).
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
    // MISTAKE: nTS is never used
    vec3 n = normalize(worldNormal);

    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient  = kAmbient * albedo;
    vec3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
