"""shadow_ambient_only: shadowed points get exactly the ambient term.

Inside the reference's shadow (more than EDGE_PX pixels from its edge, where soft shadows blend),
where the student shadows too, the student's colour is compared with its own ambient term
(kDiffuse = 0, nothing shadowed; see _sm for a kDiffuse the shader ignores), relative to the
direct light's size: under the white light and, colour by colour, under the tinted light of
the ``scaled`` variant (ambient light tinted by lightColor looks right under a white one).
"""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, _sm

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "Shadow is ambient light only"
HINT = (
    "In shadow, output the ambient term alone: fragColor = vec4(kAmbient * albedo, 1.0); "
    "not black, not a fraction of the diffuse light."
)
HINT_HLSL = (
    "In shadow, return the ambient term alone: return float4(kAmbient * albedo, 1); "
    "not black, not a fraction of the diffuse light."
)


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    err = scale = 0.0
    pixels = 0
    worst = {}
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        both = m.shadow_inner & m.student_shadow
        pixels += int(both.sum())
        full = ev.student.at("full", pose)
        rgb = metrics.abs_diff(full, ev.student.at("ambient", pose))
        lum = np.abs(metrics.luminance(full) - m.own_ambient)
        e_white = metrics.masked_mean(np.where(m.ambient_usable, rgb, lum), both)
        # under a tinted light, colour by colour: ambient light tinted by lightColor in shadow
        # is the same as the ambient term under a white light
        tinted = metrics.abs_diff(
            ev.student.at("scaled", pose), ev.student.at("scaled_ambient", pose)
        )
        e_tint = metrics.masked_mean(tinted, both & m.ambient_usable)
        worst[pose.name] = "tinted" if e_tint > e_white else "white"
        err += max(e_white, e_tint)
        scale += metrics.masked_mean(m.direct, m.cone, empty=1.0)
    if pixels == 0:
        return Measure(
            1e6,
            "no shadowed points to check: the shader casts no shadow where the reference does",
            {"pixels": 0},
            hint="First make the shadows appear (see shadows_present).",
            needs=("shadows_present", "shadow_placement"),
        )
    value = metrics.ratio(err, scale)
    tint = sum(v == "tinted" for v in worst.values()) > len(worst) / 2
    msg = (
        f"shadowed points differ from the ambient term by {value:.1%} of the "
        f"direct light ({pixels} pixels)"
    )
    hint = None
    if value > params["pass"] and tint:
        msg += ", most under a tinted light: the shadowed colour follows lightColor"
        hint = (
            "In shadow the ambient term is kAmbient * albedo, without lightColor: the light "
            "does not reach a shadowed point."
        )
    return Measure(value, msg, {"pixels": pixels}, hint=hint)
