"""HLSL submissions (grader.hlsl): real glslang/SPIRV-Cross, the GLSL checked by rendering it.

Every GLSL output is linked with a stub vertex shader that declares SPEC §2's outputs and feeds
known constants, and one pixel is read back from a float target: so "bound by semantic" and
"the same formula as SPEC §2" are checked on numbers, not on text.
"""

from __future__ import annotations

import pickle
import random
import re
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from grader import hlsl
from grader.errors import EnvironmentProblem
from grader.gl import FloatTarget
from grader.hlsl import tools as hlsl_tools

ROOT = Path(__file__).resolve().parent.parent
MISSING = hlsl.missing_tools()
needs_tools = pytest.mark.skipif(MISSING is not None, reason=MISSING or "")

FILES = [
    ("grader/data/student_templates/normal_mapping.fx", "normal-mapping"),
    ("grader/data/student_templates/shadow_mapping.fx", "shadow-mapping"),
    ("grader/data/reference_shaders/normal_mapping_blinn.fx", "normal-mapping"),
    ("grader/data/reference_shaders/normal_mapping_phong.hlsl", "normal-mapping"),
    ("grader/data/reference_shaders/shadow_mapping.fx", "shadow-mapping"),
]

# SPEC §2's interface and SPEC §6's semantics, written out here rather than taken from
# grader.hlsl, so that a wrong table there fails these tests.
SPEC_VS_OUTPUTS = {
    "normal-mapping": """
out vec3 worldPos;
out vec3 worldNormal;
out vec3 worldTangent;
out vec3 worldBitangent;
out vec2 uv;
out vec3 lightDirTS;
out vec3 viewDirTS;
""",
    "shadow-mapping": """
out vec3 worldPos;
out vec3 worldNormal;
out vec2 uv;
out vec4 lightClipPos;
out vec4 viewPosLight;
""",
}
SPEC_SEMANTICS = {
    "normal-mapping": {
        "TEXCOORD0": "worldPos",
        "TEXCOORD1": "worldNormal",
        "TEXCOORD2": "worldTangent",
        "TEXCOORD3": "worldBitangent",
        "TEXCOORD4": "uv",
        "TEXCOORD5": "lightDirTS",
        "TEXCOORD6": "viewDirTS",
    },
    "shadow-mapping": {
        "TEXCOORD0": "worldPos",
        "TEXCOORD1": "worldNormal",
        "TEXCOORD2": "uv",
        "TEXCOORD3": "lightClipPos",
        "TEXCOORD4": "viewPosLight",
    },
}
SPEC_UNIFORMS = {
    "normal-mapping": {
        "diffuseMap": "sampler2D",
        "normalMap": "sampler2D",
        "lightPos": "vec3",
        "eyePos": "vec3",
        "lightColor": "vec3",
        "kAmbient": "float",
        "kDiffuse": "float",
        "kSpecular": "float",
        "shininess": "float",
    },
    "shadow-mapping": {
        "diffuseMap": "sampler2D",
        "shadowMap": "sampler2D",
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

# Distinct values per input, so a read-back tells which input arrived.
NM_INPUTS: dict[str, tuple[float, ...]] = {
    "worldPos": (0.11, 0.12, 0.13),
    "worldNormal": (0.21, 0.22, 0.23),
    "worldTangent": (0.31, 0.32, 0.33),
    "worldBitangent": (0.41, 0.42, 0.43),
    "uv": (0.51, 0.52),
    "lightDirTS": (0.61, 0.62, 0.63),
    "viewDirTS": (0.71, 0.72, 0.73),
}
SM_INPUTS: dict[str, tuple[float, ...]] = {
    "worldPos": (0.11, 0.12, 0.13),
    "worldNormal": (0.21, 0.22, 0.23),
    "uv": (0.31, 0.32),
    "lightClipPos": (0.41, 0.42, 0.43, 0.44),
    "viewPosLight": (0.51, 0.52, 0.53, 0.54),
}
INPUT_VALUES = {"normal-mapping": NM_INPUTS, "shadow-mapping": SM_INPUTS}


# --------------------------------------------------------------------------- helpers


@pytest.fixture(scope="module")
def ctx(gl_ctx: Any) -> Any:
    return gl_ctx


def glsl_literal(values: tuple[float, ...]) -> str:
    return f"vec{len(values)}({', '.join(repr(float(v)) for v in values)})"


def stub_vertex_shader(exercise: str, values: dict[str, tuple[float, ...]]) -> str:
    """SPEC §2's vertex outputs, each a constant; a triangle that covers the whole target."""
    sets = "\n".join(f"    {name} = {glsl_literal(values[name])};" for name in values)
    return f"""#version 330 core
{SPEC_VS_OUTPUTS[exercise]}
void main() {{
{sets}
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}}
"""


def render(
    ctx: Any,
    glsl: str,
    exercise: str,
    *,
    inputs: dict[str, tuple[float, ...]] | None = None,
    uniforms: dict[str, Any] | None = None,
    textures: dict[str, tuple[float, float, float, float]] | None = None,
) -> np.ndarray:
    """One pixel of the translated shader, RGBA float32."""
    moderngl = pytest.importorskip("moderngl")
    program = ctx.program(
        vertex_shader=stub_vertex_shader(exercise, inputs or INPUT_VALUES[exercise]),
        fragment_shader=glsl,
    )
    owned = [program]
    try:
        for name, value in (uniforms or {}).items():
            if name in program:
                program[name].value = value
        for unit, (name, texel) in enumerate((textures or {}).items()):
            texture = ctx.texture((1, 1), 4, np.array(texel, "f4").tobytes(), dtype="f4")
            texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
            texture.use(unit)
            owned.append(texture)
            if name in program:
                program[name].value = unit
        target = FloatTarget(ctx, (1, 1))
        vao = ctx.vertex_array(program, [])
        owned += [target, vao]
        target.use()
        vao.render(moderngl.TRIANGLES, vertices=3)
        return target.read().reshape(4).copy()
    finally:
        for obj in reversed(owned):
            obj.release()


def read(rel: str) -> str:
    return (ROOT / rel).read_text(encoding="utf-8")


def normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def smoothstep(e0: float, e1: float, x: float) -> float:
    t = min(max((x - e0) / (e1 - e0), 0.0), 1.0)
    return t * t * (3 - 2 * t)


# --------------------------------------------------------------------------- tools and detection


def test_missing_tools_names_the_debian_packages(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(hlsl_tools.shutil, "which", lambda name: None)
    message = hlsl.missing_tools()
    assert message is not None and "\n" not in message
    for package in ("glslang-tools", "spirv-tools", "spirv-cross"):
        assert package in message
    with pytest.raises(EnvironmentProblem, match="glslang-tools"):
        hlsl.translate("float4 PS() : COLOR { return 1; }", exercise="normal-mapping")

    monkeypatch.setattr(
        hlsl_tools.shutil, "which", lambda name: None if name == "spirv-val" else "/usr/bin/" + name
    )
    message = hlsl.missing_tools()
    assert message is not None and "spirv-tools" in message and "glslang-tools" not in message


@needs_tools
def test_no_tool_missing_here() -> None:
    assert hlsl.missing_tools() is None


@pytest.mark.parametrize(("rel", "exercise"), FILES)
def test_templates_and_references_look_like_hlsl(rel: str, exercise: str) -> None:
    assert hlsl.looks_like_hlsl(read(rel))


def test_glsl_does_not_look_like_hlsl() -> None:
    glsl = """#version 330 core
in vec2 uv;
uniform sampler2D diffuseMap;
out vec4 fragColor;
void main() { fragColor = vec4(texture(diffuseMap, uv).rgb, 1.0); }
"""
    assert not hlsl.looks_like_hlsl(glsl)


def test_version_line_decides_for_glsl_even_with_hlsl_habits() -> None:
    habits = "#version 330 core\nin float3 worldPos;\nvoid main() { float3 c = saturate(1); }\n"
    assert not hlsl.looks_like_hlsl(habits)
    assert hlsl.looks_like_hlsl(habits.replace("#version 330 core", ""))


# --------------------------------------------------------------------------- the GLSL interface


@pytest.mark.parametrize("exercise", list(SPEC_SEMANTICS))
def test_public_tables_are_spec_6(exercise: str) -> None:
    types = {name: typ for typ, name in re.findall(r"out (\w+) (\w+);", SPEC_VS_OUTPUTS[exercise])}
    assert hlsl.INPUTS[exercise] == {
        sem: (name, types[name]) for sem, name in SPEC_SEMANTICS[exercise].items()
    }
    spec = SPEC_UNIFORMS[exercise]
    assert hlsl.SAMPLERS[exercise] == tuple(n for n, t in spec.items() if t == "sampler2D")
    assert hlsl.UNIFORMS[exercise] == {n: t for n, t in spec.items() if t != "sampler2D"}


@needs_tools
@pytest.mark.parametrize(("rel", "exercise"), FILES)
def test_translation_satisfies_spec_2_and_links(ctx: Any, rel: str, exercise: str) -> None:
    result = hlsl.translate(read(rel), exercise=exercise, filename=Path(rel).name)
    glsl = result.glsl
    print(f"{rel}: translated in {result.seconds * 1000:.1f} ms, entry {result.entry}")
    assert glsl.startswith("#version 330 core\n")
    assert result.warnings == ()
    spec_inputs = set(re.findall(r"^out (\w+) (\w+);$", SPEC_VS_OUTPUTS[exercise], re.M))
    declared_inputs = set(re.findall(r"^in (\w+) (\w+);$", glsl, re.M))
    assert declared_inputs and declared_inputs <= spec_inputs
    uniforms = re.findall(r"^uniform (\w+) (\w+);$", glsl, re.M)
    assert uniforms
    for typ, name in uniforms:
        assert SPEC_UNIFORMS[exercise][name] == typ
    assert re.findall(r"^out (\w+) (\w+);$", glsl, re.M) == [("vec4", "fragColor")]
    assert not re.search(r"uniform\s+\w+\s*\{|SPIRV_Cross|_sg_", glsl)
    program = ctx.program(vertex_shader=stub_vertex_shader(exercise, {}), fragment_shader=glsl)
    program.release()


@needs_tools
def test_reference_entry_points() -> None:
    assert hlsl.translate(read(FILES[2][0]), exercise="normal-mapping").entry == "PS"
    assert hlsl.translate(read(FILES[3][0]), exercise="normal-mapping").entry == "main"


def shuffled_probe(exercise: str, target: str, seed: int) -> str:
    """All inputs of the table under made-up names in a shuffled order, all of them used (so
    none is dropped), returning the one named ``target`` (SPEC name) as (xyz, 1)."""
    table = list(SPEC_SEMANTICS[exercise].items())
    random.Random(seed).shuffle(table)
    fields, others = [], []
    returned = ""
    for n, (semantic, name) in enumerate(table):
        size = len(INPUT_VALUES[exercise][name])
        fields.append(f"    float{size} v{n} : {semantic};")
        if name == target:
            returned = f"input.v{n}.xyz" if size >= 3 else f"float3(input.v{n}, 0)"
        else:
            others.append(f"input.v{n}.x")
    body = "\n".join(fields)
    return f"""
float probeZero;  // not one the grader sets: 0, but glslang cannot fold it away
struct Probe
{{
{body}
}};

float4 PS(Probe input) : COLOR0
{{
    float unused = {" + ".join(others)};
    return float4({returned} + probeZero * unused, 1);
}}
"""


@needs_tools
@pytest.mark.parametrize(
    ("exercise", "name"),
    [(ex, name) for ex, table in INPUT_VALUES.items() for name in table],
)
def test_inputs_are_bound_by_semantic_not_by_order(ctx: Any, exercise: str, name: str) -> None:
    source = shuffled_probe(exercise, name, seed=sum(map(ord, name)))
    result = hlsl.translate(source, exercise=exercise)
    pixel = render(ctx, result.glsl, exercise)
    value = INPUT_VALUES[exercise][name]
    expected = [*value[:3], *([0.0] * (3 - len(value[:3]))), 1.0]
    np.testing.assert_allclose(pixel, expected, atol=1e-6, err_msg=f"{name} did not arrive")


@needs_tools
def test_entry_parameters_and_conversions(ctx: Any) -> None:
    # parameters instead of a struct, lower-case semantics, TEXCOORD without index = TEXCOORD0,
    # and uv declared float4: the grader's float2 arrives as (u, v, 0, 1)
    source = """
float4 PS(float4 st : texcoord4, float3 p : TEXCOORD) : COLOR
{
    return float4(st.xy, p.z, st.w);
}
"""
    result = hlsl.translate(source, exercise="normal-mapping")
    assert "in vec2 uv;" in result.glsl and "in vec3 worldPos;" in result.glsl
    assert any("TEXCOORD4" in w and "float4" in w for w in result.warnings)
    pixel = render(ctx, result.glsl, "normal-mapping")
    np.testing.assert_allclose(pixel, [0.51, 0.52, 0.13, 1.0], atol=1e-6)


@needs_tools
def test_semantic_not_in_the_table_is_an_error_on_its_line() -> None:
    source = """float4 PS(float2 uv : TEXCOORD4,
          float4 tint : COLOR0) : COLOR0
{
    return float4(uv, 0, 1) * tint;
}
"""
    with pytest.raises(hlsl.HlslError) as info:
        hlsl.translate(source, exercise="normal-mapping")
    (message,) = info.value.messages
    assert message.line == 2
    assert "COLOR0" in message.text and "TEXCOORD4 = uv" in message.text


@needs_tools
def test_unused_input_with_any_semantic_is_fine() -> None:
    source = "float4 PS(float2 uv : TEXCOORD4, float4 c : COLOR1) : COLOR0 { return uv.xyxy; }"
    assert "in vec2 uv;" in hlsl.translate(source, exercise="normal-mapping").glsl


@needs_tools
def test_local_named_like_a_spec_input_does_not_shadow_it(ctx: Any) -> None:
    source = """
float4 PS(float3 p : TEXCOORD0) : COLOR0
{
    float3 worldPos = p * 2.0;
    float3 kAmbient = worldPos + 1.0;
    return float4(kAmbient - 1.0, 1);
}
"""
    result = hlsl.translate(source, exercise="normal-mapping")
    pixel = render(ctx, result.glsl, "normal-mapping")
    np.testing.assert_allclose(pixel, [0.22, 0.24, 0.26, 1.0], atol=1e-6)


@needs_tools
def test_output_must_be_one_float4() -> None:
    with pytest.raises(hlsl.HlslError, match="float4"):
        hlsl.translate(
            "float3 PS(float2 uv : TEXCOORD4) : COLOR0 { return uv.xyx; }",
            exercise="normal-mapping",
        )


# --------------------------------------------------------------------------- uniforms


@needs_tools
def test_uniforms_set_by_spec_name_change_the_output(ctx: Any) -> None:
    glsl = hlsl.translate(read(FILES[0][0]), exercise="normal-mapping").glsl
    base = {
        "lightPos": (0.11, 5.0, 0.13),
        "lightColor": (1.0, 1.0, 1.0),
        "kDiffuse": 0.0,
    }
    textures = {"diffuseMap": (0.5, 0.25, 1.0, 1.0)}
    dim = render(ctx, glsl, "normal-mapping", uniforms={**base, "kAmbient": 0.2}, textures=textures)
    bright = render(
        ctx, glsl, "normal-mapping", uniforms={**base, "kAmbient": 0.8}, textures=textures
    )
    np.testing.assert_allclose(dim[:3], [0.1, 0.05, 0.2], atol=1e-6)
    np.testing.assert_allclose(bright[:3], [0.4, 0.2, 0.8], atol=1e-6)


@needs_tools
def test_cbuffer_members_and_globals_become_plain_uniforms(ctx: Any) -> None:
    source = """
cbuffer Light : register(b0)
{
    float3 lightColor : packoffset(c0);
    float  kAmbient   : packoffset(c0.w);
};
float kDiffuse : register(c4);
float4 PS(float2 uv : TEXCOORD4) : SV_Target
{
    return float4(lightColor * kAmbient, kDiffuse);
}
"""
    result = hlsl.translate(source, exercise="normal-mapping")
    for line in ("uniform vec3 lightColor;", "uniform float kAmbient;", "uniform float kDiffuse;"):
        assert line in result.glsl
    assert "enhanced_layouts" not in result.glsl
    pixel = render(
        ctx,
        result.glsl,
        "normal-mapping",
        uniforms={"lightColor": (1.0, 0.5, 0.25), "kAmbient": 0.5, "kDiffuse": 0.75},
    )
    np.testing.assert_allclose(pixel, [0.5, 0.25, 0.125, 0.75], atol=1e-6)


@needs_tools
def test_default_values_warned_and_kept_for_uniforms_the_grader_does_not_set(ctx: Any) -> None:
    source = """
float kAmbient = 0.5;
float bias = 0.25;
float3 tint = float3(1, 0.5f, -2);
float4 PS(float2 uv : TEXCOORD4) : COLOR0
{
    return float4(tint * kAmbient, bias);
}
"""
    result = hlsl.translate(source, exercise="shadow-mapping")
    assert "uniform float kAmbient;" in result.glsl
    assert "uniform float bias = 0.25;" in result.glsl
    assert "uniform vec3 tint = vec3(1.0, 0.5, -2.0);" in result.glsl
    text = "\n".join(result.warnings)
    assert "line 2" in text and "kAmbient" in text and "grader sets it" in text
    assert "line 3" in text and "bias" in text
    pixel = render(ctx, result.glsl, "shadow-mapping", uniforms={"kAmbient": 1.0})
    np.testing.assert_allclose(pixel, [1.0, 0.5, -2.0, 0.25], atol=1e-6)


@needs_tools
def test_matrix_default_keeps_hlsl_row_order(ctx: Any) -> None:
    # the handout's bias matrix B, written the Direct3D way (rows; mul(v, M))
    source = """
float4x4 matBias = { 0.5, 0, 0, 0,   0, -0.5, 0, 0,   0, 0, 1, 0,   0.5, 0.5, 0, 1 };
float4 PS(float4 lc : TEXCOORD3) : COLOR0
{
    return mul(lc, matBias);
}
"""
    result = hlsl.translate(source, exercise="shadow-mapping")
    pixel = render(ctx, result.glsl, "shadow-mapping")
    x, y, z, w = SM_INPUTS["lightClipPos"]
    np.testing.assert_allclose(pixel, [0.5 * x + 0.5 * w, -0.5 * y + 0.5 * w, z, w], atol=1e-6)


@needs_tools
def test_unknown_uniform_is_warned() -> None:
    source = "float gain; float4 PS(float2 uv : TEXCOORD4) : COLOR0 { return gain; }"
    result = hlsl.translate(source, exercise="normal-mapping")
    assert any("gain" in w and "not one the grader sets" in w for w in result.warnings)


# --------------------------------------------------------------------------- textures


@needs_tools
def test_d3d10_texture_with_two_sampler_states_is_one_sampler_named_after_it(ctx: Any) -> None:
    source = """
Texture2D diffuseMap : register(t0);
Texture2D normalMap  : register(t1);
SamplerState pointClamp { Filter = MIN_MAG_MIP_POINT; AddressU = Clamp; AddressV = Clamp; };
SamplerState linearWrap;
float4 main(float2 uv : TEXCOORD4) : SV_Target
{
    return 0.5 * normalMap.Sample(pointClamp, uv) + 0.25 * normalMap.Sample(linearWrap, uv)
         + 0.125 * diffuseMap.Sample(linearWrap, uv);
}
"""
    result = hlsl.translate(source, exercise="normal-mapping")
    assert result.glsl.count("uniform sampler2D normalMap;") == 1
    assert "uniform sampler2D diffuseMap;" in result.glsl
    assert result.sampler_states == {"normalMap": hlsl.SamplerState("nearest", "clamp")}
    pixel = render(
        ctx,
        result.glsl,
        "normal-mapping",
        textures={"diffuseMap": (1.0, 0.0, 0.0, 1.0), "normalMap": (0.0, 1.0, 0.0, 1.0)},
    )
    np.testing.assert_allclose(pixel, [0.125, 0.75, 0.0, 0.875], atol=1e-6)


@needs_tools
def test_d3d9_sampler_bound_by_the_texture_its_sampler_state_names(ctx: Any) -> None:
    source = """
texture shadowMap;
sampler2D depthSampler = sampler_state
{
    Texture = <shadowMap>;
    MinFilter = Point; MagFilter = Point; MipFilter = None;
    AddressU = Border; AddressV = Border;
};
sampler2D diffuseMap = sampler_state { Texture = (diffuseTex); MipFilter = LINEAR; };
float4 PS(float2 uv : TEXCOORD2) : COLOR0
{
    return tex2D(depthSampler, uv) + 0.5 * tex2D(diffuseMap, uv);
}
"""
    result = hlsl.translate(source, exercise="shadow-mapping")
    assert "uniform sampler2D shadowMap;" in result.glsl
    assert "depthSampler" not in result.glsl
    assert result.sampler_states == {
        "shadowMap": hlsl.SamplerState("nearest", "border"),
        "diffuseMap": hlsl.SamplerState("mipmap", "wrap"),
    }
    pixel = render(
        ctx,
        result.glsl,
        "shadow-mapping",
        textures={"diffuseMap": (1.0, 0.0, 0.0, 1.0), "shadowMap": (0.0, 0.25, 0.0, 1.0)},
    )
    np.testing.assert_allclose(pixel, [0.5, 0.25, 0.0, 1.5], atol=1e-6)


@needs_tools
def test_template_sampler_states() -> None:
    result = hlsl.translate(read(FILES[4][0]), exercise="shadow-mapping")
    assert result.sampler_states == {
        "diffuseMap": hlsl.SamplerState("mipmap", "wrap"),
        "shadowMap": hlsl.SamplerState("nearest", "clamp"),
    }
    assert hlsl.translate(read(FILES[3][0]), exercise="normal-mapping").sampler_states == {}


# --------------------------------------------------------------------------- errors and lines


EFFECT_WITH_ERROR = """// line 1
technique First
{
    pass P0
    {
        PixelShader = compile ps_3_0 Shade();
    }
}
texture diffuseTex < string ResourceName = "bricks.png"; >;
sampler2D diffuseMap = sampler_state
{
    Texture   = <diffuseTex>;
    MinFilter = Linear;
    MagFilter = Linear;
};
float3 lightColor : register(c0) = {1, 1, 1};
float4 Shade(float2 uv : TEXCOORD4) : COLOR0
{
    float3 c = tex2D(diffuseMap, uv).rgb * lightColor;
    return float4(c * undefinedThing, 1);
}
"""


@needs_tools
def test_compile_error_is_reported_on_the_students_line() -> None:
    assert EFFECT_WITH_ERROR.splitlines()[19].strip().startswith("return float4(c * undefined")
    with pytest.raises(hlsl.HlslError) as info:
        hlsl.translate(EFFECT_WITH_ERROR, exercise="normal-mapping", filename="ana.fx")
    messages = info.value.messages
    assert messages and messages[0].line == 20
    assert "undefinedThing" in messages[0].text
    assert all(m.line in (None, 20) for m in messages)


@needs_tools
def test_same_effect_without_the_error_uses_the_technique_entry() -> None:
    fixed = EFFECT_WITH_ERROR.replace("c * undefinedThing", "c")
    result = hlsl.translate(fixed, exercise="normal-mapping")
    assert result.entry == "Shade"
    assert result.sampler_states == {"diffuseMap": hlsl.SamplerState("linear", "wrap")}
    assert any("line 16" in w and "lightColor" in w for w in result.warnings)


@needs_tools
def test_crlf_and_error_after_block_comment() -> None:
    source = (
        "/* a\n   comment\n*/\r\nfloat4 PS(float2 uv : TEXCOORD4) : COLOR0\r\n"
        "{\r\n  return nope;\r\n}\r\n"
    )
    with pytest.raises(hlsl.HlslError) as info:
        hlsl.translate(source, exercise="normal-mapping")
    assert info.value.messages[0].line == 6


@needs_tools
def test_entry_point_choice() -> None:
    two = """
float4 helper(float2 uv : TEXCOORD4) : COLOR0 { return float4(uv, 0, 1); }
float4 PS(float2 uv : TEXCOORD4) : COLOR0 { return float4(uv, 1, 1); }
"""
    assert hlsl.translate(two, exercise="normal-mapping").entry == "PS"
    assert hlsl.translate(two, exercise="normal-mapping", entry="helper").entry == "helper"
    with pytest.raises(hlsl.HlslError, match="'nothere' not found"):
        hlsl.translate(two, exercise="normal-mapping", entry="nothere")
    with pytest.raises(hlsl.HlslError, match="no pixel shader entry point"):
        hlsl.translate(
            two.replace("PS(", "other(").replace("helper(", "h2("), exercise="normal-mapping"
        )


def test_hlsl_error_survives_pickling() -> None:
    error = hlsl.HlslError(
        [hlsl.CompileMessage(3, "'x' : undeclared"), hlsl.CompileMessage(None, "y")]
    )
    copy = pickle.loads(pickle.dumps(error))
    assert copy.messages == error.messages
    assert str(copy) == "line 3: 'x' : undeclared\ny"


@needs_tools
def test_include_is_rejected_on_its_line() -> None:
    with pytest.raises(hlsl.HlslError) as info:
        hlsl.translate('\n#include "common.fxh"\n', exercise="normal-mapping")
    assert info.value.messages[0].line == 2


# --------------------------------------------------------------------------- the references' math


NM_CASE: dict[str, tuple[float, ...]] = {
    "worldPos": (0.3, -0.2, 0.5),
    "worldNormal": (0.1, 0.9, 0.2),
    "worldTangent": (0.8, -0.1, 0.3),
    "worldBitangent": (-0.2, 0.1, 0.9),
    "uv": (0.25, 0.75),
    "lightDirTS": (0.3, 0.5, 0.8),
    "viewDirTS": (-0.2, 0.4, 0.9),
}
NM_UNIFORMS = {
    "lightPos": (2.0, 3.0, 1.0),
    "eyePos": (-1.0, 2.0, 4.0),
    "lightColor": (1.0, 0.9, 0.8),
    "kAmbient": 0.15,
    "kDiffuse": 0.7,
    "kSpecular": 0.5,
    "shininess": 24.0,
}
NM_TEXTURES = {"diffuseMap": (0.8, 0.5, 0.3, 1.0), "normalMap": (0.6, 0.45, 0.85, 1.0)}


def nm_expected(model: str) -> np.ndarray:
    """SPEC §2's normal-mapping formulas in numpy."""
    v_in = {k: np.array(v, "f8") for k, v in NM_CASE.items()}
    u = {k: np.array(v, "f8") for k, v in NM_UNIFORMS.items()}
    albedo = np.array(NM_TEXTURES["diffuseMap"][:3])
    c = np.array(NM_TEXTURES["normalMap"][:3]) * 2 - 1
    color = u["lightColor"]
    if model == "template":
        n = normalize(v_in["worldNormal"])
        l_dir = normalize(u["lightPos"] - v_in["worldPos"])
        spec = np.zeros(3)
    elif model == "blinn":
        tbn = np.column_stack(
            [normalize(v_in[k]) for k in ("worldTangent", "worldBitangent", "worldNormal")]
        )
        n = normalize(tbn @ c)
        l_dir = normalize(u["lightPos"] - v_in["worldPos"])
        view = normalize(u["eyePos"] - v_in["worldPos"])
        h = normalize(l_dir + view)
        spec = u["kSpecular"] * max(n @ h, 0.0) ** u["shininess"] * color
    else:
        n = normalize(c)
        l_dir = normalize(v_in["lightDirTS"])
        view = normalize(v_in["viewDirTS"])
        r = 2 * (n @ l_dir) * n - l_dir
        spec = u["kSpecular"] * max(r @ view, 0.0) ** u["shininess"] * color
    rgb = u["kAmbient"] * albedo + u["kDiffuse"] * max(n @ l_dir, 0.0) * albedo * color + spec
    return np.array([*rgb, 1.0])


@needs_tools
@pytest.mark.parametrize(
    ("rel", "model"),
    [(FILES[0][0], "template"), (FILES[2][0], "blinn"), (FILES[3][0], "phong")],
)
def test_normal_mapping_math_equals_spec(ctx: Any, rel: str, model: str) -> None:
    glsl = hlsl.translate(read(rel), exercise="normal-mapping").glsl
    pixel = render(
        ctx, glsl, "normal-mapping", inputs=NM_CASE, uniforms=NM_UNIFORMS, textures=NM_TEXTURES
    )
    expected = nm_expected(model)
    assert expected[:3].min() > 0.05  # every term contributes
    np.testing.assert_allclose(pixel, expected, rtol=1e-5, atol=1e-6)


SM_CASE: dict[str, tuple[float, ...]] = {
    "worldPos": (0.4, 0.0, -0.3),
    "worldNormal": (0.0, 2.0, 0.1),
    "uv": (0.5, 0.5),
    "lightClipPos": (0.3, -0.6, 1.8, 2.0),
    "viewPosLight": (0.2, -0.1, 5.0, 1.0),
}
SM_UNIFORMS = {
    "xMaxDepth": 10.0,
    "lightPos": (0.0, 4.0, 0.0),
    "lightDir": (0.0, -1.0, 0.0),
    "spotCosOuter": 0.97,
    "spotCosInner": 0.995,
    "lightColor": (1.0, 0.95, 0.9),
    "kAmbient": 0.2,
    "kDiffuse": 0.8,
}


@needs_tools
@pytest.mark.parametrize(
    ("rel", "stored", "lit"),
    [
        (FILES[4][0], 0.495, True),  # stored >= 5/10 - 0.01: lit
        (FILES[4][0], 0.485, False),  # stored < 0.49: ambient only
        (FILES[1][0], 0.0, True),  # the template has no shadow test
    ],
)
def test_shadow_mapping_math_equals_spec(ctx: Any, rel: str, stored: float, lit: bool) -> None:
    glsl = hlsl.translate(read(rel), exercise="shadow-mapping").glsl
    albedo = (0.7, 0.6, 0.5, 1.0)
    pixel = render(
        ctx,
        glsl,
        "shadow-mapping",
        inputs=SM_CASE,
        uniforms=SM_UNIFORMS,
        textures={"diffuseMap": albedo, "shadowMap": (stored, 0.0, 0.0, 1.0)},
    )
    u = {k: np.array(v, "f8") for k, v in SM_UNIFORMS.items()}
    pos = np.array(SM_CASE["worldPos"])
    n = normalize(np.array(SM_CASE["worldNormal"]))
    l_dir = normalize(u["lightPos"] - pos)
    spot = smoothstep(0.97, 0.995, float(normalize(pos - u["lightPos"]) @ u["lightDir"]))
    assert 0.0 < spot < 1.0  # inside the penumbra: the smoothstep itself is tested
    a = np.array(albedo[:3])
    ambient = u["kAmbient"] * a
    diffuse = u["kDiffuse"] * max(n @ l_dir, 0.0) * spot * a * u["lightColor"]
    expected = ambient + diffuse if lit else ambient
    np.testing.assert_allclose(pixel, [*expected, 1.0], rtol=1e-5, atol=1e-6)


# --------------------------------------------------------------------------- speed


@needs_tools
def test_translation_time(record_property: Any) -> None:
    """The issue's budget: at most 0.15 s per submission (three subprocesses)."""
    timings = {}
    for rel, exercise in FILES:
        source = read(rel)
        runs = []
        for _ in range(5):
            started = time.perf_counter()
            hlsl.translate(source, exercise=exercise)
            runs.append(time.perf_counter() - started)
        timings[rel] = statistics.median(runs)
        print(f"translate {rel}: median {timings[rel] * 1000:.1f} ms of 5")
        record_property(f"translate_ms[{rel}]", round(timings[rel] * 1000, 1))
    # generous bound against a loaded CI machine; the figure itself is printed
    assert max(timings.values()) < 1.0


# --------------------------------------------------------------------------- intrinsics
# Each intrinsic the lab's effect files use, translated and rendered, against its Direct3D
# definition (the HLSL reference's formulas), at inputs that reach its corners: negative
# arguments, the gates of lit(), fmod's sign. a, b come in as uv, c, d, e as worldPos.


def _lit(a: float, b: float, c: float, *_: float) -> list[float]:
    return [1.0, max(a, 0.0), 0.0 if a < 0 or b < 0 else b**c, 1.0]


def _frac(x: float) -> float:
    return x - np.floor(x)


M = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 10.0]])
INTRINSICS: dict[str, tuple[str, Any]] = {
    "lit": ("lit(a, b, c)", _lit),
    "saturate": (
        "float4(saturate(a), saturate(b), saturate(c), 1)",
        lambda a, b, c, *_: [min(max(x, 0), 1) for x in (a, b, c)] + [1],
    ),
    "lerp": (
        "float4(lerp(a, b, c), lerp(c, a, 0.25), 0, 1)",
        lambda a, b, c, *_: [a + (b - a) * c, c + (a - c) * 0.25, 0, 1],
    ),
    "frac": (
        "float4(frac(a), frac(b), frac(c * 3.7), 1)",
        lambda a, b, c, *_: [_frac(a), _frac(b), _frac(c * 3.7), 1],
    ),
    "fmod": (
        "float4(fmod(a, 0.75), fmod(b, -0.6), fmod(c, 1.3), 1)",
        lambda a, b, c, *_: [
            float(np.fmod(a, 0.75)),
            float(np.fmod(b, -0.6)),
            float(np.fmod(c, 1.3)),
            1,
        ],
    ),
    "step": (
        "float4(step(a, b), step(b, a), step(0.0, c), 1)",
        lambda a, b, c, *_: [float(b >= a), float(a >= b), float(c >= 0), 1],
    ),
    "smoothstep": (
        "float4(smoothstep(-0.5, 0.8, a), smoothstep(0.1, 0.2, b), 0, 1)",
        lambda a, b, *_: [smoothstep(-0.5, 0.8, a), smoothstep(0.1, 0.2, b), 0, 1],
    ),
    "rsqrt": (
        "float4(rsqrt(abs(a) + 0.5), rsqrt(c * c + 1.0), 0, 1)",
        lambda a, b, c, *_: [1 / np.sqrt(abs(a) + 0.5), 1 / np.sqrt(c * c + 1), 0, 1],
    ),
    "reflect": (
        "float4(reflect(float3(a, b, c), normalize(float3(d, e, 1.0))), 1)",
        lambda a, b, c, d, e: [
            *(
                np.array([a, b, c])
                - 2
                * np.dot(normalize(np.array([d, e, 1.0])), [a, b, c])
                * normalize(np.array([d, e, 1.0]))
            ),
            1,
        ],
    ),
    "mul(v, M)": (
        "float4(mul(float3(a, b, c), M), 1)",
        lambda a, b, c, *_: [*(np.array([a, b, c]) @ M), 1],
    ),
    "mul(M, v)": (
        "float4(mul(M, float3(a, b, c)), 1)",
        lambda a, b, c, *_: [*(M @ np.array([a, b, c])), 1],
    ),
    "cross": (
        "float4(cross(float3(a, b, c), float3(d, e, 1.0)), 1)",
        lambda a, b, c, d, e: [*np.cross([a, b, c], [d, e, 1.0]), 1],
    ),
    "distance": (
        "float4(distance(float3(a, b, c), float3(d, e, 0)), length(float2(a, b)), 0, 1)",
        lambda a, b, c, d, e: [
            float(np.linalg.norm([a - d, b - e, c])),
            float(np.hypot(a, b)),
            0,
            1,
        ],
    ),
    "pow": (
        "float4(pow(abs(a) + 0.1, c), pow(2.0, b), 0, 1)",
        lambda a, b, c, *_: [(abs(a) + 0.1) ** c, 2.0**b, 0, 1],
    ),
}
POINTS = [
    (0.3, 0.6, 8.0, 0.2, -0.4),
    (-0.4, 0.7, 2.5, -1.1, 0.3),
    (0.5, -0.2, 16.0, 0.7, 0.9),
    (1.7, -1.3, -0.45, 0.0, -2.0),
]


