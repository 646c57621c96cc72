// expect: pass
// fails-exactly:
// diagnosis: none
// source: High Fidelity (Andrzej Kapolka), interface/resources/shaders/shadow_map.frag, the 4-tap version of 11/21/13 (stored corpus file id 2492917460; shadowColor and gl_Color as its companion vertex shader computes them, stored id 2769219667: shadowColor = the ambient terms, gl_FrontColor = shadowColor + the diffuse term) — renamed only: shadowColor->vec4(ambient, 1.0), gl_Color->vec4(ambient + diffuse, 1.0) from the template's lines, gl_FragColor->fragColor, gl_TexCoord[0].stp (eye-plane texgen for its orthographic sun: already in [0, 1], depth in p) -> vec3(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth); its sampler2DShadow "shadow2D(shadowMap, c).r" with the default GL_LEQUAL compare written as "step(c.p, texture(shadowMap, c.st).x)" (our one-channel map); kept: shadowScale = 1.0 / 2048.0, the 4 diagonal taps, no bias, mix(shadowColor, gl_Color, visibility)
// note: mix(ambient, ambient + diffuse, visibility) is ambient + visibility * diffuse: the lab's formula, with a 4-tap PCF half a texel wide on our 1024 map and no bias (front-face culling keeps acne away here, as pass_no_bias)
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

// the inverse of the size of the shadow map
const float shadowScale = 1.0 / 2048.0;

void main(void) {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    // the color in shadow
    vec4 shadowColor = vec4(ambient, 1.0);
    vec4 glColor = vec4(ambient + diffuse, 1.0);
    vec3 stp = vec3(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth);

    vec3 c0 = stp + vec3(-shadowScale, -shadowScale, 0.0);
    vec3 c1 = stp + vec3(-shadowScale, shadowScale, 0.0);
    vec3 c2 = stp + vec3(shadowScale, -shadowScale, 0.0);
    vec3 c3 = stp + vec3(shadowScale, shadowScale, 0.0);
    fragColor = mix(shadowColor, glColor, 0.25 *
        (step(c0.p, texture(shadowMap, c0.st).x) +
        step(c1.p, texture(shadowMap, c1.st).x) +
        step(c2.p, texture(shadowMap, c2.st).x) +
        step(c3.p, texture(shadowMap, c3.st).x)));
}
