// expect: fail
// fails: compiles
// status: compile_error
// note: GLSL habits in the D3D9 effect file (vec3, texture(), mat3 and the * operator for the TBN): HLSL knows none of them, does not compile

float3 lightPos;
float3 eyePos;
float3 lightColor;
float  kAmbient;
float  kDiffuse;
float  kSpecular;
float  shininess;

texture diffuseTex;
sampler2D diffuseMap = sampler_state
{
    Texture   = <diffuseTex>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Linear;
    AddressU  = Wrap;
    AddressV  = Wrap;
};

texture normalTex;
sampler2D normalMap = sampler_state
{
    Texture   = <normalTex>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Linear;
    AddressU  = Wrap;
    AddressV  = Wrap;
};

struct PS_INPUT
{
    float3 worldPos       : TEXCOORD0;
    float3 worldNormal    : TEXCOORD1;
    float3 worldTangent   : TEXCOORD2;
    float3 worldBitangent : TEXCOORD3;
    float2 uv             : TEXCOORD4;
    float3 lightDirTS     : TEXCOORD5;
    float3 viewDirTS      : TEXCOORD6;
};

float4 PS(PS_INPUT input) : COLOR0
{
    mat3 TBN = mat3(normalize(input.worldTangent), normalize(input.worldBitangent), normalize(input.worldNormal));
    vec3 n = normalize(TBN * (texture(normalMap, input.uv).rgb * 2.0 - 1.0));

    float3 l = normalize(lightPos - input.worldPos);
    float3 v = normalize(eyePos - input.worldPos);
    float3 h = normalize(l + v);
    float3 albedo = tex2D(diffuseMap, input.uv).rgb;

    float3 ambient  = kAmbient * albedo;
    float3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    float3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    return float4(ambient + diffuse + specular, 1.0);
}

technique NormalMapping
{
    pass P0
    {
        PixelShader = compile ps_3_0 PS();
    }
}
