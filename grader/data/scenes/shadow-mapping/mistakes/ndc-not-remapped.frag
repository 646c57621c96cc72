// mistake: ndc-not-remapped
// title: The shadow-map coordinates are left in [-1, 1] instead of being mapped to [0, 1]
// hint: After the divide by w the coordinates are in [-1, 1]; texture coordinates are in [0, 1]: "shadowUV = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;".
// hint_hlsl: After the divide by w the coordinates are in [-1, 1]; texture coordinates are in [0, 1], and in Direct3D v grows downwards: u = x/w * 0.5 + 0.5, v = -y/w * 0.5 + 0.5, e.g. "shadowUV = float2(0.5, -0.5) * lightClipPos.xy / lightClipPos.w + 0.5;".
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

    // MISTAKE: not mapped to [0,1]
    vec2 shadowUV = lightClipPos.xy / lightClipPos.w;
    float stored = texture(shadowMap, shadowUV).x;
    float depth = viewPosLight.z / xMaxDepth;

    if (stored >= depth - 0.01)
        fragColor = vec4(ambient + diffuse, 1.0);   // lit
    else
        fragColor = vec4(ambient, 1.0);             // in shadow: ambient only
}
