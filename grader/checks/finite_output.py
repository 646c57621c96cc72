"""finite_output: no NaN or Inf in any render, stress poses included (float targets keep them)."""

from __future__ import annotations

from grader import metrics
from grader.checks import Evidence, Measure

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "No NaN or Inf"
HINT = (
    "NaN usually comes from pow() of a negative base (write pow(max(x, 0.0), m)), "
    "normalize() of a zero vector (e.g. normalize(l + v) when l = -v), or 0/0."
)


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    worst, where, bad_renders = 0.0, "", 0
    for (variant, pose), img in ev.shown.items():
        share = metrics.nonfinite_share(img)
        if share > 0:
            bad_renders += 1
            if share > worst:
                worst, where = share, f"pose {pose}, {variant} render"
    if bad_renders == 0:
        return Measure(0.0, f"all {len(ev.shown)} renders are finite", {"renders": len(ev.shown)})
    return Measure(
        worst,
        f"NaN/Inf in {bad_renders} of {len(ev.shown)} renders; worst {worst:.2%} of the "
        f"pixels at {where}",
        {"renders": len(ev.shown), "bad_renders": bad_renders, "worst_share": worst},
    )
