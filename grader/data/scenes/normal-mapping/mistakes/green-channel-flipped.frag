// mistake: green-channel-flipped
// title: The normal map's green channel is inverted (DirectX convention), so bumps are lit from the wrong side
// hint: This normal map uses the OpenGL convention: green points along +B (increasing v). Do not negate the y component; use "texture(normalMap, uv).rgb * 2.0 - 1.0" as it is.
// hint_hlsl: This normal map has green along +B (worldBitangent, the direction of increasing v) for HLSL too: do not negate the y component; use "tex2D(normalMap, uv).rgb * 2.0 - 1.0" as it is.
// checks: normal_map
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
    // MISTAKE: DirectX-style green flip
    nTS.y = -nTS.y;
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
