"""The student's HTML report: one self-contained file (images embedded), formatted, not computed.

Reading order: the verdict and the score; what looks wrong (the known mistakes the renders
resemble) with the fix; the checks, failed ones marked, with their hints; then per pose the
reference, the student's render and the difference heat map. Compile errors show the line
number and the offending source line.

No external resources (no fonts, no scripts, no links off the page); it works on a phone,
in dark mode and on paper. Everything taken from the report is HTML-escaped: file names and
compiler messages come from students.
"""

from __future__ import annotations

import base64
import html
import os
import re
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

# Matches grader.images.heat(): black (same) -> red -> yellow -> white at full_scale.
HEAT_FULL_SCALE = 0.25

CSS = """
:root{color-scheme:light dark;
--bg:#f3f4f7;--card:#fff;--ink:#1b2130;--muted:#4f5665;--line:#dfe3e9;--soft:#f6f7f9;
--ok:#17703d;--ok-bg:#e6f4ec;--bad:#b3261e;--bad-bg:#fcefee;--warn:#7a5200;--warn-bg:#fff5dc;
--skip:#5d6472;--code-bg:#eef0f4;--pre-bg:#1b2130;--pre-ink:#eceef2;--link:#1f4fbf;--shadow:0 1px 3px #0000001f}
@media (prefers-color-scheme:dark){:root{
--bg:#11141b;--card:#1a1e28;--ink:#e7e9ee;--muted:#aab1be;--line:#2d3342;--soft:#202532;
--ok:#6ad49a;--ok-bg:#13301f;--bad:#ff9088;--bad-bg:#3a1c1c;--warn:#f2c463;--warn-bg:#33290f;
--skip:#a0a7b4;--code-bg:#272c38;--pre-bg:#0c0e13;--pre-ink:#eceef2;--link:#8fb3ff;--shadow:none}}
*{box-sizing:border-box}
html{-webkit-text-size-adjust:100%;text-size-adjust:100%}
body{margin:0;background:var(--bg);color:var(--ink);
font:16px/1.5 system-ui,-apple-system,"Segoe UI",Roboto,"Noto Sans","Liberation Sans",Arial,sans-serif}
a{color:var(--link)} a:focus-visible{outline:3px solid var(--link);outline-offset:2px}
code,pre,.mono{font-family:ui-monospace,"SFMono-Regular",Menlo,Consolas,"DejaVu Sans Mono","Liberation Mono",monospace;font-size:.9em}
code{background:var(--code-bg);padding:.05em .35em;border-radius:4px;overflow-wrap:anywhere}
.wrap{max-width:1160px;margin:0 auto;padding:0 24px}
.skiplink{position:absolute;left:-9999px} .skiplink:focus{left:8px;top:8px;background:var(--card);padding:6px 10px;z-index:9}
.sr{position:absolute;width:1px;height:1px;overflow:hidden;clip:rect(0 0 0 0);white-space:nowrap}
.hero{background:var(--card);border-bottom:1px solid var(--line);padding:22px 0 18px;border-top:8px solid var(--bad)}
.hero.pass{border-top-color:var(--ok)}
.kicker{margin:0;color:var(--muted);font-size:14px}
.hero h1{margin:2px 0 14px;font-size:22px;line-height:1.3;overflow-wrap:anywhere;font-weight:650}
.verdict{display:flex;flex-wrap:wrap;align-items:center;gap:12px 22px}
.badge{display:inline-flex;align-items:center;gap:8px;font-size:20px;font-weight:700;padding:6px 16px;border-radius:999px;background:var(--bad-bg);color:var(--bad);border:2px solid currentColor}
.pass .badge{background:var(--ok-bg);color:var(--ok)}
.score{font-size:18px;color:var(--muted)} .score b{font-size:34px;color:var(--ink);font-variant-numeric:tabular-nums}
.bar{position:relative;height:12px;background:var(--soft);border:1px solid var(--line);border-radius:999px;margin:14px 0 6px;max-width:640px}
.bar .fill{position:absolute;left:0;top:0;bottom:0;border-radius:999px;background:var(--bad)}
.pass .bar .fill{background:var(--ok)}
.bar .mark{position:absolute;top:-5px;bottom:-5px;width:3px;margin-left:-1px;background:var(--ink);border-radius:2px}
.barlabels{position:relative;max-width:640px;height:18px;font-size:12px;color:var(--muted)}
.barlabels span{position:absolute;transform:translateX(-50%);white-space:nowrap}
.rule{margin:10px 0 0;color:var(--muted);font-size:15px}
nav.toc{font-size:14px;margin:14px 0 0;display:flex;flex-wrap:wrap;gap:6px 18px}
main{padding-top:8px;padding-bottom:40px}
section{margin:26px 0}
h2{font-size:20px;margin:0 0 10px;line-height:1.3}
h3{font-size:16px;margin:0 0 6px;line-height:1.35}
.lead{color:var(--muted);margin:-4px 0 12px;font-size:15px}
.card{background:var(--card);border:1px solid var(--line);border-radius:10px;box-shadow:var(--shadow);padding:14px 18px;margin:12px 0}
.note{border-left:5px solid var(--warn);background:var(--warn-bg)}
.note b{color:var(--warn)}
.diag{border-left:5px solid var(--bad)}
.fix{margin:8px 0 0;padding:10px 12px;background:var(--ok-bg);border-radius:8px}
.fix b{color:var(--ok)}
.related{margin:8px 0 0;font-size:14px;color:var(--muted)}
.problem{border-left:5px solid var(--bad)}
.cerr{margin:14px 0 0}
.cmsg{margin:0 0 6px}
.loc{display:inline-block;font-weight:700;color:var(--bad);background:var(--bad-bg);border-radius:6px;padding:0 8px;margin-right:6px}
.sev{font-size:12px;text-transform:uppercase;letter-spacing:.04em;color:var(--muted);margin-right:6px}
pre.src{margin:0;font-size:15px;background:var(--pre-bg);color:var(--pre-ink);border-radius:8px;padding:10px 0;overflow-x:auto;display:flex}
pre.src .ln{flex:none;padding:0 12px;color:#9aa3b2;border-right:1px solid #3a4150;text-align:right;min-width:3.5em;user-select:none}
pre.src code{font-size:inherit;background:none;padding:0 14px;color:inherit;overflow-wrap:normal;white-space:pre}
pre.log{margin:0;background:var(--pre-bg);color:var(--pre-ink);border-radius:8px;padding:10px 14px;white-space:pre-wrap;overflow-wrap:anywhere}
.tally{display:flex;flex-wrap:wrap;gap:8px;margin:0 0 10px;font-size:14px}
.chip{display:inline-block;border-radius:999px;padding:1px 10px;font-size:13px;font-weight:600;background:var(--soft);border:1px solid var(--line);color:var(--muted);white-space:nowrap}
.chip.ok{color:var(--ok);background:var(--ok-bg);border-color:transparent}
.chip.bad{color:var(--bad);background:var(--bad-bg);border-color:transparent}
table.checks{border-collapse:separate;border-spacing:0;width:100%;background:var(--card);border:1px solid var(--line);border-radius:10px;overflow:hidden;box-shadow:var(--shadow)}
.checks th,.checks td{padding:10px 12px;text-align:left;vertical-align:top;border-bottom:1px solid var(--line)}
.checks tr:last-child td{border-bottom:0}
.checks thead th{background:var(--soft);font-size:13px;color:var(--muted);font-weight:600}
.checks td.st{width:1%;white-space:nowrap;font-weight:700}
.checks td.pts{white-space:nowrap;font-variant-numeric:tabular-nums;width:1%}
.checks tr.ok td.st{color:var(--ok)}
.checks tr.no td{background:var(--bad-bg)}
.checks tr.no td.st{color:var(--bad);box-shadow:inset 5px 0 0 var(--bad)}
.checks tr.skip td{color:var(--skip)}
.checks td.name{min-width:13em;width:24%}
.ctitle{font-weight:650}
.cid{display:block;font-size:13px;color:var(--muted);margin-top:2px}
.req{font-size:12px;color:var(--muted);border:1px solid var(--line);border-radius:4px;padding:0 5px;margin-left:8px;white-space:nowrap;font-weight:400}
.hint{margin:8px 0 0;padding:8px 10px;background:var(--card);border:1px solid var(--line);border-radius:8px;font-size:15px}
.hint b{color:var(--ink)}
.legend{display:flex;flex-wrap:wrap;align-items:center;gap:8px 14px;font-size:14px;color:var(--muted);margin:0 0 12px}
.ramp{width:220px;max-width:100%;height:14px;border-radius:3px;border:1px solid var(--line);
background:linear-gradient(to right,#000 0%,#f00 33.3%,#ff0 66.7%,#fff 100%);
-webkit-print-color-adjust:exact;print-color-adjust:exact}
.rampwrap{display:inline-flex;flex-direction:column;gap:2px}
.ramplabels{display:flex;justify-content:space-between;font-size:12px;width:220px;max-width:100%}
.pose{padding:14px 16px 12px}
.posehead{display:flex;flex-wrap:wrap;align-items:baseline;justify-content:space-between;gap:4px 12px;margin-bottom:8px}
.posehead h3{margin:0}
.trio{display:grid;grid-template-columns:repeat(3,minmax(0,1fr));gap:10px}
.trio figure{margin:0;min-width:0}
.trio img{display:block;width:100%;max-width:384px;height:auto;image-rendering:pixelated;border-radius:4px;background:#000;
-webkit-print-color-adjust:exact;print-color-adjust:exact}
.trio figcaption{font-size:14px;color:var(--muted);margin-top:4px}
.trio figcaption b{color:var(--ink)}
footer{color:var(--muted);font-size:13px;border-top:1px solid var(--line);padding:14px 0 30px}
@media (max-width:700px){
.wrap{padding:0 14px}
.hero h1{font-size:18px}
.score b{font-size:28px}
.badge{font-size:18px}
.checks thead{position:absolute;width:1px;height:1px;overflow:hidden;clip:rect(0 0 0 0)}
.checks,.checks tbody,.checks tr,.checks td{display:block;width:auto}
.checks tr{display:grid;grid-template-columns:auto 1fr auto;border-bottom:1px solid var(--line)}
.checks tr:last-child{border-bottom:0}
.checks td{border-bottom:0}
.checks td.st{grid-column:1;grid-row:1;width:auto}
.checks td.name{grid-column:2;grid-row:1;padding-left:2px;min-width:0;width:auto}
.checks td.pts{grid-column:3;grid-row:1;width:auto}
.checks td.res{grid-column:1/4;grid-row:2;padding-top:0}
.checks tr.no td.st{box-shadow:none}
.checks tr.no{box-shadow:inset 5px 0 0 var(--bad);background:var(--bad-bg)}
.trio{gap:5px}
.trio figcaption{font-size:12px}
.pose{padding:12px 10px 10px}
}
@media print{
:root{--bg:#fff;--card:#fff;--ink:#000;--muted:#333;--line:#bbb;--soft:#f2f2f2;--shadow:none}
body{font-size:11pt;background:#fff}
.wrap{max-width:none;padding:0}
nav.toc,.skiplink{display:none}
.hero{border-bottom:2px solid #000;padding-top:10px}
*{-webkit-print-color-adjust:exact;print-color-adjust:exact}
.card,.checks tr,.pose,.cerr{break-inside:avoid;page-break-inside:avoid}
h2,h3{break-after:avoid;page-break-after:avoid}
.trio img{max-width:5.6cm}
a{color:inherit;text-decoration:none}
}
"""

