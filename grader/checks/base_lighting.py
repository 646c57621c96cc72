"""base_lighting: ambient and diffuse as in the template, scaling with kAmbient and kDiffuse.

Each measure works on the student's own renders, so none depends on the normal used (that is
normal_map's business) or on the specular term (specular's: the pixels where either reference
model puts a highlight are left out, so a kSpecular the shader ignores does not leak in):
- kDiffuse: setting kDiffuse = 0 must take the diffuse light away;
- ambient: the kDiffuse = kSpecular = 0 render equals kAmbient * albedo (when kDiffuse is
  ignored, on the pixels the light does not reach, where only the ambient term remains);
- scaling: the render with other kAmbient, kDiffuse and a tinted lightColor equals the student's
  own ambient and diffuse terms rescaled by those factors; the fitted factors say which uniform
  is not followed;
- colour: the diffuse term is albedo * lightColor times a scalar (the Lambert factor);
- negative: the share of the cube's pixels with a colour below zero in any render (an
  unclamped n.l), which the display shows as black and no fit of shapes notices;
- tone: an output curve (gamma correction, a tone map: grader.tone) bends all light; every
  other part, and every other check, measures the renders with it undone;
- law: diffuse light where the right normal faces away from the light (half-Lambert, wrap
  lighting), or light taken away there (an unclamped n.l whose negative values a saturate()
  at the end hides from "negative"), against the diffuse light where it faces the light; a
  wrong normal lights there too, so this part relies on normal_map;
- falloff: the light falls off with the distance (an attenuation of the student's own): the
  student's shading is the right normal's once normal_map's fit may also weigh the diffuse
  term by 1/d and 1/d^2 (normal_map.USE_FALLOFF), and not without; the share of the residual
  the falloff explains counts. A wrong normal is not explained by it, so it needs no normal.
The worst one counts.
"""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, _nm, normal_map
from grader.scene import Pose

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "Ambient and diffuse terms"
HINT = (
    "Keep the template's ambient and diffuse terms: kAmbient * albedo + "
    "kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor, with albedo = texture(diffuseMap, uv).rgb."
)
HINT_HLSL = (
    "Keep the template's ambient and diffuse terms: kAmbient * albedo + kDiffuse * "
    "saturate(dot(n, l)) * albedo * lightColor, with albedo = tex2D(diffuseMap, uv).rgb."
)


