// expect: fail
// fails-exactly: shadow_placement, no_acne, image_match
// diagnosis: depth-units-mismatch
// source: LearnOpenGL, src/5.advanced_lighting/3.1.2.shadow_mapping_base/3.1.2.shadow_mapping.fs (github.com/JoeyDeVries/LearnOpenGL) — its ShadowCalculation() pasted into student_templates/shadow_mapping.frag as written (fs_in.FragPosLightSpace->lightClipPos), and its "(1.0 - shadow) * diffuse" applied to the template's diffuse term; kept: currentDepth = projCoords.z (the tutorial's depth-buffer depth), no bias
// note: the LearnOpenGL helper pasted verbatim: it compares the light's NDC depth (about 0.95-0.99 here) with a map that stores viewPosLight.z / xMaxDepth (0.1-0.5), so every point in the cone is in shadow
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

float ShadowCalculation(vec4 fragPosLightSpace)
{
    // perform perspective divide
    vec3 projCoords = fragPosLightSpace.xyz / fragPosLightSpace.w;
    // Transform to [0,1] range
    projCoords = projCoords * 0.5 + 0.5;
    // Get closest depth value from light's perspective (using [0,1] range fragPosLight as coords)
    float closestDepth = texture(shadowMap, projCoords.xy).r;
    // Get depth of current fragment from light's perspective
    float currentDepth = projCoords.z;
    // Check whether current frag pos is in shadow
    float shadow = currentDepth > closestDepth  ? 1.0 : 0.0;

    return shadow;
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    // calculate shadow
    float shadow = ShadowCalculation(lightClipPos);
    fragColor = vec4(ambient + (1.0 - shadow) * diffuse, 1.0);
}
