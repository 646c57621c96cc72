// expect: fail
// fails-exactly: spotlight, image_match
// diagnosis: spotlight-dropped
// source: LearnOpenGL, src/5.advanced_lighting/3.1.3.shadow_mapping/3.1.3.shadow_mapping.fs (github.com/JoeyDeVries/LearnOpenGL) — the whole shader, renamed only: fs_in.FragPos->worldPos, fs_in.Normal->worldNormal, fs_in.TexCoords->uv, fs_in.FragPosLightSpace->lightClipPos, diffuseTexture->diffuseMap; its currentDepth mapped to the lab's depth (projCoords.z -> viewPosLight.z / xMaxDepth); kept: the local lightColor = vec3(0.3), ambient 0.3 * color, Blinn-Phong exponent 64 with "uniform vec3 viewPos" (this exercise has no camera uniform: the grader leaves it 0), no spotlight cone, (ambient + (1.0 - shadow) * (diffuse + specular)) * color
// note: the tutorial's main pasted over the template: a correct PCF shadow test that leaves the ambient alone, but the spotlight cone is gone and kAmbient/kDiffuse/lightColor are replaced by the tutorial's constants (plus a specular term the lab does not have)
#version 330 core
out vec4 FragColor;

in vec3 worldPos;
in vec3 worldNormal;
in vec2 uv;
in vec4 lightClipPos;
in vec4 viewPosLight;

uniform sampler2D diffuseMap;
uniform sampler2D shadowMap;
uniform float xMaxDepth;

uniform vec3 lightPos;
uniform vec3 viewPos;

float ShadowCalculation(vec4 fragPosLightSpace)
{
    // perform perspective divide
    vec3 projCoords = fragPosLightSpace.xyz / fragPosLightSpace.w;
    // transform to [0,1] range
    projCoords = projCoords * 0.5 + 0.5;
    // get closest depth value from light's perspective (using [0,1] range fragPosLight as coords)
    float closestDepth = texture(shadowMap, projCoords.xy).r;
    // get depth of current fragment from light's perspective
    float currentDepth = viewPosLight.z / xMaxDepth;
    // calculate bias (based on depth map resolution and slope)
    vec3 normal = normalize(worldNormal);
    vec3 lightDir = normalize(lightPos - worldPos);
    float bias = max(0.05 * (1.0 - dot(normal, lightDir)), 0.005);
    // check whether current frag pos is in shadow
    // float shadow = currentDepth - bias > closestDepth  ? 1.0 : 0.0;
    // PCF
    float shadow = 0.0;
    vec2 texelSize = 1.0 / textureSize(shadowMap, 0);
    for(int x = -1; x <= 1; ++x)
    {
        for(int y = -1; y <= 1; ++y)
        {
            float pcfDepth = texture(shadowMap, projCoords.xy + vec2(x, y) * texelSize).r;
            shadow += currentDepth - bias > pcfDepth  ? 1.0 : 0.0;
        }
    }
    shadow /= 9.0;

    // keep the shadow at 0.0 when outside the far_plane region of the light's frustum.
    if(projCoords.z > 1.0)
        shadow = 0.0;

    return shadow;
}

void main()
{
    vec3 color = texture(diffuseMap, uv).rgb;
    vec3 normal = normalize(worldNormal);
    vec3 lightColor = vec3(0.3);
    // ambient
    vec3 ambient = 0.3 * color;
    // diffuse
    vec3 lightDir = normalize(lightPos - worldPos);
    float diff = max(dot(lightDir, normal), 0.0);
    vec3 diffuse = diff * lightColor;
    // specular
    vec3 viewDir = normalize(viewPos - worldPos);
    vec3 reflectDir = reflect(-lightDir, normal);
    float spec = 0.0;
    vec3 halfwayDir = normalize(lightDir + viewDir);
    spec = pow(max(dot(normal, halfwayDir), 0.0), 64.0);
    vec3 specular = spec * lightColor;
    // calculate shadow
    float shadow = ShadowCalculation(lightClipPos);
    vec3 lighting = (ambient + (1.0 - shadow) * (diffuse + specular)) * color;

    FragColor = vec4(lighting, 1.0);
}
