"""Scenes as data: ``scenes/<exercise>/scene.yaml`` validated into frozen dataclasses."""

from __future__ import annotations

import dataclasses
import hashlib
import math
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from grader import paths
from grader.config import Node, as_vec, load_yaml
from grader.errors import ConfigError

Vec3 = tuple[float, float, float]
UniformValue = float | tuple[float, ...]
PASSES = ("shadow_depth", "main")
MESH_KINDS = ("cube", "box", "logo")


#: What a variant's flat shadow map stores in every channel (``shadow_map:``): "empty" the far
#: end (xMaxDepth: nothing is occluded), "occluded" the light's own position (everything is),
#: "far" beyond any depth in any units (a test comparing scene units or clip z lights every
#: point under it, where "empty" shadows them all), "probe" a depth in
#: the middle of the room's (0.17-0.38 of xMaxDepth in the cone): under it every lookup reads
#: the same value, so what a test shadows there depends on the depth it compares alone.
FLAT_MAPS = {"empty": 1.0, "occluded": 0.0, "probe": 0.27, "far": 1e6}


@dataclass(frozen=True)
class TextureSpec:
    """A texture file (PNG under the scene folder) or a small generated checker."""

    file: Path | None = None
    checker: tuple[Vec3, Vec3] | None = None
    cells: int = 1


@dataclass(frozen=True)
class ObjectSpec:
    name: str
    mesh: dict[str, Any]
    rotation: Vec3
    textures: dict[str, TextureSpec]


@dataclass(frozen=True)
class SpotLight:
    cone_outer: float
    cone_inner: float
    x_max_depth: float
    near: float
    frustum_margin: float
    shadow_map_size: int


@dataclass(frozen=True)
class Camera:
    fov: float
    near: float
    far: float
    target: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Pose:
    """One camera and light placement, with uniform overrides (e.g. another shininess)."""

    name: str
    kind: str  # "canonical" or "stress"
    eye: Vec3
    target: Vec3
    light: Vec3
    light_target: Vec3 | None = None
    uniforms: dict[str, UniformValue] = field(default_factory=dict)
    why: str = ""
    #: a TA's private pose (--extra-poses): graded like the others, never shown to the student
    private: bool = False


@dataclass(frozen=True)
class Reading:
    """A correct reading of the handout that renders differently from the references: every
    reference is rendered again with its change (see references.reading_source)."""

    name: str
    title: str  # how a message names it: "the decoded normal not re-normalised"
    note: str  # told the student whose code a check accepted under this reading
    edit: bool  # swap the reference files' lines marked ``// reading <name>: <code>``
    filter: str  # "nearest": image textures read without filtering (texelFetch); else ""


@dataclass(frozen=True)
class Scene:
    exercise: str
    title: str
    folder: Path
    passes: tuple[str, ...]
    vertex_shader: str
    outputs: tuple[str, ...]
    objects: tuple[ObjectSpec, ...]
    uniforms: dict[str, UniformValue]
    camera: Camera
    light: SpotLight | None
    poses: tuple[Pose, ...]
    variants: dict[str, dict[str, UniformValue]]
    stress_variants: tuple[str, ...]
    shadow_maps: dict[str, str]  # variant -> its flat map (a FLAT_MAPS kind; else "scene")
    digest: str
    readings: tuple[Reading, ...] = ()

    def select(self, which: str) -> tuple[Pose, ...]:
        """Poses by set name: canonical, stress or all."""
        if which == "all":
            return self.poses
        return tuple(p for p in self.poses if p.kind == which)

    def pose(self, name: str) -> Pose:
        for p in self.poses:
            if p.name == name:
                return p
        raise KeyError(name)


def _uniforms(node: Node) -> dict[str, UniformValue]:
    out: dict[str, UniformValue] = {}
    for key in list(node.data):
        value = node.raw(key)
        if isinstance(value, list):
            out[key] = as_vec(value, len(value), node.file, node.where(key))
        else:
            out[key] = node.num(key)
    return out


def _texture(value: Any, node: Node, key: str, folder: Path) -> TextureSpec:
    if isinstance(value, str):
        path = (folder / value).resolve()
        if not path.is_file():
            raise node.error(key, f"texture file {value} not found in {folder}")
        return TextureSpec(file=path)
    sub = Node(value, node.file, node.where(key))
    colors = sub.raw("checker")
    if not isinstance(colors, list) or len(colors) != 2:
        raise sub.error("checker", "expected two colours")
    pair = tuple(as_vec(c, 3, sub.file, sub.where("checker")) for c in colors)
    spec = TextureSpec(checker=(pair[0], pair[1]), cells=sub.whole("cells", 1, lo=1, hi=64))  # type: ignore[arg-type]
    sub.done()
    return spec


