#version 330 core
// Reference: normal mapping with Blinn-Phong, lit in world space through the TBN frame.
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

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    mat3 tbn = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    // the handout asks only to scale the decoded normal to [-1, 1]; normalising is optional
    vec3 n = normalize(tbn * (texture(normalMap, uv).rgb * 2.0 - 1.0));  // reading raw-normal: vec3 n = tbn * (texture(normalMap, uv).rgb * 2.0 - 1.0);
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);  // analysis lambert: fragColor = vec4(vec3(dot(n, l)), 1.0);
}
