"""finite_output: no NaN or Inf in any render, stress poses included (float targets keep them)."""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "No NaN or Inf"
HINT = (
    "NaN usually comes from pow() of a negative base (write pow(max(x, 0.0), m)), "
    "normalize() of a zero vector (e.g. normalize(l + v) when l = -v), or 0/0."
)


#: Share of the NaN pixels that must lie where a reference's highlight is zero for the NaN to
#: be the specular term's pow() of a negative base.
IN_DARK_LOBE = 0.9
OVERFLOW_HINT = (
    "Inf means a value grew past the float range: pow() of a base above 1 with a large "
    "exponent does it (the half vector must be normalized, h = normalize(l + v), and n too), "
    "as does a division by a value near 0."
)
POW_HINT = (
    "The NaN is where the highlight is zero: the specular term's pow() gets a negative base "
    "there (dot(n, h) or dot(r, v) below 0 on surfaces turned away), which is undefined; clamp "
    "it: pow(max(dot(n, h), 0.0), shininess)."
)


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    worst, where, bad_renders = 0.0, "", 0
    canonical = {p.name for p in ev.canonical}
    in_canonical = 0
    for (variant, pose), img in ev.shown.items():
        share = metrics.nonfinite_share(img)
        if share > 0:
            bad_renders += 1
            in_canonical += pose in canonical
            if share > worst:
                worst, where = share, f"pose {pose}, {variant} render"
    if bad_renders == 0:
        return Measure(0.0, f"all {len(ev.shown)} renders are finite", {"renders": len(ev.shown)})
    msg = (
        f"NaN/Inf in {bad_renders} of {len(ev.shown)} renders; worst {worst:.2%} of the "
        f"pixels at {where}"
    )
    lobe = _in_dark_lobe(ev)
    hint = POW_HINT if lobe is not None else None
    if lobe is not None:
        msg += f"; {lobe:.0%} of the NaN pixels lie where the highlight is zero (pow() of a negative base)"
    elif not _any_nan(ev):
        msg += "; all of them are +-Inf, none NaN: a value overflowed"
        hint = OVERFLOW_HINT
    return Measure(
        worst,
        msg,
        {
            "renders": len(ev.shown),
            "bad_renders": bad_renders,
            "worst_share": worst,
            "canonical_bad_renders": in_canonical,
        },
        hint=hint,
        blocks_others=in_canonical > 0,  # every check measures the canonical poses
    )


def _any_nan(ev: Evidence) -> bool:
    return any(bool(np.isnan(np.asarray(img)[..., :3]).any()) for img in ev.shown.values())


def _in_dark_lobe(ev: Evidence) -> float | None:
    """The share of the student's NaN pixels (canonical poses, full render) that lie where a
    reference's specular term is zero, when that is most of them; else None. Only scenes with
    a specular isolation variant (normal mapping) can tell."""
    if "specular" not in ev.scene.variants:
        return None
    best = 0.0
    for ref in ev.refs.values():
        nan = dark = 0
        for pose in ev.canonical:
            bad = ~np.isfinite(ev.shown.at("full", pose)).all(axis=-1) & ev.covered(pose)
            zero = np.asarray(ref.at("specular", pose))[..., :3].max(axis=-1) <= 1e-6
            nan += int(bad.sum())
            dark += int((bad & zero).sum())
        if nan:
            best = max(best, dark / nan)
    return best if best >= IN_DARK_LOBE else None
