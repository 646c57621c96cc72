"""The student's output curve: gamma correction or a tone map applied after the lighting.

Tutorial shaders often end with ``pow(color, vec3(1.0 / 2.2))`` or ``color / (color + 1.0)``.
The lab's lighting is linear, so such a curve is a deviation, but it is one deviation: every
check of a lighting term compares light linearly (a fit, a ratio, a difference) and would fail
for it with hints at code that is right. So the curve is estimated once per submission and
undone: the checks of terms see the student's renders with the curve inverted, and
``base_lighting`` reports the curve itself; ``image_match`` keeps judging what was output.

The estimate: the student's renders at each canonical pose (full, ambient only, highlight
only: _nm.TONE_TERMS) are modelled as g(X c), X the reference's terms (ambient, diffuse,
specular, the bumped Lambert factor: _nm.bases), c per render and colour channel (the student's
own weights), g one increasing curve shared by every render and channel. Fitting alternates
between g (a monotone piecewise-linear curve through binned means) and c (least squares on g's
inverse of the render). The curve counts only when it explains the
render much better than any linear weighting does and is clearly bent; a shader with another
kind of mistake does not become a function of the reference's terms by bending them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

R = TypeVar("R", bound=dict[Any, np.ndarray])

#: Knots of the curve: quantiles of the modelled light (24 left the highlight of the specular
#: check's second render 6-14 % off under a tone map; 96 leave 0.1-2 %).
KNOTS = 96
ROUNDS = 4
#: The curve counts when it leaves at most this share of the linear fit's residual (rms) ...
#: (measured: gamma 2.2, Reinhard and exposure curves on either reference 0.01-0.25; every known
#: mistake and corpus shader without a curve 0.91 or more)
EXPLAINS = 0.5
#: A start whose first curve leaves this share of the linear residual is not refined further
#: (measured: the curves' first rounds 0.01-0.4, shaders without a curve 0.9 and more).
HOPELESS = 0.8
#: ... and bends by at least this share of the output's range away from the straight line
#: through its ends (a gamma of 2.2 bends by about 0.25 over the lab's range).
BENT = 0.05
#: Pixels a caller passes per render (a deterministic subsample keeps the fit cheap: about
#: 0.1 s per submission without a curve, 0.02 s for one whose output is linear).
SAMPLE = 1000


@dataclass(frozen=True)
class ToneCurve:
    """An increasing curve y = g(x) through knots; ``scale`` brings the inverted render to the
    reference's units (the fit alone leaves them free)."""

    x: np.ndarray
    y: np.ndarray
    scale: float
    explained: float  # the curve's residual as a share of the linear fit's
    bend: float  # largest distance from the straight line through its ends, share of range
    name: str  # the common curve it is closest to, for the message

    def invert(self, img: np.ndarray) -> np.ndarray:
        """The render with the curve undone (RGB; alpha kept), linear past the end knots."""
        out = np.array(img, np.float32, copy=True)
        out[..., :3] = self.scale * _interp_extrapolated(out[..., :3], self.y, self.x)
        return out

    def undo(self, renders: R) -> R:
        """Every render of a set with the curve undone, as a set of the same kind."""
        return type(renders)({k: self.invert(v) for k, v in renders.items()})


