"""Moodle's offline grading worksheet: fill an exported one, keep every other byte.

The worksheets here are built as Moodle's "Download grading worksheet" writes them
(``mod/assign/gradingtable.php`` in download mode: Identifier = ``hiddenuser`` + the participant
id, Full name, identity fields, Status, Grade, Maximum Grade, Grade can be changed, Last
modified (submission), submission text fields, Last modified (grade), feedback text fields).
"""

from __future__ import annotations

import csv
import io
from decimal import Decimal
from typing import Any, Literal

import pytest
from conftest import assert_valid_report

from grader.report.model import Report
from grader.report.moodle import (
    WorksheetError,
    feedback_comment,
    fill_worksheet,
    grades_csv,
    scaled_grade,
)

#: csv's quoting constants, as its type stubs spell them.
Quoting = Literal[0, 1, 2, 3]

EN = [
    "Identifier",
    "Full name",
    "Email address",
    "Status",
    "Grade",
    "Maximum Grade",
    "Grade can be changed",
    "Last modified (submission)",
    "Online text",
    "Last modified (grade)",
    "Feedback comments",
]
DE = [
    "ID",
    "Vollständiger Name",
    "E-Mail-Adresse",
    "Status",
    "Bewertung",
    "Bestwertung",
    "Bewertung kann geändert werden",
    "Zuletzt geändert (Abgabe)",
    "Zuletzt geändert (Bewertung)",
    "Feedback als Kommentar",
]
#: A language none of our header tables knows: found by the columns' values and order.
XX = [
    "Oznaka",
    "Puno ime",
    "Stanje",
    "Bodovi",
    "Najviše bodova",
    "Može se mijenjati",
    "Zadnja izmjena (predaja)",
    "Zadnja izmjena (bodovi)",
    "Komentari",
]


def _report(pid: str | None, name: str, score: float, status: str = "graded") -> dict[str, Any]:
    report = {
        "schema_version": 1,
        "exercise": "normal-mapping",
        "submission": f"{name}.frag",
        "status": status,
        "passed": score >= 50,
        "score": score,
        "max_score": 100,
        "checks": [
            {
                "id": "compiles",
                "passed": True,
                "score": 10,
                "max_score": 10,
                "message": "ok",
                "hint": "",
            },
            {
                "id": "specular",
                "passed": False,
                "score": 0,
                "max_score": 15,
                "message": 'no highlight, "peak" 0.02 < 0.5',
                "hint": "add kSpecular",
            },
        ],
        "student": {"name": name, "participant": pid},
    }
    assert_valid_report(report)
    return report


REPORTS = [
    _report("123456", "Ana Kovačević", 62.5),
    _report("123457", "Ivan Đurić", 66.65),
    _report("123458", "Šime Žić", 100),
    _report("123459", "Crash Ćorić", 0, "internal_error"),
    _report("999999", "Not Inworksheet", 50),
    _report(None, "Outside Moodle", 70),
]


def _en_rows(maxgrade: str = "10.00", prefix: str = "Participant ") -> list[list[str]]:
    return [
        [
            f"{prefix}123456",
            "Ana Kovačević",
            "ana@fer.hr",
            "Submitted for grading",
            "",
            maxgrade,
            "Yes",
            "Monday, 2 December 2024, 10:15 AM",
            "",
            "-",
            "",
        ],
        [
            f"{prefix}123457",
            "Ivan Đurić",
            "ivan@fer.hr",
            "Submitted for grading",
            "3.00",
            maxgrade,
            "Yes",
            "Tuesday, 3 December 2024, 9:01 PM",
            "<p>x</p>",
            "Wednesday, 4 December 2024, 8:00 AM",
            '<p>old, "quoted" comment</p>',
        ],
        [
            f"{prefix}123458",
            "Šime Žić",
            "sime@fer.hr",
            "No submission",
            "",
            maxgrade,
            "Yes",
            "-",
            "",
            "-",
            "",
        ],
        [
            f"{prefix}123459",
            "Crash Ćorić",
            "c@fer.hr",
            "Submitted for grading",
            "",
            maxgrade,
            "Yes",
            "Monday, 2 December 2024, 10:15 AM",
            "",
            "-",
            "",
        ],
        [
            f"{prefix}123460",
            "Nema Izvještaja",
            "n@fer.hr",
            "No submission",
            "",
            maxgrade,
            "Yes",
            "-",
            "",
            "-",
            "",
        ],
    ]


def _write(
    header: list[str],
    rows: list[list[str]],
    *,
    quoting: Quoting,
    newline: str,
    bom: bool = False,
    delimiter: str = ",",
) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, quoting=quoting, lineterminator=newline, delimiter=delimiter)
    w.writerow(header)
    w.writerows(rows)
    return (("\ufeff" if bom else "") + buf.getvalue()).encode("utf-8")


