// expect: fail
// known: normal_map fails, and specular_view_dependent is reported not measured because of it (specular now fails on its own: the constants it ignores are measured directly): the gamma curve is not found (grader/tone.py) because under it the light falls off with 1/d^2 and the view vector is the eye-at-origin one, so no curve of the reference's terms explains the render (curve residual 0.93 of the linear fit's; a curve alone is found and undone); the constants are named (measured by the specular check), eye-at-origin is not
// fails-exactly: base_lighting, specular, specular_view_dependent, image_match
// diagnosis: eye-at-origin, shininess-ignored, specular-without-kspecular
// source: the GLSL sample of Wikipedia's "Blinn-Phong reflection model" article as extended with a normal map in a public GitHub repository (stored corpus file id 18324847439: "const float screenGamma = 2.2; ... normal = normalize(TBN * normal); ... viewDir = normalize(-vertPos)") — renamed only: vertPos->worldPos, texCoord->uv, TBN->mat3(worldTangent, worldBitangent, worldNormal), diffuseTexture->diffuseMap, its local "vec3 lightPos = vec3(0, 0, 2);" -> the lightPos uniform; kept: lightPower 15 / distance^2, ambientColor 0.1, specColor 0.1, shininess 4, the second multiplication by the texture inside pow(.., 1/screenGamma)
// note: gamma correction at the end plus literal constants; vertPos was view-space in the original, so with world positions normalize(-worldPos) is the eye-at-origin view vector
#version 330 core
precision mediump float;

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

out vec4 FragColor;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightPos;

const vec3 lightColor = vec3(1.0, 1.0, 1.0);
const float lightPower = 15.0;
const vec3 ambientColor = vec3(0.1, 0.1, 0.1);
const vec3 specColor = vec3(0.1, 0.1, 0.1);
const float shininess = 4.0;
const float screenGamma = 2.2;

void main()
{
    mat3 TBN = mat3(worldTangent, worldBitangent, worldNormal);
    vec3 diffuseColor = vec3(texture(diffuseMap, uv));
    vec3 normal = texture(normalMap, uv).rgb;
    normal = normalize(normal * 2 - 1);
    normal = normalize(TBN * normal);

    vec3 lightDir = lightPos - worldPos;
    float distance = length(lightDir);
    distance = distance * distance;
    lightDir = normalize(lightDir);

    float lambertian = max(dot(lightDir, normal), 0.0);
    float specular = 0.0;

    if (lambertian > 0.0) {
        vec3 viewDir = normalize(-worldPos);

        vec3 halfDir = normalize(lightDir + viewDir);
        float specAngle = max(dot(halfDir, normal), 0.0);
        specular = pow(specAngle, shininess);
    }
    vec3 colorLinear = ambientColor + diffuseColor * lambertian * lightColor * lightPower / distance + specColor * specular * lightColor * lightPower / distance;
    vec3 colorGammaCorrected = pow(colorLinear * vec3(texture(diffuseMap, uv)), vec3(1.0 / screenGamma));
    FragColor = vec4(colorGammaCorrected, 1);
}