_CODE_IN_QUOTES = re.compile(r'"([^"\n]{2,400})"')
_CODE_CHARS = re.compile(r"[=();\[\]*/+]")

_STATUS_HEADINGS = {
    "compile_error": "Your shader does not compile",
    "timeout": "Grading took too long",
    "invalid_input": "The file could not be read as a shader",
    "internal_error": "The grader failed on this file",
}


def _e(x: Any) -> str:
    return "" if x is None else html.escape(str(x), quote=True)


def _num(x: Any) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return 0.0


def _pts(x: Any) -> str:
    return f"{_num(x):g}"


def _prose(text: Any) -> str:
    """Escape a hint; a quoted snippet that looks like code ("n = normalize(...);") becomes <code>."""
    s = "" if text is None else str(text)
    out: list[str] = []
    pos = 0
    for m in _CODE_IN_QUOTES.finditer(s):
        if not _CODE_CHARS.search(m.group(1)):
            continue
        out.append(_e(s[pos : m.start()]))
        out.append(f"<code>{_e(m.group(1))}</code>")
        pos = m.end()
    out.append(_e(s[pos:]))
    return "".join(out)


def _img(data: bytes, alt: str) -> str:
    b64 = base64.b64encode(bytes(data)).decode("ascii")
    return f'<img alt="{_e(alt)}" src="data:image/png;base64,{b64}">'


