"""Shadows are judged against the student's own light: where it shows them, and as deep as the
student's own shadows are (issue 10: a shadow that keeps part of the light is a shadow in the
right place, and how dark it is is shadow_ambient_only's business; a cone of the student's own
that lights little is the spotlight's failure, not a misplaced shadow)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from edits import edited

from grader.engine import Grader
from grader.settings import Settings

SM = Path(__file__).resolve().parent.parent / "grader/data/reference_shaders/shadow_mapping.frag"
DIFFUSE = "kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor"
SHADOWED = r"fragColor = vec4\(ambient, 1\.0\);"
LOOKUP_MISTAKES = {
    "bias-too-large",
    "bias-wrong-sign",
    "comparison-reversed",
    "depth-units-mismatch",
    "lookup-world-xz",
    "ndc-not-remapped",
    "no-perspective-divide",
    "v-flipped",
}


def keeps(share: float) -> tuple[str, str]:
    return SHADOWED, f"fragColor = vec4(ambient + {share} * {DIFFUSE}, 1.0);"


#: a cone of the student's own, 12 degrees instead of the lab's 34 (as a tutorial's spotlight)
NARROW_CONE = (r"smoothstep\(spotCosOuter, spotCosInner,", "smoothstep(0.978, 0.990,")


@pytest.fixture(scope="module")
def grader() -> Iterator[Grader]:
    g = Grader(Settings(exercise="shadow-mapping"))
    yield g
    g.close()


def states(report: object) -> dict[str, str]:
    return {c.id: c.state for c in report.checks}  # type: ignore[attr-defined]


#: (edits, checks that must pass, checks that must fail on their own), from the code first
CASES = {
    # a shadow that keeps 70 % of the direct light (a course's visibility 0.7): in the right
    # place, too light
    "keeps-70": ((keeps(0.7),), {"shadows_present", "shadow_placement"}, {"shadow_ambient_only"}),
    "keeps-50": ((keeps(0.5),), {"shadows_present", "shadow_placement"}, {"shadow_ambient_only"}),
    # 8 % of the light taken away is no shadow anyone sees
    "keeps-92": ((keeps(0.92),), set(), {"shadows_present"}),
    "reference": ((), {"shadows_present", "shadow_placement", "shadow_ambient_only"}, set()),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_shadows_are_as_deep_as_the_students_own(grader: Grader, name: str) -> None:
    edits, passing, failing = CASES[name]
    report = grader.grade(source=edited(SM, *edits), submission=f"{name}.frag").report
    got = states(report)
    checks = {c.id: c for c in report.checks}
    for cid in passing:
        assert got[cid] == "passed", f"{name}: {cid} {got[cid]}: {checks[cid].message}"
    for cid in failing:
        assert got[cid] == "failed", f"{name}: {cid} {got[cid]}: {checks[cid].message}"


def test_a_narrow_cone_of_ones_own_is_the_spotlights_failure_not_the_shadows(
    grader: Grader,
) -> None:
    report = grader.grade(source=edited(SM, NARROW_CONE), submission="cone.frag").report
    got = states(report)
    checks = {c.id: c for c in report.checks}
    assert got["spotlight"] == "failed", checks["spotlight"].message
    for cid in ("shadows_present", "shadow_placement", "shadow_ambient_only", "no_acne"):
        assert got[cid] != "failed", f"{cid} failed on its own: {checks[cid].message}"
    named = {d.id for d in report.diagnoses}
    assert not named & LOOKUP_MISTAKES, f"a lookup mistake named for a right lookup: {named}"
