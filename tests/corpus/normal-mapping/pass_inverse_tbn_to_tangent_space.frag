// expect: pass
// note: world vectors brought to tangent space with inverse(TBN)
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
void main() {
    mat3 TBN = mat3(worldTangent, worldBitangent, worldNormal);
    mat3 inv = inverse(TBN);
    vec3 l = normalize(inv * (lightPos - worldPos));
    vec3 v = normalize(inv * (eyePos - worldPos));
    vec3 n = normalize(texture(normalMap, uv).xyz * 2.0 - vec3(1.0));
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float d = clamp(dot(n, l), 0.0, 1.0);
    float s = pow(clamp(dot(n, h), 0.0, 1.0), shininess);
    fragColor = vec4(kAmbient*albedo + kDiffuse*d*albedo*lightColor + kSpecular*s*lightColor, 1.0);
}
