"""A Moodle download of PDF reports grades: the shader attached to the PDF, a whole shader in
its text, the lab's function alone spliced into the template; a PDF with no code goes to a
person. PDFs come from `shader-grader report` (fpdf2) and from other producers: matplotlib's
PDF backend (text typeset as a word processor would) and Pillow (a scanned page, no text)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from pdfmakers import function, scanned, typeset

from grader import api
from grader.batch import pdfsource
from grader.batch.runner import run_batch
from grader.settings import Settings

ROOT = Path(__file__).resolve().parent.parent
REFS = ROOT / "grader" / "data" / "reference_shaders"
MISTAKE = ROOT / "tests" / "corpus" / "shadow-mapping" / "fail_huge_bias.frag"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def graded(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    root = tmp_path_factory.mktemp("download")
    folders = {
        "attached": "Ivana Horvat_2001_assignsubmission_file",
        "whole": "Marko Marić_2002_assignsubmission_file",
        "snippet": "Sara Perić_2003_assignsubmission_file",
        "hlsl": "Eva Lukić_2005_assignsubmission_file",
        "mistake": "Ivo Ban_2006_assignsubmission_file",
        "nocode": "Tin Tomić_2004_assignsubmission_file",
    }
    for f in folders.values():
        (root / f).mkdir()
    api.lab_report(
        out=root / folders["attached"], name="Ivana Horvat", shadow=REFS / "shadow_mapping.frag"
    )
    glsl = (REFS / "shadow_mapping.frag").read_text()
    typeset(root / folders["whole"] / "izvjestaj.pdf", "Izvještaj, Marko Marić", glsl)
    typeset(root / folders["snippet"] / "VO-V1-SaraPeric.pdf", "Moj main", function(glsl, "main"))
    fx = (REFS / "shadow_mapping.fx").read_text()
    typeset(root / folders["hlsl"] / "VO-V1-EvaLukic.pdf", "Pixel shader", function(fx, "PS"))
    typeset(root / folders["mistake"] / "VO-V1-IvoBan.pdf", "Sjene", MISTAKE.read_text())
    scanned(root / folders["nocode"] / "VO-V1-TinTomic.pdf")
    out = tmp_path_factory.mktemp("graded")
    result = run_batch(
        path=root, out=out, settings=Settings(exercise="shadow-mapping"), jobs=2, progress=False
    )
    reports = {}
    for key, folder in folders.items():
        name = folder.split("_")[0]
        (file,) = [
            f
            for f in (out / "reports").glob("*.json")
            if json.loads(f.read_text())["student"]["name"] == name
        ]
        reports[key] = json.loads(file.read_text())
    return {"result": result, "reports": reports}


def test_the_attached_shader_is_graded(graded: dict[str, Any]) -> None:
    r = graded["reports"]["attached"]
    assert r["status"] == "graded" and r["score"] == 100, (r["status"], r["score"])
    assert "attached to the PDF VO-V1-IvanaHorvat.pdf" in r["batch"]["pick"], r["batch"]["pick"]
    assert not [w for w in r["warnings"] if "PDF" in w], r["warnings"]


def test_a_whole_shader_in_the_text_is_graded(graded: dict[str, Any]) -> None:
    r = graded["reports"]["whole"]
    assert r["status"] == "graded" and r["score"] == 100, (r["status"], r["score"], r["batch"])
    assert "in the text of the PDF izvjestaj.pdf" in r["batch"]["pick"], r["batch"]["pick"]
    said = " ".join(r["warnings"])
    assert "not named as the handout asks (VO-V1-MarkoMaric.pdf)" in said, said
    assert "0 picture(s)" in said, said


@pytest.mark.parametrize("who", ["snippet", "hlsl"])
def test_the_function_alone_is_spliced_into_the_template(graded: dict[str, Any], who: str) -> None:
    r = graded["reports"][who]
    assert r["status"] == "graded" and r["score"] == 100, (r["status"], r["score"], r["batch"])
    function = "main" if who == "snippet" else "PS"
    assert f"holds only the function {function}()" in r["batch"]["pick"], r["batch"]["pick"]
    assert r["language"] == ("glsl" if who == "snippet" else "hlsl"), r["language"]


def test_a_mistake_in_a_pdf_fails_as_the_file_would(graded: dict[str, Any]) -> None:
    r = graded["reports"]["mistake"]
    failed = {c["id"] for c in r["checks"] if not c["passed"]}
    assert r["status"] == "graded" and not r["passed"] and "shadow_placement" in failed, failed


def test_a_pdf_without_code_needs_a_person(graded: dict[str, Any]) -> None:
    r = graded["reports"]["nocode"]
    assert r["status"] == "invalid_input", r["status"]
    assert "holds no shader code" in r["message"], r["message"]
    assert any("Tin Tomić" in who for who in graded["result"].needs_person)


def test_a_damaged_pdf_is_no_shader_not_a_crash() -> None:
    found, facts, why = pdfsource.read_pdf(
        b"%PDF-1.4\n garbage", file="x.pdf", student="", templates=[("", "main")]
    )
    assert found == [] and facts is None and "cannot be read as a PDF" in why, why


def test_listing_numbers_and_typography_are_undone() -> None:
    text = "1 void main() {\n2 \u2212 float a = 1.0;\n3 }\n"
    assert pdfsource.clean(text) == "void main() {\n- float a = 1.0;\n}"


def test_a_title_that_names_the_function_is_not_its_head() -> None:
    template = "#version 330 core\nout vec4 c;\nvoid main() {\n    c = vec4(0.0);\n}\n"
    text = "Promijenjeni main()\nvoid main() {\n    c = vec4(1.0);\n}\nKraj."
    got = pdfsource.spliced_snippet(text, template=template, entry="main")
    assert got == "#version 330 core\nout vec4 c;\nvoid main() {\n    c = vec4(1.0);\n}\n", got


def _bomb(expanded: int) -> bytes:
    """A one-page PDF whose content stream inflates to ``expanded`` bytes."""
    import zlib

    stream = zlib.compress(b"0 0 m " * (expanded // 6), 9)
    objs = [
        b"<< /Type /Catalog /Pages 2 0 R >>",
        b"<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
        b"<< /Type /Page /Parent 2 0 R /MediaBox [0 0 612 792] /Contents 4 0 R >>",
        b"<< /Length %d /Filter /FlateDecode >>\nstream\n" % len(stream) + stream + b"\nendstream",
    ]
    out, offsets = b"%PDF-1.4\n", []
    for i, obj in enumerate(objs, 1):
        offsets.append(len(out))
        out += b"%d 0 obj\n" % i + obj + b"\nendobj\n"
    xref = len(out)
    out += b"xref\n0 %d\n0000000000 65535 f \n" % (len(objs) + 1)
    out += b"".join(b"%010d 00000 n \n" % o for o in offsets)
    return out + b"trailer\n<< /Size %d /Root 1 0 R >>\nstartxref\n%d\n%%%%EOF\n" % (
        len(objs) + 1,
        xref,
    )


def test_a_pdf_bomb_is_read_apart_and_bounded() -> None:
    found, _, why = pdfsource.read_pdf_isolated(
        _bomb(150_000_000), file="b.pdf", student="",
        templates=[("void main() {}\n", "main")],
    )  # fmt: skip
    assert found == [] and why, why


def test_a_pdf_that_reads_too_long_is_not_graded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(pdfsource, "READ_SECONDS", 0.001)
    data = (ROOT / "tests" / "corpus" / "pdf" / "wordprocessor_whole_pass.pdf").read_bytes()
    found, facts, why = pdfsource.read_pdf_isolated(
        data, file="x.pdf", student="", templates=[("", "main")]
    )
    assert found == [] and facts is None and "took longer than" in why, why
