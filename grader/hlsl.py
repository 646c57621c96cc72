"""HLSL submissions: translate a Direct3D pixel shader into the GLSL interface of SPEC §2.

Why a translator and not a second grading path: once an HLSL file is GLSL with SPEC §2's names,
the rest of the grader (vertex shaders, uniforms, checks) treats it like any GLSL submission, so
HLSL and GLSL versions of one solution get the same scores.

The road, each step with real tools (SPEC §6):

1. ``_preprocess``: blank out what glslang does not take from D3D9/D3D10 effect files
   (``texture`` declarations, ``sampler_state`` initialisers, technique/pass blocks, state
   objects, ``register``/``packoffset``), replacing characters by spaces so that every line and
   column stays where the student wrote it; collect the sampler states, the technique's entry
   point and the globals' default values on the way.
2. ``glslangValidator -D -V --hlsl-dx9-compatible -fhlsl_functionality1``: HLSL -> SPIR-V, with
   the semantics kept as UserSemantic decorations. ``spirv-val`` then, because glslang can
   silently emit invalid SPIR-V.
3. ``_plan``: read the SPIR-V (variables, types, semantics, names) and rename its variables so
   that SPIRV-Cross prints names we can find again (``_sg_in12``, ``_sg_ubo30``, ``_sgC41`` ...).
4. ``spirv-cross --version 330``: SPIR-V -> GLSL.
5. ``_rewrite``: replace SPIRV-Cross's declarations by SPEC §2's: inputs by semantic with the
   table's names and types, uniform blocks flattened into plain uniforms, (combined) samplers
   named after the texture, one ``out vec4 fragColor``.
"""

from __future__ import annotations

import math
import re
import shutil
import struct
import subprocess
import tempfile
import time
from bisect import bisect_right
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from grader.errors import EnvironmentProblem

# --------------------------------------------------------------------------- public types

FilterMode = Literal["linear", "nearest", "mipmap"]
AddressMode = Literal["wrap", "clamp", "mirror", "border"]


@dataclass(frozen=True)
class SamplerState:
    """A texture's sampling as the student's ``sampler_state`` block asked for it."""

    filter: FilterMode = "linear"
    address: AddressMode = "wrap"


@dataclass(frozen=True)
class CompileMessage:
    """One compiler message; ``line`` is a line of the student's own file (1-based)."""

    line: int | None
    text: str

    def __str__(self) -> str:
        return f"line {self.line}: {self.text}" if self.line else self.text


class HlslError(Exception):
    """The submission does not translate: a result for the student, not a grader failure."""

    def __init__(self, messages: list[CompileMessage]) -> None:
        self.messages = list(messages)
        super().__init__(self.messages)  # args = (messages,): pickles across worker processes

    def __str__(self) -> str:
        return "\n".join(str(m) for m in self.messages)


@dataclass(frozen=True)
class Translation:
    """A translated submission: ``glsl`` satisfies SPEC §2 and is graded like any GLSL file."""

    glsl: str
    entry: str
    sampler_states: dict[str, SamplerState]
    warnings: tuple[str, ...]
    seconds: float


# --------------------------------------------------------------------------- the contract tables

#: SPEC §6: semantic -> (SPEC §2 input name, GLSL type), per exercise.
INPUTS: dict[str, dict[str, tuple[str, str]]] = {
    "normal-mapping": {
        "TEXCOORD0": ("worldPos", "vec3"),
        "TEXCOORD1": ("worldNormal", "vec3"),
        "TEXCOORD2": ("worldTangent", "vec3"),
        "TEXCOORD3": ("worldBitangent", "vec3"),
        "TEXCOORD4": ("uv", "vec2"),
        "TEXCOORD5": ("lightDirTS", "vec3"),
        "TEXCOORD6": ("viewDirTS", "vec3"),
    },
    "shadow-mapping": {
        "TEXCOORD0": ("worldPos", "vec3"),
        "TEXCOORD1": ("worldNormal", "vec3"),
        "TEXCOORD2": ("uv", "vec2"),
        "TEXCOORD3": ("lightClipPos", "vec4"),
        "TEXCOORD4": ("viewPosLight", "vec4"),
    },
}

#: SPEC §2: uniform name -> GLSL type, per exercise (samplers apart).
UNIFORMS: dict[str, dict[str, str]] = {
    "normal-mapping": {
        "lightPos": "vec3",
        "eyePos": "vec3",
        "lightColor": "vec3",
        "kAmbient": "float",
        "kDiffuse": "float",
        "kSpecular": "float",
        "shininess": "float",
    },
    "shadow-mapping": {
        "xMaxDepth": "float",
        "lightPos": "vec3",
        "lightDir": "vec3",
        "spotCosOuter": "float",
        "spotCosInner": "float",
        "lightColor": "vec3",
        "kAmbient": "float",
        "kDiffuse": "float",
    },
}

#: SPEC §2: the textures, per exercise.
SAMPLERS: dict[str, tuple[str, ...]] = {
    "normal-mapping": ("diffuseMap", "normalMap"),
    "shadow-mapping": ("diffuseMap", "shadowMap"),
}

OUTPUT_NAME = "fragColor"
TIMEOUT_SECONDS = 10.0

_TOOLS = {
    "glslangValidator": "glslang-tools",
    "spirv-val": "spirv-tools",
    "spirv-cross": "spirv-cross",
}
_COLOR_SEMANTICS = {"COLOR0", "SV_TARGET0"}
# -fhlsl_functionality1 keeps the semantics as UserSemantic decorations; without
# --hlsl-dx9-compatible, tex2D on a sampler2D gives invalid SPIR-V.
_GLSLANG_ARGS = ("-D", "-V", "--hlsl-dx9-compatible", "-fhlsl_functionality1", "-S", "frag")
# No 420pack: its layout(binding) would put every sampler on unit 0.
_CROSS_ARGS = ("--version", "330", "--no-es", "--no-420pack-extension", "--remove-unused-variables")
_PREFIX = "_sg_"  # every name the translator makes up starts with this