def _anchor(prefix: str, name: Any) -> str:
    return prefix + re.sub(r"[^A-Za-z0-9_-]", "-", str(name))


def _pct(x: float) -> str:
    return f"{min(x, 1.0) * 100:.0f}%"


def _state(report: Mapping[str, Any], c: Mapping[str, Any]) -> str:
    """ok, no (failed), or skip: not graded because grading stopped (compile error, timeout...)."""
    if c.get("passed"):
        return "ok"
    skipped = report.get("status") != "graded" and str(c.get("message") or "").startswith(
        "not graded"
    )
    return "skip" if skipped else "no"


def _hero(report: Mapping[str, Any], checks: Sequence[Mapping[str, Any]]) -> list[str]:
    passed = bool(report.get("passed"))
    score, max_score = _num(report.get("score")), _num(report.get("max_score"))
    pass_mark = report.get("pass_mark")
    word = "Passed" if passed else "Not passed"
    parts = [
        f"<header class='hero {'pass' if passed else 'fail'}'><div class=wrap>",
        f"<p class=kicker>Shader grading report · exercise <b>{_e(report.get('exercise'))}</b></p>",
        f"<h1>{_e(report.get('submission'))}</h1>",
        "<div class=verdict>",
        f"<div class=badge><span aria-hidden=true>{'✓' if passed else '✗'}</span>{word}</div>",
        f"<div class=score><b>{_pts(score)}</b> / {_pts(max_score)} points</div>",
        "</div>",
    ]
    if max_score > 0:
        fill = max(0.0, min(100.0, 100 * score / max_score))
        label = f"Score {_pts(score)} of {_pts(max_score)}"
        marker = labels = ""
        if pass_mark is not None:
            at = max(0.0, min(100.0, 100 * _num(pass_mark) / max_score))
            label += f"; pass mark {_pts(pass_mark)}"
            marker = f"<span class=mark style='left:{at:.1f}%'></span>"
            labels = (
                f"<div class=barlabels aria-hidden=true><span style='left:{at:.1f}%'>"
                f"pass mark {_pts(pass_mark)}</span></div>"
            )
        parts.append(
            f"<div class=bar role=img aria-label='{_e(label)}'>"
            f"<span class=fill style='width:{fill:.1f}%'></span>{marker}</div>{labels}"
        )
    rule = []
    if pass_mark is not None:
        rule.append(
            f"To pass: at least {_pts(pass_mark)} of {_pts(max_score)} points, "
            "and every required check must pass."
        )
    missing = [c for c in checks if c.get("required") and not c.get("passed")]
    if missing and report.get("status") == "graded":
        names = ", ".join(f"<code>{_e(c.get('id'))}</code>" for c in missing)
        rule.append(f"Required checks still failing: {names}.")
    if rule:
        parts.append(f"<p class=rule>{' '.join(rule)}</p>")
    return parts