def _interp_extrapolated(v: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """np.interp with the end segments continued (NaN stays NaN)."""
    out = np.interp(v, xp, fp)
    lo = v < xp[0]
    hi = v > xp[-1]
    if lo.any():
        slope = (fp[1] - fp[0]) / max(xp[1] - xp[0], 1e-9)
        out[lo] = fp[0] + (v[lo] - xp[0]) * slope
    if hi.any():
        slope = (fp[-1] - fp[-2]) / max(xp[-1] - xp[-2], 1e-9)
        out[hi] = fp[-1] + (v[hi] - xp[-1]) * slope
    return np.where(np.isnan(v), np.nan, out)


def _pava(y: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Weighted isotonic (non-decreasing) regression of a short sequence."""
    blocks: list[list[float]] = []  # [mean, weight, count]
    for yi, wi in zip(y.tolist(), w.tolist(), strict=True):
        blocks.append([yi, wi, 1])
        while len(blocks) > 1 and blocks[-2][0] > blocks[-1][0]:
            m2, w2, c2 = blocks.pop()
            m1, w1, c1 = blocks.pop()
            wt = w1 + w2
            blocks.append([(m1 * w1 + m2 * w2) / max(wt, 1e-12), wt, c1 + c2])
    return np.concatenate([np.full(int(c), m) for m, _, c in blocks])


def _curve(f: np.ndarray, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Knots of the increasing curve from modelled light ``f`` to output ``obs`` (flat arrays):
    binned means at quantiles of f, made monotone, then strictly increasing."""
    # bins at quantiles of f: edges by partial sorts, members by searchsorted (no full sort)
    n = len(f)
    ranks = np.linspace(0, n - 1, KNOTS + 1).astype(np.int64)
    edges = np.partition(f, ranks[1:-1])[ranks[1:-1]]
    which = np.searchsorted(edges, f, side="right")
    w = np.bincount(which, minlength=KNOTS).astype(np.float64)
    keep = w > 0
    x = (np.bincount(which, weights=f, minlength=KNOTS) / np.maximum(w, 1))[keep]
    y = (np.bincount(which, weights=obs, minlength=KNOTS) / np.maximum(w, 1))[keep]
    w = w[keep]
    y = _pava(y, w)
    # ties (a flat run) would make the inverse undefined: a tiny rise keeps it a function
    span = max(float(y[-1] - y[0]), 1e-6)
    y = y + np.arange(len(y)) * 1e-6 * span
    x = np.maximum.accumulate(x + np.arange(len(x)) * 1e-9)
    if x[0] > 0 and y[0] > 0:  # black stays black (every common curve): no extrapolating
        x, y = np.concatenate([[0.0], x]), np.concatenate([[0.0], y])  # below the darkest bin
    return x, y


def _bend(x: np.ndarray, y: np.ndarray) -> float:
    """Largest distance of the curve from the straight line through its ends, as a share of
    the output's range."""
    span = float(y[-1] - y[0])
    if span <= 1e-6 or x[-1] - x[0] <= 1e-9:
        return 0.0
    line = y[0] + (x - x[0]) * (y[-1] - y[0]) / (x[-1] - x[0])
    return float(np.abs(y - line).max() / span)


def _name(x: np.ndarray, y: np.ndarray) -> str:
    """The common curve the knots are nearest, each with its best parameter and scale."""
    x = np.maximum(x, 0.0)
    span = max(float(y[-1] - y[0]), 1e-9)
    families = {
        "gamma correction, pow(c, 1.0 / {:.1f})": (
            np.linspace(1.4, 3.0, 17),
            lambda p: np.power(x, 1.0 / p),
        ),
        "a tone map, c / (c + {:.1f})": (
            np.array([0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0]),
            lambda p: x / (x + p),
        ),
        "an exposure tone map, 1.0 - exp(-{:.1f} * c)": (
            np.array([0.5, 1.0, 1.5, 2.0, 3.0, 4.0]),
            lambda p: 1.0 - np.exp(-p * x),
        ),
    }
    best, err = "a non-linear curve (gamma correction or a tone map)", 0.03
    for label, (params, shape) in families.items():
        for p in params:
            v = shape(float(p))
            a = float(np.dot(v, y) / max(np.dot(v, v), 1e-12))
            e = float(np.abs(a * v - y).mean()) / span
            if e < err:
                best, err = label.format(float(p)), e
    return best


def estimate(
    observed: list[np.ndarray],
    designs: list[np.ndarray],
    references: list[list[np.ndarray]],
    decides: list[bool] | None = None,
) -> ToneCurve | None:
    """The student's output curve, or None when their output is linear in the reference's
    terms. Per render: ``observed`` (n, 3) output, ``designs`` (3, n, k) the reference's terms
    per channel; ``references``: per reference model, its own renders (n, 3) (a start of the
    fit, and the units the undone render is brought to); about SAMPLE pixels each, the caller
    picks them. Every render shapes the curve; only
    those ``decides`` marks (default: all) say whether there is one: in a render of one term
    alone some other mistakes are a curve too (another shininess is a power of the highlight)."""
    if not all(np.isfinite(o).all() for o in observed):
        return None  # finite_output's business; a curve through NaN means nothing
    obs = [np.asarray(o, np.float64) for o in observed]
    xs = [np.asarray(x, np.float64) for x in designs]
    if not obs or sum(len(o) for o in obs) < 100:
        return None

    def solve(targets: list[np.ndarray]) -> list[np.ndarray]:
        fitted = []
        for t, x in zip(targets, xs, strict=True):
            gram = np.matmul(x.transpose(0, 2, 1), x)
            ridge = 1e-9 * np.maximum(np.trace(gram, axis1=1, axis2=2), 1e-12)[:, None, None]
            xty = np.matmul(x.transpose(0, 2, 1), t.T[:, :, None])
            coef = np.linalg.solve(gram + ridge * np.eye(x.shape[-1])[None], xty)
            fitted.append(np.matmul(x, coef)[..., 0].T)
        return fitted

    y_all = np.concatenate([o.ravel() for o in obs])
    decide = np.concatenate(
        [np.full(o.size, d, bool) for o, d in zip(obs, decides or [True] * len(obs), strict=True)]
    )

    def rms(model: np.ndarray) -> float:
        return float(np.sqrt(np.mean((y_all[decide] - model[decide]) ** 2)))

    linear = solve(obs)
    rms_linear = rms(np.concatenate([f.ravel() for f in linear]))
    if rms_linear < 1e-4:
        return None
    models = [[np.asarray(r, np.float64) for r in renders] for renders in references]
    best: tuple[float, np.ndarray, np.ndarray, list[np.ndarray]] | None = None
    # starts: each reference's own weights (a curve on the lab's lighting is found at once)
    # and the student's linear weights (constants of their own)
    sizes = np.cumsum([o.size for o in obs])[:-1]
    shapes = [o.shape for o in obs]

    def split(flat: np.ndarray) -> list[np.ndarray]:
        return [p.reshape(sh) for p, sh in zip(np.split(flat, sizes), shapes, strict=True)]

    for start, units in [*((m, m) for m in models), (linear, models[0])]:
        flat = np.concatenate([f.ravel() for f in start])
        for round_ in range(ROUNDS):
            kx, ky = _curve(flat, y_all)
            error = rms(_interp_extrapolated(flat, kx, ky))
            if best is None or error < best[0]:
                best = (error, kx, ky, units)
            if round_ == 0 and error > HOPELESS * rms_linear:
                break  # the rounds refine a curve; they do not find one the first missed
            fitted = solve(split(_interp_extrapolated(y_all, ky, kx)))
            flat = np.concatenate([f.ravel() for f in fitted])
    assert best is not None
    rms_curve, kx, ky, units = best
    explained = rms_curve / rms_linear
    bend = _bend(kx, ky)
    if explained > EXPLAINS or bend < BENT:
        return None
    # the fit leaves the units of the light free: the reference's own render pins them
    undone = np.concatenate([_interp_extrapolated(o, ky, kx).ravel() for o in obs])
    ref = np.concatenate([r.ravel() for r in units])
    scale = float(np.dot(undone, ref) / max(np.dot(undone, undone), 1e-12))
    return ToneCurve(x=kx, y=ky, scale=scale, explained=explained, bend=bend, name=_name(kx, ky))
