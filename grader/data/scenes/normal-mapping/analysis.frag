#version 330 core
// Grader-owned G-buffer for the checks: world position and coverage (alpha = 1 on the cube).
in vec3 worldPos;
in vec3 worldNormal;
out vec4 gbuffer;

void main() {
    gbuffer = vec4(worldPos, 1.0);
}
