"""Error against run time: grade the corpus at several render sizes and pose sets.

For each setting: false passes, false fails, mistakes that fail the wrong check, the smallest
margin per check (grader.corpus.margins) and the time per submission split into compile,
render and analysis. Written as a markdown table, a CSV and a PNG plot; the plot alone needs
matplotlib (the `plot` extra), imported only when it is drawn.
"""

from __future__ import annotations

import csv
import io
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import pairwise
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
    from grader.settings import Settings

    st = Setting(exercise, size, pose_set)
    start = time.perf_counter()
    grader = Grader(Settings(exercise=exercise, size=size, pose_set=pose_set))
    grader.warm()
    st.warm_s = time.perf_counter() - start
    reports: dict[Path, dict[str, Any]] = {}
    times: dict[str, list[float]] = {"compile": [], "render": [], "analysis": []}
    try:
        for case in cases:
            graded = grader.grade(source=case.file.read_bytes(), submission=case.file.name)
            rep = graded.report.to_json()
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
    """Grade the corpus per setting. Left out: timeouts (they cost seconds and test no
    threshold) and cases with a ``known:`` disagreement (tracked by the corpus test; their
    verdict is wrong at every setting, so they would only hide what a setting changes)."""
    folders = corpus or (paths.corpus_dir(),)
    results = []
    for ex in exercises:
        cases = [
            c
            for f in folders
            for c in load_corpus(f / ex, ex)
            if c.status != "timeout" and not c.known
        ]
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


#: calibration.png's size in pixels (width, height): fixed, so the picture in the docs keeps its
#: layout from one run to the next.
PLOT_PX = (1280, 680)
_DPI = 100
#: What installs the plot's one dependency; the message for a missing matplotlib names it.
PLOT_EXTRA = "pip install 'shader-grader[plot]'"
_CAP = 50.0  # margins beyond this (inf: an exact measure) sit on the top edge, marked "≥"
# pose set -> legend label, marker, colour; colour-blind-safe blue and orange
_POSE_STYLE = {"all": ("all poses", "o", "#1f5fbf"), "half": ("half the poses", "s", "#e07b00")}
_WRONG = "#c00000"
# label offsets (points) tried in turn around each marker: close ones first, then farther out
_OFFSETS = [
    (7, 4),
    (7, -4),
    (-7, 4),
    (-7, -4),
    (0, 9),
    (0, -9),
    (14, 13),
    (14, -13),
    (-14, 13),
    (-14, -13),
    (0, 22),
    (0, -22),
    (26, 0),
    (-26, 0),
]


class PlotUnavailable(ImportError):
    """matplotlib is missing: calibrate still writes its tables and says what to install."""


def _overlap(a: Any, b: Any) -> float:
    """Area shared by two display-space boxes (0 when apart)."""
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return w * h if w > 0 and h > 0 else 0.0


def _place_labels(
    ax: Any, renderer: Any, items: list[tuple[float, float, str, str, bool]], taken: list[Any]
) -> None:
    """Put each label at the first spot around its point that stays in the axes and clear of
    every marker and label already placed: sizes of one exercise often lie a few ms apart, and
    fixed offsets (the old Pillow plot) wrote labels over each other. ``below`` flips the order
    of the tries, so where two pose sets share a line, one labels above it and the other below."""
    frame = ax.get_window_extent(renderer)
    for x, y, text, color, below in items:
        best: tuple[float, Any] | None = None
        side = 1 if below else -1  # the preferred side's sign of -dy
        tries = sorted(_OFFSETS, key=lambda o: 2 if o[1] == 0 else int(o[1] * side > 0))
        for dx, dy in tries:
            far = abs(dx) > 10 or abs(dy) > 10
            ann = ax.annotate(
                text,
                (x, y),
                xytext=(dx, dy),
                textcoords="offset points",
                ha="left" if dx > 0 else "right" if dx < 0 else "center",
                va="bottom" if dy > 0 else "top" if dy < 0 else "center",
                color=color,
                fontsize=9,
                arrowprops={"arrowstyle": "-", "color": color, "lw": 0.6} if far else None,
            )
            ann.set_in_layout(False)
            bb = ann.get_window_extent(renderer)
            outside = bb.x0 < frame.x0 or bb.x1 > frame.x1 or bb.y0 < frame.y0 or bb.y1 > frame.y1
            score = (1e9 if outside else 0.0) + sum(_overlap(bb, t) for t in taken)
            if best is None or score < best[0]:
                if best is not None:
                    best[1].remove()
                best = (score, ann)
            else:
                ann.remove()
            if score == 0.0:
                break
        if best is not None:
            taken.append(best[1].get_window_extent(renderer).expanded(1.04, 1.08))


