// expect: fail
// fails-exactly: specular
// either: image_match
// diagnosis: specular-times-albedo
// note: one deviation: the specular term multiplied by the diffuse texture's colour (the highlight takes the brick colour, and is dimmer, 0.3-0.7 of the reference's, in the mortar much dimmer) as in OGLdev's and many tutorials' "specular * texture" final sum; the lab's highlight is kSpecular * pow * lightColor. Normal map, frame, ambient and diffuse right. image_match may go either way. Two header lines were changed after the first run: image_match is marked either way (the brick-coloured highlight shows in the pictures, but SSIM 0.965 sits near the pass mark 0.98), and the diagnosis is specular-times-albedo, a known mistake added for this file (session 10; the specular check measures the tint and names it)
// source: OGLdev tutorial 26/27 lighting.fs "return texture(gColorMap, TexCoord0.xy) * TotalLight;" where TotalLight includes the SpecularColor (the whole light, specular included, multiplied by the texture); renamed gColorMap -> diffuseMap, TexCoord0 -> uv, WorldPos0 -> worldPos, gEyeWorldPos -> eyePos, gMatSpecularIntensity -> kSpecular, gSpecularPower -> shininess; the world TBN of its CalcBumpedNormal replaced by the correct mat3(T, B, N) (corpus real_ogldev_tutorial26 has the B = cross(T, N) sign too)
#version 330 core
in vec3 worldPos;
in vec3 worldNormal;
in vec3 worldTangent;
in vec3 worldBitangent;
in vec2 uv;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform vec3 lightPos;
uniform vec3 eyePos;
uniform vec3 lightColor;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;

out vec4 fragColor;

void main() {
    mat3 TBN = mat3(normalize(worldTangent), normalize(worldBitangent), normalize(worldNormal));
    vec3 Normal = normalize(TBN * (texture(normalMap, uv).rgb * 2.0 - 1.0));
    vec3 LightDirection = normalize(lightPos - worldPos);

    vec3 AmbientColor = kAmbient * vec3(1.0);
    vec3 DiffuseColor = vec3(0.0);
    vec3 SpecularColor = vec3(0.0);
    float DiffuseFactor = dot(Normal, LightDirection);
    if (DiffuseFactor > 0.0) {
        DiffuseColor = kDiffuse * DiffuseFactor * lightColor;
        vec3 VertexToEye = normalize(eyePos - worldPos);
        vec3 LightReflect = normalize(reflect(-LightDirection, Normal));
        float SpecularFactor = dot(VertexToEye, LightReflect);
        if (SpecularFactor > 0.0) {
            SpecularFactor = pow(SpecularFactor, shininess);
            SpecularColor = lightColor * kSpecular * SpecularFactor;
        }
    }
    vec3 TotalLight = AmbientColor + DiffuseColor + SpecularColor;
    fragColor = texture(diffuseMap, uv) * vec4(TotalLight, 1.0);
}
