#version 330 core
// The grader's vertex shader for normal mapping (fixed; students write only the fragment shader).
uniform mat4 model;
uniform mat4 viewProj;
uniform vec3 lightPos;
uniform vec3 eyePos;

in vec3 in_position;
in vec3 in_normal;
in vec3 in_tangent;
in vec3 in_bitangent;
in vec2 in_uv;

out vec3 worldPos;
out vec3 worldNormal;
out vec3 worldTangent;
out vec3 worldBitangent;
out vec2 uv;
out vec3 lightDirTS;
out vec3 viewDirTS;

void main() {
    vec4 wp = model * vec4(in_position, 1.0);
    mat3 m = mat3(model);  // rotation only: normals transform like positions
    worldPos = wp.xyz;
    worldNormal = m * in_normal;
    worldTangent = m * in_tangent;
    worldBitangent = m * in_bitangent;
    uv = in_uv;
    // The frame is constant over a face, so the linear interpolation of these is exact.
    mat3 toTangent = transpose(mat3(normalize(worldTangent), normalize(worldBitangent),
                                    normalize(worldNormal)));
    lightDirTS = toTangent * (lightPos - worldPos);
    viewDirTS = toTangent * (eyePos - worldPos);
    gl_Position = viewProj * wp;
}
