"""Render a fragment shader over a scene's poses into float images.

One ``Renderer`` owns the GL resources of one scene at one size; programs are compiled against
the scene's fixed vertex shader. Depth maps of the shadow scene depend only on the pose, so they
are rendered once per pose and shared by every shader graded in the same process.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from grader import geometry, gl
from grader.errors import ConfigError
from grader.scene import (
    FLAT_MAPS,
    ObjectSpec,
    Pose,
    Scene,
    TextureSpec,
    UniformValue,
    pose_uniforms,
)
from grader.shaders import assemble

TEXTURE_UNITS = {"diffuseMap": 0, "normalMap": 1, "shadowMap": 1}
#: ``uniform samplerCube name;`` in a shader's source (an array of samplers is left alone)
SAMPLER_DECL = re.compile(r"\buniform\s+(?:(?:lowp|mediump|highp)\s+)?(sampler\w+)\s+(\w+)\s*;")
#: Where the shader's own samplers read their black textures: units after the scene's.
FOREIGN_UNIT = 4
ATTRIBUTES = {
    "in_position": "position",
    "in_normal": "normal",
    "in_tangent": "tangent",
    "in_bitangent": "bitangent",
    "in_uv": "uv",
}


class ShaderBuildError(Exception):
    """The student's shader does not compile, link or fit the interface: a result for the report."""

    def __init__(self, log: str, *, stage: str = "compile") -> None:
        super().__init__(log)
        self.log = log
        self.stage = stage


@dataclass
class Program:
    """A linked GL program plus what the renderer needs to know about it."""

    glprog: Any
    members: frozenset[str]  # uniform and attribute names the linker kept
    #: samplers of the shader's own (not the scene's textures), with their GLSL types: each
    #: reads a black texture of its type on a unit of its own (left at unit 0, a samplerCube
    #: beside diffuseMap's 2D texture made every draw fail, and a sampler2D read diffuseMap)
    foreign_samplers: tuple[tuple[str, str], ...] = ()

    def release(self) -> None:
        self.glprog.release()


def load_texture_image(spec: TextureSpec) -> np.ndarray:
    """Texture pixels as uint8 (H, W, 3), row 0 at v = 0 (PNG files keep v = 1 at the top)."""
    if spec.file is not None:
        from PIL import Image

        with Image.open(spec.file) as im:
            return np.ascontiguousarray(np.asarray(im.convert("RGB"))[::-1])
    assert spec.checker is not None
    n = 16 * spec.cells
    yy, xx = np.mgrid[0:n, 0:n] // 16
    a, b = (np.array(c) * 255.0 + 0.5 for c in spec.checker)
    img = np.where(((xx + yy) % 2 == 0)[..., None], a, b)
    return img.astype(np.uint8)


def mip_chain(img: np.ndarray, *, normals: bool = False) -> list[np.ndarray]:
    """A texture's mip levels down to 1x1, each a 2x2 box filter of the one above, rounded to
    the nearest step (Mesa's generated levels came out about half a step brighter per level).

    ``normals``: each level's averaged normals are renormalised. A plain box-filtered level
    holds averages of unit normals, shorter than 1 where the relief bends; at the grading size
    the cube is seen at level 3 to 4, so a decoded normal that the student does not normalise
    (the handout asks only to scale [0,1] to [-1,1]) came out about 3 % short and shaded
    visibly darker than a normalised one. Renormalised levels give unit normals at every level,
    as the texture itself does.
    """
    levels = [img]
    v = img.astype(np.float32) / 255.0
    if normals:
        v = v * 2.0 - 1.0
    while max(v.shape[:2]) > 1:
        h, w = max(v.shape[0] // 2, 1), max(v.shape[1] // 2, 1)
        sy, sx = (2 if v.shape[0] > 1 else 1), (2 if v.shape[1] > 1 else 1)
        v = v[: sy * h, : sx * w].reshape(h, sy, w, sx, 3).mean(axis=(1, 3))
        if normals:
            v /= np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-6)
        out = (v + 1.0) * 0.5 if normals else v
        levels.append(np.clip(np.rint(out * 255.0), 0, 255).astype(np.uint8))
    return levels


