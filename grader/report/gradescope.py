"""Gradescope autograder ``results.json`` from a report (also ``check --format gradescope``).

Format: https://gradescope-autograders.readthedocs.io/en/latest/specs/ — top-level ``score``,
``output``, ``tests`` (each with ``name``, ``score``, ``max_score``, ``status``, ``output``).
A student on Gradescope runs nothing, so hints that say "run with --html" lose that sentence.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from grader.report.model import CheckResult, Report, as_report
from grader.report.wording import hint_off_command_line, number, outcome


def _output(check: CheckResult) -> str:
    lines = [outcome(check)]
    hint = hint_off_command_line(check.hint) if check.state != "passed" else ""
    if hint:
        lines.append(f"Hint: {hint}")
    return "\n".join(x for x in lines if x)


def to_gradescope(report: Report | Mapping[str, Any]) -> dict[str, Any]:
    """The Gradescope results object for one SPEC §3 report."""
    r = as_report(report)
    tests = [
        {
            "name": c.id,
            "number": str(i),
            "score": c.score,
            "max_score": c.max_score,
            "status": "passed" if c.passed else "failed",
            "output": _output(c),
            "visibility": "visible",
        }
        for i, c in enumerate(r.checks, start=1)
    ]
    head = (
        f"{r.exercise}: {number(r.score)} / {number(r.max_score)} "
        f"({r.status}{', passed' if r.passed else ''})"
    )
    lines = [head, *([r.reason] if r.reason else [])]
    if r.diagnoses:  # the known mistakes named, each with its own fix, as the text report says
        lines += ["", "What looks wrong:"]
        for d in r.diagnoses:
            lines += [f"- {d.title}", f"  Fix: {hint_off_command_line(d.hint)}"]
    if r.warnings:
        lines += ["", "Notes:", *(f"- {w}" for w in r.warnings)]
    return {
        "score": r.score,
        "max_score": r.max_score,
        "output": "\n".join(lines),
        "output_format": "text",
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
        "extra_data": {
            "status": r.status,
            "submission": r.submission,
            "student": r.student.to_json() if r.student else None,
        },
    }
