// expect: fail
// fails-exactly: spotlight, image_match
// diagnosis: spotlight-dropped
// source: David Wolff, OpenGL 4 Shading Language Cookbook, chapter 8 (shadows) shadowmap.frag, shadeWithShadow() (a course copy, stored corpus file id 20132211498) — renamed only: Normal->worldNormal, Position->worldPos (its eye-space v = normalize(-Position) kept: the camera at the origin), Light.Position->vec4(lightPos, 1.0), Light.Intensity->lightColor, Material.Ka->kAmbient * albedo, Material.Kd->kDiffuse * albedo (albedo = texture(diffuseMap, uv).rgb), Material.Ks->vec3(0.0) and Material.Shininess->1.0 (the lab has no specular), FragColor->fragColor; ShadowCoord (ShadowMatrix = bias * light P * V) -> biasMat * lightClipPos; its sampler2DShadow "textureProj(ShadowMap, ShadowCoord)" with the book's GL_LESS compare written as "viewPosLight.z / xMaxDepth < textureProj(shadowMap, ShadowCoord.xyw).x ? 1.0 : 0.0" (our one-channel map); the subroutines (GLSL 4.0) dropped: main calls shadeWithShadow(); kept: no bias (the book uses glPolygonOffset), the ShadowCoord.z >= 0 guard, n = Normal unnormalized, diffAndSpec * shadow + ambient, ambient = Light.Intensity * Ka, pow(FragColor, vec4(1.0/2.2))
// note: the textbook's formula ambient + shadow * (diffuse + specular) is the lab's; but it has no spotlight cone, its ambient is tinted by the light's intensity, and it gamma-encodes the output (alpha included)
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3 lightPos;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;

layout (location = 0) out vec4 fragColor;

const mat4 biasMat = mat4(
    0.5, 0.0, 0.0, 0.0,
    0.0, 0.5, 0.0, 0.0,
    0.0, 0.0, 0.5, 0.0,
    0.5, 0.5, 0.5, 1.0);

vec3 phongModelDiffAndSpec()
{
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = worldNormal;
    vec3 s = normalize(vec3(vec4(lightPos, 1.0)) - worldPos);
    vec3 v = normalize(-worldPos.xyz);
    vec3 r = reflect(-s, n);

    float sDotN = max(dot(s, n), 0.0);
    vec3 diffuse = lightColor * (kDiffuse * albedo) * sDotN;

    vec3 spec = vec3(0.0);
    if(sDotN > 0.0)
    {
        spec = lightColor * vec3(0.0) * pow(max(dot(r, v), 0.0), 1.0);
    }

    return diffuse + spec;
}

void shadeWithShadow()
{
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec4 ShadowCoord = biasMat * lightClipPos;
    vec3 ambient = lightColor * (kAmbient * albedo);
    vec3 diffAndSpec = phongModelDiffAndSpec();

    float shadow = 1.0;
    if(ShadowCoord.z >= 0)
    {
        shadow = viewPosLight.z / xMaxDepth < textureProj(shadowMap, ShadowCoord.xyw).x ? 1.0 : 0.0;
    }

    //if the fragment is in shadow, use ambient
    fragColor = vec4(diffAndSpec * shadow + ambient, 1.0);

    //gamma correct
    fragColor = pow(fragColor, vec4(1.0/2.2) );
}

void main() {
    shadeWithShadow();
}
