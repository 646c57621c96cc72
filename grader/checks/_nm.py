"""Shared measures of the normal-mapping checks (not a check itself)."""

from __future__ import annotations

import numpy as np

from grader import metrics
from grader.checks import Evidence, RenderSet
from grader.scene import Pose

SHADING_LIT = 0.05  # reference shading max(n.l, 0) above which a pixel counts as lit


def albedo(ev: Evidence, pose: Pose) -> np.ndarray:
    """Surface colour per pixel, from a reference's ambient-only render (kAmbient * albedo)."""
    ref = next(iter(ev.refs.values()))
    return np.asarray(
        ev.once(
            ("albedo", pose.name),
            lambda: (
                metrics.finite(ref.at("ambient", pose))[..., :3] / ev.uniform("ambient", "kAmbient")
            ),
        )
    )


def shading(ev: Evidence, renders: RenderSet, pose: Pose) -> np.ndarray:
    """The diffuse factor max(n.l, 0) a shader applied: (diffuse - ambient) / (kD * albedo * light)."""
    key = ("shading", id(renders), pose.name)
    store = ev.cache if renders is ev.student else ev.fixed  # references and template: once
    if key not in store:
        d = (
            metrics.finite(renders.at("diffuse", pose))[..., :3]
            - metrics.finite(renders.at("ambient", pose))[..., :3]
        )
        light = np.array(ev.uniform("diffuse", "lightColor"), np.float32)
        base = albedo(ev, pose) * ev.uniform("diffuse", "kDiffuse") * light
        lum_base = base @ metrics.LUMA
        s = np.where(lum_base > 1e-3, (d @ metrics.LUMA) / np.maximum(lum_base, 1e-3), 0.0)
        store[key] = np.asarray(s, np.float32)
    return np.asarray(store[key])


def lit_mask(ev: Evidence, pose: Pose) -> np.ndarray:
    """Pixels the reference lights directly (bumped n.l > SHADING_LIT) on the cube."""
    ref = next(iter(ev.refs.values()))
    return np.asarray(
        ev.once(
            ("lit", pose.name), lambda: ev.covered(pose) & (shading(ev, ref, pose) > SHADING_LIT)
        )
    )
