"""The effect-file preprocessor: blank out what glslang does not take from D3D9/D3D10 effects.

``texture`` declarations, ``sampler_state`` initialisers, technique/pass blocks, state objects
and ``register``/``packoffset`` are replaced by spaces, so that every line and column stays where
the student wrote it; on the way the sampler states, the technique's entry point and the globals'
default values are collected (``Pre``). Explicit cbuffers are unwrapped into globals first.
"""

from __future__ import annotations

import re
from bisect import bisect_right
from dataclasses import dataclass, field

from grader.hlsl.messages import CompileMessage, error
from grader.hlsl.spec import COLOR_SEMANTICS

_TOKEN = re.compile(
    r"""
      (?P<skip>\s+|//[^\n]*|/\*.*?(?:\*/|\Z)|\#(?:[^\n\\]|\\.)*)
    | (?P<str>"(?:[^"\\\n]|\\.)*"?)
    | (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?[fFhHlLuU]?)
    | (?P<id>[A-Za-z_]\w*)
    | (?P<op>.)
    """,
    re.S | re.X,
)

_TECHNIQUES = {"technique", "technique10", "technique11"}
_SHADER_OBJECTS = {
    "pixelshader",
    "vertexshader",
    "geometryshader",
    "hullshader",
    "domainshader",
    "computeshader",
}
_STATE_OBJECTS = {"blendstate", "depthstencilstate", "rasterizerstate"}
_SAMPLER_TYPES = {
    "sampler",
    "sampler1d",
    "sampler2d",
    "sampler3d",
    "samplercube",
    "samplerstate",
    "samplercomparisonstate",
}
_D3D9_TEXTURES = {"texture", "texture1d", "texture2d", "texture3d", "texturecube"}
_PAIRS = {"<": ">", "(": ")", "{": "}"}
_BRACKETS = {"<", ">", "(", ")"}
_MODIFIERS = {
    "uniform",
    "extern",
    "static",
    "const",
    "shared",
    "volatile",
    "row_major",
    "column_major",
    "precise",
    "groupshared",
    "nointerpolation",
    "linear",
}


@dataclass(frozen=True)
class _Tok:
    text: str
    start: int
    end: int

    @property
    def low(self) -> str:
        return self.text.lower()


@dataclass
class SamplerDecl:
    """A sampler as declared: its type (D3D9 or D3D10 style) and its sampler_state, if any."""

    type: str
    states: dict[str, str] | None
    line: int


@dataclass(frozen=True)
class Target:
    """A pass's pixel shader: ``compile ps_x_y ENTRY(args)``."""

    entry: str
    args: tuple[str, ...]  # the compile arguments as written, bound to uniform parameters
    line: int  # the compile line


@dataclass
class Technique:
    name: str
    line: int
    targets: list[Target] = field(default_factory=list)


@dataclass(frozen=True)
class FunctionDef:
    """Where a function is in the text: its parameter list and its body, by character."""

    name: str
    params: tuple[int, int]  # the offsets of '(' and ')'
    body: tuple[int, int]  # the offsets of '{' and just after '}'
    line: int


@dataclass
class Pre:
    """The preprocessed file and what the blanked-out parts said."""

    text: str
    technique_entry: str | None = None
    technique_args: bool = False
    technique_line: int | None = None
    techniques: list[Technique] = field(default_factory=list)
    defs: dict[str, FunctionDef] = field(default_factory=dict)
    functions: list[tuple[str, str | None]] = field(default_factory=list)
    #: parse errors found on the way (they come before anything else is said)
    errors: list[CompileMessage] = field(default_factory=list)
    samplers: dict[str, SamplerDecl] = field(default_factory=dict)
    defaults: dict[str, tuple[list[str], int]] = field(default_factory=dict)
    semantic_lines: dict[str, int] = field(default_factory=dict)
    return_semantic_lines: dict[str, int] = field(default_factory=dict)


