"""normal_map: the diffuse shading uses the decoded normal map in the correct frame.

The student's render without specular (kSpecular = 0) is fitted, per colour channel, as a
weighted sum of the reference's terms (see _nm.fit): whatever weights the student wrote, a
light colour of their own or a specular term left in, the fit absorbs; what it leaves over is
shading the reference's normals cannot explain. That residual is relative to the template's
(which uses the interpolated normal): 0 is the reference, 1 is no normal mapping at all.
"""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, RenderSet, _nm
from grader.scene import Pose

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "Normal map decoded and in the right frame"
HINT = (
    "Decode the normal with n = texture(normalMap, uv).rgb * 2.0 - 1.0 and bring it to world "
    "space with mat3(T, B, N) (or light in tangent space with lightDirTS); use it for diffuse "
    "and specular."
)
HINT_HLSL = (
    "Decode the normal with n = tex2D(normalMap, uv).rgb * 2 - 1 and bring it to world space "
    "with mul(n, float3x3(T, B, N)) (or light in tangent space with lightDirTS); use it for "
    "diffuse and specular."
)


#: The residual is judged at the scale of the relief (a brick's bevel spans several pixels),
#: not of single texels: how a texel is filtered (nearest, linear, mip level, texelFetch) is
#: not the student's mistake, a wrong frame or decode is, and it is smooth over many pixels.
RELIEF_SIGMA_PX = 1.5
#: The highlight of a specular term the student left in (a constant for kSpecular) with a
#: shininess of their own is not explained by the fit; the largest residuals are left out.
KEEP = 0.9
#: The highlight left out: where either model's specular exceeds this (normal_map needs the
#: lit faces' relief, so only the highlight's core, not its faint tail).
RELIEF_HIGHLIGHT = 0.01


def _residual(ev: Evidence, renders: RenderSet, pose: Pose, model: str) -> float:
    """Mean absolute colour the fit to ``model`` leaves over, at the relief's scale,
    highlights left out."""
    cov = ev.covered(pose)
    _, obs, fitted = _nm.fit(ev, renders, "diffuse", pose, model)
    if not len(obs):
        return 0.0
    res = np.zeros(cov.shape, np.float32)
    res[cov] = (obs - fitted).mean(axis=-1)
    smooth = np.abs(metrics.blur_masked(res, cov, RELIEF_SIGMA_PX)[cov])
    smooth = smooth[~_nm.highlight_pixels(ev, pose, cov, RELIEF_HIGHLIGHT)]
    if not len(smooth):
        return 0.0
    k = max(1, int(KEEP * len(smooth)))
    kept = np.partition(smooth, k - 1)[:k] if k < len(smooth) else smooth
    return float(kept.mean())


def _models(ev: Evidence) -> list[str]:
    """One reference suffices: the models differ only in the highlight, whose pixels are left
    out (a specular term left in with a constant is the specular check's business); its
    readings count too (texelFetch shades each texel flat)."""
    first = next(iter(ev.refs))
    return [first, *(n for n in ev.readings if n.startswith(f"{first}, "))]


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    first = next(iter(ev.refs))
    err_t, per_template = 0.0, {}
    for pose in ev.canonical:
        et = float(
            ev.once(
                ("nm_template_residual", pose.name),
                lambda p=pose: _residual(ev, ev.template, p, first),
            )
        )
        err_t += et
        per_template[pose.name] = et
    best: dict[str, float] | None = None
    model_used = first
    for model in _models(ev):
        errs = {pose.name: _residual(ev, ev.student, pose, model) for pose in ev.canonical}
        if best is None or sum(errs.values()) < sum(best.values()):
            best, model_used = errs, model
        if metrics.ratio(sum(errs.values()), err_t) <= 0.5 * params["pass"]:
            break  # clearly the reference's shading: the readings cannot do better enough
    assert best is not None
    err_s = sum(best.values())
    per_pose = {n: round(metrics.ratio(e, per_template[n]), 3) for n, e in best.items()}
    value = metrics.ratio(err_s, err_t)
    if value <= params["pass"]:
        msg = f"diffuse shading matches the reference (error {value:.3f} of the template's)"
    elif 0.8 <= value <= 1.25:
        msg = (
            f"diffuse shading is as far from the reference as the template's ({value:.2f}): "
            "the normal map does not seem to be used"
        )
    else:
        msg = f"diffuse shading differs from the reference: error {value:.2f} of the template's"
    return Measure(
        value,
        msg,
        {
            "reference": model_used,
            "per_pose": per_pose,
            "mean_residual": round(err_s / len(ev.canonical), 5),
        },
    )
