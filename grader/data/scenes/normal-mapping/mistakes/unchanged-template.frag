// mistake: unchanged-template
// title: This is the unchanged template: the exercise's task is not done yet
// hint: Decode the normal map (n = texture(normalMap, uv).rgb * 2.0 - 1.0), bring it to world space with mat3(T, B, N) and add the specular term; see the comments at the top of the template.
// hint_hlsl: Decode the normal map (nTS = tex2D(normalMap, uv).rgb * 2.0 - 1.0), bring it to world space with mul(nTS, float3x3(T, B, N)) and add the specular term; see the comments at the top of the template.
// checks: compiles, finite_output, base_lighting, normal_map, specular, specular_view_dependent, image_match
#version 330 core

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
