"""shadow_ambient_only: shadowed points get exactly the ambient term.

Inside the reference's shadow (more than EDGE_PX pixels from its edge, where soft shadows blend),
where the student shadows too, the student's colour is compared with its own ambient term
(their render with kDiffuse = 0 or with no direct light, nothing shadowed: see _sm), relative to
the direct light's size: under the white light and, colour by colour, under the tinted light of
the ``scaled`` variant (ambient light tinted by lightColor looks right under a white one).
"""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, _sm

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
#: The fit explains the shadowed colour when what it leaves is below this share of the direct
#: light (PCF and Poisson taps inside the shadow leave a few per cent).
FIT_EXPLAINS = 0.1
BLACK_BELOW = 0.05  # both shares below this: nothing is kept in shadow
SAME_SHARE = 0.15  # ambient and direct scaled alike (the whole colour times a factor)
AMBIENT_KEPT = 0.2  # |ambient share - 1| within this: the ambient term is whole
DIRECT_KEPT = 0.1  # a direct share above this is light the shadow should have removed
FINDING_HINTS = {
    "shadow-black": "In shadow keep the ambient term (kAmbient * albedo); only the diffuse "
    "light goes away.",
    "shadow-darkens-ambient": "Apply the shadow to the diffuse term only; the ambient term "
    "stays whole in shadow.",
    "shadow-half-diffuse": "In shadow drop the diffuse term entirely: the ambient term alone, "
    "not ambient plus a fraction of the diffuse light.",
}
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
    shares: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for pose in ev.canonical:
        m = _sm.masks(ev, pose)
        both = m.shadow_inner & m.student_shadow
        pixels += int(both.sum())
        full = ev.student.at("full", pose)
        shares.append((metrics.luminance(full)[both], m.light.ambient[both], m.light.direct[both]))
        known = np.isfinite(m.light.ambient_rgb[..., 0])
        rgb = metrics.abs_diff(full[..., :3], np.where(known[..., None], m.light.ambient_rgb, 0.0))
        lum = np.abs(metrics.luminance(full) - m.light.ambient)
        e_white = metrics.masked_mean(np.where(known, rgb, lum), both)
        # under a tinted light, colour by colour: ambient light tinted by lightColor in shadow
        # is the same as the ambient term under a white light
        tinted = metrics.abs_diff(
            ev.student.at("scaled", pose), ev.student.at("scaled_ambient", pose)
        )
        e_tint = metrics.masked_mean(tinted, both & m.light.ambient_usable)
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
    kept = _kept(*(np.concatenate(x) for x in zip(*shares, strict=True)))
    msg = (
        f"shadowed points differ from the ambient term by {value:.1%} of the "
        f"direct light ({pixels} pixels)"
    )
    hint = None
    finding = _finding(*kept) if value > params["pass"] else None
    if finding is not None:
        msg = f"{_describe(finding, *kept)}; {msg}"
        hint = FINDING_HINTS[finding]
    elif value > params["pass"] and tint:
        msg += ", most under a tinted light: the shadowed colour follows lightColor"
        hint = (
            "In shadow the ambient term is kAmbient * albedo, without lightColor: the light "
            "does not reach a shadowed point."
        )
    a, b, resid = (round(x, 4) for x in kept)
    return Measure(
        value,
        msg,
        {"pixels": pixels, "ambient_kept": a, "direct_kept": b, "fit_residual": resid},
        hint=hint,
        findings=(finding,) if finding else (),
    )


def _kept(full: np.ndarray, ambient: np.ndarray, direct: np.ndarray) -> tuple[float, float, float]:
    """The shares (a, b) of their own ambient and direct light in the shadowed colour,
    full ~ a * ambient + b * direct by least squares, and what the fit leaves (root mean
    square, as a share of the mean direct light)."""
    x = np.stack([ambient, direct], axis=1).astype(np.float64)
    y = full.astype(np.float64)
    ok = np.isfinite(y) & np.isfinite(x).all(axis=1)
    x, y = x[ok], y[ok]
    size = float(direct[ok].mean()) if ok.any() else 0.0
    if len(y) < 3 or size <= 1e-4:
        return 1.0, 0.0, float("inf")
    (a, b), *_ = np.linalg.lstsq(x, y, rcond=None)
    resid = float(np.sqrt(np.mean((x @ np.array([a, b]) - y) ** 2))) / size
    return float(a), float(b), resid


def _finding(a: float, b: float, resid: float) -> str | None:
    """The known mistake whose shadow keeps these shares, if the fit explains the colour."""
    if not resid < FIT_EXPLAINS:
        return None
    if max(abs(a), abs(b)) < BLACK_BELOW:
        return "shadow-black"
    if a < 1.0 - AMBIENT_KEPT and (abs(a - b) < SAME_SHARE or b < DIRECT_KEPT):
        # the whole colour scaled, or a colour of its own darker than the ambient term
        return "shadow-darkens-ambient"
    if abs(a - 1.0) < AMBIENT_KEPT and b > DIRECT_KEPT:
        return "shadow-half-diffuse"
    return None


def _describe(finding: str, a: float, b: float, resid: float) -> str:
    if finding == "shadow-black":
        return "shadowed points are black: their ambient light is gone too"
    if finding == "shadow-darkens-ambient" and abs(a - b) < SAME_SHARE:
        return (
            f"in shadow the whole colour is scaled by about {(a + b) / 2:.2f}: the ambient "
            f"light is darkened with the diffuse light"
        )
    if finding == "shadow-darkens-ambient":
        return f"shadowed points keep only {a:.0%} of their ambient light"
    return f"shadowed points keep {b:.0%} of their direct light"
