"""run_batch end to end with the fake grader: hangs, crashes, caching, outputs."""

from __future__ import annotations

import json
import time
import zipfile
from pathlib import Path

import pytest
from fake_grader import FAKE, make_zip, shader

from grader.batch import run_batch
from grader.errors import GraderError
from grader.settings import Settings

NM = Settings(exercise="normal-mapping")


def _download(tmp_path: Path) -> Path:
    return make_zip(
        tmp_path / "download.zip",
        {
            "Ana Kovačević_100001_assignsubmission_file/normal_mapping.frag": shader("ana"),
            "Ivan Đurić_100002_assignsubmission_file_/src/a.frag": shader("ivan", score=40),
            "Šime Žić_100003_assignsubmission_file_report.pdf": b"%PDF-1.4\x00",
            "Ćiro Čop_100004_assignsubmission_onlinetext/onlinetext.html": b"<p>#version 330 core</p><p>void main() { }</p><p>// SCORE=75</p>",
            "Hana Hang_100005_assignsubmission_file/x.frag": shader("HANG"),
            "Kruno Crash_100006_assignsubmission_file/x.frag": shader("CRASH"),
            "Rina Raise_100007_assignsubmission_file/x.frag": shader("RAISE"),
            "Bora Bad_100008_assignsubmission_file/x.frag": shader("BADREPORT"),
            "Tea Tih_100009_assignsubmission_file/x.frag": b"no shader here, just words",
        },
    )


def _log_lines(log: Path) -> list[str]:
    return log.read_text(encoding="utf-8").splitlines() if log.exists() else []


