"""Gradescope autograder ``results.json`` from a report dict (also ``check --format gradescope``).

Format: https://gradescope-autograders.readthedocs.io/en/latest/specs/ — top-level ``score``,
``output``, ``tests`` (each with ``name``, ``score``, ``max_score``, ``status``, ``output``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from grader.report.moodle import report_message


def _f(x: Any) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return 0.0


def to_gradescope(report: Mapping[str, Any]) -> dict[str, Any]:
    """The Gradescope results object for one SPEC §3 report."""
    tests = []
    for i, check in enumerate(report.get("checks") or [], start=1):
        if not isinstance(check, Mapping):
            continue
        lines = [str(check.get("message") or "")]
        if check.get("hint") and not check.get("passed"):
            lines.append(f"Hint: {check['hint']}")
        tests.append(
            {
                "name": str(check.get("id", f"check {i}")),
                "number": str(i),
                "score": _f(check.get("score")),
                "max_score": _f(check.get("max_score")),
                "status": "passed" if check.get("passed") else "failed",
                "output": "\n".join(x for x in lines if x),
                "visibility": "visible",
            }
        )
    status = str(report.get("status", ""))
    head = (
        f"{report.get('exercise', '')}: {_f(report.get('score')):g} / "
        f"{_f(report.get('max_score')):g} ({status}"
        f"{', passed' if report.get('passed') else ''})"
    )
    msg = report_message(report) if status != "graded" else ""
    return {
        "score": _f(report.get("score")),
        "max_score": _f(report.get("max_score")),
        "output": head + (f"\n{msg}" if msg else ""),
        "output_format": "text",
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
        "extra_data": {
            "status": status,
            "submission": report.get("submission"),
            "student": report.get("student"),
        },
    }
