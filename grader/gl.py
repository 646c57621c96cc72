"""The only module that talks to OpenGL: the context factory, float targets and read-back.

Everything above this module sees numpy arrays; nothing else imports moderngl.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from grader.errors import EnvironmentProblem
from grader.paths import cache_dir

#: Debian packages that provide headless EGL with Mesa's llvmpipe.
EGL_PACKAGES = "libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri"


_created = False


def context_created() -> bool:
    """Whether this process ever made a GL context (then forking it is unsafe)."""
    return _created


def create_context() -> Any:
    """Create the one headless GL 3.3+ context (EGL, no display), or say which package is missing.

    Mesa's shader cache goes to our own cache folder, so runs neither depend on nor pollute the
    user's global cache; set MESA_SHADER_CACHE_DISABLE=true to switch it off.
    """
    mesa_cache = cache_dir() / "mesa"
    mesa_cache.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("MESA_SHADER_CACHE_DIR", str(mesa_cache))
    os.environ.setdefault("EGL_PLATFORM", "surfaceless")
    try:
        import moderngl
    except ImportError as exc:  # pragma: no cover - a broken install
        raise EnvironmentProblem(f"moderngl is not installed ({exc}); run 'make setup'") from exc
    try:
        # the .so.1 names: the unversioned ones come only with the -dev packages
        egl: dict[str, Any] = {"backend": "egl", "libgl": "libGL.so.1", "libegl": "libEGL.so.1"}
        ctx = moderngl.create_context(standalone=True, **egl)
    except Exception as exc:
        raise EnvironmentProblem(
            f"cannot create a headless OpenGL context through EGL ({exc}); "
            f"install the Debian packages: apt-get install {EGL_PACKAGES}"
        ) from exc
    global _created
    _created = True
    if ctx.version_code < 330:
        version = ctx.info.get("GL_VERSION")
        ctx.release()
        raise EnvironmentProblem(f"OpenGL 3.3 is needed, the driver offers {version}")
    return ctx


_shared: Any = None


def shared_context() -> Any:
    """This process's one GL context, created on first use.

    One per process on purpose: with two, whichever was made current last receives every call,
    and renders of the other come out wrong without any error.
    """
    global _shared
    if _shared is None:
        _shared = create_context()
    return _shared


def renderer_info(ctx: Any) -> dict[str, str]:
    """What rendered the images: part of every report and of every cache key."""
    info = ctx.info
    return {
        "renderer": str(info.get("GL_RENDERER", "?")),
        "version": str(info.get("GL_VERSION", "?")),
        "vendor": str(info.get("GL_VENDOR", "?")),
    }


@dataclass
class Resources:
    """GL objects owned by one piece of work, released together and explicitly."""

    objects: list[Any] = field(default_factory=list)

    def add(self, obj: Any) -> Any:
        self.objects.append(obj)
        return obj

    def release(self) -> None:
        while self.objects:
            self.objects.pop().release()


class FloatTarget:
    """An RGBA32F colour target with a depth buffer, so NaN and Inf survive to the read-back."""

    def __init__(self, ctx: Any, size: tuple[int, int], *, components: int = 4) -> None:
        self.ctx = ctx
        self.size = size
        self.components = components
        self.color = ctx.texture(size, components, dtype="f4")
        self.depth = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)

    def use(self, clear: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)) -> None:
        self.fbo.use()
        self.ctx.viewport = (0, 0, *self.size)
        self.fbo.clear(*clear, depth=1.0)

    def read(self) -> np.ndarray:
        """The image as float32 (H, W, C), top row first, as pictures are stored."""
        w, h = self.size
        data = self.fbo.read(components=self.components, dtype="f4")
        img = np.frombuffer(data, dtype=np.float32).reshape(h, w, self.components)
        return np.ascontiguousarray(img[::-1])

    def release(self) -> None:
        # Unbind first: moderngl re-binds the current framebuffer after creating the next one,
        # and a deleted binding raises GL_INVALID_OPERATION there.
        self.ctx.detect_framebuffer(0).use()
        self.fbo.release()
        self.depth.release()
        self.color.release()


_GL_TEXTURE_2D, _GL_RGB8, _GL_RGB, _GL_UNSIGNED_BYTE = 0x0DE1, 0x8051, 0x1907, 0x1401
_GL_UNPACK_ALIGNMENT = 0x0CF5
_libgl: Any = None


def _gl_function(name: str) -> Any:
    """A GL 1.0 entry point of the library the context was made with (exported by libGL)."""
    global _libgl
    if _libgl is None:
        import ctypes

        _libgl = ctypes.CDLL("libGL.so.1")
    return getattr(_libgl, name)


def mipmapped_texture(ctx: Any, levels: list[np.ndarray]) -> Any:
    """An RGB8 texture with the given mip chain (uint8 (H, W, 3) arrays, halving to 1x1).

    The chain is computed on our side (see render.texture_levels) and uploaded level by level.
    moderngl can only fill levels that ``build_mipmaps`` allocated, and on llvmpipe the first
    ``build_mipmaps`` of a process compiles Mesa's blit shaders: 0.12 s of every cold
    ``check``. glTexImage2D allocates and fills a level in one call, so it is used directly.
    """
    import ctypes

    base = levels[0]
    tex = ctx.texture((base.shape[1], base.shape[0]), 3, np.ascontiguousarray(base).tobytes())
    tex.use(0)
    pixel_store, image = _gl_function("glPixelStorei"), _gl_function("glTexImage2D")
    pixel_store(_GL_UNPACK_ALIGNMENT, 1)
    for level, img in enumerate(levels[1:], start=1):
        data = np.ascontiguousarray(img, dtype=np.uint8)
        image(
            _GL_TEXTURE_2D,
            level,
            _GL_RGB8,
            data.shape[1],
            data.shape[0],
            0,
            _GL_RGB,
            _GL_UNSIGNED_BYTE,
            data.ctypes.data_as(ctypes.c_void_p),
        )
    return tex
