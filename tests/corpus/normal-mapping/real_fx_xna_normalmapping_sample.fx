// expect: fail
// fails-exactly: base_lighting, normal_map, image_match
// diagnosis: normal-not-decoded
// source: Microsoft XNA Game Studio 4.0 "Normal Mapping" sample, NormalMappingEffect/Content/NormalMapping.fx, as archived in github.com/SimonDarksideJ/XNAGameStudio (Samples/NormalMappingSample_4_0/NormalMappingEffect/Content/NormalMapping.fx, commit 2af53521c9da40a53a09034c8ed9fcf89e68d3b5) — renamed only: LightPosition->lightPos, LightColor->lightColor (its float4 kept), AmbientLightColor->kAmbient (float), Shininess (the sample's specular scale)->kSpecular, SpecularPower (its exponent)->shininess, NormalMapSampler->normalMap, DiffuseTextureSampler->diffuseMap (textures NormalMap/Texture kept); VS_OUTPUT mapped to SPEC 6: texCoord TEXCOORD0->TEXCOORD4, its float3x3 tangentToWorld : TEXCOORD3 (rows tangent, binormal, normal) split into tangent/binormal/normal : TEXCOORD2/3/1 (worldTangent, worldBitangent, worldNormal) and joined again into tangentToWorld at the top of the pixel shader, its world-space lightDirection/viewDirection (TEXCOORD1/2, LightPosition - worldSpacePos and worldSpacePos - eyePosition in the vertex shader) -> worldPos : TEXCOORD0 with the same two differences taken in the pixel shader (the eye position, which the sample derives from View, -> eyePos); the vertex shader writes the changed members. Kept: tex2D() used as the normal without * 2 - 1, reflect(lightDirection, n) against the eye-to-surface view vector, no diffuse coefficient, (diffuse + ambient) * texture + specular
// note: XNA's content processor stored this sample's normal maps in a signed format, so the shader never decodes c*2-1: on the lab's 8-bit map every normal leans 35 degrees towards +T+B. Its two sign conventions cancel (reflect(l, n) . (eye->surface) = reflect(-l, n) . v): the Phong term itself is right; the light colour alone scales the diffuse (kDiffuse ignored)
float4x4 World;
float4x4 View;
float4x4 Projection;

// ***** Light properties *****
float3 lightPos;
float4 lightColor;
float kAmbient;
// ****************************

// ***** material properties *****

// output from phong specular will be scaled by this amount
float kSpecular;

// specular exponent from phong lighting model.  controls the "tightness" of
// specular highlights.
float shininess;
// *******************************

// [adapted] the sample computes the eye position from View in its vertex shader
float3 eyePos;

texture2D NormalMap;
sampler2D normalMap = sampler_state
{
    Texture = <NormalMap>;
    MinFilter = linear;
    MagFilter = linear;
    MipFilter = linear;
};

texture2D Texture;
sampler2D diffuseMap = sampler_state
{
    Texture = <Texture>;
    MinFilter = linear;
    MagFilter = linear;
    MipFilter = linear;
};

struct VS_INPUT
{
    float4 position            : POSITION0;
    float2 texCoord            : TEXCOORD0;
    float3 normal            : NORMAL0;    
    float3 binormal            : BINORMAL0;
    float3 tangent            : TANGENT0;
};

// output from the vertex shader, and input to the pixel shader.
// [adapted] the lab's grader supplies the world position and the tangent frame
// (T, B, N) as separate interpolants; lightDirection and viewDirection are
// formed from them in the pixel shader, in world space as before.
struct VS_OUTPUT
{
    float4 position            : POSITION0;
    float2 texCoord            : TEXCOORD4;
    float3 worldPos            : TEXCOORD0;
    float3 tangent             : TEXCOORD2;
    float3 binormal            : TEXCOORD3;
    float3 normal              : TEXCOORD1;
};

VS_OUTPUT VertexShaderFunction( VS_INPUT input )
{
    VS_OUTPUT output;
    
    // transform the position into projection space
    float4 worldSpacePos = mul(input.position, World);
    output.position = mul(worldSpacePos, View);
    output.position = mul(output.position, Projection);
    
    // [adapted] the light and view directions are computed in the pixel shader
    output.worldPos = worldSpacePos.xyz;
    
    // calculate tangent space to world space matrix using the world space tangent,
    // binormal, and normal as basis vectors.  the pixel shader will normalize these
    // in case the world matrix has scaling.
    output.tangent  = mul(input.tangent,    World);
    output.binormal = mul(input.binormal,    World);
    output.normal   = mul(input.normal,    World);
    
    // pass the texture coordinate through without additional processing
    output.texCoord = input.texCoord;
    
    return output;
}

float4 PixelShaderFunction( VS_OUTPUT input ) : COLOR0
{
    // [adapted] the interpolants the sample's vertex shader produced
    float3x3 tangentToWorld = float3x3(input.tangent, input.binormal, input.normal);
    float3 lightDirection = lightPos - input.worldPos;
    float3 viewDirection = input.worldPos - eyePos;
    
    // look up the normal from the normal map, and transform from tangent space
    // into world space using the matrix created above.  normalize the result
    // in case the matrix contains scaling.
    float3 normalFromMap = tex2D(normalMap, input.texCoord);
    normalFromMap = mul(normalFromMap, tangentToWorld);
    normalFromMap = normalize(normalFromMap);
    
    // clean up our inputs a bit
    viewDirection = normalize(viewDirection);
    lightDirection = normalize(lightDirection);    
    
    // use the normal we looked up to do phong diffuse style lighting.    
    float nDotL = max(dot(normalFromMap, lightDirection), 0);
    float4 diffuse = lightColor * nDotL;
    
    // use phong to calculate specular highlights: reflect the incoming light
    // vector off the normal, and use a dot product to see how "similar"
    // the reflected vector is to the view vector.    
    float3 reflectedLight = reflect(lightDirection, normalFromMap);
    float rDotV = max(dot(reflectedLight, viewDirection), 0);
    float4 specular = kSpecular * lightColor * pow(rDotV, shininess);
    
    float4 diffuseTexture = tex2D(diffuseMap, input.texCoord);
    
    // return the combined result.
    return (diffuse + kAmbient) * diffuseTexture + specular;
}

Technique NormalMapping
{
    Pass Go
    {
        VertexShader = compile vs_2_0 VertexShaderFunction();
        PixelShader = compile ps_2_0 PixelShaderFunction();
    }
}
