"""The student's lab report: the PDF the handout asks for, named ``VO-V1-<ImePrezime>.pdf``.

Per exercise: the template (before) and the student's shader (after) at the poses where the
reference differs most from the template (the highlight on the turned cube; the logo's shadow
on floor and wall), the changed code as a diff against the template with the student's line
numbers, the grader's checks and diagnoses in short, and headed sections for the student's own
explanations (from ``--notes`` Markdown, else visible placeholders). The shader files are
embedded as PDF attachments, so the TA's batch grades the PDF itself (grader.batch.pdfsource).

The renders and the grading run in a one-shot worker (the student's code is untrusted); the
PDF is written here with fpdf2 (pure Python, embeds a subset of a Unicode TrueType font, writes
attachments) and the bundled DejaVu fonts, which have č ć đ š ž.
"""

from __future__ import annotations

import base64
import datetime
import difflib
import re
import unicodedata
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any

from grader import __version__, paths
from grader.errors import GraderError, UsageError
from grader.report.model import Report

#: How many poses of each exercise are shown, before and after.
SHOWN_POSES = 2
FONTS = {
    "": "DejaVuSans.ttf",
    "B": "DejaVuSans-Bold.ttf",
}
MONO = "DejaVuSansMono.ttf"
EXERCISE_TITLES = {"normal-mapping": "Normal mapping", "shadow-mapping": "Shadow mapping"}
#: The explanations the handout asks for: (key, heading, what the placeholder asks).
SECTIONS = {
    "normal-mapping": [
        ("normal", "Explanation", "what you changed in the shader and why it works"),
    ],
    "shadow-mapping": [
        ("shadow", "Explanation", "what you changed in the shader and why it works"),
        (
            "jagged",
            "Why the shadow edges look jagged",
            "why the edges of the shadows are jagged (the shadow map's resolution: one texel "
            "seen from the light covers many pixels seen from the camera)",
        ),
    ],
}
#: Words that file a notes heading under a section (English and Croatian), checked in order.
HEADING_WORDS = (
    ("jagged", ("jagged", "edge", "alias", "nazubl", "rub", "stepen")),
    ("advanced", ("advanced", "napredn", "wall", "zid")),
    ("normal", ("normal", "neravn", "bump")),
    ("shadow", ("shadow", "sjen")),
    ("description", ("description", "opis", "uvod", "introduction", "summary", "sažetak")),
)


# -- names ---------------------------------------------------------------------------------

_FOLD = str.maketrans({"đ": "d", "Đ": "D", "ß": "ss", "ł": "l", "Ł": "L"})


def report_file_name(student: str) -> str:
    """The handout's name: ``VO-V1-`` and the name without spaces, č ć đ š ž folded to c c d s
    z (the text of the report keeps them)."""
    folded = unicodedata.normalize("NFKD", student.translate(_FOLD))
    ascii_only = "".join(c for c in folded if c.isascii() and (c.isalnum() or c in "-_"))
    if not ascii_only:
        raise UsageError(f"--name {student!r} has no letters to name the file with")
    return f"VO-V1-{ascii_only}.pdf"


# -- what the worker measures ----------------------------------------------------------------


def collect_child(*, text: str, name: str, language: str, exercise: str) -> dict[str, Any]:
    """In a one-shot worker: grade the shader, and render the template and the shader at the
    poses where the reference differs most from the template (PNG, base64)."""

    import numpy as np

    from grader import images
    from grader.engine import Grader
    from grader.frontend import prepare
    from grader.references import template_file
    from grader.render import Renderer, ShaderBuildError
    from grader.settings import PICTURE_SIZE, Settings
    from grader.shaders import CompileFailure
    from grader.submission import load

    sub = load(data=text.encode("utf-8"), name=name, language=language)
    grader = Grader(Settings(exercise=exercise))
    report = grader.grade(source=text.encode("utf-8"), submission=name).report
    fixed = grader.fixed()
    reference = next(iter(fixed.refs.values()))
    shown = [p for p in grader.canonical if not p.private]

    def effect(pose: Any) -> float:
        key = ("full", pose.name)
        return float(np.abs(reference[key] - fixed.template[key]).mean())

    poses = sorted(sorted(shown, key=effect, reverse=True)[:SHOWN_POSES], key=shown.index)
    big = Renderer(grader.ctx, grader.scene, size=PICTURE_SIZE)
    try:
        before_prog = big.own_program(template_file(exercise))
        after_prog = None
        try:
            prepared = prepare(sub, exercise=exercise, entry=None)
            after_prog = big.program(prepared.glsl)
        except (CompileFailure, ShaderBuildError, GraderError):
            prepared = None
        shots = []
        for pose in poses:
            before = images.to_png_bytes(big.render(before_prog, pose))
            after = None
            if after_prog is not None and prepared is not None:
                img = big.render(
                    after_prog, pose, d3d=prepared.d3d, samplers=prepared.sampler_states
                )
                after = base64.b64encode(images.to_png_bytes(img)).decode("ascii")
            shots.append(
                {
                    "pose": pose.name,
                    "before": base64.b64encode(before).decode("ascii"),
                    "after": after,
                }
            )
    finally:
        big.release()
        grader.close()
    return {"report": report.to_json(), "shots": shots}


