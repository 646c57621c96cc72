"""Our disk caches of arrays: one flat file, read with a single ``read`` and sliced into views.

``np.savez`` goes through zipfile (a CRC per array, a header parse per array): loading the
reference renders of one exercise (about 230 arrays, 34 MB) took 0.15-0.2 s of every cold
``check``; this format loads them in about 0.02 s. Only plain numeric dtypes are accepted, the
header is JSON, and every offset is checked against the file size, so a damaged or foreign
file is "no cache" (the caller renders again), never an object unpickled or a crash.

Files are named ``<kind>-<key>.sga`` in the cache folder; writing one removes the older files
of the same kind beyond the newest few, so the folder does not grow with every grader change.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np

MAGIC = b"SGA1"
ALIGN = 64
DTYPES = frozenset({"float16", "float32", "float64", "uint8", "int32", "int64", "bool"})
#: Files of one kind kept besides the one just written: a few recent grader versions, so that
#: switching branches does not render everything again, without keeping every version ever.
KEEP = 3


def save(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """Write atomically and prune older files of the same kind; failing only costs time."""
    header: dict[str, list[object]] = {}
    offset = 0
    for name, a in arrays.items():
        if a.dtype.name not in DTYPES:
            raise TypeError(f"{name}: dtype {a.dtype} is not stored in array caches")
        header[name] = [a.dtype.name, list(a.shape), offset]
        offset += -(-a.nbytes // ALIGN) * ALIGN
    head = json.dumps(header).encode()
    start = -(-(len(MAGIC) + 8 + len(head)) // ALIGN) * ALIGN
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    except OSError:
        return
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(MAGIC + len(head).to_bytes(8, "little") + head)
            fh.write(b"\0" * (start - fh.tell()))
            for a in arrays.values():
                data = np.ascontiguousarray(a).tobytes()
                fh.write(data + b"\0" * (-len(data) % ALIGN))
        os.replace(tmp, path)
    except OSError:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        return
    prune(path)


def load(path: Path) -> dict[str, np.ndarray] | None:
    """The arrays of a file written by ``save`` (views of one buffer), or None."""
    try:
        with path.open("rb") as fh:
            blob = np.empty(os.fstat(fh.fileno()).st_size, dtype=np.uint8)  # aligned, writable
            if fh.readinto(blob.data) != len(blob):
                return None
    except OSError:
        return None
    if len(blob) < 12 or blob[:4].tobytes() != MAGIC:
        return None
    n = int.from_bytes(blob[4:12].tobytes(), "little")
    try:
        header = json.loads(blob[12 : 12 + n].tobytes())
    except ValueError:
        return None
    start = -(-(12 + n) // ALIGN) * ALIGN
    out: dict[str, np.ndarray] = {}
    if not isinstance(header, dict):
        return None
    for name, entry in header.items():
        try:
            dtype, shape, offset = entry
            if dtype not in DTYPES or not all(isinstance(s, int) and s >= 0 for s in shape):
                return None
            count = int(np.prod(shape, dtype=np.int64))
            end = start + int(offset) + count * np.dtype(dtype).itemsize
            if int(offset) < 0 or end > len(blob):
                return None
            a = blob[start + int(offset) : end].view(dtype)
        except (TypeError, ValueError):
            return None
        out[name] = a.reshape(shape)
    return out


def prune(path: Path, keep: int = KEEP) -> None:
    """Remove the older files of ``path``'s kind (same name up to the key), newest kept."""
    kind = path.name.rsplit("-", 1)[0]
    try:
        others = [p for p in path.parent.glob(f"{kind}-*{path.suffix}") if p != path]
        others = [p for p in others if p.name.rsplit("-", 1)[0] == kind]
        others.sort(key=lambda p: p.stat().st_mtime, reverse=True)
    except OSError:
        return
    others = others[keep:]
    with contextlib.suppress(OSError):
        others += list(path.parent.glob(f"{kind}-*.npz"))  # the older format: all of them
    for old in others:
        with contextlib.suppress(OSError):
            old.unlink()