#: Pixels where either reference model's specular exceeds this are left out; low, because a
#: kSpecular the shader ignores leaves the highlight's faint tail in every render.
HIGHLIGHT = 0.002
#: Below this share of the reference's diffuse light, kDiffuse = 0 took nothing away.
KD_RESPONSE_MIN = 0.5
#: Where the right normal's n.l (unclamped) is below this, the Lambert factor is 0: clearly
#: turned away, so that filtering at the terminator does not count.
AWAY = -0.2
#: The falloff is looked for where normal_map's value without it is above this (the shading
#: is not plainly the right normal's) ...
FALLOFF_LOOKED_FOR = 0.15
#: ... and found where the fit with it leaves at most this share of that value and at most
#: FALLOFF_MATCHES of the template's error: with the falloff the shading is plainly the right
#: normal's (a normal wrong on one face keeps its error there, falloff or not).
FALLOFF_EXPLAINS = 0.5
FALLOFF_MATCHES = 0.2


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    ka, kd = ev.uniform("ambient", "kAmbient"), ev.uniform("diffuse", "kDiffuse")
    ka2, kd2 = ev.uniform("scaled", "kAmbient"), ev.uniform("scaled", "kDiffuse")
    tint = np.array(ev.uniform("scaled", "lightColor"), np.float32) / np.array(
        ev.uniform("diffuse", "lightColor"), np.float32
    )
    ref = next(iter(ev.refs.values()))
    light = np.array(ev.uniform("diffuse", "lightColor"), np.float32)
    sums = dict.fromkeys(
        (
            *("amb_e", "amb_m", "lin_e", "lin_m", "col_e", "col_n"),
            *("law_e", "law_neg", "law_m"),
        ),
        0.0,
    )
    fit_a, fit_d = [], []
    per_pose: list[dict[str, np.ndarray]] = []
    for pose in ev.canonical:

        def reference_side(pose: Pose = pose) -> dict[str, np.ndarray]:
            cov = ev.covered(pose)
            keep = ~_nm.highlight_pixels(ev, pose, cov, HIGHLIGHT)
            rows, cols = np.nonzero(cov)
            at = (rows[keep], cols[keep])  # the covered pixels outside any highlight

            def px(img: np.ndarray) -> np.ndarray:
                return np.asarray(metrics.finite(img)[..., :3][at])

            return {
                "at_r": at[0],
                "at_c": at[1],
                "r_amb": px(ref.at("ambient", pose)),
                "r_dif": px(ref.at("diffuse", pose)),
                "alb": px(ev.albedo(pose)) * light,
                "unlit": np.asarray(~_nm.lit_mask(ev, pose)[at]),
                "away": _away(ev, pose, keep),
                "dist": _nm.distance(ev, pose)[keep],
            }

        f = ev.once(("base_px", pose.name), reference_side)
        at = (f["at_r"], f["at_c"])

        def px(img: np.ndarray, at: tuple[np.ndarray, np.ndarray] = at) -> np.ndarray:
            return np.asarray(metrics.finite(img)[..., :3][at])

        per_pose.append(
            {
                "s_amb": px(ev.student.at("ambient", pose)),
                "s_dif": px(ev.student.at("diffuse", pose)),
                "s_sc": px(ev.student.at("scaled", pose)),
                **{k: f[k] for k in ("r_amb", "r_dif", "alb", "unlit", "away", "dist")},
            }
        )
    # kDiffuse = 0 takes light away when it takes either (a) what the student's light has
    # above the reference's ambient (robust to a wrong normal, which changes the diffuse term
    # alike in both) or (b) the reference's share of the student's own light (robust to a factor
    # of theirs on every term, an attenuation, which makes their ambient differ from the
    # reference's); a constant in place of kDiffuse takes neither
    own = {"lost": 0.0, "above": 0.0, "all": 0.0, "ref_lost": 0.0, "ref_all": 0.0}
    for p in per_pose:
        if len(p["s_amb"]):
            own["lost"] += float(np.abs(p["s_dif"] - p["s_amb"]).mean())
            own["above"] += float(np.abs(p["s_dif"] - p["r_amb"]).mean())
            own["all"] += float(np.abs(p["s_dif"]).mean())
            own["ref_lost"] += float(np.abs(p["r_dif"] - p["r_amb"]).mean())
            own["ref_all"] += float(np.abs(p["r_dif"]).mean())
    kd_response = max(
        metrics.ratio(own["lost"], own["above"], empty=1.0),
        metrics.ratio(
            metrics.ratio(own["lost"], own["all"]),
            metrics.ratio(own["ref_lost"], own["ref_all"]),
            empty=1.0,
        ),
    )
    kd_used = kd_response >= KD_RESPONSE_MIN
    for p in per_pose:
        if not len(p["s_amb"]):
            continue
        if kd_used:
            s_amb = p["s_amb"]
            sums["amb_e"] += float(np.abs(s_amb - p["r_amb"]).mean())
            sums["amb_m"] += float(p["r_amb"].mean())
        else:  # the kDiffuse = 0 render still holds the diffuse light: ambient where unlit
            u = p["unlit"]
            if u.any():
                sums["amb_e"] += float(np.abs(p["s_dif"][u] - p["r_amb"][u]).mean())
                sums["amb_m"] += float(p["r_amb"][u].mean())
            s_amb = p["r_amb"] * _own_scale(p)
        s_d = p["s_dif"] - s_amb
        away = p["away"]
        if away.any() and (~away).any():
            there = s_d[away].mean(axis=-1)
            sums["law_e"] += float(np.maximum(there, 0.0).mean())
            sums["law_neg"] += float(np.maximum(-there, 0.0).mean())
            sums["law_m"] += float((p["r_dif"] - p["r_amb"])[~away & ~p["unlit"]].mean())
        predicted = s_amb * (ka2 / ka) + s_d * (kd2 / kd) * tint
        sums["lin_e"] += float(np.abs(p["s_sc"] - predicted).mean())
        sums["lin_m"] += float(np.abs(p["s_sc"]).mean())
        a, d = _factors(p["s_sc"], s_amb, s_d)
        fit_a.append(a)
        fit_d.append(d)
        norm = np.linalg.norm(s_d, axis=-1)
        strong = norm > 0.03
        if strong.any():
            dd, av = s_d[strong], p["alb"][strong]
            proj = (dd * av).sum(-1, keepdims=True) / np.maximum(
                (av * av).sum(-1, keepdims=True), 1e-6
            )
            sums["col_e"] += float((np.linalg.norm(dd - proj * av, axis=-1) / norm[strong]).sum())
            sums["col_n"] += int(strong.sum())
    amb = metrics.ratio(sums["amb_e"], sums["amb_m"], empty=1e6)
    lin = metrics.ratio(sums["lin_e"], sums["lin_m"])
    col = sums["col_e"] / sums["col_n"] if sums["col_n"] else 1.0
    parts = {
        "kdiffuse": 0.0 if kd_used else 1.0 - kd_response,
        "ambient": amb,
        "scaling": lin,
        "colour": col,
        "law": metrics.ratio(sums["law_e"], sums["law_m"]),
        "law_negative": metrics.ratio(sums["law_neg"], sums["law_m"]),
        "falloff": _falloff(ev),
    }
    worst = metrics.worst(parts, higher_is_better=False)
    value = parts[worst]
    a_fit = np.mean(fit_a, axis=0) if fit_a else np.full(3, ka2 / ka)
    d_fit = np.mean(fit_d, axis=0) if fit_d else (kd2 / kd) * tint
    a_rel, d_rel = a_fit / (ka2 / ka), d_fit / ((kd2 / kd) * tint)
    # under the tinted light every channel of the diffuse term must follow the tint alike
    parts["light_colour"] = float(np.ptp(d_rel) / max(float(np.mean(np.abs(d_rel))), 1e-6))
    negative, lowest, where = _nm.negative_light(ev)
    parts["negative"] = negative
    if ev.tone is not None:  # the other parts were measured with it undone
        parts["tone"] = ev.tone.bend
    worst = metrics.worst(parts, higher_is_better=False)
    value = parts[worst]
    if worst == "ambient" and _ambient_falls_off(per_pose):
        worst = "falloff"  # the ambient term too: a factor of the distance on every term
    text, hint = _explain(worst, a_rel, d_rel)
    if worst == "tone" and ev.tone is not None:
        text = (
            f"the colour goes through {ev.tone.name} before it is output (it bends the light "
            f"by {ev.tone.bend:.0%} of its range); the other checks measured your terms with "
            "that curve undone"
        )
    if worst == "negative":
        text = (
            f"the colour is below zero on {negative:.0%} of the cube's pixels (down to "
            f"{lowest:.2f}, at {where}): a term goes negative where the surface faces away "
            "from the light"
        )
    message = (
        f"relative errors: ambient {amb:.3f}, scaling {lin:.3f}, colour {col:.3f}, "
        f"light colour {parts['light_colour']:.3f}"
        + (f"; negative light on {negative:.0%} of the pixels" if negative > 0 else "")
    ) + (
        ""
        if kd_used or worst == "kdiffuse"
        else f"; kDiffuse = 0 takes only {kd_response:.0%} of the diffuse light away"
    )
    if value > params["pass"]:
        message += f"; {text}"
    if ev.tone is not None and worst != "tone":
        message += f"; the colour also goes through {ev.tone.name} before it is output"
    return Measure(
        value,
        message,
        {k: round(float(v), 4) for k, v in parts.items()} | {"kd_response": round(kd_response, 4)},
        hint,
        # light where the right normal faces away also comes from a wrong normal
        needs=("normal_map",) if worst in ("law", "law_negative") else (),
    )


