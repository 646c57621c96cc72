// expect: fail
// fails-exactly: base_lighting, image_match
// diagnosis: none
// note: step-by-step attempt: the student rewrote the diffuse line for the mapped normal and dropped the template's max(): kDiffuse * dot(n, l) goes negative where the bump or the face turns away from the light, so those pixels fall below the ambient term (to black and below). Normal map, frame and Blinn-Phong specular are right
// source: the LearnOpenGL Normal-Mapping world-space lines in the template (normal = normalize(TBN * (c*2-1))), Blinn-Phong from LearnOpenGL Advanced-Lighting; renamed TBN inputs -> worldTangent/worldBitangent/worldNormal, 32.0 -> shininess; the one deviation: `float diff = dot(n, l);` without max(.., 0.0), a student's own slip (no public source for the slip itself)
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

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
    vec3 albedo = texture(diffuseMap, uv).rgb;
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = texture(normalMap, uv).rgb;
    n = normalize(TBN * (n * 2.0 - 1.0));
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);

    float diff = dot(n, l);
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * diff * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
