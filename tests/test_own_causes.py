"""Each check names the cause it measures, not a neighbour's (session 10's red-team classes):

- shadow mapping: a depth compared larger than the map's (the point-light idiom's distance,
  clip z, a bias the wrong way) is told from a wrong lookup by the render under a flat map,
  where every lookup reads the same value; then lit surfaces shadow themselves, and no_acne
  says so on its own instead of deferring to shadow_placement's lookup hint;
- spotlight looks at the surfaces inside the cone that face away from the light (an unclamped
  n.l there made no check fail), and says which way the light outside the cone is wrong;
- the student's ambient is their kDiffuse = 0 render where that takes their light away (a spot
  factor on the ambient term is not "no ambient");
- normal mapping: a Blinn or Phong highlight with a multiple of shininess as its exponent is
  named as that, not as "differs from both models".

Every expectation was written from the edit before the grader ran.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from edits import edited

from grader.checks import shadow_placement, specular, spotlight
from grader.engine import Grader
from grader.report.model import Report
from grader.settings import Settings

REFS = Path(__file__).resolve().parent.parent / "grader/data/reference_shaders"
SM, NM, PH = (
    REFS / "shadow_mapping.frag",
    REFS / "normal_mapping_blinn.frag",
    REFS / "normal_mapping_phong.frag",
)
DEPTH = r"(?<=bool lit = stored >= )viewPosLight\.z / xMaxDepth - 0\.01"
LOOKUP = r"vec2 st = lightClipPos\.xy / lightClipPos\.w \* 0\.5 \+ 0\.5;"


@pytest.fixture(scope="module")
def graders() -> Iterator[dict[str, Grader]]:
    made = {ex: Grader(Settings(exercise=ex)) for ex in ("normal-mapping", "shadow-mapping")}
    yield made
    for g in made.values():
        g.close()


def _grade(graders: dict[str, Grader], exercise: str, source: bytes) -> Report:
    return graders[exercise].grade(source=source, submission="case.frag").report


def _states(report: Report) -> dict[str, str]:
    return {c.id: c.state for c in report.checks}


#: (edit of the reference, no_acne's state, whether shadow_placement blames the depth)
DEPTHS = {
    # a depth compared larger than the map's: self-shadowing, whatever the lookup
    "radial distance": (
        (DEPTH, "length(worldPos - lightPos) / xMaxDepth - 0.01"),
        "failed",
        True,
    ),
    "bias the wrong way": ((DEPTH, "viewPosLight.z / xMaxDepth + 0.01"), "failed", True),
    "clip-space z": ((DEPTH, "lightClipPos.z / lightClipPos.w - 0.01"), "failed", True),
    # a wrong lookup with the right depth: the shadows move; acne is not the cause
    "v flipped": (
        (LOOKUP, "vec2 st = lightClipPos.xy / lightClipPos.w * vec2(0.5, -0.5) + 0.5;"),
        "not_measured",
        False,
    ),
    "no perspective divide": (
        (LOOKUP, "vec2 st = lightClipPos.xy * 0.5 + 0.5;"),
        "not_measured",
        False,
    ),
}


@pytest.mark.parametrize("name", DEPTHS)
def test_a_depth_compared_too_deep_is_told_from_a_wrong_lookup(
    graders: dict[str, Grader], name: str
) -> None:
    edit, acne, blames_depth = DEPTHS[name]
    report = _grade(graders, "shadow-mapping", edited(SM, edit))
    states = _states(report)
    placement = next(c for c in report.checks if c.id == "shadow_placement")
    assert states["shadow_placement"] == "failed", f"{name}: {placement.message}"
    assert states["no_acne"] == acne, (
        f"{name}: no_acne is {states['no_acne']}, expected {acne}; "
        f"{next(c.message for c in report.checks if c.id == 'no_acne')}"
    )
    assert (placement.hint == shadow_placement.SELF_HINT) is blames_depth, (
        f"{name}: shadow_placement's hint {placement.hint!r}"
    )


@pytest.mark.parametrize("bias", ["0.0", "0.005", "0.02"])
def test_accepted_biases_are_not_a_deeper_depth(graders: dict[str, Grader], bias: str) -> None:
    report = _grade(
        graders, "shadow-mapping", edited(SM, (DEPTH, f"viewPosLight.z / xMaxDepth - {bias}"))
    )
    assert report.passed, [(c.id, c.message) for c in report.checks if not c.passed]


DIFFUSE = r"max\(dot\(n, l\), 0\.0\)"


def test_an_unclamped_diffuse_term_fails_spotlight_where_surfaces_face_away(
    graders: dict[str, Grader],
) -> None:
    report = _grade(graders, "shadow-mapping", edited(SM, (DIFFUSE, "dot(n, l)")))
    failed = {c.id for c in report.checks if not c.passed}
    spot = next(c for c in report.checks if c.id == "spotlight")
    assert failed == {"spotlight"}, f"failed {sorted(failed)}; spotlight: {spot.message}"
    assert spot.hint == spotlight.AWAY_HINT, spot.message
    assert spot.metrics["away"] > 0.05, f"away error {spot.metrics['away']}"


def test_a_spot_factor_on_the_ambient_term_is_named_and_the_shadows_still_hold_it(
    graders: dict[str, Grader],
) -> None:
    source = edited(
        SM, (r"vec3 ambient = kAmbient \* albedo;", "vec3 ambient = kAmbient * albedo * spot;")
    )
    report = _grade(graders, "shadow-mapping", source)
    states = _states(report)
    spot = next(c for c in report.checks if c.id == "spotlight")
    assert states["spotlight"] == "failed", spot.message
    assert states["shadow_ambient_only"] == "passed", next(
        c.message for c in report.checks if c.id == "shadow_ambient_only"
    )
    assert spot.hint == spotlight.AMBIENT_HINT, spot.message
    assert "darker than the ambient term alone" in spot.message, spot.message


SHININESS = r"\), shininess\)"


@pytest.mark.parametrize(
    ("file", "factor", "words"),
    [
        (NM, "4.0", "4 times as sharp"),
        (NM, "0.5", "2 times as broad"),
        (PH, "3.0", "3 times as sharp"),
    ],
)
def test_an_exponent_scaled_from_shininess_is_named(
    graders: dict[str, Grader], file: Path, factor: str, words: str
) -> None:
    report = _grade(
        graders, "normal-mapping", edited(file, (SHININESS, f"), {factor} * shininess)"))
    )
    spec = next(c for c in report.checks if c.id == "specular")
    assert spec.state == "failed", spec.message
    assert words in spec.message, spec.message
    assert spec.hint is not None and "not a multiple of it" in spec.hint, spec.hint


@pytest.mark.parametrize("name", ["blinn", "phong"])
def test_a_right_highlight_has_no_cause_in_its_lobe(graders: dict[str, Grader], name: str) -> None:
    g = graders["normal-mapping"]
    ev = g.evidence(g.fixed().refs[name])  # the reference itself as the student
    assert specular.lobe_cause(ev) is None


def test_a_not_measured_check_gives_the_fix_of_the_mistake_named_for_its_cause(
    graders: dict[str, Grader],
) -> None:
    # the view vector in tangent space beside world-space n and l: specular fails, and
    # specular_view_dependent, not measured because of it, points at the named mistake's fix
    source = edited(
        NM,
        (r"in vec2 uv;", "in vec2 uv;\nin vec3 viewDirTS;"),
        (r"vec3 v = normalize\(eyePos - worldPos\);", "vec3 v = normalize(viewDirTS);"),
    )
    report = _grade(graders, "normal-mapping", source)
    assert [d.id for d in report.diagnoses][:1] == ["view-vector-other-space"], report.diagnoses
    svd = next(c for c in report.checks if c.id == "specular_view_dependent")
    assert svd.state == "not_measured" and svd.cause == "specular", svd.message
    assert svd.hint == f"First fix specular: {report.diagnoses[0].hint}", svd.hint


# -- round two: causes a measure can see whatever the rest of the shader does ---------------


def test_a_cone_that_is_zero_everywhere_fails_spotlight_alone(graders: dict[str, Grader]) -> None:
    source = edited(
        SM,
        (
            r"dot\(normalize\(worldPos - lightPos\), lightDir\)",
            "dot(normalize(lightPos - worldPos), lightDir)",
        ),
    )
    report = _grade(graders, "shadow-mapping", source)
    spot = next(c for c in report.checks if c.id == "spotlight")
    assert spot.state == "failed" and spot.hint == spotlight.NO_LIGHT_HINT, spot.message
    for cid in ("shadows_present", "shadow_placement", "shadow_ambient_only", "no_acne"):
        c = next(c for c in report.checks if c.id == cid)
        assert (c.state, c.cause) == ("not_measured", "spotlight"), f"{cid}: {c.message}"
    assert not report.diagnoses, report.diagnoses  # no mistake of the shadow lookup's


def test_an_attenuation_on_every_term_is_base_lightings_and_named(
    graders: dict[str, Grader],
) -> None:
    source = edited(
        NM,
        (
            r"fragColor = vec4\(ambient \+ diffuse \+ specular, 1\.0\);",
            "float d = length(lightPos - worldPos);\n"
            "    fragColor = vec4((ambient + diffuse + specular) / (1.0 + 0.09 * d + 0.032 * d * d), 1.0);",
        ),
    )
    report = _grade(graders, "normal-mapping", source)
    base = next(c for c in report.checks if c.id == "base_lighting")
    spec = next(c for c in report.checks if c.id == "specular")
    assert base.state == "failed" and "falls off with the distance" in base.message, base.message
    assert (spec.state, spec.cause) in (("passed", None), ("not_measured", "base_lighting")), (
        spec.message
    )


def test_a_half_vector_left_unnormalised_is_named_by_its_highlight(
    graders: dict[str, Grader],
) -> None:
    report = _grade(
        graders, "normal-mapping", edited(NM, (r"vec3 h = normalize\(l \+ v\);", "vec3 h = l + v;"))
    )
    spec = next(c for c in report.checks if c.id == "specular")
    svd = next(c for c in report.checks if c.id == "specular_view_dependent")
    assert spec.state == "failed" and "grows when shininess does" in spec.message, spec.message
    assert (svd.state, svd.cause) == ("not_measured", "specular"), svd.message


def test_a_highlight_multiplied_by_the_texture_is_found_by_its_tint(
    graders: dict[str, Grader],
) -> None:
    source = edited(NM, (r"shininess\) \* lightColor;", "shininess) * lightColor * albedo;"))
    report = _grade(graders, "normal-mapping", source)
    spec = next(c for c in report.checks if c.id == "specular")
    assert spec.state == "failed" and spec.findings == (specular.TINTED,), spec.message
    assert [d.id for d in report.diagnoses] == [specular.TINTED], report.diagnoses
