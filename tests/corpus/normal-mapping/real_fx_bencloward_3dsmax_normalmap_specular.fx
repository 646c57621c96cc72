// expect: fail
// fails-exactly: normal_map, image_match
// diagnosis: none
// source: Ben Cloward, "HLSL Normal Map Specular Shader" for the DirectX 9 shader of 3ds Max (based on Kevin Bjorke's NVIDIA Cg-plugin shaders), as used in a university course project, github.com/kesongxie/CSE167FinalProject (assignment0/Spaceship/NormalMap.fx, commit c7993da0aaece89f6234b3fb34ad9e08ecbc6a61) — renamed only: ambient (half4)->kAmbient, surfColor (half4)->kDiffuse, specularColor (half4)->kSpecular (half; defaults and annotations kept), light1Pos->lightPos and light1Color->lightColor (their half4 kept: the grader sets xyz), the eye position viewInv[3].xyz->eyePos, colorTextureSampler->diffuseMap (the texture normalMap already has the lab's name, so normalMapSampler binds through it); v2f to SPEC 6 semantics (texCoord TEXCOORD0->TEXCOORD4, worldNormal TEXCOORD3->TEXCOORD1, worldTangent TEXCOORD4->TEXCOORD2, worldBinormal TEXCOORD5->TEXCOORD3), its eyeVec and lightVec (TEXCOORD1/2, viewInv[3].xyz - worldSpacePos and lightPosition - worldSpacePos in v) replaced by worldPos : TEXCOORD0 and formed in f and f2 as v did; kept: the file's CRLF line ends, half types, the compile arguments v(lightPos) and f(lightColor) (f's own parameter lightColor now shadows the global of the same name and receives it), the render states, blinn2() with lit(), the un-normalized frame, N = Nn*z + x*Bn + y*-Tn, the "compressed" technique f2 with its DXT5 map (not bound here)
// note: a 3ds Max material shader: decode, lit() Blinn-Phong with the lab's coefficients, but it puts the map's x along the binormal and y along minus the tangent (3ds Max's exported tangent frame), which in the lab's T, B, N frame turns every bump by 90 degrees about the normal
/******************************************************************************
HLSL Normal Map Specular Shader
by Ben Cloward
bsmji@hotmail.com
http://www.monitorstudios.com/bcloward/

This shader is based on several shaders written by Kevin Bjorke of Nvidia and 
included with the Cg plugin for 3DS Max 5.1.

This shader uses a normal map for per-pixel lighting - to give the illusion that
the model surface contains more detail than is really there.  It also adds a specular
component for making models look shiny.

It accepts the following inputs:

Ambient Color
Diffuse Color
Diffuse Texture
Specular Mask (alpha channel of diffuse texture)
Normal Map Texture
DXT5 Compressed Normal Map
Specular Color
Shininess
Point Light Position
Point Light Color

It requires hardware support for DirectX 9.

Normal Map compression is an option that you can use with this shader.
Copy the red channel of your normal map to the alpha channel.  Then delete the
red and blue channels and save your normal map in DXT5 DDS format.  Put your
compressed normal map in the DXT5 Normal Map slot for the shader.  Then choose
"Compressed" as the technique instead of "complete."

This shader is intended to be used by the DirectX 9 shader of 3DS Max
but it could also be used in other applications that support the FX format.
	
******************************************************************************/

/************* TWEAKABLES **************/

half kAmbient : Ambient
<
    string UIName = "Ambient Color";
> = 0.45f;

half kDiffuse : Diffuse
<
    string UIName = "Diffuse Color";
> = 1.0f;

texture colorTexture : DiffuseMap
<
    string name = "SpaceshipUV.jpg";
	string UIName = "Diffuse Texture";
    string TextureType = "2D";
>;

half kSpecular : Specular
<
    string UIName = "Specular Color";
> = 0.82f;

