"""Moodle's offline grading worksheet and feedback-files zip, from report dicts (no grading).

What Moodle does with them (``mod/assign/feedback/offline``, ``mod/assign/feedback/file``):

- The worksheet is the CSV "Download grading worksheet" exports. On upload Moodle finds its
  columns by their *localized* header names (``Identifier``, ``Grade``, ``Last modified (grade)``
  and one column per feedback text field, e.g. ``Feedback comments``) and refuses a file without
  the first three. ``Identifier`` holds ``Participant 123456``: the text before the number is
  stripped. The grade is parsed with the site's decimal separator. A row is skipped when the grade
  is unchanged, empty, negative, above the maximum, or *stale*: modified in Moodle more than 60 s
  after the worksheet's ``Last modified (grade)``. So :func:`fill_worksheet` changes only the
  ``Grade`` and ``Feedback comments`` cells and keeps every other byte (header, dates, order,
  quoting, line ends, BOM), writing grades scaled to each row's ``Maximum Grade`` with its decimal
  separator and number of decimals.
- "Upload multiple feedback files in a zip" matches each file by the first path part of the form
  ``fullname_participant_plugintype_pluginname[_]`` (split on ``_``): the download's own folder
  names. :func:`feedback_zip` puts one HTML file per student in that folder.
"""

from __future__ import annotations

import csv
import datetime as _dt
import html
import io
import re
import unicodedata
import zipfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from decimal import ROUND_DOWN, ROUND_HALF_UP, Decimal
from typing import Any

#: Moodle's column headers in the languages seen (recordid, fullname, grade, maxgrade,
#: lastmodifiedgrade, the comments plugin's name). Others are recognised by structure.
KNOWN_HEADERS: dict[str, frozenset[str]] = {
    "identifier": frozenset(
        {
            "Identifier",
            "Identificador",
            "Identificativo",
            "ID",
            "Número de identificação",
            "Identifikator",
        }
    ),
    "fullname": frozenset(
        {
            "Full name",
            "Vollständiger Name",
            "Nom complet",
            "Nombre completo",
            "Nome completo",
            "Ime i prezime",
            "Volledige naam",
        }
    ),
    "grade": frozenset(
        {
            "Grade",
            "Bewertung",
            "Note",
            "Calificación",
            "Valutazione",
            "Nota",
            "Ocjena",
            "Cijfer",
            "Betyg",
            "Оценка",
            "評点",
        }
    ),
    "maxgrade": frozenset(
        {
            "Maximum Grade",
            "Maximum grade",
            "Note maximale",
            "Calificación máxima",
            "Maximalt betyg",
            "最高成绩",
            "Nota máxima",
            "Maksimalna ocjena",
            "Höchstbewertung",
            "Bestwertung",
        }
    ),
    "lastmodified": frozenset(
        {
            "Last modified (grade)",
            "Zuletzt geändert (Bewertung)",
            "Laatst gewijzigd (beoordeling)",
            "Última modificación (calificación)",
            "Dernière modification (note)",
            "Последнее изменение (оценка)",
            "最終更新日時 (評定)",
        }
    ),
    "feedback": frozenset(
        {
            "Feedback comments",
            "Feedback als Kommentar",
            "Commentaires de feedback",
            "Comentarios de retroalimentación",
            "Komentari povratne informacije",
        }
    ),
}
ENGLISH_HEADERS = (
    "Identifier",
    "Full name",
    "Grade",
    "Maximum Grade",
    "Last modified (grade)",
    "Feedback comments",
)
FEEDBACK_FILE = "feedback.html"

_ID_VALUE = re.compile(r"^\s*(\D*?)\s*(\d+)\s*$")
_NUMBER = re.compile(r"^\s*(\d+)(?:([.,])(\d*))?\s*$")


def participant_identifier(participant: str | None) -> str:
    """The worksheet's ``Identifier`` value for a participant id (English site)."""
    return f"Participant {participant}" if participant else ""


def _status_word(report: Mapping[str, Any]) -> str:
    status = report.get("status")
    if status == "graded":
        return "passed" if report.get("passed") else "not passed"
    return {
        "compile_error": "does not compile",
        "timeout": "timed out",
        "invalid_input": "no usable shader",
        "internal_error": "grader error",
    }.get(str(status), str(status))


