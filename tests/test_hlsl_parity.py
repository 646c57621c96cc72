"""GLSL and HLSL versions of one solution get the same verdict (SPEC §6).

Each pair is the same shader written in both languages: the references, the templates and
corpus mistakes that have an HLSL twin. HLSL is translated (grader.hlsl) and rendered with
Direct3D's conventions, GLSL as it is; both must come out with the same ``passed``, the same
failed checks and scores within a point. The same holds for the ``check`` command, the HTML
report and a batch over a folder that mixes both languages.
"""

from __future__ import annotations

import html
import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from grader import checks, hlsl, worker
from grader.batch import run_batch
from grader.engine import Grader
from grader.mistakes import load_mistakes
from grader.paths import EXERCISES
from grader.settings import Settings

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests" / "corpus"
MISSING = hlsl.missing_tools()
pytestmark = pytest.mark.skipif(MISSING is not None, reason=MISSING or "")

MAX_SCORE_DIFF = 1.0

#: (exercise, GLSL file, HLSL file): the same solution (or the same mistake) in both languages.
PAIRS = [
    (
        "normal-mapping",
        "grader/data/reference_shaders/normal_mapping_blinn.frag",
        "grader/data/reference_shaders/normal_mapping_blinn.fx",
    ),
    (
        "normal-mapping",
        "grader/data/reference_shaders/normal_mapping_phong.frag",
        "grader/data/reference_shaders/normal_mapping_phong.hlsl",
    ),
    (
        "normal-mapping",
        "grader/data/student_templates/normal_mapping.frag",
        "grader/data/student_templates/normal_mapping.fx",
    ),
    (
        "normal-mapping",
        "tests/corpus/normal-mapping/fail_no_decode.frag",
        "tests/corpus/normal-mapping/fail_hlsl_no_decode.fx",
    ),
    (
        "normal-mapping",
        "tests/corpus/normal-mapping/fail_view_constant_ts.frag",
        "tests/corpus/normal-mapping/fail_hlsl_view_constant_ts.fx",
    ),
    (
        "normal-mapping",
        "tests/corpus/normal-mapping/fail_tbn_transposed.frag",
        "tests/corpus/normal-mapping/fail_hlsl_tbn_mul_order.fx",
    ),
    (
        "shadow-mapping",
        "grader/data/reference_shaders/shadow_mapping.frag",
        "grader/data/reference_shaders/shadow_mapping.fx",
    ),
    (
        "shadow-mapping",
        "grader/data/student_templates/shadow_mapping.frag",
        "grader/data/student_templates/shadow_mapping.fx",
    ),
    # the v flip is the mistake in both languages: -y in GLSL, +y in HLSL
    (
        "shadow-mapping",
        "tests/corpus/shadow-mapping/fail_v_flipped_d3d.frag",
        "tests/corpus/shadow-mapping/fail_hlsl_v_plus_y_opengl.fx",
    ),
    (
        "shadow-mapping",
        "tests/corpus/shadow-mapping/fail_shadow_black.frag",
        "tests/corpus/shadow-mapping/fail_hlsl_shadow_black.fx",
    ),
    (
        "shadow-mapping",
        "tests/corpus/shadow-mapping/fail_no_perspective_divide.frag",
        "tests/corpus/shadow-mapping/fail_hlsl_no_perspective_divide.hlsl",
    ),
]

# effect files as students hand them in (issue 14), each with its GLSL twin
PAIRS += [
    (
        "shadow-mapping",
        "grader/data/reference_shaders/shadow_mapping.frag",
        "tests/corpus/shadow-mapping/pass_fx_depth_technique_first.fx",
    ),
    (
        "normal-mapping",
        "grader/data/reference_shaders/normal_mapping_blinn.frag",
        "tests/corpus/normal-mapping/pass_fx_compile_args_bind_uniform_parameters.fx",
    ),
    (
        "normal-mapping",
        "grader/data/reference_shaders/normal_mapping_blinn.frag",
        "tests/corpus/normal-mapping/pass_fx_lit_intrinsic_blinn.fx",
    ),
    (
        "shadow-mapping",
        "tests/corpus/shadow-mapping/fail_no_perspective_divide.frag",
        "tests/corpus/shadow-mapping/fail_fx_no_w_divide.fx",
    ),
    (
        "shadow-mapping",
        "tests/corpus/shadow-mapping/fail_clip_z_depth.frag",
        "tests/corpus/shadow-mapping/fail_fx_clip_z_over_w_depth.fx",
    ),
    (
        "shadow-mapping",
        "tests/corpus/shadow-mapping/fail_v_flipped_d3d.frag",
        "tests/corpus/shadow-mapping/fail_fx_opengl_bias_v_not_flipped.fx",
    ),
]

