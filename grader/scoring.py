"""From measures to a Report: run the checks, score them with the rubric, build SPEC §3 reports.

Every report of every status is built here, so a compile error, a timeout and a graded file
list the same checks with the same weights, and the writers never have to fill gaps.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from grader import __version__, checks
from grader.checks import Evidence, Measure
from grader.report.model import STATUSES, CheckResult, CompileError, Diagnosis, Report
from grader.rubric import Rubric, load_rubric
from grader.shaders import CompileFailure


class CheckCrashed(Exception):
    """One of our own checks raised: the grade cannot be trusted, so nothing is graded."""

    def __init__(self, check_id: str, exc: BaseException) -> None:
        super().__init__(f"check {check_id} failed inside the grader: {type(exc).__name__}: {exc}")
        self.check_id = check_id


def hint_for(module: Any, language: str) -> str:
    hlsl = getattr(module, "HINT_HLSL", "") if language == "hlsl" else ""
    return str(hlsl or module.HINT)


def run_checks(ev: Evidence, rubric: Rubric, *, language: str = "glsl") -> tuple[CheckResult, ...]:
    """Measure and score every check of the exercise, in SPEC §4 order.

    A measure that is not finite fails its check with no points, whichever direction is
    better: NaN must never compare its way to a pass.
    """
    out = []
    measures: dict[str, Measure] = {}
    for cid in checks.ids(ev.exercise):
        module = checks.get(cid)
        rule = rubric.rule(cid)
        try:
            m: Measure = module.measure(ev, {**rule.params, "pass": rule.pass_at})
        except Exception as exc:
            raise CheckCrashed(cid, exc) from exc
        measures[cid] = m
        higher = bool(module.HIGHER_IS_BETTER)
        finite = math.isfinite(m.value)
        passed = finite and rule.passes(m.value, higher_is_better=higher)
        score = rule.points(m.value, higher_is_better=higher) if finite else 0.0
        message = m.message if finite else f"{m.message} (the measure is not a finite number)"
        out.append(
            CheckResult(
                id=cid,
                title=module.TITLE,
                passed=bool(passed),
                score=score,
                max_score=rule.weight,
                message=message,
                hint="" if passed else (m.hint or hint_for(module, language)),
                value=round(float(m.value), 6) if finite else None,
                threshold=rule.pass_at,
                direction="higher" if higher else "lower",
                required=rule.required,
                metrics=m.metrics,
                findings=() if passed else m.findings,
                refutes=m.refutes,
            )
        )
    blockers = tuple(cid for cid, m in measures.items() if m.blocks_others)
    if blockers:  # their failure explains the others' (NaN in every check's renders)
        measures = {
            cid: dataclasses.replace(m, needs=(*m.needs, *(b for b in blockers if b != cid)))
            for cid, m in measures.items()
        }
    return _not_measured(tuple(out), measures, language)


def _not_measured(
    results: tuple[CheckResult, ...], measures: dict[str, Measure], language: str
) -> tuple[CheckResult, ...]:
    """A failed check whose measure relies on a feature another check found broken is not
    this feature's failure: it says so, names the cause and gives the cause's fix."""
    by_id = {c.id: c for c in results}

    def root(cid: str, seen: tuple[str, ...] = ()) -> str | None:
        """The first failed check this one relies on, followed to the check that failed on
        its own (specular_view_dependent -> specular -> normal_map)."""
        cause = next((n for n in measures[cid].needs if n in by_id and not by_id[n].passed), None)
        if cause is None or cause in seen:
            return None
        return root(cause, (*seen, cid)) or cause

    out = []
    for c in results:
        m = measures[c.id]
        cause = root(c.id)
        if cause is None or (c.passed and not m.vacuous):
            out.append(c)
            continue
        first = by_id[cause]
        fix = first.hint or hint_for(checks.get(cause), language)
        out.append(
            dataclasses.replace(
                c,
                passed=False,
                state="not_measured",
                cause=cause,
                score=0.0,
                message=f"not measured, because {cause} failed ({first.title.lower()}); "
                f"this check's own measure: {c.message}",
                hint=f"First fix {cause}: {fix}",
            )
        )
    return tuple(out)


UNCHANGED = (
    "this is the unchanged template (it renders exactly like it): the exercise is not done "
    "yet, so no check earns points"
)


def unchanged_template(results: tuple[CheckResult, ...], language: str) -> tuple[CheckResult, ...]:
    """Points go to what the lab asks for: the template's own ambient and diffuse light (or
    spotlight), compiling and finite output earn nothing until the student has done something."""
    out = []
    for c in results:
        # image_match has nothing to say yet: the exercise's own checks say what is missing
        fine = c.passed or c.id == "image_match"
        out.append(
            dataclasses.replace(
                c,
                passed=False,
                score=0.0,
                state="failed",
                message="as in the template: no points until the exercise is done"
                if fine
                else c.message,
                hint="" if fine else (c.hint or hint_for(checks.get(c.id), language)),
            )
        )
    return tuple(out)


def total(results: tuple[CheckResult, ...], rubric: Rubric) -> tuple[float, bool]:
    score = round(sum(c.score for c in results), 2)
    required_ok = all(c.passed for c in results if c.required)
    return score, bool(required_ok and score >= rubric.pass_mark)


def _not_graded(rubric: Rubric, exercise: str, message: str) -> tuple[CheckResult, ...]:
    return tuple(
        CheckResult(
            id=cid,
            title=checks.get(cid).TITLE,
            passed=False,
            score=0.0,
            max_score=rubric.rule(cid).weight,
            message=message,
            required=rubric.rule(cid).required,
            state="not_graded",
        )
        for cid in checks.ids(exercise)
    )


def graded_report(
    *,
    exercise: str,
    submission: str,
    results: tuple[CheckResult, ...],
    rubric: Rubric,
    **more: Any,
) -> Report:
    score, passed = total(results, rubric)
    results = _causes_diagnosed(results, more.get("diagnoses", ()))
    return Report(
        exercise=exercise,
        submission=submission,
        status="graded",
        passed=passed,
        score=score,
        max_score=rubric.max_score,
        pass_mark=rubric.pass_mark,
        grader_version=__version__,
        checks=results,
        **more,
    )


def _causes_diagnosed(
    results: tuple[CheckResult, ...], diagnoses: tuple[Diagnosis, ...]
) -> tuple[CheckResult, ...]:
    """A check not measured because of one that a named mistake explains gives that mistake's
    fix, not the cause's general hint (a view vector in the wrong space is not "add the
    specular term")."""
    fixes = {cid: d.hint for d in reversed(diagnoses) for cid in d.checks}
    return tuple(
        dataclasses.replace(c, hint=f"First fix {c.cause}: {fixes[c.cause]}")
        if c.state == "not_measured" and c.cause in fixes
        else c
        for c in results
    )


