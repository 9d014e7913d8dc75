"""Joint types: their freedom screws and their named constraint wrenches.

One table entry a joint type; adding a type touches this file only. For a
joint at point P with axis a (world coordinates, at the world origin as
reference point):

- a **freedom** is a twist ``[v; ω]`` of the child relative to the parent that
  the joint allows (rotation about a through P: ``[P × a; a]``);
- a **constraint** is a wrench ``[f; m]`` the joint can transmit, reciprocal to
  every freedom (``v·f + ω·m = 0``); each has a readable name, e.g.
  ``"force along x"`` (through the joint point) or ``"moment about y"``;
- a **lock** (``locked: true``) adds one wrench per freedom, dual to it, so
  constraints and locks together span all wrenches.

Constraint and lock counts: R, P, H 5 (planar R, P 2); C, U 4; S, E 3;
fixed 6 (planar 3). The functions work on floats (``unit`` normalises) and on
Fractions (``unit`` is the identity), so exact rank uses the same formulas.

Freedom order (FORMAT.md): cylindrical rotation then slide; universal the
parent axis then the child axis; spherical rotations about world x, y, z
through the point; planar (E) translations along u then w, then the rotation
about the normal (u, w as in :func:`mobility.screws.perpendiculars`).

References
----------
.. [KD] K. H. Hunt, *Kinematic Geometry of Mechanisms*, Oxford 1978, ch. 4
   (reciprocal screws of the lower pairs).
.. [MLS] R. M. Murray, Z. Li, S. S. Sastry, *A Mathematical Introduction to
   Robotic Manipulation*, CRC 1994, §2.3 (twists) and §5.2 (constraints).

Examples
--------
>>> jt = JOINT_TYPES["revolute"]
>>> [n for n, _ in jt.constraints((0, 0, 0), (0, 0, 1), None, 0, unit=_id)]
['force along x', 'force along y', 'force along z', 'moment about x', 'moment about y']
>>> jt.freedoms((1, 0, 0), (0, 0, 1), None, 0, unit=_id)
[('rotation about axis', (0, -1, 0, 0, 0, 1))]
"""
from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import Callable

from mobility.screws import direction_scaled, perpendiculars
from mobility.vectors import cross
from mobility.words import describe_direction

__all__ = ["JointType", "JOINT_TYPES", "ALIASES", "canonical_type", "unit_float", "project_planar",
           "joint_freedoms", "joint_rows"]

X, Y, Z = (1, 0, 0), (0, 1, 0), (0, 0, 1)
ORIGIN = (0, 0, 0)


def _id(v):
    return tuple(v)


def unit_float(v):
    """Normalise a float vector (the float-mode ``unit``)."""
    w = direction_scaled([float(x) for x in v])  # scale-free: the squares cannot overflow
    if w is None:
        raise ValueError(f"not a direction: {list(v)!r}")
    xs = w.tolist()
    n = sum(x * x for x in xs) ** 0.5
    return tuple(x / n for x in xs)


def _force(d, P):
    """Unit force along d through P, at the world origin: [d; P × d]."""
    return tuple(d) + cross(P, d)


def _moment(d):
    return (0, 0, 0) + tuple(d)


def _rotation(a, P):
    """Unit rotation about the axis through P along a: [P × a; a]."""
    return cross(P, a) + tuple(a)


def _translation(d):
    return tuple(d) + (0, 0, 0)


def _float_key(d):
    """A float vector as a cache key that tells -0.0 from 0.0 (its bytes), or None
    for any other vector (exact rationals are not cached)."""
    if all(type(x) is float for x in d):
        return struct.pack(f"{len(d)}d", *d)
    return None


_NAMES: dict = {}  # a float direction's bytes -> its name (a tree's joints share few axes)
_PERPS: dict = {}  # a float axis' bytes -> its two unit perpendiculars and their names (unit_float)


def _name(d) -> str:
    key = _float_key(d)
    if key is None:
        return describe_direction([float(x) for x in d])
    name = _NAMES.get(key)
    if name is None:
        if len(_NAMES) > 4096:
            _NAMES.clear()
        name = _NAMES[key] = describe_direction([float(x) for x in d])
    return name


def _forces_xyz(P):
    return [("force along x", _force(X, P)), ("force along y", _force(Y, P)), ("force along z", _force(Z, P))]


def _moments_xyz():
    return [(f"moment about {n}", _moment(e)) for n, e in zip("xyz", (X, Y, Z))]


def _perp(a, unit):
    """(u, w, name of u, name of w): the axis' two unit perpendiculars
    (:func:`mobility.screws.perpendiculars`) and their names, cached by the axis'
    bytes in float mode (a file repeats its axes)."""
    key = _float_key(a) if unit is unit_float else None
    if key is not None:
        hit = _PERPS.get(key)
        if hit is not None:
            return hit
    u, w = perpendiculars(a)
    u, w = unit(u), unit(w)
    out = u, w, _name(u), _name(w)
    if key is not None:
        if len(_PERPS) > 4096:
            _PERPS.clear()
        _PERPS[key] = out
    return out


