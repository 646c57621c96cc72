// expect: fail
// fails: shadow_placement
// note: Direct3D 10 style, lightClipPos.xy mapped to [0,1] (with the correct -y) but never divided by w: the lookup lands in the wrong texel, mostly off the map

cbuffer ShadowParams
{
    float3 lightPos;
    float  xMaxDepth;
    float3 lightDir;
    float  spotCosOuter;
    float3 lightColor;
    float  spotCosInner;
    float  kAmbient;
    float  kDiffuse;
};

Texture2D    diffuseMap;
Texture2D    shadowMap;
SamplerState linearSampler;
SamplerState pointSampler;

struct PSInput
{
    float3 worldPos     : TEXCOORD0;
    float3 worldNormal  : TEXCOORD1;
    float2 uv           : TEXCOORD2;
    float4 lightClipPos : TEXCOORD3;
    float4 viewPosLight : TEXCOORD4;
};

float4 main(PSInput input) : SV_Target
{
    float3 n = normalize(input.worldNormal);
    float3 l = normalize(lightPos - input.worldPos);
    float3 albedo = diffuseMap.Sample(linearSampler, input.uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner,
                            dot(normalize(input.worldPos - lightPos), lightDir));

    float3 ambient = kAmbient * albedo;
    float3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    float2 shadowUV = input.lightClipPos.xy * float2(0.5, -0.5) + 0.5;
    float stored = shadowMap.Sample(pointSampler, shadowUV).x;
    if (stored >= input.viewPosLight.z / xMaxDepth - 0.01)
        return float4(ambient + diffuse, 1.0);
    else
        return float4(ambient, 1.0);
}
