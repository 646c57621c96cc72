// expect: fail
// known: tbn-transposed is named where the code negates the decoded normal, -(c * 2 - 1), with TBN * n (a transposed frame would be exact on +z, whose face is dark here under the key light); specular-without-kspecular is not named: specular is not measured because normal_map failed
// fails-exactly: base_lighting, normal_map, image_match
// diagnosis: specular-without-kspecular
// source: a LearnOpenGL-derived model shader found by the code search (stored file id 10711979990; the index names no repository), whole shader, renamed only: fs_in.FragPos->worldPos, fs_in.TexCoords->uv, fs_in.TBN->mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal)) (the LearnOpenGL vertex shader's normalized T, B, N), material.texture_diffuse1->diffuseMap, material.texture_normal1->normalMap, material.texture_specular1->diffuseMap (no specular map here), material.ambient->kAmbient, material.shininess->shininess, light.position->lightPos, light.color->lightColor, cameraPos->eyePos, FragColor->fragColor; light.constant/linear/quadratic->1.0/0.09/0.032 (LearnOpenGL Light-casters values; the lab has no attenuation uniforms); the Material/Light structs dropped
// note: the author's own "why is it inverted??" line, normal = -(c * 2 - 1), turns every normal inward (faces toward the light go dark, faces away get the diffuse); also 1/(1 + 0.09d + 0.032d^2) on all terms including ambient, no kDiffuse, no kSpecular, the highlight times the diffuse texture
#version 330 core

in vec3 worldPos;       // fragment position, world space
in vec3 worldNormal;    // interpolated vertex normal, world space (not normalized)
in vec3 worldTangent;   // T: direction of increasing u, world space
in vec3 worldBitangent; // B: direction of increasing v, world space (T x B = N)
in vec2 uv;

uniform sampler2D diffuseMap; // surface colour
uniform sampler2D normalMap;  // tangent-space normals, c * 2 - 1, green = +B
uniform vec3  lightPos;       // point light, world space
uniform vec3  eyePos;         // camera, world space
uniform vec3  lightColor;
uniform float kAmbient;
uniform float shininess;      // the exponent m

out vec4 fragColor;

void main()
{
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    // normal mapping
    vec3 normal = texture(normalMap, uv).rgb;
    normal = -(normal * 2.0 - 1.0);             // in tangent space, why is it inverted??
    //normal = vec3(0.0, 0.0, 1.0);
    normal = normalize(TBN * normal);     // in world space

    // diffuse
    vec3 lightDir = normalize(lightPos - worldPos);
    float diff = max(dot(normal, lightDir), 0.0);

    // specular
    vec3 viewDir = normalize(eyePos - worldPos);
    vec3 halfwayDir = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfwayDir), 0.0), shininess);

    // attenuation
    float distance    = length(lightPos - worldPos);
    float attenuation = 1.0 / (1.0 + 0.09 * distance + 0.032 * (distance * distance));    
    
    vec3 ambient  = kAmbient * lightColor  * vec3(texture(diffuseMap, uv));
    vec3 diffuse  = diff * lightColor * vec3(texture(diffuseMap, uv));
    vec3 specular = spec * lightColor * vec3(texture(diffuseMap, uv));
    fragColor = vec4(attenuation * (ambient + diffuse + specular), 1.0);
    //FragColor = vec4(normal / 2.0 +0.5, 1.0);
}
