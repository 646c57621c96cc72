"""The student's HTML report: one self-contained file (images embedded), formatted, not computed.

Per pose: reference | student | difference heat map; then the checks, the hints and the known
mistakes the renders look like.
"""

from __future__ import annotations

import base64
import html
import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

CSS = """
body{font:15px/1.45 system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0;background:#f6f7f9;color:#1d2330}
header{background:#1d2330;color:#fff;padding:18px 28px}
header h1{margin:0;font-size:20px} header .sub{opacity:.75;font-size:13px}
main{max-width:1100px;margin:0 auto;padding:18px 28px}
.verdict{display:inline-block;padding:4px 12px;border-radius:14px;font-weight:600;margin-top:8px}
.pass{background:#1f8a4c;color:#fff}.fail{background:#c23b3b;color:#fff}
table{border-collapse:collapse;width:100%;background:#fff;border-radius:8px;overflow:hidden;box-shadow:0 1px 3px #0002}
th,td{padding:8px 10px;text-align:left;border-bottom:1px solid #e6e8ec;vertical-align:top}
th{background:#eef0f4;font-size:13px;text-transform:uppercase;letter-spacing:.03em}
td.ok{color:#1f8a4c;font-weight:700} td.no{color:#c23b3b;font-weight:700}
.hint{color:#5b6270;font-size:13px;margin-top:4px}
.card{background:#fff;border-radius:8px;box-shadow:0 1px 3px #0002;padding:14px 18px;margin:16px 0}
.diag{border-left:4px solid #e3a21a}
.poses{display:grid;grid-template-columns:repeat(auto-fill,minmax(330px,1fr));gap:14px}
.pose h3{margin:0 0 6px;font-size:14px}
.trio{display:grid;grid-template-columns:repeat(3,1fr);gap:4px}
.trio figure{margin:0} .trio img{width:100%;image-rendering:pixelated;border-radius:3px;display:block}
.trio figcaption{font-size:11px;color:#5b6270;text-align:center}
pre{background:#1d2330;color:#e8eaee;padding:10px;border-radius:6px;overflow:auto}
"""


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _img(data: bytes, alt: str) -> str:
    return f'<img alt="{_e(alt)}" src="data:image/png;base64,{base64.b64encode(data).decode()}">'


def render_html(report: Mapping[str, Any], pictures: Sequence[Mapping[str, Any]] = ()) -> str:
    passed = bool(report.get("passed"))
    parts = [
        "<!doctype html><html lang=en><head><meta charset=utf-8>",
        f"<title>{_e(report.get('submission'))}: {_e(report.get('exercise'))}</title>",
        f"<style>{CSS}</style></head><body><header>",
        f"<h1>{_e(report.get('submission'))}</h1>",
        f"<div class=sub>{_e(report.get('exercise'))} · shader-grader {_e(report.get('grader_version', ''))}"
        f" · {_e((report.get('renderer') or {}).get('renderer', ''))}</div>",
        f"<div class='verdict {'pass' if passed else 'fail'}'>{'Passed' if passed else 'Not passed'}"
        f" · {float(report.get('score', 0)):g} / {float(report.get('max_score', 0)):g}</div>",
        "</header><main>",
    ]
    for w in report.get("warnings") or []:
        parts.append(f"<div class='card diag'>Warning: {_e(w)}</div>")
    status = report.get("status")
    if status == "compile_error":
        errs = "\n".join(
            f"line {m.get('line') or '?'}: {m.get('message')}"
            + (f"\n    {m.get('source')}" if m.get("source") else "")
            for m in report.get("compile_errors") or []
        )
        parts.append(
            f"<div class=card><h2>The shader does not compile</h2><pre>{_e(errs)}</pre></div>"
        )
    elif status != "graded":
        parts.append(
            f"<div class=card><h2>{_e(str(status).replace('_', ' '))}</h2>"
            f"<p>{_e(report.get('message', ''))}</p></div>"
        )
    for d in report.get("diagnoses") or []:
        parts.append(
            f"<div class='card diag'><b>{_e(d.get('title'))}</b><div class=hint>Fix: {_e(d.get('hint'))}</div></div>"
        )
    parts.append(
        "<h2>Checks</h2><table><tr><th></th><th>check</th><th>points</th><th>result</th></tr>"
    )
    for c in report.get("checks") or []:
        ok = bool(c.get("passed"))
        hint = f"<div class=hint>Hint: {_e(c['hint'])}</div>" if c.get("hint") and not ok else ""
        parts.append(
            f"<tr><td class={'ok' if ok else 'no'}>{'✓' if ok else '✗'}</td>"
            f"<td><b>{_e(c.get('id'))}</b><div class=hint>{_e(c.get('title', ''))}</div></td>"
            f"<td>{float(c.get('score', 0)):g} / {float(c.get('max_score', 0)):g}</td>"
            f"<td>{_e(c.get('message', ''))}{hint}</td></tr>"
        )
    parts.append("</table>")
    if pictures:
        parts.append(
            "<h2>Renders</h2><p class=hint>Reference, your shader, and where they differ "
            "(black: same; red to white: up to a quarter of full brightness and more).</p><div class=poses>"
        )
        for p in pictures:
            parts.append(
                f"<div class='card pose'><h3>{_e(p['pose'])}</h3><div class=trio>"
                f"<figure>{_img(p['reference'], 'reference')}<figcaption>reference</figcaption></figure>"
                f"<figure>{_img(p['student'], 'yours')}<figcaption>yours</figcaption></figure>"
                f"<figure>{_img(p['difference'], 'difference')}<figcaption>difference (max "
                f"{float(p.get('max_difference', 0)):.2f})</figcaption></figure></div></div>"
            )
        parts.append("</div>")
    parts.append("</main></body></html>\n")
    return "".join(parts)


def write(
    path: Path, report: Mapping[str, Any], pictures: Sequence[Mapping[str, Any]] = ()
) -> None:
    """Write atomically, so a killed run never leaves half a report."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".html")
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write(render_html(report, pictures))
    os.replace(tmp, path)
