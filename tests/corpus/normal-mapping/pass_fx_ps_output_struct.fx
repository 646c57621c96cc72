// expect: pass
// note: the DirectX SDK's PS_OUTPUT struct with a COLOR0 member instead of a float4 return
// Reference solution, exercise 4.1 (normal mapping), Direct3D 9 effect file:
// world-space TBN built in the pixel shader, Blinn-Phong specular.
// Same formula as SPEC §2: n = normalize(TBN * (c * 2 - 1)), h = normalize(l + v),
// colour = kAmbient*albedo + kDiffuse*max(n.l, 0)*albedo*lightColor
//        + kSpecular*pow(max(n.h, 0), shininess)*lightColor.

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

struct PS_OUTPUT
{
    float4 color : COLOR0;
};

PS_OUTPUT PS(PS_INPUT input)
{
    // tangent frame -> world: columns T, B, N
    float3 T = normalize(input.worldTangent);
    float3 B = normalize(input.worldBitangent);
    float3 N = normalize(input.worldNormal);

    // normal from the normal map, [0,1] -> [-1,1]
    float3 nTS = tex2D(normalMap, input.uv).rgb * 2.0 - 1.0;
    float3 n = normalize(T * nTS.x + B * nTS.y + N * nTS.z);

    float3 l = normalize(lightPos - input.worldPos);
    float3 v = normalize(eyePos - input.worldPos);
    float3 h = normalize(l + v);

    float3 albedo = tex2D(diffuseMap, input.uv).rgb;

    float3 ambient  = kAmbient * albedo;
    float3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    float3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;

    PS_OUTPUT o;
    o.color = float4(ambient + diffuse + specular, 1.0);
    return o;
}

technique NormalMappingBlinn
{
    pass P0
    {
        PixelShader = compile ps_3_0 PS();
    }
}
