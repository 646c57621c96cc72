"""The report of one submission, as the core builds it and every writer reads it.

Writers (text, JSON, HTML, Moodle, Gradescope, JUnit, summary) only format a ``Report``: what
they used to work out for themselves — the grade on a Moodle scale, whether a check was graded
at all, pass rates — is computed here, once. The JSON form is SPEC §3 plus extra keys; its
schema is ``docs/report.schema.json``. ``Report.from_json`` is the one place where a report
read back from a worker or a results file is validated.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from decimal import ROUND_DOWN, ROUND_HALF_UP, Decimal
from typing import Any

from grader.limits import TimeLimit

SCHEMA_VERSION = 1
#: SPEC §3's statuses; the last three are failures of the run, not grades.
STATUSES = ("graded", "compile_error", "timeout", "invalid_input", "internal_error")
#: A check's state: measured and passed / failed, not measured because another check found the
#: thing it depends on broken (``cause`` names that check), or not graded at all because grading
#: stopped before the checks ran (compile error, timeout, ...).
CHECK_STATES = ("passed", "failed", "not_measured", "not_graded")


class ReportError(ValueError):
    """A report (from a worker or a results file) that does not follow the schema."""


def _plain(value: Any, depth: int = 0) -> Any:
    """Plain JSON types all the way down (numpy scalars and arrays, tuples, sets)."""
    if depth > 64:
        return None
    if value is None or isinstance(value, bool | str | int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if hasattr(value, "tolist"):  # numpy scalar or array
        return _plain(value.tolist(), depth + 1)
    if isinstance(value, Mapping):
        return {str(k): _plain(v, depth + 1) for k, v in value.items()}
    if isinstance(value, set | frozenset):
        return sorted(_plain(v, depth + 1) for v in value)
    if isinstance(value, list | tuple):
        return [_plain(v, depth + 1) for v in value]
    return str(value)


def _num(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ReportError(f"{what} is not a number: {value!r}")
    f = float(value)
    if not math.isfinite(f):
        raise ReportError(f"{what} is not finite: {value!r}")
    return f


def _text(value: Any, what: str, default: str | None = "") -> str:
    if value is None and default is not None:
        return default
    if not isinstance(value, str):
        raise ReportError(f"{what} is not text: {str(value)[:60]!r}")
    return value


@dataclass(frozen=True)
class CheckResult:
    """One check of SPEC §4 as reported."""

    id: str
    passed: bool
    score: float
    max_score: float
    message: str = ""
    hint: str = ""
    title: str = ""
    required: bool = True
    state: str = ""  # one of CHECK_STATES; derived from ``passed`` when empty
    cause: str | None = None  # not_measured: the check that failed first
    value: float | None = None
    threshold: float | None = None
    direction: str | None = None  # "higher" | "lower": which side of threshold passes
    metrics: dict[str, Any] = field(default_factory=dict)
    #: known mistakes (ids) this check's measure established directly, whatever else the
    #: shader does: a uniform whose change leaves the renders as they were is not used
    findings: tuple[str, ...] = ()
    #: known mistakes whose premise the measure found false, for the diagnoser of the same
    #: run (not part of the JSON report)
    refutes: tuple[str, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        if not self.state:
            object.__setattr__(self, "state", "passed" if self.passed else "failed")
        if self.state not in CHECK_STATES:
            raise ReportError(f"check {self.id!r}: unknown state {self.state!r}")

    @property
    def graded(self) -> bool:
        """Whether the check ran (a compile error or timeout stops every check)."""
        return self.state != "not_graded"

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "id": self.id,
            "title": self.title,
            "passed": self.passed,
            "score": self.score,
            "max_score": self.max_score,
            "message": self.message,
            "hint": self.hint,
            "required": self.required,
            "state": self.state,
        }
        if self.cause is not None:
            d["cause"] = self.cause
        if self.findings:
            d["findings"] = list(self.findings)
        if self.state != "not_graded":
            d.update(
                value=self.value,
                threshold=self.threshold,
                direction=self.direction,
                metrics=_plain(self.metrics),
            )
        return d

    @classmethod
    def from_json(cls, data: Any) -> CheckResult:
        if not isinstance(data, Mapping) or not isinstance(data.get("id"), str):
            raise ReportError(f"a check without an id: {str(data)[:80]}")
        cid = data["id"]
        if not isinstance(data.get("passed"), bool):
            raise ReportError(f"check {cid!r}: 'passed' is not true/false")
        value = data.get("value")
        threshold = data.get("threshold")
        return cls(
            id=cid,
            passed=data["passed"],
            score=_num(data.get("score"), f"check {cid!r} score"),
            max_score=_num(data.get("max_score"), f"check {cid!r} max_score"),
            message=_text(data.get("message"), f"check {cid!r} message"),
            hint=_text(data.get("hint"), f"check {cid!r} hint"),
            title=_text(data.get("title"), f"check {cid!r} title"),
            required=bool(data.get("required", True)),
            # results files written before the state existed: "not graded: ..." said it
            state=_text(data.get("state"), f"check {cid!r} state")
            or (
                "not_graded"
                if not data["passed"] and str(data.get("message", "")).startswith("not graded")
                else ""
            ),
            cause=data.get("cause") if isinstance(data.get("cause"), str) else None,
            value=float(value)
            if isinstance(value, int | float) and not isinstance(value, bool)
            else None,
            threshold=float(threshold)
            if isinstance(threshold, int | float) and not isinstance(threshold, bool)
            else None,
            direction=data.get("direction")
            if data.get("direction") in ("higher", "lower")
            else None,
            metrics=dict(data.get("metrics") or {})
            if isinstance(data.get("metrics"), Mapping)
            else {},
            findings=tuple(str(f) for f in data.get("findings") or () if isinstance(f, str)),
        )


@dataclass(frozen=True)
class Diagnosis:
    """A known mistake the student's renders resemble, with its own fix."""

    id: str
    title: str
    hint: str
    checks: tuple[str, ...] = ()
    distance: float | None = None
    reference_distance: float | None = None
    #: the check whose own measure found it (no distance then); None: found from the pictures
    found_by: str | None = None

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "id": self.id,
            "title": self.title,
            "hint": self.hint,
            "checks": list(self.checks),
            "distance": self.distance,
            "reference_distance": self.reference_distance,
        }
        if self.found_by is not None:
            d["found_by"] = self.found_by
        return d

    @classmethod
    def from_json(cls, data: Any) -> Diagnosis:
        if not isinstance(data, Mapping) or not isinstance(data.get("id"), str):
            raise ReportError(f"a diagnosis without an id: {str(data)[:80]}")
        dist, ref = data.get("distance"), data.get("reference_distance")
        return cls(
            id=data["id"],
            title=_text(data.get("title"), "diagnosis title"),
            hint=_text(data.get("hint"), "diagnosis hint"),
            checks=tuple(str(c) for c in data.get("checks") or ()),
            distance=float(dist) if isinstance(dist, int | float) else None,
            reference_distance=float(ref) if isinstance(ref, int | float) else None,
            found_by=data.get("found_by") if isinstance(data.get("found_by"), str) else None,
        )


