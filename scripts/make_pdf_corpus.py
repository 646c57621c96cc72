"""(Re)make tests/corpus/pdf/: PDF submissions, each with its expected verdict in its metadata.

    .venv/bin/python scripts/make_pdf_corpus.py

Three producers, as students' PDFs come: `shader-grader report` (fpdf2, shaders attached),
a word processor or LaTeX (here matplotlib's PDF backend: the code as typeset text, a LaTeX
listing with its line numbers), and a scanner (Pillow: a page with no text). The expectation
is the PDF's Keywords, ``exercise: …; expect: pass|fail; fails: …; source: …; status: …``,
written here before the grader reads them (tests/test_corpus_pdf.py).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
for folder in (ROOT, ROOT / "tests"):  # the grader, and the PDF makers the tests share
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))

from pdfmakers import function, scanned, typeset  # noqa: E402

OUT = ROOT / "tests" / "corpus" / "pdf"
REFS = ROOT / "grader" / "data" / "reference_shaders"
SM_MISTAKE = ROOT / "tests" / "corpus" / "shadow-mapping" / "fail_huge_bias.frag"
NM_MISTAKE = ROOT / "examples" / "normal-mapping" / "no_tbn.frag"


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
