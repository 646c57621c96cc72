// expect: pass
// note: D3D9 effect file as the lab hands it out (texture + sampler_state, tex2D, technique): world-space TBN as a float3x3 with rows T, B, N applied by mul(nTS, TBN), Blinn-Phong, saturate for the clamps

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
};

float4 PS(PS_INPUT input) : COLOR0
{
    // rows T, B, N: a row vector times this matrix is nTS.x*T + nTS.y*B + nTS.z*N
    float3x3 TBN = float3x3(normalize(input.worldTangent),
                            normalize(input.worldBitangent),
                            normalize(input.worldNormal));
    float3 nTS = tex2D(normalMap, input.uv).rgb * 2.0f - 1.0f;
    float3 n = normalize(mul(nTS, TBN));

    float3 l = normalize(lightPos - input.worldPos);
    float3 v = normalize(eyePos - input.worldPos);
    float3 h = normalize(l + v);
    float3 albedo = tex2D(diffuseMap, input.uv).rgb;

    float3 color = kAmbient * albedo
                 + kDiffuse * saturate(dot(n, l)) * albedo * lightColor
                 + kSpecular * pow(saturate(dot(n, h)), shininess) * lightColor;
    return float4(color, 1.0f);
}

technique NormalMapping
{
    pass P0
    {
        PixelShader = compile ps_3_0 PS();
    }
}