def _status_card(report: Mapping[str, Any], checks: Sequence[Mapping[str, Any]]) -> list[str]:
    status = str(report.get("status") or "")
    if status == "graded":
        return []
    heading = _STATUS_HEADINGS.get(status, status.replace("_", " ").capitalize() or "Not graded")
    parts = [
        "<section id=problem aria-labelledby=problem-h>",
        f"<div class='card problem'><h2 id=problem-h>{_e(heading)}</h2>",
    ]
    if status == "compile_error":
        errors = report.get("compile_errors") or []
        parts.append(
            "<p class=lead>The compiler stopped here, so nothing could be rendered or graded. "
            "Fix the first error first: later ones often follow from it.</p>"
        )
        for m in errors:
            line = m.get("line")
            loc = f"line {_e(line)}" if line not in (None, "") else "no line number"
            sev = f"<span class=sev>{_e(m.get('severity'))}</span>" if m.get("severity") else ""
            msg = str(m.get("message") or "")
            parts.append(f"<div class=cerr><p class=cmsg><span class=loc>{loc}</span>{sev}")
            if "\n" in msg.strip():
                parts.append(f"</p><pre class=log>{_e(msg.strip())}</pre>")
            else:
                parts.append(f"{_e(msg)}</p>")
            if m.get("source"):
                gutter = _e(line) if line not in (None, "") else "?"
                parts.append(
                    f"<pre class=src aria-label='source line {gutter}'><span class=ln>{gutter}</span>"
                    f"<code>{_e(m.get('source'))}</code></pre>"
                )
            parts.append("</div>")
        if not errors and report.get("message"):
            parts.append(f"<pre class=log>{_e(report.get('message'))}</pre>")
        hint = next((c.get("hint") for c in checks if c.get("id") == "compiles"), None)
        if hint:
            parts.append(f"<p class=fix><b>How to fix:</b> {_prose(hint)}</p>")
    elif report.get("message"):
        parts.append(f"<p>{_e(report.get('message'))}</p>")
    parts.append("</div></section>")
    return parts


