"""Cohort statistics of a batch: ``summary.md`` (CI job summary) and ``summary.html``.

Both are pure functions of report dicts: score histogram, pass rate per check, the most common
diagnoses, ambiguous picks and clusters of look-alike submissions for a human look.
"""

from __future__ import annotations

import html
import re
import statistics
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from grader.report.moodle import report_message

Report = Mapping[str, Any]
BINS = 10


def _f(x: Any) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return 0.0


def _percent(r: Report) -> float:
    m = _f(r.get("max_score"))
    return 100.0 * _f(r.get("score")) / m if m > 0 else 0.0


def _who(r: Report) -> str:
    s = r.get("student") or {}
    name = s.get("name") or r.get("submission") or "?"
    return f"{name} ({s['participant']})" if s.get("participant") else str(name)


def histogram(reports: Sequence[Report], bins: int = BINS) -> list[int]:
    """Counts of score percentages in ``bins`` equal bins over [0, 100] (100 in the last)."""
    counts = [0] * bins
    for r in reports:
        i = min(bins - 1, max(0, int(_percent(r) * bins / 100.0)))
        counts[i] += 1
    return counts


def check_pass_rates(reports: Sequence[Report]) -> list[tuple[str, int, int]]:
    """``(check id, passed, listed)`` in first-seen order."""
    seen: dict[str, list[int]] = {}
    for r in reports:
        for c in r.get("checks") or []:
            if isinstance(c, Mapping):
                row = seen.setdefault(str(c.get("id")), [0, 0])
                row[1] += 1
                row[0] += 1 if c.get("passed") else 0
    return [(k, v[0], v[1]) for k, v in seen.items()]


def _norm(text: str) -> str:
    return re.sub(r"\d+(?:\.\d+)?", "#", text).strip()


def common_diagnoses(reports: Sequence[Report], top: int = 10) -> list[tuple[str, int]]:
    """The most frequent diagnoses (the report's own, else failed checks), numbers as ``#``."""
    counter: Counter[str] = Counter()
    for r in reports:
        diags = r.get("diagnoses")
        found = False
        if isinstance(diags, list):
            for d in diags:
                if isinstance(d, str):
                    counter[_norm(d)] += 1
                    found = True
                elif isinstance(d, Mapping):
                    label = d.get("title") or d.get("message") or d.get("id") or d.get("code")
                    if label:
                        ident = d.get("id") or d.get("code")
                        text = str(label) if not ident or ident == label else f"{ident}: {label}"
                        counter[_norm(text)] += 1
                        found = True
        if found:
            continue
        if r.get("status") != "graded":
            counter[_norm(f"{r.get('status')}: {report_message(r)}")[:160]] += 1
            continue
        for c in r.get("checks") or []:
            if isinstance(c, Mapping) and not c.get("passed"):
                counter[_norm(f"{c.get('id')}: {c.get('message') or 'failed'}")[:160]] += 1
    return counter.most_common(top)


def _stats(reports: Sequence[Report]) -> dict[str, Any]:
    pct = [_percent(r) for r in reports]
    statuses = Counter(str(r.get("status")) for r in reports)
    return {
        "n": len(reports),
        "passed": sum(1 for r in reports if r.get("passed")),
        "mean": statistics.fmean(pct) if pct else 0.0,
        "median": statistics.median(pct) if pct else 0.0,
        "statuses": statuses,
    }


def _ambiguous(reports: Sequence[Report]) -> list[Report]:
    return [r for r in reports if (r.get("batch") or {}).get("ambiguous")]


def _names(reports: Sequence[Report]) -> dict[str, str]:
    out = {}
    for r in reports:
        key = (r.get("batch") or {}).get("key")
        if key:
            out[str(key)] = _who(r)
    return out


def summary_markdown(
    reports: Iterable[Report], *, clusters: Sequence[Mapping[str, Any]] = ()
) -> str:
    """Markdown for a CI job summary (``$GITHUB_STEP_SUMMARY``)."""
    rs = list(reports)
    st = _stats(rs)
    exercise = rs[0].get("exercise", "") if rs else ""
    n = st["n"] or 1
    lines = [
        f"# shader-grader: {exercise}",
        "",
        f"**{st['n']}** submissions · **{st['passed']}** passed ({100 * st['passed'] / n:.0f} %)"
        f" · mean {st['mean']:.1f} % · median {st['median']:.1f} %",
        "",
        "| status | count |",
        "|---|---:|",
        *(f"| {k} | {v} |" for k, v in sorted(st["statuses"].items())),
        "",
        "## Scores",
        "",
        "| score % | count | |",
        "|---|---:|---|",
    ]
    hist = histogram(rs)
    top = max(hist, default=0) or 1
    for i, c in enumerate(hist):
        lo, hi = i * 100 // BINS, (i + 1) * 100 // BINS
        lines.append(f"| {lo}–{hi} | {c} | {'█' * round(20 * c / top)} |")
    lines += ["", "## Pass rate per check", "", "| check | passed | rate |", "|---|---:|---:|"]
    for cid, ok, total in check_pass_rates(rs):
        lines.append(f"| `{cid}` | {ok}/{total} | {100 * ok / total if total else 0:.0f} % |")
    diags = common_diagnoses(rs)
    if diags:
        lines += ["", "## Most common diagnoses", "", "| diagnosis | count |", "|---|---:|"]
        lines += [f"| {d.replace('|', '/')} | {c} |" for d, c in diags]
    amb = _ambiguous(rs)
    if amb:
        lines += ["", "## Ambiguous picks (check which file was graded)", ""]
        lines += [f"- {_who(r)}: {(r.get('batch') or {}).get('pick', '')}" for r in amb]
    if clusters:
        names = _names(rs)
        lines += ["", "## Look-alike submissions (for a human look)", ""]
        for cl in clusters:
            who = ", ".join(names.get(str(m), str(m)) for m in cl.get("members", []))
            lines.append(f"- {cl.get('kind')} (similarity {_f(cl.get('similarity')):.2f}): {who}")
    return "\n".join(lines) + "\n"


