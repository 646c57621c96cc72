"""The command line: parse, call the core (grader.api), pick a writer, map exit codes.

Only this module imports click. Our own failures end in one line and exit status 2 (or 1 for a
student's file that cannot even be rendered); ``--traceback`` shows the rest.
"""

from __future__ import annotations

import json
import os
import sys
import traceback
from pathlib import Path
from typing import Any

import click

from grader import __version__, api, limits
from grader.errors import ExitStatus, GraderError, UsageError
from grader.paths import EXERCISES
from grader.settings import SIZE_RANGE, Settings, field_default

EXERCISE = click.Choice(EXERCISES)
#: The shell's convention for a command stopped by Ctrl-C (128 + SIGINT).
INTERRUPTED = 130


class _Commands(click.Group):
    """The one error boundary of every command: our own failures end in one line and their exit
    status (``_fail``); Ctrl-C is neither "not passed" (exit 1) nor click's bare "Aborted!":
    one line, exit 130."""

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.ClickException, click.exceptions.Abort):
            raise
        except KeyboardInterrupt:
            click.echo(
                "shader-grader: interrupted; a batch run again into the same --out "
                "continues where it stopped",
                err=True,
            )
            ctx.exit(INTERRUPTED)
        except Exception as exc:
            _fail(ctx, exc)


@click.group(cls=_Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="shader-grader")
@click.option(
    "--traceback", "show_traceback", is_flag=True, help="Show the full traceback of our own errors."
)
@click.pass_context
def main(ctx: click.Context, show_traceback: bool) -> None:
    """Grade the shaders of FER Virtual Environments Lab 1 (normal and shadow mapping)."""
    ctx.obj = {"traceback": show_traceback}


def _fail(ctx: click.Context, exc: BaseException) -> None:
    """The one error boundary: a line on stderr and an exit status."""
    if ctx.obj and ctx.obj.get("traceback"):
        traceback.print_exception(exc)
    status = exc.exit_status if isinstance(exc, GraderError) else ExitStatus.USAGE
    text = (
        str(exc) if isinstance(exc, GraderError) else f"internal error: {type(exc).__name__}: {exc}"
    )
    if not isinstance(exc, GraderError) and not (ctx.obj and ctx.obj.get("traceback")):
        text += " (run with --traceback for details)"
    click.echo(f"shader-grader: {text}", err=True)
    ctx.exit(int(status))


def _file_argument(fn: Any) -> Any:
    """FILE and --exercise, shared by the commands that take one shader."""
    fn = click.option(
        "--exercise", type=EXERCISE, help="Exercise id; guessed from the file when omitted."
    )(fn)
    return click.argument("file", type=click.Path(path_type=Path))(fn)


def _language_options(fn: Any) -> Any:
    """--language and --entry (HLSL), shared by the commands that take one shader."""
    fn = click.option(
        "--entry", help="HLSL entry point (default: from the technique, else main/PS)."
    )(fn)
    return click.option(
        "--language", type=click.Choice(["glsl", "hlsl"]), help="Override detection."
    )(fn)


def _grading_options(*, what: str) -> Any:
    """--size, --rubric and --timeout of the grading commands, with Settings' defaults."""

    def add(fn: Any) -> Any:
        fn = click.option(
            "--timeout",
            type=click.FloatRange(0.1, 3600),
            default=field_default("timeout"),
            metavar="SECONDS",
            help=f"CPU seconds before {what} (default: {limits.FACTOR:g} times what the "
            f"reference's renders take on this machine, at least {limits.FLOOR:g}; "
            "the report states it).",
        )(fn)
        fn = click.option(
            "--size",
            type=click.IntRange(*SIZE_RANGE),
            default=field_default("size"),
            show_default=True,
            help="Render size in pixels (the calibrated size: docs/calibration.md).",
        )(fn)
        fn = click.option(
            "--extra-poses",
            type=click.Path(path_type=Path, dir_okay=False, exists=True),
            help="A YAML of private poses (as the scene's 'poses:') graded besides the "
            "published ones; their pictures are never shown.",
        )(fn)
        return click.option(
            "--rubric",
            type=click.Path(path_type=Path, dir_okay=False, exists=True),
            help="A rubric YAML to use instead of the exercise's own.",
        )(fn)

    return add


