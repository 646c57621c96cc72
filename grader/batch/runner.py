"""``shader-grader batch``: grade every submission of a Moodle download (SPEC §5).

Steps: find the students (:mod:`grader.batch.discover`), pick each one's shader
(:mod:`grader.batch.pick`), grade what is not already current in ``DIR/reports`` on a pool of
worker processes (:mod:`grader.batch.pool`), writing each report atomically as it finishes, then
write the cohort outputs. A batch killed at any moment and rerun into the same DIR re-grades only
what has no current report: the cache key of a report covers the shader's bytes, the file it
came from, the exercise and the Grader's own ``cache_key`` (grader version, scene, rubric, size).

Reports with ``internal_error`` (the grader's fault, e.g. a crashed worker) are not kept as
current: a rerun tries them again. Timeouts and invalid input are the student's: they are kept.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import errno
import hashlib
import json
import math
import os
import shutil
import tempfile
import time
import unicodedata
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from grader.batch.discover import Submission, discover
from grader.batch.pick import Pick, pick_shader
from grader.batch.pool import Job, Outcome, WorkerPool
from grader.batch.progress import Progress
from grader.batch.similarity import Cluster, Fingerprint, find_clusters, fingerprint
from grader.batch.worker import load_object
from grader.checks import ids as check_ids
from grader.errors import GraderError
from grader.paths import EXERCISES, TEMPLATES

# A correct submission takes ~0.3 s with its HTML; the corpus' heavy ones run for minutes.
DEFAULT_TIMEOUT = 4.0
DEFAULT_FACTORY = "grader.engine:Grader"
#: Bump when the batch's own part of a report changes meaning (invalidates every cache entry).
CACHE_VERSION = 1
STATUSES = ("graded", "compile_error", "timeout", "invalid_input", "internal_error")
FAILED = ("timeout", "invalid_input", "internal_error")


FailureReport = Callable[..., dict[str, Any]]


@dataclass(frozen=True)
class BatchResult:
    """What a batch did. ``graded``: reports made by this run (a timeout or an invalid input
    counts: it is a result); ``cached``: current reports reused; ``failed``: final reports with
    status timeout, invalid_input or internal_error."""

    total: int
    graded: int
    cached: int
    failed: int
    seconds: float
    out: Path
    paths: dict[str, Path]
    layout: str = ""
    warnings: tuple[str, ...] = ()
    ambiguous: tuple[str, ...] = ()
    clusters: tuple[Cluster, ...] = ()
    worksheet_warnings: tuple[str, ...] = field(default=())


# -- small utilities --------------------------------------------------------------------------


def atomic_write(path: Path, data: bytes | str) -> None:
    """Write ``path`` so that it is either the old or the new content, even on a crash."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name[:40]}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    with contextlib.suppress(OSError):
        dfd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)


def _json(obj: Any) -> str:
    return json.dumps(obj, ensure_ascii=False, indent=2, allow_nan=False) + "\n"


def _sha(obj: Any) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, ensure_ascii=False).encode()).hexdigest()


def _finite(obj: Any, depth: int = 0) -> Any:
    """JSON-safe copy: NaN/Inf become None, absurd nesting is cut."""
    if depth > 64:
        return None
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _finite(v, depth + 1) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v, depth + 1) for v in obj]
    return obj