def _diagnoses(report: Mapping[str, Any], checks: Sequence[Mapping[str, Any]]) -> list[str]:
    diagnoses = report.get("diagnoses") or []
    failed = [c for c in checks if not c.get("passed")]
    if report.get("status") != "graded" or not (diagnoses or failed):
        return []
    parts = ["<section id=wrong aria-labelledby=wrong-h><h2 id=wrong-h>What looks wrong</h2>"]
    if not diagnoses:
        parts.append(
            "<p class=lead>Your renders do not match one of the known mistakes; "
            "the failed checks below say what differs and how to fix it.</p></section>"
        )
        return parts
    parts.append(
        "<p class=lead>Your renders look like "
        + ("this known mistake" if len(diagnoses) == 1 else "these known mistakes")
        + ":</p>"
    )
    ids = {str(c.get("id")) for c in checks}
    for d in diagnoses:
        parts.append(f"<div class='card diag'><h3>{_e(d.get('title'))}</h3>")
        if d.get("hint"):
            parts.append(f"<p class=fix><b>Fix:</b> {_prose(d.get('hint'))}</p>")
        related = [str(c) for c in d.get("checks") or [] if str(c) in ids]
        if related:
            links = ", ".join(
                f"<a href='#{_anchor('check-', c)}'><code>{_e(c)}</code></a>" for c in related
            )
            parts.append(f"<p class=related>Explains the failed checks: {links}</p>")
        parts.append("</div>")
    parts.append("</section>")
    return parts


def _checks(report: Mapping[str, Any], checks: Sequence[Mapping[str, Any]]) -> list[str]:
    if not checks:
        return []
    states = [_state(report, c) for c in checks]
    rows = []
    for c, cls in zip(checks, states, strict=True):
        ok = cls == "ok"
        msg = str(c.get("message") or "")
        icon, word = {"ok": ("✓", "passed"), "no": ("✗", "failed"), "skip": ("–", "not graded")}[
            cls
        ]
        req = "<span class=req>required</span>" if c.get("required") else ""
        hint = ""
        shown_above = report.get("status") == "compile_error" and c.get("id") == "compiles"
        if shown_above and c.get("hint"):
            hint = "<p class=hint><b>Hint:</b> see <a href='#problem'>How to fix</a> above.</p>"
        elif c.get("hint") and not ok:
            hint = f"<p class=hint><b>Hint:</b> {_prose(c.get('hint'))}</p>"
        rows.append(
            f"<tr class={cls} id='{_e(_anchor('check-', c.get('id')))}'>"
            f"<td class=st><span aria-hidden=true>{icon}</span> {word}</td>"
            f"<td class=name><span class=ctitle>{_e(c.get('title') or c.get('id'))}</span>"
            f"<span class=cid><code>{_e(c.get('id'))}</code>{req}</span></td>"
            f"<td class=pts>{_pts(c.get('score'))} / {_pts(c.get('max_score'))}</td>"
            f"<td class=res>{_e(msg)}{hint}</td></tr>"
        )
    n_ok, n_bad, n_skip = (states.count(s) for s in ("ok", "no", "skip"))
    tally = [f"<span class='chip ok'>{n_ok} passed</span>"]
    if n_bad:
        tally.append(f"<span class='chip bad'>{n_bad} failed</span>")
    if n_skip:
        tally.append(f"<span class=chip>{n_skip} not graded</span>")
    return [
        "<section id=checks aria-labelledby=checks-h><h2 id=checks-h>Checks</h2>",
        f"<div class=tally>{''.join(tally)}</div>",
        "<table class=checks><caption class=sr>Checks, their points and results</caption>",
        "<thead><tr><th scope=col>Result</th><th scope=col>Check</th>"
        "<th scope=col>Points</th><th scope=col>What the grader saw</th></tr></thead><tbody>",
        *rows,
        "</tbody></table></section>",
    ]


