"""Two mistakes at once: the diagnosis names each with its own fix (issue 10, item 4).

The combined shaders here are written from the reference solutions, not from the library's
mistake files, so the test does not grade the library against itself.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from edits import edited

from grader.engine import Grader
from grader.mistakes import MARK, combine, load_mistakes, pairs
from grader.settings import Settings

REFS = Path(__file__).resolve().parent.parent / "grader" / "data" / "reference_shaders"


def _edits(file: str, *subs: tuple[str, str]) -> str:
    return edited(REFS / file, *subs).decode()


SM, NM = "shadow_mapping.frag", "normal_mapping_blinn.frag"
NO_DIVIDE = (r"lightClipPos\.xy / lightClipPos\.w", "lightClipPos.xy")
NO_SPOT = (r"\* spot \* albedo", "* albedo")
V_FLIP = (r"vec2 st = lightClipPos\.xy", "vec2 st = vec2(lightClipPos.x, -lightClipPos.y)")
TRANSPOSED = (r"mat3 tbn = (mat3\([^;]*\));", r"mat3 tbn = transpose(\1);")
GREEN = (
    r"texture\(normalMap, uv\)\.rgb \* 2\.0 - 1\.0",
    "(texture(normalMap, uv).rgb * 2.0 - 1.0) * vec3(1.0, -1.0, 1.0)",
)
NO_AMBIENT = (r"fragColor = vec4\(ambient \+ ", "fragColor = vec4(")

#: (exercise, reference file, the two mistakes as (edit, the known mistake it is)).
CASES = [
    ("shadow-mapping", SM, ((NO_DIVIDE, "no-perspective-divide"), (NO_SPOT, "spotlight-dropped"))),
    ("shadow-mapping", SM, ((V_FLIP, "v-flipped"), (NO_SPOT, "spotlight-dropped"))),
    ("normal-mapping", NM, ((TRANSPOSED, "tbn-transposed"), (GREEN, "green-channel-flipped"))),
    ("normal-mapping", NM, ((NO_AMBIENT, "ambient-missing"), (GREEN, "green-channel-flipped"))),
]
IDS = ["+".join(m for _, m in c[2]) for c in CASES]


@pytest.fixture(scope="module")
def graders() -> dict[str, Grader]:
    made = {ex: Grader(Settings(exercise=ex)) for ex in ("normal-mapping", "shadow-mapping")}
    yield made
    for g in made.values():
        g.close()


@pytest.mark.parametrize(("exercise", "file", "two"), CASES, ids=IDS)
def test_two_mistakes_are_both_named(
    graders: dict[str, Grader], exercise: str, file: str, two: tuple[tuple[Any, str], ...]
) -> None:
    source = _edits(file, *(edit for edit, _ in two))
    report = graders[exercise].grade(source=source.encode(), submission="two.frag").report
    named = {d.id for d in report.diagnoses}
    expected = {m for _, m in two}
    assert named == expected, (
        f"named {sorted(named)} (distances {[d.distance for d in report.diagnoses]}), "
        f"expected {sorted(expected)}; failed {[c.id for c in report.checks if not c.passed]}"
    )
    hints = [d.hint for d in report.diagnoses]
    assert len(set(hints)) == len(hints), "each mistake comes with its own fix"


@pytest.mark.parametrize(("exercise", "file", "two"), CASES, ids=IDS)
def test_each_mistake_alone_is_named_alone(
    graders: dict[str, Grader], exercise: str, file: str, two: tuple[tuple[Any, str], ...]
) -> None:
    """A pair must not crowd out the one mistake a student made."""
    for edit, mistake in two:
        report = graders[exercise].grade(source=_edits(file, edit).encode(), submission="1.frag")
        named = [d.id for d in report.report.diagnoses]
        assert named[:1] == [mistake] and len(named) == 1, f"{mistake} alone: named {named}"


NO_SPECULAR = (r"ambient \+ diffuse \+ specular", "ambient + diffuse")


def _own(name: str, value: float) -> tuple[str, str]:
    return (rf"\b{name} \* ", f"{value} * ")


#: (exercise, reference file, the edits, the one known mistake among them). Written from the
#: code before the grader ran: constants for kAmbient and kDiffuse are no known mistake (the
#: base_lighting check names them), so only the mistake is named.
WITH_CONSTANTS = [
    ("normal-mapping", NM, (GREEN, _own("kDiffuse", 0.5)), "green-channel-flipped"),
    (
        "normal-mapping",
        NM,
        (TRANSPOSED, _own("kAmbient", 0.3), _own("kDiffuse", 0.6)),
        "tbn-transposed",
    ),
    ("normal-mapping", NM, (NO_SPECULAR, _own("kDiffuse", 0.9)), "specular-missing"),
    ("shadow-mapping", SM, (NO_DIVIDE, _own("kDiffuse", 0.6)), "no-perspective-divide"),
    ("shadow-mapping", SM, (V_FLIP, _own("kAmbient", 0.35)), "v-flipped"),
    ("shadow-mapping", SM, (NO_SPOT, _own("kDiffuse", 0.45)), "spotlight-dropped"),
]


@pytest.mark.parametrize(
    ("exercise", "file", "edits", "mistake"),
    WITH_CONSTANTS,
    ids=[f"{c[3]}+constants" for c in WITH_CONSTANTS],
)
def test_a_mistake_beside_constants_of_ones_own_is_named(
    graders: dict[str, Grader], exercise: str, file: str, edits: Any, mistake: str
) -> None:
    report = graders[exercise].grade(source=_edits(file, *edits).encode(), submission="c.frag")
    named = [d.id for d in report.report.diagnoses]
    assert named == [mistake], (
        f"named {named} (distances {[d.distance for d in report.report.diagnoses]}), expected "
        f"[{mistake}]; failed {[c.id for c in report.report.checks if not c.passed]}"
    )


@pytest.mark.parametrize(
    ("exercise", "file", "edits"),
    [
        ("normal-mapping", NM, (_own("kDiffuse", 0.5), _own("kAmbient", 0.2))),
        ("normal-mapping", NM, (_own("kAmbient", 0.3),)),
        ("shadow-mapping", SM, (_own("kDiffuse", 0.6), _own("kAmbient", 0.35))),
    ],
    ids=["nm-kd-ks", "nm-ka", "sm-kd-ka"],
)
def test_constants_of_ones_own_alone_name_no_mistake(
    graders: dict[str, Grader], exercise: str, file: str, edits: Any
) -> None:
    """Fitting the weights out must not let a mistake explain what only the weights did.
    (A constant for kSpecular or shininess is a known mistake of its own, which the specular
    check measures: tests/test_uniform_use.py.)"""
    report = graders[exercise].grade(source=_edits(file, *edits).encode(), submission="c.frag")
    named = [d.id for d in report.report.diagnoses]
    assert named == [], (
        f"named {named}; failed {[c.id for c in report.report.checks if not c.passed]}"
    )


def test_no_highlight_yet_is_not_a_view_vector_at_the_origin(graders: dict[str, Grader]) -> None:
    """Issue 10 item 5: step one done, no specular term written yet. Its pictures are those of
    eye-at-origin too (that view vector leaves no highlight); only the missing term is named,
    because a view vector at the origin presumes a highlight in the code (its ``requires``)."""
    step_one = _edits(
        NM, NO_SPECULAR, (r"\n    vec3 specular = [^\n]*", ""), (r"\n    vec3 h = [^\n]*", "")
    )
    assert "pow" not in step_one
    report = graders["normal-mapping"].grade(source=step_one.encode(), submission="s.frag")
    named = [d.id for d in report.report.diagnoses]
    assert named == ["specular-missing"], f"named {named}"
    at_origin = _edits(NM, (r"normalize\(eyePos - worldPos\)", "normalize(-worldPos)"))
    report = graders["normal-mapping"].grade(source=at_origin.encode(), submission="o.frag")
    named = [d.id for d in report.report.diagnoses]
    assert named == ["eye-at-origin"], f"a view vector at the origin: named {named}"


def test_a_requires_that_is_no_regular_expression_names_file_and_key(tmp_path: Path) -> None:
    from grader.errors import ConfigError

    (tmp_path / "m.frag").write_text(
        "// mistake: m\n// title: t\n// hint: h\n// checks: specular\n// requires: pow(\n"
        "#version 330 core\nvoid main() {}\n",
        encoding="utf-8",
    )
    with pytest.raises(ConfigError, match="requires: not a regular expression") as err:
        load_mistakes("normal-mapping", folder=tmp_path)
    assert str(tmp_path / "m.frag") in str(err.value)


def test_combine_applies_the_other_files_marked_change_only() -> None:
    a = "x\n// MISTAKE: a\ny = 1;\nz\nw = 2;\n"
    b = "x\ny = 0;\nz\n// MISTAKE: b\nw = 3;\n"
    assert combine(a, b) == "x\n// MISTAKE: a\ny = 1;\nz\n// MISTAKE: b\nw = 3;\n"
    assert combine(a, a.replace("y = 1", "y = 5")) is None, "no mark in the other file"
    assert combine(a, "x\n// MISTAKE: c\ny = 7;\nz\nw = 2;\n") is None, "the same lines changed"


@pytest.mark.parametrize("exercise", ["normal-mapping", "shadow-mapping"])
def test_library_pairs_carry_both_changes(exercise: str) -> None:
    ms = load_mistakes(exercise)
    made = pairs(ms)
    marked = [m for m in ms if MARK in m.source]
    assert len(made) >= len(marked) * (len(marked) - 1) // 4, (
        f"only {len(made)} of {len(marked) * (len(marked) - 1) // 2} pairs combine"
    )
    for p in made:
        assert p.source.count(MARK) == 2, f"{p.id}: {p.source.count(MARK)} marks"


def test_a_written_pair_with_a_bad_header_names_the_file(tmp_path: Path) -> None:
    from dataclasses import replace

    from grader.errors import ConfigError

    m = load_mistakes("normal-mapping")
    moved = tuple(replace(x, file=tmp_path / x.file.name) for x in m)
    (tmp_path / "pairs").mkdir()
    bad = tmp_path / "pairs" / "x.frag"
    for header, says in (
        ("// pair: tbn-transposed", "expected one line"),
        ("// pair: tbn-transposed, no-such-mistake", "no known mistake 'no-such-mistake'"),
    ):
        bad.write_text(header + "\n#version 330 core\nvoid main() {}\n", encoding="utf-8")
        with pytest.raises(ConfigError, match=says) as err:
            pairs(moved)
        assert str(bad) in str(err.value)


#: a highlight of the student's own: tinted by the texture (OGLdev's whole light sum times the
#: texture colour) and wider (an exponent of its own scale): deviations of the highlight, not of
#: the normal, and no known mistake; with them the whole pictures are near no known one
OWN_HIGHLIGHT = (
    (r"shininess\) \* lightColor;", "shininess) * lightColor * albedo;"),
    (r"shininess\)", "shininess * 0.25)"),
)
NORMAL_MISTAKES = {"green-channel-flipped", "tbn-transposed"}
#: (edits, the normal-map mistake that must be named), written from the code first
BESIDE_THE_HIGHLIGHT = {
    "green-channel-flipped+own-highlight": ((GREEN, *OWN_HIGHLIGHT), "green-channel-flipped"),
    "tbn-transposed+own-highlight": ((TRANSPOSED, *OWN_HIGHLIGHT), "tbn-transposed"),
    "own-highlight": (OWN_HIGHLIGHT, None),
}


@pytest.mark.parametrize("name", sorted(BESIDE_THE_HIGHLIGHT))
def test_a_normal_map_mistake_beside_a_deviation_of_the_highlight_is_named(
    graders: dict[str, Grader], name: str
) -> None:
    """normal_map's known mistakes are compared on the diffuse term alone when the whole
    pictures name none: a highlight of the student's own does not hide a flipped green."""
    edits, mistake = BESIDE_THE_HIGHLIGHT[name]
    report = graders["normal-mapping"].grade(
        source=_edits(NM, *edits).encode(), submission="h.frag"
    )
    named = [d.id for d in report.report.diagnoses]
    normal = [n for n in named if n in NORMAL_MISTAKES]
    assert normal == ([mistake] if mistake else []), (
        f"{name}: named {named}, expected {mistake}; "
        f"failed {[c.id for c in report.report.checks if not c.passed]}"
    )
    assert "specular-missing" not in named, f"{name}: named {named} beside a pow() highlight"
