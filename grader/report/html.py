"""The student's HTML report: one self-contained file (images embedded), formatted, not computed.

Reading order: the verdict and the score; what looks wrong (the known mistakes the renders
resemble) with the fix; the checks, failed ones marked, with their hints; then per pose the
reference, the student's render and the difference heat map. Compile errors show the line
number and the offending source line.

No external resources (no fonts, no scripts, no links off the page); it works on a phone,
in dark mode and on paper. The page is ``templates/report.html.j2`` (styles in
``report.css``), autoescaped: file names and compiler messages come from students.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from grader.fsutil import atomic_write
from grader.report.model import Report, as_report
from grader.report.templating import render

# Matches grader.images.heat(): black (same) -> red -> yellow -> white at full_scale.
HEAT_FULL_SCALE = 0.25


def render_html(
    report: Report | Mapping[str, Any],
    pictures: Sequence[Any] = (),
    explain: Mapping[str, Any] | None = None,
) -> str:
    """The page; ``pictures`` are ``grader.pictures.Picture``s or their ``as_dict()``s;
    ``explain``: a picture that explains what the lab asks about ({"title", "png", "caption"}:
    a shadow-mapping check's jagged edges, grader.explore)."""
    return render(
        "report.html.j2",
        report=as_report(report),
        pictures=list(pictures),
        explain=explain,
        heat_full_scale=HEAT_FULL_SCALE,
    )


def write(
    path: Path,
    report: Report | Mapping[str, Any],
    pictures: Sequence[Any] = (),
    explain: Mapping[str, Any] | None = None,
) -> None:
    """Write atomically, so a killed run never leaves half a report (nor a stray temp file)."""
    atomic_write(Path(path), render_html(report, pictures, explain))
