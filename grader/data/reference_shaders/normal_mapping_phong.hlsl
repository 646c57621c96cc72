// Reference solution, exercise 4.1 (normal mapping), Direct3D 10+ style:
// lighting in tangent space with lightDirTS/viewDirTS, Phong specular.
// Same formula as SPEC §2: n = normalize(c * 2 - 1), r = reflect(-l, n),
// colour = kAmbient*albedo + kDiffuse*max(n.l, 0)*albedo*lightColor
//        + kSpecular*pow(max(r.v, 0), shininess)*lightColor.

cbuffer Lighting
{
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
    float2 uv         : TEXCOORD4;
    float3 lightDirTS : TEXCOORD5;
    float3 viewDirTS  : TEXCOORD6;
};

float4 main(PSInput input) : SV_Target
{
    float3 n = normalize(normalMap.Sample(linearWrap, input.uv).rgb * 2.0 - 1.0);
    float3 l = normalize(input.lightDirTS);
    float3 v = normalize(input.viewDirTS);
    float3 r = reflect(-l, n);

    float3 albedo = diffuseMap.Sample(linearWrap, input.uv).rgb;

    float3 ambient  = kAmbient * albedo;
    float3 diffuse  = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;
    float3 specular = kSpecular * pow(max(dot(r, v), 0.0), shininess) * lightColor;

    return float4(ambient + diffuse + specular, 1.0);
}
