#version 330 core
// The shadow map's texels as the camera sees them: each texel of the light's depth map is a
// cell of a checkerboard projected onto the scene (shadowed cells darker). For `shader-grader
// explore shadow-edges` only.
in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;

out vec4 fragColor;

void main() {
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    ivec2 cell = ivec2(floor(st * vec2(textureSize(shadowMap, 0))));
    float checker = ((cell.x + cell.y) & 1) == 0 ? 1.0 : 0.72;
    bool lit = texture(shadowMap, st).x >= viewPosLight.z / xMaxDepth - 0.01;
    vec3 base = lit ? vec3(0.95, 0.85, 0.55) : vec3(0.25, 0.3, 0.45);
    fragColor = vec4(base * checker, 1.0);
}