@needs_tools
@pytest.mark.parametrize("name", list(INTRINSICS))
def test_intrinsic_matches_its_d3d_definition(ctx: Any, name: str) -> None:
    expr, d3d = INTRINSICS[name]
    source = f"""
static const float3x3 M = {{ 1, 2, 3,  4, 5, 6,  7, 8, 10 }};
float4 PS(float2 uv : TEXCOORD4, float3 p : TEXCOORD0) : COLOR0
{{
    float a = uv.x, b = uv.y, c = p.x, d = p.y, e = p.z;
    return {expr};
}}
"""
    glsl = hlsl.translate(source, exercise="normal-mapping").glsl
    for a, b, c, d, e in POINTS:
        inputs = {**NM_INPUTS, "uv": (a, b), "worldPos": (c, d, e)}
        got = render(ctx, glsl, "normal-mapping", inputs=inputs)
        want = np.array(d3d(a, b, c, d, e), dtype=np.float64)
        np.testing.assert_allclose(
            got, want, rtol=2e-5, atol=2e-5, err_msg=f"{name} at a, b, c, d, e = {(a, b, c, d, e)}"
        )


# --------------------------------------------------------------------------- effect files as handed in


def corpus(rel: str) -> str:
    return (ROOT / "tests" / "corpus" / rel).read_text(encoding="utf-8")


