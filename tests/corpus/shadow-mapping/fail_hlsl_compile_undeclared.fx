// expect: fail
// fails: compiles
// status: compile_error
// note: D3D9 effect; the handout's lines pasted with IN.* while the parameter is called input: undeclared identifier IN, does not compile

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

float4 PS(PS_INPUT input) : COLOR0
{
    float3 n = normalize(input.worldNormal);
    float3 l = normalize(lightPos - input.worldPos);
    float3 albedo = tex2D(diffuseMap, input.uv).rgb;
    float spot = smoothstep(spotCosOuter, spotCosInner,
                            dot(normalize(input.worldPos - lightPos), lightDir));

    float3 ambient = kAmbient * albedo;
    float3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;

    float2 projTexCoord;
    projTexCoord.x =  IN.lightClipPos.x / IN.lightClipPos.w / 2.0f + 0.5f;
    projTexCoord.y = -IN.lightClipPos.y / IN.lightClipPos.w / 2.0f + 0.5f;
    float stored = tex2D(shadowMap, projTexCoord).x;
    if (stored >= (IN.viewPosLight.z / xMaxDepth - 0.01f))
        return float4(ambient + diffuse, 1);
    return float4(ambient, 1);
}

technique ShadowMapping
{
    pass P0
    {
        PixelShader = compile ps_3_0 PS();
    }
}
