"""Moodle's side of a batch, from reports (no grading): the grading worksheet (filling an
exported one, ``worksheet``; writing a fresh one, ``grades``) and what the student reads
(``feedback``: the comment, the fallback page, the feedback files zip).

The batch runner imports these names from here.
"""

from grader.report.moodle.feedback import (
    FEEDBACK_FILE,
    feedback_comment,
    feedback_entries,
    feedback_folder,
    feedback_html,
    feedback_zip,
)
from grader.report.moodle.grades import (
    ENGLISH_HEADERS,
    format_grade,
    grades_csv,
    participant_identifier,
    scaled_grade,
)
from grader.report.moodle.worksheet import (
    FillResult,
    WorksheetError,
    fill_worksheet,
)

__all__ = [
    "ENGLISH_HEADERS",
    "FEEDBACK_FILE",
    "FillResult",
    "WorksheetError",
    "feedback_comment",
    "feedback_entries",
    "feedback_folder",
    "feedback_html",
    "feedback_zip",
    "fill_worksheet",
    "format_grade",
    "grades_csv",
    "participant_identifier",
    "scaled_grade",
]
