"""Meshes of the two scenes and the camera/light matrices, in plain numpy.

A mesh is a dict of per-vertex attribute arrays (non-indexed triangles, counter-clockwise seen
from outside). World space is right-handed, y up (SPEC §2).
"""

from __future__ import annotations

import numpy as np

Mesh = dict[str, np.ndarray]

# (normal, tangent = +u, bitangent = +v) per face, with T x B = N as SPEC §2 promises.
CUBE_FACES: dict[str, tuple[tuple[int, int, int], ...]] = {
    "+x": ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    "-x": ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    "+y": ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
    "-y": ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    "+z": ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    "-z": ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
}
_CORNERS = np.array([(0, 0), (1, 0), (1, 1), (0, 0), (1, 1), (0, 1)], np.float32)


def _face(
    center: np.ndarray,
    frame: tuple[tuple[int, int, int], ...],
    extent: tuple[float, float],
    uv_scale: tuple[float, float],
    uv_offset: tuple[float, float] = (0.0, 0.0),
) -> Mesh:
    n, t, b = (np.array(v, np.float32) for v in frame)
    s = _CORNERS * 2.0 - 1.0
    pos = center + s[:, :1] * t * extent[0] + s[:, 1:] * b * extent[1]
    uv = _CORNERS * np.array(uv_scale, np.float32) + np.array(uv_offset, np.float32)
    k = len(_CORNERS)
    return {
        "position": pos.astype(np.float32),
        "normal": np.tile(n, (k, 1)),
        "tangent": np.tile(t, (k, 1)),
        "bitangent": np.tile(b, (k, 1)),
        "uv": uv.astype(np.float32),
    }


def merge(meshes: list[Mesh]) -> Mesh:
    return {key: np.concatenate([m[key] for m in meshes]) for key in meshes[0]}


def cube(size: float = 2.0) -> Mesh:
    """The normal-mapping cube: one texture tile per face, a different tangent frame per face."""
    h = size / 2.0
    faces = [
        _face(np.array(n, np.float32) * h, frame, (h, h), (1.0, 1.0))
        for frame in CUBE_FACES.values()
        for n in [frame[0]]
    ]
    return merge(faces)


def box(
    lo: tuple[float, float, float],
    hi: tuple[float, float, float],
    *,
    texel: float = 1.0,
    skip: tuple[str, ...] = (),
) -> Mesh:
    """An axis-aligned solid box; uv in world units / texel, so textures keep their scale."""
    lo_a, hi_a = np.array(lo, np.float32), np.array(hi, np.float32)
    c, e = (lo_a + hi_a) / 2.0, (hi_a - lo_a) / 2.0
    faces = []
    for name, frame in CUBE_FACES.items():
        if name in skip:
            continue
        n, t, b = (np.array(v, np.float32) for v in frame)
        ext = (float(np.abs(t) @ e), float(np.abs(b) @ e))
        center = c + n * float(np.abs(n) @ e)
        # uv from the world position of the face's corner keeps neighbouring faces' textures aligned
        corner = center - t * ext[0] - b * ext[1]
        offset = (float(t @ corner) / texel, float(b @ corner) / texel)
        faces.append(_face(center, frame, ext, (2 * ext[0] / texel, 2 * ext[1] / texel), offset))
    return merge(faces)


# 5 x 7 bitmap letters of the faculty's name; '#' is solid.
LETTERS = {
    "F": ["#####", "#....", "#....", "####.", "#....", "#....", "#...."],
    "E": ["#####", "#....", "#....", "####.", "#....", "#....", "#####"],
    "R": ["####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"],
}


def logo_bitmap(text: str = "FER") -> np.ndarray:
    """The logo as a boolean grid, row 0 at the top, one empty column between letters."""
    cols: list[np.ndarray] = []
    for i, ch in enumerate(text):
        if i:
            cols.append(np.zeros((7, 1), bool))
        cols.append(np.array([[c == "#" for c in row] for row in LETTERS[ch]]))
    return np.hstack(cols)


def extrude(
    bitmap: np.ndarray,
    *,
    cell: float,
    depth: float,
    origin: tuple[float, float, float],
    texel: float = 1.0,
) -> Mesh:
    """A closed solid from a bitmap: a cell's side face exists only where its neighbour is empty.

    All cells are the same size, so the surface is watertight without T-junctions: the shadow
    pass with front-face culling sees the back faces of a true solid.
    """
    rows, cols = bitmap.shape
    ox, oy, oz = origin
    faces: list[Mesh] = []
    for r in range(rows):
        for c in range(cols):
            if not bitmap[r, c]:
                continue
            x0, y0 = ox + c * cell, oy + (rows - 1 - r) * cell
            lo, hi = (x0, y0, oz - depth / 2), (x0 + cell, y0 + cell, oz + depth / 2)

            def empty(rr: int, cc: int) -> bool:
                return not (0 <= rr < rows and 0 <= cc < cols and bitmap[rr, cc])

            skip = tuple(
                name
                for name, (rr, cc) in {
                    "+x": (r, c + 1),
                    "-x": (r, c - 1),
                    "+y": (r - 1, c),
                    "-y": (r + 1, c),
                }.items()
                if not empty(rr, cc)
            )
            faces.append(box(lo, hi, texel=texel, skip=skip))
    return merge(faces)


