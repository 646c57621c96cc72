// expect: fail
// known: normal_map passes narrowly (0.289 against 0.3) although the frame built from dFdx(p).xy in place of the uv's derivative loses the relief along u on the +-x faces and along v on the top face (flat joints at east_back-right and above_top); base_lighting (a half-Lambert law) and specular (a highlight where the surface faces away) fail in its place
// fails-exactly: normal_map, image_match
// diagnosis: none
// source: PauFlorenti/pinatsu, data/utils.glsl, commit 2d2dbc16f535c89296725b3121a8caa91a7f7e6d — cotangent_frame() and perturbNormal() pasted into student_templates/normal_mapping.frag, renamed only: N argument->normalize(worldNormal), WP->worldPos, normal_pixel->texture(normalMap, uv).rgb; the template's ambient/diffuse, Blinn-Phong specular per the template's TASK comment
// note: a derivative cotangent frame with a copy-paste bug, duv1 = dFdx(p).xy instead of dFdx(uv): the frame is right on +z only; on the x faces T = 0 (the u relief is lost), on the top B = 0 (the v relief is lost), on -z T is mirrored; 255/127 - 128/127 decode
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
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;      // the exponent m

out vec4 fragColor;

mat3 cotangent_frame(vec3 N, vec3 p, vec2 uv)
{
    vec3 dp1 = dFdx( p );
    vec3 dp2 = dFdy( p );
    vec2 duv1 = dFdx( p ).xy;
    vec2 duv2 = dFdy( p ).xy;

    vec3 dp2perp = cross( dp2, N );
    vec3 dp1perp = cross( N, dp1 );
    vec3 T = dp2perp * duv1.x + dp1perp * duv2.x;
    vec3 B = dp2perp * duv1.y + dp1perp * duv2.y;

    float invmax = inversesqrt( max(dot(T, T), dot(B, B)));
    return mat3(T * invmax, B * invmax, N);
}

vec3 perturbNormal(vec3 N, vec3 WP, vec2 uv, vec3 normal_pixel)
{
    normal_pixel = normal_pixel * 255./127. - 128./127.;
    mat3 TBN = cotangent_frame(N, WP, uv);
    return normalize(TBN * normal_pixel);
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = perturbNormal(normalize(worldNormal), worldPos, uv, texture(normalMap, uv).rgb);
    vec3 l = normalize(lightPos - worldPos);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
