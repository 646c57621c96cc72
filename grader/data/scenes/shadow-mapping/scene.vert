#version 330 core
// The grader's vertex shader for shadow mapping (fixed; students write only the fragment shader).
uniform mat4 model;
uniform mat4 viewProj;
uniform mat4 lightView;   // V_L: light view space, z = distance in front of the light
uniform mat4 lightProj;   // P_L

in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;

out vec3 worldPos;
out vec3 worldNormal;
out vec2 uv;
out vec4 lightClipPos;
out vec4 viewPosLight;

void main() {
    vec4 wp = model * vec4(in_position, 1.0);
    worldPos = wp.xyz;
    worldNormal = mat3(model) * in_normal;
    uv = in_uv;
    viewPosLight = lightView * wp;
    lightClipPos = lightProj * viewPosLight;
    gl_Position = viewProj * wp;
}
