#version 330 core
// Reference: normal mapping with Phong's reflection vector, lit in tangent space.
in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    // the handout asks only to scale the decoded normal to [-1, 1]; normalising is optional
    vec3 n = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);  // reading raw-normal: vec3 n = texture(normalMap, uv).rgb * 2.0 - 1.0;
    vec3 l = normalize(lightDirTS);
    vec3 v = normalize(viewDirTS);
    vec3 r = reflect(-l, n);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(r, v), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