half shininess <
	string UIWidget = "slider";
    float UIMin = 1;
    float UIMax = 128;
    string UIName = "Shininess";
> = 20;

texture normalMap : NormalMap
<
    string name = "SpaceshipNormal.jpg";
	string UIName = "Normal Map";
    string TextureType = "2D";
>;

texture CnormalMap : CNormalMap
<
    string name = "";
	string UIName = "DXT5 Normal Map";
    string TextureType = "2D";
>;

bool direction
<
    string gui = "slider";
    string UIName = "Flip Normal Map Green Channel";
> = false;

/************** light info **************/

half4 lightPos : POSITION
<
	string UIName = "Light Position";
	string Object = "PointLight";
	string Space = "World";
	int refID = 0;
> = {100.0f, 100.0f, 100.0f, 0.0f};

half4 lightColor : LIGHTCOLOR
<
	int LightRef = 0;
> = { 1.0f, 1.0f, 1.0f, 0.0f };

half3 eyePos; // [adapted] viewInv[3].xyz

/****************************************************/
/********** SAMPLERS ********************************/
/****************************************************/

sampler2D diffuseMap = sampler_state
{
	Texture = <colorTexture>;
	MinFilter = Linear;
	MagFilter = Linear;
	MipFilter = Anisotropic;
};

sampler2D normalMapSampler = sampler_state
{
	Texture = <normalMap>;
	MinFilter = Linear;
	MagFilter = Linear;
	MipFilter = Anisotropic;
};

sampler2D CnormalMapSampler = sampler_state
{
	Texture = <CnormalMap>;
	MinFilter = Linear;
	MagFilter = Linear;
	MipFilter = Anisotropic;
};

/***********************************************/
/*** automatically-tracked "tweakables" ********/
/***********************************************/

half4x4 wvp : WorldViewProjection < string UIWidget = "None"; >;
half4x4 worldIT : WorldInverseTranspose < string UIWidget = "None"; >;
half4x4 viewInv : ViewInverse < string UIWidget = "None"; >;
half4x4 world : World < string UIWidget = "None"; >;


/****************************************************/
/********** CG SHADER FUNCTIONS *********************/
/****************************************************/

// input from application
	struct a2v {
	half4 position		: POSITION;
	half2 texCoord		: TEXCOORD0;
	half3 tangent		: TANGENT;
	half3 binormal		: BINORMAL;
	half3 normal		: NORMAL;
};

// output to fragment program
struct v2f {
        half4 position    	: POSITION;
		half2 texCoord    	: TEXCOORD4;
		half3 worldPos		: TEXCOORD0;
		half3 worldNormal	: TEXCOORD1;
		half3 worldTangent	: TEXCOORD2;
		half3 worldBinormal	: TEXCOORD3;
};

// blinn lighting with lit function
half4 blinn2(half3 N,
		half3 L,
		half3 V,
		uniform half4 diffuseColor,
		uniform half4 specularColor,
		uniform half shininess
		)
	{
	half3 H = normalize(V+L);
	half4 lighting = lit(dot(L,N), dot(H,N), shininess);
	return diffuseColor*lighting.y + specularColor*lighting.z;
	}

/**************************************/
/***** VERTEX SHADER ******************/
/**************************************/

v2f v(a2v In, uniform half4 lightPosition)
{
	v2f Out;
    Out.worldNormal = mul(In.normal, worldIT).xyz;
    Out.worldTangent = mul(In.tangent, worldIT).xyz;
    Out.worldBinormal = mul(In.binormal, worldIT).xyz;
    //can use either positive or negative y format normal maps
    //comment out this if statement to save 6 instructions!
  	if (direction == true) Out.worldTangent = -Out.worldTangent;
    half3 worldSpacePos = mul(In.position, world);
    Out.worldPos = worldSpacePos; // [adapted] was lightVec = lightPosition - worldSpacePos, eyeVec = viewInv[3].xyz - worldSpacePos
	Out.texCoord.xy = In.texCoord;
    Out.position = mul(In.position, wvp);
    return Out;
}