# --------------------------------------------------------------------------- detection and tools

_HLSL_MARKERS = [
    re.compile(p)
    for p in (
        r"\b(?:float|half|int|bool)[1-4](?:x[1-4])?\b",
        r"\btex(?:1D|2D|3D|CUBE)\w*\s*\(",
        r"\btechnique(?:1[01])?\b",
        r"\bsampler_state\b",
        r"\bSV_\w+",
        r":\s*(?:COLOR|TEXCOORD|POSITION|NORMAL|TANGENT|BINORMAL|VPOS)\d*\b",
        r"\b(?:Texture[123]D|TextureCube|SamplerState)\b",
        r"\bcbuffer\b",
        r"\b(?:mul|saturate|lerp|frac)\s*\(",
        r"\bcompile\s+ps_\d",
    )
]
_GLSL_MARKERS = [
    re.compile(p, re.M)
    for p in (
        r"\b[iub]?vec[234]\b",
        r"\bmat[234]\b",
        r"\bgl_Frag(?:Color|Coord|Data)\b",
        r"^\s*(?:layout\s*\([^)]*\)\s*)?(?:in|out|varying)\s+\w+\s+\w+\s*;",
        r"\b(?:texture|texture2D|mix|fract)\s*\(",
    )
]
_COMMENTS = re.compile(r"//[^\n]*|/\*.*?(?:\*/|\Z)", re.S)


def looks_like_hlsl(text: str) -> bool:
    """Content detection, for files whose name does not tell: more HLSL idioms than GLSL ones.

    A ``#version`` line decides for GLSL: fxc rejects it, and a GLSL file full of HLSL habits
    should fail as the GLSL it claims to be."""
    code = _COMMENTS.sub(" ", text)
    if re.search(r"^[ \t]*#[ \t]*version\b", code, re.M):
        return False
    hlsl = sum(1 for m in _HLSL_MARKERS if m.search(code))
    glsl = sum(1 for m in _GLSL_MARKERS if m.search(code))
    return hlsl > glsl


def missing_tools() -> str | None:
    """None when the three translators are installed, else one line naming the Debian packages."""
    missing = [tool for tool in _TOOLS if shutil.which(tool) is None]
    if not missing:
        return None
    packages = " ".join(dict.fromkeys(_TOOLS[tool] for tool in missing))
    return (
        f"HLSL grading needs {', '.join(missing)}: install the Debian package"
        f"{'s' if ' ' in packages else ''} {packages} (sudo apt-get install {packages})"
    )


# --------------------------------------------------------------------------- translate


def translate(
    source: str,
    *,
    exercise: str,
    entry: str | None = None,
    filename: str = "submission.fx",
) -> Translation:
    """Translate one HLSL submission; raise HlslError with the student's line numbers."""
    started = time.perf_counter()
    if exercise not in INPUTS:
        raise ValueError(f"unknown exercise {exercise!r}; expected one of {', '.join(INPUTS)}")
    problem = missing_tools()
    if problem:
        raise EnvironmentProblem(problem)
    text = source.replace("\r\n", "\n").replace("\r", "\n")
    pre = _preprocess(text)
    warnings: list[str] = []
    entry_name = _choose_entry(pre, entry, warnings)

    with tempfile.TemporaryDirectory(prefix="shader-grader-hlsl-") as tmp:
        src = Path(tmp) / _safe_filename(filename)
        spv = Path(tmp) / "submission.spv"
        renamed = Path(tmp) / "renamed.spv"
        src.write_text(pre.text, encoding="utf-8")
        result = _run(
            ["glslangValidator", *_GLSLANG_ARGS, "-e", entry_name, "-o", str(spv), str(src)]
        )
        errors, glslang_warnings = _glslang_messages(result.stdout + result.stderr, src)
        if any("Entry point not found" in w.text for w in glslang_warnings):
            errors.insert(0, _no_entry_message(entry_name, pre))
        if errors or result.returncode != 0 or not spv.exists():
            raise HlslError(errors or [CompileMessage(None, "glslang failed: " + result.stdout)])
        warnings += [str(w) for w in glslang_warnings]

        valid = _run(["spirv-val", str(spv)])
        if valid.returncode != 0:
            detail = (valid.stdout + valid.stderr).strip().splitlines()
            raise _error(
                "glslang translated this file to invalid SPIR-V, so it cannot be graded "
                "(a construct the HLSL front end mistranslates): "
                + (detail[0] if detail else "spirv-val failed")
            )
        module = _Module.parse(spv.read_bytes())
        plan = _plan(module, exercise, pre)
        renamed.write_bytes(module.with_names(plan.names))
        cross = _run(["spirv-cross", str(renamed), *_CROSS_ARGS])
        if cross.returncode != 0:
            raise _error("SPIRV-Cross could not translate this file: " + cross.stderr.strip())
    glsl = _rewrite(cross.stdout, plan, exercise, pre, warnings)
    return Translation(
        glsl=glsl,
        entry=entry_name,
        sampler_states=dict(plan.states),
        warnings=tuple(dict.fromkeys(warnings)),
        seconds=time.perf_counter() - started,
    )


def _error(text: str, line: int | None = None) -> HlslError:
    return HlslError([CompileMessage(line, text)])


def _run(args: list[str]) -> subprocess.CompletedProcess[str]:
    """Run one tool, never through a shell, with a timeout that is the submission's failure."""
    tool = shutil.which(args[0])
    if tool is None:
        raise EnvironmentProblem(missing_tools() or f"{args[0]} is not installed")
    try:
        return subprocess.run(
            [tool, *args[1:]],
            capture_output=True,
            text=True,
            encoding="utf-8",
            errors="replace",
            timeout=TIMEOUT_SECONDS,
            check=False,
        )
    except subprocess.TimeoutExpired as exc:
        raise _error(f"{args[0]} took longer than {TIMEOUT_SECONDS:g} s on this file") from exc


