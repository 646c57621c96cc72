"""Shared masks of the shadow-mapping checks (not a check itself).

From the grader's G-buffer (analysis.frag): m = stored - viewPosLight.z / xMaxDepth, the lab's
shadow-test margin. The reference (bias 0.01) shadows where m < -0.01; a bias anywhere in
0.005..0.02, or none, moves the verdict only for -0.025 <= m <= 0.002, so that band counts for
no check.

Shadowing is measured against the student's own light: their brightest render under flat
shadow maps that shadow nothing for some way of writing the test (``lit``, ``lit_occluded``,
``lit_far``: unshadowed) is what each point would get unshadowed, and their render with
kDiffuse = 0 (``ambient``) what it gets in shadow. A gamma curve, a literal light colour or a
halved light changes both the same way, so it never reads as a shadow or as acne. Where the
student's ambient render still holds their light (kDiffuse ignored), their render with the light
where it reaches no point (``unlit``: below the floor, aimed away) is their ambient; where
neither takes any of their light away (a light of the shader's own that ignores lightPos too,
brighter than the reference's ambient), the ambient share of the reference stands in for it,
pixel by pixel. A shader with no direct light at all has none: the spotlight check fails.

Under the flat ``probe`` map every lookup reads the same value, so what the student's test
shadows there is the depth it compares alone (compares_deeper): a depth larger than the map's
makes lit surfaces shadow themselves, which no lookup explains.

Shadows are judged where the student's own light can show them (SHOWS) and as deep as the
student's own shadows are (shadow_depth): a narrower cone of their own is the spotlight's
failure, a shadow that keeps part of the light is shadow_ambient_only's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grader import metrics
from grader.checks import Evidence
from grader.scene import FLAT_MAPS, Pose

SHADOWED_BELOW = -0.025
LIT_ABOVE = 0.002
SPOT_MIN = 0.5
NDOTL_MIN = 0.15
#: Points inside the cone that face away from the light by more than this n.l get the ambient
#: term alone (the clamped diffuse term is 0 there): the spotlight check looks at them, no
#: other mask holds them.
AWAY_NL = 0.05
DIFFUSE_MIN = 0.05
#: Share of their own shadows' depth a pixel lost to count as shadowed (for the lab's shadow,
#: which takes all the direct light away: 45 % of it). Just below a half, so that a shadow with
#: a soft edge is as wide as its hard twin; well above PCF's and acne's faint darkening.
STUDENT_SHADOW = 0.45
#: The depth of the student's own shadows: the median loss of their darkened pixels (those that
#: lost more than FAINT of their direct light), from at least DEPTH_MIN_PX of them. A shadow that
#: keeps 70 % of the light is a shadow in the right place or not; how dark it is, is
#: shadow_ambient_only's business. Less than FAINT is no shadow anyone sees.
FAINT = 0.2
DEPTH_MIN_PX = 50
#: Where the student's own direct light is below this share of the reference's (a narrower cone
#: of their own, no light at all), it cannot show a shadow: the shadow checks look elsewhere,
#: and where it shows none of the reference's shadows, the spotlight check has the cause.
SHOWS = 0.25
#: A render of the student's takes their light away (is their ambient term) when it does at
#: this share of the cone's points at least (the rest may be out of their own light's reach).
TAKES_LIGHT = 0.05
EDGE_PX = 2  # soft shadow edges (PCF) may reach this far into lit surfaces
#: The student's renders under the flat maps that light every point for some way of writing
#: the test: the right way (empty), the wrong way round (occluded), other units (far).
UNSHADOWED = ("lit", "lit_occluded", "lit_far")
#: Under the flat "probe" map (scene.FLAT_MAPS) the lab's test lights the points more than
#: PROBE_LIT in front of it for every accepted bias (and none), and shadows those more than
#: PROBE_SHADOWED behind it. A test that shadows at least DEEPER of the first and lights at most
#: DEEPER_LIGHTS of the second compares a depth larger than the map's (the distance to the
#: light, clip-space z, a bias of the wrong sign): lit surfaces shadow themselves, whatever
#: the lookup (every lookup reads the same value there). A reversed test lights the second.
PROBE_LIT = 0.002
PROBE_SHADOWED = 0.025
DEEPER = 0.03
DEEPER_LIGHTS = 0.2
PROBE_MIN_PX = 50


@dataclass(frozen=True)
class Masks:
    cone: np.ndarray  # covered, well inside the cone, facing the light: shadows are visible
    # the reference's shadow masks below hold only points where the student's own light
    # shows a shadow (SHOWS)
    ref_shadow: np.ndarray  # cone & shadowed for every accepted bias
    ref_lit: np.ndarray  # cone & lit for every accepted bias (and none)
    lit_inner: np.ndarray  # ref_lit more than EDGE_PX pixels from any shadow (soft edges, PCF)
    shadow_inner: np.ndarray  # ref_shadow more than EDGE_PX pixels from any lit point
    outside: np.ndarray  # covered & outside the cone: ambient only
    away: np.ndarray  # covered, inside the cone, facing away from the light: ambient only
    direct: np.ndarray  # luminance of the direct light (unshadowed minus ambient), reference
    student_shadow: np.ndarray  # cone & the student's darkening > threshold
    threshold: float  # STUDENT_SHADOW of the depth of the student's own shadows
    depth: float  # the depth of the student's own shadows (shadow_depth)
    light: OwnLight  # the student's own light at this pose


def unshadowed(ev: Evidence, pose: Pose) -> np.ndarray:
    """The student's light with nothing shadowed, whichever way round their depth test is and
    in whatever units it compares: per pixel the brightest of their renders under an empty, an
    occluded and a far shadow map (every channel holds the value, so a test that reads another
    channel than x sees it too). Made once per submission: masks and spotlight both need it.

    A shader whose renders hold no direct light under all three has none of its own (a cone or
    a diffuse term that is 0 everywhere): that is measured as it is, never replaced by the
    reference's light, which would score the reference against itself.
    """
    key = ("unshadowed", pose.name)
    if key not in ev.cache:
        renders = [metrics.finite(ev.student.at(v, pose)) for v in UNSHADOWED]
        lum = np.stack([metrics.luminance(r) for r in renders])
        pick = np.argmax(lum, axis=0)
        ev.cache[key] = np.take_along_axis(np.stack(renders), pick[None, ..., None], axis=0)[0]
    return np.asarray(ev.cache[key])


def _reference_masks(ev: Evidence, pose: Pose) -> dict[str, np.ndarray]:
    g = metrics.finite(ev.gbuffer[pose.name])
    ref = next(iter(ev.refs.values()))
    unshadowed = metrics.luminance(ref.at("lit", pose))  # the reference's test is the right way
    direct = unshadowed - metrics.luminance(ref.at("ambient", pose))
    covered = g[..., 3] > 0.5
    cone = covered & (g[..., 1] > SPOT_MIN) & (g[..., 2] > NDOTL_MIN) & (direct > DIFFUSE_MIN)
    ref_lit = cone & (g[..., 0] > LIT_ABOVE)
    not_lit = covered & (g[..., 0] <= LIT_ABOVE)
    return {
        "cone": cone,
        "ref_shadow": cone & (g[..., 0] < SHADOWED_BELOW),
        "ref_lit": ref_lit,
        "lit_inner": ref_lit & ~metrics.dilate(not_lit, EDGE_PX),
        "shadow_inner": cone
        & (g[..., 0] < SHADOWED_BELOW)
        & ~metrics.dilate(covered & ~not_lit, EDGE_PX),
        "outside": covered & (g[..., 1] < 0.01),
        "away": covered & (g[..., 1] > SPOT_MIN) & (g[..., 2] < -AWAY_NL),
        "direct": direct,
        # the share of a point's light that is direct, in the reference
        "direct_share": np.clip(direct / np.maximum(unshadowed, 1e-3), 0.0, 1.0),
    }


def masks(ev: Evidence, pose: Pose) -> Masks:
    key = ("masks", pose.name)
    if key not in ev.cache:
        f = ev.once(("sm_masks", pose.name), lambda: _reference_masks(ev, pose))
        light = own_light(ev, pose)
        shows = light.shows
        depth = shadow_depth(ev)
        threshold = STUDENT_SHADOW * depth
        ev.cache[key] = Masks(
            cone=f["cone"],
            ref_shadow=f["ref_shadow"] & shows,
            ref_lit=f["ref_lit"] & shows,
            lit_inner=f["lit_inner"] & shows,
            shadow_inner=f["shadow_inner"] & shows,
            outside=f["outside"],
            away=f["away"],
            direct=f["direct"],
            student_shadow=f["cone"] & (light.darkening > threshold),
            threshold=threshold,
            depth=depth,
            light=light,
        )
    m: Masks = ev.cache[key]
    return m


def compares_deeper(ev: Evidence) -> bool:
    """Whether the student's test compares a depth larger than the one the map stores (see
    DEEPER), from their render under the flat probe map; False without the reference's depth
    analysis (an older kit) or the probe render."""
    key = ("compares_deeper",)
    if key not in ev.cache:
        ev.cache[key] = _compares_deeper(ev)
    return bool(ev.cache[key])


def _compares_deeper(ev: Evidence) -> bool:
    depths = ev.analyses.get("depth", {})
    if not depths or ev.scene.shadow_maps.get("probe") != "probe":
        return False
    probe = FLAT_MAPS["probe"]
    dark = lit = n_lit = n_dark = 0
    for pose in ev.canonical:
        if pose.name not in depths or ("probe", pose.name) not in ev.student:
            return False
        m = masks(ev, pose)
        z = metrics.finite(depths[pose.name])
        own = metrics.luminance(unshadowed(ev, pose))
        probed = metrics.luminance(ev.student.at("probe", pose))
        loses = _darkening(own, probed, m.light.direct) > m.threshold
        front = m.light.shows & (z < probe - PROBE_LIT)
        behind = m.light.shows & (z > probe + PROBE_SHADOWED)
        n_lit, dark = n_lit + int(front.sum()), dark + int((loses & front).sum())
        n_dark, lit = n_dark + int(behind.sum()), lit + int((~loses & behind).sum())
    if n_lit < PROBE_MIN_PX:
        return False
    lights_behind = lit / n_dark if n_dark >= PROBE_MIN_PX else 0.0
    return dark >= DEEPER * n_lit and lights_behind <= DEEPER_LIGHTS


def reach_note(ev: Evidence) -> str:
    """Said beside a shadow check's value when the student's own light shows shadows in only
    part of the cone (SHOWS): the value holds for that part."""
    shows = sum(int(own_light(ev, p).shows.sum()) for p in ev.canonical)
    cone = sum(int(masks(ev, p).cone.sum()) for p in ev.canonical)
    share = shows / cone if cone else 1.0
    if share >= 0.9:
        return ""
    return f" (judged where the shader's own light reaches: {share:.0%} of the cone)"


def reference_shadow(ev: Evidence, pose: Pose) -> np.ndarray:
    """The reference's shadow in the cone, wherever the student's light is (masks' ref_shadow
    holds only the part the student's own light can show)."""
    f = ev.once(("sm_masks", pose.name), lambda: _reference_masks(ev, pose))
    return np.asarray(f["ref_shadow"])


def shadow_depth(ev: Evidence) -> float:
    """The depth of the student's own shadows (see FAINT), over the canonical poses; 1 (the
    lab's) when they darken too few pixels to tell."""
    key = ("shadow_depth",)
    if key not in ev.cache:
        lost = []
        for pose in ev.canonical:
            light = own_light(ev, pose)
            lost.append(light.darkening[light.shows & (light.darkening > FAINT)])
        pooled = np.concatenate(lost)
        depth = float(np.median(pooled)) if len(pooled) >= DEPTH_MIN_PX else 1.0
        ev.cache[key] = min(depth, 1.0)
    return float(ev.cache[key])


def _darkening(own: np.ndarray, shadowed: np.ndarray, direct: np.ndarray) -> np.ndarray:
    """The share of their direct light each pixel lost in a render (luminances)."""
    return np.where(own > 1e-4, (own - shadowed) / np.maximum(direct, 1e-3), 0.0)


@dataclass(frozen=True)
class OwnLight:
    """The student's own light at one pose, each pixel's (luminance unless said)."""

    ambient: np.ndarray  # their ambient term (see the module's docstring)
    ambient_usable: np.ndarray  # where ambient is their kDiffuse = 0 render itself
    ambient_rgb: np.ndarray  # the ambient term in colour where a render gives it (NaN elsewhere)
    direct: np.ndarray  # their direct light, unshadowed
    darkening: np.ndarray  # the share of their direct light each pixel lost (1 = ambient only)
    shows: np.ndarray  # the reference's cone & their direct light can show a shadow (SHOWS)


def own_light(ev: Evidence, pose: Pose) -> OwnLight:
    key = ("own_light", pose.name)
    if key not in ev.cache:
        f = ev.once(("sm_masks", pose.name), lambda: _reference_masks(ev, pose))
        own = metrics.luminance(unshadowed(ev, pose))
        full = metrics.luminance(ev.student.at("full", pose))
        amb_rgb = ev.student.at("ambient", pose)[..., :3]
        unlit_rgb = ev.student.at("unlit", pose)[..., :3]
        amb, unlit = metrics.luminance(amb_rgb), metrics.luminance(unlit_rgb)
        # the student's ambient term: their kDiffuse = 0 render, or where that still holds
        # their light (a constant in place of kDiffuse), the darker render with no direct light
        # (a light of its own that ignores lightPos keeps its light there instead; where the
        # student's light does not reach, both are their colour); when neither takes their
        # light away at any point, the reference's share of their light. The unlit render is
        # not taken where kDiffuse = 0 did take the light away: an ambient term the student
        # scales by the spot factor or by distance is dark there and still their ambient.
        keeps_light = (own - amb) <= 0.5 * own * f["direct_share"] + 1e-4
        pick_unlit = (unlit < amb) & keeps_light
        ambient = np.where(pick_unlit, unlit, amb)
        ambient_rgb = np.where(pick_unlit[..., None], unlit_rgb, amb_rgb)
        cone = f["cone"]
        takes = (own - ambient) >= 0.5 * own * f["direct_share"]
        # ... but only for a shader with light of its own: one no brighter than the reference's
        # ambient term has no direct light at all (a cone that is 0 everywhere), not a light
        # that ignores every uniform
        ref_ambient = metrics.luminance(next(iter(ev.refs.values())).at("ambient", pose))
        has_light = cone.any() and float(own[cone].mean()) > float(
            (ref_ambient + SHOWS * f["direct"])[cone].mean()
        )
        if has_light and float(takes[cone].mean()) < TAKES_LIGHT:
            ambient = own * (1.0 - f["direct_share"])
            ambient_rgb = np.full_like(amb_rgb, np.nan)
            usable = np.zeros(cone.shape, bool)
        else:
            usable = ~pick_unlit
        direct = own - ambient
        darkening = _darkening(own, full, direct)
        ev.cache[key] = OwnLight(
            ambient=np.asarray(ambient, np.float32),
            ambient_usable=np.asarray(usable, bool),
            ambient_rgb=np.asarray(ambient_rgb, np.float32),
            direct=np.asarray(direct, np.float32),
            darkening=np.asarray(darkening, np.float32),
            shows=np.asarray(cone & (direct >= SHOWS * f["direct"]), bool),
        )
    out: OwnLight = ev.cache[key]
    return out
