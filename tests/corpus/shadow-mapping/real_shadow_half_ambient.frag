// expect: fail
// fails-exactly: shadow_ambient_only
// diagnosis: shadow-darkens-ambient
// note: step-by-step attempt: "shadows looked too bright", so the shadowed branch outputs kAmbient * albedo * 0.5: half the ambient term in shadow; the lit side, the lookup, the test and the cone are right. shadow-darkens-ambient's title ("the shadow also darkens the ambient light") fits; shadow-black would not (the shadow is not black)
// source: a student's own slip on the lab's reference branch (no public source for the 0.5 itself; cf. OGLdev's "0.5 in shadow" CalcShadowFactor, which halves the direct light instead); lab names throughout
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
    vec3 ambient = kAmbient * albedo;

    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;
    if (stored < viewPosLight.z / xMaxDepth - 0.01) {
        fragColor = vec4(kAmbient * albedo * 0.5, 1.0);
        return;
    }
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(ambient + diffuse, 1.0);
}
