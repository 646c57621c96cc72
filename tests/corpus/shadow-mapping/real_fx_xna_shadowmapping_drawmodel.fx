// expect: fail
// fails-exactly: spotlight, shadow_ambient_only, image_match
// diagnosis: spotlight-dropped, shadow-darkens-ambient
// source: Microsoft XNA Game Studio 4.0 "Shadow Mapping" sample, ShadowMapping/Content/DrawModel.fx, as archived in github.com/SimonDarksideJ/XNAGameStudio (Samples/ShadowMappingSample_4_0/ShadowMapping/Content/DrawModel.fx, commit b42cde02ed8c533517629d3e9243a085eef26732) — renamed only: TextureSampler->diffuseMap, ShadowMapSampler->shadowMap (textures Texture/ShadowMap kept), AmbientColor (float4 0.15)->kAmbient (float); LightDirection, the sample's directional light pointing towards the light (ShadowMapping.cs sets lightDir = (-1/3, 2/3, 2/3) and looks along -lightDir), -> -lightDir (our spotlight's axis, negated); DrawWithShadowMap_VSOut to SPEC 6 semantics (WorldPos TEXCOORD2->TEXCOORD0 as float3, Normal TEXCOORD0->TEXCOORD1, TexCoord TEXCOORD1->TEXCOORD2) plus LightClipPos : TEXCOORD3 and ViewPosLight : TEXCOORD4; the pixel shader's lightingPosition = mul(WorldPos, LightViewProj) -> LightClipPos, and its depth lightingPosition.z / lightingPosition.w (what its CreateShadowMap pass stores) -> the lab's ViewPosLight.z / xMaxDepth; the vertex shader fills the two new members; kept: the technique order (CreateShadowMap first), DepthBias = 0.001 (kept as its default: the grader keeps an unknown uniform's simple default), 0.5 * xy/w + 0.5 with y = 1 - y, the samplers without states (point, wrap), diffuse *= float4(0.5, 0.5, 0.5, 0) in shadow
// note: the XNA sample's shader: a correct lookup and test, but a directional light with no cone and no kDiffuse/lightColor, an ambient constant added without the texture, and a shadow that halves the whole colour (ambient included)
//-----------------------------------------------------------------------------
// DrawModel.fx
//
// Microsoft XNA Community Game Platform
// Copyright (C) Microsoft Corporation. All rights reserved.
//-----------------------------------------------------------------------------

float4x4 World;
float4x4 View;
float4x4 Projection;
float4x4 LightViewProj;

float3 lightDir;      // [adapted] LightDirection = -lightDir
float kAmbient = 0.15;
float DepthBias = 0.001f;
float xMaxDepth;      // [adapted] the lab's depth unit

texture Texture;
sampler diffuseMap = sampler_state
{
    Texture = (Texture);
};

texture ShadowMap;
sampler shadowMap = sampler_state
{
    Texture = <ShadowMap>;
};

struct DrawWithShadowMap_VSIn
{
    float4 Position : POSITION0;
    float3 Normal   : NORMAL0;
    float2 TexCoord : TEXCOORD0;
};

struct DrawWithShadowMap_VSOut
{
    float4 Position : POSITION0;
    float3 Normal   : TEXCOORD1;
    float2 TexCoord : TEXCOORD2;
    float3 WorldPos : TEXCOORD0;
    float4 LightClipPos : TEXCOORD3;   // [adapted] mul(WorldPos, LightViewProj)
    float4 ViewPosLight : TEXCOORD4;   // [adapted] the lab's light view position
};

struct CreateShadowMap_VSOut
{
    float4 Position : POSITION;
    float Depth     : TEXCOORD0;
};

// Transforms the model into light space an renders out the depth of the object
CreateShadowMap_VSOut CreateShadowMap_VertexShader(float4 Position: POSITION)
{
    CreateShadowMap_VSOut Out;
    Out.Position = mul(Position, mul(World, LightViewProj)); 
    Out.Depth = Out.Position.z / Out.Position.w;    
    return Out;
}

// Saves the depth value out to the 32bit floating point texture
float4 CreateShadowMap_PixelShader(CreateShadowMap_VSOut input) : COLOR
{ 
    return float4(input.Depth, 0, 0, 0);
}

// Draws the model with shadows
DrawWithShadowMap_VSOut DrawWithShadowMap_VertexShader(DrawWithShadowMap_VSIn input)
{
    DrawWithShadowMap_VSOut Output;

    float4x4 WorldViewProj = mul(mul(World, View), Projection);
    
    // Transform the models verticies and normal
    Output.Position = mul(input.Position, WorldViewProj);
    Output.Normal =  normalize(mul(input.Normal, World));
    Output.TexCoord = input.TexCoord;
    
    // Save the vertices postion in world space
    Output.WorldPos = mul(input.Position, World);
    
    // [adapted] what the pixel shader reads instead of computing it
    Output.LightClipPos = mul(mul(input.Position, World), LightViewProj);
    Output.ViewPosLight = Output.LightClipPos;
    
    return Output;
}

// Determines the depth of the pixel for the model and checks to see 
// if it is in shadow or not
float4 DrawWithShadowMap_PixelShader(DrawWithShadowMap_VSOut input) : COLOR
{ 
    // Color of the model
    float4 diffuseColor = tex2D(diffuseMap, input.TexCoord);
    // Intensity based on the direction of the light
    float diffuseIntensity = saturate(dot(-lightDir, input.Normal));
    // Final diffuse color with ambient color added
    float4 diffuse = diffuseIntensity * diffuseColor + kAmbient;
    
    // Find the position of this pixel in light space
    float4 lightingPosition = input.LightClipPos;
    
    // Find the position in the shadow map for this pixel
    float2 ShadowTexCoord = 0.5 * lightingPosition.xy / 
                            lightingPosition.w + float2( 0.5, 0.5 );
    ShadowTexCoord.y = 1.0f - ShadowTexCoord.y;

    // Get the current depth stored in the shadow map
    float shadowdepth = tex2D(shadowMap, ShadowTexCoord).r;    
    
    // Calculate the current pixel depth
    // The bias is used to prevent folating point errors that occur when
    // the pixel of the occluder is being drawn
    float ourdepth = (input.ViewPosLight.z / xMaxDepth) - DepthBias;
    
    // Check to see if this pixel is in front or behind the value in the shadow map
    if (shadowdepth < ourdepth)
    {
        // Shadow the pixel by lowering the intensity
        diffuse *= float4(0.5,0.5,0.5,0);
    };
    
    return diffuse;
}

// Technique for creating the shadow map
technique CreateShadowMap
{
    pass Pass1
    {
        VertexShader = compile vs_2_0 CreateShadowMap_VertexShader();
        PixelShader = compile ps_2_0 CreateShadowMap_PixelShader();
    }
}

// Technique for drawing with the shadow map
technique DrawWithShadowMap
{
    pass Pass1
    {
        VertexShader = compile vs_2_0 DrawWithShadowMap_VertexShader();
        PixelShader = compile ps_2_0 DrawWithShadowMap_PixelShader();
    }
}
