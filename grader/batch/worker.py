"""A grading worker process: one Grader, many submissions, JSON lines over pipes.

Started by :mod:`grader.batch.pool` as ``python -m grader.batch.worker FACTORY EXERCISE
[--size N] [--rubric FILE]``. Reads one request per line on stdin::

    {"id": "...", "source_b64": "...", "submission": "...", "html": "/path/or/null"}

and answers one line per request on the protocol pipe (the original stdout; the process's own
stdout is pointed at stderr so that whatever the GL driver prints cannot corrupt the protocol)::

    {"type": "ready", "cache_key": "...", "pid": 123}          once, after the Grader exists
    {"type": "result", "id": "...", "report": {...}}
    {"type": "error", "id": "...", "message": "..."}             grade() raised (our bug)
    {"type": "fatal", "message": "..."}                          the Grader could not be made

The parent never unpickles anything from here: it parses JSON and validates it.
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import ctypes
import importlib
import importlib.util
import json
import os
import signal
import sys
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO


def load_object(spec: str) -> Any:
    """``"pkg.module:Name"`` or ``"/path/to/file.py:Name"`` → the object."""
    module_name, sep, attr = spec.rpartition(":")
    if not sep or not module_name or not attr:
        raise ValueError(f"grader factory {spec!r} is not of the form 'module:Name'")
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
    return getattr(module, attr)


def _die_with_parent() -> None:
    """Linux: get SIGKILL when the parent dies, so a killed batch leaves no busy workers."""
    with contextlib.suppress(Exception):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    if os.getppid() == 1:
        os._exit(0)


def _send(out: TextIO, msg: dict[str, Any]) -> None:
    out.write(json.dumps(msg, ensure_ascii=False, default=str) + "\n")
    out.flush()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="grader.batch.worker")
    ap.add_argument("factory")
    ap.add_argument("exercise")
    ap.add_argument("--size", type=int, default=None)
    ap.add_argument("--rubric", type=Path, default=None)
    args = ap.parse_args(argv)

    proto = os.fdopen(os.dup(1), "w", encoding="utf-8")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles ^C and kills us
    _die_with_parent()
    with contextlib.suppress(Exception):
        import resource

        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    try:
        factory: Callable[..., Any] = load_object(args.factory)
        grader = factory(exercise=args.exercise, size=args.size, rubric=args.rubric)
        warm = getattr(grader, "warm", None)
        if callable(warm):  # render what does not depend on the student before the clock runs
            warm()
        cache_key = str(getattr(grader, "cache_key", ""))
    except BaseException as exc:  # anything: report it, the parent decides
        _send(
            proto,
            {
                "type": "fatal",
                "message": f"{type(exc).__name__}: {exc}",
                "traceback": traceback.format_exc(),
            },
        )
        return 3
    _send(proto, {"type": "ready", "cache_key": cache_key, "pid": os.getpid()})

    try:
        for line in sys.stdin:
            if not line.strip():
                continue
            req = json.loads(line)
            rid = req.get("id")
            try:
                source = base64.b64decode(req["source_b64"])
                html = Path(req["html"]) if req.get("html") else None
                report = grader.grade(source=source, submission=req["submission"], html=html)
                _send(proto, {"type": "result", "id": rid, "report": report})
            except Exception as exc:
                _send(
                    proto,
                    {
                        "type": "error",
                        "id": rid,
                        "message": f"{type(exc).__name__}: {exc}",
                        "traceback": traceback.format_exc(),
                    },
                )
    finally:
        with contextlib.suppress(Exception):
            grader.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
