"""What a shadowed point gets is measured directly: shadow_ambient_only fits the student's
shadowed colour as a share of their own ambient light plus a share of their own direct light,
and names the known mistake that share is, whatever else the shader does (issue 10: the second
mistake beside a dropped spotlight was not named, because the pictures of the pair were not
nearer than the spotlight's alone)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from edits import edited

from grader.engine import Grader
from grader.settings import Settings

SM = Path(__file__).resolve().parent.parent / "grader/data/reference_shaders/shadow_mapping.frag"
SHADOWED = r"fragColor = vec4\(ambient, 1\.0\);"
DIFFUSE = "kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor"


def in_shadow(expr: str) -> tuple[str, str]:
    return SHADOWED, f"fragColor = vec4({expr}, 1.0);"


DARKENS = in_shadow(f"(ambient + {DIFFUSE}) * 0.5")
DARKENS_MOST = in_shadow(f"(ambient + {DIFFUSE}) * 0.15")
KEEPS_DIFFUSE = in_shadow(f"ambient + 0.3 * {DIFFUSE}")
KEEPS_HALF = in_shadow(f"ambient + 0.5 * {DIFFUSE}")
BLACK = in_shadow("vec3(0.0)")
TINTED = in_shadow("ambient * lightColor")
NO_SPOT = (r"float spot = smoothstep\([^;]*\);", "float spot = 1.0;")
OWN_DIFFUSE = (r"vec3 diffuse = kDiffuse \*", "vec3 diffuse = 0.8 *")
# the whole light in constants of the shader's own: 0.3 ambient, 0.6 diffuse, no kAmbient,
# kDiffuse or lightColor (the shadowed branch then outputs its own ambient)
OWN_AMB = "0.3 * albedo"
OWN_DIF = "0.6 * max(dot(n, l), 0.0) * spot * albedo"
OWN_LIGHT = (r"vec3 diffuse = [^;]*;", f"vec3 diffuse = {OWN_DIF};")
OWN_AMBIENT = (r"vec3 ambient = kAmbient \* albedo;", f"vec3 ambient = {OWN_AMB};")
GAMMA = (  # on both branches' output
    (
        r"fragColor = vec4\(ambient \+ diffuse, 1\.0\);",
        "fragColor = vec4(pow(ambient + diffuse, vec3(1.0 / 2.2)), 1.0);",
    ),
    in_shadow("pow(ambient, vec3(1.0 / 2.2))"),
)


@pytest.fixture(scope="module")
def grader() -> Iterator[Grader]:
    g = Grader(Settings(exercise="shadow-mapping"))
    yield g
    g.close()


#: (edits, the mistakes shadow_ambient_only must find itself), written from the code first.
CASES = {
    "darkens": ((DARKENS,), {"shadow-darkens-ambient"}),
    "darkens-most": ((DARKENS_MOST,), {"shadow-darkens-ambient"}),
    "keeps-diffuse": ((KEEPS_DIFFUSE,), {"shadow-half-diffuse"}),
    "keeps-half": ((KEEPS_HALF,), {"shadow-half-diffuse"}),
    "black": ((BLACK,), {"shadow-black"}),
    # a shadow colour of its own, darker than the ambient term (ReDEnergy's 0.2 * albedo)
    "own-shadow-colour": ((in_shadow("0.1 * albedo"),), {"shadow-darkens-ambient"}),
    # beside other deviations: no cone, a diffuse weight of its own
    "darkens+no-spot": ((DARKENS, NO_SPOT), {"shadow-darkens-ambient"}),
    "keeps-diffuse+no-spot": ((KEEPS_DIFFUSE, NO_SPOT), {"shadow-half-diffuse"}),
    "darkens+own-diffuse": ((DARKENS, OWN_DIFFUSE), {"shadow-darkens-ambient"}),
    "black+no-spot": ((BLACK, NO_SPOT), {"shadow-black"}),
    # nothing to find: the shadow is ambient only, or ambient tinted (no known mistake)
    "no-spot": ((NO_SPOT,), set()),
    "own-diffuse": ((OWN_DIFFUSE,), set()),
    "gamma": (GAMMA, set()),
    "keeps-diffuse+gamma": (
        (*GAMMA[:1], in_shadow(f"pow(ambient + 0.3 * {DIFFUSE}, vec3(1.0 / 2.2))")),
        {"shadow-half-diffuse"},
    ),
    "tinted": ((TINTED,), set()),
    # no lab uniform in the light at all (LearnOpenGL's and a course's constants): the
    # student's own ambient is their render with no direct light anywhere, not the kDiffuse = 0
    # one (it keeps all their light); a right shadow finds nothing, a wrong one its mistake
    "own-light": ((OWN_LIGHT, OWN_AMBIENT), set()),
    "own-light+darkens": (
        (OWN_LIGHT, OWN_AMBIENT, in_shadow(f"({OWN_AMB} + {OWN_DIF}) * 0.5")),
        {"shadow-darkens-ambient"},
    ),
    "own-light+keeps-diffuse": (
        (OWN_LIGHT, OWN_AMBIENT, in_shadow(f"{OWN_AMB} + 0.3 * {OWN_DIF}")),
        {"shadow-half-diffuse"},
    ),
}


def assert_found(
    grader: Grader,
    check_id: str,
    name: str,
    expected: set[str],
    edits: tuple[tuple[str, str], ...],
    keys: tuple[str, ...],
) -> None:
    """``check_id`` finds exactly ``expected`` itself in the edited reference, fails with it,
    and the report names the same mistakes as found by it."""
    report = grader.grade(source=edited(SM, *edits), submission=f"{name}.frag").report
    check = next(c for c in report.checks if c.id == check_id)
    found = set(check.findings)
    values = ", ".join(f"{k} {check.metrics.get(k)}" for k in keys)
    assert found == expected, (
        f"{name}: found {sorted(found)}, expected {sorted(expected)}; {values}; "
        f"{check.state}: {check.message[:160]}"
    )
    measured = {d.id for d in report.diagnoses if d.found_by == check_id}
    assert measured == expected, f"{name}: diagnoses found by {check_id} {sorted(measured)}"
    if expected:
        assert check.state == "failed", f"{name}: {check.state}, {check.message}"


@pytest.mark.parametrize("name", sorted(CASES))
def test_shadow_ambient_only_names_what_a_shadowed_point_gets(grader: Grader, name: str) -> None:
    edits, expected = CASES[name]
    keys = ("ambient_kept", "direct_kept", "fit_residual")
    assert_found(grader, "shadow_ambient_only", name, expected, edits, keys)


def test_the_second_mistake_beside_a_dropped_cone_is_named(grader: Grader) -> None:
    report = grader.grade(source=edited(SM, DARKENS, NO_SPOT), submission="two.frag").report
    named = [d.id for d in report.diagnoses]
    assert {"spotlight-dropped", "shadow-darkens-ambient"} <= set(named), named


def test_the_reference_keeps_all_its_ambient_and_none_of_its_direct_light(grader: Grader) -> None:
    report = grader.grade(source=SM.read_bytes(), submission="ref.frag").report
    check = next(c for c in report.checks if c.id == "shadow_ambient_only")
    a, b = check.metrics["ambient_kept"], check.metrics["direct_kept"]
    assert abs(a - 1.0) < 0.02 and abs(b) < 0.02, f"the reference keeps {a} and {b}"
    assert check.passed and not check.findings and not report.diagnoses


WIDE_CONE = (r"smoothstep\(spotCosOuter, spotCosInner,", "smoothstep(0.70, 0.80,")
NARROW_CONE = (r"smoothstep\(spotCosOuter, spotCosInner,", "smoothstep(0.978, 0.990,")
#: (edits, the mistakes the spotlight check must find itself), written from the code first:
#: no cone at all is spotlight-dropped whatever else the shader does; a cone of its own, wider
#: or narrower, is a wrong cone but not a dropped one
CONES = {
    "no-spot": ((NO_SPOT,), {"spotlight-dropped"}),
    "no-spot+own-light": ((NO_SPOT, OWN_LIGHT, OWN_AMBIENT), {"spotlight-dropped"}),
    "no-spot+darkens": ((NO_SPOT, DARKENS), {"spotlight-dropped"}),
    "no-spot+gamma": ((NO_SPOT, *GAMMA), {"spotlight-dropped"}),
    "wide-cone": ((WIDE_CONE,), set()),
    "narrow-cone": ((NARROW_CONE,), set()),
    "own-light": ((OWN_LIGHT, OWN_AMBIENT), set()),
}


@pytest.mark.parametrize("name", sorted(CONES))
def test_the_spotlight_check_finds_a_dropped_cone(grader: Grader, name: str) -> None:
    edits, expected = CONES[name]
    assert_found(grader, "spotlight", name, expected, edits, ("light_outside",))
