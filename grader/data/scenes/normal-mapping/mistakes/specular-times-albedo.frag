// mistake: specular-times-albedo
// title: The highlight is multiplied by the texture's colour, so it takes the surface's colour and is dimmer on dark texels
// hint: The highlight is the light's colour, not the surface's: add kSpecular * pow(..) * lightColor to the textured ambient and diffuse light ("fragColor = vec4(ambient + diffuse + specular, 1.0);" with albedo only in ambient and diffuse), not texture * (ambient + diffuse + specular).
// hint_hlsl: The highlight is the light's colour, not the surface's: add kSpecular * pow(..) * lightColor to the textured ambient and diffuse light ("return float4(ambient + diffuse + specular, 1.0);" with albedo only in ambient and diffuse), not tex2D(..) * (ambient + diffuse + specular).
// checks: specular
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
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient  = kAmbient * albedo;
    vec3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    // MISTAKE: the highlight multiplied by the surface's colour
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor * albedo;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