class _Scanner:
    """Global-scope statements of an HLSL/effect file, blanking what glslang rejects."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.chars = list(text)
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self.pre = Pre(text=text)
        self.shader_vars: dict[str, Target] = {}
        self.texture_decls: list[tuple[str, str, int, int]] = []  # type, name, start, end
        toks: list[_Tok] = []
        for m in _TOKEN.finditer(text):
            if m.lastgroup != "skip":
                toks.append(_Tok(m.group(), m.start(), m.end()))
            elif re.match(r"#\s*include\b", m.group()):
                raise error(
                    "#include is not supported: hand in one self-contained file",
                    self.line(m.start()),
                )
        self.toks = self._strip_bindings(toks)

    def line(self, pos: int) -> int:
        return bisect_right(self.line_starts, pos)

    def blank(self, start: int, end: int) -> None:
        for k in range(start, end):
            if self.chars[k] != "\n":
                self.chars[k] = " "

    def close(self, toks: list[_Tok], k: int, opener: str, closer: str) -> int:
        """Index of the token closing toks[k] (or the last token when unbalanced)."""
        depth = 0
        for j in range(k, len(toks)):
            if toks[j].text == opener:
                depth += 1
            elif toks[j].text == closer:
                depth -= 1
                if depth == 0:
                    return j
        return len(toks) - 1

    def _strip_bindings(self, toks: list[_Tok]) -> list[_Tok]:
        """Blank ': register(...)' and ': packoffset(...)': bindings are the grader's business."""
        kept: list[_Tok] = []
        k = 0
        while k < len(toks):
            if (
                toks[k].text == ":"
                and k + 2 < len(toks)
                and toks[k + 1].low in ("register", "packoffset")
                and toks[k + 2].text == "("
            ):
                end = self.close(toks, k + 2, "(", ")")
                self.blank(toks[k].start, toks[end].end)
                k = end + 1
                continue
            if (
                toks[k].text == ":"
                and k + 1 < len(toks)
                and re.match(r"[A-Za-z_]", toks[k + 1].text)
            ):
                semantic = norm_semantic(toks[k + 1].text)
                line = self.line(toks[k + 1].start)
                # after ')' it is a function's return semantic (an output), else an input's
                # or a struct member's: a COLOR0 input is not reported at a return's line
                lines = (
                    self.pre.return_semantic_lines
                    if kept and kept[-1].text == ")"
                    else self.pre.semantic_lines
                )
                lines.setdefault(semantic, line)
            kept.append(toks[k])
            k += 1
        return kept

    def run(self) -> Pre:
        toks = self.toks
        i = 0
        while i < len(toks):
            i = self.statement(toks, i)
        referenced = {
            decl.states.get("texture", "") for decl in self.pre.samplers.values() if decl.states
        }
        for typ, name, start, end in self.texture_decls:
            if typ == "texture" or name in referenced:
                self.blank(start, end)
        self.pre.text = "".join(self.chars)
        return self.pre

    def statement(self, toks: list[_Tok], i: int) -> int:
        """Consume one global statement starting at toks[i]; return the index after it."""
        start = i
        head = toks[i].low
        seen_eq = saw_paren = False
        states: dict[str, str] | None = None
        blank_all = False
        j = i
        while j < len(toks):
            t = toks[j]
            if t.text == ";":
                self.declaration(toks[start:j], states, blank_all, toks[start].start, t.end)
                return j + 1
            if t.text == "(":
                saw_paren = True
                j = self.close(toks, j, "(", ")") + 1
                continue
            if t.text == "<" and not seen_eq and not saw_paren:
                j = self.close(toks, j, "<", ">") + 1  # annotation or template argument
                continue
            if t.text == "=":
                seen_eq = True
            if t.text != "{":
                j += 1
                continue
            end = self.close(toks, j, "{", "}")
            prev = toks[j - 1].low if j > start else ""
            if head in _TECHNIQUES:
                name = toks[start + 1].text if start + 1 < j else ""
                self.technique(name, toks[j + 1 : end], self.line(toks[start].start))
                self.blank(toks[start].start, toks[end].end)
                return end + 1
            if prev == "sampler_state" and j - 2 >= start and toks[j - 2].text == "=":
                states = self.states(toks[j + 1 : end])
                self.blank(toks[j - 2].start, toks[end].end)
            elif head in _STATE_OBJECTS and not saw_paren:
                blank_all = True
            elif _first_type(toks[start:j]) in _SAMPLER_TYPES and not seen_eq and not saw_paren:
                states = self.states(toks[j + 1 : end])  # D3D10 effect: SamplerState s { ... };
                self.blank(toks[j].start, toks[end].end)
            elif head in ("cbuffer", "tbuffer"):
                k = j + 1
                while k < end:
                    k = self.member(toks, k, end)
                return end + 1
            elif not seen_eq and head != "struct":
                if saw_paren:
                    self.function(toks[start:j], toks[j].start, toks[end].end)
                return end + 1
            elif head == "struct" and not (
                end + 1 < len(toks)
                and (toks[end + 1].text == ";" or toks[end + 1].text.isidentifier())
                and not _starts_declaration(toks, end + 1)
            ):
                # '}' with no ';' (nor a declarator): the struct ends here, so the functions and
                # techniques after it are still found, and the error is the missing ';' at
                # the brace's line, not "no pixel shader entry point"
                name = toks[start + 1].text if start + 1 < j else ""
                self.pre.errors.append(
                    CompileMessage(
                        self.line(toks[end].start),
                        f"';' expected after the closing '}}' of struct {name}".rstrip(),
                    )
                )
                return end + 1
            j = end + 1
        return len(toks)

    def member(self, toks: list[_Tok], k: int, end: int) -> int:
        """A cbuffer member declaration: only its default value matters here."""
        j = k
        while j < end and toks[j].text != ";":
            if toks[j].text in _PAIRS:
                j = self.close(toks, j, toks[j].text, _PAIRS[toks[j].text])
            j += 1
        self.declaration(toks[k:j], None, False, toks[k].start, toks[min(j, end)].start)
        return j + 1

    def function(self, head: list[_Tok], body_start: int, body_end: int) -> None:
        """Record a function's name, return semantic and place, for choosing the entry point
        and binding its uniform parameters."""
        k = next(n for n, t in enumerate(head) if t.text == "(")
        if k == 0:
            return
        close = self.close(head, k, "(", ")")
        tail = head[close + 1 :]
        semantic = norm_semantic(tail[1].text) if len(tail) > 1 and tail[0].text == ":" else None
        name = head[k - 1].text
        self.pre.functions.append((name, semantic))
        self.pre.defs[name] = FunctionDef(
            name,
            (head[k].start, head[close].start),
            (body_start, body_end),
            self.line(head[0].start),
        )

    def technique(self, name: str, body: list[_Tok], line: int) -> None:
        """Every pass's pixel shader: 'PixelShader = compile ps_x_y NAME(...)'."""
        tech = Technique(name, line)
        self.pre.techniques.append(tech)
        for k, t in enumerate(body[:-1]):
            if (t.low == "pixelshader" and body[k + 1].text == "=") or (
                t.low == "setpixelshader" and body[k + 1].text == "("
            ):
                target = self.compile_target(body, k + 2)
                if target:
                    tech.targets.append(target)
        if self.pre.technique_line is None:
            self.pre.technique_line = line
            if tech.targets:
                self.pre.technique_entry = tech.targets[0].entry
                self.pre.technique_args = bool(tech.targets[0].args)

    def compile_target(self, toks: list[_Tok], k: int) -> Target | None:
        """'compile P NAME(args)' (or a shader variable holding one) as a Target."""
        rest = [t for t in toks[k:] if t.text not in _BRACKETS][:1]
        if k + 2 < len(toks) and toks[k].low == "compile":
            name_at = k + 2
        elif k + 4 < len(toks) and toks[k].low == "compileshader" and toks[k + 1].text == "(":
            name_at = k + 4
        elif rest and rest[0].text in self.shader_vars:
            return self.shader_vars[rest[0].text]
        else:
            return None
        name = toks[name_at].text
        args: list[str] = []
        if name_at + 1 < len(toks) and toks[name_at + 1].text == "(":
            close = self.close(toks, name_at + 1, "(", ")")
            current: list[str] = []
            depth = 0
            for t in toks[name_at + 2 : close]:
                if t.text == "," and depth == 0:
                    args.append("".join(current))
                    current = []
                    continue
                depth += {"(": 1, ")": -1}.get(t.text, 0)
                current.append(t.text)
            if current:
                args.append("".join(current))
        return Target(name, tuple(args), self.line(toks[k].start))

    def states(self, body: list[_Tok]) -> dict[str, str]:
        """'Key = Value;' pairs of a sampler_state block, keys lower-case, Texture's <> dropped."""
        out: dict[str, str] = {}
        statement: list[_Tok] = []
        for t in [*body, _Tok(";", 0, 0)]:
            if t.text != ";":
                statement.append(t)
                continue
            eq = next((n for n, s in enumerate(statement) if s.text == "="), None)
            if eq:
                value = "".join(s.text for s in statement[eq + 1 :] if s.text not in _BRACKETS)
                out[statement[0].low] = value
            statement = []
        return out

    def declaration(
        self,
        decl: list[_Tok],
        states: dict[str, str] | None,
        blank_all: bool,
        start: int,
        end: int,
    ) -> None:
        """A global declaration: samplers, D3D9 textures, shader objects, defaults."""
        if not decl:
            return
        mods = set()
        k = 0
        while k < len(decl) and decl[k].low in _MODIFIERS:
            mods.add(decl[k].low)
            k += 1
        if k >= len(decl) or decl[k].low in ("struct", "typedef"):
            return
        typ = decl[k].low
        k += 1
        if k < len(decl) and decl[k].text == "<":
            k = self.close(decl, k, "<", ">") + 1
        names = _declarators(decl[k:])
        line = self.line(decl[0].start)
        if blank_all or typ == "string" or typ in _SHADER_OBJECTS | _STATE_OBJECTS:
            if typ == "pixelshader":
                for name, init in names:
                    target = self.compile_target(init, 0) if init else None
                    if target:
                        self.shader_vars[name] = target
            self.blank(start, end)
            return
        if typ in _D3D9_TEXTURES:
            for name, _init in names:
                self.texture_decls.append((typ, name, start, end))
            return
        if typ in _SAMPLER_TYPES:
            for name, _init in names:
                self.pre.samplers[name] = SamplerDecl(typ, states, line)
            return
        if "static" in mods or "const" in mods:
            return  # real constants: glslang keeps their values
        for name, init in names:
            if init:
                self.pre.defaults[name] = ([t.text for t in init], line)