@main.command()
@click.argument("exercise", type=EXERCISE)
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    help="File or folder to write to (default: the template's own name, here).",
)
@click.option(
    "--language",
    type=click.Choice(sorted(api.TEMPLATE_LANGUAGES)),
    default=api.defaults(api.template)["language"],
    show_default=True,
    help="GLSL fragment shader or HLSL effect file.",
)
@click.option("--force", is_flag=True, help="Overwrite an existing file.")
def template(exercise: str, out: Path | None, language: str, force: bool) -> None:
    """Write EXERCISE's template: the shader to start the exercise from."""
    path = api.template(exercise=exercise, out=out, language=language, force=force)
    click.echo(f"wrote {path} (the {exercise} template): edit it, then check it with")
    click.echo(f"  shader-grader check {path}")


@main.group()
def kit() -> None:
    """The student kit: a grader without the solutions, for students to self-check."""


@kit.command("build")
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    required=True,
    help="A new folder, or a .zip that 'pip install' installs.",
)
def kit_build(out: Path) -> None:
    """Build the kit: the grader, the scenes and templates, and stored renders of the
    references and known mistakes in place of their sources."""
    result = api.build_kit(out=out, progress=lambda line: click.echo(line, err=True))
    click.echo(
        f"wrote {result.path} ({result.bytes / 1e6:.1f} MB, {result.files} files; evidence "
        f"rendered by {result.manifest.renderer.get('renderer', '?')})"
    )
    click.echo(f"students install it with: pip install {result.path.name}")


@main.command("report")
@click.option(
    "--normal", type=click.Path(path_type=Path, dir_okay=False), help="Your normal-mapping shader."
)
@click.option(
    "--shadow", type=click.Path(path_type=Path, dir_okay=False), help="Your shadow-mapping shader."
)
@click.option("--name", required=True, help='Your name as in Moodle, e.g. "Ivana Horvat".')
@click.option(
    "--notes",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Your explanations as Markdown; a heading files its text under a section.",
)
@click.option(
    "--advanced",
    type=click.Path(path_type=Path, file_okay=False),
    help="A folder of pictures of the advanced task (PNG/JPEG).",
)
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    required=True,
    help="Folder for VO-V1-<ImePrezime>.pdf.",
)
def lab_report(
    normal: Path | None,
    shadow: Path | None,
    name: str,
    notes: Path | None,
    advanced: Path | None,
    out: Path,
) -> None:
    """Write the lab's PDF report: before/after pictures, the changed code, the checks, your
    explanations, and your shader files attached."""
    path = api.lab_report(
        out=out, name=name, normal=normal, shadow=shadow, notes=notes, advanced=advanced
    )
    click.echo(f"wrote {path} ({path.stat().st_size / 1e3:.0f} KB): hand it in on Moodle")


@main.group()
def explore() -> None:
    """Pictures that explain what the lab asks about."""


@explore.command("shadow-edges")
@click.option(
    "--out",
    type=click.Path(path_type=Path, dir_okay=False),
    required=True,
    help="The PNG to write.",
)
@click.option(
    "--shader",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Your shadow-mapping shader for the first row (default: the reference).",
)
def explore_shadow_edges(out: Path, shader: Path | None) -> None:
    """Why shadow edges look jagged: one edge at shadow-map sizes 128 to 2048, with and
    without PCF, and the shadow map's texels on the scene."""
    from grader import explore as ex

    path = ex.shadow_edges(out=out, shader=shader)
    click.echo(f"wrote {path}")


_NORMAL = api.defaults(api.normal_map)


