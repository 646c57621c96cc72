"""Benchmark figures (issue 5): per-stage time of one submission, batch throughput, peak
memory, and the ratio of the grader's wall time to the bare render time of the same frames."""

from __future__ import annotations

import resource
import shutil
import statistics
import tempfile
import time
from dataclasses import dataclass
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

    @property
    def ratio(self) -> float:
        return self.grade_total / self.bare_render if self.bare_render else float("inf")

    @property
    def per_second(self) -> float:
        return self.batch_n / self.batch_seconds if self.batch_seconds else 0.0


def _median_timings(
    grader: Any, source: bytes, name: str, repeat: int, html: Path | None
) -> dict[str, float]:
    runs = [
        grader.grade(source=source, submission=name, html=html)["timings"] for _ in range(repeat)
    ]
    return {k: statistics.median(r.get(k, 0.0) for r in runs) for k in STAGES}


def _bare_render(grader: Any, source: str, repeat: int) -> float:
    """Render exactly the frames grade() renders for a failing submission (all variants and poses,
    and the diagnosis renders), with no analysis: the floor the grader's time is compared with."""
    from grader.engine import DIAGNOSIS_VARIANTS

    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        prog = grader.renderer.program(source)
        grader._render_set(grader.renderer, prog)
        grader.renderer.release_program(prog)
        diag = grader._diag
        prog = diag.program(source)
        grader._render_set(diag, prog, variants=DIAGNOSIS_VARIANTS[grader.exercise], stress=False)
        diag.release_program(prog)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def bench(*, exercise: str, n: int = 40, repeat: int = 7, jobs: int | None = None) -> BenchResult:
    from grader.batch import run_batch
    from grader.engine import Grader

    cases = [
        c
        for c in load_corpus(paths.ROOT / "tests" / "corpus" / exercise, exercise)
        if c.status == "graded" and c.file.suffix == ".frag"
    ]
    good = next(c for c in cases if c.expect_pass)
    bad = next(c for c in cases if not c.expect_pass and "image_match" in c.fails)
    grader = Grader(exercise=exercise)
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
        run_batch(path=folder, exercise=exercise, out=Path(tmp) / "out", jobs=jobs, progress=False)
        batch_seconds = time.perf_counter() - start
    return BenchResult(
        exercise=exercise,
        stages=stages,
        bare_render=bare,
        grade_total=stages["mistaken"]["total"],
        batch_n=n,
        batch_seconds=batch_seconds,
        peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        peak_rss_children_mb=resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024,
    )


def format_result(r: BenchResult) -> str:
    lines = [f"== {r.exercise}", "one submission, warm (median seconds per stage):"]
    head = "  " + f"{'':15s}" + "".join(f"{s:>10s}" for s in STAGES)
    lines.append(head)
    for kind, st in r.stages.items():
        lines.append("  " + f"{kind:15s}" + "".join(f"{st[s]:10.3f}" for s in STAGES))
    lines += [
        f"  grader / bare render of the same frames: {r.grade_total:.3f} s / {r.bare_render:.3f} s"
        f" = {r.ratio:.2f} (goal <= 2)",
        f"  one submission warm in a worker: {r.grade_total:.3f} s (goal <= 0.5 s)",
        f"batch of {r.batch_n} (cold workers included): {r.batch_seconds:.1f} s = "
        f"{r.per_second:.1f} submissions/s (goal >= 5)",
        f"peak memory: this process {r.peak_rss_mb:.0f} MB, largest worker {r.peak_rss_children_mb:.0f} MB",
    ]
    return "\n".join(lines)