V_FLIP_GLSL = ROOT / "tests/corpus/shadow-mapping/fail_v_flipped_d3d.frag"
V_FLIP_HLSL = ROOT / "tests/corpus/shadow-mapping/fail_hlsl_v_plus_y_opengl.fx"


@pytest.fixture(scope="module")
def graders() -> Any:
    made = {ex: Grader(Settings(exercise=ex)) for ex in EXERCISES}
    yield made
    for g in made.values():
        g.close()


_reports: dict[tuple[str, Path], dict[str, Any]] = {}


def grade(graders: Any, exercise: str, path: Path) -> dict[str, Any]:
    key = (exercise, path)
    if key not in _reports:
        graded = graders[exercise].grade(source=path.read_bytes(), submission=path.name)
        _reports[key] = graded.report.to_json()
    return _reports[key]


def failed(report: dict[str, Any]) -> set[str]:
    return {c["id"] for c in report["checks"] if not c["passed"]}


def summary(report: dict[str, Any]) -> str:
    parts = [
        f"{c['id']}={'ok' if c['passed'] else 'FAIL'}({c['score']}, {c.get('value', '-')})"
        for c in report["checks"]
    ]
    return f"{report['submission']} [{report.get('language')}] {report['score']}: " + ", ".join(
        parts
    )


def assert_same_verdict(glsl: dict[str, Any], hlsl_report: dict[str, Any]) -> None:
    both = f"\n  GLSL {summary(glsl)}\n  HLSL {summary(hlsl_report)}"
    assert glsl["status"] == hlsl_report["status"] == "graded", both
    assert glsl["passed"] is hlsl_report["passed"], f"passed differs:{both}"
    assert failed(glsl) == failed(hlsl_report), (
        f"failed checks differ: GLSL only {sorted(failed(glsl) - failed(hlsl_report))}, "
        f"HLSL only {sorted(failed(hlsl_report) - failed(glsl))}:{both}"
    )
    diff = hlsl_report["score"] - glsl["score"]
    assert abs(diff) <= MAX_SCORE_DIFF, (
        f"scores differ by {diff:+.2f} (GLSL {glsl['score']}, HLSL {hlsl_report['score']}, "
        f"allowed {MAX_SCORE_DIFF}):{both}"
    )


@pytest.mark.parametrize(
    ("exercise", "glsl_file", "hlsl_file"), PAIRS, ids=[Path(p[2]).name for p in PAIRS]
)
def test_same_verdict_in_both_languages(
    graders: Any, exercise: str, glsl_file: str, hlsl_file: str
) -> None:
    g = grade(graders, exercise, ROOT / glsl_file)
    h = grade(graders, exercise, ROOT / hlsl_file)
    assert (g["language"], h["language"]) == ("glsl", "hlsl"), (g["language"], h["language"])
    assert_same_verdict(g, h)
    dg = [d["id"] for d in g.get("diagnoses") or []]
    dh = [d["id"] for d in h.get("diagnoses") or []]
    assert dg == dh, f"diagnoses differ: GLSL {dg}, HLSL {dh}"


def test_hlsl_v_flip_gets_the_hlsl_hint(graders: Any) -> None:
    """The +y lookup in HLSL is named v-flipped, with the Direct3D (-y) fix, not OpenGL's."""
    mistake = next(m for m in load_mistakes("shadow-mapping") if m.id == "v-flipped")
    assert mistake.hint_hlsl and mistake.hint_hlsl != mistake.hint
    h = grade(graders, "shadow-mapping", V_FLIP_HLSL)
    assert h["diagnoses"], f"no diagnosis for the HLSL +y lookup: {summary(h)}"
    first = h["diagnoses"][0]
    assert first["id"] == "v-flipped", h["diagnoses"]
    assert first["hint"] == mistake.hint_hlsl, first["hint"]
    assert "-y/w" in first["hint"], first["hint"]
    g = grade(graders, "shadow-mapping", V_FLIP_GLSL)
    assert g["diagnoses"][0]["id"] == "v-flipped", g["diagnoses"]
    assert g["diagnoses"][0]["hint"] == mistake.hint, g["diagnoses"][0]["hint"]


def _cli_check(path: Path, exercise: str) -> tuple[int, dict[str, Any]]:
    args = ["check", str(path), "--exercise", exercise, "--format", "json"]
    proc = subprocess.run(
        [sys.executable, "-m", "grader", *args],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
        cwd=ROOT,
    )
    assert proc.returncode in (0, 1), f"exit {proc.returncode}: {proc.stderr[-2000:]}"
    return proc.returncode, json.loads(proc.stdout)


