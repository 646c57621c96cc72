// expect: fail
// fails: normal_map, specular, specular_view_dependent, image_match
// note: the lab's starting state handed in unchanged: interpolated normal, ambient + diffuse only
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
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    // TODO: read the normal from normalMap and add the specular term
    fragColor = vec4(ambient + diffuse, 1.0);
}
