"""Assembling a student's fragment shader for the grader's program, and mapping errors back.

The student's own line numbers survive: after the ``#version`` line we insert our preamble and
then ``#line`` so the driver reports lines of the student's file.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

VERSION_RE = re.compile(r"^[ \t]*#[ \t]*version[ \t]+(\d+)(?:[ \t]+(\w+))?[ \t]*$", re.M)
_OUT_RE = re.compile(r"(?:layout\s*\([^)]*\)\s*)?\bout\s+(?:(?:highp|mediump|lowp)\s+)?(vec4|vec3)\s+(\w+)\s*;")
_COMMENTS_RE = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
SUPPORTED_VERSIONS = (330, 400, 410, 420, 430, 440, 450)


class ShaderSourceError(ValueError):
    """The source cannot be assembled (no or unsupported #version); a result, not a crash."""

    def __init__(self, message: str, line: int | None = None) -> None:
        super().__init__(message)
        self.line = line


@dataclass(frozen=True)
class Assembled:
    source: str
    version: int
    #: lines of ours before the student's first line (for mapping errors without #line support)
    inserted: int


def strip_comments(text: str) -> str:
    """Comments blanked out with their newlines kept, so line numbers stay."""
    return _COMMENTS_RE.sub(lambda m: "\n" * m.group(0).count("\n") + " ", text)


def assemble(text: str) -> Assembled:
    """Make a GLSL fragment source compile as the grader's: version check, gl_FragColor shim."""
    code = strip_comments(text)
    m = VERSION_RE.search(code)
    if m is None:
        raise ShaderSourceError(
            "the file has no '#version' line; the first line must be '#version 330 core'", 1
        )
    before = code[: m.start()]
    if before.strip():
        line = before.count("\n") + 1
        raise ShaderSourceError("'#version' must come before any other code", line)
    version = int(m.group(1))
    profile = m.group(2) or "core"
    version_line = code[: m.end()].count("\n") + 1
    if version not in SUPPORTED_VERSIONS or profile not in ("core", "compatibility"):
        raise ShaderSourceError(
            f"'#version {m.group(1)}{' ' + m.group(2) if m.group(2) else ''}' is not supported; "
            "use '#version 330 core' (desktop GLSL 3.30 to 4.50)",
            version_line,
        )
    lines = text.split("\n")
    preamble: list[str] = []
    uses_frag_color = re.search(r"\bgl_FragColor\b", code) is not None
    if uses_frag_color and not _OUT_RE.search(code):
        preamble += ["out vec4 grader_FragColor;", "#define gl_FragColor grader_FragColor"]
    head = lines[:version_line]
    head[-1] = f"#version {version} core" if profile == "compatibility" else head[-1]
    body = lines[version_line:]
    out = [*head, *preamble, f"#line {version_line + 1}", *body]
    return Assembled("\n".join(out), version, len(preamble) + 1)