@needs_tools
def test_the_scenes_pixel_shader_is_graded_not_the_depth_pass() -> None:
    src = corpus("shadow-mapping/pass_fx_depth_technique_first.fx")
    tr = hlsl.translate(src, exercise="shadow-mapping")
    assert tr.entry == "ShadowedScenePixelShader", tr.entry
    assert "ShadowMapPixelShader, of technique ShadowMap, samples none" in tr.entry_note, (
        tr.entry_note
    )
    assert "depth pass" in tr.entry_note and "--entry" in tr.entry_note
    forced = hlsl.translate(src, exercise="shadow-mapping", entry="ShadowMapPixelShader")
    assert forced.entry == "ShadowMapPixelShader" and "(--entry)" in forced.entry_note


@needs_tools
def test_compile_arguments_bind_the_uniform_parameters(ctx: Any) -> None:
    source = """
float4 PS(float2 uv : TEXCOORD4, uniform bool bRed, uniform float level) : COLOR0
{
    return bRed ? float4(level, 0, 0, 1) : float4(0, level, 0, 1);
}
technique T { pass P { PixelShader = compile ps_2_0 PS(true, 0.25); } }
"""
    tr = hlsl.translate(source, exercise="normal-mapping")
    assert not [w for w in tr.warnings if "argument" in w or "bRed" in w], tr.warnings
    np.testing.assert_allclose(render(ctx, tr.glsl, "normal-mapping"), [0.25, 0, 0, 1], atol=1e-6)
    fewer = source.replace("PS(true, 0.25)", "PS(false)")
    tr = hlsl.translate(fewer, exercise="normal-mapping")
    assert any("gives no value for level" in w for w in tr.warnings), tr.warnings


