// mistake: normal-map-gamma
// title: The normal map is gamma-corrected like a colour texture, which tilts every normal
// hint: A normal map holds directions, not colours: decode what the texture returns as it is, "vec3 nTS = texture(normalMap, uv).rgb * 2.0 - 1.0;", without pow(.., 2.2) or another colour curve on it (only the diffuse map is a colour).
// hint_hlsl: A normal map holds directions, not colours: decode what the texture returns as it is, "float3 nTS = tex2D(normalMap, uv).rgb * 2.0 - 1.0;", without pow(.., 2.2) or another colour curve on it (only the diffuse map is a colour).
// checks: normal_map, image_match
// requires: (?i)\b2\.2|gamma|srgb|0\.4545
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
    // MISTAKE: the normal map "linearised" like a colour texture before decoding
    vec3 nTS = pow(texture(normalMap, uv).rgb, vec3(2.2)) * 2.0 - 1.0;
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
