// mistake: bias-wrong-sign
// title: The bias has the wrong sign: lit surfaces shadow themselves (shadow acne everywhere)
// hint: Subtract the bias from the point's own depth: the point is lit when "stored >= viewPosLight.z / xMaxDepth - 0.01"; adding it makes every surface deeper than its own stored depth.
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
    float depth = viewPosLight.z / xMaxDepth;

    // MISTAKE: the bias added instead of subtracted
    if (stored >= depth + 0.01)
        fragColor = vec4(ambient + diffuse, 1.0);   // lit
    else
        fragColor = vec4(ambient, 1.0);             // in shadow: ambient only
}
