// mistake: unchanged-template
// title: This is the unchanged template: the exercise's task is not done yet
// hint: Add the shadow test: look up the shadow map at lightClipPos.xy / lightClipPos.w * 0.5 + 0.5 and give points with stored < viewPosLight.z / xMaxDepth - 0.01 the ambient term only.
// hint_hlsl: Add the shadow test: look up the shadow map at u = x/w * 0.5 + 0.5, v = -y/w * 0.5 + 0.5 of lightClipPos (Direct3D: v grows downwards) and return only the ambient term where stored < viewPosLight.z / xMaxDepth - 0.01.
// checks: compiles, finite_output, spotlight, shadows_present, shadow_placement, shadow_ambient_only, no_acne, image_match
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;    // not normalized
in vec2 uv;
in vec4 lightClipPos;   // light clip space (divide by w)
in vec4 viewPosLight;   // light view space, z = distance in front of the light

uniform sampler2D diffuseMap;  // surface colour of the object drawn
uniform sampler2D shadowMap;   // x = viewPosLight.z / xMaxDepth of the surface nearest the light
uniform float xMaxDepth;
uniform vec3  lightPos;        // spotlight position, world space
uniform vec3  lightDir;        // spotlight axis, world space, normalized
uniform float spotCosOuter;    // cos of the cone's half angle: no light outside
uniform float spotCosInner;    // full light inside
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    fragColor = vec4(ambient + diffuse, 1.0);
}
