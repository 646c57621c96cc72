// expect: fail
// known: normal_map fails (7.5 times the template's error, 21 before its fit allowed a light that falls off) and specular is then not measured: with the falloff absorbed the course's N + x*T + y*B with lerp(BUMP_SMOOTH, n, bumpiness), its unnormalised half vector and the 67 / d intensity still leave shading the right normal does not explain
// fails-exactly: base_lighting, specular, image_match
// diagnosis: none
// source: TgcViewer, the framework of the UTN-FRBA course "Tecnicas de Graficos por Computadora", TgcViewer/Examples/Media/Shaders/BumpMapping.fx (github.com/tgc-utn/tgc-viewer, commit 272a186241954d576654c8a3838a3e4e58a698cf) — renamed only: lightPosition->lightPos, eyePosition->eyePos (both kept float4), materialAmbientColor->kAmbient, materialDiffuseColor.rgb->kDiffuse (the float4 materialDiffuseColor stays for the output alpha), materialSpecularColor->kSpecular, materialSpecularExp->shininess (lightColor, diffuseMap, normalMap already have the lab's names); PS_INPUT to SPEC 6 semantics (Texcoord->TEXCOORD4, WorldPosition->TEXCOORD0, WorldNormal->TEXCOORD1, WorldTangent->TEXCOORD2, WorldBinormal->TEXCOORD3), its world-space LightVec and HalfAngleVec (TEXCOORD5/6) computed at the top of the pixel shader exactly as vs_general does (lightPosition.xyz - WorldPosition, and viewVector + LightVec with viewVector = eyePosition.xyz - WorldPosition); lightIntensity, lightAttenuation and bumpiness, which the lab has no counterpart for, stay the file's own uniforms with the start values of the course's bump-mapping example modifiers as defaults (20, 0.3, 1); kept: the file's CRLF line ends, lerp(BUMP_SMOOTH, n, bumpiness), Nn + n.x*Tn + n.y*Bn, intensity = lightIntensity / (distance * lightAttenuation) on every term, the float3 n_dot_l with the vector ?: gate, Blinn with the half vector of the unnormalized L and V
// note: a course's example shader: the map is decoded and put in the right frame the NVIDIA way (N + x*T + y*B, z taken as 1: close to the TBN product on this map), the specular is gated Blinn, but a 1/d light intensity of its own (about 15 here) scales ambient, diffuse and specular, and the half vector is normalize(V + L) of unnormalized vectors
/*
* Shader utilizado para efecto de BumpMapping sobre un TgcMesh.
* Solo soporta TgcMesh con RenderType del tipo DIFFUSE_MAP
* Tiene una sola technique: BumpMappingTechnique
*/


/**************************************************************************************/
/* Variables comunes */
/**************************************************************************************/

//Matrices de transformacion
float4x4 matWorld; //Matriz de transformacion World
float4x4 matWorldView; //Matriz World * View
float4x4 matWorldViewProj; //Matriz World * View * Projection
float4x4 matInverseTransposeWorld; //Matriz Transpose(Invert(World))

//Textura para DiffuseMap
texture texDiffuseMap;
sampler2D diffuseMap = sampler_state
{
	Texture = (texDiffuseMap);
	ADDRESSU = WRAP;
	ADDRESSV = WRAP;
	MINFILTER = LINEAR;
	MAGFILTER = LINEAR;
	MIPFILTER = LINEAR;
};

//Textura utilizada para BumpMapping
texture texNormalMap;
sampler2D normalMap = sampler_state
{
	Texture = (texNormalMap);
	ADDRESSU = WRAP;
	ADDRESSV = WRAP;
	MINFILTER = LINEAR;
	MAGFILTER = LINEAR;
	MIPFILTER = LINEAR;
};

//Material del mesh
float3 materialEmissiveColor; //Color RGB
float kAmbient; //Color RGB
float4 materialDiffuseColor; //Color ARGB (tiene canal Alpha)
float kDiffuse; // [adapted] materialDiffuseColor.rgb
float kSpecular; //Color RGB
float shininess; //Exponente de specular

//Parametros de la Luz
float3 lightColor; //Color RGB de la luz
float4 lightPos; //Posicion de la luz
float4 eyePos; //Posicion de la camara
float lightIntensity = 20; //Intensidad de la luz
float lightAttenuation = 0.3; //Factor de atenuacion de la luz


//Intensidad de efecto Bump
float bumpiness = 1;
const float3 BUMP_SMOOTH = { 0.5f, 0.5f, 1.0f };

//Factor de reflexion
float reflection;



/**************************************************************************************/
/* BumpMappingTechnique */
/**************************************************************************************/


//Input del Vertex Shader
struct VS_INPUT 
{
	float4 Position : POSITION0;
	float3 Normal :   NORMAL0;
	float4 Color : COLOR;
	float2 Texcoord : TEXCOORD0;
	float3 Tangent : TANGENT0;
	float3 Binormal : BINORMAL0;
};

