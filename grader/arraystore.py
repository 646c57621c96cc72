"""Our disk caches of arrays: one flat file, mapped into memory and sliced into views.

``np.savez`` goes through zipfile (a CRC per array, a header parse per array): loading the
reference renders of one exercise (about 230 arrays, 34 MB) took 0.15-0.2 s of every cold
``check``. Reading this format whole still took 0.15 s once the renders had grown to 96 MB;
mapped (copy-on-write, so the views stay writable and the file is never changed) a cold
``check`` pays only for the pages its checks touch. Only plain numeric dtypes are accepted, the
header is JSON, and every offset is checked against the file size, so a damaged or foreign
file is "no cache" (the caller renders again), never an object unpickled or a crash. Files are
replaced atomically (a new inode), so a mapped file never changes under its reader.

``save_tree``/``load_tree`` keep nested tuples, lists and dicts of arrays and plain scalars the
same way (the structure as JSON beside the arrays): the checks' student-independent values.

Files are named ``<kind>-<key>.sga`` in the cache folder; writing one removes the older files
of the same kind beyond the newest few, so the folder does not grow with every grader change.
"""

from __future__ import annotations

import contextlib
import json
import math
import mmap
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

MAGIC = b"SGA1"
ALIGN = 64
DTYPES = frozenset({"float16", "float32", "float64", "int8", "uint8", "int32", "int64", "bool"})
#: Files of one kind kept besides the one just written: a few recent grader versions, so that
#: switching branches does not render everything again, without keeping every version ever.
KEEP = 3


def save(path: Path, arrays: dict[str, np.ndarray], *, keep: int = KEEP) -> None:
    """Write atomically and prune older files of the same kind beyond ``keep``; failing only
    costs time."""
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
    prune(path, keep)


def load(path: Path) -> dict[str, np.ndarray] | None:
    """The arrays of a file written by ``save`` (views of one buffer), or None."""
    try:
        with path.open("rb") as fh:
            size = os.fstat(fh.fileno()).st_size
            if size < 12:
                return None
            mapped = mmap.mmap(fh.fileno(), size, access=mmap.ACCESS_COPY)
    except (OSError, ValueError):
        return None
    blob = np.frombuffer(mapped, dtype=np.uint8)  # page-aligned, writable, private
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
            count = math.prod(shape)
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


class Unstorable(TypeError):
    """A value that the tree format does not keep (the caller computes it again)."""


def save_tree(path: Path, tree: dict[Any, Any], *, keep: int = KEEP) -> int:
    """Write the entries of ``tree`` that hold only arrays, plain scalars, strings, tuples,
    lists and dicts (keys likewise); the others are left out. Returns how many were kept.
    An array held twice (the same object) is written once and read back as one."""
    arrays: dict[str, np.ndarray] = {}
    seen: dict[int, int] = {}  # id(array) -> its index
    entries = []
    for key, value in tree.items():
        taken: list[np.ndarray] = []
        mark = dict(seen)
        try:
            entry = [
                _encode(key, taken, len(arrays), mark),
                _encode(value, taken, len(arrays), mark),
            ]
        except Unstorable:
            continue
        seen = mark
        arrays.update({str(len(arrays) + i): a for i, a in enumerate(taken)})
        entries.append(entry)
    arrays["tree"] = np.frombuffer(json.dumps(entries).encode(), dtype=np.uint8)
    save(path, arrays, keep=keep)
    return len(entries)


def load_tree(path: Path) -> dict[Any, Any] | None:
    """What ``save_tree`` wrote, or None for a missing, damaged or foreign file."""
    data = load(path)
    if data is None or "tree" not in data:
        return None
    try:
        entries = json.loads(data["tree"].tobytes())
        return {_decode(k, data): _decode(v, data) for k, v in entries}
    except (ValueError, TypeError, KeyError, IndexError):
        return None


def _encode(value: Any, taken: list[np.ndarray], base: int, seen: dict[int, int]) -> Any:
    if isinstance(value, np.ndarray | np.generic):  # a numpy scalar stays one (its dtype)
        if isinstance(value, np.ndarray) and id(value) in seen:
            return ["a", seen[id(value)], False]
        a = np.asarray(value)
        if a.dtype.name not in DTYPES:
            raise Unstorable(a.dtype.name)
        taken.append(a)
        if isinstance(value, np.ndarray):
            seen[id(value)] = base + len(taken) - 1
        return ["a", base + len(taken) - 1, isinstance(value, np.generic)]
    if value is None or isinstance(value, bool | int | float | str):
        return ["v", value]
    if isinstance(value, tuple | list):
        items = [_encode(x, taken, base, seen) for x in value]
        return ["t" if isinstance(value, tuple) else "l", items]
    if isinstance(value, dict):
        pairs = [
            [_encode(k, taken, base, seen), _encode(v, taken, base, seen)] for k, v in value.items()
        ]
        return ["d", pairs]
    raise Unstorable(type(value).__name__)


def _decode(node: Any, arrays: dict[str, np.ndarray]) -> Any:
    tag = node[0]
    if tag == "a":
        a = arrays[str(int(node[1]))]
        return a[()] if node[2] else a
    if tag == "v":
        if node[1] is not None and not isinstance(node[1], bool | int | float | str):
            raise TypeError("not a scalar")
        return node[1]
    if tag in ("t", "l"):
        items = [_decode(x, arrays) for x in node[1]]
        return tuple(items) if tag == "t" else items
    if tag == "d":
        return {_decode(k, arrays): _decode(v, arrays) for k, v in node[1]}
    raise ValueError(f"unknown tag {tag!r}")