def _is_num(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def validate_report(obj: Any, *, exercise: str, submission: str) -> dict[str, Any]:
    """A worker's report, checked against SPEC §3; raises ValueError saying what is wrong."""
    if not isinstance(obj, dict):
        raise ValueError(f"the report is a {type(obj).__name__}, not an object")
    rep: dict[str, Any] = _finite(obj)
    if rep.get("status") not in STATUSES:
        raise ValueError(f"unknown status {rep.get('status')!r}")
    if not isinstance(rep.get("passed"), bool):
        raise ValueError("'passed' is not true/false")
    for k in ("score", "max_score"):
        if not _is_num(rep.get(k)):
            raise ValueError(f"{k!r} is not a number: {rep.get(k)!r}")
    checks = rep.get("checks")
    if not isinstance(checks, list):
        raise ValueError("'checks' is not a list")
    for c in checks:
        if not isinstance(c, dict) or not isinstance(c.get("id"), str):
            raise ValueError(f"a check without an id: {str(c)[:80]}")
        if (
            not isinstance(c.get("passed"), bool)
            or not _is_num(c.get("score"))
            or not _is_num(c.get("max_score"))
        ):
            raise ValueError(f"check {c['id']!r} lacks passed/score/max_score")
    rep["schema_version"] = 1
    rep["exercise"] = exercise
    rep["submission"] = submission
    return rep


def _fallback_failure_report(
    *, exercise: str, submission: str, status: str, message: str
) -> dict[str, Any]:
    return {
        "schema_version": 1,
        "exercise": exercise,
        "submission": submission,
        "status": status,
        "passed": False,
        "score": 0,
        "max_score": 100,
        "message": message,
        "checks": [
            {"id": cid, "passed": False, "score": 0, "max_score": 0, "message": message, "hint": ""}
            for cid in check_ids(exercise)
        ],
    }


def resolve_failure_report(factory: str) -> FailureReport:
    """``failure_report`` of the factory's module, else of ``grader.engine``, else our own."""
    module = factory.rpartition(":")[0]
    for spec in (f"{module}:failure_report", "grader.engine:failure_report"):
        with contextlib.suppress(Exception):
            fn = load_object(spec)
            if callable(fn):
                return fn
    return _fallback_failure_report


def _make_failure(
    fr: FailureReport, *, exercise: str, submission: str, status: str, message: str
) -> dict[str, Any]:
    try:
        rep = validate_report(
            fr(exercise=exercise, submission=submission, status=status, message=message),
            exercise=exercise,
            submission=submission,
        )
    except Exception:
        rep = _fallback_failure_report(
            exercise=exercise, submission=submission, status=status, message=message
        )
    rep.setdefault("message", message)
    return rep


class _DirLock:
    """One batch at a time per output folder (released by the OS if the process dies)."""

    def __init__(self, out: Path) -> None:
        self.path = out / ".lock"
        self.fd: int | None = None

    def __enter__(self) -> _DirLock:
        import fcntl

        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(self.fd)
            self.fd = None
            if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                raise GraderError(f"another batch is writing to {self.path.parent}") from exc
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        if self.fd is not None:
            os.close(self.fd)


# -- the batch ---------------------------------------------------------------------------------


@dataclass
class _Item:
    sub: Submission
    pick: Pick
    submission: str
    cache_key: str = ""
    report: dict[str, Any] | None = None
    cached: bool = False


def _origin(sub: Submission, path: str | None) -> str:
    for f in sub.files:
        if f.path == path:
            return f.origin or f.path
    return sub.folder or sub.key


def _decorate(
    item: _Item,
    rep: dict[str, Any],
    *,
    cache_key: str,
    grader_key: str | None,
    seconds: float | None,
) -> dict[str, Any]:
    sub, pick = item.sub, item.pick
    rep["student"] = {"name": sub.name, "participant": sub.participant}
    rep["batch"] = {
        "key": sub.key,
        "cache_key": cache_key,
        "folder": sub.folder,
        "file": pick.file,
        "pick": pick.reason,
        "ambiguous": pick.ambiguous,
        "candidates": list(pick.candidates),
        "skipped": [{"file": p, "why": w} for p, w in pick.skipped],
        "source_sha256": pick.sha256,
        "grader_cache_key": grader_key,
        "seconds": None if seconds is None else round(seconds, 3),
        "graded_at": _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat(),
    }
    return rep


def _load_current(path: Path, cache_key: str) -> dict[str, Any] | None:
    try:
        rep = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(rep, dict) or (rep.get("batch") or {}).get("cache_key") != cache_key:
        return None
    if rep.get("status") == "internal_error":
        return None
    return rep


def _template(exercise: str) -> bytes | None:
    path = TEMPLATES / f"{exercise.replace('-', '_')}.frag"
    with contextlib.suppress(OSError):
        return path.read_bytes()
    return None


def sort_key(text: str) -> tuple[str, str]:
    """Alphabetical order that puts Č, Ć, Đ, Š, Ž next to C, D, S, Z (not after z)."""
    base = unicodedata.normalize("NFKD", text.replace("đ", "d").replace("Đ", "D"))
    return ("".join(ch for ch in base if not unicodedata.combining(ch)).casefold(), text)


def _cpu_count() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def run_batch(
    *,
    path: Path,
    exercise: str,
    out: Path,
    jobs: int | None = None,
    worksheet: Path | None = None,
    timeout: float = DEFAULT_TIMEOUT,
    progress: bool | None = None,
    grader_factory: str = DEFAULT_FACTORY,
    size: int | None = None,
    rubric: Path | None = None,
) -> BatchResult:
    """Grade every submission under ``path`` (folder or zip) into ``out``. See the module doc.

    ``jobs``: worker processes (default: the usable cores). ``timeout``: seconds one submission
    may take before its worker is killed. ``progress``: None = a bar on a terminal and plain
    lines otherwise, True = the bar, False = nothing. ``grader_factory``: ``"module:Name"`` or
    ``"/file.py:Name"`` of the Grader class (each worker makes one). Raises
    :class:`~grader.errors.GraderError` when called wrongly.
    """
    t0 = time.monotonic()
    path, out = Path(path), Path(out)
    if exercise not in EXERCISES:
        raise GraderError(f"unknown exercise {exercise!r} (known: {', '.join(EXERCISES)})")
    if not path.exists():
        raise GraderError(f"{path}: no such file or folder")
    if jobs is not None and jobs < 1:
        raise GraderError(f"--jobs must be at least 1, not {jobs}")
    if not timeout > 0:
        raise GraderError(f"the timeout must be positive, not {timeout}")
    if worksheet is not None and not Path(worksheet).is_file():
        raise GraderError(f"{worksheet}: no such worksheet file")
    if out.exists() and not out.is_dir():
        raise GraderError(f"{out}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    reports_dir, html_dir = out / "reports", out / "html"
    reports_dir.mkdir(exist_ok=True)
    html_dir.mkdir(exist_ok=True)
    for stale in reports_dir.glob(".*.tmp"):  # left by a batch killed while writing
        with contextlib.suppress(OSError):
            stale.unlink()
    tmp_html = out / ".work" / "html"
    shutil.rmtree(tmp_html, ignore_errors=True)
    tmp_html.mkdir(parents=True)

    with _DirLock(out):
        discovery, close_input = discover(path, exclude=out)
        try:
            items, prints = _pick_all(discovery.submissions, exercise)
            result = _grade(
                items,
                exercise=exercise,
                reports_dir=reports_dir,
                html_dir=html_dir,
                tmp_html=tmp_html,
                jobs=jobs,
                timeout=timeout,
                progress=progress,
                factory=grader_factory,
                size=size,
                rubric=rubric,
                log_dir=out / "logs",
            )
        finally:
            close_input()
        reports = [it.report for it in items if it.report is not None]
        clusters = find_clusters(prints, template=_template(exercise))
        paths, ws_warnings = _write_outputs(
            out, exercise, reports, clusters, worksheet, discovery.layout, discovery.warnings
        )
        shutil.rmtree(out / ".work", ignore_errors=True)

    graded, cached = result
    failed = sum(1 for r in reports if r.get("status") in FAILED)
    return BatchResult(
        total=len(items),
        graded=graded,
        cached=cached,
        failed=failed,
        seconds=time.monotonic() - t0,
        out=out,
        paths=paths,
        layout=discovery.layout,
        warnings=tuple(discovery.warnings),
        ambiguous=tuple(it.sub.key for it in items if it.pick.ambiguous),
        clusters=tuple(clusters),
        worksheet_warnings=tuple(ws_warnings),
    )


def _pick_all(subs: list[Submission], exercise: str) -> tuple[list[_Item], dict[str, Fingerprint]]:
    items: list[_Item] = []
    prints: dict[str, Fingerprint] = {}
    for sub in subs:
        pick = pick_shader(sub, exercise)
        submission = _origin(sub, pick.file)
        items.append(_Item(sub, pick, submission))
        if pick.source is not None:
            prints[sub.key] = fingerprint(pick.source)
    return items, prints


def _grade(
    items: list[_Item],
    *,
    exercise: str,
    reports_dir: Path,
    html_dir: Path,
    tmp_html: Path,
    jobs: int | None,
    timeout: float,
    progress: bool | None,
    factory: str,
    size: int | None,
    rubric: Path | None,
    log_dir: Path,
) -> tuple[int, int]:
    bar = Progress.auto(len(items), progress)
    failure = resolve_failure_report(factory)
    counts = {"graded": 0, "cached": 0}

    def finish(item: _Item, rep: dict[str, Any], *, html_tmp: Path | None) -> None:
        key = item.sub.key
        final_html = html_dir / f"{key}.html"
        if html_tmp is not None and html_tmp.is_file() and rep.get("status") != "timeout":
            os.replace(html_tmp, final_html)
        else:
            if html_tmp is not None:
                with contextlib.suppress(OSError):
                    html_tmp.unlink()
            from grader.report.moodle import feedback_html

            atomic_write(final_html, feedback_html(rep))
        atomic_write(reports_dir / f"{key}.json", _json(rep))  # last: it marks "done"
        item.report = rep
        counts["graded"] += 1
        bar.add(failed=rep.get("status") in FAILED)

    def reuse(item: _Item, rep: dict[str, Any]) -> None:
        item.report, item.cached = rep, True
        if not (html_dir / f"{item.sub.key}.html").exists():
            from grader.report.moodle import feedback_html

            atomic_write(html_dir / f"{item.sub.key}.html", feedback_html(rep))
        counts["cached"] += 1
        bar.add(cached=True, failed=rep.get("status") in FAILED)

    # 1. Nothing to grade: the report says why (no Grader needed).
    to_grade: list[_Item] = []
    for item in items:
        if item.pick.source is not None:
            to_grade.append(item)
            continue
        item.cache_key = _sha(
            {
                "v": CACHE_VERSION,
                "exercise": exercise,
                "why": item.pick.reason,
                "files": [(f.path, f.size) for f in item.sub.files],
            }
        )
        current = _load_current(reports_dir / f"{item.sub.key}.json", item.cache_key)
        if current is not None:
            reuse(item, current)
            continue
        rep = _make_failure(
            failure,
            exercise=exercise,
            submission=item.submission,
            status="invalid_input",
            message=item.pick.reason,
        )
        finish(
            item,
            _decorate(item, rep, cache_key=item.cache_key, grader_key=None, seconds=None),
            html_tmp=None,
        )
    if not to_grade:
        bar.finish()
        return counts["graded"], counts["cached"]

    # 2. Start the workers: the first ready one tells the Grader's cache key.
    n = min(jobs or _cpu_count(), len(to_grade))
    with WorkerPool(
        factory=factory,
        exercise=exercise,
        workers=n,
        timeout=timeout,
        size=size,
        rubric=rubric,
        log_dir=log_dir,
    ) as pool:
        grader_key = pool.wait_cache_key()
        pending: list[Job] = []
        by_id: dict[str, _Item] = {}
        for item in to_grade:
            item.cache_key = _sha(
                {
                    "v": CACHE_VERSION,
                    "exercise": exercise,
                    "grader": grader_key,
                    "source": item.pick.sha256,
                    "file": item.submission,
                }
            )
            current = _load_current(reports_dir / f"{item.sub.key}.json", item.cache_key)
            if current is not None:
                reuse(item, current)
                continue
            by_id[item.sub.key] = item
            pending.append(
                Job(
                    item.sub.key,
                    item.pick.source or b"",
                    item.submission,
                    tmp_html / f"{item.sub.key}.html",
                )
            )

        def on_outcome(o: Outcome) -> None:
            item = by_id[o.job.id]
            rep: dict[str, Any] | None = None
            if o.kind == "result":
                try:
                    rep = validate_report(o.report, exercise=exercise, submission=item.submission)
                except ValueError as exc:
                    status, message = "internal_error", f"the grader returned a bad report: {exc}"
            elif o.kind == "timeout":
                status = "timeout"
                message = (
                    f"grading was stopped after {timeout:g} s: the shader takes too "
                    "long to render (an endless or very long loop?)"
                )
            elif o.kind == "crash":
                status, message = "internal_error", o.message
            else:
                status, message = "internal_error", f"the grader failed: {o.message}"
            if rep is None:
                rep = _make_failure(
                    failure,
                    exercise=exercise,
                    submission=item.submission,
                    status=status,
                    message=message,
                )
            finish(
                item,
                _decorate(
                    item, rep, cache_key=item.cache_key, grader_key=grader_key, seconds=o.seconds
                ),
                html_tmp=o.job.html,
            )

        if pending:
            bar.start_grading()
            pool.run(pending, on_outcome)
    bar.finish()
    return counts["graded"], counts["cached"]


def _write_outputs(
    out: Path,
    exercise: str,
    reports: list[dict[str, Any]],
    clusters: list[Cluster],
    worksheet: Path | None,
    layout: str,
    warnings: list[str],
) -> tuple[dict[str, Path], list[str]]:
    from grader.report import gradescope, junit, moodle, summary

    paths: dict[str, Path] = {"reports": out / "reports", "html": out / "html"}
    reports = sorted(reports, key=lambda r: sort_key(str((r.get("batch") or {}).get("key", ""))))
    results = {"schema_version": 1, "exercise": exercise, "submissions": reports}
    paths["results"] = out / "results.json"
    atomic_write(paths["results"], _json(results))

    ws_warnings: list[str] = []
    paths["grades"] = out / "grades.csv"
    if worksheet is not None:
        try:
            filled = moodle.fill_worksheet(Path(worksheet).read_bytes(), reports)
        except moodle.WorksheetError as exc:
            raise GraderError(f"{worksheet}: {exc}") from exc
        atomic_write(paths["grades"], filled.data)
        ws_warnings = (
            filled.warnings
            + filled.skipped
            + [
                f"participant {p} has a report but no row in the worksheet"
                for p in filled.not_in_worksheet
            ]
        )
    else:
        atomic_write(paths["grades"], moodle.grades_csv(reports))

    html_of: dict[str, bytes] = {}
    for r in reports:
        key = str((r.get("batch") or {}).get("key", ""))
        with contextlib.suppress(OSError):
            html_of[key] = (out / "html" / f"{key}.html").read_bytes()
    paths["feedback"] = out / "feedback.zip"
    atomic_write(paths["feedback"], moodle.feedback_zip(moodle.feedback_entries(reports, html_of)))

    paths["gradescope"] = out / "gradescope"
    for r in reports:
        key = str((r.get("batch") or {}).get("key", ""))
        atomic_write(paths["gradescope"] / f"{key}.json", _json(gradescope.to_gradescope(r)))
    paths["junit"] = out / "junit.xml"
    atomic_write(paths["junit"], junit.to_junit(reports, name=f"shader-grader {exercise}"))
    cl = [c.to_dict() for c in clusters]
    paths["summary_md"] = out / "summary.md"
    atomic_write(paths["summary_md"], summary.summary_markdown(reports, clusters=cl))
    paths["summary_html"] = out / "summary.html"
    atomic_write(paths["summary_html"], summary.summary_html(reports, clusters=cl))
    paths["batch"] = out / "batch.json"
    atomic_write(
        paths["batch"],
        _json(
            {
                "exercise": exercise,
                "layout": layout,
                "submissions": len(reports),
                "warnings": warnings,
                "worksheet_warnings": ws_warnings,
                "clusters": cl,
            }
        ),
    )
    return paths, ws_warnings
