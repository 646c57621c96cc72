"""A stand-in for ``grader.engine.Grader`` for the batch tests (no GL): ``FakeGrader(settings)``,
``grade(source=, submission=, pictures=)`` returning an object with ``report`` and ``pictures``.

Behaviour by the source's content: ``HANG`` sleeps forever, ``CRASH`` kills the process with
SIGSEGV, ``RAISE`` raises, ``BADREPORT`` returns a report that is not SPEC §3, ``CLOSEPIPE``
closes the worker's answers and sleeps, ``GRANDCHILD`` starts a sleeping child (its pid
appended to the file ``FAKE_GRADER_PIDS``) and sleeps, ``SPIN`` uses CPU forever,
``SLEEP=<s>`` sleeps s seconds (slow on the clock, no CPU) first, ``SCORE=<x>`` scores x out of 100;
otherwise 100 when the source has ``void main``, else a compile error.
Environment: ``FAKE_GRADER_LOG`` (a file: one line per finished grade, "pid<TAB>submission"),
``FAKE_GRADER_DELAY`` (seconds per grade), ``FAKE_GRADER_KEY`` (its cache_key),
``FAKE_GRADER_SCALE`` (multiplies SCORE: a stricter grader), ``FAKE_GRADER_FAIL_INIT`` (the
constructor raises).
"""

from __future__ import annotations

import os
import re
import signal
import stat
import subprocess
import sys
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from grader.report.model import Report
from grader.settings import Settings

CHECKS = {
    "normal-mapping": [
        ("compiles", 10),
        ("finite_output", 10),
        ("base_lighting", 15),
        ("normal_map", 20),
        ("specular", 15),
        ("specular_view_dependent", 15),
        ("image_match", 15),
    ],
    "shadow-mapping": [
        ("compiles", 10),
        ("finite_output", 10),
        ("spotlight", 10),
        ("shadows_present", 15),
        ("shadow_placement", 20),
        ("shadow_ambient_only", 10),
        ("no_acne", 10),
        ("image_match", 15),
    ],
}


def _report(
    exercise: str, submission: str, status: str, fraction: float, message: str
) -> dict[str, Any]:
    checks: list[dict[str, Any]] = []
    for cid, mx in CHECKS[exercise]:
        ok = fraction >= 1.0 or (status == "graded" and cid in ("compiles", "finite_output"))
        score = mx if ok else round(mx * fraction, 2) if status == "graded" else 0
        checks.append(
            {
                "id": cid,
                "passed": ok,
                "score": score,
                "max_score": mx,
                "message": "ok" if ok else f"{message} (measured {fraction:.2f})",
                "hint": "" if ok else f"look at {cid}",
            }
        )
    total = sum(c["score"] for c in checks)
    return {
        "schema_version": 1,
        "exercise": exercise,
        "submission": submission,
        "status": status,
        "passed": status == "graded" and total >= 50,
        "score": total,
        "max_score": 100,
        "checks": checks,
        "message": message,
    }


def failure_report(
    *, exercise: str, submission: str, status: str, message: str, rubric: Any = None
) -> Report:
    return Report.from_json(_report(exercise, submission, status, 0.0, message))


@dataclass(frozen=True)
class FakeGraded:
    """What ``grader.engine.Grader.grade`` returns: a report and its pictures."""

    report: Report | dict[str, Any]
    pictures: tuple[Any, ...] = ()


def _close_output_pipes() -> None:
    """Close every pipe this process writes to (the worker's answers): EOF, but still running."""
    import fcntl

    for name in os.listdir("/proc/self/fd"):
        fd = int(name)
        try:
            pipe = fd > 2 and stat.S_ISFIFO(os.fstat(fd).st_mode)
            if pipe and fcntl.fcntl(fd, fcntl.F_GETFL) & os.O_ACCMODE == os.O_WRONLY:
                os.close(fd)
        except OSError:
            pass


