// expect: fail
// fails: specular_view_dependent
// note: D3D9 effect, tangent-space Blinn-Phong with the viewer fixed at v = (0,0,1) (the lab footnote's shortcut), so the highlight does not move with the camera: the HLSL twin of fail_view_constant_ts.frag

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
    float3 n = normalize(tex2D(normalMap, input.uv).rgb * 2.0 - 1.0);
    float3 l = normalize(input.lightDirTS);
    float3 v = float3(0.0, 0.0, 1.0);          // we look at the surface head-on in tangent space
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
