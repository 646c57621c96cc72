// expect: fail
// fails-exactly: spotlight, image_match
// diagnosis: none
// note: LearnOpenGL's spot test "theta = dot(lightDir, normalize(-light.direction))" with the minus lost: dot(l, lightDir) with l = surface->light is the cosine to the axis negated, about -0.9 inside the cone, so the smoothstep gives 0 everywhere: no direct light anywhere, the scene is ambient only. One deviation (the cone's direction), so spotlight fails and the shadow checks cannot be measured (not_measured); the correct fix is the template's normalize(worldPos - lightPos) or -l. image_match was added to the header after the first run: a room in ambient light only is plainly not the reference (SSIM 0.54)
// source: LearnOpenGL 5.4.light_casters_spot_soft ("float theta = dot(lightDir, normalize(-light.direction)); float epsilon = light.cutOff - light.outerCutOff; float intensity = clamp((theta - light.outerCutOff) / epsilon, 0.0, 1.0);") with the minus dropped, a slip seen in public forks; renamed lightDir -> l, light.direction -> lightDir, cutOff/outerCutOff -> spotCosInner/spotCosOuter, its clamp((theta - outer) / epsilon) ramp -> the template's smoothstep (so the cone's shape is not a second deviation); the lab's shadow test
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

    float theta = dot(l, normalize(lightDir));
    float intensity = smoothstep(spotCosOuter, spotCosInner, theta);

    vec3 ambient = kAmbient * albedo;
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;
    bool lit = stored >= viewPosLight.z / xMaxDepth - 0.01;

    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * intensity * albedo * lightColor;
    fragColor = vec4(lit ? ambient + diffuse : ambient, 1.0);
}
