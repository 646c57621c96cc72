"""The normal-mapping cube's textures, all derived from one procedural brick height field.

Generating the diffuse map, the normal map and the height map from the same height field keeps
the normal map exactly consistent with the relief, so a grader can predict the shading a correct
shader produces and tests can check the normal map against the height's gradients.

Array convention (everywhere in this module): ``a[row, col]`` with row index = v (row 0 is
v = 0, the bottom of the texture in OpenGL) and column index = u. Such an array can be handed
to ``glTexImage2D`` as is. PNG files store v = 1 in their top row, so they look right in an
image viewer; :func:`save_png` and :func:`load_png` flip the rows.

Pure numpy; Pillow is imported only by the PNG functions.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float32]
U8Array = npt.NDArray[np.uint8]
_F64 = npt.NDArray[np.float64]

#: Texture edge length of the committed assets, in pixels.
SIZE = 512
#: Brick courses (rows) and bricks per course in one tile: large enough to read on a 2-unit face.
BRICK_ROWS = 4
BRICKS_PER_ROW = 2
#: Relief depth of h = 1 in texture-coordinate units (u, v in [0, 1]): the slope scale of
#: :func:`normal_map`. With one tile per 2-unit cube face the bricks stand about 0.03 units proud
#: of the mortar. Tilt of the normals from +z: 13° on average (brick faces 8°, joints and bevels
#: 24°, 1% of the pixels above 57°), clearly visible in the lighting without looking extreme.
DEFAULT_STRENGTH = 0.025

# Geometry in fractions of the tile edge, so that any size gives the same wall.
_MORTAR = 0.022  # joint width
_BEVEL = 0.018  # width of the brick edges' slope down into the joint
_CORNER = 0.012  # corner radius of a brick
_EDGE_WOBBLE = 0.003  # irregularity of the brick outlines

_MORTAR_LEVEL = 0.16
_BRICK_LEVEL = 0.80


def _check_size(size: int) -> None:
    """Reject sizes too small to hold the brick pattern (callers pass user input)."""
    if not isinstance(size, int) or size < 64:
        raise ValueError(f"texture size must be an int >= 64, got {size!r}")


def _smoothstep(e0: float, e1: float, x: _F64) -> _F64:
    """Hermite step, so bevels and colour blends have no kinks."""
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _noise(size: int, rng: np.random.Generator, k_lo: float, k_hi: float, beta: float) -> _F64:
    """Periodic, isotropic noise with unit standard deviation: white noise filtered to the band
    of k_lo..k_hi cycles per tile with a 1/k^beta spectrum. Built in the Fourier domain, so it
    wraps exactly at the edges (the texture tiles) and has no lattice artefacts."""
    white = rng.standard_normal((size, size))
    k1 = np.fft.fftfreq(size, 1.0 / size)
    k = np.hypot(k1[:, None], k1[None, :])
    band = _smoothstep(0.5 * k_lo, k_lo, k) * _smoothstep(2.0 * k_hi, k_hi, k)
    gain = band / np.maximum(k, 1.0) ** beta
    out: _F64 = np.fft.ifft2(np.fft.fft2(white) * gain).real
    std = float(out.std())
    return out / std if std > 0 else out


def _dots(size: int, rng: np.random.Generator, count: int, r_lo: float, r_hi: float) -> _F64:
    """``count`` soft round spots in [0, 1] at random places, radii r_lo..r_hi pixels, with
    wrap-around distances so spots on an edge continue on the opposite one."""
    out = np.zeros((size, size))
    reach = int(np.ceil(r_hi)) + 1
    for cy, cx, r in zip(
        rng.uniform(0, size, count),
        rng.uniform(0, size, count),
        rng.uniform(r_lo, r_hi, count),
        strict=True,
    ):
        iy = np.arange(int(cy) - reach, int(cy) + reach + 1)
        ix = np.arange(int(cx) - reach, int(cx) + reach + 1)
        d = np.hypot((iy + 0.5 - cy)[:, None], (ix + 0.5 - cx)[None, :]) / r
        win = np.ix_(iy % size, ix % size)
        out[win] = np.maximum(out[win], _smoothstep(1.0, 0.0, d))
    return out


def _brick_layout(size: int) -> tuple[npt.NDArray[np.intp], _F64, _F64, _F64]:
    """Running bond layout: per pixel the brick index, the position inside the brick (-0.5..0.5
    of its width and height) and the depth inside its rounded outline in pixels (< 0 in mortar).

    The pattern is shifted by half a course and a quarter brick so that the tile's edges run
    through brick faces, not along joints: a seam there would show, so tiling is really tested.
    """
    y = (np.arange(size) + 0.5) / size * BRICK_ROWS + 0.5
    row = np.floor(y).astype(np.intp) % BRICK_ROWS
    fy = y - np.floor(y)
    x = (np.arange(size) + 0.5)[None, :] / size * BRICKS_PER_ROW + 0.25 + 0.5 * (row % 2)[:, None]
    col = np.floor(x).astype(np.intp) % BRICKS_PER_ROW
    fx = x - np.floor(x)
    fy2 = np.broadcast_to(fy[:, None], fx.shape)
    brick = row[:, None] * BRICKS_PER_ROW + col

    bw, bh = size / BRICKS_PER_ROW, size / BRICK_ROWS
    radius = _CORNER * size
    half_w = bw / 2 - _MORTAR * size / 2 - radius
    half_h = bh / 2 - _MORTAR * size / 2 - radius
    qx = np.abs((fx - 0.5) * bw) - half_w
    qy = np.abs((fy2 - 0.5) * bh) - half_h
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    inside = np.minimum(np.maximum(qx, qy), 0.0)
    depth = -(outside + inside - radius)
    return brick, fx - 0.5, fy2 - 0.5, depth


def height_field(size: int = SIZE, *, seed: int = 7) -> FloatArray:
    """A seamlessly tiling brick wall's height in [0, 1], shape (size, size), row = v.

    Recessed mortar joints, bevelled brick edges, per-brick height and tilt, surface noise and
    a few pits. Deterministic for a given seed (all random draws come from it).
    """
    _check_size(size)
    rng = np.random.default_rng([seed, 1])
    brick, lx, ly, depth = _brick_layout(size)
    n_bricks = BRICK_ROWS * BRICKS_PER_ROW

    level = _BRICK_LEVEL + 0.05 * rng.uniform(-1.0, 1.0, n_bricks)
    tilt = 0.03 * rng.uniform(-1.0, 1.0, (2, n_bricks))
    face = level[brick] + tilt[0][brick] * lx + tilt[1][brick] * ly
    face += 0.022 * _noise(size, rng, 6.0, 48.0, 1.0)
    face += 0.008 * _noise(size, rng, 48.0, 96.0, 0.5)
    face -= 0.07 * _dots(size, rng, 50, 2.0, 5.0)

    mortar = _MORTAR_LEVEL + 0.012 * _noise(size, rng, 24.0, 96.0, 0.5)

    wobble = _EDGE_WOBBLE * size * _noise(size, rng, 4.0, 24.0, 1.0)
    t = _smoothstep(0.0, _BEVEL * size, depth + wobble)
    h: FloatArray = np.clip(mortar + (face - mortar) * t, 0.0, 1.0).astype(np.float32)
    return h


def albedo(h: npt.ArrayLike, *, seed: int = 7) -> FloatArray:
    """Surface colour for height field ``h``: red-brown bricks with per-brick tint, grey mortar
    in the low parts, fine grain; shape (H, W, 3) in [0, 1].

    The brick/mortar split is taken from ``h`` itself so that colour and relief always agree.
    """
    hh = np.asarray(h, dtype=np.float64)
    if hh.ndim != 2 or hh.shape[0] != hh.shape[1]:
        raise ValueError(f"height field must be a square 2-D array, got shape {hh.shape}")
    size = hh.shape[0]
    _check_size(size)
    rng = np.random.default_rng([seed, 2])
    brick, _, _, _ = _brick_layout(size)
    n_bricks = BRICK_ROWS * BRICKS_PER_ROW

    palette = np.array(
        [[0.62, 0.24, 0.16], [0.52, 0.20, 0.14], [0.70, 0.33, 0.20], [0.42, 0.18, 0.13]]
    )
    pick = rng.integers(0, len(palette), n_bricks)
    mix = rng.uniform(0.0, 0.35, n_bricks)
    other = palette[rng.integers(0, len(palette), n_bricks)]
    base = palette[pick] * (1 - mix[:, None]) + other * mix[:, None]
    base *= rng.uniform(0.88, 1.12, n_bricks)[:, None]
    col = base[brick]

    grain = 0.05 * _noise(size, rng, 4.0, 32.0, 1.0) + 0.04 * _noise(size, rng, 32.0, 128.0, 0.3)
    col = col * (1.0 + grain)[..., None]
    speck = _dots(size, rng, 220, 1.0, 2.5)
    col = col * (1.0 - 0.45 * speck)[..., None]

    mortar_noise = 0.035 * _noise(size, rng, 16.0, 128.0, 0.5)
    mortar = np.array([0.60, 0.58, 0.54])[None, None, :] * (1.0 + mortar_noise)[..., None]

    # Brick colour from the bevel's middle up; darken the deepest mortar a little (dirt).
    cover = _smoothstep(0.30, 0.55, hh)[..., None]
    cavity = 1.0 - 0.25 * _smoothstep(0.25, 0.10, hh)[..., None]
    out = (mortar * (1.0 - cover) + col * cover) * cavity
    return np.clip(out, 0.0, 1.0).astype(np.float32)


def normal_map(h: npt.ArrayLike, *, strength: float = DEFAULT_STRENGTH) -> FloatArray:
    """Tangent-space unit normals of height field ``h`` (OpenGL convention), shape (H, W, 3).

    x along +u (tangent T), y along +v (bitangent B, green = +B), z out of the surface:
    n = normalize(-s·∂h/∂u, -s·∂h/∂v, 1), derivatives with respect to u, v in [0, 1] by periodic
    central differences (the texture tiles). ``strength`` s is the relief depth of h = 1 in
    texture-coordinate units.
    """
    hh = np.asarray(h, dtype=np.float64)
    if hh.ndim != 2:
        raise ValueError(f"height field must be 2-D, got shape {hh.shape}")
    rows, cols = hh.shape
    dh_du = (np.roll(hh, -1, axis=1) - np.roll(hh, 1, axis=1)) * (cols / 2.0)
    dh_dv = (np.roll(hh, -1, axis=0) - np.roll(hh, 1, axis=0)) * (rows / 2.0)
    n = np.stack([-strength * dh_du, -strength * dh_dv, np.ones_like(hh)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return n.astype(np.float32)


def encode_normals(n: npt.ArrayLike) -> U8Array:
    """Unit vectors to 8-bit colours, c = round((n + 1) / 2 · 255): the lab's encoding."""
    nn = np.asarray(n, dtype=np.float64)
    return np.clip(np.rint((nn + 1.0) * 0.5 * 255.0), 0, 255).astype(np.uint8)


