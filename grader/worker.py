"""Run GL work in a child process with a wall-clock limit.

A student's shader runs inside the GL driver: a heavy one cannot be interrupted from Python,
only killed with its process. The child sends back one JSON document (never a pickle: the child
ran student code on the driver) over a pipe.

The child is forked when this process never created a GL context (the CLI's case: fast, the
imports are already done); otherwise it starts from a fork server, since forking a process with
live driver threads can deadlock.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import time
import traceback
from collections.abc import Callable
from typing import Any

from grader import gl


class ChildTimeout(Exception):
    """The child ran past its limit and was killed."""


class ChildFailed(Exception):
    """The child died (signal, exit) or raised: message says how; ``kind`` the exception's class
    name when it raised (so the parent can tell our configuration errors from crashes)."""

    def __init__(self, message: str, kind: str = "") -> None:
        super().__init__(message)
        self.kind = kind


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


def _child(conn: Any, target: Callable[..., dict[str, Any]], kwargs: dict[str, Any]) -> None:
    try:
        result = {"ok": True, "value": target(**kwargs)}
    except BaseException as exc:  # report everything, including our own bugs, as text
        result = {
            "ok": False,
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
            "type": type(exc).__name__,
        }
    conn.send_bytes(json.dumps(result, default=jsonable).encode("utf-8"))
    conn.close()
    os._exit(0)  # skip atexit/GL teardown: the parent only needs the answer


def run_in_child(
    target: Callable[..., dict[str, Any]], kwargs: dict[str, Any], *, timeout: float
) -> dict[str, Any]:
    """``target(**kwargs)`` in a child process: its JSON result, or ChildTimeout/ChildFailed."""
    method = "forkserver" if gl.context_created() else "fork"
    ctx: Any = mp.get_context(method)
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(child, target, kwargs), daemon=True)
    start = time.monotonic()
    proc.start()
    child.close()
    try:
        if not parent.poll(timeout):
            raise ChildTimeout(f"no result after {timeout:.1f} s")
        try:
            data = parent.recv_bytes()
        except EOFError:
            proc.join(1.0)
            raise ChildFailed(f"the worker died (exit code {proc.exitcode})") from None
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join(5.0)
        parent.close()
    answer = json.loads(data.decode("utf-8"))
    answer["seconds"] = time.monotonic() - start
    if not answer["ok"]:
        raise ChildFailed(answer["error"], answer.get("type", "")) from _Remote(answer["traceback"])
    return dict(answer["value"])


class _Remote(Exception):
    """The child's traceback, chained so --traceback shows where it really failed."""
