"""The test corpus: shader files whose header states the expected verdict (``// expect:``).

Parsed here, not in the tests, because ``shader-grader calibrate`` and the margin report read
the same files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from grader import checks
from grader.errors import ConfigError
from grader.mistakes import read_header

FIELDS = (
    "expect",
    "fails",
    "fails-exactly",
    "either",
    "diagnosis",
    "status",
    "source",
    "note",
    "known",
)


@dataclass(frozen=True)
class Case:
    file: Path
    exercise: str
    expect_pass: bool
    fails: tuple[str, ...]  # checks that must fail
    status: str
    note: str
    #: ``fails-exactly``: every other check must pass (the explanation is part of the verdict)
    exact: bool = False
    #: known mistakes the report must name (() = it must name none); None: not stated
    diagnosis: tuple[str, ...] | None = None
    source: str = ""  # where the code's style comes from (real_* cases)
    #: with ``fails-exactly``: checks that may fail on their own or pass (image_match, the
    #: whole picture's summary, of a mistake that changes little of it)
    either: tuple[str, ...] = ()
    #: An open disagreement between this expectation and the grader, with why: the test
    #: expects the disagreement (and fails once it is gone, so the entry is removed).
    known: str = ""


def load_case(file: Path, exercise: str) -> Case:
    text = file.read_text(encoding="utf-8", errors="replace").removeprefix("\ufeff")  # a BOM
    h = read_header(file, text)
    unknown = set(h) - set(FIELDS)
    if unknown:
        raise ConfigError(f"{file}: header: unknown key {sorted(unknown)[0]!r}")
    if h.get("expect") not in ("pass", "fail"):
        raise ConfigError(f"{file}: header: '// expect: pass' or '// expect: fail' is missing")
    if "fails" in h and "fails-exactly" in h:
        raise ConfigError(f"{file}: header: give 'fails' or 'fails-exactly', not both")
    exact = "fails-exactly" in h
    fails = tuple(
        c.strip() for c in h.get("fails-exactly", h.get("fails", "")).split(",") if c.strip()
    )
    either = tuple(c.strip() for c in h.get("either", "").split(",") if c.strip())
    if either and not exact:
        raise ConfigError(f"{file}: header: 'either' goes with 'fails-exactly'")
    bad = [c for c in (*fails, *either) if c not in checks.ids(exercise)]
    if bad:
        raise ConfigError(f"{file}: header: fails: unknown check {bad[0]!r}")
    status = h.get("status", "graded")
    if status not in ("graded", "compile_error", "timeout", "invalid_input"):
        raise ConfigError(f"{file}: header: status: unknown status {status!r}")
    diagnosis = None
    if "diagnosis" in h:
        words = [d.strip() for d in h["diagnosis"].split(",") if d.strip()]
        diagnosis = () if words in ([], ["none"]) else tuple(words)
    return Case(
        file,
        exercise,
        h["expect"] == "pass",
        fails,
        status,
        h.get("note", ""),
        exact=exact,
        either=either,
        diagnosis=diagnosis,
        source=h.get("source", ""),
        known=h.get("known", ""),
    )


def load_corpus(folder: Path, exercise: str) -> list[Case]:
    files = sorted(p for p in folder.iterdir() if p.suffix in (".frag", ".fx", ".hlsl"))
    return [load_case(f, exercise) for f in files]


@dataclass(frozen=True)
class Margin:
    """How far the corpus stays from one check's threshold, as factors (> 1 means on the right
    side; 2 means twice as far from the threshold as needed)."""

    check: str
    threshold: float
    worst_correct: float
    best_mistake: float | None
    correct_margin: float
    mistake_margin: float | None


def margin_of(
    check: str, threshold: float, higher: bool, ok: list[float], bad: list[float]
) -> Margin:
    """Distances are measured in the check's own scale: value / threshold for "lower is
    better", (1 - value) / (1 - threshold) for "higher is better" (IoU, SSIM).
    An exact measure (threshold 0, e.g. the share of NaN pixels) scores inf when exact."""
    inf = float("inf")
    worst = (min(ok) if higher else max(ok)) if ok else (1.0 if higher else 0.0)
    best = (max(bad) if higher else min(bad)) if bad else None
    if higher:
        ok_m = (1 - threshold) / (1 - worst) if worst < 1 else inf
        bad_m = None if best is None else (1 - best) / (1 - threshold) if threshold < 1 else inf
    elif threshold == 0:
        ok_m = inf if worst == 0 else 0.0
        bad_m = None if best is None else (inf if best > 0 else 0.0)
    else:
        ok_m = threshold / worst if worst > 0 else inf
        bad_m = None if best is None else best / threshold
    return Margin(check, threshold, worst, best, ok_m, bad_m)


def margins(cases: list[Case], reports: dict[Path, dict[str, Any]]) -> list[Margin]:
    """Per check of the cases' exercise: the worst correct shader and the best must-fail one."""
    graded = [c for c in cases if c.status == "graded" and reports[c.file]["status"] == "graded"]
    if not graded:
        return []
    exercise = graded[0].exercise
    out = []
    for cid in checks.ids(exercise)[1:]:  # compiles: every graded case compiles
        module = checks.get(cid)

        def value(c: Case, cid: str = cid) -> float:
            return float(next(x for x in reports[c.file]["checks"] if x["id"] == cid)["value"])

        def threshold(c: Case, cid: str = cid) -> float:
            return float(next(x for x in reports[c.file]["checks"] if x["id"] == cid)["threshold"])

        ok = [value(c) for c in graded if c.expect_pass]
        bad = [value(c) for c in graded if cid in c.fails]
        out.append(margin_of(cid, threshold(graded[0]), module.HIGHER_IS_BETTER, ok, bad))
    return out
