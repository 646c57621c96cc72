// expect: fail
// fails-exactly: base_lighting, specular, image_match
// diagnosis: specular-times-albedo
// source: an AMD RenderMonkey "Textured Bump" workspace exported to FX ("Effect File exported by RenderMonkey 1.6", RenderMonkey 1.82 media paths, a specular-map line added by its author), in a public GitHub repository (stored corpus file id 49323877701) — renamed only: lightPosition->lightPos, eyePosition->eyePos (vertex shader only), the material colours Ambient/Diffuse/Specular (float4)->kAmbient/kDiffuse/kSpecular (float; their annotations kept, defaults written as float(x) like the export's own fSpecularPower), fSpecularPower->shininess; the textures diffuse_Tex->diffuseMap and normalMap_Tex->normalMap, so that RenderMonkey's sampler names baseMap and bumpMap stay and bind through the texture they refer to (SPEC 6); specMap's texture specular_Tex (base.tga, a colour image of RenderMonkey's media) has no counterpart here, so specMap now refers to the colour texture diffuseMap as well (its declaration moved below that texture's); PS_INPUT to SPEC 6 semantics (Texcoord TEXCOORD0->TEXCOORD4, ViewDirection TEXCOORD1->TEXCOORD6 = viewDirTS, LightDirection TEXCOORD2->TEXCOORD5 = lightDirTS; RenderMonkey's vertex shader builds the same tangent-space vectors); kept: the unclamped fNDotL, the hand-made reflection 2n(n.l) - l, saturate() of the sum, the specular times the specular map, no light colour anywhere
// note: the stock RenderMonkey bump shader: decode, tangent frame and Phong are right, but n.l is never clamped, so faces turned from the light subtract the diffuse from the ambient (black where kDiffuse*|n.l| > kAmbient, clamped by saturate) and lightColor is not used; the added line multiplies the highlight by the colour texture. Two samplers (baseMap, specMap) refer to one texture with different sampler states (corrected after the first run: image_match was left out of this header, but the renders differ visibly, SSIM 0.86, lowest 0.66: the light taken away on the side turned from the light and the textured highlight). Its diagnosis was "none" until specular-times-albedo was added to the library (session 10): the specular check measures the highlight tinted by the colour texture that specMap now reads, which is what the added line does
//**************************************************************//
//  Effect File exported by RenderMonkey 1.6
//
//  - Although many improvements were made to RenderMonkey FX  
//    file export, there are still situations that may cause   
//    compilation problems once the file is exported, such as  
//    occasional naming conflicts for methods, since FX format 
//    does not support any notions of name spaces. You need to 
//    try to create workspaces in such a way as to minimize    
//    potential naming conflicts on export.                    
//    
//  - Note that to minimize resulting name collisions in the FX 
//    file, RenderMonkey will mangle names for passes, shaders  
//    and function names as necessary to reduce name conflicts. 
//**************************************************************//

//--------------------------------------------------------------//
// Effect Group 1
//--------------------------------------------------------------//
//--------------------------------------------------------------//
// Textured Bump
//--------------------------------------------------------------//
//--------------------------------------------------------------//
// Pass0
//--------------------------------------------------------------//
string Effect_Group_1_Textured_Bump_Pass0_Model : ModelData = "C:\\Program Files\\AMD\\RenderMonkey 1.82\\Examples\\Media\\Models\\Teapot.3ds";


float3 lightPos
<
   string UIName = "lightPosition";
   string UIWidget = "Numeric";
   bool UIVisible =  true;
   float UIMin = -100.00;
   float UIMax = 100.00;
> = float3( 100.00, 0.00, 100.00 );
float3 eyePos
<
   string UIName = "eyePosition";
   string UIWidget = "Numeric";
   bool UIVisible =  false;
   float UIMin = -100.00;
   float UIMax = 100.00;
> = float3( 0.00, 0.00, -100.00 );
 
 
float4x4 mView : View;
float4x4 mViewProj : ViewProjection;

struct VS_INPUT 
{
   float4 Position : POSITION0;
   float2 Texcoord : TEXCOORD0;
   float3 Normal :   NORMAL0;
   float3 Binormal : BINORMAL0;
   float3 Tangent :  TANGENT0;
   
};

struct VS_OUTPUT 
{
   float4 Position :        POSITION0;
   float2 Texcoord :        TEXCOORD0;
   float3 ViewDirection :   TEXCOORD1;
   float3 LightDirection:   TEXCOORD2;
   
};

