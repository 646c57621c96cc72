"""Regression tests of the review's bugs in the grading core (issue 9, items 2, 4, 6, 7, 8)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from grader import checks, digest
from grader.checks import Evidence, shadows_present
from grader.engine import Grader
from grader.settings import Settings
from grader.submission import detect_exercise


def _string_literals(path: Path) -> list[str]:
    """Every string constant of a module that is not a docstring."""
    import ast

    tree = ast.parse(path.read_text())
    docs = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            docs.add(id(body[0].value))
    return [
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs
    ]


ROOT = Path(__file__).resolve().parent.parent
REFS = ROOT / "grader" / "data" / "reference_shaders"


@pytest.fixture(scope="module")
def graders() -> dict[str, Grader]:
    made = {ex: Grader(Settings(exercise=ex)) for ex in ("normal-mapping", "shadow-mapping")}
    yield made
    for g in made.values():
        g.close()


# -- item 4: huge but finite colours ---------------------------------------------------------


def _scaled(source: str, where: str, factor: str) -> bytes:
    """The reference with its output or its diffuse term multiplied: absurd, finite colours."""
    if where == "diffuse":
        body = source.replace("kDiffuse *", f"kDiffuse * {factor} *")
    else:
        body = re.sub(
            r"fragColor\s*=\s*(.+?);\s*\n\}\s*$",
            rf"fragColor = (\1) * {factor};\n}}\n",
            source,
            flags=re.S,
        )
    assert body != source, f"cannot scale the reference's {where}"
    return body.encode()


@pytest.mark.parametrize(
    ("where", "factor"),
    [("diffuse", "1e20"), ("diffuse", "3.0e38"), ("output", "1e20"), ("output", "1e-30")],
)
def test_huge_or_tiny_colours_earn_no_lighting_points(
    graders: dict[str, Grader], where: str, factor: str
) -> None:
    """On the old main, a diffuse term times 1e20 overflowed base_lighting's colour measure
    to inf / inf and scored 15/15."""
    src = _scaled((REFS / "normal_mapping_blinn.frag").read_text(), where, factor)
    report = graders["normal-mapping"].grade(source=src, submission="scaled.frag").report
    base = report.check("base_lighting")
    assert base is not None
    assert not base.passed and base.score == 0.0, (
        f"{where} ×{factor}: base_lighting {base.score}/{base.max_score} ({base.message})"
    )
    assert not report.passed, f"{where} ×{factor} passed with {report.score}"
    for c in report.checks:
        assert c.value is None or np.isfinite(c.value), f"{c.id} value {c.value}"


def test_a_nan_measure_fails_its_check(
    graders: dict[str, Grader], monkeypatch: pytest.MonkeyPatch
) -> None:
    module = checks.get("base_lighting")
    monkeypatch.setattr(
        module, "measure", lambda ev, params: checks.Measure(float("nan"), "no number")
    )
    src = (REFS / "normal_mapping_blinn.frag").read_bytes()
    report = graders["normal-mapping"].grade(source=src, submission="ref.frag").report
    base = report.check("base_lighting")
    assert base is not None and not base.passed and base.score == 0.0, base
    assert base.value is None, "a NaN value must be reported as null, not compared"


# -- item 7: our own failures, shadow-less poses -----------------------------------------------


def test_a_crashing_check_is_an_internal_error(
    graders: dict[str, Grader], monkeypatch: pytest.MonkeyPatch
) -> None:
    def boom(ev: Evidence, params: dict[str, float]) -> checks.Measure:
        raise ZeroDivisionError("our bug")

    monkeypatch.setattr(checks.get("specular"), "measure", boom)
    src = (REFS / "normal_mapping_blinn.frag").read_bytes()
    report = graders["normal-mapping"].grade(source=src, submission="ref.frag").report
    assert report.status == "internal_error", f"status {report.status}, score {report.score}"
    assert report.score == 0.0 and not report.gradable
    assert "specular" in (report.message or ""), report.message


def test_reference_passes_shadows_present_where_a_pose_has_no_shadow(
    graders: dict[str, Grader],
) -> None:
    g = graders["shadow-mapping"]
    fixed = g.fixed()
    ref = next(iter(fixed.refs.values()))
    pose = g.canonical[0]
    lit_everywhere = {k: v.copy() for k, v in fixed.gbuffer.items()}
    lit_everywhere[pose.name][..., 0] = 1.0  # the shadow-test margin: lit at every pixel
    ev = Evidence(g.exercise, g.scene, (pose,), (), ref, fixed.refs, fixed.template, lit_everywhere)
    m = shadows_present.measure(ev, {"pass": 0.8})
    assert np.isfinite(m.value) and m.value >= 0.8, f"reference scored {m.value}: {m.message}"


# -- item 6: exercise from the file name ----------------------------------------------------

NAMES = {
    "prism.frag": None,
    "abnormal.frag": None,
    "normalize.frag": None,
    "smth.frag": None,
    "shader.frag": None,
    "ivan_nm_v2.frag": "normal-mapping",
    "NM.frag": "normal-mapping",
    "normal_mapping.frag": "normal-mapping",
    "NormalMap.fx": "normal-mapping",
    "Ivan_Horvat_normalmapping.frag": "normal-mapping",
    "BumpMapping.fx": "normal-mapping",
    "neravnine_v3.frag": "normal-mapping",
    "ShadowMapping.fx": "shadow-mapping",
    "shadow_map_final.frag": "shadow-mapping",
    "ana_sm.frag": "shadow-mapping",
    "SM_final.hlsl": "shadow-mapping",
    "sjene.frag": "shadow-mapping",
    "normal_and_shadow.frag": None,
}


@pytest.mark.parametrize(("name", "expected"), NAMES.items())
def test_exercise_from_whole_words_of_the_name(name: str, expected: str | None) -> None:
    assert detect_exercise(name, "") == expected, f"{name} -> {detect_exercise(name, '')}"


# -- item 2: the resume key covers the grader's own code ------------------------------------


def test_source_digest_changes_with_a_threshold(tmp_path: Path) -> None:
    pkg = tmp_path / "grader"
    shutil.copytree(digest.PACKAGE, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    files = digest._files(pkg, digest.SOURCE_PATTERNS)
    before = digest.files_digest(files, root=pkg)
    check = pkg / "checks" / "shadows_present.py"
    check.write_text(check.read_text().replace("MIN_SHADOW_PX = 8", "MIN_SHADOW_PX = 9"))
    after = digest.files_digest(files, root=pkg)
    assert before != after, "editing a check's constant did not change the grader's digest"


def test_grader_key_covers_source_and_settings(monkeypatch: pytest.MonkeyPatch) -> None:
    keys = set()
    for source in ("a", "b"):
        monkeypatch.setattr(digest, "source_digest", lambda source=source: source)
        for size in (64, 96):
            g = Grader(Settings(exercise="shadow-mapping", size=size))
            keys.add(g.cache_key)
            g.close()
    assert len(keys) == 4, f"4 different (source, size) gave {len(keys)} keys"


# -- item 8: no message cites a document the student does not have --------------------------


def test_student_facing_text_cites_no_spec() -> None:
    from grader.mistakes import load_mistakes

    texts = []
    for ex in ("normal-mapping", "shadow-mapping"):
        for cid in checks.ids(ex):
            m = checks.get(cid)
            texts += [m.TITLE, m.HINT, getattr(m, "HINT_HLSL", "")]
        for mk in load_mistakes(ex):
            texts += [mk.title, mk.hint, mk.hint_hlsl, mk.title_hlsl]
    for path in (ROOT / "grader").rglob("*.py"):  # messages built in code, docstrings aside
        texts += [f"{path.name}: {t}" for t in _string_literals(path)]
    cited = [t for t in texts if "SPEC" in t]
    assert not cited, f"student-facing text cites SPEC: {cited[:3]}"
