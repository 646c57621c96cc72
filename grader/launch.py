"""The console script's first step: start the one-shot worker before the command line exists.

A ``check`` runs its shader in a worker process (grader.worker) that needs numpy, the scene
code and a GL context, while the parent needs click and the command's own modules. Forked
first thing, the worker imports its half while the parent imports its own: on two cores a cold
``check`` no longer waits for one after the other (about 0.1 s of its 0.5). The worker does
nothing until the parent sends its first request, and exits when the parent is gone (its
pipe's end, and PR_SET_PDEATHSIG), so one that is never used costs nothing but its imports.

Only the console script and ``python -m grader`` come here; ``grader.cli.main`` called in a
process (tests, CliRunner) forks nothing of its own accord.
"""

from __future__ import annotations

import contextlib
import os
import sys

#: Commands that grade or render in a one-shot worker (grader.worker._one_shot).
WORKER_COMMANDS = frozenset({"check", "render"})

#: (pid, request pipe, answer pipe) of the worker forked at start, until a command takes it.
_started: tuple[int, int, int] | None = None


def main() -> None:
    if _command(sys.argv[1:]) in WORKER_COMMANDS:
        _prestart()
    from grader.cli import main as cli_main

    cli_main()


def _command(args: list[str]) -> str | None:
    """The subcommand's name: the first word that is not an option (the group has only flags)."""
    return next((a for a in args if not a.startswith("-")), None)


def _prestart() -> None:
    global _started
    with contextlib.suppress(OSError):  # no fork here: the command starts its worker itself
        _started = fork_worker(preload=True)


def fork_worker(*, preload: bool) -> tuple[int, int, int]:
    """Fork a child running grader.worker's loop on two new pipes: (pid, request pipe, answer
    pipe), the parent's ends. Here, not in grader.worker, so that the console script forks
    before it imports anything. ``preload``: see worker.child_main."""
    to_r, to_w = os.pipe()
    from_r, from_w = os.pipe()
    try:
        pid = os.fork()
    except OSError:
        for fd in (to_r, to_w, from_r, from_w):
            os.close(fd)
        raise
    if pid == 0:
        from grader import worker  # the child: never returns into the caller's code

        worker.child_main(to_r, from_w, close=(to_w, from_r), preload=preload)
    os.close(to_r)
    os.close(from_w)
    return pid, to_w, from_r


def take() -> tuple[int, int, int] | None:
    """The worker forked at start, once: (pid, request pipe, answer pipe), or None."""
    global _started
    started, _started = _started, None
    return started