@main.command("normalmap")
@click.argument("photo", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "--out",
    type=click.Path(path_type=Path, dir_okay=False),
    required=True,
    help="The PNG to write.",
)
@click.option(
    "--strength",
    type=click.FloatRange(0.01, 1000),
    default=_NORMAL["strength"],
    show_default=True,
    help="Relief: how steep a change of brightness is.",
)
@click.option(
    "--blur",
    type=click.FloatRange(0, 100),
    default=_NORMAL["blur"],
    show_default=True,
    help="Gaussian blur (pixels) before the gradients: less noise.",
)
@click.option(
    "--highpass",
    type=click.FloatRange(0, 10000),
    default=_NORMAL["highpass"],
    show_default=True,
    help="Remove brightness changes wider than this (pixels): the photo's lighting.",
)
@click.option(
    "--convention",
    type=click.Choice(["opengl", "directx"]),
    default=_NORMAL["convention"],
    show_default=True,
    help="opengl: green up the picture; directx: down.",
)
def normalmap(
    photo: Path, out: Path, strength: float, blur: float, highpass: float, convention: str
) -> None:
    """Make a tangent-space normal map from PHOTO (the advanced task)."""
    path = api.normal_map(
        photo=photo, out=out, strength=strength, blur=blur, highpass=highpass, convention=convention
    )
    click.echo(
        f"wrote {path} ({convention} convention); check it with: shader-grader check-normalmap {path} --photo {photo}"
    )


@main.command("check-normalmap")
@click.argument("normal", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "--photo",
    type=click.Path(path_type=Path, dir_okay=False),
    help="The photo it was made from: the convention is judged against its shading.",
)
@click.option(
    "--expect",
    type=click.Choice(["opengl", "directx"]),
    default="opengl",
    show_default=True,
    help="The convention the lab's shader reads.",
)
@click.pass_context
def check_normalmap(ctx: click.Context, normal: Path, photo: Path | None, expect: str) -> None:
    """Measure what makes NORMAL right: unit length, z > 0, integrability, the convention.

    Exit status: 0 all good, 1 something to fix, 2 the call was wrong."""
    findings = api.check_normal_map(normal=normal, photo=photo, expect=expect)
    for f in findings:
        mark = {True: "✓", False: "✗", None: "?"}[f.passed]
        click.echo(f"{mark} {f.id}: {f.message} (threshold {f.threshold:g})")
        if f.passed is False:
            click.echo(f"    fix: {f.hint}")
    ctx.exit(0 if all(f.passed is not False for f in findings) else 1)


_RENDER = api.defaults(api.render)


@main.command()
@_file_argument
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    required=True,
    help="Folder for the PNGs.",
)
@click.option(
    "--size",
    type=click.IntRange(16, 4096),
    default=_RENDER["size"],
    show_default=True,
    help="Image width and height in pixels.",
)
@click.option(
    "--poses",
    type=click.Choice(api.RENDER_POSES),
    default=_RENDER["poses"],
    show_default=True,
    help="Which pose set to render.",
)
@click.option(
    "--scene",
    default=_RENDER["scene"],
    show_default=True,
    help="Another scene of the exercise: wall (normal mapping's advanced task: without and "
    "with the normal map, side by side).",
)
@click.option(
    "--diffuse",
    type=click.Path(path_type=Path, dir_okay=False),
    help="A photo in place of the scene's diffuse texture.",
)
@click.option(
    "--normal",
    type=click.Path(path_type=Path, dir_okay=False),
    help="A normal map in place of the scene's (shader-grader normalmap makes one).",
)
@_language_options
def render(
    file: Path,
    exercise: str | None,
    out: Path,
    size: int,
    poses: str,
    scene: str,
    diffuse: Path | None,
    normal: Path | None,
    language: str | None,
    entry: str | None,
) -> None:
    """Render FILE at every pose: one PNG per pose plus a contact sheet (for the report)."""
    result = api.render(
        path=file,
        out=out,
        exercise=exercise,
        size=size,
        poses=poses,
        language=language,
        entry=entry,
        scene=scene,
        diffuse=diffuse,
        normal=normal,
    )
    for f in result.files:
        click.echo(f"wrote {f}")
    click.echo(
        f"wrote {result.sheet} (all {len(result.files)} poses of {result.exercise}, "
        f"{result.seconds:.2f} s)"
    )


