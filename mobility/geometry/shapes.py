"""Body shapes for contact detection, and their exact world-frame geometry.

File form (FORMAT.md), the mapping under a body's ``shape`` key::

    shape: {box: [lx, ly, lz]}                   # full side lengths, centred on the body frame
    shape: {sphere: r}
    shape: {cylinder: {radius: r, length: l}}    # axis = the body frame's z, centred
    shape: {capsule: {radius: r, length: l}}     # l = distance between the two end-sphere
                                                 #     centres (the straight part), axis z
    shape: {mesh: parts/finger.stl}              # STL or OBJ, relative to the file's folder
    shape: {mesh: {path: parts/finger.stl, scale: 0.001}}   # optional uniform scale

A mesh path stays inside the file's folder, like every file a model names
(:mod:`mobility.importers.files`): an absolute path, a ``..`` leaving the folder
and a symbolic link pointing out are refused, naming the path as written;
``package://PKG/PATH`` is looked up there and in ``MOBILITY_PACKAGE_PATH``.

Mesh vertices are in the body frame (the pose places them). Meshes may be convex or
not; a mesh is treated as convex when trimesh finds it closed and convex.

Besides parsing, this module gives each posed shape its *support* geometry — the
exact quantities contact detection needs, computed here rather than trusted from
fcl: the support height ``max n·x``, the points of the support feature (the
vertices of the face, edge or point of the body furthest along ``n``), face
normals and edge directions (the candidate separating axes).
"""
from __future__ import annotations

import hashlib
import pathlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mobility.errors import InputError

from .poses import GEOMETRY_MAX, GEOMETRY_MIN, Pose, finite_number

__all__ = [
    "Shape",
    "parse_shape",
    "load_mesh",
    "SHAPE_KINDS",
    "MESH_SUFFIXES",
    "world_piece",
    "world_aabb",
    "MeshBody",
    "Piece",
    "SpherePiece",
]

SHAPE_KINDS = ("box", "sphere", "cylinder", "capsule", "mesh")
MESH_SUFFIXES = (".stl", ".obj")


