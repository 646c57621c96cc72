"""The renderer (issue 2): references finite and distinct from the templates, deterministic,
golden images, scenes validated as data, each scene building only what it needs."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from grader import images
from grader.errors import ConfigError
from grader.render import Renderer
from grader.scene import load_scene

ROOT = Path(__file__).resolve().parent.parent
REFS = {
    "normal-mapping": ["normal_mapping_blinn.frag", "normal_mapping_phong.frag"],
    "shadow-mapping": ["shadow_mapping.frag"],
}
TEMPLATES = {"normal-mapping": "normal_mapping.frag", "shadow-mapping": "shadow_mapping.frag"}
SIZE = 128
NO_SPEC = {"kSpecular": 0.0}
SPEC_ONLY = {"kAmbient": 0.0, "kDiffuse": 0.0}


@pytest.fixture(scope="module")
def renderers(gl_ctx: Any) -> Any:
    made = {ex: Renderer(gl_ctx, load_scene(ex), size=SIZE) for ex in REFS}
    yield made
    for r in made.values():
        r.release()


def program(r: Renderer, rel: str) -> Any:
    return r.program((ROOT / rel).read_text())


@pytest.mark.parametrize("exercise,name", [(ex, n) for ex, ns in REFS.items() for n in ns])
def test_references_render_finite_on_every_pose(renderers: Any, exercise: str, name: str) -> None:
    r = renderers[exercise]
    prog = program(r, f"grader/data/reference_shaders/{name}")
    for pose in r.scene.poses:
        img = r.render(prog, pose)
        bad = int((~np.isfinite(img)).sum())
        covered = float((img[..., 3] > 0).mean())
        assert bad == 0, f"{name} at {pose.name}: {bad} non-finite values"
        assert covered > 0.15, f"{name} at {pose.name}: only {covered:.1%} of the image is drawn"
        assert float(img[..., :3].max()) > 0.2, f"{name} at {pose.name}: the image is almost black"
    r.release_program(prog)


def test_normal_map_adds_bump_detail_and_a_moving_highlight(renderers: Any) -> None:
    r = renderers["normal-mapping"]
    ref = program(r, "grader/data/reference_shaders/normal_mapping_blinn.frag")
    tpl = program(r, "grader/data/student_templates/normal_mapping.frag")
    centroids = {}
    bumps: list[float] = []
    for pose in r.scene.select("canonical"):
        cube = r.render(ref, pose)[..., 3] > 0
        diff = np.abs(
            r.render(ref, pose, overrides=NO_SPEC) - r.render(tpl, pose, overrides=NO_SPEC)
        )
        bump = float(diff[cube][:, :3].mean())
        bumps.append(bump)
        assert bump > 0.004, f"{pose.name}: diffuse differs from the template by only {bump:.4f}"
        spec = r.render(ref, pose, overrides=SPEC_ONLY)[..., 0]
        lit = float((spec[cube] > 0.1).mean())
        assert spec.max() > 0.3 and lit > 0.01, (
            f"{pose.name}: highlight too weak (max {spec.max():.3f}, {lit:.2%} of the cube > 0.1)"
        )
        none = float(np.abs(r.render(tpl, pose, overrides=SPEC_ONLY)[..., :3]).max())
        assert none == 0.0, f"{pose.name}: the template has a specular term ({none})"
        world = r.render(r.analysis_program(), pose)[..., :3]
        w = np.where(cube, spec, 0.0)[..., None]
        centroids[pose.name] = (pose.light, (w * world).sum(axis=(0, 1)) / w.sum())
    assert np.mean(bumps) > 0.012, (
        f"the normal map changes diffuse by {np.mean(bumps):.4f} on average"
    )
    # On the surface (world space), not on the screen: the lab's footnote defect is a highlight
    # that stays in one place on the cube while the camera moves.
    by_light: dict[tuple[float, ...], list[np.ndarray]] = {}
    for light, c in centroids.values():
        by_light.setdefault(light, []).append(c)
    moving = {light: cs for light, cs in by_light.items() if len(cs) > 1}
    assert len(moving) >= 3, f"only {len(moving)} lights are seen from two cameras or more"
    for light, cs in moving.items():  # a light with one camera shows relief, not motion
        spread = max(float(np.linalg.norm(a - b)) for a in cs for b in cs)
        assert spread > 0.3, f"light {light}: the highlight moves only {spread:.2f} world units"
    r.release_program(ref)
    r.release_program(tpl)


def test_shadows_are_ambient_only_and_visible(renderers: Any) -> None:
    r = renderers["shadow-mapping"]
    ref = program(r, "grader/data/reference_shaders/shadow_mapping.frag")
    tpl = program(r, "grader/data/student_templates/shadow_mapping.frag")
    for pose in r.scene.select("canonical"):
        a, b = r.render(ref, pose), r.render(tpl, pose)
        ambient = r.render(tpl, pose, overrides={"kDiffuse": 0.0})
        shadow = np.abs(a - b)[..., :3].max(axis=-1) > 0.02
        share = float(shadow.mean())
        assert 0.01 < share < 0.3, f"{pose.name}: shadow covers {share:.2%} of the image"
        err = float(np.abs(a - ambient)[shadow][:, :3].max())
        assert err < 1e-6, f"{pose.name}: shadowed pixels differ from ambient by {err}"
    r.release_program(ref)
    r.release_program(tpl)


@pytest.mark.parametrize("exercise", list(REFS))
def test_same_bytes_twice_in_one_process(renderers: Any, exercise: str) -> None:
    r = renderers[exercise]
    prog = program(r, f"grader/data/reference_shaders/{REFS[exercise][0]}")
    for pose in r.scene.poses:
        a, b = r.render(prog, pose), r.render(prog, pose)
        assert a.tobytes() == b.tobytes(), f"{pose.name}: {int((a != b).sum())} values differ"
    r.release_program(prog)


def test_same_bytes_across_processes(renderers: Any, tmp_path: Path) -> None:
    exercise = "shadow-mapping"
    src = ROOT / "grader" / "data" / "reference_shaders" / REFS[exercise][0]
    cmd = [
        sys.executable,
        "-m",
        "grader",
        "render",
        str(src),
        "--exercise",
        exercise,
        "--out",
        str(tmp_path),
        "--size",
        str(SIZE),
    ]
    subprocess.run(cmd, check=True, capture_output=True, timeout=120)
    r = renderers[exercise]
    prog = program(r, f"grader/data/reference_shaders/{REFS[exercise][0]}")
    for pose in r.scene.select("canonical"):
        here = images.to_png_bytes(r.render(prog, pose))
        there = (tmp_path / f"{src.stem}_{pose.name}.png").read_bytes()
        assert here == there, f"{pose.name}: the PNG of another process differs"
    r.release_program(prog)


GOLDEN = ROOT / "tests" / "golden"
GOLDEN_SIZE = 96
# Tolerance: llvmpipe is deterministic on one Mesa build; across builds rounding in texture
# filtering and transcendental functions may move a value by a few 8-bit steps.
MAX_STEP = 4
MAX_SHARE_OVER_ONE = 0.01


@pytest.mark.parametrize("exercise,name", [(ex, n) for ex, ns in REFS.items() for n in ns])
def test_golden_images(gl_ctx: Any, exercise: str, name: str, update_goldens: bool) -> None:
    from PIL import Image

    r = Renderer(gl_ctx, load_scene(exercise), size=GOLDEN_SIZE)
    try:
        prog = program(r, f"grader/data/reference_shaders/{name}")
        pose = r.scene.select("canonical")[0]
        img = images.to_png_bytes(r.render(prog, pose))
    finally:
        r.release()
    golden = GOLDEN / f"{Path(name).stem}_{pose.name}.png"
    if update_goldens or not golden.exists():
        golden.write_bytes(img)
        pytest.fail(f"wrote {golden.name}: review it and commit it") if not update_goldens else None
        return
    import io

    got = np.asarray(Image.open(io.BytesIO(img)), np.int16)
    want = np.asarray(Image.open(golden), np.int16)
    step = np.abs(got - want)
    over = float((step > 1).mean())
    assert step.max() <= MAX_STEP and over <= MAX_SHARE_OVER_ONE, (
        f"{golden.name}: max difference {step.max()} steps (allowed {MAX_STEP}), "
        f"{over:.2%} of values off by more than 1 (allowed {MAX_SHARE_OVER_ONE:.0%}); "
        "rerun with --update-goldens if the change is intended"
    )


def test_each_scene_builds_only_what_it_needs(renderers: Any) -> None:
    nm, sm = renderers["normal-mapping"], renderers["shadow-mapping"]
    assert "shadow_depth" not in nm.scene.passes and not hasattr(nm, "_depth_target")
    for obj in sm.objects:
        assert not {"tangent", "bitangent"} & set(obj["buffers"]), obj["name"]
        assert set(obj["textures"]) == {"diffuseMap"}, obj["name"]
    assert {"tangent", "bitangent"} <= set(nm.objects[0]["buffers"])


def edited_scene(tmp_path: Path, old: str, new: str, exercise: str = "shadow-mapping") -> Path:
    """A copy of a scene folder with one edit to its scene.yaml; returns the scenes root."""
    root = tmp_path / "scenes"
    shutil.copytree(ROOT / "grader" / "data" / "scenes" / exercise, root / exercise)
    f = root / exercise / "scene.yaml"
    text = f.read_text()
    assert old in text
    f.write_text(text.replace(old, new, 1))
    return root


@pytest.mark.parametrize(
    "old,new,where",
    [
        (
            "cone_outer: 34.0",
            "cone_outre: 34.0",
            "light.cone_outer: missing (is 'cone_outre' a typo?)",
        ),
        ("kAmbient: 0.2", "kAmbient: bright", "uniforms.kAmbient: expected a number"),
        ("eye: [0.0, 3.2, 7.0]", "eye: [0.0, 3.2]", "poses.cameras.front.eye: expected 3 numbers"),
        ("kind: logo", "kind: teapot", "objects[4].mesh.kind: expected one of"),
    ],
)
def test_scene_errors_name_file_and_key(tmp_path: Path, old: str, new: str, where: str) -> None:
    root = edited_scene(tmp_path, old, new)
    with pytest.raises(ConfigError) as info:
        load_scene("shadow-mapping", root=root)
    assert "scene.yaml" in str(info.value) and where in str(info.value), str(info.value)


@pytest.mark.parametrize("exercise", list(REFS))
def test_stress_poses_say_why_they_are_extreme(exercise: str) -> None:
    scene = load_scene(exercise)
    stress = scene.select("stress")
    assert len(stress) >= 4, f"{exercise}: only {len(stress)} stress poses"
    for pose in stress:
        assert len(pose.why) >= 60, f"{pose.name}: why is {len(pose.why)} characters: {pose.why!r}"


@pytest.mark.parametrize("exercise,name", [(ex, n) for ex, ns in REFS.items() for n in ns])
def test_references_are_artifact_free_on_stress_poses(exercise: str, name: str) -> None:
    """Graded as a submission, a reference shows no NaN anywhere and no acne on any pose."""
    from grader.engine import Grader
    from grader.settings import Settings

    g = Grader(Settings(exercise=exercise))
    try:
        source = (ROOT / "grader" / "data" / "reference_shaders" / name).read_bytes()
        report = g.grade(source=source, submission=name).report.to_json()
    finally:
        g.close()
    by_id = {c["id"]: c for c in report["checks"]}
    assert by_id["finite_output"]["value"] == 0.0, by_id["finite_output"]["message"]
    if exercise == "shadow-mapping":
        per_pose = by_id["no_acne"]["metrics"]["per_pose"]
        assert set(per_pose) >= {p.name for p in load_scene(exercise).select("stress")}
        assert max(per_pose.values()) == 0.0, f"darkened lit points per pose: {per_pose}"
    r = Renderer(g.ctx, load_scene(exercise), size=SIZE)
    try:
        prog = program(r, f"grader/data/reference_shaders/{name}")
        for pose in r.scene.select("stress"):
            img = r.render(prog, pose)[..., :3]
            assert float(img.min()) >= 0.0 and float(img.max()) <= 2.0, (
                f"{pose.name}: colours in [{img.min():.3f}, {img.max():.3f}]"
            )
    finally:
        r.release()
