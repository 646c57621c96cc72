// expect: pass
// note: Direct3D 10 style with globals (no cbuffer), the shadow test in a helper taking the Texture2D and SamplerState as parameters, early return of the ambient colour in shadow, entry point PS

float  xMaxDepth;
float3 lightPos;
float3 lightDir;
float  spotCosOuter;
float  spotCosInner;
float3 lightColor;
float  kAmbient;
float  kDiffuse;

Texture2D diffuseMap;
Texture2D shadowMap;
SamplerState wrapSampler;
SamplerState clampSampler
{
    Filter = MIN_MAG_MIP_POINT;
    AddressU = Clamp;
    AddressV = Clamp;
};

bool InShadow(Texture2D map, SamplerState s, float4 clipPos, float depth)
{
    float2 ndc = clipPos.xy / clipPos.w;
    float2 texCoord = float2(ndc.x * 0.5 + 0.5, ndc.y * -0.5 + 0.5);
    return map.Sample(s, texCoord).x < depth - 0.01;
}

float4 PS(float3 worldPos     : TEXCOORD0,
          float3 worldNormal  : TEXCOORD1,
          float2 uv           : TEXCOORD2,
          float4 lightClipPos : TEXCOORD3,
          float4 viewPosLight : TEXCOORD4) : SV_Target
{
    float3 albedo = diffuseMap.Sample(wrapSampler, uv).rgb;
    float3 ambient = kAmbient * albedo;
    if (InShadow(shadowMap, clampSampler, lightClipPos, viewPosLight.z / xMaxDepth))
        return float4(ambient, 1.0);

    float3 n = normalize(worldNormal);
    float3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    return float4(ambient + kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor, 1.0);
}