def decode_normals(c: npt.ArrayLike) -> FloatArray:
    """8-bit colours to normals as the shader decodes them, c/255·2 - 1 (not renormalized)."""
    cc = np.asarray(c)
    if cc.dtype != np.uint8:
        raise TypeError(f"decode_normals expects uint8 colours, got {cc.dtype}")
    n: FloatArray = cc.astype(np.float32) / np.float32(255.0) * np.float32(2.0) - np.float32(1.0)
    return n


def _quantize(array: npt.ArrayLike, bits: int) -> npt.NDArray[np.uint8] | npt.NDArray[np.uint16]:
    """Floats in [0, 1] to integers of ``bits`` depth; integer arrays must already fit."""
    a = np.asarray(array)
    target = np.uint8 if bits == 8 else np.uint16
    if a.dtype.kind in "ui":
        if a.size and (a.min() < 0 or a.max() > (1 << bits) - 1):
            raise ValueError(f"integer values out of range for {bits}-bit PNG")
        return a.astype(target)
    if a.dtype.kind != "f":
        raise TypeError(f"cannot save a {a.dtype} array as PNG")
    if a.size and not np.all(np.isfinite(a)):
        raise ValueError("cannot save NaN/Inf as PNG")
    scale = float((1 << bits) - 1)
    return np.rint(np.clip(a.astype(np.float64), 0.0, 1.0) * scale).astype(target)


