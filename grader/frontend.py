"""From a submission to GLSL the renderer links: GLSL as written, HLSL through the translator."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from grader.shaders import CompileFailure, Message, ShaderSourceError, assemble
from grader.submission import Submission


@dataclass(frozen=True)
class Prepared:
    glsl: str
    language: str
    d3d: bool  # Direct3D conventions: the shadow map is laid out top row first
    warnings: tuple[str, ...] = ()
    sampler_states: dict[str, Any] = field(default_factory=dict)
    translate_seconds: float = 0.0


def prepare(sub: Submission, *, exercise: str, entry: str | None = None) -> Prepared:
    """GLSL source for the renderer, or CompileFailure with messages at the student's lines."""
    if sub.language == "hlsl":
        return _from_hlsl(sub, exercise=exercise, entry=entry)
    try:
        assemble(sub.text)  # version checks now, so they are reported as the student's error
    except ShaderSourceError as exc:
        raise CompileFailure(
            [Message(exc.line, str(exc))],
            "Start the file with '#version 330 core', as the template does.",
        ) from None
    return Prepared(glsl=sub.text, language="glsl", d3d=False, warnings=sub.warnings)


def _from_hlsl(sub: Submission, *, exercise: str, entry: str | None) -> Prepared:
    from grader import hlsl

    missing = hlsl.missing_tools()
    if missing:
        raise CompileFailure(
            [Message(None, f"HLSL cannot be graded on this machine: {missing}")],
            "Ask the course staff, or hand in the GLSL version.",
        )
    start = time.perf_counter()
    try:
        tr = hlsl.translate(sub.text, exercise=exercise, entry=entry, filename=sub.name)
    except hlsl.HlslError as exc:
        lines = sub.text.split("\n")
        msgs = [
            Message(
                m.line,
                m.text,
                "error",
                lines[m.line - 1].strip() if m.line and 0 < m.line <= len(lines) else "",
            )
            for m in exc.messages
        ]
        raise CompileFailure(
            msgs, "Fix the first error first: later errors often follow from it."
        ) from None
    return Prepared(
        glsl=tr.glsl,
        language="hlsl",
        d3d=True,
        warnings=(tr.entry_note, *sub.warnings, *tr.warnings),
        sampler_states=dict(tr.sampler_states),
        translate_seconds=time.perf_counter() - start,
    )