class FakeGrader:
    def __init__(self, settings: Settings) -> None:
        if os.environ.get("FAKE_GRADER_FAIL_INIT"):
            raise RuntimeError("no GL today")
        self.exercise = settings.exercise
        self.cache_key = os.environ.get("FAKE_GRADER_KEY", "fake-1")
        self.scale = float(os.environ.get("FAKE_GRADER_SCALE", "1"))
        self.log = os.environ.get("FAKE_GRADER_LOG")
        self.delay = float(os.environ.get("FAKE_GRADER_DELAY", "0"))
        print("fake GL driver chatter on stdout")  # must not break the protocol

    def grade(self, *, source: bytes, submission: str, pictures: bool = False) -> FakeGraded:
        text = source.decode("utf-8", errors="replace")
        if "HANG" in text:
            while True:
                time.sleep(1)
        if "SPIN" in text:
            while True:
                pass
        if m := re.search(r"SLEEP=(\d+(?:\.\d+)?)", text):
            time.sleep(float(m.group(1)))
        if "CRASH" in text:
            os.kill(os.getpid(), signal.SIGSEGV)
        if "RAISE" in text:
            raise RuntimeError("fake grader bug")
        if "BADREPORT" in text:
            return FakeGraded({"status": "splendid", "score": "lots"})
        if "CLOSEPIPE" in text:
            _close_output_pipes()
            time.sleep(60)
        if "GRANDCHILD" in text:
            child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
            with open(os.environ["FAKE_GRADER_PIDS"], "a", encoding="ascii") as fh:
                fh.write(f"{child.pid}\n")
            time.sleep(60)
        time.sleep(self.delay)
        m = re.search(r"SCORE=(\d+(?:\.\d+)?)", text)
        if m:
            rep = _report(
                self.exercise,
                submission,
                "graded",
                self.scale * float(m.group(1)) / 100,
                "partly right",
            )
        elif "void main" in text:
            rep = _report(self.exercise, submission, "graded", 1.0, "")
        else:
            rep = _report(
                self.exercise, submission, "compile_error", 0.0, "0:1: error: syntax error"
            )
        if self.log:
            fd = os.open(self.log, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
            try:
                os.write(fd, f"{os.getpid()}\t{submission}\n".encode())
            finally:
                os.close(fd)
        return FakeGraded(Report.from_json(rep))

    def close(self) -> None:
        pass


# -- helpers for the tests: building Moodle-like downloads ------------------------------------

FAKE = str(Path(__file__).resolve()) + ":FakeGrader"

GOOD = (
    b"#version 330 core\nin vec2 uv;\nuniform sampler2D normalMap;\nout vec4 fragColor;\n"
    b"void main() {\n    vec3 n = texture(normalMap, uv).rgb * 2.0 - 1.0;\n"
    b"    fragColor = vec4(n, 1.0);\n}\n"
)


def shader(tag: str = "", score: float | None = None) -> bytes:
    """A distinct little shader (``tag`` ends up in a comment, ``score`` for the fake)."""
    extra = f"// {tag}\n" if tag else ""
    if score is not None:
        extra += f"// SCORE={score}\n"
    return GOOD + extra.encode()


def make_zip(
    path: Path,
    entries: dict[str, bytes],
    *,
    symlinks: dict[str, str] | None = None,
    utf8_flag: bool = True,
) -> Path:
    """A zip of ``entries``; ``utf8_flag=False`` stores UTF-8 names without the UTF-8 flag."""
    placeholders: dict[bytes, bytes] = {}
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for i, (name, data) in enumerate(entries.items()):
            if not utf8_flag:
                raw = name.encode("utf-8")
                ph = f"@{i:06d}".encode().ljust(len(raw), b"@")
                placeholders[ph] = raw
                name = ph.decode()
            info = zipfile.ZipInfo(name)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (stat.S_IFREG | 0o644) << 16
            zf.writestr(info, data)
        for name, target in (symlinks or {}).items():
            info = zipfile.ZipInfo(name)
            info.external_attr = (stat.S_IFLNK | 0o777) << 16
            zf.writestr(info, target)
    if placeholders:
        blob = path.read_bytes()
        for ph, raw in placeholders.items():
            blob = blob.replace(ph, raw)
        path.write_bytes(blob)
    return path
