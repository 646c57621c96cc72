"""`shader-grader explore shadow-edges`: the steps of a shadow edge shrink with the map's size
and PCF turns them into a ramp, measured on the picture's own tiles."""

from __future__ import annotations

import itertools
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from grader import explore

ROOT = Path(__file__).resolve().parent.parent
PX, GAP, LABEL, TOP = 200, 6, 22, 26  # explore._sheet's layout


@pytest.fixture(scope="module")
def picture(tmp_path_factory: pytest.TempPathFactory) -> np.ndarray:
    out = tmp_path_factory.mktemp("explore") / "edges.png"
    proc = subprocess.run(
        [sys.executable, "-m", "grader", "explore", "shadow-edges", "--out", str(out)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return np.asarray(Image.open(out).convert("L"), dtype=np.float64) / 255.0


def tile(img: np.ndarray, row: int, col: int) -> np.ndarray:
    y = TOP + row * (LABEL + PX + GAP) + LABEL
    x = GAP + col * (PX + GAP)
    return img[y : y + PX, x : x + PX]


def shadowed(t: np.ndarray) -> np.ndarray:
    """Shadowed pixels: ambient light only is far darker than any lit texture."""
    return t < 0.3


def test_the_picture_has_every_size_and_row(picture: np.ndarray) -> None:
    sizes = len(explore._settings()["sizes"])
    assert picture.shape[1] == sizes * (PX + GAP) + GAP, picture.shape
    assert picture.shape[0] > TOP + 3 * (LABEL + PX + GAP), picture.shape


def test_a_larger_map_makes_the_steps_smaller(picture: np.ndarray) -> None:
    """The staircase is the area where a map's shadow differs from the finest map's."""
    finest = shadowed(tile(picture, 0, 4))
    steps = [float((shadowed(tile(picture, 0, c)) != finest).mean()) for c in range(4)]
    assert all(a > b for a, b in itertools.pairwise(steps)), f"staircase area by size: {steps}"
    assert steps[0] > 3 * steps[3], f"staircase area by size: {steps}"


def test_pcf_turns_the_steps_into_a_ramp(picture: np.ndarray) -> None:
    nearest, pcf = tile(picture, 0, 1), tile(picture, 1, 1)
    between = [float(((t > 0.2) & (t < 0.45)).mean()) for t in (nearest, pcf)]
    assert between[1] > 1.5 * between[0], f"pixels between shadow and light: {between}"


def test_a_shadow_mapping_checks_html_report_explains_the_edges(tmp_path: Path) -> None:
    from grader import api

    refs = ROOT / "grader" / "data" / "reference_shaders"
    for name, shown in (("shadow_mapping.frag", True), ("normal_mapping_blinn.frag", False)):
        html = tmp_path / f"{name}.html"
        api.check(path=refs / name, html=html)
        page = html.read_text(encoding="utf-8")
        assert ("<h2 id=explain-h>Why shadow edges look jagged</h2>" in page) == shown, name
        if shown:
            assert explore.CAPTION in page, "the caption is the page's text"
            assert page.count("data:image/webp;base64,") == 3 * 3 + 1, "3 poses x 3, and it"
            assert len(page.encode()) <= 150_000, f"the report is {len(page.encode())} bytes"
