"""Rigid poses of bodies: the ``pose`` key of a body in a mechanism file.

A pose places a body's shape in the world frame {N}: a point ``x`` given in the
shape's own frame is at ``R @ x + p`` in the world.

File form (FORMAT.md)::

    pose: {position: [x, y, z], rotation: [[..], [..], [..]]}   # 3x3, rows as written
    pose: {position: [x, y, z], rpy: [roll, pitch, yaw]}         # radians
    pose: {position: [x, y, z], quat: [w, x, y, z]}              # normalised here

* ``position`` defaults to the origin, the rotation to the identity; at most one of
  ``rotation``, ``rpy``, ``quat`` may be given. A missing pose is the identity.
* ``rpy`` is fixed-axis roll about x, then pitch about y, then yaw about z:
  ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``.
* ``rotation`` must be orthonormal with determinant +1 within 1e-6 (max-abs entry
  of ``R Rᵀ − I`` and ``|det R − 1|``); it is then replaced by the nearest exact
  rotation (polar decomposition) so later computations do not inherit the error.
* ``quat`` is Hamilton, scalar first; it is normalised, a zero quaternion refused.
* Planar files (``planar=True``) may also give a 2-vector position (z = 0) and a
  2x2 rotation (about z).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np

from mobility.errors import InputError
from mobility.literals import MAGNITUDE_LIMIT
from mobility.screws import unit_direction

__all__ = [
    "Pose",
    "parse_pose",
    "rotation_from_rpy",
    "rotation_from_quat",
    "ORTHO_TOL",
    "GEOMETRY_MIN",
    "GEOMETRY_MAX",
    "finite_number",
]

#: Tolerance on orthonormality and determinant of a given rotation matrix.
ORTHO_TOL = 1e-6

#: The scale range of geometry (docs/format.md): shape sizes in
#: [GEOMETRY_MIN, GEOMETRY_MAX] and pose positions within GEOMETRY_MAX. Contact
#: detection (python-fcl) works with absolute tolerances: the catalog's geometry
#: files give the same answers ×1e±6, but not all of them ×1e-10 or ×1e20.
GEOMETRY_MIN = 1e-6
GEOMETRY_MAX = 1e6

_POSE_KEYS = ("position", "rotation", "rpy", "quat")
_ROTATION_KEYS = ("rotation", "rpy", "quat")


@dataclass(frozen=True, eq=False)
class Pose:
    """A rigid transform: world point = ``R @ local point + p``.

    ``R`` is a (3, 3) rotation matrix, ``p`` a (3,) vector; both are stored as
    read-only float arrays. Poses compare by identity; use :meth:`allclose`.
    """

    R: np.ndarray
    p: np.ndarray

    def __post_init__(self) -> None:
        R = np.array(self.R, dtype=float).reshape(3, 3)
        p = np.array(self.p, dtype=float).reshape(3)
        R.setflags(write=False)
        p.setflags(write=False)
        object.__setattr__(self, "R", R)
        object.__setattr__(self, "p", p)

    @classmethod
    def identity(cls) -> "Pose":
        return cls(np.eye(3), np.zeros(3))

    @classmethod
    def from_matrix(cls, T: Any) -> "Pose":
        """From a 4x4 homogeneous matrix."""
        T = np.asarray(T, dtype=float)
        return cls(T[:3, :3], T[:3, 3])

    def as_matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix."""
        T = np.eye(4)
        T[:3, :3] = self.R
        T[:3, 3] = self.p
        return T

    def apply(self, points: Any) -> np.ndarray:
        """Map points (..., 3) from the local frame to the world."""
        return np.asarray(points, dtype=float) @ self.R.T + self.p

    def rotate(self, vectors: Any) -> np.ndarray:
        """Rotate direction vectors (..., 3) (no translation)."""
        return np.asarray(vectors, dtype=float) @ self.R.T

    def compose(self, other: "Pose") -> "Pose":
        """``self ∘ other``: apply ``other`` first, then ``self``."""
        return Pose(self.R @ other.R, self.R @ other.p + self.p)

    def inverse(self) -> "Pose":
        return Pose(self.R.T, -self.R.T @ self.p)

    def allclose(self, other: "Pose", atol: float = 1e-12) -> bool:
        return bool(np.allclose(self.R, other.R, atol=atol) and np.allclose(self.p, other.p, atol=atol))

    def __repr__(self) -> str:
        return f"Pose(R={self.R.tolist()!r}, p={self.p.tolist()!r})"


# --------------------------------------------------------------------------- rotations

def rotation_from_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (radians)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    Ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    Rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return Rz @ Ry @ Rx