def _renders(pictures: Sequence[Mapping[str, Any]]) -> list[str]:
    if not pictures:
        return []
    third = HEAT_FULL_SCALE / 3
    parts = [
        "<section id=renders aria-labelledby=renders-h><h2 id=renders-h>Renders</h2>",
        "<p class=lead>One row per camera and light pose: the reference, your shader, and where "
        "the two differ.</p>",
        "<div class=legend><span>Difference heat map:</span><span class=rampwrap>"
        "<span class=ramp role=img aria-label='colour scale from black through red and yellow "
        "to white'></span><span class=ramplabels aria-hidden=true>"
        f"<span>0</span><span>{third * 100:.0f}%</span><span>{2 * third * 100:.0f}%</span>"
        f"<span>{HEAT_FULL_SCALE * 100:.0f}%+</span></span></span>"
        f"<span>black: the same; red, yellow, white: brighter or darker by up to "
        f"{HEAT_FULL_SCALE * 100:.0f}% of full brightness and more.</span></div>",
    ]
    for p in pictures:
        pose = p.get("pose")
        md = _num(p.get("max_difference"))
        if md < 0.5 / 255:
            chip, said = "<span class='chip ok'>no visible difference</span>", "none"
        else:
            said = _pct(md)
            chip = f"<span class=chip>largest difference: {said} of full brightness</span>"
        parts.append(
            f"<div class='card pose' id='{_e(_anchor('pose-', pose))}'>"
            f"<div class=posehead><h3>Pose <code>{_e(pose)}</code></h3>{chip}</div>"
            "<div class=trio>"
            f"<figure>{_img(p['reference'], f'Reference render, pose {pose}')}"
            "<figcaption><b>Reference</b></figcaption></figure>"
            f"<figure>{_img(p['student'], f'Your render, pose {pose}')}"
            "<figcaption><b>Yours</b></figcaption></figure>"
            f"<figure>{_img(p['difference'], f'Difference heat map, pose {pose}: black where yours matches the reference; largest difference {said}')}"
            "<figcaption><b>Difference</b></figcaption></figure>"
            "</div></div>"
        )
    parts.append("</section>")
    return parts


def render_html(report: Mapping[str, Any], pictures: Sequence[Mapping[str, Any]] = ()) -> str:
    checks: list[Mapping[str, Any]] = list(report.get("checks") or [])
    passed = bool(report.get("passed"))
    score = f"{_pts(report.get('score'))}/{_pts(report.get('max_score'))}"
    diagnoses = _diagnoses(report, checks)
    n_failed = sum(1 for c in checks if _state(report, c) == "no")
    toc = []
    if report.get("status") != "graded":
        toc.append("<a href='#problem'>The problem</a>")
    if diagnoses:
        toc.append("<a href='#wrong'>What looks wrong</a>")
    if checks:
        toc.append(
            f"<a href='#checks'>Checks ({n_failed} failed)</a>"
            if n_failed
            else "<a href='#checks'>Checks</a>"
        )
    if pictures:
        toc.append(f"<a href='#renders'>Renders ({len(pictures)} poses)</a>")
    parts = [
        "<!doctype html><html lang=en><head><meta charset=utf-8>",
        "<meta name=viewport content='width=device-width,initial-scale=1'>",
        "<meta name=color-scheme content='light dark'>",
        f"<title>{'Passed' if passed else 'Not passed'} {_e(score)} · {_e(report.get('submission'))}"
        f" · {_e(report.get('exercise'))}</title>",
        f"<style>{CSS}</style></head><body>",
        "<a class=skiplink href='#main'>Skip to the report</a>",
        *_hero(report, checks),
    ]
    if toc:
        parts.append(f"<nav class=toc aria-label='Sections'>{''.join(toc)}</nav>")
    parts.append("</div></header><main id=main class=wrap>")
    for w in report.get("warnings") or []:
        parts.append(f"<div class='card note' role=note><b>Note:</b> {_prose(w)}</div>")
    parts += _status_card(report, checks)
    parts += diagnoses
    parts += _checks(report, checks)
    parts += _renders(pictures)
    parts.append("</main><footer><div class=wrap>")
    renderer = (report.get("renderer") or {}).get("renderer")
    foot = [f"shader-grader {_e(report.get('grader_version'))}".strip()]
    if renderer:
        foot.append(f"rendered with {_e(renderer)}")
    if report.get("exercise"):
        foot.append(f"exercise {_e(report.get('exercise'))}")
    parts.append(" · ".join(foot))
    parts.append("</div></footer></body></html>\n")
    return "".join(parts)


def write(
    path: Path, report: Mapping[str, Any], pictures: Sequence[Mapping[str, Any]] = ()
) -> None:
    """Write atomically, so a killed run never leaves half a report (nor a stray temp file)."""
    path = Path(path)
    text = render_html(report, pictures)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".html")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
