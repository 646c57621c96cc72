"""The cohort's files, written from the reports by the report writers (SPEC §5).

``results.json`` holds each report's JSON exactly as in ``reports/``; the other files are the
writers' (:mod:`grader.report`): Moodle's worksheet and feedback zip, Gradescope, JUnit, the
summary. Every file is written atomically: a reader never sees half of one.
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from grader.batch.cache import Stored
from grader.batch.similarity import Cluster
from grader.errors import GraderError
from grader.fsutil import atomic_write, name_sort_key
from grader.report.model import SCHEMA_VERSION


def to_json_text(obj: Any) -> str:
    return json.dumps(obj, ensure_ascii=False, indent=2, allow_nan=False) + "\n"


def _key(s: Stored) -> str:
    return str(s.batch.get("key", ""))


def write_outputs(
    out: Path,
    *,
    exercise: str,
    reports: Sequence[Stored],
    clusters: Sequence[Cluster],
    worksheet: Path | None,
    layout: str,
    warnings: Sequence[str],
    overwrite: bool = False,
    max_grade: float | None = None,
    columns: Mapping[str, str] | None = None,
) -> tuple[dict[str, Path], list[str]]:
    """Write every cohort file; returns their paths and the worksheet's warnings.
    ``overwrite``: replace grades and comments already entered in the worksheet; ``max_grade``:
    the assignment's maximum for grades.csv; ``columns``: worksheet columns by header."""
    from grader.report import gradescope, junit, moodle, summary

    paths: dict[str, Path] = {"reports": out / "reports", "html": out / "html"}
    reports = sorted(reports, key=lambda s: name_sort_key(_key(s)))
    rs = [s.report for s in reports]
    paths["results"] = out / "results.json"
    results = {
        "schema_version": SCHEMA_VERSION,
        "exercise": exercise,
        "submissions": [s.data for s in reports],
    }
    atomic_write(paths["results"], to_json_text(results))

    paths["grades"] = out / "grades.csv"
    ws_warnings: list[str] = []
    kept: list[str] = []
    if worksheet is not None:
        try:
            filled = moodle.fill_worksheet(
                Path(worksheet).read_bytes(),
                rs,
                overwrite=overwrite,
                columns=columns,
                max_grade=max_grade,
            )
        except moodle.WorksheetError as exc:
            raise GraderError(f"{worksheet}: {exc}") from exc
        atomic_write(paths["grades"], filled.data)
        kept = filled.kept
        ws_warnings = [
            *filled.warnings,
            *filled.skipped,
            *filled.kept,
            *(
                f"participant {p} has a report but no row in the worksheet"
                for p in filled.not_in_worksheet
            ),
        ]
    else:
        atomic_write(paths["grades"], moodle.grades_csv(rs, max_grade=max_grade))

    html_of: dict[str, bytes] = {}
    for s in reports:
        with contextlib.suppress(OSError):
            html_of[_key(s)] = (out / "html" / f"{_key(s)}.html").read_bytes()
    paths["feedback"] = out / "feedback.zip"
    atomic_write(paths["feedback"], moodle.feedback_zip(moodle.feedback_entries(rs, html_of)))

    paths["gradescope"] = out / "gradescope"
    for s in reports:
        gs = gradescope.to_gradescope(s.report)
        atomic_write(paths["gradescope"] / f"{_key(s)}.json", to_json_text(gs))
    paths["junit"] = out / "junit.xml"
    atomic_write(paths["junit"], junit.to_junit(rs, name=f"shader-grader {exercise}"))
    cl = [c.to_dict() for c in clusters]
    paths["summary_md"] = out / "summary.md"
    atomic_write(paths["summary_md"], summary.summary_markdown(rs, clusters=cl, kept=kept))
    paths["summary_html"] = out / "summary.html"
    atomic_write(paths["summary_html"], summary.summary_html(rs, clusters=cl, kept=kept))
    paths["batch"] = out / "batch.json"
    about = {
        "exercise": exercise,
        "layout": layout,
        "submissions": len(reports),
        "warnings": list(warnings),
        "worksheet_warnings": ws_warnings,
        "clusters": cl,
    }
    atomic_write(paths["batch"], to_json_text(about))
    return paths, ws_warnings
