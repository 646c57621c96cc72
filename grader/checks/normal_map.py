"""normal_map: the diffuse shading uses the decoded normal map in the correct frame.

The student's render without specular (kSpecular = 0) is fitted, per colour channel, as a
weighted sum of the reference's terms (see _nm.fit) and of functions of the reference's
Lambert factor (_nm.HINGES): whatever weights the student wrote, a light colour of their own,
a specular term left in or a diffuse law of their own that still follows the right normal
(a floor max(n.l, 0.15) for the ambient), the fit absorbs; what it leaves over is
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


#: The reference's terms, and functions of its Lambert factor (see _nm.HINGES): the shading
#: must follow the right normal, not the template's diffuse law.
USE = _nm.BASES + _nm.HINGES
#: ... and for the student's side also the diffuse term under a light that falls off with the
#: distance (opengl-tutorial's LightPower / d^2, a course's intensity / d): not the normal's
#: business. The template's residual, the scale, stays the one without them: with them the
#: template's flat shading would explain more of the relief too.
USE_FALLOFF = USE + _nm.FALLOFF
FALLOFF_MARK = " with a falloff"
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


#: The side turned away from the light (the right normal's n.l below -BEHIND_NL) may not get
#: more than this share of the reference's diffuse light on the side facing it (n.l above
#: BEHIND_NL) from the fit's back hinges. Measured at the worst pose: half-Lambert and an
#: unclamped n.l -0.25 to -0.63 (they darken towards the back), the right normal with the
#: student's own weights, curves or textures up to 0.12, the template 0.12; a negated normal 2.6.
BEHIND_NL = 0.25
BRIGHTER_BEHIND = 0.3
#: Above this share of pixels with negative light the measure depends on base_lighting's
#: clamp (the same bound base_lighting's pass threshold puts on it).
NEGATIVE_SHARE = 0.05
#: A face is judged on its own (a mistake confined to one face, a tangent frame wrong only
#: there, would be diluted by the faces that are right) where this many of its pixels count,
#: over all poses ...
FACE_PIXELS = 300
#: ... and the template's residual there is at least this share of its mean (a face with no
#: relief to show under any light says nothing).
FACE_CONTRAST = 0.25


def _residual(
    ev: Evidence, renders: RenderSet, pose: Pose, model: str, use: tuple[str, ...] = USE
) -> np.ndarray:
    """Per covered pixel: the absolute colour the fit to ``model`` leaves over, at the
    relief's scale; NaN where a highlight is (left out) or among the largest (1 - KEEP)."""
    cov = ev.covered(pose)
    coef, obs, fitted = _nm.fit(ev, renders, "diffuse", pose, model, use)
    if _lit_from_behind(ev, coef, pose, model, use):
        # light only where the right normal faces away is no diffuse law of that normal (a
        # negated normal): the shading must be explained without the side turned away
        use = tuple(u for u in use if u not in _nm.BACK_HINGES)
        _, obs, fitted = _nm.fit(ev, renders, "diffuse", pose, model, use)
    out = np.full(len(obs), np.nan, np.float32)
    if not len(obs):
        return out
    res = np.zeros(cov.shape, np.float32)
    res[cov] = (obs - fitted).mean(axis=-1)
    smooth = np.abs(metrics.blur_masked(res, cov, RELIEF_SIGMA_PX)[cov])
    outside = np.flatnonzero(~_nm.highlight_pixels(ev, pose, cov, RELIEF_HIGHLIGHT))
    if not len(outside):
        return out
    k = max(1, int(KEEP * len(outside)))
    kept = outside[np.argpartition(smooth[outside], k - 1)[:k]] if k < len(outside) else outside
    out[kept] = smooth[kept]
    return out


def _lit_from_behind(
    ev: Evidence, coef: np.ndarray, pose: Pose, model: str, use: tuple[str, ...]
) -> bool:
    """Whether the fit lights the side of the right normal turned away from the light more
    than BRIGHTER_BEHIND of the light its front gets: half-Lambert and wrap lighting darken
    towards the back (their back hinges weigh less than nothing), a negated normal lights it."""
    back = [i for i, u in enumerate(use) if u in _nm.BACK_HINGES]
    unclamped = _nm.lambert(ev, pose)
    if not back or unclamped is None:
        return False
    terms = _nm.hinges(ev, model, pose)
    behind = sum(coef[:, i][None, :] * terms[use[i]] for i in back)  # (covered px, 3)
    away = unclamped < -BEHIND_NL
    front = unclamped > BEHIND_NL
    if away.sum() < FACE_PIXELS // 10 or not front.any():
        return False
    d = _nm.bases(ev, model, "diffuse", pose)["D"]
    scale = float(d[front].mean())
    return scale > 1e-4 and float(np.asarray(behind)[away].mean()) > BRIGHTER_BEHIND * scale