@dataclass(frozen=True)
class Shot:
    pose: str
    before: bytes
    after: bytes | None  # None: the shader does not render


@dataclass(frozen=True)
class Part:
    """One exercise of the report."""

    exercise: str
    file: Path
    source: bytes
    text: str
    language: str
    template: str
    report: Report
    shots: tuple[Shot, ...] = field(default=())


def collect(path: Path, exercise: str, *, timeout: float = 180.0) -> Part:
    """Grade and picture one of the student's files (in a one-shot worker)."""
    from grader import worker
    from grader.references import template_file
    from grader.submission import SubmissionError, load, read_bytes

    try:
        source = read_bytes(path)  # attached to the PDF as handed in
        sub = load(data=source, name=path.name)
    except SubmissionError as exc:
        raise UsageError(f"{path}: {exc}") from None
    try:
        answer = worker.run_in_child(
            collect_child,
            {"text": sub.text, "name": path.name, "language": sub.language, "exercise": exercise},
            timeout=timeout,
        )
    except worker.ChildTimeout:
        raise UsageError(f"{path}: rendering took longer than {timeout:.0f} s") from None
    except worker.ChildFailed as exc:
        raise GraderError(f"{path}: the report's renders failed: {exc}") from exc
    return Part(
        exercise=exercise,
        file=path,
        source=source,
        text=sub.text,
        language=sub.language,
        template=template_file(exercise, sub.language).read_text(encoding="utf-8"),
        report=Report.from_json(answer["report"]),
        shots=tuple(
            Shot(
                s["pose"],
                base64.b64decode(s["before"]),
                base64.b64decode(s["after"]) if s["after"] else None,
            )
            for s in answer["shots"]
        ),
    )


# -- the student's notes -------------------------------------------------------------------


def parse_notes(text: str) -> dict[str, list[tuple[str, str]]]:
    """Markdown notes by section key: [(the student's own heading, its text)]. A heading names
    the section by its words (English or Croatian); text under no known heading is kept under
    "other" with its heading."""
    out: dict[str, list[tuple[str, str]]] = {}
    heading, lines = "", list[str]()

    def flush() -> None:
        body = "\n".join(lines).strip()
        if not body and not heading:
            return
        low = heading.lower()
        key = next(
            (k for k, words in HEADING_WORDS if any(w in low for w in words)),
            "description" if not heading else "other",
        )
        out.setdefault(key, []).append((heading, body))

    for line in text.splitlines():
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            flush()
            heading, lines = m.group(1), []
        else:
            lines.append(line)
    flush()
    return out


# -- the PDF ---------------------------------------------------------------------------------

_COLOURS = (
    ("Comment", (110, 110, 110)),
    ("Keyword.Type", (0, 110, 110)),
    ("Keyword", (0, 0, 170)),
    ("Name.Builtin", (0, 110, 110)),
    ("Literal.Number", (150, 60, 0)),
    ("Literal.String", (150, 60, 0)),
    ("Comment.Preproc", (120, 0, 120)),
)


def _colour(tokentype: Any) -> tuple[int, int, int]:
    name = str(tokentype).removeprefix("Token.")
    best = (0, 0, 0)
    length = -1
    for prefix, rgb in _COLOURS:
        if (name == prefix or name.startswith(prefix + ".")) and len(prefix) > length:
            best, length = rgb, len(prefix)
    return best


