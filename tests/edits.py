"""Shaders written from a file of ours by regular-expression edits (each must apply once)."""

from __future__ import annotations

import re
from pathlib import Path


def edited(path: Path, *subs: tuple[str, str]) -> bytes:
    """``path``'s text with each (pattern, replacement) applied to its first match."""
    src = path.read_text(encoding="utf-8")
    for old, new in subs:
        out = re.sub(old, new, src, count=1)
        assert out != src, f"{old!r} not found in {path.name}"
        src = out
    return src.encode()