def _starts_declaration(toks: list[_Tok], k: int) -> bool:
    """toks[k:] begin a new declaration (a type, then a name), not a declarator of a struct."""
    return k + 1 < len(toks) and toks[k].text.isidentifier() and toks[k + 1].text.isidentifier()


def _first_type(toks: list[_Tok]) -> str:
    for t in toks:
        if t.low not in _MODIFIERS:
            return t.low
    return ""


def _declarators(toks: list[_Tok]) -> list[tuple[str, list[_Tok]]]:
    """(name, initialiser tokens) for 'a : SEM = 1, b[2] = {..}' (split at depth-0 commas);
    an annotation after the name ('float Bump <string UIName = "Bump";> = 1', FX Composer and
    3ds Max) is skipped: its '=' and ';' are not the initialiser's."""
    out: list[tuple[str, list[_Tok]]] = []
    depth = 0
    part: list[_Tok] = []
    parts: list[list[_Tok]] = []
    annotation = False
    for t in toks:
        if annotation:
            annotation = t.text != ">"
            continue
        if t.text == "<" and depth == 0 and not any(x.text == "=" for x in part):
            annotation = True
            continue
        if t.text in ("(", "{", "["):
            depth += 1
        elif t.text in (")", "}", "]"):
            depth -= 1
        if t.text == "," and depth == 0:
            parts.append(part)
            part = []
        else:
            part.append(t)
    parts.append(part)
    for p in parts:
        if p and re.match(r"[A-Za-z_]", p[0].text):
            eq = next((n for n, t in enumerate(p) if t.text == "="), len(p))
            out.append((p[0].text, p[eq + 1 :]))
    return out


