"""The terminal report: a table of checks, the hints, the score. Formats a report; computes nothing."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping
from typing import Any

from grader.report.model import CheckResult, Report, as_report
from grader.report.wording import number, outcome

_CODES = {"green": "32", "red": "31", "yellow": "33", "bold": "1", "dim": "2"}
_MARKS = {
    "passed": ("✓", "green"),
    "failed": ("✗", "red"),
    "not_measured": ("–", "yellow"),
    "not_graded": ("–", "dim"),
}
#: The column that says a failed check is one of those every passing report needs.
_REQUIRED = "required"


def _paint(text: str, style: str, color: bool) -> str:
    if not color:
        return text
    codes = ";".join(_CODES[s] for s in style.split())
    return f"\x1b[{codes}m{text}\x1b[0m"


def _lost_required(check: CheckResult) -> bool:
    return check.required and check.state in ("failed", "not_measured")


def render_text(
    report: Report | Mapping[str, Any], *, color: bool = False, width: int = 100
) -> str:
    """A student-readable report. ``color`` only when the caller writes to a terminal."""
    r = as_report(report)
    lines: list[str] = [
        _paint(f"{r.submission} · {r.exercise} · shader-grader {r.grader_version}", "bold", color)
    ]
    lines += [_paint(f"warning: {w}", "yellow", color) for w in r.warnings]
    if r.status == "compile_error":
        lines.append(_paint("The shader does not compile:", "red bold", color))
        for e in r.compile_errors:
            lines.append(f"  {f'line {e.line}' if e.line else '?'}: {e.message}")
            if e.source:
                lines.append(_paint(f"      {e.source}", "dim", color))
    elif not r.graded:
        lines.append(_paint(f"{r.status.replace('_', ' ')}: {r.reason}", "red bold", color))
    lines.append("")
    name_w = max([len(c.id) for c in r.checks] + [5])
    req_w = len(_REQUIRED) + 2 if any(_lost_required(c) for c in r.checks) else 0
    indent = name_w + 16 + req_w
    for c in r.checks:
        mark, style = _MARKS[c.state]
        pts = f"{number(c.score):>5}/{number(c.max_score):<3}"
        req = _paint(_REQUIRED, "bold", color) if _lost_required(c) else ""
        req += " " * (req_w - len(_REQUIRED) if req else req_w)
        head = f" {_paint(mark, style, color)} {c.id:<{name_w}}  {pts}  {req}"
        msg = textwrap.wrap(outcome(c), max(30, width - indent)) or [""]
        lines.append(head + msg[0])
        lines += [" " * indent + m for m in msg[1:]]
    explained = {cid for d in r.diagnoses for cid in d.checks}
    hints = [
        (c.id, c.hint)
        for c in r.checks
        if c.state in ("failed", "not_measured") and c.hint and c.id not in explained
    ]
    if r.diagnoses:
        lines += ["", _paint("What looks wrong:", "bold", color)]
        for d in r.diagnoses:
            lines.append(textwrap.fill(f"• {d.title}", width, subsequent_indent="  "))
            lines.append(
                textwrap.fill(f"Fix: {d.hint}", width, initial_indent="  ", subsequent_indent="  ")
            )
    if hints and r.graded:
        lines += ["", _paint("Hints:", "bold", color)]
        for cid, hint in hints:
            lines.append(
                textwrap.fill(
                    f"{cid}: {hint}", width, initial_indent="  ", subsequent_indent="    "
                )
            )
    lines.append("")
    verdict = "PASSED" if r.passed else "NOT PASSED"
    rule = "every required check must pass"
    tail = (
        f" (pass mark {number(r.pass_mark)}; {rule})" if r.pass_mark is not None else f" ({rule})"
    )
    lines.append(
        _paint(
            f"Score {number(r.score)}/{number(r.max_score)} · {verdict}",
            "bold " + ("green" if r.passed else "red"),
            color,
        )
        + ("" if r.passed else tail)
    )
    if r.time_limit is not None:
        lines.append(_paint(f"Time limit: {r.time_limit.describe()}.", "dim", color))
    if r.evidence is not None:
        lines.append(_paint(f"Student kit: {r.evidence.get('text', '')}.", "dim", color))
    return "\n".join(lines) + "\n"
