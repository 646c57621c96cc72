"""spotlight: the template's cone lighting is kept: lit points as the reference's, no light outside
the cone, the ambient term alone on surfaces facing away from the light, also with other
kAmbient, kDiffuse and lightColor (no constants in their place).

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
#: Less direct light than this share of the reference's in the cone is no light at all.
NO_LIGHT = 0.1
NO_LIGHT_HINT = (
    "Keep the template's spot factor: spot = smoothstep(spotCosOuter, spotCosInner, "
    "dot(normalize(worldPos - lightPos), lightDir)), the cosine between the axis and the "
    "direction from the light to the point (not to the light: that one is negative in the "
    "cone), times kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor."
)
AWAY_HINT = (
    "Clamp the diffuse term: kDiffuse * max(dot(n, l), 0.0) * spot * albedo * lightColor. "
    "Where a surface faces away from the light, dot(n, l) is negative and must add nothing."
)
AMBIENT_HINT = (
    "The spot factor multiplies only the diffuse term; the ambient term kAmbient * albedo "
    "lights every point, inside the cone or not."
)


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    ref = next(iter(ev.refs.values()))
    err = {"lit": [0.0, 0.0], "scaled": [0.0, 0.0]}  # [lit points, outside the cone]
    away = darker = outside_darker = 0.0  # facing away; the signed errors, for the message
    scale = own_direct = ref_direct = 0.0
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        # nothing shadowed: a wrong shadow lookup is the shadow checks' business, not the cone's
        own, theirs = _sm.unshadowed(ev, pose), ref.at("lit", pose)
        diff = metrics.abs_diff(own, theirs)
        err["lit"][0] += metrics.masked_mean(diff, m.cone)
        err["lit"][1] += metrics.masked_mean(diff, m.outside)
        outside_darker += metrics.masked_mean(_darker(theirs, own), m.outside)
        # facing away from the light, under an empty shadow map (the unshadowed light is the
        # brighter of two renders, and would hide a term that goes negative there)
        empty = ev.student.at("lit", pose)
        away += metrics.masked_mean(metrics.abs_diff(empty, theirs), m.away)
        darker += metrics.masked_mean(_darker(theirs, empty), m.away)
        # other kAmbient, kDiffuse and a tinted light: where neither shader shadows (nor
        # could for any accepted bias: the reference's 0.01 shadows part of that band)
        open_cone = m.ref_lit & ~m.student_shadow
        diff = metrics.abs_diff(ev.student.at("scaled", pose), ref.at("scaled", pose))
        if int(open_cone.sum()) >= MIN_PX:
            err["scaled"][0] += metrics.masked_mean(diff, open_cone)
        err["scaled"][1] += metrics.masked_mean(diff, m.outside)
        scale += metrics.masked_mean(m.direct, m.cone, empty=1.0)
        own_direct += float(m.light.direct[m.cone].sum())
        ref_direct += float(m.direct[m.cone].sum())
    outside_share = _light_outside(ev)
    lit, out = metrics.ratio(err["lit"][0], scale), metrics.ratio(err["lit"][1], scale)
    scaled_in = metrics.ratio(err["scaled"][0], scale)
    scaled = max(scaled_in, metrics.ratio(err["scaled"][1], scale))
    back = metrics.ratio(away, scale)
    value = max(lit, out, scaled, back)
    msg = (
        f"relative error on lit points {lit:.3f}, outside the cone {out:.3f}, facing away from "
        f"the light {back:.3f}, with other kAmbient/kDiffuse/lightColor {scaled:.3f}"
    )
    found: tuple[str, ...] = ()
    hint = None
    if value <= params["pass"]:
        pass
    elif own_direct < NO_LIGHT * ref_direct:
        msg += (
            f": the cone gets no direct light ({own_direct / max(ref_direct, 1e-9):.0%} of the "
            "reference's): the spot factor or the diffuse term is 0 everywhere"
        )
        hint = NO_LIGHT_HINT
    elif outside_share >= NO_CONE:
        msg += (
            f": outside the cone the light is {outside_share:.0%} as strong as inside it "
            "(for each point's n.l and colour): the cone is gone"
        )
        found = ("spotlight-dropped",)
    elif back >= max(lit, out, scaled_in) and darker >= 0.5 * away:
        msg += (
            ": surfaces that face away from the light are darker than the ambient term alone "
            "(the diffuse term goes negative there)"
        )
        hint = AWAY_HINT
    elif back >= max(lit, out, scaled_in):
        msg += ": surfaces that face away from the light get light"
    elif out >= max(lit, scaled_in) and outside_darker >= 0.5 * err["lit"][1]:
        # the scaled renders' error outside the cone is this one again, under a larger kAmbient
        msg += ": points outside the cone are darker than the ambient term alone"
        hint = AMBIENT_HINT
    elif out >= max(lit, scaled_in):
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
            "away": round(back, 4),
            "scaled": round(scaled, 4),
            "light_outside": round(outside_share, 4),
        },
        hint=hint,
        findings=found,
    )


def _darker(ref: np.ndarray, student: np.ndarray) -> np.ndarray:
    """Per pixel, how much darker the student's colour is than the reference's (0 where it is
    not), in abs_diff's units: the part of the error that is missing light."""
    d = np.asarray(metrics.finite(ref), np.float32)[..., :3] - metrics.finite(student)[..., :3]
    return np.asarray(np.clip(d, 0.0, None).mean(axis=-1), np.float32)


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
