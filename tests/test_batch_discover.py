"""Finding students and files in every Moodle layout, safely."""

from __future__ import annotations

import unicodedata
import zipfile
from pathlib import Path
from typing import ClassVar

import pytest
from fake_grader import make_zip, shader

from grader.batch import discover as disc
from grader.batch.discover import discover, normalize_entry_name, parse_moodle_part
from grader.errors import GraderError


def _found(path: Path) -> disc.Discovery:
    """What discover finds (its files are not readable after this: the zip is closed)."""
    with discover(path) as found:
        return found


def _subs(path: Path) -> dict[str, disc.Upload]:
    return {s.key: s for s in _found(path).uploads}


def test_moodle_41_folders_with_subfolders_and_croatian_names(tmp_path: Path) -> None:
    z = make_zip(
        tmp_path / "s.zip",
        {
            "Ana Kovačević_123456_assignsubmission_file/lab/shaders/normal_mapping.frag": shader(
                "a"
            ),
            "Ana Kovačević_123456_assignsubmission_file/izvještaj.pdf": b"%PDF",
            "Đuro Šećerović_200001_assignsubmission_file/a.frag": shader("b"),
        },
    )
    d = _found(z)
    assert d.layout == "moodle-4.1", d.layout
    subs = {s.key: s for s in d.uploads}
    assert set(subs) == {"Ana Kovačević_123456", "Đuro Šećerović_200001"}, set(subs)
    ana = subs["Ana Kovačević_123456"]
    assert (ana.name, ana.participant) == ("Ana Kovačević", "123456")
    assert ana.folder == "Ana Kovačević_123456_assignsubmission_file"
    assert [f.path for f in ana.files] == ["izvještaj.pdf", "lab/shaders/normal_mapping.frag"]


def test_moodle_3x_trailing_underscore(tmp_path: Path) -> None:
    z = make_zip(
        tmp_path / "s.zip",
        {
            "Marko Žužić_123457_assignsubmission_file_/shader.frag": shader(),
        },
    )
    subs = _subs(z)
    s = subs["Marko Žužić_123457"]
    assert s.folder == "Marko Žužić_123457_assignsubmission_file_", s.folder
    assert [f.path for f in s.files] == ["shader.frag"]


def test_folders_off_keeps_underscores_of_the_file_name(tmp_path: Path) -> None:
    z = make_zip(
        tmp_path / "s.zip",
        {
            "Iva Čačić_123458_assignsubmission_file_moj_shader_v2.frag": shader(),
            "Iva Čačić_123458_assignsubmission_file_slika.png": b"\x89PNG",
        },
    )
    d = _found(z)
    assert d.layout == "moodle-flat", d.layout
    s = d.uploads[0]
    assert s.key == "Iva Čačić_123458"
    assert [f.path for f in s.files] == ["moj_shader_v2.frag", "slika.png"]
    assert s.folder == "Iva Čačić_123458_assignsubmission_file"


@pytest.mark.parametrize(
    "name",
    [
        "Luka Ćorić_123459_assignsubmission_onlinetext/onlinetext.html",
        "Luka Ćorić_123459_assignsubmission_onlinetext_/onlinetext.html",
        "Luka Ćorić_123459_assignsubmission_onlinetext_onlinetext.html",
    ],
)
def test_onlinetext_layouts(tmp_path: Path, name: str) -> None:
    z = make_zip(tmp_path / "s.zip", {name: b"<p>void main() {}</p>"})
    s = _subs(z)["Luka Ćorić_123459"]
    assert [(f.path, f.plugin) for f in s.files] == [("onlinetext.html", "onlinetext")]


def test_file_and_onlinetext_of_one_student_are_one_submission(tmp_path: Path) -> None:
    z = make_zip(
        tmp_path / "s.zip",
        {
            "Ana Babić_1_assignsubmission_onlinetext/onlinetext.html": b"<p>hi</p>",
            "Ana Babić_1_assignsubmission_file/a.frag": shader(),
        },
    )
    subs = _subs(z)
    assert list(subs) == ["Ana Babić_1"], list(subs)
    assert subs["Ana Babić_1"].folder == "Ana Babić_1_assignsubmission_file"
    assert len(subs["Ana Babić_1"].files) == 2


