"""Issue 10 items 3 and 10: every correct lookup of the lab's textures is graded alike.

The textures are uploaded from the mip level the canonical views need (about one texel per
pixel, render.base_level) and read bilinearly, so texture() and textureLod(.., 0) read the same
texels; an un-normalised decoded normal and texelFetch are correct readings of the handout
(scene.yaml ``readings``) that the references are rendered under as well.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from test_render import edited_scene

from grader import geometry
from grader.errors import ConfigError
from grader.references import reading_source
from grader.render import MAGNIFY_AT_MOST, Renderer
from grader.scene import load_scene
from grader.shaders import strip_comments

ROOT = Path(__file__).resolve().parent.parent
BLINN = ROOT / "grader" / "data" / "reference_shaders" / "normal_mapping_blinn.frag"

#: dFdx/dFdy of the texel coordinate, as GL computes the level: log2 of the larger one
LOD_PROBE = """#version 330 core
in vec2 uv;
uniform sampler2D normalMap;
out vec4 fragColor;
void main() {
    vec2 t = uv * vec2(textureSize(normalMap, 0));
    float rho = max(length(dFdx(t)), length(dFdy(t)));
    fragColor = vec4(log2(rho), 0.0, 0.0, 1.0);
}
"""


@pytest.fixture(scope="module", params=[64, 96, 192])
def renderer(request: Any, gl_ctx: Any) -> Any:
    r = Renderer(gl_ctx, load_scene("normal-mapping"), size=request.param)
    yield r
    r.release()


def test_the_nearest_level_estimate_matches_gl(renderer: Renderer) -> None:
    """The level the views need is computed on our side; GL's own derivatives agree."""
    prog = renderer.program(LOD_PROBE)
    scene = renderer.scene
    proj = geometry.perspective(scene.camera.fov, 1.0, scene.camera.near, scene.camera.far)
    mesh = geometry.cube(2.0)
    width = renderer.texture_sizes["cube.normalMap"]
    try:
        for pose in scene.select("canonical"):
            img = renderer.render(prog, pose)
            measured = float(img[..., 0][img[..., 3] > 0.5].min())
            ours = geometry.min_texture_lod(
                mesh,
                np.identity(4),
                proj @ geometry.look_at(pose.eye, pose.target),
                pose.eye,
                renderer.size,
            ) + np.log2(width)
            # GL evaluates at pixel centres (a little farther than the nearest vertex) and in
            # 2x2 quads: a small bias one way
            assert -0.05 <= measured - ours <= 0.25, (
                f"{pose.name}: GL's smallest level {measured:.2f}, ours {ours:.2f}"
            )
    finally:
        renderer.release_program(prog)


def test_textures_are_uploaded_at_about_one_texel_per_pixel(renderer: Renderer) -> None:
    prog = renderer.program(LOD_PROBE)
    try:
        nearest = min(
            float(img[..., 0][img[..., 3] > 0.5].min())
            for pose in renderer.scene.select("canonical")
            for img in [renderer.render(prog, pose)]
        )
    finally:
        renderer.release_program(prog)
    width = renderer.texture_sizes["cube.normalMap"]
    assert -MAGNIFY_AT_MOST - 0.05 <= nearest < 1.0 - MAGNIFY_AT_MOST + 0.3, (
        f"at {renderer.size} px the {width}-texel maps are seen at level {nearest:.2f} at the "
        "nearest canonical point (want about 0: one texel per pixel)"
    )
    assert renderer.texture_sizes["cube.diffuseMap"] == width


def test_texture_and_texturelod_zero_read_the_same_texels(renderer: Renderer) -> None:
    src = BLINN.read_text()
    lod0 = src.replace("texture(diffuseMap, uv)", "textureLod(diffuseMap, uv, 0.0)").replace(
        "texture(normalMap, uv)", "textureLod(normalMap, uv, 0.0)"
    )
    assert strip_comments(lod0).count("textureLod(") == 2
    a, b = renderer.program(src), renderer.program(lod0)
    try:
        for pose in renderer.scene.select("canonical"):
            diff = float(np.abs(renderer.render(a, pose) - renderer.render(b, pose)).max())
            assert diff == 0.0, f"{pose.name}: texture() and textureLod(.., 0) differ by {diff}"
    finally:
        renderer.release_program(a)
        renderer.release_program(b)


def test_a_reading_swaps_the_marked_lines() -> None:
    out = reading_source(BLINN.read_text(), "raw-normal", file=BLINN)
    line = next(x for x in out.splitlines() if x.strip().startswith("vec3 n ="))
    assert line == "    vec3 n = tbn * (texture(normalMap, uv).rgb * 2.0 - 1.0);", line
    assert "// reading" not in out
    with pytest.raises(ConfigError, match=r"normal_mapping_blinn\.frag: no line is marked"):
        reading_source(BLINN.read_text(), "no-such-reading", file=BLINN)


@pytest.mark.parametrize(
    "old,new,where",
    [
        (
            "    filter: nearest\n",
            "    filter: nearest\n    edit: true\n",
            "readings.unfiltered.edit",
        ),
        ("    filter: nearest\n", "    filter: bicubic\n", "readings.unfiltered.filter"),
        ("    edit: true\n", "", "readings.raw-normal.edit"),
    ],
)
def test_bad_readings_name_file_and_key(tmp_path: Path, old: str, new: str, where: str) -> None:
    with pytest.raises(ConfigError) as info:
        load_scene("normal-mapping", root=edited_scene(tmp_path, old, new, "normal-mapping"))
    assert "scene.yaml" in str(info.value) and where in str(info.value), str(info.value)
