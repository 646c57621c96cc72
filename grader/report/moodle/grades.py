"""``grades.csv``: a fresh grading worksheet in Moodle's own format, for a batch without an
exported one.

``Last modified (grade)`` is each report's grading time, so Moodle refuses to overwrite a grade
that was changed on the site after that report was made (its own staleness rule, see
``worksheet`` and docs/moodle.md). Moodle finds these columns by their headers in the importing
user's language and strips the identifier's "Participant " by its length in that language: this
file imports on an English Moodle only; elsewhere fill the exported worksheet (``--worksheet``).
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
from collections.abc import Iterable, Mapping
from decimal import Decimal
from typing import Any

from grader.report.model import Report, as_report
from grader.report.moodle.feedback import feedback_comment

#: The columns Moodle's importer needs (the first three) and the two it fills, English site.
ENGLISH_HEADERS = (
    "Identifier",
    "Full name",
    "Grade",
    "Maximum Grade",
    "Last modified (grade)",
    "Feedback comments",
)


def participant_identifier(participant: str | None) -> str:
    """The worksheet's ``Identifier`` value for a participant id (English site)."""
    return f"Participant {participant}" if participant else ""


def scaled_grade(
    report: Report | Mapping[str, Any], grade_max: float, decimals: int = 2
) -> Decimal:
    """Kept for callers of the old name: the grade is ``Report.grade``'s."""
    return as_report(report).grade(grade_max, decimals)


def format_grade(value: Decimal, decimals: int, decsep: str = ".") -> str:
    """A grade written as the worksheet writes its numbers (decimals, decimal separator)."""
    text = f"{value:.{decimals}f}"
    return text.replace(".", decsep) if decsep != "." else text


def grades_csv(
    reports: Iterable[Report | Mapping[str, Any]],
    *,
    when: _dt.datetime | None = None,
    max_grade: float | None = None,
) -> str:
    """A worksheet in Moodle's format (English headers) for the given reports; a grader error
    gets an empty grade and comment (Moodle skips the row).

    ``max_grade``: the assignment's maximum grade; Moodle skips a grade above it as out of
    range, so without it the grades are out of the rubric's total (100). ``Last modified
    (grade)`` is each report's own grading time (its ``batch.graded_at``; ``when`` for a report
    without one), so a rerun that regrades nothing does not restamp the rows: a grade changed
    in Moodle since then stays newer than its row, and the import leaves it alone."""
    when = when or _dt.datetime.now(_dt.timezone.utc).astimezone()
    default_stamp = when.replace(microsecond=0).isoformat()
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(ENGLISH_HEADERS)
    for r in map(as_report, reports):
        out_of = max_grade or r.max_score or 100.0
        stamp = str((r.batch or {}).get("graded_at") or default_stamp)
        w.writerow(
            [
                participant_identifier(r.student.participant if r.student else None),
                r.student.name if r.student else "",
                format_grade(r.grade(out_of), 2) if r.gradable else "",
                f"{out_of:.2f}",
                stamp,
                feedback_comment(r) if r.gradable else "",
            ]
        )
    return buf.getvalue()
