// expect: fail
// fails: normal_map, image_match
// note: D3D9 effect; the tex2D colour is used as the normal without *2-1 (every normal leans towards +T+B), otherwise a correct world-space Blinn-Phong: the HLSL twin of fail_no_decode.frag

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
    float3x3 TBN = float3x3(normalize(input.worldTangent),
                            normalize(input.worldBitangent),
                            normalize(input.worldNormal));
    float3 n = normalize(mul(tex2D(normalMap, input.uv).rgb, TBN));   // normal straight from the texture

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
