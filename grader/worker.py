"""Grading workers: the one request/answer loop that runs student shaders away from us.

A student's shader runs inside the GL driver, which may hang (GPU work cannot be interrupted)
or crash: only a process can be killed. Every caller runs the same loop (:func:`serve`):

- ``batch``: long-lived workers, ``python -m grader.worker``, started and fed by
  :mod:`grader.batch.pool`, one Grader each for many submissions;
- ``check`` and ``render``: a one-shot worker (:func:`grade_in_worker`, :func:`run_in_child`),
  forked when this process has no GL context (no interpreter start: the imports are done),
  else started like the batch's (forking live driver threads can deadlock).

Each worker leads its own process group, and a kill takes the whole group (glslang,
spirv-cross). Every wait on a worker is bounded. The protocol is JSON lines, never pickles:
the worker ran student code on the driver, so its parent only parses JSON and validates it.
The worker reads on stdin::

    {"factory": "module:Name" | null, "settings": {...} | null, "warm": false}    first line
    {"id": "...", "source_b64": "...", "submission": "...", "html": "/path" | null}
    {"id": "...", "call": "module:function", "kwargs": {...}}

and answers on its original stdout (its own stdout goes to stderr, so that what a GL driver
prints cannot corrupt the answers)::

    {"type": "ready", "cache_key": "...", "pid": 123,       the Grader exists, and how long
     "time_limit": {...}}                                   one submission may take
    {"type": "fatal", "kind": "ConfigError", "message": "ConfigError: ...", "traceback": "..."}
    {"type": "result", "id": "...", "value": ...}           a report, or what the call returned
    {"type": "error", "id": "...", "kind": "...", "message": "...", "traceback": "..."}
"""

from __future__ import annotations

import base64
import contextlib
import ctypes
import importlib
import importlib.util
import json
import os
import selectors
import signal
import subprocess
import sys
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any, NoReturn

from grader import limits
from grader.limits import TimeLimit
from grader.settings import Settings

#: What a worker grades with: called as ``factory(settings)``.
DEFAULT_FACTORY = "grader.engine:Grader"
#: Largest answer accepted from a worker (a report stays far below: pictures go to the HTML).
MAX_REPLY_BYTES = 64 * 1024 * 1024
#: How long a killed worker may take to be reaped before we stop waiting for it.
REAP_TIMEOUT = 5.0
#: After its answers pipe closed, how long a worker may take to exit by itself.
EXIT_GRACE = 0.5
#: How long a worker may take to import, create its Grader and warm it (the first run on a
#: machine renders the references: not the student's time).
STARTUP_TIMEOUT = 120.0


class ChildTimeout(Exception):
    """The worker ran past its limit and was killed."""

    def __init__(self, message: str, limit: TimeLimit | None = None) -> None:
        super().__init__(message)
        self.limit = limit


def over_limit_text(limit: TimeLimit, *, cpu: bool, seconds: float) -> str:
    """Why a worker was stopped, for the report."""
    if cpu:
        return (
            f"grading used more than its limit of {limit.cpu:g} s of CPU time: the shader is too "
            "slow to render (an endless or very long loop?)"
        )
    return (
        f"no answer after {seconds:.0f} s on the clock (the backstop for a limit of "
        f"{limit.cpu:g} s of CPU time): the grading hung"
    )


class ChildFailed(Exception):
    """The worker died or raised: the message says how; ``kind`` is the exception's class name
    when it raised (so the caller can tell our ConfigError/EnvironmentProblem from crashes)."""

    def __init__(self, message: str, kind: str = "") -> None:
        super().__init__(message)
        self.kind = kind


class ProtocolError(Exception):
    """A worker sent something that is not an answer: it is not to be trusted any more."""


class _Remote(Exception):
    """The worker's traceback, chained so --traceback shows where it really failed."""


def jsonable(obj: Any) -> Any:
    """numpy scalars and arrays as plain JSON values (for ``json.dumps(default=...)``)."""
    import numpy as np

    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, set | frozenset | tuple):
        return sorted(obj) if isinstance(obj, set | frozenset) else list(obj)
    raise TypeError(f"{type(obj).__name__} is not JSON serializable")