def save_png(path: str | Path, array: npt.ArrayLike, *, bits: int = 8) -> None:
    """Write ``array`` (row 0 = v = 0) as a PNG with v = 1 in the top row, as viewers show it.

    Floats are taken as [0, 1]; integer arrays are written as they are. (H, W) is grayscale,
    (H, W, 3) RGB, (H, W, 4) RGBA; ``bits=16`` is for grayscale only (the height map). The bytes
    are deterministic: no metadata, fixed compression.
    """
    from PIL import Image

    if bits not in (8, 16):
        raise ValueError(f"bits must be 8 or 16, got {bits}")
    q = _quantize(array, bits)
    if q.ndim == 2:
        mode = "L" if bits == 8 else "I;16"
    elif q.ndim == 3 and q.shape[2] in (3, 4) and bits == 8:
        mode = "RGB" if q.shape[2] == 3 else "RGBA"
    else:
        raise ValueError(f"cannot save shape {q.shape} as a {bits}-bit PNG")
    flipped = np.ascontiguousarray(q[::-1])
    if mode == "I;16":
        img = Image.frombytes("I;16", (q.shape[1], q.shape[0]), flipped.astype("<u2").tobytes())
    else:
        img = Image.fromarray(flipped)
    img.save(Path(path), format="PNG", optimize=False, compress_level=9)


