"""A uniform the shader does not use is measured directly: changing it leaves the renders as
they were, whatever else the shader does (issue 10: name the cause beside other deviations)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from edits import edited

from grader.engine import Grader
from grader.settings import Settings

NM = (
    Path(__file__).resolve().parent.parent
    / "grader/data/reference_shaders/normal_mapping_blinn.frag"
)
OWN_EXPONENT = (r"pow\(max\(dot\(n, h\), 0\.0\), shininess\)", "pow(max(dot(n, h), 0.0), 32.0)")
OWN_STRENGTH = (r"kSpecular \* pow", "0.5 * pow")
GREEN = (
    r"texture\(normalMap, uv\)\.rgb \* 2\.0 - 1\.0",
    "(texture(normalMap, uv).rgb * 2.0 - 1.0) * vec3(1.0, -1.0, 1.0)",
)
EYE_AT_ORIGIN = (r"normalize\(eyePos - worldPos\)", "normalize(-worldPos)")
VIEW_CONSTANT = (r"normalize\(eyePos - worldPos\)", "vec3(0.0, 0.0, 1.0)")
OWN_DIFFUSE = (r"kDiffuse \* max", "0.6 * max")
NO_SPECULAR = (r"ambient \+ diffuse \+ specular", "ambient + diffuse")


@pytest.fixture(scope="module")
def grader() -> Iterator[Grader]:
    g = Grader(Settings(exercise="normal-mapping"))
    yield g
    g.close()


#: (edits, the mistakes the specular check must find itself), written from the code first.
CASES = {
    "own-exponent": ((OWN_EXPONENT,), {"shininess-ignored"}),
    "own-strength": ((OWN_STRENGTH,), {"specular-without-kspecular"}),
    "both-constants": (
        (OWN_EXPONENT, OWN_STRENGTH),
        {"shininess-ignored", "specular-without-kspecular"},
    ),
    # beside other deviations: a wrong normal, a wrong view vector, a diffuse weight of its own
    "own-exponent+green": ((OWN_EXPONENT, GREEN), {"shininess-ignored"}),
    "own-strength+view-constant": ((OWN_STRENGTH, VIEW_CONSTANT), {"specular-without-kspecular"}),
    "both+own-diffuse": (
        (OWN_EXPONENT, OWN_STRENGTH, OWN_DIFFUSE),
        {"shininess-ignored", "specular-without-kspecular"},
    ),
    # nothing to find: the uniforms are used, or there is no highlight to use them
    "own-diffuse": ((OWN_DIFFUSE,), set()),
    "green": ((GREEN,), set()),
    "no-specular": ((NO_SPECULAR,), set()),
    # a view vector at the origin points into the cube: no highlight at any pose (measured:
    # its renders are those of no specular term), so there is nothing whose use to measure
    "own-strength+eye-at-origin": ((OWN_STRENGTH, EYE_AT_ORIGIN), set()),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_specular_check_finds_the_uniforms_a_shader_ignores(grader: Grader, name: str) -> None:
    edits, expected = CASES[name]
    report = grader.grade(source=edited(NM, *edits), submission=f"{name}.frag").report
    spec = next(c for c in report.checks if c.id == "specular")
    found = set(spec.findings)
    assert found == expected, (
        f"{name}: found {sorted(found)}, expected {sorted(expected)}; responses "
        f"kSpecular {spec.metrics.get('kSpecular_response')}, "
        f"shininess {spec.metrics.get('shininess_response')}; {spec.state}: {spec.message[:120]}"
    )
    measured = {d.id for d in report.diagnoses if d.found_by == "specular"}
    assert measured == expected, f"{name}: diagnoses found by the check {sorted(measured)}"


def test_the_reference_uses_every_uniform(grader: Grader) -> None:
    report = grader.grade(source=NM.read_bytes(), submission="ref.frag").report
    spec = next(c for c in report.checks if c.id == "specular")
    for uniform in ("kSpecular", "shininess"):
        x = spec.metrics[f"{uniform}_response"]
        assert abs(x - 1.0) < 0.01, f"the reference's own {uniform} response is {x}, not 1"
    assert not spec.findings and not report.diagnoses


def test_an_ignored_uniform_is_the_specular_checks_own_failure_whatever_the_normal(
    grader: Grader,
) -> None:
    """With the normal wrong too (green flipped), specular is not 'not measured because of
    normal_map': a constant exponent is measured on the student's renders alone."""
    report = grader.grade(source=edited(NM, OWN_EXPONENT, GREEN), submission="g.frag").report
    checks = {c.id: c for c in report.checks}
    assert checks["normal_map"].state == "failed", checks["normal_map"].message
    spec = checks["specular"]
    assert spec.state == "failed", f"specular {spec.state}: {spec.message[:160]}"
    assert "shininess" in spec.hint and "does not use shininess" in spec.message, spec.message
