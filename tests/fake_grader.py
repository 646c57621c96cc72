"""A stand-in for ``grader.engine.Grader`` for the batch tests (no GL).

Behaviour by the source's content: ``HANG`` sleeps forever, ``CRASH`` kills the process with
SIGSEGV, ``RAISE`` raises, ``BADREPORT`` returns a report that is not SPEC §3, ``SCORE=<x>``
scores x out of 100; otherwise 100 when the source has ``void main``, else a compile error.
Environment: ``FAKE_GRADER_LOG`` (a file: one line per finished grade, "pid<TAB>submission"),
``FAKE_GRADER_DELAY`` (seconds per grade), ``FAKE_GRADER_KEY`` (its cache_key),
``FAKE_GRADER_FAIL_INIT`` (the constructor raises).
"""

from __future__ import annotations

import os
import re
import signal
import stat
import time
import zipfile
from pathlib import Path
from typing import Any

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
    checks = []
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


def failure_report(*, exercise: str, submission: str, status: str, message: str) -> dict[str, Any]:
    return _report(exercise, submission, status, 0.0, message)


class FakeGrader:
    def __init__(
        self, *, exercise: str, size: int | None = None, rubric: Path | None = None
    ) -> None:
        if os.environ.get("FAKE_GRADER_FAIL_INIT"):
            raise RuntimeError("no GL today")
        self.exercise = exercise
        self.cache_key = os.environ.get("FAKE_GRADER_KEY", "fake-1")
        self.log = os.environ.get("FAKE_GRADER_LOG")
        self.delay = float(os.environ.get("FAKE_GRADER_DELAY", "0"))
        print("fake GL driver chatter on stdout")  # must not break the protocol

    def grade(self, *, source: bytes, submission: str, html: Path | None = None) -> dict[str, Any]:
        text = source.decode("utf-8", errors="replace")
        if "HANG" in text:
            while True:
                time.sleep(1)
        if "CRASH" in text:
            os.kill(os.getpid(), signal.SIGSEGV)
        if "RAISE" in text:
            raise RuntimeError("fake grader bug")
        if "BADREPORT" in text:
            return {"status": "splendid", "score": "lots"}
        time.sleep(self.delay)
        m = re.search(r"SCORE=(\d+(?:\.\d+)?)", text)
        if m:
            rep = _report(
                self.exercise, submission, "graded", float(m.group(1)) / 100, "partly right"
            )
        elif "void main" in text:
            rep = _report(self.exercise, submission, "graded", 1.0, "")
        else:
            rep = _report(
                self.exercise, submission, "compile_error", 0.0, "0:1: error: syntax error"
            )
        if html is not None:
            html.write_text(
                f"<html><body>{submission}: {rep['score']}</body></html>", encoding="utf-8"
            )
        if self.log:
            fd = os.open(self.log, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
            try:
                os.write(fd, f"{os.getpid()}\t{submission}\n".encode())
            finally:
                os.close(fd)
        return rep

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
