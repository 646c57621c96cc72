"""Every stress pose does what its `why` claims, measured from the grader's own G-buffer.

A stress pose that grazes nothing tests nothing: the review found `camera-grazing` looking at
the +x face head-on. Each claim below is a number with a bound, taken from what the camera sees.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from grader import gl
from grader.render import Renderer
from grader.scene import Pose, load_scene

SIZE = 96


def _cube_geometry(pose: Pose) -> dict[str, np.ndarray]:
    """Per visible cube pixel: the face normal, n.l and n.v (the cube is axis-aligned, size 2)."""
    scene = load_scene("normal-mapping")
    r = Renderer(gl.shared_context(), scene, size=SIZE)
    try:
        g = r.render(r.analysis_program(), pose)
    finally:
        r.release()
    cov = g[..., 3] > 0.5
    p = g[..., :3][cov].astype(np.float64)
    axis = np.argmax(np.abs(p), axis=-1)
    n = np.zeros_like(p)
    n[np.arange(len(p)), axis] = np.sign(p[np.arange(len(p)), axis])
    light = np.asarray(pose.light) - p
    view = np.asarray(pose.eye) - p
    nl = (n * light).sum(-1) / np.linalg.norm(light, axis=-1)
    nv = (n * view).sum(-1) / np.linalg.norm(view, axis=-1)
    return {"n": n, "nl": nl, "nv": nv}


def _pose(exercise: str, name: str) -> Pose:
    return load_scene(exercise).pose(name)


def _top(geo: dict[str, np.ndarray]) -> np.ndarray:
    return np.asarray(geo["n"][:, 1] > 0.5)


def test_every_stress_pose_has_a_claim_checked_here() -> None:
    names = {
        p.name
        for ex in ("normal-mapping", "shadow-mapping")
        for p in load_scene(ex).select("stress")
    }
    assert names == set(CLAIMS), (
        f"stress poses without a measured claim: {sorted(names - set(CLAIMS))}"
    )


def _light_grazing(geo: dict[str, np.ndarray], pose: Pose) -> str | None:
    top = _top(geo)
    if top.sum() < 20:
        return f"the top face shows {int(top.sum())} pixels"
    nl = float(np.median(np.abs(geo["nl"][top])))
    return None if nl < 0.05 else f"median |n.l| on the top face is {nl:.3f}, not grazing (< 0.05)"


def _camera_grazing(geo: dict[str, np.ndarray], pose: Pose) -> str | None:
    share = float((geo["nv"] < 0.15).mean())
    return None if share >= 0.05 else f"only {share:.1%} of the visible cube is seen at n.v < 0.15"


def _light_behind(geo: dict[str, np.ndarray], pose: Pose) -> str | None:
    lit = float((geo["nl"] > 0.0).mean())
    return None if lit == 0.0 else f"{lit:.1%} of the visible cube faces the light"


def _light_equals_view(geo: dict[str, np.ndarray], pose: Pose) -> str | None:
    gap = float(np.linalg.norm(np.asarray(pose.light) + np.asarray(pose.eye)))
    return None if gap < 1e-6 else f"light is not -eye (|light + eye| = {gap:.3g})"


def _shininess(value: float) -> Any:
    def check(geo: dict[str, np.ndarray], pose: Pose) -> str | None:
        got = pose.uniforms.get("shininess")
        return None if got == value else f"shininess is {got}, the claim says {value}"

    return check


def _shadow_gbuffer(pose: Pose) -> np.ndarray:
    scene = load_scene("shadow-mapping")
    r = Renderer(gl.shared_context(), scene, size=SIZE)
    try:
        return r.render(r.analysis_program(), pose)
    finally:
        r.release()


def _grazing_share(g: np.ndarray) -> float:
    cone = (g[..., 3] > 0.5) & (g[..., 1] > 0.5)
    nl = g[..., 2][cone]
    return float((nl < 0.2).mean()) if nl.size else 0.0


def _shadow_share(g: np.ndarray) -> float:
    """How much of what the spotlight lights is shadowed."""
    cone = (g[..., 3] > 0.5) & (g[..., 1] > 0.5)
    return float((cone & (g[..., 0] < -0.025)).sum() / max(int(cone.sum()), 1))


def _canonical_max(measure: Any, eye: tuple[float, ...] | None = None) -> float:
    """The largest value over the canonical poses (those seen from ``eye`` only, if given)."""
    return max(
        measure(_shadow_gbuffer(p))
        for p in load_scene("shadow-mapping").select("canonical")
        if eye is None or p.eye == eye
    )


def _floor_grazing(g: np.ndarray, pose: Pose) -> str | None:
    # the same camera under the canonical lights (the close-up of the letters' feet sees
    # their sides grazed by the high light: another view)
    share, usual = _grazing_share(g), _canonical_max(_grazing_share, pose.eye)
    if share >= 3 * usual:
        return None
    return (
        f"{share:.0%} of the lit cone has n.l < 0.2, the canonical poses from its camera up "
        f"to {usual:.0%}"
    )


def _half_outside(g: np.ndarray, pose: Pose) -> str | None:
    covered = g[..., 3] > 0.5
    spot = g[..., 1][covered]
    inside, outside = float((spot > 0.5).mean()), float((spot < 0.01).mean())
    if inside > 0.02 and outside > 0.02:
        return None
    return f"inside the cone {inside:.0%}, outside {outside:.0%} of the covered pixels"


def _shadow_claim(check: Any) -> Any:
    def run(_: Any, pose: Pose) -> str | None:
        return check(_shadow_gbuffer(pose), pose)  # type: ignore[no-any-return]

    return run


def _light_close(g: np.ndarray, pose: Pose) -> str | None:
    share, usual = _shadow_share(g), _canonical_max(_shadow_share)
    if share >= 3 * usual:
        return None
    return f"the shadow covers {share:.0%} of the lit cone, the canonical poses up to {usual:.0%}"


def _far_depths(g: np.ndarray, pose: Pose) -> str | None:
    dist = float(
        np.linalg.norm(np.asarray(pose.light) - np.asarray(pose.light_target or pose.light))
    )
    return None if dist > 15.0 else f"the light is {dist:.1f} units from its target, not far"


CLAIMS: dict[str, Any] = {
    "light-grazing": _light_grazing,
    "light-behind": _light_behind,
    "camera-grazing": _camera_grazing,
    "light-equals-view": _light_equals_view,
    "shininess-2": _shininess(2.0),
    "shininess-512": _shininess(512.0),
    "light-grazing-floor": _shadow_claim(_floor_grazing),
    "light-close": _shadow_claim(_light_close),
    "logo-half-outside-cone": _shadow_claim(_half_outside),
    "far-depths": _shadow_claim(_far_depths),
}


@pytest.mark.parametrize("name", sorted(CLAIMS))
def test_stress_pose_does_what_its_why_says(gl_ctx: Any, name: str) -> None:
    exercise = (
        "normal-mapping"
        if name in {p.name for p in load_scene("normal-mapping").select("stress")}
        else "shadow-mapping"
    )
    pose = _pose(exercise, name)
    geo = _cube_geometry(pose) if exercise == "normal-mapping" else None
    problem = CLAIMS[name](geo, pose)
    assert problem is None, f"{name}: {problem} (its why: {pose.why[:90]}...)"


#: The cube's faces a camera above the floor can see; a bug confined to one of them (a tangent
#: frame wrong only there, a highlight dropped there) must show in some canonical pose.
SEEN_FACES = {"-x": (0, -1), "+x": (0, 1), "+y": (1, 1), "+z": (2, 1)}


@pytest.mark.parametrize("face", list(SEEN_FACES))
def test_every_visible_face_is_shown_lit_and_with_a_highlight(gl_ctx: Any, face: str) -> None:
    """Issue 10 item 11: no canonical pose showed the top face lit or its highlight."""
    from pathlib import Path

    axis, sign = SEEN_FACES[face]
    scene = load_scene("normal-mapping")
    r = Renderer(gl_ctx, scene, size=SIZE)
    ref = (
        Path(__file__).resolve().parent.parent
        / "grader"
        / "data"
        / "reference_shaders"
        / "normal_mapping_blinn.frag"
    )
    prog = r.own_program(ref)
    lit, shine = {}, {}
    try:
        for pose in scene.select("canonical"):
            geo = _cube_geometry(pose)
            on = geo["n"][:, axis] * sign > 0.5
            lit[pose.name] = int((on & (geo["nl"] > 0.2)).sum())
            spec = r.render(prog, pose, overrides=scene.variants["specular"])[..., :3].max(-1)
            g = r.render(r.analysis_program(), pose)
            spec_px = spec[g[..., 3] > 0.5]
            shine[pose.name] = int((on & (spec_px > 0.1)).sum())
    finally:
        r.release_program(prog)
        r.release()
    assert max(lit.values()) >= 1200, f"{face}: lit pixels per canonical pose {lit}"
    assert max(shine.values()) >= 60, f"{face}: highlight pixels per canonical pose {shine}"


def test_some_shadow_falls_in_the_cone_s_fringe(gl_ctx: Any) -> None:
    """Issue 10 item 11: shadows dropped between the inner and the outer cone scored 100, since
    every canonical shadow lay inside the inner cone."""
    scene = load_scene("shadow-mapping")
    r = Renderer(gl_ctx, scene, size=SIZE)
    band = {}
    try:
        for pose in scene.select("canonical"):
            g = r.render(r.analysis_program(), pose)  # margin, spot factor, n.l, coverage
            shadow = (g[..., 3] > 0.5) & (g[..., 0] < -0.025) & (g[..., 2] > 0.15)
            band[pose.name] = int((shadow & (g[..., 1] > 0.5) & (g[..., 1] < 0.95)).sum())
    finally:
        r.release()
    # the fringe is a ring 8 degrees wide: at 96 px about a hundred shadowed pixels per pose
    assert sum(band.values()) >= 150, f"shadow pixels in the fringe per canonical pose: {band}"


def test_contact_shadows_are_seen_from_close_by(gl_ctx: Any) -> None:
    """Issue 10 item 11: a bias of 0.035 (outside the lab's band) lifted the shadows off the
    letters' feet, but at the grading size that strip was a few pixels wide in every pose."""
    scene = load_scene("shadow-mapping")
    r = Renderer(gl_ctx, scene, size=SIZE)
    strip = {}
    try:
        for pose in scene.select("canonical"):
            g = r.render(r.analysis_program(), pose)
            cone = (g[..., 3] > 0.5) & (g[..., 1] > 0.5) & (g[..., 2] > 0.15)
            m = g[..., 0]  # how far behind the occluder, in xMaxDepth units
            strip[pose.name] = int((cone & (m < -0.025) & (m > -0.035)).sum())
    finally:
        r.release()
    # a bias of 0.035 lights these: enough of them to move the IoU well past its threshold
    assert max(strip.values()) >= 50, f"contact-shadow pixels per canonical pose: {strip}"
