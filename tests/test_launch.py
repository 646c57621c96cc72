"""The console script forks the one-shot worker first (grader.launch): a command takes it, and
one the command never uses ends with its parent instead of running on."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from grader import launch, paths

REFERENCE = paths.REFERENCES / "shadow_mapping.frag"


@pytest.mark.parametrize(
    ("argv", "command"),
    [
        (["check", "a.frag"], "check"),
        (["--traceback", "check", "a.frag"], "check"),
        (["render", "a.frag", "--out", "x"], "render"),
        (["batch", "subs.zip"], "batch"),
        (["--help"], None),
        ([], None),
    ],
)
def test_the_command_is_the_first_word_that_is_not_an_option(
    argv: list[str], command: str | None
) -> None:
    assert launch._command(argv) == command


def _gone(pid: int, wait: float) -> bool:
    """Whether the process has ended (a zombie nobody reaps counts as ended) within ``wait``."""
    deadline = time.monotonic() + wait
    while time.monotonic() < deadline:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError, IndexError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.05)
    return False


def _run(script: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(script)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        cwd=paths.CHECKOUT,
    )


def test_a_check_grades_in_the_worker_forked_at_start() -> None:
    proc = _run(
        f"""
        from pathlib import Path
        from grader import api, launch
        launch._prestart()
        pid = launch._started[0]
        report = api.check(path=Path({str(REFERENCE)!r}), exercise="shadow-mapping")
        print(pid, launch._started is None, report.passed, report.score)
        """
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    pid, taken, passed, score = proc.stdout.split()
    assert (taken, passed, score) == ("True", "True", "100.0"), proc.stdout
    assert _gone(int(pid), 5.0), f"the worker {pid} still runs after its check"


def test_a_worker_no_command_takes_ends_with_its_parent() -> None:
    proc = _run(
        """
        from grader import launch
        launch._prestart()
        print(launch._started[0])
        """
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    pid = int(proc.stdout.split()[0])
    assert _gone(pid, 10.0), f"the unused worker {pid} still runs 10 s after its parent ended"


def test_the_console_script_checks_a_file_and_refuses_a_missing_one(tmp_path: Path) -> None:
    script = Path(sys.executable).with_name("shader-grader")
    cmd = [str(script)] if script.exists() else [sys.executable, "-m", "grader"]
    ok = subprocess.run(
        [*cmd, "check", str(REFERENCE), "--exercise", "shadow-mapping"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert ok.returncode == 0, ok.stdout[-1000:] + ok.stderr[-1000:]
    assert "Score 100/100" in ok.stdout
    missing = subprocess.run(
        [*cmd, "check", str(tmp_path / "nothing.frag")],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert missing.returncode == 2, missing.stderr
    assert missing.stderr.strip().splitlines() == [
        f"shader-grader: no such file: {tmp_path / 'nothing.frag'}"
    ]
