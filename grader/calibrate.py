"""Error against run time: grade the corpus at several render sizes and pose sets.

For each setting: false passes, false fails, mistakes that fail the wrong check, the smallest
margin per check (grader.corpus.margins) and the time per submission split into compile,
render and analysis. Written as a markdown table, a CSV and a PNG plot.
"""

from __future__ import annotations

import csv
import io
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from grader import paths
from grader.corpus import Case, Margin, load_corpus, margins

DEFAULT_SIZES = (64, 96, 128, 192, 256)
DEFAULT_POSE_SETS = ("all", "half")


@dataclass
class Setting:
    exercise: str
    size: int
    pose_set: str
    cases: int = 0
    false_pass: list[str] = field(default_factory=list)
    false_fail: list[str] = field(default_factory=list)
    wrong_check: list[str] = field(default_factory=list)
    margins: list[Margin] = field(default_factory=list)
    compile_s: float = 0.0
    render_s: float = 0.0
    analysis_s: float = 0.0
    warm_s: float = 0.0

    @property
    def errors(self) -> int:
        return len(self.false_pass) + len(self.false_fail) + len(self.wrong_check)

    @property
    def per_submission(self) -> float:
        return self.compile_s + self.render_s + self.analysis_s

    @property
    def smallest_margin(self) -> tuple[str, float]:
        pairs = [
            (m.check, min(m.correct_margin, m.mistake_margin or float("inf"))) for m in self.margins
        ]
        return min(pairs, key=lambda p: p[1]) if pairs else ("-", float("inf"))


def _grade_setting(exercise: str, size: int, pose_set: str, cases: list[Case]) -> Setting:
    from grader.engine import Grader

    st = Setting(exercise, size, pose_set)
    start = time.perf_counter()
    grader = Grader(exercise=exercise, size=size, pose_set=pose_set)
    grader.warm()
    st.warm_s = time.perf_counter() - start
    reports: dict[Path, dict[str, Any]] = {}
    times: dict[str, list[float]] = {"compile": [], "render": [], "analysis": []}
    try:
        for case in cases:
            rep = grader.grade(source=case.file.read_bytes(), submission=case.file.name)
            reports[case.file] = rep
            t = rep.get("timings", {})
            times["compile"].append(t.get("compile", 0.0) + t.get("translate", 0.0))
            times["render"].append(t.get("render", 0.0))
            times["analysis"].append(t.get("analysis", 0.0) + t.get("diagnosis", 0.0))
            name = case.file.name
            if rep["status"] != case.status:
                (st.false_pass if rep["passed"] else st.false_fail).append(name)
            elif rep["passed"] and not case.expect_pass:
                st.false_pass.append(name)
            elif not rep["passed"] and case.expect_pass:
                st.false_fail.append(name)
            else:
                failed = {c["id"] for c in rep["checks"] if not c["passed"]}
                missing = set(case.fails) - failed
                if missing:
                    st.wrong_check.append(f"{name} ({', '.join(sorted(missing))} passed)")
    finally:
        grader.close()
    st.cases = len(cases)
    st.compile_s, st.render_s, st.analysis_s = (
        statistics.mean(times[k]) if times[k] else 0.0 for k in ("compile", "render", "analysis")
    )
    st.margins = margins(cases, reports)
    return st


def calibrate(
    *,
    exercises: tuple[str, ...] = paths.EXERCISES,
    sizes: tuple[int, ...] = DEFAULT_SIZES,
    pose_sets: tuple[str, ...] = DEFAULT_POSE_SETS,
    corpus: tuple[Path, ...] = (),
    progress: Any = None,
) -> list[Setting]:
    """Grade the corpus (timeouts left out: they cost seconds and test no threshold) per setting."""
    folders = corpus or (paths.ROOT / "tests" / "corpus",)
    results = []
    for ex in exercises:
        cases = [c for f in folders for c in load_corpus(f / ex, ex) if c.status != "timeout"]
        for size in sizes:
            for ps in pose_sets:
                st = _grade_setting(ex, size, ps, cases)
                if progress:
                    progress(st)
                results.append(st)
    return results


