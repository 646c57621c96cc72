// expect: fail
// fails-exactly: base_lighting, specular, image_match
// diagnosis: specular-missing
// source: the GameMaker normal-mapping fragment shaders found in several public repositories (vTBN * (texture2D(u_texNormal, uv).xyz * 2.0 - 1.0), then diffuse.rgb *= max(NoL, 0.25)); renamed only: vTBN -> mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal)), u_texNormal -> normalMap, gm_BaseTexture -> diffuseMap, vTexCoord -> uv, vColour (white) -> vec4(1.0), the literal light direction -> normalize(lightPos - worldPos), texture2D -> texture, gl_FragColor -> fragColor
// note: the normal map decoded and in the right frame, a floor max(n.l, 0.25) in place of the ambient term, no specular term yet, every uniform but lightPos ignored: step one of the exercise done in a tutorial's own lighting model
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightPos;

out vec4 fragColor;

void main()
{
	mat3 vTBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
	vec4 diffuse = vec4(1.0) * texture(diffuseMap, uv);
	vec3 N = normalize(vTBN * (texture(normalMap, uv).xyz * 2.0 - 1.0));
	vec3 L = normalize(lightPos - worldPos);
	float NoL = max(dot(N, L), 0.0);
	diffuse.rgb *= max(NoL, 0.25);
	fragColor = diffuse;
}
