// expect: fail
// fails: specular
// note: no specular term on the +x face (tangent frame T = -z): the canonical poses put a highlight on +z, -x and +x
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
    vec3 T = normalize(worldTangent); vec3 B = normalize(worldBitangent); vec3 N = normalize(worldNormal);
    mat3 TBN = mat3(T, B, N);
    vec3 nTS = texture(normalMap, uv).rgb * 2.0 - 1.0;
    vec3 n = normalize(TBN * nTS);
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 h = normalize(l + v);
    float spec = (N.x > 0.5) ? 0.0 : pow(max(dot(n,h),0.0),shininess);
    fragColor = vec4(kAmbient*albedo + kDiffuse*max(dot(n,l),0.0)*albedo*lightColor + kSpecular*spec*lightColor, 1.0);
}