def _num(x: Any) -> str:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return "?"
    return f"{v:g}"


def report_message(report: Mapping[str, Any]) -> str:
    """The report's one-line reason when it was not graded (or "")."""
    for key in ("message", "error", "reason"):
        if isinstance(report.get(key), str) and report[key]:
            return str(report[key])
    for check in report.get("checks") or []:
        if isinstance(check, Mapping) and not check.get("passed") and check.get("message"):
            return str(check["message"])
    return ""


def feedback_comment(report: Mapping[str, Any]) -> str:
    """The ``Feedback comments`` text (HTML, one line) for one report."""
    score, max_score = report.get("score", 0), report.get("max_score", 0)
    head = (
        f"<p><strong>Shader grader: {_num(score)} / {_num(max_score)} "
        f"({html.escape(_status_word(report))})</strong></p>"
    )
    parts = [head]
    if report.get("status") != "graded":
        msg = report_message(report)
        if msg:
            parts.append(f"<p>{html.escape(msg)}</p>")
    items = []
    for check in report.get("checks") or []:
        if not isinstance(check, Mapping):
            continue
        mark = "✔" if check.get("passed") else "✘"
        text = (
            f"{mark} {html.escape(str(check.get('id', '?')))}: "
            f"{_num(check.get('score'))}/{_num(check.get('max_score'))}"
        )
        if not check.get("passed"):
            if check.get("message"):
                text += f" — {html.escape(str(check['message']))}"
            if check.get("hint"):
                text += f" <em>({html.escape(str(check['hint']))})</em>"
        items.append(f"<li>{text}</li>")
    if items and report.get("status") == "graded":
        parts.append("<ul>" + "".join(items) + "</ul>")
    return "".join(parts).replace("\n", " ")


def feedback_html(report: Mapping[str, Any]) -> str:
    """A small self-contained HTML page for one report (the feedback file, or a fallback)."""
    student = report.get("student") or {}
    name = str(student.get("name") or report.get("submission") or "")
    title = f"{report.get('exercise', '')} — {name}"
    rows = []
    for check in report.get("checks") or []:
        if not isinstance(check, Mapping):
            continue
        ok = bool(check.get("passed"))
        rows.append(
            "<tr class='{}'><td>{}</td><td>{}</td><td>{} / {}</td><td>{}</td><td>{}</td></tr>".format(
                "ok" if ok else "bad",
                "✔" if ok else "✘",
                html.escape(str(check.get("id", ""))),
                _num(check.get("score")),
                _num(check.get("max_score")),
                html.escape(str(check.get("message") or "")),
                html.escape(str(check.get("hint") or "")),
            )
        )
    msg = report_message(report) if report.get("status") != "graded" else ""
    return (
        "<!DOCTYPE html>\n<html lang='hr'><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title><style>"
        "body{font-family:system-ui,sans-serif;max-width:60em;margin:2em auto;padding:0 1em}"
        "table{border-collapse:collapse;width:100%}td,th{border:1px solid #ccc;padding:.3em .5em;"
        "vertical-align:top}tr.ok td:first-child{color:#070}tr.bad td:first-child{color:#b00}"
        "</style></head><body>"
        f"<h1>{html.escape(title)}</h1>"
        f"<p><strong>{_num(report.get('score'))} / {_num(report.get('max_score'))}</strong> — "
        f"{html.escape(_status_word(report))}</p>"
        + (f"<p>{html.escape(msg)}</p>" if msg else "")
        + (f"<p>File: <code>{html.escape(str(report.get('submission', '')))}</code></p>")
        + (
            "<table><tr><th></th><th>check</th><th>score</th><th>message</th><th>hint</th></tr>"
            + "".join(rows)
            + "</table>"
            if rows
            else ""
        )
        + "</body></html>\n"
    )


def scaled_grade(report: Mapping[str, Any], grade_max: float, decimals: int = 2) -> Decimal:
    """The report's score scaled to ``grade_max``, rounded half up, within [0, grade_max]."""
    try:
        score = float(report.get("score") or 0.0)
        max_score = float(report.get("max_score") or 0.0)
    except (TypeError, ValueError):
        score, max_score = 0.0, 0.0
    frac = score / max_score if max_score > 0 else 0.0
    frac = min(1.0, max(0.0, frac))
    q = Decimal(1).scaleb(-decimals)
    top = Decimal(repr(float(grade_max)))
    value = (Decimal(repr(frac)) * top).quantize(q, rounding=ROUND_HALF_UP)
    if value > top:  # Moodle skips a grade above the maximum
        value = top.quantize(q, rounding=ROUND_DOWN)
    return max(Decimal(0).quantize(q), value)