def _safe_filename(filename: str) -> str:
    """The student's file name as glslang prints it, without anything a path could abuse."""
    name = re.sub(r"[^A-Za-z0-9._-]", "_", Path(filename).name) or "submission.fx"
    return name if not name.startswith(".") else "submission.fx"


def _glslang_messages(output: str, src: Path) -> tuple[list[CompileMessage], list[CompileMessage]]:
    """glslang's errors and warnings with their line numbers (lines were kept in place)."""
    errors: list[CompileMessage] = []
    warnings: list[CompileMessage] = []
    name = re.escape(str(src))
    located = re.compile(rf"^(ERROR|WARNING): (?:{name}|0|{re.escape(src.name)}):(\d+): (.*)$")
    column = re.compile(rf"^(?:{name}|{re.escape(src.name)})\((\d+)\): (.*)$")
    bare = re.compile(r"^(ERROR|WARNING): (.*)$")
    for raw in output.splitlines():
        line = raw.strip()
        if not line or line in (str(src), src.name) or line.startswith("SPIR-V is not generated"):
            continue
        if m := located.match(line):
            target = errors if m[1] == "ERROR" else warnings
            target.append(CompileMessage(int(m[2]) or None, m[3].strip()))
        elif m := column.match(line):
            errors.append(CompileMessage(int(m[1]), m[2].strip()))
        elif m := bare.match(line):
            if re.match(r"\d+ compilation errors", m[2]):
                continue
            (errors if m[1] == "ERROR" else warnings).append(CompileMessage(None, m[2].strip()))
    return errors, warnings


def _no_entry_message(entry: str, pre: _Pre) -> CompileMessage:
    known = ", ".join(name for name, _ in pre.functions) or "none"
    return CompileMessage(
        pre.technique_line,
        f"entry point {entry!r} not found (functions in the file: {known}); the pixel shader "
        "is the function of 'PixelShader = compile ps_3_0 NAME()', or main/PS, or --entry NAME",
    )


def _choose_entry(pre: _Pre, entry: str | None, warnings: list[str]) -> str:
    """SPEC §6: --entry, else the first technique's pixel shader, else main or PS."""
    if entry:
        return entry
    if pre.technique_entry:
        if pre.technique_args:
            warnings.append(
                f"line {pre.technique_line}: the arguments of "
                f"'compile ... {pre.technique_entry}(...)' are ignored; its uniform parameters "
                "are 0 unless they are among the grader's uniforms"
            )
        return pre.technique_entry
    names = [name for name, _ in pre.functions]
    for candidate in ("main", "PS"):
        if candidate in names:
            return candidate
    coloured = [name for name, semantic in pre.functions if semantic in _COLOR_SEMANTICS]
    if len(coloured) == 1:
        return coloured[0]
    raise _error(
        "no pixel shader entry point: add a technique with "
        "'PixelShader = compile ps_3_0 NAME();', name the function main or PS, "
        "or give --entry NAME"
    )


# --------------------------------------------------------------------------- preprocessing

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
class _SamplerDecl:
    """A sampler as declared: its type (D3D9 or D3D10 style) and its sampler_state, if any."""

    type: str
    states: dict[str, str] | None
    line: int


@dataclass
class _Pre:
    """The preprocessed file and what the blanked-out parts said."""

    text: str
    technique_entry: str | None = None
    technique_args: bool = False
    technique_line: int | None = None
    functions: list[tuple[str, str | None]] = field(default_factory=list)
    samplers: dict[str, _SamplerDecl] = field(default_factory=dict)
    defaults: dict[str, tuple[list[str], int]] = field(default_factory=dict)
    semantic_lines: dict[str, int] = field(default_factory=dict)


class _Scanner:
    """Global-scope statements of an HLSL/effect file, blanking what glslang rejects."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.chars = list(text)
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self.pre = _Pre(text=text)
        self.shader_vars: dict[str, tuple[str, bool]] = {}
        self.texture_decls: list[tuple[str, str, int, int]] = []  # type, name, start, end
        toks: list[_Tok] = []
        for m in _TOKEN.finditer(text):
            if m.lastgroup != "skip":
                toks.append(_Tok(m.group(), m.start(), m.end()))
            elif re.match(r"#\s*include\b", m.group()):
                raise _error(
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
                semantic = _norm_semantic(toks[k + 1].text)
                self.pre.semantic_lines.setdefault(semantic, self.line(toks[k + 1].start))
            kept.append(toks[k])
            k += 1
        return kept

    def run(self) -> _Pre:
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
                self.technique(toks[j + 1 : end], self.line(toks[start].start))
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
                    self.function(toks[start:j])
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

    def function(self, head: list[_Tok]) -> None:
        """Record a function's name and return semantic, for choosing the entry point."""
        k = next(n for n, t in enumerate(head) if t.text == "(")
        if k == 0:
            return
        close = self.close(head, k, "(", ")")
        tail = head[close + 1 :]
        semantic = _norm_semantic(tail[1].text) if len(tail) > 1 and tail[0].text == ":" else None
        self.pre.functions.append((head[k - 1].text, semantic))

    def technique(self, body: list[_Tok], line: int) -> None:
        """The first technique's pixel shader: 'PixelShader = compile ps_x_y NAME(...)'."""
        if self.pre.technique_line is not None:
            return
        self.pre.technique_line = line
        for k, t in enumerate(body[:-1]):
            if (t.low == "pixelshader" and body[k + 1].text == "=") or (
                t.low == "setpixelshader" and body[k + 1].text == "("
            ):
                target = self.compile_target(body, k + 2)
                if target:
                    self.pre.technique_entry, self.pre.technique_args = target
                    return

    def compile_target(self, toks: list[_Tok], k: int) -> tuple[str, bool] | None:
        """NAME and whether it has arguments, from 'compile P NAME(...)' or a shader variable."""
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
        args = False
        if name_at + 1 < len(toks) and toks[name_at + 1].text == "(":
            args = self.close(toks, name_at + 1, "(", ")") > name_at + 2
        return name, args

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
                self.pre.samplers[name] = _SamplerDecl(typ, states, line)
            return
        if "static" in mods or "const" in mods:
            return  # real constants: glslang keeps their values
        for name, init in names:
            if init:
                self.pre.defaults[name] = ([t.text for t in init], line)


