"""Where the data (scenes, shaders) and the caches live."""

from __future__ import annotations

import os
from pathlib import Path

#: The repository root: scenes/, reference_shaders/ and student_templates/ live beside grader/.
ROOT = Path(os.environ.get("SHADER_GRADER_DATA", Path(__file__).resolve().parent.parent))
SCENES = ROOT / "scenes"
REFERENCES = ROOT / "reference_shaders"
TEMPLATES = ROOT / "student_templates"

EXERCISES = ("normal-mapping", "shadow-mapping")


def cache_dir() -> Path:
    """The user's cache folder for Mesa's shader cache and reference renders."""
    base = os.environ.get("SHADER_GRADER_CACHE") or os.environ.get("XDG_CACHE_HOME")
    root = Path(base) if base else Path.home() / ".cache"
    if not os.environ.get("SHADER_GRADER_CACHE"):
        root = root / "shader-grader"
    return root