def format_grade(value: Decimal, decimals: int, decsep: str = ".") -> str:
    text = f"{value:.{decimals}f}"
    return text.replace(".", decsep) if decsep != "." else text


def _gradable(report: Mapping[str, Any]) -> bool:
    """An internal error is our fault, not the student's: no grade is written for it."""
    return report.get("status") != "internal_error"


def grades_csv(reports: Iterable[Mapping[str, Any]], *, when: _dt.datetime | None = None) -> str:
    """A worksheet in Moodle's format (English headers) for the given reports.

    ``Last modified (grade)`` is the grading time, so Moodle refuses to overwrite a grade that
    was changed on the site after the batch ran (its own staleness rule).
    """
    when = when or _dt.datetime.now(_dt.timezone.utc).astimezone()
    stamp = when.replace(microsecond=0).isoformat()
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(ENGLISH_HEADERS)
    for r in reports:
        student = r.get("student") or {}
        max_score = float(r.get("max_score") or 100)
        grade = format_grade(scaled_grade(r, max_score), 2) if _gradable(r) else ""
        w.writerow(
            [
                participant_identifier(student.get("participant")),
                student.get("name") or "",
                grade,
                f"{max_score:.2f}",
                stamp,
                feedback_comment(r) if _gradable(r) else "",
            ]
        )
    return buf.getvalue()


# -- filling an exported worksheet ---------------------------------------------------------


@dataclass
class _Field:
    value: str
    start: int
    end: int
    quoted: bool


def _parse_csv(text: str, delim: str) -> list[list[_Field]]:
    """RFC 4180 records with each field's span in ``text`` (lenient, like PHP's fgetcsv)."""
    records: list[list[_Field]] = []
    n = len(text)
    i = 1 if text.startswith("\ufeff") else 0  # the BOM stays in the text, outside any field
    while i < n:
        fields: list[_Field] = []
        while True:
            start = i
            if i < n and text[i] == '"':
                j = i + 1
                buf = []
                while j < n:
                    c = text[j]
                    if c == '"':
                        if j + 1 < n and text[j + 1] == '"':
                            buf.append('"')
                            j += 2
                            continue
                        j += 1
                        break
                    buf.append(c)
                    j += 1
                while j < n and text[j] not in (delim, "\r", "\n"):
                    buf.append(text[j])
                    j += 1
                fields.append(_Field("".join(buf), start, j, True))
            else:
                j = i
                while j < n and text[j] not in (delim, "\r", "\n"):
                    j += 1
                fields.append(_Field(text[i:j], start, j, False))
            i = j
            if i < n and text[i] == delim:
                i += 1
                continue
            if i < n and text[i] == "\r":
                i += 1
            if i < n and text[i] == "\n":
                i += 1
            break
        records.append(fields)
    return records


def _quote(value: str, delim: str, force: bool) -> str:
    if force or any(c in value for c in (delim, '"', "\n", "\r")) or value != value.strip():
        return '"' + value.replace('"', '""') + '"'
    return value


def _decode(data: bytes) -> tuple[str, str]:
    for enc in ("utf-8", "cp1250"):
        try:
            return data.decode(enc), enc
        except UnicodeDecodeError:
            continue
    return data.decode("latin-1"), "latin-1"


def _delimiter(text: str) -> str:
    first = text.split("\n", 1)[0]
    counts = {d: first.count(d) for d in (",", ";", "\t")}
    return max(counts, key=lambda d: counts[d]) if any(counts.values()) else ","


@dataclass
class FillResult:
    """The filled worksheet (bytes, same encoding) and what happened to each row."""

    data: bytes
    columns: dict[str, str]
    filled: list[str] = field(default_factory=list)
    #: Rows (Identifier values) with no report in this batch: left untouched.
    no_report: list[str] = field(default_factory=list)
    #: Reports (participant ids) with no row in the worksheet.
    not_in_worksheet: list[str] = field(default_factory=list)
    #: Rows left untouched on purpose (internal error, scale grading), with why.
    skipped: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