def _first_type(toks: list[_Tok]) -> str:
    for t in toks:
        if t.low not in _MODIFIERS:
            return t.low
    return ""


def _declarators(toks: list[_Tok]) -> list[tuple[str, list[_Tok]]]:
    """(name, initialiser tokens) for 'a : SEM = 1, b[2] = {..}' (split at depth-0 commas)."""
    out: list[tuple[str, list[_Tok]]] = []
    depth = 0
    part: list[_Tok] = []
    parts: list[list[_Tok]] = []
    for t in toks:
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


def _norm_semantic(semantic: str | None) -> str:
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


def _preprocess(text: str) -> _Pre:
    """What glslang does not take from effect files, blanked in place (lines and columns kept)."""
    return _Scanner(_unwrap_cbuffers(text)).run()


# --------------------------------------------------------------------------- sampler states

_FILTERS_D3D9 = {"0": "none", "1": "point", "2": "linear", "3": "anisotropic"}
_ADDRESS: dict[str, AddressMode] = {
    "WRAP": "wrap",
    "CLAMP": "clamp",
    "MIRROR": "mirror",
    "BORDER": "border",
    "MIRRORONCE": "mirror",
    "MIRROR_ONCE": "mirror",
    "1": "wrap",
    "2": "mirror",
    "3": "clamp",
    "4": "border",
    "5": "mirror",
}


def _sampler_state(decl: _SamplerDecl, name: str, warnings: list[str]) -> SamplerState:
    """D3D9 (MinFilter/MagFilter/MipFilter) or D3D10 (Filter) states, D3D's defaults if unset."""
    states = decl.states or {}
    d3d10 = decl.type in ("samplerstate", "samplercomparisonstate") or "filter" in states

    def clean(value: str) -> str:
        value = value.upper()
        for prefix in (
            "D3DTEXF_",
            "D3DTADDRESS_",
            "D3D10_",
            "D3D11_",
            "TEXTURE_ADDRESS_",
            "FILTER_",
        ):
            value = value.removeprefix(prefix)
        return value

    mode: FilterMode
    if d3d10:
        f = clean(states.get("filter", "MIN_MAG_MIP_LINEAR"))
        if "ANISOTROPIC" in f or "MIP_LINEAR" in f:
            mode = "mipmap"
        elif "MIN_LINEAR" in f or "MIN_MAG_LINEAR" in f or "MAG_LINEAR" in f:
            mode = "linear"
        else:
            mode = "nearest"
    else:

        def d3d9(key: str, default: str) -> str:
            value = clean(states.get(key, default))
            return _FILTERS_D3D9.get(value, value.lower())

        if d3d9("mipfilter", "none") in ("point", "linear", "anisotropic", "gaussianquad"):
            mode = "mipmap"
        elif {d3d9("minfilter", "point"), d3d9("magfilter", "point")} & {"linear", "anisotropic"}:
            mode = "linear"
        else:
            mode = "nearest"
    default_address = "CLAMP" if d3d10 else "WRAP"
    u = clean(states.get("addressu", default_address))
    v = clean(states.get("addressv", u))
    address = _ADDRESS.get(u)
    if address is None:
        warnings.append(f"line {decl.line}: sampler {name}: AddressU = {u} is unknown, using wrap")
        address = "wrap"
    if _ADDRESS.get(v, address) != address:
        warnings.append(
            f"line {decl.line}: sampler {name}: AddressU and AddressV differ; "
            f"the grader uses AddressU ({address}) for both"
        )
    return SamplerState(filter=mode, address=address)


# --------------------------------------------------------------------------- SPIR-V

_OP_NAME, _OP_MEMBER_NAME, _OP_MODULE_PROCESSED = 5, 6, 330
_OP_TYPE_BOOL, _OP_TYPE_INT, _OP_TYPE_FLOAT, _OP_TYPE_VECTOR, _OP_TYPE_MATRIX = 20, 21, 22, 23, 24
_OP_TYPE_IMAGE, _OP_TYPE_SAMPLER, _OP_TYPE_SAMPLED_IMAGE, _OP_TYPE_ARRAY = 25, 26, 27, 28
_OP_TYPE_STRUCT, _OP_TYPE_POINTER, _OP_VARIABLE = 30, 32, 59
_OP_DECORATE, _OP_DECORATE_STRING = 71, 5632
_DEC_BUFFER_BLOCK, _DEC_BUILTIN, _DEC_USER_SEMANTIC = 3, 11, 5635
_SC_UNIFORM_CONSTANT, _SC_INPUT, _SC_UNIFORM, _SC_OUTPUT, _SC_STORAGE_BUFFER = 0, 1, 2, 3, 12


def _decode_string(words: list[int]) -> str:
    raw = struct.pack(f"<{len(words)}I", *words)
    return raw.split(b"\0", 1)[0].decode("utf-8", "replace")


def _encode_string(text: str) -> list[int]:
    raw = text.encode("utf-8") + b"\0"
    raw += b"\0" * (-len(raw) % 4)
    return list(struct.unpack(f"<{len(raw) // 4}I", raw))