//Output del Vertex Shader
struct VS_OUTPUT 
{
	float4 Position : POSITION0;
	float2 Texcoord : TEXCOORD0;
	float3 WorldPosition : TEXCOORD1;
	float3 WorldNormal : TEXCOORD2;
    float3 WorldTangent	: TEXCOORD3;
    float3 WorldBinormal : TEXCOORD4;
	float3 LightVec	: TEXCOORD5;
	float3 HalfAngleVec	: TEXCOORD6;
};

//Vertex Shader
VS_OUTPUT vs_general(VS_INPUT input)
{
	VS_OUTPUT output;

	//Proyectar posicion
	output.Position = mul(input.Position, matWorldViewProj);

	//Las Coordenadas de textura quedan igual
	output.Texcoord = input.Texcoord;
	
	//Posicion pasada a World-Space
	output.WorldPosition = mul(input.Position, matWorld).xyz;
	
	//Pasar normal, tangent y binormal a World-Space
	output.WorldNormal = mul(input.Normal, matInverseTransposeWorld).xyz;
    output.WorldTangent = mul(input.Tangent, matInverseTransposeWorld).xyz;
    output.WorldBinormal = mul(input.Binormal, matInverseTransposeWorld).xyz;
	
	//LightVec (L): vector que va desde el vertice hacia la luz. Usado en Diffuse y Specular
	output.LightVec = lightPos.xyz - output.WorldPosition;
	
	//ViewVec (V): vector que va desde el vertice hacia la camara.
	float3 viewVector = eyePos.xyz - output.WorldPosition;
	
	//HalfAngleVec (H): vector de reflexion simplificado de Phong-Blinn (H = |V + L|). Usado en Specular
	output.HalfAngleVec = viewVector + output.LightVec;
	
	
	return output;
}


//Input del Pixel Shader
struct PS_INPUT 
{
	float2 Texcoord : TEXCOORD4;
	float3 WorldPosition : TEXCOORD0;
	float3 WorldNormal : TEXCOORD1;
    float3 WorldTangent	: TEXCOORD2;
    float3 WorldBinormal : TEXCOORD3;
};

	

//Pixel Shader
float4 ps_general(PS_INPUT input) : COLOR0
{      
	// [adapted] LightVec and HalfAngleVec as vs_general computes them
	float3 LightVec = lightPos.xyz - input.WorldPosition;
	float3 HalfAngleVec = (eyePos.xyz - input.WorldPosition) + LightVec;

	//Normalizar vectores
	float3 Nn = normalize(input.WorldNormal);
	float3 Ln = normalize(LightVec);
	float3 Hn = normalize(HalfAngleVec);
	float3 Tn = normalize(input.WorldTangent);
    float3 Bn = normalize(input.WorldBinormal);
	
	//Calcular intensidad de luz, con atenuacion por distancia
	float distAtten = length(lightPos.xyz - input.WorldPosition) * lightAttenuation;
	float intensity = lightIntensity / distAtten; //Dividimos intensidad sobre distancia (lo hacemos lineal pero tambien podria ser i/d^2)
	
	//Obtener texel de la textura
	float4 texelColor = tex2D(diffuseMap, input.Texcoord);
	
	//Obtener normal de normalMap y ajustar rango de [0, 1] a [-1, 1]
	float3 bumpNormal = tex2D(normalMap, input.Texcoord).rgb;
	bumpNormal = (bumpNormal * 2.0f) - 1.0f;
	
	//Suavizar con bumpiness
	bumpNormal = lerp(BUMP_SMOOTH, bumpNormal, bumpiness);
	
	//Pasar de Tangent-Space a World-Space
	bumpNormal = Nn + bumpNormal.x * Tn + bumpNormal.y * Bn;
	bumpNormal = normalize(bumpNormal);
	
	//Componente Ambient
	float3 ambientLight = intensity * lightColor * kAmbient;
	
	//Componente Diffuse: N dot L, usando normal de NormalMap
	float3 n_dot_l = dot(bumpNormal, Ln);
	float3 diffuseLight = intensity * lightColor * kDiffuse * max(0.0, n_dot_l); //Controlamos que no de negativo
	
	//Componente Specular: (N dot H)^exp, usando normal de NormalMap
	float3 n_dot_h = dot(bumpNormal, Hn);
	float3 specularLight = n_dot_l <= 0.0
			? float3(0.0, 0.0, 0.0)
			: (intensity * lightColor * kSpecular * pow(max( 0.0, n_dot_h), shininess));
	
	/* Color final: modular (Emissive + Ambient + Diffuse) por el color de la textura, y luego sumar Specular.
	   El color Alpha sale del diffuse material */
	float4 finalColor = float4((materialEmissiveColor + ambientLight + diffuseLight) * texelColor + specularLight, materialDiffuseColor.a);
	
	
	return finalColor;
}

/*
* Technique de BumpMapping
*/
technique BumpMappingTechnique
{
   pass Pass_0
   {
	  VertexShader = compile vs_2_0 vs_general();
	  PixelShader = compile ps_2_0 ps_general();
   }

}