class WorksheetError(ValueError):
    """The file is not a grading worksheet we can fill (the message says what is missing)."""


def _find_columns(
    header: Sequence[str], rows: Sequence[Sequence[str]], override: Mapping[str, str] | None
) -> tuple[dict[str, int], list[str]]:
    cols: dict[str, int] = {}
    warnings: list[str] = []
    clean = [unicodedata.normalize("NFC", h.lstrip("\ufeff").strip()) for h in header]
    for role, name in (override or {}).items():
        if name not in clean:
            raise WorksheetError(f"the worksheet has no column {name!r} (given for {role})")
        cols[role] = clean.index(name)
    for role, names in KNOWN_HEADERS.items():
        if role not in cols:
            for i, h in enumerate(clean):
                if h in names and i not in cols.values():
                    cols[role] = i
                    break

    def values(i: int) -> list[str]:
        return [r[i] for r in rows if i < len(r) and r[i].strip()]

    if "identifier" not in cols:
        for i in range(len(clean)):
            vals = values(i)
            ms = [_ID_VALUE.match(v) for v in vals]
            if (
                vals
                and all(ms)
                and len({m.group(1) for m in ms if m}) == 1
                and ms[0]
                and ms[0].group(1)
            ):
                cols["identifier"] = i
                warnings.append(f"Identifier column recognised by its values: {clean[i]!r}")
                break
    if "maxgrade" not in cols:
        constant = []  # columns holding one number in every row
        for i in range(1, len(clean)):
            nums = {v.strip() for v in values(i)}
            if i != cols.get("identifier") and len(nums) == 1 and _NUMBER.match(next(iter(nums))):
                constant.append(i)
        if constant:
            i = constant[0]
            if i + 1 in constant and cols.get("grade") != i + 1:
                i += 1  # every grade equal to the maximum: Grade, then Maximum Grade
            cols["maxgrade"] = i
            warnings.append(f"Maximum Grade column recognised by its values: {clean[i]!r}")
    if "grade" not in cols and "maxgrade" in cols and cols["maxgrade"] > 0:
        cols["grade"] = cols["maxgrade"] - 1  # Moodle writes Grade right before Maximum Grade
        warnings.append(
            f"Grade column taken as the one before Maximum Grade: {clean[cols['grade']]!r}"
        )
    if "feedback" not in cols and "lastmodified" in cols and cols["lastmodified"] + 1 < len(clean):
        cols["feedback"] = cols["lastmodified"] + 1  # feedback fields follow it
        warnings.append(
            f"Feedback column taken as the one after Last modified (grade): "
            f"{clean[cols['feedback']]!r}"
        )
    missing = [r for r in ("identifier", "grade") if r not in cols]
    if missing:
        raise WorksheetError(
            "not a Moodle grading worksheet: no "
            + " and no ".join(missing)
            + f" column found among {clean!r}"
        )
    if "feedback" not in cols:
        warnings.append(
            "the worksheet has no Feedback comments column (comments feedback "
            "disabled in the assignment?): only grades are filled"
        )
    return cols, warnings


