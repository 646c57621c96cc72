"""The output-curve estimate (grader.tone) on synthetic terms: it finds the common curves, gives
the lab's units back, and leaves linear output (own weights included) alone."""

from __future__ import annotations

import numpy as np
import pytest

from grader import tone

RNG = np.random.default_rng(7)


def _terms(poses: int = 6, n: int = 3000) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Per pose: the reference's terms (3, n, k) and its render (n, 3): ambient, diffuse with a
    spatial Lambert pattern, a sparse highlight."""
    designs, refs = [], []
    for _ in range(poses):
        albedo = RNG.uniform(0.2, 0.9, (n, 3))
        lam = np.clip(RNG.normal(0.5, 0.3, (n, 1)), 0, 1)
        spec = (RNG.uniform(0, 1, (n, 1)) ** 30) * np.ones((1, 3))
        a, d = 0.2 * albedo, 0.6 * lam * albedo
        cols = [a, d, 0.3 * spec]
        designs.append(np.stack([c.T for c in cols], axis=-1))
        refs.append(a + d + 0.3 * spec)
    return designs, refs


CURVES = {
    "gamma": (lambda c: np.power(np.maximum(c, 0), 1 / 2.2), "gamma correction"),
    "reinhard": (lambda c: c / (c + 1.0), "c / (c + 1.0)"),
    "exposure": (lambda c: 1.0 - np.exp(-1.5 * c), "exp(-1.5 * c)"),
}


@pytest.mark.parametrize("name", sorted(CURVES))
def test_common_curves_are_found_named_and_undone(name: str) -> None:
    curve, words = CURVES[name]
    designs, refs = _terms()
    observed = [curve(r) for r in refs]
    found = tone.estimate(observed, designs, [refs])
    assert found is not None, f"{name}: no curve found"
    assert words in found.name, f"{name}: named {found.name!r}"
    assert found.explained < tone.EXPLAINS, f"{name}: explains only {found.explained:.2f}"
    undone = found.invert(observed[0])
    err = float(np.abs(undone - refs[0]).mean() / refs[0].mean())
    assert err < 0.03, f"{name}: undone render is {err:.1%} off the reference (mean)"


def test_linear_output_with_own_weights_has_no_curve() -> None:
    designs, refs = _terms()
    # a student's own weights per term and channel: linear, however far from the lab's
    observed = [np.matmul(x, np.array([1.5, 0.7, 2.0])[None, :, None])[..., 0].T for x in designs]
    assert tone.estimate(observed, designs, [refs]) is None


def test_a_render_the_terms_cannot_explain_has_no_curve() -> None:
    """Noise of its own (a wrong normal: shading no curve of the reference's light makes) is not
    taken for a curve, however bent the binned means come out."""
    designs, refs = _terms()
    observed = [np.abs(r + RNG.normal(0, 0.15, r.shape)) ** 0.6 for r in refs]
    assert tone.estimate(observed, designs, [refs]) is None


def test_nan_output_is_left_to_finite_output() -> None:
    designs, refs = _terms(poses=2)
    observed = [np.power(r, 1 / 2.2) for r in refs]
    observed[0][5] = np.nan
    assert tone.estimate(observed, designs, [refs]) is None


def test_invert_keeps_alpha_and_nan() -> None:
    curve = tone.ToneCurve(
        x=np.array([0.0, 1.0, 2.0]),
        y=np.array([0.0, 0.8, 1.0]),
        scale=1.0,
        explained=0.1,
        bend=0.3,
        name="test",
    )
    img = np.array([[[0.4, 0.8, 0.9, 0.5], [np.nan, 1.2, 0.0, 1.0]]], np.float32)
    out = curve.invert(img)
    assert out[0, 0, 3] == 0.5 and out[0, 1, 3] == 1.0, "alpha changed"
    assert np.isnan(out[0, 1, 0]), "NaN must stay visible to finite_output"
    assert out[0, 0, :3] == pytest.approx([0.5, 1.0, 1.5]), out[0, 0, :3]
    assert out[0, 1, 1] == pytest.approx(3.0), "past the last knot the end segment continues"
