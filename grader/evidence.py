"""Stored evidence: what a student kit holds in place of every solution-bearing source.

Live grading renders the references, their readings and the known mistakes from their
sources. A kit (``shader-grader kit build``) may not contain those sources, so it carries what
they render instead, made once on the TA's machine: the reference and reading render sets and
the G-buffers at the grading size, the known mistakes' (and pairs') diagnosis renders with
their titles and hints, and the references' report pictures. The template's renders are not
stored: its source is in the kit, and rendered live it is rendered by the student's own driver,
as the student's shader is.

One exercise's evidence is one xz-compressed blob in the kit (``pack``: renders compress about
7:1) and unpacked once into the cache folder as an arraystore file, so later cold checks read
it at arraystore's speed. ``manifest.json`` beside it says what made it (grader version and source
digest, scene and rubric digests, the renderer, the sizes), and a kit refuses settings its
evidence was not made for.
"""

from __future__ import annotations

import datetime
import functools
import hashlib
import json
import lzma
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from grader import __version__, arraystore, digest, paths
from grader.checks import RenderSet
from grader.errors import ConfigError, UsageError
from grader.mistakes import Mistake, Pair

FOLDER = "evidence"
MANIFEST = "manifest.json"
FORMAT = 1
#: Stored precision of each kind of array. Renders as float16: the verdicts on the whole
#: corpus are the live ones (tests/test_kit.py), at half the size; the G-buffer keeps float32
#: (positions and normals feed the checks' geometry).
HALF = np.float16


def folder() -> Path:
    return paths.DATA / FOLDER


@dataclass(frozen=True)
class Manifest:
    """What made a kit's evidence; read from and written to manifest.json."""

    grader_version: str
    source_digest: str
    renderer: dict[str, str]
    size: int
    diagnosis_size: int
    picture_size: int
    made: str
    #: exercise -> {"file", "sha256", "data", "rubric"}
    exercises: dict[str, dict[str, str]]

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "grader_version": self.grader_version,
            "source_digest": self.source_digest,
            "renderer": dict(self.renderer),
            "size": self.size,
            "diagnosis_size": self.diagnosis_size,
            "picture_size": self.picture_size,
            "made": self.made,
            "exercises": self.exercises,
        }

    @classmethod
    def read(cls, path: Path) -> Manifest:
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise ConfigError(f"{path}: cannot read the kit's manifest: {exc}") from None

        def need(key: str, kind: type | tuple[type, ...]) -> Any:
            value = data.get(key) if isinstance(data, dict) else None
            if not isinstance(value, kind) or isinstance(value, bool):
                raise ConfigError(
                    f"{path}: {key}: missing or not a {getattr(kind, '__name__', kind)}"
                )
            return value

        if need("format", int) != FORMAT:
            raise ConfigError(f"{path}: format: {data['format']} is not {FORMAT}; rebuild the kit")
        return cls(
            grader_version=need("grader_version", str),
            source_digest=need("source_digest", str),
            renderer={str(k): str(v) for k, v in need("renderer", dict).items()},
            size=need("size", int),
            diagnosis_size=need("diagnosis_size", int),
            picture_size=need("picture_size", int),
            made=need("made", str),
            exercises={str(k): dict(v) for k, v in need("exercises", dict).items()},
        )


