// expect: fail
// fails-exactly: spotlight, shadow_ambient_only, image_match
// diagnosis: spotlight-dropped, shadow-darkens-ambient
// source: Sascha Willems, Vulkan examples, shaders/glsl/shadowmapping/scene.frag + the biasMat of scene.vert (github.com/SaschaWillems/Vulkan) — renamed only: inNormal->worldNormal, inLightVec->lightPos - worldPos, inViewVec->-worldPos (its -pos.xyz), inColor (the model's vertex colour)->the diffuseMap colour, inShadowCoord->biasMat * lightClipPos with its z replaced by the lab's depth (viewPosLight.z / xMaxDepth, times w so that the divide by w gives it); its textureProj() helper renamed shadowProj() (GLSL 3.30 does not let a shader overload a built-in); the enablePCF specialization constant set to 1; kept: #define ambient 0.1, shadow = ambient, 3x3 filterPCF with textureSize and scale 1.5, no bias, diffuse = max(dot(N, L), ambient) * color, output diffuse * shadow
// note: PCF through a bias matrix and a helper, but the shadow factor 0.1 multiplies the whole colour (ambient floor included), and there is no cone, no kAmbient/kDiffuse/lightColor
#version 330 core

uniform sampler2D shadowMap;
uniform sampler2D diffuseMap;
uniform vec3 lightPos;
uniform float xMaxDepth;

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

const int enablePCF = 1;

out vec4 outFragColor;

#define ambient 0.1

const mat4 biasMat = mat4(
	0.5, 0.0, 0.0, 0.0,
	0.0, 0.5, 0.0, 0.0,
	0.0, 0.0, 1.0, 0.0,
	0.5, 0.5, 0.0, 1.0 );

float shadowProj(vec4 shadowCoord, vec2 off)
{
	float shadow = 1.0;
	if ( shadowCoord.z > -1.0 && shadowCoord.z < 1.0 )
	{
		float dist = texture( shadowMap, shadowCoord.st + off ).r;
		if ( shadowCoord.w > 0.0 && dist < shadowCoord.z )
		{
			shadow = ambient;
		}
	}
	return shadow;
}

float filterPCF(vec4 sc)
{
	ivec2 texDim = textureSize(shadowMap, 0);
	float scale = 1.5;
	float dx = scale * 1.0 / float(texDim.x);
	float dy = scale * 1.0 / float(texDim.y);

	float shadowFactor = 0.0;
	int count = 0;
	int range = 1;

	for (int x = -range; x <= range; x++)
	{
		for (int y = -range; y <= range; y++)
		{
			shadowFactor += shadowProj(sc, vec2(dx*x, dy*y));
			count++;
		}

	}
	return shadowFactor / count;
}

void main()
{
	vec3 inColor = texture(diffuseMap, uv).rgb;
	vec3 inLightVec = lightPos - worldPos;
	vec3 inViewVec = -worldPos;
	vec4 inShadowCoord = biasMat * lightClipPos;
	inShadowCoord.z = viewPosLight.z / xMaxDepth * lightClipPos.w;

	float shadow = (enablePCF == 1) ? filterPCF(inShadowCoord / inShadowCoord.w) : shadowProj(inShadowCoord / inShadowCoord.w, vec2(0.0));

	vec3 N = normalize(worldNormal);
	vec3 L = normalize(inLightVec);
	vec3 V = normalize(inViewVec);
	vec3 R = normalize(-reflect(L, N));
	vec3 diffuse = max(dot(N, L), ambient) * inColor;

	outFragColor = vec4(diffuse * shadow, 1.0);

}
