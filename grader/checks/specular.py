"""specular: a Phong or Blinn-Phong term with kSpecular, shininess and lightColor.

The specular-only renders (kAmbient = kDiffuse = 0) at the default and at another kSpecular,
shininess and light colour are fitted, per colour channel, as a weighted sum of the reference's
terms (see _nm.fit), so that ambient or diffuse light the student left in (constants in place
of kAmbient or kDiffuse) is absorbed and does not read as a wrong highlight. Then:
- shape: what the fit leaves over, relative to the reference's highlight, on the pixels the
  reference lights directly; on pixels facing away from the light both the gated (0) and the
  ungated term are accepted, per pixel whichever is closer;
- strength: the fitted weight of the reference's highlight, per channel, must be 1 in both
  settings; a constant kSpecular, shininess or light colour of the student's own shows there.
The better of the two reference models (Phong, Blinn-Phong) counts, or where neither passes,
the best of them under the scene's correct readings (an un-normalised normal, texelFetch).
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, _nm, reference_phrase
from grader.scene import Pose

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "Specular term"
HINT = (
    "Add kSpecular * pow(max(dot(n, h), 0.0), shininess) * lightColor with h = normalize(l + v) "
    "(Blinn-Phong), or kSpecular * pow(max(dot(reflect(-l, n), v), 0.0), shininess) * lightColor "
    "(Phong); use the uniforms, not constants."
)
HINT_HLSL = (
    "Add kSpecular * pow(saturate(dot(n, h)), shininess) * lightColor with h = normalize(l + v) "
    "(Blinn-Phong), or kSpecular * pow(saturate(dot(reflect(-l, n), v)), shininess) * lightColor "
    "(Phong); use the globals, not constants."
)
VARIANTS = ("specular", "specular2")
#: A strength off by 25 % fails like a shape off by 8 %: strength errors count a third.
STRENGTH_WEIGHT = 1.0 / 3.0
USE = ("A", "D", "S")
#: A pose's own highlight strength is judged where its highlight is at least this share of
#: the poses' mean size (a sliver of highlight gives a noisy weight).
POSE_FAIR = 0.25
#: The uniforms whose use is measured directly: the variant that changes only that uniform
#: in "specular", and the known mistake of not using it.
RESPONSES = {
    "kSpecular": ("specular_half", "specular-without-kspecular"),
    "shininess": ("specular_sharp", "shininess-ignored"),
}
RESPONSE_HINTS = {
    "kSpecular": "Multiply the highlight by the uniform kSpecular (not a constant of your own).",
    "shininess": "Use the uniform shininess as the exponent: pow(max(dot(n, h), 0.0), shininess).",
}
#: Changing a uniform changes the student's render by less than this share of the reference's
#: change: the shader does not use it (a constant changes it by exactly 0; a student's own
#: highlight that uses it changes it by a share near its own strength).
IGNORED = 0.05


def responses(ev: Evidence) -> dict[str, float]:
    """How much the student's specular-only render changes when one uniform changes, as a
    share of how much the reference's does. Constants of the student's own, a wrong normal or
    view vector are the same in both renders and cancel, so this measures only the use."""
    ref = next(iter(ev.refs.values()))

    def change(renders: Any, variant: str) -> float:
        total = 0.0
        for pose in ev.canonical:
            a = metrics.finite(renders.at("specular", pose))[..., :3]
            b = metrics.finite(renders.at(variant, pose))[..., :3]
            total += float(np.abs(a - b)[ev.covered(pose)].sum(dtype=np.float64))
        return total

    out = {}
    for uniform, (variant, _) in RESPONSES.items():
        theirs = ev.once(("response", variant), lambda variant=variant: change(ref, variant))
        out[uniform] = change(ev.student, variant) / max(theirs, 1e-12)
    return out


def _split(ev: Evidence, name: str, variant: str, pose: Pose) -> dict[str, Any]:
    """The reference side of one pose, once per Grader: where the reference lights the surface
    (as indices into the covered pixels) and its highlight there and elsewhere."""

    def make() -> dict[str, Any]:
        lit = _nm.lit_mask(ev, pose)[ev.covered(pose)]
        s = _nm.bases(ev, name, variant, pose)["S"]
        return {
            "lit": np.flatnonzero(lit),
            "unlit": np.flatnonzero(~lit),
            "s_unlit": np.ascontiguousarray(s[~lit]),
            "mag": float(np.abs(s[lit]).mean()) if lit.any() else 0.0,
        }

    return dict(ev.once(("spec_split", name, variant, pose.name), make))


def _model(ev: Evidence, name: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for variant in VARIANTS:
        err = mag = unlit_err = 0.0
        weights = []
        per_pose: list[tuple[float, float, int]] = []  # (mean weight, highlight size, pose)
        for i, pose in enumerate(ev.canonical):
            sp = _split(ev, name, variant, pose)
            if not len(sp["lit"]):
                continue
            coef, obs, fitted = _nm.fit(ev, ev.student, variant, pose, name, USE, lit_only=True)
            weights.append(coef[:, 2] * sp["mag"])
            per_pose.append((float(coef[:, 2].mean()), sp["mag"], i))
            err += float(np.abs(obs[sp["lit"]] - fitted[sp["lit"]]).mean())
            mag += sp["mag"]
            if len(sp["unlit"]):  # facing away from the light: zero (gated) or the ungated term
                o, f = obs[sp["unlit"]], fitted[sp["unlit"]]
                without = f - coef[:, 2][None, :] * sp["s_unlit"]
                unlit_err += float(np.minimum(np.abs(o - f), np.abs(o - without)).mean())
        out[variant] = metrics.ratio(err, mag)
        out[f"{variant}_unlit"] = metrics.ratio(unlit_err, mag)
        # the highlight's weight per channel, averaged over poses by the highlight's size
        w = np.sum(weights, axis=0) / mag if weights and mag > 0 else np.zeros(3)
        out[f"{variant}_weight_r"], out[f"{variant}_weight_g"], out[f"{variant}_weight_b"] = (
            float(x) for x in w
        )
        # a highlight dropped at some poses only (on one face) hides in the average: the
        # weakest pose with a highlight of a fair size counts too
        fair = [p for p in per_pose if p[1] >= POSE_FAIR * mag / max(len(per_pose), 1)]
        worst = max(fair, key=lambda p: abs(p[0] - 1.0), default=(1.0, 0.0, -1))
        out[f"{variant}_pose_weight"], out[f"{variant}_pose"] = worst[0], float(worst[2])
    return out


#: The student's specular changes less than this share of the reference's between cameras
#: (the rest is how each view samples the relief within a cell: about 0.4 for a constant v).
STAYS_PUT = 0.5
#: Two views that share fewer surface cells than this say nothing.
MIN_CELLS = 200
#: Surface cells (world units) in which two views' specular values are compared.
CELL = 0.05
#: Exponent scales tried for a highlight of the right formula but another sharpness: the
#: student's lobe as the reference's lobe to this power (pow(x, k * shininess) = pow(x,
#: shininess)^k). A scale is named when it explains the highlight (its error below
#: SHARPNESS_FITS of the highlight) and far better than the scale 1 (SHARPNESS_BETTER of it).
SCALES = (0.25, 1 / 3, 0.5, 2 / 3, 1.0, 1.5, 2.0, 3.0, 4.0)
SHARPNESS_FITS = 0.15
SHARPNESS_BETTER = 0.5


def _cells(ev: Evidence, renders: Any, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """The specular-only render's mean luminance per surface cell (ids sorted), once per
    submission (a pose is in two consecutive pairs)."""
    key = ("spec_cells", id(renders), pose.name)
    if key not in ev.cache:
        ev.cache[key] = _cells_of(ev, renders, pose)
    found: tuple[np.ndarray, np.ndarray] = ev.cache[key]
    return found


def _cells_of(ev: Evidence, renders: Any, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    cov = ev.covered(pose)
    pos = ev.gbuffer[pose.name][..., :3][cov]
    q = np.floor(pos / CELL).astype(np.int64) + (1 << 20)
    ids = (q[:, 0] << 42) | (q[:, 1] << 21) | q[:, 2]
    lum = metrics.finite(renders.at("specular", pose))[..., :3][cov] @ metrics.LUMA
    cells, inverse = np.unique(ids, return_inverse=True)
    sums = np.bincount(inverse, weights=lum, minlength=len(cells))
    counts = np.bincount(inverse, minlength=len(cells))
    return cells, sums / np.maximum(counts, 1)


def _stays_put(ev: Evidence) -> bool:
    """Whether the student's highlight is fixed on the surface whatever the camera: the same
    surface points keep their specular value between cameras of one light, where the
    reference's change (its highlight moves)."""
    name = next(iter(ev.refs))
    groups: dict[tuple[float, ...], list[Pose]] = {}
    for pose in ev.canonical:
        groups.setdefault(pose.light, []).append(pose)
    mine = theirs = 0.0
    for poses in groups.values():
        for a, b in itertools.pairwise(poses):
            (ca, va), (cb, vb) = _cells(ev, ev.student, a), _cells(ev, ev.student, b)
            common, ia, ib = np.intersect1d(ca, cb, return_indices=True)
            if len(common) < MIN_CELLS:
                continue
            mine += float(np.abs(va[ia] - vb[ib]).mean())
            (ra, rva), (rb, rvb) = (
                ev.once(("spec_cells", name, p.name), lambda p=p: _cells_of(ev, ev.refs[name], p))
                for p in (a, b)
            )
            _, ja, jb = np.intersect1d(ra, rb, return_indices=True)
            theirs += float(np.abs(rva[ja] - rvb[jb]).mean()) if len(ja) else 0.0
    return theirs > 0 and mine < STAYS_PUT * theirs


