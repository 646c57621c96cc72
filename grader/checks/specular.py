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
SCALED_HINT = (
    "Use the uniform shininess itself as the exponent, not a multiple of it: "
    "pow(max(dot(n, h), 0.0), shininess) (Blinn-Phong) or "
    "pow(max(dot(reflect(-l, n), v), 0.0), shininess) (Phong); both are accepted as they are."
)
#: A highlight that grows with the exponent on this share of the lit surface has a base of
#: pow() above 1 there (the reference's shrinks everywhere).
GROWS_SHARE = 0.01
#: The known mistake of a highlight multiplied by the texture (found by its shape).
TINTED = "specular-times-albedo"
TINTED_HINT = (
    "The highlight is the light's colour, not the surface's: add kSpecular * pow(..) * "
    "lightColor to albedo * (ambient + diffuse) light, not inside texture * (ambient + diffuse "
    "+ specular)."
)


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


def view_is_the_cause(ev: Evidence) -> bool:
    """Whether a wrong highlight is specular_view_dependent's to explain: it stays put on the
    surface whatever the camera, and no cause in its lobe (a scaled exponent, a tint; a broad
    lobe changes little between views too) explains it. Both checks ask, so that exactly one
    of them needs the other."""
    key = ("view_is_the_cause",)
    if key not in ev.cache:
        ev.cache[key] = lobe_cause(ev) is None and stays_put(ev)
    return bool(ev.cache[key])


def stays_put(ev: Evidence) -> bool:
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


def lobe_cause(ev: Evidence) -> tuple[str, float, str] | None:
    """What makes a highlight of the right formula differ, measured on its shape: ("scale", k,
    model) when one reference model's lobe to the power k is the student's highlight
    (``pow(.., 4 * shininess)``: 4), ("tinted", 1, model) when that lobe times the surface's
    colour is (the highlight multiplied by the texture); None when neither explains it far
    better than the lobe as it is. Fitted on the specular-only render at the default
    shininess, on the points the reference lights, with the ambient and diffuse light a
    constant of the student's may leave in."""
    key = ("lobe_cause",)
    if key not in ev.cache:
        ev.cache[key] = _lobe_cause(ev)
    found: tuple[str, float, str] | None = ev.cache[key]
    return found


def _lobe_cause(ev: Evidence) -> tuple[str, float, str] | None:
    fits: list[tuple[float, str, float, str]] = []  # (error, cause, scale, model)
    for name in ev.refs:
        ys = []
        for pose in ev.canonical:
            sp = _split(ev, name, "specular", pose)
            if len(sp["lit"]):
                img = metrics.finite(ev.student.at("specular", pose))[..., :3][ev.covered(pose)]
                ys.append(img[sp["lit"]] @ metrics.LUMA)
        if not ys:
            return None
        t, lobe, size, pick = ev.once(("lobe_terms", name), lambda name=name: _lobe_terms(ev, name))
        y = np.concatenate(ys).astype(np.float64)[pick]
        fits += [(_lobe_error(y, t, lobe**k) / size, "scale", k, name) for k in SCALES]
        fits.append((_lobe_error(y, t, lobe * t[:, 3]) / size, "tinted", 1.0, name))
    err, cause, k, model = min(fits)
    as_it_is = min(f[0] for f in fits if f[1] == "scale" and f[2] == 1.0)
    if (cause, k) == ("scale", 1.0) or err > SHARPNESS_FITS or err >= SHARPNESS_BETTER * as_it_is:
        return None
    return cause, k, model


#: lobe_cause fits at most this many of the lit points (evenly spread): 18 fits per student.
LOBE_POINTS = 6000


def _lobe_terms(ev: Evidence, name: str) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """The reference side of lobe_cause, once per Grader: its ambient, diffuse and specular
    luminance and the albedo's on the points it lights, (points, 4); its lobe without
    kSpecular and the light (0..1); the highlight's mean size; which of the lit points are
    fitted (LOBE_POINTS)."""
    ks = float(ev.uniform("specular", "kSpecular"))
    light = float(np.asarray(ev.uniform("specular", "lightColor"), np.float32) @ metrics.LUMA)
    terms = []
    for pose in ev.canonical:
        sp = _split(ev, name, "specular", pose)
        if not len(sp["lit"]):
            continue
        b = _nm.bases(ev, name, "specular", pose)
        albedo = metrics.luminance(ev.albedo(pose))[ev.covered(pose)][sp["lit"]]
        lum = [b[k][sp["lit"]] @ metrics.LUMA for k in "ADS"]
        terms.append(np.stack([*lum, albedo], axis=1))
    t = np.concatenate(terms).astype(np.float64)
    pick = np.linspace(0, len(t) - 1, min(len(t), LOBE_POINTS)).astype(np.int64)
    size = max(float(np.abs(t[:, 2]).mean()), 1e-6)
    t = t[pick]
    lobe = np.clip(t[:, 2] / max(ks * light, 1e-6), 0.0, 1.0)
    return t, lobe, size, pick