def _expected(
    rows: list[list[str]], gi: int, fi: int | None, grades: dict[str, str]
) -> list[list[str]]:
    by_pid = {r["student"]["participant"]: r for r in REPORTS}
    out = []
    for row in rows:
        row = list(row)
        pid = row[0].split()[-1]
        if pid in grades:
            row[gi] = grades[pid]
            if fi is not None:
                row[fi] = feedback_comment(by_pid[pid])
        out.append(row)
    return out


GRADES_10 = {"123456": "6.25", "123457": "6.67", "123458": "10.00"}


@pytest.mark.parametrize(
    ("quoting", "newline", "bom"),
    [
        (csv.QUOTE_MINIMAL, "\n", False),  # as Moodle's CSV writer does
        (csv.QUOTE_ALL, "\r\n", True),  # as a spreadsheet saves it
    ],
)
def test_english_worksheet_round_trip_is_byte_exact(
    quoting: Quoting, newline: str, bom: bool
) -> None:
    rows = _en_rows()
    original = _write(EN, rows, quoting=quoting, newline=newline, bom=bom)
    res = fill_worksheet(original, REPORTS, overwrite=True)
    want = _write(EN, _expected(rows, 4, 10, GRADES_10), quoting=quoting, newline=newline, bom=bom)
    assert res.data == want, res.data.decode()[:600]
    assert res.columns["grade"] == "Grade" and res.columns["feedback"] == "Feedback comments"
    assert res.filled == ["Participant 123456", "Participant 123457", "Participant 123458"]
    assert res.no_report == ["Participant 123460"], res.no_report
    assert res.not_in_worksheet == ["999999"], res.not_in_worksheet
    assert any("123459" in s and "grader error" in s for s in res.skipped), res.skipped
    assert res.warnings == [], res.warnings


def test_grades_scale_to_each_rows_maximum() -> None:
    rows = _en_rows(maxgrade="20.00")
    rows[2][5] = "7"  # a row whose maximum has no decimals
    res = fill_worksheet(
        _write(EN, rows, quoting=csv.QUOTE_MINIMAL, newline="\n"), REPORTS, overwrite=True
    )
    got = {r[0]: r[4] for r in csv.reader(io.StringIO(res.data.decode()))}
    assert got["Participant 123456"] == "12.50", got  # 62.5 % of 20
    assert got["Participant 123457"] == "13.33", got  # 66.65 % of 20 = 13.33
    assert got["Participant 123458"] == "7", got  # 100 % of 7, as Moodle wrote it
    assert got["Participant 123460"] == "", got


@pytest.mark.parametrize(
    ("score", "grade_max", "decimals", "want"),
    [
        (66.65, 10, 2, "6.67"),
        (62.5, 10, 0, "6"),
        (62.5, 10, 1, "6.3"),
        (100, 10, 2, "10.00"),
        (0, 10, 2, "0.00"),
        (120, 10, 2, "10.00"),
        (-5, 10, 2, "0.00"),
        (33.335, 1, 2, "0.33"),
    ],
)
def test_grade_rounds_half_up_within_range(
    score: float, grade_max: float, decimals: int, want: str
) -> None:
    # The score is set on the model, not in JSON: -5 is no valid report, but grade() must
    # still clamp whatever a buggy rubric adds up.
    report = Report.from_json(_report("1", "X", 50)).replace(score=float(score))
    got = report.grade(grade_max, decimals)
    assert got == Decimal(want), (score, grade_max, decimals, got)
    assert scaled_grade(report, grade_max, decimals) == got  # the old name, same grade


def test_localized_german_worksheet() -> None:
    rows = [
        [r[0].replace("Participant ", "Teilnehmer/in "), *r[1:8], *r[9:]]
        for r in _en_rows(maxgrade="10,00")
    ]
    original = _write(DE, rows, quoting=csv.QUOTE_MINIMAL, newline="\n")
    res = fill_worksheet(original, REPORTS, overwrite=True)
    grades = {k: v.replace(".", ",") for k, v in GRADES_10.items()}
    want = _write(DE, _expected(rows, 4, 9, grades), quoting=csv.QUOTE_MINIMAL, newline="\n")
    assert res.data == want, res.data.decode()[:500]
    assert res.columns == {
        "identifier": "ID",
        "grade": "Bewertung",
        "maxgrade": "Bestwertung",
        "lastmodified": "Zuletzt geändert (Bewertung)",
        "feedback": "Feedback als Kommentar",
    }, res.columns


