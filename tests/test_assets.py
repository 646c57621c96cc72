"""The normal-mapping textures: consistent with one height field, OpenGL convention, tiling.

The committed PNGs are what the grader renders with, so most tests read those files; the
reference normals here are computed independently of ``grader.assets.normal_map``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from grader import assets

ROOT = Path(__file__).resolve().parent.parent
ASSET_DIR = ROOT / "grader" / "data" / "scenes" / "normal-mapping" / "assets"
SCRIPT = ROOT / "scripts" / "make_assets.py"
PNGS = ("diffuse.png", "normal.png", "height.png")


def _u8(path: Path) -> np.ndarray:
    """The file's 8-bit colours, row 0 = v = 0, as the shader's texture sees them."""
    return np.rint(assets.load_png(path, size=assets.SIZE).astype(np.float64) * 255).astype(
        np.uint8
    )


def _reference_normals(h: np.ndarray, strength: float) -> np.ndarray:
    """normalize(-s dh/du, -s dh/dv, 1), u, v in [0, 1], periodic central differences."""
    hh = h.astype(np.float64)
    size_v, size_u = hh.shape
    dh_du = np.empty_like(hh)
    dh_du[:, 1:-1] = hh[:, 2:] - hh[:, :-2]
    dh_du[:, 0] = hh[:, 1] - hh[:, -1]
    dh_du[:, -1] = hh[:, 0] - hh[:, -2]
    dh_dv = np.empty_like(hh)
    dh_dv[1:-1] = hh[2:] - hh[:-2]
    dh_dv[0] = hh[1] - hh[-1]
    dh_dv[-1] = hh[0] - hh[-2]
    n = np.stack(
        [-strength * dh_du * size_u / 2, -strength * dh_dv * size_v / 2, np.ones_like(hh)], axis=-1
    )
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _angles_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between the directions of two vector fields, in degrees."""
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    return np.degrees(np.arccos(np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)))


@pytest.fixture(scope="module")
def committed() -> dict[str, np.ndarray]:
    """The committed textures as float arrays, row 0 = v = 0."""
    return {name: assets.load_png(ASSET_DIR / name, size=assets.SIZE) for name in PNGS}


def test_committed_normals_are_unit_length() -> None:
    n = assets.decode_normals(_u8(ASSET_DIR / "normal.png")).astype(np.float64)
    err = np.abs(np.linalg.norm(n, axis=-1) - 1.0)
    bound = np.sqrt(3) / 255  # every component is within half a step (1/255) of the exact one
    assert err.max() <= bound + 1e-6, (
        f"max | |n| - 1 | = {err.max():.5f} (mean {err.mean():.5f}) exceeds the 8-bit "
        f"quantization bound {bound:.5f}"
    )
    assert n[..., 2].min() > 0, f"normal z must point out of the surface, min z {n[..., 2].min()}"


def test_committed_normals_match_height_gradients(committed: dict[str, np.ndarray]) -> None:
    decoded = assets.decode_normals(_u8(ASSET_DIR / "normal.png")).astype(np.float64)
    ref = _reference_normals(committed["height.png"], assets.DEFAULT_STRENGTH)
    err = _angles_deg(decoded, ref)
    # 8-bit rounding moves each component by at most 1/255: at most about 0.39°.
    assert err.max() < 0.5 and err.mean() < 0.25, (
        f"normal.png vs gradient of height.png: max {err.max():.3f}°, mean {err.mean():.4f}° "
        "(thresholds 0.5°, 0.25°)"
    )
    # The comparison can tell conventions apart: a DirectX-style map (green = -B) is far off.
    flipped = decoded * np.array([1.0, -1.0, 1.0])
    wrong = _angles_deg(flipped, ref)
    assert wrong.mean() > 10 * err.mean(), (
        f"green-flipped map mean error {wrong.mean():.3f}° vs {err.mean():.4f}°: test is blind"
    )


def test_relief_strength_is_visible_but_not_extreme(committed: dict[str, np.ndarray]) -> None:
    n = assets.decode_normals(_u8(ASSET_DIR / "normal.png")).astype(np.float64)
    tilt = np.degrees(np.arccos(np.clip(n[..., 2] / np.linalg.norm(n, axis=-1), -1, 1)))
    h = committed["height.png"]
    faces, grooves = tilt[h > 0.7].mean(), tilt[h < 0.6].mean()
    assert 10 <= tilt.mean() <= 25, f"mean tilt {tilt.mean():.1f}°, want 10–25°"
    assert grooves > 2 * faces, f"grooves {grooves:.1f}° should be steeper than faces {faces:.1f}°"
    assert np.percentile(tilt, 99) < 70, f"99th percentile tilt {np.percentile(tilt, 99):.1f}°"


