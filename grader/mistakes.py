"""The library of known mistakes: ``scenes/<exercise>/mistakes/*.frag``, each with a header.

Data, not code: a TA adds a mistake by adding a shader file whose first comment lines say
``// mistake:``, ``// title:``, ``// hint:`` and ``// checks:`` (see the folder's README).

Students often make two mistakes at once. The files share one correct solution and mark their
change with a ``// MISTAKE:`` comment, so two of them combine into the shader that makes both
(:func:`pairs`): the diagnosis can name each with its own fix instead of the nearer one only.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from grader import checks, paths
from grader.errors import ConfigError

FIELDS = ("mistake", "title", "hint", "checks")
OPTIONAL = ("hint_hlsl", "title_hlsl", "language", "requires")
_HEADER = re.compile(r"^\s*//\s*([a-z_-]+)\s*:\s*(.*?)\s*$")


@dataclass(frozen=True)
class Mistake:
    id: str
    title: str
    hint: str
    checks: tuple[str, ...]
    source: str
    file: Path
    hint_hlsl: str = ""
    title_hlsl: str = ""
    language: str = ""  # "" = both; "glsl" / "hlsl": only diagnosed for that language
    #: a regular expression the student's code (as GLSL, comments removed) matches when this
    #: mistake can be theirs: what it presumes is there ("a view vector at the origin" presumes
    #: a highlight, a pow); "" = anything
    requires: str = ""

    def fits(self, code: str) -> bool:
        return not self.requires or re.search(self.requires, code) is not None


def read_header(path: Path, text: str) -> dict[str, str]:
    """The ``// key: value`` lines before the first line of code."""
    fields: dict[str, str] = {}
    for i, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        m = _HEADER.match(line)
        if not m:
            break
        key = m.group(1)
        if key in fields:
            raise ConfigError(f"{path}:{i}: header key {key!r} given twice")
        fields[key] = m.group(2)
    return fields


@cache
def load_mistakes(exercise: str, folder: Path | None = None) -> tuple[Mistake, ...]:
    root = folder or paths.SCENES / exercise / "mistakes"
    known = set(checks.ids(exercise))
    out = []
    for f in sorted(root.glob("*.frag")):
        text = f.read_text(encoding="utf-8")
        h = read_header(f, text)
        for key in FIELDS:
            if not h.get(key):
                raise ConfigError(f"{f}: header: '// {key}:' is missing")
        unknown = set(h) - set(FIELDS) - set(OPTIONAL)
        if unknown:
            raise ConfigError(
                f"{f}: header: unknown key {sorted(unknown)[0]!r} (known: "
                f"{', '.join(FIELDS + OPTIONAL)})"
            )
        ids = tuple(c.strip() for c in h["checks"].split(",") if c.strip())
        bad = [c for c in ids if c not in known]
        if bad:
            raise ConfigError(f"{f}: header: checks: unknown check {bad[0]!r}")
        try:
            re.compile(h.get("requires", ""))
        except re.error as exc:
            raise ConfigError(f"{f}: header: requires: not a regular expression ({exc})") from None
        out.append(
            Mistake(
                h["mistake"],
                h["title"],
                h["hint"],
                ids,
                text,
                f,
                h.get("hint_hlsl", ""),
                h.get("title_hlsl", ""),
                h.get("language", ""),
                h.get("requires", ""),
            )
        )
    names = [m.id for m in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ConfigError(f"{root}: mistake id {sorted(dup)[0]!r} is used twice")
    return tuple(out)


MARK = "MISTAKE"


@dataclass(frozen=True)
class Pair:
    """Two known mistakes made at once, as one shader."""

    first: Mistake
    second: Mistake
    source: str

    @property
    def id(self) -> str:
        return f"{self.first.id}+{self.second.id}"


def combine(a: str, b: str) -> str | None:
    """``a`` with ``b``'s own change applied: the hunks where ``b`` carries its ``// MISTAKE``
    mark replace ``a``'s lines. None when the two change the same lines or ``b`` has no mark."""
    al, bl = a.splitlines(), b.splitlines()
    out: list[str] = []
    applied = False
    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(None, al, bl, autojunk=False).get_opcodes():
        if tag == "equal":
            out += al[i1:i2]
            continue
        mine, theirs = (any(MARK in line for line in part) for part in (al[i1:i2], bl[j1:j2]))
        if mine and theirs:
            return None
        out += bl[j1:j2] if theirs else al[i1:i2]
        applied = applied or theirs
    return "\n".join(out) + "\n" if applied else None


def pairs(mistakes: tuple[Mistake, ...]) -> tuple[Pair, ...]:
    """Every two marked mistakes that change different lines, combined; and the pairs written
    by hand in ``pairs/`` for two mistakes that change the same line (see the README)."""
    marked = [m for m in mistakes if MARK in m.source]
    out = list(_written_pairs(mistakes))
    done = {frozenset((p.first.id, p.second.id)) for p in out}
    for i, m1 in enumerate(marked):
        for m2 in marked[i + 1 :]:
            if m1.language and m2.language and m1.language != m2.language:
                continue
            if frozenset((m1.id, m2.id)) in done:
                continue
            src = combine(m1.source, m2.source)
            if src is not None:
                out.append(Pair(m1, m2, src))
    return tuple(out)


def _written_pairs(mistakes: tuple[Mistake, ...]) -> list[Pair]:
    """``pairs/*.frag`` next to the mistakes: a header ``// pair: <id>, <id>`` and the shader."""
    if not mistakes:
        return []
    by_id = {m.id: m for m in mistakes}
    out = []
    for f in sorted((mistakes[0].file.parent / "pairs").glob("*.frag")):
        text = f.read_text(encoding="utf-8")
        h = read_header(f, text)
        ids = [x.strip() for x in h.get("pair", "").split(",") if x.strip()]
        if len(ids) != 2 or set(h) - {"pair"}:
            raise ConfigError(f"{f}: header: expected one line '// pair: <mistake>, <mistake>'")
        missing = [x for x in ids if x not in by_id]
        if missing:
            raise ConfigError(f"{f}: header: pair: no known mistake {missing[0]!r}")
        out.append(Pair(by_id[ids[0]], by_id[ids[1]], text))
    return out
