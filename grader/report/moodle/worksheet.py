"""Filling Moodle's exported offline grading worksheet; every other byte is kept.

What Moodle does with it (``mod/assign/feedback/offline``): the worksheet is the CSV "Download
grading worksheet" exports. On upload Moodle finds its columns by their *localized* header
names (``Identifier``, ``Grade``, ``Last modified (grade)`` and one column per feedback text
field, e.g. ``Feedback comments``) and refuses a file without the first three. ``Identifier``
holds ``Participant 123456``: the text before the number is stripped. The grade is parsed with
the site's decimal separator. A row is skipped when the grade is unchanged, empty, negative,
above the maximum, or *stale*: modified in Moodle more than 60 s after the worksheet's ``Last
modified (grade)``. So :func:`fill_worksheet` changes only the ``Grade`` and ``Feedback
comments`` cells and keeps every other byte (header, dates, order, quoting, line ends, BOM),
writing grades scaled to each row's ``Maximum Grade`` with its decimal separator and number of
decimals.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from grader.report.model import Report, as_report
from grader.report.moodle.feedback import feedback_comment
from grader.report.moodle.grades import format_grade

#: The English headers, for messages and for a worksheet without rows; columns are found by
#: Moodle's fixed order and their contents, whatever the language (see docs/moodle.md).
ENGLISH = {
    "identifier": "Identifier",
    "grade": "Grade",
    "maxgrade": "Maximum Grade",
    "lastmodified": "Last modified (grade)",
    "feedback": "Feedback comments",
}
ROLES = tuple(ENGLISH)

_ID_VALUE = re.compile(r"^\s*(\D*?)\s*(\d+)\s*$")
_NUMBER = re.compile(r"^\s*(\d+)(?:([.,])(\d*))?\s*$")
#: userdate() in any language: a four-digit year and an hour:minute ("-" when there is none).
_YEAR = re.compile(r"\d{4}")
_TIME = re.compile(r"\d{1,2}[:.]\d{2}")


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
    #: Rows whose grade or comment a person had entered: kept unless ``overwrite``.
    kept: list[str] = field(default_factory=list)
    #: Rows left empty for a person to grade (no shader in the upload), with why.
    needs_person: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


class WorksheetError(ValueError):
    """The file is not a grading worksheet we can fill (the message says what is missing)."""


def _is_date(value: str) -> bool:
    v = value.strip()
    return v == "-" or bool(_YEAR.search(v) and _TIME.search(v))


def _find_columns(
    header: Sequence[str], rows: Sequence[Sequence[str]], override: Mapping[str, str] | None
) -> tuple[dict[str, int], list[str]]:
    """Columns by Moodle's fixed order and their contents, not by header names (which are in
    the exporting user's language). mod/assign/gradingtable.php writes, in download mode:
    Identifier first, ..., Grade, Maximum Grade (a scale instead, for scale grading), ...,
    Last modified (grade), then the feedback text fields. ``override`` names columns by
    header for a sheet that is unusual."""
    cols: dict[str, int] = {}
    warnings: list[str] = []
    clean = [unicodedata.normalize("NFC", h.lstrip("\ufeff").strip()) for h in header]
    for role, name in (override or {}).items():
        if role not in ROLES:
            raise WorksheetError(f"unknown column role {role!r}; choose one of: {', '.join(ROLES)}")
        if name not in clean:
            raise WorksheetError(
                f"the worksheet has no column {name!r} (given for {role}); its columns: {clean!r}"
            )
        cols[role] = clean.index(name)

    def values(i: int) -> list[str]:
        return [r[i].strip() for r in rows if i < len(r) and r[i].strip()]

    if not rows:  # nothing to read the columns from: only the English headers can tell
        for role, name in ENGLISH.items():
            if role not in cols and name in clean:
                cols[role] = clean.index(name)
    if "identifier" not in cols:
        for i in range(len(clean)):
            ms = [_ID_VALUE.match(v) for v in values(i)]
            prefixes = {m.group(1) for m in ms if m}
            if ms and all(ms) and len(prefixes) == 1 and next(iter(prefixes)):
                cols["identifier"] = i
                break
    start = cols.get("identifier", -1) + 1
    if "maxgrade" not in cols:
        # the assignment's maximum (col_grademax): a number in every row, the same in most
        # (an identity field such as the ID number differs from row to row)
        def is_maximum(i: int) -> bool:
            vals = values(i)
            if len(vals) != len(rows) or not all(_NUMBER.match(v) for v in vals):
                return False
            return max(vals.count(v) for v in set(vals)) * 2 >= len(vals)

        constant = [i for i in range(start, len(clean)) if i not in cols.values() and is_maximum(i)]
        if constant:
            i = constant[0]
            if i + 1 in constant and cols.get("grade") != i + 1:
                i += 1  # every grade equal to the maximum: Grade, then Maximum Grade
            cols["maxgrade"] = i
    if "grade" not in cols and cols.get("maxgrade", 0) > 0:
        cols["grade"] = cols["maxgrade"] - 1  # Moodle writes Grade right before Maximum Grade
    if "grade" in cols:
        bad = [v for v in values(cols["grade"]) if v not in EMPTY_CELLS and not _NUMBER.match(v)]
        if bad:
            raise WorksheetError(
                f"column {clean[cols['grade']]!r} holds {bad[0]!r}, not a grade: the assignment "
                "grades with a scale, or the sheet is not Moodle's (name the columns with "
                "--column grade=NAME)"
            )
    if "lastmodified" not in cols:
        after = cols.get("maxgrade", cols.get("grade", start - 1)) + 1
        dates = [i for i in range(after, len(clean)) if values(i) and all(map(_is_date, values(i)))]
        if dates:
            cols["lastmodified"] = dates[-1]  # Last modified (grade): the last date column
    if "feedback" not in cols and "lastmodified" in cols and cols["lastmodified"] + 1 < len(clean):
        cols["feedback"] = cols["lastmodified"] + 1  # the feedback text fields follow it
    missing = [r for r in ("identifier", "grade") if r not in cols]
    if missing:
        raise WorksheetError(
            "not a Moodle grading worksheet: no "
            + " and no ".join(ENGLISH[r] for r in missing)
            + f" column found among {clean!r} (name them with --column grade=NAME)"
        )
    if "feedback" not in cols:
        warnings.append(
            "the worksheet has no Feedback comments column (comments feedback "
            "disabled in the assignment?): only grades are filled"
        )
    found = ", ".join(
        f"{ENGLISH[r]} = {clean[i]!r}" for r, i in sorted(cols.items(), key=lambda x: x[1])
    )
    if any(clean[i] != ENGLISH[r] for r, i in cols.items()):
        warnings.append(f"worksheet columns found by Moodle's order and their contents: {found}")
    return cols, warnings


#: What an exported worksheet holds in a cell nobody has filled in.
EMPTY_CELLS = ("", "-")


def fill_worksheet(
    worksheet: bytes,
    reports: Iterable[Report | Mapping[str, Any]],
    *,
    columns: Mapping[str, str] | None = None,
    overwrite: bool = False,
    max_grade: float | None = None,
) -> FillResult:
    """Fill Grade and Feedback comments of an exported worksheet; keep everything else.

    ``reports`` are matched to rows by participant id (the number in ``Identifier``).
    ``columns`` may name columns explicitly (roles: identifier, grade, maxgrade, lastmodified,
    feedback). ``max_grade`` is the maximum for a sheet without a Maximum Grade column.
    A row whose grade or comment is already filled in (a TA's hand-entered 9.00) is kept as
    it is, and listed in ``kept``, unless ``overwrite``: importing the sheet would replace it.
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

    by_participant: dict[str, Report] = {}
    for r in map(as_report, reports):
        pid = r.student.participant if r.student else None
        if pid:
            by_participant[str(int(pid)) if pid.isdigit() else pid] = r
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
        if report.needs_person:
            result.needs_person.append(f"{rec[idx].value}: {report.needs_person}")
            continue
        if not report.gradable:
            result.skipped.append(f"{rec[idx].value}: grader error, row left unchanged")
            continue
        gi = cols["grade"]
        if gi >= len(rec):
            result.skipped.append(f"{rec[idx].value}: the row has no Grade cell")
            continue
        fi = cols.get("feedback")
        entered = [
            what
            for what, i in (("grade", gi), ("comment", fi))
            if i is not None and i < len(rec) and rec[i].value.strip() not in EMPTY_CELLS
        ]
        if entered and not overwrite:
            result.kept.append(
                f"{rec[idx].value}: {' and '.join(entered)} already entered "
                f"({rec[gi].value.strip() or 'no grade'}), row kept (--overwrite replaces it)"
            )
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
            grade_text = format_grade(report.grade(grade_max, decimals), decimals, decsep)
        elif mi is None:
            mscore = max_grade or report.max_score or 100.0
            grade_text = format_grade(report.grade(mscore, 2), 2)
            result.warnings.append(f"{rec[idx].value}: no Maximum Grade; grade out of {mscore:g}")
        else:
            result.skipped.append(
                f"{rec[idx].value}: Maximum Grade {rec[mi].value!r} is not a "
                "number (a scale?): grade left unchanged"
            )
        if grade_text is not None:
            f = rec[gi]
            edits.append((f.start, f.end, _quote(grade_text, delim, f.quoted)))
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
