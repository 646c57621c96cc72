// expect: fail
// known: several deviations at once: reflect-sign, shininess-ignored and green-channel-flipped (from the diffuse term alone) are named, ambient-missing is not (at most three mistakes are named); the failed checks are the expected ones
// fails-exactly: base_lighting, normal_map, specular, image_match
// diagnosis: ambient-missing, green-channel-flipped, reflect-sign, shininess-ignored
// source: 3Dlabs GLSL demo by Randi Rost (OpenGL Shading Language "Orange Book" companion), bumpmap.frag as shipped in Apple's GLSLShowpiece (github.com/HelmutJ/CocoaSampleCode, GLSLShowpiece/Exhibits/Bumpmap/Bumpmap.frag) — renamed only: lightDir->normalize(lightDirTS), viewDir->normalize(viewDirTS) (its varyings are normalized per vertex), NormalMap->normalMap, gl_TexCoord[0]->uv, BaseColor->the diffuseMap colour, DiffuseFactor->kDiffuse, SpecularFactor->kSpecular; kept: norm.y = -norm.y, the hand-written reflection r = l - 2(l.n)n, exponent 6.0, min(spec, 1), no ambient, no light colour
// note: textbook shader whose conventions clash with ours: its binormal points the other way (green negated), and its view vector ran from the eye to the surface, so with our surface-to-eye viewDirTS its reflect(l, n) becomes the reflect-sign mistake; no ambient term at all
#version 330 core

in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform float kDiffuse;
uniform float kSpecular;

void main (void)
{
    vec3 BaseColor = texture(diffuseMap, uv).rgb;
    vec3 lightDir = normalize(lightDirTS);  // interpolated surface local coordinate light direction
    vec3 viewDir = normalize(viewDirTS);    // interpolated surface local coordinate view direction

    vec3 norm;
    vec3 r;
    vec3 color;
    float intensity;
    float spec;
    float d;

    // Fetch normal from normal map
    norm = vec3(texture2D(normalMap, vec2(uv)));
    norm = (norm - 0.5) * 2.0;
    norm.y = -norm.y;
    intensity = max(dot(lightDir, norm), 0.0) * kDiffuse;

    // Compute specular reflection component
    d = 2.0 * dot(lightDir, norm);
    r = d * norm;
    r = lightDir - r;
    spec = pow(max(dot(r, viewDir), 0.0) , 6.0) * kSpecular;
    intensity += min(spec, 1.0);

     // Compute color value
    color = clamp(BaseColor * intensity, 0.0, 1.0);

    // Write out final fragment color
    gl_FragColor = vec4(color, 1.0);
}
