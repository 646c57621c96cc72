"""The time limit: derived from the reference's cost, CPU time enforced by the kernel."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from grader import limits
from grader.limits import TimeLimit

ROOT = Path(__file__).resolve().parents[1]


def test_derived_from_the_reference_with_a_floor() -> None:
    small = limits.derive(0.11)
    assert small.cpu == limits.FLOOR and not small.given, small
    assert "the minimum" in small.describe() and "0.11 s" in small.describe(), small.describe()
    big = limits.derive(1.5)  # a large --size or a slow driver
    assert big.cpu == pytest.approx(limits.FACTOR * 1.5), big
    assert big.describe().endswith(f"({limits.FACTOR:g} × the reference's 1.50 s here)")
    given = limits.derive(0.11, 2.0)
    assert (given.cpu, given.given) == (2.0, True), given
    assert given.wall == pytest.approx(2.0 * limits.WALL_FACTOR), given.wall


def test_json_round_trip_and_rejects() -> None:
    lim = limits.derive(0.3)
    assert TimeLimit.from_json(lim.to_json()) == lim
    for bad in ({"cpu_seconds": 0}, {"cpu_seconds": "10"}, {"cpu_seconds": float("inf")}, []):
        with pytest.raises(ValueError):
            TimeLimit.from_json(bad)


def _run(body: str) -> subprocess.CompletedProcess[str]:
    code = "import time\nfrom grader import limits\n" + textwrap.dedent(body)
    return subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60
    )


SPIN = """
def spin(seconds):
    end = time.process_time() + seconds
    while time.process_time() < end:
        pass
"""


def test_the_kernel_stops_a_process_past_its_cpu_limit() -> None:
    proc = _run(SPIN + "with limits.enforced(1.0):\n    spin(30)\nprint('survived')")
    assert proc.returncode == -signal.SIGXCPU, (proc.returncode, proc.stderr[-500:])
    assert "survived" not in proc.stdout


def test_paused_work_is_not_charged_and_the_limit_is_lifted_after() -> None:
    proc = _run(
        SPIN
        + """
with limits.enforced(1.0):
    with limits.paused():
        spin(2.5)  # a reference render made for the first time
    spin(0.3)
spin(2.5)  # after the submission: no limit
print('survived')
"""
    )
    assert proc.returncode == 0 and "survived" in proc.stdout, (proc.returncode, proc.stderr)
