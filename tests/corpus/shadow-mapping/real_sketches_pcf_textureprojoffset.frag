// expect: pass
// fails-exactly:
// diagnosis: none
// note: 9-tap PCF with textureProjOffset at constant offsets of +-2 texels (a 5x5 footprint, as in pass_pcf5x5 but through the Offset built-ins), step(threshold, stored) per tap, bias 0.005; the lit fraction scales the direct light only
// source: github.com/yiwenl/Sketches experiments/linesFace01/src/shaders/shadow.frag samplePCF3x3() verbatim (const int s = 2; float bias = 0.005; threshold = sc.z - bias; 9 x step(threshold, textureProjOffset(uDepthMap, sc, ivec2(..)).r)); renamed uDepthMap -> shadowMap, vShadowCoord/vShadowCoord.w -> vec4(lightClipPos.xy/lightClipPos.w*0.5+0.5, viewPosLight.z/xMaxDepth, 1.0) (the lab's depth in z); its (1-s)*alpha overlay replaced by the template's lighting with s on the diffuse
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

float samplePCF3x3( vec4 sc )
{
    const int s = 2;
    float shadow = 0.0;
    float bias = 0.005;
    float threshold = sc.z - bias;

    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2(-s,-s) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2(-s, 0) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2(-s, s) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2( 0,-s) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2( 0, 0) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2( 0, s) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2( s,-s) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2( s, 0) ).r);
    shadow += step(threshold, textureProjOffset( shadowMap, sc, ivec2( s, s) ).r);
    return shadow/9.0;
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec4 shadowCoord = vec4(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth, 1.0);
    float s = samplePCF3x3(shadowCoord);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(ambient + s * diffuse, 1.0);
}