@dataclass(frozen=True)
class CompileError:
    """One compiler message on a line of the student's own file."""

    line: int | None
    message: str
    severity: str = "error"
    source: str = ""  # the student's line, quoted

    def to_json(self) -> dict[str, Any]:
        return {
            "line": self.line,
            "message": self.message,
            "severity": self.severity,
            "source": self.source,
        }

    @classmethod
    def from_json(cls, data: Any) -> CompileError:
        if not isinstance(data, Mapping):
            raise ReportError(f"a compile error that is not an object: {str(data)[:80]}")
        line = data.get("line")
        return cls(
            line=line if isinstance(line, int) and not isinstance(line, bool) else None,
            message=_text(data.get("message"), "compile error message"),
            severity=str(data.get("severity") or "error"),
            source=str(data.get("source") or ""),
        )


@dataclass(frozen=True)
class Student:
    name: str
    participant: str | None = None  # Moodle's participant number, from the folder name

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "participant": self.participant}


#: Keys the model knows; everything else a report carries is kept in ``extra`` and written back.
_KNOWN = frozenset(
    {
        "schema_version",
        "exercise",
        "submission",
        "status",
        "passed",
        "score",
        "max_score",
        "pass_mark",
        "grader_version",
        "checks",
        "diagnoses",
        "language",
        "warnings",
        "sha256",
        "message",
        "compile_errors",
        "renderer",
        "size",
        "timings",
        "time_limit",
        "evidence",
        "student",
        "batch",
    }
)


