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
  them -- checked: the carried wrench must be such a force and moment; the
  slides across the hinges and the planar joints on their plane belong to the
  chain (a slider-crank in space is a planar loop of three hinges *and* its
  slide), and the cause names them; also contact normals that are parallel,
  checked the same way, and parallel lines of force carried (a
  parallelogram's links, a 3-RPR with parallel locked legs);
- ``concurrent``: axes (or contact normals, or the lines of the forces carried)
  through one point carry forces through it -- checked: the carried wrench is
  a force through that point, and there are more lines than forces through one
  point can span (a 3-RPR whose three locked legs meet at one point: the
  platform turns about it); ``coplanar`` when those lines also lie in one plane;
- ``collinear``: the joints' points (pivots, ball centres, point contacts) on
  one line, with the carried force along that line (a four-bar at its change
  point, or folded flat with pivots coinciding; two hard fingers squeezing):
  three or more points, at least two of them distinct (the line must be fixed);
  in space also the revolute axes that line crosses, where that is a
  coincidence (through b centres across a axes from 2b + a ≥ 5, or parallel
  axes in one plane: an RSSR whose coupler line crosses both hinge axes, the
  six axes of a line-symmetric Bricard linkage);
- ``perpendicular``: three or more hinge axes, not all parallel, whose
  directions lie in one plane, the carried wrench a pure moment about its
  normal n, which every hinge resists (a moment across its axis): a spherical
  four-bar folded flat, its axes in one plane;
- ``in_plane``: four or more lines of force carried, in space, all in one
  plane: forces in a plane span only 3 directions (a flat Gough–Stewart
  platform);
- ``couples``: four lines of force carried in two pairs of parallel lines whose
  planes are parallel: the two pairs hold the couple about that normal twice
  (the rod pairs of a Delta robot's parallelograms in parallel planes);
- ``meet_line``: contact normals that all meet one line or are parallel to
  it, so none resists the rotation about that line [PT §28.3]; also five or
  more lines of force carried that all meet one line, or all run across one
  direction (a Gough–Stewart platform whose legs meet one line [Merlet 1989]);
- ``bennett``: the Bennett 4R [Bennett 1903; Baker 1979];
- ``locked``: locked joints among the sources (rigid connections), said only
  when no pattern above explains the dependency, beside ``special``;
- ``spherical_pair``: two spherical joints between the same two bodies (MuJoCo's two
  ``connect`` equalities for one hinge) leave a revolute's five equations, so one of
  their six repeats: both hold the force along the line through their centres;
- ``coupling``: a joint-rate coupling (URDF ``mimic``, MJCF equality ``joint``) that the
  other constraints already imply at this configuration;
- ``special``: none of these; the carried wrench is said instead.

All geometric comparisons use :data:`mobility.tolerances.GEOMETRY` through the
predicates of :mod:`mobility.tolerances`, at the model's length scale. A line or a
point in a cause is named by the points of the cause's own members
(:meth:`mobility.words.NamedPoints.among`), never by a point that only happens
to lie on it.

References
----------
.. [H] K. H. Hunt, *Kinematic Geometry of Mechanisms*, Oxford 1978, §12
   (overconstrained linkages and the screw systems of their loops).
.. [PT] D. Prattichizzo, J. C. Trinkle, "Grasping", Springer Handbook of
   Robotics, 2008, §28.3 (concurrent normals in form closure).
.. [Merlet 1989] J.-P. Merlet, "Singular configurations of parallel manipulators
   and Grassmann geometry", Int. J. Robot. Res. 8(5) (1989) 45–56.
.. [GMR] G. Gogu, "Mobility of mechanisms: a critical review", Mech. Mach.
   Theory 40 (2005): the count as a lower bound on redundancy.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mobility.linalg import null_space, numeric_rank
from mobility.tolerances import GEOMETRY, axis_groups, coincident, lines_cross, on_line, parallel, same_value
from mobility.screws import twist_screw, wrench_screw
from mobility.vectors import cross3
from mobility.words import (describe_direction, describe_line, describe_wrench, format_vector, join_names,
                            join_some)

__all__ = ["Cause", "CAUSE_KINDS", "causes_of", "count_cause", "near_pattern", "bennett_parameters",
           "describe_point", "lines_meet"]

CAUSE_KINDS = ("count", "repeated", "coaxial", "parallel", "concurrent", "collinear", "coplanar",
               "in_plane", "perpendicular", "couples", "meet_line", "bennett", "locked", "spherical_pair",
               "coupling", "special")

_AXIAL = ("revolute", "helical", "cylindrical")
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


def _moment_about(w, n, L) -> bool:
    """The wrench is a pure moment about the direction n (no force)."""
    u = _unit(w, L)
    return bool(np.linalg.norm(u[:3]) <= GEOMETRY and np.linalg.norm(cross3(u[3:], n)) <= GEOMETRY * np.linalg.norm(n))


def lines_meet(points, dirs, L) -> np.ndarray | None:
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


def causes_of(model, carried, point_names, row_wrenches=None, tol=GEOMETRY, screws=None,
              near=None) -> list:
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
        The block's doubt threshold (:func:`mobility.tolerances.doubt_threshold`):
        the Bennett pattern is recognised within it, as the rank decision was.
    screws : list of Screw, optional
        The carried wrenches' screws (:func:`mobility.screws.wrench_screw`),
        when the caller has them.
    near : (centre, size), optional
        The mechanism's centre and size, for the words of a wrench
        (:func:`mobility.words.describe_wrench`).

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

    # the same joint twice between the same bodies (the earlier joints of one type between
    # the same two bodies, in order)
    alike: dict = {}
    for j in js:
        key = (frozenset((j.parent, j.child)), j.type)
        earlier = alike.setdefault(key, [])
        for other in earlier:
            same_point = (j.point is None and other.point is None) or (
                j.point is not None and other.point is not None and coincident(j.point, other.point, L))
            same_axis = (j.axis is None and other.axis is None) or (
                j.axis is not None and other.axis is not None and parallel(j.axis, other.axis))
            if same_point and same_axis:
                out.append(Cause("repeated", (other.name, j.name),
                                 f"{j.name} repeats {other.name}: the same {j.type} joint between the "
                                 "same bodies"))
        earlier.append(j)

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

    free = [j for j in js if not j.locked]
    axial = _axis_causes(free, wrench_of, L, point_names) if not model.planar else []
    out += axial
    if screws is None:
        screws = [wrench_screw(w) for _, w in carried]
    # a force that every hinge resists crosses every axis: worth saying only where no axis
    # pattern already says why the hinges' twists are dependent (coaxial, parallel, concurrent)
    out += _collinear_causes(js, cs, carried, screws, L, point_names, model.planar, crossing=not axial)
    out += _contact_causes(cs, wrench_of, L, point_names, model.planar, row_wrenches, out)
    if not model.planar and not out and len(js) == 4 and all(j.type == "revolute" and not j.locked
                                                             for j in js):
        b = _bennett(js, L, max(tol, GEOMETRY))
        if b:
            out.append(b)
    if not out:
        out += _force_line_causes(carried, screws, L, point_names, model.planar)
    if out:
        return out
    # no pattern: say which joints are rigid connections, and what repeats
    locked = [j for j in js if j.locked]
    if locked:
        out.append(Cause("locked", tuple(j.name for j in locked),
                         f"{join_names(j.name for j in locked)} "
                         f"{'is' if len(locked) == 1 else 'are'} locked: a locked joint is a rigid "
                         "connection that carries every component of the wrench"))
    kinds = sorted({j.type for j in js} | {c.model for c in cs})
    what = "; ".join(f"{join_names(srcs)} carr{'y' if len(srcs) > 1 else 'ies'} "
                     + describe_wrench(w, point_names=point_names.among(srcs), planar=model.planar, near=near)
                     for srcs, w in carried)
    out.append(Cause("special", tuple(sources),
                     f"special geometry of {join_names(sources)} ({', '.join(kinds)}) at this "
                     f"configuration: no parallel, coaxial, concurrent or collinear pattern "
                     f"explains it; what repeats is this: {what}"))
    return out


def _line_pattern(points, dirs, L, planar):
    """What a set of lines (p_k, d_k) has in common, if anything: ``("parallel",
    None, span)`` (through one point at infinity), ``("concurrent", x, span)``
    through x, or ``("coplanar", x, 2)`` through x and in one plane; ``span`` the
    number of directions that forces on such lines can span [H §12]: through
    one point 3 (in one plane, or in a planar model, 2); parallel 3 (in one
    plane, or planar, 2). None when the lines share neither a point nor a
    direction."""
    dirs = [np.asarray(d, dtype=float) for d in dirs]
    if all(parallel(dirs[0], d) for d in dirs[1:]):
        spread = [dirs[0] / np.linalg.norm(dirs[0])] + [(np.asarray(p) - points[0]) / L for p in points[1:]]
        flat = planar or numeric_rank(np.array(spread), GEOMETRY).rank <= 2
        return "parallel", None, 2 if flat else 3
    x = lines_meet(points, dirs, L)
    if x is None:
        return None
    if planar:
        return "concurrent", x, 2
    if numeric_rank(np.array(dirs), GEOMETRY).rank == 2:
        return "coplanar", x, 2
    return "concurrent", x, 3


def _force_line_causes(carried, screws, L, point_names, planar) -> list:
    """Lines of force carried that meet at one point or are parallel (meet at a
    point at infinity): more such lines than the directions their forces can
    span (:func:`_line_pattern`) must balance one another, whatever the members
    that carry them (a planar 3-RPR whose three leg lines meet at one point, a
    parallelogram's links). Each carried wrench must be a force."""
    if len(carried) < 2 or any(s.kind != "force" for s in screws):
        return []
    members = tuple(n for srcs, _ in carried for n in srcs)
    parts = [join_names(srcs) for srcs, _ in carried]
    by = "by " + "; by ".join(parts[:-1]) + "; and by " + parts[-1]
    n = len(carried)
    got = _line_pattern([s.point for s in screws], [s.direction for s in screws], L, planar)
    if got is None or n <= got[2]:
        if planar:
            return []
        return (_couples(carried, screws, L, members)
                or _line_complex(screws, L, point_names.among(members), members, by, n))
    kind, x, span = got
    where = "in the plane" if planar else ("in one plane" if span == 2 else "")
    if kind == "parallel":
        d = describe_direction(screws[0].direction, planar=planar)
        text = (f"the lines of force carried {by} are parallel (along {d}"
                f"{'' if planar or span == 3 else ', in one plane'}): forces on parallel lines "
                f"{where + ' ' if where else ''}span only {span} directions, so these {n} repeat "
                "one another (parallel links, as in a parallelogram)")
    else:
        at = describe_point(x, point_names.among(members), planar)
        turn = "a turn about that point" if planar else "a rotation about any line through that point"
        text = (f"the lines of force carried {by} meet at one point {at}"
                f"{' and lie in one plane' if kind == 'coplanar' else ''}: forces through one point "
                f"{where + ' ' if where else ''}span only {span} directions, so these {n} balance "
                f"one another, and none of them resists {turn}")
    return [Cause(kind, members, text)]


def _couples(carried, screws, L, members) -> list:
    """Four lines of force carried in two pairs of parallel lines (the pairs in two
    directions) whose planes are parallel: each pair resists only a force along it
    and the couple about the normal of its plane, so the two pairs hold that one
    couple twice (a Delta robot, arms held, whose rod pairs lie in parallel planes)."""
    if len(carried) != 4:
        return []
    d = [s.direction for s in screws]
    p = [np.asarray(s.point, dtype=float) for s in screws]
    for (i, j), (k, m) in (((0, 1), (2, 3)), ((0, 2), (1, 3)), ((0, 3), (1, 2))):
        if not (parallel(d[i], d[j]) and parallel(d[k], d[m])) or parallel(d[i], d[k]):
            continue
        n1, n2 = cross3(d[i], (p[j] - p[i]) / L), cross3(d[k], (p[m] - p[k]) / L)
        if min(np.linalg.norm(n1), np.linalg.norm(n2)) <= GEOMETRY or not parallel(n1, n2):
            continue
        n = n1 if n1[int(np.argmax(np.abs(n1)))] > 0 else -n1  # a plane's normal has no sign
        a = describe_direction(n)
        one, two = (join_names(carried[i][0]), join_names(carried[j][0])), \
            (join_names(carried[k][0]), join_names(carried[m][0]))
        return [Cause("couples", members,
                      f"the lines of force carried are parallel in two pairs ({one[0]} with {one[1]}; "
                      f"{two[0]} with {two[1]}) whose planes are parallel (across {a}): two parallel "
                      f"lines resist only a force along them and the couple about the normal of their "
                      f"plane, so the two pairs hold the couple about {a} twice")]
    return []


def _line_complex(screws, L, point_names, members, by, n) -> list:
    """Lines of force carried (in space) that all lie in one plane (forces in a plane
    span 3 directions), or, five or more of them, all meet one line or all run
    across one direction: the twist T reciprocal to every one of them
    (d_k·v + (p_k × d_k)·ω = 0, one row a line) is then a rotation about that line
    or a translation along that direction, which none of them resists — Merlet's
    singularities of a Gough–Stewart platform whose legs meet one line [Merlet
    1989]. Four lines always have a common transversal, so from five on."""
    R = np.array([np.concatenate([cross3(np.asarray(s.point, dtype=float) / L, s.direction), s.direction])
                  for s in screws])
    R /= np.linalg.norm(R, axis=1)[:, None]
    rank = numeric_rank(R, GEOMETRY).rank
    if rank == 3 and n > 3:
        # three independent lines of a plane span its forces: is every line in one plane?
        D = np.array([s.direction for s in screws])
        normal = np.linalg.svd(D)[2][-1]
        if numeric_rank(D, GEOMETRY).rank == 2 and all(
                abs(float((np.asarray(s.point, dtype=float) - screws[0].point) @ normal)) <= GEOMETRY * L
                for s in screws[1:]):
            return [Cause("in_plane", members,
                          f"the lines of force carried {by} lie in one plane (its normal along "
                          f"{describe_direction(normal)}): forces in one plane span only 3 directions, so "
                          f"these {n} repeat one another, and none of them resists the motions out of "
                          "that plane")]
        return []
    if n < 5 or rank != 5:
        return []
    T = np.linalg.svd(R)[2][-1]  # (ω, v/L): the one twist none of them resists
    om, v = T[:3], T[3:] * L
    no = float(np.linalg.norm(om))
    if no <= GEOMETRY:  # a translation along v
        d = describe_direction(v if v[int(np.argmax(np.abs(v)))] > 0 else -v)
        text = (f"the lines of force carried {by} all run across {d}: none of them resists the "
                f"translation along {d}, so forces on them span at most 5 directions and these {n} "
                "repeat one another")
    elif abs(float(om @ v)) / no ** 2 <= GEOMETRY * L:  # pitch 0: a rotation about a line
        axis = om if om[int(np.argmax(np.abs(om)))] > 0 else -om  # a line has no sign
        line = describe_line(cross3(om, v) / no ** 2, axis, point_names)
        text = (f"the lines of force carried {by} all meet one line, {line}: none of them resists "
                f"the rotation about it, so forces on them span at most 5 directions and these {n} "
                "repeat one another")
    else:  # a general linear complex: what six lines in general position do not share
        return []
    return [Cause("meet_line", members, text)]


def _axis_causes(free, wrench_of, L, point_names) -> list:
    """Coaxial pairs, classes of parallel hinges (with the slides and planar
    joints that keep their plane), concurrent axes, each checked."""
    out: list[Cause] = []
    ax = [j for j in free if j.type in _AXIAL and j.axis is not None and j.point is not None]
    if len(ax) < 2:
        return out
    # coaxial: two axes on one line allow the same rotation twice
    lines = axis_groups(ax, L, True)
    for g in lines:
        if len(g) < 2:
            continue
        names = join_names(j.name for j in g)
        line = describe_line(g[0].point, g[0].axis, point_names.among(j.name for j in g))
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
    classes = axis_groups(ax, L, False)
    good = [g for g in classes if len(g) >= 2
            and all(_force_along_moment_across(wrench_of[j.name], g[0].axis, L) for j in g)]
    keepers = _plane_keepers(free, good, wrench_of, L)
    members = [g + k for g, k in zip(good, keepers)]
    if len(good) == 1 and len(members[0]) == len(free):
        g, k = good[0], keepers[0]
        a = describe_direction(g[0].axis)
        out.append(Cause("parallel", tuple(j.name for j in members[0]),
                         f"the axes of {join_names(j.name for j in g)} are parallel (along {a})"
                         f"{_keepers_words(k)}: the loop moves in a plane, so the force along {a} and "
                         "the moments about directions across it are repeated around the loop"))
    elif good:
        parts = "; ".join(f"{join_names(j.name for j in g)} along {describe_direction(g[0].axis)}"
                          f"{_keepers_words(k)}" for g, k in zip(good, keepers))
        out.append(Cause("parallel", tuple(j.name for m in members for j in m),
                         f"the hinges of each chain are parallel ({parts}): a chain of parallel "
                         "hinges resists the force along them and every moment across them, so "
                         + ("each of these chains resists the wrench carried, and it is resisted "
                            "more than once" if len(good) > 1 else
                            "that chain resists the wrench carried")))
    if out:
        return out
    # concurrent axes, checked: the carried wrench is a force through the point
    x = lines_meet([j.point for j in ax], [j.axis for j in ax], L)
    if x is not None and all(_force_through(wrench_of[j.name], x, L) for j in ax):
        where = describe_point(x, point_names.among(j.name for j in ax))
        out.append(Cause("concurrent", tuple(j.name for j in ax),
                         f"the axes of {join_names(j.name for j in ax)} meet at one point {where}: "
                         "the loop is spherical, so a force through that point is resisted by every "
                         "joint around it"))
    # axes whose directions lie in one plane (not all parallel), checked: the carried wrench is
    # a pure moment about its normal, which every hinge resists (a moment across its axis)
    if not out and len(ax) >= 3:
        D = np.array([np.asarray(j.axis, dtype=float) / np.linalg.norm(j.axis) for j in ax])
        if numeric_rank(D, GEOMETRY).rank == 2:
            n = np.linalg.svd(D)[2][-1]
            if all(_moment_about(wrench_of[j.name], n, L) for j in ax):
                d = describe_direction(n)
                out.append(Cause("perpendicular", tuple(j.name for j in ax),
                                 f"the axes of {join_names(j.name for j in ax)} all run across {d} (their "
                                 f"directions lie in one plane): each hinge resists a moment across its "
                                 f"axis, so the moment about {d} is resisted by every one of them"))
    # parallel slides
    ps = [j for j in free if j.type == "prismatic"]
    if len(ps) >= 2 and all(parallel(ps[0].axis, j.axis) for j in ps[1:]):
        out.append(Cause("parallel", tuple(j.name for j in ps),
                         f"the slides of {join_names(j.name for j in ps)} are parallel"))
    return out


def _plane_keepers(free, classes, wrench_of, L) -> list:
    """For each class of parallel hinges (axis a), the other joints that keep its
    plane: slides across a and planar joints whose normal is a. Each resists the
    force along a and every moment across a, as a hinge along a does, which is
    checked against the wrench it carries; a slide across two classes' axes goes
    with the class it shares a body with (the first, if none or several)."""
    out: list = [[] for _ in classes]
    for j in free:
        if j.axis is None or j.type not in ("prismatic", "planar"):
            continue
        fits = [k for k, g in enumerate(classes)
                if (parallel(j.axis, g[0].axis) if j.type == "planar" else
                    abs(float(np.dot(j.axis, g[0].axis))) <= GEOMETRY * np.linalg.norm(j.axis))
                and _force_along_moment_across(wrench_of[j.name], g[0].axis, L)]
        near = [k for k in fits if any({j.parent, j.child} & {h.parent, h.child} for h in classes[k])]
        pick = (near if len(near) == 1 else fits)[:1]
        for k in pick:
            out[k].append(j)
    return out


def _keepers_words(keepers) -> str:
    """``" and the slide of S runs across them (along x)"``: the joints of
    :func:`_plane_keepers` in words."""
    parts = []
    slides = [j for j in keepers if j.type == "prismatic"]
    planes = [j for j in keepers if j.type == "planar"]
    if slides:
        dirs = ", ".join(describe_direction(j.axis) for j in slides)
        one = len(slides) == 1
        parts.append(f"the slide{'' if one else 's'} of {join_names(j.name for j in slides)} "
                     f"run{'s' if one else ''} across them (along {dirs})")
    if planes:
        parts.append(f"the planar joint{'' if len(planes) == 1 else 's'} "
                     f"{join_names(j.name for j in planes)} keep{'s' if len(planes) == 1 else ''} "
                     "their plane")
    return "".join(f" and {p}" for p in parts)


def describe_point(x, point_names, planar: bool = False) -> str:
    """A point by the names sitting at it, else by its coordinates (two in the plane)."""
    at = point_names.at(x)
    if len(at) > 1:
        return f"(the common point of {join_some(at)})"
    return f"({at[0]})" if at else format_vector(np.asarray(x)[:2] if planar else x)


def _collinear_causes(js, cs, carried, screws, L, point_names, planar, crossing=True) -> list:
    """Points of pivots / ball centres / point contacts on the carried force's
    line (``screws``: the carried wrenches' screws); in space, with the revolute
    axes that line crosses (a revolute resists any force meeting its axis), where
    that is a coincidence: a line is fixed by 4 numbers, and passing through a
    point costs 2 of them, crossing an axis 1, so a line through b distinct centres
    crossing a distinct axes is one only from 2b + a ≥ 5 (an RSSR whose coupler
    line crosses both hinge axes; the six axes of a Bricard linkage crossing one
    line), or when the axes are parallel (three or more crossed by one line lie
    in one plane: a four-bar folded flat, modelled in space); the axes only when
    ``crossing`` (no axis pattern has already said why the twists are dependent)."""
    out = []
    # the pivots and ball centres that can hold a force through them, as plain floats once
    pivots = [(j.name, tuple(np.asarray(j.point, dtype=float).tolist())) for j in js if not j.locked and j.point is not None and (
        j.type in ("spherical", "universal") or (planar and j.type == "revolute"))]
    hinges = [] if planar or not crossing else [j for j in js if not j.locked and j.type == "revolute"
                                                and j.point is not None and j.axis is not None]
    order = {j.name: k for k, j in enumerate(js)}
    for (srcs, _), s in zip(carried, screws):
        if s.kind != "force":
            continue
        p, d = tuple(s.point.tolist()), tuple(s.direction.tolist())
        balls = [name for name, x in pivots if name in srcs and on_line(x, p, d, L)]
        crossed = [j for j in hinges if j.name in srcs and lines_cross(p, d, j.point, j.axis, L)]
        cont = [c.name for c in cs if c.name in srcs and c.model in _POINT_CONTACTS
                and on_line(c.point, p, d, L)]
        if len(cont) >= 2 and len(point_names.distinct(cont)) >= 2:
            out.append(Cause("collinear", tuple(cont),
                             f"{join_names(cont)} are point contacts: both can push along the line "
                             "through them, so that force is held twice" if len(cont) == 2 else
                             f"{join_names(cont)} are point contacts on one line: each can push "
                             "along it, so that force is held more than once"))
        # two pivots always lie on a line (a bar pinned at both ends): three or more is the
        # pattern, on one line fixed by at least two distinct points (some may coincide, as in
        # a four-bar folded flat; all at one point fix no line)
        groups = point_names.distinct(balls) if len(balls) >= 3 else []
        if len(groups) >= 2 and not crossed:
            kind = "pivots" if planar else "centres"
            same = [g for g in groups if len(g) > 1]
            where = ", ".join(f"{join_names(g)} at {'one point' if k == 0 else 'another'}"
                              for k, g in enumerate(same))
            out.append(Cause("collinear", tuple(balls),
                             f"the {kind} of {join_names(balls)} lie on one line"
                             f"{f' ({where})' if where else ''}, and the force carried "
                             "runs along it: each joint can resist a force through its "
                             f"{kind[:-1]}, so that force is resisted by every bar between them"))
        elif crossed:
            cause = _crossed_axes(balls, crossed, len(point_names.distinct(balls)) if balls else 0,
                                  js, order, L)
            if cause is not None:
                out.append(cause)
    return out


def _crossed_axes(balls, crossed, centres, js, order, L) -> Cause | None:
    """The collinear cause of a force line through the centres of ``balls``
    (``centres`` distinct points) that crosses the revolute axes of ``crossed``,
    when that is a coincidence (:func:`_collinear_causes`); else None."""
    lines = len(axis_groups(crossed, L, coaxial=True))  # coaxial hinges are one line
    parallel_axes = len(axis_groups(crossed)) == 1
    if not (2 * centres + lines >= 5 or (not balls and lines >= 3 and parallel_axes)):
        return None
    names = join_names(j.name for j in crossed)
    held = "a revolute resists any force that meets its axis"
    if balls:
        ball = " or ".join(sorted({j.type for j in js if j.name in balls}))
        lead = (f"the centres of {join_names(balls)} lie on one line that crosses the axes of {names}"
                if len(balls) > 1 else f"a line through the centre of {balls[0]} crosses the axes of {names}")
        held = f"a {ball} joint resists any force through its centre and a revolute any force that meets its axis"
    elif lines >= 5:
        lead = (f"the axes of {names} cross one line (five or more lines in general position have "
                "no line crossing them all)")
    else:
        lead = f"the parallel axes of {names} lie in one plane, and a line in it crosses them all"
    members = tuple(sorted(list(balls) + [j.name for j in crossed], key=order.__getitem__))
    return Cause("collinear", members, f"{lead}; the force carried runs along that line: {held}, so "
                 "that force is resisted by every link between them")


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
    pattern = _line_pattern([np.asarray(c.point, dtype=float) for c in cs], dirs, L, planar) \
        if along_normal else None
    if pattern is not None and pattern[0] == "parallel":
        if all(on_line(c.point, cs[0].point, dirs[0], L) for c in cs[1:]):
            out.append(Cause("collinear", tuple(c.name for c in cs),
                             f"the normals of {names} lie on one line"))
        else:
            span = _span(cs, row_wrenches, L)
            out.append(Cause("parallel", tuple(c.name for c in cs),
                             f"the normals of {names} are parallel (along {describe_direction(dirs[0])}), "
                             "and the forces carried run along them: forces on parallel lines span "
                             f"only {span if span is not None else pattern[2]} directions"))
        return out
    if pattern is not None and all(_force_through(wrench_of[c.name], pattern[1], L) for c in cs):
        kind, x, span = pattern
        where = describe_point(x, point_names.among(c.name for c in cs), planar)
        if kind == "coplanar":
            out.append(Cause("coplanar", tuple(c.name for c in cs),
                             f"the normals of {names} meet at one point {where} and lie in one "
                             "plane: forces through one point in one plane span only 2 directions"))
        else:
            out.append(Cause("concurrent", tuple(c.name for c in cs),
                             f"the normals of {names} meet at one point {where}: forces through "
                             f"one point span only {span} directions"))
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
                    line = describe_line(s.point, s.direction, point_names.among(c.name for c in cs))
                    out.append(Cause("meet_line", tuple(c.name for c in cs),
                                     f"the normals of {names} all meet {line} or are parallel to "
                                     "it: none resists the rotation about that line, so their "
                                     f"{len(W)} forces span only {info.rank} directions"))
                    break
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
    as :func:`mobility.tolerances.same_value`), for hedged verdicts: today the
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