@main.command()
@_file_argument
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["text", "json", "gradescope"]),
    default="text",
    show_default=True,
    help="What to print on stdout.",
)
@click.option(
    "--html",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Also write a self-contained HTML report with pictures.",
)
@_grading_options(what="the submission counts as too slow")
@_language_options
@click.pass_context
def check(
    ctx: click.Context,
    file: Path,
    exercise: str | None,
    fmt: str,
    html: Path | None,
    rubric: Path | None,
    extra_poses: Path | None,
    size: int,
    timeout: float | None,
    language: str | None,
    entry: str | None,
) -> None:
    """Grade FILE: a score, what is wrong and how to fix it.

    Exit status: 0 passed, 1 not passed (including a compile error, a timeout or an unusable
    file), 2 the grader was called wrongly or failed itself, 130 interrupted.
    """
    try:
        report = api.check(
            path=file,
            exercise=exercise,
            size=size,
            rubric=rubric,
            timeout=timeout,
            html=html,
            language=language,
            entry=entry,
            extra_poses=extra_poses,
        )
    except GraderError as exc:
        if fmt == "json":  # a CI job parsing stdout still gets one JSON object
            error = {"schema_version": 1, "status": "usage_error", "error": str(exc)}
            click.echo(json.dumps(error, ensure_ascii=False))
        raise
    if fmt == "json":
        click.echo(json.dumps(report.to_json(), indent=2, ensure_ascii=False, allow_nan=False))
    elif fmt == "gradescope":
        from grader.report.gradescope import to_gradescope

        click.echo(json.dumps(to_gradescope(report), indent=2, ensure_ascii=False))
    else:
        from grader.report.text import render_text

        color = sys.stdout.isatty() and not os.environ.get("NO_COLOR")
        click.echo(render_text(report, color=color), nl=False)
        if html is not None:
            click.echo(f"HTML report: {html}")
    if report.status == "internal_error":  # the grader failed, not the submission (SPEC §3)
        ctx.exit(int(ExitStatus.USAGE))
    ctx.exit(int(ExitStatus.PASSED if report.passed else ExitStatus.NOT_PASSED))


@main.command()
@click.argument("path", type=click.Path(path_type=Path))
@click.option("--exercise", type=EXERCISE, required=True, help="Exercise id.")
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    required=True,
    help="Output folder; a rerun into it grades only what is missing or changed.",
)
@click.option("--jobs", type=click.IntRange(1, 256), help="Worker processes (default: the cores).")
@click.option(
    "--worksheet",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Moodle's exported grading worksheet (CSV) to fill in.",
)
@click.option(
    "--overwrite",
    is_flag=True,
    help="Replace grades and comments already entered in the worksheet (default: keep them).",
)
@click.option(
    "--max-grade",
    type=click.FloatRange(min=0, min_open=True, max=10000),
    help="The Moodle assignment's maximum grade: grades.csv is out of it (default: 100, "
    "the rubric's total; Moodle skips grades above the maximum).",
)
@click.option(
    "--column",
    "columns",
    multiple=True,
    metavar="ROLE=NAME",
    help="A worksheet column by its header, where Moodle's order does not find it "
    "(roles: identifier, grade, maxgrade, lastmodified, feedback); repeatable.",
)
@_grading_options(what="one submission counts as too slow")
@click.option(
    "--progress/--no-progress",
    default=None,
    help="Progress bar (default: on a terminal) or plain lines.",
)
def batch(
    path: Path,
    exercise: str,
    out: Path,
    jobs: int | None,
    worksheet: Path | None,
    overwrite: bool,
    max_grade: float | None,
    columns: tuple[str, ...],
    timeout: float | None,
    size: int,
    rubric: Path | None,
    extra_poses: Path | None,
    progress: bool | None,
) -> None:
    """Grade every submission in PATH: a Moodle "download all submissions" zip or a folder."""
    from grader.batch import run_batch

    result = run_batch(
        path=path,
        out=out,
        settings=Settings(
            exercise=exercise, size=size, rubric=rubric, timeout=timeout, extra_poses=extra_poses
        ),
        jobs=jobs,
        worksheet=worksheet,
        overwrite=overwrite,
        max_grade=max_grade,
        columns=_columns(columns),
        progress=progress,
    )
    if result.regrade_reason:
        click.echo(result.regrade_reason)
    click.echo(
        f"{result.total} submissions ({result.layout or 'folder'}): {result.graded} graded, "
        f"{result.cached} already current, {result.ungradable} without a gradable shader; "
        f"{result.seconds:.1f} s"
    )
    for w in (*result.warnings, *result.worksheet_warnings):
        click.echo(f"warning: {w}", err=True)
    if result.needs_person:
        click.echo(
            f"needs a person ({len(result.needs_person)}: no shader to grade, grade left empty):",
            err=True,
        )
        for who in result.needs_person:
            click.echo(f"  {who}", err=True)
    for _, p in sorted(result.paths.items()):
        click.echo(f"wrote {p}")


