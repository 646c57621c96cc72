"""shadows_present: occluded points inside the cone are darker than they would be lit.

Value: the share of the occluded points that the student shadows (their pixel loses at least
STUDENT_SHADOW of what the student's own shadows take away: see _sm), averaged over the
canonical poses (1 = every occluded point in shadow, 0 = no shadow), where the student's own
light can show a shadow. How dark the shadow is, is shadow_ambient_only's.
"""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, _sm

HIGHER_IS_BETTER = True
PARAMS: dict[str, float] = {}
TITLE = "Shadows are there"
HINT = (
    "Read the stored depth with texture(shadowMap, st).x at st = lightClipPos.xy / "
    "lightClipPos.w * 0.5 + 0.5 and compare it with viewPosLight.z / xMaxDepth - 0.01."
)
HINT_HLSL = (
    "Read the stored depth with tex2D(shadowMap, st).x at st = float2(x / w * 0.5 + 0.5, "
    "-y / w * 0.5 + 0.5) of lightClipPos, and compare it with viewPosLight.z / xMaxDepth - 0.01."
)


#: A pose whose reference casts fewer shadowed pixels than this says nothing about shadows.
MIN_SHADOW_PX = 8


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    values, poses = [], []
    unseen = 0  # poses whose shadows the student's own light does not reach
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        cast = _sm.reference_shadow(ev, pose)
        if int(cast.sum()) < MIN_SHADOW_PX:  # the reference casts no shadow here
            continue
        if int(m.ref_shadow.sum()) < MIN_SHADOW_PX:
            unseen += 1
            continue
        values.append(metrics.masked_mean(m.student_shadow, m.ref_shadow))
        poses.append(pose)
    if not values and unseen:
        return Measure(
            0.0,
            "the student's own light reaches none of the reference's shadows: there is no "
            "shadow to see",
            {"per_pose": {}},
            needs=("spotlight",),
            vacuous=True,
        )
    if not values:
        return Measure(1.0, "no pose shows a shadow of the reference: nothing to compare")
    value = float(np.mean(values))
    loses = _sm.masks(ev, poses[0]).threshold
    msg = (
        f"{value:.0%} of the occluded points are in shadow (they lose at least "
        f"{loses:.0%} of the light; the reference: 100%){_sm.reach_note(ev)}"
    )
    return Measure(
        value,
        msg,
        {"per_pose": {p.name: round(v, 3) for p, v in zip(poses, values, strict=True)}},
    )
