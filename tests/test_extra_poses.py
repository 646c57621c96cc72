"""--extra-poses: a TA's private poses are graded besides the published ones, catch a shader
tuned to the published ones, and are never shown to the student."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from grader import api
from grader.engine import Grader
from grader.errors import ConfigError
from grader.settings import Settings

ROOT = Path(__file__).resolve().parent.parent
PRIVATE = ROOT / "tests" / "data" / "private_poses_shadow.yaml"
REFERENCE = ROOT / "grader" / "data" / "reference_shaders" / "shadow_mapping.frag"


def tuned() -> bytes:
    """The reference, with its shadow test skipped for any light left of and above the
    published ones: every published pose (and stress pose) still sees the right shadows."""
    src = REFERENCE.read_text()
    out = src.replace(
        "bool lit = stored >= viewPosLight.z / xMaxDepth - 0.01;",
        "bool lit = stored >= viewPosLight.z / xMaxDepth - 0.01\n"
        "        || (lightPos.x < -1.0 && lightPos.y > 3.0);",
    )
    assert out != src
    return out.encode()


@pytest.fixture(scope="module")
def graders() -> Iterator[dict[str, Grader]]:
    made = {
        "published": Grader(Settings(exercise="shadow-mapping")),
        "private": Grader(Settings(exercise="shadow-mapping", extra_poses=PRIVATE)),
    }
    yield made
    for g in made.values():
        g.close()


def test_a_tuned_shader_passes_the_published_poses_only(graders: dict[str, Grader]) -> None:
    published = graders["published"].grade(source=tuned(), submission="tuned.frag").report
    private = graders["private"].grade(source=tuned(), submission="tuned.frag").report
    assert published.passed and published.score == 100, [
        (c.id, c.value) for c in published.checks if not c.passed
    ]
    failed = {c.id for c in private.checks if not c.passed}
    assert not private.passed and "shadow_placement" in failed, (private.score, failed)


def test_the_reference_still_passes_with_private_poses(graders: dict[str, Grader]) -> None:
    report = graders["private"].grade(source=REFERENCE.read_bytes(), submission="r.frag").report
    assert report.passed and report.score == 100, [(c.id, c.value) for c in report.checks]
    finite = next(c for c in report.checks if c.id == "finite_output")
    assert finite.metrics["renders"] == 114, finite.metrics  # 105 published + 9 variants of one


def test_private_poses_are_never_pictured(graders: dict[str, Grader]) -> None:
    graded = graders["private"].grade(source=tuned(), submission="tuned.frag", pictures=True)
    shown = [p.pose for p in graded.pictures]
    assert shown and not any(p.startswith("extra-") for p in shown), shown


def test_private_poses_change_the_resume_key(graders: dict[str, Grader]) -> None:
    assert graders["private"].cache_key != graders["published"].cache_key


def test_a_broken_pose_file_is_one_line_naming_file_and_key(tmp_path: Path) -> None:
    bad = tmp_path / "poses.yaml"
    bad.write_text("poses:\n  cameras: {a: {eye: [1, 2, 3], target: [0, 0, 0]}}\n")
    with pytest.raises(ConfigError, match=re.escape(f"{bad}: poses.lights")):
        api.check(path=REFERENCE, exercise="shadow-mapping", extra_poses=bad)
