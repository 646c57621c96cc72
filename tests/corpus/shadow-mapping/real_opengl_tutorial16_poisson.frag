// expect: fail
// fails-exactly: spotlight, shadow_ambient_only, image_match
// diagnosis: spotlight-dropped, shadow-half-diffuse
// source: opengl-tutorial.org tutorial 16, tutorial16_shadowmaps/ShadowMapping.fragmentshader (github.com/opengl-tutorials/ogl) — whole shader, renamed only: UV->uv, myTextureSampler->diffuseMap, Normal_cameraspace->worldNormal, LightDirection_cameraspace->lightPos - worldPos, EyeDirection_cameraspace->eyePos - worldPos (eyePos declared by the student; this exercise has no camera uniform, so it stays 0); its sampler2DShadow lookup rewritten as the tutorial page's sampler2D form "if (texture(shadowMap, ShadowCoord.xy + poissonDisk[i]/700.0).z < ShadowCoord.z - bias) visibility -= 0.2;" with the spot-light divide of its commented line (ShadowCoord.xy / ShadowCoord.w), ShadowCoord = the tutorial's biasMatrix * lightClipPos, .z -> .x (our one-channel map) and the depth -> viewPosLight.z / xMaxDepth; kept: 4 Poisson taps /700, bias 0.005, 0.1 ambient, LightColor vec3(1,1,1), LightPower 1.0, 0.3 * pow(cosAlpha, 5) specular, out vec3 color
// note: Poisson-disk sampling as the tutorial teaches it: a fully shadowed point still keeps 0.2 of the diffuse light ("being fully in the shadow will eat up 4*0.2 = 0.8"), and the spotlight cone and the lab's uniforms are gone
#version 330 core

// Interpolated values from the vertex shaders
in vec2 uv;
in vec3 worldPos;
in vec3 worldNormal;
in vec4 lightClipPos;
in vec4 viewPosLight;

// Ouput data
layout(location = 0) out vec3 color;

// Values that stay constant for the whole mesh.
uniform sampler2D diffuseMap;
uniform vec3 lightPos;
uniform vec3 eyePos;
uniform sampler2D shadowMap;
uniform float xMaxDepth;

vec2 poissonDisk[16] = vec2[](
   vec2( -0.94201624, -0.39906216 ),
   vec2( 0.94558609, -0.76890725 ),
   vec2( -0.094184101, -0.92938870 ),
   vec2( 0.34495938, 0.29387760 ),
   vec2( -0.91588581, 0.45771432 ),
   vec2( -0.81544232, -0.87912464 ),
   vec2( -0.38277543, 0.27676845 ),
   vec2( 0.97484398, 0.75648379 ),
   vec2( 0.44323325, -0.97511554 ),
   vec2( 0.53742981, -0.47373420 ),
   vec2( -0.26496911, -0.41893023 ),
   vec2( 0.79197514, 0.19090188 ),
   vec2( -0.24188840, 0.99706507 ),
   vec2( -0.81409955, 0.91437590 ),
   vec2( 0.19984126, 0.78641367 ),
   vec2( 0.14383161, -0.14100790 )
);

void main(){

	// DepthBiasMVP = biasMatrix * depthMVP (tutorial16.cpp)
	mat4 biasMatrix = mat4(
		0.5, 0.0, 0.0, 0.0,
		0.0, 0.5, 0.0, 0.0,
		0.0, 0.0, 0.5, 0.0,
		0.5, 0.5, 0.5, 1.0
	);
	vec4 ShadowCoord = biasMatrix * lightClipPos;

	// Light emission properties
	vec3 LightColor = vec3(1,1,1);
	float LightPower = 1.0f;

	// Material properties
	vec3 MaterialDiffuseColor = texture( diffuseMap, uv ).rgb;
	vec3 MaterialAmbientColor = vec3(0.1,0.1,0.1) * MaterialDiffuseColor;
	vec3 MaterialSpecularColor = vec3(0.3,0.3,0.3);

	// Normal of the computed fragment, in camera space
	vec3 n = normalize( worldNormal );
	// Direction of the light (from the fragment to the light)
	vec3 l = normalize( lightPos - worldPos );
	// Cosine of the angle between the normal and the light direction,
	// clamped above 0
	float cosTheta = clamp( dot( n,l ), 0,1 );

	// Eye vector (towards the camera)
	vec3 E = normalize(eyePos - worldPos);
	// Direction in which the triangle reflects the light
	vec3 R = reflect(-l,n);
	// Cosine of the angle between the Eye vector and the Reflect vector,
	// clamped to 0
	float cosAlpha = clamp( dot( E,R ), 0,1 );

	float visibility=1.0;

	// Fixed bias, or...
	float bias = 0.005;

	// Sample the shadow map 4 times
	for (int i=0;i<4;i++){
		// being fully in the shadow will eat up 4*0.2 = 0.8
		// 0.2 potentially remain, which is quite dark.
		if ( texture( shadowMap, ShadowCoord.xy/ShadowCoord.w + poissonDisk[i]/700.0 ).x  <  viewPosLight.z / xMaxDepth - bias ){
			visibility-=0.2;
		}
	}

	color =
		// Ambient : simulates indirect lighting
		MaterialAmbientColor +
		// Diffuse : "color" of the object
		visibility * MaterialDiffuseColor * LightColor * LightPower * cosTheta+
		// Specular : reflective highlight, like a mirror
		visibility * MaterialSpecularColor * LightColor * LightPower * pow(cosAlpha,5);

}