def to_csv(results: list[Setting]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(
        [
            "exercise",
            "size",
            "pose_set",
            "cases",
            "false_pass",
            "false_fail",
            "wrong_check",
            "smallest_margin_check",
            "smallest_margin",
            "compile_ms",
            "render_ms",
            "analysis_ms",
            "per_submission_ms",
            "warm_up_ms",
        ]
    )
    for s in results:
        cid, m = s.smallest_margin
        w.writerow(
            [
                s.exercise,
                s.size,
                s.pose_set,
                s.cases,
                len(s.false_pass),
                len(s.false_fail),
                len(s.wrong_check),
                cid,
                f"{m:.3f}",
                f"{s.compile_s * 1e3:.1f}",
                f"{s.render_s * 1e3:.1f}",
                f"{s.analysis_s * 1e3:.1f}",
                f"{s.per_submission * 1e3:.1f}",
                f"{s.warm_s * 1e3:.0f}",
            ]
        )
    return buf.getvalue()


def to_markdown(results: list[Setting], *, default_size: int, command: str) -> str:
    lines = [
        "# Calibration: error against run time",
        "",
        f"Reproduce: `{command}` (writes this file, `calibration.csv` and `calibration.png`).",
        "Each row grades the whole corpus (timeout cases left out) in one warm process on this",
        "machine; times are means per submission. Margin: how many times farther from its",
        "threshold than needed the closest shader of the corpus stays (correct shaders and",
        "must-fail mistakes alike; inf = exact measure). **Bold**: the default setting.",
        "",
        "| exercise | size | poses | cases | false pass | false fail | wrong check | smallest margin "
        "| compile ms | render ms | analysis ms | total ms |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in results:
        cid, m = s.smallest_margin
        row = (
            f"| {s.exercise} | {s.size} | {s.pose_set} | {s.cases} | {len(s.false_pass)} | "
            f"{len(s.false_fail)} | {len(s.wrong_check)} | {m:.2f} ({cid}) | "
            f"{s.compile_s * 1e3:.1f} | {s.render_s * 1e3:.1f} | {s.analysis_s * 1e3:.1f} | "
            f"{s.per_submission * 1e3:.1f} |"
        )
        if s.size == default_size and s.pose_set == "all":
            row = "| " + " | ".join(f"**{c.strip()}**" for c in row.strip("|").split("|")) + " |"
        lines.append(row)
    bad = [s for s in results if s.errors]
    if bad:
        lines += ["", "## Wrong verdicts", ""]
        for s in bad:
            lines.append(
                f"- {s.exercise} {s.size}/{s.pose_set}: "
                + "; ".join(s.false_pass + s.false_fail + s.wrong_check)
            )
    lines += [
        "",
        "## Smallest margin per check and setting",
        "",
        "min(correct, mistake) margin of each check; a check whose margin shrinks as the size",
        "drops is where resolution starts to matter.",
        "",
    ]
    for ex in dict.fromkeys(s.exercise for s in results):
        rows = [s for s in results if s.exercise == ex]
        ids = [m.check for m in rows[0].margins]
        lines.append(f"| {ex} | " + " | ".join(ids) + " |")
        lines.append("|---|" + "---|" * len(ids))
        for st in rows:
            cells = []
            for mg in st.margins:
                v = min(
                    mg.correct_margin,
                    mg.mistake_margin if mg.mistake_margin is not None else float("inf"),
                )
                cells.append("inf" if v == float("inf") else f"{v:.2f}")
            lines.append(f"| {st.size}/{st.pose_set} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["## Per-check margins at the default", ""]
    lines.append(
        "| exercise | check | threshold | worst correct | best mistake | margin correct | margin mistake |"
    )
    lines.append("|---|---|---|---|---|---|---|")
    for s in results:
        if s.size == default_size and s.pose_set == "all":
            for mg in s.margins:
                best = "-" if mg.best_mistake is None else f"{mg.best_mistake:.4g}"
                mm = "-" if mg.mistake_margin is None else f"{mg.mistake_margin:.2f}"
                lines.append(
                    f"| {s.exercise} | {mg.check} | {mg.threshold:g} | {mg.worst_correct:.4g} | "
                    f"{best} | {mg.correct_margin:.2f} | {mm} |"
                )
    return "\n".join(lines) + "\n"


def plot_png(results: list[Setting], *, default_size: int) -> bytes:
    """Errors (wrong verdicts) and smallest margin against time per submission, one point per
    setting; drawn with Pillow so the project needs no plotting library."""
    from PIL import Image, ImageDraw

    w, h, pad = 900, 520, 70
    img = Image.new("RGB", (w, h), "white")
    d = ImageDraw.Draw(img)
    xs = [s.per_submission * 1e3 for s in results] or [1.0]
    xmax = max(xs) * 1.1
    ymax = max([3.0] + [min(s.smallest_margin[1], 50.0) for s in results]) * 1.1
    d.rectangle([pad, 20, w - 20, h - pad], outline="black")
    d.text((w // 2 - 120, h - 30), "time per submission (ms, warm)", fill="black")
    d.text((pad + 6, 24), "smallest margin (x: wrong verdicts)", fill="black")

    def at(x: float, y: float) -> tuple[float, float]:
        return pad + x / xmax * (w - 20 - pad), h - pad - y / ymax * (h - pad - 20)

    for i in range(0, 6):
        tx = xmax * i / 5
        px, _ = at(tx, 0)
        d.line([px, h - pad, px, h - pad + 5], fill="black")
        d.text((px - 10, h - pad + 8), f"{tx:.0f}", fill="black")
        ty = ymax * i / 5
        _, py = at(0, ty)
        d.line([pad - 5, py, pad, py], fill="black")
        d.text((pad - 40, py - 6), f"{ty:.1f}", fill="black")
    _, y1 = at(0, 1.0)
    d.line([pad, y1, w - 20, y1], fill=(200, 60, 60))
    d.text((w - 200, y1 - 14), "margin 1 = on the threshold", fill=(200, 60, 60))
    colors = {"normal-mapping": (40, 90, 200), "shadow-mapping": (30, 150, 80)}
    for s in results:
        x, y = at(s.per_submission * 1e3, min(s.smallest_margin[1], 50.0))
        c = colors.get(s.exercise, (0, 0, 0))
        r = 5 if s.pose_set == "all" else 3
        if s.errors:
            d.line([x - 6, y - 6, x + 6, y + 6], fill=(200, 0, 0), width=2)
            d.line([x - 6, y + 6, x + 6, y - 6], fill=(200, 0, 0), width=2)
        d.ellipse([x - r, y - r, x + r, y + r], fill=c)
        if s.size == default_size and s.pose_set == "all":
            d.ellipse([x - 10, y - 10, x + 10, y + 10], outline="black", width=2)
        d.text((x + 7, y - 7), f"{s.size}{'' if s.pose_set == 'all' else '/half'}", fill=c)
    lx = w - 290  # legend in the top right corner, clear of the axis labels
    for i, (name, c) in enumerate(colors.items()):
        d.ellipse([lx, 30 + 16 * i, lx + 10, 40 + 16 * i], fill=c)
        d.text((lx + 16, 28 + 16 * i), name, fill="black")
    d.text((lx, 30 + 32), "ring: default; small dot: half the poses", fill="black")
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def write(results: list[Setting], out: Path, *, default_size: int, command: str) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    files = [out / "calibration.md", out / "calibration.csv", out / "calibration.png"]
    files[0].write_text(to_markdown(results, default_size=default_size, command=command))
    files[1].write_text(to_csv(results))
    files[2].write_bytes(plot_png(results, default_size=default_size))
    return files
