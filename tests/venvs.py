"""Fresh venvs for install tests, without network: the package under test is installed with
``--no-index``, its dependencies are borrowed from the test's own venv through a ``.pth`` line
(a plain path entry: the checkout's editable finder is not loaded from it)."""

from __future__ import annotations

import subprocess
import sys
import sysconfig
from pathlib import Path


def run(
    *args: str | Path, cwd: Path, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=300, env=env
    )


def fresh_venv(where: Path, package: Path) -> Path:
    """A venv at ``where`` holding ``package`` (a wheel, or a source archive built with the
    test venv's setuptools); its bin/ folder."""
    proc = run(sys.executable, "-m", "venv", where, cwd=where.parent)
    assert proc.returncode == 0, proc.stderr[-2000:]
    python = where / "bin" / "python"
    purelib = run(
        python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])", cwd=where
    ).stdout.strip()
    ours = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (Path(purelib) / "borrowed-deps.pth").write_text("\n".join(sorted(ours)) + "\n")
    # the venv's own (older) setuptools would shadow the borrowed one when building a source
    run(python, "-m", "pip", "uninstall", "-y", "-q", "setuptools", cwd=where)
    proc = run(
        python, "-m", "pip", "install", "-q", "--no-deps", "--no-index", "--no-build-isolation",
        package, cwd=where,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    return where / "bin"
