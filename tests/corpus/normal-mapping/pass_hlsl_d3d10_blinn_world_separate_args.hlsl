// expect: pass
// note: Direct3D 10 style with the inputs as separate semantic-bound parameters (no struct), Blinn-Phong in world space, TBN applied by hand as T*x + B*y + N*z, entry point PS, uniforms in a cbuffer

cbuffer Material
{
    float kAmbient;
    float kDiffuse;
    float kSpecular;
    float shininess;
};

cbuffer Light
{
    float3 lightPos;
    float3 lightColor;
    float3 eyePos;
};

Texture2D    diffuseMap;
Texture2D    normalMap;
SamplerState samp;

float4 PS(float3 worldPos       : TEXCOORD0,
          float3 worldNormal    : TEXCOORD1,
          float3 worldTangent   : TEXCOORD2,
          float3 worldBitangent : TEXCOORD3,
          float2 uv             : TEXCOORD4) : SV_Target
{
    float3 T = normalize(worldTangent);
    float3 B = normalize(worldBitangent);
    float3 N = normalize(worldNormal);
    float3 c = normalMap.Sample(samp, uv).rgb;
    float3 nTS = 2.0 * c - 1.0;
    float3 n = normalize(T * nTS.x + B * nTS.y + N * nTS.z);

    float3 l = normalize(lightPos - worldPos);
    float3 v = normalize(eyePos - worldPos);
    float3 h = normalize(l + v);
    float3 albedo = diffuseMap.Sample(samp, uv).rgb;

    float diff = max(dot(n, l), 0.0);
    float spec = pow(max(dot(n, h), 0.0), shininess);
    float3 color = albedo * (kAmbient + kDiffuse * diff * lightColor) + kSpecular * spec * lightColor;
    return float4(color, 1.0);
}
