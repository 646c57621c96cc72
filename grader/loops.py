"""How many loop iterations a GLSL shader runs per pixel, where its loops say so.

Mesa's llvmpipe (the renderer on our machines) stops a shader after 65,535 loop iterations in
all (one counter per invocation, every loop counting against it), without an error: a correct
shader with a large kernel renders wrong and would fail checks with hints about code that is
right. Bounds written as numbers (``for (int i = -2; i <= 2; ++i)``, ``const int N = 64;``,
``#define SAMPLES 16``) are counted and nested loops multiply; a loop whose bound is not a
number here (a uniform, a ``while``) counts as unknown.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from grader.shaders import strip_comments

#: llvmpipe's LP_MAX_TGSI_LOOP_ITERATIONS, measured: a loop of 100000 stops at 65535, two
#: loops of 40000 at 65534 together.
LLVMPIPE_LIMIT = 65_535

_FOR = re.compile(r"\bfor\s*\(")
_CONST = re.compile(r"\bconst\s+u?int\s+(\w+)\s*=\s*([-+]?\d+)u?\s*;")
_DEFINE = re.compile(r"^\s*#\s*define\s+(\w+)\s+\(?\s*([-+]?\d+)u?\s*\)?\s*$", re.M)
_HEADER = re.compile(
    r"^\s*(?:u?int\s+)?(\w+)\s*=\s*([-+]?\w+)\s*;"  # init
    r"\s*(\w+)\s*(<=|<|>=|>|!=)\s*([-+]?\w+)\s*;"  # condition
    r"\s*(\+\+\s*\w+|--\s*\w+|\w+\s*\+\+|\w+\s*--|\w+\s*[+-]=\s*\w+)\s*$"  # step
)


@dataclass(frozen=True)
class Loops:
    total: int  # iterations per pixel of the loops whose bounds are numbers
    unknown: int  # loops whose bounds are not


def _matching(text: str, start: int, open_: str, close: str) -> int:
    """Index just past the bracket that closes the one at ``start``."""
    depth = 0
    for i in range(start, len(text)):
        if text[i] == open_:
            depth += 1
        elif text[i] == close:
            depth -= 1
            if depth == 0:
                return i + 1
    return len(text)


def _trips(header: str, consts: dict[str, int]) -> int | None:
    m = _HEADER.match(header)
    if not m or m.group(1) != m.group(3):
        return None

    def value(token: str) -> int | None:
        token = token.rstrip("u")
        if re.fullmatch(r"[-+]?\d+", token):
            return int(token)
        return consts.get(token)

    start, stop = value(m.group(2)), value(m.group(5))
    step_text = m.group(6).replace(" ", "")
    if "++" in step_text:
        step: int | None = 1
    elif "--" in step_text:
        step = -1
    else:
        step = value(step_text.split("=", 1)[1])
        if step is not None and "-=" in step_text:
            step = -step
    if start is None or stop is None or not step:
        return None
    op = m.group(4)
    if op in ("<", "<=", "!=") and step > 0:
        span = stop - start + (1 if op == "<=" else 0)
        return max(0, -(-span // step))
    if op in (">", ">=", "!=") and step < 0:
        span = start - stop + (1 if op == ">=" else 0)
        return max(0, -(-span // -step))
    return None


def count(source: str) -> Loops:
    """The loop iterations per pixel that the source's numeric bounds imply."""
    text = strip_comments(source)
    consts = {m.group(1): int(m.group(2)) for m in _CONST.finditer(text)}
    consts |= {m.group(1): int(m.group(2)) for m in _DEFINE.finditer(text)}
    unknown = len(re.findall(r"\b(?:while|do)\b", text))

    def walk(lo: int, hi: int) -> int:
        nonlocal unknown
        total, pos = 0, lo
        while (m := _FOR.search(text, pos, hi)) is not None:
            paren = m.end() - 1
            after = _matching(text, paren, "(", ")")
            trips = _trips(text[paren + 1 : after - 1], consts)
            rest = text[after:hi].lstrip()
            body_lo = hi - len(rest)
            if rest.startswith("{"):
                body_hi = _matching(text, body_lo, "{", "}")
            else:  # one statement: up to its ';' (a nested for ends with its own body)
                inner = _FOR.match(text, body_lo)
                body_hi = walk_end(body_lo, hi) if inner else text.find(";", body_lo, hi) + 1
                body_hi = body_hi if body_hi > 0 else hi
            inside = walk(body_lo, body_hi)
            if trips is None:
                unknown += 1
            else:
                total += trips * (1 + inside)
            pos = body_hi
        return total

    def walk_end(lo: int, hi: int) -> int:
        m = _FOR.match(text, lo)
        assert m is not None
        after = _matching(text, m.end() - 1, "(", ")")
        rest = text[after:hi].lstrip()
        body_lo = hi - len(rest)
        if rest.startswith("{"):
            return _matching(text, body_lo, "{", "}")
        if _FOR.match(text, body_lo):
            return walk_end(body_lo, hi)
        end = text.find(";", body_lo, hi)
        return end + 1 if end >= 0 else hi

    return Loops(total=walk(0, len(text)), unknown=unknown)


WARNING_START = "Your loops run"


def limit_warning(source: str, *, renderer: str) -> str | None:
    """A warning when the loops pass llvmpipe's limit (only there: a GPU has none)."""
    if "llvmpipe" not in renderer.lower():
        return None
    loops = count(source)
    if loops.total < LLVMPIPE_LIMIT:
        return None
    return (
        f"{WARNING_START} about {loops.total:,} iterations per pixel. This grader's software "
        f"renderer (Mesa llvmpipe) stops every shader after {LLVMPIPE_LIMIT:,} loop "
        "iterations without an error, so your shader is cut short here and the checks below "
        "may fail for that reason, not for your code. Use a smaller loop (a 3x3 or 5x5 PCF "
        "kernel is plenty), or ask your TA to grade this file on a GPU."
    )