def norm_semantic(semantic: str | None) -> str:
    """Semantics are case-insensitive and index 0 may be left out: 'texcoord' == 'TEXCOORD0'."""
    s = (semantic or "").strip().upper()
    return s if not s or s[-1].isdigit() else s + "0"


_CBUFFER = re.compile(r"\b(?:cbuffer|tbuffer)\s+\w+\s*(?::\s*register\s*\([^)]*\))?\s*\{")


def _unwrap_cbuffers(text: str) -> str:
    """``cbuffer X { members };`` -> the members as globals, blanked in place.

    glslang packs an explicit cbuffer by HLSL rules (a float3 right after a float, at offset 4),
    which SPIRV-Cross cannot write as GLSL 3.30; globals go to $Global, packed like std140. The
    grader sets every uniform by name anyway, so the block itself carries nothing.
    """
    chars = list(text)
    code = _blank_comments(text)
    for m in _CBUFFER.finditer(code):
        depth, i = 1, m.end()
        while i < len(code) and depth:
            depth += {"{": 1, "}": -1}.get(code[i], 0)
            i += 1
        if depth:
            break  # unbalanced: leave it to glslang's own error message
        for j in range(m.start(), m.end()):
            chars[j] = " " if chars[j] != "\n" else "\n"
        chars[i - 1] = " "
        k = i
        while k < len(code) and code[k] in " \t":
            k += 1
        if k < len(code) and code[k] == ";":
            chars[k] = " "
    return "".join(chars)


