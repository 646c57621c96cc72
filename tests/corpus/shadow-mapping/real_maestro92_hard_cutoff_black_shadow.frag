// expect: fail
// fails-exactly: spotlight, image_match
// diagnosis: none
// source: maestro92/Explosion-Generator, shaders/shadow_SecondRender.fs (commit 3ad20e98e9d83fd537bde0686f968acec70e194a) — renamed only: #version 330->#version 330 core, outNormal->worldNormal, outColor (the vertex colour)->texture(diffuseMap, uv).rgb, position (eye space)->worldPos (its surf2camera = normalize(-position) kept: the camera at the origin), LightPosition_EyeSpace->lightPos, normalize(-LightPosition) (the light aimed at the origin) -> lightDir, outNormal_Matrix (eye from world) -> mat3(1.0) (we work in world space), lightVertexPosition->biasMat * lightClipPos, and its sampler2DShadow "shadow2DProj(shadowMap, lightVertexPosition).r" with the default GL_LEQUAL compare written as "viewPosLight.z / xMaxDepth <= textureProj(shadowMap, lightVertexPosition.xyw).x ? 1.0 : 0.0" (our one-channel map); kept: Cutoff = 0.9917 (a 7.4 degree cone) with the linear fade 1 - (1 - SpotFactor) / (1 - Cutoff), constants ambient 0.01, diffuse 0.9, specular 4.0 * pow(.., 32), no light outside the cone (not even ambient), black (alpha 0) in shadow, no bias
// note: a student project's spotlight with hard-coded constants: the cone is 7.4 degrees instead of the lab's 26-34, so most of the scene, the reference's shadows included, gets no light at all; inside it the shadow test is right and a shadow is black, which is its own ambient (0.01) within 1%, so the shadow checks can only be judged inside that small cone and should not fail on account of the cone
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

out vec4 FragColor;

const mat4 biasMat = mat4(
    0.5, 0.0, 0.0, 0.0,
    0.0, 0.5, 0.0, 0.0,
    0.0, 0.0, 0.5, 0.0,
    0.5, 0.5, 0.5, 1.0);

const vec3 ambientColor=vec3(0.01,0.01,0.01);
const vec3 diffuseColor=vec3(0.9,0.9,0.9);
const vec3 specularColor=vec3(1.0,1.0,1.0);

float Cutoff = 0.9917;  // spotlight region cutoff value

vec4 CalcLightPerFragment(vec3 LightDirection, vec3 normal)
{
    vec3 outColor = texture(diffuseMap, uv).rgb;
    // ambient light
    vec4 AmbientColor = vec4(ambientColor * outColor,1.0);

    // diffuse light
    float diffuseContribution = 0;
    if( dot(normal, LightDirection) > 0)
        diffuseContribution = dot(normal, LightDirection);
    vec4 DiffuseColor = vec4(diffuseColor * outColor * diffuseContribution,1.0);

    // specular light
    vec3 surf2camera=normalize(-worldPos);
    vec3 reflection=-reflect(surf2camera,normal);
    float specularContribution = 0;
    if( dot(reflection,LightDirection) > 0)
        specularContribution=pow( dot(reflection,LightDirection), 32.0);
    vec4 SpecularColor = vec4(specularColor * 4.0 * specularContribution,1.0);

    // return sum
    return (AmbientColor + DiffuseColor + SpecularColor);
}

void main()
{
    // assume everything not in shadow at first
    float shadowValue = 1.0;

    vec3 normal=normalize(worldNormal);
    vec3 light2surf = normalize(worldPos - lightPos);

    // light direction
    vec3 L_direction = lightDir;

    // need to multiply the normal matrix to accommodate for the modelview matrix
    L_direction = mat3(1.0) * L_direction;

    float SpotFactor = dot(light2surf, L_direction);
    vec4 Color = vec4(0.0,0.0,0.0,0.0);

    // determine lit region
    if(SpotFactor > Cutoff)
    {
        // determine whether pixel is in shadow
        vec4 lightVertexPosition = biasMat * lightClipPos;
        shadowValue = viewPosLight.z / xMaxDepth <= textureProj(shadowMap, lightVertexPosition.xyw).x ? 1.0 : 0.0;

        // calculate spotlight color
        Color = CalcLightPerFragment(-light2surf, normal);
        Color = Color * (1.0 - (1.0 - SpotFactor) * 1.0/(1.0 - Cutoff));
    }

    // if pixel in shadows, we give black
    if (shadowValue == 0)
        FragColor = vec4(0.0,0.0,0.0,0.0);

    else    // we give the supposed spotlight color
        FragColor = Color;
}
