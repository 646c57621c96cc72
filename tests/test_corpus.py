"""Every corpus shader gets the verdict its header expects, and the thresholds keep a margin.

tests/corpus/<exercise>/*: `// expect: pass|fail`, `// fails: <checks that must fail>`,
`// status: graded|compile_error|timeout`. Timeout cases go through api.check (a child process
with a wall-clock limit); the rest through one in-process Grader per exercise.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from grader import api, checks
from grader.corpus import Case, load_corpus, margins
from grader.engine import Grader
from grader.paths import EXERCISES
from grader.settings import Settings

ROOT = Path(__file__).resolve().parent.parent
CASES = [c for ex in EXERCISES for c in load_corpus(ROOT / "tests" / "corpus" / ex, ex)]
# Thresholds sit between the worst correct shader and the best mistake by at least this factor
# (in the measure's own scale: distances for "lower is better", 1 - value for "higher").
MARGIN = 2.0


@pytest.fixture(scope="module")
def graders() -> Any:
    made = {ex: Grader(Settings(exercise=ex)) for ex in EXERCISES}
    yield made
    for g in made.values():
        g.close()


_reports: dict[Path, dict[str, Any]] = {}


def grade(graders: Any, case: Case) -> dict[str, Any]:
    if case.file not in _reports:
        if case.status == "timeout":
            report = api.check(path=case.file, exercise=case.exercise, timeout=4.0)
        else:
            report = (
                graders[case.exercise]
                .grade(source=case.file.read_bytes(), submission=case.file.name)
                .report
            )
        _reports[case.file] = report.to_json()
    return _reports[case.file]


def test_corpus_is_big_enough() -> None:
    for ex in EXERCISES:
        ok = [c for c in CASES if c.exercise == ex and c.expect_pass]
        bad = [c for c in CASES if c.exercise == ex and not c.expect_pass]
        assert len(ok) >= 6 and len(bad) >= 12, f"{ex}: {len(ok)} correct, {len(bad)} mistakes"


@pytest.mark.parametrize("case", CASES, ids=[f"{c.exercise}/{c.file.name}" for c in CASES])
def test_corpus_verdict(graders: Any, case: Case) -> None:
    if not case.known:
        _verdict(graders, case)
        return
    try:
        _verdict(graders, case)
    except AssertionError as exc:
        pytest.xfail(f"known: {case.known}; {str(exc).splitlines()[0][:300]}")
    pytest.fail(f"{case.file.name} now gets its expected verdict: remove its '// known:' line")


def _verdict(graders: Any, case: Case) -> None:
    report = grade(graders, case)
    summary = ", ".join(
        f"{c['id']}={'ok' if c['passed'] else 'FAIL'}({c.get('value', '-')})"
        for c in report["checks"]
    )
    assert report["status"] == case.status, (
        f"status {report['status']}, expected {case.status}: {summary}"
    )
    assert [c["id"] for c in report["checks"]] == list(checks.ids(case.exercise))
    assert report["passed"] is case.expect_pass, (
        f"passed={report['passed']} ({report['score']}): {summary}"
    )
    failed = {c["id"] for c in report["checks"] if not c["passed"]}
    missing = set(case.fails) - failed
    assert not missing, f"these checks should fail but passed: {sorted(missing)}; {summary}"
    if case.exact:  # the checks that fail on their own; any other failure must name one as cause
        own = {c["id"] for c in report["checks"] if c.get("state") == "failed"}
        assert own - set(case.either) == set(case.fails), (
            f"failed on their own {sorted(own)}, expected exactly {sorted(case.fails)}; {summary}"
        )
        stray = {
            c["id"]: c.get("cause")
            for c in report["checks"]
            if c.get("state") == "not_measured" and c.get("cause") not in own
        }
        assert not stray, f"not measured because of checks that passed: {stray}; {summary}"
    if case.diagnosis is not None:
        named = [d["id"] for d in report.get("diagnoses") or ()]
        assert set(named) == set(case.diagnosis), (
            f"diagnoses {named}, expected {list(case.diagnosis) or 'none'}; {summary}"
        )
    if case.expect_pass:
        assert report["score"] == report["max_score"], f"score {report['score']}: {summary}"
        assert not report.get("diagnoses"), f"a correct shader got diagnoses {report['diagnoses']}"


@pytest.mark.parametrize("exercise", EXERCISES)
def test_thresholds_keep_a_margin(graders: Any, exercise: str) -> None:
    """For each check: worst correct value and best must-fail value, both far from the threshold."""
    cases = [c for c in CASES if c.exercise == exercise and c.status == "graded" and not c.known]
    reports = {c.file: grade(graders, c) for c in cases}
    problems = [
        f"{m.check}: worst correct {m.worst_correct:.4g}, best mistake {m.best_mistake}, "
        f"threshold {m.threshold} (margins {m.correct_margin:.2f} / {m.mistake_margin})"
        for m in margins(cases, reports)
        if m.correct_margin < MARGIN or (m.mistake_margin is not None and m.mistake_margin < MARGIN)
    ]
    assert not problems, "; ".join(problems)


# -- the student kit grades the corpus as the live grader does ------------------------------


@pytest.fixture(scope="module")
def kit_graders(kit_folder: Path) -> Any:
    """Graders on the built kit's stored evidence (in this process, beside the live ones)."""
    from grader import evidence

    root = kit_folder / "grader" / "data" / evidence.FOLDER
    manifest = evidence.Manifest.read(root / evidence.MANIFEST)
    made = {
        ex: Grader(Settings(exercise=ex), store=evidence.Store(root, manifest, ex))
        for ex in EXERCISES
    }
    yield made
    for g in made.values():
        g.close()


GRADED = [c for c in CASES if c.status != "timeout"]


@pytest.mark.slow
@pytest.mark.parametrize("case", GRADED, ids=[f"{c.exercise}/{c.file.name}" for c in GRADED])
def test_kit_verdict_is_the_live_one(graders: Any, kit_graders: Any, case: Case) -> None:
    """Status, passed, the failed checks and the diagnoses equal; the score within 1 point."""
    live = grade(graders, case)
    mine = (
        kit_graders[case.exercise]
        .grade(source=case.file.read_bytes(), submission=case.file.name)
        .report.to_json()
    )

    def verdict(r: dict[str, Any]) -> tuple[Any, ...]:
        failed = sorted(c["id"] for c in r["checks"] if not c["passed"])
        return r["status"], r["passed"], failed, [d["id"] for d in r.get("diagnoses", [])]

    assert verdict(mine) == verdict(live), f"kit {verdict(mine)}, live {verdict(live)}"
    assert abs(mine["score"] - live["score"]) <= 1, f"kit {mine['score']}, live {live['score']}"


@pytest.mark.parametrize("exercise", EXERCISES)
def test_no_report_names_two_mistakes_that_cannot_both_hold(graders: Any, exercise: str) -> None:
    """Issue 14: a mistake that changes nothing once another is made (a lookup of any kind
    where the depth units already put nothing in shadow) is not named beside it."""
    diagnoser = graders[exercise].diagnoser()
    by_id = {m.id: m for m in diagnoser.mistakes}
    clashes = []
    for case in (c for c in CASES if c.exercise == exercise and c.status == "graded"):
        named = [d["id"] for d in grade(graders, case).get("diagnoses") or ()]
        for i, a in enumerate(named):
            for b in named[i + 1 :]:
                if diagnoser.moot(by_id[a], by_id[b]) or diagnoser.moot(by_id[b], by_id[a]):
                    clashes.append(f"{case.file.name}: {a} and {b}")
    assert not clashes, f"named together though one is moot beside the other: {clashes}"
