// expect: fail
// fails-exactly: base_lighting, image_match
// diagnosis: none
// note: otherwise-correct world-TBN Blinn-Phong with LearnOpenGL's point-light attenuation 1/(1 + 0.09 d + 0.032 d^2) multiplied into ambient, diffuse and specular, as the Light-casters page does. At the cube's light distances (d about 3-6) this is 0.4-0.65: everything darker than the template's terms, and the darkening varies over the surface. The one deviation is the light model (base_lighting); the normal map's shape and the highlight's shape are right (specular arguably also off in amplitude)
// source: LearnOpenGL src/2.lighting/5.2.light_casters_point/5.2.light_casters.fs ("float attenuation = 1.0 / (light.constant + light.linear * distance + light.quadratic * (distance * distance)); ambient *= attenuation; diffuse *= attenuation; specular *= attenuation;"), also kikonen/learnopengl shader/test6/fn_plain_spot_light.glsl; light.constant/linear/quadratic -> 1.0/0.09/0.032 (the page's values, no such uniforms here), light.position -> lightPos, FragPos -> worldPos, viewPos -> eyePos; TBN lines from the Normal-Mapping page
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
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    float distance = length(lightPos - worldPos);
    float attenuation = 1.0 / (1.0 + 0.09 * distance + 0.032 * (distance * distance));
    ambient *= attenuation;
    diffuse *= attenuation;
    specular *= attenuation;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
