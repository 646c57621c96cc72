// mistake: v-flipped
// title: The shadow-map v coordinate is flipped (the Direct3D -y lookup used in GLSL), so shadows are mirrored
// title_hlsl: The shadow-map v coordinate is flipped (the OpenGL +y lookup used in HLSL), so shadows are mirrored
// hint: The handout's v = -y/w * 0.5 + 0.5 is for Direct3D, where v grows downwards. In OpenGL v grows upwards: "shadowUV = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;" with +y.
// hint_hlsl: In HLSL (Direct3D) texture v grows downwards, so the handout's lookup is the right one: u = x/w * 0.5 + 0.5, v = -y/w * 0.5 + 0.5, e.g. "shadowUV = float2(0.5, -0.5) * lightClipPos.xy / lightClipPos.w + 0.5;". The +y lookup "lightClipPos.xy / lightClipPos.w * 0.5 + 0.5" is OpenGL's.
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

    // MISTAKE: Direct3D v
    vec2 shadowUV = vec2(lightClipPos.x, -lightClipPos.y) / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, shadowUV).x;
    float depth = viewPosLight.z / xMaxDepth;

    if (stored >= depth - 0.01)
        fragColor = vec4(ambient + diffuse, 1.0);   // lit
    else
        fragColor = vec4(ambient, 1.0);             // in shadow: ambient only
}
