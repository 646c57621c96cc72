// expect: fail
// status: timeout
// note: blurs the normal map (9x9 box, 4 symmetric taps) at each of 1000x1000 sub-texel offsets: ~3e8 lookups per pixel (llvmpipe ends loops after 65535 iterations in total, the unrolled 9x9 kernels still make ~2e7 per pixel): never finishes in time
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3  lightPos;
uniform vec3  eyePos;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

vec2 texelSize()
{
    return 1.0 / vec2(textureSize(normalMap, 0));
}

// 9x9 box blur of the normal map around p
vec3 blurredNormal(vec2 p)
{
    vec3 s = vec3(0.0);
    for (int dx = -4; dx <= 4; dx++)
        for (int dy = -4; dy <= 4; dy++)
            s += texture(normalMap, p + vec2(float(dx), float(dy)) * texelSize()).rgb;
    return s / 81.0;
}

void main()
{
    // supersample the blurred normal map at 1000x1000 sub-texel offsets so it is "really smooth"
    vec3 sum = vec3(0.0);
    for (int i = 0; i < 1000; i++) {
        for (int j = 0; j < 1000; j++) {
            vec2 sub = vec2(float(i), float(j)) * 1e-3 * texelSize();
            sum += 0.25 * (blurredNormal(uv + sub) + blurredNormal(uv - sub)
                         + blurredNormal(uv + sub.yx) + blurredNormal(uv - sub.yx));
        }
    }
    vec3 nTS = (sum / 1.0e6) * 2.0 - 1.0;

    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = normalize(TBN * nTS);
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 albedo = texture(diffuseMap, uv).rgb;

    vec3 color = kAmbient * albedo + kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor
               + kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    fragColor = vec4(color, 1.0);
}
