"""The one Jinja2 environment of the HTML writers, and the filters their templates share.

Autoescaping is on for every template: file names, compiler messages and pose names come from
students. ``select_autoescape(["html"])`` alone would not do it: it matches names ending in
``.html``, and ours end in ``.html.j2``. ``StrictUndefined`` makes a misspelt name an error
instead of an empty cell.
"""

from __future__ import annotations

import base64
import re
from functools import cache
from pathlib import Path
from typing import Any

import jinja2
from markupsafe import Markup, escape

from grader.report import wording

TEMPLATES = Path(__file__).with_name("templates")

_CODE_IN_QUOTES = re.compile(r'"([^"\n]{2,400})"')
_CODE_CHARS = re.compile(r"[=();\[\]*/+]")
_NOT_IN_ID = re.compile(r"[^A-Za-z0-9_-]")


def prose(text: str | None) -> Markup:
    """Escape a hint; a quoted snippet that looks like code ("n = normalize(...);") becomes
    ``<code>``, the form students copy from."""
    s = text or ""
    out: list[str] = []
    pos = 0
    for m in _CODE_IN_QUOTES.finditer(s):
        if not _CODE_CHARS.search(m.group(1)):
            continue
        out.append(escape(s[pos : m.start()]))
        out.append(Markup("<code>%s</code>") % m.group(1))
        pos = m.end()
    out.append(escape(s[pos:]))
    return Markup("").join(out)


def anchor(name: Any, prefix: str) -> str:
    """An element id from a check id or pose name (which students never choose, but still)."""
    return prefix + _NOT_IN_ID.sub("-", str(name))


def data_uri(picture: bytes) -> str:
    """An embedded picture (PNG, WebP or JPEG, told by its first bytes): the page must open
    without its folder (mail, Moodle's file viewer)."""
    raw = bytes(picture)
    mime = (
        "image/webp"
        if raw[:4] == b"RIFF" and raw[8:12] == b"WEBP"
        else "image/jpeg"
        if raw[:2] == b"\xff\xd8"
        else "image/png"
    )
    return f"data:{mime};base64," + base64.b64encode(raw).decode("ascii")


def share(part: float, whole: float) -> float:
    """``part`` as a percentage of ``whole`` clamped to [0, 100], for bar widths."""
    return max(0.0, min(100.0, 100.0 * part / whole)) if whole > 0 else 0.0


@cache
def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        autoescape=jinja2.select_autoescape(["html", "html.j2"], default=True),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )
    env.filters.update(
        pts=wording.number,
        prose=prose,
        anchor=anchor,
        data_uri=data_uri,
        share=share,
        no_cli=wording.hint_off_command_line,
        outcome=wording.outcome,
    )
    env.tests["cli_pointer"] = wording.points_to_command_line
    return env


def render(template: str, **context: Any) -> str:
    return environment().get_template(template).render(**context)
