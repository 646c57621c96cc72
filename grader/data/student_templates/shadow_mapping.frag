#version 330 core
// Virtual Environments, Lab 1, exercise 4.2: shadow mapping (preslikavanje sjena)
//
// TASK (EN): The scene is lit by a spotlight but casts no shadows. The grader has already
// rendered the depth map from the light: shadowMap.x = viewPosLight.z / xMaxDepth of the surface
// nearest to the light. Look it up at the light-space position mapped to [0,1]
// (lightClipPos.xy / lightClipPos.w * 0.5 + 0.5) and compare with this fragment's own depth:
//     lit = stored >= viewPosLight.z / xMaxDepth - 0.01
// Lit points keep the full lighting; shadowed points get the ambient term only.
// ZADATAK (HR): Pročitajte udaljenost iz mape sjena i usporedite je s udaljenošću točke od
// svjetla; točke u sjeni dobivaju samo ambijentalnu komponentu.
//
// Check your work: shader-grader check shadow_mapping.frag
// Pictures for the report: shader-grader render shadow_mapping.frag --out pictures/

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

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    fragColor = vec4(ambient + diffuse, 1.0);
}
