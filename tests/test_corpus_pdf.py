"""The PDF corpus (tests/corpus/pdf, made by scripts/make_pdf_corpus.py): each PDF's Keywords
say which exercise, which verdict and where the shader comes from; the batch's pick finds it
there and the grader gives that verdict."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from pypdf import PdfReader

from grader.batch.discover import StudentFile, Upload
from grader.batch.pick import pick_shader
from grader.engine import Grader
from grader.paths import EXERCISES
from grader.settings import Settings

CORPUS = Path(__file__).resolve().parent / "corpus" / "pdf"
FILES = sorted(CORPUS.glob("*.pdf"))
HOW = {
    "attachment": "attached to the PDF",
    "text": "in the text of the PDF",
    "snippet": "holds only the function",
}


def expectation(pdf: Path) -> dict[str, str]:
    keywords = str(PdfReader(pdf).metadata.get("/Keywords", ""))
    fields = dict(part.split(":", 1) for part in keywords.split(";") if ":" in part)
    return {k.strip(): v.strip() for k, v in fields.items()}


@pytest.fixture(scope="module")
def graders() -> Iterator[dict[str, Grader]]:
    made = {ex: Grader(Settings(exercise=ex)) for ex in EXERCISES}
    yield made
    for g in made.values():
        g.close()


def test_the_pdf_corpus_has_each_kind() -> None:
    kinds = {expectation(f).get("source") for f in FILES}
    assert kinds == {"attachment", "text", "snippet", "none"}, kinds


@pytest.mark.parametrize("pdf", FILES, ids=[f.name for f in FILES])
def test_pdf_verdict(graders: dict[str, Grader], pdf: Path) -> None:
    want = expectation(pdf)
    data = pdf.read_bytes()
    upload = Upload(
        "S_1",
        "Student Name",
        "1",
        None,
        [StudentFile(pdf.name, len(data), lambda n: data[:n], None, pdf.name)],
    )
    pick = pick_shader(upload, want["exercise"])
    if want["source"] == "none":
        assert pick.source is None and "holds no shader code" in pick.reason, pick.reason
        assert want.get("status") == "invalid_input"
        return
    assert pick.source is not None, pick.reason
    assert HOW[want["source"]] in pick.reason, pick.reason
    report = graders[want["exercise"]].grade(source=pick.source, submission=pdf.name).report
    failed = {c.id for c in report.checks if not c.passed}
    assert report.status == want.get("status", "graded"), (report.status, report.message)
    assert report.passed == (want["expect"] == "pass"), (report.score, sorted(failed))
    must = {c.strip() for c in want.get("fails", "").split(",") if c.strip()}
    assert must <= failed, f"expected {sorted(must)} to fail, failed {sorted(failed)}"
