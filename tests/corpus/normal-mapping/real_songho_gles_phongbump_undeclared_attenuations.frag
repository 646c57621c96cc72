// expect: fail
// fails-exactly: compiles
// status: compile_error
// diagnosis: none
// source: Song Ho Ahn, gles_phongBump.frag (songho.ca OpenGL ES examples; stored file id 3601745730), whole shader, renamed only: varying->in with the lab's names normalVec->worldNormal, positionVec->worldPos, texCoord0->uv, tangentVec->worldTangent, binormalVec->worldBitangent; map0->normalMap, lightColor (vec4)->lightColor (vec3; only .xyz is read), lightPosition->vec4(lightPos, 1.0) (a positional light), materialAmbient/Diffuse/Specular->vec4(vec3(kAmbient|kDiffuse|kSpecular), 1.0), materialShininess->shininess; its uniform lightAttenuation->a local const vec3 lightAttenuation = vec3(1.0, 0.0, 0.0) (no attenuation); ZERO/ONE/TWO constants, precision block, texture2D, gl_FragColor kept
// note: the published file does not compile: it declares lightAttenuation but uses lightAttenuations (undeclared identifier); behind it, a debug line "color = view;" left in and an eye-space view vector normalize(-positionVec)
#version 330 core

#ifdef GL_FRAGMENT_PRECISION_HIGH
    precision highp float;
#else
    precision mediump float;
#endif

// constants
const float ZERO = 0.0;
const float ONE  = 1.0;
const float TWO  = 2.0;

// uniforms
uniform vec3 lightColor;
uniform vec3 lightPos;
uniform float kAmbient;
uniform float kDiffuse;
uniform float kSpecular;
uniform float shininess;
uniform sampler2D normalMap;            // normal map
const vec3 lightAttenuation = vec3(1.0, 0.0, 0.0); // attenuation coefficients (k0, k1, k2)

// varying variables
in vec3 worldNormal;                    // normal vector in eye space
in vec3 worldPos;                       // vertex position in eye space
in vec2 uv;                             // texture coords
in vec3 worldTangent;                   // tangent basis vector in eye space
in vec3 worldBitangent;                 // binormal basis vector in eye space

void main(void)
{
    vec4 lightPosition = vec4(lightPos, 1.0);
    vec4 materialAmbient = vec4(vec3(kAmbient), 1.0);
    vec4 materialDiffuse = vec4(vec3(kDiffuse), 1.0);
    vec4 materialSpecular = vec4(vec3(kSpecular), 1.0);

    // re-normalize varying vars
    vec3 normal = normalize(worldNormal);
    vec3 tangent = normalize(worldTangent);
    vec3 binormal = normalize(worldBitangent);

    // compute light vector and attenuation
    vec3 light;
    float attenuation;
    // directional light
    if(lightPosition.w == ZERO)
    {
        light = normalize(lightPosition.xyz);
        attenuation = ONE;
    }
    // positional light
    else
    {
        // compute light vector in eye space
        light = lightPosition.xyz - worldPos;

        // compute attenuation: 1 / (k0 + k1*d + k2*d*d)
        vec3 attFact;
        attFact.x = ONE;                // 1
        attFact.z = dot(light, light);  // dist * dist
        attFact.y = sqrt(attFact.z);    // dist
        attenuation = ONE / dot(lightAttenuations, attFact);

        light = normalize(light);
    }

    // compute view vector (from vertex to camera) in eye space
    vec3 view = normalize(-worldPos);

    // compute view vector
    vec3 tsView;
    tsView.x = dot(tangent,  view);
    tsView.y = dot(binormal, view);
    tsView.z = dot(normal,   view);

    // get normal in tangent space from normal map, then set the range from [0, 1] to [-1, 1]
    vec3 tsNormal = normalize(texture2D(normalMap, uv).rgb * TWO - ONE);

    // compute light vector in tangent space with TBN matrix
    vec3 tsLight;
    tsLight.x = dot(tangent,  light);
    tsLight.y = dot(binormal, light);
    tsLight.z = dot(normal,   light);

    // compute reflected ray vector in eye space: 2 * N * (N dot L) - L
    vec3 tsReflect = reflect(-tsLight, tsNormal);

    // start with ambient
    vec3 color = materialAmbient.xyz;

    // add diffuse portion using Lambert cosine law
    float dotNL = max(dot(tsNormal, tsLight), ZERO);
    color += dotNL * materialDiffuse.xyz * lightColor.xyz;

    // apply texture before specular
    //color *= texture2D(map0, texCoord0).rgb;

    // add specular portion
    float dotVR = max(dot(tsView, tsReflect), ZERO);
    color += pow(dotVR, shininess) * materialSpecular.xyz * lightColor.xyz;
    color = view;

    // set frag color
    gl_FragColor = vec4(color * attenuation, materialDiffuse.a);  // keep alpha as original material has
}
