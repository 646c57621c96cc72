"""The advanced task's normal maps: made from a photo, and checked for what makes one right.

``from_photo``: height from the photo's luminance (optionally blurred, and high-passed to
remove the lighting's gradients), gradients with scikit-image's Scharr filter, tangent-space
normals n = normalize(-s·∂h/∂x, ±s·∂h/∂y, 1) encoded as the handout says (0 → -1, 255 → 1).
OpenGL's convention has green up the image (+v), DirectX's down.

``check``: unit length after decoding, z > 0 everywhere, the convention (against the photo's
own shading when given), and integrability: the normals imply a gradient field, which is a
height field's only if its curl is zero.

Arrays here are in image order: row 0 is the top of the picture.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from grader.errors import UsageError

Array = npt.NDArray[np.float64]
CONVENTIONS = ("opengl", "directx")
DEFAULT_STRENGTH = 4.0
#: ``check``'s thresholds: what an 8-bit encoding of unit normals stays within, and a height
#: field's normals' curl (measured on the lab's own normal map: 0.002 and 0.05).
MAX_LENGTH_ERROR = 0.03
MAX_BELOW_SURFACE = 0.001
MAX_CURL = 0.25
#: Below this correlation with the photo's shading, the convention cannot be told.
MIN_CONVENTION_EVIDENCE = 0.1


def load_gray(path: Path) -> Array:
    """An image's luminance in [0, 1] (8 or 16 bits, grey or colour, Rec. 709 weights)."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as img:
            img.load()
            a = np.asarray(img)
    except (OSError, UnidentifiedImageError) as exc:
        raise UsageError(f"{path}: not an image we can read ({exc})") from None
    scale = 65535.0 if a.dtype == np.uint16 or a.max(initial=0) > 255 else 255.0
    f = a.astype(np.float64) / scale
    if f.ndim == 3:
        f = f[..., :3] @ np.array([0.2126, 0.7152, 0.0722]) if f.shape[-1] >= 3 else f[..., 0]
    return np.asarray(f, dtype=np.float64)


def gradients(h: Array) -> tuple[Array, Array]:
    """∂h/∂x (right) and ∂h/∂y (up the picture) per pixel, by Scharr's filter (its kernels
    span two pixels: halved)."""
    from skimage import filters

    return filters.scharr_v(h) / 2.0, -filters.scharr_h(h) / 2.0


