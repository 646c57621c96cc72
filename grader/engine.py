"""Grading one submission: render the student and the references the same way, run the checks,
score with the rubric, diagnose, build the report (SPEC §3).

``Grader`` owns one GL context and everything that does not depend on the student (reference,
template and known-mistake renders, G-buffers): made once, reused for many submissions (batch
workers). A student's failure is a report, never an exception.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import time
import zipfile
from pathlib import Path
from typing import Any, TypeVar, cast

import numpy as np

from grader import __version__, checks, gl, metrics, paths
from grader.checks import Evidence, Measure, RenderSet
from grader.errors import ConfigError
from grader.frontend import Prepared, prepare
from grader.mistakes import Mistake, load_mistakes
from grader.render import Program, Renderer, ShaderBuildError
from grader.rubric import Rubric, load_rubric
from grader.scene import Scene, load_scene
from grader.shaders import CompileFailure, Message, compile_hint, parse_driver_log
from grader.submission import Submission, SubmissionError, load

F = TypeVar("F", bound=Any)
SCHEMA_VERSION = 1
DEFAULT_SIZE = 96
DIAGNOSIS_SIZE = 64
PICTURE_SIZE = 256
DIAGNOSIS_VARIANTS = {
    "normal-mapping": ("full", "diffuse", "specular"),
    "shadow-mapping": ("full",),
}
POSE_SETS = ("all", "half")
STATUSES = ("graded", "compile_error", "timeout", "invalid_input", "internal_error")


def reference_files(exercise: str) -> dict[str, Path]:
    """reference_shaders/<exercise>*.frag by short name (blinn, phong; lab for shadows)."""
    stem = exercise.replace("-", "_")
    found = {}
    for f in sorted(paths.REFERENCES.glob(f"{stem}*.frag")):
        name = f.stem[len(stem) :].strip("_") or "lab"
        found[name] = f
    return found


def template_file(exercise: str) -> Path:
    return paths.TEMPLATES / f"{exercise.replace('-', '_')}.frag"


def interface_names(scene: Scene) -> frozenset[str]:
    """What a student's shader may use: the vertex shader's outputs and SPEC §2's uniforms."""
    names = set(scene.outputs) | set(scene.uniforms) | {"diffuseMap"}
    if scene.light is not None:
        names |= {"shadowMap", "xMaxDepth", "lightPos", "lightDir", "spotCosOuter", "spotCosInner"}
    else:
        names |= {"normalMap", "lightPos", "eyePos"}
    return frozenset(names)


def _numpy_quiet(fn: F) -> F:
    """Overflow in a student's colours is measured, not warned about on stderr."""

    @functools.wraps(fn)
    def quiet(*args: Any, **kwargs: Any) -> Any:
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)

    return cast(F, quiet)


