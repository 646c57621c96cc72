"""The test corpus: shader files whose header states the expected verdict (``// expect:``).

Parsed here, not in the tests, because ``shader-grader calibrate`` and the margin report read
the same files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from grader import checks
from grader.errors import ConfigError
from grader.mistakes import read_header

FIELDS = ("expect", "fails", "status", "note")


@dataclass(frozen=True)
class Case:
    file: Path
    exercise: str
    expect_pass: bool
    fails: tuple[str, ...]
    status: str
    note: str


def load_case(file: Path, exercise: str) -> Case:
    h = read_header(file, file.read_text(encoding="utf-8", errors="replace"))
    unknown = set(h) - set(FIELDS)
    if unknown:
        raise ConfigError(f"{file}: header: unknown key {sorted(unknown)[0]!r}")
    if h.get("expect") not in ("pass", "fail"):
        raise ConfigError(f"{file}: header: '// expect: pass' or '// expect: fail' is missing")
    fails = tuple(c.strip() for c in h.get("fails", "").split(",") if c.strip())
    bad = [c for c in fails if c not in checks.ids(exercise)]
    if bad:
        raise ConfigError(f"{file}: header: fails: unknown check {bad[0]!r}")
    status = h.get("status", "graded")
    if status not in ("graded", "compile_error", "timeout", "invalid_input"):
        raise ConfigError(f"{file}: header: status: unknown status {status!r}")
    return Case(file, exercise, h["expect"] == "pass", fails, status, h.get("note", ""))


def load_corpus(folder: Path, exercise: str) -> list[Case]:
    files = sorted(p for p in folder.iterdir() if p.suffix in (".frag", ".fx", ".hlsl"))
    return [load_case(f, exercise) for f in files]