def rotation_from_quat(w: float, x: float, y: float, z: float) -> np.ndarray:
    """Rotation of the (normalised) Hamilton quaternion ``w + xi + yj + zk``."""
    q = unit_direction([w, x, y, z])  # scale-free: no overflow of the squares
    if q is None:
        raise ValueError("zero quaternion")
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _nearest_rotation(M: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(M)
    R = U @ Vt
    if np.linalg.det(R) < 0:  # cannot happen for det close to +1, kept for safety
        U[:, -1] *= -1
        R = U @ Vt
    return R


# --------------------------------------------------------------------------- numbers

def _is_number(x: Any) -> bool:
    """Plain ints/floats (and numpy scalars); bools are not numbers."""
    return isinstance(x, numbers.Real) and not isinstance(x, (bool, np.bool_))


def finite_number(x: Any, number=None, place: str = "") -> float | None:
    """A finite float of magnitude at most :data:`mobility.literals.MAGNITUDE_LIMIT`
    from a plain number, or from a string through ``number`` (the loader's
    converter for ``"1/3"``, ``"deg(30)"``), else None."""
    if _is_number(x):
        try:
            v = float(x)
        except OverflowError:  # an int too large for a float
            return None
    elif number is not None and isinstance(x, str):
        v = float(number(x, place))
    else:
        return None
    return v if math.isfinite(v) and abs(v) <= MAGNITUDE_LIMIT else None


def _number_list(value: Any, lengths: tuple[int, ...], number=None, place: str = "") -> list[float] | None:
    """A list/tuple of finite numbers of one of the given lengths, else None."""
    if isinstance(value, np.ndarray):
        if value.ndim != 1:
            return None
        value = value.tolist()
    if not isinstance(value, (list, tuple)) or len(value) not in lengths:
        return None
    out = []
    for i, v in enumerate(value):
        f = finite_number(v, number, f"{place}[{i}]")
        if f is None:
            return None
        out.append(f)
    return out


def _matrix(value: Any, sizes: tuple[int, ...], number=None, place: str = "") -> np.ndarray | None:
    """Rows of finite numbers forming an n x n matrix with n in sizes."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, (list, tuple)) or len(value) not in sizes:
        return None
    n = len(value)
    rows = []
    for i, row in enumerate(value):
        r = _number_list(row, (n,), number, f"{place}[{i}]")
        if r is None:
            return None
        rows.append(r)
    return np.array(rows, dtype=float)


# --------------------------------------------------------------------------- parsing

def parse_pose(value: Any, *, file: str, place: str, planar: bool = False, number=None) -> Pose:
    """Read a body's ``pose`` mapping (see the module docstring).

    ``place`` is where the mapping sits in the file (``bodies[2].pose``); errors
    name the exact key (``bodies[2].pose.rpy``). ``None`` (no pose) is the identity.
    ``planar`` accepts 2-vector positions and 2x2 rotations. ``number``, if given,
    converts string entries: ``number(text, place) -> float`` (raising its own
    InputError); without it only ints and floats are numbers (bools are not).
    """
    if value is None:
        return Pose.identity()
    if not isinstance(value, dict):
        raise InputError(file, place, "a pose mapping {position: [x, y, z], rotation | rpy | quat}", repr(value))
    for key in value:
        if key not in _POSE_KEYS:
            raise InputError(file, f"{place}.{key}", "one of the pose keys position, rotation, rpy, quat", repr(key))
    given = [k for k in _ROTATION_KEYS if k in value]
    if len(given) > 1:
        raise InputError(file, place, "at most one of rotation, rpy, quat", repr(given))

    p = np.zeros(3)
    if "position" in value:
        lengths = (2, 3) if planar else (3,)
        pos = _number_list(value["position"], lengths, number, f"{place}.position")
        if pos is None:
            what = "a list of 2 or 3 finite numbers" if planar else "a list of three finite numbers [x, y, z]"
            raise InputError(file, f"{place}.position", what, repr(value["position"]))
        if max(abs(v) for v in pos) > GEOMETRY_MAX:
            raise InputError(file, f"{place}.position",
                             f"coordinates within {GEOMETRY_MAX:g} (the geometry scale of docs/format.md)",
                             repr(value["position"]))
        p[: len(pos)] = pos

    R = np.eye(3)
    if "rotation" in value:
        where = f"{place}.rotation"
        what = (
            "a rotation matrix as 3 rows of 3 finite numbers (or 2 rows of 2 in a planar file), "
            f"orthonormal with determinant +1 within {ORTHO_TOL:g}"
            if planar
            else f"a rotation matrix as 3 rows of 3 finite numbers, orthonormal with determinant +1 within {ORTHO_TOL:g}"
        )
        M = _matrix(value["rotation"], (2, 3) if planar else (3,), number, where)
        if M is None:
            raise InputError(file, where, what, repr(value["rotation"]))
        n = M.shape[0]
        ortho = float(np.max(np.abs(M @ M.T - np.eye(n))))
        det = float(np.linalg.det(M))
        if not (ortho <= ORTHO_TOL and abs(det - 1.0) <= ORTHO_TOL):
            raise InputError(file, where, what, repr(value["rotation"]))
        M = _nearest_rotation(M)
        if n == 2:
            R[:2, :2] = M
        else:
            R = M
    elif "rpy" in value:
        rpy = _number_list(value["rpy"], (3,), number, f"{place}.rpy")
        if rpy is None:
            raise InputError(file, f"{place}.rpy", "three finite angles [roll, pitch, yaw] in radians", repr(value["rpy"]))
        R = rotation_from_rpy(*rpy)
    elif "quat" in value:
        q = _number_list(value["quat"], (4,), number, f"{place}.quat")
        what = "a nonzero quaternion [w, x, y, z] of four finite numbers"
        if q is None:
            raise InputError(file, f"{place}.quat", what, repr(value["quat"]))
        if unit_direction(q) is None:
            raise InputError(file, f"{place}.quat", what, repr(value["quat"]))
        R = rotation_from_quat(*q)
    return Pose(R, p)
