// expect: pass
// note: Direct3D 10 style (Texture2D + SamplerState, .Sample, SV_Target), uniforms in a cbuffer, bias matrix applied with mul(matrix, column vector) and a manual divide by w, visibility 0/1 from step() multiplying the diffuse only

cbuffer ShadowParams : register(b0)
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

Texture2D    diffuseMap : register(t0);
Texture2D    shadowMap  : register(t1);
SamplerState linearSampler : register(s0);
SamplerState pointClamp    : register(s1);

struct PSInput
{
    float3 worldPos     : TEXCOORD0;
    float3 worldNormal  : TEXCOORD1;
    float2 uv           : TEXCOORD2;
    float4 lightClipPos : TEXCOORD3;
    float4 viewPosLight : TEXCOORD4;
};

// column-vector convention: mul(M, p); row 2 has the -0.5 for Direct3D's downward v
static const float4x4 bias = {
    0.5f,  0.0f, 0.0f, 0.5f,
    0.0f, -0.5f, 0.0f, 0.5f,
    0.0f,  0.0f, 1.0f, 0.0f,
    0.0f,  0.0f, 0.0f, 1.0f
};

float4 main(PSInput input) : SV_Target
{
    float3 n = normalize(input.worldNormal);
    float3 l = normalize(lightPos - input.worldPos);
    float3 albedo = diffuseMap.Sample(linearSampler, input.uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner,
                            dot(normalize(input.worldPos - lightPos), lightDir));

    float4 st = mul(bias, input.lightClipPos);
    float stored = shadowMap.Sample(pointClamp, st.xy / st.w).r;
    float visibility = step(input.viewPosLight.z / xMaxDepth - 0.01, stored);

    float3 ambient = kAmbient * albedo;
    float3 diffuse = kDiffuse * saturate(dot(n, l)) * spot * albedo * lightColor;
    return float4(ambient + visibility * diffuse, 1.0);
}
