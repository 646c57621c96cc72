"""Shared measures of the normal-mapping checks (not a check itself)."""

from __future__ import annotations

import numpy as np

from grader import geometry, metrics, tone
from grader.checks import Evidence, RenderSet
from grader.scene import Pose

SHADING_LIT = 0.05  # reference shading max(n.l, 0) above which a pixel counts as lit


def shading(ev: Evidence, renders: RenderSet, pose: Pose) -> np.ndarray:
    """The diffuse factor max(n.l, 0) a shader applied: (diffuse - ambient) / (kD * albedo * light)."""
    key = ("shading", id(renders), pose.name)
    store = ev.cache if renders is ev.student else ev.fixed  # references and template: once
    if key not in store:
        d = (
            metrics.finite(renders.at("diffuse", pose))[..., :3]
            - metrics.finite(renders.at("ambient", pose))[..., :3]
        )
        light = np.array(ev.uniform("diffuse", "lightColor"), np.float32)
        base = ev.albedo(pose) * ev.uniform("diffuse", "kDiffuse") * light
        lum_base = base @ metrics.LUMA
        s = np.where(lum_base > 1e-3, (d @ metrics.LUMA) / np.maximum(lum_base, 1e-3), 0.0)
        store[key] = np.asarray(s, np.float32)
    return np.asarray(store[key])


def distance(ev: Evidence, pose: Pose) -> np.ndarray:
    """Each covered pixel's distance from the pose's light (the G-buffer's world position)."""

    def make() -> np.ndarray:
        at = ev.gbuffer[pose.name][..., :3][ev.covered(pose)]
        light = np.array(pose.light, np.float32)
        return np.asarray(np.linalg.norm(at - light[None], axis=-1), np.float32)

    return np.asarray(ev.once(("distance", pose.name), make))


def lambert(ev: Evidence, pose: Pose) -> np.ndarray | None:
    """The right normal's n.l, unclamped, on the covered pixels (the first reference's
    "lambert" analysis); None without it."""
    found = ev.analyses.get("lambert", {}).get(pose.name)
    return None if found is None else np.asarray(metrics.finite(found)[ev.covered(pose)])


def lit_mask(ev: Evidence, pose: Pose) -> np.ndarray:
    """Pixels the reference lights directly (bumped n.l > SHADING_LIT) on the cube."""
    ref = next(iter(ev.refs.values()))
    return np.asarray(
        ev.once(
            ("lit", pose.name), lambda: ev.covered(pose) & (shading(ev, ref, pose) > SHADING_LIT)
        )
    )


#: A colour channel below this is negative light (a dot product not clamped), not rounding.
NEGATIVE = -0.01


def negative_light(ev: Evidence) -> tuple[float, float, str]:
    """The largest share of the cube's pixels with a colour below zero in any of the student's
    renders (stress poses included), the lowest value, and where: light cannot be negative,
    and the display clamps it to black, so no comparison of shapes notices it."""
    key = ("negative_light",)
    if key not in ev.cache:
        share, low, where = 0.0, 0.0, ""
        for (variant, pose_name), img in ev.shown.items():
            if float(img[..., :3].min()) >= 0.0:  # nothing below zero (False for NaN)
                continue
            cov = ev.gbuffer[pose_name][..., 3] > 0.5
            px = metrics.finite(img)[..., :3][cov].min(axis=-1)
            if not len(px):
                continue
            s = float((px < NEGATIVE).mean())
            if s > share:
                share, where = s, f"pose {pose_name}, {variant} render"
            low = min(low, float(px.min()))
        ev.cache[key] = (share, low, where)
    share, low, where = ev.cache[key]
    return float(share), float(low), str(where)


FACE_NAMES = ("-x", "+x", "-y", "+y", "-z", "+z")


def faces(ev: Evidence, pose: Pose) -> np.ndarray:
    """The cube face (an index into FACE_NAMES) of each covered pixel: the axis along which
    the surface point lies farthest out, in the cube's own frame."""

    def make() -> np.ndarray:
        rot = geometry.rotation(ev.scene.objects[0].rotation)[:3, :3]
        p = ev.gbuffer[pose.name][..., :3][ev.covered(pose)].astype(np.float64) @ rot
        axis = np.argmax(np.abs(p), axis=-1)
        positive = np.take_along_axis(p, axis[:, None], axis=-1)[:, 0] > 0
        return np.asarray(2 * axis + positive, np.int8)

    return np.asarray(ev.once(("faces", pose.name), make))


def highlight_pixels(ev: Evidence, pose: Pose, cov: np.ndarray, threshold: float) -> np.ndarray:
    """Covered pixels (as a mask over them) that a highlight of either model may reach: where
    its specular exceeds ``threshold``, grown by two pixels."""

    def make() -> np.ndarray:
        spec = np.zeros(int(cov.sum()), bool)
        for ref in ev.refs.values():
            for v in ("specular", "specular2"):
                s = metrics.finite(ref.at(v, pose))[..., :3][cov].max(axis=-1)
                spec |= s > threshold
        # a student's own (broader) shininess reaches a little further: grow by two pixels
        img = np.zeros(cov.shape, bool)
        img[cov] = spec
        return np.asarray(metrics.dilate(img, 2)[cov])

    return np.asarray(ev.once(("highlight", pose.name, threshold), make))


