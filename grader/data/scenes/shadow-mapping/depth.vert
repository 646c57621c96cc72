#version 330 core
// Depth pass from the light (lab 4.2): only the distance from the light is kept.
uniform mat4 model;
uniform mat4 lightView;
uniform mat4 lightProj;
uniform float xMaxDepth;
uniform float flipY;      // -1 lays the map out as Direct3D does (row 0 = top), for HLSL

in vec3 in_position;
out float depth;

void main() {
    vec4 vp = lightView * model * vec4(in_position, 1.0);
    depth = vp.z / xMaxDepth;
    vec4 clip = lightProj * vp;
    clip.y *= flipY;
    gl_Position = clip;
}