@dataclass(frozen=True)
class Shape:
    """A body's shape in its own frame.

    kind : ``box`` | ``sphere`` | ``cylinder`` | ``capsule`` | ``mesh``
    params : box ``(lx, ly, lz)``; sphere ``(r,)``; cylinder and capsule
        ``(radius, length)``; mesh ``()``.
    vertices, faces : for meshes, (V, 3) float and (F, 3) int arrays (read-only).
    path : for meshes loaded from a file, the path it was read from (inside
        the model's folder, or on ``MOBILITY_PACKAGE_PATH``).
    convex : True for primitives and for closed convex meshes.
    closed : True when the surface is watertight (primitives always).
    digest : content hash of a mesh's arrays (so equal meshes compare equal).
    """

    kind: str
    params: tuple[float, ...] = ()
    vertices: np.ndarray | None = field(default=None, compare=False, repr=False)
    faces: np.ndarray | None = field(default=None, compare=False, repr=False)
    path: pathlib.Path | None = field(default=None, compare=False)
    convex: bool = True
    closed: bool = True
    digest: str = ""

    # ---------------------------------------------------------------- constructors
    @classmethod
    def box(cls, lx: float, ly: float, lz: float) -> "Shape":
        return cls("box", (float(lx), float(ly), float(lz)))

    @classmethod
    def sphere(cls, radius: float) -> "Shape":
        return cls("sphere", (float(radius),))

    @classmethod
    def cylinder(cls, radius: float, length: float) -> "Shape":
        return cls("cylinder", (float(radius), float(length)))

    @classmethod
    def capsule(cls, radius: float, length: float) -> "Shape":
        return cls("capsule", (float(radius), float(length)))

    @classmethod
    def mesh(cls, vertices: Any, faces: Any, *, path: pathlib.Path | None = None) -> "Shape":
        """A mesh from arrays (vertices in the body frame). Duplicate vertices are
        merged and degenerate faces dropped (trimesh ``process``); convexity and
        closedness are decided here."""
        import trimesh

        V = np.array(vertices, dtype=float).reshape(-1, 3)
        F = np.array(faces, dtype=np.int64).reshape(-1, 3)
        if len(F) == 0 or len(V) == 0:
            raise ValueError("empty mesh")
        if F.min() < 0 or F.max() >= len(V):
            raise ValueError("face index out of range")
        if not np.all(np.isfinite(V)):
            raise ValueError("non-finite vertex")
        tm = trimesh.Trimesh(V, F, process=True)  # merges duplicate vertices, drops degenerate faces
        if len(tm.faces) == 0:
            raise ValueError("no non-degenerate triangles")
        V = np.array(tm.vertices, dtype=float)
        F = np.array(tm.faces, dtype=np.int64)
        closed = bool(tm.is_watertight and tm.is_winding_consistent)
        convex = bool(closed and tm.is_convex)
        V.setflags(write=False)
        F.setflags(write=False)
        h = hashlib.sha1(np.ascontiguousarray(V).tobytes())
        h.update(np.ascontiguousarray(F).tobytes())
        return cls("mesh", (), V, F, path, convex, closed, h.hexdigest())

    # ---------------------------------------------------------------- properties
    @property
    def radius(self) -> float:
        return self.params[0]

    @property
    def length(self) -> float:
        return self.params[1]

    def local_aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounds in the body frame."""
        if self.kind == "box":
            h = np.array(self.params) / 2
        elif self.kind == "sphere":
            h = np.full(3, self.params[0])
        elif self.kind == "cylinder":
            r, l = self.params
            h = np.array([r, r, l / 2])
        elif self.kind == "capsule":
            r, l = self.params
            h = np.array([r, r, l / 2 + r])
        else:
            return self.vertices.min(axis=0), self.vertices.max(axis=0)
        return -h, h


# --------------------------------------------------------------------------- parsing

def _positive(x: Any, number=None, place: str = "") -> float | None:
    """A size: finite, within the geometry scale [GEOMETRY_MIN, GEOMETRY_MAX], else None."""
    f = finite_number(x, number, place)
    return f if f is not None and GEOMETRY_MIN <= f <= GEOMETRY_MAX else None


#: The mesh budget (docs/format.md): a mesh file's size and its triangle count,
#: checked before trimesh reads it (a binary STL's header announces its count:
#: a forged one must not make the reader allocate it).
MESH_MAX_BYTES = 64 * 2**20
MESH_MAX_TRIANGLES = 200_000

#: What a mesh path must name, in refusals.
MESH_FILE = "an STL or OBJ mesh file"
_MESH_CAP = "the mesh limit, geometry.shapes.MESH_MAX_BYTES"


class _Unreadable(ValueError):
    """A mesh this module refuses (the budget, the geometry scale): its message
    is shown; other readers' exceptions are named by their type alone (their
    messages may quote the file)."""


def _check_stl_header(data: bytes) -> None:
    """Refuse a binary STL whose header announces more triangles than the budget
    or than its size holds (84 + 50 bytes a triangle), before trimesh allocates them."""
    if len(data) >= 84 and not data[:84].lstrip().lower().startswith(b"solid"):
        count = int.from_bytes(data[80:84], "little")
        if 84 + 50 * count != len(data):
            raise _Unreadable(f"a binary STL announcing {count:,} triangles in {len(data):,} bytes "
                              f"(it would need {84 + 50 * count:,})")
        if count > MESH_MAX_TRIANGLES:
            raise _Unreadable(f"{count:,} triangles, above the mesh limit of {MESH_MAX_TRIANGLES:,}")


def _mesh_of_bytes(data: bytes, suffix: str, scale: float, path: pathlib.Path | None) -> Shape:
    """The mesh in a file's bytes (``suffix`` ``.stl`` or ``.obj``), scaled,
    within the mesh budget and the geometry scale. trimesh reads the bytes, not
    the file: it opens nothing else (an OBJ's ``mtllib`` and textures are not
    read)."""
    import io

    import trimesh

    if suffix == ".stl":
        _check_stl_header(data)
    loaded = trimesh.load(io.BytesIO(data), file_type=suffix[1:], force="mesh")
    if not isinstance(loaded, trimesh.Trimesh):
        raise _Unreadable("no triangles in the file")
    V = np.asarray(loaded.vertices, dtype=float) * scale
    F = np.asarray(loaded.faces, dtype=np.int64)
    if len(F) == 0:
        raise _Unreadable("no triangles in the file")
    if len(F) > MESH_MAX_TRIANGLES:
        raise _Unreadable(f"{len(F):,} triangles, above the mesh limit of {MESH_MAX_TRIANGLES:,}")
    if not np.all(np.isfinite(V)) or np.abs(V).max() > GEOMETRY_MAX:
        raise _Unreadable(f"vertex coordinates not finite or above {GEOMETRY_MAX:g} in magnitude "
                          "(the geometry scale of docs/format.md)")
    if float((V.max(axis=0) - V.min(axis=0)).max()) < GEOMETRY_MIN:
        raise _Unreadable(f"a mesh smaller than {GEOMETRY_MIN:g} (the geometry scale of docs/format.md)")
    return Shape.mesh(V, F, path=path)


def _mesh_read(data: bytes, suffix: str, scale: float, path, *, written, file: str, where: str) -> Shape:
    try:
        return _mesh_of_bytes(data, suffix, scale, path)
    except _Unreadable as exc:
        why = str(exc)
    except Exception as exc:  # trimesh raises many kinds; all mean "unreadable"
        why = f"trimesh could not read it: {type(exc).__name__}"
    raise InputError(file, where, "a readable, non-empty STL or OBJ mesh", f"{_short_repr(str(written))} ({why})")


def _suffix(path) -> str:
    return pathlib.PurePosixPath(str(path).replace("\\", "/")).suffix.lower()


def load_mesh(path: pathlib.Path, *, scale: float = 1.0) -> Shape:
    """Load an STL or OBJ file with trimesh (several bodies in one file are
    merged), within the mesh budget (:data:`MESH_MAX_BYTES`, :data:`MESH_MAX_TRIANGLES`).

    ``path`` is the caller's (no folder rule: a model's mesh paths go through
    :func:`parse_shape`); it must be a regular file (read without blocking,
    :func:`mobility.importers.files.read_regular`). Raises :class:`InputError`."""
    from mobility.importers.files import read_regular

    path = pathlib.Path(path)
    if _suffix(path) not in MESH_SUFFIXES:
        raise InputError(str(path), "", "a mesh file ending in .stl or .obj", _short_repr(path.name))
    data = read_regular(path, what=MESH_FILE, file=str(path), max_bytes=MESH_MAX_BYTES, cap=_MESH_CAP)
    return _mesh_read(data, _suffix(path), scale, path, written=path.name, file=str(path), where="")


def _parse_mesh(value: Any, *, file: str, place: str, base_dir: pathlib.Path, number=None) -> Shape:
    """A ``mesh`` shape: its path, as written, stays inside ``base_dir`` (the
    model's folder; :func:`mobility.importers.files.resolve_inside`, the one
    resolver of every file a model names: ``package://`` also in
    ``MOBILITY_PACKAGE_PATH``), names a regular file of at most
    :data:`MESH_MAX_BYTES`, read without blocking, and every refusal shows the
    path as written, never where it leads."""
    from mobility.importers.files import read_regular, resolve_inside

    where = f"{place}.mesh"
    what = "a path to an STL or OBJ file (relative to the file's folder), or {path: .., scale: s}"
    scale = 1.0
    if isinstance(value, dict):
        for key in value:
            if key not in ("path", "scale"):
                raise InputError(file, f"{where}.{key}", "one of the mesh keys path, scale", repr(key))
        if "scale" in value:
            s = finite_number(value["scale"], number, f"{where}.scale")
            s = s if s is not None and s > 0 else None
            if s is None:
                raise InputError(file, f"{where}.scale", "a positive finite number", repr(value["scale"]))
            scale = s
        if "path" not in value:
            raise InputError(file, where, what, _short_repr(value))
        value = value["path"]
        where = f"{where}.path"
    if not isinstance(value, (str, pathlib.PurePath)) or not str(value).strip():
        raise InputError(file, where, what, _short_repr(value))
    written = str(value)
    suffix = _suffix(written)
    if suffix not in MESH_SUFFIXES:
        raise InputError(file, where, "a mesh file ending in .stl or .obj", _short_repr(written))
    path = resolve_inside(written, model_dir=base_dir, what=MESH_FILE, file=file, place=where)
    data = read_regular(path, written=written, what=MESH_FILE, file=file, place=where,
                        max_bytes=MESH_MAX_BYTES, cap=_MESH_CAP)
    if suffix == ".stl":
        try:
            _check_stl_header(data)
        except _Unreadable as exc:
            raise InputError(file, where, "a readable, non-empty STL or OBJ mesh",
                             f"{_short_repr(written)} ({exc})") from None
    return MeshFile(data, suffix, scale, path, written, file, where)


class MeshFile(Shape):
    """A mesh shape of a model whose file is checked (inside the model's folder, a
    regular file within :data:`MESH_MAX_BYTES`, an STL header's triangle count) and
    whose triangles are read (trimesh) when first used: by contact detection or a
    picture. Analyses that need no contact leave it unread, so a robot's collision
    meshes cost nothing then. It is a :class:`Shape` (``kind`` ``mesh``); reading
    it fails with the message :func:`parse_shape` would give at its place."""

    _data: bytes
    _read: tuple
    _shape: Shape | None

    def __init__(self, data: bytes, suffix: str, scale: float, path, written: str, file: str, where: str):
        for k, v in (("kind", "mesh"), ("params", ()), ("path", path), ("_data", data),
                     ("_read", (suffix, scale, written, file, where)), ("_shape", None)):
            object.__setattr__(self, k, v)

    def load(self) -> Shape:
        """The mesh read from its file's bytes (once)."""
        if self._shape is None:
            suffix, scale, written, file, where = self._read
            shape = _mesh_read(self._data, suffix, scale, self.path, written=written, file=file, where=where)
            object.__setattr__(self, "_shape", shape)
            object.__setattr__(self, "_data", b"")
        return self._shape

    vertices = property(lambda self: self.load().vertices)  # type: ignore[assignment]
    faces = property(lambda self: self.load().faces)  # type: ignore[assignment]
    convex = property(lambda self: self.load().convex)  # type: ignore[assignment]
    closed = property(lambda self: self.load().closed)  # type: ignore[assignment]
    digest = property(lambda self: self.load().digest)  # type: ignore[assignment]


def _short_repr(x: Any) -> str:
    s = repr(x)
    return s if len(s) <= 80 else s[:77] + "..."


def parse_shape(value: Any, *, file: str, place: str, base_dir: pathlib.Path, number=None) -> Shape:
    """Read the mapping under a body's ``shape`` key.

    ``place`` is the key's place in the file (``bodies[2].shape``); errors name the
    exact sub-key (``bodies[2].shape.cylinder.radius``). Mesh paths are resolved
    against ``base_dir`` (the mechanism file's folder). ``number``, if given,
    converts string entries: ``number(text, place) -> float``.
    """
    kinds = ", ".join(SHAPE_KINDS)
    if not isinstance(value, dict) or len(value) != 1:
        found = repr(sorted(map(str, value))) if isinstance(value, dict) else repr(value)
        raise InputError(file, place, f"a mapping with exactly one shape key ({kinds})", found)
    (kind, arg), = value.items()
    if kind not in SHAPE_KINDS:
        raise InputError(file, place, f"one of the shape keys {kinds}", repr(kind))
    where = f"{place}.{kind}"
    if kind == "box":
        vals = None
        if isinstance(arg, (list, tuple)) and len(arg) == 3:
            vals = [_positive(v, number, f"{where}[{i}]") for i, v in enumerate(arg)]
        if vals is None or any(v is None for v in vals):
            raise InputError(file, where, "three positive finite lengths [lx, ly, lz]", repr(arg))
        return Shape.box(*vals)
    if kind == "sphere":
        r = _positive(arg, number, where)
        if r is None:
            raise InputError(file, where, "a positive finite radius", repr(arg))
        return Shape.sphere(r)
    if kind in ("cylinder", "capsule"):
        if not isinstance(arg, dict):
            raise InputError(file, where, "a mapping {radius: r, length: l} of positive finite numbers", repr(arg))
        for key in arg:
            if key not in ("radius", "length"):
                raise InputError(file, f"{where}.{key}", f"one of the {kind} keys radius, length", repr(key))
        vals = []
        for key in ("radius", "length"):
            if key not in arg:
                raise InputError(file, where, f"a mapping {{radius: r, length: l}} with a {key}", repr(arg))
            v = _positive(arg[key], number, f"{where}.{key}")
            if v is None:
                raise InputError(file, f"{where}.{key}", "a positive finite number", repr(arg[key]))
            vals.append(v)
        return Shape(kind, tuple(vals))
    return _parse_mesh(arg, file=file, place=place, base_dir=base_dir, number=number)


# --------------------------------------------------------------------------- world geometry

def _unit(v: np.ndarray) -> np.ndarray | None:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-300 else None


def _perp(a: np.ndarray) -> np.ndarray:
    """Some unit vector perpendicular to unit a (deterministic)."""
    k = int(np.argmin(np.abs(a)))
    e = np.zeros(3)
    e[k] = 1.0
    v = np.cross(a, e)
    return v / np.linalg.norm(v)


class Piece:
    """A convex body in world coordinates, described by its support geometry."""

    center: np.ndarray

    def heights(self, D: np.ndarray) -> np.ndarray:
        """Support heights ``max_x d·x`` for unit directions D (k, 3)."""
        raise NotImplementedError

    def height(self, d: np.ndarray) -> float:
        return float(self.heights(np.asarray(d, dtype=float)[None, :])[0])

    def support_points(self, d: np.ndarray, slab: float) -> np.ndarray:
        """Vertices of the support feature: points x of the body with
        ``d·x >= height(d) - slab`` (curved boundaries sampled), shape (k, 3)."""
        raise NotImplementedError

    def face_normals(self) -> np.ndarray:
        """Outward unit normals of the flat faces (candidate contact normals)."""
        return np.zeros((0, 3))

    def edge_dirs(self, d: np.ndarray | None = None) -> np.ndarray:
        """Unit directions of straight edges/rulings (for cross-product axes)."""
        return np.zeros((0, 3))

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def closest_point(self, x: np.ndarray) -> np.ndarray | None:
        """The body's point closest to an outside point x (None: x inside, or no
        analytic answer)."""
        return None


class BoxPiece(Piece):
    def __init__(self, R: np.ndarray, p: np.ndarray, half: np.ndarray):
        self.R, self.center, self.half = R, p, half
        signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
        self.vertices = p + (signs * half) @ R.T

    def heights(self, D):
        return D @ self.center + np.abs(D @ self.R) @ self.half

    def support_points(self, d, slab):
        h = self.vertices @ d
        return self.vertices[h >= h.max() - slab]

    def face_normals(self):
        return np.vstack([self.R.T, -self.R.T])

    def edge_dirs(self, d=None):
        return self.R.T.copy()

    def aabb(self):
        e = np.abs(self.R) @ self.half
        return self.center - e, self.center + e

    def closest_point(self, x):
        v = self.R.T @ (x - self.center)
        c = np.clip(v, -self.half, self.half)
        if np.array_equal(c, v):
            return None
        return self.center + self.R @ c


class SpherePiece(Piece):
    def __init__(self, c: np.ndarray, r: float):
        self.center, self.r = c, r

    def heights(self, D):
        return D @ self.center + self.r

    def support_points(self, d, slab):
        return (self.center + self.r * d)[None, :]

    def aabb(self):
        return self.center - self.r, self.center + self.r

    def closest_point(self, x):
        v = x - self.center
        d = float(np.linalg.norm(v))
        return None if d <= self.r else self.center + self.r * v / d


class CylinderPiece(Piece):
    """Axis ``a`` (unit), radius r, half length h; rims sampled with n points."""

    def __init__(self, c, a, r, h, n_circle=16):
        self.center, self.a, self.r, self.h, self.n = c, a, r, h, int(n_circle)

    def heights(self, D):
        da = D @ self.a
        return D @ self.center + self.h * np.abs(da) + self.r * np.sqrt(np.maximum(0.0, 1.0 - da * da))

    def support_points(self, d, slab):
        a = self.a
        w = d - (d @ a) * a
        w = _unit(w) if np.linalg.norm(w) > 1e-12 else None
        if w is None:
            w = _perp(a)
        b = np.cross(a, w)
        phi = 2 * np.pi * np.arange(self.n) / self.n
        rim = self.r * (np.cos(phi)[:, None] * w + np.sin(phi)[:, None] * b)
        pts = np.vstack([self.center + self.h * a + rim, self.center - self.h * a + rim])
        hts = pts @ d
        return pts[hts >= self.height(d) - slab]

    def face_normals(self):
        return np.vstack([self.a, -self.a])

    def edge_dirs(self, d=None):
        return self.a[None, :].copy()

    def aabb(self):
        a = self.a
        e = self.h * np.abs(a) + self.r * np.sqrt(np.maximum(0.0, 1.0 - a * a))
        return self.center - e, self.center + e

    def closest_point(self, x):
        v = x - self.center
        u = float(v @ self.a)
        w = v - u * self.a
        rho = float(np.linalg.norm(w))
        if abs(u) <= self.h and rho <= self.r:
            return None
        radial = w / rho * min(rho, self.r) if rho > 0 else np.zeros(3)
        return self.center + min(self.h, max(-self.h, u)) * self.a + radial


class CapsulePiece(Piece):
    def __init__(self, c, a, r, h):
        self.center, self.a, self.r, self.h = c, a, r, h

    def heights(self, D):
        return D @ self.center + self.h * np.abs(D @ self.a) + self.r

    def support_points(self, d, slab):
        ends = np.vstack([self.center + self.h * self.a, self.center - self.h * self.a]) + self.r * d
        hts = ends @ d
        return ends[hts >= hts.max() - slab]

    def edge_dirs(self, d=None):
        return self.a[None, :].copy()

    def aabb(self):
        e = self.h * np.abs(self.a) + self.r
        return self.center - e, self.center + e

    def closest_point(self, x):
        u = min(self.h, max(-self.h, float((x - self.center) @ self.a)))
        s = self.center + u * self.a
        v = x - s
        d = float(np.linalg.norm(v))
        return None if d <= self.r else s + self.r * v / d


class PolytopePiece(Piece):
    """A convex polytope from its vertices, face normals and edges (world frame)."""

    def __init__(self, V: np.ndarray, normals: np.ndarray, edges: np.ndarray):
        self.vertices = V
        self.center = V.mean(axis=0)
        self._normals = normals
        self._edges = edges  # (m, 2) vertex indices

    def heights(self, D):
        return (D @ self.vertices.T).max(axis=1)

    def support_points(self, d, slab):
        h = self.vertices @ d
        return self.vertices[h >= h.max() - slab]

    def face_normals(self):
        return self._normals

    def edge_dirs(self, d=None, slab=None, cap=64):
        E = self._edges
        if d is not None and len(E) > cap:
            h = self.vertices @ d
            near = h >= h.max() - (slab if slab is not None else 0.05 * self._extent())
            E = E[near[E[:, 0]] & near[E[:, 1]]][:cap]
        v = self.vertices[E[:, 1]] - self.vertices[E[:, 0]]
        n = np.linalg.norm(v, axis=1)
        v = v[n > 0] / n[n > 0, None]
        return _unique_dirs(v)

    def _extent(self):
        return float(np.linalg.norm(self.vertices.max(axis=0) - self.vertices.min(axis=0)))

    def aabb(self):
        return self.vertices.min(axis=0), self.vertices.max(axis=0)


class TrianglePiece(PolytopePiece):
    """One triangle of a (non-convex) mesh: a flat convex piece."""

    def __init__(self, V: np.ndarray, normal: np.ndarray | None = None):
        n = np.cross(V[1] - V[0], V[2] - V[0])
        n = _unit(n) if normal is None else normal
        if n is None:
            n = _perp(_unit(V[1] - V[0]) if np.linalg.norm(V[1] - V[0]) > 0 else np.array([1.0, 0, 0]))
        self.normal = n
        e = np.array([V[1] - V[0], V[2] - V[1], V[0] - V[2]])
        inplane = np.cross(e, n)
        ln = np.linalg.norm(inplane, axis=1)
        inplane = inplane[ln > 0] / ln[ln > 0, None]
        super().__init__(V, np.vstack([n, -n, inplane]), np.array([[0, 1], [1, 2], [2, 0]]))

    def closest_point(self, x):
        q = _closest_on_triangle(x, *self.vertices)
        return None if float(np.linalg.norm(x - q)) == 0.0 else q


def _closest_on_triangle(p, a, b, c):
    """Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = ab @ ap, ac @ ap
    if d1 <= 0 and d2 <= 0:
        return a
    bp = p - b
    d3, d4 = ab @ bp, ac @ bp
    if d3 >= 0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        return a + d1 / (d1 - d3) * ab
    cp = p - c
    d5, d6 = ab @ cp, ac @ cp
    if d6 >= 0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        return a + d2 / (d2 - d6) * ac
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)
    den = 1.0 / (va + vb + vc)
    return a + ab * (vb * den) + ac * (vc * den)


def _unique_dirs(v: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Directions up to sign, duplicates removed."""
    if len(v) == 0:
        return v
    # canonical sign: first nonzero component positive
    idx = np.argmax(np.abs(v) > 1e-12, axis=1)
    sgn = np.sign(v[np.arange(len(v)), idx])
    v = v * sgn[:, None]
    key = np.round(v / tol).astype(np.int64)
    _, first = np.unique(key, axis=0, return_index=True)
    return v[np.sort(first)]


class MeshBody:
    """A non-convex mesh in world coordinates: a soup of triangle pieces."""

    def __init__(self, shape: Shape, pose: Pose):
        self.vertices = pose.apply(shape.vertices)
        self.faces = np.asarray(shape.faces)
        T = self.vertices[self.faces]  # (F, 3, 3)
        n = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
        ln = np.linalg.norm(n, axis=1)
        self.normals = np.where(ln[:, None] > 0, n / np.maximum(ln, 1e-300)[:, None], 0.0)
        self.lo = T.min(axis=1)
        self.hi = T.max(axis=1)
        self.closed = shape.closed
        self.center = self.vertices.mean(axis=0)

    def faces_with(self, vertex_ids) -> np.ndarray:
        """Indices of the faces that contain all the given vertices."""
        ok = np.ones(len(self.faces), dtype=bool)
        for v in vertex_ids:
            ok &= np.any(self.faces == v, axis=1)
        return np.nonzero(ok)[0]

    def triangles_near(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Indices of triangles whose bounds overlap the box [lo, hi]."""
        ok = np.all(self.hi >= lo, axis=1) & np.all(self.lo <= hi, axis=1)
        return np.nonzero(ok)[0]

    def triangle(self, i: int) -> TrianglePiece:
        n = self.normals[i]
        return TrianglePiece(self.vertices[self.faces[i]], n if np.any(n) else None)

    def aabb(self):
        return self.vertices.min(axis=0), self.vertices.max(axis=0)


def world_piece(shape: Shape, pose: Pose, *, circle_points: int = 16) -> Piece | MeshBody:
    """The posed shape's exact geometry: a convex :class:`Piece`, or a
    :class:`MeshBody` (triangle soup) for a non-convex mesh."""
    R, p = pose.R, pose.p
    if shape.kind == "box":
        return BoxPiece(R, p, np.array(shape.params) / 2)
    if shape.kind == "sphere":
        return SpherePiece(p.copy(), shape.params[0])
    if shape.kind == "cylinder":
        return CylinderPiece(p.copy(), R[:, 2].copy(), shape.params[0], shape.params[1] / 2, circle_points)
    if shape.kind == "capsule":
        return CapsulePiece(p.copy(), R[:, 2].copy(), shape.params[0], shape.params[1] / 2)
    if shape.convex:
        V = pose.apply(shape.vertices)
        F = np.asarray(shape.faces)
        T = V[F]
        n = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
        ln = np.linalg.norm(n, axis=1)
        n = n[ln > 0] / ln[ln > 0, None]
        key = np.round(n / 1e-9).astype(np.int64)
        _, first = np.unique(key, axis=0, return_index=True)
        normals = n[np.sort(first)]
        E = np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
        E = np.unique(E, axis=0)
        used = np.unique(F)
        return PolytopePiece(V[used] if len(used) < len(V) else V, normals, _reindex(E, used, len(V)))
    return MeshBody(shape, pose)


def _reindex(E: np.ndarray, used: np.ndarray, nv: int) -> np.ndarray:
    if len(used) == nv:
        return E
    m = np.full(nv, -1)
    m[used] = np.arange(len(used))
    return m[E]


def world_aabb(shape: Shape, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """World axis-aligned bounds of a posed shape."""
    if shape.kind == "mesh":
        V = pose.apply(shape.vertices)
        return V.min(axis=0), V.max(axis=0)
    return world_piece(shape, pose).aabb()
