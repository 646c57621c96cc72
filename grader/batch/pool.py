"""A fixed number of grading workers (:mod:`grader.worker`), fed one submission at a time.

The parent only ever parses JSON from a worker. Each worker states its time limit when it is
ready (grader.limits): the kernel ends one whose submission uses more CPU time than that, and
the parent kills one that gives no answer within the limit's wall-clock backstop; either is
replaced, its submission a timeout; one that dies, closes its answers or
breaks the protocol is replaced and its submission tried once more on a fresh worker (it may
have been the worker, not the shader). No wait here is unbounded: every select has a deadline
and every kill a reaping limit.
"""

from __future__ import annotations

import base64
import selectors
import signal
import subprocess
import time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from grader import limits
from grader.errors import EnvironmentProblem
from grader.limits import TimeLimit
from grader.settings import Settings
from grader.worker import (
    STARTUP_TIMEOUT,
    ProtocolError,
    WorkerProcess,
    over_limit_text,
    stated_limit,
)

#: Start failures in a row (no worker ready in between) before the batch gives up.
MAX_START_FAILURES = 3
#: Tries of one submission when its worker dies (not when it times out).
MAX_ATTEMPTS = 2
#: How long idle workers get to exit by themselves at the end.
CLOSE_GRACE = 3.0


@dataclass
class Job:
    """One submission to grade."""

    id: str
    source: bytes
    submission: str
    html: Path | None = None
    attempts: int = 0


@dataclass(frozen=True)
class Outcome:
    """What became of a job. ``kind``: result, timeout, crash or error (grade() raised)."""

    job: Job
    kind: str
    report: Any
    message: str
    seconds: float


@dataclass
class _Slot:
    """One worker as the pool tracks it."""

    slot: int
    proc: WorkerProcess
    spawned: float
    log: IO[bytes] | None
    ready: bool = False
    fatal: str | None = None
    job: Job | None = None
    started: float = 0.0
    writing: bool = False  # its request pipe is registered for writing
    limit: TimeLimit | None = None  # as the worker stated it when ready


Events = list[tuple[_Slot, str, Any]]


