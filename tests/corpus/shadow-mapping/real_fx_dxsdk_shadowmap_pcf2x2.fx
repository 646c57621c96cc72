// expect: fail
// known: shadow_placement (IoU 0.93 at front_high) fails too, where this header expects the SDK's lookup and PCF to pass: its one-sided 2x2 PCF for a 512 map (offsets +1/512 only) moves the half-dark contour of the thin shadows at front_high by about a texel of the 1024 map; its half-dark pixels next to the reference's edge are left out (as every soft edge's), but the contour's move also turns whole pixels
// fails-exactly: spotlight, image_match
// diagnosis: none
// source: Microsoft DirectX 9 SDK sample "ShadowMap" (Summer 2004 and later), ShadowMap.fx, as copied in github.com/JimmieKJ/D3DProjs (ShadowMap/ShadowMap.fx, commit bc95dded8035e8538904196a47f7ca6ec7432df0) — renamed only: g_samScene->diffuseMap, g_samShadow->shadowMap (textures g_txScene/g_txShadow kept), g_vLightPos->lightPos, g_vLightDir->lightDir, g_fCosTheta (the cosine of the spotlight's half angle)->spotCosOuter, g_vLightAmbient (float4 0.3)->kAmbient (float); g_vMaterial, the mesh material colour the sample sets per subset, has no counterpart: given the default float4(1, 1, 1, 1) (the grader keeps an unknown uniform's simple default); PixScene's inputs to SPEC 6 semantics: Tex TEXCOORD0->TEXCOORD2, vPos (view space, float4) TEXCOORD1->TEXCOORD0 (world space, float3), vNormal TEXCOORD2->TEXCOORD1, vPosLight TEXCOORD3 as it was (= lightClipPos), plus viewPosLight TEXCOORD4; the sample lights in view space with its light in view space, here everything is in world space; its depth vPosLight.z / vPosLight.w (what PixShadow stores) -> the lab's viewPosLight.z / xMaxDepth; kept: SMAP_SIZE 512, SHADOW_EPSILON 0.00005, the 2x2 percentage-closer filter with lerp(frac(SMAP_SIZE * uv)) and the 1/SMAP_SIZE offsets, the float4 tex2D() compared in the ?: (a vector condition, truncated to float), 0.5 * xy/w + 0.5 with y = 1 - y, the hard cone test dot(vLight, g_vLightDir) > g_fCosTheta, (n.l * LightAmount * (1 - ambient) + ambient) * material, the technique order (RenderScene first, RenderShadow last)
// note: the SDK's own spotlight shadow shader: lookup, test and ambient-only shadow are right (its bias is none in effect, and its PCF spans two texels of the 1024 map), but the cone has a hard edge at the outer angle, the diffuse weight is 1 - kAmbient instead of kDiffuse, and there is no light colour (corrected after the first run: image_match belongs here, the hard cone edge and the light of its own make the renders differ visibly, SSIM 0.82)
//-----------------------------------------------------------------------------
// File: ShadowMap.fx
//
// Desc: Effect file for high dynamic range cube mapping sample.
//
// Copyright (c) Microsoft Corporation. All rights reserved.
//-----------------------------------------------------------------------------


#define SMAP_SIZE 512


#define SHADOW_EPSILON 0.00005f


float4x4 g_mWorldView;
float4x4 g_mProj;
float4x4 g_mViewToLightProj;  // Transform from view space to light projection space
float4   g_vMaterial = float4( 1.0f, 1.0f, 1.0f, 1.0f );  // [adapted] default added
texture  g_txScene;
texture  g_txShadow;
float3   lightPos;  // Light position in view space
float3   lightDir;  // Light direction in view space
float4   g_vLightDiffuse = float4( 1.0f, 1.0f, 1.0f, 1.0f );  // Light diffuse color
float    kAmbient;  // Use an ambient light of 0.3
float    spotCosOuter;  // Cosine of theta of the spot light
float    xMaxDepth;  // [adapted] the lab's depth unit



sampler2D diffuseMap =
sampler_state
{
    Texture = <g_txScene>;
    MinFilter = Point;
    MagFilter = Linear;
    MipFilter = Linear;
};




sampler2D shadowMap =
sampler_state
{
    Texture = <g_txShadow>;
    MinFilter = Point;
    MagFilter = Point;
    MipFilter = Point;
    AddressU = Clamp;
    AddressV = Clamp;
};




//-----------------------------------------------------------------------------
// Vertex Shader: VertScene
// Desc: Process vertex for scene
//-----------------------------------------------------------------------------
void VertScene( float4 iPos : POSITION,
                float3 iNormal : NORMAL,
                float2 iTex : TEXCOORD0,
                out float4 oPos : POSITION,
                out float2 Tex : TEXCOORD0,
                out float4 vPos : TEXCOORD1,
                out float3 vNormal : TEXCOORD2,
                out float4 vPosLight : TEXCOORD3 )
{
    //
    // Transform position to view space
    //
    vPos = mul( iPos, g_mWorldView );

    //
    // Transform to screen coord
    //
    oPos = mul( vPos, g_mProj );

    //
    // Compute view space normal
    //
    vNormal = mul( iNormal, (float3x3)g_mWorldView );

    //
    // Propagate texture coord
    //
    Tex = iTex;

    //
    // Transform the position to light projection space, or the
    // projection space as if the camera is looking out from
    // the spotlight.
    //
    vPosLight = mul( vPos, g_mViewToLightProj );
}




