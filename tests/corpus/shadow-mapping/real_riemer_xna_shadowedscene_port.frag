// expect: fail
// known: only v-flipped is named: the port lights only points inside the shadow map (its in-map test), so its missing cone does not look like spotlight-dropped, and the pair spotlight-dropped+v-flipped is four times farther than v-flipped alone; the spotlight check's own hint names the cone
// fails-exactly: spotlight, shadow_placement, image_match
// diagnosis: spotlight-dropped, v-flipped
// source: Riemer Grootjans' XNA shadow-mapping tutorial, ShadowedScenePixelShader (as in github.com/darul360/SpaceJellyMono, SpaceJellyMONO/Content/custom_effects/Shadowed.fx) ported line by line to GLSL: float2/float4->vec2/vec4, tex2D->texture, saturate->clamp(.., 0.0, 1.0), PSIn.Pos2DAsSeenByLight->lightClipPos, PSIn.Position3D->worldPos, PSIn.Normal->worldNormal, PSIn.Tex->uv, xLightPos->lightPos, xLightPower->kDiffuse, xAmbient->kAmbient, ShadowMapSampler->shadowMap, TextureSampler->diffuseMap; realDistance = Pos2DAsSeenByLight.z/w -> the lab's viewPosLight.z / xMaxDepth; kept: the Direct3D lookup v = -y/w/2 + 0.5, the in-map test, (realDistance - 0.01) <= stored, baseColor * (diffuse + ambient) with no light colour and no cone
// note: the lab's own xMaxDepth / 0.01 test, but the HLSL port keeps Direct3D's -y (mirrored shadows in GLSL) and the tutorial's light has no spotlight cone and no colour
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform vec3 lightPos;
uniform float kDiffuse;
uniform float kAmbient;
uniform float xMaxDepth;

uniform sampler2D shadowMap;
uniform sampler2D diffuseMap;

out vec4 fragColor;

void main()
 {
     vec4 color = vec4(0.0);

     vec2 ProjectedTexCoords;
     ProjectedTexCoords.x = lightClipPos.x/lightClipPos.w/2.0f +0.5f;
     ProjectedTexCoords.y = -lightClipPos.y/lightClipPos.w/2.0f +0.5f;

	 float diffuseLightingFactor = 0.0;

     if ((clamp(ProjectedTexCoords, 0.0, 1.0).x == ProjectedTexCoords.x) && (clamp(ProjectedTexCoords, 0.0, 1.0).y == ProjectedTexCoords.y))
     {
        float depthStoredInShadowMap = texture(shadowMap, ProjectedTexCoords).r;
        float realDistance = viewPosLight.z / xMaxDepth;

         if ((realDistance - 0.01f) <= depthStoredInShadowMap)
         {
		 	vec3 lightDir = normalize(worldPos.xyz - lightPos);
			diffuseLightingFactor = dot(-lightDir, worldNormal);
			diffuseLightingFactor = clamp(diffuseLightingFactor, 0.0, 1.0);
			diffuseLightingFactor *= kDiffuse;
         }
     }

     color = texture(diffuseMap, uv) * (diffuseLightingFactor + kAmbient);

     fragColor = color;
 }
