"""`shader-grader report`: the student's PDF, read back with a PDF reader (pypdf)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from pypdf import PdfReader

from grader import api, labreport
from grader.errors import UsageError

ROOT = Path(__file__).resolve().parent.parent
REFS = ROOT / "grader" / "data" / "reference_shaders"
NOTES = """Uvod: u obje vježbe mijenjao sam samo pixel shader (Đurđa Šimić).

## Normal mapping
Normalu čitam iz teksture i skaliram je iz [0,1] u [-1,1], pa je matricom **TBN** prebacim
u svjetski prostor.

## Zašto su rubovi sjena nazubljeni?
Jedan teksel mape sjena pokriva više piksela kamere.

- rezolucija mape sjena
- perspektivno aliasiranje

## Zahvale
Hvala asistentu.
"""


@pytest.fixture(scope="module")
def pdf(tmp_path_factory: pytest.TempPathFactory) -> Path:
    where = tmp_path_factory.mktemp("report")
    notes = where / "notes.md"
    notes.write_text(NOTES, encoding="utf-8")
    return api.lab_report(
        out=where / "out",
        name="Đurđa Šimić",
        normal=REFS / "normal_mapping_blinn.frag",
        shadow=REFS / "shadow_mapping.frag",
        notes=notes,
    )


def test_the_file_is_named_as_the_handout_asks(pdf: Path) -> None:
    assert pdf.name == "VO-V1-DurdaSimic.pdf", pdf.name


@pytest.mark.parametrize(
    ("name", "file"),
    [
        ("Ivana Horvat", "VO-V1-IvanaHorvat.pdf"),
        ("Đurđa Šimić", "VO-V1-DurdaSimic.pdf"),
        ("Josip Čačić Žužić", "VO-V1-JosipCacicZuzic.pdf"),
        ("  Ana-Marija  Kovač ", "VO-V1-Ana-MarijaKovac.pdf"),
    ],
)
def test_report_file_names(name: str, file: str) -> None:
    assert labreport.report_file_name(name) == file


def test_a_name_without_letters_is_refused() -> None:
    with pytest.raises(UsageError, match="no letters"):
        labreport.report_file_name("  ?? ")


def test_pages_pictures_and_text(pdf: Path) -> None:
    reader = PdfReader(pdf)
    text = "\n".join(p.extract_text() for p in reader.pages)
    pictures = sum(len(p.images) for p in reader.pages)
    assert 3 <= len(reader.pages) <= 8, len(reader.pages)
    # two poses, before and after, for each of the two exercises
    assert pictures == 8, pictures
    for words in (
        "Đurđa Šimić",
        "Normalu čitam iz teksture",
        "Jedan teksel mape sjena pokriva više piksela kamere.",
        "Why the shadow edges look jagged",
        "Before (the template)",
        "The grader's checks",
        "Hvala asistentu.",
    ):
        assert words in text, f"{words!r} is not in the PDF's text"
    # the shadow exercise's own explanation was not written: a visible placeholder says so
    assert "[To be written: what you changed in the shader and why it works.]" in text


def test_the_changed_code_is_there_with_the_files_line_numbers(pdf: Path) -> None:
    text = "\n".join(p.extract_text() for p in PdfReader(pdf).pages)
    src = (REFS / "shadow_mapping.frag").read_text().splitlines()
    number = next(i for i, line in enumerate(src, 1) if "float stored = texture(shadowMap" in line)
    assert f"{number} + " in text and "float stored = texture(shadowMap, st).x;" in text


def test_the_shaders_are_attached_as_handed_in(pdf: Path) -> None:
    attached = PdfReader(pdf).attachments
    assert set(attached) == {"normal_mapping_blinn.frag", "shadow_mapping.frag"}, set(attached)
    for name, blobs in attached.items():
        assert blobs[0] == (REFS / name).read_bytes(), name


def test_code_diff_skips_comments_and_spacing() -> None:
    template = "void main() {\n    // TODO\n    float a = 1.0;\n}\n"
    student = (
        "// my header\nvoid main() {\n  float a   =   1.0;\n    float b = a * 2.0; // mine\n}\n"
    )
    diff = labreport.code_diff(template, student)
    changed = [(d.kind, d.number, d.text.strip()) for d in diff if d.kind != " "]
    assert changed == [("+", 4, "float b = a * 2.0; // mine")], changed


def test_notes_are_filed_by_their_headings() -> None:
    sections = labreport.parse_notes(NOTES)
    assert set(sections) == {"description", "normal", "jagged", "other"}, set(sections)
    assert sections["other"][0][0] == "Zahvale"


def test_the_cli_wants_a_shader(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "grader", "report", "--name", "Ana", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert "--normal" in proc.stderr


def test_the_advanced_task_gets_its_section_and_pictures(tmp_path: Path) -> None:
    from PIL import Image

    advanced = tmp_path / "advanced"
    advanced.mkdir()
    for name, colour in (("wall_without.png", (120, 60, 50)), ("wall_with.png", (140, 70, 60))):
        Image.new("RGB", (64, 40), colour).save(advanced / name)
    (advanced / "notes.txt").write_text("not a picture")
    pdf = api.lab_report(
        out=tmp_path / "out",
        name="Ana Kovač",
        shadow=REFS / "shadow_mapping.frag",
        advanced=advanced,
    )
    reader = PdfReader(pdf)
    text = "\n".join(p.extract_text() for p in reader.pages)
    assert "Advanced task: a wall with a normal map from a photo" in text
    assert "wall_with.png" in text and "wall_without.png" in text
    assert sum(len(p.images) for p in reader.pages) == 4 + 2  # two poses before/after, two walls
