"""``shader-grader explore shadow-edges``: why the lab's shadow edges look jagged, in one picture.

The same shadow edge close up (``data/explore/shadow-edges.yaml``), rendered with shadow maps
of 128 to 2048 texels a side: with the lab's single lookup (nearest texel), with 3x3
percentage-closer filtering, and with the shadow map's texels drawn as a checkerboard on the
scene. The caption is the explanation (also in docs/shadow-edges.md).
"""

from __future__ import annotations

import base64
import dataclasses
from pathlib import Path
from typing import Any

from grader import paths
from grader.config import Node, load_yaml
from grader.errors import ConfigError, UsageError

FOLDER = "explore"
TITLE = "Why shadow edges look jagged"
CAPTION = (
    "Each texel of the shadow map stores one depth seen from the light. Seen from the camera, "
    "one texel covers many pixels where the floor is close to the camera or steep to the light "
    "(perspective aliasing), so the lit/shadowed decision changes in steps of whole texels: "
    "the edge is a staircase of texel-sized steps. A larger map makes the steps smaller (top "
    "row); percentage-closer filtering averages the test over neighbouring texels and turns "
    "the steps into a soft ramp (middle row); the bottom row draws the texels themselves."
)
ROWS = (
    ("the lab's test: one lookup, nearest texel", None),
    ("3x3 percentage-closer filtering", "shadow_pcf.frag"),
    ("the shadow map's texels on the scene", "shadow_texels.frag"),
)


def _settings() -> dict[str, Any]:
    file = paths.DATA / FOLDER / "shadow-edges.yaml"
    doc = Node(load_yaml(file), file)
    cam, light = doc.node("camera"), doc.node("light")
    out = {
        "eye": cam.vec("eye"),
        "target": cam.vec("target"),
        "light": light.vec("pos"),
        "light_target": light.vec("target"),
        "sizes": [int(s) for s in doc.raw("sizes")],
        "picture": doc.whole("picture", 200, lo=32, hi=1024),
    }
    cam.done()
    light.done()
    doc.done()
    if not out["sizes"] or any(not 16 <= s <= 8192 for s in out["sizes"]):
        raise ConfigError(f"{file}: sizes: shadow-map sizes between 16 and 8192")
    return out


#: The HTML report's copy: the rows only (the caption is the page's text), at this scale, as
#: WebP: about 35 KB in the page, where the full PNG was 180 KB (a report stays under 150 KB).
REPORT_SCALE, REPORT_QUALITY = 0.55, 70


def report_picture() -> bytes | None:
    """The picture as the HTML report of a shadow-mapping check shows it (see cached_picture)."""
    import io

    from PIL import Image

    png = cached_picture()
    if png is None:
        return None
    with Image.open(io.BytesIO(png)) as im:
        height = _rows_height(len(ROWS), _settings()["picture"])
        rows = im.convert("RGB").crop((0, 0, im.width, height))
        small = rows.resize(
            (round(rows.width * REPORT_SCALE), round(rows.height * REPORT_SCALE)),
            Image.Resampling.LANCZOS,
        )
        out = io.BytesIO()
        small.save(out, "WEBP", quality=REPORT_QUALITY)
    return out.getvalue()


def cached_picture() -> bytes | None:
    """The reference's picture as PNG, made once per machine and grader version (the HTML
    report of a shadow-mapping check shows it); None where this install has no explore data
    or no reference (a student kit). Student-independent: never charged to a submission."""
    from grader import digest, evidence, limits
    from grader.references import reference_files

    store = evidence.open_store("shadow-mapping")
    if store is not None:  # a kit: the picture was made with the evidence
        return store.explore_picture()
    if not (paths.DATA / FOLDER / "shadow_pcf.frag").is_file() or "lab" not in reference_files(
        "shadow-mapping"
    ):
        return None
    key = digest.grading_key(digest.source_digest(), digest.data_digest("shadow-mapping"))
    cache = paths.cache_dir() / f"explore-shadow-edges-{key}.png"
    try:
        return cache.read_bytes()
    except OSError:
        pass
    with limits.paused():
        png = base64.b64decode(shadow_edges_child(shader=None)["png"])
    try:
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_bytes(png)
    except OSError:
        pass  # a cache that cannot be written only costs time
    return png


