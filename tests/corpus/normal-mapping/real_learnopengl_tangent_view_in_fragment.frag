// expect: pass
// fails-exactly:
// diagnosis: none
// note: tangent-space Blinn-Phong where the light vector comes from the vertex shader (lightDirTS) but the student brings the view vector to tangent space in the fragment shader with transpose(TBN) * (eyePos - worldPos), as in LearnOpenGL's vertex shader moved to the FS. Both vectors end in the same frame: correct
// source: LearnOpenGL Advanced-Lighting/Normal-Mapping vertex shader lines `mat3 TBN = transpose(mat3(T, B, N)); vs_out.TangentViewPos = TBN * viewPos; vs_out.TangentFragPos = TBN * FragPos` moved into the fragment shader; renamed T,B,N -> normalize(worldTangent/worldBitangent/worldNormal), viewPos -> eyePos, FragPos -> worldPos, TangentLightPos - TangentFragPos -> lightDirTS, 32.0 -> shininess, vec3(0.2) -> kSpecular * lightColor
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;
in vec3 lightDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3  eyePos;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main() {
    vec3 T = normalize(worldTangent);
    vec3 B = normalize(worldBitangent);
    vec3 N = normalize(worldNormal);
    mat3 TBN = transpose(mat3(T, B, N));
    vec3 TangentViewPos = TBN * eyePos;
    vec3 TangentFragPos = TBN * worldPos;

    vec3 normal = texture(normalMap, uv).rgb;
    normal = normalize(normal * 2.0 - 1.0);
    vec3 color = texture(diffuseMap, uv).rgb;
    vec3 ambient = kAmbient * color;
    vec3 lightDir = normalize(lightDirTS);
    float diff = max(dot(lightDir, normal), 0.0);
    vec3 diffuse = kDiffuse * diff * color * lightColor;
    vec3 viewDir = normalize(TangentViewPos - TangentFragPos);
    vec3 halfwayDir = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfwayDir), 0.0), shininess);
    vec3 specular = kSpecular * lightColor * spec;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
