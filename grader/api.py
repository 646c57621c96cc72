"""The core's keyword-only entry points; the CLI is a thin layer over these.

CLI defaults are read from these signatures (``DEFAULTS``), so the two cannot drift apart.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from grader import paths
from grader.errors import ExitStatus, GraderError, UsageError
from grader.report.model import Report
from grader.settings import DEFAULT_SIZE, Settings
from grader.submission import Submission, SubmissionError, detect_exercise, load, read_bytes

RENDER_SIZE = 512
RENDER_POSES = ("canonical", "stress", "all")


def resolve_exercise(exercise: str | None, sub: Submission) -> str:
    """The exercise asked for, or the one the file name or content makes unambiguous."""
    if exercise is not None:
        if exercise not in paths.EXERCISES:
            raise UsageError(
                f"unknown exercise {exercise!r}; choose one of: {', '.join(paths.EXERCISES)}"
            )
        return exercise
    found = detect_exercise(sub.name, sub.text)
    if found is None:
        raise UsageError(
            f"cannot tell which exercise {sub.name} is for; pass --exercise "
            f"({' or '.join(paths.EXERCISES)})"
        )
    return found


def read_submission(path: Path, *, language: str | None = None) -> Submission:
    """Read a file named on the command line: a missing file is a usage error (exit 2)."""
    if not path.exists():
        raise UsageError(f"no such file: {path}")
    data = read_bytes(path)
    return load(data=data, name=path.name, language=language)


@dataclass(frozen=True)
class RenderResult:
    exercise: str
    files: tuple[Path, ...]
    sheet: Path
    seconds: float


def render(
    *,
    path: Path,
    out: Path,
    exercise: str | None = None,
    size: int = RENDER_SIZE,
    poses: str = "canonical",
    language: str | None = None,
    entry: str | None = None,
    timeout: float = 60.0,
    scene: str = "scene",
    diffuse: Path | None = None,
    normal: Path | None = None,
) -> RenderResult:
    """Render a shader at every pose of a set: one PNG per pose and a contact sheet.

    ``scene``: another scene of the exercise (``wall``: the advanced task, rendered without and
    with the normal map, side by side); ``diffuse``/``normal``: photos in place of the scene's
    own textures."""
    from grader.scene import SCENE_FILES

    if poses not in RENDER_POSES:
        raise UsageError(f"unknown pose set {poses!r}; choose one of: {', '.join(RENDER_POSES)}")
    if not 16 <= size <= 4096:
        raise UsageError(f"--size must be between 16 and 4096, got {size}")
    for flag, photo in (("--diffuse", diffuse), ("--normal", normal)):
        if photo is not None and not photo.is_file():
            raise UsageError(f"{flag}: no such file: {photo}")
    try:
        sub = read_submission(path, language=language)
    except SubmissionError as exc:
        raise StudentFileError(str(exc)) from None
    ex = resolve_exercise(exercise, sub)
    if scene not in SCENE_FILES[ex]:
        raise UsageError(
            f"{ex} has no scene {scene!r}; choose one of: {', '.join(SCENE_FILES[ex])}"
        )
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    try:
        textures = {
            k: str(v) for k, v in (("diffuseMap", diffuse), ("normalMap", normal)) if v is not None
        }
        answer = _render_in_child(sub, ex, out, size, poses, entry, timeout, scene, textures)
    except GraderError:
        if created and out.is_dir() and not any(out.iterdir()):
            out.rmdir()  # no picture was made: leave no empty folder behind
        raise
    files = tuple(Path(f) for f in answer["files"])
    return RenderResult(ex, files, Path(answer["sheet"]), float(answer["seconds"]))


def _render_in_child(
    sub: Submission,
    ex: str,
    out: Path,
    size: int,
    poses: str,
    entry: str | None,
    timeout: float,
    scene: str = "scene",
    textures: dict[str, str] | None = None,
) -> dict[str, Any]:
    from grader import worker

    try:
        answer = worker.run_in_child(
            _render_child,
            {
                "text": sub.text,
                "name": sub.name,
                "language": sub.language,
                "exercise": ex,
                "out": str(out),
                "size": size,
                "poses": poses,
                "entry": entry,
                "scene": scene,
                "textures": textures or {},
            },
            timeout=timeout,
        )
    except worker.ChildTimeout:
        raise StudentFileError(
            f"rendering took longer than {timeout:.0f} s; the shader is too heavy"
        ) from None
    except worker.ChildFailed as exc:
        if exc.kind in OUR_ERRORS:
            raise GraderError(str(exc).split(": ", 1)[-1]) from exc
        raise GraderError(f"internal error while rendering: {exc}") from exc
    if "compile_error" in answer:
        lines = [f"{sub.name}:{m['line'] or '?'}: {m['message']}" for m in answer["compile_error"]]
        raise StudentFileError("the shader does not compile:\n" + "\n".join(lines))
    return dict(answer)


TEMPLATE_LANGUAGES = ("glsl", "hlsl")


def template(
    *, exercise: str, out: Path | None = None, language: str = "glsl", force: bool = False
) -> Path:
    """Write the exercise's template (the file a student starts from) and return its path:
    an installed grader has no checkout to copy it from. ``out``: a file or a folder (default:
    the current folder, under the template's own name). An existing file is kept unless
    ``force``."""
    if exercise not in paths.EXERCISES:
        raise UsageError(
            f"unknown exercise {exercise!r}; choose one of: {', '.join(paths.EXERCISES)}"
        )
    if language not in TEMPLATE_LANGUAGES:
        raise UsageError(f"unknown language {language!r}; choose glsl or hlsl")
    from grader.references import template_file

    source = template_file(exercise, language)
    target = out if out is not None else Path(source.name)
    if target.is_dir():
        target = target / source.name
    if target.exists() and not force:
        raise UsageError(f"{target} exists; pass --force to overwrite it")
    try:
        target.write_bytes(source.read_bytes())
    except OSError as exc:
        raise UsageError(f"cannot write {target}: {exc.strerror}") from None
    return target


def build_kit(*, out: Path, progress: Any = None) -> Any:
    """The student kit (grader.kit): a folder, or a zip when ``out`` ends in .zip."""
    from grader import kit

    return kit.build(out=out, progress=progress)


def lab_report(
    *,
    out: Path,
    name: str,
    normal: Path | None = None,
    shadow: Path | None = None,
    notes: Path | None = None,
    advanced: Path | None = None,
) -> Path:
    """The student's PDF report (grader.labreport): ``VO-V1-<ImePrezime>.pdf`` in ``out``."""
    from grader import labreport

    if normal is None and shadow is None:
        raise UsageError("give --normal FILE, --shadow FILE or both")
    for flag, path in (("--normal", normal), ("--shadow", shadow), ("--notes", notes)):
        if path is not None and not path.is_file():
            raise UsageError(f"{flag}: no such file: {path}")
    if advanced is not None and not advanced.is_dir():
        raise UsageError(f"--advanced: no such folder: {advanced}")
    labreport.report_file_name(name)  # a name with no letters: say so before rendering
    text = ""
    if notes is not None:
        try:
            text = notes.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise UsageError(f"--notes: cannot read {notes}: {exc}") from None
    parts = [
        labreport.collect(path, exercise)
        for exercise, path in (("normal-mapping", normal), ("shadow-mapping", shadow))
        if path is not None
    ]
    return labreport.write_pdf(parts, student=name, notes=text, advanced=advanced, out=out)


def normal_map(
    *,
    photo: Path,
    out: Path,
    strength: float = 4.0,
    blur: float = 0.0,
    highpass: float = 0.0,
    convention: str = "opengl",
) -> Path:
    """A tangent-space normal map from a photo (the advanced task; grader.normalmaps)."""
    from PIL import Image

    from grader import normalmaps

    if not photo.is_file():
        raise UsageError(f"no such file: {photo}")
    rgb = normalmaps.from_photo(
        normalmaps.load_gray(photo),
        strength=strength,
        blur=blur,
        highpass=highpass,
        convention=convention,
    )
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(rgb, "RGB").save(out, format="PNG")
    except OSError as exc:
        raise UsageError(f"cannot write {out}: {exc.strerror or exc}") from None
    return out


def check_normal_map(
    *, normal: Path, photo: Path | None = None, expect: str = "opengl"
) -> list[Any]:
    """What makes a normal map right, measured (grader.normalmaps.check)."""
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    from grader import normalmaps

    if not normal.is_file():
        raise UsageError(f"no such file: {normal}")
    try:
        with Image.open(normal) as img:
            rgb = np.asarray(img.convert("RGB"))
    except (OSError, UnidentifiedImageError) as exc:
        raise UsageError(f"{normal}: not an image we can read ({exc})") from None
    gray = normalmaps.load_gray(photo) if photo is not None else None
    return normalmaps.check(rgb, photo=gray, expect=expect)


class StudentFileError(GraderError):
    """The student's file cannot be rendered (compile error, too heavy): exit status 1."""

    exit_status = ExitStatus.NOT_PASSED


def _render_child(
    *,
    text: str,
    name: str,
    language: str,
    exercise: str,
    out: str,
    size: int,
    poses: str,
    entry: str | None,
    scene: str = "scene",
    textures: dict[str, str] | None = None,
) -> dict[str, Any]:
    import tempfile
    import time

    from grader import gl, images
    from grader.frontend import prepare
    from grader.render import Renderer, ShaderBuildError
    from grader.scene import load_scene
    from grader.shaders import CompileFailure, parse_driver_log

    start = time.perf_counter()
    sub = load(data=text.encode("utf-8"), name=name, language=language)
    ctx = gl.shared_context()
    folder = Path(out)
    stem = Path(name).stem + ("" if scene == "scene" else f"_{scene}")
    with tempfile.TemporaryDirectory() as tmp:
        looks = _scene_looks(load_scene(exercise, name=scene), scene, textures or {}, Path(tmp))
        try:
            prepared = prepare(sub, exercise=exercise, entry=entry)
        except CompileFailure as exc:
            return {"compile_error": [m.as_dict() for m in exc.messages]}
        files, imgs = [], []
        for look, scene_data in looks.items():
            renderer = Renderer(ctx, scene_data, size=size)
            try:
                try:
                    prog = renderer.program(prepared.glsl)
                except ShaderBuildError as exc:
                    messages = parse_driver_log(exc.log, prepared.glsl)
                    return {"compile_error": [m.as_dict() for m in messages]}
                for pose in scene_data.select(poses):
                    try:
                        img = renderer.render(
                            prog, pose, d3d=prepared.d3d, samplers=prepared.sampler_states
                        )
                    except ShaderBuildError as exc:  # a uniform of the wrong type
                        return {"compile_error": [{"line": None, "message": exc.log}]}
                    imgs.append(img)
                    f = folder / f"{stem}_{pose.name}{look}.png"
                    f.write_bytes(images.to_png_bytes(img))
                    files.append(str(f))
            finally:
                renderer.release()
    sheet = folder / f"{stem}_sheet.png"
    columns = len(imgs) // len(looks) if len(looks) > 1 else 4  # one row per look
    sheet.write_bytes(images.to_png_bytes(images.contact_sheet(imgs, columns=columns)))
    return {"files": files, "sheet": str(sheet), "seconds": time.perf_counter() - start}


#: The size photos are brought to for the wall: a power of two, as the scene's own textures.
PHOTO_SIZE = 512


def _scene_looks(scene: Any, name: str, textures: dict[str, str], tmp: Path) -> dict[str, Any]:
    """The scene(s) to render, by file-name suffix: with the student's photos in place of the
    textures; for the wall, without ("_without": a flat normal map) and with ("_with")."""
    import dataclasses

    from PIL import Image, UnidentifiedImageError

    from grader.scene import TextureSpec

    specs: dict[str, TextureSpec] = {}
    for key, photo in textures.items():
        target = tmp / f"{key}.png"
        try:
            with Image.open(photo) as im:
                im.convert("RGB").resize((PHOTO_SIZE, PHOTO_SIZE), Image.Resampling.LANCZOS).save(
                    target
                )
        except (OSError, UnidentifiedImageError) as exc:
            raise UsageError(f"{photo}: not an image we can read ({exc})") from None
        specs[key] = TextureSpec(file=target)

    def textured(extra: dict[str, TextureSpec]) -> Any:
        objects = tuple(
            dataclasses.replace(o, textures={**o.textures, **specs, **extra}) for o in scene.objects
        )
        return dataclasses.replace(scene, objects=objects)

    if name == "wall":
        flat = TextureSpec(checker=((0.5, 0.5, 1.0), (0.5, 0.5, 1.0)))
        return {"_without": textured({"normalMap": flat}), "_with": textured({})}
    return {"": textured({})}


OUR_ERRORS = ("GraderError", "ConfigError", "EnvironmentProblem", "UsageError")


def check(
    *,
    path: Path,
    exercise: str | None = None,
    size: int = DEFAULT_SIZE,
    rubric: Path | None = None,
    timeout: float | None = None,
    html: Path | None = None,
    language: str | None = None,
    entry: str | None = None,
    extra_poses: Path | None = None,
) -> Report:
    """Grade one file. The GL work runs in a child process, within a CPU-time limit:
    ``timeout`` seconds, or by default derived from the reference's cost (grader.limits).

    A student's failure (unreadable file, compile error, timeout) is a report; a wrong call
    (missing file, unknown exercise, broken rubric) raises UsageError / ConfigError.
    """
    from grader import worker  # no numpy in this process: the worker has the checks

    if not path.exists():
        raise UsageError(f"no such file: {path}")
    if path.is_dir():
        raise UsageError(f"{path} is a folder; grade a folder of submissions with 'batch'")
    name = str(path)
    data = b""
    try:
        data = read_bytes(path)
        sub = load(data=data, name=path.name, language=language)
    except SubmissionError as exc:
        guess = exercise or detect_exercise(path.name, "")
        if guess is None:
            raise UsageError(
                f"{exc}; and without --exercise there is nothing to grade it against"
            ) from None
        settings = Settings(
            exercise=guess,
            size=size,
            rubric=rubric,
            timeout=timeout,
            language=language,
            entry=entry,
            extra_poses=extra_poses,
        )
        report = _failure(settings, name, "invalid_input", str(exc))
        _write_html(html, report)
        return report
    settings = Settings(
        exercise=resolve_exercise(exercise, sub),
        size=size,
        rubric=rubric,
        timeout=timeout,
        language=language,
        entry=entry,
        extra_poses=extra_poses,
    )
    settings.check_data()  # a broken rubric or poses file is the caller's: exit 2 now
    try:
        answer = worker.grade_in_worker(settings, source=data, submission=name, html=html)
        return Report.from_json(answer)
    except worker.ChildTimeout as exc:
        report = _failure(settings, name, "timeout", str(exc), time_limit=exc.limit)
    except worker.ChildFailed as exc:
        if exc.kind in OUR_ERRORS:  # broken scene data, no EGL: ours, exit 2, one line
            raise GraderError(str(exc).split(": ", 1)[-1]) from exc
        report = _failure(
            settings, name, "internal_error", f"the grader failed on this file: {exc}"
        )
    _write_html(html, report)
    return report


def _failure(settings: Settings, name: str, status: str, message: str, **more: Any) -> Report:
    """The report of a file that was not graded, under the run's rubric."""
    from grader.rubric import load_rubric
    from grader.scoring import failure_report

    return failure_report(
        exercise=settings.exercise,
        submission=name,
        status=status,
        message=message,
        rubric=load_rubric(settings.exercise, settings.rubric),
        **more,
    )


def _write_html(path: Path | None, report: Report) -> None:
    """The HTML report of a file the worker could not grade (it writes the others itself)."""
    if path is not None:
        from grader.report import html as html_writer  # Jinja2: only when asked for

        html_writer.write(path, report)


def calibrate(
    *,
    exercises: tuple[str, ...] = paths.EXERCISES,
    sizes: tuple[int, ...] = (64, 96, 128, 192, 256),
    pose_sets: tuple[str, ...] = ("all", "half"),
    corpus: tuple[Path, ...] = (),
    out: Path = Path("calibration"),
    command: str = "shader-grader calibrate",
    progress: Any = None,
) -> list[Path]:
    """Grade the corpus per render size and pose set; write docs/calibration.{md,csv,png}."""
    from grader import calibrate as cal
    from grader.settings import POSE_SETS

    for ex in exercises:
        if ex not in paths.EXERCISES:
            raise UsageError(f"unknown exercise {ex!r}")
    for ps in pose_sets:
        if ps not in POSE_SETS:
            raise UsageError(f"unknown pose set {ps!r}; choose from {', '.join(POSE_SETS)}")
    for sz in sizes:
        if not 32 <= sz <= 1024:
            raise UsageError(f"render sizes must be 32..1024, got {sz}")
    for folder in corpus:
        if not folder.is_dir():
            raise UsageError(f"no corpus folder {folder}")
    results = cal.calibrate(
        exercises=exercises, sizes=sizes, pose_sets=pose_sets, corpus=corpus, progress=progress
    )
    return cal.write(results, out, default_size=DEFAULT_SIZE, command=command)


def bench(
    *,
    exercises: tuple[str, ...] = paths.EXERCISES,
    n: int = 40,
    repeat: int = 7,
    jobs: int | None = None,
) -> list[Any]:
    """Per-stage timings, batch throughput, peak memory, grader/bare-render ratio."""
    from grader import bench as b

    if n < 1 or repeat < 1:
        raise UsageError("--n and --repeat must be at least 1")
    return [b.bench(exercise=ex, n=n, repeat=repeat, jobs=jobs) for ex in exercises]


def defaults(fn: Any) -> dict[str, Any]:
    """Keyword defaults of a core function, for the CLI's option defaults."""
    return {
        k: p.default
        for k, p in inspect.signature(fn).parameters.items()
        if p.default is not inspect.Parameter.empty
    }
