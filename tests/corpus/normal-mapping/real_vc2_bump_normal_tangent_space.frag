// expect: pass
// fails-exactly:
// diagnosis: none
// source: a university shader-programming lab (Praktikum), shader/bump_normal.frag (github.com/p3nrose/VC2, Praktikum_ShaderProgramming) — whole shader, renamed only: vUV->uv, lightDirection->lightDirTS, cameraDirection->viewDirTS, albedoMap->diffuseMap, ambientColor->kAmbient, diffuseColor->(kDiffuse * lightColor), specularColor->(kSpecular * lightColor); kept: the decoded normal used without normalize, ungated Blinn-Phong
// note: tangent-space Blinn-Phong with the raw c*2-1 normal (never re-normalized: correct by the handout, 8-bit normals are unit to 1e-3) and no n.l gate on the specular (accepted)
#version 330 core

in vec2 uv;
in vec3 lightDirTS;
in vec3 viewDirTS;

uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform vec3 lightColor;
uniform float shininess;

void main(void)
{
  vec3 normal = texture2D(normalMap, uv).rgb;
  vec3 normalScaled = normal * 2.0 - 1.0;

  vec3 lightDirectionNormal = normalize(lightDirTS);
  vec3 cameraDirectionNormal = normalize(viewDirTS);

  vec3 halfVector = normalize(lightDirectionNormal + cameraDirectionNormal);
  float lambert = max(0.0, dot(normalScaled, lightDirectionNormal));
  float phong = max(0.0, dot(normalScaled, halfVector));
  float specularPower = pow(phong, shininess);

  vec3 diffuse = (kDiffuse * lightColor) * lambert;
  vec3 specular = (kSpecular * lightColor) * specularPower;

  vec3 baseColor = texture2D(diffuseMap, uv).rgb;
  gl_FragColor = vec4(kAmbient * baseColor + diffuse * baseColor + specular, 1.0);
}