def compile_error_report(
    *, exercise: str, submission: str, failure: CompileFailure, rubric: Rubric, **more: Any
) -> Report:
    first = failure.messages[0]
    where = f"line {first.line}: " if first.line else ""
    results = list(_not_graded(rubric, exercise, "not graded: the shader does not compile"))
    results[0] = CheckResult(
        id="compiles",
        title=results[0].title,
        passed=False,
        score=0.0,
        max_score=results[0].max_score,
        message=f"does not compile: {where}{first.text}"
        + (f" (in: {first.source_line})" if first.source_line else ""),
        hint=failure.hint or checks.get("compiles").HINT,
        required=results[0].required,
        state="failed",
    )
    return Report(
        exercise=exercise,
        submission=submission,
        status="compile_error",
        passed=False,
        score=0.0,
        max_score=rubric.max_score,
        pass_mark=rubric.pass_mark,
        grader_version=__version__,
        checks=tuple(results),
        compile_errors=tuple(
            CompileError(m.line, m.text, m.severity, m.source_line) for m in failure.messages
        ),
        message=f"{submission}: {where}{first.text}",
        **more,
    )


def failure_report(
    *,
    exercise: str,
    submission: str,
    status: str,
    message: str,
    rubric: Rubric | None = None,
    **more: Any,
) -> Report:
    """A report for timeout / invalid_input / internal_error: every check not graded, 0 points."""
    if status not in STATUSES[2:]:
        raise ValueError(f"failure_report is for {STATUSES[2:]}, not {status!r}")
    rubric = rubric or load_rubric(exercise)
    return Report(
        exercise=exercise,
        submission=submission,
        status=status,
        passed=False,
        score=0.0,
        max_score=rubric.max_score,
        pass_mark=rubric.pass_mark,
        grader_version=__version__,
        checks=_not_graded(rubric, exercise, f"not graded: {message}"),
        message=message,
        **more,
    )
