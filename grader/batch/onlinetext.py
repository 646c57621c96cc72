"""The shader a student pasted into Moodle's online text editor.

Moodle exports an online text submission as ``onlinetext.html``:
``<!DOCTYPE html><html><head><meta charset="UTF-8"></head><body>TEXT</body></html>``, TEXT being
the editor's HTML (Atto/TinyMCE): lines as ``<p>…</p>`` or ``<br>``, ``&lt;``/``&amp;``/``&nbsp;``
escapes, sometimes a ``<pre>`` block. This turns it back into source text.
"""

from __future__ import annotations

import html
import re
from html.parser import HTMLParser

_BLOCK = {
    "p",
    "div",
    "pre",
    "li",
    "ul",
    "ol",
    "h1",
    "h2",
    "h3",
    "h4",
    "h5",
    "h6",
    "tr",
    "table",
    "blockquote",
    "section",
    "article",
    "code_block",
}
_SKIP = {"script", "style", "head", "title"}
_INVISIBLE = dict.fromkeys(map(ord, "\u200b\u200c\u200d\u2060\ufeff"), None)
_SPACES = {ord("\u00a0"): " ", ord("\u2009"): " ", ord("\u202f"): " ", ord("\u2003"): " "}


class _TextExtractor(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.out: list[str] = []
        self.pre: list[str] = []
        self._skip = 0
        self._in_pre = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag in _SKIP:
            self._skip += 1
        elif tag == "br":
            self._emit("\n")
        elif tag in _BLOCK:
            self._break()
            if tag == "pre":
                self._in_pre += 1
                self.pre.append("")

    def handle_startendtag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "br":
            self._emit("\n")

    def handle_endtag(self, tag: str) -> None:
        if tag in _SKIP:
            self._skip = max(0, self._skip - 1)
        elif tag in _BLOCK:
            if tag == "pre":
                self._in_pre = max(0, self._in_pre - 1)
            self._break()

    def handle_data(self, data: str) -> None:
        if self._skip:
            return
        if not self._in_pre:
            # Outside <pre>, source newlines in the HTML are not line breaks of the text.
            data = re.sub(r"[\r\n]+", " ", data)
        self._emit(data)

    def _break(self) -> None:
        """End the current line unless it is already ended (paragraphs are lines)."""
        if self.out and not self.out[-1].endswith("\n"):
            self._emit("\n")

    def _emit(self, text: str) -> None:
        if self._skip:
            return
        self.out.append(text)
        if self._in_pre and self.pre:
            self.pre[-1] += text


def _tidy(text: str) -> str:
    text = text.translate(_INVISIBLE).translate(_SPACES)
    text = html.unescape(text)  # double-escaped pastes (&amp;lt;) happen
    lines = [line.rstrip() for line in text.replace("\r\n", "\n").replace("\r", "\n").split("\n")]
    while lines and not lines[0].strip():
        lines.pop(0)
    while lines and not lines[-1].strip():
        lines.pop()
    return "\n".join(lines) + "\n" if lines else ""


def _looks_like_shader(text: str) -> bool:
    return bool(re.search(r"void\s+main|#\s*version|float4|gl_FragColor|SV_Target", text))


def extract_onlinetext(data: bytes) -> str:
    """The pasted source text of an exported ``onlinetext.html`` (empty if there is none)."""
    page = data.decode("utf-8", errors="replace")
    parser = _TextExtractor()
    parser.feed(page)
    parser.close()
    for block in parser.pre:  # a <pre> block holding the shader is the cleanest source
        if _looks_like_shader(block):
            return _tidy(block)
    return _tidy("".join(parser.out))


_VERSION_LINE = re.compile(r"^\s*#\s*version\b")


def _comment(line: str) -> bool:
    return line.lstrip().startswith(("//", "/*", "*"))


def code_of(text: str) -> tuple[str, str]:
    """The shader in a text with prose around it ("Evo mog shadera za 4.2:" before
    ``#version``, a greeting after the code): from the ``#version`` line to the last line with
    a closing brace. Returns the code and a note of what was left out ('' when nothing was, or
    when there is no ``#version`` line to start from)."""
    lines = text.split("\n")
    start = next((i for i, line in enumerate(lines) if _VERSION_LINE.match(line)), None)
    if start is None:
        return text, ""
    end = max((i for i, line in enumerate(lines) if "}" in line), default=len(lines) - 1)
    end = max(end, start)
    while end + 1 < len(lines) and (_comment(lines[end + 1]) or not lines[end + 1].strip()):
        end += 1  # a comment after the code is code
    before = sum(1 for line in lines[:start] if line.strip() and not _comment(line))
    after = sum(1 for line in lines[end + 1 :] if line.strip())
    if not before and not after:
        return text, ""  # only comments around it: the text is the shader as it is
    left = []
    if before:
        left.append(f"{before} line{'s' if before != 1 else ''} before #version")
    if after:
        left.append(f"{after} line{'s' if after != 1 else ''} after the last closing brace")
    code = "\n".join(lines[start : end + 1]).rstrip() + "\n"
    return code, f"the shader was taken out of the text around it ({' and '.join(left)} left out)"
