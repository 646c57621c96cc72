// expect: fail
// fails-exactly: base_lighting, normal_map, specular, image_match
// diagnosis: shininess-ignored, specular-without-kspecular
// source: opengl-tutorial.org tutorial 13, tutorial13_normal_mapping/NormalMapping.fragmentshader (github.com/opengl-tutorials/ogl) — whole shader, renamed only: UV->uv, Position_worldspace->worldPos, LightPosition_worldspace->lightPos, LightDirection_tangentspace->lightDirTS, EyeDirection_tangentspace->viewDirTS, DiffuseTextureSampler->diffuseMap, NormalTextureSampler->normalMap, SpecularTextureSampler->diffuseMap (no specular map here); kept: LightPower 40 / distance^2, 0.1 ambient, Phong exponent 5, the vec2(UV.x, -UV.y) flip for its TGA normal map, out vec3 color
// note: classic tutorial pasted whole: light power and 1/d^2 instead of kDiffuse (over-exposed), fixed exponent, no kSpecular, and the V flip meant for the tutorial's TGA asset reads our normal map mirrored in v
#version 330 core

// Interpolated values from the vertex shaders
in vec2 uv;
in vec3 worldPos;

in vec3 lightDirTS;
in vec3 viewDirTS;

// Ouput data
out vec3 color;

// Values that stay constant for the whole mesh.
uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightPos;

void main(){

	// Light emission properties
	// You probably want to put them as uniforms
	vec3 LightColor = vec3(1,1,1);
	float LightPower = 40.0f;

	// Material properties
	vec3 MaterialDiffuseColor = texture2D( diffuseMap, uv ).rgb;
	vec3 MaterialAmbientColor = vec3(0.1,0.1,0.1) * MaterialDiffuseColor;
	vec3 MaterialSpecularColor = texture2D( diffuseMap, uv ).rgb * 0.3;

	// Local normal, in tangent space. V tex coordinate is inverted because normal map is in TGA (not in DDS) for better quality
	vec3 TextureNormal_tangentspace = normalize(texture2D( normalMap, vec2(uv.x,-uv.y) ).rgb*2.0 - 1.0);

	// Distance to the light
	float distance = length( lightPos - worldPos );

	// Normal of the computed fragment, in camera space
	vec3 n = TextureNormal_tangentspace;
	// Direction of the light (from the fragment to the light)
	vec3 l = normalize(lightDirTS);
	// Cosine of the angle between the normal and the light direction,
	// clamped above 0
	float cosTheta = clamp( dot( n,l ), 0,1 );

	// Eye vector (towards the camera)
	vec3 E = normalize(viewDirTS);
	// Direction in which the triangle reflects the light
	vec3 R = reflect(-l,n);
	// Cosine of the angle between the Eye vector and the Reflect vector,
	// clamped to 0
	float cosAlpha = clamp( dot( E,R ), 0,1 );

	color =
		// Ambient : simulates indirect lighting
		MaterialAmbientColor +
		// Diffuse : "color" of the object
		MaterialDiffuseColor * LightColor * LightPower * cosTheta / (distance*distance) +
		// Specular : reflective highlight, like a mirror
		MaterialSpecularColor * LightColor * LightPower * pow(cosAlpha,5) / (distance*distance);

}
