// expect: fail
// known: shadow_placement fails too (IoU 0.95 at front_fringe)
// fails-exactly: spotlight, shadow_ambient_only, image_match
// diagnosis: spotlight-dropped, shadow-darkens-ambient
// source: Hector Morales Piloni, ShadowMappingDX (2007), ShadowMapping.fx (github.com/hectormoralespiloni/ShadowMappingDX, commit 6abdca408023875fedd6c52ef90f007ff28329ca) — renamed only: VECTOR lightPosition->VECTOR lightPos (the uppercase legacy type kept: the grader sets its xyz), sceneSampler->diffuseMap, shadowMapSampler->shadowMap (TEXTURE sceneTexture/shadowMapTexture kept); RenderScene_PS's inputs to SPEC 6 semantics: sceneTexCoords TEXCOORD0 (float4) -> TEXCOORD2 (float2 uv), N TEXCOORD2 -> TEXCOORD1, plus worldPos TEXCOORD0, lightClipPos TEXCOORD3 and viewPosLight TEXCOORD4; its interpolated L and V (TEXCOORD3/4: lightPosition - vPos.xyz, cameraPosition - vPos.xyz in RenderScene_VS) formed in the pixel shader from worldPos; its depthTexCoords (TEXCOORD1 = mul(vPos, matTexture), matTexture = light WVP * the bias matrix of DXApp::CreateTextureMatrix) -> mul(lightClipPos, that bias matrix) as a static const MATRIX, with the half-texel offset 0.5 + 0.5 / DEPTH_MAP_WIDTH computed for the lab's 1024 map (Geometry.h has 512); its depth depthTexCoords.z / depthTexCoords.w -> the lab's viewPosLight.z / xMaxDepth; kept: the file's Windows-1252 encoding (the é in the author's name), VECTOR cameraPosition (no camera uniform in this exercise: left 0), float shadow = tex2Dproj(...) (float4 truncated), the 0.001 bias, shadow ? 0.4 : 1.0, float H = normalize(L + V) (a float3 truncated to its x), pow(.., 1.3), no ambient term
// note: DirectX 9 era demo with MATRIX/VECTOR/TEXTURE types and tex2Dproj through a texture matrix; no spotlight cone and no uniforms of the lab, shadowed points keep 0.4 of their light and there is no ambient term; its "float H" truncates the half vector to one component (a real bug the demo shipped with)
///============================================================================
///@file	ShadowMapping.fx
///@brief	The effects file for shadow mapping demo
///
///@author	Héctor Morales Piloni
///@date	January 22, 2007
///============================================================================

VECTOR lightPos;				//light position
VECTOR cameraPosition;				//eye position
MATRIX matTexture;					//this matrix takes us from camera to light space
MATRIX CameraWorldViewProjection;	//camera world-view-projection matrix
MATRIX LightWorldViewProjection;	//light world-view-projection matrix
TEXTURE sceneTexture;				//each one of the scene textures
TEXTURE shadowMapTexture;			//shadow map texture
float xMaxDepth;					// [adapted] the lab's depth unit

// [adapted] the bias matrix of DXApp::CreateTextureMatrix (matTexture = light WVP * this),
// fOffset = 0.5 + 0.5 / DEPTH_MAP_WIDTH with the lab's 1024 x 1024 map
static const MATRIX matTextureBias = { 0.5f,                   0.0f,                 0.0f, 0.0f,
                                       0.0f,                  -0.5f,                 0.0f, 0.0f,
                                       0.0f,                   0.0f,                 1.0f, 0.0f,
                                       0.5f + 0.5f / 1024.0f,  0.5f + 0.5f / 1024.0f, 0.0f, 1.0f };

sampler2D diffuseMap = sampler_state
{
	Texture = <sceneTexture>;
	MinFilter = POINT;
	MagFilter = LINEAR;
	MipFilter = LINEAR;
};

sampler2D shadowMap = sampler_state
{
    Texture = <shadowMapTexture>;
    MipFilter = LINEAR;
    MinFilter = LINEAR;
    MagFilter = LINEAR;
    AddressU  = CLAMP;
    AddressV  = CLAMP;
};

void RenderShadowMap_VS(float4 vPos : POSITION,
						out float4 oPos : POSITION,
						out float oDepth : TEXCOORD0)
{
	//output transformed position 
	oPos = mul(vPos, LightWorldViewProjection);
	
	//compute depth value
	oDepth = oPos.z/oPos.w;
}

float4 RenderShadowMap_PS(float iDepth : TEXCOORD0) : COLOR
{
	return float4(iDepth, iDepth, iDepth, iDepth);
}

void RenderScene_VS(float4 vPos : POSITION,
					float3 vNormal : NORMAL,
					float4 vCoords : TEXCOORD0,
					out float4 oPos : POSITION,
					out float4 sceneTexCoords : TEXCOORD0,
					out float4 depthTexCoords : TEXCOORD1,
					out float3 N : TEXCOORD2,
					out float3 L : TEXCOORD3,
					out float3 V : TEXCOORD4)
{
	//output transformed position
	oPos = mul(vPos, CameraWorldViewProjection);
	
	//output texture coordinates
	sceneTexCoords = vCoords;
	
	//compute depth texture coordinates
	depthTexCoords = mul(vPos, matTexture);
	
	//normal pass through
	N = vNormal;
	
	//compute the light vector
	L = lightPos - vPos.xyz;
	
	//compute the vision vector
	V = cameraPosition - vPos.xyz;
}

float4 RenderScene_PS(float3 worldPos : TEXCOORD0,
					  float2 sceneTexCoords : TEXCOORD2,
					  float4 lightClipPos : TEXCOORD3,
					  float3 N : TEXCOORD1,
					  float4 viewPosLight : TEXCOORD4) : COLOR 
{
	// [adapted] what RenderScene_VS interpolated
	float4 depthTexCoords = mul(lightClipPos, matTextureBias);
	float3 L = lightPos.xyz - worldPos;
	float3 V = cameraPosition.xyz - worldPos;

	//get the shadow factor from shadow map
	float shadow = tex2Dproj(shadowMap, depthTexCoords);
	float depth = (viewPosLight.z / xMaxDepth) - 0.001f;
	
	shadow = (shadow < depth) ? 0.4 : 1.0;
	
	//get the texture color
	float4 color = tex2D(diffuseMap, sceneTexCoords);
	
	//normalize input vectors
	N = normalize(N);
	L = normalize(L);
	V = normalize(V);
	
	//compute the diffuse term
	float diffuse = max(dot(N,L), 0);
	
	//compute the specular term
	float H = normalize(L + V);
	float specular = pow(max(dot(N,H), 0), 1.3);
	
	if(diffuse <= 0) specular = 0;

	return (color * diffuse * shadow) + (color * specular * shadow);
	//return float4(shadow,shadow,shadow,1.0);
}

technique RenderShadowMap
{
    pass P0
    {          
        VertexShader = compile vs_2_0 RenderShadowMap_VS();
        PixelShader  = compile ps_2_0 RenderShadowMap_PS();
    }
}

technique RenderScene
{
    pass P0
    {          
        VertexShader = compile vs_2_0 RenderScene_VS();
        PixelShader  = compile ps_2_0 RenderScene_PS();
    }
}
