"""Cold grading time from the shell: `shader-grader check FILE` as a student runs it.

Issue 3's goal: one submission graded cold in at most 1.0 s on the 2-core machine, both
exercises. Each run is a new process (imports, GL context, references, student, report).

    .venv/bin/python benchmarks/bench_check.py [--repeat 5] [--html]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FILES = [
    "grader/data/reference_shaders/normal_mapping_blinn.frag",
    "tests/corpus/normal-mapping/fail_no_tbn.frag",
    "grader/data/reference_shaders/shadow_mapping.frag",
    "tests/corpus/shadow-mapping/fail_v_flipped_d3d.frag",
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--html", action="store_true", help="also write the HTML report")
    args = ap.parse_args()
    exe = [sys.executable, "-m", "grader", "check"]
    with tempfile.TemporaryDirectory() as tmp:
        for rel in FILES:
            extra = ["--html", str(Path(tmp) / "r.html")] if args.html else []
            times = []
            for _ in range(args.repeat + 1):  # the first run fills Mesa's shader cache
                start = time.perf_counter()
                subprocess.run(
                    [*exe, str(ROOT / rel), "--format", "json", *extra],
                    capture_output=True,
                    cwd=ROOT,
                    check=False,
                )
                times.append(time.perf_counter() - start)
            med = statistics.median(times[1:])
            print(
                f"{rel}: median {med:.3f} s, min {min(times[1:]):.3f} s over {args.repeat} runs "
                f"(first run {times[0]:.3f} s){'; with HTML' if args.html else ''}; goal <= 1.0 s"
            )


if __name__ == "__main__":
    main()
