"""The shader inside a PDF submission: the lab's deliverable is a PDF report.

In order: shader files attached to the PDF (``shader-grader report`` attaches them); else a
whole shader in the PDF's text (``#version`` to the end of ``main``, or an effect file up to
its last technique); else a snippet holding only the lab's function (``main``, or the effect's
pixel shader by the template's name), spliced into the template in place of that function.
Each says how it was found, for the report. Untrusted input: the file's size and the pages
read are bounded, and any failure of the PDF reader is "no shader", never a crash.
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass

#: Larger PDFs are not opened (a report with many screenshots is a few MB).
MAX_PDF_BYTES = 40 * 1024 * 1024
#: Pages whose text is read; a lab report has a handful.
MAX_PAGES = 60
#: Attachments larger than this are not shaders.
MAX_ATTACHMENT_BYTES = 256 * 1024
SHADER_NAMES = re.compile(r"\.(frag|glsl|fs|fx|hlsl|fxh|ps|txt|shader)$", re.I)
_NAMING_RULE = re.compile(r"^VO-V1-[A-Za-z]+", re.I)
#: Typography that PDF producers put in code: back to what a compiler reads.
_TYPOGRAPHY = str.maketrans(
    {"\u2212": "-", "\u2013": "-", "\u2018": "'", "\u2019": "'", "\u201c": '"', "\u201d": '"',
     "\u00a0": " ", "\ufb01": "fi", "\ufb02": "fl", "\u2217": "*"}
)  # fmt: skip


@dataclass(frozen=True)
class Found:
    name: str
    data: bytes
    how: str  # "attachment", "text", "snippet"
    note: str  # one line for the report


@dataclass(frozen=True)
class PdfFacts:
    """What the report says about the PDF itself (the handout's rules)."""

    pages: int
    pictures: int
    follows_naming_rule: bool
    expected_name: str | None

    def notes(self, file: str) -> tuple[str, ...]:
        out = []
        if not self.follows_naming_rule:
            want = self.expected_name or "VO-V1-<ImePrezime>.pdf"
            out.append(f"the PDF {file} is not named as the handout asks ({want})")
        if self.pictures < 2:
            out.append(
                f"the PDF {file} has {self.pictures} picture(s); the handout asks for pictures "
                "of each scene before and after"
            )
        return tuple(out)


#: A PDF is read in a child process within this many seconds and this much memory: a crafted
#: file (nested objects, a compressed stream that expands to gigabytes) costs one student's
#: "needs a person", never the batch.
READ_SECONDS = 30.0
READ_MEMORY = 1 << 30


def read_pdf_isolated(
    data: bytes, *, file: str, student: str, templates: list[tuple[str, str]]
) -> tuple[list[Found], PdfFacts | None, str]:
    """``read_pdf`` in a one-shot worker, bounded in time and memory."""
    import base64

    from grader import worker

    try:
        answer = worker.run_in_child(
            read_pdf_child,
            {
                "data_b64": base64.b64encode(data).decode("ascii"),
                "file": file,
                "student": student,
                "templates": [list(t) for t in templates],
            },
            timeout=READ_SECONDS,
        )
    except worker.ChildTimeout:
        return [], None, f"took longer than {READ_SECONDS:g} s to read as a PDF: not graded"
    except worker.ChildFailed:
        return [], None, "cannot be read as a PDF (reading it failed: damaged, or too large)"
    found = [
        Found(f["name"], base64.b64decode(f["data_b64"]), f["how"], f["note"])
        for f in answer["found"]
    ]
    facts = PdfFacts(**answer["facts"]) if answer["facts"] else None
    return found, facts, str(answer["why"])


def read_pdf_child(
    *, data_b64: str, file: str, student: str, templates: list[list[str]]
) -> dict[str, object]:
    """In the worker: ``read_pdf`` with the memory bounded, as JSON."""
    import base64
    import dataclasses
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (READ_MEMORY, READ_MEMORY))
    found, facts, why = read_pdf(
        base64.b64decode(data_b64),
        file=file,
        student=student,
        templates=[(t, e) for t, e in templates],
    )
    return {
        "found": [
            {
                "name": f.name,
                "data_b64": base64.b64encode(f.data).decode("ascii"),
                "how": f.how,
                "note": f.note,
            }
            for f in found
        ],
        "facts": dataclasses.asdict(facts) if facts else None,
        "why": why,
    }


def expected_file_name(student: str) -> str | None:
    from grader.errors import UsageError
    from grader.labreport import report_file_name

    try:
        return report_file_name(student)
    except UsageError:
        return None