def _grows_with_exponent(ev: Evidence) -> float:
    """The share of the lit surface where the highlight grows when shininess does (variant
    specular_sharp against specular): pow() of a base of at most 1 only shrinks, whatever
    constants the shader uses, so a growing highlight has a base above 1."""
    grows = total = 0
    for pose in ev.canonical:
        lit = _nm.lit_mask(ev, pose)
        base = metrics.finite(ev.student.at("specular", pose))[..., :3].max(axis=-1)[lit]
        sharp = metrics.finite(ev.student.at("specular_sharp", pose))[..., :3].max(axis=-1)[lit]
        grows += int((sharp > 1.05 * base + 1e-3).sum())
        total += int(lit.sum())
    return grows / total if total else 0.0


def _lobe_error(y: np.ndarray, terms: np.ndarray, lobe: np.ndarray) -> float:
    """Mean absolute error of y fitted as ambient + diffuse + a weight of ``lobe`` (least
    squares through the 3 x 3 normal equations: many fits of one student)."""
    x = np.stack([terms[:, 0], terms[:, 1], lobe], axis=1)
    gram = x.T @ x
    coef = np.linalg.solve(gram + 1e-9 * np.trace(gram) * np.eye(3), x.T @ y)
    return float(np.abs(x @ coef - y).mean())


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
    tinted = False
    found = max(w1) >= 0.1 or max(w2) >= 0.1
    use = responses(ev)
    ignored: tuple[str, ...] = ()
    if found or max(use.values()) > IGNORED:  # a highlight that ignores what it ignores
        ignored = tuple(u for u, x in use.items() if x < IGNORED)
    # the highlight's shape follows the normal: when that is wrong, the failure is normal_map's
    # (a normal that is not decoded can also leave no highlight at all)
    needs: tuple[str, ...] = ("normal_map",)
    cause = lobe_cause(ev) if value > params["pass"] and found else None
    if value > params["pass"] and found and view_is_the_cause(ev):
        # a highlight fixed on the surface whatever the camera: the view vector is constant,
        # which also gives it another shape; the cause is specular_view_dependent's to name
        needs = ("normal_map", "specular_view_dependent")
    if value <= params["pass"]:
        msg = f"specular term matches {reference_phrase(best)} (error {value:.3f})"
    elif not found:
        msg = "no specular highlight found (its fitted strength is below 10 % of the reference's)"
    elif (grows := _grows_with_exponent(ev)) >= GROWS_SHARE:
        msg = (
            f"the highlight grows when shininess does on {grows:.0%} of the lit surface: the "
            "base of pow() is above 1 there (a vector not normalized: h = normalize(l + v), n, "
            "r or v)"
        )
        hint = (
            "Normalize every vector the highlight uses: h = normalize(l + v) (or r = reflect(-l, "
            "n)) with n, l and v normalized, so that dot(n, h) is at most 1."
        )
    elif cause is not None and cause[0] == "tinted":
        msg = (
            f"the highlight has the shape of {reference_phrase(cause[2])}'s term times the "
            "surface's colour: the specular term is multiplied by the texture"
        )
        hint = TINTED_HINT
        tinted = True
    elif cause is not None:
        # the lobe's shape is measured on the student's render alone: it explains the error
        # whatever the camera (a broad lobe also changes little between views, which is not
        # a view vector fixed on the surface)
        _, k, model = cause
        sharp = f"{k:.3g} times as sharp" if k > 1 else f"{1 / k:.3g} times as broad"
        msg = (
            f"the highlight has the shape of {reference_phrase(model)}'s term with another "
            f"exponent: it is {sharp} as pow(.., shininess) makes it, as pow(.., {k:.3g} * "
            "shininess) would be"
        )
        hint = SCALED_HINT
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
        if use["kSpecular"] > IGNORED and abs(np.mean(w1) - np.mean(w2)) < 0.15 * max(
            abs(np.mean(w1)), 1e-6
        ):
            # kSpecular is used and the highlight is off by the same factor at both values:
            # a factor of the shader's own, which scales the other terms too (base_lighting)
            msg += ": it follows kSpecular, so a factor of your own scales it"
            hint = (
                "Leave factors of your own off the highlight: kSpecular * pow(.., shininess) * "
                "lightColor alone (no attenuation, no light strength of your own)."
            )
            needs = ("normal_map", "base_lighting")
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
        findings=tuple(RESPONSES[u][1] for u in ignored) + (TINTED,) * tinted,
        refutes=("specular-missing",) if found else (),
    )
