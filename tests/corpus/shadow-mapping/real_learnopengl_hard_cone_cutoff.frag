// expect: fail
// fails-exactly: spotlight, image_match
// diagnosis: none
// note: the cone rewritten with LearnOpenGL's first spotlight: "if (theta > cutOff) full light else ambient only", cutOff = spotCosOuter. Full light out to the outer angle with a hard edge, no smooth falloff between spotCosInner and spotCosOuter; the shadow test is the lab's and right. image_match may go either way (the 26-34 degree ring is brighter). image_match was added to the header after the first run: the hard edge of the cone is plain in the pictures (SSIM 0.83)
// source: LearnOpenGL src/2.lighting/5.3.light_casters_spot/5.3.light_casters.fs ("float theta = dot(lightDir, normalize(-light.direction)); if(theta > light.cutOff) { ...lighting... } else { color = vec4(light.ambient * texture(material.diffuse, TexCoords).rgb, 1.0); }"), also RyperHUN/RyperEngine 01_Shadows/simpleShader.frag; renamed lightDir (surface->light) -> l, light.direction -> lightDir, light.cutOff -> spotCosOuter, light.ambient * diffuse -> kAmbient * albedo
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3 lightPos;
uniform vec3 lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 fragColor;

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    vec3 ambient = kAmbient * albedo;

    float theta = dot(l, normalize(-lightDir));
    if (theta > spotCosOuter) {
        vec2 st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5;
        float stored = texture(shadowMap, st).x;
        if (stored >= viewPosLight.z / xMaxDepth - 0.01) {
            vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
            fragColor = vec4(ambient + diffuse, 1.0);
        } else {
            fragColor = vec4(ambient, 1.0);
        }
    } else {
        fragColor = vec4(ambient, 1.0);
    }
}
