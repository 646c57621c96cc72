// mistake: view-vector-constant
// title: The view vector is a constant, so the highlight does not move when the camera moves
// hint: The view vector must point from the surface to the camera: "vec3 v = normalize(eyePos - worldPos);" in world space, or "normalize(viewDirTS)" in tangent space, not a fixed vec3(0, 0, 1).
// hint_hlsl: The view vector must point from the surface to the camera: "float3 v = normalize(eyePos - worldPos);" in world space, or "normalize(viewDirTS)" in tangent space, not a fixed float3(0, 0, 1).
// checks: specular_view_dependent
// requires: \bpow\s*\(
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
    // MISTAKE: viewer fixed at (0,0,1) in tangent space
    vec3 v = TBN * vec3(0.0, 0.0, 1.0);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient  = kAmbient * albedo;
    vec3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
