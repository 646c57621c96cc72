"""What a shader declares beyond the lab's interface reads as nothing, never as something else:
its own samplers read black on units of their own, an effect global's annotation does not eat
its default value (public effect files, issue 14)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from edits import edited

from grader.engine import Grader
from grader.settings import Settings

ROOT = Path(__file__).resolve().parent.parent
NM = ROOT / "grader/data/reference_shaders/normal_mapping_blinn.frag"
FX = ROOT / "tests/corpus/normal-mapping/pass_hlsl_d3d9_blinn_mul_tbn.fx"


@pytest.fixture(scope="module")
def graders() -> Iterator[dict[str, Grader]]:
    made = {
        "glsl": Grader(Settings(exercise="normal-mapping")),
        "hlsl": Grader(Settings(exercise="normal-mapping", language="hlsl")),
    }
    yield made
    for g in made.values():
        g.close()


#: Samplers of the shader's own, each with the use it was written for: every one reads a black
#: texture of its type on a unit of its own. A cube map (NVIDIA's bump-reflect material) left on
#: texture unit 0 beside diffuseMap's 2D texture made every draw fail and the renders black,
#: which normal_map then passed with an error of 0; a 2D one read diffuseMap.
OWN_SAMPLERS = {
    "samplerCube": (
        "uniform samplerCube envMap;",
        (
            r"fragColor = vec4\(ambient \+ diffuse \+ specular, 1\.0\);",
            "fragColor = vec4(ambient + diffuse + specular + texture(envMap, n).rgb, 1.0);",
        ),
    ),
    "sampler2D": (
        "uniform sampler2D glossMap;",
        (
            r"vec3 albedo = texture\(diffuseMap, uv\)\.rgb;",
            "vec3 albedo = texture(diffuseMap, uv).rgb * (1.0 + texture(glossMap, uv).r);",
        ),
    ),
}


@pytest.mark.parametrize("kind", sorted(OWN_SAMPLERS))
def test_a_sampler_of_ones_own_reads_black_and_leaves_the_render(
    graders: dict[str, Grader], kind: str
) -> None:
    declaration, use = OWN_SAMPLERS[kind]
    src = edited(NM, (r"out vec4 fragColor;", f"out vec4 fragColor;\n{declaration}"), use)
    report = graders["glsl"].grade(source=src, submission=f"{kind}.frag").report
    assert report.score == report.max_score, (
        f"{kind}: the sampler read a texture or broke the draws: {report.score}: "
        f"{[c.message for c in report.checks if not c.passed]}"
    )


def test_an_annotated_global_keeps_its_default(graders: dict[str, Grader]) -> None:
    """'float Gain <string UIName = "Gain";> = 1.0;' (FX Composer, 3ds Max): the annotation's
    '=' was taken for the initialiser, so Gain was 0 and the albedo black."""
    src = edited(
        FX,
        (
            r"float  kAmbient;",
            'float  kAmbient;\nfloat Gain <string UIName = "Gain"; float UIMin = 0.0;> = 1.0;',
        ),
        (
            r"float3 albedo = tex2D\(diffuseMap, input\.uv\)\.rgb;",
            "float3 albedo = Gain * tex2D(diffuseMap, input.uv).rgb;",
        ),
    )
    report = graders["hlsl"].grade(source=src, submission="gain.fx").report
    assert report.score == report.max_score, (
        f"{report.score}: {[c.message for c in report.checks if not c.passed]}; {report.warnings}"
    )
    assert any("Gain" in w and "1.0" in w for w in report.warnings), report.warnings


def test_light_taken_away_where_the_surface_faces_away_is_named(graders: dict[str, Grader]) -> None:
    """An unclamped n.l hidden by a clamp at the end (RenderMonkey's stock bump shader): the
    diffuse term darkens the ambient on the side turned away; base_lighting says so, and
    normal_map (the normal is right) passes."""
    src = edited(
        NM,
        (r"max\(dot\(n, l\), 0\.0\)", "dot(n, l)"),
        (
            r"fragColor = vec4\(ambient \+ diffuse \+ specular, 1\.0\);",
            "fragColor = vec4(max(ambient + diffuse, 0.0) + specular, 1.0);",
        ),
    )
    report = graders["glsl"].grade(source=src, submission="unclamped.frag").report
    checks = {c.id: c for c in report.checks}
    base = checks["base_lighting"]
    assert not base.passed and "takes light away" in base.message, base.message
    assert checks["normal_map"].passed, checks["normal_map"].message