class Store:
    """One exercise's stored evidence (see the module's docstring)."""

    def __init__(self, root: Path, manifest: Manifest, exercise: str) -> None:
        if exercise not in manifest.exercises:
            raise ConfigError(f"{root / MANIFEST}: exercises: no evidence for {exercise}")
        self.root = root
        self.manifest = manifest
        self.exercise = exercise
        self.entry = manifest.exercises[exercise]
        self._arrays: dict[str, np.ndarray] | None = None
        self._meta: dict[str, Any] | None = None

    # -- reading --------------------------------------------------------------------------

    @property
    def digest(self) -> str:
        """Identifies this evidence in cache keys."""
        return self.entry["sha256"][:20]

    def arrays(self) -> dict[str, np.ndarray]:
        if self._arrays is None:
            unpacked = paths.cache_dir() / f"evidence-{self.exercise}-{self.digest}.sga"
            data = arraystore.load(unpacked)
            if data is None:
                packed = self.root / self.entry["file"]
                try:
                    blob = packed.read_bytes()
                except OSError as exc:
                    raise ConfigError(f"{packed}: cannot read the kit's evidence: {exc}") from None
                if hashlib.sha256(blob).hexdigest() != self.entry["sha256"]:
                    raise ConfigError(f"{packed}: damaged (its digest is not the manifest's)")
                try:
                    data = unpack(lzma.decompress(blob))
                except (lzma.LZMAError, ValueError) as exc:
                    raise ConfigError(
                        f"{packed}: not an evidence file of this grader: {exc}"
                    ) from None
                arraystore.save(unpacked, data)  # a cache: failing to write only costs time
            self._arrays = data
        return self._arrays

    def meta(self) -> dict[str, Any]:
        if self._meta is None:
            path = self.root / f"{self.exercise}.json"
            try:
                self._meta = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise ConfigError(f"{path}: cannot read the kit's mistakes: {exc}") from None
        return self._meta

    def sets(self) -> dict[str, RenderSet]:
        """The reference and reading render sets, the G-buffer and the reference's cost, as
        references.make_fixed keeps them (float32, as the checks compute)."""
        out: dict[str, RenderSet] = {}
        for key, a in self.arrays().items():
            kind, _, rest = key.partition("|")
            if kind != "set":
                continue
            name, variant, pose = rest.split("|")
            out.setdefault(name, RenderSet())[(variant, pose)] = (
                a.astype(np.float32) if a.dtype == HALF else a
            )
        return out

    def mistakes(self) -> tuple[Mistake, ...]:
        """The known mistakes with their titles and hints; their sources are not in a kit."""
        return tuple(
            Mistake(
                id=m["id"],
                title=m["title"],
                hint=m["hint"],
                checks=tuple(m["checks"]),
                source="",
                file=self.root / f"{self.exercise}.json",
                hint_hlsl=m.get("hint_hlsl", ""),
                title_hlsl=m.get("title_hlsl", ""),
                language=m.get("language", ""),
                requires=m.get("requires", ""),
            )
            for m in self.meta()["mistakes"]
        )

    def pairs(self, mistakes: tuple[Mistake, ...]) -> tuple[Pair, ...]:
        by_id = {m.id: m for m in mistakes}
        return tuple(Pair(by_id[a], by_id[b], "") for a, b in self.meta()["pairs"])

    def diagnosis(self) -> tuple[list[str], np.ndarray, np.ndarray]:
        """The diagnosis stack's names, the stack and the coverage it was packed with."""
        a = self.arrays()
        return list(self.meta()["diagnosis_names"]), a["diag|stack"], a["diag|cover"]

    def pictures(self, reference: str) -> dict[str, np.ndarray]:
        """The reference's report pictures by pose (float32)."""
        prefix = f"pic|{reference}|"
        return {
            k[len(prefix) :]: a.astype(np.float32)
            for k, a in self.arrays().items()
            if k.startswith(prefix)
        }

    def explore_picture(self) -> bytes | None:
        """`explore shadow-edges`' picture of the reference, made with the evidence."""
        stored = self.arrays().get("explore|shadow-edges")
        return stored.tobytes() if stored is not None else None

    def describe(self, live: dict[str, str]) -> dict[str, Any]:
        """What a report says about the comparison: stored evidence, by which renderer."""
        made = self.manifest.renderer.get("renderer", "?")
        here = live.get("renderer", "?")
        same = made == here and self.manifest.renderer.get("version") == live.get("version")
        text = (
            f"compared with stored evidence (the references rendered by {made}, "
            f"{self.manifest.made[:10]}), not with live renders; your renders: {here}"
        )
        if not same:
            text += (
                ". Your renderer is not the evidence's, so these verdicts are advisory: a check "
                "near its threshold may go the other way. For the exact ones, run the kit's "
                "Docker image (in the kit's folder: docker build -t shader-grader-kit . && "
                'docker run --rm -v "$PWD:/work" shader-grader-kit check /work/FILE)'
            )
        return {
            "stored": True,
            "renderer": made,
            "renderer_version": self.manifest.renderer.get("version", "?"),
            "made": self.manifest.made,
            "grader": f"{self.manifest.grader_version} ({self.manifest.source_digest})",
            "same_renderer": same,
            "text": text,
        }

    def require(self, *, size: int, pose_set: str, extra: Path | None = None) -> None:
        """A kit grades only the settings its evidence was made for."""
        if extra is not None:
            raise UsageError("a student kit grades the published poses only (no --extra-poses)")
        if size != self.manifest.size:
            raise UsageError(
                f"this kit holds the references' renders at {self.manifest.size} px only; "
                f"grade without --size (or with --size {self.manifest.size})"
            )
        if pose_set != "all":
            raise UsageError("this kit holds the references' renders for every pose only")


@functools.cache
def open_store(exercise: str) -> Store | None:
    """The installed kit's evidence for ``exercise``; None where the grader is not a kit. One
    Store per process: its arrays are unpacked and read once (the grader and the report's
    explore picture share them)."""
    root = folder()
    if not (root / MANIFEST).is_file():
        return None
    return Store(root, Manifest.read(root / MANIFEST), exercise)


# -- writing (kit build) ------------------------------------------------------------------


