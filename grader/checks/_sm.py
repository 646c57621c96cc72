"""Shared masks of the shadow-mapping checks (not a check itself).

From the grader's G-buffer (analysis.frag): m = stored - viewPosLight.z / xMaxDepth, the lab's
shadow-test margin. The reference (bias 0.01) shadows where m < -0.01; a bias anywhere in
0.005..0.02, or none, moves the verdict only for -0.025 <= m <= 0.002, so that band counts for
no check.

Shadowing is measured against the student's own light: their render with a shadow map that
holds nothing (variant ``lit``) is what each point would get unshadowed, and their render with
kDiffuse = 0 (``ambient``) what it gets in shadow. A gamma curve, a literal light colour or a
halved light changes both the same way, so it never reads as a shadow or as acne. Where the
student's own ambient render is not usable (kDiffuse ignored: it still holds the direct light),
their render with the light where it reaches no point (``unlit``: below the floor, aimed away)
is; where that too still holds their light (a light of the shader's own), the ambient share of
the reference stands in for it, pixel by pixel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from grader import metrics
from grader.checks import Evidence
from grader.scene import Pose

SHADOWED_BELOW = -0.025
LIT_ABOVE = 0.002
SPOT_MIN = 0.5
NDOTL_MIN = 0.15
DIFFUSE_MIN = 0.05
#: Share of their own direct light a pixel lost to count as shadowed. Just below a half, so that a
#: shadow that keeps half the diffuse light is still a shadow in the right place (its value is
#: shadow_ambient_only's business); well above PCF's and acne's faint darkening.
STUDENT_SHADOW = 0.45
EDGE_PX = 2  # soft shadow edges (PCF) may reach this far into lit surfaces


@dataclass(frozen=True)
class Masks:
    cone: np.ndarray  # covered, well inside the cone, facing the light: shadows are visible
    ref_shadow: np.ndarray  # cone & shadowed for every accepted bias
    ref_lit: np.ndarray  # cone & lit for every accepted bias (and none)
    lit_inner: np.ndarray  # ref_lit more than EDGE_PX pixels from any shadow (soft edges, PCF)
    shadow_inner: np.ndarray  # ref_shadow more than EDGE_PX pixels from any lit point
    outside: np.ndarray  # covered & outside the cone: ambient only
    direct: np.ndarray  # luminance of the direct light (unshadowed minus ambient), reference
    darkening: np.ndarray  # share of their own direct light the student's pixel lost (1 = ambient)
    student_shadow: np.ndarray  # cone & darkening > STUDENT_SHADOW
    own_ambient: np.ndarray  # the student's ambient term, luminance (see the module's docstring)
    ambient_usable: np.ndarray  # where own_ambient is their kDiffuse = 0 render itself
    #: the student's ambient term in colour where a render of theirs gives it (NaN elsewhere)
    ambient_rgb: np.ndarray


def unshadowed(ev: Evidence, pose: Pose) -> np.ndarray:
    """The student's light with nothing shadowed, whichever way round their depth test is: per
    pixel the brighter of their renders under an empty and under an occluded shadow map (made
    once per submission: masks and spotlight both need it).

    A test that shadows every point under both (depths compared in other units, the wrong
    channel read) shows no light of its own to measure against; then, as for a shader with no
    test at all, the reference's unshadowed light stands in for it.
    """
    key = ("unshadowed", pose.name)
    if key not in ev.cache:
        ev.cache[key] = _unshadowed(ev, pose)
    return np.asarray(ev.cache[key])


def _unshadowed(ev: Evidence, pose: Pose) -> np.ndarray:
    a = metrics.finite(ev.student.at("lit", pose))
    b = metrics.finite(ev.student.at("lit_occluded", pose))
    pick = metrics.luminance(a) >= metrics.luminance(b)
    own = np.where(pick[..., None], a, b)
    f = ev.once(("sm_masks", pose.name), lambda: _reference_masks(ev, pose))
    cone = f["cone"]
    if cone.any():
        lum_own = metrics.luminance(own)
        amb = metrics.luminance(ev.student.at("ambient", pose))
        size = max(float(f["direct"][cone].mean()), 1e-3)
        same_under_both = float(np.abs(lum_own - metrics.luminance(b))[cone].mean()) < 0.02 * size
        no_direct = float(np.abs(lum_own - amb)[cone].mean()) < 0.02 * size
        if same_under_both and no_direct:
            return metrics.finite(next(iter(ev.refs.values())).at("lit", pose))
    return own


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
        "direct": direct,
        # the share of a point's light that is direct, in the reference
        "direct_share": np.clip(direct / np.maximum(unshadowed, 1e-3), 0.0, 1.0),
    }


def masks(ev: Evidence, pose: Pose) -> Masks:
    key = ("masks", pose.name)
    if key not in ev.cache:
        f = ev.once(("sm_masks", pose.name), lambda: _reference_masks(ev, pose))
        own = metrics.luminance(unshadowed(ev, pose))
        full = metrics.luminance(ev.student.at("full", pose))
        amb_rgb = ev.student.at("ambient", pose)[..., :3]
        unlit_rgb = ev.student.at("unlit", pose)[..., :3]
        amb, unlit = metrics.luminance(amb_rgb), metrics.luminance(unlit_rgb)
        # the student's ambient term: their kDiffuse = 0 render, unless that still holds about
        # all of their light (a constant in place of kDiffuse); then their render with no
        # direct light, unless that does too; then the reference's share
        estimated = own * (1.0 - f["direct_share"])
        half = 0.5 * own * f["direct_share"]
        usable = (own - amb) >= half
        usable_unlit = ~usable & ((own - unlit) >= half)
        own_ambient = np.where(usable, amb, np.where(usable_unlit, unlit, estimated))
        ambient_rgb = np.where(
            usable[..., None], amb_rgb, np.where(usable_unlit[..., None], unlit_rgb, np.nan)
        )
        direct = np.maximum(own - own_ambient, 1e-3)
        darkening = np.where(own > 1e-4, (own - full) / direct, 0.0)
        ev.cache[key] = Masks(
            cone=f["cone"],
            ref_shadow=f["ref_shadow"],
            ref_lit=f["ref_lit"],
            lit_inner=f["lit_inner"],
            shadow_inner=f["shadow_inner"],
            outside=f["outside"],
            direct=f["direct"],
            darkening=np.asarray(darkening, np.float32),
            student_shadow=f["cone"] & (darkening > STUDENT_SHADOW),
            own_ambient=np.asarray(own_ambient, np.float32),
            ambient_usable=np.asarray(usable, bool),
            ambient_rgb=np.asarray(ambient_rgb, np.float32),
        )
    m: Masks = ev.cache[key]
    return m