@pytest.mark.parametrize("name", PNGS)
def test_textures_tile_seamlessly(committed: dict[str, np.ndarray], name: str) -> None:
    """Across each wrap-around edge the step is like a typical step between neighbours."""
    x = committed[name].astype(np.float64)
    for axis, what in ((0, "bottom/top (v)"), (1, "left/right (u)")):
        a = np.moveaxis(x, axis, 0)
        steps = np.abs(np.diff(a, axis=0)).reshape(a.shape[0] - 1, -1).mean(axis=1)
        seam = np.abs(a[0] - a[-1]).mean()
        median = float(np.median(steps))
        assert seam <= 1.5 * median, (
            f"{name}: mean step across the {what} seam {seam:.4f} vs median step between "
            f"neighbouring lines {median:.4f} (allowed 1.5×)"
        )


def test_generator_tiles_for_any_size() -> None:
    h = assets.height_field(96, seed=3).astype(np.float64)
    wrapped = np.abs(np.roll(h, 1, axis=1) - h)[:, 0].mean()
    inner = np.median(np.abs(np.diff(h, axis=1)).mean(axis=0))
    assert wrapped <= 1.5 * inner, f"size 96: seam step {wrapped:.4f}, median step {inner:.4f}"


def test_opengl_convention_green_is_plus_v() -> None:
    size = 64
    ramp = np.linspace(0.0, 1.0, size, dtype=np.float32)
    along_v = np.repeat(ramp[:, None], size, axis=1)  # rows are v: height grows with v
    along_u = along_v.T.copy()
    cv = assets.encode_normals(assets.normal_map(along_v, strength=0.01))[1:-1, 1:-1]
    cu = assets.encode_normals(assets.normal_map(along_u, strength=0.01))[1:-1, 1:-1]
    assert cv[..., 1].max() < 128 and np.all(cv[..., 0] == 128), (
        f"height rising along +v: green {cv[..., 1].min()}..{cv[..., 1].max()} should be < 128, "
        f"red {cv[..., 0].min()}..{cv[..., 0].max()} should be 128"
    )
    assert cu[..., 0].max() < 128 and np.all(cu[..., 1] == 128), (
        f"height rising along +u: red {cu[..., 0].min()}..{cu[..., 0].max()} should be < 128"
    )


def test_png_shows_bumps_lit_from_above(tmp_path: Path) -> None:
    """In the file (top row = v = 1) a dome's upper half faces up: green > 0.5 there."""
    size = 64
    yy, xx = np.mgrid[0:size, 0:size]
    dome = np.exp(-((xx - 32) ** 2 + (yy - 32) ** 2) / 100.0).astype(np.float32)
    path = tmp_path / "n.png"
    assets.save_png(path, assets.encode_normals(assets.normal_map(dome, strength=0.05)))
    raw = np.asarray(Image.open(path).convert("RGB")).astype(int)  # as a viewer shows it
    top, bottom = raw[20:28, 28:36, 1].mean(), raw[36:44, 28:36, 1].mean()
    assert top > 140 and bottom < 116, f"green above the dome {top:.0f}, below {bottom:.0f}"
    loaded = np.rint(assets.load_png(path) * 255)
    assert np.array_equal(loaded, raw[::-1]), "load_png must flip rows back to row 0 = v = 0"


def test_png_round_trip_8_and_16_bit(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, (32, 48, 3), dtype=np.uint8)
    gray16 = rng.integers(0, 65536, (32, 48), dtype=np.uint16)
    assets.save_png(tmp_path / "c.png", rgb)
    assets.save_png(tmp_path / "h.png", gray16, bits=16)
    back = np.rint(assets.load_png(tmp_path / "c.png", size=(48, 32)) * 255).astype(np.uint8)
    back16 = np.rint(assets.load_png(tmp_path / "h.png").astype(np.float64) * 65535)
    assert np.array_equal(back, rgb), "8-bit RGB did not survive save/load"
    assert np.array_equal(back16.astype(np.uint16), gray16), "16-bit gray did not survive"
    assert Image.open(tmp_path / "h.png").mode.startswith("I"), "height must be 16-bit"
    assert Image.open(ASSET_DIR / "height.png").mode.startswith("I"), "height.png not 16-bit"


