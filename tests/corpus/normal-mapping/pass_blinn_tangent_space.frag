// expect: pass
// note: lighting done in tangent space with the vertex shader's lightDirTS/viewDirTS (the cheaper way the lab mentions); layout-qualified output FragColor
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

layout(location = 0) out vec4 FragColor;

void main()
{
    // everything here is in tangent space, so the normal map value can be used directly
    vec3 N = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);
    vec3 L = normalize(lightDirTS);
    vec3 V = normalize(viewDirTS);
    vec3 H = normalize(L + V);

    vec3 color = texture(diffuseMap, uv).rgb;

    float diff = max(dot(N, L), 0.0);
    float spec = pow(max(dot(N, H), 0.0), shininess);

    vec3 result = kAmbient * color
                + kDiffuse * diff * color * lightColor
                + kSpecular * spec * lightColor;
    FragColor = vec4(result, 1.0);
}