def load_object(spec: str) -> Any:
    """``"pkg.module:Name"`` or ``"/path/to/file.py:Name"`` → the object."""
    module_name, sep, attr = spec.rpartition(":")
    if not sep or not module_name or not attr:
        raise ValueError(f"{spec!r} is not of the form 'module:Name'")
    if module_name.endswith(".py") or "/" in module_name or os.sep in module_name:
        path = Path(module_name)
        name = "_shader_grader_factory_" + path.stem
        if name in sys.modules:
            module = sys.modules[name]
        else:
            loader_spec = importlib.util.spec_from_file_location(name, path)
            if loader_spec is None or loader_spec.loader is None:
                raise ImportError(f"cannot load {path}")
            module = importlib.util.module_from_spec(loader_spec)
            sys.modules[name] = module
            loader_spec.loader.exec_module(module)
    else:
        module = importlib.import_module(module_name)
    obj = module
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


# -- the worker's side ------------------------------------------------------------------------


def _failure(exc: BaseException) -> dict[str, str]:
    return {
        "kind": type(exc).__name__,
        "message": f"{type(exc).__name__}: {exc}",
        "traceback": traceback.format_exc(),
    }


def _send(answers: IO[bytes], msg: dict[str, Any]) -> None:
    answers.write((json.dumps(msg, ensure_ascii=False, default=jsonable) + "\n").encode("utf-8"))
    answers.flush()


def grade_and_write(
    grader: Any, *, source: bytes, submission: str, html: Path | None, explain: bool = False
) -> Any:
    """Grade with a warm Grader and write the HTML report with its pictures: the one step a
    worker runs per submission (the pictures are rendered here, so the HTML is written here).
    ``explain``: a shadow-mapping report also shows why shadow edges look jagged (`check`'s
    report; a batch's 300 reports would each carry the same picture)."""
    from grader.report.model import Report

    graded = grader.grade(source=source, submission=submission, pictures=html is not None)
    report = graded.report
    if html is not None and isinstance(report, Report):
        from grader.report import html as html_writer

        extra = None
        if explain and getattr(grader, "exercise", "") == "shadow-mapping":
            from grader import explore

            picture = explore.report_picture()
            if picture is not None:
                extra = {"title": explore.TITLE, "png": picture, "caption": explore.CAPTION}
        html_writer.write(html, report, [p.as_dict() for p in graded.pictures], extra)
    return report


def _grade(grader: Any, req: dict[str, Any]) -> Any:
    """One request: the report's JSON."""
    from grader.report.model import Report

    if grader is None:
        raise RuntimeError("this worker was started without a grader")
    report = grade_and_write(
        grader,
        source=base64.b64decode(req["source_b64"]),
        submission=req["submission"],
        html=Path(req["html"]) if req.get("html") else None,
        explain=bool(req.get("explain")),
    )
    if not isinstance(report, Report):
        return report  # not ours to format: the parent validates it and says what is wrong
    return report.to_json()


def _time_limit(grader: Any, settings: Settings) -> TimeLimit:
    """The grader's own limit (derived from its reference's cost), else ``--timeout`` or the
    floor for a grader that measures none."""
    own = getattr(grader, "time_limit", None)
    return own() if callable(own) else limits.derive(None, settings.timeout)


def serve(requests: IO[bytes], answers: IO[bytes]) -> int:
    """The worker's loop: set up from the first line, then answer each request, until EOF."""
    grader: Any = None
    limit: TimeLimit | None = None
    try:
        setup = json.loads(requests.readline() or b"{}")
        if setup.get("factory"):
            settings = Settings.from_json(setup["settings"])
            grader = load_object(setup["factory"])(settings)
            if setup.get("warm") and callable(getattr(grader, "warm", None)):
                grader.warm()  # the student-independent renders, before any clock runs
            limit = _time_limit(grader, settings)
    except BaseException as exc:  # anything: report it, the parent decides
        _send(answers, {"type": "fatal", **_failure(exc)})
        return 3
    key = str(getattr(grader, "cache_key", ""))
    ready: dict[str, Any] = {"type": "ready", "cache_key": key, "pid": os.getpid()}
    if limit is not None:
        ready["time_limit"] = limit.to_json()
    _send(answers, ready)
    try:
        for line in requests:
            if not line.strip():
                continue
            req = json.loads(line)
            try:
                if "call" in req:
                    value = load_object(req["call"])(**req.get("kwargs", {}))
                else:
                    with limits.enforced(limit.cpu) if limit else contextlib.nullcontext():
                        value = _grade(grader, req)
                _send(answers, {"type": "result", "id": req.get("id"), "value": value})
            except Exception as exc:
                _send(answers, {"type": "error", "id": req.get("id"), **_failure(exc)})
    finally:
        if grader is not None and callable(getattr(grader, "close", None)):
            with contextlib.suppress(Exception):
                grader.close()
    return 0