def test_mixed_layouts_and_a_wrapping_folder(tmp_path: Path) -> None:
    z = make_zip(
        tmp_path / "s.zip",
        {
            "download/A A_1_assignsubmission_file/a.frag": shader("1"),
            "download/B B_2_assignsubmission_file_/b.frag": shader("2"),
            "download/C C_3_assignsubmission_file_c.frag": shader("3"),
            "download/__MACOSX/._x": b"junk",
        },
    )
    d = _found(z)
    assert d.layout == "moodle-mixed", d.layout
    assert [s.key for s in d.uploads] == ["A A_1", "B B_2", "C C_3"]


def test_plain_folder_of_files_and_of_student_folders(tmp_path: Path) -> None:
    files = tmp_path / "files"
    files.mkdir()
    (files / "ana_kovačević.frag").write_bytes(shader())
    (files / "ivo.glsl").write_bytes(shader())
    subs = _subs(files)
    assert sorted(subs) == ["ana_kovačević", "ivo"], sorted(subs)
    assert subs["ivo"].participant is None

    folders = tmp_path / "folders"
    (folders / "Petra Šimić" / "src").mkdir(parents=True)
    (folders / "Petra Šimić" / "src" / "x.frag").write_bytes(shader())
    (folders / "Tin Ujević").mkdir()
    subs = _subs(folders)
    assert sorted(subs) == ["Petra Šimić", "Tin Ujević"], sorted(subs)
    assert [f.path for f in subs["Petra Šimić"].files] == ["src/x.frag"]
    assert subs["Tin Ujević"].files == [], "an empty student folder is a student without files"


def test_names_are_nfc_and_utf8_without_the_zip_flag(tmp_path: Path) -> None:
    nfd = unicodedata.normalize("NFD", "Šime Čović")
    z = make_zip(
        tmp_path / "s.zip", {f"{nfd}_77_assignsubmission_file/a.frag": shader()}, utf8_flag=False
    )
    subs = _subs(z)
    assert list(subs) == ["Šime Čović_77"], [ascii(k) for k in subs]


def test_parse_moodle_part_like_moodles_importer() -> None:
    mp = parse_moodle_part("Ana Kovačević_123456_assignsubmission_file")
    assert mp is not None and (mp.name, mp.participant, mp.plugin, mp.rest) == (
        "Ana Kovačević",
        "123456",
        "file",
        "",
    )
    mp = parse_moodle_part("Ana_K_123_assignsubmission_file_x_y.frag")  # not Moodle-made
    assert mp is not None and (mp.name, mp.participant, mp.rest) == ("Ana_K", "123", "x_y.frag")
    assert parse_moodle_part("Ana Kovačević") is None
    assert parse_moodle_part("Ana_abc_assignsubmission_file") is None


@pytest.mark.parametrize(
    ("raw", "parts"),
    [
        ("../../etc/evil.frag", ("etc", "evil.frag")),
        ("/abs/path.frag", ("abs", "path.frag")),
        ("C:\\Users\\x\\a.frag", ("Users", "x", "a.frag")),
        ("a/./b/../c.frag", ("a", "b", "c.frag")),
    ],
)
def test_normalize_entry_name_never_escapes(raw: str, parts: tuple[str, ...]) -> None:
    assert normalize_entry_name(raw) == parts


def test_hostile_entries_are_read_not_extracted(tmp_path: Path) -> None:
    z = make_zip(
        tmp_path / "s.zip",
        {
            "../../escaped.frag": shader(),
            "/etc/abs.frag": shader(),
            "Ana A_1_assignsubmission_file/../../../zip-slip.frag": shader(),
        },
        symlinks={"Ana A_1_assignsubmission_file/link.frag": "/etc/passwd"},
    )
    before = sorted(p.name for p in tmp_path.parent.iterdir())
    d = _found(z)
    after = sorted(p.name for p in tmp_path.parent.iterdir())
    assert before == after, "discovery wrote files"
    assert any("symbolic link" in w for w in d.warnings), d.warnings
    assert any("unsafe path" in w for w in d.warnings), d.warnings
    links = [f for s in d.uploads for f in s.files if f.path == "link.frag"]
    assert [f.link for f in links] == [True], links  # listed for the report, never read
    with pytest.raises(OSError):
        links[0].read(10)


