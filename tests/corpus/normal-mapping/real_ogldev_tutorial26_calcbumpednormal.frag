// expect: fail
// known: specular is reported not measured because normal_map failed (B flipped) and image_match fails (SSIM 0.85); the flipped B is named (green-channel-flipped, from the diffuse term alone: the texture-tinted highlight kept the whole pictures from any known one)
// fails-exactly: base_lighting, normal_map, specular
// diagnosis: green-channel-flipped
// source: OGLdev tutorial 26 "Normal Mapping", tutorial26/lighting.fs (github.com/emeiri/ogldev) — CalcBumpedNormal() and CalcLightInternal() kept as written, renamed only: Normal0->worldNormal, Tangent0->worldTangent, TexCoord0->uv, WorldPos0->worldPos, gNormalMap->normalMap, gColorMap->diffuseMap, gEyeWorldPos->eyePos, Light.Color->lightColor, Light.AmbientIntensity->kAmbient, Light.DiffuseIntensity->kDiffuse, gMatSpecularIntensity->kSpecular, gSpecularPower->shininess; its directional light's Direction -> normalize(worldPos - lightPos) for our point light; shadow factor 1.0 as CalcDirectionalLight passes; the point/spot light loops dropped (none here)
// note: helper-function style (calcNormal); OGLdev builds Bitangent = cross(Tangent, Normal) = -B in our T x B = N frame (the same as a flipped green channel), multiplies the whole light sum, specular included, by the texture colour, and tints the ambient with the light colour
#version 330 core

in vec2 uv;
in vec3 worldNormal;
in vec3 worldPos;
in vec3 worldTangent;

out vec4 FragColor;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightPos;
uniform vec3 eyePos;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

vec4 CalcLightInternal(vec3 LightDirection, vec3 Normal, float ShadowFactor)
{
    vec4 AmbientColor = vec4(lightColor * kAmbient, 1.0f);
    float DiffuseFactor = dot(Normal, -LightDirection);

    vec4 DiffuseColor  = vec4(0, 0, 0, 0);
    vec4 SpecularColor = vec4(0, 0, 0, 0);

    if (DiffuseFactor > 0) {
        DiffuseColor = vec4(lightColor * kDiffuse * DiffuseFactor, 1.0f);

        vec3 VertexToEye = normalize(eyePos - worldPos);
        vec3 LightReflect = normalize(reflect(LightDirection, Normal));
        float SpecularFactor = dot(VertexToEye, LightReflect);
        SpecularFactor = pow(SpecularFactor, shininess);
        if (SpecularFactor > 0) {
            SpecularColor = vec4(lightColor * kSpecular * SpecularFactor, 1.0f);
        }
    }

    return (AmbientColor + ShadowFactor * (DiffuseColor + SpecularColor));
}

vec3 CalcBumpedNormal()
{
    vec3 Normal = normalize(worldNormal);
    vec3 Tangent = normalize(worldTangent);
    Tangent = normalize(Tangent - dot(Tangent, Normal) * Normal);
    vec3 Bitangent = cross(Tangent, Normal);
    vec3 BumpMapNormal = texture(normalMap, uv).xyz;
    BumpMapNormal = 2.0 * BumpMapNormal - vec3(1.0, 1.0, 1.0);
    vec3 NewNormal;
    mat3 TBN = mat3(Tangent, Bitangent, Normal);
    NewNormal = TBN * BumpMapNormal;
    NewNormal = normalize(NewNormal);
    return NewNormal;
}

void main()
{
    vec3 Normal = CalcBumpedNormal();
    vec3 LightDirection = normalize(worldPos - lightPos);
    vec4 TotalLight = CalcLightInternal(LightDirection, Normal, 1.0);

    vec4 SampledColor = texture2D(diffuseMap, uv.xy);
    FragColor = SampledColor * TotalLight;
}
