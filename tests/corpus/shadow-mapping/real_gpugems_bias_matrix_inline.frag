// expect: pass
// fails-exactly:
// diagnosis: none
// note: textureProj with the bias matrix folded in by hand: textureProj(shadowMap, vec3((p.xy + p.w) * 0.5, p.w)); (x + w)/2/w = x/w*0.5 + 0.5, so the lookup is the lab's; the test written as the handout's >= with 0.01, the colour as mix(ambient, ambient + diffuse, lit)
// source: the bias matrix B of the handout / opengl-tutorial.org Tutorial 16 (biasMatrix = [0.5 0 0 0.5; ...]) applied inline, as in GPU Gems / NVIDIA shadow samples' "(pos.xy + pos.w) * 0.5" (the bias matrix times a clip-space point, written out); renamed pos -> lightClipPos; the compare from the lab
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
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    vec3 proj = vec3((lightClipPos.xy + lightClipPos.w) * 0.5, lightClipPos.w);
    float stored = textureProj(shadowMap, proj).x;
    float lit = float(stored >= viewPosLight.z / xMaxDepth - 0.01);
    fragColor = vec4(mix(ambient, ambient + diffuse, lit), 1.0);
}