def exponent_scale(ev: Evidence) -> tuple[float, str] | None:
    """The scale of the exponent that makes one reference model's lobe the student's highlight
    (``pow(.., 4 * shininess)``: 4), with that model; None when no scale but 1 explains it.
    Fitted on the specular-only render at the default shininess, on the points the reference
    lights, with the ambient and diffuse light a constant of the student's may leave in."""
    ks = float(ev.uniform("specular", "kSpecular"))
    light = float(np.asarray(ev.uniform("specular", "lightColor"), np.float32) @ metrics.LUMA)
    fits = []  # (error at the best scale, that scale, the model, error at the scale 1)
    for name in ev.refs:
        ys, terms = [], []
        for pose in ev.canonical:
            sp = _split(ev, name, "specular", pose)
            if not len(sp["lit"]):
                continue
            b = _nm.bases(ev, name, "specular", pose)
            img = metrics.finite(ev.student.at("specular", pose))[..., :3][ev.covered(pose)]
            ys.append(img[sp["lit"]] @ metrics.LUMA)
            terms.append(np.stack([b[k][sp["lit"]] @ metrics.LUMA for k in "ADS"], axis=1))
        if not ys:
            return None
        y, t = np.concatenate(ys).astype(np.float64), np.concatenate(terms).astype(np.float64)
        lobe = np.clip(t[:, 2] / max(ks * light, 1e-6), 0.0, 1.0)
        size = max(float(np.abs(t[:, 2]).mean()), 1e-6)
        errors = {}
        for k in SCALES:
            x = np.stack([t[:, 0], t[:, 1], lobe**k], axis=1)
            coef, *_ = np.linalg.lstsq(x, y, rcond=None)
            errors[k] = float(np.abs(x @ coef - y).mean()) / size
        k = min(errors, key=errors.__getitem__)
        fits.append((errors[k], k, name, errors[1.0]))
    error, k, model, at_one = min(fits)
    if k == 1.0 or error > SHARPNESS_FITS or error >= SHARPNESS_BETTER * at_one:
        return None
    return k, model