def plot_png(results: list[Setting], *, default_size: int) -> bytes:
    """One panel per exercise: the smallest threshold margin of the corpus against the warm time
    per submission, one point per render size (labelled) and pose set, wrong verdicts crossed
    out, the default ringed. matplotlib is imported here only, so grading never loads it; the
    Agg canvas is used directly, without pyplot's global state or a display."""
    try:
        import matplotlib
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.lines import Line2D
        from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    except ImportError as exc:
        raise PlotUnavailable(f"the calibration plot needs matplotlib: {PLOT_EXTRA}") from exc

    exercises = list(dict.fromkeys(s.exercise for s in results)) or ["no settings"]
    finite = [s.smallest_margin[1] for s in results if s.smallest_margin[1] <= _CAP]
    ymax = max([1.5, *finite]) * 1.18
    top = ymax * 0.95  # where margins beyond the cap are drawn
    styles = {  # one style per pose set for every panel, so the legend holds for both
        ps: _POSE_STYLE.get(ps, (ps, "D", f"C{i + 2}"))
        for i, ps in enumerate(dict.fromkeys(s.pose_set for s in results))
    }
    with matplotlib.rc_context():
        matplotlib.rcdefaults()  # the docs' picture must not depend on a user's matplotlibrc
        fig = Figure(figsize=(PLOT_PX[0] / _DPI, PLOT_PX[1] / _DPI), dpi=_DPI)
        fig.set_layout_engine("constrained")
        canvas = FigureCanvasAgg(fig)
        axes = fig.subplots(1, len(exercises), sharey=True, squeeze=False)[0]
        labels: dict[Any, list[tuple[float, float, str, str, bool]]] = {}
        markers: dict[Any, list[tuple[float, float, float]]] = {}  # x, y, radius in points
        lines: dict[Any, list[list[tuple[float, float]]]] = {}  # polylines, data space
        for ax, ex in zip(axes, exercises, strict=True):
            rows = [s for s in results if s.exercise == ex]
            labels[ax], markers[ax], lines[ax] = [], [], []
            ax.axhspan(0, 1, color=_WRONG, alpha=0.06, lw=0)
            ax.axhline(1, color=_WRONG, ls="--", lw=1)
            for k, ps in enumerate(dict.fromkeys(s.pose_set for s in rows)):
                _name, mk, color = styles[ps]
                pts = sorted((s for s in rows if s.pose_set == ps), key=lambda s: s.size)
                xs = [s.per_submission * 1e3 for s in pts]
                ys = [min(s.smallest_margin[1], top) for s in pts]
                ax.plot(xs, ys, color=color, lw=1, alpha=0.5, zorder=2)
                lines[ax].append(list(zip(xs, ys, strict=True)))
                for s, x, y in zip(pts, xs, ys, strict=True):
                    beyond = s.smallest_margin[1] > _CAP
                    ax.plot(x, y, mk if not beyond else "^", color=color, ms=7, zorder=3)
                    markers[ax].append((x, y, 4.5))
                    text = f"{s.size} px" + (" (≥ cap)" if beyond else "")
                    if s.errors:
                        ax.plot(x, y, "x", color=_WRONG, ms=13, mew=2.2, zorder=4)
                        markers[ax].append((x, y, 7.0))
                        text += f": {s.errors} wrong"
                    if s.size == default_size and s.pose_set == "all":
                        ax.plot(x, y, "o", mfc="none", mec="black", ms=17, mew=1.6, zorder=4)
                        markers[ax].append((x, y, 9.5))
                    labels[ax].append((x, y, text, _WRONG if s.errors else color, k % 2 == 1))
            n_cases = max((s.cases for s in rows), default=0)
            ax.set_title(f"{ex} ({n_cases} corpus shaders)" if rows else ex, fontsize=11)
            ax.set_xlabel("time per submission, warm (ms; log scale)")
            if rows:
                xs_all = [s.per_submission * 1e3 for s in rows]
                lo, hi = max(min(xs_all), 1e-3), max(max(xs_all), 1e-3)
                ax.set_xscale("log")
                ax.set_xlim(lo / 1.35, hi * 1.35)
                ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 1.5, 2.0, 3.0, 5.0, 7.0)))
                ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))
                ax.xaxis.set_minor_formatter(NullFormatter())
            ax.grid(True, which="major", alpha=0.25)
        axes[0].set_ylim(0, ymax)
        axes[0].set_ylabel(
            "smallest margin over all checks\n(× the distance from the threshold needed)"
        )
        handles = [
            Line2D([], [], color=c, marker=m, lw=1, label=n) for n, m, c in styles.values()
        ] + [
            Line2D([], [], ls="none", marker="x", color=_WRONG, ms=10, mew=2, label="wrong verdicts"),
            Line2D(
                [], [], ls="none", marker="o", mfc="none", mec="black", ms=13, mew=1.6,
                label=f"default ({default_size} px, all poses)",
            ),
            Line2D([], [], color=_WRONG, ls="--", lw=1, label="margin 1: on the threshold"),
        ]  # fmt: skip
        fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), frameon=False)
        fig.suptitle(
            "Calibration: error against run time — smallest threshold margin of the test corpus "
            "against the warm grading time,\none point per render size and pose set",
            fontsize=12,
        )
        canvas.draw()  # lay out once, then freeze it so label boxes are measured in place
        fig.set_layout_engine("none")
        renderer = canvas.get_renderer()
        px = _DPI / 72
        for ax in axes:
            taken = []
            for x, y, r in markers[ax]:
                cx, cy = ax.transData.transform((x, y))
                taken.append(_box(cx - r * px, cy - r * px, cx + r * px, cy + r * px))
            for line in lines[ax]:
                taken += _line_boxes(ax.transData.transform(line))
            frame = ax.get_window_extent(renderer)
            _, y1 = ax.transData.transform((1.0, 1.0))  # the threshold line
            taken.append(_box(frame.x0, y1 - 1.5, frame.x1, y1 + 1.5))
            _place_labels(ax, renderer, labels[ax], taken)
        buf = io.BytesIO()
        canvas.print_png(buf)
    return buf.getvalue()


