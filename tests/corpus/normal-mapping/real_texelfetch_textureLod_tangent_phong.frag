// expect: pass
// fails-exactly:
// diagnosis: none
// source: the integer-texel lookup idiom of G-Truc's OpenGL samples, data/330/multisample-near.frag (github.com/Groovounet/ogl-samples: "ivec2 Texcoord = ivec2(textureSize(Diffuse) * Vert.Texcoord); Color = texelFetch(Diffuse, Texcoord, 0);"), used for the normal map with Diffuse->normalMap, Vert.Texcoord->uv (textureSize(normalMap, 0) for a sampler2D), and textureLod(diffuseMap, uv, 0.0) for the colour, in the tangent-space Phong solution of reference_shaders/normal_mapping_phong.frag
// note: texelFetch / textureLod(.., 0) lookups: no filtering and no mip levels (the grader reads the textures from the level the views need, so textureLod(.., 0) reads what texture() reads, and texelFetch is accepted as the unfiltered reading), otherwise a correct tangent-space Phong solution; the handout does not ask for filtering
#version 330 core

in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main() {
    // integer UV coordinates, as for fetching a multisampled texture
    ivec2 Texcoord = ivec2(vec2(textureSize(normalMap, 0)) * uv);
    vec3 albedo = textureLod(diffuseMap, uv, 0.0).rgb;
    vec3 n = normalize(texelFetch(normalMap, Texcoord, 0).rgb * 2.0 - 1.0);
    vec3 l = normalize(lightDirTS);
    vec3 v = normalize(viewDirTS);
    vec3 r = reflect(-l, n);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(r, v), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
