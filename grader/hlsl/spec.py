"""The contract tables: SPEC §6's semantics and SPEC §2's names, per exercise.

A module of their own because the entry choice (``effect``), the planner (``interface``) and the
rewrite all read them, and ``interface`` already reads ``effect``."""

from __future__ import annotations

#: SPEC §6: semantic -> (SPEC §2 input name, GLSL type), per exercise.
INPUTS: dict[str, dict[str, tuple[str, str]]] = {
    "normal-mapping": {
        "TEXCOORD0": ("worldPos", "vec3"),
        "TEXCOORD1": ("worldNormal", "vec3"),
        "TEXCOORD2": ("worldTangent", "vec3"),
        "TEXCOORD3": ("worldBitangent", "vec3"),
        "TEXCOORD4": ("uv", "vec2"),
        "TEXCOORD5": ("lightDirTS", "vec3"),
        "TEXCOORD6": ("viewDirTS", "vec3"),
    },
    "shadow-mapping": {
        "TEXCOORD0": ("worldPos", "vec3"),
        "TEXCOORD1": ("worldNormal", "vec3"),
        "TEXCOORD2": ("uv", "vec2"),
        "TEXCOORD3": ("lightClipPos", "vec4"),
        "TEXCOORD4": ("viewPosLight", "vec4"),
    },
}

#: SPEC §2: uniform name -> GLSL type, per exercise (samplers apart).
UNIFORMS: dict[str, dict[str, str]] = {
    "normal-mapping": {
        "lightPos": "vec3",
        "eyePos": "vec3",
        "lightColor": "vec3",
        "kAmbient": "float",
        "kDiffuse": "float",
        "kSpecular": "float",
        "shininess": "float",
    },
    "shadow-mapping": {
        "xMaxDepth": "float",
        "lightPos": "vec3",
        "lightDir": "vec3",
        "spotCosOuter": "float",
        "spotCosInner": "float",
        "lightColor": "vec3",
        "kAmbient": "float",
        "kDiffuse": "float",
    },
}

#: SPEC §2: the textures, per exercise.
SAMPLERS: dict[str, tuple[str, ...]] = {
    "normal-mapping": ("diffuseMap", "normalMap"),
    "shadow-mapping": ("diffuseMap", "shadowMap"),
}

OUTPUT_NAME = "fragColor"
COLOR_SEMANTICS = {"COLOR0", "SV_TARGET0"}
PREFIX = "_sg_"  # every name the translator makes up starts with this

#: Samplers whose texture the scene repeats (uv in world units over the room's floor and
#: walls): a sampler state that clamps or mirrors changes what the student sees there.
TILED: dict[str, tuple[str, ...]] = {
    "normal-mapping": (),
    "shadow-mapping": ("diffuseMap",),
}
