"""no_acne: lit surfaces do not shadow themselves.

Share of the points that the reference lights for every accepted bias (and with none) that the
student darkens noticeably, worst over all poses, stress poses included (grazing light is where
acne shows). Points within EDGE_PX pixels of a shadow are left out: soft edges (PCF) are not acne.
Misplaced shadows darken lit points too, so a failure here is shadow_placement's, unless the
student's test compares a depth larger than the map's (_sm.compares_deeper): then the lit
surfaces shadow themselves, which is acne whatever else is wrong.
"""

from __future__ import annotations

from grader import metrics
from grader.checks import Evidence, Measure, _sm

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {"darkening": 0.25}
TITLE = "No shadow acne"
HINT = (
    "Compare with a small bias in units of xMaxDepth, as the lab does: lit when "
    "stored >= viewPosLight.z / xMaxDepth - 0.01; compare depths in the same units."
)
HINT_HLSL = (
    "Compare with a small bias in units of xMaxDepth, as the handout does: lit when "
    "stored >= viewPosLight.z / xMaxDepth - 0.01; compare depths in the same units."
)


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    shares = {}
    shadows = 0
    for pose in ev.canonical + ev.stress:
        m = _sm.masks(ev, pose)
        shares[pose.name] = metrics.masked_mean(
            m.light.darkening > params["darkening"], m.lit_inner
        )
        shadows += int(m.student_shadow.sum()) if pose in ev.canonical else 0
    worst = metrics.worst(shares, higher_is_better=False)
    value = shares[worst]
    return Measure(
        value,
        f"{value:.1%} of the lit surface points are darkened at worst ({worst})",
        {"per_pose": {k: round(v, 4) for k, v in shares.items()}},
        # no shadow at all is no acne only vacuously: then shadows_present's failure counts;
        # shadows in the wrong place darken lit points too: that is shadow_placement's finding,
        # unless the test compares a depth larger than the map's (then lit surfaces shadow
        # themselves: acne, whatever else is wrong)
        needs=(
            ("shadows_present",)
            if shadows == 0
            else ()
            if _sm.compares_deeper(ev)
            else ("shadow_placement",)
        ),
        vacuous=shadows == 0,
    )
