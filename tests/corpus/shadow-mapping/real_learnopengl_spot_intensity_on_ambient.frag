// expect: fail
// fails-exactly: spotlight, image_match
// diagnosis: none
// note: LearnOpenGL's CalcSpotLight habit: the cone intensity multiplies the ambient term too ("ambient *= intensity"), so outside the cone the room is black instead of kAmbient * albedo, and shadowed points in the fringe get less than the ambient. Shadow lookup and test are the lab's
// source: LearnOpenGL Lighting/Multiple-lights, multiple_lights.fs CalcSpotLight(): "float intensity = clamp((theta - light.outerCutOff) / epsilon, 0.0, 1.0); ... ambient *= attenuation * intensity; diffuse *= attenuation * intensity;" with the template's smoothstep kept for the intensity (not the linear clamp) and no attenuation; renamed light.cutOff/outerCutOff -> spotCosInner/spotCosOuter, material.diffuse -> diffuseMap, light.ambient/diffuse -> kAmbient/kDiffuse * lightColor; the shadow test is the lab's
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
    float theta = dot(normalize(worldPos - lightPos), lightDir);
    float intensity = smoothstep(spotCosOuter, spotCosInner, theta);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    ambient *= intensity;
    diffuse *= intensity;

    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;
    if (stored < viewPosLight.z / xMaxDepth - 0.01)
        diffuse = vec3(0.0);
    fragColor = vec4(ambient + diffuse, 1.0);
}
