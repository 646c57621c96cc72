"""``shader-grader batch``: grade every submission of a Moodle download (SPEC §5).

Steps, under the output folder's lock (:mod:`grader.batch.lock`): find the students
(:mod:`grader.batch.discover`), pick each one's shader (:mod:`grader.batch.pick`), keep the
reports that are still current (:mod:`grader.batch.cache`), grade the rest on a pool of worker
processes (:mod:`grader.batch.pool`), writing each report atomically as it finishes, then write
the cohort's files (:mod:`grader.batch.outputs`).

A batch killed at any moment, or interrupted with Ctrl-C, and rerun into the same folder grades
only what has no current report. On KeyboardInterrupt the workers' process groups are killed,
the work folder removed and the lock released before the interrupt goes on to the caller.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import os
import shutil
import time
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from grader.batch import cache
from grader.batch.cache import Stored
from grader.batch.discover import Upload, discover
from grader.batch.lock import OutputLock
from grader.batch.outputs import to_json_text, write_outputs
from grader.batch.pick import Pick, pick_shader
from grader.batch.pool import Job, Outcome, WorkerPool
from grader.batch.progress import Progress
from grader.batch.similarity import Cluster, Fingerprint, find_clusters, fingerprint
from grader.errors import GraderError
from grader.fsutil import atomic_write
from grader.limits import TimeLimit
from grader.paths import TEMPLATES
from grader.report import summary
from grader.report.model import STATUSES, Report, Student, as_report
from grader.settings import Settings
from grader.worker import DEFAULT_FACTORY, load_object

#: Statuses without a measured grade (the run's failures: timeout, invalid_input, internal_error).
UNGRADABLE = STATUSES[2:]


@dataclass(frozen=True)
class BatchResult:
    """What a batch did. ``graded``: reports made by this run (a timeout or an invalid input
    counts: it is a result); ``cached``: current reports kept; ``ungradable``: final reports
    with a status in UNGRADABLE; ``regraded``: reports of an earlier run made again, and
    ``regrade_reason`` says why in one line ("" when none were)."""

    total: int
    graded: int
    cached: int
    ungradable: int
    regraded: int
    regrade_reason: str
    seconds: float
    out: Path
    paths: dict[str, Path]
    layout: str = ""
    warnings: tuple[str, ...] = ()
    ambiguous: tuple[str, ...] = ()
    clusters: tuple[Cluster, ...] = ()
    worksheet_warnings: tuple[str, ...] = ()
    #: "student: why" for each upload with no shader in it: its grade is left for a person
    needs_person: tuple[str, ...] = ()


@dataclass
class _Item:
    """One student on their way through the batch."""

    upload: Upload
    pick: Pick
    origin: str  # the file's path in the download: the report's "submission"
    key: str = ""  # cache key
    result: Stored | None = None


class _Failures:
    """Reports for what was not graded: the factory module's ``failure_report`` (else the
    engine's), so that they list every check of the exercise, with this run's rubric."""

    def __init__(self, factory: str, settings: Settings) -> None:
        module = factory.rpartition(":")[0]
        try:
            self.make: Callable[..., Any] = load_object(f"{module}:failure_report")
        except (ImportError, AttributeError):
            self.make = load_object("grader.engine:failure_report")
        self.settings = settings
        self._rubric: Any = None

    def __call__(self, *, submission: str, status: str, message: str) -> Report:
        if self._rubric is None:
            from grader.rubric import load_rubric

            self._rubric = load_rubric(self.settings.exercise, self.settings.rubric)
        report = self.make(
            exercise=self.settings.exercise,
            submission=submission,
            status=status,
            message=message,
            rubric=self._rubric,
        )
        return as_report(report)


def _origin(upload: Upload, path: str | None) -> str:
    for f in upload.files:
        if f.path == path:
            return f.origin or f.path
    return upload.folder or upload.key


def _template(exercise: str) -> bytes | None:
    with contextlib.suppress(OSError):
        return (TEMPLATES / f"{exercise.replace('-', '_')}.frag").read_bytes()
    return None


def _cpu_count() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _check_call(
    path: Path,
    out: Path,
    jobs: int | None,
    worksheet: Path | None,
    max_grade: float | None,
    columns: Mapping[str, str] | None = None,
) -> None:
    if not path.exists():
        raise GraderError(f"{path}: no such file or folder")
    if jobs is not None and jobs < 1:
        raise GraderError(f"--jobs must be at least 1, not {jobs}")
    if worksheet is not None and not Path(worksheet).is_file():
        raise GraderError(f"{worksheet}: no such worksheet file")
    if max_grade is not None and not 0 < max_grade <= 10000:
        raise GraderError(f"--max-grade must be above 0 and at most 10000, got {max_grade:g}")
    if worksheet is not None:  # its columns now, not after grading 300 students
        from grader.report import moodle

        try:
            moodle.fill_worksheet(Path(worksheet).read_bytes(), [], columns=columns)
        except (OSError, moodle.WorksheetError) as exc:
            raise GraderError(f"{worksheet}: {exc}") from exc
    if out.exists() and not out.is_dir():
        raise GraderError(f"{out}: exists and is not a folder")


def _clear_leftovers(out: Path) -> Path:
    """What a killed batch may have left (we hold the lock: no batch is running here)."""
    for stale in (out / "reports").glob(".*.tmp"):
        with contextlib.suppress(OSError):
            stale.unlink()
    shutil.rmtree(out / ".work", ignore_errors=True)
    tmp_html = out / ".work" / "html"
    tmp_html.mkdir(parents=True)
    return tmp_html


def run_batch(
    *,
    path: Path,
    out: Path,
    settings: Settings,
    jobs: int | None = None,
    worksheet: Path | None = None,
    overwrite: bool = False,
    max_grade: float | None = None,
    columns: Mapping[str, str] | None = None,
    progress: bool | None = None,
    factory: str = DEFAULT_FACTORY,
) -> BatchResult:
    """Grade every submission under ``path`` (folder or zip) into ``out``. See the module doc.

    ``settings.timeout``: CPU seconds one submission may use before its worker is stopped
    (None, the CLI's default: derived from the reference's cost, as for `check`; see
    grader.limits). ``jobs``: worker processes
    (default: the usable cores). ``overwrite``: replace the grades and comments a person already
    entered in ``worksheet`` (by default those rows are kept and listed). ``max_grade``: the
    Moodle assignment's maximum grade (grades.csv is out of it; default the rubric's 100).
    ``columns``: worksheet columns by header, role -> name, where the order and contents do not
    find them (see docs/moodle.md). ``progress``: True a bar, False plain lines, None a bar on
    a terminal. ``factory``: ``"module:Name"`` or ``"/file.py:Name"``, called as
    ``factory(settings)`` in each worker. Raises GraderError when called wrongly.
    """
    t0 = time.monotonic()
    path, out = Path(path), Path(out)
    _check_call(path, out, jobs, worksheet, max_grade, columns)
    settings.check_data()  # a broken rubric or pose file is the caller's: one line, now
    out.mkdir(parents=True, exist_ok=True)
    with OutputLock(out):
        tmp_html = _clear_leftovers(out)
        try:
            with discover(path, exclude=out) as found:
                items, prints = _pick_all(found.uploads, settings.exercise)
                run = _Run(settings, factory, out, tmp_html, len(items), progress)
                run.grade(items, jobs)
            reports = [it.result for it in items if it.result is not None]
            clusters = find_clusters(prints, template=_template(settings.exercise))
            paths, ws_warnings = write_outputs(
                out,
                exercise=settings.exercise,
                reports=reports,
                clusters=clusters,
                worksheet=worksheet,
                layout=found.layout,
                warnings=found.warnings,
                overwrite=overwrite,
                max_grade=max_grade,
                columns=columns,
            )
        finally:
            shutil.rmtree(out / ".work", ignore_errors=True)
    return BatchResult(
        total=len(items),
        graded=run.graded,
        cached=run.cached,
        ungradable=sum(1 for s in reports if s.report.status in UNGRADABLE),
        regraded=sum(run.stale.values()),
        regrade_reason=cache.regrade_reason(run.stale),
        seconds=time.monotonic() - t0,
        out=out,
        paths=paths,
        layout=found.layout,
        warnings=tuple(found.warnings),
        ambiguous=tuple(it.upload.key for it in items if it.pick.ambiguous),
        clusters=tuple(clusters),
        worksheet_warnings=tuple(ws_warnings),
        needs_person=tuple(
            f"{who}: {why}" for who, why in summary.needs_person(s.report for s in reports)
        ),
    )


def _pick_all(uploads: list[Upload], exercise: str) -> tuple[list[_Item], dict[str, Fingerprint]]:
    items: list[_Item] = []
    prints: dict[str, Fingerprint] = {}
    for upload in uploads:
        pick = pick_shader(upload, exercise)
        items.append(_Item(upload, pick, _origin(upload, pick.file)))
        if pick.source is not None:
            prints[upload.key] = fingerprint(pick.source)
    return items, prints


class _Run:
    """One run's grading: which reports are kept, the pool for the others, the counts."""

    def __init__(
        self,
        settings: Settings,
        factory: str,
        out: Path,
        tmp_html: Path,
        total: int,
        progress: bool | None,
    ) -> None:
        self.settings = settings
        self.factory = factory
        self.out = out
        self.reports_dir, self.html_dir = out / "reports", out / "html"
        self.reports_dir.mkdir(exist_ok=True)
        self.html_dir.mkdir(exist_ok=True)
        self.tmp_html = tmp_html
        self.failures = _Failures(factory, settings)
        self.bar = Progress.auto(total, progress)
        self.graded = self.cached = 0
        self.stale: Counter[str] = Counter()
        self.grader_key: str | None = None
        self.limit: TimeLimit | None = None  # as the workers state it

    def _current(self, item: _Item) -> bool:
        """Keep the student's report when it is current, else note why it is re-graded."""
        stored = cache.read_report(self.reports_dir / f"{item.upload.key}.json")
        if stored is None:
            return False
        why = cache.why_stale(
            stored,
            item.key,
            grader_key=self.grader_key,
            source_sha256=item.pick.sha256,
            origin=item.origin,
            timeout=self.limit.cpu if self.limit is not None else None,
        )
        if why is not None:
            self.stale[why] += 1
            return False
        item.result = stored
        if not (self.html_dir / f"{item.upload.key}.html").exists():
            from grader.report.moodle import feedback_html

            atomic_write(self.html_dir / f"{item.upload.key}.html", feedback_html(stored.report))
        self.cached += 1
        self.bar.add(cached=True, ungradable=stored.report.status in UNGRADABLE)
        return True

    def _finish(
        self, item: _Item, report: Report, *, html: Path | None, seconds: float | None
    ) -> None:
        """Decorate the report with the batch's part, put its HTML in place, then write it:
        the report file comes last, since it marks the student as done."""
        upload, pick = item.upload, item.pick
        report = report.replace(
            exercise=self.settings.exercise,
            submission=item.origin,
            warnings=report.warnings + tuple(n for n in pick.notes if n not in report.warnings),
            student=Student(upload.name, upload.participant),
            batch={
                "key": upload.key,
                "cache_key": item.key,
                "folder": upload.folder,
                "file": pick.file,
                "pick": pick.reason,
                "ambiguous": pick.ambiguous,
                "candidates": list(pick.candidates),
                "skipped": [{"file": p, "why": w} for p, w in pick.skipped],
                "source_sha256": pick.sha256,
                "grader_cache_key": self.grader_key if pick.source is not None else None,
                "timeout": self.limit.cpu if self.limit is not None else None,
                "seconds": None if seconds is None else round(seconds, 3),
                "graded_at": _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat(),
            },
        )
        final_html = self.html_dir / f"{upload.key}.html"
        if html is not None and html.is_file() and report.status != "timeout":
            os.replace(html, final_html)
        else:
            if html is not None:
                with contextlib.suppress(OSError):
                    html.unlink()
            from grader.report.moodle import feedback_html

            atomic_write(final_html, feedback_html(report))
        data = report.to_json()
        atomic_write(self.reports_dir / f"{upload.key}.json", to_json_text(data), durable=True)
        item.result = Stored(report, data)
        self.graded += 1
        self.bar.add(ungradable=report.status in UNGRADABLE)

    def grade(self, items: list[_Item], jobs: int | None) -> None:
        # 1. Nothing to grade: the report says why (no worker needed).
        to_grade: list[_Item] = []
        for item in items:
            if item.pick.source is not None:
                to_grade.append(item)
                continue
            item.key = cache.no_shader_key(
                self.settings,
                reason=item.pick.reason,
                files=[(f.path, f.size) for f in item.upload.files],
            )
            if not self._current(item):
                rep = self.failures(
                    submission=item.origin, status="invalid_input", message=item.pick.reason
                )
                self._finish(item, rep, html=None, seconds=None)
        try:
            if to_grade:
                n = min(jobs or _cpu_count(), len(to_grade))
                with WorkerPool(
                    settings=self.settings,
                    factory=self.factory,
                    workers=n,
                    log_dir=self.out / "logs",
                ) as pool:
                    self._grade_on(pool, to_grade)
        finally:
            self.bar.finish()

    def _grade_on(self, pool: WorkerPool, to_grade: list[_Item]) -> None:
        # 2. The first ready worker tells the Grader's cache key; then what is current is known.
        self.grader_key = pool.wait_cache_key()
        self.limit = pool.limit
        pending: list[Job] = []
        by_id: dict[str, _Item] = {}
        for item in to_grade:
            assert item.pick.sha256 is not None and item.pick.source is not None
            item.key = cache.graded_key(
                self.settings,
                grader_key=self.grader_key,
                source_sha256=item.pick.sha256,
                origin=item.origin,
            )
            if self._current(item):
                continue
            by_id[item.upload.key] = item
            html = self.tmp_html / f"{item.upload.key}.html"
            pending.append(Job(item.upload.key, item.pick.source, item.origin, html))
        if pending:
            self.bar.start_grading()
            pool.run(pending, lambda o: self._on_outcome(by_id[o.job.id], o))

    def _on_outcome(self, item: _Item, o: Outcome) -> None:
        status, message = "internal_error", f"the grader failed: {o.message}"
        if o.kind == "result":
            try:
                report = Report.from_json(o.report)
            except Exception as exc:  # what a worker sends is not trusted
                message = f"the grader returned a bad report: {exc}"
            else:
                self._finish(item, report, html=o.job.html, seconds=o.seconds)
                return
        elif o.kind == "timeout":
            status, message = "timeout", o.message
        elif o.kind == "crash":
            message = o.message
        rep = self.failures(submission=item.origin, status=status, message=message)
        if status == "timeout":
            rep = rep.replace(time_limit=self.limit)
        self._finish(item, rep, html=o.job.html, seconds=o.seconds)
