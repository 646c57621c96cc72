// expect: pass
// note: Phong (r.v) instead of Blinn, world-space TBN, output called outColor; tests that the Phong model is accepted on its own reference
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

out vec4 outColor;

void main()
{
    mat3 tbn = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = normalize(tbn * (2.0 * texture(normalMap, uv).xyz - 1.0));

    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 r = reflect(-l, n);          // l mirrored about n

    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 I_amb = kAmbient * albedo;
    vec3 I_dif = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 I_ref = kSpecular * pow(max(dot(r, v), 0.0), shininess) * lightColor;

    outColor = vec4(I_amb + I_dif + I_ref, 1.0);
}