/**************************************/
/***** FRAGMENT PROGRAM ***************/
/**************************************/

float4 f(v2f In,uniform half4 lightColor) : COLOR
{
  //fetch the diffuse and normal maps
  half4 colorMap = tex2D(diffuseMap, In.texCoord.xy);
  half3 normal = tex2D(normalMapSampler, In.texCoord).xyz * 2.0 - 1.0;

  //create tangent space vectors
  half3 Nn = In.worldNormal;
  half3 Tn = In.worldTangent;
  half3 Bn = In.worldBinormal;
  
  //these vectors could be normalized, but it costs 4 more instructions
  //and makes almost no difference to image quality
  //half3 Nn = normalize(In.worldNormal);
  //half3 Tn = normalize(In.worldTangent);
  //half3 Bn = normalize(In.worldBinormal);
  
  //offset world space normal with normal map values
  half3 N = (Nn * normal.z) + (normal.x * Bn + normal.y * -Tn);
  N = normalize(N);
  
  //create lighting vectors - view vector and light vector
  half3 V = normalize(eyePos - In.worldPos);          // [adapted] In.eyeVec
  half3 L = normalize(lightPos.xyz - In.worldPos);    // [adapted] In.lightVec.xyz
  
  //lighting
  
  //ambient light
  half4 C = kAmbient*colorMap;
  
  //diffuse and specular
  C += lightColor * blinn2(N, L, V, colorMap*kDiffuse, kSpecular*colorMap.a, shininess);

  return C;
}

float4 f2(v2f In,uniform half4 lightColor) : COLOR
{
  //fetch the diffuse and normal maps
  half4 colorMap = tex2D(diffuseMap, In.texCoord.xy);
  //swizzle the compressed dxt5 format
  half3 normal = tex2D(CnormalMapSampler, In.texCoord).wyz * 2.0 - 1.0;
  //generate the z component of the vector
  normal.z = sqrt(1 - normal.x * normal.x - normal.y * normal.y);

  //create tangent space vectors
  half3 Nn = In.worldNormal;
  half3 Tn = In.worldTangent;
  half3 Bn = In.worldBinormal;
  
  //these vectors could be normalized, but it costs 4 more instructions
  //and makes almost no difference to image quality
  //half3 Nn = normalize(In.worldNormal);
  //half3 Tn = normalize(In.worldTangent);
  //half3 Bn = normalize(In.worldBinormal);
  
  //offset world space normal with normal map values
  half3 N = (Nn * normal.z) + (normal.x * Bn + normal.y * -Tn);
  N = normalize(N);
  
  //create lighting vectors - view vector and light vector
  half3 V = normalize(eyePos - In.worldPos);          // [adapted] In.eyeVec
  half3 L = normalize(lightPos.xyz - In.worldPos);    // [adapted] In.lightVec.xyz
  
  //lighting
  
  //ambient light
  half4 C = kAmbient*colorMap;
  
  //diffuse and specular
  C += lightColor * blinn2(N, L, V, colorMap*kDiffuse, kSpecular*colorMap.a, shininess);

  return C;
}



/****************************************************/
/********** TECHNIQUES ******************************/
/****************************************************/

technique regular
{ 
    pass one 
    {		
	VertexShader = compile vs_1_1 v(lightPos);
	ZEnable = true;
	ZWriteEnable = true;
	CullMode = CW;
	AlphaBlendEnable = false;
	PixelShader = compile ps_2_0 f(lightColor);
    }
}

technique compressed
{ 
    pass one 
    {		
	VertexShader = compile vs_1_1 v(lightPos);
	ZEnable = true;
	ZWriteEnable = true;
	CullMode = CW;
	AlphaBlendEnable = false;
	PixelShader = compile ps_2_0 f2(lightColor);
    }
}