@dataclass(frozen=True)
class DiffLine:
    kind: str  # " " context, "+" the student's, "-" the template's, "…" a gap
    number: int | None  # the line in the student's file
    text: str


def _code_lines(text: str) -> list[tuple[int, str, str]]:
    """(line number, the line, its code with comments and spacing normalised) of every line
    that holds code: a changed comment or alignment is not a change of the shader."""
    from grader.shaders import strip_comments

    lines = text.splitlines()
    code = strip_comments(text).splitlines()
    out = []
    for i, line in enumerate(lines):
        key = " ".join(code[i].split()) if i < len(code) else ""
        if key:
            out.append((i + 1, line, key))
    return out


def code_diff(template: str, student: str, *, context: int = 2) -> list[DiffLine]:
    """The student's changes to the template's code: their lines with their numbers, the
    template's removed lines without, a gap marker between hunks. Comment-only lines and
    spacing are left out of the comparison."""
    a, b = _code_lines(template), _code_lines(student)
    keys_a, keys_b = [k for *_, k in a], [k for *_, k in b]
    matcher = difflib.SequenceMatcher(None, keys_a, keys_b, autojunk=False)
    out: list[DiffLine] = []
    for group in matcher.get_grouped_opcodes(context):
        if out:
            out.append(DiffLine("…", None, ""))
        for tag, i1, i2, j1, j2 in group:
            if tag == "equal":
                out += [DiffLine(" ", b[j][0], b[j][1]) for j in range(j1, j2)]
                continue
            out += [DiffLine("-", None, a[i][1]) for i in range(i1, i2)]
            out += [DiffLine("+", b[j][0], b[j][1]) for j in range(j1, j2)]
    return out