# -- the student's image as a sum of the reference's terms --------------------------------------
#
# A student may write their own weights (0.7 * diff), ignore lightColor, or leave a term in the
# render that a uniform was meant to switch off. Checks of one term must not fail for that: they
# fit the student's render, per colour channel, as a weighted sum of the reference's terms
# (ambient A, diffuse D, specular S, and the bumped Lambert factor without the texture L) and
# judge the term's SHAPE by what the fit leaves over; the weights themselves are
# base_lighting's and specular's business, read from the fitted coefficients.

BASES = ("A", "D", "S", "L")
#: Knots of hinge terms albedo * max(t - n.l, 0) of the reference's Lambert factor: with A and
#: D they span albedo * g(n.l) for any piecewise-linear g with these knots, so a diffuse law
#: of the student's own that is still a function of the right normal's n.l (a floor
#: max(n.l, 0.15) standing in for the ambient, a softened terminator) is not a wrong normal.
HINGE_KNOTS = (0.05, 0.1, 0.2, 0.3, 0.5, 0.7)
#: ... and albedo * max(-n.l - u, 0) of the right normal's n.l unclamped (the first
#: reference's "lambert" analysis), where it faces away from the light: a diffuse law that
#: lights that side too (half-Lambert n.l * 0.5 + 0.5, wrap lighting) is also still a
#: function of the right normal.
BACK_KNOTS = (0.0, 0.25, 0.5)
BACK_HINGES = tuple(f"B{u:g}" for u in BACK_KNOTS)
HINGES = tuple(f"H{t:g}" for t in HINGE_KNOTS) + BACK_HINGES
#: The diffuse term under a light that falls off with the distance d (d0/d and (d0/d)^2, d0
#: the pose's mean distance), for a fit that allows an attenuation of the student's own.
FALLOFF = ("F1", "F2")


def bases(ev: Evidence, ref_name: str, variant: str, pose: Pose) -> dict[str, np.ndarray]:
    """The reference's terms at a pose as (covered pixels, 3) arrays; S is the specular term
    of the variant's own kSpecular/shininess/light (specular2 has others)."""

    def make() -> dict[str, np.ndarray]:
        ref = ev.reference(ref_name)
        cov = ev.covered(pose)

        def px(img: np.ndarray) -> np.ndarray:
            return np.asarray(metrics.finite(img)[..., :3][cov], np.float32)

        a = px(ref.at("ambient", pose))
        d = px(ref.at("diffuse", pose)) - a
        s = px(ref.at("specular2" if variant == "specular2" else "specular", pose))
        alb = np.maximum(ev.albedo(pose)[cov], 1e-3)
        lam = d / alb * float(np.mean(alb))  # the bumped Lambert factor, texture divided out
        return {"A": a, "D": d, "S": s, "L": lam}

    return dict(ev.once(("bases", ref_name, variant == "specular2", pose.name), make))


def hinges(ev: Evidence, ref_name: str, pose: Pose) -> dict[str, np.ndarray]:
    """The HINGES terms of a reference at a pose, (covered pixels, 3) arrays like bases'
    (they do not depend on the variant: the Lambert factor is the diffuse render's)."""

    def make() -> dict[str, np.ndarray]:
        cov = ev.covered(pose)
        alb = np.maximum(ev.albedo(pose)[cov], 1e-3)
        nl = shading(ev, ev.reference(ref_name), pose)[cov][:, None]
        out = {f"H{t:g}": alb * np.maximum(t - nl, 0.0) for t in HINGE_KNOTS}
        unclamped = lambert(ev, pose)
        for u in BACK_KNOTS:  # without the analysis (an older kit): no such term (weight 0)
            out[f"B{u:g}"] = (
                alb * np.maximum(-unclamped[:, None] - u, 0.0)
                if unclamped is not None
                else np.zeros_like(alb)
            )
        return out

    return dict(ev.once(("hinges", ref_name, pose.name), make))


def falloff_terms(ev: Evidence, ref_name: str, pose: Pose) -> dict[str, np.ndarray]:
    """The FALLOFF terms of a reference at a pose: its diffuse term times (d0/d)^k."""

    def make() -> dict[str, np.ndarray]:
        d = distance(ev, pose)
        rel = d / max(float(np.mean(d)), 1e-6)
        diffuse = bases(ev, ref_name, "diffuse", pose)["D"]
        return {name: diffuse / (rel**k)[:, None] for k, name in enumerate(FALLOFF, start=1)}

    return dict(ev.once(("falloff", ref_name, pose.name), make))


