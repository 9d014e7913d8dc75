"""Why constraints are dependent: the causes, checked, in words and as data.

A block of the constraint Jacobian (:mod:`mobility.mechanism.constraints`)
with ``m`` equations on ``n`` freedoms has at least ``m − n`` dependent
equations whatever its geometry: those are forced by **counting**. Only the
dependencies beyond that need a geometric reason. For those, each state of
self-stress (the wrenches its sources carry, from
:func:`mobility.mechanism.analysis.analyze`) is tested against the classic
patterns, and a pattern is named only when the wrench it claims to explain is
the one carried:

- ``repeated``: the same joint twice between the same bodies;
- ``coaxial``: two revolute-like axes on one line (a door's two hinges; the
  wrist axes 4 and 6 of a 6R at its singularity): the same rotation twice;
- ``parallel``: a chain of parallel hinges (a planar loop; each limb of a
  Sarrus linkage) carries the force along its hinges and any moment across
  them -- checked: the carried wrench must be such a force and moment; also
  contact normals that are parallel, checked the same way, and parallel lines
  of force carried (a parallelogram's links);
- ``concurrent``: axes (or contact normals) through one point carry forces
  through it -- checked: the carried wrench is a force through that point;
- ``collinear``: the joints' points (pivots, ball centres, point contacts) on
  one line, with the carried force along that line (a four-bar at its change
  point; two hard fingers squeezing);
- ``meet_line``: contact normals that all meet one line or are parallel to
  it, so none resists the rotation about that line [PT §28.3];
- ``bennett``: the Bennett 4R [Bennett 1903; Baker 1979];
- ``locked``: locked joints among the sources (rigid connections);
- ``spherical_pair``: two spherical joints between the same two bodies (MuJoCo's two
  ``connect`` equalities for one hinge) leave a revolute's five equations, so one of
  their six repeats: both hold the force along the line through their centres;
- ``coupling``: a joint-rate coupling (URDF ``mimic``, MJCF equality ``joint``) that the
  other constraints already imply at this configuration;
- ``special``: none of these; the carried wrench is said instead.

All geometric comparisons use :data:`mobility.linalg.GEOMETRY` through the
predicates of :mod:`mobility.linalg`, at the model's length scale.

References
----------
.. [H] K. H. Hunt, *Kinematic Geometry of Mechanisms*, Oxford 1978, §12
   (overconstrained linkages and the screw systems of their loops).
.. [PT] D. Prattichizzo, J. C. Trinkle, "Grasping", Springer Handbook of
   Robotics, 2008, §28.3 (concurrent normals in form closure).
.. [GMR] G. Gogu, "Mobility of mechanisms: a critical review", Mech. Mach.
   Theory 40 (2005): the count as a lower bound on redundancy.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mobility.linalg import GEOMETRY, coincident, cross3, null_space, numeric_rank, on_line, parallel, same_value
from mobility.screws import twist_screw, wrench_screw
from mobility.words import (describe_direction, describe_line, describe_wrench, format_vector, join_names,
                            join_some)

__all__ = ["Cause", "CAUSE_KINDS", "causes_of", "count_cause", "near_pattern"]

CAUSE_KINDS = ("count", "repeated", "coaxial", "parallel", "concurrent", "collinear", "coplanar",
               "meet_line", "bennett", "locked", "spherical_pair", "coupling", "special")

_AXIAL = ("revolute", "helical", "cylindrical")
_POINTLIKE = ("revolute", "spherical", "universal")  # joints passing any force through their point
_POINT_CONTACTS = ("hard_finger", "soft_finger", "point_with_friction")


@dataclass(frozen=True)
class Cause:
    """One reason for a dependency: ``kind`` from :data:`CAUSE_KINDS`,
    ``members`` the joints/contacts it is about, ``text`` the sentence."""

    kind: str
    members: tuple
    text: str

    def to_dict(self) -> dict:
        return {"kind": self.kind, "members": list(self.members), "text": self.text}

    def __str__(self) -> str:
        return self.text


def count_cause(equations: int, freedoms: int, dependent: int, members) -> Cause | None:
    """The dependencies forced by counting in a block of ``equations`` on
    ``freedoms``: at least ``equations − freedoms`` repeat the others whatever
    the geometry (rank ≤ freedoms).

    >>> count_cause(20, 18, 2, ["J1", "J2", "J3", "J4"]).text
    'counting: 20 equations act on 18 freedoms here, so 2 of them must repeat the others whatever the geometry'
    >>> count_cause(6, 6, 1, ["J1"]) is None
    True
    """
    forced = equations - freedoms
    if forced <= 0:
        return None
    beyond = dependent - forced
    text = (f"counting: {equations} equations act on {freedoms} freedoms here, so {forced} of "
            f"them must repeat the others whatever the geometry")
    if beyond > 0:
        text += (f"; the other {beyond} dependenc{'y' if beyond == 1 else 'ies'} "
                 f"come{'s' if beyond == 1 else ''} from the geometry")
    return Cause("count", tuple(members), text)


def _unit(w, L):
    """A wrench [f; m] (world units) made dimensionless and unit: [f; m/L]/|·|."""
    w = np.asarray(w, dtype=float)
    u = np.concatenate([w[:3], w[3:] / L])
    n = np.linalg.norm(u)
    return u / n if n > 0 else u


def _force_through(w, x, L) -> bool:
    """The wrench is a force whose line passes through x (zero moment about x)."""
    u = _unit(w, L)
    f, m = u[:3], u[3:]
    if np.linalg.norm(f) <= GEOMETRY:
        return False
    return bool(np.linalg.norm(m - cross3(np.asarray(x) / L, f)) <= GEOMETRY)


def _force_along_moment_across(w, a, L) -> bool:
    """The wrench is a force along a plus a moment across a (reciprocal to every
    rotation about a line along a, and to no other rotation class)."""
    u = _unit(w, L)
    f, m = u[:3], u[3:]
    a = np.asarray(a, dtype=float) / np.linalg.norm(a)
    return bool(np.linalg.norm(cross3(f, a)) <= GEOMETRY and abs(m @ a) <= GEOMETRY)


def _lines_meet(points, dirs, L) -> np.ndarray | None:
    """The common point of lines (p_k, d_k), or None if they do not all meet."""
    A = np.zeros((3, 3))
    b = np.zeros(3)
    for p, d in zip(points, dirs):
        d = np.asarray(d, dtype=float) / np.linalg.norm(d)
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ p
    if numeric_rank(A, GEOMETRY).rank < 3:
        return None
    x = np.linalg.solve(A, b)
    if all(on_line(x, p, d, L) for p, d in zip(points, dirs)):
        return x
    return None


def causes_of(model, carried, point_names, dependent_row=None, locked_ok=True,
              row_wrenches=None, tol=GEOMETRY, screws=None) -> list:
    """The geometric causes of one dependency beyond the count, each checked
    against the wrench its members carry.

    Parameters
    ----------
    model : Model
    carried : list of (sources, wrench)
        The self-stress: groups of joints/contacts carrying one wrench (world
        units, at the world origin).
    point_names : NamedPoints
    row_wrenches : dict, optional
        Each source's constraint wrenches (world units), for contact patterns.
    tol : float
        The block's doubt threshold (:func:`mobility.linalg.doubt_threshold`):
        the Bennett pattern is recognised within it, as the rank decision was.
    screws : list of Screw, optional
        The carried wrenches' screws (:func:`mobility.screws.wrench_screw`),
        when the caller has them.

    Returns a list of :class:`Cause`, never empty: ``special`` when no pattern
    fits.
    """
    joints = model.joints_by_name
    contacts = model.contacts_by_name
    wrench_of = {s: w for srcs, w in carried for s in srcs}
    sources = list(wrench_of)
    js = [joints[s] for s in sources if s in joints]
    cs = [contacts[s] for s in sources if s in contacts]
    L = point_names.scale
    out: list = []

    # the same joint twice between the same bodies
    for k, j in enumerate(js):
        for other in js[:k]:
            if {j.parent, j.child} != {other.parent, other.child} or j.type != other.type:
                continue
            same_point = (j.point is None and other.point is None) or (
                j.point is not None and other.point is not None and coincident(j.point, other.point, L))
            same_axis = (j.axis is None and other.axis is None) or (
                j.axis is not None and other.axis is not None and parallel(j.axis, other.axis))
            if same_point and same_axis:
                out.append(Cause("repeated", (other.name, j.name),
                                 f"{j.name} repeats {other.name}: the same {j.type} joint between the "
                                 "same bodies"))

    # two spherical joints between the same two bodies (MuJoCo's two connects for a hinge):
    # both hold the force along the line through their centres
    balls: dict = {}
    for j in js:
        if j.type == "spherical":
            balls.setdefault(frozenset((j.parent, j.child)), []).append(j)
    for group in balls.values():
        if len(group) >= 2 and not coincident(group[0].point, group[1].point, L):
            a, b = group[0], group[1]
            out.append(Cause("spherical_pair", (a.name, b.name),
                             f"{a.name} and {b.name} are two spherical joints between {a.parent} and "
                             f"{a.child}: together they leave only the rotation about the line through "
                             "them, a revolute's 5 equations, so of their 6 one repeats (both hold the "
                             "force along that line)"))
    # a joint coupling that the rest of the model already implies
    for cp in model.extra.get("couplings", ()):
        if cp.name in wrench_of:
            out.append(Cause("coupling", (cp.name,),
                             f"the coupling {cp.name} ({cp.describe()}) is implied by the other "
                             "constraints at this configuration: they already tie those two joint rates"))

    locked = [j for j in js if j.locked]
    free = [j for j in js if not j.locked]
    if locked:
        out.append(Cause("locked", tuple(j.name for j in locked),
                         f"{join_names(j.name for j in locked)} "
                         f"{'is' if len(locked) == 1 else 'are'} locked: a locked joint is a rigid "
                         "connection that carries every component of the wrench"))
    if not model.planar:
        out += _axis_causes(free, wrench_of, L, point_names, bool(out))
    if screws is None:
        screws = [wrench_screw(w) for _, w in carried]
    out += _collinear_causes(js, cs, carried, screws, L, point_names, model.planar)
    out += _contact_causes(cs, wrench_of, L, point_names, model.planar, row_wrenches, out)
    if not model.planar and not out and len(js) == 4 and all(j.type == "revolute" and not j.locked
                                                             for j in js):
        b = _bennett(js, L, max(tol, GEOMETRY))
        if b:
            out.append(b)
    # parallel carried forces: parallel links, as in a parallelogram
    forces = [(srcs, sc) for (srcs, _), sc in zip(carried, screws)]
    if not out and len(forces) >= 2 and not cs and all(f.kind == "force" for _, f in forces):
        d0 = forces[0][1].direction
        if all(parallel(d0, f.direction) for _, f in forces[1:]):
            out.append(Cause("parallel", tuple(sources),
                             f"the {len(forces)} lines of force carried are parallel (along "
                             f"{describe_direction(d0)}): parallel links, as in a parallelogram, "
                             "repeat each other's constraint"))
    if not out or all(c.kind == "locked" for c in out):
        kinds = sorted({j.type for j in js} | {c.model for c in cs})
        what = "; ".join(f"{join_names(srcs)} carr{'y' if len(srcs) > 1 else 'ies'} "
                         f"{describe_wrench(w, point_names=point_names)}" for srcs, w in carried)
        out.append(Cause("special", tuple(sources),
                         f"special geometry of {join_names(sources)} ({', '.join(kinds)}) at this "
                         f"configuration: no parallel, coaxial, concurrent or collinear pattern "
                         f"explains it; what repeats is this: {what}"))
    return out


def _axis_causes(free, wrench_of, L, point_names, have) -> list:
    """Coaxial pairs, classes of parallel hinges, concurrent axes, each checked."""
    out: list[Cause] = []
    ax = [j for j in free if j.type in _AXIAL and j.axis is not None and j.point is not None]
    if len(ax) < 2:
        return out
    # coaxial: two axes on one line allow the same rotation twice
    lines: list = []
    for j in ax:
        for g in lines:
            if parallel(g[0].axis, j.axis) and on_line(j.point, g[0].point, g[0].axis, L):
                g.append(j)
                break
        else:
            lines.append([j])
    for g in lines:
        if len(g) < 2:
            continue
        names = join_names(j.name for j in g)
        line = describe_line(g[0].point, g[0].axis, point_names)
        same_bodies = len({frozenset((j.parent, j.child)) for j in g}) == 1
        if same_bodies:
            text = (f"the axes of {names} are coaxial ({line}): each can carry the forces and the "
                    "moments about lines across the common axis that the others carry")
        else:
            text = (f"the axes of {names} are coaxial ({line}): the chain allows the same rotation "
                    "twice, so it has a freedom fewer than it counts and the wrench carried is "
                    "resisted by every joint of the loop")
        out.append(Cause("coaxial", tuple(j.name for j in g), text))
    if out:
        return out
    # parallel classes, each checked against its members' carried wrenches
    classes: list = []
    for j in ax:
        for g in classes:
            if parallel(g[0].axis, j.axis):
                g.append(j)
                break
        else:
            classes.append([j])
    good = [g for g in classes if len(g) >= 2
            and all(_force_along_moment_across(wrench_of[j.name], g[0].axis, L) for j in g)]
    if len(good) == 1 and len(good[0]) == len(ax) and len(ax) == len(free):
        g = good[0]
        a = describe_direction(g[0].axis)
        out.append(Cause("parallel", tuple(j.name for j in g),
                         f"the axes of {join_names(j.name for j in g)} are parallel (along {a}): the "
                         f"loop moves in a plane, so the force along {a} and the moments about "
                         f"directions across it are repeated around the loop"))
    elif good:
        parts = "; ".join(f"{join_names(j.name for j in g)} along {describe_direction(g[0].axis)}"
                          for g in good)
        out.append(Cause("parallel", tuple(j.name for g in good for j in g),
                         f"the hinges of each chain are parallel ({parts}): a chain of parallel "
                         "hinges resists the force along them and every moment across them, so "
                         + ("each of these chains resists the wrench carried, and it is resisted "
                            "more than once" if len(good) > 1 else
                            "that chain resists the wrench carried")))
    if out:
        return out
    # concurrent axes, checked: the carried wrench is a force through the point
    x = _lines_meet([j.point for j in ax], [j.axis for j in ax], L)
    if x is not None and all(_force_through(wrench_of[j.name], x, L) for j in ax):
        where = describe_point(x, point_names)
        out.append(Cause("concurrent", tuple(j.name for j in ax),
                         f"the axes of {join_names(j.name for j in ax)} meet at one point {where}: "
                         "the loop is spherical, so a force through that point is resisted by every "
                         "joint around it"))
    # parallel slides
    ps = [j for j in free if j.type == "prismatic"]
    if len(ps) >= 2 and all(parallel(ps[0].axis, j.axis) for j in ps[1:]):
        out.append(Cause("parallel", tuple(j.name for j in ps),
                         f"the slides of {join_names(j.name for j in ps)} are parallel"))
    return out


def describe_point(x, point_names) -> str:
    """A point by the names sitting at it, else by its coordinates."""
    at = point_names.at(x)
    if len(at) > 1:
        return f"(the common point of {join_some(at)})"
    return f"({at[0]})" if at else format_vector(x)


def _collinear_causes(js, cs, carried, screws, L, point_names, planar) -> list:
    """Points of pivots / ball centres / point contacts on the carried force's
    line (``screws``: the carried wrenches' screws)."""
    out = []
    for (srcs, _), s in zip(carried, screws):
        if s.kind != "force":
            continue
        on = []
        for j in js:
            if j.name in srcs and not j.locked and j.point is not None and (
                    j.type in ("spherical", "universal") or (planar and j.type == "revolute")) \
                    and on_line(j.point, s.point, s.direction, L):
                on.append(j.name)
        cont = [c.name for c in cs if c.name in srcs and c.model in _POINT_CONTACTS
                and on_line(c.point, s.point, s.direction, L)]
        if len(cont) >= 2 and len(point_names.distinct(cont)) >= 2:
            out.append(Cause("collinear", tuple(cont),
                             f"{join_names(cont)} are point contacts: both can push along the line "
                             "through them, so that force is held twice" if len(cont) == 2 else
                             f"{join_names(cont)} are point contacts on one line: each can push "
                             "along it, so that force is held more than once"))
        # two pivots always lie on a line (a bar pinned at both ends): three or more is the pattern
        if len(on) >= 3 and len(point_names.distinct(on)) >= 3:
            kind = "pivots" if planar else "centres"
            out.append(Cause("collinear", tuple(on),
                             f"the {kind} of {join_names(on)} lie on one line, and the force carried "
                             "runs along it: each joint can resist a force through its "
                             f"{kind[:-1]}, so that force is resisted by every bar between them"))
    return out


def _span(cs, row_wrenches, L) -> int | None:
    """How many directions the members' constraint wrenches span."""
    if row_wrenches is None or any(c.name not in row_wrenches for c in cs):
        return None
    return numeric_rank(np.array([_unit(w, L) for c in cs for w in row_wrenches[c.name]]), GEOMETRY).rank


def _contact_causes(cs, wrench_of, L, point_names, planar, row_wrenches, already=()) -> list:
    """Parallel, collinear or concurrent normals carrying forces along them;
    normals that all meet one line."""
    out: list[Cause] = []
    if len(cs) < 2:
        return out
    names = join_names(c.name for c in cs)
    if any(c.kind == "collinear" and set(c.members) == {x.name for x in cs} for c in already):
        return out
    along_normal = all(_force_through(wrench_of[c.name], c.point, L)
                       and parallel(wrench_screw(wrench_of[c.name]).direction, c.normal)
                       for c in cs if np.linalg.norm(wrench_of[c.name][:3]) > 0)
    dirs = [c.normal for c in cs]
    if along_normal and all(parallel(dirs[0], d) for d in dirs[1:]):
        if all(on_line(c.point, cs[0].point, dirs[0], L) for c in cs[1:]):
            out.append(Cause("collinear", tuple(c.name for c in cs),
                             f"the normals of {names} lie on one line"))
        else:
            span = _span(cs, row_wrenches, L)
            out.append(Cause("parallel", tuple(c.name for c in cs),
                             f"the normals of {names} are parallel (along {describe_direction(dirs[0])}), "
                             "and the forces carried run along them: forces on parallel lines span "
                             f"only {span if span is not None else ('2' if planar else '3')} directions"))
        return out
    if along_normal:
        x = _lines_meet([c.point for c in cs], dirs, L) if not planar else _planar_meet(cs, L)
        if x is not None and all(_force_through(wrench_of[c.name], x, L) for c in cs):
            flat = not planar and numeric_rank(np.array(dirs, dtype=float), GEOMETRY).rank == 2
            where = describe_point(x, point_names)
            if flat:
                out.append(Cause("coplanar", tuple(c.name for c in cs),
                                 f"the normals of {names} meet at one point {where} and lie in one "
                                 "plane: forces through one point in one plane span only 2 directions"))
            else:
                out.append(Cause("concurrent", tuple(c.name for c in cs),
                                 f"the normals of {names} meet at one point {where}: forces through "
                                 f"one point span only {'2' if planar else '3'} directions"))
            return out
    # normals meeting one line: the object spins about it
    if row_wrenches is not None and not planar and all(c.model == "frictionless" for c in cs) \
            and len({c.object for c in cs}) == 1:
        W = np.array([_unit(w, L) for c in cs for w in row_wrenches[c.name]])
        info = numeric_rank(W, GEOMETRY)
        if info.rank < 6:
            N = null_space(W, info.rank)  # twists in [v/L; ω] order reciprocal to every normal
            for k in range(N.shape[1]):
                t = N[:, k]
                # t is reciprocal to [f; m/L]: f·t₁ + m·t₂/L = 0, so the twist is [t₁; t₂/L]
                tw = np.concatenate([t[:3], t[3:] / L])
                s = twist_screw(tw)
                if s.kind == "rotation":
                    line = describe_line(s.point, s.direction, point_names)
                    out.append(Cause("meet_line", tuple(c.name for c in cs),
                                     f"the normals of {names} all meet {line} or are parallel to "
                                     "it: none resists the rotation about that line, so their "
                                     f"{len(W)} forces span only {info.rank} directions"))
                    break
    return out


def _planar_meet(cs, L):
    pts = [np.asarray(c.point, dtype=float) for c in cs]
    return _lines_meet(pts, [c.normal for c in cs], L)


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


def bennett_parameters(js, L):
    """(a, sin α) of the four links of a 4R loop in cyclic order, or None."""
    loop = _loop_order(js)
    if loop is None:
        return None
    a, s = [], []
    for i in range(4):
        j, k = loop[i], loop[(i + 1) % 4]
        n = cross3(j.axis, k.axis)
        sn = np.linalg.norm(n)
        if sn <= GEOMETRY:
            return None
        a.append(abs(float((k.point - j.point) @ n)) / sn)
        s.append(sn)
    return loop, a, s


def near_pattern(model, sources, L, tol) -> str | None:
    """The name of the special geometry a block is within ``tol`` of (relative,
    as :func:`mobility.linalg.same_value`), for hedged verdicts: today the
    Bennett linkage."""
    names = set(sources)
    js = [j for j in model.joints if j.name in names]
    if not model.planar and len(js) == 4 and len(names) == 4 \
            and all(j.type == "revolute" and not j.locked for j in js) and _bennett(js, L, tol):
        return "Bennett"
    return None


def _bennett(js, L, tol=GEOMETRY) -> Cause | None:
    """Four revolutes forming a Bennett linkage [Bennett 1903; Baker, Mech.
    Mach. Theory 14 (1979)]: a₁ = a₃, a₂ = a₄, α₁ = α₃, α₂ = α₄ and
    a₁/sin α₁ = a₂/sin α₂."""
    got = bennett_parameters(js, L)
    if got is None:
        return None
    loop, a, s = got
    close = lambda x, y: same_value(x, y, L, tol)
    if close(a[0], a[2]) and close(a[1], a[3]) and same_value(s[0], s[2], tol=tol) \
            and same_value(s[1], s[3], tol=tol) and a[0] > tol * L and close(a[0] / s[0], a[1] / s[1]):
        names = join_names(j.name for j in loop)
        return Cause("bennett", tuple(j.name for j in loop),
                     f"{names} form a Bennett linkage: opposite links are equal (a = {a[0]:.4g}, "
                     f"b = {a[1]:.4g}), opposite twists are equal, and a/sin α = b/sin β = "
                     f"{a[0] / s[0]:.4g}: the one spatial 4R loop that moves")
    return None