def _line_boxes(pts: Any, step: float = 3.0) -> list[Any]:
    """Small boxes along a polyline in display space, so labels also keep off the lines (a label
    lying on another series' line reads as belonging to it)."""
    boxes = []
    for (x0, y0), (x1, y1) in pairwise(pts):
        n = max(1, int(((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5 / step))
        for i in range(n + 1):
            x, y = x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n
            boxes.append(_box(x - 1.5, y - 1.5, x + 1.5, y + 1.5))
    return boxes


def _box(x0: float, y0: float, x1: float, y1: float) -> Any:
    """A display-space box like the ones matplotlib measures text with."""
    from matplotlib.transforms import Bbox

    return Bbox.from_extents(x0, y0, x1, y1)


def write(
    results: list[Setting],
    out: Path,
    *,
    default_size: int,
    command: str,
    note: Callable[[str], None] | None = None,
) -> list[Path]:
    """Write the tables and, where matplotlib is installed, the plot; return the files written.

    Without matplotlib the plot is skipped with one line through ``note`` (default: stderr, the
    way the CLI prints its warnings): the tables are what the calibration is for, and grading
    must not need the plotting extra.
    """
    out.mkdir(parents=True, exist_ok=True)
    md, table, png = out / "calibration.md", out / "calibration.csv", out / "calibration.png"
    md.write_text(to_markdown(results, default_size=default_size, command=command))
    table.write_text(to_csv(results))
    try:
        data = plot_png(results, default_size=default_size)
    except PlotUnavailable as exc:
        stale = " (the one there is now out of date)" if png.exists() else ""
        msg = f"warning: {png} not drawn{stale}: {exc}"
        if note is None:
            print(msg, file=sys.stderr)
        else:
            note(msg)
        return [md, table]
    png.write_bytes(data)
    return [md, table, png]
