// expect: fail
// fails-exactly: base_lighting, specular, image_match
// diagnosis: shininess-ignored, specular-without-kspecular
// source: LearnOpenGL, src/5.advanced_lighting/4.normal_mapping/4.normal_mapping.fs (github.com/JoeyDeVries/LearnOpenGL) — the whole fragment shader, renamed only: fs_in.TexCoords->uv, TangentLightPos-TangentFragPos->lightDirTS, TangentViewPos-TangentFragPos->viewDirTS; its literals kept (ambient 0.1, diffuse weight 1, specular vec3(0.2), exponent 32, no light colour)
// note: the most pasted normal-mapping shader: tangent-space Blinn-Phong done right, but every coefficient is a literal, so kAmbient/kDiffuse/kSpecular/shininess/lightColor are ignored; the normal map itself is correct
#version 330 core
out vec4 FragColor;

in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;

uniform vec3 lightPos;
uniform vec3 eyePos;

void main()
{
     // obtain normal from normal map in range [0,1]
    vec3 normal = texture(normalMap, uv).rgb;
    // transform normal vector to range [-1,1]
    normal = normalize(normal * 2.0 - 1.0);  // this normal is in tangent space

    // get diffuse color
    vec3 color = texture(diffuseMap, uv).rgb;
    // ambient
    vec3 ambient = 0.1 * color;
    // diffuse
    vec3 lightDir = normalize(lightDirTS);
    float diff = max(dot(lightDir, normal), 0.0);
    vec3 diffuse = diff * color;
    // specular
    vec3 viewDir = normalize(viewDirTS);
    vec3 reflectDir = reflect(-lightDir, normal);
    vec3 halfwayDir = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfwayDir), 0.0), 32.0);

    vec3 specular = vec3(0.2) * spec;
    FragColor = vec4(ambient + diffuse + specular, 1.0f);
}