def shadow_edges_child(*, shader: str | None) -> dict[str, Any]:
    """In a one-shot worker: the picture, PNG base64. ``shader``: the source of the first row
    (the student's own), else the reference."""
    import numpy as np

    from grader import gl, images
    from grader.references import reference_files
    from grader.render import Renderer
    from grader.scene import Pose, load_scene

    cfg = _settings()
    scene = load_scene("shadow-mapping")
    assert scene.light is not None
    pose = Pose(
        "shadow-edge", "canonical", cfg["eye"], cfg["target"], cfg["light"], cfg["light_target"]
    )
    ctx = gl.shared_context()
    folder = paths.DATA / FOLDER
    first = shader if shader is not None else reference_files("shadow-mapping")["lab"].read_text()
    sources = [first, *((folder / f).read_text(encoding="utf-8") for _, f in ROWS[1:] if f)]
    tiles: list[list[Any]] = [[] for _ in sources]
    for size in cfg["sizes"]:  # one renderer (and depth map) per size serves every row
        light = dataclasses.replace(scene.light, shadow_map_size=size)
        r = Renderer(ctx, dataclasses.replace(scene, light=light), size=cfg["picture"])
        try:
            for row, text in zip(tiles, sources, strict=True):
                row.append(np.clip(r.render(r.program(text), pose)[..., :3], 0.0, 1.0))
        finally:
            r.release()
    png = images.to_png_bytes(_sheet(tiles, cfg["sizes"], cfg["picture"]))
    return {"png": base64.b64encode(png).decode("ascii")}


GAP, LABEL_H, TOP = 6, 22, 26


def _rows_height(rows: int, px: int) -> int:
    return TOP + rows * (LABEL_H + px + GAP)


def _sheet(tiles: list[list[Any]], sizes: list[int], px: int) -> Any:
    """The rows of renders with their labels, and the caption, as one float image."""
    import numpy as np
    from PIL import Image, ImageDraw, ImageFont

    font_file = str(paths.DATA / "fonts" / "DejaVuSans.ttf")
    font, bold = ImageFont.truetype(font_file, 13), ImageFont.truetype(font_file, 14)
    gap, label_h, top = GAP, LABEL_H, TOP
    width = len(sizes) * (px + gap) + gap
    caption_lines = _wrap(CAPTION, font, width - 2 * gap)
    height = top + len(tiles) * (label_h + px + gap) + 18 * len(caption_lines) + 2 * gap
    sheet = Image.new("RGB", (width, height), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for i, size in enumerate(sizes):
        draw.text((gap + i * (px + gap) + 4, 6), f"{size} x {size}", fill=(30, 30, 30), font=bold)
    y = top
    for (label, _), row in zip(ROWS, tiles, strict=False):
        draw.text((gap, y + 3), label, fill=(20, 40, 90), font=bold)
        y += label_h
        for i, img in enumerate(row):
            tile = Image.fromarray(np.rint(img * 255).astype(np.uint8), "RGB")
            sheet.paste(tile, (gap + i * (px + gap), y))
        y += px + gap
    for line in caption_lines:
        draw.text((gap, y), line, fill=(60, 60, 60), font=font)
        y += 18
    return np.asarray(sheet, dtype=np.float32) / 255.0


def _wrap(text: str, font: Any, width: int) -> list[str]:
    lines, line = [], ""
    for word in text.split():
        trial = f"{line} {word}".strip()
        if font.getlength(trial) > width and line:
            lines.append(line)
            line = word
        else:
            line = trial
    return [*lines, line] if line else lines


def shadow_edges(*, out: Path, shader: Path | None = None, timeout: float = 300.0) -> Path:
    """Write the picture to ``out`` (PNG)."""
    from grader import evidence, worker
    from grader.api import read_submission
    from grader.references import reference_files
    from grader.submission import SubmissionError

    if evidence.open_store("shadow-mapping") is not None:
        if shader is not None:
            raise UsageError(
                "a student kit holds the reference's picture only (the PCF and texel rows need "
                "files a kit does not have): run it without --shader"
            )
        png = cached_picture()
        if png is None:
            raise UsageError("this student kit was built without the shadow-edge picture")
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes(png)
        return out
    text = None
    if shader is not None:
        try:
            sub = read_submission(shader)
        except SubmissionError as exc:
            raise UsageError(f"{shader}: {exc}") from None
        if sub.language != "glsl":
            raise UsageError(f"{shader}: explore renders GLSL shaders; give a .frag file")
        text = sub.text
    elif "lab" not in reference_files("shadow-mapping"):
        raise UsageError("this install has no reference shader (a student kit): give --shader FILE")
    if not (paths.DATA / FOLDER / "shadow_pcf.frag").is_file():
        raise UsageError("this install has no explore shaders")
    try:
        answer = worker.run_in_child(shadow_edges_child, {"shader": text}, timeout=timeout)
    except worker.ChildTimeout:
        raise UsageError(f"rendering took longer than {timeout:.0f} s") from None
    except worker.ChildFailed as exc:
        raise UsageError(f"the shadow-edge renders failed: {exc}") from None
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(base64.b64decode(answer["png"]))
    return out
