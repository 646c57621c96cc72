// expect: pass
// diagnosis: none
// source: Frank Luna, "Introduction to 3D Game Programming with DirectX 9.0c: A Shader Approach" (2006), chapter 17 demo effect NormalMap.fx ("NormalMap.fx by Frank Luna (C) 2004 All Rights Reserved"), as copied into a public GitHub repository (stored corpus file id 1089955809; the same file with "Edited by James Potvin" is 9060907368) — renamed only: the pixel shader's inputs to SPEC 6 semantics (toEyeT TEXCOORD0->TEXCOORD6 = viewDirTS, lightDirT TEXCOORD1->TEXCOORD5 = lightDirTS, tex0 TEXCOORD2->TEXCOORD4 = uv); the book's lightDirT is the direction the light travels, our lightDirTS points to the light, so the parameter is negated on entry ("lightDirT = -lightDirT"); TexS->diffuseMap, NormalMapS->normalMap (textures gTex/gNormalMap kept); gMtrl.specPower->shininess, (gMtrl.spec*gLight.spec).rgb->(kSpecular * lightColor), (gMtrl.diffuse*gLight.diffuse).rgb->(kDiffuse * lightColor), gMtrl.ambient*gLight.ambient->kAmbient, gEyePosW->eyePos; kept: the Mtrl/DirLight structs and the gMtrl/gLight uniforms (its vertex shader still reads gLight.dirW, its alpha gMtrl.diffuse.a), the float3 = tex2D() truncation, 2*n-1 then normalize, reflect(-lightVecT, n), "if(s <= 0.0f) t = 0.0f"
// note: the textbook's tangent-space Phong with the specular killed where n.l <= 0 (the gated form, accepted) and struct-typed uniforms left in the file; the output alpha reads a struct member the grader never sets (alpha is ignored)
//=============================================================================
// NormalMap.fx by Frank Luna (C) 2004 All Rights Reserved.
//
// Does per-pixel lighting where the normals are obtained from a normal map.
//=============================================================================

struct Mtrl
{
	float4 ambient;
	float4 diffuse;
	float4 spec;
	float  specPower;
};

struct DirLight
{
	float4 ambient;
	float4 diffuse;
	float4 spec;
	float3 dirW;  
};

uniform extern float4x4 gWorldInv;
uniform extern float4x4 gWVP;
uniform extern Mtrl     gMtrl;
uniform extern DirLight gLight;
uniform extern float3   eyePos;
uniform extern texture  gTex;
uniform extern texture  gNormalMap;

// [adapted] the lab's material and light
uniform extern float3   lightColor;
uniform extern float    kAmbient;
uniform extern float    kDiffuse;
uniform extern float    kSpecular;
uniform extern float    shininess;

sampler diffuseMap = sampler_state
{
	Texture = <gTex>;
	MinFilter = ANISOTROPIC;
	MaxAnisotropy = 8;
	MagFilter = LINEAR;
	MipFilter = LINEAR;
	AddressU  = WRAP;
    AddressV  = WRAP;
};

sampler normalMap = sampler_state
{
	Texture = <gNormalMap>;
	MinFilter = ANISOTROPIC;
	MaxAnisotropy = 8;
	MagFilter = LINEAR;
	MipFilter = LINEAR;
	AddressU  = WRAP;
    AddressV  = WRAP;
};
 
struct OutputVS
{
    float4 posH      : POSITION0;
    float3 toEyeT    : TEXCOORD0;
    float3 lightDirT : TEXCOORD1;
    float2 tex0      : TEXCOORD2;
};

OutputVS NormalMapVS(float3 posL      : POSITION0, 
                     float3 tangentL  : TANGENT0,
                     float3 binormalL : BINORMAL0,
                     float3 normalL   : NORMAL0, 
                     float2 tex0      : TEXCOORD0)
{
    // Zero out our output.
	OutputVS outVS = (OutputVS)0;
	
	// Build TBN-basis.
	float3x3 TBN;
	TBN[0] = tangentL;
	TBN[1] = binormalL;
	TBN[2] = normalL;
	
	// Matrix transforms from object space to tangent space.
	float3x3 toTangentSpace = transpose(TBN);
	
	// Transform eye position to local space.
	float3 eyePosL = mul(float4(eyePos, 1.0f), gWorldInv);
	
	// Transform to-eye vector to tangent space.
	float3 toEyeL = eyePosL - posL;
	outVS.toEyeT = mul(toEyeL, toTangentSpace);
	
	// Transform light direction to tangent space.
	float3 lightDirL = mul(float4(gLight.dirW, 0.0f), gWorldInv).xyz;
	outVS.lightDirT  = mul(lightDirL, toTangentSpace);
	
	// Transform to homogeneous clip space.
	outVS.posH = mul(float4(posL, 1.0f), gWVP);
	
	// Pass on texture coordinates to be interpolated in rasterization.
	outVS.tex0 = tex0;
	
	// Done--return the output.
    return outVS;
}

float4 NormalMapPS(float3 toEyeT    : TEXCOORD6,
                   float3 lightDirT : TEXCOORD5,
                   float2 tex0      : TEXCOORD4) : COLOR
{
	// [adapted] TEXCOORD5 points from the surface to the light; the book's
	// lightDirT is the direction the light travels
	lightDirT = -lightDirT;

	// Interpolated normals can become unnormal--so normalize.
	toEyeT    = normalize(toEyeT);
	lightDirT = normalize(lightDirT);
	
	// Light vector is opposite the direction of the light.
	float3 lightVecT = -lightDirT;
	
	// Sample normal map.
	float3 normalT = tex2D(normalMap, tex0);
	
	// Expand from [0, 1] compressed interval to true [-1, 1] interval.
    normalT = 2.0f*normalT - 1.0f;
    
    // Make it a unit vector.
	normalT = normalize(normalT);
	
	// Compute the reflection vector.
	float3 r = reflect(-lightVecT, normalT);
	
	// Determine how much (if any) specular light makes it into the eye.
	float t  = pow(max(dot(r, toEyeT), 0.0f), shininess);
	
	// Determine the diffuse light intensity that strikes the vertex.
	float s = max(dot(lightVecT, normalT), 0.0f);
	
	// If the diffuse light intensity is low, kill the specular lighting term.
	// It doesn't look right to add specular light when the surface receives 
	// little diffuse light.
	if(s <= 0.0f)
	     t = 0.0f;
	
	// Compute the ambient, diffuse and specular terms separatly. 
	float3 spec = t*(kSpecular*lightColor);
	float3 diffuse = s*(kDiffuse*lightColor);
	float3 ambient = kAmbient;
	
	// Get the texture color.
	float4 texColor = tex2D(diffuseMap, tex0);
	
	// Combine the color from lighting with the texture color.
	float3 color = (ambient + diffuse)*texColor.rgb + spec;
	
	// Output the color and the alpha.
    return float4(color, gMtrl.diffuse.a*texColor.a);
}

technique NormalMapTech
{
    pass P0
    {
        // Specify the vertex and pixel shader associated with this pass.
        vertexShader = compile vs_2_0 NormalMapVS();
        pixelShader  = compile ps_2_0 NormalMapPS();
    }
}