def from_photo(
    gray: Array,
    *,
    strength: float = DEFAULT_STRENGTH,
    blur: float = 0.0,
    highpass: float = 0.0,
    convention: str = "opengl",
) -> npt.NDArray[np.uint8]:
    """An RGB normal map (uint8, image order) from a photo's luminance."""
    from skimage import filters

    if convention not in CONVENTIONS:
        raise UsageError(f"unknown convention {convention!r}; choose opengl or directx")
    h = np.asarray(gray, dtype=np.float64)
    if blur > 0:
        h = filters.gaussian(h, sigma=blur, mode="reflect")
    if highpass > 0:  # the photo's light falls off across it: not relief
        h = h - filters.gaussian(h, sigma=highpass, mode="reflect")
    dx, dy = gradients(h)
    sign = 1.0 if convention == "opengl" else -1.0
    n = np.stack([-strength * dx, -sign * strength * dy, np.ones_like(h)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    from grader.assets import encode_normals

    return encode_normals(n)


@dataclass(frozen=True)
class Finding:
    id: str
    passed: bool | None  # None: could not be told
    value: float
    threshold: float
    message: str
    hint: str


def curl(n: Array, convention: str) -> float:
    """The curl of the slopes the normals imply under ``convention``, relative to their
    size: 0 for the normals of a height field."""
    nz = np.maximum(n[..., 2], 1e-3)
    sign = 1.0 if convention == "opengl" else -1.0
    gx, gy = -n[..., 0] / nz, -sign * n[..., 1] / nz  # slopes along x right, y up
    dgx_dy = -np.gradient(gx, axis=0)  # rows go down the picture
    dgy_dx = np.gradient(gy, axis=1)
    size = max(float(np.mean(np.abs(dgx_dy) + np.abs(dgy_dx))), 1e-9)
    return float(np.mean(np.abs(dgx_dy - dgy_dx))) / size


def check(
    normal_rgb: npt.NDArray[np.uint8], *, photo: Array | None = None, expect: str = "opengl"
) -> list[Finding]:
    """What makes a normal map right, each with a number, a threshold and a hint."""
    from grader.assets import decode_normals

    n = decode_normals(np.ascontiguousarray(normal_rgb[..., :3])).astype(np.float64)
    length = np.linalg.norm(n, axis=-1)
    length_error = float(np.mean(np.abs(length - 1.0)))
    below = float(np.mean(n[..., 2] <= 0.0))
    out = [
        Finding(
            "unit_length",
            length_error <= MAX_LENGTH_ERROR,
            length_error,
            MAX_LENGTH_ERROR,
            f"decoded normals are {length_error:.3f} from unit length on average",
            "normalise each normal before encoding it as (n + 1) / 2 · 255",
        ),
        Finding(
            "points_out",
            below <= MAX_BELOW_SURFACE,
            below,
            MAX_BELOW_SURFACE,
            f"{below:.1%} of the normals point into the surface (z <= 0)",
            "z is out of the surface: blue must stay above 128 everywhere",
        ),
    ]
    other = CONVENTIONS[1 - CONVENTIONS.index(expect)]
    mine, flipped = curl(n, expect), curl(n, other)
    if mine > MAX_CURL and flipped <= MAX_CURL:
        said = f"; with the green flipped ({other}) it is {flipped:.3f}: see the convention"
    else:
        said = ""
    out.append(
        Finding(
            "integrable",
            mine <= MAX_CURL or flipped <= MAX_CURL,
            mine,
            MAX_CURL,
            f"curl of the slopes the normals imply ({expect}): {mine:.3f} of their size{said}",
            "a normal map made from one height field has no curl: derive it from a height "
            "(or photo), do not paint or blend its channels separately",
        )
    )
    if photo is None:
        # without a photo, the convention under which the map is a height field's is its own
        told = (mine <= MAX_CURL) != (flipped <= MAX_CURL)
        found = expect if mine <= MAX_CURL else other
        out.append(
            Finding(
                "convention",
                (found == expect) if told else None,
                mine if told else float("nan"),
                MAX_CURL,
                f"the normals are a height field's only as {found} reads them"
                if told
                else "not told from the map alone: give --photo to compare with its shading",
                f"this lab expects {expect}: flip the green channel (255 - g)"
                if told and found != expect
                else f"this lab expects the {expect} convention (opengl: green up the picture)",
            )
        )
        return out
    if photo.shape != n.shape[:2]:
        raise UsageError(
            f"the photo is {photo.shape[1]}x{photo.shape[0]}, the normal map "
            f"{n.shape[1]}x{n.shape[0]}: give the photo the map was made from"
        )
    _, dy = gradients(photo)
    # brighter up the picture means relief rising upwards: an OpenGL green turns down there
    r = float(np.corrcoef(-dy.ravel(), n[..., 1].ravel())[0, 1]) if dy.std() > 0 else 0.0
    found = "opengl" if r > 0 else "directx"
    told = abs(r) >= MIN_CONVENTION_EVIDENCE
    out.append(
        Finding(
            "convention",
            (found == expect) if told else None,
            r,
            MIN_CONVENTION_EVIDENCE,
            f"green follows the photo's shading as {found} does (correlation {r:+.2f})"
            if told
            else f"the photo's shading does not tell the convention (correlation {r:+.2f})",
            f"this lab expects {expect}: flip the green channel (255 - g)"
            if told and found != expect
            else f"this lab expects the {expect} convention",
        )
    )
    return out