def test_batch_survives_hang_crash_and_bad_reports(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    log = tmp_path / "grades.log"
    monkeypatch.setenv("FAKE_GRADER_LOG", str(log))
    out = tmp_path / "out"
    res = run_batch(
        path=_download(tmp_path),
        out=out,
        settings=NM.replace(timeout=2.0),
        jobs=2,
        progress=False,
        factory=FAKE,
    )
    assert (res.total, res.graded, res.cached, res.ungradable) == (9, 9, 0, 5), res
    results = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert results["schema_version"] == 1 and results["exercise"] == "normal-mapping"
    by_name = {r["student"]["name"]: r for r in results["submissions"]}
    assert len(by_name) == 9, sorted(by_name)
    status = {n: r["status"] for n, r in by_name.items()}
    assert status == {
        "Ana Kovačević": "graded",
        "Ivan Đurić": "graded",
        "Šime Žić": "invalid_input",
        "Ćiro Čop": "graded",
        "Hana Hang": "timeout",
        "Kruno Crash": "internal_error",
        "Rina Raise": "internal_error",
        "Bora Bad": "internal_error",
        "Tea Tih": "compile_error",  # a .frag that is not GLSL is for the compiler to judge
    }, status
    assert by_name["Ivan Đurić"]["score"] == 52, by_name["Ivan Đurić"]["score"]
    assert by_name["Ćiro Čop"]["score"] == 80, by_name["Ćiro Čop"]["score"]
    assert by_name["Ana Kovačević"]["student"] == {"name": "Ana Kovačević", "participant": "100001"}
    assert "killed by SIGSEGV" in by_name["Kruno Crash"]["message"], by_name["Kruno Crash"]
    assert "2 times" in by_name["Kruno Crash"]["message"]
    assert "bad report" in by_name["Bora Bad"]["message"], by_name["Bora Bad"]["message"]
    # a PDF is read for the shader in it (test_batch_pdf.py); this one is no PDF at all
    assert "report.pdf cannot be read as a PDF" in by_name["Šime Žić"]["message"]
    hang = by_name["Hana Hang"]["message"]
    assert "no answer after 6 s on the clock" in hang and "limit of 2 s of CPU time" in hang, hang
    assert by_name["Ivan Đurić"]["submission"] == (
        "Ivan Đurić_100002_assignsubmission_file_/src/a.frag"
    )
    for r in results["submissions"]:
        key = r["batch"]["key"]
        assert json.loads((out / "reports" / f"{key}.json").read_text("utf-8")) == r
        assert (out / "html" / f"{key}.html").is_file(), key
        assert (out / "gradescope" / f"{key}.json").is_file(), key
        assert {c["id"] for c in r["checks"]} >= {"compiles", "image_match"}, key
    ana_html = (out / "html" / "Ana Kovačević_100001.html").read_text("utf-8")
    assert "Ana Kovačević_100001_assignsubmission_file/normal_mapping.frag" in ana_html
    for name in ("grades.csv", "feedback.zip", "junit.xml", "summary.md", "summary.html"):
        assert (out / name).is_file(), name
    assert "Ana Kovačević" in (out / "grades.csv").read_text("utf-8")
    with zipfile.ZipFile(out / "feedback.zip") as zf:
        names = sorted(zf.namelist())
    assert "Ana Kovačević_100001_assignsubmission_file/feedback.html" in names, names
    assert "Ivan Đurić_100002_assignsubmission_file_/feedback.html" in names, names
    assert len(names) == 9, names

    # Rerun: nothing is graded again except internal errors (the grader's fault).
    before = len(_log_lines(log))
    res2 = run_batch(
        path=_download(tmp_path),
        out=out,
        settings=NM.replace(timeout=2.0),
        jobs=2,
        progress=False,
        factory=FAKE,
    )
    assert (res2.graded, res2.cached, res2.regraded) == (3, 6, 3), res2
    assert res2.regrade_reason == "re-trying 3 that failed by the grader's fault in the last run"
    assert len(_log_lines(log)) == before, _log_lines(log)[before:]


def test_grader_cache_key_change_regrades(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    src = make_zip(
        tmp_path / "d.zip",
        {f"S{i} Š_{i}_assignsubmission_file/a.frag": shader(str(i)) for i in range(1, 5)},
    )
    out = tmp_path / "out"
    kw = {"path": src, "out": out, "settings": NM, "jobs": 2, "progress": False, "factory": FAKE}
    first = run_batch(**kw)  # type: ignore[arg-type]
    assert (first.graded, first.cached) == (4, 0), first
    again = run_batch(**kw)  # type: ignore[arg-type]
    assert (again.graded, again.cached) == (0, 4), again
    monkeypatch.setenv("FAKE_GRADER_KEY", "fake-2 (new rubric)")
    changed = run_batch(**kw)  # type: ignore[arg-type]
    assert (changed.graded, changed.cached) == (4, 0), changed
    # A changed submission is graded again, the others are not.
    make_zip(
        src,
        {
            f"S{i} Š_{i}_assignsubmission_file/a.frag": shader(str(i) + ("x" * (i == 2)))
            for i in range(1, 5)
        },
    )
    edited = run_batch(**kw)  # type: ignore[arg-type]
    assert (edited.graded, edited.cached) == (1, 3), edited


def test_a_timeout_is_kept_unless_the_rerun_allows_more_time(tmp_path: Path) -> None:
    src = make_zip(tmp_path / "d.zip", {"H H_1_assignsubmission_file/a.frag": shader("HANG")})
    kw = {"path": src, "out": tmp_path / "out", "jobs": 1, "progress": False, "factory": FAKE}
    first = run_batch(settings=NM.replace(timeout=0.5), **kw)  # type: ignore[arg-type]
    assert (first.graded, first.ungradable) == (1, 1), first
    same = run_batch(settings=NM.replace(timeout=0.5), **kw)  # type: ignore[arg-type]
    assert (same.graded, same.cached) == (0, 1), same
    longer = run_batch(settings=NM.replace(timeout=0.8), **kw)  # type: ignore[arg-type]
    assert (longer.graded, longer.regraded) == (1, 1), longer
    assert longer.regrade_reason == "re-grading 1 that timed out, with more time", longer


def test_the_limit_is_cpu_time_not_the_clock(tmp_path: Path) -> None:
    """A submission slow on the clock but light on the CPU is graded; one that uses the CPU
    past the limit is stopped by the kernel (SIGXCPU) and is a timeout naming the limit."""
    src = make_zip(
        tmp_path / "d.zip",
        {
            "Spo Ri_1_assignsubmission_file/a.frag": shader("SLEEP=2.5"),
            "Vr Ti_2_assignsubmission_file/a.frag": shader("SPIN"),
        },
    )
    t0 = time.monotonic()
    res = run_batch(
        path=src,
        out=tmp_path / "out",
        settings=NM.replace(timeout=1.0),  # the backstop on the clock: 3 s
        jobs=2,
        progress=False,
        factory=FAKE,
    )
    took = time.monotonic() - t0
    results = json.loads((tmp_path / "out" / "results.json").read_text(encoding="utf-8"))
    by_name = {r["student"]["name"]: r for r in results["submissions"]}
    assert by_name["Spo Ri"]["status"] == "graded", by_name["Spo Ri"]
    spin = by_name["Vr Ti"]
    assert spin["status"] == "timeout", spin["status"]
    assert "more than its limit of 1 s of CPU time" in spin["message"], spin["message"]
    assert spin["time_limit"]["cpu_seconds"] == 1.0 and spin["time_limit"]["given"], spin
    assert took < 2.9 + 5, f"the CPU limit stopped the spinning worker after {took:.1f} s"
    assert res.ungradable == 1, res


def test_plain_folder_and_output_inside_input(tmp_path: Path) -> None:
    root = tmp_path / "subs"
    root.mkdir()
    (root / "ana.frag").write_bytes(shader("a"))
    (root / "Ivo Ivić").mkdir()
    (root / "Ivo Ivić" / "main.frag").write_bytes(shader("i"))
    (root / "Prazan").mkdir()
    out = root / "graded"
    for _ in range(2):
        res = run_batch(path=root, out=out, settings=NM, jobs=1, progress=False, factory=FAKE)
        assert res.total == 3, (res.total, res.warnings)
    results = json.loads((out / "results.json").read_text("utf-8"))
    names = [
        (r["student"]["name"], r["student"]["participant"], r["status"])
        for r in results["submissions"]
    ]
    assert names == [
        ("ana", None, "graded"),
        ("Ivo Ivić", None, "graded"),
        ("Prazan", None, "invalid_input"),
    ], names


def test_worker_that_cannot_start_is_an_environment_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("FAKE_GRADER_FAIL_INIT", "1")
    src = make_zip(
        tmp_path / "d.zip",
        {
            "A A_1_assignsubmission_file/a.frag": shader(),
            "B B_2_assignsubmission_file/a.pdf": b"%PDF",
        },
    )
    with pytest.raises(GraderError, match="no GL today"):
        run_batch(path=src, out=tmp_path / "out", settings=NM, jobs=1, progress=False, factory=FAKE)
    # What needed no grader is kept for the rerun.
    assert (tmp_path / "out" / "reports" / "B B_2.json").is_file()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"path": "missing.zip"}, "no such file"),
        ({"jobs": 0}, "at least 1"),
        ({"worksheet": "nope.csv"}, "no such worksheet"),
    ],
)
def test_called_wrongly(tmp_path: Path, kwargs: dict[str, object], match: str) -> None:
    src = make_zip(tmp_path / "d.zip", {"A A_1_assignsubmission_file/a.frag": shader()})
    args: dict[str, object] = {
        "path": src,
        "out": tmp_path / "o",
        "settings": NM,
        "progress": False,
        "factory": FAKE,
    }
    args.update(
        {k: tmp_path / str(v) if k in ("path", "worksheet") else v for k, v in kwargs.items()}
    )
    with pytest.raises(GraderError, match=match):
        run_batch(**args)  # type: ignore[arg-type]


