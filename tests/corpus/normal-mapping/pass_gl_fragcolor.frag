// expect: pass
// note: no output declared, writes the deprecated gl_FragColor (SPEC §2 accepts it; Mesa compiles it under 330 core); Blinn in tangent space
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

void main()
{
    vec3 n = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);
    vec3 l = normalize(lightDirTS);
    vec3 h = normalize(normalize(lightDirTS) + normalize(viewDirTS));
    vec4 albedo = texture(diffuseMap, uv);

    vec3 ambient = kAmbient * albedo.rgb;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo.rgb * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    gl_FragColor = vec4(ambient + diffuse + specular, 1.0);
}