def _columns(given: tuple[str, ...]) -> dict[str, str]:
    from grader.report.moodle.worksheet import ROLES

    out: dict[str, str] = {}
    for item in given:
        role, sep, name = item.partition("=")
        if not sep or not name.strip() or role.strip() not in ROLES:
            raise click.BadParameter(
                f"{item!r} is not ROLE=NAME with ROLE one of {', '.join(ROLES)}",
                param_hint="--column",
            )
        out[role.strip()] = name.strip()
    return out


_CAL = api.defaults(api.calibrate)


@main.command()
@click.option("--exercise", type=EXERCISE, multiple=True, help="Exercise(s); default: both.")
@click.option(
    "--sizes",
    default=",".join(map(str, _CAL["sizes"])),
    show_default=True,
    help="Render sizes to try, comma-separated.",
)
@click.option(
    "--pose-sets",
    default=",".join(_CAL["pose_sets"]),
    show_default=True,
    help="Pose sets to try: all (every canonical pose) and/or half.",
)
@click.option(
    "--corpus",
    type=click.Path(path_type=Path, file_okay=False),
    multiple=True,
    help="Corpus folder(s) holding <exercise>/ subfolders (default: tests/corpus).",
)
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    default=_CAL["out"],
    show_default=True,
    help="Where calibration.md/.csv/.png go.",
)
def calibrate(
    exercise: tuple[str, ...],
    sizes: str,
    pose_sets: str,
    corpus: tuple[Path, ...],
    out: Path,
) -> None:
    """Error against run time: grade the corpus at each render size and pose set."""
    try:
        size_list = tuple(int(x) for x in sizes.split(",") if x.strip())
    except ValueError:
        raise UsageError(f"--sizes must be whole numbers separated by commas: {sizes!r}") from None
    command = "shader-grader calibrate" + "".join(f" --exercise {e}" for e in exercise)
    command += f" --sizes {sizes} --pose-sets {pose_sets} --out {out}"

    def progress(st: Any) -> None:
        click.echo(
            f"{st.exercise} size {st.size} poses {st.pose_set}: {st.errors} wrong verdicts, "
            f"smallest margin {st.smallest_margin[1]:.2f} ({st.smallest_margin[0]}), "
            f"{st.per_submission * 1e3:.0f} ms per submission"
        )

    files = api.calibrate(
        exercises=exercise or _CAL["exercises"],
        sizes=size_list,
        pose_sets=tuple(p for p in pose_sets.split(",") if p),
        corpus=corpus,
        out=out,
        command=command,
        progress=progress,
    )
    for f in files:
        click.echo(f"wrote {f}")


_BENCH = api.defaults(api.bench)


@main.command()
@click.option("--exercise", type=EXERCISE, multiple=True, help="Exercise(s); default: both.")
@click.option(
    "--n",
    type=click.IntRange(1, 10000),
    default=_BENCH["n"],
    show_default=True,
    help="Submissions in the batch part.",
)
@click.option(
    "--repeat",
    type=click.IntRange(1, 1000),
    default=_BENCH["repeat"],
    show_default=True,
    help="Repetitions of the one-submission timings (the median is printed).",
)
@click.option("--jobs", type=click.IntRange(1, 256), help="Batch workers (default: the cores).")
def bench(exercise: tuple[str, ...], n: int, repeat: int, jobs: int | None) -> None:
    """Print per-stage timings, batch throughput, peak memory and the render-time ratio."""
    from grader.bench import format_result

    results = api.bench(exercises=exercise or _BENCH["exercises"], n=n, repeat=repeat, jobs=jobs)
    for r in results:
        click.echo(format_result(r))


def run(argv: list[str] | None = None) -> int:
    """Run the CLI in-process and return its exit status (for tests)."""
    try:
        main.main(args=argv, prog_name="shader-grader", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return int(exc.exit_code)
    except click.ClickException as exc:
        exc.show()
        return int(ExitStatus.USAGE)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
