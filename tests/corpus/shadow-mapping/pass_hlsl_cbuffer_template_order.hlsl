// expect: pass
// note: D3D10-style cbuffer holding the template's globals in their own order (a float3 right after a float): glslang packs it by HLSL rules, which SPIRV-Cross cannot write as GLSL 3.30 unless the grader unwraps the cbuffer
// the shadow_mapping.fx template's globals, in the same order, moved into a cbuffer
cbuffer ShadowParams
{
    float  xMaxDepth;
    float3 lightPos;
    float3 lightDir;
    float  spotCosOuter;
    float  spotCosInner;
    float3 lightColor;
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

    float2 shadowUV = float2(0.5, -0.5) * input.lightClipPos.xy / input.lightClipPos.w + 0.5;
    float stored = shadowMap.Sample(pointSampler, shadowUV).x;
    if (stored >= input.viewPosLight.z / xMaxDepth - 0.01)
        return float4(ambient + diffuse, 1.0);
    return float4(ambient, 1.0);
}
