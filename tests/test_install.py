"""A normal install works, not only the checkout: the wheel carries the scenes, references and
templates, and the installed CLI grades a file from a folder far from the repository.

The fresh venv (tests/venvs.py) needs no network and still proves that nothing is read from
the checkout.
"""

from __future__ import annotations

import json
import sys
import zipfile
from pathlib import Path

import pytest
from venvs import fresh_venv, run

ROOT = Path(__file__).resolve().parent.parent

#: one worker builds the wheel: two builds in one checkout collide in its build/ folder
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("install")]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    proc = run(
        sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation",
        "-w", out, ROOT, cwd=ROOT,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    (found,) = out.glob("shader_grader-*.whl")
    return found


@pytest.fixture(scope="module")
def installed(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The bin/ folder of a fresh venv holding the wheel."""
    return fresh_venv(tmp_path_factory.mktemp("venv") / "env", wheel)


def test_the_wheel_holds_every_data_file(wheel: Path) -> None:
    data = ROOT / "grader" / "data"
    expected = {
        f.relative_to(ROOT).as_posix()
        for f in data.rglob("*")
        if f.is_file() and "__pycache__" not in f.parts
    }
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = sorted(expected - names)
    assert len(expected) > 40, f"only {len(expected)} data files under {data}"
    assert not missing, f"{len(missing)} data files are not in {wheel.name}: {missing[:5]}"
    for must in (
        "grader/report/templates/report.html.j2",
        "grader/data/scenes/shadow-mapping/rubric.yaml",
    ):
        assert must in names, must


def test_the_installed_grader_reads_its_own_data(installed: Path, tmp_path: Path) -> None:
    proc = run(installed / "python", "-c", "import grader.paths as p; print(p.DATA)", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    data = Path(proc.stdout.strip())
    assert data.is_relative_to(installed.parent), f"data read from {data}, not the venv"


def test_the_installed_cli_grades_a_file(installed: Path, tmp_path: Path) -> None:
    shader = tmp_path / "no_tbn.frag"
    shader.write_bytes((ROOT / "examples" / "normal-mapping" / "no_tbn.frag").read_bytes())
    proc = run(installed / "shader-grader", "check", shader, "--format", "json", cwd=tmp_path)
    assert proc.returncode == 1, (proc.returncode, proc.stderr[-2000:])
    report = json.loads(proc.stdout)
    failed = {c["id"] for c in report["checks"] if not c["passed"]}
    assert report["status"] == "graded" and "normal_map" in failed, (report["status"], failed)


def test_the_installed_cli_writes_a_template_that_grades_as_unchanged(
    installed: Path, tmp_path: Path
) -> None:
    proc = run(installed / "shader-grader", "template", "shadow-mapping", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    written = tmp_path / "shadow_mapping.frag"
    assert (
        written.read_bytes()
        == (ROOT / "grader" / "data" / "student_templates" / "shadow_mapping.frag").read_bytes()
    )
    proc = run(installed / "shader-grader", "check", written, "--format", "json", cwd=tmp_path)
    report = json.loads(proc.stdout)
    assert proc.returncode == 1 and report["status"] == "graded", (
        proc.returncode,
        report["status"],
    )
    assert report["score"] == 0, report["score"]
    assert any("unchanged template" in w for w in report["warnings"]), report["warnings"]


def test_data_elsewhere_still_wins(installed: Path, tmp_path: Path) -> None:
    """SHADER_GRADER_DATA points an installed grader at another copy of the data."""
    import os

    env = {**os.environ, "SHADER_GRADER_DATA": str(tmp_path / "nowhere")}
    proc = run(
        installed / "shader-grader", "check", ROOT / "examples" / "normal-mapping" / "no_tbn.frag",
        cwd=tmp_path, env=env,
    )  # fmt: skip
    assert proc.returncode == 2, (proc.returncode, proc.stdout[-500:], proc.stderr[-500:])
    assert "nowhere" in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr
