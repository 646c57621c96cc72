// expect: fail
// fails-exactly: base_lighting, image_match
// diagnosis: none
// source: real_learnopengl_world_tbn_in_template.frag (LearnOpenGL Normal-Mapping lines in student_templates/normal_mapping.frag) with the output lines of learnopengl.com/Advanced-Lighting/Gamma-Correction appended: "float gamma = 2.2; fragColor.rgb = pow(fragColor.rgb, vec3(1.0/gamma));", written on a local colour as the page's src/5.advanced_lighting/2.gamma_correction shader does ("color = pow(color, vec3(1.0/2.2));")
// note: one deviation, the gamma curve at the end: the normal mapping and the specular term are right and must pass; base_lighting names the curve
#version 330 core

in vec3 worldPos;       // fragment position, world space
in vec3 worldNormal;    // interpolated vertex normal, world space (not normalized)
in vec3 worldTangent;   // T: direction of increasing u, world space
in vec3 worldBitangent; // B: direction of increasing v, world space (T x B = N)
in vec2 uv;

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
    // LearnOpenGL: TBN built as mat3(T, B, N)
    vec3 T = normalize(worldTangent);
    vec3 B = normalize(worldBitangent);
    vec3 N = normalize(worldNormal);
    mat3 TBN = mat3(T, B, N);
    // obtain normal from normal map in range [0,1]
    vec3 normal = texture(normalMap, uv).rgb;
    // transform normal vector to range [-1,1]
    normal = normal * 2.0 - 1.0;
    normal = normalize(TBN * normal);

    vec3 n = normal;
    vec3 l = normalize(lightPos - worldPos);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    vec3 viewDir = normalize(eyePos - worldPos);
    vec3 halfwayDir = normalize(l + viewDir);
    float spec = pow(max(dot(n, halfwayDir), 0.0), shininess);
    vec3 specular = kSpecular * spec * lightColor;

    vec3 color = ambient + diffuse + specular;
    // LearnOpenGL Gamma-Correction: "apply gamma correction"
    float gamma = 2.2;
    color = pow(color, vec3(1.0/gamma));
    fragColor = vec4(color, 1.0);
}
