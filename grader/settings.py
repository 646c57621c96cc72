"""One frozen settings object per grading run: made once at the boundary (CLI or API), passed
down unchanged, sent whole to worker processes. CLI defaults are read from it, so no layer
declares ``size`` or ``timeout`` a second time.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from grader.errors import UsageError
from grader.paths import EXERCISES

#: The calibrated grading size (docs/calibration.md): the smallest with no wrong verdict and
#: flat margins at all canonical poses.
DEFAULT_SIZE = 96
SIZE_RANGE = (32, 1024)
#: Known-mistake distances are measured on small renders: the nearest mistake does not change
#: with size, the time does.
DIAGNOSIS_SIZE = 64
#: The report's pictures are for a person's eyes, not for measuring.
PICTURE_SIZE = 256
#: "half" keeps every other camera of each light, to measure what the pose set buys.
POSE_SETS = ("all", "half")
LANGUAGES = ("glsl", "hlsl")


@dataclass(frozen=True)
class Settings:
    """What a verdict depends on besides the submission's bytes and our data files."""

    exercise: str
    size: int = DEFAULT_SIZE
    rubric: Path | None = None
    pose_set: str = "all"
    #: CPU seconds one submission may use; None: derived from the reference's cost here,
    #: the same rule for `check` and `batch` (grader.limits)
    timeout: float | None = None
    language: str | None = None  # None: detected per file
    entry: str | None = None  # HLSL entry point; None: from the technique
    #: a TA's private poses (scene.with_extra_poses), graded besides the published ones
    extra_poses: Path | None = None

    def __post_init__(self) -> None:
        if self.exercise not in EXERCISES:
            raise UsageError(
                f"unknown exercise {self.exercise!r}; choose one of: {', '.join(EXERCISES)}"
            )
        lo, hi = SIZE_RANGE
        if (
            isinstance(self.size, bool)
            or not isinstance(self.size, int)
            or not lo <= self.size <= hi
        ):
            raise UsageError(f"--size must be between {lo} and {hi}, got {self.size}")
        if self.pose_set not in POSE_SETS:
            raise UsageError(
                f"unknown pose set {self.pose_set!r}; choose one of: {', '.join(POSE_SETS)}"
            )
        if self.timeout is not None and not self.timeout > 0:
            raise UsageError(f"--timeout must be positive, got {self.timeout}")
        if self.language is not None and self.language not in LANGUAGES:
            raise UsageError(f"unknown language {self.language!r}; choose glsl or hlsl")
        for name in ("rubric", "extra_poses"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, Path(getattr(self, name)))

    def check_data(self) -> None:
        """Read the caller's own files (rubric, private poses) now: a broken one is a
        ConfigError naming file and key before any worker starts."""
        if self.rubric is not None:  # ours are tested; loading one costs numpy's import
            from grader.rubric import load_rubric

            load_rubric(self.exercise, self.rubric)
        if self.extra_poses is not None:
            from grader.scene import load_scene, with_extra_poses

            with_extra_poses(load_scene(self.exercise), self.extra_poses)

    def replace(self, **changes: Any) -> Settings:
        return dataclasses.replace(self, **changes)

    def to_json(self) -> dict[str, Any]:
        """Plain JSON for a worker's command line: a worker rebuilds exactly this object."""
        d = dataclasses.asdict(self)
        for name in ("rubric", "extra_poses"):
            d[name] = str(d[name]) if d[name] is not None else None
        return d

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Settings:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(data) - known
        if unknown:
            raise UsageError(f"unknown settings: {', '.join(sorted(unknown))}")
        return cls(**data)  # __post_init__ makes the paths Paths


def field_default(name: str) -> Any:
    """A field's default, for the CLI's option defaults."""
    for f in dataclasses.fields(Settings):
        if f.name == name:
            return f.default
    raise KeyError(name)
