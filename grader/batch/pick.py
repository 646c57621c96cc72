"""Which of a student's files is the shader to grade, chosen by extension and content.

A student hands in one shader, but the download also holds what else they uploaded: a PDF
report, screenshots, the vertex shader, backups, both exercises' files. Each file gets a score
(extension, what the content looks like, whether it names this exercise); the best wins. When
several different files score the same the pick is reported as ambiguous, for a human look.
"""

from __future__ import annotations

import functools
import hashlib
import re
from dataclasses import dataclass, field
from pathlib import PurePosixPath

from grader.batch import pdfsource
from grader.batch.discover import MAX_FILE_BYTES, ReadLimitExceeded, StudentFile, Upload
from grader.batch.onlinetext import code_of, extract_onlinetext

SHADER_EXTENSIONS = (".frag", ".glsl", ".fs", ".fsh", ".frg", ".fx", ".hlsl", ".fxh", ".ps")
TEXT_EXTENSIONS = (".txt", ".shader", ".c", ".cg", "")
NOT_FRAGMENT = (".vert", ".vs", ".vsh", ".geom", ".gs", ".comp", ".tesc", ".tese")
_WANTED = ".frag/.glsl/.fx/.hlsl/.txt"

_SHADER_HINT = re.compile(
    rb"void\s+main\b|#\s*version\b|\bgl_FragColor\b|\bfragColor\b|\bfloat4\b|\bvec[34]\s*\(|"
    rb"SV_Target|\btechnique\b|\buniform\b|\btex2D\b|\btexture\s*\("
)
_VERTEX_HINT = re.compile(rb"\bgl_Position\s*=")
_FRAGMENT_OUT = re.compile(rb"\bout\s+vec4\b|gl_FragColor|SV_Target|:\s*COLOR0?\b|\bfloat4\b")
_BACKUP_WORDS = re.compile(r"(old|backup|bak|copy|kopija|stari|orig|test|tmp|draft|v\d)", re.I)

_EXERCISE_NAME = {
    "normal-mapping": (re.compile(r"normal|neravn|bump", re.I), rb"\bnormalMap\b"),
    "shadow-mapping": (re.compile(r"shadow|sjen", re.I), rb"\bshadowMap\b"),
}


@dataclass(frozen=True)
class Pick:
    """The outcome of choosing a submission's shader."""

    #: The chosen file's path inside the submission, or None when nothing is usable.
    file: str | None
    source: bytes | None
    sha256: str | None
    #: Why this file (or why none): one line for the report.
    reason: str
    ambiguous: bool = False
    #: Usable candidates considered, best first.
    candidates: tuple[str, ...] = ()
    #: Files not considered, with why.
    skipped: tuple[tuple[str, str], ...] = field(default=())
    #: What the report says besides (a PDF not named as the handout asks, ...).
    notes: tuple[str, ...] = field(default=())


@dataclass(frozen=True)
class _Candidate:
    path: str
    data: bytes
    score: int
    depth: int
    note: str = ""  # what was done to the file's text (online text taken out of prose)


def _fmt_size(n: int) -> str:
    if n >= 1024 * 1024:
        return f"{n / (1024 * 1024):.1f} MiB"
    if n >= 1024:
        return f"{n / 1024:.0f} KiB"
    return f"{n} bytes"


def _read(f: StudentFile) -> bytes:
    return f.read(MAX_FILE_BYTES + 1)


