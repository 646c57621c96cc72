"""The student kit: a grader a course can hand to students, with no solution inside.

``build`` copies the package without the references' and known mistakes' sources, puts the
stored evidence in their place (grader.evidence), and adds what a student needs to install it
(pyproject.toml, a README, a Dockerfile): a folder, or a zip that ``pip install kit.zip``
installs as it is. Before anything is written, every text file of the kit is scanned for the
solutions (``leaks``): a kit that would give one away is not built.
"""

from __future__ import annotations

import re
import shutil
import tempfile
import zipfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from grader import __version__, evidence, paths
from grader.errors import GraderError, UsageError
from grader.shaders import strip_comments

#: Runs of this many tokens are compared: about one line of shader code.
WINDOW = 20
#: A kit file holding this share of a solution's runs (those no public file, the templates and
#: the scenes' own shaders, also holds) holds the solution. A renamed or reformatted copy holds
#: all of them; a hint that spells out one formula (the Blinn-Phong term in checks/specular.py)
#: about 1 %: the most any file of the package shares with any solution is 1.7 %.
LEAK_SHARE = 0.1
#: Kit files scanned as text (the evidence is compressed binary and holds no source).
TEXT_SUFFIXES = frozenset(
    {".py", ".frag", ".vert", ".fx", ".hlsl", ".glsl", ".yaml", ".json", ".md", ".j2", ".css",
     ".txt", ".toml", ""}
)  # fmt: skip
_TOKEN = re.compile(r"[A-Za-z_]\w*|\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+|[^\w\s]")


@dataclass(frozen=True)
class KitResult:
    path: Path
    bytes: int
    files: int
    manifest: evidence.Manifest


def normalised_tokens(text: str) -> list[str]:
    """Comments and layout dropped, every identifier one token: a renamed copy is a copy. A
    source held in a string literal (JSON, a repr) has its newlines escaped; they are made
    real first, or its first ``//`` comment would hide the rest of it."""
    text = text.replace("\\r\\n", "\n").replace("\\n", "\n").replace("\\t", " ")
    return [
        "ID" if t[0].isalpha() or t[0] == "_" else t for t in _TOKEN.findall(strip_comments(text))
    ]


def _windows(tokens: list[str]) -> set[tuple[str, ...]]:
    return {tuple(tokens[i : i + WINDOW]) for i in range(len(tokens) - WINDOW + 1)}


def solution_sources() -> dict[str, str]:
    """Every source a kit must not contain: the references (GLSL and HLSL), the known mistakes
    and their pairs, and in a checkout the corpus's passing shaders."""
    found = {str(f): f.read_text(encoding="utf-8") for f in sorted(paths.REFERENCES.glob("*"))}
    for f in sorted(paths.SCENES.glob("*/mistakes/**/*.frag")):
        found[str(f)] = f.read_text(encoding="utf-8")
    corpus = paths.CHECKOUT / "tests" / "corpus"
    if corpus.is_dir():
        from grader.corpus import load_corpus

        for ex in paths.EXERCISES:
            for case in load_corpus(corpus / ex, ex):
                if case.expect_pass:
                    found[str(case.file)] = case.file.read_text(encoding="utf-8", errors="replace")
    return found


def public_sources(root: Path) -> list[str]:
    """What a kit may share with the solutions: the templates, the scenes' own shaders, and the
    known mistakes' titles and hints (a diagnosis shows them to the student; the kit carries
    them), read from the library's headers, not from the kit."""
    from grader.mistakes import load_mistakes

    files = [*(root / "student_templates").glob("*")]
    files += [f for f in (root / "scenes").glob("*/*") if f.suffix in (".frag", ".vert")]
    texts = [f.read_text(encoding="utf-8") for f in sorted(files) if f.is_file()]
    for ex in paths.EXERCISES:
        for m in load_mistakes(ex):
            texts += [m.title, m.hint, m.title_hlsl, m.hint_hlsl]
    return texts


def leaks(
    kit_files: Iterable[Path], solutions: dict[str, str], public: list[str]
) -> list[tuple[Path, str, float]]:
    """(kit file, solution, share) for every kit file that holds LEAK_SHARE or more of a
    solution's runs of WINDOW normalised tokens (of those that no public file holds)."""
    allowed: set[tuple[str, ...]] = set()
    for text in public:
        allowed |= _windows(normalised_tokens(text))
    secret = {name: _windows(normalised_tokens(text)) - allowed for name, text in solutions.items()}
    found = []
    for f in kit_files:
        if f.suffix not in TEXT_SUFFIXES:
            continue
        try:
            text = f.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            continue
        mine = _windows(normalised_tokens(text))
        for name, win in secret.items():
            share = len(mine & win) / len(win) if win else 0.0
            if share >= LEAK_SHARE:
                found.append((f, name, share))
    return found


def _ignore(folder: str, names: list[str]) -> set[str]:
    """What of the package stays out of a kit: the solutions and what Python makes."""
    here = Path(folder)
    out = {n for n in names if n == "__pycache__" or n.endswith(".pyc")}
    if here.name == "data":
        out |= {"reference_shaders", evidence.FOLDER}
    if here.name == "explore":  # its shaders are the reference with PCF added, or its lookup
        out |= {n for n in names if n.endswith(".frag")}
    if here.parent.name == "scenes":
        out |= {"mistakes"}
    return out


