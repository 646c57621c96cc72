"""The terminal report: a table of checks, the hints, the score. Formats a report; computes nothing."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping
from typing import Any

_CODES = {"green": "32", "red": "31", "yellow": "33", "bold": "1", "dim": "2"}


def _paint(text: str, style: str, color: bool) -> str:
    if not color:
        return text
    codes = ";".join(_CODES[s] for s in style.split())
    return f"\x1b[{codes}m{text}\x1b[0m"


def _num(x: Any) -> str:
    return f"{float(x):g}" if isinstance(x, int | float) else str(x)


def render_text(report: Mapping[str, Any], *, color: bool = False, width: int = 100) -> str:
    """A student-readable report. ``color`` only when the caller writes to a terminal."""
    lines: list[str] = []
    status = report.get("status", "?")
    lines.append(
        _paint(
            f"{report.get('submission')} · {report.get('exercise')} · "
            f"shader-grader {report.get('grader_version', '')}",
            "bold",
            color,
        )
    )
    for w in report.get("warnings") or []:
        lines.append(_paint(f"warning: {w}", "yellow", color))
    if status == "compile_error":
        lines.append(_paint("The shader does not compile:", "red bold", color))
        for m in report.get("compile_errors") or []:
            where = f"line {m['line']}" if m.get("line") else "?"
            lines.append(f"  {where}: {m['message']}")
            if m.get("source"):
                lines.append(_paint(f"      {m['source']}", "dim", color))
    elif status != "graded":
        lines.append(
            _paint(f"{status.replace('_', ' ')}: {report.get('message', '')}", "red bold", color)
        )
    lines.append("")
    checks = report.get("checks") or []
    name_w = max([len(str(c.get("id", ""))) for c in checks] + [5])
    for c in checks:
        mark = _paint("✓", "green", color) if c.get("passed") else _paint("✗", "red", color)
        pts = f"{_num(c.get('score', 0)):>5}/{_num(c.get('max_score', 0)):<3}"
        head = f" {mark} {c.get('id')!s:<{name_w}}  {pts}  "
        msg = textwrap.wrap(str(c.get("message", "")), max(30, width - name_w - 16)) or [""]
        lines.append(head + msg[0])
        lines += [" " * (name_w + 16) + m for m in msg[1:]]
    diagnoses = report.get("diagnoses") or []
    explained = {cid for d in diagnoses for cid in d.get("checks", [])}
    hints = [
        (c["id"], c["hint"])
        for c in checks
        if not c.get("passed") and c.get("hint") and c["id"] not in explained
    ]
    if diagnoses:
        lines.append("")
        lines.append(_paint("What looks wrong:", "bold", color))
        for d in diagnoses:
            lines.append(textwrap.fill(f"• {d['title']}", width, subsequent_indent="  "))
            lines.append(
                textwrap.fill(
                    f"Fix: {d['hint']}", width, initial_indent="  ", subsequent_indent="  "
                )
            )
    if hints and status == "graded":
        lines.append("")
        lines.append(_paint("Hints:", "bold", color))
        for cid, hint in hints:
            lines.append(
                textwrap.fill(
                    f"{cid}: {hint}", width, initial_indent="  ", subsequent_indent="    "
                )
            )
    lines.append("")
    verdict = "PASSED" if report.get("passed") else "NOT PASSED"
    tail = f" (pass mark {_num(report.get('pass_mark', 0))}; every required check must pass)"
    lines.append(
        _paint(
            f"Score {_num(report.get('score', 0))}/{_num(report.get('max_score', 0))} · {verdict}",
            "bold " + ("green" if report.get("passed") else "red"),
            color,
        )
        + ("" if report.get("passed") else tail)
    )
    return "\n".join(lines) + "\n"