def test_not_a_zip(tmp_path: Path) -> None:
    bad = tmp_path / "x.zip"
    bad.write_bytes(b"not a zip at all")
    with pytest.raises(GraderError, match="not a folder or a zip"):
        run_batch(path=bad, out=tmp_path / "o", settings=NM, progress=False, factory=FAKE)


def test_progress_bar_and_plain_lines() -> None:
    import io

    from grader.batch.progress import Progress

    bar_out = io.StringIO()
    bar = Progress(4, bar=True, stream=bar_out)
    bar.add(cached=True)
    bar.start_grading()
    for _ in range(3):
        bar.add(ungradable=True)
    bar.finish()
    text = bar_out.getvalue()
    assert "\r" in text and "4/4" in text, text
    assert "3 graded · 1 already current · 3 ungradable" in text, text
    assert "failed" not in text, text
    lines_out = io.StringIO()
    plain = Progress(20, bar=False, stream=lines_out)
    plain.start_grading()
    for i in range(20):
        plain.add(ungradable=i == 0)
    plain.finish()
    lines = lines_out.getvalue().splitlines()
    assert "\r" not in lines_out.getvalue()
    assert 2 <= len(lines) <= 12, lines
    assert lines[-1].startswith("batch: 20/20 done · 20 graded · 0 already current"), lines[-1]
    assert "1 ungradable" in lines[-1] and "failed" not in lines_out.getvalue(), lines
    assert "ETA" in lines[1], lines
    assert Progress.auto(1, None, io.StringIO())._bar is None  # not a terminal: plain lines
    assert Progress.auto(1, False, io.StringIO())._bar is None