def _design(
    ev: Evidence, ref_name: str, variant: str, pose: Pose, use: tuple[str, ...], lit_only: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The fit's reference side, made once per Grader: the terms as (3, pixels, k), the
    inverse normal matrices (3, k, k) and the terms on the pixels fitted (all covered pixels,
    or only the lit ones)."""

    def make() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        b = bases(ev, ref_name, variant, pose)
        if set(use) & set(HINGES):
            b |= hinges(ev, ref_name, pose)
        if set(use) & set(FALLOFF):
            b |= falloff_terms(ev, ref_name, pose)
        x = np.stack([b[k].T for k in use], axis=-1).astype(np.float64)  # (3, n, k)
        sel = lit_mask(ev, pose)[ev.covered(pose)] if lit_only else np.ones(x.shape[1], bool)
        xs = np.ascontiguousarray(x[:, sel]) if lit_only else x
        gram = np.matmul(xs.transpose(0, 2, 1), xs)  # batched (3, k, k), through BLAS
        # a term that is 0 at this pose (no highlight in view) leaves the matrix singular:
        # a small ridge keeps its weight at 0 instead of making it up
        ridge = 1e-9 * np.maximum(np.trace(gram, axis1=1, axis2=2), 1e-12)[:, None, None]
        inv = np.linalg.inv(gram + ridge * np.eye(len(use))[None])
        return x, inv, xs, sel

    key = ("design", ref_name, variant == "specular2", pose.name, use, lit_only)
    x, inv, xs, sel = ev.once(key, make)
    return x, inv, xs, sel


def fit(
    ev: Evidence,
    renders: RenderSet,
    variant: str,
    pose: Pose,
    ref_name: str,
    use: tuple[str, ...] = BASES,
    *,
    lit_only: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least squares per channel: (coefficients (3, len(use)), observed, fitted) over the
    covered pixels; the coefficients are fitted on the lit pixels only with ``lit_only``."""
    x, inv, xs, sel = _design(ev, ref_name, variant, pose, use, lit_only)
    key = ("covered_px", id(renders), variant, pose.name)
    if key not in ev.cache:
        img = metrics.finite(renders.at(variant, pose))[..., :3][ev.covered(pose)]
        ev.cache[key] = np.asarray(img, np.float64)
    obs = ev.cache[key]
    if not len(obs):
        return np.zeros((3, len(use))), obs, obs
    sub_key = (*key, "lit") if lit_only else key
    if sub_key not in ev.cache:
        ev.cache[sub_key] = np.ascontiguousarray(obs[sel])
    y = ev.cache[sub_key]  # (n, 3)
    xty = np.matmul(xs.transpose(0, 2, 1), y.T[:, :, None])[..., 0]  # (3, k)
    coef = np.matmul(inv, xty[:, :, None])[..., 0]
    fitted = np.matmul(x, coef[:, :, None])[..., 0].T  # (n, 3)
    return coef, obs, fitted


#: The student's renders the output curve is estimated from, each with the reference's terms
#: that make it, and whether it decides that there is a curve: the full render spans the
#: light's range, the ambient and the highlight alone its dark end, where a gamma curve bends
#: most and the other shininess of the specular check's second render is read. The highlight
#: alone does not decide: there a shininess of the student's own is a power curve too.
TONE_TERMS = {
    "full": (("A", "D", "S", "L"), True),
    "ambient": (("A",), True),
    "specular": (("S",), False),
}


def tone_curve(ev: Evidence) -> tone.ToneCurve | None:
    """The student's output curve (see grader.tone), from their renders at the canonical poses
    against the reference's terms (both references' highlights: either model may be the
    student's)."""
    names = list(ev.refs)

    def make() -> tuple[
        list[tuple[str, str, np.ndarray]], list[np.ndarray], list[list[np.ndarray]], list[bool]
    ]:
        where, designs, decides = [], [], []
        references: list[list[np.ndarray]] = [[] for _ in names]
        for variant, (use, decide) in TONE_TERMS.items():
            for pose in ev.canonical:
                cov = np.flatnonzero(ev.covered(pose).ravel())
                step = max(1, len(cov) // tone.SAMPLE)
                pick = cov[::step]  # the pixels the fit uses
                terms = [bases(ev, n, variant, pose) for n in names]
                cols = [t[k][::step] for k in use for t in (terms if k == "S" else terms[:1])]
                designs.append(np.stack([c.T for c in cols], axis=-1).astype(np.float64))
                for renders, name in zip(references, names, strict=True):
                    img = metrics.finite(ev.refs[name].at(variant, pose))[..., :3]
                    renders.append(img.reshape(-1, 3)[pick].astype(np.float64))
                where.append((variant, pose.name, pick))  # names: kept on disk (arraystore)
                decides.append(decide)
        return where, designs, references, decides

    where, designs, references, decides = ev.once(("tone_terms",), make)
    observed = [
        metrics.finite(ev.student.at(variant, pose))[..., :3].reshape(-1, 3)[pick]
        for variant, pose, pick in where
    ]
    return tone.estimate(observed, designs, references, decides)
