"""What a student reads in Moodle: the ``Feedback comments`` text and the feedback files zip.

"Upload multiple feedback files in a zip" (``mod/assign/feedback/file``) matches each file by
the first path part of the form ``fullname_participant_plugintype_pluginname[_]`` (split on
``_``): the download's own folder names. :func:`feedback_zip` puts one HTML file per student in
that folder: the student's HTML report, or :func:`feedback_html` where there is none.
"""

from __future__ import annotations

import datetime as _dt
import html
import io
import zipfile
from collections.abc import Iterable, Mapping
from typing import Any

from grader.report.model import CheckResult, Report, as_report
from grader.report.templating import render
from grader.report.wording import hint_off_command_line, not_measured, number

FEEDBACK_FILE = "feedback.html"

_MARKS = {"passed": "✔", "failed": "✘", "not_measured": "–", "not_graded": "–"}


def _comment_item(check: CheckResult) -> str:
    text = f"{_MARKS[check.state]} {html.escape(check.id)}: {number(check.score)}/{number(check.max_score)}"
    if check.state == "not_measured":
        text += f" — {html.escape(not_measured(check))}"
    elif check.state == "failed" and check.message:
        text += f" — {html.escape(check.message)}"
    hint = hint_off_command_line(check.hint) if check.state != "passed" else ""
    if hint:
        text += f" <em>({html.escape(hint)})</em>"
    return f"<li>{text}</li>"


def feedback_comment(report: Report | Mapping[str, Any]) -> str:
    """The ``Feedback comments`` text (HTML on one line: a worksheet cell) for one report."""
    r = as_report(report)
    parts = [
        f"<p><strong>Shader grader: {number(r.score)} / {number(r.max_score)} "
        f"({html.escape(r.status_word)})</strong></p>"
    ]
    pick = str((r.batch or {}).get("pick") or "")
    if pick and (r.batch or {}).get("file"):  # which file was graded, and what was done to it
        parts.append(f"<p>{html.escape(pick[0].upper() + pick[1:])}.</p>")
    if not r.graded and r.reason:
        parts.append(f"<p>{html.escape(r.reason)}</p>")
    if r.graded and r.checks:
        parts.append("<ul>" + "".join(_comment_item(c) for c in r.checks) + "</ul>")
    return "".join(parts).replace("\n", " ")


def feedback_html(report: Report | Mapping[str, Any]) -> str:
    """A small self-contained page for one report: the feedback file when there is no HTML
    report (the submission never rendered, or the report was lost)."""
    return render("feedback.html.j2", report=as_report(report))


def feedback_folder(name: str, participant: str, folder: str | None = None) -> str:
    """The folder Moodle's feedback-zip import maps to ``participant``: the download's own."""
    if folder:
        info = folder.split("_", 4)
        if len(info) >= 4 and info[1] == participant and info[2].startswith("assign"):
            return folder
    clean = name.replace("_", " ").replace("/", " ").strip() or "Participant"
    return f"{clean}_{participant}_assignsubmission_file"


def feedback_zip(files: Iterable[tuple[str, bytes]], *, when: _dt.datetime | None = None) -> bytes:
    """A zip of ``(archive path, content)`` pairs, UTF-8 names."""
    when = when or _dt.datetime.now()
    stamp = (max(1980, when.year), when.month, when.day, when.hour, when.minute, when.second)
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for path, data in files:
            info = zipfile.ZipInfo(path, date_time=stamp)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, data)
    return buf.getvalue()


def feedback_entries(
    reports: Iterable[Report | Mapping[str, Any]], html_of: Mapping[str, bytes] | None = None
) -> list[tuple[str, bytes]]:
    """``(folder/feedback.html, content)`` for each report with a participant id.

    ``html_of`` maps a report's ``batch.key`` to its HTML report (else :func:`feedback_html`).
    """
    out = []
    for r in map(as_report, reports):
        if r.student is None or not r.student.participant:
            continue
        batch = r.batch or {}
        folder = feedback_folder(r.student.name, r.student.participant, batch.get("folder"))
        key = batch.get("key")
        data = (html_of or {}).get(str(key)) if key else None
        out.append((f"{folder}/{FEEDBACK_FILE}", data or feedback_html(r).encode("utf-8")))
    return out
