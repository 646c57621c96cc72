"""The advanced task's normal maps: `normalmap` against a height field whose normals are known,
and `check-normalmap` on maps with each fault."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from grader import normalmaps
from grader.assets import decode_normals, encode_normals

ROOT = Path(__file__).resolve().parent.parent
ASSETS = ROOT / "grader" / "data" / "scenes" / "normal-mapping" / "assets"
PERIOD, AMPLITUDE, STRENGTH = 64.0, 0.25, 4.0
#: The angular error allowed on the smooth field (Scharr on 16-bit heights, 8-bit output).
MAX_MEAN_DEG, MAX_WORST_DEG = 0.5, 2.0


def synthetic(size: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """h = 0.5 + A sin(kx) sin(ky) (y up the picture) and its exact OpenGL normals."""
    row, x = np.mgrid[0:size, 0:size].astype(np.float64)
    y = size - 1 - row
    k = 2 * np.pi / PERIOD
    h = 0.5 + AMPLITUDE * np.sin(k * x) * np.sin(k * y)
    dx = AMPLITUDE * k * np.cos(k * x) * np.sin(k * y)
    dy = AMPLITUDE * k * np.sin(k * x) * np.cos(k * y)
    n = np.stack([-STRENGTH * dx, -STRENGTH * dy, np.ones_like(h)], axis=-1)
    return h, n / np.linalg.norm(n, axis=-1, keepdims=True)


def cli(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "grader", *map(str, args)],
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.fixture(scope="module")
def photo(tmp_path_factory: pytest.TempPathFactory) -> Path:
    h, _ = synthetic()
    path = tmp_path_factory.mktemp("photo") / "height.png"
    Image.fromarray(np.rint(h * 65535).astype(np.uint16)).save(path)
    return path


def test_normals_from_a_known_height_field(photo: Path, tmp_path: Path) -> None:
    out = tmp_path / "normal.png"
    proc = cli("normalmap", photo, "--out", out, "--strength", STRENGTH)
    assert proc.returncode == 0, proc.stderr
    got = decode_normals(np.asarray(Image.open(out).convert("RGB"))).astype(np.float64)
    got /= np.linalg.norm(got, axis=-1, keepdims=True)
    _, exact = synthetic()
    inner = (slice(3, -3), slice(3, -3))  # the filter's border
    angle = np.degrees(np.arccos(np.clip((got * exact).sum(-1), -1, 1)))[inner]
    assert angle.mean() <= MAX_MEAN_DEG and angle.max() <= MAX_WORST_DEG, (
        f"angular error mean {angle.mean():.3f} deg, worst {angle.max():.3f} deg"
    )


def test_the_directx_convention_flips_green(photo: Path, tmp_path: Path) -> None:
    maps = {}
    for convention in ("opengl", "directx"):
        out = tmp_path / f"{convention}.png"
        assert cli("normalmap", photo, "--out", out, "--convention", convention).returncode == 0
        maps[convention] = np.asarray(Image.open(out).convert("RGB")).astype(int)
    gl, dx = maps["opengl"], maps["directx"]
    assert np.array_equal(gl[..., [0, 2]], dx[..., [0, 2]])
    assert np.abs(gl[..., 1] + dx[..., 1] - 255).max() <= 1, "green is not 255 - green"


def lab_map() -> np.ndarray:
    return np.asarray(Image.open(ASSETS / "normal.png").convert("RGB"))


def findings(rgb: np.ndarray, photo: np.ndarray | None = None) -> dict[str, normalmaps.Finding]:
    return {f.id: f for f in normalmaps.check(rgb, photo=photo)}


def test_the_labs_own_map_is_right() -> None:
    found = findings(lab_map(), normalmaps.load_gray(ASSETS / "height.png"))
    assert all(f.passed for f in found.values()), {k: (f.passed, f.value) for k, f in found.items()}


def test_a_flipped_green_is_the_conventions_finding() -> None:
    rgb = lab_map().copy()
    rgb[..., 1] = 255 - rgb[..., 1]
    for photo in (None, normalmaps.load_gray(ASSETS / "height.png")):
        found = findings(rgb, photo)
        assert found["convention"].passed is False, found["convention"]
        assert "flip the green" in found["convention"].hint
        assert found["integrable"].passed and found["unit_length"].passed


def test_unnormalised_and_inward_normals_are_found() -> None:
    n = decode_normals(lab_map()).astype(np.float64)
    short = findings(encode_normals(n * 0.7))
    assert short["unit_length"].passed is False, short["unit_length"].value
    inward = n.copy()
    inward[:40, :, 2] *= -1
    found = findings(encode_normals(inward))
    assert found["points_out"].passed is False and found["points_out"].value > 0.05


def test_a_painted_map_is_not_integrable() -> None:
    rng = np.random.default_rng(7)
    n = np.concatenate([rng.normal(0, 0.3, (256, 256, 2)), np.ones((256, 256, 1))], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    found = findings(encode_normals(n))
    assert found["integrable"].passed is False, found["integrable"].value


def test_the_cli_says_what_to_fix(tmp_path: Path) -> None:
    rgb = lab_map().copy()
    rgb[..., 1] = 255 - rgb[..., 1]
    bad = tmp_path / "flipped.png"
    Image.fromarray(rgb).save(bad)
    proc = cli("check-normalmap", bad, "--photo", ASSETS / "height.png")
    assert proc.returncode == 1, proc.stdout
    assert "✗ convention" in proc.stdout and "flip the green channel" in proc.stdout, proc.stdout
    assert cli("check-normalmap", ASSETS / "normal.png").returncode == 0