def pick_shader(sub: Upload, exercise: str) -> Pick:
    """Choose the file to grade for ``sub`` (reads at most :data:`MAX_FILE_BYTES` + 1 per file)."""
    if not sub.files:
        return Pick(None, None, None, "the submission has no files")
    name_re, content_marker = _EXERCISE_NAME.get(exercise, (re.compile(r"^$"), rb"^$"))
    other_markers = [m for ex, (_r, m) in _EXERCISE_NAME.items() if ex != exercise]
    other_names = [r for ex, (r, _m) in _EXERCISE_NAME.items() if ex != exercise]
    cands: list[_Candidate] = []
    skipped: list[tuple[str, str]] = []
    notes: tuple[str, ...] = ()
    for f in sub.files:
        pure = PurePosixPath(f.path)
        ext = pure.suffix.lower()
        is_online = f.plugin == "onlinetext" or pure.name.lower() == "onlinetext.html"
        if f.link:
            skipped.append((f.path, "is a symbolic link (not followed)"))
            continue
        if ext in NOT_FRAGMENT:
            skipped.append((f.path, "is a vertex/other-stage shader, not a fragment shader"))
            continue
        if ext == ".zip":
            skipped.append((f.path, "is a zip: the files in it were considered"))
            continue
        if ext == ".pdf":
            found, why, said = _from_pdf(f, sub.name, exercise)
            notes += said
            if why:
                skipped.append((f.path, why))
            for x in found:
                path = f"{f.path}#{x.name}" if x.how == "attachment" else f.path
                base = {"attachment": 29, "text": 24, "snippet": 18}[x.how]
                score = base + _content_score(
                    x.name, x.data, name_re, content_marker, other_names, other_markers
                )
                cands.append(_Candidate(path, x.data, score, len(pure.parts), x.note))
            continue
        if not (is_online or ext in SHADER_EXTENSIONS or ext in TEXT_EXTENSIONS):
            skipped.append((f.path, "is not a shader file type"))
            continue
        if f.size > MAX_FILE_BYTES:
            skipped.append(
                (
                    f.path,
                    f"is {_fmt_size(f.size)}, larger than the {_fmt_size(MAX_FILE_BYTES)} limit",
                )
            )
            continue
        try:
            data = _read(f)
        except ReadLimitExceeded as exc:
            skipped.append((f.path, f"was not read: {exc}"))
            continue
        except OSError as exc:
            skipped.append((f.path, f"cannot be read ({exc})"))
            continue
        if len(data) > MAX_FILE_BYTES:  # the declared size lied
            skipped.append((f.path, f"is larger than the {_fmt_size(MAX_FILE_BYTES)} limit"))
            continue
        note = ""
        if is_online:
            text, note = code_of(extract_onlinetext(data))
            data = text.encode("utf-8")
            if not data.strip():
                skipped.append((f.path, "is empty (no text in the online text)"))
                continue
        if not data.strip():
            skipped.append((f.path, "is empty (0 bytes)" if not data else "is only whitespace"))
            continue
        if b"\x00" in data:
            skipped.append((f.path, "is binary (contains NUL bytes)"))
            continue
        looks = bool(_SHADER_HINT.search(data))
        if _VERTEX_HINT.search(data) and not _FRAGMENT_OUT.search(data):
            skipped.append((f.path, "looks like a vertex shader (sets gl_Position)"))
            continue
        if ext in TEXT_EXTENSIONS and not is_online and not looks:
            skipped.append((f.path, "does not look like a shader"))
            continue
        score = 30 if ext in SHADER_EXTENSIONS else 20 if is_online else 10
        score += _content_score(
            pure.name, data, name_re, content_marker, other_names, other_markers
        )
        cands.append(_Candidate(f.path, data, score, len(pure.parts), note))

    if not cands:
        reason = _nothing_usable(sub, skipped)
        return Pick(None, None, None, reason, skipped=tuple(skipped), notes=notes)
    cands.sort(key=lambda c: (-c.score, c.depth, c.path.casefold()))
    best = cands[0]
    digest = hashlib.sha256(best.data).hexdigest()
    rivals = [c for c in cands[1:] if c.score == best.score and c.data != best.data]
    names = tuple(c.path for c in cands)
    if rivals:
        listed = ", ".join([best.path, *(c.path for c in rivals)])
        reason = (
            f"{len(rivals) + 1} different files look equally likely ({listed}); graded {best.path}"
        )
        return Pick(best.path, best.data, digest, reason, True, names, tuple(skipped), notes)
    reason = f"graded {best.path}"
    if len(cands) > 1:
        reason += f" (best of {len(cands)} candidates)"
    if best.note:
        reason += f"; {best.note}"
    return Pick(best.path, best.data, digest, reason, False, names, tuple(skipped), notes)


def _content_score(
    name: str,
    data: bytes,
    name_re: re.Pattern[str],
    marker: bytes,
    other_names: list[re.Pattern[str]],
    other_markers: list[bytes],
) -> int:
    """What a file's name and content say of it being this exercise's shader."""
    score = 8 if _SHADER_HINT.search(data) else 0
    if name_re.search(name):
        score += 6
    elif any(r.search(name) for r in other_names):
        score -= 12
    if re.search(marker, data):
        score += 4
    elif any(re.search(m, data) for m in other_markers):
        score -= 6
    if _BACKUP_WORDS.search(PurePosixPath(name).stem):
        score -= 2
    return score


def _from_pdf(
    f: StudentFile, student: str, exercise: str
) -> tuple[list[pdfsource.Found], str, tuple[str, ...]]:
    """The shaders in a PDF upload (grader.batch.pdfsource), why none, and what the report
    says of the PDF."""
    if f.size > pdfsource.MAX_PDF_BYTES:
        return [], f"is {_fmt_size(f.size)}, larger than the PDF limit", ()
    try:
        data = f.read(pdfsource.MAX_PDF_BYTES + 1)
    except (ReadLimitExceeded, OSError) as exc:
        return [], f"was not read: {exc}", ()
    if len(data) > pdfsource.MAX_PDF_BYTES:
        return [], "is larger than the PDF limit", ()
    found, facts, why = pdfsource.read_pdf_isolated(
        data, file=f.path, student=student, templates=_templates(exercise)
    )
    said = facts.notes(PurePosixPath(f.path).name) if facts else ()
    return found, why, said


@functools.cache
def _templates(exercise: str) -> list[tuple[str, str]]:
    """The exercise's templates with the function a snippet replaces: main, the effect's PS
    (read once per process, not once per PDF of a batch)."""
    from grader.hlsl.effect import preprocess
    from grader.references import template_file

    out = [(template_file(exercise).read_text(encoding="utf-8"), "main")]
    fx = template_file(exercise, "hlsl")
    if fx.is_file():
        text = fx.read_text(encoding="utf-8")
        entry = preprocess(text).technique_entry
        if entry:
            out.append((text, entry))
    return out


def _nothing_usable(sub: Upload, skipped: list[tuple[str, str]]) -> str:
    found = ", ".join(f.path for f in sub.files[:12]) + (" …" if len(sub.files) > 12 else "")
    near = [(p, why) for p, why in skipped if why != "is not a shader file type"]
    if not near:
        return f"no {_WANTED} file in the submission; found: {found}"
    why = "; ".join(f"{p} {w}" for p, w in near[:6])
    return f"no usable shader in the submission: {why}"
