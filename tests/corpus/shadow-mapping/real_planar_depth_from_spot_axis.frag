// expect: pass
// fails-exactly:
// diagnosis: none
// note: the point's own depth computed from world space, dot(worldPos - lightPos, lightDir) / xMaxDepth: the light's view looks along lightDir, so this planar distance is exactly viewPosLight.z (not the radial length(), which is the known mistake); lab's 0.01 bias and ambient-only shadow
// source: spot-light shadow code that derives the light-view depth from the spot axis instead of a varying (e.g. "float d = dot(fragPos - light.position, light.direction);" in forward-renderer spot shadows); renamed fragPos -> worldPos, light.position -> lightPos, light.direction -> lightDir; the lab's lookup and test otherwise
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

    float depth = dot(worldPos - lightPos, lightDir) / xMaxDepth;
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;

    if (stored < depth - 0.01) {
        fragColor = vec4(ambient, 1.0);
        return;
    }
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    fragColor = vec4(ambient + diffuse, 1.0);
}
