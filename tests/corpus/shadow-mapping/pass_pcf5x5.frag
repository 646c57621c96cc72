// expect: pass
// note: 5x5 percentage-closer filtering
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
void main() {
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 albedo = texture(diffuseMap, uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;

    float lit = 0.0;
    vec2 texel = 1.0 / vec2(textureSize(shadowMap, 0));
    for (int i = -2; i <= 2; i++) for (int j = -2; j <= 2; j++)
        lit += texture(shadowMap, st + vec2(i, j) * texel).x >= viewPosLight.z / xMaxDepth - 0.01 ? 1.0 : 0.0;
    lit /= 25.0;
    fragColor = vec4(ambient + lit * diffuse, 1.0);
}
