// expect: fail
// fails-exactly: shadow_ambient_only, image_match
// diagnosis: shadow-darkens-ambient
// source: Fabien Sanglard's shadow-mapping tutorial (fabiensanglard.net/shadowmapping), its fragment shader as copied into a public repository (stored corpus file id 18237495428) — renamed only: ShadowMap->shadowMap, texture2D->texture with .z->.x (our one-channel map), gl_FragColor->fragColor, ShadowCoord (gl_TextureMatrix[7] * vertex: the tutorial's bias * light projection * light modelview) -> biasMat * lightClipPos with its z replaced by the lab's depth (viewPosLight.z / xMaxDepth, times w so that the divide by w gives it), gl_Color (the fixed-function lit vertex colour) -> vec4(ambient + diffuse, 1.0) from the template's lines; kept: shadowCoordinateWdivide.z += 0.0005 (a bias that favours shadow), the ShadowCoord.w > 0.0 test, shadow 0.5 on the whole colour
// note: the classic tutorial line "gl_FragColor = shadow * gl_Color" with shadow = 0.5: the ambient light is halved in shadow along with the diffuse light; its +0.0005 bias (0.0125 scene units, the wrong way) is far smaller than the 0.3 units by which this scene's depth pass stores the far sides of solids deeper, so no acne; header corrected after the first run: image_match was left out; at contact_high the floor shadow is visibly lighter (543 of 9216 pixels brighter by 0.15 on average) and the +0.0005 bias halves the ambient in stripes on the letter faces turned away from the light (acne the reference does not have; those faces get no direct light, so no_acne, which looks at lit points, rightly passes); SSIM 0.966, 0.906 at contact_high
#version 330 core

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;
uniform vec3  lightPos;
uniform vec3  lightDir;
uniform float spotCosOuter;
uniform float spotCosInner;
uniform vec3  lightColor;
uniform float kAmbient;
uniform float kDiffuse;

out vec4 fragColor;

const mat4 biasMat = mat4(
    0.5, 0.0, 0.0, 0.0,
    0.0, 0.5, 0.0, 0.0,
    0.0, 0.0, 0.5, 0.0,
    0.5, 0.5, 0.5, 1.0);

void main()
{
    vec3 albedo = texture(diffuseMap, uv).rgb;
    vec3 n = normalize(worldNormal);
    vec3 l = normalize(lightPos - worldPos);
    float spot = smoothstep(spotCosOuter, spotCosInner, dot(normalize(worldPos - lightPos), lightDir));
    vec3 ambient = kAmbient * albedo;
    vec3 diffuse = kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor;
    vec4 glColor = vec4(ambient + diffuse, 1.0);

    vec4 ShadowCoord = biasMat * lightClipPos;
    ShadowCoord.z = viewPosLight.z / xMaxDepth * lightClipPos.w;

	vec4 shadowCoordinateWdivide = ShadowCoord / ShadowCoord.w ;

	// Used to lower moire pattern and self-shadowing
	shadowCoordinateWdivide.z += 0.0005;

	float distanceFromLight = texture(shadowMap,shadowCoordinateWdivide.st).x;

 	float shadow = 1.0;
 	if (ShadowCoord.w > 0.0)
 		shadow = distanceFromLight < shadowCoordinateWdivide.z ? 0.5 : 1.0 ;

	fragColor =	 shadow * glColor;
}