def _requirements() -> list[str]:
    """The installed grader's own dependencies (not its extras), for the kit's pyproject."""
    try:
        reqs = metadata.requires("shader-grader") or []
    except metadata.PackageNotFoundError:
        raise GraderError("shader-grader is not installed; install it first (make setup)") from None
    return [r for r in reqs if "extra ==" not in r]


PYPROJECT = """\
[build-system]
requires = ["setuptools>=77"]
build-backend = "setuptools.build_meta"

[project]
name = "shader-grader"
version = "{version}"
description = "Student kit of shader-grader: checks Lab 1 shaders against stored evidence."
readme = "README.md"
requires-python = ">=3.10"
license = "MIT"
dependencies = [{dependencies}]

[project.scripts]
shader-grader = "grader.launch:main"

[tool.setuptools.packages.find]
include = ["grader*"]

[tool.setuptools.package-data]
"grader.report" = ["templates/*"]
"grader" = ["data/**/*"]
"""

DOCKERFILE = """\
# The student kit in a container, for Windows and macOS (Docker Desktop):
#   docker build -t shader-grader-kit .
#   docker run --rm -v "$PWD:/work" shader-grader-kit check /work/normal_mapping.frag
FROM python:3.11-slim-bookworm
RUN apt-get update \\
 && apt-get install -y --no-install-recommends \\
      libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri glslang-tools spirv-tools spirv-cross \\
 && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/shader-grader-kit
COPY . .
RUN pip install --no-cache-dir . && shader-grader --version
ENV MESA_SHADER_CACHE_DIR=/tmp/mesa-cache
WORKDIR /work
ENTRYPOINT ["shader-grader"]
"""

README = """\
# shader-grader: the student kit

Checks your Lab 1 shaders (normal mapping, shadow mapping) before you hand them in. It holds
no solution: your renders are compared with stored renders of the references, made by
{renderer} on {made}.

## Linux (or WSL2 on Windows)

    sudo apt-get install {packages}
    pip install {archive}
    shader-grader template normal-mapping      # the shader to start from
    shader-grader check normal_mapping.frag --html report.html

On Windows, WSL2 (`wsl --install`, then Ubuntu) gives you this Linux; run the commands there.

## Windows or macOS with Docker

    docker build -t shader-grader-kit .
    docker run --rm -v "$PWD:/work" shader-grader-kit check /work/normal_mapping.frag

## What the report tells you

The same checks, hints and diagnoses as your TA's grading, with one line more: "Student kit:
compared with stored evidence". Your TA grades with live renders, possibly with more camera
poses than these; a shader that passes here for the right reasons passes there.

The evidence was made by {renderer}. Mesa's llvmpipe (what `apt-get install` above and the
Docker image give you) reproduces it; another driver (a GPU's) renders slightly differently,
and a check close to its threshold may then go the other way: the report says when your
renderer is not the evidence's, and the Docker image gives you the exact one.
"""


def build(
    *, out: Path, progress: Callable[[str], None] | None = None, preset: int = 3
) -> KitResult:
    """Build the kit into the folder ``out``, or into a zip when ``out`` ends in .zip."""
    from grader.engine import Grader
    from grader.settings import Settings

    if evidence.open_store(paths.EXERCISES[0]) is not None:
        raise UsageError("this grader is itself a student kit; build a kit from a full install")
    as_zip = out.suffix.lower() == ".zip"
    if out.exists() and (as_zip or any(out.iterdir())):
        raise UsageError(f"{out} exists; give a new path (a folder or a .zip)")
    say = progress or (lambda _: None)
    package = Path(__file__).resolve().parent
    with tempfile.TemporaryDirectory(prefix="shader-grader-kit-") as tmp:
        stage = Path(tmp) / f"shader-grader-kit-{__version__}"
        shutil.copytree(package, stage / "grader", ignore=_ignore)
        graders = [Grader(Settings(exercise=ex)) for ex in paths.EXERCISES]
        try:
            manifest = evidence.write(
                stage / "grader" / "data" / evidence.FOLDER, graders, preset=preset, progress=say
            )
        finally:
            for g in graders:
                g.close()
        deps = ", ".join(f'"{r}"' for r in _requirements())
        (stage / "pyproject.toml").write_text(
            PYPROJECT.format(version=__version__, dependencies=deps), encoding="utf-8"
        )
        (stage / "Dockerfile").write_text(DOCKERFILE, encoding="utf-8")
        (stage / "README.md").write_text(
            README.format(
                renderer=manifest.renderer.get("renderer", "?"),
                made=manifest.made[:10],
                packages="libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri glslang-tools "
                "spirv-tools spirv-cross",
                archive=out.name if as_zip else f"./{out.name}",
            ),
            encoding="utf-8",
        )
        files = sorted(f for f in stage.rglob("*") if f.is_file())
        say(f"scanning {len(files)} files for the solutions' code")
        found = leaks(files, solution_sources(), public_sources(stage / "grader" / "data"))
        if found:
            shown = "; ".join(
                f"{f.relative_to(stage)} holds {share:.0%} of {Path(s).name}"
                for f, s, share in found[:3]
            )
            raise GraderError(f"the kit would contain a solution ({len(found)}): {shown}")
        if as_zip:
            out.parent.mkdir(parents=True, exist_ok=True)
            with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
                for f in files:
                    z.write(f, f.relative_to(stage.parent).as_posix())
            size = out.stat().st_size
        else:
            shutil.copytree(stage, out, dirs_exist_ok=True)
            size = sum(f.stat().st_size for f in files)
    return KitResult(out, size, len(files), manifest)
