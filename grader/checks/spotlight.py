"""spotlight: the template's cone lighting is kept: lit points as the reference's, no light outside
the cone, also with other kAmbient, kDiffuse and lightColor (no constants in their place).

Measured on the student's unshadowed light (see _sm.unshadowed), and with the other uniforms
only where neither the student nor the reference shadows, so that a shadow-lookup mistake
(misplaced or missing shadows) is the shadow checks' business and never reads as a wrong cone."""

from __future__ import annotations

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
    lit, out = metrics.ratio(err["lit"][0], scale), metrics.ratio(err["lit"][1], scale)
    scaled = metrics.ratio(max(err["scaled"]), scale)
    value = max(lit, out, scaled)
    msg = (
        f"relative error on lit points {lit:.3f}, outside the cone {out:.3f}, with other "
        f"kAmbient/kDiffuse/lightColor {scaled:.3f}"
    )
    if value <= params["pass"]:
        pass
    elif out >= max(lit, scaled):
        msg += ": points outside the cone get light"
    elif scaled > max(lit, out):
        msg += ": the light does not follow kAmbient, kDiffuse and lightColor (constants?)"
        return Measure(
            value,
            msg,
            {"lit": round(lit, 4), "outside": round(out, 4), "scaled": round(scaled, 4)},
            hint="Use the uniforms kAmbient, kDiffuse and lightColor, not constants.",
        )
    else:
        msg += ": lit points differ from the reference"
    return Measure(
        value, msg, {"lit": round(lit, 4), "outside": round(out, 4), "scaled": round(scaled, 4)}
    )
