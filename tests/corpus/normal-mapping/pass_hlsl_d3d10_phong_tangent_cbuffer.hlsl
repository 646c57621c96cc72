// expect: pass
// note: Direct3D 10 style (Texture2D + SamplerState, .Sample, SV_Target), every uniform in a cbuffer with register(b0), Phong with reflect() in tangent space using lightDirTS/viewDirTS, entry point main

cbuffer PerFrame : register(b0)
{
    float3 lightPos;
    float  kAmbient;
    float3 eyePos;
    float  kDiffuse;
    float3 lightColor;
    float  kSpecular;
    float  shininess;
};

Texture2D    diffuseMap : register(t0);
Texture2D    normalMap  : register(t1);
SamplerState linearSampler : register(s0);

struct PSIn
{
    float2 uv         : TEXCOORD4;
    float3 lightDirTS : TEXCOORD5;
    float3 viewDirTS  : TEXCOORD6;
};

float4 main(PSIn i) : SV_Target
{
    float3 n = normalize(normalMap.Sample(linearSampler, i.uv).xyz * 2.0 - 1.0);
    float3 l = normalize(i.lightDirTS);
    float3 v = normalize(i.viewDirTS);
    float3 r = reflect(-l, n);
    float3 albedo = diffuseMap.Sample(linearSampler, i.uv).rgb;

    float3 ambient  = kAmbient * albedo;
    float3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    float3 specular = kSpecular * pow(max(dot(r, v), 0.0), shininess) * lightColor;
    return float4(ambient + diffuse + specular, 1.0);
}
