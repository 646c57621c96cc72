"""Image measures for the checks: pure numpy, defined on empty masks, constant images and NaN.

Every function returns a finite float (or a finite array); "no evidence" is a documented value,
never a division by zero or a NaN verdict.
"""

from __future__ import annotations

import numpy as np

LUMA = np.array([0.2126, 0.7152, 0.0722], np.float32)
#: Colours beyond this are as wrong as colours at it. Bounding them keeps every product, sum
#: and square a measure takes finite in float32 (a shader that multiplies by 1e20 must fail on
#: its colours, not overflow a mean into NaN that a comparison then skips).
COLOUR_LIMIT = 1e4


def finite(img: np.ndarray) -> np.ndarray:
    """Values a measure can work with: NaN -> 0, +-Inf and huge values -> +-COLOUR_LIMIT
    (finiteness is its own check). Returns the input itself when it is already in range
    (the common case)."""
    x = np.asarray(img, np.float32)
    with np.errstate(invalid="ignore", over="ignore"):
        lo, hi = (float(x.min()), float(x.max())) if x.size else (0.0, 0.0)
    if lo >= -COLOUR_LIMIT and hi <= COLOUR_LIMIT:  # False for NaN: NaN compares False
        return x
    return np.clip(
        np.nan_to_num(x, nan=0.0, posinf=COLOUR_LIMIT, neginf=-COLOUR_LIMIT),
        -COLOUR_LIMIT,
        COLOUR_LIMIT,
    )


def dilate(mask: np.ndarray, steps: int) -> np.ndarray:
    """Grow a mask by ``steps`` pixels (4-neighbourhood), without wrapping at the borders."""
    m = np.asarray(mask, bool).copy()
    for _ in range(steps):
        grown = m.copy()
        grown[1:] |= m[:-1]
        grown[:-1] |= m[1:]
        grown[:, 1:] |= m[:, :-1]
        grown[:, :-1] |= m[:, 1:]
        m = grown
    return m


def worst(values: dict[str, float], *, higher_is_better: bool) -> str:
    """The key of the worst value, where NaN is the worst of all (``max`` would skip it)."""
    for k, v in values.items():
        if not np.isfinite(v):
            return k
    pick = min if higher_is_better else max
    return pick(values, key=lambda k: values[k])


def luminance(img: np.ndarray) -> np.ndarray:
    return np.asarray(finite(img)[..., :3] @ LUMA, np.float32)


def nonfinite_share(img: np.ndarray) -> float:
    """Share of pixels with a NaN or Inf in any colour channel."""
    rgb = np.asarray(img)[..., :3]
    if rgb.size == 0:
        return 0.0
    with np.errstate(invalid="ignore", over="ignore"):
        if np.isfinite(rgb.sum(dtype=np.float64)):  # one pass; NaN and Inf would propagate
            return 0.0
    return float((~np.isfinite(rgb)).any(axis=-1).mean())


def masked_mean(values: np.ndarray, mask: np.ndarray, *, empty: float = 0.0) -> float:
    """Mean of ``values`` where ``mask``; ``empty`` when the mask selects nothing."""
    m = np.asarray(mask, bool)
    n = int(m.sum())
    if n == 0:
        return empty
    return float(finite(values)[m].mean())


