"""Why constraints are dependent: the common geometric causes, in words.

Given the sources (joints and contacts) that carry one state of self-stress,
look for the classic causes: a duplicated joint, coaxial or parallel axes,
concurrent axes, parallel or concurrent contact normals, point contacts that
can squeeze along the line through them. Each finding is one sentence; when
none fits, say that the dependency comes from special geometry, and the
carried wrench (reported beside it) is the explanation.

References
----------
.. [H] K. H. Hunt, *Kinematic Geometry of Mechanisms*, Oxford 1978, §12
   (overconstrained linkages and the screw systems of their loops).
.. [PT] D. Prattichizzo, J. C. Trinkle, "Grasping", Springer Handbook of
   Robotics, 2008, §28.3 (concurrent normals in form closure).
"""
from __future__ import annotations

import numpy as np

from mobility.screws import describe_direction, wrench_screw

__all__ = ["causes_of"]

_AXIAL = ("revolute", "helical", "cylindrical")


def _names(items) -> str:
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _lines_meet(points, dirs, scale) -> np.ndarray | None:
    """The common point of lines (p_k, d_k), or None if they do not all meet."""
    A = np.zeros((3, 3))
    b = np.zeros(3)
    for p, d in zip(points, dirs):
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ p
    if np.linalg.matrix_rank(A, tol=1e-9) < 3:
        return None
    x = np.linalg.solve(A, b)
    for p, d in zip(points, dirs):
        if np.linalg.norm(np.cross(x - p, d)) > 1e-7 * scale:
            return None
    return x


def _fmt(x) -> str:
    return "(" + ", ".join(f"{v:.4g}" if abs(v) > 1e-12 else "0" for v in x) + ")"


def causes_of(model, sources, row, carried, point_names) -> list[str]:
    """Sentences naming the geometric causes of one dependency.

    Parameters
    ----------
    model : Model
    sources : list[str]
        Joints/contacts that carry the self-stress.
    row : ConstraintRow
        The dependent equation.
    carried : list of (6,) arrays
        The wrenches carried (world units at the origin), one per group.
    point_names : NamedPoints
        Named points, for describing lines.
    """
    joints = {j.name: j for j in model.joints}
    contacts = {c.name: c for c in model.contacts}
    js = [joints[s] for s in sources if s in joints]
    cs = [contacts[s] for s in sources if s in contacts]
    scale = point_names.scale
    out = []

    # 1. the same joint twice between the same bodies
    seen: dict = {}
    for j in js:
        key = (frozenset((j.parent, j.child)), j.type)
        for other in seen.get(key, []):
            same_point = (j.point is None and other.point is None) or (
                j.point is not None and other.point is not None
                and np.linalg.norm(j.point - other.point) <= 1e-9 * scale)
            same_axis = (j.axis is None and other.axis is None) or (
                j.axis is not None and other.axis is not None
                and np.linalg.norm(np.cross(j.axis, other.axis)) <= 1e-9)
            if same_point and same_axis:
                out.append(f"{j.name} repeats {other.name}: the same {j.type} joint between the same bodies")
        seen.setdefault(key, []).append(j)

    # 2. axes of revolute-like joints
    ax = [j for j in js if j.type in _AXIAL and j.axis is not None and j.point is not None]
    if len(ax) >= 2 and not model.planar:
        dirs = [j.axis for j in ax]
        parallel = all(np.linalg.norm(np.cross(dirs[0], d)) <= 1e-9 for d in dirs[1:])
        names = _names(j.name for j in ax)
        if parallel:
            coaxial = all(np.linalg.norm(np.cross(j.point - ax[0].point, dirs[0])) <= 1e-9 * scale
                          for j in ax[1:])
            if coaxial:
                out.append(f"the axes of {names} are coaxial (along {describe_direction(dirs[0])}): "
                           "each can carry the forces and the moments about lines across the common "
                           "axis that the others carry")
            else:
                out.append(f"the axes of {names} are parallel (along {describe_direction(dirs[0])}): "
                           f"the loop moves in a plane, so the force along {describe_direction(dirs[0])} "
                           "and the moments about directions across it are repeated around the loop")
        else:
            x = _lines_meet([j.point for j in ax], dirs, scale)
            if x is not None:
                out.append(f"the axes of {names} meet at one point {_fmt(x)}: the loop is spherical, "
                           "so forces through that point are repeated around it")
    # prismatic joints with parallel slides
    ps = [j for j in js if j.type == "prismatic"]
    if len(ps) >= 2:
        if all(np.linalg.norm(np.cross(ps[0].axis, j.axis)) <= 1e-9 for j in ps[1:]):
            out.append(f"the slides of {_names(j.name for j in ps)} are parallel")

    # 3. contact normals
    if len(cs) >= 2:
        dirs = [c.normal for c in cs]
        names = _names(c.name for c in cs)
        if all(np.linalg.norm(np.cross(dirs[0], d)) <= 1e-9 for d in dirs[1:]):
            if all(np.linalg.norm(np.cross(c.point - cs[0].point, dirs[0])) <= 1e-9 * scale for c in cs[1:]):
                out.append(f"the normals of {names} lie on one line")
            else:
                out.append(f"the normals of {names} are parallel")
        else:
            x = _lines_meet([c.point for c in cs], dirs, scale)
            if x is not None:
                out.append(f"the normals of {names} meet at one point {_fmt(x)}")
        # point contacts squeezing along the line through them
        for w in carried:
            s = wrench_screw(w)
            if s.kind != "force":
                continue
            on = [c.name for c in cs if c.model != "frictionless"
                  and np.linalg.norm(np.cross(c.point - s.point, s.direction)) <= 1e-7 * scale]
            if len(on) >= 2:
                out.append(f"{_names(on)} are point contacts: both can push along the line through "
                           "them, so that force is held twice")

    # 4. a Bennett loop: four revolutes, opposite links and twists equal, a/sin α = b/sin β
    if not model.planar and len(js) == 4 and all(j.type == "revolute" for j in js) and not out:
        b = _bennett(js, scale)
        if b:
            out.append(b)
    # 5. parallel carried forces (parallel links: parallelograms)
    forces = [wrench_screw(w) for w in carried]
    if len(forces) >= 2 and not cs and all(f.kind == "force" for f in forces):
        d0 = forces[0].direction
        if all(np.linalg.norm(np.cross(d0, f.direction)) <= 1e-9 for f in forces[1:]):
            out.append(f"the {len(forces)} lines of force carried are parallel (along {describe_direction(d0)}): "
                       "parallel links, as in a parallelogram, repeat each other's constraint")

    if not out:
        kinds = sorted({j.type for j in js} | {c.model for c in cs})
        out.append(f"special geometry of {_names(sources)} ({', '.join(kinds)}) at this configuration: "
                   "no parallel, coaxial or concurrent pattern explains it; the carried wrench does")
    return out