def _become_worker() -> None:
    """What every worker process does first, however it was started."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles ^C and kills us
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    with contextlib.suppress(Exception):  # Linux: die with the parent (no busy orphans)
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    if os.getppid() == 1:
        os._exit(0)
    with contextlib.suppress(Exception):
        import resource

        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def main() -> int:
    """``python -m grader.worker``: the answers go to the original stdout, all else to stderr."""
    answers = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    _become_worker()
    return serve(sys.stdin.buffer, answers)


def child_main(
    requests: int, answers: int, *, close: tuple[int, ...], preload: bool = False
) -> NoReturn:
    """A forked worker's whole life: its own session, its stdout on stderr, :func:`serve` on
    the two pipes, then exit; never returns into the caller's code. ``preload``: import the
    default factory's module before the first request arrives (grader.launch)."""
    code = 70
    try:
        os.setsid()
        for fd in close:
            os.close(fd)
        os.dup2(2, 1)
        sys.stdout = sys.stderr
        _become_worker()
        if preload:
            with contextlib.suppress(Exception):  # serve reports it, if the request needs it
                importlib.import_module(DEFAULT_FACTORY.split(":")[0])
        with os.fdopen(requests, "rb") as ins, os.fdopen(answers, "wb") as outs:
            code = serve(ins, outs)
    except BaseException:
        traceback.print_exc()
    finally:
        os._exit(code)  # skip atexit and GL teardown: the parent has its answer


# -- the parent's side ------------------------------------------------------------------------


def exit_text(code: int | None) -> str:
    """A returncode (negative: the signal) in words."""
    if code is None:
        return "still running"
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit status {code}"