@needs_tools
def test_a_sampler_without_its_texture_is_an_error_naming_it() -> None:
    src = corpus("shadow-mapping/fail_compile_fx_sampler_without_texture.fx")
    with pytest.raises(hlsl.HlslError) as err:
        hlsl.translate(src, exercise="shadow-mapping")
    (msg,) = err.value.messages
    line = src.splitlines()[msg.line - 1]
    assert "sampler2D shadowMap" in line, (msg.line, line)
    assert "shadowMap" in msg.text and "Texture = <shadowTex>;" in msg.text, msg.text


@needs_tools
def test_a_struct_without_its_semicolon_is_a_parse_error_at_its_brace() -> None:
    src = corpus("shadow-mapping/fail_compile_fx_struct_missing_semicolon.fx")
    with pytest.raises(hlsl.HlslError) as err:
        hlsl.translate(src, exercise="shadow-mapping")
    msg = err.value.messages[0]
    assert src.splitlines()[msg.line - 1].strip() == "}", msg.line
    assert "';' expected" in msg.text and "PS_INPUT" in msg.text, msg.text


@needs_tools
def test_a_technique_naming_a_missing_function_cites_its_compile_line() -> None:
    src = read("grader/data/reference_shaders/shadow_mapping.fx").replace(
        "compile ps_3_0 PS()", "compile ps_3_0 PSMain()"
    )
    with pytest.raises(hlsl.HlslError) as err:
        hlsl.translate(src, exercise="shadow-mapping")
    msg = err.value.messages[0]
    assert "compile ps_3_0 PSMain()" in src.splitlines()[msg.line - 1], msg.line
    assert "'PSMain' not found" in msg.text, msg.text