class _Pdf:
    """fpdf2 with our fonts and the few layouts the report uses."""

    def __init__(self, title: str) -> None:
        from fpdf import FPDF

        fonts = paths.DATA / "fonts"
        pdf = FPDF(format="A4")
        pdf.set_margins(18, 16, 18)
        pdf.set_auto_page_break(True, margin=16)
        for style, file in FONTS.items():
            pdf.add_font("Sans", style, str(fonts / file))
        pdf.add_font("Mono", "", str(fonts / MONO))
        pdf.set_title(title)
        pdf.set_creator(f"shader-grader {__version__}")
        self.pdf = pdf

    @property
    def width(self) -> float:
        return float(self.pdf.epw)

    def heading(self, text: str, level: int = 1, *, keep: float = 0.0) -> None:
        """``keep``: millimetres of what follows that must fit under it on the same page."""
        pdf = self.pdf
        size = {0: 17, 1: 14, 2: 11.5}[level]
        if pdf.will_page_break(size * 2 + keep):
            pdf.add_page()
        pdf.ln(3 if level else 0)
        pdf.set_font("Sans", "B", size)
        pdf.set_text_color(20, 40, 90)
        pdf.multi_cell(0, size * 0.5, text, new_x="LMARGIN", new_y="NEXT")
        pdf.set_text_color(0, 0, 0)
        pdf.ln(1.5)

    def paragraph(
        self, text: str, size: float = 10, colour: tuple[int, int, int] = (0, 0, 0)
    ) -> None:
        pdf = self.pdf
        pdf.set_font("Sans", "", size)
        pdf.set_text_color(*colour)
        pdf.multi_cell(0, size * 0.5, text, markdown=True, new_x="LMARGIN", new_y="NEXT")
        pdf.set_text_color(0, 0, 0)
        pdf.ln(1)

    def markdown(self, text: str) -> None:
        """The student's own Markdown: paragraphs, bullets, fenced code."""
        code: list[str] | None = None
        para: list[str] = []

        def flush() -> None:
            if para:
                self.paragraph(" ".join(s.strip() for s in para))
                para.clear()

        for line in text.splitlines():
            if line.strip().startswith("```"):
                if code is None:
                    flush()
                    code = []
                else:
                    self.code([DiffLine(" ", None, c) for c in code], language="glsl")
                    code = None
                continue
            if code is not None:
                code.append(line)
            elif not line.strip():
                flush()
            elif re.match(r"^\s*[-*]\s+", line):
                flush()
                self.paragraph("•  " + re.sub(r"^\s*[-*]\s+", "", line))
            else:
                para.append(line)
        if code:
            self.code([DiffLine(" ", None, c) for c in code], language="glsl")
        flush()

    def placeholder(self, asks: str) -> None:
        pdf = self.pdf
        pdf.set_fill_color(255, 246, 204)
        pdf.set_draw_color(220, 180, 60)
        pdf.set_font("Sans", "", 10)
        pdf.set_text_color(120, 80, 0)
        pdf.multi_cell(
            0, 6, f"[To be written: {asks}.]", border=1, fill=True, new_x="LMARGIN", new_y="NEXT"
        )
        pdf.set_text_color(0, 0, 0)
        pdf.ln(2)

    def pictures(self, shots: tuple[Shot, ...], titles: tuple[str, str]) -> None:
        pdf = self.pdf
        w = (self.width - 6) / 2
        for shot in shots:
            if pdf.will_page_break(w + 12):
                pdf.add_page()
            y = pdf.get_y()
            x0 = pdf.l_margin
            pdf.image(BytesIO(shot.before), x=x0, y=y, w=w, h=w)
            if shot.after is not None:
                pdf.image(BytesIO(shot.after), x=x0 + w + 6, y=y, w=w, h=w)
            else:
                pdf.set_xy(x0 + w + 6, y + w / 2 - 3)
                pdf.set_font("Sans", "", 10)
                pdf.cell(w, 6, "(the shader does not compile)", align="C")
            pdf.set_xy(x0, y + w + 1)
            pdf.set_font("Sans", "", 8.5)
            pdf.set_text_color(70, 70, 70)
            pdf.cell(w, 4.5, f"{titles[0]} · pose {shot.pose}", align="C")
            pdf.cell(6, 4.5, "")
            pdf.cell(
                w, 4.5, f"{titles[1]} · pose {shot.pose}", align="C", new_x="LMARGIN", new_y="NEXT"
            )
            pdf.set_text_color(0, 0, 0)
            pdf.ln(3)

    def code(self, lines: list[DiffLine], *, language: str) -> None:
        from pygments import lex
        from pygments.lexers import GLShaderLexer, HLSLShaderLexer

        pdf = self.pdf
        lexer = HLSLShaderLexer() if language == "hlsl" else GLShaderLexer()
        size, h = 7.4, 3.4
        pdf.set_font("Mono", "", size)
        gutter = pdf.get_string_width("0000 + ")
        room = self.width - gutter
        fills = {"+": (224, 245, 224), "-": (252, 228, 228)}
        for line in lines:
            if pdf.will_page_break(h):
                pdf.add_page()
                pdf.set_font("Mono", "", size)
            x0, y = pdf.l_margin, pdf.get_y()
            if line.kind in fills:
                pdf.set_fill_color(*fills[line.kind])
                pdf.rect(x0, y, self.width, h, style="F")
            pdf.set_text_color(140, 140, 140)
            if line.kind == "…":
                pdf.cell(gutter, h, "   ...", new_x="LMARGIN", new_y="NEXT")
                continue
            num = f"{line.number:>4}" if line.number is not None else "    "
            pdf.cell(gutter, h, f"{num} {line.kind if line.kind != ' ' else ' '} ")
            used = 0.0
            text = line.text.expandtabs(4)
            for tokentype, value in lex(text, lexer):
                value = value.rstrip("\n")
                if not value:
                    continue
                wv = pdf.get_string_width(value)
                if used + wv > room:
                    keep = max(int(len(value) * (room - used) / max(wv, 1e-6)) - 1, 0)
                    value = value[:keep] + "…"
                    wv = pdf.get_string_width(value)
                pdf.set_text_color(*(_colour(tokentype) if line.kind != "-" else (150, 60, 60)))
                pdf.cell(wv, h, value)
                used += wv
                if used >= room:
                    break
            pdf.set_text_color(0, 0, 0)
            pdf.set_xy(x0, y + h)
        pdf.ln(2)

    def checks(self, report: Report) -> None:
        pdf = self.pdf
        if report.status != "graded":
            self.paragraph(f"Not graded ({report.status}): {report.message or ''}", 9.5)
            return
        for c in report.checks:
            if pdf.will_page_break(10):
                pdf.add_page()
            mark, rgb = ("✓", (0, 120, 0)) if c.passed else ("✗", (180, 0, 0))
            pdf.set_font("Sans", "B", 9)
            pdf.set_text_color(*rgb)
            pdf.cell(6, 4.6, mark)
            pdf.set_text_color(0, 0, 0)
            title = f"{c.title}  ({c.score:g}/{c.max_score:g})"
            pdf.cell(0, 4.6, title, new_x="LMARGIN", new_y="NEXT")
            pdf.set_font("Sans", "", 8.5)
            pdf.set_text_color(90, 90, 90)
            pdf.set_x(pdf.l_margin + 6)
            pdf.multi_cell(0, 4.2, c.message, new_x="LMARGIN", new_y="NEXT")
            pdf.set_text_color(0, 0, 0)
            pdf.ln(0.6)
        for d in report.diagnoses:
            self.paragraph(f"**Likely mistake: {d.title}.** {d.hint}", 9)

    def attach(self, name: str, data: bytes, what: str) -> None:
        self.pdf.embed_file(bytes=data, basename=name, desc=what)

    def output(self) -> bytes:
        return bytes(self.pdf.output())


