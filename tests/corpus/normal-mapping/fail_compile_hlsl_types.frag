// expect: fail
// fails: compiles
// status: compile_error
// note: HLSL habits from the original lab (float3, tex2D, saturate, mul) in a GLSL file: does not compile
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3  lightPos;
uniform vec3  eyePos;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main()
{
    float3x3 TBN = float3x3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    float3 n = tex2D(normalMap, uv).rgb * 2.0 - 1.0;
    n = normalize(mul(n, TBN));

    float3 l = normalize(lightPos - worldPos);
    float3 v = normalize(eyePos - worldPos);
    float3 h = normalize(l + v);
    float3 albedo = tex2D(diffuseMap, uv).rgb;

    float3 color = kAmbient * albedo
                 + kDiffuse * saturate(dot(n, l)) * albedo * lightColor
                 + kSpecular * pow(saturate(dot(n, h)), shininess) * lightColor;
    fragColor = float4(color, 1.0);
}
