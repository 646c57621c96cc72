// expect: fail
// fails-exactly: normal_map, image_match
// diagnosis: normal-map-gamma
// note: the student "linearised" the normal map like a colour texture, pow(texture(normalMap, uv).rgb, vec3(2.2)), before c*2-1: the flat normal (0.5,0.5,1) decodes to (-0.56,-0.56,1), every normal leans towards -T-B. Everything else (TBN, Blinn-Phong, diffuse colour) is right. The header first said "diagnosis: none", as no known mistake was this one, and the grader named normalized-before-decoding (its picture only 1.9 times nearer than the reference's: both tilt every normal towards -T-B); normal-map-gamma was then added to the library (session 10), and this file names it
// source: LearnOpenGL Advanced-Lighting/Gamma-Correction, `vec3 diffuseColor = pow(texture(diffuse, texCoords).rgb, vec3(gamma));` applied to the normal map's read in the LearnOpenGL Normal-Mapping world-TBN lines (the page warns that normal maps are linear); renamed gamma -> 2.2 literal, diffuse -> normalMap, texCoords -> uv, TBN inputs -> worldTangent/worldBitangent/worldNormal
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
    float gamma = 2.2;
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 normal = pow(texture(normalMap, uv).rgb, vec3(gamma));
    normal = normal * 2.0 - 1.0;
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = normalize(TBN * normal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
