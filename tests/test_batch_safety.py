"""A batch is safe to run twice, to interrupt and to resume; its workers never hang it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from fake_grader import FAKE, make_zip, shader

from grader.batch import BatchBusy, BatchResult, run_batch
from grader.report.moodle import feedback_html
from grader.settings import Settings

ROOT = Path(__file__).resolve().parents[1]
NM = Settings(exercise="normal-mapping")


def _zip(tmp_path: Path, n: int, *, extra: dict[str, bytes] | None = None) -> Path:
    entries = {
        f"Student {i:02d}_{700000 + i}_assignsubmission_file/a.frag": shader(str(i))
        for i in range(n)
    }
    return make_zip(tmp_path / "d.zip", {**entries, **(extra or {})})


def _wait_for_reports(out: Path, n: int, proc: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if len(list((out / "reports").glob("*.json"))) >= n:
            return
        assert proc.poll() is None, f"the batch ended early ({proc.returncode})"
        time.sleep(0.02)
    raise AssertionError(f"fewer than {n} reports after 30 s")


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def _batch(src: Path, out: Path, *, timeout: float, jobs: int) -> BatchResult:
    settings = NM.replace(timeout=timeout)
    return run_batch(path=src, out=out, settings=settings, jobs=jobs, progress=False, factory=FAKE)


@pytest.fixture
def deadline() -> Iterator[None]:
    """Fail (instead of hanging the suite) when a batch runs past 30 s."""

    def expired(signum: int, frame: object) -> None:
        raise TimeoutError("the batch hung")

    old = signal.signal(signal.SIGALRM, expired)
    signal.alarm(30)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def test_second_batch_into_the_same_folder_refuses_and_leaves_the_first_intact(
    tmp_path: Path,
) -> None:
    src, out = _zip(tmp_path, 8), tmp_path / "out"
    code = (
        "from pathlib import Path; from grader.batch import run_batch; "
        "from grader.settings import Settings; "
        f"run_batch(path=Path({str(src)!r}), out=Path({str(out)!r}), "
        f"settings=Settings(exercise='normal-mapping'), jobs=2, progress=False, factory={FAKE!r})"
    )
    env = dict(os.environ, FAKE_GRADER_DELAY="0.5", PYTHONPATH=str(ROOT))
    first = subprocess.Popen([sys.executable, "-c", code], env=env, cwd=ROOT)
    try:
        _wait_for_reports(out, 1, first)
        with pytest.raises(BatchBusy) as refused:
            run_batch(path=src, out=out, settings=NM, progress=False, factory=FAKE)
        message = str(refused.value)
        assert "\n" not in message and str(out) in message, message
        assert f"pid {first.pid}" in message, message
        assert first.wait(60) == 0
    finally:
        first.kill()
    results = json.loads((out / "results.json").read_text("utf-8"))["submissions"]
    assert len(results) == 8 and {r["status"] for r in results} == {"graded"}, results
    for r in results:
        html = (out / "html" / f"{r['batch']['key']}.html").read_text("utf-8")
        assert html != feedback_html(r), f"{r['batch']['key']}: the worker's HTML report was lost"
    assert not (out / ".work").exists()


def test_grader_change_regrades_and_says_why(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    src = _zip(tmp_path, 0, extra={"A A_1_assignsubmission_file/a.frag": shader(score=80)})
    out = tmp_path / "out"
    first = run_batch(path=src, out=out, settings=NM, progress=False, factory=FAKE)
    assert (first.regraded, first.regrade_reason) == (0, ""), first
    monkeypatch.setenv("FAKE_GRADER_KEY", "fake-2 (stricter)")
    monkeypatch.setenv("FAKE_GRADER_SCALE", "0.5")
    again = run_batch(path=src, out=out, settings=NM, progress=False, factory=FAKE)
    assert (again.graded, again.cached, again.regraded) == (1, 0, 1), again
    assert again.regrade_reason == "grader changed since the last run: re-grading 1", again
    report = json.loads((out / "reports" / "A A_1.json").read_text("utf-8"))
    assert report["score"] < 80 * 0.8, report["score"]


def test_a_worker_that_closes_its_pipe_and_keeps_running_does_not_hang_the_batch(
    tmp_path: Path, deadline: None
) -> None:
    src = _zip(
        tmp_path, 2, extra={"Zoe Zatvor_9_assignsubmission_file/a.frag": shader("CLOSEPIPE")}
    )
    start = time.monotonic()
    res = _batch(src, tmp_path / "out", timeout=2.0, jobs=2)
    assert time.monotonic() - start < 20
    reports = {
        r["student"]["name"]: r
        for r in json.loads((tmp_path / "out" / "results.json").read_text("utf-8"))["submissions"]
    }
    zoe = reports["Zoe Zatvor"]
    assert zoe["status"] == "internal_error", zoe  # tried twice, as for a crash
    assert "closed its output but kept running" in zoe["message"], zoe["message"]
    assert res.total == 3 and reports["Student 00"]["status"] == "graded"


def test_a_killed_workers_children_die_with_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, deadline: None
) -> None:
    pids = tmp_path / "pids.txt"
    monkeypatch.setenv("FAKE_GRADER_PIDS", str(pids))
    src = _zip(tmp_path, 0, extra={"G G_1_assignsubmission_file/a.frag": shader("GRANDCHILD")})
    res = _batch(src, tmp_path / "out", timeout=1.0, jobs=1)
    assert res.ungradable == 1
    children = [int(p) for p in pids.read_text("ascii").split()]
    assert children, "the fake grader started no child"
    end = time.monotonic() + 5
    while time.monotonic() < end and any(_alive(p) for p in children):
        time.sleep(0.05)
    assert not [p for p in children if _alive(p)], children


N_INTERRUPTED = 20

# The CLI with the fake grader: run_batch is wrapped before the command looks it up.
_CLI = """
import sys
from dataclasses import fields
from types import SimpleNamespace
import grader.batch
from grader.cli import main
from grader.settings import Settings

