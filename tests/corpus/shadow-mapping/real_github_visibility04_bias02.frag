// expect: fail
// fails-exactly: shadows_present, shadow_placement, image_match
// diagnosis: bias-too-large
// source: a public repository's GL 4.2 scene shader (stored corpus file id 47832554304: "if (texture(gShadowmap, shadow_coord_0.xy).z < shadow_coord_0.z - 0.2) visibility = 0.4;") — renamed only: gSampler->diffuseMap, tex_coord_0->uv, gShadowmap->shadowMap with .z->.x (our one-channel map), texture2D->texture, frag_color_0 (its vertex shader's light colour, times the texture here) -> vec4(kAmbient + kDiffuse * max(dot(n, l), 0.0) * spot * lightColor, 1.0) (the template's lighting with the albedo factored out, so that "* texture" gives the template's ambient + diffuse), shadow_coord_0 (already in [0, 1], written for an orthographic light) -> vec4(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth, 1.0); kept: bias 0.2, visibility 0.4 on the whole colour
// note: a bias of 0.2 is 5 scene units in the lab's depth (xMaxDepth 25): no occluder here is that far in front of its shadow, so nothing is ever shadowed, and the 0.4 (which would also darken the ambient) never shows; header corrected after the first run: image_match was left out; the renders have no shadow at all where the reference has its large one behind the letters (SSIM 0.909, 0.837 at contact_high), a visible difference (the grader's own bias-too-large mistake renders the same, 0.909)
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3  lightPos;
uniform vec3  lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 frag_color;

void main() {
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec4 frag_color_0 = vec4(kAmbient + kDiffuse * max(dot(n, l), 0.0) * spot * lightColor, 1.0);
    vec4 shadow_coord_0 = vec4(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth, 1.0);

    float visibility = 1.0;
    if (texture(shadowMap, shadow_coord_0.xy).x  <  shadow_coord_0.z - 0.2){
        visibility = 0.4;
    }
    frag_color = visibility * frag_color_0 * texture(diffuseMap, uv);
}
