"""Worker processes that each own one Grader, fed JSON lines, killed on timeout or crash.

Why processes and JSON: a student's shader runs inside the GL driver of the worker, which may
hang (GPU work cannot be interrupted) or crash. The parent only ever parses JSON from a worker,
kills a worker whose submission runs past the timeout (and its process group), and starts a new
one. A crash is retried once on a fresh worker (it may have been the worker, not the shader).
"""

from __future__ import annotations

import base64
import contextlib
import json
import os
import selectors
import signal
import subprocess
import sys
import time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from grader.errors import EnvironmentProblem

#: Largest reply line accepted from a worker (a report with embedded images stays far below).
MAX_REPLY_BYTES = 64 * 1024 * 1024
#: How long a worker may take to import and create its Grader.
STARTUP_TIMEOUT = 120.0
#: Start failures in a row (no worker ever ready in between) before the batch gives up.
MAX_START_FAILURES = 3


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
class _Worker:
    slot: int
    proc: subprocess.Popen[bytes]
    spawned: float
    log: IO[bytes] | None
    buf: bytearray = field(default_factory=bytearray)
    ready: bool = False
    cache_key: str | None = None
    fatal: str | None = None
    job: Job | None = None
    started: float = 0.0

    @property
    def fd(self) -> int:
        assert self.proc.stdout is not None
        return self.proc.stdout.fileno()


def _signal_text(code: int | None) -> str:
    if code is None:
        return "still running"
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit status {code}"


