"""The advanced task's wall: the student's shader with their photo and its normal map, without
and with the normal map (`render --scene wall`)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
SHADER = ROOT / "grader" / "data" / "reference_shaders" / "normal_mapping_blinn.frag"
PHOTO = ROOT / "grader" / "data" / "scenes" / "normal-mapping" / "assets" / "diffuse.png"


def cli(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "grader", *map(str, args)],
        capture_output=True,
        text=True,
        check=False,
    )


def test_the_wall_without_and_with_the_normal_map(tmp_path: Path) -> None:
    normal = tmp_path / "normal.png"
    assert cli("normalmap", PHOTO, "--out", normal, "--blur", "1").returncode == 0
    out = tmp_path / "wall"
    proc = cli(
        "render", SHADER, "--exercise", "normal-mapping", "--scene", "wall",
        "--diffuse", PHOTO, "--normal", normal, "--out", out, "--size", "128",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    without = sorted(out.glob("*_without.png"))
    with_ = sorted(out.glob("*_with.png"))
    assert len(without) == len(with_) == 3, sorted(p.name for p in out.iterdir())
    for a, b in zip(without, with_, strict=True):
        flat = np.asarray(Image.open(a), dtype=np.float64) / 255
        bumped = np.asarray(Image.open(b), dtype=np.float64) / 255
        wall = flat.sum(-1) > 0.02  # the wall, not the black background
        # the relief shows where the normal map bends the normal: at the mortar's edges
        diff = float(np.percentile(np.abs(flat - bumped).sum(-1)[wall], 99))
        assert diff > 0.05, f"{b.name}: the normal map changes 1 % of the wall by {diff:.3f}"
    assert (out / "normal_mapping_blinn_wall_sheet.png").is_file()


def test_an_unknown_scene_is_one_line(tmp_path: Path) -> None:
    proc = cli(
        "render", SHADER, "--exercise", "normal-mapping", "--scene", "moon", "--out", tmp_path
    )
    assert proc.returncode == 2 and "no scene 'moon'" in proc.stderr, proc.stderr
    assert proc.stderr.count("\n") == 1, proc.stderr