def test_encode_decode_normals() -> None:
    rng = np.random.default_rng(1)
    n = rng.normal(size=(1000, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    c = assets.encode_normals(n)
    err = np.abs(assets.decode_normals(c) - n).max()
    assert c.dtype == np.uint8 and err <= 1 / 255 + 1e-6, f"round trip error {err:.5f} > 1/255"
    assert assets.decode_normals(np.array([0, 255], dtype=np.uint8)).tolist() == [-1.0, 1.0]
    with pytest.raises(TypeError):
        assets.decode_normals(np.zeros(3, dtype=np.float32))


def test_make_assets_check_passes_on_committed_files() -> None:
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, f"committed assets are stale:\n{proc.stdout}{proc.stderr}"


def test_make_assets_check_detects_changes(tmp_path: Path) -> None:
    copy = tmp_path / "assets"
    shutil.copytree(ASSET_DIR, copy)
    c = _u8(copy / "normal.png")
    c[100, 200, 1] ^= 1
    assets.save_png(copy / "normal.png", c)
    (copy / "README.md").unlink()
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), "--check", "--dir", str(copy)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 1, f"exit {proc.returncode}, want 1:\n{proc.stderr}"
    assert "normal.png: 1 values differ" in proc.stderr, proc.stderr
    assert "README.md" in proc.stderr and "diffuse.png" not in proc.stderr, proc.stderr


def test_generator_is_deterministic_and_in_range() -> None:
    a, b = assets.height_field(128), assets.height_field(128)
    other = assets.height_field(128, seed=8)
    assert a.dtype == np.float32 and a.shape == (128, 128)
    assert np.array_equal(a, b), "same seed must give the same height field"
    assert not np.array_equal(a, other), "a different seed must give a different wall"
    assert a.min() >= 0.0 and a.max() <= 1.0, f"height outside [0, 1]: {a.min()}..{a.max()}"
    col = assets.albedo(a)
    assert col.shape == (128, 128, 3) and col.dtype == np.float32
    assert np.array_equal(col, assets.albedo(a)) and col.min() >= 0 and col.max() <= 1


def test_albedo_looks_like_bricks(committed: dict[str, np.ndarray]) -> None:
    col, h = committed["diffuse.png"].astype(np.float64), committed["height.png"]
    brick, mortar = col[h > 0.7], col[h < 0.25]
    r, g, b = brick.mean(axis=0)
    assert r > 1.8 * g and g > b, f"bricks should be red-brown, mean rgb {r:.2f} {g:.2f} {b:.2f}"
    spread = (mortar.max(axis=1) - mortar.min(axis=1)).mean()
    assert spread < 0.08 and 0.3 < mortar.mean() < 0.8, (
        f"mortar should be mid grey: mean {mortar.mean():.2f}, channel spread {spread:.3f}"
    )
    assert 0.1 < (h < 0.4).mean() < 0.3, f"mortar covers {(h < 0.4).mean():.0%} of the tile"


def test_committed_files_are_small() -> None:
    for name in PNGS:
        kib = (ASSET_DIR / name).stat().st_size / 1024
        assert kib < 600, f"{name} is {kib:.0f} KiB"


def test_load_png_rejects_garbage(tmp_path: Path) -> None:
    text = tmp_path / "text.png"
    text.write_bytes(b"this is not an image")
    jpeg = tmp_path / "photo.png"
    Image.new("RGB", (16, 16), (200, 50, 50)).save(jpeg, format="JPEG")
    good = tmp_path / "good.png"
    assets.save_png(good, np.zeros((16, 16, 3), dtype=np.uint8))
    truncated = tmp_path / "truncated.png"
    truncated.write_bytes((ASSET_DIR / "normal.png").read_bytes()[:5000])

    for path, words in (
        (text, "not a readable PNG"),
        (jpeg, "not a PNG file (it is JPEG)"),
        (truncated, "not a readable PNG"),
    ):
        with pytest.raises(ValueError, match="PNG") as info:
            assets.load_png(path)
        assert str(path) in str(info.value) and words in str(info.value), str(info.value)
    with pytest.raises(ValueError, match=r"expected 512x512 pixels, got 16x16") as info:
        assets.load_png(good, size=512)
    assert str(good) in str(info.value)
    with pytest.raises(FileNotFoundError):
        assets.load_png(tmp_path / "missing.png")