@dataclass
class _Module:
    """A SPIR-V module, read only as far as names, types, variables and decorations go."""

    header: list[int]
    insts: list[tuple[int, list[int]]]
    names: dict[int, str] = field(default_factory=dict)
    member_names: dict[tuple[int, int], str] = field(default_factory=dict)
    types: dict[int, tuple[int, list[int]]] = field(default_factory=dict)
    variables: dict[int, tuple[int, int]] = field(default_factory=dict)  # id -> (pointee, storage)
    decorations: dict[int, set[int]] = field(default_factory=dict)
    semantics: dict[int, str] = field(default_factory=dict)

    @classmethod
    def parse(cls, data: bytes) -> _Module:
        if len(data) < 20 or len(data) % 4:
            raise _error("glslang wrote no usable SPIR-V")
        words = list(struct.unpack(f"<{len(data) // 4}I", data))
        if words[0] != 0x07230203:
            raise _error("glslang wrote no usable SPIR-V")
        module = cls(header=words[:5], insts=[])
        pointers: dict[int, int] = {}
        k = 5
        while k < len(words):
            count, op = words[k] >> 16, words[k] & 0xFFFF
            ops = words[k + 1 : k + max(count, 1)]
            module.insts.append((op, ops))
            k += max(count, 1)
            if op == _OP_NAME:
                module.names[ops[0]] = _decode_string(ops[1:])
            elif op == _OP_MEMBER_NAME:
                module.member_names[(ops[0], ops[1])] = _decode_string(ops[2:])
            elif op == _OP_TYPE_POINTER:
                pointers[ops[0]] = ops[2]
            elif 19 <= op <= 39:
                module.types[ops[0]] = (op, ops[1:])
            elif op == _OP_VARIABLE:
                module.variables[ops[1]] = (pointers.get(ops[0], 0), ops[2])
            elif op == _OP_DECORATE:
                module.decorations.setdefault(ops[0], set()).add(ops[1])
            elif op == _OP_DECORATE_STRING and ops[1] == _DEC_USER_SEMANTIC:
                module.semantics[ops[0]] = _decode_string(ops[2:])
        return module

    def glsl_type(self, tid: int) -> str:
        """The GLSL spelling of a scalar/vector/matrix type ('?' for anything else)."""
        op, ops = self.types.get(tid, (0, []))
        if op == _OP_TYPE_FLOAT:
            return "float" if ops[0] == 32 else "double"
        if op == _OP_TYPE_INT:
            return "int" if ops[1] else "uint"
        if op == _OP_TYPE_BOOL:
            return "bool"
        if op == _OP_TYPE_VECTOR:
            base = self.glsl_type(ops[0])
            prefix = {"float": "", "int": "i", "uint": "u", "bool": "b", "double": "d"}.get(
                base, "?"
            )
            return f"{prefix}vec{ops[1]}"
        if op == _OP_TYPE_MATRIX:
            rows = self.types.get(ops[0], (0, [0, 0]))[1][1]
            return f"mat{ops[1]}" if rows == ops[1] else f"mat{ops[1]}x{rows}"
        if op == _OP_TYPE_ARRAY:
            return self.glsl_type(ops[0]) + "[]"
        if op == _OP_TYPE_STRUCT:
            return "struct"
        return "?"

    def with_names(self, names: dict[int, str]) -> bytes:
        """The module re-serialised with these OpNames (existing ones replaced, others added)."""
        pending = dict(names)
        insts: list[tuple[int, list[int]]] = []
        for op, ops in self.insts:
            if op == _OP_NAME and ops[0] in pending:
                ops = [ops[0], *_encode_string(pending.pop(ops[0]))]
            insts.append((op, ops))
        # new OpNames go where the debug names end (before OpModuleProcessed and annotations)
        debug = [n for n, (op, _) in enumerate(insts) if op in (_OP_NAME, _OP_MEMBER_NAME)]
        if debug:
            at = debug[-1] + 1
        else:
            at = next(
                (
                    n
                    for n, (op, _) in enumerate(insts)
                    if op in (_OP_MODULE_PROCESSED, _OP_DECORATE) or 19 <= op <= 39
                ),
                len(insts),
            )
        added = [(_OP_NAME, [t, *_encode_string(name)]) for t, name in sorted(pending.items())]
        insts[at:at] = added
        out = list(self.header)
        for op, ops in insts:
            out.append(((len(ops) + 1) << 16) | op)
            out.extend(ops)
        return struct.pack(f"<{len(out)}I", *out)


# --------------------------------------------------------------------------- planning names


@dataclass
class _Input:
    semantic: str
    spec: tuple[str, str] | None  # (SPEC name, GLSL type) or None: not in the table


@dataclass
class _Plan:
    """The names given to SPIR-V variables and what each stands for."""

    names: dict[int, str] = field(default_factory=dict)
    inputs: dict[str, _Input] = field(default_factory=dict)  # placeholder -> input
    sampler_final: dict[str, str] = field(default_factory=dict)  # _sgC<id> -> final name
    texture_final: dict[int, str] = field(default_factory=dict)  # image id -> final name
    sampler_decl: dict[str, tuple[str, _SamplerDecl]] = field(default_factory=dict)  # _sgC<id>
    separate_samplers: dict[int, str] = field(default_factory=dict)  # sampler id -> HLSL name
    unbound: dict[str, str] = field(default_factory=dict)  # HLSL name -> text found in GLSL
    states: dict[str, SamplerState] = field(default_factory=dict)


def _final_sampler(name: str, exercise: str, pre: _Pre) -> str | None:
    """SPEC §6: the sampler's own name, else the texture its sampler_state refers to."""
    if name in SAMPLERS[exercise]:
        return name
    decl = pre.samplers.get(name)
    texture = (decl.states or {}).get("texture") if decl else None
    return texture if texture in SAMPLERS[exercise] else None


