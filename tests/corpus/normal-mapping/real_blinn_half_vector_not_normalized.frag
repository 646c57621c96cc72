// expect: fail
// fails-exactly: finite_output, specular, image_match
// diagnosis: none
// note: step-by-step attempt: Blinn-Phong with h = l + v not normalized. |h| is up to 2 (1.5-1.9 near the highlight), so pow(dot(n, h), 16) is up to 2^16 times too bright: the highlight is a huge blown-out white area instead of a lobe. Diffuse, ambient, normal map and frame are right; only the specular term is wrong. CORRECTED after the run (my reading missed it): at the stress pose shininess-512, pow(dot(n, l + v), 512) with a base up to 1.9 is about 1e143, beyond float range: +Inf, so finite_output fails on its own, rightly
// source: a common slip in public Blinn-Phong shaders ("vec3 halfwayDir = lightDir + viewDir;" without normalize), against LearnOpenGL Advanced-Lighting's "vec3 halfwayDir = normalize(lightDir + viewDir);"; renamed FragPos -> worldPos, viewPos -> eyePos, 32.0 -> shininess, TBN lines as the Normal-Mapping page
#version 330 core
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
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = normalize(TBN * (texture(normalMap, uv).rgb * 2.0 - 1.0));
    vec3 lightDir = normalize(lightPos - worldPos);
    vec3 viewDir = normalize(eyePos - worldPos);
    vec3 halfwayDir = lightDir + viewDir;

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, lightDir), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, halfwayDir), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