# --- matrices (column vectors; arrays are row-major and uploaded transposed) -----------------


def normalize(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 0 else v


def look_at(
    eye: tuple[float, ...], target: tuple[float, ...], up: tuple[float, ...] = (0, 1, 0)
) -> np.ndarray:
    """A right-handed view matrix: the camera looks down -z."""
    e, t, u = (np.array(v, np.float64) for v in (eye, target, up))
    f = normalize(t - e)
    if abs(float(f @ normalize(u))) > 0.999:  # looking straight up or down: pick another up
        u = np.array((0.0, 0.0, -1.0)) if f[1] < 0 else np.array((0.0, 0.0, 1.0))
    s = normalize(np.cross(f, u))
    w = np.cross(s, f)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = s, w, -f
    m[:3, 3] = -m[:3, :3] @ e
    return m


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / np.tan(np.radians(fov_y_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


FLIP_Z = np.diag([1.0, 1.0, -1.0, 1.0])


def light_matrices(
    pos: tuple[float, ...], target: tuple[float, ...], fov_y_deg: float, near: float, far: float
) -> tuple[np.ndarray, np.ndarray]:
    """The lab's light view V_L (z = distance in front, > 0) and projection P_L.

    V_L = flip_z * lookAt and P_L = perspective * flip_z, so P_L * V_L is the ordinary OpenGL
    light clip space (same winding, same culling) while viewPosLight.z is positive in front.
    """
    view = FLIP_Z @ look_at(pos, target)
    proj = perspective(fov_y_deg, 1.0, near, far) @ FLIP_Z
    return view, proj


def rotation(deg: tuple[float, ...]) -> np.ndarray:
    """Rotation about x, then y, then z (degrees)."""
    ax, ay, az = np.radians(deg)
    cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    m = np.identity(4)
    m[:3, :3] = rz @ ry @ rx
    return m


def min_texture_lod(
    mesh: Mesh, model: np.ndarray, view_proj: np.ndarray, eye: tuple[float, ...], size: int
) -> float:
    """The smallest mip level GL picks on the mesh's visible faces, for a texture one texel
    wide per unit of uv (add log2 of the texture's width), in a ``size``-pixel square view.

    GL's level is log2 of the larger screen derivative of the texel coordinate (rho). It is
    evaluated through the projection's exact derivative on a grid of points over every
    front-facing triangle, those in view only (a large face is clipped: its nearest visible
    point need not be a vertex).
    """
    p = (mesh["position"].astype(np.float64) @ model[:3, :3].T + model[:3, 3]).reshape(-1, 3, 3)
    uv = mesh["uv"].astype(np.float64).reshape(-1, 3, 2)
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    front = np.einsum("ij,ij->i", np.cross(e1, e2), np.asarray(eye) - p[:, 0]) > 0
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    keep = front & (np.abs(det) > 1e-12)
    if not keep.any():
        return float("inf")
    e1, e2, d1, d2, det, p = e1[keep], e2[keep], d1[keep], d2[keep], det[keep], p[keep]
    # world-space derivatives of the position along u and v: [e1 e2] = [dp/du dp/dv] [d1 d2]
    dpu = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) / det[:, None]
    dpv = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) / det[:, None]
    n = _LOD_GRID
    a, b = (x.ravel() for x in np.mgrid[0 : n + 1, 0 : n + 1] / n)
    on = a + b <= 1.0
    a, b = a[on], b[on]
    pts = p[:, None, 0] + a[None, :, None] * e1[:, None] + b[None, :, None] * e2[:, None]
    c = np.concatenate([pts, np.ones((*pts.shape[:2], 1))], axis=-1) @ view_proj.T  # clip
    w = c[..., 3:4]
    du = (dpu @ view_proj[:, :3].T)[:, None]
    dv = (dpv @ view_proj[:, :3].T)[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc = c[..., :2] / w
        inside = (w[..., 0] > 0) & (np.abs(ndc) <= 1.0).all(axis=-1)
        if not inside.any():
            return float("inf")
        # screen pixels per unit of u and v: d(ndc)/du * size / 2
        ju = (du[..., :2] * w - c[..., :2] * du[..., 3:4]) / w**2 * (size / 2.0)
        jv = (dv[..., :2] * w - c[..., :2] * dv[..., 3:4]) / w**2 * (size / 2.0)
    jac = np.stack([ju, jv], axis=-1)[inside]  # (points, 2 screen, 2 uv)
    det_j = np.abs(np.linalg.det(jac))
    jac = jac[det_j > 1e-12]
    if not len(jac):
        return float("inf")
    inv = np.linalg.inv(jac)  # uv per pixel: the columns are d(uv)/dx and d(uv)/dy
    rho = np.maximum(np.linalg.norm(inv[:, :, 0], axis=1), np.linalg.norm(inv[:, :, 1], axis=1))
    return float(np.log2(rho.min()))


#: Points per triangle edge where min_texture_lod evaluates the level.
_LOD_GRID = 12