class WorkerPool:
    """Workers that each build ``factory(settings)``; use as a context manager."""

    def __init__(
        self,
        *,
        settings: Settings,
        factory: str,
        workers: int,
        log_dir: Path | None = None,
        startup_timeout: float = STARTUP_TIMEOUT,
    ) -> None:
        self.settings = settings
        self.factory = factory
        self.n = max(1, workers)
        #: what the first ready worker stated (each worker's own is enforced on it)
        self.limit: TimeLimit | None = None
        self.startup_timeout = startup_timeout
        self.log_dir = log_dir
        self.sel = selectors.DefaultSelector()
        self.slots: dict[int, _Slot] = {}
        self.start_failures = 0
        self.cache_key: str | None = None

    # -- life cycle -------------------------------------------------------------------------
    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, exc_type: object, *exc: object) -> None:
        self.close(polite=exc_type is None)

    def _spawn(self, slot: int) -> None:
        log: IO[bytes] | None = None
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            log = open(self.log_dir / f"worker-{slot}.log", "ab")  # noqa: SIM115
        try:
            proc = WorkerProcess.spawn(
                stderr=log.fileno() if log is not None else subprocess.DEVNULL
            )
        except BaseException:
            if log is not None:
                log.close()
            raise
        s = _Slot(slot, proc, time.monotonic(), log)
        proc.send({"factory": self.factory, "settings": self.settings.to_json(), "warm": True})
        assert proc.rfd is not None
        self.sel.register(proc.rfd, selectors.EVENT_READ, s)
        self.slots[slot] = s
        self._watch_writes(s)

    def _fill(self) -> None:
        for slot in range(self.n):
            if slot not in self.slots:
                self._spawn(slot)

    def _watch_writes(self, s: _Slot) -> None:
        """Register the request pipe for writing while a request waits in it."""
        want = s.proc.wants_write
        if want and not s.writing:
            assert s.proc.wfd is not None
            self.sel.register(s.proc.wfd, selectors.EVENT_WRITE, s)
        elif not want and s.writing and s.proc.wfd is not None:
            self.sel.unregister(s.proc.wfd)
        s.writing = want

    def _kill(self, s: _Slot) -> None:
        for key in [k for k in self.sel.get_map().values() if k.data is s]:
            self.sel.unregister(key.fileobj)  # before its fds close and their numbers return
        s.proc.kill()
        if s.log is not None:
            s.log.close()
        self.slots.pop(s.slot, None)

    def close(self, *, polite: bool = True) -> None:
        """Stop every worker: idle ones get CLOSE_GRACE s to exit, then all are killed."""
        if polite:
            for s in self.slots.values():
                s.proc.end_input()
            deadline = time.monotonic() + CLOSE_GRACE
            for s in list(self.slots.values()):
                if s.job is None:
                    s.proc.poll(max(0.0, deadline - time.monotonic()))
        for s in list(self.slots.values()):
            self._kill(s)
        self.sel.close()

    # -- events -----------------------------------------------------------------------------
    def _poll(self, timeout: float) -> Events:
        """Wait up to ``timeout`` s; return events (slot, kind, payload)."""
        events: Events = []
        for key, mask in self.sel.select(timeout):
            s: _Slot = key.data
            if mask & selectors.EVENT_WRITE:
                s.proc.flush()
                self._watch_writes(s)
                continue
            try:
                msgs, eof = s.proc.read()
            except ProtocolError as exc:
                events.append((s, "broken", str(exc)))
                continue
            events += [(s, "msg", m) for m in msgs]
            if eof:
                events.append((s, "eof", None))
        now = time.monotonic()
        for s in list(self.slots.values()):
            if s.job is not None and now - s.started > self._wall(s):
                events.append((s, "timeout", now - s.started))
            elif not s.ready and now - s.spawned > self.startup_timeout:
                events.append(
                    (s, "broken", f"the worker did not start within {self.startup_timeout:g} s")
                )
        return events

    def _limit(self, s: _Slot) -> TimeLimit:
        """The worker's stated limit (one that states none: --timeout, else the floor)."""
        return s.limit or limits.derive(None, self.settings.timeout)

    def _wall(self, s: _Slot) -> float:
        return self._limit(s).wall

    def _next_wait(self) -> float:
        now = time.monotonic()
        waits = [1.0]
        for s in self.slots.values():
            if s.job is not None:
                waits.append(s.started + self._wall(s) - now)
            elif not s.ready:
                waits.append(s.spawned + self.startup_timeout - now)
        return max(0.0, min(waits)) + 0.005

    def wait_cache_key(self) -> str:
        """Start the workers and return the Grader's cache key (from the first ready worker)."""
        self._fill()
        while self.cache_key is None:
            self._handle(self._poll(self._next_wait()), None, None)
            self._fill()
        return self.cache_key

    def _handle(
        self,
        events: Events,
        pending: deque[Job] | None,
        on_outcome: Callable[[Outcome], None] | None,
    ) -> None:
        for s, kind, payload in events:
            if self.slots.get(s.slot) is not s:
                continue  # already replaced earlier in this batch of events
            if kind == "msg":
                self._on_message(s, payload, pending, on_outcome)
                continue
            # Everything else ends this worker.
            job, elapsed = s.job, time.monotonic() - s.started
            why = s.proc.why_eof() if kind == "eof" else str(payload)
            over_cpu = kind == "eof" and s.proc.returncode == -signal.SIGXCPU
            self._kill(s)
            if (kind == "timeout" or over_cpu) and s.ready:
                if job is not None and on_outcome is not None:
                    message = over_limit_text(self._limit(s), cpu=over_cpu, seconds=elapsed)
                    on_outcome(Outcome(job, "timeout", None, message, elapsed))
            elif not s.ready:
                self._on_start_failure(s.fatal or why)
            elif job is not None:
                self._retry_or_fail(job, why, elapsed, pending, on_outcome)

    def _on_start_failure(self, why: str) -> None:
        self.start_failures += 1
        if self.start_failures >= MAX_START_FAILURES:
            raise EnvironmentProblem(
                f"the grading worker could not start ({self.start_failures} tries): {why}"
            )

    def _retry_or_fail(
        self,
        job: Job,
        why: str,
        elapsed: float,
        pending: deque[Job] | None,
        on_outcome: Callable[[Outcome], None] | None,
    ) -> None:
        if job.attempts < MAX_ATTEMPTS and pending is not None:
            pending.appendleft(job)  # once more, on a fresh worker
        elif on_outcome is not None:
            message = f"{why} while grading this submission, {job.attempts} times"
            on_outcome(Outcome(job, "crash", None, message, elapsed))

    def _on_message(
        self,
        s: _Slot,
        msg: Any,
        pending: deque[Job] | None,
        on_outcome: Callable[[Outcome], None] | None,
    ) -> None:
        mtype = msg.get("type") if isinstance(msg, dict) else None
        if mtype == "ready" and not s.ready:
            try:
                s.limit = stated_limit(msg)
            except ProtocolError as exc:
                self._kill(s)
                self._on_start_failure(str(exc))
                return
            s.ready = True
            self.start_failures = 0
            self.limit = self.limit or s.limit
            key = str(msg.get("cache_key", ""))
            if self.cache_key is None:
                self.cache_key = key
            elif key != self.cache_key:
                raise EnvironmentProblem(
                    f"grading workers disagree on the grader's cache key "
                    f"({self.cache_key!r} vs {key!r}): scene or rubric files changed "
                    "during the batch?"
                )
            return
        if mtype == "fatal" and not s.ready:
            s.fatal = str(msg.get("message", "unknown error"))
            return
        job = s.job
        if mtype in ("result", "error") and job is not None and msg.get("id") == job.id:
            s.job = None
            elapsed = time.monotonic() - s.started
            if on_outcome is not None:
                if mtype == "result":
                    on_outcome(Outcome(job, "result", msg.get("value"), "", elapsed))
                else:
                    on_outcome(Outcome(job, "error", None, str(msg.get("message", "")), elapsed))
            return
        # Anything else is a broken protocol: that worker is not to be trusted any more.
        elapsed = time.monotonic() - s.started
        self._kill(s)
        if job is not None:
            why = "the worker sent an invalid answer"
            self._retry_or_fail(job, why, elapsed, pending, on_outcome)

    def _dispatch(self, s: _Slot, job: Job) -> None:
        job.attempts += 1
        s.job, s.started = job, time.monotonic()
        s.proc.send(
            {
                "id": job.id,
                "source_b64": base64.b64encode(job.source).decode("ascii"),
                "submission": job.submission,
                "html": str(job.html) if job.html else None,
            }
        )
        self._watch_writes(s)

    def run(self, jobs: Iterable[Job], on_outcome: Callable[[Outcome], None]) -> None:
        """Grade every job; ``on_outcome`` is called once per job, in completion order."""
        pending: deque[Job] = deque(jobs)
        self._fill()
        while pending or any(s.job is not None for s in self.slots.values()):
            for s in list(self.slots.values()):
                if s.ready and s.job is None and pending:
                    self._dispatch(s, pending.popleft())
            self._handle(self._poll(self._next_wait()), pending, on_outcome)
            if pending:
                self._fill()
