"""Render time of all canonical poses of each exercise's reference, in a warm process.

Issue 2's goal: all canonical poses of one exercise at 256x256 in at most 0.3 s on the 2-core
CI machine. Prints the median of several repetitions after a warm-up.

    .venv/bin/python benchmarks/bench_render.py [--size 256] [--repeat 7]
"""

from __future__ import annotations

import argparse
import statistics
import time

from grader import gl, paths
from grader.render import Renderer
from grader.scene import load_scene

REFERENCES = {
    "normal-mapping": "normal_mapping_blinn.frag",
    "shadow-mapping": "shadow_mapping.frag",
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    ctx = gl.shared_context()
    print(f"renderer: {gl.renderer_info(ctx)['renderer']}, size {args.size}")
    for exercise, ref in REFERENCES.items():
        scene = load_scene(exercise)
        poses = scene.select("canonical")
        runs = []
        for rep in range(args.repeat + 1):
            # a fresh renderer each time: shadow maps are cached per renderer, and a new
            # submission in a batch reuses them, so both figures are printed
            r = Renderer(ctx, scene, size=args.size)
            prog = r.program((paths.REFERENCES / ref).read_text())
            start = time.perf_counter()
            for pose in poses:
                r.render(prog, pose)
            cold = time.perf_counter() - start
            start = time.perf_counter()
            for pose in poses:
                r.render(prog, pose)
            warm = time.perf_counter() - start
            r.release()
            if rep:
                runs.append((cold, warm))
        cold = statistics.median(c for c, _ in runs)
        warm = statistics.median(w for _, w in runs)
        print(
            f"{exercise}: {len(poses)} canonical poses in {cold:.3f} s with depth passes, "
            f"{warm:.3f} s with cached depth maps (median of {args.repeat}; goal <= 0.300 s)"
        )


if __name__ == "__main__":
    main()
