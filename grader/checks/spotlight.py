"""spotlight: the template's cone lighting is kept (lit points as the reference, no light outside)."""

from __future__ import annotations

from grader import metrics
from grader.checks import Evidence, Measure, _sm

EXERCISES = ("shadow-mapping",)
HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "Spotlight cone kept"
HINT = (
    "Keep the template's spotlight factor: spot = smoothstep(spotCosOuter, spotCosInner, "
    "dot(normalize(worldPos - lightPos), lightDir)) multiplies the diffuse term."
)


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    ref = next(iter(ev.refs.values()))
    err_lit = err_out = scale = 0.0
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        diff = metrics.abs_diff(ev.student.at("full", pose), ref.at("full", pose))
        err_lit += metrics.masked_mean(diff, m.ref_lit)
        err_out += metrics.masked_mean(diff, m.outside)
        scale += metrics.masked_mean(m.direct, m.cone, empty=1.0)
    lit, out = metrics.ratio(err_lit, scale), metrics.ratio(err_out, scale)
    value = max(lit, out)
    msg = f"relative error on lit points {lit:.3f}, outside the cone {out:.3f}"
    if out > params["pass"] and out >= lit:
        msg += ": points outside the cone get light"
    elif value > params["pass"]:
        msg += ": lit points differ from the reference"
    return Measure(value, msg, {"lit": round(lit, 4), "outside": round(out, 4)})
