// mistake: no-perspective-divide
// title: The light-space position is not divided by w before the shadow-map lookup
// hint: lightClipPos is in clip space: divide by w first, "vec2 shadowUV = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;" (or use textureProj with a bias matrix).
// hint_hlsl: lightClipPos is in clip space: divide by w first, u = x/w * 0.5 + 0.5, v = -y/w * 0.5 + 0.5 (Direct3D), e.g. "float2 shadowUV = float2(0.5, -0.5) * lightClipPos.xy / lightClipPos.w + 0.5;" (or tex2Dproj with a texture-adjustment matrix).
// checks: shadow_placement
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

    // MISTAKE: no divide by w
    vec2 shadowUV = lightClipPos.xy * 0.5 + 0.5;
    float stored = texture(shadowMap, shadowUV).x;
    float depth = viewPosLight.z / xMaxDepth;

    if (stored >= depth - 0.01)
        fragColor = vec4(ambient + diffuse, 1.0);   // lit
    else
        fragColor = vec4(ambient, 1.0);             // in shadow: ambient only
}
