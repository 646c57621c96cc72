// expect: fail
// fails-exactly: base_lighting, specular
// diagnosis: shininess-ignored, specular-without-kspecular
// source: Sascha Willems, Vulkan examples, data/shaders/glsl/scenerendering/scene.frag (github.com/SaschaWillems/Vulkan, commit 6771c52) — whole shader, renamed only: inNormal->worldNormal, inTangent.xyz->worldTangent, inTangent.w (handedness, +1 for this cube)->1.0, inUV->uv, inLightVec->lightPos - worldPos, inViewVec->eyePos - worldPos, samplerColorMap->diffuseMap, samplerNormalMap->normalMap, inColor (glTF vertex colour, white)->vec3(1.0); the ALPHA_MASK branch dropped; kept: max(dot(N, L), 0.15) as the "ambient", Phong pow(.., 16.0) * vec3(0.75)
// note: world-space TBN in the fragment shader with B = cross(N, T) (correct), literal constants: the ambient is a floor under n.l instead of a term of its own, kAmbient/kDiffuse/kSpecular/shininess/lightColor all ignored; numerically close to our defaults, so the picture is nearly right
#version 330 core

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;

in vec3 worldNormal;
in vec2 uv;
in vec3 worldPos;
in vec3 worldTangent;

uniform vec3 lightPos;
uniform vec3 eyePos;

out vec4 outFragColor;

void main()
{
	vec3 inColor = vec3(1.0);
	vec3 inLightVec = lightPos - worldPos;
	vec3 inViewVec = eyePos - worldPos;
	vec4 color = texture(diffuseMap, uv) * vec4(inColor, 1.0);

	vec3 N = normalize(worldNormal);
	vec3 T = normalize(worldTangent.xyz);
	vec3 B = cross(worldNormal, worldTangent.xyz) * 1.0;
	mat3 TBN = mat3(T, B, N);
	N = TBN * normalize(texture(normalMap, uv).xyz * 2.0 - vec3(1.0));

	vec3 L = normalize(inLightVec);
	vec3 V = normalize(inViewVec);
	vec3 R = reflect(-L, N);
	vec3 diffuse = max(dot(N, L), 0.15) * inColor;
	vec3 specular = pow(max(dot(R, V), 0.0), 16.0) * vec3(0.75);
	outFragColor = vec4(diffuse * color.rgb + specular, color.a);
}