def _strength(r: dict[str, float], variant: str) -> float:
    return max(
        *(abs(r[f"{variant}_weight_{c}"] - 1.0) for c in "rgb"),
        abs(r[f"{variant}_pose_weight"] - 1.0),
    )


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    def shape(r: dict[str, float]) -> float:
        return max(r[v] for v in (*VARIANTS, *(f"{v}_unlit" for v in VARIANTS)))

    def score(r: dict[str, float]) -> float:
        strength = max(_strength(r, v) for v in VARIANTS)
        return max(shape(r), STRENGTH_WEIGHT * strength)

    results = {name: _model(ev, name) for name in ev.refs}
    if min(score(r) for r in results.values()) > params["pass"]:
        # pow(.., shininess) magnifies a normal 1 % short into a highlight 40 % weaker: code
        # that reads the handout so (an un-normalised normal, texelFetch) is judged as read
        results |= {name: _model(ev, name) for name in ev.readings}
    # equal scores (a strength error of the student's own weighs the same against every
    # model): the model whose shape fits best explains the rest
    best = min(results, key=lambda n: (round(score(results[n]), 6), shape(results[n])))
    r = results[best]
    value = score(r)
    w1 = [r[f"specular_weight_{c}"] for c in "rgb"]
    w2 = [r[f"specular2_weight_{c}"] for c in "rgb"]
    unlit = max(r["specular_unlit"], r["specular2_unlit"])
    hint = None
    found = max(w1) >= 0.1 or max(w2) >= 0.1
    use = responses(ev)
    ignored: tuple[str, ...] = ()
    if found or max(use.values()) > IGNORED:  # a highlight that ignores what it ignores
        ignored = tuple(u for u, x in use.items() if x < IGNORED)
    # the highlight's shape follows the normal: when that is wrong, the failure is normal_map's
    # (a normal that is not decoded can also leave no highlight at all)
    needs: tuple[str, ...] = ("normal_map",)
    scaled = exponent_scale(ev) if value > params["pass"] and found else None
    if scaled is None and value > params["pass"] and found and _stays_put(ev):
        # a highlight fixed on the surface whatever the camera: the view vector is constant,
        # which also gives it another shape; the cause is specular_view_dependent's to name
        needs = ("normal_map", "specular_view_dependent")
    if value <= params["pass"]:
        msg = f"specular term matches {reference_phrase(best)} (error {value:.3f})"
    elif not found:
        msg = "no specular highlight found (its fitted strength is below 10 % of the reference's)"
    elif scaled is not None:
        # the exponent's scale is measured on the student's render alone: the lobe's shape
        # explains the error whatever the camera (a broad lobe also changes little between
        # views, which is not a view vector fixed on the surface)
        k, model = scaled
        sharp = f"{k:.3g} times as sharp" if k > 1 else f"{1 / k:.3g} times as broad"
        msg = (
            f"the highlight has the shape of {reference_phrase(model)}'s term with another "
            f"exponent: it is {sharp} as pow(.., shininess) makes it, as pow(.., {k:.3g} * "
            "shininess) would be"
        )
        hint = (
            "Use the uniform shininess itself as the exponent, not a multiple of it: "
            "pow(max(dot(n, h), 0.0), shininess) (Blinn-Phong) or "
            "pow(max(dot(reflect(-l, n), v), 0.0), shininess) (Phong); both are accepted as "
            "they are."
        )
    elif unlit > params["pass"] and unlit >= max(r["specular"], r["specular2"]):
        msg = (
            f"a highlight appears where the surface faces away from the light (relative error "
            f"{unlit:.2f}); there the term must be 0, or Phong/Blinn-Phong without the n.l test"
        )
    elif max(r["specular"], r["specular2"]) <= params["pass"] and max(w2) - min(w2) > 0.25 * max(
        w2
    ):
        msg = (
            "the highlight has the right shape but not the light's colour (its strength per "
            f"colour channel is {', '.join(f'{x:.2f}' for x in w2)} of the reference's under a "
            "tinted light)"
        )
        hint = "Multiply the specular term by lightColor."
    elif r["specular"] <= params["pass"] < r["specular2"]:
        msg = (
            f"the highlight matches at the default shininess but not at another (relative error "
            f"{r['specular2']:.2f}): shininess is not used as the exponent"
        )
        hint = RESPONSE_HINTS["shininess"]
    elif max(r["specular"], r["specular2"]) <= params["pass"] and (
        max(abs(r[f"{v}_pose_weight"] - 1.0) for v in VARIANTS)
        > max(abs(np.mean(w) - 1.0) for w in (w1, w2)) + 0.1
    ):
        v = max(VARIANTS, key=lambda v: abs(r[f"{v}_pose_weight"] - 1.0))
        pose = ev.canonical[int(r[f"{v}_pose"])]
        msg = (
            f"the highlight is right at some poses but not at {pose.name} (its strength there "
            f"is {round(r[f'{v}_pose_weight'], 2) + 0.0:.2f} of the reference's): the specular term is missing "
            "or different on the faces that pose shows"
        )
        hint = (
            "Compute the specular term the same way on every face: no condition on the face, "
            "the normal or the position around it."
        )
    elif max(r["specular"], r["specular2"]) <= params["pass"]:
        msg = (
            f"the highlight has the right shape but the wrong strength ({np.mean(w1):.2f} of the "
            f"reference's at kSpecular = {ev.uniform('specular', 'kSpecular'):g}, "
            f"{np.mean(w2):.2f} at {ev.uniform('specular2', 'kSpecular'):g})"
        )
        hint = RESPONSE_HINTS["kSpecular"]
    else:
        msg = f"specular term differs from both reference models (best: {best}, error {value:.2f})"
    if ignored and value > params["pass"]:
        # a uniform the highlight ignores is this check's own finding, measured on the
        # student's renders alone: it holds whatever the normal, so it is not normal_map's
        names = " and ".join(ignored)
        msg = (
            f"the highlight does not use {names}: changing {'them' if len(ignored) > 1 else 'it'} "
            f"leaves the highlight as it was; {msg}"
        )
        hint = " ".join(RESPONSE_HINTS[u] for u in ignored)
        needs = ()
    return Measure(
        value,
        msg,
        {
            "reference": best,
            **{f"{u}_response": round(x, 4) for u, x in use.items()},
            **{f"{n}_{k}": round(v, 4) for n, rr in results.items() for k, v in rr.items()},
        },
        hint=hint,
        needs=needs,
        findings=tuple(RESPONSES[u][1] for u in ignored),
    )
