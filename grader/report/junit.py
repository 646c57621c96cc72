"""JUnit XML for CI: one testsuite per submission, one testcase per check.

Failure messages carry the numbers (``score 0/15``) and the check's message and hint.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping
from typing import Any

from grader.report.model import Report, as_report
from grader.report.wording import number, outcome

_BAD_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")


def _x(text: Any) -> str:
    return _BAD_XML.sub("\ufffd", str(text))


def _suite_name(report: Report) -> str:
    student = report.student
    if student and student.name:
        return f"{student.name} ({student.participant})" if student.participant else student.name
    return report.submission or "submission"


def to_junit(reports: Iterable[Report | Mapping[str, Any]], *, name: str = "shader-grader") -> str:
    """The JUnit XML document (a ``<testsuites>``) for the reports."""
    root = ET.Element("testsuites", name=_x(name))
    total = failures = errors = 0
    for report in map(as_report, reports):
        suite = ET.SubElement(root, "testsuite", name=_x(_suite_name(report)))
        status = report.status
        classname = _x(f"{report.exercise}.{_suite_name(report)}")
        s_tests = s_fail = s_err = 0
        for check in report.checks:
            s_tests += 1
            case = ET.SubElement(suite, "testcase", name=_x(check.id), classname=classname)
            if check.passed:
                continue
            numbers = f"score {number(check.score)}/{number(check.max_score)}"
            text = outcome(check)
            if not report.graded:
                text = f"{status}: {report.reason or text}"
            if check.hint:
                text += f" (hint: {check.hint})"
            tag = "error" if status == "internal_error" else "failure"
            el = ET.SubElement(
                case, tag, message=_x(f"{numbers}: {text}"), type=_x(status or "failed")
            )
            el.text = _x(f"{check.id}: {numbers}\n{text}")
            if tag == "error":
                s_err += 1
            else:
                s_fail += 1
        if s_tests == 0:  # a report without checks still shows up
            s_tests = 1
            case = ET.SubElement(suite, "testcase", name="grading", classname=classname)
            if not report.graded or not report.passed:
                el = ET.SubElement(
                    case,
                    "failure",
                    message=_x(
                        f"score {number(report.score)}/{number(report.max_score)}: "
                        f"{status}: {report.reason}"
                    ),
                    type=_x(status or "failed"),
                )
                el.text = _x(report.reason)
                s_fail += 1
        suite.set("tests", str(s_tests))
        suite.set("failures", str(s_fail))
        suite.set("errors", str(s_err))
        props = ET.Element("properties")
        suite.insert(0, props)  # JUnit's schema: <properties> before the test cases
        for k, v in (
            ("status", status),
            ("score", number(report.score)),
            ("max_score", number(report.max_score)),
            ("submission", report.submission),
        ):
            ET.SubElement(props, "property", name=k, value=_x(v))
        total += s_tests
        failures += s_fail
        errors += s_err
    root.set("tests", str(total))
    root.set("failures", str(failures))
    root.set("errors", str(errors))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
