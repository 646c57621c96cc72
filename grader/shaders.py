"""Assembling a student's fragment shader for the grader's program, and mapping errors back.

The student's own line numbers survive: after the ``#version`` line we insert our preamble and
then ``#line`` so the driver reports lines of the student's file.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

VERSION_RE = re.compile(r"^[ \t]*#[ \t]*version[ \t]+(\d+)(?:[ \t]+(\w+))?[ \t]*$", re.M)
_OUT_RE = re.compile(
    r"(?:layout\s*\([^)]*\)\s*)?\bout\s+(?:(?:highp|mediump|lowp)\s+)?(vec4|vec3)\s+(\w+)\s*;"
)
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
    code_lines = code.split("\n")
    # our lines go after the #extension directives that must follow #version directly
    insert_at = version_line
    for i in range(version_line, len(code_lines)):
        stripped = code_lines[i].strip()
        if re.match(r"#\s*extension\b", stripped):
            insert_at = i + 1
        elif stripped:
            break
    preamble: list[str] = []
    uses_frag_color = re.search(r"\bgl_FragColor\b", code) is not None
    if uses_frag_color and not _OUT_RE.search(code):
        preamble += ["out vec4 grader_FragColor;", "#define gl_FragColor grader_FragColor"]
    head = lines[:insert_at]
    if profile == "compatibility":
        head[version_line - 1] = f"#version {version} core"
    body = lines[insert_at:]
    out = [*head, *preamble, f"#line {insert_at + 1}", *body]
    return Assembled("\n".join(out), version, len(preamble) + 1)


# --- compile errors in the student's terms ---------------------------------------------------

_MESA_MSG = re.compile(r"^\s*(\d+):(\d+)\((\d+)\):\s*(error|warning)\s*:\s*(.*)$", re.M)
_HLSL_ISMS = re.compile(
    r"\b(float[234](x[234])?|half[234]?|tex2D\w*|sampler_state|technique|SV_Target|"
    r"saturate|lerp|mul|frac|ddx|ddy|cbuffer|Texture2D|SamplerState)\b"
)
_HLSL_HINTS = {
    "float2": "vec2",
    "float3": "vec3",
    "float4": "vec4",
    "float4x4": "mat4",
    "float3x3": "mat3",
    "tex2D": "texture",
    "saturate": "clamp(x, 0.0, 1.0)",
    "lerp": "mix",
    "mul": "the * operator",
    "frac": "fract",
}


@dataclass(frozen=True)
class Message:
    """One compiler message at a line of the student's own file."""

    line: int | None
    text: str
    severity: str = "error"
    source_line: str = ""

    def as_dict(self) -> dict[str, object]:
        return {
            "line": self.line,
            "message": self.text,
            "severity": self.severity,
            "source": self.source_line,
        }


class CompileFailure(Exception):
    """The submission does not compile or link: status compile_error with these messages."""

    def __init__(self, messages: list[Message], hint: str = "") -> None:
        super().__init__("\n".join(m.text for m in messages))
        self.messages = messages
        self.hint = hint


def parse_driver_log(log: str, student_text: str) -> list[Message]:
    """Mesa's ``0:LINE(COL): error: ...`` lines, with the student's line quoted."""
    lines = student_text.split("\n")
    out: list[Message] = []
    for m in _MESA_MSG.finditer(log):
        line = int(m.group(2))
        src = lines[line - 1].strip() if 0 < line <= len(lines) else ""
        out.append(
            Message(
                line if src or line <= len(lines) else None, m.group(5).strip(), m.group(4), src
            )
        )
    if not out:
        text = " ".join(
            s.strip()
            for s in log.splitlines()
            if s.strip() and not s.startswith(("GLSL Compiler failed", "fragment_shader", "====="))
        )
        out.append(Message(None, text or "the shader did not compile or link"))
    return out


_DECLARED = re.compile(r"\b(?:float|int|bool|u?vec[234]|mat[234]|sampler2D)\s+(\w+)")
#: Mesa's "syntax error, unexpected '}', expecting ',' or ';'": the ';' is missing on that line.
_EXPECTING_SEMICOLON = re.compile(r"syntax error, unexpected ([^,]+), expecting (?:',' or )?';'")
_CONTINUES = (";", "{", "}", ",", "(", "[", "&&", "||", "+", "-", "*", "/", "=", "?", ":")


