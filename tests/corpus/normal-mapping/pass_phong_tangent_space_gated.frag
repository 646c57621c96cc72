// expect: pass
// note: Phong in tangent space, specular only where n.l > 0 (gated); output named color, snake_case locals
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

out vec4 color;

void main()
{
    vec3 normal_ts = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);
    vec3 light_ts  = normalize(lightDirTS);
    vec3 view_ts   = normalize(viewDirTS);

    vec3 base_color = texture(diffuseMap, uv).rgb;

    float n_dot_l = dot(normal_ts, light_ts);
    vec3 result = kAmbient * base_color;
    if (n_dot_l > 0.0) {
        result += kDiffuse * n_dot_l * base_color * lightColor;
        vec3 refl = reflect(-light_ts, normal_ts);
        float r_dot_v = max(dot(refl, view_ts), 0.0);
        result += kSpecular * pow(r_dot_v, shininess) * lightColor;
    }
    color = vec4(result, 1.0);
}
