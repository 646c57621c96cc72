// expect: pass
// note: D3D9 effect with the entry point named only by the technique (compile ps_2_0 NormalMapPS), Phong in world space with the specular zeroed where n.l <= 0, lerp/step instead of an if, float globals with default values

float3 lightPos   = float3(0.0f, 3.0f, 2.0f);
float3 eyePos;
float3 lightColor = float3(1.0f, 1.0f, 1.0f);
float  kAmbient   = 0.1f;
float  kDiffuse   = 0.8f;
float  kSpecular  = 0.5f;
float  shininess  = 32.0f;

texture DiffuseTexture;
sampler diffuseMap = sampler_state
{
    Texture = <DiffuseTexture>;
    MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
};

texture NormalTexture;
sampler normalMap = sampler_state
{
    Texture = <NormalTexture>;
    MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
};

struct VS_OUTPUT
{
    float3 Pos      : TEXCOORD0;
    float3 Normal   : TEXCOORD1;
    float3 Tangent  : TEXCOORD2;
    float3 Binormal : TEXCOORD3;
    float2 Tex      : TEXCOORD4;
};

float3 DecodeNormal(float2 tex, float3 T, float3 B, float3 N)
{
    float3 c = tex2D(normalMap, tex).xyz;
    float3x3 tangentToWorld = float3x3(T, B, N);
    return normalize(mul(c * 2 - 1, tangentToWorld));
}

float4 NormalMapPS(VS_OUTPUT IN) : COLOR
{
    float3 n = DecodeNormal(IN.Tex, normalize(IN.Tangent), normalize(IN.Binormal), normalize(IN.Normal));
    float3 l = normalize(lightPos - IN.Pos);
    float3 v = normalize(eyePos - IN.Pos);
    float3 r = normalize(2 * dot(n, l) * n - l);
    float3 albedo = tex2D(diffuseMap, IN.Tex).rgb;

    float nl = dot(n, l);
    float lit = step(0.0f, nl);
    float3 color = kAmbient * albedo
                 + kDiffuse * max(nl, 0.0f) * albedo * lightColor
                 + lerp(0.0f, kSpecular * pow(max(dot(r, v), 0.0f), shininess), lit) * lightColor;
    return float4(color, 1);
}

technique Bump
{
    pass P0
    {
        VertexShader = NULL;
        PixelShader  = compile ps_2_0 NormalMapPS();
    }
}
