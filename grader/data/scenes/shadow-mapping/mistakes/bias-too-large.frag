// mistake: bias-too-large
// title: The depth bias is so large that the shadows disappear
// hint: The bias is in units of xMaxDepth: 0.01 is plenty. A bias like 0.5 is larger than the distance between the logo and the wall, so nothing is ever in shadow.
// checks: shadows_present, shadow_placement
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

    // MISTAKE: bias far too large
    if (stored >= depth - 0.5)
        fragColor = vec4(ambient + diffuse, 1.0);   // lit
    else
        fragColor = vec4(ambient, 1.0);             // in shadow: ambient only
}