#: Bump when mip_chain's output changes: it names the cached chains.
MIP_FORMAT = 1


def texture_levels(spec: TextureSpec, *, normals: bool) -> list[np.ndarray]:
    """A texture's mip chain, from the disk cache for texture files (decoding the PNG and
    filtering it took 0.1 s of every cold check)."""
    if spec.file is None:
        return mip_chain(load_texture_image(spec), normals=normals)
    import hashlib

    from grader import arraystore, paths

    data = spec.file.read_bytes()
    key = hashlib.sha256(data + f"{normals}{MIP_FORMAT}".encode()).hexdigest()[:20]
    cache = paths.cache_dir() / f"texture-{spec.file.stem}-{key}.sga"
    stored = arraystore.load(cache)
    if stored is not None and len(stored) > 0:
        return [stored[str(i)] for i in range(len(stored))]
    levels = mip_chain(load_texture_image(spec), normals=normals)
    arraystore.save(cache, {str(i): a for i, a in enumerate(levels)})
    return levels


#: How far below one texel per pixel the nearest canonical view may go (in mip levels): the
#: nearest texels then span at most 2**0.5 pixels.
MAGNIFY_AT_MOST = 0.5


def base_level(levels: list[np.ndarray], lod: float) -> int:
    """The mip level to upload as level 0: the one the nearest canonical view reads.

    At the grading size a 512-texel map covers a face a few dozen pixels wide (mip level 3),
    so lookups that are all correct gave different images: texture() read level 3,
    textureLod(..., 0) and texelFetch level 0 (aliasing noise), and a decoded normal that is
    not re-normalised came out short where trilinear filtering blended the levels. Uploading
    the chain from the level seen (about one texel per pixel) makes every lookup read the same
    texels; oblique faces still get the smaller levels below it.
    """
    width = levels[0].shape[1]
    if not np.isfinite(lod):
        return 0
    level = int(np.floor(lod + np.log2(width) + MAGNIFY_AT_MOST))
    return max(0, min(level, len(levels) - 1))


def build_mesh(params: dict[str, Any]) -> geometry.Mesh:
    kind = params["kind"]
    if kind == "cube":
        return geometry.cube(params["size"])
    if kind == "box":
        return geometry.box(params["lo"], params["hi"], texel=params["texel"])
    return geometry.extrude(
        geometry.logo_bitmap(params["text"]),
        cell=params["cell"],
        depth=params["depth"],
        origin=params["origin"],
    )


