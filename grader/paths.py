"""Where the data (scenes, shaders) and the caches live."""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path


def _data_root() -> Path:
    """The package's data folder (installed with it, so a wheel works as a checkout does), or
    the folder SHADER_GRADER_DATA names (scenes/, reference_shaders/, student_templates/)."""
    given = os.environ.get("SHADER_GRADER_DATA")
    if given:
        return Path(given)
    found = resources.files("grader") / "data"
    if not isinstance(found, Path):  # a zipped import: Mesa and our loaders need real files
        raise RuntimeError(
            "shader-grader's data is inside a zip archive; install it unpacked (pip install)"
        )
    return found


DATA = _data_root()
SCENES = DATA / "scenes"
REFERENCES = DATA / "reference_shaders"
TEMPLATES = DATA / "student_templates"
#: The source checkout, when this is one: tests/corpus lives there (calibrate, bench).
CHECKOUT = Path(__file__).resolve().parent.parent

EXERCISES = ("normal-mapping", "shadow-mapping")


def corpus_dir() -> Path:
    """The test corpus of a source checkout (an installed package has none)."""
    from grader.errors import UsageError

    folder = CHECKOUT / "tests" / "corpus"
    if not folder.is_dir():
        raise UsageError(
            "the test corpus (tests/corpus) comes with a source checkout, not with an installed "
            "shader-grader: run this from a clone of the repository, or pass --corpus DIR"
        )
    return folder


def cache_dir() -> Path:
    """The user's cache folder for Mesa's shader cache and reference renders."""
    base = os.environ.get("SHADER_GRADER_CACHE") or os.environ.get("XDG_CACHE_HOME")
    root = Path(base) if base else Path.home() / ".cache"
    if not os.environ.get("SHADER_GRADER_CACHE"):
        root = root / "shader-grader"
    return root