def _loop_order(js):
    """The joints of a single loop in cyclic order (consecutive ones share a body)."""
    order = [js[0]]
    rest = list(js[1:])
    while rest:
        last = order[-1]
        nxt = next((j for j in rest if {j.parent, j.child} & {last.parent, last.child}
                    and (len(order) < 2 or not ({j.parent, j.child} >= {last.parent, last.child}))), None)
        if nxt is None:
            return None
        order.append(nxt)
        rest.remove(nxt)
    return order


def _bennett(js, scale) -> str | None:
    """A sentence when four revolutes form a Bennett linkage [Bennett 1903;
    Baker, Mech. Mach. Theory 14 (1979)]: a₁ = a₃, a₂ = a₄, α₁ = α₃, α₂ = α₄ and
    a₁/sin α₁ = a₂/sin α₂."""
    loop = _loop_order(js)
    if loop is None:
        return None
    a, s = [], []
    for i in range(4):
        j, k = loop[i], loop[(i + 1) % 4]
        n = np.cross(j.axis, k.axis)
        sn = np.linalg.norm(n)
        if sn < 1e-9:
            return None
        a.append(abs(float((k.point - j.point) @ n)) / sn)
        s.append(sn)
    close = lambda x, y: abs(x - y) <= 1e-6 * max(abs(x), abs(y), 1e-12 * scale)
    if close(a[0], a[2]) and close(a[1], a[3]) and close(s[0], s[2]) and close(s[1], s[3]) \
            and a[0] > 1e-9 * scale and close(a[0] / s[0], a[1] / s[1]):
        names = _names(j.name for j in loop)
        return (f"{names} form a Bennett linkage: opposite links are equal (a = {a[0]:.4g}, b = {a[1]:.4g}), "
                f"opposite twists are equal, and a/sin α = b/sin β = {a[0] / s[0]:.4g}: the one spatial "
                "4R loop that moves, with three dependent equations")
    return None