def _object(node: Node, folder: Path) -> ObjectSpec:
    mesh = node.node("mesh")
    kind = mesh.choice("kind", MESH_KINDS)
    params: dict[str, Any] = {"kind": kind}
    if kind == "cube":
        params["size"] = mesh.num("size", 2.0, lo=0.01)
    elif kind == "box":
        params["lo"], params["hi"] = mesh.vec("lo"), mesh.vec("hi")
        params["texel"] = mesh.num("texel", 1.0, lo=1e-3)
        if any(a >= b for a, b in zip(params["lo"], params["hi"], strict=True)):
            raise mesh.error("hi", "must exceed lo on every axis")
    else:
        params["text"] = mesh.text("text")
        params["cell"] = mesh.num("cell", lo=1e-3)
        params["depth"] = mesh.num("depth", lo=1e-3)
        params["origin"] = mesh.vec("origin")
    mesh.done()
    tex = node.node("textures")
    textures = {k: _texture(tex.raw(k), tex, k, folder) for k in list(tex.data)}
    spec = ObjectSpec(
        name=node.text("name"),
        mesh=params,
        rotation=node.vec("rotation", 3, (0.0, 0.0, 0.0)),
        textures=textures,
    )
    node.done()
    return spec


def _poses(node: Node, exercise: str) -> tuple[Pose, ...]:
    spot = exercise == "shadow-mapping"

    def placed(value: Any, where: str, keys: tuple[str, str]) -> tuple[Vec3, Vec3] | None:
        """The shadow scene's {eye|pos, target} mapping; None in the cube scene (a point)."""
        if not spot:
            return None
        sub = Node(value, node.file, where)
        pair = sub.vec(keys[0]), sub.vec(keys[1])
        sub.done()
        return pair

    def camera(value: Any, where: str, default_target: Vec3) -> tuple[Vec3, Vec3]:
        pair = placed(value, where, ("eye", "target"))
        return pair or (as_vec(value, 3, node.file, where), default_target)  # type: ignore[return-value]

    def light(value: Any, where: str) -> tuple[Vec3, Vec3 | None]:
        pair = placed(value, where, ("pos", "target"))
        return pair or (as_vec(value, 3, node.file, where), None)  # type: ignore[return-value]

    target0: Vec3 = (0.0, 0.0, 0.0)
    cams = node.node("cameras")
    lights = node.node("lights")
    out: list[Pose] = []
    pairs: list[tuple[str, str]] = [(c, ln) for ln in lights.data for c in cams.data]
    if node.has("canonical"):  # an explicit list of [camera, light] pairs, else every pair
        pairs = []
        for i, pair in enumerate(node.raw("canonical")):
            where = f"{node.where('canonical')}[{i}]"
            if not (
                isinstance(pair, list)
                and len(pair) == 2
                and pair[0] in cams.data
                and pair[1] in lights.data
            ):
                raise ConfigError(
                    f"{node.file}: {where}: expected [camera, light] names "
                    f"from poses.cameras and poses.lights, got {pair!r}"
                )
            pairs.append((pair[0], pair[1]))
    for cname, lname in pairs:
        lpos, ltarget = light(lights.raw(lname), lights.where(lname))
        eye, target = camera(cams.raw(cname), cams.where(cname), target0)
        out.append(Pose(f"{cname}_{lname}", "canonical", eye, target, lpos, ltarget))
    for sub in node.nodes("stress", []):
        eye, target = camera(sub.raw("camera"), sub.where("camera"), target0)
        lpos, ltarget = light(sub.raw("light"), sub.where("light"))
        uniforms = _uniforms(sub.node("uniforms")) if sub.has("uniforms") else {}
        out.append(
            Pose(sub.text("name"), "stress", eye, target, lpos, ltarget, uniforms, sub.text("why"))
        )
        sub.done()
    node.done()
    names = [p.name for p in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ConfigError(f"{node.file}: poses: duplicate pose name {sorted(dup)[0]!r}")
    return tuple(out)


READING_FILTERS = ("", "nearest")


def _readings(node: Node) -> tuple[Reading, ...]:
    out = []
    for name in list(node.data):
        sub = node.node(name)
        reading = Reading(
            name=name,
            title=sub.text("title"),
            note=sub.text("note"),
            edit=sub.flag("edit", False),
            filter=sub.choice("filter", READING_FILTERS) if sub.has("filter") else "",
        )
        if "|" in reading.title or ", " in reading.title:
            raise sub.error("title", "no '|' or ', ' (they separate names in the caches)")
        if reading.edit == bool(reading.filter):
            raise sub.error("edit", "a reading either edits the references or sets a filter")
        sub.done()
        out.append(reading)
    node.done()
    return tuple(out)


def _digest(folder: Path) -> str:
    h = hashlib.sha256()
    for f in sorted(folder.rglob("*")):
        if f.is_file():
            h.update(f.relative_to(folder).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


#: The scenes of an exercise besides the graded one (``scene.yaml``): ``render --scene NAME``.
SCENE_FILES = {"normal-mapping": ("scene", "wall"), "shadow-mapping": ("scene",)}


@cache
def load_scene(exercise: str, *, root: Path | None = None, name: str = "scene") -> Scene:
    """Load and validate a scene; cached, since scenes are immutable data. ``name``: another
    scene of the exercise's folder (the advanced task's wall), for pictures only."""
    folder = (root or paths.SCENES) / exercise
    file = folder / f"{name}.yaml"
    doc = Node(load_yaml(file), file)
    if doc.text("exercise") != exercise:
        raise doc.error("exercise", f"expected {exercise!r} (the folder's name)")
    passes = tuple(doc.raw("passes"))
    for p in passes:
        if p not in PASSES:
            raise doc.error("passes", f"unknown pass {p!r} (known: {', '.join(PASSES)})")
    vs_name = doc.text("vertex_shader")
    try:
        vertex_shader = (folder / vs_name).read_text(encoding="utf-8")
    except OSError as exc:
        raise doc.error("vertex_shader", f"cannot read {vs_name}") from exc
    outputs = tuple(doc.raw("outputs"))
    objects = tuple(_object(n, folder) for n in doc.nodes("objects"))
    cam = doc.node("camera")
    camera = Camera(
        fov=cam.num("fov", lo=1, hi=170),
        near=cam.num("near", lo=1e-4),
        far=cam.num("far", lo=1e-3),
        target=cam.vec("target", 3, (0.0, 0.0, 0.0)),
    )
    cam.done()
    light = None
    if doc.has("light"):
        ln = doc.node("light")
        light = SpotLight(
            cone_outer=ln.num("cone_outer", lo=1, hi=80),
            cone_inner=ln.num("cone_inner", lo=0, hi=80),
            x_max_depth=ln.num("x_max_depth", lo=1e-3),
            near=ln.num("near", lo=1e-4),
            frustum_margin=ln.num("frustum_margin", 1.1, lo=1.0, hi=2.0),
            shadow_map_size=ln.whole("shadow_map_size", 1024, lo=16, hi=8192),
        )
        ln.done()
        if light.cone_inner >= light.cone_outer:
            raise ln.error("cone_inner", "must be smaller than cone_outer")
    if ("shadow_depth" in passes) != (light is not None):
        raise doc.error("passes", "a shadow_depth pass needs a light section, and only then")
    vnode = doc.node("variants")
    variants, flat = {}, {}
    for k in list(vnode.data):
        sub = vnode.node(k)
        if sub.has("shadow_map"):
            kind = sub.choice("shadow_map", (*FLAT_MAPS, "scene"))
            sub.data.pop("shadow_map")
            if kind != "scene":
                flat[k] = kind
        variants[k] = _uniforms(sub)
    if "full" not in variants or variants["full"]:
        raise vnode.error("full", "every scene needs a variant 'full' with no overrides")
    stress_variants = tuple(doc.raw("stress_variants", ["full"]))
    for v in stress_variants:
        if v not in variants:
            raise doc.error("stress_variants", f"{v!r} is not one of the variants")
    scene = Scene(
        exercise=exercise,
        title=doc.text("title"),
        folder=folder,
        passes=passes,
        vertex_shader=vertex_shader,
        outputs=outputs,
        objects=objects,
        uniforms=_uniforms(doc.node("uniforms")),
        camera=camera,
        light=light,
        poses=_poses(doc.node("poses"), exercise),
        variants=variants,
        stress_variants=stress_variants,
        shadow_maps=flat,
        digest=_digest(folder),
        readings=_readings(doc.node("readings")) if doc.has("readings") else (),
    )
    doc.done()
    return scene


#: How private poses are named: apart from the scene's own, whatever the TA called them.
PRIVATE_PREFIX = "extra-"


def with_extra_poses(scene: Scene, file: Path) -> Scene:
    """The scene with a TA's private poses added (``--extra-poses``): the same YAML as the
    scene's own ``poses:`` section, checked the same way. A shader tuned to the published
    poses meets poses it has never seen; the student is never shown them."""
    doc = Node(load_yaml(file), file)
    extra = _poses(doc.node("poses"), scene.exercise)
    doc.done()
    private = tuple(
        dataclasses.replace(p, name=f"{PRIVATE_PREFIX}{p.name}", private=True) for p in extra
    )
    if not private:
        raise ConfigError(f"{file}: poses: no pose in it")
    h = hashlib.sha256(file.read_bytes()).hexdigest()[:16]
    return dataclasses.replace(scene, poses=scene.poses + private, digest=f"{scene.digest}+{h}")


def pose_uniforms(scene: Scene, pose: Pose) -> dict[str, UniformValue]:
    """Every SPEC §2 uniform value of a pose: the scene's constants, the pose's placement."""
    u: dict[str, UniformValue] = dict(scene.uniforms)
    u["lightPos"] = pose.light
    if scene.light is not None and pose.light_target is not None:
        d = [t - p for t, p in zip(pose.light_target, pose.light, strict=True)]
        n = math.sqrt(sum(x * x for x in d))
        u["lightDir"] = tuple(x / n for x in d)
        u["spotCosOuter"] = math.cos(math.radians(scene.light.cone_outer))
        u["spotCosInner"] = math.cos(math.radians(scene.light.cone_inner))
        u["xMaxDepth"] = scene.light.x_max_depth
    else:
        u["eyePos"] = pose.eye
    u.update(pose.uniforms)
    return u
