// Lab 1, exercise 4.1: normal mapping (preslikavanje neravnina), Direct3D 9 effect file.
//
// Task: this pixel shader lights the cube with the interpolated vertex normal and only
// ambient + diffuse light. Read the normal from the tangent-space normal map instead
// (colour c in [0,1] -> normal c * 2 - 1), use it in the right frame (world space with the
// tangent frame worldTangent/worldBitangent/worldNormal, or tangent space with lightDirTS and
// viewDirTS), and add the specular term kSpecular * (n.h)^shininess (Blinn-Phong) or
// kSpecular * (r.v)^shininess (Phong), both times lightColor.
//
// The grader supplies every global below and the inputs by their TEXCOORD semantics; keep the
// names and semantics. Do not rely on default values of globals: the grader sets them all.

float3 lightPos;    // point light, world space
float3 eyePos;      // camera, world space
float3 lightColor;
float  kAmbient;
float  kDiffuse;
float  kSpecular;
float  shininess;   // the exponent m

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

texture normalTex;  // tangent-space normals, c * 2 - 1, green = +B
sampler2D normalMap = sampler_state
{
    Texture   = <normalTex>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Linear;
    AddressU  = Wrap;
    AddressV  = Wrap;
};

struct PS_INPUT
{
    float3 worldPos       : TEXCOORD0;  // fragment position, world space
    float3 worldNormal    : TEXCOORD1;  // interpolated vertex normal (not normalized)
    float3 worldTangent   : TEXCOORD2;  // T: direction of increasing u
    float3 worldBitangent : TEXCOORD3;  // B: direction of increasing v (T x B = N)
    float2 uv             : TEXCOORD4;
    float3 lightDirTS     : TEXCOORD5;  // surface -> light, tangent space, not normalized
    float3 viewDirTS      : TEXCOORD6;  // surface -> eye, tangent space, not normalized
};

float4 PS(PS_INPUT input) : COLOR0
{
    float3 n = normalize(input.worldNormal);
    float3 l = normalize(lightPos - input.worldPos);
    float3 albedo = tex2D(diffuseMap, input.uv).rgb;

    float3 ambient = kAmbient * albedo;
    float3 diffuse = kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor;

    // TODO: read the normal from normalMap and add the specular term
    return float4(ambient + diffuse, 1.0);
}

technique NormalMapping
{
    pass P0
    {
        PixelShader = compile ps_3_0 PS();
    }
}
