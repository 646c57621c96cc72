"""The resume cache: which reports in ``DIR/reports`` a rerun keeps, and why it re-grades others.

A report is current when its ``batch.cache_key`` equals the key this run computes for the same
student: the shader's bytes and the file they came from, the settings that change a verdict
(exercise, language, entry point) and the Grader's own ``cache_key`` (the package's source,
scenes, rubric, references, mistakes, size, renderer). Two exceptions: an ``internal_error`` is
never current (the grader's fault: try again), and a ``timeout`` is not current when this run
allows more time than the run that gave it.
"""

from __future__ import annotations

import hashlib
import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from grader.report.model import Report
from grader.settings import Settings

#: Bump when the batch's own part of a report changes meaning (invalidates every entry).
CACHE_VERSION = 2


def _sha(obj: Any) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, ensure_ascii=False).encode()).hexdigest()


def graded_key(settings: Settings, *, grader_key: str, source_sha256: str, origin: str) -> str:
    """The key of a report the workers made."""
    return _sha(
        {
            "v": CACHE_VERSION,
            "exercise": settings.exercise,
            "language": settings.language,
            "entry": settings.entry,
            "grader": grader_key,
            "source": source_sha256,
            "file": origin,
        }
    )


def no_shader_key(settings: Settings, *, reason: str, files: list[tuple[str, int]]) -> str:
    """The key of a report made without a grader (nothing to grade): what was looked at."""
    return _sha({"v": CACHE_VERSION, "exercise": settings.exercise, "why": reason, "files": files})


@dataclass(frozen=True)
class Stored:
    """A report as found in ``DIR/reports``: validated, and its JSON exactly as on disk."""

    report: Report
    data: dict[str, Any]

    @property
    def batch(self) -> dict[str, Any]:
        return self.report.batch or {}


def read_report(path: Path) -> Stored | None:
    """The report in ``path``, or None when there is none or it does not validate."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return Stored(Report.from_json(data), data)
    except (OSError, ValueError):
        return None


def why_stale(
    stored: Stored,
    key: str,
    *,
    grader_key: str | None,
    source_sha256: str | None,  # None: there is nothing to grade
    origin: str,
    timeout: float | None,  # this run's CPU limit (None: not known yet, nothing to time)
) -> str | None:
    """None when ``stored`` is current; else why not, one of REASONS' keys."""
    batch = stored.batch
    if stored.report.status == "internal_error":
        return "retry"
    if batch.get("cache_key") == key:
        given = batch.get("timeout")
        if (
            stored.report.status == "timeout"
            and timeout is not None
            and isinstance(given, int | float)
            and timeout > given
        ):
            return "timeout"
        return None
    if source_sha256 is None or batch.get("source_sha256") != source_sha256:
        return "changed"
    if stored.report.submission != origin:
        return "changed"
    if batch.get("grader_cache_key") != grader_key:
        return "grader"
    return "settings"


REASONS = {
    "grader": "grader changed since the last run: re-grading {n}",
    "changed": "{n} changed since the last run: re-grading them",
    "settings": "settings changed since the last run: re-grading {n}",
    "retry": "re-trying {n} that failed by the grader's fault in the last run",
    "timeout": "re-grading {n} that timed out, with more time",
}


def regrade_reason(reasons: Counter[str]) -> str:
    """One line for people: why reports that existed were graded again ("" when none were)."""
    return "; ".join(REASONS[r].format(n=reasons[r]) for r in REASONS if reasons[r])
