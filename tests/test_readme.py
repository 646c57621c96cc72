"""The README stays true: every command it shows in a sh block runs as shown.

`make demo` and `make test` are what CI itself runs; the rest run here in a scratch copy of the
outputs' folder: cwd is the repository, outputs go to tmp_path.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"```sh\n(.*?)```", README, re.S)
COMMANDS = [line.strip() for block in BLOCKS for line in block.splitlines() if line.strip()]
# Exit status each command may end with: checks of mistaken shaders end in 1 (not passed).
ALLOWED = {"check": (0, 1)}


def test_quick_start_is_exactly_two_commands() -> None:
    assert BLOCKS[0].split() == ["make", "demo", "make", "test"], BLOCKS[0]


@pytest.mark.parametrize("command", [c for c in COMMANDS if not c.startswith("make ")])
def test_command_runs_as_shown(command: str, tmp_path: Path) -> None:
    args = shlex.split(command)
    for i, a in enumerate(args):  # outputs go to tmp_path, inputs stay in the repository
        if i and args[i - 1] in ("--out", "--html"):
            args[i] = str(tmp_path / a)
    if args[0].startswith(".venv/bin/"):
        venv = ROOT / args[0]
        if not venv.exists():  # tests run with another interpreter than the project's venv
            args[0] = str(Path(sys.executable).parent / Path(args[0]).name)
    proc = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=300)
    sub = args[1] if len(args) > 1 else ""
    assert proc.returncode in ALLOWED.get(sub, (0,)), (
        f"{command!r} exited {proc.returncode}:\n{proc.stdout[-1500:]}\n{proc.stderr[-1500:]}"
    )
    assert "Traceback" not in proc.stderr, proc.stderr[-2000:]


def test_every_cli_command_has_help() -> None:
    from grader.cli import main

    for name, cmd in main.commands.items():
        assert cmd.help, f"'shader-grader {name}' has no help text"
