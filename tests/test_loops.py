"""Issue 10 item 11: llvmpipe's silent 65,535-iteration loop limit is the renderer's, not the
student's fault: loops whose bounds are numbers are counted, and past the limit the report
says so instead of letting the truncated render fail checks with wrong hints."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from grader import loops
from grader.engine import Grader
from grader.render import Renderer
from grader.scene import load_scene
from grader.settings import Settings

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize(
    "code,total,unknown",
    [
        ("for (int x = -1; x <= 1; ++x) for (int y = -1; y <= 1; ++y) s += 1.0;", 3 * 4, 0),
        ("for (int i = 0; i < 16; i++) { s += 1.0; }", 16, 0),
        ("const int N = 64; for (int i = 0; i < N; i += 2) { s += 1.0; }", 32, 0),
        ("#define K 10\nfor (int i = K; i > 0; i--) { s += 1.0; }", 10, 0),
        ("for (int i = 0; i < count; i++) { s += 1.0; }", 0, 1),
        ("int i = 0; while (i < 10) { i++; }", 0, 1),
        (
            "for (int x = -100; x <= 100; x++) { for (int y = -100; y <= 100; y++) { s += 1.0; } }",
            201 * 202,
            0,
        ),
        ("for (int i = 0; i < 3; i++) { s += 1.0; } for (int j = 0; j < 5; j++) s += 2.0;", 8, 0),
    ],
)
def test_loop_iterations_counted_from_numeric_bounds(code: str, total: int, unknown: int) -> None:
    got = loops.count("void main() {\n" + code + "\n}\n")
    assert (got.total, got.unknown) == (total, unknown), f"{code!r}: {got}"


def test_the_limit_is_what_llvmpipe_does(gl_ctx: Any) -> None:
    """If Mesa lifts its limit, LLVMPIPE_LIMIT (and the warning) must follow."""
    scene = load_scene("normal-mapping")
    r = Renderer(gl_ctx, scene, size=16)
    prog = r.program(
        "#version 330 core\nout vec4 fragColor;\nvoid main() { float c = 0.0;\n"
        "for (int i = 0; i < 100000; i++) c += 1.0;\nfragColor = vec4(c, 0.0, 0.0, 1.0); }\n"
    )
    try:
        img = r.render(prog, scene.select("canonical")[0])
    finally:
        r.release_program(prog)
        r.release()
    done = float(img[..., 0][img[..., 3] > 0.5].max())
    assert done == loops.LLVMPIPE_LIMIT, f"a loop of 100000 stopped after {done:.0f}"


def test_a_kernel_past_the_limit_is_reported_as_the_renderer_s() -> None:
    src = (ROOT / "grader" / "data" / "reference_shaders" / "shadow_mapping.frag").read_text()
    # a kernel of weights summed in a loop (arithmetic only, so that the test stays fast)
    big = src.replace(
        "    bool lit = ",
        "    float weight = 0.0;\n"
        "    for (int x = -130; x <= 130; x++) for (int y = -130; y <= 130; y++) weight += 1.0;\n"
        "    bool lit = weight > 0.0 && ",
    )
    assert big != src
    g = Grader(Settings(exercise="shadow-mapping", size=32))  # 68k iterations a pixel
    try:
        report = g.grade(source=big.encode(), submission="pcf.frag").report
    finally:
        g.close()
    said = [w for w in report.warnings if "65,535" in w]
    assert said, f"no word about the loop limit; warnings {report.warnings}"
    assert "about 68,382 iterations per pixel" in said[0], said[0]  # 261 * (1 + 261)
    assert not report.diagnoses, f"a cut-short render is no known mistake: {report.diagnoses}"
