"""How long one submission may take: a CPU-time limit that the kernel enforces on the worker.

CPU time, not wall time: other work on a loaded machine slows a correct shader's clock but
not the CPU time it uses, so load never turns a correct shader into a timeout. The limit is a
multiple of what the reference's own renders cost on this machine, renderer and size, measured
when the reference renders are made and kept with them, so it grows with ``--size`` and with a
slow driver, with a floor for the fixed costs. The worker arms it with ``RLIMIT_CPU``: past it
the kernel ends the worker with SIGXCPU, wherever the worker is, including inside the driver.
Work that does not depend on the student (reference renders made for the first time) runs
:func:`paused`. The parent adds a wall-clock backstop (:attr:`TimeLimit.wall`) for a worker
that uses no CPU and never answers.
"""

from __future__ import annotations

import contextlib
import math
import resource
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

#: CPU seconds every submission may use, whatever the reference costs: the student's renders,
#: the checks and the diagnosis of a failing file cost 8-15 times the reference's renders, and
#: their fixed part does not shrink with the size.
FLOOR = 10.0
#: The limit as a multiple of the reference's renders (the same frames, the same size).
FACTOR = 40.0
#: The parent's backstop: a worker that uses this long on the clock without an answer is
#: killed even if it used no CPU (it sleeps, or waits on the driver).
WALL_FACTOR = 3.0


@dataclass(frozen=True)
class TimeLimit:
    """The limit of one grading run, as it is enforced and as the report states it."""

    cpu: float
    #: CPU seconds of the reference's renders here; None when not measured
    reference_cpu: float | None = None
    #: set by ``--timeout`` rather than derived
    given: bool = False

    @property
    def wall(self) -> float:
        return self.cpu * WALL_FACTOR

    def describe(self) -> str:
        """The limit and where it comes from, for a person."""
        head = f"{self.cpu:g} s of CPU time per submission"
        if self.given:
            return f"{head} (--timeout)"
        if self.reference_cpu is None:
            return f"{head} (the minimum: the reference's cost here is not measured)"
        ref = f"the reference's {self.reference_cpu:.2f} s here"
        if FACTOR * self.reference_cpu < FLOOR:
            return f"{head} (the minimum; {FACTOR:g} × {ref} is less)"
        return f"{head} ({FACTOR:g} × {ref})"

    def to_json(self) -> dict[str, Any]:
        return {
            "cpu_seconds": self.cpu,
            "wall_seconds": self.wall,
            "reference_cpu_seconds": self.reference_cpu,
            "given": self.given,
            "text": self.describe(),
        }

    @classmethod
    def from_json(cls, data: Any) -> TimeLimit:
        """From a worker's or a report's JSON; ValueError for anything else."""
        if not isinstance(data, Mapping):
            raise ValueError("a time limit is an object")
        cpu, ref, given = (
            data.get("cpu_seconds"),
            data.get("reference_cpu_seconds"),
            data.get("given"),
        )
        if isinstance(cpu, bool) or not isinstance(cpu, int | float) or not 0 < cpu < math.inf:
            raise ValueError(f"cpu_seconds must be a positive number, not {cpu!r}")
        if ref is not None and (
            isinstance(ref, bool) or not isinstance(ref, int | float) or not 0 <= ref < math.inf
        ):
            raise ValueError(f"reference_cpu_seconds must be a number or null, not {ref!r}")
        return cls(float(cpu), None if ref is None else float(ref), bool(given))


def derive(reference_cpu: float | None, given: float | None = None) -> TimeLimit:
    """``given`` (``--timeout``) when set, else FACTOR × the reference's cost, at least FLOOR."""
    if given is not None:
        return TimeLimit(float(given), reference_cpu, given=True)
    if reference_cpu is None:
        return TimeLimit(FLOOR)
    ref = round(reference_cpu, 3)
    return TimeLimit(round(max(FLOOR, FACTOR * ref), 1), ref)


def cpu_seconds() -> float:
    """This process's CPU time, all its threads (the driver's render threads too)."""
    return time.process_time()


class _Armed:
    """The limit armed in this process: its budget and the CPU time not charged to it."""

    def __init__(self, budget: float) -> None:
        self.budget = budget
        self.start = cpu_seconds()
        self.excused = 0.0
        self.pauses = 0

    def arm(self) -> None:
        # whole seconds, the kernel's unit: the limit is rounded up, never down
        soft = math.ceil(self.start + self.excused + self.budget)
        _soft, hard = resource.getrlimit(resource.RLIMIT_CPU)
        if hard != resource.RLIM_INFINITY:
            soft = min(soft, hard)
        resource.setrlimit(resource.RLIMIT_CPU, (soft, hard))

    def disarm(self) -> None:
        _soft, hard = resource.getrlimit(resource.RLIMIT_CPU)
        resource.setrlimit(resource.RLIMIT_CPU, (hard, hard))


_armed: _Armed | None = None


@contextlib.contextmanager
def enforced(cpu: float) -> Iterator[None]:
    """Within: this process ends with SIGXCPU once it has used ``cpu`` more CPU seconds
    (less what ran :func:`paused`)."""
    global _armed
    if _armed is not None:
        raise RuntimeError("a time limit is already armed in this process")
    core = resource.getrlimit(resource.RLIMIT_CORE)
    if core[0] != 0:  # SIGXCPU's default action dumps core: never leave a core file behind
        resource.setrlimit(resource.RLIMIT_CORE, (0, core[1]))
    _armed = armed = _Armed(cpu)
    armed.arm()
    try:
        yield
    finally:
        armed.disarm()
        _armed = None


@contextlib.contextmanager
def paused() -> Iterator[None]:
    """Within: CPU time is not charged to the armed limit (work that does not depend on the
    student, such as reference renders made for the first time)."""
    armed = _armed
    if armed is None or armed.pauses:
        yield
        return
    t0 = cpu_seconds()
    armed.pauses += 1
    armed.disarm()
    try:
        yield
    finally:
        armed.pauses -= 1
        armed.excused += cpu_seconds() - t0
        armed.arm()