def test_unknown_language_is_recognised_by_structure() -> None:
    """A header in a language we have no table for: Moodle's fixed column order and the cells
    (``<word> <number>`` identifiers, the maximum in every row, dates) find every column."""
    rows = [
        [
            r[0].replace("Participant ", "Sudionik "),
            r[1],
            r[3],
            r[4],
            "10,00",
            "Da",
            r[7],
            r[9],
            r[10],
        ]
        for r in _en_rows()
    ]
    original = _write(XX, rows, quoting=csv.QUOTE_MINIMAL, newline="\n", delimiter=";")
    res = fill_worksheet(original, REPORTS, overwrite=True)
    grades = {k: v.replace(".", ",") for k, v in GRADES_10.items()}
    want = _write(
        XX, _expected(rows, 3, 8, grades), quoting=csv.QUOTE_MINIMAL, newline="\n", delimiter=";"
    )
    assert res.data == want, res.data.decode()[:500]
    assert (res.columns["identifier"], res.columns["grade"], res.columns["maxgrade"]) == (
        "Oznaka",
        "Bodovi",
        "Najviše bodova",
    ), res.columns
    assert res.columns["feedback"] == "Komentari", res.columns  # after Last modified (grade)
    assert any("found by Moodle's order" in w for w in res.warnings), res.warnings
    # Naming a column overrides the order: here the grades go into the comments' column.
    res = fill_worksheet(original, REPORTS, columns={"feedback": "Stanje"}, overwrite=True)
    assert res.columns["feedback"] == "Stanje", res.columns


def test_cp1250_worksheet_keeps_its_encoding() -> None:
    rows = _en_rows()
    text = _write(EN, rows, quoting=csv.QUOTE_MINIMAL, newline="\r\n").decode("utf-8")
    original = text.encode("cp1250")
    res = fill_worksheet(original, REPORTS, overwrite=True)
    out = res.data.decode("cp1250")
    assert out.splitlines()[0] == text.splitlines()[0]
    assert "Ana Kovačević" in out and "6.25" in out


def test_not_a_worksheet() -> None:
    with pytest.raises(WorksheetError, match="no Identifier"):
        fill_worksheet(b"a,b,c\n1,2,3\n", REPORTS)
    with pytest.raises(WorksheetError, match="empty"):
        fill_worksheet(b"", REPORTS)


def test_our_grades_csv_is_a_worksheet_moodle_accepts() -> None:
    text = grades_csv(REPORTS)
    rows = list(csv.DictReader(io.StringIO(text)))
    # The three columns Moodle's importer requires, and the two it fills, as the header line.
    header = "Identifier,Full name,Grade,Maximum Grade,Last modified (grade),Feedback comments"
    assert text.splitlines()[0] == header, text.splitlines()[0]
    got = {r["Full name"]: (r["Identifier"], r["Grade"], r["Maximum Grade"]) for r in rows}
    assert got["Ana Kovačević"] == ("Participant 123456", "62.50", "100.00"), got
    assert got["Crash Ćorić"] == ("Participant 123459", "", "100.00"), got  # grader error
    assert got["Outside Moodle"] == ("", "70.00", "100.00"), got
    assert all(r["Last modified (grade)"] for r in rows)
    # Filling our own file again changes nothing.
    assert fill_worksheet(text.encode(), REPORTS).data == text.encode()


def test_feedback_comment_has_the_numbers_and_escapes() -> None:
    text = feedback_comment(REPORTS[0])
    assert "62.5 / 100" in text and "specular: 0/15" in text, text
    assert "&quot;peak&quot; 0.02 &lt; 0.5" in text, text
    assert "\n" not in text


def test_grades_and_comments_a_person_entered_are_kept() -> None:
    """Issue 11 item 2: a hand-entered 9.00 with a comment became the grader's 0.00."""
    rows = _en_rows()
    rows[0][4], rows[0][10] = "9.00", "Checked by hand: the shadows are fine, see the video."
    original = _write(EN, rows, quoting=csv.QUOTE_MINIMAL, newline="\n")
    res = fill_worksheet(original, REPORTS)
    got = {r[0]: (r[4], r[10]) for r in csv.reader(io.StringIO(res.data.decode()))}
    assert got["Participant 123456"] == (rows[0][4], rows[0][10]), got["Participant 123456"]
    assert got["Participant 123457"][0] == "3.00", "a grade entered earlier is kept too"
    assert got["Participant 123458"][0] == "10.00", "an empty row is filled"
    kept = " ".join(res.kept)
    assert "123456" in kept and "grade and comment" in kept and "9.00" in kept, res.kept
    assert "123457" in kept and "--overwrite" in kept, res.kept
    assert res.filled == ["Participant 123458"], res.filled

    again = fill_worksheet(original, REPORTS, overwrite=True)
    got = {r[0]: r[4] for r in csv.reader(io.StringIO(again.data.decode()))}
    assert got["Participant 123456"] == "6.25" and again.kept == [], (got, again.kept)