real = grader.batch.run_batch


def run_batch(**kw):
    if "settings" in kw:
        return real(**kw, factory={fake!r})
    # Until the CLI passes settings= and prints .ungradable (being converted): adapt both.
    old = {{k: kw.pop(k) for k in ("exercise", "size", "rubric", "timeout") if k in kw}}
    kw["settings"] = Settings(**{{k: v for k, v in old.items() if v is not None}})
    result = real(**kw, factory={fake!r})
    return SimpleNamespace(**{{f.name: getattr(result, f.name) for f in fields(result)}},
                           failed=result.ungradable)


grader.batch.run_batch = run_batch
main(sys.argv[1:])
"""


def test_ctrl_c_leaves_a_resumable_folder(tmp_path: Path) -> None:
    src, out = _zip(tmp_path, N_INTERRUPTED), tmp_path / "out"
    cmd = [
        sys.executable,
        "-c",
        _CLI.format(fake=FAKE),
        "batch",
        str(src),
        "--exercise",
        "normal-mapping",
        "--out",
        str(out),
        "--jobs",
        "2",
        "--no-progress",
    ]
    env = dict(os.environ, FAKE_GRADER_DELAY="0.3", PYTHONPATH=str(ROOT))
    proc = subprocess.Popen(cmd, env=env, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        _wait_for_reports(out, 4, proc)
        proc.send_signal(signal.SIGINT)
        _stdout, stderr = proc.communicate(timeout=20)
    finally:
        proc.kill()
    assert proc.returncode == 130, stderr  # the CLI's part: Ctrl-C is exit status 130
    assert b"interrupted" in stderr and b"Traceback" not in stderr, stderr
    left = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert not [p for p in left if p.endswith(".tmp") or p.startswith(".work")], left
    done = len(list((out / "reports").glob("*.json")))
    assert 4 <= done < N_INTERRUPTED, done
    for p in (out / "reports").glob("*.json"):
        json.loads(p.read_text("utf-8"))  # whole reports only

    again = subprocess.run(
        cmd, env=dict(env, FAKE_GRADER_DELAY="0"), cwd=ROOT, capture_output=True, timeout=60
    )
    assert again.returncode == 0, again.stderr
    assert f"{done} already current" in again.stdout.decode(), again.stdout
    assert len(list((out / "reports").glob("*.json"))) == N_INTERRUPTED