def _blank_comments(text: str) -> str:
    """The text with comments replaced by spaces (same length, newlines kept)."""
    return re.sub(
        r"//[^\n]*|/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S
    )


#: The D3D9 effect compiler's legacy upper-case types and semantics, as glslang knows them:
#: RenderMonkey and DirectX SDK samples declare MATRIX and VECTOR globals, and read the
#: pixel's position through VPOS (SV_Position since Direct3D 10).
LEGACY = {
    "MATRIX": "float4x4",
    "VECTOR": "float4",
    "FLOAT": "float",
    "BOOL": "bool",
    "INT": "int",
    "DWORD": "uint",
    "HALF": "half",
}
_LEGACY = re.compile(r"\b(" + "|".join(LEGACY) + r")\b")
_VPOS = re.compile(r"(:\s*)VPOS\b", re.I)


def _legacy(text: str) -> str:
    """Legacy names to today's (case-sensitive: ``Matrix`` is a student's own name)."""
    text = _LEGACY.sub(lambda m: LEGACY[m.group(1)], text)
    return _VPOS.sub(lambda m: m.group(1) + "SV_POSITION", text)


def preprocess(text: str) -> Pre:
    """What glslang does not take from effect files, blanked in place (lines and columns kept)."""
    return _Scanner(_unwrap_cbuffers(_legacy(text))).run()


# --------------------------------------------------------------------------- entry point


def no_entry_message(entry: str, pre: Pre, line: int | None = None) -> CompileMessage:
    """The entry point is not a function of the file: at the compile line that names it."""
    known = ", ".join(name for name, _ in pre.functions) or "none"
    return CompileMessage(
        line if line is not None else pre.technique_line,
        f"entry point {entry!r} not found (functions in the file: {known}); the pixel shader "
        "is the function of 'PixelShader = compile ps_3_0 NAME()', or main/PS, or --entry NAME",
    )


