"""JUnit XML for CI: one testsuite per submission, one testcase per check.

Failure messages carry the numbers (``score 0/15``) and the check's message and hint.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping
from typing import Any

from grader.report.moodle import report_message

_BAD_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")


def _x(text: Any) -> str:
    return _BAD_XML.sub("\ufffd", str(text))


def _n(x: Any) -> str:
    try:
        return f"{float(x):g}"
    except (TypeError, ValueError):
        return "?"


def _suite_name(report: Mapping[str, Any]) -> str:
    student = report.get("student") or {}
    name = student.get("name")
    if name:
        pid = student.get("participant")
        return f"{name} ({pid})" if pid else str(name)
    return str(report.get("submission") or "submission")


def to_junit(reports: Iterable[Mapping[str, Any]], *, name: str = "shader-grader") -> str:
    """The JUnit XML document (a ``<testsuites>``) for the reports."""
    root = ET.Element("testsuites", name=_x(name))
    total = failures = errors = 0
    for report in reports:
        suite = ET.SubElement(root, "testsuite", name=_x(_suite_name(report)))
        status = str(report.get("status", ""))
        msg = report_message(report)
        s_tests = s_fail = s_err = 0
        for check in report.get("checks") or []:
            if not isinstance(check, Mapping):
                continue
            s_tests += 1
            case = ET.SubElement(
                suite,
                "testcase",
                name=_x(check.get("id", "?")),
                classname=_x(f"{report.get('exercise', '')}.{_suite_name(report)}"),
            )
            if check.get("passed"):
                continue
            numbers = f"score {_n(check.get('score'))}/{_n(check.get('max_score'))}"
            text = str(check.get("message") or "")
            if status != "graded":
                text = f"{status}: {msg or text}"
            if check.get("hint"):
                text += f" (hint: {check['hint']})"
            tag = "error" if status == "internal_error" else "failure"
            el = ET.SubElement(
                case, tag, message=_x(f"{numbers}: {text}"), type=_x(status or "failed")
            )
            el.text = _x(f"{check.get('id')}: {numbers}\n{text}")
            if tag == "error":
                s_err += 1
            else:
                s_fail += 1
        if s_tests == 0:  # a report without checks still shows up
            s_tests = 1
            case = ET.SubElement(
                suite,
                "testcase",
                name="grading",
                classname=_x(f"{report.get('exercise', '')}.{_suite_name(report)}"),
            )
            if status != "graded" or not report.get("passed"):
                el = ET.SubElement(
                    case,
                    "failure",
                    message=_x(
                        f"score {_n(report.get('score'))}/{_n(report.get('max_score'))}: "
                        f"{status}: {msg}"
                    ),
                    type=_x(status or "failed"),
                )
                el.text = _x(msg)
                s_fail += 1
        suite.set("tests", str(s_tests))
        suite.set("failures", str(s_fail))
        suite.set("errors", str(s_err))
        ET.SubElement(suite, "properties")
        props = suite.find("properties")
        assert props is not None
        for k in ("status", "score", "max_score", "submission"):
            ET.SubElement(props, "property", name=k, value=_x(report.get(k, "")))
        total += s_tests
        failures += s_fail
        errors += s_err
    root.set("tests", str(total))
    root.set("failures", str(failures))
    root.set("errors", str(errors))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