def _plan(module: _Module, exercise: str, pre: _Pre) -> _Plan:
    """Choose placeholder names for SPIRV-Cross and check outputs and buffers."""
    plan = _Plan()
    errors: list[CompileMessage] = []
    table = INPUTS[exercise]
    owners: set[int] = set()
    protected = {name for t in INPUTS.values() for name, _ in t.values()}
    protected |= {name for u in UNIFORMS.values() for name in u}
    protected |= {name for s in SAMPLERS.values() for name in s} | {OUTPUT_NAME}
    outputs: list[tuple[int, str]] = []
    for vid, (tid, storage) in module.variables.items():
        decorations = module.decorations.get(vid, set())
        hlsl_name = module.names.get(vid, "")
        if storage == _SC_INPUT and _DEC_BUILTIN not in decorations:
            semantic = _norm_semantic(module.semantics.get(vid))
            placeholder = f"{_PREFIX}in{vid}"
            plan.names[vid] = placeholder
            plan.inputs[placeholder] = _Input(semantic, table.get(semantic))
        elif storage == _SC_OUTPUT and _DEC_BUILTIN not in decorations:
            outputs.append((vid, _norm_semantic(module.semantics.get(vid))))
        elif storage in (_SC_UNIFORM, _SC_STORAGE_BUFFER):
            block_decorations = module.decorations.get(tid, set())
            if storage == _SC_STORAGE_BUFFER or _DEC_BUFFER_BLOCK in block_decorations:
                errors.append(
                    CompileMessage(
                        None, f"{hlsl_name or 'a buffer'}: RW/structured buffers are not supported"
                    )
                )
                continue
            placeholder = f"{_PREFIX}ubo{vid}"
            plan.names[vid] = placeholder
            protected |= {n for (sid, _), n in module.member_names.items() if sid == tid}
        elif storage == _SC_UNIFORM_CONSTANT:
            op = module.types.get(tid, (0, []))[0]
            if op == _OP_TYPE_SAMPLED_IMAGE:
                final = _final_sampler(hlsl_name, exercise, pre)
                if final:
                    plan.names[vid] = f"_sgC{vid}"
                    plan.sampler_final[f"_sgC{vid}"] = final
                    if hlsl_name in pre.samplers:
                        plan.sampler_decl[f"_sgC{vid}"] = (
                            hlsl_name,
                            pre.samplers[hlsl_name],
                        )
                else:
                    plan.unbound[hlsl_name] = hlsl_name
                    owners.add(vid)
            elif op == _OP_TYPE_IMAGE:
                if hlsl_name in SAMPLERS[exercise]:
                    plan.names[vid] = f"_sgT{vid}"
                    plan.texture_final[vid] = hlsl_name
                else:
                    plan.unbound[hlsl_name] = f"SPIRV_Cross_Combined{hlsl_name}"
                    owners.add(vid)
            elif op == _OP_TYPE_SAMPLER:
                plan.names[vid] = f"_sgS{vid}"
                plan.separate_samplers[vid] = hlsl_name
    colour = [vid for vid, semantic in outputs if semantic in _COLOR_SEMANTICS or not semantic]
    others = [semantic for vid, semantic in outputs if vid not in colour]
    if others:
        hint = " (depth is written with SV_Depth)" if "DEPTH0" in others else ""
        errors.append(
            CompileMessage(
                pre.semantic_lines.get(others[0]),
                "only one float4 : COLOR0 (or SV_Target) output is graded; "
                f"remove {', '.join(others)}{hint}",
            )
        )
    elif len(colour) != 1:
        errors.append(
            CompileMessage(None, "the pixel shader must return one float4 : COLOR0 (or SV_Target)")
        )
    else:
        declared = module.glsl_type(module.variables[colour[0]][0])
        if declared != "vec4":
            errors.append(
                CompileMessage(
                    pre.semantic_lines.get("COLOR0") or pre.semantic_lines.get("SV_TARGET0"),
                    f"the colour output must be float4, not {_hlsl_type(declared)}",
                )
            )
        plan.names[colour[0]] = OUTPUT_NAME
    if errors:
        raise HlslError(errors)
    for vid, name in module.names.items():
        if (
            vid not in plan.names
            and vid not in owners
            and (name in protected or name.startswith("_sg"))
        ):
            plan.names[vid] = f"{_PREFIX}r_{name}"  # a local or function shadowing a SPEC name
    return plan


# --------------------------------------------------------------------------- rewriting GLSL

_LAYOUT = r"(?:layout\([^)]*\)\s*)?"
_IN_DECL = re.compile(
    rf"^[ \t]*{_LAYOUT}((?:(?:flat|noperspective|centroid|sample|smooth)\s+)*)in\s+(\w+)\s+"
    rf"({_PREFIX}in\d+)\s*;[ \t]*\n",
    re.M,
)
_OUT_DECL = re.compile(rf"^[ \t]*{_LAYOUT}out\s+vec4\s+{OUTPUT_NAME}\s*;[ \t]*\n", re.M)
_BLOCK_DECL = re.compile(
    rf"^[ \t]*{_LAYOUT}uniform\s+\w+\s*\{{(?P<body>[^{{}}]*)\}}\s*"
    rf"(?P<inst>{_PREFIX}ubo\d+)\s*;[ \t]*\n",
    re.M,
)
_MEMBER = re.compile(rf"{_LAYOUT}(\w+)\s+(\w+)((?:\s*\[\s*\d*\s*\])*)\s*;")
_SAMPLER_DECL = re.compile(
    r"^[ \t]*" + _LAYOUT + r"uniform\s+(?P<type>\w+)\s+(?P<name>_sgC\d+|"
    r"SPIRV_Cross_Combined_sgT\d+(?:_sgS\d+|SPIRV_Cross_DummySampler))\s*;[ \t]*\n",
    re.M,
)
_COMBINED = re.compile(r"SPIRV_Cross_Combined_sgT(\d+)(?:_sgS(\d+))?")


def _components(glsl_type: str) -> int | None:
    if glsl_type == "float":
        return 1
    m = re.fullmatch(r"vec([234])", glsl_type)
    return int(m[1]) if m else None


def _hlsl_type(glsl_type: str) -> str:
    m = re.fullmatch(r"([iubd]?)vec([234])", glsl_type)
    if m:
        return {"": "float", "i": "int", "u": "uint", "b": "bool", "d": "double"}[m[1]] + m[2]
    m = re.fullmatch(r"mat([234])(?:x([234]))?", glsl_type)
    if m:
        return f"float{m[1]}x{m[2] or m[1]}"
    return glsl_type