@dataclass(frozen=True)
class Choice:
    """The pixel shader graded, and why: every report says it."""

    entry: str
    args: tuple[str, ...] = ()
    line: int | None = None  # the compile line naming it
    note: str = ""


def samplers_used(pre: Pre, name: str, samplers: tuple[str, ...]) -> list[str]:
    """The exercise's samplers that ``name`` reads, itself or through the functions it calls."""
    seen: set[str] = set()
    words: set[str] = set()
    todo = [name]
    while todo:
        fn = pre.defs.get(todo.pop())
        if fn is None or fn.name in seen:
            continue
        seen.add(fn.name)
        found = set(re.findall(r"[A-Za-z_]\w*", pre.text[fn.body[0] : fn.body[1]]))
        words |= found
        todo += [w for w in found if w in pre.defs]
    return [s for s in samplers if s in words]


def choose_entry(pre: Pre, entry: str | None, samplers: tuple[str, ...]) -> Choice:
    """SPEC §6: --entry; else the techniques' pixel shader that draws the scene (of several,
    the one that reads most of the exercise's samplers: a depth pass reads none; the first on
    a tie); else main or PS, or the one function returning a colour."""
    if entry:
        return Choice(entry, note=f"graded the function {entry} (--entry)")
    first: dict[str, tuple[Technique, Target]] = {}
    for tech in pre.techniques:
        for target in tech.targets:
            first.setdefault(target.entry, (tech, target))
    if first:
        used = {e: samplers_used(pre, e, samplers) for e in first}
        best = max(first, key=lambda e: len(used[e]))  # max keeps the first of equals
        tech, target = first[best]
        where = f"technique {tech.name}" if tech.name else "the technique"
        note = f"graded {best}, the pixel shader of {where}"
        others = [e for e in first if e != best]
        if others:
            reads = ", ".join(used[best]) or "none of the scene's textures"
            note += f": of the file's pixel shaders it is the one that draws the scene (it samples {reads}"
            for e in others:
                what = ", ".join(used[e]) or "none of the scene's textures (a depth pass)"
                note += f"; {e}, of technique {first[e][0].name}, samples {what}"
            note += "); --entry NAME grades another"
        return Choice(best, target.args, target.line, note)
    names = [name for name, _ in pre.functions]
    for candidate in ("main", "PS"):
        if candidate in names:
            return Choice(candidate, note=f"graded {candidate} (the file has no technique)")
    coloured = [name for name, semantic in pre.functions if semantic in COLOR_SEMANTICS]
    if len(coloured) == 1:
        return Choice(
            coloured[0],
            note=f"graded {coloured[0]}, the one function returning a colour (no technique)",
        )
    raise error(
        "no pixel shader entry point: add a technique with "
        "'PixelShader = compile ps_3_0 NAME();', name the function main or PS, "
        "or give --entry NAME"
    )


