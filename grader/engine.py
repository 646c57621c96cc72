"""Grading one submission: render the student like the references, run the checks, score,
diagnose, build the Report (SPEC §3).

``Grader`` owns one GL context and everything that does not depend on the student (reference
and template renders, G-buffers, known-mistake renders): made once, reused for many
submissions (batch workers). A student's failure is a Report, never an exception. Writing the
report anywhere (HTML, JSON) is the caller's job: the engine returns data.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from dataclasses import dataclass, field
from typing import Any, TypeVar, cast

import numpy as np

from grader import checks, digest, gl, interface, limits, loops, metrics, paths
from grader.checks import Evidence, RenderSet
from grader.diagnose import Diagnoser
from grader.evidence import Store, open_store
from grader.frontend import prepare
from grader.limits import TimeLimit
from grader.mistakes import load_mistakes
from grader.pictures import Picture, Pictures
from grader.references import Fixed, make_fixed, render_set, save_derived
from grader.render import DepthMaps, Renderer, ShaderBuildError
from grader.report.model import Diagnosis, Report
from grader.rubric import Rubric, load_rubric
from grader.scene import load_scene, with_extra_poses
from grader.scoring import (
    UNCHANGED,
    CheckCrashed,
    compile_error_report,
    failure_report,
    graded_report,
    run_checks,
    unchanged_template,
)
from grader.settings import DIAGNOSIS_SIZE, PICTURE_SIZE, Settings
from grader.shaders import CompileFailure, Message, compile_hint, explain, parse_driver_log
from grader.submission import SubmissionError, load

F = TypeVar("F", bound=Any)
RENDERS_LIKE_TEMPLATE = (
    "your shader renders exactly like the unchanged template: what you added has no visible "
    "effect yet"
)


def _tokens(text: str) -> list[str]:
    """The code's tokens, comments and layout left out: two files with the same tokens are the
    same shader."""
    import re

    from grader.shaders import strip_comments

    return re.findall(r"\w+|[^\w\s]", strip_comments(text))


#: Largest per-pixel difference from the template's renders that still counts as its renders.
TEMPLATE_TOLERANCE = 2e-3


def _numpy_quiet(fn: F) -> F:
    """Overflow in a student's colours is measured, not warned about on stderr."""

    @functools.wraps(fn)
    def quiet(*args: Any, **kwargs: Any) -> Any:
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)

    return cast(F, quiet)


def undo_tone(ev: Evidence) -> Evidence:
    """The evidence with the student's output curve (gamma, a tone map) undone in their renders
    (grader.tone): each check of a lighting term then measures that term, and base_lighting
    names the curve. Only the normal-mapping exercise has the terms to tell a curve by; the
    shadow checks compare the student's renders with each other, which a curve leaves alone."""
    if ev.exercise != "normal-mapping":
        return ev
    from grader.checks import _nm

    curve = _nm.tone_curve(ev)
    if curve is None:
        return ev
    return dataclasses.replace(
        ev, student=curve.undo(ev.student), output=ev.student, tone=curve, cache={}
    )


@dataclass(frozen=True)
class Graded:
    """A report and, when asked for, the pictures that go with it."""

    report: Report
    pictures: tuple[Picture, ...] = field(default=())


