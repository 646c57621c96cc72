// expect: pass
// note: D3D9 effect, the Direct3D texture-adjustment matrix (scale x 0.5, y -0.5, offset 0.5) applied with mul(row vector, matrix), then tex2Dproj divides by w itself

float  xMaxDepth;
float3 lightPos;
float3 lightDir;
float  spotCosOuter;
float  spotCosInner;
float3 lightColor;
float  kAmbient;
float  kDiffuse;

texture diffuseTex;
sampler2D diffuseMap = sampler_state
{
    Texture   = <diffuseTex>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Linear;
    AddressU  = Wrap;
    AddressV  = Wrap;
};

texture shadowTex;
sampler2D shadowMap = sampler_state
{
    Texture   = <shadowTex>;
    MinFilter = Point;
    MagFilter = Point;
    MipFilter = None;
    AddressU  = Clamp;
    AddressV  = Clamp;
};

struct PS_INPUT
{
    float3 worldPos     : TEXCOORD0;
    float3 worldNormal  : TEXCOORD1;
    float2 uv           : TEXCOORD2;
    float4 lightClipPos : TEXCOORD3;
    float4 viewPosLight : TEXCOORD4;
};

// clip space -> texture space, Direct3D: u = x*0.5 + 0.5w, v = -y*0.5 + 0.5w (row-vector convention)
static const float4x4 texAdjust = float4x4(
    0.5f,  0.0f, 0.0f, 0.0f,
    0.0f, -0.5f, 0.0f, 0.0f,
    0.0f,  0.0f, 1.0f, 0.0f,
    0.5f,  0.5f, 0.0f, 1.0f);

float4 PS(PS_INPUT input) : COLOR0
{
    float3 n = normalize(input.worldNormal);
    float3 l = normalize(lightPos - input.worldPos);
    float3 albedo = tex2D(diffuseMap, input.uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner,
                            dot(normalize(input.worldPos - lightPos), lightDir));

    float3 ambient = kAmbient * albedo;
    float3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    float4 projCoord = mul(input.lightClipPos, texAdjust);
    float stored = tex2Dproj(shadowMap, projCoord).x;
    bool inShadow = stored < input.viewPosLight.z / xMaxDepth - 0.01f;

    return float4(inShadow ? ambient : ambient + diffuse, 1.0f);
}

technique ShadowMapping
{
    pass P0
    {
        PixelShader = compile ps_3_0 PS();
    }
}