def load_png(path: str | Path, *, size: int | tuple[int, int] | None = None) -> FloatArray:
    """Read a PNG written top row first (v = 1 on top) into an array with row 0 = v = 0.

    Returns float32 in [0, 1], shape (H, W) for grayscale, (H, W, C) otherwise; 16-bit
    grayscale keeps its precision. ``size`` (edge length or (width, height)) is enforced.
    Raises ValueError naming the file if it is not a readable PNG or has the wrong size
    (FileNotFoundError if it does not exist).
    """
    from PIL import Image, UnidentifiedImageError

    p = Path(path)
    try:
        with Image.open(p) as img:
            img.load()
            fmt, mode = img.format, img.mode
            if mode in ("I;16", "I;16B", "I;16L", "I"):
                data = np.asarray(img).astype(np.float64) / 65535.0
            elif mode in ("L", "LA", "RGB", "RGBA"):
                data = np.asarray(img).astype(np.float64) / 255.0
            else:  # 1-bit, palette: expand to 8 bits per channel
                has_alpha = "A" in img.getbands() or "transparency" in img.info
                conv = img.convert("L" if mode == "1" else "RGBA" if has_alpha else "RGB")
                data = np.asarray(conv).astype(np.float64) / 255.0
    except FileNotFoundError:
        raise
    except (
        UnidentifiedImageError,
        Image.DecompressionBombError,
        OSError,
        SyntaxError,
        ValueError,
    ) as exc:
        raise ValueError(f"{p}: not a readable PNG file ({exc})") from exc
    if fmt != "PNG":
        raise ValueError(f"{p}: not a PNG file (it is {fmt or 'of unknown format'})")
    if size is not None:
        want = (size, size) if isinstance(size, int) else (size[0], size[1])
        got = (data.shape[1], data.shape[0])
        if got != want:
            raise ValueError(f"{p}: expected {want[0]}x{want[1]} pixels, got {got[0]}x{got[1]}")
    out: FloatArray = np.ascontiguousarray(np.clip(data[::-1], 0.0, 1.0), dtype=np.float32)
    return out
