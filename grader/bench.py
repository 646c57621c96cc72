"""Benchmark figures (issue 5): per-stage time of one submission, batch throughput, peak
memory, the ratio of the grader's wall time to the bare render time of the same frames, and
`shader-grader check` cold from the shell; each printed beside its goal (GOALS), misses marked."""

from __future__ import annotations

import math
import operator
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from grader import paths
from grader.corpus import load_corpus

STAGES = ("translate", "compile", "render", "analysis", "diagnosis", "html", "total")


@dataclass
class BenchResult:
    exercise: str
    stages: dict[str, dict[str, float]]  # shader kind -> stage -> median seconds
    bare_render: float  # the same frames as one graded submission, rendered without any analysis
    grade_total: float
    batch_n: int
    batch_seconds: float
    peak_rss_mb: float
    peak_rss_children_mb: float
    cold_check: float = math.nan  # median wall time of `shader-grader check REFERENCE`, seconds
    cold_runs: int = 0
    notes: list[str] = field(default_factory=list)  # why a figure is missing

    @property
    def ratio(self) -> float:
        return self.grade_total / self.bare_render if self.bare_render else float("inf")

    @property
    def per_second(self) -> float:
        return self.batch_n / self.batch_seconds if self.batch_seconds else 0.0


@dataclass(frozen=True)
class Goal:
    """One goal of the issue as data: the figure's BenchResult attribute, how it must compare
    with the threshold, and how to print both; adding a goal is one row in GOALS."""

    name: str
    attr: str
    comparison: str  # "<=" or ">="
    threshold: float
    unit: str
    digits: int = 2

    def met(self, value: float) -> bool:
        """A figure that could not be measured (NaN) misses its goal rather than passing it."""
        return not math.isnan(value) and _COMPARE[self.comparison](value, self.threshold)

    def show(self, value: float) -> str:
        """The figure in the goal's unit."""
        return "not measured" if math.isnan(value) else f"{value:.{self.digits}f}{self.unit}"

    def goal(self) -> str:
        """The goal as a reader writes it: ≤ 0.5 s."""
        return f"{'≤' if self.comparison == '<=' else '≥'} {self.threshold:g}{self.unit}"


_COMPARE: dict[str, Callable[[float, float], bool]] = {"<=": operator.le, ">=": operator.ge}

#: The issue's goals, per exercise.
GOALS: tuple[Goal, ...] = (
    Goal("`check` cold from the shell, correct submission", "cold_check", "<=", 0.5, " s"),
    Goal("one submission warm (mistaken: with diagnosis)", "grade_total", "<=", 0.5, " s", 3),
    Goal("batch throughput (cold workers included)", "per_second", ">=", 5.0, " /s", 1),
    Goal("grader time / bare render of the same frames", "ratio", "<=", 1.5, ""),
)
MET, MISSED = "✓", "✗ MISSED"
COLD_RUNS = 5  # at most, of `check` from the shell: a few seconds each on 2 cores
#: The correct submission of each exercise that `check` is timed on.
REFERENCE = {
    "normal-mapping": "normal_mapping_blinn.frag",
    "shadow-mapping": "shadow_mapping.frag",
}


def _median_timings(
    grader: Any, source: bytes, name: str, repeat: int, html: Path | None
) -> dict[str, float]:
    from grader.worker import grade_and_write

    runs = [
        grade_and_write(grader, source=source, submission=name, html=html).timings
        for _ in range(repeat)
    ]
    return {k: statistics.median(r.get(k, 0.0) for r in runs) for k in STAGES}


def _bare_render(grader: Any, source: str, repeat: int) -> float:
    """Render exactly the frames grade() renders for a failing submission (all variants and poses,
    and the diagnosis renders), with no analysis: the floor the grader's time is compared with."""
    from grader.references import render_set

    times = []
    diag = grader.diagnoser()
    for _ in range(repeat):
        start = time.perf_counter()
        prog = grader.renderer.program(source)
        render_set(grader.renderer, prog, grader.scene, grader.canonical)
        grader.renderer.release_program(prog)
        prog = diag.r.program(source)
        render_set(
            diag.r, prog, grader.scene, grader.canonical, variants=diag.variants, stress=False
        )
        diag.r.release_program(prog)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _check_command() -> list[str]:
    """The console script a student runs, next to this interpreter; `python -m grader` where the
    package is not installed with its script."""
    script = Path(sys.executable).with_name("shader-grader")
    return [str(script)] if script.exists() else [sys.executable, "-m", "grader"]


