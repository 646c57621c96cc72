// expect: fail
// known: specular is reported not measured because normal_map failed (its relief is halved), where this header expects it to fail on its own (its extra n.l factor)
// fails-exactly: base_lighting, normal_map, specular, image_match
// diagnosis: none
// source: NVIDIA's FX Composer bump/reflection/Phong material in its self-contained vvvv port ("@author:desaxismundi ... @credits:copyright nVidia corporation", stored corpus file id 44362015269; its pixel shader is NVIDIA's shader-library one, stored corpus file id 1535067743, but for the sign of the reflection vector) — renamed only: lPos->lightPos, lCol->lightColor (its float4 and :COLOR semantic kept), AmbiCol->kAmbient (float), Ks->kSpecular, SpecExpon->shininess, ColorSampler->diffuseMap, NormalSampler->normalMap (textures ColorTexture/NormalTexture kept), the eye position tVI[3].xyz->eyePos; vs2ps to SPEC 6 semantics (UV TEXCOORD0->TEXCOORD4, WorldNormal TEXCOORD2->TEXCOORD1, WorldTangent TEXCOORD3->TEXCOORD2, WorldBinormal TEXCOORD4->TEXCOORD3), its LightVec (TEXCOORD1, lPos - Pw) and WorldView (TEXCOORD5, normalize(eye - Pw)) replaced by WorldPos : TEXCOORD0 and formed in the pixel shader as the vertex shader did (the vertex shader writes WorldPos instead); Bump (1.0), Kr (0.5) and the environment cube EnvTexture/EnvSampler have no counterpart and stay the file's own (the cube map is not bound by the grader)
// note: the FX Composer idiom Bump * (c - 0.5) added as N + x*T + y*B halves every bump at Bumpiness 1 (c - 0.5 is half the decoded normal); lit(n.l, n.h, m) with the specular written litV.y * litV.z (an extra n.l on the Blinn lobe); the diffuse is litV.y * LightColor with no diffuse coefficient
//@author:desaxismundi
//@tags:bump,reflection,phong,material
//@credits:copyright nVidia corporation

//transforms
float4x4 tWIT:WorldInverseTranspose;
float4x4 tWVP:WorldViewProjection;
float4x4 tW:World;
float4x4 tVI:ViewInverse;

//material properties
float3 lightPos <string UINam="Light Position";> ={-0.5,2.0,1.25};
float4 lightColor:COLOR <string UIName="Light Color";> ={1.0,1.0,1.0,1};
float kAmbient <string UIName="Ambient Light Color";> =0.07;
float kSpecular <string UIName="Specular";float UIMin=0.0;float UIMax=1.0;> =.4;
float shininess <string UIName="Specular Power";float UIMin=1.0;float UIMax=128.0;> =55;
float Bump <string UIName="Bumpiness";float UIMin=0.0;float UIMax=3.0;float UIStep=0.01;> =1;
float Kr <string UIName="Reflection Strength";float UIMin=0.0;float UIMax=1.0;float UIStep=0.01;> =.5;
float3 eyePos; // [adapted] tVI[3].xyz, the eye position in the view inverse

//samplers
texture ColorTexture;
sampler2D diffuseMap=sampler_state{Texture=(ColorTexture);MinFilter=Linear;MipFilter=Linear;MagFilter=Linear;AddressU=Wrap;AddressV=Wrap;}; 
texture NormalTexture;
sampler2D normalMap=sampler_state{Texture=(NormalTexture);MinFilter=Linear;MipFilter=Linear;MagFilter=Linear;AddressU=Wrap;AddressV=Wrap;}; 
texture EnvTexture;
samplerCUBE EnvSampler=sampler_state {Texture=(EnvTexture);MagFilter=Linear;MinFilter=Linear;MipFilter=Linear;AddressU=Clamp;AddressV=Clamp;AddressW=Clamp;};

struct vs2ps{
    float4 HPosition:POSITION;
    float2 UV:TEXCOORD4;
    float3 WorldPos:TEXCOORD0;
    float3 WorldNormal:TEXCOORD1;
    float3 WorldTangent:TEXCOORD2;
    float3 WorldBinormal:TEXCOORD3;
};
 
vs2ps vs(
	float3 Position:POSITION,
	float4 UV:TEXCOORD0,
	float4 Normal:NORMAL,
	float4 Tangent:TANGENT0,
	float4 Binormal:BINORMAL0)
{
    vs2ps OUT=(vs2ps)0;
    OUT.WorldNormal = mul(Normal,tWIT).xyz;
    OUT.WorldTangent = mul(Tangent,tWIT).xyz;
    OUT.WorldBinormal = mul(Binormal,tWIT).xyz;
    float4 Po = float4(Position.xyz,1);
    float3 Pw = mul(Po,tW).xyz;
    OUT.WorldPos = Pw; // [adapted] was LightVec = lPos-Pw and WorldView = normalize(tVI[3].xyz-Pw)
    OUT.UV = UV.xy;
    OUT.HPosition = mul(Po,tWVP);
    return OUT;
}

void PhongShading(vs2ps IN,float3 LightColor,float3 Nn,float3 Ln,float3 Vn,out float3 DiffuseContrib,out float3 SpecularContrib){
    float3 Hn = normalize(Vn+Ln);
    float4 litV = lit(dot(Ln,Nn),dot(Hn,Nn),shininess);
    DiffuseContrib = litV.y*LightColor;
    SpecularContrib = litV.y*litV.z*kSpecular*LightColor;
}

float4 ps(vs2ps IN):COLOR{
    float3 diffContrib;
    float3 specContrib;
    float3 Ln = normalize(lightPos-IN.WorldPos);  // [adapted] IN.LightVec
    float3 Vn = normalize(eyePos-IN.WorldPos);    // [adapted] IN.WorldView
    float3 Nn = normalize(IN.WorldNormal);
    float3 Tn = normalize(IN.WorldTangent);
    float3 Bn = normalize(IN.WorldBinormal);
    float3 bump = Bump * (tex2D(normalMap,IN.UV).rgb - float3(.5,.5,.5));
    Nn = Nn + bump.x*Tn + bump.y*Bn;
    Nn = normalize(Nn);
	PhongShading(IN,lightColor,Nn,Ln,Vn,diffContrib,specContrib);
    float3 diffuseColor = tex2D(diffuseMap,IN.UV).rgb;
    float3 result = specContrib+(diffuseColor*(diffContrib+kAmbient));
    float3 R = reflect(Vn,Nn);
    float3 reflColor = Kr * texCUBE(EnvSampler,R.xyz).rgb;
    result += diffuseColor*reflColor;
    return float4(result,1);
}

technique Main {pass p0{VertexShader=compile vs_3_0 vs();PixelShader=compile ps_3_0 ps();}}

