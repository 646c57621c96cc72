"""shadow_placement: the shadowed region matches the reference for every light pose (IoU).

Compared where shadows are visible (inside the cone, facing the light, where the student's own
light can show them) and outside the band of depths where an accepted bias (0.005..0.02, or
none) could change the verdict. A soft edge's half-dark pixels (PCF) next to the reference's
edge belong to neither side: a pixel the student darkens only partly, within EDGE_PX of the
reference's shadow edge, is left out (a hard shadow moved by a texel has no such pixels and is
still judged whole). Value: the lowest IoU over the canonical poses.

The hint names the cause the masks show: a test that compares a depth larger than the map's
(_sm.compares_deeper: lit surfaces shadow themselves), shadow missing just behind its occluder
(a bias too large), else the lookup.
"""

from __future__ import annotations

from grader import metrics
from grader.checks import Evidence, Measure, _sm

HIGHER_IS_BETTER = True
PARAMS: dict[str, float] = {}
TITLE = "Shadows in the right place"
HINT = (
    "Look the shadow map up at the light-space position: divide by w first, then map [-1, 1] "
    "to [0, 1]: st = lightClipPos.xy / lightClipPos.w * 0.5 + 0.5 (OpenGL: no flip of y)."
)
HINT_HLSL = (
    "Look the shadow map up at the light-space position: divide by w first, then map to "
    "[0, 1] the Direct3D way, v growing downwards: u = x / w * 0.5 + 0.5, v = -y / w * 0.5 + 0.5 "
    "(the handout's lookup)."
)


#: Shadowed points this close behind their occluder (in xMaxDepth units, past the band where
#: an accepted bias decides) are the contact shadow: a bias too large lights them first.
CONTACT_BELOW = -0.06
#: A failure is the bias's when most of the shadow the student misses lies there.
CONTACT_SHARE = 0.6
SELF_HINT = (
    "Lit surfaces shadow themselves: the depth you compare is larger than the one the map "
    "stores. Compare in the map's units, with the lab's bias: lit when stored >= "
    "viewPosLight.z / xMaxDepth - 0.01 (not the distance to the light, not the clip-space z)."
)


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    scores, contact = {}, {}
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        if not m.light.shows.any():  # the student's own light reaches nothing here: spotlight's
            continue
        judged = m.ref_shadow | m.ref_lit
        edge = judged & ~m.lit_inner & ~m.shadow_inner
        soft = (m.light.darkening > _sm.FAINT * m.depth) & (
            m.light.darkening < (1.0 - _sm.FAINT) * m.depth
        )
        decided = judged & ~(edge & soft)
        scores[pose.name] = metrics.iou(m.student_shadow & decided, m.ref_shadow & decided)
        missed = m.ref_shadow & ~m.student_shadow
        near = missed & (ev.gbuffer[pose.name][..., 0] >= CONTACT_BELOW)
        contact[pose.name] = float(near.sum()) / max(int(missed.sum()), 1)
        wrong = m.student_shadow & m.ref_lit
        if wrong.sum() > missed.sum():
            contact[pose.name] = 0.0  # shadows where there are none: not the bias
    if not scores:
        return Measure(
            0.0,
            "the student's own light reaches no point of the cone: there is no shadow to see",
            needs=("spotlight",),
            vacuous=True,
        )
    worst = metrics.worst(scores, higher_is_better=True)
    value = scores[worst]
    msg = (
        f"shadow masks overlap the reference's with IoU {value:.2f} at worst ({worst}); "
        f"mean {sum(scores.values()) / len(scores):.2f}{_sm.reach_note(ev)}"
    )
    hint = None
    if value < params["pass"] and _sm.compares_deeper(ev):
        msg += (
            "; lit surfaces shadow themselves: the depth compared is larger than the one the "
            "map stores (under a flat shadow map, where every lookup reads the same depth, the "
            "test still shadows the points in front of it)"
        )
        hint = SELF_HINT
    elif value < params["pass"] and contact[worst] >= CONTACT_SHARE:
        msg += (
            f"; {contact[worst]:.0%} of the shadow missing there lies just behind its occluder: "
            "the shadow is lifted off where the letters stand on the floor"
        )
        hint = (
            "The depth bias is too large: the lab's is 0.01 (in xMaxDepth units, 0.25 scene "
            "units); a bias of a few hundredths leaves the feet of the letters lit. Keep it "
            "between 0.005 and 0.02, and not scaled up on surfaces that face the light."
        )
    return Measure(
        value,
        msg,
        {
            "iou": {k: round(v, 3) for k, v in scores.items()},
            "contact_share": round(contact[worst], 3),
        },
        hint=hint,
    )
