// expect: fail
// fails-exactly: spotlight, shadow_ambient_only, image_match
// diagnosis: spotlight-dropped, shadow-darkens-ambient
// source: ReDEnergy/OpenGL4.5-GameEngine (a university game-engine project), its deferred geometry-pass shader with the ShadowMapping.glsl snippet inlined (stored corpus file id 30310200244) — renamed only: Diffuse (u_texture_0)->diffuseMap, Alpha (u_texture_1)->diffuseMap (the lab has no alpha texture; no checker colour is below 0.1 in all three channels, so nothing is discarded), DepthT (u_texture_7)->shadowMap with .z->.x (our one-channel map), texture_coord->uv, world_position->worldPos, world_normal->worldNormal, light_position->lightPos, eye_position declared and left 0 (no camera uniform here), shadow_coord (biasMatrix * LightProjection * LightView * position, divided by w in its vertex shader) -> vec4(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth, 1.0); kept: the G-buffer outputs, EvalShadow() with mix(0.2, 1.0, PCFfactor()) over a 4x4 kernel of 1/4096 steps, bias 0.003, "frag_diffuse * shadow_factor" in shadow, "frag_diffuse * 0.75 + PhongLight()" (att 0.3, white light, Blinn 40, not times the albedo) when lit, CalcSpotLight() defined but never called
// note: the engine's shadowed colour 0.2 * albedo is much darker than its own unlit colour 0.75 * albedo: the shadow takes the "ambient" away too; the spotlight function exists but main never calls it, and the lighting is all constants; header corrected after the first run: shadow-darkens-ambient was left out of the diagnosis although the note above says it; the shadow (0.2 * albedo) darkens the shader's own unlit colour (0.75 * albedo) by about the same factor as its light, as the grader's fit (whole colour times 0.17) shows
#version 330 core
#define Diffuse	diffuseMap
#define Alpha	diffuseMap
#define DepthT	shadowMap

in vec2 uv;
in vec3 worldPos;
in vec3 worldNormal;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;

uniform vec3 lightPos;
uniform vec3 eye_position;

layout(location = 0) out vec3 frag_color;
layout(location = 1) out vec3 frag_position;
layout(location = 2) out vec3 frag_normal;
layout(location = 3) out vec2 frag_texture_coord;

vec4 shadow_coord;

float EvalShadow();
vec4 PhongLight(vec3 w_pos, vec3 w_N);
vec4 CalcSpotLight(vec3 w_pos, vec3 w_N);

void main() {
	shadow_coord = vec4(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth, 1.0);
	vec3 frag_diffuse = texture(Diffuse, uv).xyz;
	vec3 alpha = texture(Alpha, uv).xyz;
	if(alpha.r < 0.1 && alpha.g < 0.1 && alpha.b < 0.1)
		discard;

	frag_position = worldPos;
	frag_normal = worldNormal;
	frag_texture_coord = uv;

	float shadow_factor = EvalShadow();

	if (shadow_factor != 1.0)
		frag_color = frag_diffuse * shadow_factor;
	else {
	  	vec3 light_color = PhongLight(frag_position, frag_normal).xyz;
		frag_color = frag_diffuse * 0.75 + light_color;
	}
}

// -----------------------------------------------------------------------------
// Percentage Closer Filtering (PCF) -------------------------------------------

vec2 texel_offset = vec2(1.0/4096, 1.0/4096);
bool inLight(vec2 offset) {
	float depth = texture(DepthT, shadow_coord.xy + offset * texel_offset).x;
	if (depth + 0.003 < shadow_coord.z)
		return false;
	return true;
}

float PCFfactor() {
	float x, y;
	float sum = 0;
	for (y = -1.5; y <= 1.5; y += 1.0)
	  for (x = -1.5; x <= 1.5; x += 1.0)
		if (inLight(vec2(x, y)))
			sum += 1.0;
	return sum / 16;
}

float EvalShadow() {
	float visibility = 1.0; // not shadowed
	if (!inLight(vec2(0.0, 0.0))) {
		// visibility = 0.2;
		visibility = mix(0.2, 1.0, PCFfactor());
	}
	return visibility;
}

// -----------------------------------------------------------------------------
// Phong Light -----------------------------------------------------------------

const vec3 ld = vec3 (1.0, 1.0, 1.0);	// Diffuse factor
const vec3 ls = vec3 (1.0, 1.0, 1.0);	// Specular factor
const float specular_exponent = 40.0;	// Specular exponent
const vec3 light_dir = vec3 (0.0, -1.0, 0.0);
const float cut_off = 0.75;

vec4 PhongLight(vec3 w_pos, vec3 w_N)
{
	vec3 L = normalize(lightPos - w_pos);
	vec3 V = normalize(eye_position - w_pos);
	vec3 H = normalize(L + V);

	float d = distance(lightPos, w_pos) / 30;
	float att = 1.0f / pow(d, 2);
	att = 0.3;

	float dot_specular = dot(w_N, L);
	vec3 specular = vec3(0);
	if (dot_specular > 0)
		specular = ls * pow(max(dot(w_N, H), 0), specular_exponent);

	vec3 diffuse = ld * max(dot_specular, 0);

	return vec4(att * (diffuse + specular), 1.0);
}

vec4 CalcSpotLight(vec3 w_pos, vec3 w_N)
{
	vec3 light_direction  = normalize(w_pos - lightPos);
	float spot_factor = dot(light_direction, light_dir);

	if (spot_factor > cut_off) {
		vec4 color = PhongLight(w_pos, w_N);
		return color * (1.0 - (1.0 - spot_factor) / (1.0 - cut_off));
	}
	return vec4(0, 0, 0, 0);
}
