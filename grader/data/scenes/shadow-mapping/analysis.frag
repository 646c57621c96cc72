#version 330 core
// Grader-owned G-buffer for the checks. x: the lab's shadow-test margin
// stored - viewPosLight.z / xMaxDepth (lit by the reference when > -0.01; near 0 the verdict
// depends on the bias); y: spotlight factor; z: n.l; w: coverage.
in vec3 worldPos;
in vec3 worldNormal;
in vec4 lightClipPos;
in vec4 viewPosLight;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3 lightPos;
uniform vec3 lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
out vec4 gbuffer;

void main() {
    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;
    float margin = stored - viewPosLight.z / xMaxDepth;
    if (lightClipPos.w <= 0.0) margin = 1.0;  // behind the light: outside the cone anyway
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    float ndotl = dot(normalize(worldNormal), normalize(lightPos - worldPos));
    gbuffer = vec4(margin, spot, ndotl, 1.0);
}