def test_a_student_with_only_a_link_or_an_empty_folder_still_exists(tmp_path: Path) -> None:
    path = tmp_path / "s.zip"
    make_zip(
        path,
        {"A A_1_assignsubmission_file/a.frag": shader()},
        symlinks={"L L_2_assignsubmission_file/x.frag": "/etc/passwd"},
    )
    with zipfile.ZipFile(path, "a") as zf:
        zf.writestr(zipfile.ZipInfo("E E_3_assignsubmission_file/"), b"")
    from grader.batch.pick import pick_shader

    subs = _subs(path)
    assert sorted(subs) == ["A A_1", "E E_3", "L L_2"], sorted(subs)
    assert pick_shader(subs["L L_2"], "normal-mapping").reason == (
        "no usable shader in the submission: x.frag is a symbolic link (not followed)"
    )
    assert pick_shader(subs["E E_3"], "normal-mapping").reason == "the submission has no files"


def test_zip_bomb_is_bounded(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "bomb.zip"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("Bo Mb_1_assignsubmission_file/shader.frag", b"\0" * (64 * 1024 * 1024))
        for i in range(30):
            zf.writestr(f"Ma Ny_{i + 2}_assignsubmission_file/a.frag", b"A" * 200_000)
    assert path.stat().st_size < 2 * 1024 * 1024, path.stat().st_size
    with discover(path) as d:
        bomb = next(s for s in d.uploads if s.key == "Bo Mb_1").files[0]
        data = bomb.read(1000)
        assert len(data) == 1000, len(data)
    # The total read budget stops a flood of big entries.
    monkeypatch.setattr(disc, "MAX_TOTAL_READ", 1_000_000)
    with discover(path) as d:
        from grader.batch.pick import pick_shader

        picks = [pick_shader(s, "normal-mapping") for s in d.uploads]
        assert picks[0].source is None and "larger than" in picks[0].reason, picks[0].reason
        limited = [p for p in picks if "read limit" in p.reason]
        assert len(limited) >= 20, [p.reason for p in picks]


def test_too_many_files_are_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Students past a cap would get no report at all: the input is refused instead."""
    monkeypatch.setattr(disc, "MAX_ENTRIES", 5)
    files = {f"S S_{i}_assignsubmission_file/a.frag": b"x" for i in range(1, 7)}
    with pytest.raises(GraderError, match="more than 5 entries"):
        _found(make_zip(tmp_path / "s.zip", files))
    root = tmp_path / "folder"
    for name, data in files.items():
        (root / name).parent.mkdir(parents=True)
        (root / name).write_bytes(data)
    with pytest.raises(GraderError, match="more than 5 files"):
        _found(root)
    assert len(_found(make_zip(tmp_path / "ok.zip", dict(list(files.items())[:5]))).uploads) == 5


def test_folder_symlinks_are_not_followed(tmp_path: Path) -> None:
    root = tmp_path / "in"
    (root / "Ana").mkdir(parents=True)
    secret = tmp_path / "secret.frag"
    secret.write_bytes(b"void main(){} // secret")
    (root / "Ana" / "x.frag").symlink_to(secret)
    d = _found(root)
    files = [f for s in d.uploads for f in s.files]
    assert [(f.path, f.link) for f in files] == [("x.frag", True)], files
    with pytest.raises(OSError):
        files[0].read(100)
    assert any("symbolic link" in w for w in d.warnings), d.warnings


def test_not_a_zip_or_missing(tmp_path: Path) -> None:
    bad = tmp_path / "x.txt"
    bad.write_text("hello")
    with pytest.raises(GraderError, match="not a folder or a zip"):
        _found(bad)
    with pytest.raises(GraderError, match="no such file"):
        _found(tmp_path / "missing.zip")


class _TrackedZip(zipfile.ZipFile):
    """A ZipFile that remembers its instances, to see whether they were closed."""

    opened: ClassVar[list[zipfile.ZipFile]] = []

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[call-overload]
        _TrackedZip.opened.append(self)


def test_the_zip_is_closed_when_listing_fails(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    z = make_zip(tmp_path / "s.zip", {"A A_1_assignsubmission_file/a.frag": shader()})
    _TrackedZip.opened = []
    monkeypatch.setattr(zipfile, "ZipFile", _TrackedZip)

    def broken(*args: object) -> None:
        raise RuntimeError("listing failed")

    monkeypatch.setattr(disc, "_group", broken)
    with pytest.raises(RuntimeError, match="listing failed"):
        _found(z)
    assert _TrackedZip.opened and all(zf.fp is None for zf in _TrackedZip.opened)


def test_too_many_entries_are_refused_before_they_are_listed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    z = make_zip(tmp_path / "s.zip", {f"S S_{i}_assignsubmission_file/a": b"" for i in range(2000)})
    monkeypatch.setattr(disc, "MAX_ENTRIES", 50)
    _TrackedZip.opened = []
    monkeypatch.setattr(zipfile, "ZipFile", _TrackedZip)
    with pytest.raises(GraderError, match="more than 50 entries"):
        _found(z)
    assert all(len(zf.filelist) <= 51 for zf in _TrackedZip.opened), [
        len(zf.filelist) for zf in _TrackedZip.opened
    ]


def _zip_bytes(entries: dict[str, bytes]) -> bytes:
    import io

    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name, data in entries.items():
            zf.writestr(name, data)
    return buf.getvalue()


def test_a_project_zip_in_an_upload_is_opened_and_its_shader_graded(tmp_path: Path) -> None:
    """Issue 11 item 3: a zipped project holding the shader in src/shaders/ was invalid_input."""
    from fake_grader import FAKE

    from grader.batch import run_batch
    from grader.settings import Settings

    project = _zip_bytes(
        {
            "lab1/src/shaders/normal_mapping.frag": shader("ana", score=88),
            "lab1/src/main.cpp": b"int main() {}",
            "../../escape/evil.frag": shader("evil"),
        }
    )
    z = make_zip(
        tmp_path / "d.zip", {"Ana Kovačević_123456_assignsubmission_file/lab1.zip": project}
    )
    with discover(z) as found:
        (up,) = found.uploads
        paths = [f.path for f in up.files]
        assert "lab1.zip/lab1/src/shaders/normal_mapping.frag" in paths, paths
        assert "lab1.zip/escape/evil.frag" in paths, "an unsafe inner path is contained"
        assert any("unsafe path" in n for n in up.notes), up.notes
    res = run_batch(
        path=z,
        out=tmp_path / "out",
        settings=Settings(exercise="normal-mapping"),
        jobs=1,
        progress=False,
        factory=FAKE,
    )
    import json

    (report,) = json.loads((res.out / "results.json").read_text(encoding="utf-8"))["submissions"]
    assert report["status"] == "graded", report["status"]
    assert report["batch"]["file"] == "lab1.zip/lab1/src/shaders/normal_mapping.frag", report[
        "batch"
    ]
    assert not res.needs_person, res.needs_person


def test_nested_zips_are_bounded(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(disc, "NESTED_MAX_ENTRIES", 5)
    deep = _zip_bytes({"c.zip": _zip_bytes({"d.zip": _zip_bytes({"x.frag": shader("deep")})})})
    many = _zip_bytes({f"f{i}.frag": shader(str(i)) for i in range(6)})
    z = make_zip(
        tmp_path / "d.zip",
        {
            "Ana_1_assignsubmission_file/b.zip": deep,
            "Ana_1_assignsubmission_file/many.zip": many,
            "Ana_1_assignsubmission_file/broken.zip": b"PK\x03\x04 not really",
        },
    )
    with discover(z) as found:
        (up,) = found.uploads
        paths = [f.path for f in up.files]
    assert "b.zip/c.zip" in paths and "b.zip/c.zip/d.zip" in paths, paths  # two levels opened
    assert not any(p.endswith("x.frag") for p in paths), f"a third level was opened: {paths}"
    assert not any(p.startswith("many.zip/") for p in paths), paths
    notes = " ".join(up.notes)
    assert "more than 5 entries" in notes and "broken.zip is not a readable zip" in notes, notes


def test_online_text_with_prose_around_the_shader(tmp_path: Path) -> None:
    """Issue 11 item 5: "Evo mog shadera za 4.2:" before #version failed to compile."""
    from grader.batch.pick import pick_shader

    body = shader("ana").decode().replace("\n", "</p><p>")
    page = ("<p>Evo mog shadera za 4.2:</p><p>" + body + "</p><p>Pozdrav, Ana</p>").encode()
    z = make_zip(tmp_path / "d.zip", {"Ana_1_assignsubmission_onlinetext/onlinetext.html": page})
    with discover(z) as found:
        (up,) = found.uploads
        pick = pick_shader(up, "normal-mapping")
    assert pick.source is not None
    text = pick.source.decode()
    assert text.startswith("#version") and "Evo" not in text and "Pozdrav" not in text, text[:80]
    assert "taken out of the text around it" in pick.reason, pick.reason
    assert "1 line before #version and 1 line after the last closing brace" in pick.reason
