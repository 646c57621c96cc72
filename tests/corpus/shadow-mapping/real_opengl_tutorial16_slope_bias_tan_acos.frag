// expect: pass
// fails-exactly:
// diagnosis: none
// note: opengl-tutorial.org tutorial 16's slope-scaled bias, bias = clamp(0.005*tan(acos(cosTheta)), 0, 0.01), with the lab's depth; 0 where the surface faces the light, 0.01 at grazing angles (within the lab's range; front faces are culled in the depth pass, so a small bias is enough)
// source: opengl-tutorial.org Tutorial 16 "Shadow mapping", section "Shadow acne": "float bias = 0.005*tan(acos(cosTheta)); bias = clamp(bias, 0,0.01);" and "if ( texture( shadowMap, ShadowCoord.xy ).z  <  ShadowCoord.z-bias){ visibility = 0.5; }"; renamed cosTheta -> clamp(dot(n,l),0,1), ShadowCoord.xy -> lightClipPos.xy/lightClipPos.w*0.5+0.5, ShadowCoord.z -> viewPosLight.z/xMaxDepth, .z of the map -> .x; visibility 0.5 -> the lab's ambient-only (0.0 on the direct light)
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

    float cosTheta = clamp(dot(n, l), 0.0, 1.0);
    float bias = 0.005*tan(acos(cosTheta));
    bias = clamp(bias, 0,0.01);

    vec2 shadowUV = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
    float visibility = 1.0;
    if ( texture( shadowMap, shadowUV ).x  <  viewPosLight.z / xMaxDepth - bias){
        visibility = 0.0;
    }

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * cosTheta * spot * albedo * lightColor;
    fragColor = vec4(ambient + visibility * diffuse, 1.0);
}
