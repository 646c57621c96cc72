"""The student kit: no solution inside, small, installable, and graded like the live grader.

The whole corpus's kit-against-live verdicts are in tests/test_corpus.py (it has the live
reports already); here, what a student does with the kit installed.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path
from typing import Any

import pytest
from conftest import assert_valid_report
from venvs import fresh_venv, run

from grader import kit, paths

ROOT = Path(__file__).resolve().parent.parent
#: The issue's goal for the zip students download.
MAX_ZIP_MB = 25

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def installed(kit_zip: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return fresh_venv(tmp_path_factory.mktemp("kit-venv") / "env", kit_zip)


def test_the_kit_is_small(kit_zip: Path) -> None:
    mb = kit_zip.stat().st_size / 1e6
    assert mb <= MAX_ZIP_MB, f"kit.zip is {mb:.1f} MB, the goal is {MAX_ZIP_MB} MB"


def test_the_kit_has_no_solution_file(kit_folder: Path) -> None:
    files = [f.relative_to(kit_folder).as_posix() for f in kit_folder.rglob("*") if f.is_file()]
    bad = [f for f in files if "reference_shaders" in f or "/mistakes/" in f]
    assert not bad, f"{len(bad)} solution files in the kit: {bad[:3]}"
    assert "grader/data/evidence/manifest.json" in files
    assert "grader/data/student_templates/normal_mapping.frag" in files


def test_no_kit_file_holds_a_solutions_code(kit_folder: Path) -> None:
    files = [f for f in kit_folder.rglob("*") if f.is_file()]
    solutions = kit.solution_sources()
    assert len(solutions) > 40, f"only {len(solutions)} solution sources to look for"
    found = kit.leaks(files, solutions, kit.public_sources(paths.DATA))
    assert not found, [
        (str(f.relative_to(kit_folder)), Path(s).name, round(x, 2)) for f, s, x in found
    ]


def _renamed(text: str) -> str:
    """The same code with every identifier renamed and the spacing squeezed: still a copy."""
    return re.sub(r"\b([A-Za-z_]\w*)\b", r"my_\1", re.sub(r"[ \t]+", " ", text))


def test_the_scan_finds_planted_copies(kit_folder: Path, tmp_path: Path) -> None:
    planted = tmp_path / "kit"
    shutil.copytree(kit_folder / "grader" / "checks", planted)
    reference = (paths.REFERENCES / "shadow_mapping.frag").read_text()
    mistake = next(iter(sorted((paths.SCENES / "normal-mapping" / "mistakes").glob("*.frag"))))
    # a reference pasted into a module's string, renamed; a known mistake as a data file
    with (planted / "spotlight.py").open("a") as fh:
        fh.write(f"\nHIDDEN = {_renamed(reference)!r}\n")
    (planted / "extra.json").write_text(json.dumps({"x": mistake.read_text()}))
    found = kit.leaks(
        sorted(planted.rglob("*")), kit.solution_sources(), kit.public_sources(paths.DATA)
    )
    by_file = {(f.name, Path(s).name): share for f, s, share in found}
    assert by_file.get(("spotlight.py", "shadow_mapping.frag"), 0) > 0.9, by_file
    assert by_file.get(("extra.json", mistake.name), 0) > 0.9, by_file
    assert {f for f, _ in by_file} == {"spotlight.py", "extra.json"}, by_file


def _json(proc: Any) -> dict[str, Any]:
    assert proc.returncode in (0, 1), (proc.returncode, proc.stderr[-2000:])
    report: dict[str, Any] = json.loads(proc.stdout)
    assert_valid_report(report)
    return report


def _verdict(report: dict[str, Any]) -> tuple[Any, ...]:
    return (
        report["status"],
        report["passed"],
        sorted(c["id"] for c in report["checks"] if not c["passed"]),
        [d["id"] for d in report.get("diagnoses", [])],
    )


@pytest.mark.parametrize(
    "rel",
    [
        "grader/data/reference_shaders/normal_mapping_phong.frag",
        "examples/normal-mapping/no_tbn.frag",
        "tests/corpus/shadow-mapping/fail_huge_bias.frag",
        "grader/data/student_templates/shadow_mapping.fx",
    ],
)
def test_the_installed_kit_grades_as_live(installed: Path, tmp_path: Path, rel: str) -> None:
    shader = tmp_path / Path(rel).name
    shutil.copy(ROOT / rel, shader)
    mine = _json(
        run(installed / "shader-grader", "check", shader, "--format", "json", cwd=tmp_path)
    )
    live = _json(
        run(
            ROOT / ".venv" / "bin" / "shader-grader",
            "check",
            shader,
            "--format",
            "json",
            cwd=tmp_path,
        )
    )
    assert _verdict(mine) == _verdict(live), (_verdict(mine), _verdict(live))
    assert abs(mine["score"] - live["score"]) <= 1, (mine["score"], live["score"])
    ev = mine["evidence"]
    assert (
        ev["stored"] and ev["same_renderer"] and ev["renderer"] == live["renderer"]["renderer"]
    ), ev
    assert "evidence" not in live


def test_the_kit_says_so_and_draws_pictures(installed: Path, tmp_path: Path) -> None:
    shader = tmp_path / "no_tbn.frag"
    shutil.copy(ROOT / "examples" / "normal-mapping" / "no_tbn.frag", shader)
    proc = run(
        installed / "shader-grader", "check", shader, "--html", tmp_path / "r.html", cwd=tmp_path
    )
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert "Student kit: compared with stored evidence" in proc.stdout, proc.stdout[-800:]
    html = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert html.count("data:image/webp;base64,") >= 9, (
        "three poses of reference, student, difference"
    )
    assert "student kit" in html


def test_the_kit_refuses_what_its_evidence_was_not_made_for(
    installed: Path, tmp_path: Path
) -> None:
    shader = tmp_path / "no_tbn.frag"
    shutil.copy(ROOT / "examples" / "normal-mapping" / "no_tbn.frag", shader)
    proc = run(installed / "shader-grader", "check", shader, "--size", "128", cwd=tmp_path)
    assert proc.returncode == 2, (proc.returncode, proc.stdout[-500:])
    assert "96 px" in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr
    proc = run(
        installed / "shader-grader", "kit", "build", "--out", tmp_path / "k.zip", cwd=tmp_path
    )
    assert proc.returncode == 2 and "itself a student kit" in proc.stderr, proc.stderr


def test_the_kit_renders_and_writes_templates(installed: Path, tmp_path: Path) -> None:
    proc = run(installed / "shader-grader", "template", "shadow-mapping", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    proc = run(
        installed / "shader-grader", "render", tmp_path / "shadow_mapping.frag", "--out", tmp_path / "pics",
        "--size", "64", cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert len(list((tmp_path / "pics").glob("*.png"))) >= 10


def test_the_kits_dockerfile_installs_the_kit(kit_folder: Path) -> None:
    """No container engine here (nor on CI): the Dockerfile is linted instead. It installs the
    system packages `make setup` installs, the kit itself, and runs the CLI."""
    text = (kit_folder / "Dockerfile").read_text()
    makefile = (ROOT / "Makefile").read_text()
    wanted = set(re.search(r"APT_PACKAGES := (.*)", makefile).group(1).split())  # type: ignore[union-attr]
    apt = re.search(r"apt-get install -y --no-install-recommends \\\s*\n\s*(.*?)\\", text)
    assert apt and set(apt.group(1).split()) == wanted, (apt and apt.group(1), wanted)
    lines = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    assert lines[0].startswith("FROM python:3."), lines[0]
    assert "COPY . ." in lines and any(
        ln.startswith("RUN pip install --no-cache-dir .") for ln in lines
    )
    assert lines[-1] == 'ENTRYPOINT ["shader-grader"]', lines[-1]
    readme = (kit_folder / "README.md").read_text()
    assert "docker build -t shader-grader-kit ." in readme and "wsl" in readme.lower()


def _engine() -> bool:
    docker = shutil.which("docker")
    return bool(docker) and run(docker, "info", cwd=ROOT).returncode == 0  # type: ignore[arg-type]


@pytest.mark.skipif(
    not _engine(), reason="no container engine answers here (the Dockerfile is linted above)"
)
def test_the_kits_docker_image_builds_and_checks(kit_folder: Path, tmp_path: Path) -> None:
    tag = "shader-grader-kit-test"
    proc = run("docker", "build", "-q", "-t", tag, kit_folder, cwd=kit_folder)
    assert proc.returncode == 0, proc.stderr[-3000:]
    shutil.copy(ROOT / "examples" / "normal-mapping" / "no_tbn.frag", tmp_path / "no_tbn.frag")
    proc = run(
        "docker",
        "run",
        "--rm",
        "-v",
        f"{tmp_path}:/work",
        tag,
        "check",
        "/work/no_tbn.frag",
        cwd=tmp_path,
    )
    assert proc.returncode == 1 and "Student kit" in proc.stdout, (
        proc.returncode,
        proc.stdout[-1500:],
    )


def test_another_renderer_is_told_its_verdicts_are_advisory(kit_folder: Path) -> None:
    from grader import evidence

    root = kit_folder / "grader" / "data" / evidence.FOLDER
    store = evidence.Store(root, evidence.Manifest.read(root / evidence.MANIFEST), "shadow-mapping")
    same = store.describe(dict(store.manifest.renderer))
    other = store.describe({"renderer": "NVIDIA H100/PCIe/SSE2", "version": "4.6.0 NVIDIA 550"})
    assert same["same_renderer"] and "advisory" not in same["text"], same
    assert not other["same_renderer"] and "advisory" in other["text"], other
    assert "docker run" in other["text"] and "NVIDIA H100" in other["text"], other["text"]


def test_the_kit_explains_jagged_shadow_edges(installed: Path, tmp_path: Path) -> None:
    """The kit holds no PCF or texel shader, but the reference's picture, made with the evidence:
    `explore` writes it, and a shadow-mapping report ends with it."""
    proc = run(
        installed / "shader-grader",
        "explore",
        "shadow-edges",
        "--out",
        tmp_path / "e.png",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "e.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    shader = tmp_path / "s.frag"
    shutil.copy(ROOT / "grader" / "data" / "student_templates" / "shadow_mapping.frag", shader)
    proc = run(
        installed / "shader-grader",
        "explore",
        "shadow-edges",
        "--shader",
        shader,
        "--out",
        tmp_path / "x.png",
        cwd=tmp_path,
    )
    assert proc.returncode == 2 and "without --shader" in proc.stderr, proc.stderr
    run(installed / "shader-grader", "check", shader, "--html", tmp_path / "r.html", cwd=tmp_path)
    assert "Why shadow edges look jagged" in (tmp_path / "r.html").read_text(encoding="utf-8")