@dataclass(frozen=True)
class Report:
    """One submission's result (SPEC §3)."""

    exercise: str
    submission: str
    status: str
    passed: bool
    score: float
    max_score: float
    checks: tuple[CheckResult, ...]
    pass_mark: float | None = None
    grader_version: str = ""
    diagnoses: tuple[Diagnosis, ...] = ()
    language: str | None = None
    warnings: tuple[str, ...] = ()
    sha256: str | None = None
    message: str | None = None  # why it was not graded (status other than graded)
    compile_errors: tuple[CompileError, ...] = ()
    renderer: dict[str, Any] | None = None
    size: int | None = None
    timings: dict[str, float] = field(default_factory=dict)
    #: how long grading it could take (a timeout report: the limit it ran past)
    time_limit: TimeLimit | None = None
    #: graded by a student kit: against stored evidence, made by which renderer (None: live)
    evidence: dict[str, Any] | None = None
    student: Student | None = None
    batch: dict[str, Any] | None = None  # the batch's bookkeeping (cache keys, which file)
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ReportError(f"unknown status {self.status!r}")

    # -- what writers ask ----------------------------------------------------------------

    @property
    def graded(self) -> bool:
        return self.status == "graded"

    @property
    def gradable(self) -> bool:
        """An internal error is our fault, not the student's: no grade is written for it; nor
        for an upload with no shader in it (a PDF, a .docx), which a person grades."""
        return self.status != "internal_error" and not self.needs_person

    @property
    def needs_person(self) -> str:
        """Why a person must look at this batch upload ('' when the grader's verdict stands):
        the student uploaded files, and none is a shader the grader could read (a report as
        a PDF, a .docx). Its grade cell stays empty, which Moodle's import skips."""
        b = self.batch or {}
        if self.status != "invalid_input" or b.get("file"):
            return ""
        skipped = [s for s in b.get("skipped") or () if isinstance(s, Mapping)]
        if not skipped:
            return ""
        shown = "; ".join(f"{s.get('file')} {s.get('why')}" for s in skipped[:3])
        more = f"; and {len(skipped) - 3} more" if len(skipped) > 3 else ""
        return f"no shader among the files uploaded: {shown}{more}"

    @property
    def status_word(self) -> str:
        """The verdict in a few words, for people."""
        if self.status == "graded":
            return "passed" if self.passed else "not passed"
        return {
            "compile_error": "does not compile",
            "timeout": "timed out",
            "invalid_input": "no usable shader",
            "internal_error": "grader error",
        }[self.status]

    @property
    def reason(self) -> str:
        """Why the submission was not graded (empty when it was)."""
        if self.graded:
            return ""
        if self.message:
            return self.message
        return next((c.message for c in self.checks if not c.passed and c.message), "")

    @property
    def failed(self) -> tuple[CheckResult, ...]:
        return tuple(c for c in self.checks if c.graded and not c.passed)

    def check(self, check_id: str) -> CheckResult | None:
        return next((c for c in self.checks if c.id == check_id), None)

    def grade(self, out_of: float, decimals: int = 2) -> Decimal:
        """The score on a scale of ``out_of``, rounded half up, never above the maximum
        (Moodle skips a grade above the assignment's maximum)."""
        frac = self.score / self.max_score if self.max_score > 0 else 0.0
        frac = min(1.0, max(0.0, frac))
        q = Decimal(1).scaleb(-decimals)
        top = Decimal(repr(float(out_of)))
        value = (Decimal(repr(frac)) * top).quantize(q, rounding=ROUND_HALF_UP)
        if value > top:
            value = top.quantize(q, rounding=ROUND_DOWN)
        return max(Decimal(0).quantize(q), value)

    def replace(self, **changes: Any) -> Report:
        return dataclasses.replace(self, **changes)

    # -- JSON --------------------------------------------------------------------------

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "schema_version": SCHEMA_VERSION,
            "exercise": self.exercise,
            "submission": self.submission,
            "status": self.status,
            "passed": self.passed,
            "score": self.score,
            "max_score": self.max_score,
        }
        if self.pass_mark is not None:
            d["pass_mark"] = self.pass_mark
        d["grader_version"] = self.grader_version
        d["checks"] = [c.to_json() for c in self.checks]
        if self.status == "graded":
            d["diagnoses"] = [x.to_json() for x in self.diagnoses]
        if self.language is not None:
            d["language"] = self.language
        d["warnings"] = list(self.warnings)
        if self.sha256 is not None:
            d["sha256"] = self.sha256
        if self.message is not None:
            d["message"] = self.message
        if self.compile_errors:
            d["compile_errors"] = [e.to_json() for e in self.compile_errors]
        if self.renderer is not None:
            d["renderer"] = dict(self.renderer)
        if self.size is not None:
            d["size"] = self.size
        if self.timings:
            d["timings"] = dict(self.timings)
        if self.time_limit is not None:
            d["time_limit"] = self.time_limit.to_json()
        if self.evidence is not None:
            d["evidence"] = dict(self.evidence)
        if self.student is not None:
            d["student"] = self.student.to_json()
        if self.batch is not None:
            d["batch"] = self.batch
        for k, v in self.extra.items():
            d.setdefault(k, v)
        return dict(_plain(d))  # plain JSON types all the way down, NaN and Inf as null

    @classmethod
    def from_json(cls, data: Any) -> Report:
        """Validate a report read from a worker or a file; raises ReportError saying what."""
        if not isinstance(data, Mapping):
            raise ReportError(f"the report is a {type(data).__name__}, not an object")
        if data.get("schema_version", SCHEMA_VERSION) != SCHEMA_VERSION:
            raise ReportError(
                f"schema_version {data.get('schema_version')!r} is not {SCHEMA_VERSION}"
            )
        if not isinstance(data.get("passed"), bool):
            raise ReportError("'passed' is not true/false")
        checks = data.get("checks")
        if not isinstance(checks, list):
            raise ReportError("'checks' is not a list")
        student = data.get("student")
        pm = data.get("pass_mark")
        size = data.get("size")
        timings = data.get("timings")
        try:
            limit = (
                TimeLimit.from_json(data["time_limit"])
                if data.get("time_limit") is not None
                else None
            )
        except ValueError as exc:
            raise ReportError(f"'time_limit': {exc}") from None
        return cls(
            exercise=_text(data.get("exercise"), "exercise", None),
            submission=_text(data.get("submission"), "submission", None),
            status=_text(data.get("status"), "status", None),
            passed=data["passed"],
            score=_num(data.get("score"), "score"),
            max_score=_num(data.get("max_score"), "max_score"),
            checks=tuple(CheckResult.from_json(c) for c in checks),
            pass_mark=float(pm)
            if isinstance(pm, int | float) and not isinstance(pm, bool)
            else None,
            grader_version=_text(data.get("grader_version"), "grader_version"),
            diagnoses=tuple(Diagnosis.from_json(x) for x in data.get("diagnoses") or ()),
            language=data.get("language") if isinstance(data.get("language"), str) else None,
            warnings=tuple(str(w) for w in data.get("warnings") or ()),
            sha256=data.get("sha256") if isinstance(data.get("sha256"), str) else None,
            message=data.get("message") if isinstance(data.get("message"), str) else None,
            compile_errors=tuple(
                CompileError.from_json(e) for e in data.get("compile_errors") or ()
            ),
            renderer=dict(data["renderer"]) if isinstance(data.get("renderer"), Mapping) else None,
            size=size if isinstance(size, int) and not isinstance(size, bool) else None,
            timings={
                str(k): float(v)
                for k, v in (timings.items() if isinstance(timings, Mapping) else ())
                if isinstance(v, int | float) and not isinstance(v, bool)
            },
            time_limit=limit,
            evidence=dict(data["evidence"]) if isinstance(data.get("evidence"), Mapping) else None,
            student=Student(
                name=str(student.get("name") or ""),
                participant=str(student["participant"]) if student.get("participant") else None,
            )
            if isinstance(student, Mapping)
            else None,
            batch=dict(data["batch"]) if isinstance(data.get("batch"), Mapping) else None,
            extra={k: v for k, v in data.items() if k not in _KNOWN},
        )


