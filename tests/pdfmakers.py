"""PDFs as students' other tools make them, for the PDF tests and scripts/make_pdf_corpus.py:
a word processor or LaTeX (matplotlib's PDF backend: the code as typeset text) and a scanner
(Pillow: a page with no text)."""

from __future__ import annotations

import re
from pathlib import Path


def typeset(path: Path, title: str, code: str, *, numbered: bool = False) -> None:
    """The code as text in a monospaced font; ``numbered``: a LaTeX listing's line numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_pdf import PdfPages

    if numbered:
        code = "\n".join(f"{i:>3} {line}" for i, line in enumerate(code.splitlines(), 1))
    with PdfPages(path) as pages:
        fig = plt.figure(figsize=(8.27, 11.69))
        fig.text(0.05, 0.97, title, fontsize=14, va="top")
        fig.text(0.05, 0.93, code, family="monospace", fontsize=6, va="top")
        pages.savefig(fig)
        plt.close(fig)


def scanned(path: Path) -> None:
    """A scanned page: a picture, no text."""
    from PIL import Image, ImageDraw

    img = Image.new("RGB", (620, 877), (250, 250, 245))
    ImageDraw.Draw(img).rectangle((60, 80, 560, 380), outline=(90, 90, 90), width=3)
    img.save(path, "PDF", resolution=72)


def function(text: str, name: str) -> str:
    """The text of one function, as a student pastes it into a report."""
    m = re.search(rf"^\w+\s+{name}\s*\(", text, re.M)
    if not m:
        raise ValueError(f"no function {name}")
    depth, start = 0, text.index("{", m.start())
    for k in range(start, len(text)):
        depth += {"{": 1, "}": -1}.get(text[k], 0)
        if depth == 0:
            return text[m.start() : k + 1]
    raise ValueError(f"{name} has no end")
