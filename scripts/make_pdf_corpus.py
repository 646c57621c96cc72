"""(Re)make tests/corpus/pdf/: PDF submissions, each with its expected verdict in its metadata.

    .venv/bin/python scripts/make_pdf_corpus.py

Three producers, as students' PDFs come: `shader-grader report` (fpdf2, shaders attached),
a word processor or LaTeX (here matplotlib's PDF backend: the code as typeset text, a LaTeX
listing with its line numbers), and a scanner (Pillow: a page with no text). The expectation
is the PDF's Keywords, ``exercise: …; expect: pass|fail; fails: …; source: …; status: …``,
written here before the grader reads them (tests/test_corpus_pdf.py).
"""

from __future__ import annotations

import re
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

OUT = ROOT / "tests" / "corpus" / "pdf"
REFS = ROOT / "grader" / "data" / "reference_shaders"
SM_MISTAKE = ROOT / "tests" / "corpus" / "shadow-mapping" / "fail_huge_bias.frag"
NM_MISTAKE = ROOT / "examples" / "normal-mapping" / "no_tbn.frag"


def function(text: str, name: str) -> str:
    m = re.search(rf"^\w+\s+{name}\s*\(", text, re.M)
    assert m, name
    depth, start = 0, text.index("{", m.start())
    for k in range(start, len(text)):
        depth += {"{": 1, "}": -1}.get(text[k], 0)
        if depth == 0:
            return text[m.start() : k + 1]
    raise ValueError(name)


def typeset(path: Path, title: str, code: str, *, numbered: bool = False) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_pdf import PdfPages

    if numbered:  # a LaTeX listing: line numbers in the margin
        code = "\n".join(f"{i:>3} {line}" for i, line in enumerate(code.splitlines(), 1))
    with PdfPages(path) as pages:
        fig = plt.figure(figsize=(8.27, 11.69))
        fig.text(0.05, 0.97, title, fontsize=14, va="top")
        fig.text(0.05, 0.93, code, family="monospace", fontsize=6, va="top")
        pages.savefig(fig)
        plt.close(fig)


def scanned(path: Path) -> None:
    from PIL import Image, ImageDraw

    img = Image.new("RGB", (620, 877), (250, 250, 245))
    ImageDraw.Draw(img).rectangle((60, 80, 560, 380), outline=(90, 90, 90), width=3)
    img.save(path, "PDF", resolution=72)


def stamp(path: Path, keywords: str) -> None:
    """The expectation into the PDF's Keywords (every producer's PDF the same way)."""
    from pypdf import PdfReader, PdfWriter

    writer = PdfWriter(clone_from=PdfReader(path))
    writer.add_metadata({"/Keywords": keywords})
    with path.open("wb") as fh:
        writer.write(fh)


def main() -> None:
    from grader import api

    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.glob("*.pdf"):
        old.unlink()
    sm = (REFS / "shadow_mapping.frag").read_text()
    nm = (REFS / "normal_mapping_blinn.frag").read_text()
    fx = (REFS / "shadow_mapping.fx").read_text()
    cases: dict[str, str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        made = api.lab_report(
            out=Path(tmp), name="Ivana Horvat", shadow=REFS / "shadow_mapping.frag"
        )
        (OUT / "report_attached_pass.pdf").write_bytes(made.read_bytes())
        cases["report_attached_pass.pdf"] = (
            "exercise: shadow-mapping; expect: pass; source: attachment"
        )
        made = api.lab_report(out=Path(tmp), name="Marko Marić", normal=NM_MISTAKE)
        (OUT / "report_attached_no_tbn.pdf").write_bytes(made.read_bytes())
        cases["report_attached_no_tbn.pdf"] = (
            "exercise: normal-mapping; expect: fail; fails: normal_map; source: attachment"
        )
    typeset(OUT / "wordprocessor_whole_pass.pdf", "Izvještaj: sjene", sm)
    cases["wordprocessor_whole_pass.pdf"] = "exercise: shadow-mapping; expect: pass; source: text"
    typeset(
        OUT / "latex_listing_huge_bias.pdf",
        "Laboratorijska vježba 1",
        SM_MISTAKE.read_text(),
        numbered=True,
    )
    cases["latex_listing_huge_bias.pdf"] = (
        "exercise: shadow-mapping; expect: fail; fails: shadows_present, shadow_placement; source: text"
    )
    typeset(OUT / "snippet_main_pass.pdf", "Promijenjeni main()", function(nm, "main"))
    cases["snippet_main_pass.pdf"] = "exercise: normal-mapping; expect: pass; source: snippet"
    typeset(OUT / "snippet_hlsl_ps_pass.pdf", "Pixel shader (HLSL)", function(fx, "PS"))
    cases["snippet_hlsl_ps_pass.pdf"] = "exercise: shadow-mapping; expect: pass; source: snippet"
    scanned(OUT / "scanned_no_code.pdf")
    cases["scanned_no_code.pdf"] = (
        "exercise: shadow-mapping; expect: fail; status: invalid_input; source: none"
    )
    for name, keywords in cases.items():
        stamp(OUT / name, keywords)
        print(f"wrote {OUT / name} ({(OUT / name).stat().st_size / 1e3:.0f} KB): {keywords}")


if __name__ == "__main__":
    main()
