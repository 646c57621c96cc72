// expect: pass
// source: PCF as tutorials write it (LearnOpenGL, the DirectX SDK), with the texel size of a 512 x 512 map typed in
// note: the grader's shadow map is 1024 x 1024: the 3x3 filter spans two of its texels each way and softens the edge a little more; filtering is accepted
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3 lightPos;
uniform vec3 lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    vec2 texel = vec2(1.0 / 512.0);  // written for a 512 x 512 shadow map
    float depth = viewPosLight.z / xMaxDepth - 0.01;
    float lit = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            lit += texture(shadowMap, st + vec2(dx, dy) * texel).x >= depth ? 1.0 : 0.0;
    lit /= 9.0;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(kAmbient * albedo + lit * diffuse, 1.0);
}
