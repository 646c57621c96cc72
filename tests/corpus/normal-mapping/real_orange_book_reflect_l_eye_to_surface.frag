// expect: pass
// fails-exactly:
// diagnosis: none
// note: Phong written with both sign conventions flipped, as in the Orange Book: r = reflect(l, n) (mirror of the surface->light vector) against the eye->surface vector e = -v. dot(reflect(l, n), -v) = dot(-reflect(-l, n), -v) = dot(r, v): identical to the reference's Phong. World-space TBN
// source: Rost, OpenGL Shading Language (3Dlabs bumpmap.frag / brick shaders): "vec3 reflectVec = reflect(LightDir, normal); ... pow(max(dot(reflectVec, EyeDir), 0.0), SpecularPower)" with EyeDir = position in eye space (eye->surface), adapted to world space: EyeDir -> normalize(worldPos - eyePos), LightDir -> normalize(lightPos - worldPos), SpecularPower -> shininess, the TBN decode as the LearnOpenGL page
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
    vec3 normal = normalize(TBN * (texture(normalMap, uv).rgb * 2.0 - 1.0));

    vec3 LightDir = normalize(lightPos - worldPos);
    vec3 EyeDir = normalize(worldPos - eyePos);     // eye -> surface, as in the book

    vec3 reflectVec = reflect(LightDir, normal);
    float spec = pow(max(dot(reflectVec, EyeDir), 0.0), shininess);
    float diff = max(dot(LightDir, normal), 0.0);

    vec3 color = kAmbient * albedo + kDiffuse * diff * albedo * lightColor
               + kSpecular * spec * lightColor;
    fragColor = vec4(color, 1.0);
}