@pytest.mark.parametrize(
    ("exercise", "glsl_file", "hlsl_file"),
    [
        (
            "shadow-mapping",
            "grader/data/reference_shaders/shadow_mapping.frag",
            "grader/data/reference_shaders/shadow_mapping.fx",
        ),
        ("shadow-mapping", str(V_FLIP_GLSL), str(V_FLIP_HLSL)),
        (
            "normal-mapping",
            "grader/data/reference_shaders/normal_mapping_phong.frag",
            "grader/data/reference_shaders/normal_mapping_phong.hlsl",
        ),
    ],
    ids=["shadow-reference", "shadow-v-flip", "normal-phong-reference"],
)
def test_check_command_same_for_hlsl(exercise: str, glsl_file: str, hlsl_file: str) -> None:
    code_g, g = _cli_check(ROOT / glsl_file, exercise)
    code_h, h = _cli_check(ROOT / hlsl_file, exercise)
    assert code_g == code_h == (0 if g["passed"] else 1), (code_g, code_h, g["passed"])
    assert [c["id"] for c in h["checks"]] == list(checks.ids(exercise))
    assert_same_verdict(g, h)


@pytest.mark.parametrize(
    ("exercise", "path"),
    [
        ("normal-mapping", "grader/data/reference_shaders/normal_mapping_blinn.fx"),
        ("normal-mapping", "tests/corpus/normal-mapping/fail_hlsl_no_decode.fx"),
        ("shadow-mapping", str(V_FLIP_HLSL)),
    ],
    ids=["normal-reference", "normal-no-decode", "shadow-v-flip"],
)
def test_html_report_for_hlsl(graders: Any, tmp_path: Path, exercise: str, path: str) -> None:
    file = ROOT / path
    out = tmp_path / "r.html"
    report = worker.grade_and_write(
        graders[exercise], source=file.read_bytes(), submission=file.name, html=out
    ).to_json()
    assert report["status"] == "graded" and report["language"] == "hlsl", summary(report)
    assert out.is_file() and out.stat().st_size > 0
    text = out.read_text(encoding="utf-8")
    missing = [cid for cid in checks.ids(exercise) if cid not in text]
    assert not missing, f"the HTML report does not mention {missing}"
    plain = html.unescape(re.sub(r"<[^>]+>", "", text))
    for d in report.get("diagnoses") or []:
        assert d["title"] in plain, f"diagnosis {d['id']} not in the HTML report"
        # the HLSL hint, its quoted code shown as <code>
        assert d["hint"].replace('"', "") in plain, f"hint of {d['id']} not in the HTML report"
    if file == V_FLIP_HLSL:
        assert "v grows downwards" in plain, "the HTML report does not show the HLSL hint"


def test_batch_mixes_hlsl_and_glsl(tmp_path: Path) -> None:
    """A Moodle folder with one .fx and one .frag of the same mistake: same results."""
    download = tmp_path / "download"
    work = {
        "Ana Kovačević_100201_assignsubmission_file": V_FLIP_HLSL,
        "Ivan Horvat_100202_assignsubmission_file": V_FLIP_GLSL,
    }
    for folder, src in work.items():
        (download / folder).mkdir(parents=True)
        (download / folder / ("shadow_mapping" + src.suffix)).write_bytes(src.read_bytes())
    out = tmp_path / "out"
    res = run_batch(
        path=download, out=out, settings=Settings(exercise="shadow-mapping"), jobs=1, progress=False
    )
    assert (res.total, res.graded, res.ungradable) == (2, 2, 0), res
    results = json.loads((out / "results.json").read_text(encoding="utf-8"))
    by_name = {r["student"]["name"]: r for r in results["submissions"]}
    assert sorted(by_name) == ["Ana Kovačević", "Ivan Horvat"], sorted(by_name)
    ana, ivan = by_name["Ana Kovačević"], by_name["Ivan Horvat"]
    assert (ana["language"], ivan["language"]) == ("hlsl", "glsl")
    assert_same_verdict(ivan, ana)
    reports = sorted((out / "reports").glob("*.json"))
    assert len(reports) == 2, reports
    for r in reports:
        rep = json.loads(r.read_text(encoding="utf-8"))
        assert rep["status"] == "graded", (r.name, rep["status"])
        assert [c["id"] for c in rep["checks"]] == list(checks.ids("shadow-mapping"))
