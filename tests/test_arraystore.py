"""The array caches: a damaged or foreign file is no cache, never a crash; old files go."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from grader import arraystore


def test_round_trip_keeps_dtype_shape_and_values(tmp_path: Path) -> None:
    arrays = {
        "img": np.random.default_rng(1).random((5, 7, 4), dtype=np.float32),
        "mask": np.arange(12).reshape(3, 4) % 2 == 0,
        "levels": np.arange(9, dtype=np.uint8),
        "empty": np.zeros((0, 3), np.float64),
    }
    path = tmp_path / "kind-abc.sga"
    arraystore.save(path, arrays)
    back = arraystore.load(path)
    assert back is not None and list(back) == list(arrays)
    for name, a in arrays.items():
        assert back[name].dtype == a.dtype and back[name].shape == a.shape, name
        assert np.array_equal(back[name], a), f"{name}: values differ after the round trip"


def test_objects_are_refused_on_save() -> None:
    with pytest.raises(TypeError, match="dtype object"):
        arraystore.save(Path("/nonexistent/x-1.sga"), {"o": np.array([None], dtype=object)})


@pytest.mark.parametrize("cut", [0, 3, 11, 40, -1])
def test_a_truncated_file_is_no_cache(tmp_path: Path, cut: int) -> None:
    path = tmp_path / "kind-abc.sga"
    arraystore.save(path, {"a": np.ones((64, 64), np.float32)})
    data = path.read_bytes()
    path.write_bytes(data[:cut] if cut >= 0 else data[:-1])
    assert arraystore.load(path) is None


def test_a_forged_header_is_no_cache(tmp_path: Path) -> None:
    """A header naming a pickle-able dtype or an offset past the end reads as no cache."""
    for entry in (["object", [1], 0], ["float32", [10**9], 0], ["float32", [1], -64], "x"):
        head = json.dumps({"a": entry}).encode()
        path = tmp_path / "kind-forged.sga"
        path.write_bytes(arraystore.MAGIC + len(head).to_bytes(8, "little") + head + b"\0" * 64)
        assert arraystore.load(path) is None, f"header {entry!r} was accepted"
    (tmp_path / "kind-other.sga").write_bytes(b"PK\x03\x04 a zip, not ours")
    assert arraystore.load(tmp_path / "kind-other.sga") is None


def test_saving_prunes_older_files_of_the_same_kind_only(tmp_path: Path) -> None:
    for i in range(6):
        p = tmp_path / f"references-normal-mapping-{i:04d}.sga"
        arraystore.save(p, {"a": np.zeros(1, np.float32)})
        os.utime(p, (1000 + i, 1000 + i))
    (tmp_path / "references-normal-mapping-old.npz").write_bytes(b"old format")
    (tmp_path / "references-shadow-mapping-0001.sga").write_bytes(b"another kind")
    arraystore.save(tmp_path / "references-normal-mapping-new.sga", {"a": np.zeros(1, np.int32)})
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == [
        "references-normal-mapping-0003.sga",
        "references-normal-mapping-0004.sga",
        "references-normal-mapping-0005.sga",
        "references-normal-mapping-new.sga",
        "references-shadow-mapping-0001.sga",
    ], f"kept {left}"


def test_a_tree_round_trip_keeps_structure_types_and_values(tmp_path: Path) -> None:
    tree = {
        ("design", "blinn", False, "left"): (np.ones(3, bool), np.arange(6.0).reshape(2, 3)),
        ("split", "p", 0.5): {"share": 0.25, "px": np.arange(4), "n": np.int64(7)},
        ("terms",): ([True, False], [[np.zeros(2)]], None, "text", float("nan")),
        ("scalar",): np.float32(1.5),
    }
    path = tmp_path / "derived-x-1.sga"
    assert arraystore.save_tree(path, tree) == 4
    back = arraystore.load_tree(path)
    assert back is not None and list(back) == list(tree), f"keys {back and list(back)}"
    design = back[("design", "blinn", False, "left")]
    assert isinstance(design, tuple) and design[0].dtype == bool
    assert np.array_equal(design[1], tree[("design", "blinn", False, "left")][1])
    split = back[("split", "p", 0.5)]
    assert split["share"] == 0.25 and isinstance(split["n"], np.int64), f"split {split}"
    terms = back[("terms",)]
    assert terms[0] == [True, False] and terms[2] is None and np.isnan(terms[4]), f"{terms}"
    scalar = back[("scalar",)]
    assert isinstance(scalar, np.float32) and scalar == 1.5, f"scalar {scalar!r}"


def test_a_tree_leaves_out_what_it_cannot_keep(tmp_path: Path) -> None:
    """An object (a Pose, say) is computed again by the next process, never pickled."""
    tree = {("kept",): np.ones(2), ("object",): (object(), np.ones(2)), ("o",): np.array([None])}
    path = tmp_path / "derived-x-2.sga"
    assert arraystore.save_tree(path, tree) == 1
    back = arraystore.load_tree(path)
    assert back is not None and list(back) == [("kept",)], f"kept {back and list(back)}"


def test_a_forged_tree_is_no_cache(tmp_path: Path) -> None:
    for tree in ("[[1", '[[["x"], ["v", 1]]]', '[[["a", 99, false], ["v", 1]]]', '{"a": 1}'):
        path = tmp_path / "derived-x-3.sga"
        arraystore.save(path, {"tree": np.frombuffer(tree.encode(), np.uint8)})
        assert arraystore.load_tree(path) is None, f"tree {tree!r} was accepted"


def test_an_array_held_twice_is_written_once(tmp_path: Path) -> None:
    big = np.ones((256, 256), np.float64)
    tree = {("design", "a"): (big, big), ("again",): big}
    path = tmp_path / "derived-x-4.sga"
    arraystore.save_tree(path, tree)
    assert path.stat().st_size < 1.5 * big.nbytes, f"{path.stat().st_size} bytes for one array"
    back = arraystore.load_tree(path)
    assert back is not None
    x, y = back[("design", "a")]
    assert x is y and back[("again",)] is x, "the shared array came back as copies"
