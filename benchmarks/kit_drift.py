"""How far a student kit's verdicts drift when the student's renderer is not the evidence's.

The kit's evidence is rendered here by the default llvmpipe. Each driver setting below then
renders the corpus against that stored evidence (as a student's machine would), and its
verdicts and check values are compared with live grading on the default llvmpipe (what the
TA's grading gives). Printed per setting: verdicts that differ, and per check the largest value
drift beside the smallest distance of any corpus value from the threshold (the room a drift
has before it turns a verdict).

    .venv/bin/python benchmarks/kit_drift.py [--every 1] [--softpipe-every 4]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SETTINGS = {
    "llvmpipe (default)": {},
    "llvmpipe, 128-bit vectors": {"LP_NATIVE_VECTOR_WIDTH": "128"},
    "softpipe": {"GALLIUM_DRIVER": "softpipe"},
}

CHILD = r"""
import json, sys
from pathlib import Path
from grader import evidence
from grader.corpus import load_corpus
from grader.engine import Grader
from grader.paths import EXERCISES
from grader.settings import Settings

root, every, live = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3] == "live"
out = {}
for ex in EXERCISES:
    store = None if live else evidence.Store(root, evidence.Manifest.read(root / "manifest.json"), ex)
    g = Grader(Settings(exercise=ex), store=store)
    cases = [c for c in load_corpus(Path("tests/corpus") / ex, ex) if c.status != "timeout"]
    for c in cases[::every]:
        r = g.grade(source=c.file.read_bytes(), submission=c.file.name).report
        out[f"{ex}/{c.file.name}"] = {
            "status": r.status, "passed": r.passed, "score": r.score,
            "failed": sorted(x.id for x in r.checks if not x.passed),
            "diagnoses": [d.id for d in r.diagnoses],
            "checks": {x.id: [x.value, x.threshold] for x in r.checks},
            "renderer": (r.renderer or {}).get("renderer", "?"),
        }
print(json.dumps(out))
"""


def grade(root: Path, every: int, env: dict[str, str], *, live: bool) -> dict[str, Any]:
    proc = subprocess.run(
        [sys.executable, "-c", CHILD, str(root), str(every), "live" if live else "kit"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env={**os.environ, **env},
        check=False,
    )
    if proc.returncode != 0:
        raise SystemExit(proc.stderr[-3000:])
    return dict(json.loads(proc.stdout.strip().splitlines()[-1]))


def verdict(r: dict[str, Any]) -> tuple[Any, ...]:
    """The diagnoses as a set: two named in the other order are the same finding."""
    return r["status"], r["passed"], tuple(r["failed"]), tuple(sorted(r["diagnoses"]))


def compare(name: str, truth: dict[str, Any], got: dict[str, Any]) -> None:
    files = [f for f in got if f in truth]
    differ = [f for f in files if verdict(got[f]) != verdict(truth[f])]
    renderer = next(iter(got.values()))["renderer"] if got else "?"
    print(f"\n## {name}: {renderer}")
    print(f"{len(files)} files, {len(differ)} verdicts differ from live llvmpipe")
    for f in differ:
        print(f"  {f}: kit {verdict(got[f])} / live {verdict(truth[f])}")
    drift: dict[str, float] = {}
    room: dict[str, float] = {}
    for f in files:
        for cid, (value, threshold) in truth[f]["checks"].items():
            mine = got[f]["checks"].get(cid, [None])[0]
            if value is None or mine is None or threshold is None:
                continue
            if not (math.isfinite(value) and math.isfinite(mine)) or abs(value) > 1e5:
                continue  # "not measured" sentinels
            drift[cid] = max(drift.get(cid, 0.0), abs(mine - value))
            room[cid] = min(room.get(cid, math.inf), abs(value - threshold))
    print("| check | largest drift | smallest room | drift / room |")
    print("|---|---|---|---|")
    for cid in sorted(drift):
        if room[cid] == 0 and drift[cid] == 0:  # a yes/no check (compiles, finite_output)
            print(f"| {cid} | 0 | (yes/no) | - |")
            continue
        ratio = drift[cid] / room[cid] if room[cid] > 0 else math.inf
        print(f"| {cid} | {drift[cid]:.4f} | {room[cid]:.4f} | {ratio:.2f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every", type=int, default=1, help="grade every n-th corpus file")
    ap.add_argument("--softpipe-every", type=int, default=4, help="softpipe is slow: fewer files")
    args = ap.parse_args()
    sys.path.insert(0, str(ROOT))
    from grader import evidence
    from grader.engine import Grader
    from grader.paths import EXERCISES
    from grader.settings import Settings

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "evidence"
        graders = [Grader(Settings(exercise=ex)) for ex in EXERCISES]
        evidence.write(root, graders, preset=0)
        truth = grade(root, 1, {}, live=True)
        for name, env in SETTINGS.items():
            every = args.softpipe_every if "softpipe" in name else args.every
            compare(name, truth, grade(root, every, env, live=False))


if __name__ == "__main__":
    main()