class Grader:
    """Grades submissions of one exercise in this process (one GL context, cached references)."""

    def __init__(
        self,
        *,
        exercise: str,
        size: int | None = None,
        rubric: Path | None = None,
        pose_set: str = "all",
    ) -> None:
        self.exercise = exercise
        self.size = size or DEFAULT_SIZE
        self.scene = load_scene(exercise)
        if pose_set not in POSE_SETS:
            raise ValueError(f"pose_set must be one of {POSE_SETS}, not {pose_set!r}")
        self.pose_set = pose_set
        canonical = self.scene.select("canonical")
        # "half": every other camera of each light, for calibration (fewer renders, less evidence)
        self.canonical = canonical if pose_set == "all" else canonical[::2]
        self.rubric: Rubric = load_rubric(exercise, rubric)
        self.mistakes = load_mistakes(exercise)
        self.ctx = gl.shared_context()
        self.info = gl.renderer_info(self.ctx)
        self.renderer = Renderer(self.ctx, self.scene, size=self.size)
        self._diag: Renderer | None = None
        self._pict: Renderer | None = None
        self._pict_refs: dict[str, dict[str, tuple[np.ndarray, bytes]]] = {}
        self._fixed: dict[str, Any] | None = None
        self.cache_key = hashlib.sha256(
            "|".join(
                [
                    __version__,
                    self.scene.digest,
                    self.rubric.digest,
                    str(self.size),
                    self.pose_set,
                    self.info["renderer"],
                    self.info["version"],
                    str(DIAGNOSIS_SIZE),
                    repr(DIAGNOSIS_VARIANTS[exercise]),
                    *(f.read_text(encoding="utf-8") for f in reference_files(exercise).values()),
                    template_file(exercise).read_text(encoding="utf-8"),
                ]
            ).encode()
        ).hexdigest()[:20]

    # -- rendering ------------------------------------------------------------------------

    def _render_set(
        self,
        r: Renderer,
        prog: Program,
        *,
        d3d: bool = False,
        variants: tuple[str, ...] | None = None,
        stress: bool = True,
        samplers: dict[str, Any] | None = None,
    ) -> RenderSet:
        jobs = [(pose, variants or tuple(self.scene.variants)) for pose in self.canonical]
        if stress:
            jobs += [(pose, self.scene.stress_variants) for pose in self.scene.select("stress")]
        out = RenderSet()
        for pose, names in jobs:
            for v in names:
                out[(v, pose.name)] = r.render(
                    prog,
                    pose,
                    overrides=self.scene.variants[v],
                    d3d=d3d,
                    empty_shadow=v in self.scene.empty_shadow,
                    samplers=samplers,
                )
        return out

    def _compile_file(self, r: Renderer, path: Path) -> Program:
        return r.own_program(path)

    def fixed(self) -> dict[str, Any]:
        """Renders that do not depend on the student: made on first use, then kept."""
        if self._fixed is None:
            r = self.renderer
            refs = {}
            for name, f in reference_files(self.exercise).items():
                prog = self._compile_file(r, f)
                refs[name] = self._render_set(r, prog)
                r.release_program(prog)
            prog = self._compile_file(r, template_file(self.exercise))
            template = self._render_set(r, prog)
            r.release_program(prog)
            gbuf = {p.name: r.render(r.analysis_program(), p) for p in self.scene.poses}
            self._fixed = {"refs": refs, "template": template, "gbuffer": gbuf}
        return self._fixed

    def _diagnosis_renders(self) -> dict[str, Any]:
        """Small renders of the references and known mistakes, cached on disk per cache key.

        They depend only on our own files and the driver (both in the key), so a cold ``check``
        reads them instead of compiling and rendering every mistake again.
        """
        fixed = self.fixed()
        if self._diag is None:
            self._diag = Renderer(self.ctx, self.scene, size=DIAGNOSIS_SIZE)
        if "diag" not in fixed:
            cache = paths.cache_dir() / f"diagnosis-{self.exercise}-{self.cache_key}.npz"
            sets = _load_sets(cache)
            if sets is None:
                sets = self._render_diagnosis_sets()
                _save_sets(cache, sets)
            r = self._diag
            cover = {
                p.name: r.render(r.analysis_program(), p)[..., 3] > 0.5 for p in self.canonical
            }
            fixed["diag"] = {"sets": sets, "cover": cover}
        return dict(fixed["diag"])

    def _render_diagnosis_sets(self) -> dict[str, RenderSet]:
        assert self._diag is not None
        r = self._diag
        variants = DIAGNOSIS_VARIANTS[self.exercise]
        sets: dict[str, RenderSet] = {}
        sources = {
            f"reference:{n}": f.read_text(encoding="utf-8")
            for n, f in reference_files(self.exercise).items()
        }
        sources |= {m.id: m.source for m in self.mistakes}
        for name, src in sources.items():
            try:
                prog = r.program(src)
            except ShaderBuildError as exc:  # a known mistake that does not build: our data
                raise ConfigError(
                    f"known mistake {name!r} does not build: {exc.log[:200]}"
                ) from None
            sets[name] = RenderSet(
                {
                    k: v[..., :3].astype(np.float16)
                    for k, v in self._render_set(r, prog, variants=variants, stress=False).items()
                }
            )
            r.release_program(prog)
        return sets

    def pictures(self, prepared: Prepared, reference: str) -> list[dict[str, Any]]:
        """Per canonical pose: reference, student and a difference heat map, as PNG bytes.

        Rendered again at PICTURE_SIZE: the grading size is chosen for speed, the report's
        pictures for a person's eyes.
        """
        from grader import images

        if self._pict is None:
            self._pict = Renderer(self.ctx, self.scene, size=PICTURE_SIZE)
        r = self._pict
        if reference not in self._pict_refs:  # the reference's pictures are the same for everyone
            prog = self._compile_file(r, reference_files(self.exercise)[reference])
            self._pict_refs[reference] = {}
            for pose in self.canonical:
                img = r.render(prog, pose)
                self._pict_refs[reference][pose.name] = (
                    img,
                    images.to_png_bytes(img, compress_level=1),
                )
            r.release_program(prog)
        prog = r.program(prepared.glsl)
        out = []
        try:
            for pose in self.canonical:
                s = r.render(prog, pose, d3d=prepared.d3d, samplers=prepared.sampler_states)
                ref, ref_png = self._pict_refs[reference][pose.name]
                diff = metrics.abs_diff(s, ref)
                out.append(
                    {
                        "pose": pose.name,
                        "reference": ref_png,
                        "student": images.to_png_bytes(s, compress_level=1),
                        "difference": images.to_png_bytes(images.heat(diff), compress_level=1),
                        "max_difference": round(float(diff.max()), 4),
                    }
                )
        finally:
            r.release_program(prog)
        return out

    def warm(self) -> None:
        """Make every student-independent render now (batch workers: before timing starts)."""
        self.fixed()
        self._diagnosis_renders()

    # -- grading --------------------------------------------------------------------------

    @_numpy_quiet
    def grade(
        self,
        *,
        source: bytes,
        submission: str,
        html: Path | None = None,
        language: str | None = None,
        entry: str | None = None,
    ) -> dict[str, Any]:
        """The SPEC §3 report of one file's bytes; never raises for the student's fault."""
        timings: dict[str, float] = {}
        start = time.perf_counter()
        try:
            sub = load(data=source, name=submission, language=language)
        except SubmissionError as exc:
            report = failure_report(
                exercise=self.exercise,
                submission=submission,
                status="invalid_input",
                message=str(exc),
                rubric=self.rubric,
            )
            if html is not None:
                from grader.report import html as html_writer

                html_writer.write(html, report)
            return report
        try:
            prepared = prepare(sub, exercise=self.exercise, entry=entry)
            timings["translate"] = prepared.translate_seconds
            fixed = self.fixed()  # before the student's program exists: nothing to leak if it fails
            t = time.perf_counter()
            try:
                prog = self.renderer.program(prepared.glsl)
            except ShaderBuildError as exc:
                msgs = parse_driver_log(
                    exc.log, prepared.glsl if sub.language == "hlsl" else sub.text
                )
                raise CompileFailure(
                    msgs, compile_hint(sub.text, msgs, known_names=interface_names(self.scene))
                ) from None
            timings["compile"] = time.perf_counter() - t
            t = time.perf_counter()
            try:
                student = self._render_set(
                    self.renderer, prog, d3d=prepared.d3d, samplers=prepared.sampler_states
                )
            except ShaderBuildError as exc:
                raise CompileFailure(
                    [Message(None, exc.log)], "Declare each uniform with the type SPEC §2 gives it."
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
                sub=sub,
            )
            report["renderer"] = self.info
            if html is not None:
                from grader.report import html as html_writer

                html_writer.write(html, report)
            return plain(report)
        t = time.perf_counter()
        ev = Evidence(
            self.exercise,
            self.scene,
            self.canonical,
            self.scene.select("stress"),
            student,
            fixed["refs"],
            fixed["template"],
            fixed["gbuffer"],
            fixed=fixed.setdefault("derived", {}),
        )
        results = run_checks(ev, self.rubric, language=sub.language)
        timings["analysis"] = time.perf_counter() - t
        diagnoses: list[dict[str, Any]] = []
        failed = {c["id"] for c in results if not c["passed"]}
        if failed:
            t = time.perf_counter()
            diagnoses = self.diagnose(prepared, failed, sub)
            timings["diagnosis"] = time.perf_counter() - t
        report = graded_report(
            exercise=self.exercise,
            submission=submission,
            results=results,
            rubric=self.rubric,
            sub=sub,
            prepared=prepared,
        )
        report["diagnoses"] = diagnoses
        report["renderer"] = self.info
        report["size"] = self.size
        if html is not None:
            t = time.perf_counter()
            from grader.report import html as html_writer

            html_writer.write(html, report, self.pictures(prepared, checks.closest_reference(ev)))
            timings["html"] = time.perf_counter() - t
        timings["total"] = time.perf_counter() - start
        report["timings"] = {k: round(v, 4) for k, v in timings.items()}
        return plain(report)

    def diagnose(
        self, prepared: Prepared, failed: set[str], sub: Submission
    ) -> list[dict[str, Any]]:
        """Known mistakes the student's renders are closer to than to any reference."""
        diag = self._diagnosis_renders()
        assert self._diag is not None
        prog = self._diag.program(prepared.glsl)
        try:
            student = self._render_set(
                self._diag,
                prog,
                d3d=prepared.d3d,
                variants=DIAGNOSIS_VARIANTS[self.exercise],
                stress=False,
                samplers=prepared.sampler_states,
            )
        finally:
            self._diag.release_program(prog)
        keys = list(student)
        if (
            "stack" not in diag
        ):  # every set's covered pixels as one array, in the student's key order
            names = list(diag["sets"])
            cover = np.stack([diag["cover"][k[1]] for k in keys])  # (renders, h, w)
            stack = np.stack([np.stack([diag["sets"][n][k] for k in keys]) for n in names])
            # weight of each covered pixel: 1 / (its render's covered pixels x renders x channels)
            per_render = np.maximum(cover.sum(axis=(1, 2)), 1) * len(keys) * 3
            weights = (np.ones(cover.shape, np.float32) / per_render[:, None, None])[cover]
            diag.update(
                names=names,
                cover_all=cover,
                weights=weights,
                stack=stack.astype(np.float32)[:, cover],
            )
            self.fixed()["diag"] = diag
        mine = np.stack([metrics.finite(student[k])[..., :3] for k in keys])[diag["cover_all"]]
        # mean absolute difference over each render's covered pixels, then over the renders
        dist = dict(
            zip(
                diag["names"],
                np.abs(diag["stack"] - mine[None]).sum(axis=-1) @ diag["weights"],
                strict=True,
            )
        )

        def distance(name: str) -> float:
            return float(dist[name])

        d_ref = min(distance(n) for n in diag["names"] if n.startswith("reference:"))
        by_id = {m.id: m for m in self.mistakes}
        found = []
        for mid in diag["names"]:
            if mid.startswith("reference:"):
                continue
            m: Mistake = by_id[mid]
            if m.language and m.language != sub.language:
                continue
            d = distance(mid)
            if d < 0.6 * d_ref and failed & set(m.checks):
                found.append((d, m))
        found.sort(key=lambda x: x[0])
        if not found:
            return []
        best = found[0][0]
        return [
            {
                "id": m.id,
                "title": (m.title_hlsl or m.title) if sub.language == "hlsl" else m.title,
                "hint": (m.hint_hlsl or m.hint) if sub.language == "hlsl" else m.hint,
                "checks": list(m.checks),
                "distance": round(d, 5),
                "reference_distance": round(d_ref, 5),
            }
            for d, m in found
            if d <= 1.25 * best + 1e-6
        ][:3]

    def close(self) -> None:
        for r in (self._diag, self._pict):
            if r is not None:
                r.release()
        self.renderer.release()