def test_worksheet_rows_a_person_filled_in_are_kept_unless_overwrite(tmp_path: Path) -> None:
    """Issue 11 item 2, end to end: the batch keeps a TA's hand-entered grade and comment,
    lists the row in the summary, and replaces it only with overwrite."""
    download = make_zip(
        tmp_path / "download.zip",
        {
            "Ana Kovačević_100001_assignsubmission_file/nm.frag": shader("ana", score=40),
            "Ivan Đurić_100002_assignsubmission_file/nm.frag": shader("ivan", score=80),
        },
    )
    worksheet = tmp_path / "worksheet.csv"
    worksheet.write_text(
        "Identifier,Full name,Email address,Status,Grade,Maximum Grade,Grade can be changed,"
        "Last modified (submission),Online text,Last modified (grade),Feedback comments\n"
        "Participant 100001,Ana Kovačević,ana@fer.hr,Submitted for grading,9.00,10.00,Yes,"
        "-,,-,Graded by hand\n"
        "Participant 100002,Ivan Đurić,ivan@fer.hr,Submitted for grading,,10.00,Yes,-,,-,\n",
        encoding="utf-8",
    )
    kept_out, new_out = tmp_path / "kept", tmp_path / "new"
    res = run_batch(
        path=download,
        out=kept_out,
        settings=NM,
        worksheet=worksheet,
        progress=False,
        factory=FAKE,
    )
    grades = (kept_out / "grades.csv").read_text(encoding="utf-8").splitlines()
    assert grades[1].split(",")[4] == "9.00" and grades[1].endswith("Graded by hand"), grades[1]
    scores = {
        r["student"]["participant"]: r["score"]
        for r in json.loads((kept_out / "results.json").read_text(encoding="utf-8"))["submissions"]
    }
    assert grades[2].split(",")[4] == f"{scores['100002'] / 10:.2f}", grades[2]
    assert any("100001" in w and "kept" in w for w in res.worksheet_warnings), res
    summary = (kept_out / "summary.md").read_text(encoding="utf-8")
    assert "Worksheet rows kept" in summary and "Participant 100001" in summary, summary

    run_batch(
        path=download,
        out=new_out,
        settings=NM,
        worksheet=worksheet,
        overwrite=True,
        progress=False,
        factory=FAKE,
    )
    grades = (new_out / "grades.csv").read_text(encoding="utf-8").splitlines()
    assert grades[1].split(",")[4] == f"{scores['100001'] / 10:.2f}" != "9.00", grades[1]