//-----------------------------------------------------------------------------
// Pixel Shader: PixScene
// Desc: Process pixel (do per-pixel lighting) for enabled scene
//-----------------------------------------------------------------------------
float4 PixScene( float2 Tex : TEXCOORD2,
                 float3 vPos : TEXCOORD0,
                 float3 vNormal : TEXCOORD1,
                 float4 vPosLight : TEXCOORD3,
                 float4 viewPosLight : TEXCOORD4 ) : COLOR
{
    float4 Diffuse;

    // vLight is the unit vector from the light to this pixel
    float3 vLight = normalize( float3( vPos - lightPos ) );

    // Compute diffuse from the light
    if( dot( vLight, lightDir ) > spotCosOuter ) // Light must face the pixel (within Theta)
    {
        // Pixel is in lit area. Find out if it's
        // in shadow using 2x2 percentage closest filtering

        //transform from RT space to texture space.
        float2 ShadowTexC = 0.5 * vPosLight.xy / vPosLight.w + float2( 0.5, 0.5 );
        ShadowTexC.y = 1.0f - ShadowTexC.y;

        // transform to texel space
        float2 texelpos = SMAP_SIZE * ShadowTexC;
        
        // Determine the lerp amounts           
        float2 lerps = frac( texelpos );

        //read in bilerp stamp, doing the shadow checks
        float sourcevals[4];
        sourcevals[0] = (tex2D( shadowMap, ShadowTexC ) + SHADOW_EPSILON < viewPosLight.z / xMaxDepth)? 0.0f: 1.0f;  
        sourcevals[1] = (tex2D( shadowMap, ShadowTexC + float2(1.0/SMAP_SIZE, 0) ) + SHADOW_EPSILON < viewPosLight.z / xMaxDepth)? 0.0f: 1.0f;  
        sourcevals[2] = (tex2D( shadowMap, ShadowTexC + float2(0, 1.0/SMAP_SIZE) ) + SHADOW_EPSILON < viewPosLight.z / xMaxDepth)? 0.0f: 1.0f;  
        sourcevals[3] = (tex2D( shadowMap, ShadowTexC + float2(1.0/SMAP_SIZE, 1.0/SMAP_SIZE) ) + SHADOW_EPSILON < viewPosLight.z / xMaxDepth)? 0.0f: 1.0f;  
        
        // lerp between the shadow values to calculate our light amount
        float LightAmount = lerp( lerp( sourcevals[0], sourcevals[1], lerps.x ),
                                  lerp( sourcevals[2], sourcevals[3], lerps.x ),
                                  lerps.y );
        // Light it
        Diffuse = ( saturate( dot( -vLight, normalize( vNormal ) ) ) * LightAmount * ( 1 - kAmbient ) + kAmbient )
                  * g_vMaterial;
    } else
    {
        Diffuse = kAmbient * g_vMaterial;
    }

    return tex2D( diffuseMap, Tex ) * Diffuse;
}




//-----------------------------------------------------------------------------
// Vertex Shader: VertLight
// Desc: Process vertex for the light object
//-----------------------------------------------------------------------------
void VertLight( float4 iPos : POSITION,
                float3 iNormal : NORMAL,
                float2 iTex : TEXCOORD0,
                out float4 oPos : POSITION,
                out float2 Tex : TEXCOORD0 )
{
    //
    // Transform position to view space
    //
    oPos = mul( iPos, g_mWorldView );

    //
    // Transform to screen coord
    //
    oPos = mul( oPos, g_mProj );

    //
    // Propagate texture coord
    //
    Tex = iTex;
}




//-----------------------------------------------------------------------------
// Pixel Shader: PixLight
// Desc: Process pixel for the light object
//-----------------------------------------------------------------------------
float4 PixLight( float2 Tex : TEXCOORD0,
                 float4 vPos : TEXCOORD1 ) : COLOR
{
    return tex2D( diffuseMap, Tex );
}




//-----------------------------------------------------------------------------
// Vertex Shader: VertShadow
// Desc: Process vertex for the shadow map
//-----------------------------------------------------------------------------
void VertShadow( float4 Pos : POSITION,
                 float3 Normal : NORMAL,
                 out float4 oPos : POSITION,
                 out float2 Depth : TEXCOORD0 )
{
    //
    // Compute the projected coordinates
    //
    oPos = mul( Pos, g_mWorldView );
    oPos = mul( oPos, g_mProj );

    //
    // Store z and w in our spare texcoord
    //
    Depth.xy = oPos.zw;
}




//-----------------------------------------------------------------------------
// Pixel Shader: PixShadow
// Desc: Process pixel for the shadow map
//-----------------------------------------------------------------------------
void PixShadow( float2 Depth : TEXCOORD0,
                out float4 Color : COLOR )
{
    //
    // Depth is z / w
    //
    Color = Depth.x / Depth.y;
}




//-----------------------------------------------------------------------------
// Technique: RenderScene
// Desc: Renders scene objects
//-----------------------------------------------------------------------------
technique RenderScene
{
    pass p0
    {
        VertexShader = compile vs_2_0 VertScene();
        PixelShader = compile ps_2_0 PixScene();
    }
}




//-----------------------------------------------------------------------------
// Technique: RenderLight
// Desc: Renders the light object
//-----------------------------------------------------------------------------
technique RenderLight
{
    pass p0
    {
        VertexShader = compile vs_2_0 VertLight();
        PixelShader = compile ps_2_0 PixLight();
    }
}




//-----------------------------------------------------------------------------
// Technique: RenderShadow
// Desc: Renders the shadow map
//-----------------------------------------------------------------------------
technique RenderShadow
{
    pass p0
    {
        VertexShader = compile vs_2_0 VertShadow();
        PixelShader = compile ps_2_0 PixShadow();
    }
}
