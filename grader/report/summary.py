"""Cohort statistics of a batch: ``summary.md`` (CI job summary) and ``summary.html``.

Both format ``BatchStats.of(reports)`` (score histogram, pass rate per check, the known
mistakes with the students behind each), plus what only the batch knows: ambiguous picks and
clusters of look-alike submissions, for a human look. The page is ``templates/summary.html.j2``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any
from urllib.parse import quote

from grader.fsutil import name_sort_key
from grader.report.model import STATUSES, BatchStats, Report, as_report
from grader.report.templating import render

#: Students named per known mistake in the Markdown table (the HTML page names them all).
MD_NAMES = 12


def _reports(reports: Iterable[Report | Mapping[str, Any]]) -> list[Report]:
    return [as_report(r) for r in reports]


def _who(r: Report) -> str:
    if r.student is None or not r.student.name:
        return r.submission or "?"
    pid = r.student.participant
    return f"{r.student.name} ({pid})" if pid else r.student.name


def _key_names(reports: Sequence[Report]) -> dict[str, str]:
    """Cluster members are batch keys; people read names."""
    return {str(r.batch["key"]): _who(r) for r in reports if r.batch and r.batch.get("key")}


def _ambiguous(reports: Sequence[Report]) -> list[tuple[str, str]]:
    return [
        (_who(r), str(r.batch.get("pick", "")))
        for r in reports
        if r.batch and r.batch.get("ambiguous")
    ]


def _members(clusters: Sequence[Mapping[str, Any]], names: Mapping[str, str]) -> list[list[str]]:
    return [[names.get(str(m), str(m)) for m in c.get("members", [])] for c in clusters]


def _percent(x: float | None) -> str:
    return "–" if x is None else f"{x:.1f} %"


def histogram(reports: Iterable[Report | Mapping[str, Any]]) -> list[int]:
    """Graded submissions per 10 points of score percentage (kept for the old callers)."""
    return list(BatchStats.of(_reports(reports)).histogram)


def check_pass_rates(reports: Iterable[Report | Mapping[str, Any]]) -> list[tuple[str, int, int]]:
    """``(check id, passed, graded)`` in report order (kept for the old callers)."""
    return [(c.id, c.passed, c.graded) for c in BatchStats.of(_reports(reports)).check_rates]


def common_diagnoses(reports: Iterable[Report | Mapping[str, Any]]) -> list[tuple[str, int]]:
    """``(known mistake's title, submissions)``, most frequent first (kept for the old callers)."""
    return [(title, len(who)) for _, title, who in BatchStats.of(_reports(reports)).diagnoses]


def _md_cell(text: str) -> str:
    return text.replace("|", "/").replace("\n", " ")


def summary_markdown(
    reports: Iterable[Report | Mapping[str, Any]],
    *,
    clusters: Sequence[Mapping[str, Any]] = (),
    kept: Sequence[str] = (),
) -> str:
    """Markdown for a CI job summary (``$GITHUB_STEP_SUMMARY``). ``kept``: worksheet rows
    left as a person filled them in."""
    rs = _reports(reports)
    st = BatchStats.of(rs)
    exercise = rs[0].exercise if rs else ""
    share = 100 * st.passed / st.total if st.total else 0
    lines = [
        f"# shader-grader: {exercise}",
        "",
        f"**{st.total}** submissions · **{st.passed}** passed ({share:.0f} %)"
        f" · graded scores: mean {_percent(st.mean_score)} · median {_percent(st.median_score)}",
        "",
        "| status | count |",
        "|---|---:|",
        *(f"| {s} | {st.by_status[s]} |" for s in STATUSES if st.by_status.get(s)),
        "",
        "## Scores of graded submissions",
        "",
        "| score % | count | |",
        "|---|---:|---|",
    ]
    top = max(st.histogram, default=0) or 1
    for i, c in enumerate(st.histogram):
        lines.append(f"| {i * 10}–{(i + 1) * 10} | {c} | {'█' * round(20 * c / top)} |")
    lines += ["", "## Pass rate per check", "", "| check | passed | rate |", "|---|---:|---:|"]
    for rate in st.check_rates:
        lines.append(f"| `{rate.id}` | {rate.passed}/{rate.graded} | {100 * rate.rate:.0f} % |")
    if st.diagnoses:
        lines += ["", "## Known mistakes", "", "| mistake | count | students |", "|---|---:|---|"]
        for _, title, who in st.diagnoses:
            named = ", ".join(who[:MD_NAMES]) + (
                f" and {len(who) - MD_NAMES} more" if len(who) > MD_NAMES else ""
            )
            lines.append(f"| {_md_cell(title)} | {len(who)} | {_md_cell(named)} |")
    amb = _ambiguous(rs)
    if amb:
        lines += ["", "## Ambiguous picks (check which file was graded)", ""]
        lines += [f"- {who}: {pick}" for who, pick in amb]
    people = needs_person(rs)
    if people:
        lines += ["", "## Needs a person (no shader to grade; the grade is left empty)", ""]
        lines += ["| student | why |", "|---|---|"]
        lines += [f"| {_md_cell(who)} | {_md_cell(why)} |" for who, why in people]
    if kept:
        lines += ["", "## Worksheet rows kept (a grade or comment was already entered)", ""]
        lines += [f"- {_md_cell(row)}" for row in kept]
    if clusters:
        lines += ["", "## Look-alike submissions (for a human look)", ""]
        for cluster, members in zip(clusters, _members(clusters, _key_names(rs)), strict=True):
            similarity = float(cluster.get("similarity") or 0)
            lines.append(
                f"- {cluster.get('kind')} (similarity {similarity:.2f}): {', '.join(members)}"
            )
    return "\n".join(lines) + "\n"


def summary_html(
    reports: Iterable[Report | Mapping[str, Any]],
    *,
    clusters: Sequence[Mapping[str, Any]] = (),
    kept: Sequence[str] = (),
) -> str:
    """A self-contained HTML page (inline CSS and SVG, no scripts, no external files)."""
    rs = _reports(reports)
    return render(
        "summary.html.j2",
        exercise=rs[0].exercise if rs else "",
        stats=BatchStats.of(rs),
        statuses=STATUSES,
        ambiguous=_ambiguous(rs),
        clusters=list(zip(clusters, _members(clusters, _key_names(rs)), strict=True)),
        kept=list(kept),
        needs_person=needs_person(rs),
        students=students(rs),
        by_score=sorted(
            students(rs), key=lambda row: (row.score is not None, row.score or 0.0, row.name)
        ),
    )


@dataclass(frozen=True)
class StudentRow:
    """One row of the per-student table."""

    name: str
    status: str
    score: float | None  # None: no grade is written (a person grades it, or our error)
    max_score: float
    failed: str
    link: str  # the student's HTML report, relative to the summary ('' when unknown)


def students(reports: Iterable[Report | Mapping[str, Any]]) -> list[StudentRow]:
    """Every student by name: what a TA scans first, with a link to each report."""
    rows = []
    for r in _reports(reports):
        key = str((r.batch or {}).get("key") or "")
        failed = ", ".join(c.id for c in r.failed) if r.graded else r.status_word
        rows.append(
            StudentRow(
                _who(r),
                "needs a person" if r.needs_person else r.status_word,
                float(r.score) if r.gradable else None,
                float(r.max_score or 100.0),
                failed,
                f"html/{quote(key)}.html" if key else "",
            )
        )
    return sorted(rows, key=lambda row: name_sort_key(row.name))


def needs_person(reports: Iterable[Report | Mapping[str, Any]]) -> list[tuple[str, str]]:
    """``(student, why)`` for each upload a person must grade (no shader in it), by name."""
    out = []
    for r in _reports(reports):
        if r.needs_person:
            out.append((r.student.name if r.student else r.submission, r.needs_person))
    return sorted(out)