class WorkerProcess:
    """One worker as its parent sees it: two non-blocking pipes, its own process group."""

    def __init__(self, pid: int, to_worker: int, from_worker: int, popen: Any = None) -> None:
        self.pid = pid
        self.wfd: int | None = to_worker
        self.rfd: int | None = from_worker
        self._popen: subprocess.Popen[bytes] | None = popen
        self.returncode: int | None = None
        self._outbox = bytearray()
        self._inbox = bytearray()
        self._close_input = False
        os.set_blocking(to_worker, False)
        os.set_blocking(from_worker, False)

    @classmethod
    def spawn(cls, *, stderr: int | None = None) -> WorkerProcess:
        """``python -m grader.worker``: a fresh interpreter, safe whatever this process holds.
        ``stderr``: where its messages go (a file descriptor; None: ours)."""
        to_r, to_w = os.pipe()
        from_r, from_w = os.pipe()
        env = dict(os.environ)
        root = str(Path(__file__).resolve().parents[1])
        env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
        try:
            popen = subprocess.Popen(
                [sys.executable, "-m", "grader.worker"],
                stdin=to_r,
                stdout=from_w,
                stderr=stderr,
                env=env,
                start_new_session=True,
                close_fds=True,
            )
        except BaseException:
            for fd in (to_w, from_r):
                os.close(fd)
            raise
        finally:
            os.close(to_r)
            os.close(from_w)
        return cls(popen.pid, to_w, from_r, popen)

    @classmethod
    def fork(cls) -> WorkerProcess:
        """A forked child running :func:`serve`: no interpreter start. Only without a GL
        context in this process (see the module doc)."""
        from grader import launch

        return cls(*launch.fork_worker(preload=False))

    # -- talking ------------------------------------------------------------------------
    def send(self, msg: dict[str, Any]) -> None:
        """Queue one request line; it is written as the pipe takes it (never blocking)."""
        self._outbox += (json.dumps(msg, ensure_ascii=False) + "\n").encode("utf-8")
        self.flush()

    def end_input(self) -> None:
        """No more requests: the worker exits once it has answered what it got."""
        self._close_input = True
        self.flush()

    @property
    def wants_write(self) -> bool:
        return bool(self._outbox) and self.wfd is not None

    def flush(self) -> None:
        while self._outbox and self.wfd is not None:
            try:
                n = os.write(self.wfd, self._outbox[: 1 << 16])
            except BlockingIOError:
                return
            except OSError:  # the worker is gone: its EOF on the other pipe tells how
                self._outbox.clear()
                break
            del self._outbox[:n]
        if self._close_input and not self._outbox and self.wfd is not None:
            os.close(self.wfd)
            self.wfd = None

    def read(self) -> tuple[list[Any], bool]:
        """The complete answers that arrived (None for a line that is not JSON), and whether
        the pipe is at EOF. Raises ProtocolError for an answer past MAX_REPLY_BYTES."""
        assert self.rfd is not None
        try:
            chunk = os.read(self.rfd, 1 << 20)
        except BlockingIOError:
            return [], False
        except OSError:
            chunk = b""
        self._inbox += chunk
        msgs: list[Any] = []
        while (nl := self._inbox.find(b"\n")) >= 0:
            line = bytes(self._inbox[:nl])
            del self._inbox[: nl + 1]
            try:
                msgs.append(json.loads(line.decode("utf-8")))
            except (UnicodeDecodeError, ValueError):
                msgs.append(None)
        if len(self._inbox) > MAX_REPLY_BYTES:
            raise ProtocolError(f"the worker sent an answer larger than {MAX_REPLY_BYTES} bytes")
        return msgs, not chunk

    # -- ending -------------------------------------------------------------------------
    def poll(self, wait: float = 0.0) -> int | None:
        """Its returncode once it has exited (waiting up to ``wait`` s), else None."""
        deadline = time.monotonic() + wait
        pause = 0.0005  # doubling up to 10 ms: a killed process is usually reaped at once
        while self.returncode is None:
            if self._popen is not None:
                self.returncode = self._popen.poll()
            else:
                with contextlib.suppress(ChildProcessError):
                    pid, status = os.waitpid(self.pid, os.WNOHANG)
                    if pid:
                        self.returncode = os.waitstatus_to_exitcode(status)
            if self.returncode is not None or time.monotonic() >= deadline:
                break
            time.sleep(pause)
            pause = min(0.01, 2 * pause)
        return self.returncode

    def why_eof(self) -> str:
        """Why its answers stopped: how it died, or that it closed them and kept running (the
        caller kills it either way)."""
        code = self.poll(EXIT_GRACE)
        if code is None:
            return "the worker closed its output but kept running"
        return f"the worker process died ({exit_text(code)})"

    def kill(self) -> None:
        """SIGKILL its whole process group, reap it (bounded), close the pipes."""
        if self.returncode is None:
            for send in (os.killpg, os.kill):  # kill: it may not lead its group yet (fork)
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    send(self.pid, signal.SIGKILL)
            self.poll(REAP_TIMEOUT)  # a process stuck in the kernel may outlive the wait
        else:  # it exited; what it started may still run in its group
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(self.pid, signal.SIGKILL)
        for fd in (self.wfd, self.rfd):
            if fd is not None:
                with contextlib.suppress(OSError):
                    os.close(fd)
        self.wfd = self.rfd = None


# -- one-shot workers for check and render -----------------------------------------------------


