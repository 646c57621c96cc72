"""specular_view_dependent: the highlight moves with the camera as the reference's does.

For each light, the highlight's centroid on the cube's surface (world space, weighted by the
specular-only render) is found at every camera; the motion between every pair of cameras is
compared with the reference's. The student's highlight is first given the reference's
sharpness (a shininess of their own moves its centre differently, a wrong view vector moves
it wrongly whatever its sharpness). A constant view vector (the lab's footnote defect) gives
a highlight that stays put: error 1.
"""

from __future__ import annotations

import itertools

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, RenderSet, _nm, reference_phrase, specular
from grader.scene import Pose

HIGHER_IS_BETTER = False
PARAMS: dict[str, float] = {}
TITLE = "Highlight moves with the camera"
HINT = (
    "The view vector must point from the surface to the camera: v = normalize(eyePos - worldPos) "
    "in world space, or normalize(viewDirTS) in tangent space, never a constant."
)


#: A pose where the student's highlight holds less than this share of the model's has none.
MISSING = 0.1


#: Pixels whose highlight is below this share of its brightest do not shape the lobe's fit.
LOBE_FLOOR = 0.02


def _as_reference_lobe(student: np.ndarray, ref: np.ndarray, lit: np.ndarray) -> np.ndarray:
    """The student's highlight raised to the power that gives it the reference's sharpness: a
    shininess of their own (pow(x, 16) where the reference has 64) is a power of the
    reference's lobe, pow(x, 64) = pow(x, 16)^4, so its centre is where the reference's would
    be. The power is the slope of log student against log reference where both shine; a
    highlight in the wrong place stays in the wrong place under any power."""
    both = (
        lit
        & (student > LOBE_FLOOR * student.max(initial=0.0))
        & (ref > LOBE_FLOOR * ref.max(initial=0.0))
    )
    if both.sum() < 8:
        return student
    x, y = np.log(ref[both]), np.log(student[both])
    vx = float(np.var(x))
    if vx < 1e-6:
        return student
    slope = float(np.mean((x - x.mean()) * (y - y.mean()))) / vx
    if not 0.1 <= slope <= 10.0:
        return student
    return np.asarray(np.power(student, 1.0 / slope), np.float32)


def _centroid(
    ev: Evidence, renders: RenderSet, pose: Pose, models: tuple[str, ...] = ()
) -> np.ndarray | None:
    """The highlight's centre on the surface. For the student, their specular-only render less
    the ambient and diffuse light the fit finds in it (constants in place of kAmbient or
    kDiffuse) as fitted with the nearest of ``models``, so that only the highlight weighs."""
    cov = ev.covered(pose)
    lit = _nm.lit_mask(ev, pose)
    spec_px = metrics.finite(renders.at("specular", pose))[..., :3][cov]
    own = None
    if renders is ev.student:
        fits = {n: _nm.fit(ev, renders, "specular", pose, n, ("A", "D", "S")) for n in models}
        name = min(fits, key=lambda n: float(np.abs(fits[n][1] - fits[n][2]).mean()))
        coef, obs, _ = fits[name]
        b = _nm.bases(ev, name, "specular", pose)
        spec_px = obs - coef[:, 0][None, :] * b["A"] - coef[:, 1][None, :] * b["D"]
        ref_lum = np.clip(b["S"] @ metrics.LUMA, 0.0, None)
        own = float(ref_lum[lit[cov]].sum())
    spec = np.zeros(cov.shape, np.float32)
    spec[cov] = np.clip(spec_px @ metrics.LUMA, 0.0, None)
    weights = np.where(lit, spec, 0.0)
    if own is not None:
        if float(weights.sum()) < MISSING * own:
            return None  # what is left is the fit's noise, not a highlight to follow
        weights[cov] = _as_reference_lobe(weights[cov], ref_lum, lit[cov])
    return metrics.weighted_centroid(ev.gbuffer[pose.name][..., :3], weights)


def student_centroid(ev: Evidence, pose: Pose, models: tuple[str, ...]) -> np.ndarray | None:
    """The student's highlight centre at a pose, once per submission."""
    key = ("student_centroid", pose.name, models)
    if key not in ev.cache:
        ev.cache[key] = _centroid(ev, ev.student, pose, models)
    found: np.ndarray | None = ev.cache[key]
    return found


def reference_centroid(ev: Evidence, name: str, pose: Pose) -> np.ndarray | None:
    """A reference's (or reading's) highlight centre at a pose, once per Grader."""
    found: np.ndarray | None = ev.once(
        ("centroid", name, pose.name), lambda: _centroid(ev, ev.reference(name), pose)
    )
    return found


def _motion(
    ev: Evidence, groups: dict[tuple[float, ...], list[Pose]], models: tuple[str, ...]
) -> tuple[dict[str, tuple[float, float]], list[str]]:
    """Per model: how far the student's highlight motion is from its (relative error) and its
    own motion; and the poses where the student shows no highlight."""
    student = {p.name: student_centroid(ev, p, models) for p in ev.canonical}
    missing = [n for n, c in student.items() if c is None]
    results = {}
    for name in models:
        err = motion = 0.0
        for poses in groups.values():
            rc = {p.name: reference_centroid(ev, name, p) for p in poses}
            for a, b in itertools.combinations(poses, 2):
                ra, rb = rc[a.name], rc[b.name]
                sa, sb = student[a.name], student[b.name]
                if ra is None or rb is None or sa is None or sb is None:
                    continue
                m_ref = ra - rb
                err += float(np.linalg.norm((sa - sb) - m_ref))
                motion += float(np.linalg.norm(m_ref))
        results[name] = (metrics.ratio(err, motion), motion)
    return results, missing


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    groups: dict[tuple[float, ...], list[Pose]] = {}
    for pose in ev.canonical:
        groups.setdefault(pose.light, []).append(pose)
    results, missing = _motion(ev, groups, tuple(ev.refs))
    if missing:
        return Measure(
            1e6,
            f"no highlight at {len(missing)} of {len(ev.canonical)} poses (e.g. {missing[0]})",
            {"missing": missing},
            needs=("specular",),
        )
    if min(v for v, _ in results.values()) > 0.5 * params["pass"] and ev.readings:
        # an un-normalised normal or texelFetch moves the highlight's centre a little (and
        # unless clearly the reference's, it may be one of them: as in normal_map)
        results, _ = _motion(ev, groups, (*ev.refs, *ev.readings))
    best = min(results, key=lambda n: results[n][0])
    value, motion = results[best]
    if value <= params["pass"]:
        msg = (
            f"the highlight moves with the camera like {reference_phrase(best)} (error {value:.2f})"
        )
    else:
        msg = (
            f"the highlight does not move with the camera as it should: its motion differs from "
            f"the reference's by {value:.0%} (0% is the same motion, 100% a highlight that stays put)"
        )
    # where the highlight sits follows the normal too: a wrong normal moves it differently;
    # and its shape: a highlight of another shape (an unnormalised half vector, a scaled
    # exponent) has its centre elsewhere, so a failed specular is the cause, unless the
    # highlight stays put on the surface whatever the camera (then the view vector is this
    # check's finding, and specular needs it)
    # (asked only when this check fails: a passed check needs nothing, and the question costs)
    view = value > params["pass"] and specular.view_is_the_cause(ev)
    return Measure(
        value,
        msg,
        {"reference": best, "reference_motion": round(motion, 3), "stays_put": view},
        needs=("normal_map",) if view else ("normal_map", "specular"),
    )