def as_report(report: Report | Mapping[str, Any]) -> Report:
    """Writers accept a Report; a plain mapping (a results file) is validated into one."""
    return report if isinstance(report, Report) else Report.from_json(report)


@dataclass(frozen=True)
class CheckRate:
    """How many of the submissions whose check ran passed it (a compile error counts for
    ``compiles``), and how many could not be measured because another check failed."""

    id: str
    passed: int
    graded: int
    not_measured: int = 0

    @property
    def rate(self) -> float:
        return self.passed / self.graded if self.graded else 0.0


@dataclass(frozen=True)
class BatchStats:
    """What a batch's summary shows, computed from its reports (not by the summary writer)."""

    total: int
    by_status: dict[str, int]
    passed: int
    check_rates: tuple[CheckRate, ...]
    histogram: tuple[int, ...]  # graded scores in bins of 10 points: [0,10), ..., [90,100]
    mean_score: float | None
    median_score: float | None
    diagnoses: tuple[tuple[str, str, tuple[str, ...]], ...]  # (id, title, students), most first

    @classmethod
    def of(cls, reports: Iterable[Report]) -> BatchStats:
        reps = list(reports)
        by_status = {s: 0 for s in STATUSES}
        for r in reps:
            by_status[r.status] += 1
        graded = [r for r in reps if r.graded]
        order: list[str] = []
        for r in graded:
            for check in r.checks:
                if check.id not in order:
                    order.append(check.id)
        rates = []
        ran = [r for r in reps if r.status in ("graded", "compile_error")]
        for cid in order:
            results = [c for r in ran for c in r.checks if c.id == cid and c.graded]
            rates.append(
                CheckRate(
                    cid,
                    sum(c.passed for c in results),
                    len(results),
                    sum(c.state == "not_measured" for c in results),
                )
            )
        hist = [0] * 10
        pct = []
        for r in graded:
            p = 100.0 * r.score / r.max_score if r.max_score > 0 else 0.0
            pct.append(p)
            hist[min(9, max(0, int(p // 10)))] += 1
        pct.sort()
        median = None
        if pct:
            mid = len(pct) // 2
            median = pct[mid] if len(pct) % 2 else (pct[mid - 1] + pct[mid]) / 2
        found: dict[str, tuple[str, list[str]]] = {}
        for r in graded:
            who = r.student.name if r.student else r.submission
            for d in r.diagnoses:
                found.setdefault(d.id, (d.title, []))[1].append(who)
        diagnoses = sorted(
            ((i, t, tuple(w)) for i, (t, w) in found.items()), key=lambda x: (-len(x[2]), x[0])
        )
        return cls(
            total=len(reps),
            by_status=by_status,
            passed=sum(r.passed for r in graded),
            check_rates=tuple(rates),
            histogram=tuple(hist),
            mean_score=sum(pct) / len(pct) if pct else None,
            median_score=median,
            diagnoses=tuple(diagnoses),
        )
