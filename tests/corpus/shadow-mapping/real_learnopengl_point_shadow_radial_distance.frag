// expect: fail
// fails-exactly: no_acne, shadow_placement, image_match
// diagnosis: none
// note: the point-light (cube-map) idiom on the lab's 2D map: the fragment's depth is its radial distance length(worldPos - lightPos) while the map stores the planar viewPosLight.z. Radial >= planar, by a factor 1/cos(angle off the axis) (up to 1.21 at the cone's edge: more than a unit at 7 units away), so every lit surface off the axis shadows itself; only a disc around the axis stays lit
// source: LearnOpenGL Advanced-Lighting/Shadows/Point-Shadows ShadowCalculation(): "vec3 fragToLight = fragPos - lightPos; float closestDepth = texture(depthMap, fragToLight).r; closestDepth *= far_plane; float currentDepth = length(fragToLight); float bias = 0.05; float shadow = currentDepth -  bias > closestDepth ? 1.0 : 0.0;" with the cube-map lookup replaced by the lab's 2D lookup; renamed fragPos -> worldPos, depthMap -> shadowMap (at lightClipPos.xy/w*0.5+0.5), far_plane -> xMaxDepth; lighting: the template's, (1 - shadow) on the diffuse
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

float ShadowCalculation(vec3 fragPos)
{
    vec3 fragToLight = fragPos - lightPos;
    float closestDepth = texture(shadowMap, lightClipPos.xy / lightClipPos.w * 0.5 + 0.5).r;
    closestDepth *= xMaxDepth;
    float currentDepth = length(fragToLight);
    float bias = 0.05;
    float shadow = currentDepth -  bias > closestDepth ? 1.0 : 0.0;
    return shadow;
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    float shadow = ShadowCalculation(worldPos);
    fragColor = vec4(ambient + (1.0 - shadow) * diffuse, 1.0);
}