def project_planar(screw6):
    """(x, y, z-angular) components of a 6-vector: a planar twist
    [vx, vy, ωz] or wrench [fx, fy, mz]."""
    return (screw6[0], screw6[1], screw6[5])


@dataclass(frozen=True)
class JointType:
    """One row of the joint table.

    ``freedoms``, ``constraints`` and ``locks`` take
    ``(point, axis, axes, pitch, unit=...)`` and return a list of
    ``(name, 6-tuple)``: twists for freedoms, wrenches for the others, all at the
    world origin. ``planar`` is None for types that have no planar form; else
    the names of the spatial constraints kept in a planar file, whose wrenches
    are projected with :func:`project_planar`.
    """

    name: str
    alias: str
    dof: int
    keys: tuple          # geometry keys, spatial (required)
    optional: tuple      # geometry keys, spatial (optional)
    planar_keys: tuple | None   # required keys in a planar file (None: not planar)
    planar_optional: tuple
    freedoms: Callable
    constraints: Callable
    locks: Callable
    planar: tuple | None = None        # names of constraints kept in planar files
    planar_freedoms: tuple | None = None  # names of freedoms kept in planar files

    @property
    def n_constraints(self) -> int:
        return 6 - self.dof

    @property
    def n_constraints_planar(self) -> int | None:
        """Constraints of the joint in a planar file: 3 minus its planar freedoms
        (a planar prismatic joint removes 2: the force normal to the slide and the
        moment; None for types with no planar form).

        >>> JOINT_TYPES["prismatic"].n_constraints_planar, JOINT_TYPES["revolute"].n_constraints_planar
        (2, 2)
        """
        return None if self.planar is None else 3 - len(self.planar_freedoms)


# -- the table -----------------------------------------------------------------

def _R_free(P, a, axes, h, unit):
    return [("rotation about axis", _rotation(a, P))]


def _R_cons(P, a, axes, h, unit):
    u, w, nu, nw = _perp(a, unit)
    return _forces_xyz(P) + [(f"moment about {nu}", _moment(u)),
                             (f"moment about {nw}", _moment(w))]


def _R_lock(P, a, axes, h, unit):
    return [("lock: moment about axis", _moment(a))]


def _P_free(P, a, axes, h, unit):
    return [("translation along axis", _translation(a))]


def _P_cons(P, a, axes, h, unit):
    u, w, nu, nw = _perp(a, unit)
    return [(f"force along {nu}", _force(u, P)),
            (f"force along {nw}", _force(w, P))] + _moments_xyz()


def _P_lock(P, a, axes, h, unit):
    return [("lock: force along axis", _force(a, P))]


def _H_free(P, a, axes, h, unit):
    v = cross(P, a)
    return [("screw motion about axis", tuple(v[k] + h * a[k] for k in range(3)) + tuple(a))]


def _H_cons(P, a, axes, h, unit):
    u, w, nu, nw = _perp(a, unit)
    m = cross(P, a)
    coupled = tuple(a) + tuple(m[k] - h * a[k] for k in range(3))
    return [(f"force along {nu}", _force(u, P)),
            (f"force along {nw}", _force(w, P)),
            (f"moment about {nu}", _moment(u)),
            (f"moment about {nw}", _moment(w)),
            ("force along axis with moment -pitch about it", coupled)]


def _C_free(P, a, axes, h, unit):
    return _R_free(P, a, axes, h, unit) + _P_free(P, a, axes, h, unit)


def _C_cons(P, a, axes, h, unit):
    u, w, nu, nw = _perp(a, unit)
    return [(f"force along {nu}", _force(u, P)),
            (f"force along {nw}", _force(w, P)),
            (f"moment about {nu}", _moment(u)),
            (f"moment about {nw}", _moment(w))]


def _C_lock(P, a, axes, h, unit):
    return _R_lock(P, a, axes, h, unit) + _P_lock(P, a, axes, h, unit)


def _U_free(P, a, axes, h, unit):
    a1, a2 = axes
    return [("rotation about parent axis", _rotation(a1, P)),
            ("rotation about child axis", _rotation(a2, P))]


def _U_cons(P, a, axes, h, unit):
    a1, a2 = axes
    n = unit(cross(a1, a2))
    return _forces_xyz(P) + [(f"moment about {_name(n)}", _moment(n))]


def _U_lock(P, a, axes, h, unit):
    a1, a2 = axes
    return [("lock: moment about parent axis", _moment(a1)),
            ("lock: moment about child axis", _moment(a2))]


def _S_free(P, a, axes, h, unit):
    return [(f"rotation about {n}", _rotation(e, P)) for n, e in zip("xyz", (X, Y, Z))]


def _S_cons(P, a, axes, h, unit):
    return _forces_xyz(P)