VS_OUTPUT Effect_Group_1_Textured_Bump_Pass0_Vertex_Shader_vs_main( VS_INPUT Input )
{
   VS_OUTPUT Output;

   Output.Position         = mul( Input.Position, mViewProj );
   Output.Texcoord         = Input.Texcoord;
   
   float3 fvObjectPosition = mul( Input.Position, mView );
   
   float3 fvViewDirection  = eyePos - fvObjectPosition;
   float3 fvLightDirection = lightPos - fvObjectPosition;
     
   float3 fvNormal         = mul( Input.Normal, mView );
   float3 fvBinormal       = mul( Input.Binormal, mView );
   float3 fvTangent        = mul( Input.Tangent, mView );
      
   Output.ViewDirection.x  = dot( fvTangent, fvViewDirection );
   Output.ViewDirection.y  = dot( fvBinormal, fvViewDirection );
   Output.ViewDirection.z  = dot( fvNormal, fvViewDirection );
   
   Output.LightDirection.x  = dot( fvTangent, fvLightDirection );
   Output.LightDirection.y  = dot( fvBinormal, fvLightDirection );
   Output.LightDirection.z  = dot( fvNormal, fvLightDirection );
   
   return( Output );
   
}



float kDiffuse
<
   string UIName = "Diffuse";
   string UIWidget = "Color";
   bool UIVisible =  true;
> = float( 0.89 );
float kAmbient
<
   string UIName = "Ambient";
   string UIWidget = "Color";
   bool UIVisible =  true;
> = float( 0.29 );
float kSpecular
<
   string UIName = "Specular";
   string UIWidget = "Color";
   bool UIVisible =  true;
> = float( 0.49 );

float shininess
<
   string UIName = "fSpecularPower";
   string UIWidget = "Numeric";
   bool UIVisible =  true;
   float UIMin = 1.00;
   float UIMax = 100.00;
> = float( 1.01 );

texture diffuseMap
<
   string ResourceName = "C:\\Program Files\\AMD\\RenderMonkey 1.82\\Examples\\Media\\Textures\\Fieldstone.tga";
>;
sampler2D baseMap = sampler_state
{
   Texture = (diffuseMap);
   ADDRESSU = WRAP;
   ADDRESSV = WRAP;
   MINFILTER = LINEAR;
   MAGFILTER = LINEAR;
   MIPFILTER = LINEAR;
};
sampler2D specMap = sampler_state
{
   Texture = (diffuseMap);
   MAGFILTER = LINEAR;
};
texture normalMap
<
   string ResourceName = "C:\\Program Files\\AMD\\RenderMonkey 1.82\\Examples\\Media\\Textures\\FieldstoneBumpDOT3.tga";
>;
sampler2D bumpMap = sampler_state
{
   Texture = (normalMap);
   ADDRESSU = WRAP;
   ADDRESSV = WRAP;
   MINFILTER = LINEAR;
   MAGFILTER = LINEAR;
   MIPFILTER = LINEAR;
};

struct PS_INPUT 
{
   float2 Texcoord :        TEXCOORD4;
   float3 ViewDirection :   TEXCOORD6;
   float3 LightDirection:   TEXCOORD5;
   
};

float4 Effect_Group_1_Textured_Bump_Pass0_Pixel_Shader_ps_main( PS_INPUT Input ) : COLOR0
{      
   float3 fvLightDirection = normalize( Input.LightDirection );
   float3 fvNormal         = normalize( ( tex2D( bumpMap, Input.Texcoord ).xyz * 2.0f ) - 1.0f );
   float  fNDotL           = dot( fvNormal, fvLightDirection ); 
   
   float3 fvReflection     = normalize( ( ( 2.0f * fvNormal ) * ( fNDotL ) ) - fvLightDirection ); 
   float3 fvViewDirection  = normalize( Input.ViewDirection );
   float  fRDotV           = max( 0.0f, dot( fvReflection, fvViewDirection ) );
   
   float4 fvBaseColor      = tex2D( baseMap, Input.Texcoord );
   
   float4 fvTotalAmbient   = kAmbient * fvBaseColor; 
   float4 fvTotalDiffuse   = kDiffuse * fNDotL * fvBaseColor; 
   float4 fvTotalSpecular  = kSpecular * pow( fRDotV, shininess );
   
     fvTotalSpecular  *= tex2D( specMap, Input.Texcoord );
   
   
   return( saturate( fvTotalAmbient + fvTotalDiffuse + fvTotalSpecular ) );
      
}




//--------------------------------------------------------------//
// Technique Section for Effect Group 1
//--------------------------------------------------------------//
technique Textured_Bump
{
   pass Pass0
   {
      VertexShader = compile vs_2_0 Effect_Group_1_Textured_Bump_Pass0_Vertex_Shader_vs_main();
      PixelShader = compile ps_2_0 Effect_Group_1_Textured_Bump_Pass0_Pixel_Shader_ps_main();
   }

}