@needs_tools
def test_a_color0_input_is_reported_at_its_own_line_not_a_returns() -> None:
    source = """float3 lightPos;

float4 DepthPS(float2 uv : TEXCOORD4) : COLOR0
{
    return float4(uv, 0, 1);
}

float4 PS(float2 uv : TEXCOORD4,
          float4 tint : COLOR0) : COLOR0
{
    return tint * uv.x;
}
technique T { pass P { PixelShader = compile ps_2_0 PS(); } }
"""
    with pytest.raises(hlsl.HlslError) as err:
        hlsl.translate(source, exercise="normal-mapping")
    msg = err.value.messages[0]
    assert msg.line == 9 and "COLOR0" in msg.text, (msg.line, msg.text)


@needs_tools
def test_a_clamping_sampler_state_on_a_repeated_texture_is_said() -> None:
    src = read("grader/data/reference_shaders/shadow_mapping.fx")
    clamp = src.replace(
        "    AddressU  = Wrap;\n    AddressV  = Wrap;",
        "    AddressU  = Clamp;\n    AddressV  = Clamp;",
        1,
    )
    assert clamp != src
    said = [
        w for w in hlsl.translate(clamp, exercise="shadow-mapping").warnings if "diffuseMap" in w
    ]
    assert said and "address mode to clamp" in said[0] and "Wrap" in said[0], said
    assert not hlsl.translate(src, exercise="shadow-mapping").warnings


