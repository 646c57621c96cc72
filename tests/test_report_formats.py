"""Gradescope, JUnit, summary.md/html and the feedback zip, from report dicts (as a results
file holds them; the writers validate them into Reports)."""

from __future__ import annotations

import io
import re
import xml.etree.ElementTree as ET
import zipfile
from typing import Any

from conftest import assert_valid_report

from grader.report.gradescope import to_gradescope
from grader.report.junit import to_junit
from grader.report.moodle import feedback_entries, feedback_folder, feedback_zip
from grader.report.summary import (
    check_pass_rates,
    common_diagnoses,
    histogram,
    summary_html,
    summary_markdown,
)


def _rep(
    name: str,
    pid: str | None,
    score: float,
    status: str = "graded",
    folder: str | None = None,
    **extra: Any,
) -> dict[str, Any]:
    graded = status == "graded"
    checks = [
        {
            "id": "compiles",
            "passed": status == "graded",
            "score": 10 if status == "graded" else 0,
            "max_score": 10,
            "message": "ok" if status == "graded" else "0:3: syntax error",
            "hint": "",
        },
        {
            "id": "specular",
            "passed": score >= 90,
            "score": 15 if score >= 90 else 0,
            "max_score": 15,
            "message": f"highlight peak {score / 100:.2f} < 0.90"
            if graded
            else "not graded: the shader does not compile",
            "hint": "use kSpecular",
            "state": ("passed" if score >= 90 else "failed") if graded else "not_graded",
        },
    ]
    no_specular = {
        "id": "no-specular",
        "title": "No specular term",
        "hint": "add kSpecular * pow(...)",
        "checks": ["specular"],
    }
    report = {
        "schema_version": 1,
        "exercise": "normal-mapping",
        "submission": f"{name}/a.frag",
        "status": status,
        "passed": score >= 50,
        "score": score,
        "max_score": 100,
        "grader_version": "0.1.0",
        "checks": checks,
        "diagnoses": [no_specular] if graded and score < 90 else [],
        "warnings": [],
        "student": {"name": name, "participant": pid},
        "batch": {
            "key": f"{name}_{pid}" if pid else name,
            "folder": folder,
            "ambiguous": False,
            "pick": "graded a.frag",
        },
        **extra,
    }
    assert_valid_report(report)
    return report


REPORTS = [
    _rep("Ana Kovačević", "1", 95, folder="Ana Kovačević_1_assignsubmission_file"),
    _rep("Ivan Đurić", "2", 40, folder="Ivan Đurić_2_assignsubmission_file_"),
    _rep("Šime Žić", "3", 0, "compile_error"),
    _rep("Outside Moodle", None, 62.5),
]


def test_gradescope_results() -> None:
    gs = to_gradescope(REPORTS[1])
    assert (gs["score"], gs["max_score"]) == (40.0, 100.0), gs
    assert [t["name"] for t in gs["tests"]] == ["compiles", "specular"]
    spec = gs["tests"][1]
    assert (spec["score"], spec["max_score"], spec["status"]) == (0.0, 15.0, "failed"), spec
    assert "0.40 < 0.90" in spec["output"] and "Hint: use kSpecular" in spec["output"], spec
    assert gs["extra_data"]["student"]["name"] == "Ivan Đurić"
    # what the text report calls "What looks wrong": the known mistake and its own fix
    assert "What looks wrong:" in gs["output"] and "No specular term" in gs["output"], gs["output"]
    assert "Fix: " in gs["output"], gs["output"]
    assert "What looks wrong" not in to_gradescope(REPORTS[0])["output"], "none on a 95"


def test_junit_parses_with_one_testcase_per_check() -> None:
    xml = to_junit(REPORTS)
    root = ET.fromstring(xml.encode("utf-8"))
    assert root.tag == "testsuites"
    assert (root.get("tests"), root.get("failures")) == ("8", "4"), root.attrib
    suites = root.findall("testsuite")
    assert [s.get("name") for s in suites] == [
        "Ana Kovačević (1)",
        "Ivan Đurić (2)",
        "Šime Žić (3)",
        "Outside Moodle",
    ]
    ivan = suites[1]
    failure = ivan.find("testcase[@name='specular']/failure")
    assert failure is not None
    assert failure.get("message") == (
        "score 0/15: highlight peak 0.40 < 0.90 (hint: use kSpecular)"
    ), failure.get("message")
    compile_fail = suites[2].find("testcase[@name='compiles']/failure")
    assert compile_fail is not None and "compile_error" in (compile_fail.get("message") or "")
    for suite in suites:  # JUnit's XSD: <properties> first, then the test cases
        tags = [child.tag for child in suite]
        assert tags[0] == "properties" and "properties" not in tags[1:], tags


