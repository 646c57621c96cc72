// expect: fail
// status: timeout
// note: "soft shadows": four 9x9 PCF kernels at each of 1000x1000 sub-texel positions, ~3e8 lookups per pixel (llvmpipe ends loops after 65535 iterations in total, the unrolled kernels still make ~2e7 per pixel): never finishes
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

// percentage-closer filtering over 9x9 texels: fraction of lit samples
float pcf(vec2 p, float depth, vec2 texel)
{
    float lit = 0.0;
    for (int x = -4; x <= 4; x++)
        for (int y = -4; y <= 4; y++)
            lit += step(depth, texture(shadowMap, p + vec2(float(x), float(y)) * texel).x);
    return lit / 81.0;
}

void main()
{
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    vec2 shadowUV = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float depth = viewPosLight.z / xMaxDepth - 0.01;
    vec2 texel = 1.0 / vec2(textureSize(shadowMap, 0));

    // soft shadows: 9x9 PCF, supersampled at 1000x1000 sub-texel positions (4 symmetric taps)
    float lit = 0.0;
    for (int i = 0; i < 1000; i++) {
        for (int j = 0; j < 1000; j++) {
            vec2 sub = vec2(float(i), float(j)) * 1e-3 * texel;
            lit += 0.25 * (pcf(shadowUV + sub, depth, texel) + pcf(shadowUV - sub, depth, texel)
                        + pcf(shadowUV + sub.yx, depth, texel) + pcf(shadowUV - sub.yx, depth, texel));
        }
    }
    lit /= 1.0e6;

    fragColor = vec4(ambient + lit * diffuse, 1.0);
}