def explain(text: str, messages: list[Message], *, known_names: frozenset[str]) -> list[Message]:
    """The driver's first message in the student's terms, for the common beginners' errors:
    a missing ';' (Mesa reports the line after it), an undeclared name (with the closest one
    the student could mean), a vec4 stored in a vec3, a built-in with the wrong arguments."""
    if not messages:
        return messages
    first, rest = messages[0], messages[1:]
    lines = text.split("\n")
    code_lines = strip_comments(text).split("\n")
    if first.line and "syntax error" in first.text:
        k = first.line - 2  # the code line before the one the parser stopped at
        while k >= 0 and not code_lines[k].strip():
            k -= 1
        prev = code_lines[k].strip() if k >= 0 else ""
        if prev and not prev.startswith("#") and not prev.endswith(_CONTINUES):
            return [
                Message(
                    k + 1,
                    f"missing ';' at the end of line {k + 1} (the compiler only noticed it at "
                    f"line {first.line}: {first.text})",
                    first.severity,
                    lines[k].strip(),
                ),
                *rest,
            ]
    hit = _EXPECTING_SEMICOLON.search(first.text)
    if first.line and hit:  # on the line itself: "c = vec4(1.0) }"
        token = hit.group(1).strip()
        return [
            Message(
                first.line,
                f"missing ';' before {token} on line {first.line} ({first.text})",
                first.severity,
                first.source_line,
            ),
            *rest,
        ]
    hit = re.search(
        r"`(\w+)' undeclared|'(\w+)' : undeclared|undeclared identifier '?(\w+)", first.text
    )
    if hit:
        import difflib

        name = next(g for g in hit.groups() if g)
        declared = set(_DECLARED.findall(strip_comments(text))) | set(known_names)
        near = difflib.get_close_matches(name, sorted(declared), 1, 0.6)
        if near:
            text_ = f"'{name}' is not declared; did you mean '{near[0]}'? ({first.text})"
            return [Message(first.line, text_, first.severity, first.source_line), *rest]
    hit = re.search(r"of type (\w+) cannot be assigned to variable of type (\w+)", first.text)
    if hit and hit.group(1)[-1:] in "234" and hit.group(2)[-1:] in "234":
        have, want = hit.group(1), hit.group(2)
        swizzle = {"2": ".xy", "3": ".rgb"}.get(want[-1], "")
        if int(have[-1]) > int(want[-1]) and swizzle:
            text_ = f"a {have} cannot be stored in a {want}: take its first components, e.g. {swizzle} ({first.text})"
            return [Message(first.line, text_, first.severity, first.source_line), *rest]
    hit = re.search(r"no matching function for call to `(\w+)\(([^)]*)\)'", first.text)
    if hit:
        fn, given = hit.group(1), [a for a in hit.group(2).split(",") if a.strip()]
        options = [m.text for m in rest if m.line == first.line and f" {fn}(" in m.text]
        shown = "; ".join(options[:3])
        text_ = (
            f"{fn}() does not take {len(given)} argument{'s' if len(given) != 1 else ''} of "
            f"these types ({', '.join(a.strip() for a in given) or 'none'})"
            + (f"; it takes: {shown}" if shown else "")
        )
        rest = [m for m in rest if m not in options]
        return [Message(first.line, text_, first.severity, first.source_line), *rest]
    return messages


def compile_hint(text: str, messages: list[Message], *, known_names: frozenset[str]) -> str:
    """A hint for the two common causes: HLSL syntax in a GLSL file, or names we do not provide."""
    code = strip_comments(text)
    isms = sorted({m.group(1) for m in _HLSL_ISMS.finditer(code)})
    if isms:
        swaps = ", ".join(f"{w} -> {_HLSL_HINTS[w]}" for w in isms if w in _HLSL_HINTS)
        return (
            "This looks like HLSL (" + ", ".join(isms[:5]) + ") in a GLSL file. Either save it "
            "as .fx/.hlsl to grade it as HLSL, or write GLSL" + (f" ({swaps})." if swaps else ".")
        )
    unknown = set()
    for m in messages:
        hit = re.search(
            r"`(\w+)' undeclared|'(\w+)' : undeclared|undeclared identifier '?(\w+)", m.text
        )
        if hit:
            unknown.add(next(g for g in hit.groups() if g))
    unknown -= known_names
    if unknown:
        return (
            f"{', '.join(sorted(unknown))} is not provided by the grader for this exercise; "
            f"the inputs and uniforms you can use are: {', '.join(sorted(known_names))}."
        )
    if messages and messages[0].text.startswith("missing ';' before"):
        where = messages[0].text.split(" (", 1)[0].removeprefix("missing ';' ")
        return f"Add the ';' {where}."
    if messages and messages[0].text.startswith("missing ';'"):
        return f"Add the ';' at the end of line {messages[0].line}."
    return "Fix the first error first: later errors often follow from it."