def abs_diff(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per-pixel mean absolute RGB difference, NaN counted as far away (1 per channel)."""
    with np.errstate(invalid="ignore", over="ignore"):  # inf - inf is NaN: far away below
        d = np.abs(np.asarray(a, np.float32)[..., :3] - np.asarray(b, np.float32)[..., :3])
        if not float(d.max(initial=0.0)) <= COLOUR_LIMIT:  # NaN, Inf or huge: True for NaN
            d = np.minimum(np.nan_to_num(d, nan=1.0, posinf=1.0, neginf=1.0), COLOUR_LIMIT)
        return np.asarray(d.mean(axis=-1), np.float32)


def ratio(num: float, den: float, *, eps: float = 1e-6, empty: float = 0.0) -> float:
    """num / den, with ``empty`` when both are ~0 and a large finite value when only den is."""
    if abs(den) < eps:
        return empty if abs(num) < eps else 1e6
    return float(num / den)


def iou(a: np.ndarray, b: np.ndarray, *, empty: float = 1.0) -> float:
    """Intersection over union of two masks; ``empty`` (agreement) when both are empty."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    union = int((a | b).sum())
    if union == 0:
        return empty
    return float((a & b).sum() / union)


def weighted_centroid(points: np.ndarray, weights: np.ndarray) -> np.ndarray | None:
    """Weighted mean of (H, W, 3) points; None when the weights sum to ~0 (no highlight)."""
    w = np.clip(finite(weights), 0.0, None)
    total = float(w.sum())
    if total < 1e-6:
        return None
    return np.asarray((finite(points) * w[..., None]).sum(axis=(0, 1)) / total)


def blur_masked(values: np.ndarray, mask: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian blur of ``values`` (H, W) over ``mask`` only (normalised convolution): what is
    outside the mask neither leaks in nor dilutes the edge pixels."""
    m = np.asarray(mask, np.float32)
    v = np.where(m > 0, finite(values), 0.0).astype(np.float32)
    num = _filter(v, sigma, 3.0)
    den = _filter(m, sigma, 3.0)
    return np.asarray(np.where(den > 1e-3, num / np.maximum(den, 1e-3), 0.0), np.float32)


# --- SSIM ----------------------------------------------------------------------------------


def _gaussian_kernel(sigma: float, truncate: float) -> np.ndarray:
    radius = int(truncate * sigma + 0.5)
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    k = np.exp(-0.5 * (x / sigma) ** 2)
    return k / k.sum()


def _filter(img: np.ndarray, sigma: float, truncate: float) -> np.ndarray:
    """Separable Gaussian filtering with half-sample symmetric borders, exactly as
    scipy.ndimage.gaussian_filter(mode='reflect'): 2 x (2r + 1) shifted multiply-adds over the
    last two axes (a stack of images is filtered in one pass)."""
    k = _gaussian_kernel(sigma, truncate).astype(img.dtype)
    r = len(k) // 2
    pad = [(0, 0)] * (img.ndim - 2) + [(r, r), (r, r)]
    p = np.pad(img, pad, mode="symmetric")
    h, w = img.shape[-2:]
    rows = np.asarray(sum(k[i] * p[..., :, i : i + w] for i in range(len(k))))
    return np.asarray(sum(k[i] * rows[..., i : i + h, :] for i in range(len(k))))


def ssim(
    a: np.ndarray,
    b: np.ndarray,
    *,
    data_range: float = 1.0,
    sigma: float = 1.5,
    truncate: float = 3.5,
    mask: np.ndarray | None = None,
    precise: bool = False,
) -> float:
    """Mean SSIM of two single-channel images (Wang et al. 2004), as scikit-image computes it
    with ``gaussian_weights=True, sigma=1.5, use_sample_covariance=False``.

    Written out so that grading needs no scipy import (~0.5 s cold): the Gaussian filter is
    separable shifted sums in numpy. It matches skimage to 1e-6 (tests/test_metrics.py): to
    ~1e-9 with ``precise`` (float64), to ~1e-7 in float32. With ``mask``, the mean is over the masked pixels only.

    References: Z. Wang, A. C. Bovik, H. R. Sheikh, E. P. Simoncelli, "Image quality assessment:
    from error visibility to structural similarity", IEEE TIP 13(4), 2004.
    """
    return float(
        ssim_many(
            a[None],
            b[None],
            data_range=data_range,
            sigma=sigma,
            truncate=truncate,
            mask=mask,
            precise=precise,
        )[0]
    )


def ssim_many(
    a: np.ndarray,
    b: np.ndarray,
    *,
    data_range: float = 1.0,
    sigma: float = 1.5,
    truncate: float = 3.5,
    mask: np.ndarray | None = None,
    precise: bool = False,
) -> np.ndarray:
    """``ssim`` of each pair of a stack (n, h, w) of images, filtered in one pass."""
    x = finite(a).astype(np.float64 if precise else np.float32)
    y = finite(b).astype(x.dtype)
    if x.shape != y.shape or x.ndim != 3:
        raise ValueError(
            f"ssim needs two 2-D images of one shape, got {x.shape[1:]} and {y.shape[1:]}"
        )
    pad = len(_gaussian_kernel(sigma, truncate)) // 2
    if min(x.shape[1:]) <= 2 * pad:
        raise ValueError(
            f"images of {x.shape[1:]} are too small for an SSIM window of {2 * pad + 1}"
        )
    c1, c2 = (0.01 * data_range) ** 2, (0.03 * data_range) ** 2

    def f(img: np.ndarray) -> np.ndarray:
        return _filter(img, sigma, truncate)

    ux, uy = f(x), f(y)
    vx = f(x * x) - ux * ux
    vy = f(y * y) - uy * uy
    vxy = f(x * y) - ux * uy
    s = ((2 * ux * uy + c1) * (2 * vxy + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2))
    inner = s[:, pad:-pad, pad:-pad]
    if mask is None:
        return np.asarray(inner.mean(axis=(1, 2)), np.float64)
    m = np.asarray(mask, bool)[pad:-pad, pad:-pad]
    if not m.any():
        return np.ones(len(s))
    return np.asarray(inner[:, m].mean(axis=-1), np.float64)
