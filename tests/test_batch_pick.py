"""Choosing each student's shader, and the online text extraction."""

from __future__ import annotations

from pathlib import Path

from fake_grader import shader

from grader.batch.discover import MAX_FILE_BYTES, StudentFile, Upload
from grader.batch.onlinetext import extract_onlinetext
from grader.batch.pick import pick_shader


def _sub(files: dict[str, bytes], plugin: str | None = None) -> Upload:
    def reader(data: bytes):  # type: ignore[no-untyped-def]
        return lambda limit: data[:limit]

    return Upload(
        "Ana A_1",
        "Ana A",
        "1",
        None,
        [StudentFile(p, len(d), reader(d), plugin, p) for p, d in files.items()],
    )


SHADOW = b"#version 330 core\nuniform sampler2D shadowMap;\nout vec4 c;\nvoid main(){c=vec4(0);}\n"


def test_one_shader_among_other_files() -> None:
    p = pick_shader(
        _sub({"report.pdf": b"%PDF\x00", "shot.png": b"\x89PNG\x00", "a.frag": shader()}),
        "normal-mapping",
    )
    assert (p.file, p.ambiguous) == ("a.frag", False), p
    assert p.source == shader()


def test_frag_beats_txt_and_vertex_shader_is_skipped() -> None:
    vert = b"#version 330 core\nin vec3 p;\nvoid main(){ gl_Position = vec4(p,1); }\n"
    p = pick_shader(
        _sub(
            {
                "notes.txt": shader("txt"),
                "x.vert": vert,
                "b.glsl": vert,
                "main.frag": shader("frag"),
            }
        ),
        "normal-mapping",
    )
    assert p.file == "main.frag", p
    assert not p.ambiguous, p.reason
    assert ("b.glsl", "looks like a vertex shader (sets gl_Position)") in p.skipped, p.skipped


def test_two_different_shaders_are_ambiguous() -> None:
    p = pick_shader(_sub({"a.frag": shader("one"), "b.frag": shader("two")}), "normal-mapping")
    assert p.ambiguous, p.reason
    assert p.file == "a.frag"
    assert "2 different files" in p.reason and "b.frag" in p.reason, p.reason


def test_identical_copies_are_not_ambiguous() -> None:
    p = pick_shader(_sub({"a.frag": shader(), "copy/a.frag": shader()}), "normal-mapping")
    assert not p.ambiguous, p.reason
    assert p.file == "a.frag"


def test_the_exercise_decides_between_both_exercises_files() -> None:
    files = {"normal_mapping.frag": shader(), "shadow_mapping.frag": SHADOW}
    p = pick_shader(_sub(files), "shadow-mapping")
    assert (p.file, p.ambiguous) == ("shadow_mapping.frag", False), p.reason
    p = pick_shader(_sub(files), "normal-mapping")
    assert (p.file, p.ambiguous) == ("normal_mapping.frag", False), p.reason


def test_backup_looking_names_lose_a_tie() -> None:
    p = pick_shader(
        _sub({"shader_old.frag": shader("1"), "shader.frag": shader("2")}), "normal-mapping"
    )
    assert p.file == "shader.frag" and not p.ambiguous, p.reason


def test_nothing_usable_says_why() -> None:
    p = pick_shader(_sub({"report.docx": b"PK\x03\x04"}), "normal-mapping")
    assert p.source is None
    assert p.reason == (
        "no .frag/.glsl/.fx/.hlsl/.txt file in the submission; found: report.docx"
    ), p.reason
    # a PDF is read for the shader in it (tests/test_batch_pdf.py); a broken one says so
    p = pick_shader(_sub({"report.pdf": b"%PDF"}), "normal-mapping")
    assert p.source is None
    assert p.reason == (
        "no usable shader in the submission: report.pdf cannot be read as a PDF (it is "
        "damaged, or not a PDF)"
    ), p.reason
    p = pick_shader(
        _sub({"a.frag": b"", "b.frag": b"\x00\x01ELF", "c.txt": b"hello"}), "normal-mapping"
    )
    assert p.source is None
    for text in ("a.frag is empty (0 bytes)", "b.frag is binary", "c.txt does not look"):
        assert text in p.reason, p.reason
    p = pick_shader(Upload("X_1", "X", "1", None, []), "normal-mapping")
    assert p.reason == "the submission has no files", p.reason


def test_huge_file_is_not_read() -> None:
    calls: list[int] = []

    def read(limit: int) -> bytes:
        calls.append(limit)
        return b"x" * limit

    sub = Upload(
        "H_1", "H", "1", None, [StudentFile("big.frag", 2 * 1024**3, read, None, "big.frag")]
    )
    p = pick_shader(sub, "normal-mapping")
    assert calls == [], calls
    assert "big.frag is 2048.0 MiB, larger than the 256 KiB limit" in p.reason, p.reason
    # A size that lies is caught by the bounded read.
    sub = Upload("H_1", "H", "1", None, [StudentFile("lie.frag", 10, read, None, "lie.frag")])
    p = pick_shader(sub, "normal-mapping")
    assert calls == [MAX_FILE_BYTES + 1], calls
    assert p.source is None and "larger than" in p.reason, p.reason


def test_non_utf8_source_is_passed_as_bytes() -> None:
    src = "// sjenčanje\nvoid main(){}\n".encode("cp1250")
    p = pick_shader(_sub({"a.frag": src}), "normal-mapping")
    assert p.source == src


def test_onlinetext_is_extracted_and_unescaped() -> None:
    page = (
        '<!DOCTYPE html><html><head><meta charset="UTF-8"></head><body>'
        "<p>#version 330 core</p><p>out vec4 fragColor;</p>"
        "<p>void main() {<br>&nbsp;&nbsp;&nbsp; if (a &lt; b &amp;&amp; c &gt; 0.5)"
        " fragColor = vec4(1.0);<br>}</p><p>// sjena: š&#269;</p></body></html>"
    )
    text = extract_onlinetext(page.encode("utf-8"))
    assert text == (
        "#version 330 core\nout vec4 fragColor;\nvoid main() {\n"
        "    if (a < b && c > 0.5) fragColor = vec4(1.0);\n}\n// sjena: šč\n"
    ), text
    p = pick_shader(_sub({"onlinetext.html": page.encode()}, plugin="onlinetext"), "normal-mapping")
    assert p.source == text.encode("utf-8") and p.file == "onlinetext.html", p


def test_onlinetext_pre_block_wins() -> None:
    page = (
        "<p>Evo mog rješenja:</p><pre>#version 330 core\nvoid main() {\n"
        "  float x = 1.0;\n}\n</pre><p>Hvala!</p>"
    )
    assert extract_onlinetext(page.encode()) == (
        "#version 330 core\nvoid main() {\n  float x = 1.0;\n}\n"
    )


def test_empty_onlinetext() -> None:
    page = b"<!DOCTYPE html><html><head><meta charset='UTF-8'></head><body></body></html>"
    p = pick_shader(_sub({"onlinetext.html": page}, plugin="onlinetext"), "normal-mapping")
    assert p.source is None and "online text" in p.reason, p.reason


def test_corpus_like_files(tmp_path: Path) -> None:
    (tmp_path / "x").write_text("unused")  # keeps tmp_path used for pytest's sake
    p = pick_shader(
        _sub({"shader.fx": b"float4 PS() : COLOR0 { return 1; }\ntechnique T {}"}), "normal-mapping"
    )
    assert p.file == "shader.fx", p.reason