#: Scalars where vectors are expected, in the call forms effect files use (issue 14: "a scalar
#: passed to a vector parameter produced invalid SPIR-V"): each must translate, build and
#: grade like the file it was written into. (helper function, the albedo line)
SCALAR_CALLS = {
    "float3-param": ("float3 s3(float3 x, float3 k) { return x * k; }", "s3(ALBEDO, 1.0f)"),
    "float3-param-int": ("float3 s3(float3 x, float3 k) { return x * k; }", "s3(ALBEDO, 1)"),
    "float3-param-variable": ("float3 s3(float3 x) { return x; }", "ALBEDO * s3(one)"),
    "float3-param-dot": ("float3 s3(float3 x) { return x; }", "ALBEDO * s3(dot(one, one))"),
    "float4-param-swizzled": ("float4 id4(float4 x) { return x; }", "id4(1.0f).rgb * ALBEDO"),
    "half3-param": ("half3 h3(half3 x) { return x; }", "ALBEDO * h3(1.0h)"),
    "float3-return": ("float3 ones() { return 1.0f; }", "ALBEDO * ones()"),
    "inout-float3": ("void acc(inout float3 c, float3 add) { c += add; }", "ALBEDO + 0.0f * one"),
    "overloads": (
        "float3 k(float3 x) { return x; } float k(float x) { return x; }",
        "ALBEDO * k(1.0f)",
    ),
    "lerp": ("", "lerp(ALBEDO, 0.0f, 0.0f)"),
    "max-int": ("", "max(ALBEDO, 0)"),
    "clamp-int": ("", "clamp(ALBEDO, 0, 1)"),
    "smoothstep": ("", "ALBEDO * smoothstep(0, 1, float3(1, 1, 1))"),
    "pow-vector-scalar": ("", "pow(ALBEDO, 1.0f)"),
    "mul-scalar": ("", "mul(1.0f, ALBEDO)"),
    "fmod-vector-scalar": ("", "tex2D(diffuseMap, fmod(input.uv + 2.0f, 1.0f)).rgb"),
    "cast": ("", "ALBEDO * (float3)1.0f"),
    "saturate-int": ("", "ALBEDO * saturate(1)"),
    "tex2Dlod": ("", "tex2Dlod(diffuseMap, float4(input.uv, 0, 0)).rgb"),
    # a 'uniform' parameter of a helper (3ds Max, FX Composer) given a scalar of globals: glslang wrote
    # invalid SPIR-V for it until the keyword, which means nothing there, was dropped
    "uniform-param-of-a-helper": (
        "half4 sc(half3 x, uniform half4 k) { return half4(x, 1) * k; }",
        "sc(ALBEDO, max(kAmbient, 0.5) / max(kAmbient, 0.5)).rgb",
    ),
}