def _S_lock(P, a, axes, h, unit):
    return [(f"lock: {n}", w) for n, w in _moments_xyz()]


def _E_free(P, a, axes, h, unit):
    u, w, nu, nw = _perp(a, unit)
    return [(f"translation along {nu}", _translation(u)),
            (f"translation along {nw}", _translation(w)),
            ("rotation about normal", _rotation(a, P))]


def _E_cons(P, a, axes, h, unit):
    u, w, nu, nw = _perp(a, unit)
    return [("force along normal", _force(a, P)),
            (f"moment about {nu}", _moment(u)),
            (f"moment about {nw}", _moment(w))]


def _E_lock(P, a, axes, h, unit):
    u, w, nu, nw = _perp(a, unit)
    return [(f"lock: force along {nu}", _force(u, P)),
            (f"lock: force along {nw}", _force(w, P)),
            ("lock: moment about normal", _moment(a))]


def _F_free(P, a, axes, h, unit):
    return []


def _F_cons(P, a, axes, h, unit):
    return _forces_xyz(P if P is not None else ORIGIN) + _moments_xyz()


def _planar_P_cons(P, a, axes, h, unit):
    # Planar prismatic: the force normal to the slide, in the plane, and the moment.
    t = unit((-a[1], a[0], 0))
    return [(f"force along {_name(t)}", _force(t, P)), ("moment about z", _moment(Z))]


JOINT_TYPES: dict[str, JointType] = {}


def _add(jt: JointType):
    JOINT_TYPES[jt.name] = jt


_add(JointType("revolute", "R", 1, ("point", "axis"), (), ("point",), (),
               _R_free, _R_cons, _R_lock,
               planar=("force along x", "force along y"),
               planar_freedoms=("rotation about axis",)))
_add(JointType("prismatic", "P", 1, ("axis",), ("point",), ("axis",), ("point",),
               _P_free, _P_cons, _P_lock, planar=("*planar-prismatic*",),
               planar_freedoms=("translation along axis",)))
_add(JointType("helical", "H", 1, ("point", "axis", "pitch"), (), None, (),
               _H_free, _H_cons, _R_lock))
_add(JointType("cylindrical", "C", 2, ("point", "axis"), (), None, (),
               _C_free, _C_cons, _C_lock))
_add(JointType("universal", "U", 2, ("point", "axes"), (), None, (),
               _U_free, _U_cons, _U_lock))
_add(JointType("spherical", "S", 3, ("point",), (), None, (),
               _S_free, _S_cons, _S_lock))
_add(JointType("planar", "E", 3, ("point", "axis"), (), None, (),
               _E_free, _E_cons, _E_lock))
_add(JointType("fixed", "F", 0, (), ("point",), (), ("point",),
               _F_free, _F_cons, _F_free,
               planar=("force along x", "force along y", "moment about z"),
               planar_freedoms=()))

ALIASES = {jt.alias.lower(): jt.name for jt in JOINT_TYPES.values()}
ALIASES.update({jt.name: jt.name for jt in JOINT_TYPES.values()})
ALIASES.update({"weld": "fixed", "ball": "spherical", "hinge": "revolute", "slider": "prismatic"})


def canonical_type(name: str) -> str | None:
    """The canonical joint type for a name or alias (case-insensitive), or None.

    >>> canonical_type("R"), canonical_type("Spherical"), canonical_type("Q")
    ('revolute', 'spherical', None)
    """
    if not isinstance(name, str):
        return None
    return ALIASES.get(name.strip().lower())


def joint_rows(jt: JointType, P, a, axes, h, locked: bool, planar: bool, unit):
    """The named constraint rows of one joint (its constraints, then its locks
    when locked): a list of ``(name, wrench)``, wrenches 6-tuples (spatial) or
    3-tuples (planar), at the world origin.

    >>> [n for n, _ in joint_rows(JOINT_TYPES["revolute"], (0, 0, 0), (0, 0, 1), None, 0,
    ...                           True, True, _id)]
    ['force along x', 'force along y', 'lock: moment about axis']
    """
    if planar:
        if jt.name == "prismatic":
            rows = _planar_P_cons(P, a, axes, h, unit)
        else:
            keep = set(jt.planar)
            rows = [r for r in jt.constraints(P, a, axes, h, unit) if r[0] in keep]
        if locked:
            rows += jt.locks(P, a, axes, h, unit)
        return [(n, project_planar(w)) for n, w in rows]
    rows = jt.constraints(P, a, axes, h, unit)
    if locked:
        rows += jt.locks(P, a, axes, h, unit)
    return rows


def joint_freedoms(jt: JointType, P, a, axes, h, planar: bool, unit):
    """The named freedom twists of one joint (FORMAT.md order), 6-tuples or
    planar 3-tuples, at the world origin."""
    rows = jt.freedoms(P, a, axes, h, unit)
    if planar:
        return [(n, project_planar(t)) for n, t in rows]
    return rows
