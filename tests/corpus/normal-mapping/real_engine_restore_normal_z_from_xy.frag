// expect: pass
// fails-exactly:
// diagnosis: none
// note: two-channel (BC5-style) decode: x and y from c*2-1, z rebuilt as sqrt(1 - saturate(dot(xy, xy))); world TBN, Blinn-Phong. Correct for a map of unit normals with z > 0 (ours)
// source: restoreNormalMap() of a public engine's GLSL (found with the code search; same idiom as PlayCanvas normalXY.js unpackNormal and Unity's Normal Reconstruct Z node), pasted into the SPEC template; renamed nothing in the helper, only a saturate() helper added since GLSL lacks it; the texture read renamed to normalMap/uv
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3  lightPos;
uniform vec3  eyePos;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

float saturate(float x) { return clamp(x, 0.0, 1.0); }

vec3 restoreNormalMap(vec4 n)
{
	n.xy = n.xy * 2 - 1;
	n.z = sqrt(1 - saturate(dot(n.xy, n.xy)));
	return n.xyz;
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 n = normalize(TBN * restoreNormalMap(texture(normalMap, uv)));
    vec3 l = normalize(lightPos - worldPos);
    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
