// expect: fail
// fails-exactly: specular, image_match
// diagnosis: view-vector-other-space
// note: tangent-space lighting (decoded normal and lightDirTS) but the view vector taken in world space, normalize(eyePos - worldPos), for the half vector: a space mix-up. Right only on faces whose tangent frame is the identity (the +z face); the highlight sits in the wrong place on every other face. Diffuse is right. Header corrected after the run: image_match was first left out as "may go either way"; under fails-exactly it must be listed, and the renders (east_back-right: the +x face loses its highlight) show the difference is plain (SSIM 0.876 mean, 0.672 worst). The header first said "diagnosis: none", as no known mistake was this one, and the specular check said only that a highlight appears where the surface faces away from the light; view-vector-other-space (the world-space twin: the view vector in tangent space beside world-space n and l) was then added to the library (session 10), and this file names it
// source: the handout's tangent-space variant (LearnOpenGL Normal-Mapping fragment shader: lightDir = normalize(TangentLightPos - TangentFragPos), viewDir = normalize(TangentViewPos - TangentFragPos)) with viewDir written as in LearnOpenGL Basic-Lighting (viewPos - FragPos, world); renamed TangentLightPos - TangentFragPos -> lightDirTS, viewPos -> eyePos, FragPos -> worldPos, 32.0 -> shininess, vec3(0.2) -> kSpecular * lightColor
#version 330 core
in vec3 worldPos;
in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3  eyePos;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main() {
    vec3 normal = texture(normalMap, uv).rgb;
    normal = normalize(normal * 2.0 - 1.0);
    vec3 color = texture(diffuseMap, uv).rgb;
    vec3 ambient = kAmbient * color;
    vec3 lightDir = normalize(lightDirTS);
    float diff = max(dot(lightDir, normal), 0.0);
    vec3 diffuse = kDiffuse * diff * color * lightColor;
    vec3 viewDir = normalize(eyePos - worldPos);
    vec3 halfwayDir = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfwayDir), 0.0), shininess);
    vec3 specular = kSpecular * lightColor * spec;
    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
