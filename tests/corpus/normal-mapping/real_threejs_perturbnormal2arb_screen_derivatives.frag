// expect: pass
// fails-exactly:
// diagnosis: none
// source: three.js ShaderChunk normalmap_pars_fragment (r6x/r7x era, "Per-Pixel Tangent Space Normal Mapping", hacksoflife), stored file id 13976788 — its perturbNormal2Arb() helper pasted into student_templates/normal_mapping.frag, renamed only: vUv->uv, eye_pos argument -vViewPosition->worldPos (world instead of view space, the surface normal being world-space here), surf_norm->normalize(worldNormal), normalScale->vec2(1.0) (three.js's default); texture2D kept; the template's ambient/diffuse, Blinn-Phong specular per the template's TASK comment
// note: tangent frame rebuilt from screen-space derivatives (dFdx/dFdy of position and uv), the interpolated worldTangent/worldBitangent unused; this old version has no sign(det) fix for mirrored uv, which this cube does not have, so it must pass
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

// Per-Pixel Tangent Space Normal Mapping
// http://hacksoflife.blogspot.ch/2009/11/per-pixel-tangent-space-normal-mapping.html

vec3 perturbNormal2Arb( vec3 eye_pos, vec3 surf_norm ) {

	vec3 q0 = dFdx( eye_pos.xyz );
	vec3 q1 = dFdy( eye_pos.xyz );
	vec2 st0 = dFdx( uv.st );
	vec2 st1 = dFdy( uv.st );

	vec3 S = normalize(  q0 * st1.t - q1 * st0.t );
	vec3 T = normalize( -q0 * st1.s + q1 * st0.s );
	vec3 N = normalize( surf_norm );

	vec3 mapN = texture2D( normalMap, uv ).xyz * 2.0 - 1.0;
	mapN.xy = vec2(1.0) * mapN.xy;
	mat3 tsn = mat3( S, T, N );
	return normalize( tsn * mapN );

}

void main() {
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = perturbNormal2Arb( worldPos, normalize(worldNormal) );
    vec3 l = normalize(lightPos - worldPos);

    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    vec3 v = normalize(eyePos - worldPos);
    vec3 h = normalize(l + v);
    vec3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    fragColor = vec4(ambient + diffuse + specular, 1.0);
}
