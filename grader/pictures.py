"""The report's pictures: reference | student | difference, at the poses that differ most.

Rendered again at PICTURE_SIZE: the grading size is chosen for speed, the pictures for a
person's eyes. The reference's pictures are the same for every student, so they are kept.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from grader import images, limits, metrics
from grader.evidence import Store
from grader.frontend import Prepared
from grader.references import reference_files
from grader.render import Renderer
from grader.scene import Pose

#: Poses shown in a report: those where the student's picture differs most from the
#: reference's. With WebP pictures (quality 70) a student's report is 59-147 KB (measured on the
#: references and known mistakes), so a feedback zip of 300 students stays within a course's
#: upload limit; 13 poses as PNG were 2-3 MB a report.
SHOWN = 3


@dataclass(frozen=True)
class Picture:
    pose: str
    reference: bytes  # WebP (images.to_web_bytes)
    student: bytes
    difference: bytes  # heat map of |student - reference|
    max_difference: float

    def as_dict(self) -> dict[str, Any]:
        return {
            "pose": self.pose,
            "reference": self.reference,
            "student": self.student,
            "difference": self.difference,
            "max_difference": self.max_difference,
        }


class Pictures:
    def __init__(
        self, renderer: Renderer, canonical: tuple[Pose, ...], *, stored: Store | None = None
    ) -> None:
        """``stored``: a kit's evidence, which holds the references' pictures."""
        self.r = renderer
        self.canonical = canonical
        self.stored = stored
        self._refs: dict[str, dict[str, tuple[np.ndarray, bytes]]] = {}

    def _reference(self, name: str) -> dict[str, tuple[np.ndarray, bytes]]:
        if name not in self._refs:
            with limits.paused():  # the reference's pictures are not the student's time
                self._refs[name] = self._render_reference(name)
        return self._refs[name]

    def _render_reference(self, name: str) -> dict[str, tuple[np.ndarray, bytes]]:
        if self.stored is not None:
            stored = self.stored.pictures(name)
            return {
                p.name: (stored[p.name], images.to_web_bytes(stored[p.name]))
                for p in self.canonical
            }
        prog = self.r.own_program(reference_files(self.r.scene.exercise)[name])
        shots = {}
        for pose in self.canonical:
            img = self.r.render(prog, pose)
            shots[pose.name] = (img, images.to_web_bytes(img))
        self.r.release_program(prog)
        return shots

    def make(self, prepared: Prepared, reference: str) -> list[Picture]:
        refs = self._reference(reference)
        prog = self.r.program(prepared.glsl)
        shots = []
        try:
            for pose in self.canonical:
                s = self.r.render(prog, pose, d3d=prepared.d3d, samplers=prepared.sampler_states)
                shots.append((pose, s, metrics.abs_diff(s, refs[pose.name][0])))
        finally:
            self.r.release_program(prog)
        # the poses where the student differs most, in the scene's order
        order = sorted(range(len(shots)), key=lambda i: -float(shots[i][2].mean()))
        shown = sorted(order[:SHOWN])
        return [
            Picture(
                pose=shots[i][0].name,
                reference=refs[shots[i][0].name][1],
                student=images.to_web_bytes(shots[i][1]),
                difference=images.to_web_bytes(images.heat(shots[i][2])),
                max_difference=round(float(shots[i][2].max()), 4),
            )
            for i in shown
        ]
