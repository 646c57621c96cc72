"""Shared masks of the shadow-mapping checks (not a check itself).

From the grader's G-buffer (analysis.frag): m = stored - viewPosLight.z / xMaxDepth, the lab's
shadow-test margin. The reference (bias 0.01) shadows where m < -0.01; a bias anywhere in
0.005..0.02, or none, moves the verdict only for -0.025 <= m <= 0.002, so that band counts for
no check.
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
STUDENT_SHADOW = 0.5  # share of the direct light a pixel lost to count as shadowed
EDGE_PX = 2  # soft shadow edges (PCF) may reach this far into lit surfaces


def dilate(mask: np.ndarray, steps: int) -> np.ndarray:
    """Grow a mask by ``steps`` pixels (4-neighbourhood), without wrapping at the borders."""
    m = np.asarray(mask, bool).copy()
    for _ in range(steps):
        grown = m.copy()
        grown[1:] |= m[:-1]
        grown[:-1] |= m[1:]
        grown[:, 1:] |= m[:, :-1]
        grown[:, :-1] |= m[:, 1:]
        m = grown
    return m


@dataclass(frozen=True)
class Masks:
    cone: np.ndarray  # covered, well inside the cone, facing the light: shadows are visible
    ref_shadow: np.ndarray  # cone & shadowed for every accepted bias
    ref_lit: np.ndarray  # cone & lit for every accepted bias (and none)
    lit_inner: np.ndarray  # ref_lit more than EDGE_PX pixels from any shadow (soft edges, PCF)
    shadow_inner: np.ndarray  # ref_shadow more than EDGE_PX pixels from any lit point
    outside: np.ndarray  # covered & outside the cone: ambient only
    direct: np.ndarray  # luminance of the direct light (unshadowed minus ambient), reference
    darkening: np.ndarray  # share of the direct light the student's pixel lost (1 = ambient only)
    student_shadow: np.ndarray  # cone & darkening > STUDENT_SHADOW


def _reference_masks(ev: Evidence, pose: Pose) -> dict[str, np.ndarray]:
    g = metrics.finite(ev.gbuffer[pose.name])
    ref = next(iter(ev.refs.values()))
    unshadowed = metrics.luminance(ev.template.at("full", pose))
    direct = unshadowed - metrics.luminance(ref.at("ambient", pose))
    covered = g[..., 3] > 0.5
    cone = covered & (g[..., 1] > SPOT_MIN) & (g[..., 2] > NDOTL_MIN) & (direct > DIFFUSE_MIN)
    ref_lit = cone & (g[..., 0] > LIT_ABOVE)
    not_lit = covered & (g[..., 0] <= LIT_ABOVE)
    return {
        "cone": cone,
        "ref_shadow": cone & (g[..., 0] < SHADOWED_BELOW),
        "ref_lit": ref_lit,
        "lit_inner": ref_lit & ~dilate(not_lit, EDGE_PX),
        "shadow_inner": cone & (g[..., 0] < SHADOWED_BELOW) & ~dilate(covered & ~not_lit, EDGE_PX),
        "outside": covered & (g[..., 1] < 0.01),
        "direct": direct,
        "unshadowed": unshadowed,
        "scale": np.maximum(direct, 1e-3),
    }


def masks(ev: Evidence, pose: Pose) -> Masks:
    key = ("masks", pose.name)
    if key not in ev.cache:
        f = ev.once(("sm_masks", pose.name), lambda: _reference_masks(ev, pose))
        darkening = (f["unshadowed"] - metrics.luminance(ev.student.at("full", pose))) / f["scale"]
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
        )
    m: Masks = ev.cache[key]
    return m