def fill_worksheet(
    worksheet: bytes,
    reports: Iterable[Mapping[str, Any]],
    *,
    columns: Mapping[str, str] | None = None,
) -> FillResult:
    """Fill Grade and Feedback comments of an exported worksheet; keep everything else.

    ``reports`` are matched to rows by participant id (the number in ``Identifier``).
    ``columns`` may name columns explicitly (roles: identifier, grade, maxgrade, feedback).
    """
    text, encoding = _decode(worksheet)
    delim = _delimiter(text)
    records = _parse_csv(text, delim)
    if not records:
        raise WorksheetError("the worksheet is empty")
    header = [f.value for f in records[0]]
    body = [r for r in records[1:] if not (len(r) == 1 and not r[0].value.strip())]
    cols, warnings = _find_columns(header, [[f.value for f in r] for r in body], columns)
    names = {role: header[i].lstrip("\ufeff") for role, i in cols.items()}
    result = FillResult(b"", names, warnings=warnings)

    by_participant: dict[str, Mapping[str, Any]] = {}
    for r in reports:
        pid = (r.get("student") or {}).get("participant")
        if pid:
            by_participant[str(int(pid)) if str(pid).isdigit() else str(pid)] = r
    seen: set[str] = set()
    edits: list[tuple[int, int, str]] = []
    for rec in body:
        idx = cols["identifier"]
        if idx >= len(rec):
            continue
        m = _ID_VALUE.match(rec[idx].value)
        if not m:
            continue
        pid = str(int(m.group(2)))
        report = by_participant.get(pid)
        if report is None:
            result.no_report.append(rec[idx].value)
            continue
        seen.add(pid)
        if not _gradable(report):
            result.skipped.append(f"{rec[idx].value}: grader error, row left unchanged")
            continue
        gi = cols["grade"]
        if gi >= len(rec):
            result.skipped.append(f"{rec[idx].value}: the row has no Grade cell")
            continue
        grade_text: str | None = None
        mi = cols.get("maxgrade")
        mx = _NUMBER.match(rec[mi].value) if mi is not None and mi < len(rec) else None
        if mx:
            decimals = len(mx.group(3) or "")
            decsep = mx.group(2) or "."
            grade_max = float(f"{mx.group(1)}.{mx.group(3) or 0}")
            gm = _NUMBER.match(rec[gi].value)
            if decimals == 0 and gm and gm.group(3):
                decimals = len(gm.group(3))
            grade_text = format_grade(scaled_grade(report, grade_max, decimals), decimals, decsep)
        elif mi is None:
            mscore = float(report.get("max_score") or 100)
            grade_text = format_grade(scaled_grade(report, mscore, 2), 2)
            result.warnings.append(f"{rec[idx].value}: no Maximum Grade; grade out of {mscore:g}")
        else:
            result.skipped.append(
                f"{rec[idx].value}: Maximum Grade {rec[mi].value!r} is not a "
                "number (a scale?): grade left unchanged"
            )
        if grade_text is not None:
            f = rec[gi]
            edits.append((f.start, f.end, _quote(grade_text, delim, f.quoted)))
        fi = cols.get("feedback")
        if fi is not None and fi < len(rec):
            f = rec[fi]
            edits.append((f.start, f.end, _quote(feedback_comment(report), delim, f.quoted)))
        result.filled.append(rec[idx].value)
    for pid in by_participant:
        if pid not in seen:
            result.not_in_worksheet.append(pid)
    out = text
    for start, end, new in sorted(edits, reverse=True):
        out = out[:start] + new + out[end:]
    result.data = out.encode(encoding, errors="xmlcharrefreplace")
    return result


# -- feedback files zip ----------------------------------------------------------------------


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
    reports: Iterable[Mapping[str, Any]], html_of: Mapping[str, bytes] | None = None
) -> list[tuple[str, bytes]]:
    """``(folder/feedback.html, content)`` for each report with a participant id.

    ``html_of`` maps a report's ``batch.key`` to its HTML report (else :func:`feedback_html`).
    """
    out = []
    for r in reports:
        student = r.get("student") or {}
        pid = student.get("participant")
        if not pid:
            continue
        batch = r.get("batch") or {}
        folder = feedback_folder(str(student.get("name") or ""), str(pid), batch.get("folder"))
        key = batch.get("key")
        data = (html_of or {}).get(str(key)) if key else None
        out.append((f"{folder}/{FEEDBACK_FILE}", data or feedback_html(r).encode("utf-8")))
    return out


def write_grades_csv(
    reports: Iterable[Mapping[str, Any]], path: Any, *, worksheet: bytes | None = None
) -> FillResult | None:
    """Write ``grades.csv``: the filled ``worksheet`` when given (its result returned), else a
    fresh worksheet in Moodle's format. (Not atomic; the batch writes through its own.)"""
    from pathlib import Path

    out = Path(path)
    if worksheet is not None:
        res = fill_worksheet(worksheet, reports)
        out.write_bytes(res.data)
        return res
    out.write_text(grades_csv(reports), encoding="utf-8")
    return None


def write_feedback_zip(
    reports: Iterable[Mapping[str, Any]], path: Any, html_of: Mapping[str, bytes] | None = None
) -> None:
    """Write Moodle's "multiple feedback files in a zip" for the reports to ``path``."""
    from pathlib import Path

    Path(path).write_bytes(feedback_zip(feedback_entries(reports, html_of)))
