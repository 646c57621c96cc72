// expect: fail
// fails-exactly: spotlight
// diagnosis: none
// note: step-by-step attempt: while moving the diffuse term inside the lit branch the student wrote kDiffuse * dot(n, l) * spot without the template's max(): surfaces inside the cone that face away from the light (the letters' far sides, which the front-face-culled depth pass stores, so they pass the test as lit) get ambient minus something, darker than the ambient-only shadow. Lookup, test, bias and ambient-only shadow are the lab's
// source: the SPEC template and the lab's test (no public source for the slip itself); renamed nothing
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
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;

    vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float stored = texture(shadowMap, st).x;
    if (stored >= viewPosLight.z / xMaxDepth - 0.01) {
        vec3 diffuse = kDiffuse * dot(n, l) * spot * albedo * lightColor;
        fragColor = vec4(ambient + diffuse, 1.0);
    } else {
        fragColor = vec4(ambient, 1.0);
    }
}
