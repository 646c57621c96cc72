// expect: pass
// fails-exactly:
// diagnosis: none
// note: world-space TBN re-orthogonalised in the fragment shader (Gram-Schmidt, T -= dot(T,N)N; B = cross(N, T)), the map decoded with `* 2.0 - vec3(1.0)` and a bump-strength knob `n.xy *= bumpStrength` left at 1.0, then normalized; Blinn-Phong with the lab's uniforms. Everything equals the reference (the cube's frame is already orthonormal, T x B = N so cross(N, T) = +B)
// source: LearnOpenGL Normal-Mapping page ("T = normalize(T - dot(T, N) * N); vec3 B = cross(N, T);", there in the vertex shader) moved into the fragment shader as many student repos do; the "normal.xy *= bumpStrength" idiom from public bump shaders (e.g. three.js normalScale: "mapN.xy *= normalScale"); renamed Normal/Tangent -> worldNormal/worldTangent, normalScale -> bumpStrength, 32.0 -> shininess, viewPos -> eyePos, FragPos -> worldPos
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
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

const float bumpStrength = 1.0;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 N = normalize(worldNormal);
    vec3 T = normalize(worldTangent);
    T = normalize(T - dot(T, N) * N);   // Gram-Schmidt
    vec3 B = cross(N, T);
    mat3 TBN = mat3(T, B, N);

    vec3 mapN = texture(normalMap, uv).rgb * 2.0 - vec3(1.0);
    mapN.xy *= bumpStrength;
    vec3 n = normalize(TBN * mapN);

    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