#: The student's ambient term falls off with the distance from the light when its ratio to the
#: reference's drops with the distance at least this steeply (log-log slope; 1 / d: -1), and the
#: distance explains most of the ratio's spread (correlation below FALLS_OFF_CORRELATION).
FALLS_OFF_SLOPE = -0.3
FALLS_OFF_CORRELATION = -0.6


def _ambient_falls_off(per_pose: list[dict[str, np.ndarray]]) -> bool:
    """Whether the student's ambient is the reference's times a factor that falls off with the
    distance from the light (an attenuation put on every term, LearnOpenGL's point light)."""
    ratios, dists = [], []
    for p in per_pose:
        if not len(p["s_amb"]):
            continue
        own, ref = p["s_amb"] @ metrics.LUMA, p["r_amb"] @ metrics.LUMA
        ok = (ref > 1e-3) & (own > 1e-4)
        ratios.append(np.log(own[ok] / ref[ok]))
        dists.append(np.log(np.maximum(p["dist"][ok], 1e-3)))
    if not ratios:
        return False
    r, d = np.concatenate(ratios), np.concatenate(dists)
    if len(r) < 50 or float(np.std(d)) < 1e-3 or float(np.std(r)) < 1e-3:
        return False
    slope, _ = np.polyfit(d, r, 1)
    return bool(slope <= FALLS_OFF_SLOPE and np.corrcoef(d, r)[0, 1] <= FALLS_OFF_CORRELATION)


def _falloff(ev: Evidence) -> float:
    """The share of normal_map's residual that a light falling off with the distance explains,
    where it explains most of it (0 otherwise)."""
    first = next(iter(ev.refs))
    without = normal_map.judge(ev, first)[0]
    if without <= FALLOFF_LOOKED_FOR:
        return 0.0
    with_falloff = normal_map.judge(ev, first, normal_map.USE_FALLOFF)[0]
    share = 1.0 - with_falloff / without
    found = with_falloff <= min(FALLOFF_EXPLAINS * without, FALLOFF_MATCHES)
    return share if found else 0.0