def collect(grader: Any) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """A live Grader's student-independent renders, as the arrays and metadata of a store."""
    from grader.references import reference_files

    fixed = grader.fixed()
    arrays: dict[str, np.ndarray] = {}
    for name, rs in fixed.refs.items():
        arrays |= _set_arrays(f"reference:{name}", rs, HALF)
    for name, rs in fixed.readings.items():
        arrays |= _set_arrays(f"reading:{name}", rs, HALF)
    gbuffer = RenderSet({("g", pose): img for pose, img in fixed.gbuffer.items()})
    arrays |= _set_arrays("gbuffer", gbuffer, np.float32)
    for name, per_pose in fixed.analyses.items():
        rs = RenderSet({("g", pose): img for pose, img in per_pose.items()})
        arrays |= _set_arrays(f"analysis:{name}", rs, np.float32)
    arrays["set|cost|cpu|reference"] = np.array([fixed.reference_cpu or 0.0])
    diag = grader.diagnoser()
    arrays["diag|stack"] = diag.stack
    arrays["diag|cover"] = diag.cover
    pictures = grader._picture_maker()
    for name in reference_files(grader.exercise):
        for pose, (img, _) in pictures._reference(name).items():
            arrays[f"pic|{name}|{pose}"] = img.astype(HALF)
    if grader.exercise == "shadow-mapping":  # why shadow edges look jagged, as a picture
        from grader import explore

        png = explore.cached_picture()
        if png is not None:
            arrays["explore|shadow-edges"] = np.frombuffer(png, dtype=np.uint8)
    meta = {
        "mistakes": [
            {
                "id": m.id,
                "title": m.title,
                "hint": m.hint,
                "checks": list(m.checks),
                "hint_hlsl": m.hint_hlsl,
                "title_hlsl": m.title_hlsl,
                "language": m.language,
                "requires": m.requires,
            }
            for m in grader.mistakes
        ],
        # every pair that combines (one that does not build has no renders in the stack, and
        # the diagnoser skips it, as live): which two mistakes can be made at once
        "pairs": [[p.first.id, p.second.id] for p in diag.pairs],
        "diagnosis_names": list(diag.names),
    }
    return arrays, meta


def pack(arrays: dict[str, np.ndarray]) -> bytes:
    """Arrays as one blob for xz: a JSON header, then each array with its bytes shuffled
    (all first bytes of the elements, then all second bytes, ...), which compresses renders
    by a further 12 % and lets a quicker preset reach the same size."""
    header = json.dumps([[k, a.dtype.name, list(a.shape)] for k, a in arrays.items()]).encode()
    parts = [len(header).to_bytes(8, "little"), header]
    for a in arrays.values():
        flat = np.ascontiguousarray(a).reshape(-1).view(np.uint8)
        parts.append(flat.reshape(-1, a.dtype.itemsize).T.tobytes())
    return b"".join(parts)


def unpack(blob: bytes) -> dict[str, np.ndarray]:
    """``pack``'s arrays back; ValueError for anything that is not such a blob."""
    n = int.from_bytes(blob[:8], "little")
    header = json.loads(blob[8 : 8 + n])
    out: dict[str, np.ndarray] = {}
    at = 8 + n
    for name, dtype, shape in header:
        if dtype not in arraystore.DTYPES:
            raise ValueError(f"{name}: dtype {dtype} is not stored")
        dt = np.dtype(dtype)
        count = int(np.prod(shape, dtype=np.int64))
        size = count * dt.itemsize
        if at + size > len(blob):
            raise ValueError(f"{name}: the blob ends early")
        planes = np.frombuffer(blob, np.uint8, size, at).reshape(dt.itemsize, count)
        out[str(name)] = np.ascontiguousarray(planes.T).view(dt).reshape(shape)
        at += size
    return out


def _set_arrays(name: str, rs: RenderSet, dtype: Any) -> dict[str, np.ndarray]:
    return {f"set|{name}|{v}|{p}": np.asarray(a).astype(dtype) for (v, p), a in rs.items()}


def write(
    out: Path,
    graders: list[Any],
    *,
    preset: int = 3,
    progress: Callable[[str], None] | None = None,
) -> Manifest:
    """Write every grader's evidence and the manifest into ``out`` (a kit's data/evidence)."""
    from grader.settings import DIAGNOSIS_SIZE, PICTURE_SIZE

    out.mkdir(parents=True, exist_ok=True)
    entries: dict[str, dict[str, str]] = {}
    for g in graders:
        if progress:
            progress(f"{g.exercise}: rendering the references, readings and known mistakes")
        arrays, meta = collect(g)
        if progress:
            mb = sum(a.nbytes for a in arrays.values()) / 1e6
            progress(f"{g.exercise}: compressing {mb:.0f} MB of renders")
        packed = lzma.compress(pack(arrays), preset=preset)
        target = out / f"{g.exercise}.sga.xz"
        target.write_bytes(packed)
        (out / f"{g.exercise}.json").write_text(json.dumps(meta, indent=1), encoding="utf-8")
        entries[g.exercise] = {
            "file": target.name,
            "sha256": hashlib.sha256(packed).hexdigest(),
            "data": digest.data_digest(g.exercise),
            "rubric": g.rubric.digest,
        }
    first = graders[0]
    manifest = Manifest(
        grader_version=__version__,
        source_digest=digest.source_digest(),
        renderer=dict(first.info),
        size=first.size,
        diagnosis_size=DIAGNOSIS_SIZE,
        picture_size=PICTURE_SIZE,
        made=datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        exercises=entries,
    )
    (out / MANIFEST).write_text(json.dumps(manifest.to_json(), indent=1), encoding="utf-8")
    return manifest