class WorkerPool:
    """A fixed number of grading workers; use as a context manager."""

    def __init__(
        self,
        *,
        factory: str,
        exercise: str,
        workers: int,
        timeout: float,
        size: int | None = None,
        rubric: Path | None = None,
        log_dir: Path | None = None,
        startup_timeout: float = STARTUP_TIMEOUT,
    ) -> None:
        self.factory = factory
        self.exercise = exercise
        self.size = size
        self.rubric = rubric
        self.n = max(1, workers)
        self.timeout = timeout
        self.startup_timeout = startup_timeout
        self.log_dir = log_dir
        self.sel = selectors.DefaultSelector()
        self.workers: dict[int, _Worker] = {}
        self.start_failures = 0
        self.ever_ready = False
        self.last_fatal = ""
        self.cache_key: str | None = None
        self.respawns = 0

    # -- life cycle -------------------------------------------------------------------------
    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _cmd(self) -> list[str]:
        cmd = [sys.executable, "-m", "grader.batch.worker", self.factory, self.exercise]
        if self.size is not None:
            cmd += ["--size", str(self.size)]
        if self.rubric is not None:
            cmd += ["--rubric", str(self.rubric)]
        return cmd

    def _spawn(self, slot: int) -> None:
        log: IO[bytes] | None = None
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            log = open(self.log_dir / f"worker-{slot}.log", "ab")  # noqa: SIM115
        env = dict(os.environ)
        root = str(Path(__file__).resolve().parents[2])
        env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
        proc = subprocess.Popen(
            self._cmd(),
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=log if log is not None else subprocess.DEVNULL,
            env=env,
            start_new_session=True,
            close_fds=True,
        )
        w = _Worker(slot, proc, time.monotonic(), log)
        os.set_blocking(w.fd, False)
        self.sel.register(w.fd, selectors.EVENT_READ, w)
        self.workers[slot] = w

    def start(self) -> None:
        for slot in range(self.n):
            if slot not in self.workers:
                self._spawn(slot)

    def _kill(self, w: _Worker) -> None:
        with contextlib.suppress(OSError, ValueError, KeyError):
            self.sel.unregister(w.fd)
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(w.proc.pid, signal.SIGKILL)
        with contextlib.suppress(ProcessLookupError):
            w.proc.kill()
        w.proc.wait()
        self._dispose(w)

    def _dispose(self, w: _Worker) -> None:
        for stream in (w.proc.stdin, w.proc.stdout):
            with contextlib.suppress(OSError):
                if stream is not None:
                    stream.close()
        if w.log is not None:
            w.log.close()
        self.workers.pop(w.slot, None)

    def close(self) -> None:
        """Stop every worker: politely (stdin closed) first, then by SIGKILL."""
        for w in list(self.workers.values()):
            with contextlib.suppress(OSError):
                if w.proc.stdin is not None:
                    w.proc.stdin.close()
        deadline = time.monotonic() + 3.0
        for w in list(self.workers.values()):
            if w.job is None:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    w.proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            self._kill(w)
        self.sel.close()

    # -- events -----------------------------------------------------------------------------
    def _on_start_failure(self, w: _Worker, why: str) -> None:
        self.start_failures += 1
        self.last_fatal = why
        if self.start_failures >= MAX_START_FAILURES:
            raise EnvironmentProblem(
                f"the grading worker could not start ({self.start_failures} tries): {why}"
            )

    def _poll(self, timeout: float) -> list[tuple[_Worker, str, Any]]:
        """Wait up to ``timeout`` s; return events (worker, kind, payload)."""
        events: list[tuple[_Worker, str, Any]] = []
        for key, _mask in self.sel.select(timeout):
            w: _Worker = key.data
            try:
                chunk = os.read(w.fd, 1 << 20)
            except BlockingIOError:
                continue
            except OSError:
                chunk = b""
            if not chunk:
                w.proc.wait()
                events.append((w, "eof", _signal_text(w.proc.returncode)))
                continue
            w.buf += chunk
            while True:
                nl = w.buf.find(b"\n")
                if nl < 0:
                    break
                line = bytes(w.buf[:nl])
                del w.buf[: nl + 1]
                try:
                    msg = json.loads(line.decode("utf-8"))
                except (UnicodeDecodeError, ValueError):
                    msg = None
                events.append((w, "msg", msg))
            if len(w.buf) > MAX_REPLY_BYTES:
                events.append((w, "oversize", len(w.buf)))
        now = time.monotonic()
        for w in list(self.workers.values()):
            if w.job is not None and now - w.started > self.timeout:
                events.append((w, "timeout", now - w.started))
            elif not w.ready and now - w.spawned > self.startup_timeout:
                events.append((w, "startup-timeout", now - w.spawned))
        return events

    def _next_wait(self) -> float:
        now = time.monotonic()
        waits = [1.0]
        for w in self.workers.values():
            if w.job is not None:
                waits.append(w.started + self.timeout - now)
            elif not w.ready:
                waits.append(w.spawned + self.startup_timeout - now)
        return max(0.0, min(waits)) + 0.005

    def wait_cache_key(self) -> str:
        """Start the workers and return the Grader's cache key (from the first ready worker)."""
        self.start()
        while self.cache_key is None:
            self._handle(self._poll(self._next_wait()), None, None)
            for slot in range(self.n):
                if slot not in self.workers:
                    self._spawn(slot)
        return self.cache_key

    def _handle(
        self,
        events: list[tuple[_Worker, str, Any]],
        pending: deque[Job] | None,
        on_outcome: Callable[[Outcome], None] | None,
    ) -> None:
        for w, kind, payload in events:
            if w.slot not in self.workers or self.workers[w.slot] is not w:
                continue  # already replaced earlier in this batch of events
            if kind == "msg":
                self._on_message(w, payload, pending, on_outcome)
                continue
            # Everything else ends this worker.
            job = w.job
            elapsed = time.monotonic() - w.started
            if kind == "timeout":
                self._kill(w)
                self.respawns += 1
                if job is not None and on_outcome is not None:
                    on_outcome(
                        Outcome(
                            job,
                            "timeout",
                            None,
                            f"grading took longer than {self.timeout:g} s",
                            elapsed,
                        )
                    )
                continue
            if kind == "oversize":
                self._kill(w)
                why = f"the worker sent a reply larger than {MAX_REPLY_BYTES} bytes"
            elif kind == "startup-timeout":
                self._kill(w)
                why = f"the worker did not start within {self.startup_timeout:g} s"
            else:  # eof
                self._kill(w)
                why = f"the worker process died ({payload})"
            if not w.ready:
                self._on_start_failure(w, w.fatal or why)
            elif job is not None:
                self.respawns += 1
                self._retry_or_fail(job, why, elapsed, pending, on_outcome)

    def _retry_or_fail(
        self,
        job: Job,
        why: str,
        elapsed: float,
        pending: deque[Job] | None,
        on_outcome: Callable[[Outcome], None] | None,
    ) -> None:
        if job.attempts < 2 and pending is not None:
            pending.appendleft(job)  # once more, on a fresh worker
        elif on_outcome is not None:
            on_outcome(
                Outcome(
                    job,
                    "crash",
                    None,
                    f"{why} while grading this submission, {job.attempts} times",
                    elapsed,
                )
            )

    def _on_message(
        self,
        w: _Worker,
        msg: Any,
        pending: deque[Job] | None,
        on_outcome: Callable[[Outcome], None] | None,
    ) -> None:
        mtype = msg.get("type") if isinstance(msg, dict) else None
        if mtype == "ready" and not w.ready:
            w.ready = True
            w.cache_key = str(msg.get("cache_key", ""))
            self.ever_ready = True
            self.start_failures = 0
            if self.cache_key is None:
                self.cache_key = w.cache_key
            elif w.cache_key != self.cache_key:
                raise EnvironmentProblem(
                    f"grading workers disagree on the grader's cache key "
                    f"({self.cache_key!r} vs {w.cache_key!r}): scene or rubric files changed "
                    "during the batch?"
                )
            return
        if mtype == "fatal" and not w.ready:
            w.fatal = str(msg.get("message", "unknown error"))
            return
        job = w.job
        if mtype in ("result", "error") and job is not None and msg.get("id") == job.id:
            w.job = None
            elapsed = time.monotonic() - w.started
            if on_outcome is not None:
                if mtype == "result":
                    on_outcome(Outcome(job, "result", msg.get("report"), "", elapsed))
                else:
                    on_outcome(Outcome(job, "error", None, str(msg.get("message", "")), elapsed))
            return
        # Anything else is a broken protocol: that worker is not to be trusted any more.
        elapsed = time.monotonic() - w.started
        self._kill(w)
        self.respawns += 1
        if job is not None:
            self._retry_or_fail(
                job, "the worker sent an invalid reply", elapsed, pending, on_outcome
            )

    def _dispatch(self, w: _Worker, job: Job) -> bool:
        job.attempts += 1
        req = {
            "id": job.id,
            "source_b64": base64.b64encode(job.source).decode("ascii"),
            "submission": job.submission,
            "html": str(job.html) if job.html else None,
        }
        w.job = job
        w.started = time.monotonic()
        assert w.proc.stdin is not None
        try:
            w.proc.stdin.write((json.dumps(req, ensure_ascii=False) + "\n").encode("utf-8"))
            w.proc.stdin.flush()
        except (BrokenPipeError, OSError):
            return False  # the EOF on its stdout will report it
        return True

    def run(self, jobs: Iterable[Job], on_outcome: Callable[[Outcome], None]) -> None:
        """Grade every job; ``on_outcome`` is called once per job, in completion order."""
        pending: deque[Job] = deque(jobs)
        self.start()
        while True:
            busy = any(w.job is not None for w in self.workers.values())
            if not pending and not busy:
                return
            for w in list(self.workers.values()):
                if w.ready and w.job is None and pending:
                    self._dispatch(w, pending.popleft())
            self._handle(self._poll(self._next_wait()), pending, on_outcome)
            if pending:
                for slot in range(self.n):
                    if slot not in self.workers:
                        self._spawn(slot)