def bind_arguments(
    text: str, fn: FunctionDef, args: tuple[str, ...], warnings: list[str], line: int | None
) -> str:
    """``compile ps_2_0 PS(true)``: the compile arguments are the values of the function's
    ``uniform`` parameters, in order (the D3D effect compiler binds them so). Each bound
    parameter leaves the list and becomes a constant at the top of the body, on the same line,
    so the student's line numbers stay."""
    lo, hi = fn.params
    inner = text[lo + 1 : hi]
    params: list[tuple[int, int]] = []  # spans in text
    depth, begin = 0, lo + 1
    for k, ch in enumerate(inner, start=lo + 1):
        depth += {"(": 1, ")": -1, "<": 1, ">": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            params.append((begin, k))
            begin = k + 1
    if inner.strip():
        params.append((begin, hi))
    uniform = [(a, b) for a, b in params if re.match(r"\s*uniform\b", text[a:b])]
    if len(args) > len(uniform):
        warnings.append(
            f"line {line}: 'compile ... {fn.name}(...)' has {len(args)} arguments but "
            f"{fn.name} has {len(uniform)} uniform parameters: the extra ones are ignored"
        )
    consts: list[str] = []
    chars = list(text)
    for (a, b), value in zip(uniform, args, strict=False):
        decl = re.sub(r"^\s*uniform\s+", "", text[a:b])
        decl = re.split(r"[:=]", decl)[0].strip()
        consts.append(f"const {decl} = {value};")
        # the parameter and its comma go: the one before it, or after it when it is the first
        cut_a, cut_b = a, b
        if (a, b) != params[0]:
            cut_a = a - 1
        elif len(params) > 1:
            cut_b = b + 1
        for k in range(cut_a, cut_b):
            if chars[k] != "\n":
                chars[k] = " "
    if len(uniform) > len(args):
        missing = ", ".join(
            re.split(r"[:=]", text[a:b])[0].split()[-1] for a, b in uniform[len(args) :]
        )
        warnings.append(
            f"line {line}: 'compile ... {fn.name}(...)' gives no value for {missing}: "
            "it is 0 unless it is one of the grader's uniforms"
        )
    if not consts:
        return "".join(chars)
    body = fn.body[0]
    return "".join(chars[: body + 1]) + " " + " ".join(consts) + "".join(chars[body + 1 :])


def drop_helper_uniforms(text: str, pre: Pre, entry: str) -> str:
    """``uniform`` on the parameters of a function other than the entry point means nothing
    in Direct3D (only an entry point's uniform parameters are constants, bound by its compile
    arguments), but glslang then mistranslates a scalar passed to such a vector parameter
    into invalid SPIR-V (3ds Max and FX Composer helpers: ``blinn2(.., uniform half4
    specularColor, ..)`` called with ``kSpecular * colorMap.a``). The keyword is blanked, so
    no offset or line moves."""
    chars = list(text)
    for name, fn in pre.defs.items():
        if name == entry:
            continue
        lo, hi = fn.params
        for m in re.finditer(r"\buniform\b", text[lo:hi]):
            for k in range(lo + m.start(), lo + m.end()):
                chars[k] = " "
    return "".join(chars)


#: Intrinsics glslang translates otherwise than Direct3D defines them, with those definitions
#: (tests/test_hlsl.py checks each intrinsic the lab's files use against its D3D definition):
#: lit(n·l, n·h, m) came out as n·h * m instead of pow(n·h, m), so an FX Composer or 3ds Max
#: style Blinn-Phong was hundreds of times too bright; fmod(x, y) as GLSL's mod, which follows
#: the sign of y, where D3D's follows x's.
INTRINSICS = {
    "lit": (
        "float4 _sg_lit(float n_l, float n_h, float m) { return float4(1.0, max(n_l, 0.0), "
        "(n_l < 0.0 || n_h < 0.0) ? 0.0 : pow(n_h, m), 1.0); } "
    ),
    "fmod": "".join(
        f"{t} _sg_fmod({t} x, {t} y) {{ return x - y * trunc(x / y); }} "
        for t in ("float", "float2", "float3", "float4")
    ),
}


def rewrite_intrinsics(text: str, pre: Pre) -> str:
    """Intrinsics glslang gets wrong, routed to their D3D definitions. The helpers go at the
    start of the first line that is not a preprocessor line, so no line moves."""
    helpers = ""
    for name, helper in INTRINSICS.items():
        if name in pre.defs or not re.search(rf"\b{name}\s*\(", text):
            continue
        text = re.sub(rf"\b{name}(\s*\()", rf"_sg_{name}\1", text)
        helpers += helper
    if not helpers:
        return text
    lines = text.split("\n")
    for i, line in enumerate(lines):
        continued = i > 0 and lines[i - 1].rstrip().endswith("\\")
        if not line.lstrip().startswith("#") and not continued:
            lines[i] = helpers + line
            break
    return "\n".join(lines)
