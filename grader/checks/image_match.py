"""image_match: whole-image SSIM to the closest reference over the canonical poses.

Luminance SSIM (Wang et al.) with data_range 1 on the clamped linear colour; the best reference
(the one with the smallest mean absolute difference) is taken, so Phong and Blinn-Phong
solutions are each compared with their own model, and correct readings of the handout (an
un-normalised decoded normal, texelFetch) with the reference so read.
"""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, Measure, closest_reference, reference_phrase

HIGHER_IS_BETTER = True
PARAMS: dict[str, float] = {}
TITLE = "Whole image matches the reference"
HINT = "Run with --html report.html and compare your renders with the reference there: the heat map shows where they differ."


def measure(ev: Evidence, params: dict[str, float]) -> Measure:
    best = closest_reference(ev, readings=True)
    mine = np.stack(
        [np.clip(metrics.luminance(ev.shown.at("full", p)), 0, 1) for p in ev.canonical]
    )
    theirs = ev.once(
        ("luma", best),
        lambda: np.stack(
            [
                np.clip(metrics.luminance(ev.reference(best).at("full", p)), 0, 1)
                for p in ev.canonical
            ]
        ),
    )
    scores = [float(v) for v in metrics.ssim_many(mine, theirs)]  # all poses in one pass
    worst = int(np.argmin(scores))
    value = float(np.mean(scores))
    # a reading is worth naming where it is what the picture matches, not on a failure
    shown = best if value >= params["pass"] else best.partition(", ")[0]
    return Measure(
        value,
        f"mean SSIM {value:.3f} to {reference_phrase(shown)} over {len(scores)} poses "
        f"(lowest {scores[worst]:.3f} at {ev.canonical[worst].name})",
        {
            "reference": best,
            "ssim": {p.name: round(s, 4) for p, s in zip(ev.canonical, scores, strict=True)},
        },
    )
