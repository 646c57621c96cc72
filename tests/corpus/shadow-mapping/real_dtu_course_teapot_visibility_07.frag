// expect: fail
// fails-exactly: spotlight, shadow_ambient_only, image_match
// diagnosis: spotlight-dropped, shadow-darkens-ambient
// source: AlessandroLongo23/ComputerGraphics (a computer-graphics course's worksheets), static/3.-Advanced-rendering/3.2.-Shadow-mapping/3.2.3.-Shadow-mapping/teapotShaders/fshader.glsl + the fColor lines of teapotShaders/vshader.glsl (commit 528aa3f74f1b4eda17fe539a3dc9f1d25de59ec3) — renamed only: vPositionFromLight->lightClipPos, vNormal.xyz->worldNormal, light->lightPos, texture2D->texture, gl_FragColor->fragColor; its shadowCoord.z (NDC depth mapped to [0,1]) -> viewPosLight.z / xMaxDepth; fColor, computed per vertex there, computed here from the same lines; kept: w_i = -normalize(light) (the uniform used as a direction from the origin), k_a * L_a = 0.1 ambient and k_d * L_d = 1 diffuse, white (no texture), no cone, bias 0.005, visibility 0.7 on the whole colour
// note: the course's teapot shader: the shadow only takes 30% of the whole colour (ambient included); the shadows are there, in the right place and visible, just far too light, which is shadow_ambient_only's finding; lighting from constants, no albedo and no cone are spotlight's
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3 lightPos;

out vec4 fragColor;

void main() {
    vec3 w_i = -normalize(lightPos);

    float k_a = 1.0;
    vec3 L_a = vec3(0.1);
    vec3 ambientColor = k_a * L_a;

    float k_d = 1.0;
    float diffuse = max(dot(worldNormal, -w_i), 0.0);
    vec3 L_d = vec3(1.0);
    vec3 diffuseColor = k_d * diffuse * L_d;

    vec4 fColor = vec4(ambientColor + diffuseColor, 1.0);

    vec3 shadowCoord = (lightClipPos.xyz / lightClipPos.w) / 2.0 + 0.5;
    shadowCoord.z = viewPosLight.z / xMaxDepth;
    vec4 rgbaDepth = texture(shadowMap, shadowCoord.xy);
    float depth = rgbaDepth.r;
    float visibility = (shadowCoord.z > depth + 0.005) ? 0.7 : 1.0;

    fragColor = vec4(fColor.rgb * visibility, fColor.a);
}
