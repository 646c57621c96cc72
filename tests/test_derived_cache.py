"""The checks' student-independent values kept on disk give the same reports as computed."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from grader import paths
from grader.engine import Grader
from grader.references import derived_file
from grader.settings import Settings

CASES = {
    "normal-mapping": [
        "tests/corpus/normal-mapping/fail_no_tbn.frag",
        "tests/corpus/normal-mapping/real_learnopengl_tangent_space_literals.frag",
    ],
    "shadow-mapping": ["tests/corpus/shadow-mapping/fail_v_flipped_d3d.frag"],
}
ROOT = Path(__file__).resolve().parent.parent


def _report(g: Grader, rel: str) -> dict[str, object]:
    path = ROOT / rel
    d = g.grade(source=path.read_bytes(), submission=path.name).report.to_json()
    d.pop("timings", None)
    return d


@pytest.mark.parametrize("exercise", sorted(CASES))
def test_reports_are_the_same_with_the_derived_values_from_disk(
    exercise: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shared = Grader(Settings(exercise=exercise))
    shared.fixed()  # the shared cache holds the references now: copied, not rendered again
    key = shared.cache_key
    refs = paths.cache_dir() / f"references-{exercise}-{key}.sga"
    monkeypatch.setenv("SHADER_GRADER_CACHE", str(tmp_path))
    shutil.copy(refs, tmp_path)
    computed = Grader(Settings(exercise=exercise))
    first = [_report(computed, rel) for rel in CASES[exercise]]
    assert derived_file(exercise, key).is_file(), "the derived values were not saved"
    loaded = Grader(Settings(exercise=exercise))
    # every value is kept: one that is not would be derived, and the file rewritten, by
    # every cold process
    assert len(loaded.fixed().derived) == len(computed.fixed().derived), (
        f"{len(loaded.fixed().derived)} values loaded of {len(computed.fixed().derived)}"
    )
    again = [_report(loaded, rel) for rel in CASES[exercise]]
    for rel, a, b in zip(CASES[exercise], first, again, strict=True):
        assert a == b, f"{rel}: the report changed when the derived values came from disk"
