// expect: fail
// fails: normal_map, image_match
// note: Direct3D 10 style; the decoded tangent-space normal is lit with WORLD-space l and v (no TBN, no mul): right only on the face whose tangent frame is the world axes

cbuffer Params
{
    float3 lightPos;
    float3 eyePos;
    float3 lightColor;
    float  kAmbient;
    float  kDiffuse;
    float  kSpecular;
    float  shininess;
};

Texture2D    diffuseMap;
Texture2D    normalMap;
SamplerState linearWrap;

struct PSInput
{
    float3 worldPos : TEXCOORD0;
    float2 uv       : TEXCOORD4;
};

float4 main(PSInput input) : SV_Target
{
    float3 n = normalize(normalMap.Sample(linearWrap, input.uv).rgb * 2.0 - 1.0);
    float3 l = normalize(lightPos - input.worldPos);
    float3 v = normalize(eyePos - input.worldPos);
    float3 h = normalize(l + v);
    float3 albedo = diffuseMap.Sample(linearWrap, input.uv).rgb;

    float3 ambient  = kAmbient * albedo;
    float3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    float3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    return float4(ambient + diffuse + specular, 1.0);
}
