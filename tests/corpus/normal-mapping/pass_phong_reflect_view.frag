// expect: pass
// note: Phong computed by mirroring the VIEW vector instead of the light (reflect(-v,n).l == reflect(-l,n).v, so this is correct); gated with a step(); output finalColor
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

out vec4 finalColor;

void main()
{
    vec3 t = normalize(worldTangent);
    vec3 b = normalize(worldBitangent);
    vec3 nrm = normalize(worldNormal);
    vec3 tsNormal = texture(normalMap, uv).rgb * 2.0 - 1.0;
    vec3 n = normalize(mat3(t, b, nrm) * tsNormal);

    vec3 toLight = normalize(lightPos - worldPos);
    vec3 toEye = normalize(eyePos - worldPos);

    float ndotl = dot(n, toLight);
    vec3 rv = reflect(-toEye, n);
    float spec = pow(max(dot(rv, toLight), 0.0), shininess) * step(0.0, ndotl);

    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 c = kAmbient * albedo + kDiffuse * max(ndotl, 0.0) * albedo * lightColor
           + kSpecular * spec * lightColor;
    finalColor = vec4(c, 1.0);
}
