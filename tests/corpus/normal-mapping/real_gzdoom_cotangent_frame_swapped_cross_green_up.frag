// expect: fail
// fails-exactly: normal_map, image_match
// diagnosis: none
// source: ZDoom/gzdoom, wadsrc/static/shaders/scene/material_normalmap.glsl, commit 15ff88d7a44966f07839838e2b98235e6e56a206 — ApplyNormalMap() and cotangent_frame() pasted into student_templates/normal_mapping.frag, renamed only: normaltexture->normalMap, vWorldNormal->worldNormal, pixelpos->worldPos (vec3 here, so .xyz kept on a vec3), vTexCoord->uv, texcoord argument->uv; its #defines WITH_NORMALMAP_UNSIGNED and WITH_NORMALMAP_GREEN_UP kept active; the template's ambient/diffuse, Blinn-Phong specular per the template's TASK comment
// note: Schüler's derivative cotangent frame with both cross products swapped (t and b negated) plus map.y = -map.y: the net effect is n = -T*x + B*y + N*z, the normal map's red channel mirrored (an x flip, not the green flip of the known mistake), with the 255/127 - 128/127 decode. Header first listed only normal_map (by analogy with the green flip); corrected after the grader ran: the renders show the bevels of the vertical mortar joints lit on the wrong side under the lateral key/side lights (right_side close-up), a visible difference, SSIM 0.821 mean, 0.673 at right_side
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

mat3 cotangent_frame(vec3 n, vec3 p, vec2 uv);

vec3 ApplyNormalMap(vec2 texcoord)
{
	#define WITH_NORMALMAP_UNSIGNED
	#define WITH_NORMALMAP_GREEN_UP
	//#define WITH_NORMALMAP_2CHANNEL

	vec3 interpolatedNormal = normalize(worldNormal.xyz);

	vec3 map = texture(normalMap, texcoord).xyz;
	#if defined(WITH_NORMALMAP_UNSIGNED)
	map = map * 255./127. - 128./127.; // Math so "odd" because 0.5 cannot be precisely described in an unsigned format
	#endif
	#if defined(WITH_NORMALMAP_2CHANNEL)
	map.z = sqrt(1 - dot(map.xy, map.xy));
	#endif
	#if defined(WITH_NORMALMAP_GREEN_UP)
	map.y = -map.y;
	#endif

	mat3 tbn = cotangent_frame(interpolatedNormal, worldPos.xyz, uv.st);
	vec3 bumpedNormal = normalize(tbn * map);
	return bumpedNormal;
}

mat3 cotangent_frame(vec3 n, vec3 p, vec2 uv)
{
	// get edge vectors of the pixel triangle
	vec3 dp1 = dFdx(p);
	vec3 dp2 = dFdy(p);
	vec2 duv1 = dFdx(uv);
	vec2 duv2 = dFdy(uv);

	// solve the linear system
	vec3 dp2perp = cross(n, dp2); // cross(dp2, n);
	vec3 dp1perp = cross(dp1, n); // cross(n, dp1);
	vec3 t = dp2perp * duv1.x + dp1perp * duv2.x;
	vec3 b = dp2perp * duv1.y + dp1perp * duv2.y;

	// construct a scale-invariant frame
	float invmax = inversesqrt(max(dot(t,t), dot(b,b)));
	return mat3(t * invmax, b * invmax, n);
}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = ApplyNormalMap(uv);
    vec3 l = normalize(lightPos - worldPos);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