def _away(ev: Evidence, pose: Pose, keep: np.ndarray) -> np.ndarray:
    """Of the covered pixels outside the highlight, those where the right normal faces away
    from the light (AWAY); none without the reference's "lambert" analysis."""
    nl = _nm.lambert(ev, pose)
    return np.zeros(int(keep.sum()), bool) if nl is None else np.asarray(nl[keep] < AWAY)


def _own_scale(p: dict[str, np.ndarray]) -> float:
    """How bright the student's ambient is against the reference's, from the unlit pixels."""
    u = p["unlit"]
    if not u.any():
        return 1.0
    return float(metrics.ratio(float(p["s_dif"][u].mean()), float(p["r_amb"][u].mean()), empty=1.0))


def _factors(scaled: np.ndarray, amb: np.ndarray, dif: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per channel, the factors a, d with scaled = a * ambient + d * diffuse (least squares)."""
    a, d = np.zeros(3), np.zeros(3)
    for c in range(3):
        x = np.stack([amb[:, c], dif[:, c]], axis=1).astype(np.float64)
        if len(x) >= 2:
            a[c], d[c] = np.linalg.lstsq(x, scaled[:, c].astype(np.float64), rcond=1e-6)[0]
    return a, d


def _explain(worst: str, a_rel: np.ndarray, d_rel: np.ndarray) -> tuple[str, str]:
    """What is wrong and the fix, from the worst measure and the fitted factors (1 = right)."""
    if worst == "kdiffuse":
        return (
            "setting kDiffuse = 0 leaves the diffuse light: the shader does not use kDiffuse",
            "Multiply the diffuse term by the uniform kDiffuse, not a constant of your own.",
        )
    if worst == "negative":
        return (
            "",
            "Clamp the Lambert factor: kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor "
            "(and in the specular term, pow(max(dot(n, h), 0.0), shininess)).",
        )
    if worst == "law":
        return (
            "the diffuse term lights the side of the surface turned away from the light (a "
            "half-Lambert or wrap law): there the Lambert factor is 0",
            "Use the template's Lambert factor: kDiffuse * max(dot(n, l), 0.0) * albedo * "
            "lightColor, not dot(n, l) * 0.5 + 0.5 or another law of your own.",
        )
    if worst == "falloff":
        return (
            "the light falls off with the distance from it (an attenuation of your own, such "
            "as 1 / d, 1 / d^2 or 1 / (c + l d + q d^2)): the lab's light has none",
            "Leave the attenuation out of every term: kAmbient * albedo + kDiffuse * "
            "max(dot(n, l), 0.0) * albedo * lightColor + the highlight, with no factor of "
            "the distance.",
        )
    if worst == "law_negative":
        return (
            "where the surface faces away from the light the diffuse term takes light away "
            "(an unclamped n.l, whose negative values the clamp at the end hides): there the "
            "Lambert factor is 0 and only the ambient term remains",
            "Clamp the Lambert factor: kDiffuse * max(dot(n, l), 0.0) * albedo * lightColor.",
        )
    if worst == "tone":
        return (
            "",
            "Output ambient + diffuse + specular as they are: remove the gamma correction or "
            "tone map at the end of the shader (the lab's renders are linear).",
        )
    if worst == "ambient":
        return (
            "the ambient term differs from kAmbient * albedo",
            "Add the ambient term kAmbient * albedo (albedo = texture(diffuseMap, uv).rgb).",
        )
    if worst == "light_colour":
        return (
            "the diffuse term does not follow lightColor (under a tinted light its colour "
            f"channels scale by {', '.join(f'{x:.2f}' for x in d_rel)} of what they should)",
            "Multiply the diffuse term by lightColor.",
        )
    if worst == "colour":
        return (
            "the diffuse term is not albedo * lightColor times the Lambert factor",
            "Multiply the diffuse term by the surface colour and by lightColor.",
        )
    if abs(float(np.mean(a_rel)) - 1.0) > 0.1:
        return (
            f"the ambient term does not follow kAmbient (it scaled by {np.mean(a_rel):.2f} of "
            "what kAmbient asked)",
            "Use the uniform kAmbient for the ambient weight, not a constant of your own.",
        )
    if float(np.ptp(d_rel)) > 0.1 * max(float(np.max(np.abs(d_rel))), 1e-6):
        return (
            "the diffuse term does not follow lightColor (its colour stays the same under a "
            "tinted light)",
            "Multiply the diffuse term by lightColor.",
        )
    return (
        f"the diffuse term does not follow kDiffuse (it scaled by {np.mean(d_rel):.2f} of what "
        "kDiffuse asked)",
        "Multiply the diffuse term by the uniform kDiffuse, not a constant of your own.",
    )
