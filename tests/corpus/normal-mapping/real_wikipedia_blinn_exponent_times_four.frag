// expect: fail
// fails-exactly: specular
// diagnosis: none
// note: Blinn-Phong with the exponent multiplied by 4 "so it matches Phong" (Wikipedia's remark that the Blinn exponent must be about 4x the Phong one): the uniform shininess is used, but the lobe is 4x as sharp as the handout's (n.h)^m. Normal map and diffuse are right
// source: Wikipedia "Blinn-Phong reflection model" GLSL sample (`specular = pow(specAngle, shininess)`, with the article's note "if the exponent is 4 times...") put into the template with the LearnOpenGL world TBN lines; renamed normal/lightDir/viewDir -> n/l/v, shininess -> shininess * 4.0 per the note, specColor -> kSpecular * lightColor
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
    vec3 normal = normalize(TBN * (texture(normalMap, uv).rgb * 2.0 - 1.0));
    vec3 lightDir = normalize(lightPos - worldPos);

    float lambertian = max(dot(lightDir, normal), 0.0);
    float specular = 0.0;
    if (lambertian > 0.0) {
        vec3 viewDir = normalize(eyePos - worldPos);
        vec3 halfDir = normalize(lightDir + viewDir);
        float specAngle = max(dot(halfDir, normal), 0.0);
        // Blinn needs ~4x the Phong exponent for the same highlight
        specular = pow(specAngle, shininess * 4.0);
    }
    vec3 color = kAmbient * albedo
               + kDiffuse * lambertian * albedo * lightColor
               + kSpecular * specular * lightColor;
    fragColor = vec4(color, 1.0);
}