def _load_sets(path: Path) -> dict[str, RenderSet] | None:
    """Render sets from our own cache file (numpy arrays only: never a pickle)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            sets: dict[str, RenderSet] = {}
            for key in data.files:
                name, variant, pose = key.split("|")
                sets.setdefault(name, RenderSet())[(variant, pose)] = data[key]
            return sets
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None  # a damaged cache only costs the time to render again


def _save_sets(path: Path, sets: dict[str, RenderSet]) -> None:
    """Write atomically; a cache that cannot be written only costs time."""
    import os
    import tempfile

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz")
    except OSError:
        return
    try:
        with os.fdopen(fd, "wb") as fh:
            arrays: dict[str, Any] = {
                f"{n}|{v}|{p}": a for n, rs in sets.items() for (v, p), a in rs.items()
            }
            savez: Any = np.savez  # numpy's stub types **kwds as its allow_pickle flag
            savez(fh, **arrays)
        os.replace(tmp, path)
    except OSError:
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def plain(report: dict[str, Any]) -> dict[str, Any]:
    """The report as plain JSON types (numpy scalars become floats), as every writer expects."""
    import json

    from grader.worker import jsonable

    return dict(json.loads(json.dumps(_finite(report), default=jsonable, allow_nan=False)))


def _finite(obj: Any) -> Any:
    """Non-finite floats (a student's overflow reaching a metric) as null: JSON has no Inf."""
    if isinstance(obj, float | np.floating):
        return float(obj) if np.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    return obj


def run_checks(ev: Evidence, rubric: Rubric, *, language: str = "glsl") -> list[dict[str, Any]]:
    out = []
    for cid in checks.ids(ev.exercise):
        module = checks.get(cid)
        rule = rubric.rule(cid)
        try:
            m: Measure = module.measure(ev, {**rule.params, "pass": rule.pass_at})
        except Exception as exc:  # a bug of ours in one check must not lose the other verdicts
            m = Measure(float("nan"), f"internal error in this check: {type(exc).__name__}: {exc}")
        value = m.value if np.isfinite(m.value) else (0.0 if module.HIGHER_IS_BETTER else 1e6)
        passed = rule.passes(value, higher_is_better=module.HIGHER_IS_BETTER)
        score = rule.points(value, higher_is_better=module.HIGHER_IS_BETTER)
        out.append(
            {
                "id": cid,
                "title": module.TITLE,
                "passed": bool(passed),
                "score": score,
                "max_score": rule.weight,
                "message": m.message,
                "hint": "" if passed else (m.hint or _hint(module, language)),
                "value": round(float(value), 6),
                "threshold": rule.pass_at,
                "direction": "higher" if module.HIGHER_IS_BETTER else "lower",
                "required": rule.required,
                "metrics": m.metrics,
            }
        )
    return out


def _hint(module: Any, language: str) -> str:
    hlsl = getattr(module, "HINT_HLSL", "") if language == "hlsl" else ""
    return str(hlsl or module.HINT)


def _total(results: list[dict[str, Any]], rubric: Rubric) -> tuple[float, bool]:
    score = round(sum(c["score"] for c in results), 2)
    required_ok = all(c["passed"] for c in results if c["required"])
    return score, bool(required_ok and score >= rubric.pass_mark)


def _base(exercise: str, submission: str, status: str, rubric: Rubric) -> dict[str, Any]:
    return {
        "schema_version": SCHEMA_VERSION,
        "exercise": exercise,
        "submission": submission,
        "status": status,
        "passed": False,
        "score": 0.0,
        "max_score": rubric.max_score,
        "pass_mark": rubric.pass_mark,
        "grader_version": __version__,
    }


def graded_report(
    *,
    exercise: str,
    submission: str,
    results: list[dict[str, Any]],
    rubric: Rubric,
    sub: Submission,
    prepared: Prepared,
) -> dict[str, Any]:
    report = _base(exercise, submission, "graded", rubric)
    score, passed = _total(results, rubric)
    report.update(
        score=score,
        passed=passed,
        checks=results,
        language=sub.language,
        warnings=list(prepared.warnings),
        sha256=sub.sha256,
    )
    return report


def _zero_checks(
    exercise: str, rubric: Rubric, first: dict[str, Any] | None = None
) -> list[dict[str, Any]]:
    out = []
    for cid in checks.ids(exercise):
        module = checks.get(cid)
        rule = rubric.rule(cid)
        out.append(
            {
                "id": cid,
                "title": module.TITLE,
                "passed": False,
                "score": 0.0,
                "max_score": rule.weight,
                "message": "not graded",
                "hint": "",
                "required": rule.required,
            }
        )
    if first is not None:
        out[0].update(first)
    return out


def compile_error_report(
    *, exercise: str, submission: str, failure: CompileFailure, rubric: Rubric, sub: Submission
) -> dict[str, Any]:
    report = _base(exercise, submission, "compile_error", rubric)
    first = failure.messages[0]
    where = f"line {first.line}: " if first.line else ""
    report.update(
        checks=_zero_checks(
            exercise,
            rubric,
            {
                "message": f"does not compile: {where}{first.text}"
                + (f" (in: {first.source_line})" if first.source_line else ""),
                "hint": failure.hint or checks.get("compiles").HINT,
            },
        ),
        compile_errors=[m.as_dict() for m in failure.messages],
        language=sub.language,
        warnings=list(sub.warnings),
        sha256=sub.sha256,
        message=f"{submission}: {where}{first.text}",
    )
    for c in report["checks"][1:]:
        c["message"] = "not graded: the shader does not compile"
    return report


def failure_report(
    *, exercise: str, submission: str, status: str, message: str, rubric: Rubric | None = None
) -> dict[str, Any]:
    """A SPEC §3 report for timeout / invalid_input / internal_error: every check failed, 0 points."""
    if status not in STATUSES[2:]:
        raise ValueError(f"failure_report is for {STATUSES[2:]}, not {status!r}")
    rubric = rubric or load_rubric(exercise)
    report = _base(exercise, submission, status, rubric)
    report["checks"] = _zero_checks(exercise, rubric)
    for c in report["checks"]:
        c["message"] = f"not graded: {message}"
    report["message"] = message
    return report


__all__ = ["DEFAULT_SIZE", "Grader", "failure_report"]
