"""Image files: linear float renders to 8-bit PNG, contact sheets."""

from __future__ import annotations

import io

import numpy as np


def to_png_bytes(img: np.ndarray, *, compress_level: int = 6) -> bytes:
    """Clamp a linear float image to [0, 1] and encode it as 8-bit PNG; NaN shows as magenta."""
    from PIL import Image

    rgb = np.asarray(img, dtype=np.float32)[..., :3]
    bad = ~np.isfinite(rgb).all(axis=-1)
    out = np.clip(np.nan_to_num(rgb, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)
    out[bad] = (1.0, 0.0, 1.0)
    buf = io.BytesIO()
    Image.fromarray((out * 255.0 + 0.5).astype(np.uint8), "RGB").save(
        buf, format="PNG", compress_level=compress_level
    )
    return buf.getvalue()


def to_web_bytes(img: np.ndarray, *, quality: int = 70) -> bytes:
    """The same picture as to_png_bytes, as lossy WebP (JPEG where Pillow lacks WebP): an HTML
    report embeds dozens of them, and a feedback zip holds one report per student."""
    from PIL import Image, features

    png = to_png_bytes(img, compress_level=0)
    pic = Image.open(io.BytesIO(png))
    buf = io.BytesIO()
    if features.check("webp"):
        pic.save(buf, format="WEBP", quality=quality, method=4)
    else:
        pic.save(buf, format="JPEG", quality=quality)
    return buf.getvalue()


def contact_sheet(images: list[np.ndarray], *, columns: int = 4, gap: int = 4) -> np.ndarray:
    """Tile renders of one size into one picture, left to right, top to bottom."""
    h, w = images[0].shape[:2]
    rows = -(-len(images) // columns)
    cols = min(columns, len(images))
    sheet = np.ones((rows * h + (rows - 1) * gap, cols * w + (cols - 1) * gap, 3), np.float32)
    for i, img in enumerate(images):
        r, c = divmod(i, columns)
        sheet[r * (h + gap) : r * (h + gap) + h, c * (w + gap) : c * (w + gap) + w] = img[..., :3]
    return sheet


def heat(diff: np.ndarray, *, full_scale: float = 0.25) -> np.ndarray:
    """A per-pixel difference as a heat map: black (none), red, yellow, white (>= full_scale)."""
    t = np.clip(np.nan_to_num(np.asarray(diff, np.float32), nan=full_scale) / full_scale, 0.0, 1.0)
    return np.stack([np.clip(t * 3, 0, 1), np.clip(t * 3 - 1, 0, 1), np.clip(t * 3 - 2, 0, 1)], -1)
