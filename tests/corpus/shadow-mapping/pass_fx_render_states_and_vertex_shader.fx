// expect: pass
// note: a pass with render states and its own vertex shader (the grader's vertex stage replaces it)
// Reference solution, exercise 4.2 (shadow mapping), Direct3D 9 effect file: the handout's test.
// Direct3D conventions: texture v grows downwards, so the light-space lookup is
//   u = x/w * 0.5 + 0.5,  v = -y/w * 0.5 + 0.5
// and stored >= viewPosLight.z / xMaxDepth - 0.01 means lit (full light), else ambient only.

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

float4x4 xWorldViewProjection;

struct VS_OUTPUT
{
    float4 position : POSITION;
    float2 uv       : TEXCOORD2;
};

VS_OUTPUT VS(float4 position : POSITION, float2 uv : TEXCOORD0)
{
    VS_OUTPUT o;
    o.position = mul(position, xWorldViewProjection);
    o.uv = uv;
    return o;
}

float4 PS(PS_INPUT input) : COLOR0
{
    float3 n = normalize(input.worldNormal);
    float3 l = normalize(lightPos - input.worldPos);
    float3 albedo = tex2D(diffuseMap, input.uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner,
                            dot(normalize(input.worldPos - lightPos), lightDir));

    float3 ambient = kAmbient * albedo;
    float3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    // light clip space -> [0,1] texture coordinates, Direct3D convention (v downwards)
    float2 shadowUV;
    shadowUV.x =  input.lightClipPos.x / input.lightClipPos.w * 0.5 + 0.5;
    shadowUV.y = -input.lightClipPos.y / input.lightClipPos.w * 0.5 + 0.5;
    float storedDistance = tex2D(shadowMap, shadowUV).x;

    if (storedDistance >= (input.viewPosLight.z / xMaxDepth - 0.01))
        return float4(ambient + diffuse, 1.0);   // lit
    else
        return float4(ambient, 1.0);             // in shadow: ambient only
}

technique ShadowMapping
{
    pass P0
    {
        ZEnable = true;
        ZWriteEnable = true;
        CullMode = CCW;
        AlphaBlendEnable = false;
        VertexShader = compile vs_3_0 VS();
        PixelShader = compile ps_3_0 PS();
    }
}