def _convert(expr: str, have: str, want: str) -> str | None:
    """An expression of type ``want`` from ``expr`` of type ``have`` (float/vecN), like D3D's
    registers: extra components dropped, missing ones 0 (w = 1); None when not convertible."""
    n_have, n_want = _components(have), _components(want)
    if n_have is None or n_want is None:
        return None
    if n_have == n_want:
        return expr
    if n_want == 1:
        return f"{expr}.x"
    if n_want < n_have:
        return f"{expr}.{'xyzw'[:n_want]}"
    if n_have == 1:
        return f"vec{n_want}({expr})"
    pad = ["0.0"] * (n_want - n_have)
    if n_want == 4:
        pad[-1] = "1.0"
    return f"vec{n_want}({expr}, {', '.join(pad)})"


def _initializer(tokens: list[str], glsl_type: str) -> str | None:
    """A GLSL uniform initialiser for simple HLSL defaults (1.5, float3(1,0,0), {1,0,0}).

    Square matrices too: glslang turns HLSL rows into SPIR-V columns, so the HLSL element order
    is the GLSL constructor's order."""
    m = re.fullmatch(r"([iub]?)vec([234])", glsl_type)
    square = re.fullmatch(r"mat([234])", glsl_type)
    if m:
        base, n = {"": "float", "i": "int", "u": "uint", "b": "bool"}[m[1]], int(m[2])
    elif square:
        base, n = "float", int(square[1]) ** 2
    elif glsl_type in ("float", "int", "uint", "bool"):
        base, n = glsl_type, 1
    else:
        return None
    toks = list(tokens)
    if (
        len(toks) >= 3
        and toks[1] == "("
        and toks[-1] == ")"
        and re.fullmatch(r"[a-z]+(?:[1-4](?:x[1-4])?)?", toks[0])
    ):
        toks = toks[2:-1]
    elif toks and toks[0] == "{" and toks[-1] == "}":
        toks = toks[1:-1]
    values: list[float] = []
    sign = 1.0
    for t in toks:
        if t == ",":
            continue
        if t in ("-", "+"):
            sign = -1.0 if t == "-" else 1.0
            continue
        if t.lower() in ("true", "false"):
            values.append(1.0 if t.lower() == "true" else 0.0)
        else:
            try:
                values.append(sign * float(t.rstrip("fFhHlLuU")))
            except ValueError:
                return None
        sign = 1.0
    if len(values) == 1:
        values *= n
    if len(values) != n:
        return None

    def literal(v: float) -> str | None:
        if base == "bool":
            return "true" if v else "false"
        if base in ("int", "uint"):
            if v != int(v) or (base == "uint" and v < 0):
                return None
            return f"{int(v)}" + ("u" if base == "uint" else "")
        if not math.isfinite(v):
            return None
        text = repr(v)
        return text if "." in text or "e" in text else text + ".0"

    parts = [literal(v) for v in values]
    if any(p is None for p in parts):
        return None
    return parts[0] if n == 1 else f"{glsl_type}({', '.join(p for p in parts if p)})"


@dataclass
class _Edits:
    """What ``_rewrite`` changes in SPIRV-Cross's text, collected before it is applied."""

    glsl: str
    plan: _Plan
    exercise: str
    pre: _Pre
    warnings: list[str]
    errors: list[CompileMessage] = field(default_factory=list)
    replace: dict[str, str] = field(default_factory=dict)  # placeholder -> GLSL expression
    spans: list[tuple[int, int]] = field(default_factory=list)  # declarations to drop
    inputs: dict[str, str] = field(default_factory=dict)  # SPEC name -> type
    samplers: list[str] = field(default_factory=list)
    uniforms: dict[str, str] = field(default_factory=dict)  # SPEC name -> type
    extra: list[str] = field(default_factory=list)  # declarations of other uniforms


def _rewrite(glsl: str, plan: _Plan, exercise: str, pre: _Pre, warnings: list[str]) -> str:
    """SPIRV-Cross's GLSL -> SPEC §2's declarations (plain uniforms, SPEC names)."""
    edits = _Edits(glsl, plan, exercise, pre, warnings)
    _rewrite_inputs(edits)
    _rewrite_blocks(edits)
    _rewrite_samplers(edits)
    for hlsl_name, found in plan.unbound.items():
        if re.search(rf"\b{re.escape(found)}", glsl):
            warnings.append(
                f"texture {hlsl_name} is not one the grader binds "
                f"({', '.join(SAMPLERS[exercise])}): it reads no texture"
            )
    if "gl_FragCoord" in glsl:
        warnings.append(
            "SV_Position/VPOS is OpenGL's gl_FragCoord here: its y counts from the bottom row"
        )
    out_decl = _OUT_DECL.search(glsl)
    if out_decl:
        edits.spans.append(out_decl.span())
    if edits.errors:
        raise HlslError(edits.errors)

    inputs, samplers, uniforms = edits.inputs, edits.samplers, edits.uniforms
    header = [f"in {inputs[n]} {n};" for n, _ in INPUTS[exercise].values() if n in inputs]
    header += [f"uniform sampler2D {n};" for n in SAMPLERS[exercise] if n in samplers]
    header += [f"uniform {uniforms[n]} {n};" for n in UNIFORMS[exercise] if n in uniforms]
    header += [*edits.extra, f"out vec4 {OUTPUT_NAME};"]

    pieces: list[str] = []
    cursor = 0
    for n, (start, end) in enumerate(sorted(edits.spans)):
        pieces += [glsl[cursor:start], "\n".join(header) + "\n" if n == 0 else ""]
        cursor = end
    body = "".join([*pieces, glsl[cursor:]])
    replace = edits.replace
    if replace:
        keys = sorted(replace, key=len, reverse=True)
        pattern = re.compile(r"\b(?:" + "|".join(re.escape(k) for k in keys) + r")\b")
        body = pattern.sub(lambda m: replace[m.group()], body)
    leftover = re.search(rf"\b(?:{_PREFIX}(?:in|ubo)\d+|_sg[CTS]\d+)\b", body)
    if leftover:
        raise RuntimeError(f"HLSL translation left {leftover.group()} in the GLSL")
    body = re.sub(r"\A#version 330[^\n]*", "#version 330 core", body)
    if not re.search(r"\b(?:offset|align|component)\s*=", body):
        body = re.sub(r"^#extension GL_ARB_enhanced_layouts : require\n", "", body, flags=re.M)
    return re.sub(r"\n{3,}", "\n\n", body).rstrip() + "\n"


