// mistake: depth-units-mismatch
// title: The two depths compared are not in the same units, so everything in the light cone is in shadow
// hint: The shadow map's x holds distance / xMaxDepth in [0, 1]: compare "texture(shadowMap, shadowUV).x" with "viewPosLight.z / xMaxDepth - 0.01" (not viewPosLight.z alone, not lightClipPos.z, and read the .x channel, the only one the map has).
// hint_hlsl: The shadow map's x holds distance / xMaxDepth in [0, 1]: compare "tex2D(shadowMap, shadowUV).x" with "viewPosLight.z / xMaxDepth - 0.01" (not viewPosLight.z alone, not lightClipPos.z, and read the .x channel, the only one the map has).
// checks: shadow_placement, no_acne, image_match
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

out vec4 fragColor;

void main()
{
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    vec2 shadowUV = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, shadowUV).x;
    // MISTAKE: not divided by xMaxDepth
    float depth = viewPosLight.z;

    if (stored >= depth - 0.01)
        fragColor = vec4(ambient + diffuse, 1.0);   // lit
    else
        fragColor = vec4(ambient, 1.0);             // in shadow: ambient only
}
