// expect: fail
// known: shadow_placement fails (IoU 0.46 at contact_high) and no_acne too (16 % of the lit points at light-close): its +0.005 compares a depth larger than the map's, so where the depth pass leaves less margin than that (close to the light, where the letters stand on the floor) the half-dark shadow covers lit points, which shadow themselves
// fails-exactly: shadow_ambient_only
// diagnosis: shadow-half-diffuse
// source: OGLdev tutorial 26, tutorial26/lighting.fs (github.com/emeiri/ogldev; the same CalcShadowFactor as tutorial 24 "Shadow Mapping part 2") — CalcShadowFactor() pasted into student_templates/shadow_mapping.frag, renamed only: LightSpacePos->lightClipPos, gShadowMap->shadowMap; ProjCoords.z (its depth) -> viewPosLight.z / xMaxDepth; its "AmbientColor + ShadowFactor * (DiffuseColor + SpecularColor)" applied to the template's terms (no specular here); kept: Depth <= z + 0.005 returns 0.5, else 1.0
// note: the tutorial's shadow factor 0.5 keeps half of the diffuse light in shadow; its +0.005 bias points the wrong way (it favours shadow), which this scene tolerates because the depth pass stores the far sides of solids at least 0.3 units (0.009 xMaxDepth) deeper
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;    // not normalized
in vec2 uv;
in vec4 lightClipPos;   // light clip space (divide by w)
in vec4 viewPosLight;   // light view space, z = distance in front of the light

uniform sampler2D diffuseMap;  // surface colour of the object drawn
uniform sampler2D shadowMap;   // x = viewPosLight.z / xMaxDepth of the surface nearest the light
uniform float xMaxDepth;
uniform vec3  lightPos;        // spotlight position, world space
uniform vec3  lightDir;        // spotlight axis, world space, normalized
uniform float spotCosOuter;    // cos of the cone's half angle: no light outside
uniform float spotCosInner;    // full light inside
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 fragColor;

float CalcShadowFactor(vec4 LightSpacePos)
{
    vec3 ProjCoords = LightSpacePos.xyz / LightSpacePos.w;
    vec2 UVCoords;
    UVCoords.x = 0.5 * ProjCoords.x + 0.5;
    UVCoords.y = 0.5 * ProjCoords.y + 0.5;
    float Depth = texture(shadowMap, UVCoords).x;
    if (Depth <= (viewPosLight.z / xMaxDepth + 0.005))
        return 0.5;
    else
        return 1.0;
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    float ShadowFactor = CalcShadowFactor(lightClipPos);
    fragColor = vec4(ambient + ShadowFactor * diffuse, 1.0);
}
