#version 330 core
// Virtual Environments, Lab 1, exercise 4.1: normal mapping (preslikavanje neravnina)
//
// TASK (EN): This shader lights the cube with ambient + Lambert diffuse light using the
// interpolated vertex normal. (1) Read the normal from the tangent-space normal map instead:
// colour c in [0,1] encodes n = c * 2 - 1 (x along T, y along B, z along N). Transform it to
// world space with the TBN frame, or light in tangent space with lightDirTS / viewDirTS.
// (2) Add the specular term, Phong kSpecular * pow(max(dot(r, v), 0), shininess) or
// Blinn-Phong kSpecular * pow(max(dot(n, h), 0), shininess), times lightColor.
// ZADATAK (HR): Umjesto interpolirane normale pročitajte normalu iz mape normala
// (n = c * 2 - 1, u tangencijalnom prostoru) i dodajte zrcalnu (spekularnu) komponentu.
//
// Check your work: shader-grader check normal_mapping.frag
// Pictures for the report: shader-grader render normal_mapping.frag --out pictures/

in vec3 worldPos;       // fragment position, world space
in vec3 worldNormal;    // interpolated vertex normal, world space (not normalized)
in vec3 worldTangent;   // T: direction of increasing u, world space
in vec3 worldBitangent; // B: direction of increasing v, world space (T x B = N)
in vec2 uv;
in vec3 lightDirTS;     // surface -> light, tangent space, not normalized
in vec3 viewDirTS;      // surface -> eye,   tangent space, not normalized

uniform sampler2D diffuseMap; // surface colour
uniform sampler2D normalMap;  // tangent-space normals, c * 2 - 1, green = +B
uniform vec3  lightPos;       // point light, world space
uniform vec3  eyePos;         // camera, world space
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;      // the exponent m

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    fragColor = vec4(ambient + diffuse, 1.0);
}
