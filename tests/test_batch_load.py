"""A loaded machine does not turn correct shaders into timeouts: the limit is CPU time."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from grader.batch import run_batch
from grader.settings import Settings

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "moodle-shadow-mapping"
#: What the bundled download grades to, by student: each file is a copy of a corpus case.
EXPECTED = {
    "Ana Kovačević": ("graded", True),  # pass_lab_formula
    "Ivan Horvat": ("graded", False),  # fail_v_flipped_d3d
    "Josip Čačić": ("graded", False),  # fail_template_unchanged
    "Luka Đurić": ("graded", True),  # pass_textureproj_bias_matrix
    "Marija Žužić": ("compile_error", False),  # fail_compile_hlsl
    "Matej Babić": ("invalid_input", False),  # a PDF only
    "Petra Šimić": ("graded", False),  # fail_shadow_black
}


@pytest.fixture
def every_core_busy() -> Iterator[int]:
    """Two busy processes per core for the test's duration."""
    n = 2 * (os.cpu_count() or 1)
    spin = [sys.executable, "-c", "while True: pass"]
    procs = [subprocess.Popen(spin) for _ in range(n)]
    try:
        yield n
    finally:
        for p in procs:
            p.kill()
        for p in procs:
            p.wait(timeout=10)


@pytest.mark.slow
def test_batch_under_full_load_has_no_timeouts(tmp_path: Path, every_core_busy: int) -> None:
    limit = 4.0  # CPU seconds: each of these uses about 1 (grading with the diagnosis)
    run_batch(
        path=EXAMPLE,
        out=tmp_path / "out",
        settings=Settings(exercise="shadow-mapping", timeout=limit),
        jobs=2,
        progress=False,
    )
    results = json.loads((tmp_path / "out" / "results.json").read_text(encoding="utf-8"))
    got = {r["student"]["name"]: (r["status"], r["passed"]) for r in results["submissions"]}
    assert got == EXPECTED, got
    slowest = max(r["batch"]["seconds"] or 0 for r in results["submissions"])
    print(f"{every_core_busy} busy processes; the slowest submission took {slowest:.1f} s")
