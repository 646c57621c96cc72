"""The checks of SPEC §4: one module per check id, each ``measure(ev, params) -> Measure``.

A check module declares ``HIGHER_IS_BETTER``, ``PARAMS`` (defaults of its rubric parameters),
``TITLE``, ``HINT`` and optionally ``HINT_HLSL`` (the same fix in HLSL, shown to HLSL
submissions); ``measure`` also gets the rubric's ``pass`` threshold in ``params``, so its
message can say which side the value is on. Which exercise runs which check is ``ORDER``.
Checks never touch GL: they get arrays (Evidence). Adding a check = one module here + its id in
``ORDER`` + one entry in each rubric that uses it.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

import numpy as np

from grader.scene import Pose, Scene
from grader.tone import ToneCurve

#: SPEC §4 order, which is also the report's order.
ORDER = {
    "normal-mapping": (
        "compiles",
        "finite_output",
        "base_lighting",
        "normal_map",
        "specular",
        "specular_view_dependent",
        "image_match",
    ),
    "shadow-mapping": (
        "compiles",
        "finite_output",
        "spotlight",
        "shadows_present",
        "shadow_placement",
        "shadow_ambient_only",
        "no_acne",
        "image_match",
    ),
}


def ids(exercise: str) -> tuple[str, ...]:
    return ORDER[exercise]


def get(check_id: str) -> ModuleType:
    return importlib.import_module(f"grader.checks.{check_id}")


class RenderSet(dict[tuple[str, str], np.ndarray]):
    """Renders of one shader keyed by (variant, pose name)."""

    def at(self, variant: str, pose: Pose | str) -> np.ndarray:
        return self[(variant, pose if isinstance(pose, str) else pose.name)]


@dataclass
class Evidence:
    """Everything a check may look at: float renders and the grader's G-buffers."""

    exercise: str
    scene: Scene
    canonical: tuple[Pose, ...]
    stress: tuple[Pose, ...]
    student: RenderSet
    refs: dict[str, RenderSet]
    template: RenderSet
    gbuffer: dict[str, np.ndarray]  # pose name -> analysis.frag output
    cache: dict[tuple[Any, ...], Any] = field(default_factory=dict)  # shared between checks
    #: student-independent values (masks, reference shading, ...), kept by the Grader across
    #: submissions: reference renders do not change between students
    fixed: dict[tuple[Any, ...], Any] = field(default_factory=dict)
    #: the references under each correct reading of the handout (scene.yaml's readings)
    readings: dict[str, RenderSet] = field(default_factory=dict)
    #: the student's output curve (gamma, a tone map), undone in ``student``; None: linear
    tone: ToneCurve | None = None
    #: what the student's shader output, before ``tone`` was undone (None: ``student`` itself)
    output: RenderSet | None = None
    #: the first reference's analysis renders (references.ANALYSES): name -> pose -> image
    analyses: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)

    @property
    def shown(self) -> RenderSet:
        """The student's renders as output (image_match, negative light): what a person sees."""
        return self.output if self.output is not None else self.student

    def reference(self, name: str) -> RenderSet:
        """A reference or a reading by name."""
        return self.refs[name] if name in self.refs else self.readings[name]

    def once(self, key: tuple[Any, ...], make: Any) -> Any:
        """``make()`` computed once per Grader for a student-independent ``key``."""
        if key not in self.fixed:
            self.fixed[key] = make()
        return self.fixed[key]

    def uniform(self, variant: str, name: str) -> Any:
        return self.scene.variants[variant].get(name, self.scene.uniforms[name])

    def covered(self, pose: Pose) -> np.ndarray:
        return np.asarray(
            self.once(("covered", pose.name), lambda: self.gbuffer[pose.name][..., 3] > 0.5)
        )

    def albedo(self, pose: Pose) -> np.ndarray:
        """Surface colour per pixel, from a reference's ambient-only render (kAmbient * albedo)."""
        from grader import metrics

        ref = next(iter(self.refs.values()))
        return np.asarray(
            self.once(
                ("albedo", pose.name),
                lambda: (
                    metrics.finite(ref.at("ambient", pose))[..., :3]
                    / self.uniform("ambient", "kAmbient")
                ),
            )
        )


@dataclass(frozen=True)
class Measure:
    """A check's measured value (compared with the rubric's thresholds) and what to tell."""

    value: float
    message: str
    metrics: dict[str, Any] = field(default_factory=dict)
    hint: str | None = None  # overrides the module's HINT when the failure has a clearer cause
    #: Checks whose features this measure relies on. When one of them failed and this one
    #: failed too, the failure is not this feature's: it is reported as not measured, because
    #: of the first of them, with that check's hint.
    needs: tuple[str, ...] = ()
    #: The feature this check guards is absent (no shadow to have acne): a pass would be
    #: vacuous, so with a failed ``needs`` it counts as not measured even when it passed.
    vacuous: bool = False
    #: When this check fails, every other check's failure is its (NaN in the renders all of
    #: them measure): each other check then needs this one.
    blocks_others: bool = False
    #: Known mistakes (ids) the measure established directly, whatever else the shader does
    #: (a uniform whose change leaves the renders as they were): named in the diagnoses.
    findings: tuple[str, ...] = ()
    #: Known mistakes (ids) whose premise the measure found false (a highlight was found: it
    #: is not missing): never named, however near their pictures.
    refutes: tuple[str, ...] = ()


def reference_phrase(name: str) -> str:
    """How a message names a reference or a reading: "the blinn reference", "the blinn
    reference with the decoded normal not re-normalised"."""
    ref, _, reading = name.partition(", ")
    return f"the {ref} reference with {reading}" if reading else f"the {ref} reference"


def closest_reference(ev: Evidence, variant: str = "full", *, readings: bool = False) -> str:
    """The reference (or with ``readings``, also reading) whose renders are nearest the
    student's (mean absolute difference)."""
    from grader import metrics

    key = ("closest", variant, readings)
    if key not in ev.cache:
        names = [*ev.refs, *(ev.readings if readings else ())]
        if len(names) == 1:
            ev.cache[key] = names[0]
        else:
            # every candidate at once, on the covered pixels (the background is the same
            # clear colour in every reference, so leaving it out keeps the order):
            # (candidates, pixels, 3), stacked once per Grader
            cov = [ev.covered(p) for p in ev.canonical]
            theirs = ev.once(
                ("closest-stack", variant, tuple(names)),
                lambda: np.stack(
                    [
                        np.concatenate(
                            [
                                ev.reference(n).at(variant, p)[..., :3][c]
                                for p, c in zip(ev.canonical, cov, strict=True)
                            ]
                        )
                        for n in names
                    ]
                ),
            )
            mine = np.concatenate(
                [
                    ev.student.at(variant, p)[..., :3][c]
                    for p, c in zip(ev.canonical, cov, strict=True)
                ]
            )
            # every pixel weighs the same, as in the mean over whole images of one size
            err = metrics.abs_diff(theirs, mine[None]).mean(axis=-1)
            ev.cache[key] = names[int(np.argmin(err))]
    return str(ev.cache[key])
