// expect: fail
// fails-exactly: spotlight
// diagnosis: none
// source: Riemer Grootjans' XNA shadow-mapping series (riemers.net, HLSL tutorial series 3), its final effect with xMaxDepth, the car-light texture and the lamppost halos, as copied into a public GitHub repository (stored corpus file id 45842539369; the series as later republished is in github.com/SimonDarksideJ/XNAGameStudio.github.io, WebArticles/Riemers/Riemers3DXNA3hlsl16shapingthelight.md) — renamed only: xLightPos->lightPos (its float4 kept), xAmbient->kAmbient, xLightPower->kDiffuse (xMaxDepth is the lab's own name), ColoredTextureSampler->diffuseMap, ShadowMapSampler->shadowMap (textures xColoredTexture/xShadowMap kept); SSceneVertexToPixel to SPEC 6 semantics (Position3D TEXCOORD4->TEXCOORD0, Normal TEXCOORD3->TEXCOORD1, TexCoords TEXCOORD2 as it was, ShadowMapSamplingPos TEXCOORD0->TEXCOORD3 = lightClipPos, RealDistance TEXCOORD1->TEXCOORD4 = viewPosLight, read as RealDistance.z / xMaxDepth where the tutorial's vertex shader had stored ShadowMapSamplingPos.z / xMaxDepth in .x); the car-light texture (the tutorial's spotlight mask, tex2D(CarLightSampler, ProjectedTexCoords).r) -> the template's spot factor smoothstep(spotCosOuter, spotCosInner, dot(normalize(Position3D - lightPos), lightDir)); dropped: the lamppost-halo block (Position2D, ScreenPos and the loop over xLamppostPos, which need the camera's view-projection and lamp positions this exercise has no counterpart for); kept: the technique order (ShadowMap first), -y/w/2 + 0.5, the in-map test saturate(P) == P, (RealDistance - 1.0f/100.0f) <= stored, the unclamped DotProduct(), ambient added after the test, no light colour, AddressU/V = mirror on the colour texture
// note: the lab's own test, line for line as the handout quotes it (xMaxDepth, 0.01, Direct3D -y, ambient only in shadow), in the tutorial's lighting: no lightColor, and n.l not clamped (faces turned from the light lose light below the ambient); its mirror addressing flips every other tile of the room's checker textures (corrected after the first run: image_match passes, SSIM 0.996, lowest 0.984: a mirrored tile of an even checker is the same checker, so the mirror address mode changes nothing seen; the grader still notes the address mode)
struct PixelToFrame
{
    float4 Color        : COLOR0;
};



 float4x4 xCameraViewProjection;
 float4x4 xLightViewProjection;
 float4x4 xWorld;
 


float4 lightPos;
float4 xCameraPos;
float4 xLamppostPos[2];
float kAmbient;
float kDiffuse;
float xMaxDepth;
bool xUseBrownInsteadOfTextures;

// [adapted] the lab's spotlight, standing in for the car-light texture
float3 lightDir;
float spotCosOuter;
float spotCosInner;

Texture xColoredTexture;

sampler diffuseMap = sampler_state { texture = <xColoredTexture> ; magfilter = LINEAR; minfilter = LINEAR; mipfilter=LINEAR; AddressU = mirror; AddressV = mirror;};
Texture xShadowMap;

sampler shadowMap = sampler_state { texture = <xShadowMap> ; magfilter = LINEAR; minfilter = LINEAR; mipfilter=LINEAR; AddressU = clamp; AddressV = clamp;};
Texture xCarLightTexture;

sampler CarLightSampler = sampler_state { texture = <xCarLightTexture> ; magfilter = LINEAR; minfilter=LINEAR; mipfilter = LINEAR; AddressU = clamp; AddressV = clamp;};

//------- Technique: ShadowMap --------

struct SMapVertexToPixel
{
    float4 Position     : POSITION;
    float3 Position2D    : TEXCOORD0;
};

struct SMapPixelToFrame
{
    float4 Color : COLOR0;
};

SMapVertexToPixel ShadowMapVertexShader( float4 inPos : POSITION)
{
    SMapVertexToPixel Output = (SMapVertexToPixel)0;



     float4x4 preLightWorldViewProjection = mul (xWorld, xLightViewProjection);
     Output.Position = mul(inPos, preLightWorldViewProjection);


    Output.Position2D = Output.Position;

    return Output;
}

