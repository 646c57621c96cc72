"""What a verdict depends on, as one digest: the resume key of a batch and the disk caches.

A verdict depends on the grader's own code as much as on its data, so the key covers the
package's source next to scenes, rubric, references, templates and known mistakes; a changed
threshold in a check module re-grades a rerun instead of keeping stale grades.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable
from fnmatch import fnmatch
from functools import cache
from pathlib import Path

from grader import paths

PACKAGE = Path(__file__).resolve().parent
#: The package's files a report depends on: code, templates (with their CSS) and the schema.
SOURCE_PATTERNS = ("*.py", "*.j2", "*.css", "*.json")


def _files(folder: Path, patterns: Iterable[str]) -> list[Path]:
    """The files under ``folder`` whose names match a pattern, in a stable order; one walk of
    the tree (a glob per pattern walked it once each: half of a cold ``check``'s digest time)."""
    pats = tuple(patterns)
    found = []
    for root, dirs, names in os.walk(folder):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        found += [Path(root, n) for n in names if any(fnmatch(n, p) for p in pats)]
    return sorted(found)


def files_digest(files: Iterable[Path], *, root: Path) -> str:
    h = hashlib.sha256()
    for f in files:
        rel = f.relative_to(root).as_posix() if f.is_relative_to(root) else f.as_posix()
        h.update(rel.encode() + b"\0")
        h.update(f.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


@cache
def source_digest() -> str:
    """The grader package's own code and templates."""
    code = [f for f in _files(PACKAGE, SOURCE_PATTERNS) if not f.is_relative_to(PACKAGE / "data")]
    return files_digest(code, root=PACKAGE)[:20]


@cache
def data_digest(exercise: str) -> str:
    """An exercise's scene (with its known mistakes and assets), references and template."""
    stem = exercise.replace("-", "_")
    files = _files(paths.SCENES / exercise, ("*",))
    files += sorted(paths.REFERENCES.glob(f"{stem}*"))
    files += sorted(paths.TEMPLATES.glob(f"{stem}*"))
    return files_digest(files, root=paths.DATA)[:20]


def grading_key(*parts: str) -> str:
    """One key from the digests above and the run's own settings (size, rubric, renderer)."""
    return hashlib.sha256("|".join(parts).encode()).hexdigest()[:20]
