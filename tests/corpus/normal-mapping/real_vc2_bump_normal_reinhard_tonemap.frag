// expect: fail
// fails-exactly: base_lighting, image_match
// diagnosis: none
// source: github.com/p3nrose/VC2 Praktikum_ShaderProgramming/shader/bump_normal.frag (renamed as in real_vc2_bump_normal_tangent_space.frag) with the tone-mapping lines of LearnOpenGL src/5.advanced_lighting/6.hdr/6.hdr.fs appended to its output: "vec3 result = hdrColor / (hdrColor + vec3(1.0));" (its Reinhard branch) then "result = pow(result, vec3(1.0 / gamma));" with const float gamma = 2.2
// note: tone mapping + gamma pasted from an HDR post-process into the lighting shader: the normal mapping and Blinn-Phong underneath are correct, but the output is no longer the linear colour SPEC 2 asks for (ambient 0.15 becomes ~0.34, highlights are compressed)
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
  const float gamma = 2.2;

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
  vec3 hdrColor = kAmbient * baseColor + diffuse * baseColor + specular;

  // reinhard
  vec3 result = hdrColor / (hdrColor + vec3(1.0));
  // also gamma correct while we're at it
  result = pow(result, vec3(1.0 / gamma));
  gl_FragColor = vec4(result, 1.0);
}
