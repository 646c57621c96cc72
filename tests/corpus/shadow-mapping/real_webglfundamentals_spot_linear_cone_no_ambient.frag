// expect: fail
// known: spotlight and image_match are reported not measured because finite_output failed (NaN from pow() of a negative n.h in 73 of 83 renders, 52 % of the pixels at worst), where this header expects them to fail on their own (with the NaN pixels left out spotlight's error is still 0.47: no ambient, no kDiffuse)
// fails-exactly: finite_output, spotlight, image_match
// diagnosis: none
// source: WebGL Fundamentals, webgl/lessons/webgl-shadows.md, the spot-light fragment shader (github.com/gfxfundamentals/webgl-fundamentals; stored corpus file id 11321144331) — renamed only: v_normal->worldNormal, v_surfaceToLight->lightPos - worldPos, v_surfaceToView->u_viewWorldPosition - worldPos (u_viewWorldPosition declared, this exercise has no camera uniform: it stays 0), u_lightDirection->lightDir, u_innerLimit->spotCosInner, u_outerLimit->spotCosOuter, u_projectedTexture->shadowMap, u_texture->diffuseMap, v_texcoord->uv, v_projectedTexcoord (u_textureMatrix * world position: the lesson's bias matrix times the light's projection) -> vec3(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth); texture2D->texture, gl_FragColor->fragColor; u_bias and u_shininess set to the lesson's values (settings.bias = -0.006, u_shininess: 150), u_colorMult (a per-object tint of the lesson) -> vec4(1.0); kept: the linear cone clamp((dot - outer) / (inner - outer), 0, 1), the unclamped n.l, pow(dot(normal, halfVector), 150) of a possibly negative base, no ambient, shadowLight 0/1 on light and specular
// note: the lesson's spot light with shadows: no ambient at all (a shadow is black, and so is everything outside the cone), a linear ramp in cos space instead of smoothstep, and pow() of a negative n.h (undefined in GLSL: NaN on Mesa) on surfaces facing away from the half vector, e.g. the letters' tops seen from this camera; black shadows equal its own ambient term (none), so the missing ambient is spotlight's failure, not shadow_ambient_only's
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3 lightPos;
uniform vec3 lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
uniform vec3 u_viewWorldPosition;

const float u_bias = -0.006;
const float u_shininess = 150.0;
const vec4 u_colorMult = vec4(1.0);

out vec4 fragColor;

void main() {
  // because v_normal is a varying it's interpolated
  // so it will not be a unit vector. Normalizing it
  // will make it a unit vector again
  vec3 normal = normalize(worldNormal);

  vec3 surfaceToLightDirection = normalize(lightPos - worldPos);
  vec3 surfaceToViewDirection = normalize(u_viewWorldPosition - worldPos);
  vec3 halfVector = normalize(surfaceToLightDirection + surfaceToViewDirection);

  float dotFromDirection = dot(surfaceToLightDirection,
                               -lightDir);
  float limitRange = spotCosInner - spotCosOuter;
  float inLight = clamp((dotFromDirection - spotCosOuter) / limitRange, 0.0, 1.0);
  float light = inLight * dot(normal, surfaceToLightDirection);
  float specular = inLight * pow(dot(normal, halfVector), u_shininess);

  vec3 projectedTexcoord = vec3(lightClipPos.xy / lightClipPos.w * 0.5 + 0.5, viewPosLight.z / xMaxDepth);
  float currentDepth = projectedTexcoord.z + u_bias;

  bool inRange =
      projectedTexcoord.x >= 0.0 &&
      projectedTexcoord.x <= 1.0 &&
      projectedTexcoord.y >= 0.0 &&
      projectedTexcoord.y <= 1.0;

  // the 'r' channel has the depth values
  float projectedDepth = texture(shadowMap, projectedTexcoord.xy).r;
  float shadowLight = (inRange && projectedDepth <= currentDepth) ? 0.0 : 1.0;

  vec4 texColor = texture(diffuseMap, uv) * u_colorMult;
  fragColor = vec4(
      texColor.rgb * light * shadowLight +
      specular * shadowLight,
      texColor.a);
}