def cold_check(exercise: str, repeat: int) -> tuple[float, int, str | None]:
    """Median wall time of `shader-grader check REFERENCE --exercise EX`, each run a new process
    as from the shell (imports, GL context, cached references, report), as
    benchmarks/bench_check.py times it. The user's caches are used as they are; one first run,
    not counted, fills them where they are cold (what every later check finds). Returns the
    median, the runs counted, and why it failed (None when it did not)."""
    file = paths.REFERENCES / REFERENCE[exercise]
    cmd = [*_check_command(), "check", str(file), "--exercise", exercise]
    times = []
    for _ in range(repeat + 1):
        start = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=paths.CHECKOUT, check=False)
        times.append(time.perf_counter() - start)
        if proc.returncode != 0:
            tail = (proc.stderr.strip() or proc.stdout.strip()).splitlines()[-1:] or ["no output"]
            return math.nan, 0, f"`check {file.name}` exited {proc.returncode}: {tail[0]}"
    return statistics.median(times[1:]), repeat, None


def bench(*, exercise: str, n: int = 40, repeat: int = 7, jobs: int | None = None) -> BenchResult:
    """All figures of one exercise; the cold `check` runs come last, so that the batch's workers
    alone make the peak-memory figure of the children."""
    from grader.batch import run_batch
    from grader.engine import Grader
    from grader.settings import Settings

    cases = [
        c
        for c in load_corpus(paths.corpus_dir() / exercise, exercise)
        if c.status == "graded" and c.file.suffix == ".frag"
    ]
    good = next(c for c in cases if c.expect_pass)
    bad = next(c for c in cases if not c.expect_pass and "image_match" in c.fails)
    grader = Grader(Settings(exercise=exercise))
    grader.warm()
    stages = {}
    with tempfile.TemporaryDirectory() as tmp:
        for kind, case, html in (
            ("correct", good, None),
            ("mistaken", bad, None),
            ("mistaken+html", bad, Path(tmp) / "r.html"),
        ):
            stages[kind] = _median_timings(
                grader, case.file.read_bytes(), case.file.name, repeat, html
            )
        bare = _bare_render(grader, bad.file.read_text(), repeat)
        grader.close()
        folder = Path(tmp) / "submissions"
        for i in range(n):
            case = cases[i % len(cases)]
            d = folder / f"Student {i:03d}_{100000 + i}_assignsubmission_file"
            d.mkdir(parents=True)
            shutil.copy(case.file, d / case.file.name)
        start = time.perf_counter()
        run_batch(
            path=folder,
            out=Path(tmp) / "out",
            settings=Settings(exercise=exercise),
            jobs=jobs,
            progress=False,
        )
        batch_seconds = time.perf_counter() - start
    children_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    cold, runs, failure = cold_check(exercise, min(repeat, COLD_RUNS))
    return BenchResult(
        exercise=exercise,
        stages=stages,
        bare_render=bare,
        grade_total=stages["mistaken"]["total"],
        batch_n=n,
        batch_seconds=batch_seconds,
        peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        peak_rss_children_mb=children_mb,
        cold_check=cold,
        cold_runs=runs,
        notes=[failure] if failure else [],
    )


def goal_rows(r: BenchResult) -> list[tuple[str, str, str, str]]:
    """(figure, value, goal, met?) per goal, then the figures without a goal."""
    rows = []
    for g in GOALS:
        value = float(getattr(r, g.attr))
        name = g.name
        if g.attr == "cold_check" and r.cold_runs:
            name += f", median of {r.cold_runs}"
        elif g.attr == "per_second":
            name += f": {r.batch_n} in {r.batch_seconds:.1f} s"
        elif g.attr == "ratio":
            name += f": {r.grade_total:.3f} s / {r.bare_render:.3f} s"
        rows.append((name, g.show(value), g.goal(), MET if g.met(value) else MISSED))
    rows += [
        ("peak memory of this process so far", f"{r.peak_rss_mb:.0f} MB", "—", "—"),
        ("peak memory, largest worker", f"{r.peak_rss_children_mb:.0f} MB", "—", "—"),
    ]
    return rows


def _table(head: tuple[str, ...], rows: Sequence[tuple[str, ...]]) -> list[str]:
    """A pipe table padded to its widest cells: aligned in a terminal, still markdown when
    pasted into the docs."""
    widths = [max(len(c) for c in col) for col in zip(head, *rows, strict=True)]

    def line(cells: tuple[str, ...]) -> str:
        return "| " + " | ".join(f"{c:<{w}}" for c, w in zip(cells, widths, strict=True)) + " |"

    rule = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    return [line(head), rule, *(line(row) for row in rows)]


def format_result(r: BenchResult) -> str:
    """The stage timings, then every goal beside its figure, a miss marked ✗ MISSED."""
    lines = [f"== {r.exercise}", "one submission, warm (median seconds per stage):"]
    head = "  " + f"{'':15s}" + "".join(f"{s:>10s}" for s in STAGES)
    lines.append(head)
    for kind, st in r.stages.items():
        lines.append("  " + f"{kind:15s}" + "".join(f"{st[s]:10.3f}" for s in STAGES))
    lines.append("")
    lines += _table(("figure", "value", "goal", "met?"), goal_rows(r))
    lines += [f"note: {n}" for n in r.notes]
    return "\n".join(lines)