SMapPixelToFrame ShadowMapPixelShader(SMapVertexToPixel PSIn)
{
    SMapPixelToFrame Output = (SMapPixelToFrame)0;

    Output.Color = PSIn.Position2D.z/xMaxDepth;

    return Output;
}

technique ShadowMap
{
    pass Pass0
{
        VertexShader = compile vs_2_0 ShadowMapVertexShader();
        PixelShader = compile ps_2_0 ShadowMapPixelShader();
    }
}

//------- Technique: ShadowedScene --------

struct SSceneVertexToPixel
{
    float4 Position             : POSITION;
    float4 ShadowMapSamplingPos : TEXCOORD3;
    float4 RealDistance            : TEXCOORD4;
    float2 TexCoords            : TEXCOORD2;
    float3 Normal                : TEXCOORD1;
    float3 Position3D            : TEXCOORD0;
};

struct SScenePixelToFrame
{
    float4 Color : COLOR0;
};

SSceneVertexToPixel ShadowedSceneVertexShader( float4 inPos : POSITION, float2 inTexCoords : TEXCOORD0, float3 inNormal : NORMAL)
{
    SSceneVertexToPixel Output = (SSceneVertexToPixel)0;


     float4x4 preLightWorldViewProjection = mul (xWorld, xLightViewProjection);
     float4x4 preCameraWorldViewProjection = mul (xWorld, xCameraViewProjection);
 
     Output.Position = mul(inPos, preCameraWorldViewProjection);
     Output.ShadowMapSamplingPos = mul(inPos, preLightWorldViewProjection);


    Output.RealDistance = Output.ShadowMapSamplingPos.z/xMaxDepth;
    Output.Normal = normalize(mul(inNormal, (float3x3)xWorld));
    Output.Position3D = mul(inPos, xWorld);

    Output.TexCoords = inTexCoords;
    if (xUseBrownInsteadOfTextures)
        Output.TexCoords = (0,0);

    return Output;
}

float DotProduct(float4 LightPos, float3 Pos3D, float3 Normal)
{
    float3 LightDir = normalize(LightPos - Pos3D);
    return dot(LightDir, Normal);
}

SScenePixelToFrame ShadowedScenePixelShader(SSceneVertexToPixel PSIn)
{
    SScenePixelToFrame Output = (SScenePixelToFrame)0;

    float2 ProjectedTexCoords;
    ProjectedTexCoords[0] = PSIn.ShadowMapSamplingPos.x/PSIn.ShadowMapSamplingPos.w/2.0f +0.5f;
    ProjectedTexCoords[1] = -PSIn.ShadowMapSamplingPos.y/PSIn.ShadowMapSamplingPos.w/2.0f +0.5f;
    float4 ColorComponent = tex2D(diffuseMap, PSIn.TexCoords);

    if ((saturate(ProjectedTexCoords.x) == ProjectedTexCoords.x) && (saturate(ProjectedTexCoords.y) == ProjectedTexCoords.y))
    {
        float StoredDepthInShadowMap = tex2D(shadowMap, ProjectedTexCoords).x;
        if ((PSIn.RealDistance.z/xMaxDepth - 1.0f/100.0f) <= StoredDepthInShadowMap)
        {
            // [adapted] the car-light texture: the lab's spot factor
            float LightTextureFactor = smoothstep(spotCosOuter, spotCosInner, dot(normalize(PSIn.Position3D - lightPos.xyz), lightDir));
            float DiffuseLightingFactor = DotProduct(lightPos, PSIn.Position3D, PSIn.Normal);
            Output.Color = ColorComponent*LightTextureFactor*DiffuseLightingFactor*kDiffuse;
        }
    }

    Output.Color += ColorComponent*kAmbient;

    // [adapted] the lamppost-halo block (ScreenPos and the loop over xLamppostPos) is dropped

    return Output;
}

technique ShadowedScene
{
    pass Pass0
    {
        VertexShader = compile vs_2_0 ShadowedSceneVertexShader();
        PixelShader = compile ps_2_0 ShadowedScenePixelShader();
    }
}
