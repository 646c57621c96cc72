"""docs/gradescope/run_autograder on a stand-in /autograder folder: it grades the uploaded
shader into results.json, and an upload without a shader gets a results.json that says so."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "docs" / "gradescope" / "run_autograder"


def _run(tmp_path: Path, files: dict[str, bytes], exercise: str | None = None) -> dict:
    auto = tmp_path / "autograder"
    (auto / "submission").mkdir(parents=True)
    (auto / "source").symlink_to(ROOT)
    for name, data in files.items():
        (auto / "submission" / name).write_bytes(data)
    env = {**os.environ, "AUTOGRADER_ROOT": str(auto)}
    env.pop("SHADER_GRADER_EXERCISE", None)
    if exercise:
        env["SHADER_GRADER_EXERCISE"] = exercise
    res = subprocess.run(
        ["bash", str(SCRIPT)], env=env, capture_output=True, text=True, timeout=300
    )
    assert res.returncode == 0, res.stderr
    return dict(json.loads((auto / "results" / "results.json").read_text(encoding="utf-8")))


def test_run_autograder_grades_the_uploaded_shader(tmp_path: Path) -> None:
    data = (ROOT / "grader/data/scenes/normal-mapping/mistakes/specular-missing.frag").read_bytes()
    out = _run(tmp_path, {"notes.txt": b"hello", "normal_mapping.frag": data}, "normal-mapping")
    assert out["max_score"] == 100 and 0 < out["score"] < 80, out["score"]
    names = [t["name"] for t in out["tests"]]
    assert names[:2] == ["compiles", "finite_output"] and "specular" in names, names
    assert "What looks wrong:" in out["output"], out["output"]


def test_run_autograder_without_a_shader_says_what_to_upload(tmp_path: Path) -> None:
    out = _run(tmp_path, {"VO-V1-AnaKovacevic.pdf": b"%PDF-1.4"})
    assert out["score"] == 0 and "upload the fragment shader" in out["output"], out


def test_setup_script_installs_the_runner() -> None:
    text = (ROOT / "docs" / "gradescope" / "setup.sh").read_text(encoding="utf-8")
    assert "make setup" in text and "/autograder/run_autograder" in text, text
