// expect: fail
// fails: specular, specular_view_dependent, image_match
// note: Direct3D 10 style, normal mapping done right with a world-space TBN and mul(), but the specular term is computed and never added to the returned colour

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
    float3 worldPos       : TEXCOORD0;
    float3 worldNormal    : TEXCOORD1;
    float3 worldTangent   : TEXCOORD2;
    float3 worldBitangent : TEXCOORD3;
    float2 uv             : TEXCOORD4;
};

float4 main(PSInput input) : SV_Target
{
    float3x3 TBN = float3x3(normalize(input.worldTangent),
                            normalize(input.worldBitangent),
                            normalize(input.worldNormal));
    float3 n = normalize(mul(normalMap.Sample(linearWrap, input.uv).rgb * 2.0 - 1.0, TBN));

    float3 l = normalize(lightPos - input.worldPos);
    float3 v = normalize(eyePos - input.worldPos);
    float3 h = normalize(l + v);
    float3 albedo = diffuseMap.Sample(linearWrap, input.uv).rgb;

    float3 ambient  = kAmbient * albedo;
    float3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    float3 specular = kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor;
    return float4(ambient + diffuse, 1.0);
}