@pytest.fixture(scope="module")
def hlsl_grader() -> Any:
    from grader.engine import Grader
    from grader.settings import Settings

    g = Grader(Settings(exercise="normal-mapping", language="hlsl"))
    yield g
    g.close()


@pytest.mark.parametrize("name", sorted(SCALAR_CALLS))
def test_scalars_where_vectors_go_translate_and_grade(hlsl_grader: Any, name: str) -> None:
    helper, expr = SCALAR_CALLS[name]
    base = (ROOT / "tests/corpus/normal-mapping/pass_hlsl_d3d9_blinn_mul_tbn.fx").read_text()
    line = "    float3 albedo = tex2D(diffuseMap, input.uv).rgb;"
    assert line in base
    src = base.replace(
        "float4 PS(PS_INPUT input) : COLOR0", f"{helper}\nfloat4 PS(PS_INPUT input) : COLOR0"
    )
    src = src.replace(
        line,
        "    float one = 1.0f;\n    float3 albedo = "
        + expr.replace("ALBEDO", "tex2D(diffuseMap, input.uv).rgb")
        + ";",
    )
    report = hlsl_grader.grade(source=src.encode(), submission=f"{name}.fx").report
    errors = [e.message[:200] for e in report.compile_errors]
    assert report.status == "graded" and report.score == report.max_score, (
        f"{name}: {report.status}, {report.score}; {errors or [c.message for c in report.checks if not c.passed]}"
    )


def test_a_compile_argument_naming_the_parameter_is_the_global(hlsl_grader: Any) -> None:
    """'compile ps_3_0 PS(lightColor)' for 'uniform float3 lightColor' (3ds Max's habit): the
    constant bound to the parameter is the global of that name."""
    base = (ROOT / "tests/corpus/normal-mapping/pass_hlsl_d3d9_blinn_mul_tbn.fx").read_text()
    src = base.replace(
        "float4 PS(PS_INPUT input) : COLOR0",
        "float4 PS(PS_INPUT input, uniform float3 lightColor) : COLOR0",
    )
    src = src.replace("compile ps_3_0 PS()", "compile ps_3_0 PS(lightColor)")
    assert src.count("lightColor)") >= 2
    report = hlsl_grader.grade(source=src.encode(), submission="own.fx").report
    assert report.status == "graded" and report.score == report.max_score, (
        f"{report.status} {report.score}: {[c.message for c in report.checks if not c.passed]}"
    )