class DepthMaps:
    """The shadow scene's depth maps on disk, for every renderer of one Grader (the key names
    the scene, the renderer and our depth pass): each 1024-texel map took 11 ms to render and
    read back, 0.14 s of a cold shadow-mapping check."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._stored: dict[str, np.ndarray] | None = None
        self._new: dict[str, np.ndarray] = {}

    def get(self, name: str) -> np.ndarray | None:
        if self._stored is None:
            from grader import arraystore

            self._stored = dict(arraystore.load(self.path) or {})
        found = self._new.get(name, self._stored.get(name))
        return None if found is None or found.dtype != np.float32 else found

    def put(self, name: str, data: np.ndarray) -> None:
        self._new[name] = data

    def save(self) -> None:
        """Write the maps rendered since the last save (with those already kept)."""
        if not self._new:
            return
        from grader import arraystore

        self._stored = {**(self._stored or {}), **self._new}
        self._new = {}
        arraystore.save(self.path, self._stored)


#: _nearest_lod's values: (object's mesh and rotation, size, camera, canonical poses) -> level
_NEAREST_LOD: dict[tuple[Any, ...], float] = {}


class Renderer:
    """The scene's geometry and textures on the GPU, and the passes to draw them."""

    def __init__(self, ctx: Any, scene: Scene, *, size: int) -> None:
        self.ctx = ctx
        self.scene = scene
        self.size = size
        self.res = gl.Resources()
        self.target = self.res.add(gl.FloatTarget(ctx, (size, size)))
        self.objects: list[dict[str, Any]] = []
        self._depth_maps: dict[tuple[str, bool], Any] = {}
        #: the depth maps kept on disk (set by the Grader, shared by its renderers)
        self.depth_store: DepthMaps | None = None
        self._analysis: Program | None = None
        self._flat_maps: dict[str, Any] = {}
        self._view_proj: dict[str, np.ndarray] = {}
        self._light_views: dict[tuple[Any, ...], tuple[np.ndarray, np.ndarray]] = {}
        self._samplers: dict[tuple[str, str], Any] = {}
        self._blanks: dict[str, Any] = {}
        #: the width each texture is uploaded at (see base_level)
        self.texture_sizes: dict[str, int] = {}
        self._image_textures: list[Any] = []
        #: texture names read without mip filtering, also under an HLSL sampler_state
        self._unfiltered = {"shadowMap"}
        needed = {ATTRIBUTES[a] for a in ATTRIBUTES if a in scene.vertex_shader}
        for obj in scene.objects:
            mesh = build_mesh(obj.mesh)
            buffers = {
                k: self.res.add(ctx.buffer(v.astype("f4").tobytes()))
                for k, v in mesh.items()
                if k in needed
            }
            textures = {}
            model = geometry.rotation(obj.rotation)
            # image textures start at the level seen (base_level); the procedural checkers
            # are squares of 16 texels whose levels all look alike until a square is subpixel
            files = any(spec.file is not None for spec in obj.textures.values())
            lod = self._nearest_lod(mesh, model, obj) if files else float("inf")
            for name, spec in obj.textures.items():
                levels = texture_levels(spec, normals=name == "normalMap")
                base = base_level(levels, lod) if spec.file is not None else 0
                self.texture_sizes[f"{obj.name}.{name}"] = levels[base].shape[1]
                tex = self.res.add(gl.mipmapped_texture(ctx, levels[base:]))
                # image textures: bilinear on the level seen, so that texture(),
                # textureLod(.., 0) and textureGrad read the same texels (base_level)
                tex.filter = (
                    (ctx.LINEAR, ctx.LINEAR)
                    if spec.file is not None
                    else (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
                )
                if spec.file is not None:
                    self._image_textures.append(tex)
                    self._unfiltered.add(name)
                tex.repeat_x = tex.repeat_y = True
                textures[name] = tex
            self.objects.append(
                {
                    "name": obj.name,
                    "buffers": buffers,
                    "textures": textures,
                    "model": model,
                    "count": len(mesh["position"]),
                    "vaos": {},
                }
            )
        if "shadow_depth" in scene.passes:
            self._depth_prog = self.res.add(
                self.own_program(scene.folder / "depth.frag", vertex=scene.folder / "depth.vert")
            )
            assert scene.light is not None
            n = scene.light.shadow_map_size
            self._depth_target = self.res.add(gl.FloatTarget(ctx, (n, n), components=1))

    def _nearest_lod(self, mesh: geometry.Mesh, model: np.ndarray, obj: ObjectSpec) -> float:
        """The smallest mip level (of a one-texel-per-uv texture) any canonical pose shows;
        once per process for the renderers of one scene (the Grader's and the diagnoser's)."""
        cam = self.scene.camera
        poses = tuple((p.eye, p.target) for p in self.scene.select("canonical"))
        key = (repr(obj.mesh), repr(obj.rotation), self.size, cam.fov, cam.near, cam.far, poses)
        if key not in _NEAREST_LOD:
            proj = geometry.perspective(cam.fov, 1.0, cam.near, cam.far)
            _NEAREST_LOD[key] = min(
                geometry.min_texture_lod(
                    mesh, model, proj @ geometry.look_at(eye, target), eye, self.size
                )
                for eye, target in poses
            )
        return _NEAREST_LOD[key]

    # -- programs ---------------------------------------------------------------------------

    def program(self, fragment: str, *, vertex: str | None = None) -> Program:
        """Compile and link a fragment shader with the scene's vertex shader."""
        src = assemble(fragment).source
        try:
            prog = self.ctx.program(
                vertex_shader=vertex or self.scene.vertex_shader, fragment_shader=src
            )
        except Exception as exc:  # moderngl.Error carries the driver's log
            raise ShaderBuildError(str(exc)) from None
        members = frozenset(name for name in prog)
        foreign = tuple(
            (name, kind)
            for kind, name in SAMPLER_DECL.findall(src)
            if name in members and name not in TEXTURE_UNITS
        )
        return Program(prog, members, foreign)

    def analysis_program(self) -> Program:
        """The grader's G-buffer shader of this scene (see scenes/<exercise>/analysis.frag)."""
        if self._analysis is None:
            self._analysis = self.res.add(self.own_program(self.scene.folder / "analysis.frag"))
        return self._analysis

    def own_program(
        self, fragment: Path, *, vertex: Path | None = None, text: str | None = None
    ) -> Program:
        """A program from the grader's own files (``text``: the fragment file as changed by
        us): failing to build it is our error (exit 2)."""
        try:
            return self.program(
                fragment.read_text(encoding="utf-8") if text is None else text,
                vertex=vertex.read_text(encoding="utf-8") if vertex else None,
            )
        except ShaderBuildError as exc:
            first = exc.log.strip().splitlines()[-1] if exc.log.strip() else "?"
            raise ConfigError(
                f"{fragment}: the grader's own shader does not build: {first}"
            ) from None

    # -- passes -----------------------------------------------------------------------------

    def _vao(self, obj: dict[str, Any], prog: Program) -> Any:
        key = id(prog.glprog)
        vao = obj["vaos"].get(key)
        if vao is None:
            content = [
                (buf, "3f" if name != "uv" else "2f", attr)
                for attr, name in ATTRIBUTES.items()
                if attr in prog.members and (buf := obj["buffers"].get(name)) is not None
            ]
            vao = self.ctx.vertex_array(prog.glprog, content)
            obj["vaos"][key] = vao
        return vao

    def _set(self, prog: Program, name: str, value: UniformValue | np.ndarray) -> None:
        if name not in prog.members:
            return  # SPEC §2: a shader that does not declare a uniform is fine
        member = prog.glprog[name]
        try:
            if isinstance(value, np.ndarray):
                member.write(value.T.astype("f4").tobytes())
            else:
                member.value = value
        except Exception:
            if isinstance(value, np.ndarray):
                kind = f"mat{value.shape[0]}"
            elif isinstance(value, tuple):
                kind = f"vec{len(value)}"
            else:
                kind = "sampler2D" if name in TEXTURE_UNITS else "float"
            raise ShaderBuildError(
                f"uniform '{name}' is declared with another type than the grader's {kind}: "
                f"declare it as the template does, 'uniform {kind} {name};'",
                stage="interface",
            ) from None

    def _light_matrices(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """V_L and P_L of a pose, made once (every render of the shadow scene uploads them:
        making them anew took 0.4 ms a render, 30 ms a submission)."""
        key = (pose.light, pose.light_target)
        found = self._light_views.get(key)
        if found is None:
            light = self.scene.light
            assert light is not None and pose.light_target is not None
            fov = min(2.0 * light.cone_outer * light.frustum_margin, 170.0)
            found = self._light_views[key] = geometry.light_matrices(
                pose.light, pose.light_target, fov, light.near, light.x_max_depth
            )
        return found

    def depth_map(self, pose: Pose, *, d3d: bool = False) -> Any:
        """The shadow map of a pose (R32F, NEAREST, clamp): viewPosLight.z / xMaxDepth."""
        key = (pose.name, d3d)
        tex = self._depth_maps.get(key)
        if tex is not None:
            return tex
        assert self.scene.light is not None
        n = self._depth_target.size[0]
        name = f"{pose.name}|{int(d3d)}"
        data = self.depth_store.get(name) if self.depth_store is not None else None
        if data is None or data.shape != (n, n):
            data = self._render_depth_map(pose, d3d=d3d)
            if self.depth_store is not None:
                self.depth_store.put(name, data)
        tex = self.res.add(self.ctx.texture((n, n), 1, np.ascontiguousarray(data), dtype="f4"))
        tex.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
        tex.repeat_x = tex.repeat_y = False
        self._depth_maps[key] = tex
        return tex

    def _render_depth_map(self, pose: Pose, *, d3d: bool) -> np.ndarray:
        assert self.scene.light is not None
        view, proj = self._light_matrices(pose)
        t = self._depth_target
        t.use(clear=(1.0, 1.0, 1.0, 1.0))
        ctx = self.ctx
        ctx.enable(ctx.DEPTH_TEST | ctx.CULL_FACE)
        ctx.cull_face = "front"  # as the lab: the far sides of solids are stored
        ctx.front_face = "cw" if d3d else "ccw"  # flipping y flips the winding
        prog = self._depth_prog
        self._set(prog, "lightView", view)
        self._set(prog, "lightProj", proj)
        self._set(prog, "xMaxDepth", self.scene.light.x_max_depth)
        self._set(prog, "flipY", -1.0 if d3d else 1.0)
        for obj in self.objects:
            self._set(prog, "model", obj["model"])
            self._vao(obj, prog).render()
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        n = t.size[0]
        return np.frombuffer(t.color.read(), dtype=np.float32).reshape(n, n)

    def _flat_map(self, kind: str) -> Any:
        if kind not in self._flat_maps:
            # every channel: a test that reads .y or .a of the map sees the value too
            data = np.full(4, FLAT_MAPS[kind], "f4").tobytes()
            tex = self.res.add(self.ctx.texture((1, 1), 4, data, dtype="f4"))
            tex.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
            self._flat_maps[kind] = tex
        return self._flat_maps[kind]

    def render(
        self,
        prog: Program,
        pose: Pose,
        *,
        overrides: dict[str, UniformValue] | None = None,
        d3d: bool = False,
        shadow_map: str = "scene",
        samplers: dict[str, Any] | None = None,
        texture_filter: str = "",
    ) -> np.ndarray:
        """One float image (H, W, 4), top row first, of ``prog`` at ``pose``.

        ``shadow_map``: "scene" binds the pose's depth map; "empty", "occluded", "far" and
        "probe" a flat map (scene.FLAT_MAPS): a correct test shadows nothing / everything /
        nothing / what lies behind the probe's depth.
        ``samplers`` maps texture names to an HLSL submission's sampler states (filter, address).
        ``texture_filter="nearest"`` reads the image textures unfiltered, as texelFetch does.
        """
        scene, ctx = self.scene, self.ctx
        uniforms = pose_uniforms(scene, pose)
        uniforms.update(overrides or {})
        shadow_tex = None
        if "shadow_depth" in scene.passes:
            shadow_tex = (
                self.depth_map(pose, d3d=d3d)
                if shadow_map == "scene"
                else self._flat_map(shadow_map)
            )
        view_proj = self._view_proj.get(pose.name)
        if view_proj is None:
            view = geometry.look_at(pose.eye, pose.target)
            proj = geometry.perspective(scene.camera.fov, 1.0, scene.camera.near, scene.camera.far)
            view_proj = self._view_proj[pose.name] = proj @ view
        self.target.use()
        ctx.enable(ctx.DEPTH_TEST | ctx.CULL_FACE)
        ctx.cull_face = "back"
        self._set(prog, "viewProj", view_proj)
        for name, value in uniforms.items():
            self._set(prog, name, value)
        if shadow_tex is not None:
            lview, lproj = self._light_matrices(pose)
            self._set(prog, "lightView", lview)
            self._set(prog, "lightProj", lproj)
            shadow_tex.use(location=TEXTURE_UNITS["shadowMap"])
        for name, unit in TEXTURE_UNITS.items():
            self._set(prog, name, unit)
        for k, (name, kind) in enumerate(prog.foreign_samplers):
            self._set(prog, name, FOREIGN_UNIT + k)
            self._blank_texture(kind).use(location=FOREIGN_UNIT + k)
        bound = [
            self._sampler(state, mipmaps=name not in self._unfiltered).use(
                location=TEXTURE_UNITS[name]
            )
            or TEXTURE_UNITS[name]
            for name, state in (samplers or {}).items()
            if name in TEXTURE_UNITS
        ]
        if texture_filter == "nearest":
            for tex in self._image_textures:
                tex.filter = (ctx.NEAREST, ctx.NEAREST)
        try:
            for obj in self.objects:
                self._set(prog, "model", obj["model"])
                for name, tex in obj["textures"].items():
                    tex.use(location=TEXTURE_UNITS[name])
                self._vao(obj, prog).render()
        finally:
            for unit in bound:
                self._sampler_clear(unit)
            if texture_filter == "nearest":
                for tex in self._image_textures:
                    tex.filter = (ctx.LINEAR, ctx.LINEAR)
        return self.target.read()

    def _sampler(self, state: Any, *, mipmaps: bool = True) -> Any:
        """A GL sampler object for an HLSL sampler_state (filter and address mode), cached.

        A texture without mip levels (the shadow map) gets the min/mag part only: with a mipmap
        filter GL would treat it as incomplete and read 0, where Direct3D samples level 0. So
        do the image textures, read at the level seen (base_level), as a GLSL texture() is.
        """
        filt_name = state.filter if mipmaps or state.filter != "mipmap" else "linear"
        key = (filt_name, state.address)
        sampler = self._samplers.get(key)
        if sampler is None:
            ctx = self.ctx
            filt = {
                "nearest": (ctx.NEAREST, ctx.NEAREST),
                "linear": (ctx.LINEAR, ctx.LINEAR),
                "mipmap": (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR),
            }[filt_name]
            wrap = state.address in ("wrap", "mirror")  # no mirrored repeat in moderngl: wrap
            border = (0.0, 0.0, 0.0, 0.0) if state.address == "border" else None
            sampler = self.res.add(
                ctx.sampler(repeat_x=wrap, repeat_y=wrap, filter=filt, border_color=border)
            )
            self._samplers[key] = sampler
        return sampler

    def _blank_texture(self, kind: str) -> Any:
        """A black 1-texel texture of a sampler type (2D for the types we do not make)."""
        if kind not in self._blanks:
            ctx, black = self.ctx, bytes(16)
            if kind == "samplerCube":
                tex = ctx.texture_cube((1, 1), 4, black * 6, dtype="f4")
            elif kind == "sampler3D":
                tex = ctx.texture3d((1, 1, 1), 4, black, dtype="f4")
            elif kind == "sampler2DArray":
                tex = ctx.texture_array((1, 1, 1), 4, black, dtype="f4")
            else:
                tex = ctx.texture((1, 1), 4, black, dtype="f4")
            self._blanks[kind] = self.res.add(tex)
        return self._blanks[kind]

    def _sampler_clear(self, unit: int) -> None:
        for sampler in self._samplers.values():
            sampler.clear(location=unit)
            return

    def release_program(self, prog: Program) -> None:
        """Release a program and the vertex arrays made for it."""
        for obj in self.objects:
            vao = obj["vaos"].pop(id(prog.glprog), None)
            if vao is not None:
                vao.release()
        prog.release()

    def release(self) -> None:
        for obj in self.objects:
            for vao in obj["vaos"].values():
                vao.release()
            obj["vaos"].clear()
        self._depth_maps.clear()
        self.res.release()