def _one_shot(setup: dict[str, Any], request: dict[str, Any], wall: float | None) -> Any:
    """Start a worker, send it one request, return its answer's value; always kill it.
    ``wall``: seconds for the answer once the worker is ready; None: the backstop of the time
    limit the worker states (its CPU limit is the kernel's to enforce)."""
    worker = _start_one_shot()
    deadline = time.monotonic() + STARTUP_TIMEOUT
    limit: TimeLimit | None = None
    started = 0.0
    sel = selectors.DefaultSelector()
    try:
        worker.send(setup)
        worker.send(request)
        worker.end_input()
        assert worker.rfd is not None
        sel.register(worker.rfd, selectors.EVENT_READ)
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                if not started:
                    raise ChildFailed(f"the worker did not start within {STARTUP_TIMEOUT:g} s")
                spent = time.monotonic() - started
                if limit is not None:
                    raise ChildTimeout(over_limit_text(limit, cpu=False, seconds=spent), limit)
                raise ChildTimeout(f"no result after {spent:.1f} s")
            if worker.wants_write:
                worker.flush()
            if not sel.select(min(left, 0.05) if worker.wants_write else left):
                continue
            try:
                msgs, eof = worker.read()
            except ProtocolError as exc:
                raise ChildFailed(str(exc)) from None
            for msg in msgs:
                mtype = msg.get("type") if isinstance(msg, dict) else None
                if mtype == "ready":
                    try:
                        limit = stated_limit(msg)
                    except ProtocolError as exc:
                        raise ChildFailed(str(exc)) from None
                    started = time.monotonic()
                    if wall is None:
                        wall = limit.wall if limit is not None else STARTUP_TIMEOUT
                    deadline = started + wall
                    continue
                if mtype == "result":
                    return msg.get("value")
                if mtype in ("fatal", "error"):
                    raise ChildFailed(str(msg.get("message")), str(msg.get("kind", ""))) from (
                        _Remote(str(msg.get("traceback", "")))
                    )
                raise ChildFailed("the worker sent an invalid answer")
            if eof:
                if worker.poll(EXIT_GRACE) == -signal.SIGXCPU and limit is not None:
                    spent = time.monotonic() - started
                    raise ChildTimeout(over_limit_text(limit, cpu=True, seconds=spent), limit)
                raise ChildFailed(worker.why_eof())
    finally:
        sel.close()
        worker.kill()


def _start_one_shot() -> WorkerProcess:
    """The worker the console script forked at start (grader.launch), else a new one."""
    from grader import launch

    started = launch.take()
    if started is not None:
        return WorkerProcess(*started)
    gl = sys.modules.get("grader.gl")  # not imported: no context made (and no numpy needed)
    return WorkerProcess.spawn() if gl and gl.context_created() else WorkerProcess.fork()


def stated_limit(ready: dict[str, Any]) -> TimeLimit | None:
    """The time limit a worker's ready message states (None: it grades nothing)."""
    try:
        return TimeLimit.from_json(ready["time_limit"]) if "time_limit" in ready else None
    except ValueError as exc:
        raise ProtocolError(f"the worker stated a bad time limit: {exc}") from None


def grade_in_worker(
    settings: Settings,
    *,
    source: bytes,
    submission: str,
    html: Path | None,
    factory: str = DEFAULT_FACTORY,
) -> dict[str, Any]:
    """Grade one file in a one-shot worker within the time limit it states: the report's JSON
    (the caller validates it). ``html``: the worker writes the HTML report there, with
    pictures.

    Raises ChildTimeout when the limit passed, ChildFailed when the worker died or raised.
    """
    value = _one_shot(
        {"factory": factory, "settings": settings.to_json(), "warm": False},
        {
            "id": submission,
            "source_b64": base64.b64encode(source).decode("ascii"),
            "submission": submission,
            "html": str(html) if html is not None else None,
            "explain": True,
        },
        None,
    )
    if not isinstance(value, dict):
        raise ChildFailed(f"the worker answered a {type(value).__name__}, not a report")
    return value


def run_in_child(
    target: Callable[..., dict[str, Any]], kwargs: dict[str, Any], *, timeout: float
) -> dict[str, Any]:
    """``target(**kwargs)`` in a one-shot worker: its JSON result (plus ``seconds``, the wall
    time), or ChildTimeout/ChildFailed. ``target`` is found by name in the worker; ``kwargs``
    must be JSON."""
    request = {
        "id": target.__name__,
        "call": f"{target.__module__}:{target.__qualname__}",
        "kwargs": kwargs,
    }
    json.dumps(request)  # a TypeError here, not in a worker, when kwargs are not JSON
    start = time.monotonic()
    value = _one_shot({"factory": None, "settings": None}, request, timeout)
    if not isinstance(value, dict):
        raise ChildFailed(f"{target.__name__} returned a {type(value).__name__}, not an object")
    return {**value, "seconds": time.monotonic() - start}


if __name__ == "__main__":
    sys.exit(main())
