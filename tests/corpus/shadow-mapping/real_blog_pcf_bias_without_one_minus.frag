// expect: fail
// fails-exactly: shadow_placement
// diagnosis: none
// source: a LearnOpenGL-derived shader with Chinese comments in a public GitHub repository (stored corpus file id 17430552223) — its PCF() function pasted into student_templates/shadow_mapping.frag, renamed only: DepthMap->shadowMap, normalWS->worldNormal, lightDirection->lightDir (the same meaning: the direction the light travels), fragPosLightSpace->lightClipPos; coord.z (its depth) -> viewPosLight.z / xMaxDepth; its "visibility = 1.0 - PCF(shadowCoord)" applied to the template's diffuse (its own main only displays the visibility); kept: bias = max(0.05 * (-dot(normalWS, lightDirection)), 0.005) (the "1.0 -" of LearnOpenGL's slope bias lost), 3x3 PCF
// note: a real slip that makes the bias largest (0.05) on surfaces facing the light, up to 0.034 on the floor under the high light: outside the lab's 0.005-0.02, and it lifts the shadow off the floor at the letters' feet (seen from close by, the contact pose); it must fail shadow_placement with the bias named (issue 10 item 11)
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;    // not normalized
in vec2 uv;
in vec4 lightClipPos;   // light clip space (divide by w)
in vec4 viewPosLight;   // light view space, z = distance in front of the light

uniform sampler2D diffuseMap;  // surface colour of the object drawn
uniform sampler2D shadowMap;   // x = viewPosLight.z / xMaxDepth of the surface nearest the light
uniform float xMaxDepth;
uniform vec3  lightPos;        // spotlight position, world space
uniform vec3  lightDir;        // spotlight axis, world space, normalized
uniform float spotCosOuter;    // cos of the cone's half angle: no light outside
uniform float spotCosInner;    // full light inside
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 fragColor;

float PCF(vec4 fragPosLightSpace) {
    float bias = max(0.05 * ( -dot(worldNormal, lightDir)), 0.005);    // 执行透视除法

    vec3 coord = fragPosLightSpace.xyz / fragPosLightSpace.w;
    // 变换到[0,1]的范围
    coord = coord * 0.5 + 0.5;
    // if (coord.z > 1.0) return 0.0;
    float currentDepth = viewPosLight.z / xMaxDepth;

    float shadow = 0.0;
    vec2 texelSize = 1.0 / textureSize(shadowMap, 0);
    for(int x = -1; x <= 1; ++x)
    {
        for(int y = -1; y <= 1; ++y)
        {
            float pcfDepth = texture(shadowMap, coord.xy + vec2(x, y) * texelSize).r;
            shadow += currentDepth - bias > pcfDepth ? 1.0 : 0.0;
        }
    }

    shadow /= 9.0;
    return shadow;
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    float visibility = 1.0 - PCF(lightClipPos);
    fragColor = vec4(ambient + visibility * diffuse, 1.0);
}