def _svg_histogram(hist: Sequence[int]) -> str:
    w, h, pad = 520, 200, 28
    bw = (w - 2 * pad) / len(hist)
    top = max(hist, default=0) or 1
    parts = [
        f"<svg xmlns='http://www.w3.org/2000/svg' width='{w}' height='{h + 40}' "
        f"role='img' aria-label='score histogram'>"
    ]
    for i, c in enumerate(hist):
        bh = (h - pad) * c / top
        x, y = pad + i * bw, h - bh
        parts.append(
            f"<rect x='{x + 2:.1f}' y='{y:.1f}' width='{bw - 4:.1f}' height='{bh:.1f}'"
            f" fill='#4a7ebb'><title>{i * 10}–{(i + 1) * 10} %: {c}</title></rect>"
        )
        parts.append(
            f"<text x='{x + bw / 2:.1f}' y='{y - 4:.1f}' font-size='11' "
            f"text-anchor='middle'>{c}</text>"
        )
        parts.append(
            f"<text x='{x + bw / 2:.1f}' y='{h + 16}' font-size='10' "
            f"text-anchor='middle'>{i * 10}–{(i + 1) * 10}</text>"
        )
    parts.append(f"<line x1='{pad}' y1='{h}' x2='{w - pad}' y2='{h}' stroke='#333'/>")
    parts.append(
        f"<text x='{w / 2}' y='{h + 34}' font-size='11' text-anchor='middle'>score %</text></svg>"
    )
    return "".join(parts)


def summary_html(reports: Iterable[Report], *, clusters: Sequence[Mapping[str, Any]]) -> str:
    """A self-contained HTML page (inline CSS and SVG, no scripts, no external files)."""
    rs = list(reports)
    st = _stats(rs)
    esc = html.escape
    exercise = str(rs[0].get("exercise", "")) if rs else ""
    n = st["n"] or 1
    out = [
        "<!DOCTYPE html>\n<html lang='hr'><head><meta charset='utf-8'>",
        f"<title>shader-grader summary: {esc(exercise)}</title><style>",
        "body{font-family:system-ui,sans-serif;max-width:70em;margin:2em auto;padding:0 1em}",
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.25em .6em}",
        "td.n{text-align:right}.bar{background:#4a7ebb;height:.8em;display:inline-block}",
        "</style></head><body>",
        f"<h1>shader-grader: {esc(exercise)}</h1>",
        f"<p><strong>{st['n']}</strong> submissions · <strong>{st['passed']}</strong> passed "
        f"({100 * st['passed'] / n:.0f} %) · mean {st['mean']:.1f} % · median "
        f"{st['median']:.1f} %</p>",
        "<table><tr><th>status</th><th>count</th></tr>",
        *(
            f"<tr><td>{esc(k)}</td><td class='n'>{v}</td></tr>"
            for k, v in sorted(st["statuses"].items())
        ),
        "</table><h2>Scores</h2>",
        _svg_histogram(histogram(rs)),
        "<h2>Pass rate per check</h2><table><tr><th>check</th><th>passed</th><th>rate</th>"
        "<th></th></tr>",
    ]
    for cid, ok, total in check_pass_rates(rs):
        rate = 100 * ok / total if total else 0
        out.append(
            f"<tr><td><code>{esc(cid)}</code></td><td class='n'>{ok}/{total}</td>"
            f"<td class='n'>{rate:.0f} %</td><td><span class='bar' "
            f"style='width:{rate * 2:.0f}px'></span></td></tr>"
        )
    out.append("</table>")
    diags = common_diagnoses(rs)
    if diags:
        out.append("<h2>Most common diagnoses</h2><table><tr><th>diagnosis</th><th>count</th></tr>")
        out += [f"<tr><td>{esc(d)}</td><td class='n'>{c}</td></tr>" for d, c in diags]
        out.append("</table>")
    amb = _ambiguous(rs)
    if amb:
        out.append("<h2>Ambiguous picks</h2><ul>")
        out += [
            f"<li>{esc(_who(r))}: {esc(str((r.get('batch') or {}).get('pick', '')))}</li>"
            for r in amb
        ]
        out.append("</ul>")
    out.append("<h2>Look-alike submissions</h2>")
    if clusters:
        names = _names(rs)
        out.append(
            "<p>Identical or near-identical token streams (comments, whitespace and "
            "identifiers normalized): for a human look, not a verdict.</p><table><tr>"
            "<th>kind</th><th>similarity</th><th>submissions</th></tr>"
        )
        for c in clusters:
            who = "<br>".join(esc(names.get(str(m), str(m))) for m in c.get("members", []))
            out.append(
                f"<tr><td>{esc(str(c.get('kind')))}</td>"
                f"<td class='n'>{_f(c.get('similarity')):.2f}</td><td>{who}</td></tr>"
            )
        out.append("</table>")
    else:
        out.append("<p>None found.</p>")
    out.append("</body></html>\n")
    return "\n".join(out)
