// expect: pass
// fails-exactly:
// diagnosis: none
// note: step-by-step attempt: step 1 (diffuse) done in world space with TBN * (c*2-1) as in LearnOpenGL; step 2 (specular) added later in tangent space with the handout's lightDirTS/viewDirTS and the raw tangent-space decoded normal (Phong, reflect). Both halves are consistent in their own frame, so this is correct
// source: diffuse lines from LearnOpenGL Advanced-Lighting/Normal-Mapping (world TBN variant: normal = normalize(TBN * (normal*2-1))), specular from LearnOpenGL Basic-Lighting (reflect(-lightDir, norm), pow(max(dot(viewDir, reflectDir),0), 32)); renamed: Normal/TBN inputs -> worldTangent/worldBitangent/worldNormal, lightDir -> lightDirTS/worldPos-based l, 32 -> shininess, specularStrength -> kSpecular
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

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

    // step 1: normal map for the diffuse term, world space
    vec3 normal = texture(normalMap, uv).rgb;
    normal = normal * 2.0 - 1.0;
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = normalize(TBN * normal);
    vec3 l = normalize(lightPos - worldPos);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    // step 2: specular, tangent space (the vectors the vertex shader gives)
    vec3 nTS = normalize(normal);
    vec3 lightDir = normalize(lightDirTS);
    vec3 viewDir = normalize(viewDirTS);
    vec3 reflectDir = reflect(-lightDir, nTS);
    float spec = pow(max(dot(viewDir, reflectDir), 0.0), shininess);
    vec3 specular = kSpecular * spec * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
