// expect: pass
// fails-exactly:
// diagnosis: none
// note: the normal decoded as normalize(c - 0.5) instead of c * 2 - 1: c - 0.5 = (2c - 1) / 2, so after normalize() it is the same unit normal; tangent-space Blinn-Phong with lightDirTS / viewDirTS. Correct but it does not contain "* 2.0 - 1.0"
// source: the "tex2D(normalSampler, uv).xyz - 0.5" decode of NVIDIA FX Composer / RenderMonkey-era bump shaders (corpus real_fx_nvidia_bump_lit_half_bumpiness uses Bump * (c - 0.5) un-normalized; here it is normalized, as the OGRE/Cg "expand" variants do); written in GLSL with the SPEC names lightDirTS, viewDirTS, normalMap, diffuseMap
#version 330 core
in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(texture(normalMap, uv).xyz - 0.5);
    vec3 l = normalize(lightDirTS);
    vec3 v = normalize(viewDirTS);
    vec3 h = normalize(l + v);

    float diff = max(dot(n, l), 0.0);
    float spec = pow(max(dot(n, h), 0.0), shininess);

    vec3 color = kAmbient * albedo
               + kDiffuse * diff * albedo * lightColor
               + kSpecular * spec * lightColor;
    fragColor = vec4(color, 1.0);
}