def _sums(ev: Evidence, res: dict[str, np.ndarray]) -> tuple[float, np.ndarray]:
    """The sum over poses of each pose's mean residual, and per face the sum of residuals
    and of pixels counted."""
    total = 0.0
    per_face = np.zeros((2, len(_nm.FACE_NAMES)))
    for pose in ev.canonical:
        r = res[pose.name]
        ok = ~np.isnan(r)
        if ok.any():
            total += float(r[ok].mean())
            f = _nm.faces(ev, pose)[ok]
            per_face[0] += np.bincount(f, weights=r[ok], minlength=len(_nm.FACE_NAMES))
            per_face[1] += np.bincount(f, minlength=len(_nm.FACE_NAMES))
    return total, per_face


def _models(ev: Evidence) -> list[str]:
    """One reference suffices: the models differ only in the highlight, whose pixels are left
    out (a specular term left in with a constant is the specular check's business); its
    readings count too (texelFetch shades each texel flat)."""
    first = next(iter(ev.refs))
    return [first, *(n for n in ev.readings if n.startswith(f"{first}, "))]


def judge(ev: Evidence, model: str, use: tuple[str, ...] = USE) -> tuple[float, float, int]:
    """The student's residual against ``model`` fitted with the terms ``use``, relative to the
    template's: (the value: overall or the worst judged face's, the overall one, that face),
    once per student."""
    key = ("nm_judge", model, use)
    if key in ev.cache:
        found: tuple[float, float, int] = ev.cache[key]
        return found
    first = next(iter(ev.refs))

    def template() -> tuple[float, np.ndarray]:
        return _sums(ev, {p.name: _residual(ev, ev.template, p, first) for p in ev.canonical})

    err_t, faces_t = ev.once(("nm_template_residual",), template)
    mean_t = faces_t[0] / np.maximum(faces_t[1], 1)
    overall_t = faces_t[0].sum() / max(faces_t[1].sum(), 1)
    judged = (faces_t[1] >= FACE_PIXELS) & (mean_t >= FACE_CONTRAST * overall_t)
    res = {p.name: _residual(ev, ev.student, p, model, use) for p in ev.canonical}
    err_s, faces_s = _sums(ev, res)
    mean_s = faces_s[0] / np.maximum(faces_s[1], 1)
    ratios = np.where(judged, mean_s / np.maximum(mean_t, 1e-12), 0.0)
    worst = int(np.argmax(ratios))
    overall = metrics.ratio(err_s, err_t)
    ev.cache[key] = out = (max(overall, float(ratios[worst])), overall, worst)
    return out


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    results = {}
    for model in _models(ev):
        results[model] = judge(ev, model)
        if results[model][0] <= 0.5 * params["pass"]:
            break  # clearly the reference's shading: the readings cannot do better enough
    if min(r[0] for r in results.values()) > params["pass"]:  # a light that falls off?
        first_model = _models(ev)[0]
        results[f"{first_model}{FALLOFF_MARK}"] = judge(ev, first_model, USE_FALLOFF)
    model_used = min(results, key=lambda m: results[m][0])
    value, overall, worst = results[model_used]
    face = _nm.FACE_NAMES[worst]
    if value <= params["pass"]:
        msg = f"diffuse shading matches the reference (error {value:.3f} of the template's)"
    elif overall <= params["pass"]:
        msg = (
            f"diffuse shading differs from the reference on the {face} face (error {value:.2f} "
            f"of the template's there) and matches it elsewhere: on that face only, the "
            f"normal map is not used or its tangent frame is wrong"
        )
    elif 0.8 <= value <= 1.25:
        msg = (
            f"diffuse shading is as far from the reference as the template's ({value:.2f}): "
            "the normal map does not seem to be used"
        )
    else:
        msg = f"diffuse shading differs from the reference: error {value:.2f} of the template's"
    # the fit's Lambert factor is clamped at 0: an unclamped one (negative light, base_lighting
    # reports it) leaves residuals on every face turned away, whatever the normal
    negative = _nm.negative_light(ev)[0] > NEGATIVE_SHARE
    return Measure(
        value,
        msg,
        {
            "reference": model_used.removesuffix(FALLOFF_MARK),
            "falloff": model_used.endswith(FALLOFF_MARK),
            "overall": round(overall, 4),
            "worst_face": face,
        },
        needs=("base_lighting",) if negative else (),
    )