def write_pdf(
    parts: list[Part],
    *,
    student: str,
    notes: str = "",
    advanced: Path | None = None,
    out: Path,
) -> Path:
    """The report PDF in the folder ``out``, named by the handout's rule; returns its path."""
    sections = parse_notes(notes)
    doc = _Pdf(f"VO Lab 1 — {student}")
    pdf = doc.pdf
    pdf.add_page()
    doc.heading("Virtual Environments — Lab 1: normal mapping and shadow mapping", 0)
    doc.paragraph(
        f"**{student}** · {datetime.date.today().isoformat()} · made with shader-grader "
        f"{__version__}; the shader files are attached to this PDF",
        10,
        (60, 60, 60),
    )
    doc.heading("Description of the work")
    _own(doc, sections, "description", "a short description of what you did in both exercises")
    for n, part in enumerate(parts, start=1):
        r = part.report
        doc.heading(f"{n}. {EXERCISE_TITLES[part.exercise]}: {part.file.name}")
        verdict = "passed" if r.passed else "not passed"
        doc.paragraph(
            f"The grader's check: {r.score:g}/{r.max_score:g}, {verdict}.", 10, (60, 60, 60)
        )
        doc.heading("Before and after", 2, keep=(doc.width - 6) / 2 + 8)
        doc.pictures(part.shots, ("Before (the template)", "After (this shader)"))
        doc.heading("The changed code", 2)
        lines = code_diff(part.template, part.text)
        if lines:
            doc.paragraph(
                "Against the template; green lines are this shader's (numbered as in the "
                "file), red ones the template's that it replaced.",
                8.5,
                (90, 90, 90),
            )
            doc.code(lines, language=part.language)
        else:
            doc.paragraph("The file is the unchanged template.", 9.5)
        doc.heading("The grader's checks", 2)
        doc.checks(r)
        for key, heading, asks in SECTIONS[part.exercise]:
            doc.heading(heading, 2)
            _own(doc, sections, key, asks)
        doc.attach(part.file.name, part.source, f"{EXERCISE_TITLES[part.exercise]} shader")
    if advanced is not None or sections.get("advanced"):
        doc.heading("Advanced task: a wall with a normal map from a photo")
        _own(doc, sections, "advanced", "the wall, the photo and its normal map, with and without")
        if advanced is not None:
            for img in sorted(advanced.iterdir()):
                if img.suffix.lower() in (".png", ".jpg", ".jpeg"):
                    w = doc.width * 0.7
                    if pdf.will_page_break(w * 0.8):
                        pdf.add_page()
                    pdf.image(str(img), w=w, x=pdf.l_margin + (doc.width - w) / 2)
                    doc.paragraph(img.name, 8.5, (70, 70, 70))
    for heading, body in sections.get("other", []):
        doc.heading(heading)
        doc.markdown(body)
    target = out / report_file_name(student)
    out.mkdir(parents=True, exist_ok=True)
    target.write_bytes(doc.output())
    return target


def _own(doc: _Pdf, sections: dict[str, list[tuple[str, str]]], key: str, asks: str) -> None:
    texts = [body for _, body in sections.get(key, []) if body.strip()]
    if not texts:
        doc.placeholder(asks)
    for body in texts:
        doc.markdown(body)