class Grader:
    """Grades submissions of one exercise in this process (one GL context, cached references)."""

    def __init__(self, settings: Settings, *, store: Store | None = None) -> None:
        """``store``: stored evidence to compare with instead of live reference renders; by
        default a kit's own (grader.evidence), none in a full install."""
        self.settings = settings
        self.exercise = settings.exercise
        self.size = settings.size
        self.scene = load_scene(self.exercise)
        if settings.extra_poses is not None:
            self.scene = with_extra_poses(self.scene, settings.extra_poses)
        canonical = self.scene.select("canonical")
        self.canonical = canonical if settings.pose_set == "all" else canonical[::2]
        self.rubric: Rubric = load_rubric(self.exercise, settings.rubric)
        self.store = store if store is not None else open_store(self.exercise)
        if self.store is not None:
            self.store.require(
                size=self.size, pose_set=settings.pose_set, extra=settings.extra_poses
            )
        self.mistakes = self.store.mistakes() if self.store else load_mistakes(self.exercise)
        self.ctx = gl.shared_context()
        self.info = gl.renderer_info(self.ctx)
        self.renderer = Renderer(self.ctx, self.scene, size=self.size)
        self._diagnoser: Diagnoser | None = None
        self._pictures: Pictures | None = None
        self._fixed: Fixed | None = None
        #: Everything a verdict depends on besides the submission: the batch's resume key.
        self.cache_key = digest.grading_key(
            digest.source_digest(),
            digest.data_digest(self.exercise),
            self.rubric.digest,
            str(self.size),
            settings.pose_set,
            self.info["renderer"],
            self.info["version"],
            self.store.digest if self.store else "live",
            self.scene.digest,  # with --extra-poses, the TA's file
        )
        self.depth_maps = DepthMaps(
            paths.cache_dir() / f"depthmaps-{self.exercise}-{self.cache_key}.sga"
        )
        self.renderer.depth_store = self.depth_maps

    # -- what does not depend on the student ---------------------------------------------

    def fixed(self) -> Fixed:
        if self._fixed is None:
            with limits.paused():  # made once per machine: never charged to a student
                self._fixed = make_fixed(
                    self.renderer,
                    self.scene,
                    self.canonical,
                    self.exercise,
                    key=self.cache_key,
                    stored=self.store,
                )
        return self._fixed

    def diagnoser(self) -> Diagnoser:
        if self._diagnoser is None:
            with limits.paused():
                small = Renderer(self.ctx, self.scene, size=DIAGNOSIS_SIZE)
                small.depth_store = self.depth_maps
                self._diagnoser = Diagnoser(
                    small,
                    self.scene,
                    self.canonical,
                    self.mistakes,
                    key=self.cache_key,
                    stored=self.store,
                )
        return self._diagnoser

    def evidence(self, student: RenderSet) -> Evidence:
        """What the checks see of a student's renders beside everything student-independent."""
        fixed = self.fixed()
        return Evidence(
            self.exercise,
            self.scene,
            self.canonical,
            self.scene.select("stress"),
            student,
            fixed.refs,
            fixed.template,
            fixed.gbuffer,
            fixed=fixed.derived,
            readings=fixed.readings,
            analyses=fixed.analyses,
        )

    def time_limit(self) -> TimeLimit:
        """How long one submission may take here: ``--timeout``, else derived from what the
        reference's renders cost on this machine at this size (see grader.limits)."""
        return limits.derive(self.fixed().reference_cpu, self.settings.timeout)

    def warm(self) -> None:
        """Make every student-independent render now (batch workers: before timing starts)."""
        self.fixed()
        self.diagnoser()

    # -- grading --------------------------------------------------------------------------

    @_numpy_quiet
    def grade(self, *, source: bytes, submission: str, pictures: bool = False) -> Graded:
        """The report of one file's bytes; never raises for the student's fault."""
        timings: dict[str, float] = {}
        start = time.perf_counter()
        try:
            sub = load(data=source, name=submission, language=self.settings.language)
        except SubmissionError as exc:
            return Graded(self._failure("invalid_input", submission, str(exc)))
        try:
            prepared = prepare(sub, exercise=self.exercise, entry=self.settings.entry)
            timings["translate"] = prepared.translate_seconds
            warnings = self._check_interface(sub.text) if sub.language == "glsl" else ()
            limit = loops.limit_warning(prepared.glsl, renderer=self.info.get("renderer", ""))
            warnings += (limit,) if limit else ()
            prepared = dataclasses.replace(prepared, warnings=prepared.warnings + warnings)
            fixed = self.fixed()  # before the student's program exists: nothing to leak if it fails
            t = time.perf_counter()
            try:
                prog = self.renderer.program(prepared.glsl)
            except ShaderBuildError as exc:
                msgs = parse_driver_log(
                    exc.log, prepared.glsl if sub.language == "hlsl" else sub.text
                )
                if sub.language == "glsl":
                    msgs = explain(sub.text, msgs, known_names=interface.provided_names(self.scene))
                raise CompileFailure(
                    msgs,
                    compile_hint(sub.text, msgs, known_names=interface.provided_names(self.scene)),
                ) from None
            timings["compile"] = time.perf_counter() - t
            t = time.perf_counter()
            try:
                student = render_set(
                    self.renderer,
                    prog,
                    self.scene,
                    self.canonical,
                    d3d=prepared.d3d,
                    samplers=prepared.sampler_states,
                )
            except ShaderBuildError as exc:
                raise CompileFailure(
                    [Message(None, exc.log)],
                    "Declare each uniform with the type the template gives it.",
                ) from None
            finally:
                self.renderer.release_program(prog)
            timings["render"] = time.perf_counter() - t
        except CompileFailure as exc:
            report = compile_error_report(
                exercise=self.exercise,
                submission=submission,
                failure=exc,
                rubric=self.rubric,
                language=sub.language,
                warnings=sub.warnings,
                sha256=sub.sha256,
                renderer=self.info,
            )
            return Graded(report)
        t = time.perf_counter()
        ev = undo_tone(self.evidence(student))
        try:
            results = run_checks(ev, self.rubric, language=sub.language)
        except CheckCrashed as exc:  # our bug: no grade is better than a wrong one
            return Graded(self._failure("internal_error", submission, str(exc)))
        notes: tuple[str, ...] = ()
        if self._like_template(student, fixed):
            if _tokens(sub.text) == self._template_tokens(sub.language):
                results = unchanged_template(results, sub.language)
                notes = (UNCHANGED,)
            else:
                notes = (RENDERS_LIKE_TEMPLATE,)
        timings["analysis"] = time.perf_counter() - t
        notes += self._reading_notes(results)
        diagnoses: list[Diagnosis] = []
        failed = {c.id for c in results if not c.passed}
        if notes == (UNCHANGED,):
            diagnoses = self.diagnoser().named("unchanged-template", sub.language)
        elif failed and not any(w.startswith(loops.WARNING_START) for w in prepared.warnings):
            # (past the renderer's loop limit the render is cut short: no mistake explains it)
            t = time.perf_counter()
            # a known mistake explains checks that fail on their own, not those it left
            # unmeasured (no specular yet is not a wrong view vector), nor those whose failure
            # the check's own findings explain (a constant exponent is not a wrong view vector)
            own = {c.id for c in results if c.state == "failed" and not c.findings}
            passed = frozenset(c.id for c in results if c.passed)
            found = frozenset(f for c in results for f in c.findings)
            refuted = frozenset(r for c in results for r in c.refutes)
            diagnoses = self.diagnoser().diagnose(
                prepared,
                own,
                sub.language,
                tone=ev.tone,
                passed=passed,
                found=found,
                refuted=refuted,
            )
            diagnoses = self._with_findings(diagnoses, results, sub.language)
            timings["diagnosis"] = time.perf_counter() - t
        with limits.paused():  # for the next process: not the student's time
            save_derived(fixed, self.exercise, self.cache_key)
            self.depth_maps.save()
        shots: tuple[Picture, ...] = ()
        if pictures:
            t = time.perf_counter()
            shots = tuple(self._picture_maker().make(prepared, checks.closest_reference(ev)))
            timings["pictures"] = time.perf_counter() - t
        timings["total"] = time.perf_counter() - start
        report = graded_report(
            exercise=self.exercise,
            submission=submission,
            results=results,
            rubric=self.rubric,
            diagnoses=tuple(diagnoses),
            language=sub.language,
            warnings=notes + prepared.warnings,
            sha256=sub.sha256,
            renderer=self.info,
            size=self.size,
            timings={k: round(v, 4) for k, v in timings.items()},
            time_limit=self.time_limit(),
            evidence=self.store.describe(self.info) if self.store else None,
        )
        return Graded(report, shots)

    def _with_findings(
        self, diagnoses: list[Diagnosis], results: tuple[Any, ...], language: str
    ) -> list[Diagnosis]:
        """The pictures' diagnoses and the known mistakes a check measured directly (each
        once; a measured one is certain, so it comes first)."""
        measured = [
            dataclasses.replace(d, found_by=c.id, distance=None, reference_distance=None)
            for c in results
            for f in c.findings
            for d in self.diagnoser().named(f, language)
        ]
        have = {d.id for d in measured}
        return measured + [d for d in diagnoses if d.id not in have]

    def _reading_notes(self, results: tuple[Any, ...]) -> tuple[str, ...]:
        """What a passing check accepted as a correct reading of the handout (scene.yaml's
        readings), each said once."""
        used = {
            str(c.metrics.get("reference", ""))
            for c in results
            if c.passed and c.id != "image_match"
        }
        return tuple(
            rd.note for rd in self.scene.readings if any(u.endswith(f", {rd.title}") for u in used)
        )

    def _template_tokens(self, language: str) -> list[str]:
        from grader.references import template_file

        path = template_file(self.exercise, language)
        if not path.is_file():  # no effect-file template: the GLSL one
            path = template_file(self.exercise)
        return _tokens(path.read_text(encoding="utf-8"))

    def _like_template(self, student: RenderSet, fixed: Fixed) -> bool:
        """The student's renders are the template's: nothing of the exercise is done (also
        when the file differs in names, comments or layout only)."""
        for pose in self.canonical:
            for variant in self.scene.variants:
                key = (variant, pose.name)
                if key in student and key in fixed.template:
                    d = metrics.abs_diff(student[key], fixed.template[key])
                    if float(d.max()) > TEMPLATE_TOLERANCE:
                        return False
        return True

    def _check_interface(self, text: str) -> tuple[str, ...]:
        """Inputs the exercise does not provide are an error (they would read undefined values
        and make the grade noise); uniforms the grader never sets are warnings."""
        from grader.paths import EXERCISES

        bad = interface.unknown_inputs(text, frozenset(self.scene.outputs))
        if bad:
            names = ", ".join(d.name for d in bad)
            other = [
                ex
                for ex in EXERCISES
                if ex != self.exercise and all(d.name in load_scene(ex).outputs for d in bad)
            ]
            looks = f"; this file looks like a {other[0]} solution" if other else ""
            verb = "is not an input" if len(bad) == 1 else "are not inputs"
            raise CompileFailure(
                [
                    Message(
                        bad[0].line,
                        f"{names} {verb} of {self.exercise}{looks}",
                        "error",
                        text.split("\n")[bad[0].line - 1].strip(),
                    )
                ],
                f"The inputs of {self.exercise} are: {', '.join(self.scene.outputs)}."
                + (f" Grade the file with --exercise {other[0]}." if other else ""),
            )
        return tuple(interface.uniform_warnings(text, interface.provided_names(self.scene)))

    def _failure(self, status: str, submission: str, message: str) -> Report:
        return failure_report(
            exercise=self.exercise,
            submission=submission,
            status=status,
            message=message,
            rubric=self.rubric,
        )

    def _picture_maker(self) -> Pictures:
        if self._pictures is None:
            big = Renderer(self.ctx, self.scene, size=PICTURE_SIZE)
            big.depth_store = self.depth_maps
            shown = tuple(p for p in self.canonical if not p.private)  # never the TA's own
            self._pictures = Pictures(big, shown, stored=self.store)
        return self._pictures

    def close(self) -> None:
        if self._diagnoser is not None:
            self._diagnoser.r.release()
        if self._pictures is not None:
            self._pictures.r.release()
        self.renderer.release()


__all__ = ["Graded", "Grader", "failure_report"]
