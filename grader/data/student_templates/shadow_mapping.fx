// Lab 1, exercise 4.2: shadow mapping (preslikavanje sjena), Direct3D 9 effect file.
//
// Task: this pixel shader lights the room with a spotlight but draws no shadows. Read the
// distance stored in the x component of shadowMap at the fragment's light-space position
// mapped to [0,1] (Direct3D: u = x/w * 0.5 + 0.5, v = -y/w * 0.5 + 0.5, from lightClipPos)
// and compare it with the fragment's own distance from the light:
//     stored >= viewPosLight.z / xMaxDepth - 0.01   ->  lit: full lighting
//     otherwise                                     ->  in shadow: ambient light only
//
// The grader supplies every global below and the inputs by their TEXCOORD semantics; keep the
// names and semantics. Do not rely on default values of globals: the grader sets them all.

float  xMaxDepth;
float3 lightPos;      // spotlight position, world space
float3 lightDir;      // spotlight axis, world space, normalized
float  spotCosOuter;  // cos of the cone's half angle: no light outside
float  spotCosInner;  // full light inside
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

texture shadowTex;    // x = viewPosLight.z / xMaxDepth of the nearest surface seen by the light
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
    float3 worldNormal  : TEXCOORD1;  // not normalized
    float2 uv           : TEXCOORD2;
    float4 lightClipPos : TEXCOORD3;  // the light's clip space (divide by w)
    float4 viewPosLight : TEXCOORD4;  // light view space, z = distance in front of the light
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

    // TODO: look the stored distance up in shadowMap; in shadow, return the ambient term only
    return float4(ambient + diffuse, 1.0);
}

technique ShadowMapping
{
    pass P0
    {
        PixelShader = compile ps_3_0 PS();
    }
}