def read_pdf(
    data: bytes, *, file: str, student: str, templates: list[tuple[str, str]]
) -> tuple[list[Found], PdfFacts | None, str]:
    """The shaders found in a PDF, what the PDF says of the handout's rules, and why nothing
    was found (empty when something was). The PDF is parsed once; a snippet is tried against
    each (template, function) in turn: the GLSL template's main, the effect's pixel shader."""
    try:
        import logging

        from pypdf import PdfReader

        logging.getLogger("pypdf").setLevel(logging.CRITICAL)  # a damaged file is our finding
        reader = PdfReader(io.BytesIO(data))
        pages = list(reader.pages[:MAX_PAGES])
        pictures = sum(_images(p) for p in pages)
        attachments = _attachments(reader)
        text = "\n".join(_page_text(p) for p in pages)
    except Exception:  # any damage to the file is the student's: "no shader"
        return [], None, "cannot be read as a PDF (it is damaged, or not a PDF)"
    expected = expected_file_name(student) if student else None
    stem = file.rsplit("/", 1)[-1]
    follows = stem.lower() == expected.lower() if expected else bool(_NAMING_RULE.match(stem))
    facts = PdfFacts(len(pages), pictures, follows, expected)
    found = [
        Found(name, blob, "attachment", f"the shader {name} attached to the PDF {stem}")
        for name, blob in attachments
        if SHADER_NAMES.search(name) and len(blob) <= MAX_ATTACHMENT_BYTES
    ]
    if found:
        return found, facts, ""
    whole = whole_shader(text)
    if whole:
        return (
            [Found(stem, whole.encode(), "text", f"the shader in the text of the PDF {stem}")],
            facts,
            "",
        )
    for template, entry in templates:
        snippet = spliced_snippet(text, template=template, entry=entry)
        if snippet:
            note = (
                f"the PDF {stem} holds only the function {entry}(); it was put into the "
                "template in place of the template's own and graded so"
            )
            return [Found(stem, snippet.encode(), "snippet", note)], facts, ""
    why = f"the PDF {stem} ({len(pages)} pages) holds no shader code, as text or attached"
    return [], facts, why


def _images(page: object) -> int:
    try:
        return len(page.images)  # type: ignore[attr-defined]
    except Exception:
        return 0


def _attachments(reader: object) -> list[tuple[str, bytes]]:
    try:
        found = reader.attachments  # type: ignore[attr-defined]
        return [(str(name), bytes(blobs[0])) for name, blobs in found.items() if blobs]
    except Exception:
        return []


def _page_text(page: object) -> str:
    try:
        return str(page.extract_text() or "")  # type: ignore[attr-defined]
    except Exception:
        return ""


def clean(text: str) -> str:
    """Code as a PDF's text layer gives it back: typography undone, listing numbers dropped
    when most lines carry one."""
    text = text.translate(_TYPOGRAPHY)
    lines = text.splitlines()
    numbered = [ln for ln in lines if re.match(r"^\s*\d{1,4}\s", ln)]
    if lines and len(numbered) > 0.6 * len([ln for ln in lines if ln.strip()]):
        lines = [re.sub(r"^\s*\d{1,4}(\s|$)", "", ln) for ln in lines]
    return "\n".join(lines)


def _block_end(text: str, start: int) -> int | None:
    """The index after the ``}`` that closes the first ``{`` at or after ``start``."""
    depth = 0
    opened = False
    for k in range(start, len(text)):
        ch = text[k]
        if ch == "{":
            depth += 1
            opened = True
        elif ch == "}" and opened:
            depth -= 1
            if depth == 0:
                return k + 1
    return None


def whole_shader(text: str) -> str | None:
    """A complete GLSL shader (``#version`` to the end of ``main``) or effect file (from its
    first declaration to the end of its last technique) in the text."""
    text = clean(text)
    m = re.search(r"#\s*version\s+\d+", text)
    if m:
        main = re.search(r"\bvoid\s+main\s*\(\s*(void)?\s*\)", text[m.start() :])
        if main:
            end = _block_end(text, m.start() + main.end())
            if end:
                return text[m.start() : end].strip() + "\n"
    techniques = list(re.finditer(r"\btechnique(10|11)?\s+\w+", text))
    if techniques and re.search(r"compile\s+ps_\d", text):
        first = re.search(
            r"^\s*(float4x4|float3|float4|float|texture|sampler|struct|uniform|cbuffer|Texture2D)\b",
            text,
            re.M,
        )
        end = _block_end(text, techniques[-1].end())
        if first and end and first.start() < techniques[-1].start():
            return text[first.start() : end].strip() + "\n"
    return None


def _function(text: str, name: str) -> tuple[int, int] | None:
    """Where the definition of ``name`` (its return type to its closing brace) is."""
    m = re.search(
        rf"^[ \t]*[A-Za-z_]\w*[ \t]+{re.escape(name)}\s*\([^;{{()]*\)[^;{{()]*\{{", text, re.M
    )
    if not m:
        return None
    end = _block_end(text, m.start())
    return (m.start(), end) if end else None


def spliced_snippet(text: str, *, template: str, entry: str) -> str | None:
    """The template with its ``entry`` function replaced by the one in ``text``."""
    found = _function(clean(text), entry)
    mine = _function(template, entry)
    if not found or not mine:
        return None
    body = clean(text)[found[0] : found[1]]
    return template[: mine[0]] + body + template[mine[1] :]
