"""The Moodle round trip against Moodle's own import rules (tests/moodle_importer.py, ported
from Moodle's code with commits and lines cited there and in docs/moodle.md).

A 300-student download, 10 % of it PDFs and .docx files, hand-entered grades and a stale row:
batch fills the exported worksheet, the ported importer reads it back as Moodle would.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
from pathlib import Path

import pytest
from fake_grader import FAKE, make_zip, shader
from moodle_importer import STRINGS, ImportRefused, Site, import_grades

from grader.batch import run_batch
from grader.errors import GraderError
from grader.report.moodle import grades_csv
from grader.settings import Settings

NM = Settings(exercise="normal-mapping")
STUDENTS = 300
FIRST_ID = 500001
EXPORTED = "Monday, 2 December 2024, 10:15 AM"  # userdate() of the export, English


def _is_document(i: int) -> bool:
    return i % 10 == 3  # 30 of 300


def _download(tmp_path: Path) -> Path:
    files: dict[str, bytes] = {}
    for i in range(STUDENTS):
        pid = FIRST_ID + i
        folder = f"Student Broj{i:03d}_{pid}_assignsubmission_file"
        if _is_document(i):
            name = "VO-V1-izvjestaj.pdf" if i % 20 == 3 else "rjesenje.docx"
            files[f"{folder}/{name}"] = (
                b"%PDF-1.4\x00binary" if name.endswith("pdf") else b"PK\x03\x04\x00"
            )
        else:
            files[f"{folder}/normal_mapping.frag"] = shader(f"s{i}", score=40 + (i % 61))
    return make_zip(tmp_path / "download.zip", files)


def _worksheet(lang: str, hand: dict[int, str]) -> bytes:
    """The worksheet as mod/assign/gradingtable.php exports it in download mode."""
    s = STRINGS[lang]
    header = [
        s["recordid"],
        "Full name",
        "Email address",
        "Status",
        s["grade"],
        "Maximum Grade",
        "Grade can be changed",
        "Last modified (submission)",
        s["lastmodifiedgrade"],
        s["feedbackcomments"],
    ]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for i in range(STUDENTS):
        pid = FIRST_ID + i
        grade = hand.get(pid, "")
        w.writerow(
            [
                f"{s['hiddenuser']}{pid}",
                f"Student Broj{i:03d}",
                f"s{i}@fer.hr",
                "Submitted for grading",
                grade,
                "10,00" if lang == "hr" else "10.00",
                "Yes",
                EXPORTED,
                EXPORTED if grade else "-",
                "Checked by hand" if grade else "",
            ]
        )
    return buf.getvalue().encode("utf-8")


def _site(hand: dict[int, str], stale: int) -> Site:
    exported = _dt.datetime.strptime(EXPORTED, "%A, %d %B %Y, %I:%M %p")
    t = exported.replace(tzinfo=_dt.timezone.utc).timestamp()
    site = Site(max_grade=10.0)
    for i in range(STUDENTS):
        pid = FIRST_ID + i
        site.grades[pid] = float(hand[pid]) if pid in hand else None
        if pid in hand:
            site.comments[pid] = "Checked by hand"
            site.modified[pid] = t
    site.grades[stale] = 4.0  # graded on the site after the worksheet was exported
    site.modified[stale] = t + 3600
    return site


def test_a_300_student_download_round_trips_through_moodles_import(tmp_path: Path) -> None:
    hand = {FIRST_ID + 7: "9.00", FIRST_ID + 8: "7.50"}
    stale = FIRST_ID + 11
    for lang in ("en", "hr"):
        sheet = tmp_path / f"worksheet-{lang}.csv"
        sheet.write_bytes(_worksheet(lang, hand))
        out = tmp_path / f"out-{lang}"
        res = run_batch(
            path=_download(tmp_path),
            out=out,
            settings=NM,
            jobs=2,
            worksheet=sheet,
            progress=False,
            factory=FAKE,
        )
        assert res.total == STUDENTS, res
        documents = [FIRST_ID + i for i in range(STUDENTS) if _is_document(i)]
        assert len(res.needs_person) == len(documents) == 30, res.needs_person
        assert all("no shader among the files uploaded" in n for n in res.needs_person)
        summary = (out / "summary.md").read_text(encoding="utf-8")
        assert "Needs a person" in summary and "Student Broj003" in summary, summary[-800:]
        assert "Student Broj003" in (out / "summary.html").read_text(encoding="utf-8")

        got = import_grades((out / "grades.csv").read_bytes(), _site(hand, stale), lang=lang)
        gradable = {FIRST_ID + i for i in range(STUDENTS) if not _is_document(i)}
        imported = set(got.imported)
        assert imported == gradable - set(hand) - {stale}, (
            f"{lang}: {len(imported)} imported; missing {sorted(gradable - imported)[:5]}, "
            f"extra {sorted(imported - gradable)[:5]}; skipped {list(got.skipped.items())[:5]}"
        )
        for pid in documents:
            assert got.skipped[pid] == "empty", (lang, pid, got.skipped.get(pid))
        for pid, grade in hand.items():
            assert got.skipped[pid] == "unchanged" and pid not in got.comments, (lang, pid)
            assert float(grade) == _site(hand, stale).grades[pid]
        assert got.skipped[stale] == "stale", got.skipped.get(stale)
        assert all(0 <= g <= 10 for g in got.imported.values()), max(got.imported.values())


def test_a_fresh_grades_csv_imports_into_its_maximum_only(tmp_path: Path) -> None:
    """Moodle skips a grade above the assignment's maximum: grades.csv is out of 100 unless
    --max-grade says otherwise; and only an English Moodle finds its columns."""
    src = make_zip(
        tmp_path / "d.zip",
        {
            f"S{i}_{FIRST_ID + i}_assignsubmission_file/a.frag": shader(f"s{i}", score=95)
            for i in range(5)
        },
    )
    res = run_batch(path=src, out=tmp_path / "o", settings=NM, jobs=1, progress=False, factory=FAKE)
    data = (res.out / "grades.csv").read_bytes()
    site = Site(max_grade=10.0, grades={FIRST_ID + i: None for i in range(5)})
    got = import_grades(data, site)
    assert set(got.skipped.values()) == {"out of range"} and not got.imported, got
    res = run_batch(
        path=src,
        out=tmp_path / "o10",
        settings=NM,
        jobs=1,
        max_grade=10,
        progress=False,
        factory=FAKE,
    )
    got = import_grades((res.out / "grades.csv").read_bytes(), site)
    assert set(got.imported) == set(site.grades), got
    assert all(9.0 <= g <= 10.0 for g in got.imported.values()), got.imported  # 95 % of 10
    try:
        import_grades(data, site, lang="hr")
    except ImportRefused:
        pass
    else:
        raise AssertionError("a Croatian Moodle found the English headers")


def test_a_rerun_keeps_each_rows_own_time(tmp_path: Path) -> None:
    """Item 6: a rerun that regrades nothing must not restamp Last modified (grade), or a grade
    changed in Moodle between the runs is overwritten on import."""
    src = make_zip(
        tmp_path / "d.zip",
        {
            f"S{i}_{FIRST_ID + i}_assignsubmission_file/a.frag": shader(f"s{i}", score=50)
            for i in range(3)
        },
    )
    out = tmp_path / "o"
    run_batch(path=src, out=out, settings=NM, jobs=1, max_grade=10, progress=False, factory=FAKE)
    first = (out / "grades.csv").read_text(encoding="utf-8")
    run_batch(path=src, out=out, settings=NM, jobs=1, max_grade=10, progress=False, factory=FAKE)
    assert (out / "grades.csv").read_text(encoding="utf-8") == first
    rows = list(csv.DictReader(io.StringIO(first)))
    stamp = _dt.datetime.fromisoformat(rows[0]["Last modified (grade)"]).timestamp()
    site = Site(max_grade=10.0, grades={FIRST_ID: 8.0}, modified={FIRST_ID: stamp + 3600})
    got = import_grades(first.encode(), site)
    assert got.skipped[FIRST_ID] == "stale", got  # the TA's 8.0 from after the run stays


def test_grades_csv_uses_each_reports_time() -> None:
    from grader.report.model import Report

    base = {
        "schema_version": 1,
        "exercise": "normal-mapping",
        "submission": "a.frag",
        "status": "graded",
        "passed": True,
        "score": 80,
        "max_score": 100,
        "checks": [],
        "student": {"name": "A", "participant": "1"},
    }
    r1 = Report.from_json(base | {"batch": {"graded_at": "2026-12-01T10:00:00+00:00"}})
    r2 = Report.from_json(base | {"student": {"name": "B", "participant": "2"}})
    when = _dt.datetime(2026, 12, 15, 9, 0, tzinfo=_dt.timezone.utc)
    rows = list(csv.DictReader(io.StringIO(grades_csv([r1, r2], when=when, max_grade=20))))
    assert [r["Last modified (grade)"] for r in rows] == [
        "2026-12-01T10:00:00+00:00",
        "2026-12-15T09:00:00+00:00",
    ], rows
    assert [r["Grade"] for r in rows] == ["16.00", "16.00"] and rows[0]["Maximum Grade"] == "20.00"


def test_a_wrong_worksheet_is_refused_before_anything_is_graded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A column named wrongly must not cost a TA the whole batch's time first."""
    src = make_zip(tmp_path / "d.zip", {f"S_{FIRST_ID}_assignsubmission_file/a.frag": shader("s")})
    sheet = tmp_path / "w.csv"
    sheet.write_bytes(_worksheet("en", {}))
    log = tmp_path / "log"
    monkeypatch.setenv("FAKE_GRADER_LOG", str(log))
    with pytest.raises(GraderError, match="no column 'Bodovi'"):
        run_batch(
            path=src,
            out=tmp_path / "o",
            settings=NM,
            jobs=1,
            worksheet=sheet,
            columns={"grade": "Bodovi"},
            progress=False,
            factory=FAKE,
        )
    assert not log.exists(), "graded before the worksheet was checked"
