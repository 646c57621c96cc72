"""spotlight: the template's cone lighting is kept: lit points as the reference's, no light outside
the cone, also with other kAmbient, kDiffuse and lightColor (no constants in their place).

Measured on the student's unshadowed light (see _sm.unshadowed), and with the other uniforms
only where neither the student nor the reference shadows, so that a shadow-lookup mistake
(misplaced or missing shadows) is the shadow checks' business and never reads as a wrong cone."""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, _sm

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "Spotlight cone kept"
HINT = (
    "Keep the template's spotlight factor: spot = smoothstep(spotCosOuter, spotCosInner, "
    "dot(normalize(worldPos - lightPos), lightDir)) multiplies the diffuse term."
)


#: Fewer unshadowed cone pixels than this in a pose: its scaled render says nothing.
MIN_PX = 20
#: The cone is gone when the student's own light outside it is, for its n.l and albedo, at
#: least this share of their light inside the cone (median over the points facing the light;
#: a wider cone of their own lights a band next to the lab's, no cone all of them). Measured:
#: no cone 0.92-1.64 (the point lights of the corpus and of the tests); cones of their own of
#: 12, 45 and 50 degrees 0.0, of 60 and 70 degrees 1.0 (nearly the whole room: no cone here).
NO_CONE = 0.5
FACING = 0.3  # n.l of the points that say how strong the light is there
INSIDE = 0.99  # the lab's spot factor of the points inside the inner cone


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    ref = next(iter(ev.refs.values()))
    err = {"lit": [0.0, 0.0], "scaled": [0.0, 0.0]}  # [lit points, outside the cone]
    scale = 0.0
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        # nothing shadowed: a wrong shadow lookup is the shadow checks' business, not the cone's
        diff = metrics.abs_diff(_sm.unshadowed(ev, pose), ref.at("lit", pose))
        err["lit"][0] += metrics.masked_mean(diff, m.cone)
        err["lit"][1] += metrics.masked_mean(diff, m.outside)
        # other kAmbient, kDiffuse and a tinted light: where neither shader shadows (nor
        # could for any accepted bias: the reference's 0.01 shadows part of that band)
        open_cone = m.ref_lit & ~m.student_shadow
        diff = metrics.abs_diff(ev.student.at("scaled", pose), ref.at("scaled", pose))
        if int(open_cone.sum()) >= MIN_PX:
            err["scaled"][0] += metrics.masked_mean(diff, open_cone)
        err["scaled"][1] += metrics.masked_mean(diff, m.outside)
        scale += metrics.masked_mean(m.direct, m.cone, empty=1.0)
    outside_share = _light_outside(ev)
    lit, out = metrics.ratio(err["lit"][0], scale), metrics.ratio(err["lit"][1], scale)
    scaled = metrics.ratio(max(err["scaled"]), scale)
    value = max(lit, out, scaled)
    msg = (
        f"relative error on lit points {lit:.3f}, outside the cone {out:.3f}, with other "
        f"kAmbient/kDiffuse/lightColor {scaled:.3f}"
    )
    found: tuple[str, ...] = ()
    hint = None
    if value <= params["pass"]:
        pass
    elif outside_share >= NO_CONE:
        msg += (
            f": outside the cone the light is {outside_share:.0%} as strong as inside it "
            "(for each point's n.l and colour): the cone is gone"
        )
        found = ("spotlight-dropped",)
    elif out >= max(lit, scaled):
        msg += ": points outside the cone get light"
    elif scaled > max(lit, out):
        msg += ": the light does not follow kAmbient, kDiffuse and lightColor (constants?)"
        hint = "Use the uniforms kAmbient, kDiffuse and lightColor, not constants."
    else:
        msg += ": lit points differ from the reference"
    return Measure(
        value,
        msg,
        {
            "lit": round(lit, 4),
            "outside": round(out, 4),
            "scaled": round(scaled, 4),
            "light_outside": round(outside_share, 4),
        },
        hint=hint,
        findings=found,
    )


def _light_outside(ev: Evidence) -> float:
    """The student's own light outside the cone as a share of theirs inside the inner cone,
    each point's for its n.l and albedo (Evidence.albedo): medians over
    the canonical poses' points facing the light. 0 when there are too few points to tell."""
    inside, outside = [], []
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        g = metrics.finite(ev.gbuffer[pose.name])
        facing = (g[..., 3] > 0.5) & (g[..., 2] > FACING)
        albedo = metrics.luminance(ev.albedo(pose))
        strength = m.light.direct / np.maximum(g[..., 2] * albedo, 1e-3)
        inside.append(strength[facing & (g[..., 1] > INSIDE)])
        outside.append(strength[facing & (g[..., 1] < 0.01)])
    a, b = np.concatenate(inside), np.concatenate(outside)
    if len(a) < MIN_PX or len(b) < MIN_PX:
        return 0.0
    base = float(np.median(a))
    return float(np.median(b)) / base if base > 1e-4 else 0.0