def _rewrite_inputs(edits: _Edits) -> None:
    """Each input becomes SPEC §2's ``in`` of its semantic, converted to the declared type."""
    for m in _IN_DECL.finditer(edits.glsl):
        qualifiers, declared, placeholder = m.groups()
        info = edits.plan.inputs[placeholder]
        line = edits.pre.semantic_lines.get(info.semantic)
        if info.spec is None:
            edits.errors.append(
                CompileMessage(line, _semantic_message(info.semantic, edits.exercise))
            )
            continue
        spec_name, spec_type = info.spec
        expr = _convert(spec_name, spec_type, declared)
        if expr is None:
            edits.errors.append(
                CompileMessage(
                    line,
                    f"input {info.semantic} ({spec_name}) must be a float vector "
                    f"({_hlsl_type(spec_type)}), not {_hlsl_type(declared)}",
                )
            )
            continue
        if declared != spec_type:
            edits.warnings.append(
                f"line {line}: {info.semantic} is declared {_hlsl_type(declared)}; the grader "
                f"supplies {spec_name} as {_hlsl_type(spec_type)} (extra components dropped, "
                "missing ones 0, w = 1)"
            )
        if qualifiers.strip():
            edits.warnings.append(
                f"line {line}: interpolation modifiers on {info.semantic} are ignored"
            )
        edits.replace[placeholder] = expr
        edits.inputs[spec_name] = spec_type
        edits.spans.append(m.span())


def _rewrite_blocks(edits: _Edits) -> None:
    """Uniform blocks ($Global, cbuffers) become plain uniforms, mapped by member name."""
    spec_uniforms = UNIFORMS[edits.exercise]
    warnings = edits.warnings
    for m in _BLOCK_DECL.finditer(edits.glsl):
        edits.spans.append(m.span())
        for member in _MEMBER.finditer(m["body"]):
            declared, name, array = member.groups()
            key = f"{m['inst']}.{name}"
            if not re.search(rf"\b{re.escape(key)}\b", edits.glsl):
                continue  # declared but unused: dropped, as a GLSL linker would
            default = edits.pre.defaults.get(name)
            line = default[1] if default else None
            if name in spec_uniforms:
                want = spec_uniforms[name]
                expr = None if array else _convert(name, want, declared)
                if expr is None:
                    edits.errors.append(
                        CompileMessage(
                            line,
                            f"uniform {name} must be {_hlsl_type(want)}, "
                            f"not {_hlsl_type(declared)}{array}",
                        )
                    )
                    continue
                if declared != want:
                    warnings.append(
                        f"uniform {name} is declared {_hlsl_type(declared)}; the grader sets it "
                        f"as {_hlsl_type(want)} (missing components 0, w = 1)"
                    )
                if default:
                    warnings.append(
                        f"line {line}: the default value of {name} is not used: the grader sets it"
                    )
                edits.replace[key] = expr
                edits.uniforms[name] = want
                continue
            init = _initializer(default[0], declared) if default and not array else None
            edits.replace[key] = name
            edits.extra.append(f"uniform {declared} {name}{array}{' = ' + init if init else ''};")
            if default and init:
                warnings.append(
                    f"line {line}: uniform {name} is not one the grader sets; "
                    f"it keeps its default value {init}"
                )
            elif default:
                warnings.append(
                    f"line {line}: uniform {name} is not one the grader sets and its "
                    f"default value '{' '.join(default[0])}' cannot be kept: it is 0 "
                    "(make it 'static const' if it is a constant)"
                )
            else:
                warnings.append(
                    f"uniform {name} is not one the grader sets ({', '.join(spec_uniforms)}): "
                    "it is 0 (make it 'static const' with a value if it is a constant)"
                )


def _rewrite_samplers(edits: _Edits) -> None:
    """(Combined) samplers take the texture's SPEC name; their sampler_state is parsed."""
    plan = edits.plan
    for m in _SAMPLER_DECL.finditer(edits.glsl):
        glsl_name, declared = m["name"], m["type"]
        if glsl_name in plan.sampler_final:
            final = plan.sampler_final[glsl_name]
            decl = plan.sampler_decl.get(glsl_name)
        else:
            combined = _COMBINED.match(glsl_name)
            assert combined is not None
            final = plan.texture_final[int(combined[1])]
            sampler_name = plan.separate_samplers.get(int(combined[2] or -1), "")
            hlsl_decl = edits.pre.samplers.get(sampler_name)
            decl = (sampler_name, hlsl_decl) if hlsl_decl else None
        if declared != "sampler2D":
            how = "SampleCmp (a depth comparison)" if "Shadow" in declared else declared
            edits.errors.append(
                CompileMessage(
                    None,
                    f"{final} must be a 2D texture read with tex2D or .Sample, not with {how}: "
                    "read the stored value and compare it yourself",
                )
            )
            continue
        if decl and decl[1].states is not None:
            state = _sampler_state(decl[1], decl[0], edits.warnings)
            if plan.states.setdefault(final, state) != state:
                edits.warnings.append(
                    f"line {decl[1].line}: {final} is read with different sampler states; "
                    "the grader uses the first"
                )
        edits.replace[glsl_name] = final
        if final not in edits.samplers:
            edits.samplers.append(final)
        edits.spans.append(m.span())


def _semantic_message(semantic: str, exercise: str) -> str:
    table = ", ".join(
        f"{sem} = {name} ({_hlsl_type(typ)})" for sem, (name, typ) in INPUTS[exercise].items()
    )
    return (
        f"input semantic {semantic or '(none)'} is not one the grader supplies for "
        f"{exercise}; use {table}"
    )