def test_junit_survives_control_characters() -> None:
    bad = _rep("X\x01Y", "9", 10)
    bad["checks"][1]["message"] = "bad \x00 byte"
    assert_valid_report(bad)
    ET.fromstring(to_junit([bad]).encode("utf-8"))


def test_summary_statistics() -> None:
    # BatchStats: scores of the graded submissions (the compile error is in the status table,
    # not in the histogram); check rates over every submission whose check ran (the compile
    # error failed `compiles`, its other checks never ran), known mistakes with the students.
    assert histogram(REPORTS) == [0, 0, 0, 0, 1, 0, 1, 0, 0, 1], histogram(REPORTS)
    assert check_pass_rates(REPORTS) == [("compiles", 3, 4), ("specular", 1, 3)]
    assert common_diagnoses(REPORTS) == [("No specular term", 2)], common_diagnoses(REPORTS)
    md = summary_markdown(
        REPORTS,
        clusters=[
            {"kind": "identical", "members": ["Ana Kovačević_1", "Ivan Đurić_2"], "similarity": 1.0}
        ],
    )
    assert "**4** submissions · **2** passed (50 %)" in md, md
    assert "| `specular` | 1/3 | 33 % |" in md, md
    assert "| compile_error | 1 |" in md and "| graded | 3 |" in md, md
    assert "| No specular term | 2 | Ivan Đurić, Outside Moodle |" in md, md
    assert "identical (similarity 1.00): Ana Kovačević (1), Ivan Đurić (2)" in md, md


def test_summary_html_is_self_contained() -> None:
    page = summary_html(REPORTS, clusters=[])
    assert page.startswith("<!DOCTYPE html>") and "<svg" in page
    assert not re.search(r"(src|href)\s*=\s*['\"]?(https?:|//)", page), "external reference"
    assert "<script" not in page
    assert "None found." in page
    page = summary_html(
        REPORTS,
        clusters=[
            {
                "kind": "near-identical",
                "similarity": 0.83,
                "members": ["Ana Kovačević_1", "Ivan Đurić_2"],
            }
        ],
    )
    assert "Ana Kovačević (1)<br>Ivan Đurić (2)" in page, page[-800:]


def test_feedback_zip_folders_are_the_downloads() -> None:
    data = feedback_zip(feedback_entries(REPORTS, {"Ana Kovačević_1": b"<html>ana</html>"}))
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        names = zf.namelist()
        assert zf.read("Ana Kovačević_1_assignsubmission_file/feedback.html") == b"<html>ana</html>"
        assert all(i.flag_bits & 0x800 for i in zf.infolist() if not i.filename.isascii())
    assert names == [
        "Ana Kovačević_1_assignsubmission_file/feedback.html",
        "Ivan Đurić_2_assignsubmission_file_/feedback.html",
        "Šime Žić_3_assignsubmission_file/feedback.html",
    ], names
    for name in names:  # what Moodle's importer does with each path
        first = name.split("/")[0]
        info = first.split("_", 4)
        assert len(info) >= 4 and info[1].isdigit() and info[2] == "assignsubmission", info


def test_feedback_folder_never_breaks_moodles_split() -> None:
    assert feedback_folder("Ana_Marija Kos", "12") == "Ana Marija Kos_12_assignsubmission_file"
    assert (
        feedback_folder("X", "12", "Other_99_assignsubmission_file") == "X_12_assignsubmission_file"
    )
    assert (
        feedback_folder("X", "12", "X_12_assignsubmission_onlinetext")
        == "X_12_assignsubmission_onlinetext"
    )


def test_summary_html_has_one_row_per_student_by_name_and_by_score() -> None:
    """Issue 11 item 9: a table a TA can act on, each row linking to the student's report."""
    page = summary_html(REPORTS, clusters=[])
    by_name, _, by_score = page.partition("<details id=by-score>")
    rows = re.findall(r"<tr><td>([^<]+)</td><td>([^<]+)</td>", by_name.split("id=students")[1])
    assert [r[0] for r in rows] == [
        "Ana Kovačević (1)",
        "Ivan Đurić (2)",
        "Outside Moodle",
        "Šime Žić (3)",
    ], rows
    assert "href='html/Ivan%20%C4%90uri%C4%87_2.html'" in by_name, "no link to the report"
    assert "specular" in by_name.split("Ivan Đurić (2)")[1].split("</tr>")[0]
    scores = re.findall(r"<td class='n'>([0-9.]+) / 100</td>", by_score.split("</details>")[0])
    assert scores == ["0", "40", "62.5", "95"], scores
