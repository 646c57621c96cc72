// mistake: view-vector-other-space
// title: The view vector is in another space than the normal and the light vector (tangent against world space)
// hint: Take all three vectors in one space: in world space v = normalize(eyePos - worldPos) beside n = normalize(TBN * nTS) and l = normalize(lightPos - worldPos); in tangent space viewDirTS beside lightDirTS and the decoded normal as it is.
// checks: specular, image_match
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

void main()
{
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 nTS = texture(normalMap, uv).rgb * 2.0 - 1.0;
    vec3 n = normalize(TBN * nTS);

    vec3 l = normalize(lightPos - worldPos);
    // MISTAKE: the view vector in tangent space beside a normal and a light vector in world space
    vec3 v = normalize(viewDirTS);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient  = kAmbient * albedo;
    vec3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
