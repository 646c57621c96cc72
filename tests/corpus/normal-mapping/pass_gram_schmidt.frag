// expect: pass
// note: re-orthogonalizes T against N (Gram-Schmidt) and rebuilds B = cross(N, T), Blinn-Phong in world space
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightPos;
uniform vec3 eyePos;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main()
{
    vec3 N = normalize(worldNormal);
    vec3 T = normalize(worldTangent);
    // Gram-Schmidt: the interpolated T is not exactly perpendicular to N any more
    T = normalize(T - dot(T, N) * N);
    vec3 B = cross(N, T);           // T x B = N  =>  B = N x T
    mat3 TBN = mat3(T, B, N);

    vec3 bump = texture(normalMap, uv).rgb;
    bump = bump * 2.0 - 1.0;
    vec3 n = normalize(TBN * bump);

    vec3 L = normalize(lightPos - worldPos);
    vec3 V = normalize(eyePos - worldPos);
    vec3 H = normalize(L + V);

    vec3 tex = texture(diffuseMap, uv).rgb;
    vec3 amb  = kAmbient * tex;
    vec3 dif  = kDiffuse * max(0.0, dot(n, L)) * tex * lightColor;
    vec3 spec = kSpecular * pow(max(0.0, dot(n, H)), shininess) * lightColor;

    fragColor = vec4(amb + dif + spec, 1.0);
}
