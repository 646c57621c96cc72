"""Metrics (grader.metrics): SSIM equals scikit-image's, and every measure stays finite on
constant images, empty masks and all-NaN renders (property tests)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from skimage.metrics import structural_similarity

from grader import metrics

SIZES = st.integers(min_value=12, max_value=40)


def skimage_ssim(a: np.ndarray, b: np.ndarray) -> float:
    # Wang et al.'s SSIM as skimage documents it: gaussian_weights, sigma 1.5, no sample covariance
    return float(
        structural_similarity(
            a, b, data_range=1.0, gaussian_weights=True, sigma=1.5, use_sample_covariance=False
        )
    )


@pytest.mark.parametrize("n,seed", [(16, 0), (64, 1), (128, 2), (200, 3), (512, 4)])
def test_ssim_matches_skimage(n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    a = rng.random((n, n + 7)).astype(np.float32)
    b = np.clip(a + rng.normal(0, 0.1, a.shape), 0, 1).astype(np.float32)
    want = skimage_ssim(a, b)  # skimage computes float32 input in float32
    fast = metrics.ssim(a, b)
    assert abs(fast - want) < 1e-6, (
        f"float32 SSIM {fast} vs skimage {want} ({abs(fast - want):.2e})"
    )
    want64 = skimage_ssim(a.astype(np.float64), b.astype(np.float64))
    precise = metrics.ssim(a, b, precise=True)
    assert abs(precise - want64) < 1e-9, f"float64 SSIM {precise} vs skimage {want64}"


def test_ssim_of_identical_and_constant_images() -> None:
    a = np.full((32, 32), 0.3, np.float32)
    assert metrics.ssim(a, a) == pytest.approx(1.0, abs=1e-6)
    black, white = np.zeros_like(a), np.ones_like(a)
    value = metrics.ssim(black, white)
    assert np.isfinite(value) and value < 0.01, value
    assert metrics.ssim(black, black) == pytest.approx(1.0, abs=1e-6)


def test_ssim_rejects_shapes_early() -> None:
    with pytest.raises(ValueError, match="one shape"):
        metrics.ssim(np.zeros((20, 20)), np.zeros((20, 21)))
    with pytest.raises(ValueError, match="too small"):
        metrics.ssim(np.zeros((8, 8)), np.zeros((8, 8)))


images = SIZES.flatmap(
    lambda n: arrays(
        np.float32,
        (n, n, 4),
        # the whole float32 range: +-3.4e38, denormals, NaN and +-Inf
        elements=st.one_of(
            st.floats(width=32, allow_nan=True, allow_infinity=True, allow_subnormal=True),
            st.floats(-2, 4, width=32),
            # exact float32 values (hypothesis refuses a value that the array would round)
            st.sampled_from(
                [float(np.float32(v)) for v in (3.4e38, -3.4e38, 1e-45, np.nan, np.inf, -np.inf)]
            ),
        ),
    )
)
masks = SIZES.flatmap(lambda n: arrays(bool, (n, n)))


@settings(max_examples=60, deadline=None)
@given(img=images, other=images)
def test_measures_are_finite_on_any_input(img: np.ndarray, other: np.ndarray) -> None:
    n = min(img.shape[0], other.shape[0])
    a, b = img[:n, :n], other[:n, :n]
    mask = np.isfinite(a[..., 0])
    values = {
        "ssim": metrics.ssim(metrics.luminance(a), metrics.luminance(b)),
        "abs_diff": float(metrics.abs_diff(a, b).mean()),
        "masked_mean": metrics.masked_mean(a[..., 0], mask),
        "iou": metrics.iou(a[..., 0] > 0.5, b[..., 0] > 0.5),
        "nonfinite_share": metrics.nonfinite_share(a),
    }
    for k in ("ambient", "diffuse"):  # what the checks do with a channel: sums, squares, ratios
        x = metrics.finite(a)[..., :3]
        values[f"{k}_mean_square"] = float((x * x).mean())
        values[f"{k}_ratio"] = metrics.ratio(float(np.abs(x).sum()), float(np.abs(x).mean()))
    bad = {k: v for k, v in values.items() if not np.isfinite(v)}
    assert not bad, f"non-finite measures {bad}"
    assert 0.0 <= values["nonfinite_share"] <= 1.0 and 0.0 <= values["iou"] <= 1.0


@settings(max_examples=40, deadline=None)
@given(mask=masks)
def test_empty_and_full_masks(mask: np.ndarray) -> None:
    empty = np.zeros_like(mask)
    ones = np.ones(mask.shape, np.float32)
    assert metrics.masked_mean(ones, empty, empty=7.0) == 7.0
    assert metrics.iou(empty, empty) == 1.0, "two empty masks agree"
    assert metrics.iou(mask, mask) == 1.0
    assert metrics.weighted_centroid(np.zeros((*mask.shape, 3)), np.zeros(mask.shape)) is None


def test_all_nan_render() -> None:
    nan = np.full((24, 24, 4), np.nan, np.float32)
    assert metrics.nonfinite_share(nan) == 1.0
    assert float(metrics.abs_diff(nan, np.zeros_like(nan)).max()) == 1.0, "NaN counts as far away"
    assert np.isfinite(metrics.ssim(metrics.luminance(nan), np.zeros((24, 24))))
    assert metrics.weighted_centroid(np.zeros((24, 24, 3)), nan[..., 0]) is None


def test_ratio_never_divides_by_zero() -> None:
    assert metrics.ratio(0.0, 0.0) == 0.0
    assert metrics.ratio(1.0, 0.0) == 1e6
    assert metrics.ratio(1.0, 4.0) == 0.25


def test_worst_treats_nan_as_the_worst() -> None:
    assert metrics.worst({"a": 0.1, "b": float("nan"), "c": 0.5}, higher_is_better=False) == "b"
    assert metrics.worst({"a": 0.9, "b": float("nan")}, higher_is_better=True) == "b"
    assert metrics.worst({"a": 0.1, "c": 0.5}, higher_is_better=False) == "c"
    assert metrics.worst({"a": 0.1, "c": 0.5}, higher_is_better=True) == "a"


def test_finite_bounds_huge_colours() -> None:
    huge = np.full((4, 4, 4), 3.0e38, np.float32)
    x = metrics.finite(huge)
    assert float(x.max()) == metrics.COLOUR_LIMIT, f"max {float(x.max())}"
    assert np.isfinite((x * x).sum(dtype=np.float32)), "a square of a bounded colour overflowed"


def test_ssim_of_a_stack_equals_each_pair() -> None:
    rng = np.random.default_rng(3)
    a, b = rng.random((4, 40, 40), np.float32), rng.random((4, 40, 40), np.float32)
    b[0] = a[0]
    many = metrics.ssim_many(a, b)
    each = [metrics.ssim(a[i], b[i]) for i in range(4)]
    assert np.allclose(many, each, atol=1e-7), f"{many} != {each}"
    assert abs(many[0] - 1.0) < 1e-6, f"identical images scored {many[0]}"
