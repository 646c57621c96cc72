// expect: pass
// fails-exactly:
// diagnosis: none
// note: soft depth comparison: shadow = smoothstep(0.005, 0.015, depth - stored), colour = ambient + (1 - shadow) * diffuse. Fully lit where the point is at most 0.005 behind the stored depth, fully shadowed beyond 0.015: an effective bias between 0.005 and 0.015, inside the lab's accepted 0.005-0.02, and the occluded points (far behind the occluder) get exactly the ambient term
// source: the "soft comparison" idiom of public shadow shaders, e.g. "float shadow = smoothstep(bias - 0.005, bias + 0.005, currentDepth - closestDepth);" (LearnOpenGL-derived blog/forum shaders), with the lab's depth viewPosLight.z / xMaxDepth and bias 0.01; renamed fragPosLightSpace -> lightClipPos, closestDepth -> stored, FragColor -> fragColor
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
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    vec3 projCoords = lightClipPos.xyz / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, projCoords.xy).x;
    float currentDepth = viewPosLight.z / xMaxDepth;
    float bias = 0.01;
    float shadow = smoothstep(bias - 0.005, bias + 0.005, currentDepth - stored);

    fragColor = vec4(ambient + (1.0 - shadow) * diffuse, 1.0);
}
