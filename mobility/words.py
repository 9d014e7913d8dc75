"""Words: the one home for the sentences and numbers the reports print.

Maths modules compute; this module turns their numbers into text, so that each
sentence is composed once, from data, by one function here:

- numbers and names (:func:`format_number`, :func:`significant`, :func:`join_names`, …);
- screws in words, for the mechanism reports and the grasp classes
  (:func:`describe_twist`, :func:`describe_wrench`, :func:`describe_line`, :class:`NamedPoints`);
- the grasp closure verdicts (:mod:`mobility.grasp.closure`, :mod:`mobility.grasp.security`)
  get their sentences here where the verdict is computed; the reports
  (:mod:`mobility.grasp.report`) print them.

Numbers
-------
>>> format_number(0.1 + 0.2), format_vector([1, -0.5, 1e-9])
('0.3', '(1, -0.5, 0)')
>>> significant(2 / 3), significant(-1e-13), significant_vector([1, 2.5])
('0.6667', '0', '(1, 2.5)')
>>> plural(1, "contact"), plural(3, "contact"), join_names(["c1", "c2", "c3"])
('1 contact', '3 contacts', 'c1, c2 and c3')

References
----------
.. [H] K. H. Hunt, *Kinematic Geometry of Mechanisms*, Oxford 1978, §§ 2–4 (screws,
   their axes and pitches).
"""
from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np

from mobility.tolerances import GEOMETRY, coincident
from mobility.screws import twist_screw, wrench_screw
from mobility.vectors import cross3

__all__ = [
    "format_number", "format_vector", "significant", "significant_vector", "terms", "plural",
    "join_names", "join_some",
    "describe_direction", "describe_twist", "scene_twist_screw", "describe_wrench", "describe_line",
    "describe_plane_point", "NamedPoints", "FAR_AXIS",
    "form_closure_sentences", "form_closure_failing", "frictional_rank_failing", "frictional_closure_failing",
    "force_closure_failing", "form_closure_reasons", "frictional_closure_reasons",
    "force_closure_reasons", "one_internal_force_words",
]


# -- numbers and names ----------------------------------------------------------

def format_number(x: float, digits: int = 3) -> str:
    """``x`` with at most ``digits`` decimals, trailing zeros dropped; ``0`` below
    half a unit of the last decimal."""
    x = float(x)
    if abs(x) < 0.5 * 10 ** (-digits):
        return "0"
    s = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return s


def format_vector(v: Iterable[float], digits: int = 3) -> str:
    """``(x, y, z)`` of :func:`format_number`\\ s (an array read as plain floats first:
    the same values, formatted without a numpy scalar each)."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    return "(" + ", ".join([format_number(x, digits) for x in v]) + ")"


def significant(x: float, digits: int = 4) -> str:
    """A number for a table: ``0`` for |x| < 1e-12 (relative noise), else up to
    ``digits`` significant digits."""
    x = float(x)
    if abs(x) < 1e-12:
        return "0"
    s = f"{x:.{digits}g}"
    return "0" if s in ("-0", "0") else s


def significant_vector(v: Iterable[float]) -> str:
    """``(x, y, z)`` of :func:`significant`\\ s."""
    return "(" + ", ".join(significant(x) for x in v) + ")"


def terms(vec: Iterable[float], labels: Iterable[str]) -> str:
    """``a = 1, b = 0.5`` (``(none)`` when empty).

    >>> terms([1, 0.5], ["a", "b"]), terms([], [])
    ('a = 1, b = 0.5', '(none)')
    """
    return ", ".join(f"{lab} = {significant(x)}" for lab, x in zip(labels, vec)) or "(none)"


def plural(k: int, word: str) -> str:
    """``1 motion``, ``2 motions``."""
    return f"{k} {word}" + ("" if k == 1 else "s")


def join_names(items: Iterable[str]) -> str:
    """``"A"``, ``"A and B"``, ``"A, B and C"``.

    >>> join_names(["J1", "J2", "J3"])
    'J1, J2 and J3'
    """
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


_NAMED_AT_MOST = 8  # names listed for a line or a point before "and k more"


def join_some(items: Iterable[str], most: int = _NAMED_AT_MOST) -> str:
    """:func:`join_names`, or for more than ``most`` names the first
    ``most − 2`` and how many more (a line through hundreds of named points
    is named by a few of them).

    >>> join_some(["J1", "J2", "J3"])
    'J1, J2 and J3'
    >>> join_some([f"J{i}" for i in range(40)])
    'J0, J1, J2, J3, J4, J5 and 34 more'
    """
    items = list(items)
    if len(items) <= most:
        return join_names(items)
    return ", ".join(items[:most - 2]) + f" and {len(items) - (most - 2)} more"


# -- screws in words: lines and named points ---------------------------------

def describe_direction(d, digits=3, planar: bool = False) -> str:
    """``"x"``, ``"-z"`` for world axes, else the rounded vector (in the plane
    of a planar model, two components).

    >>> describe_direction([0, 0, -1]), describe_direction([0.6, 0.8, 0])
    ('-z', '(0.6, 0.8, 0)')
    >>> describe_direction([0.6, 0.8, 0], planar=True)
    '(0.6, 0.8)'
    """
    x, y, z = d.tolist() if isinstance(d, np.ndarray) and d.dtype == np.float64 else (float(c) for c in d)
    n = math.sqrt(x * x + y * y + z * z)
    u = (x / n, y / n, z / n)
    for k, name in enumerate("xyz"):
        if abs(abs(u[k]) - 1.0) < GEOMETRY:
            return name if u[k] > 0 else "-" + name
    return format_vector(u[:2] if planar else u, digits)


def _pitch(p: float) -> str:
    return f"{p:.3g}"


#: An axis farther than this many times the mechanism's size from its centre makes a
#: rotation "nearly a translation": over the mechanism the velocity's direction then
#: turns by less than 1/FAR_AXIS rad, below the 3 decimals directions are printed with.
FAR_AXIS = 1e3


def describe_twist(twist, at=None, point_names=None, planar: bool = False, near=None) -> str:
    """A twist in words: rotation/translation/screw motion and its axis.

    ``point_names`` maps names to points; an axis through two of them is said
    to pass through them by name. ``near = (centre, size)``: the mechanism's
    centre and size; a rotation about an axis more than :data:`FAR_AXIS` sizes
    from the centre is said to be nearly a translation (along the velocity at the
    centre), its axis and distance given after.

    >>> describe_twist([0, -1, 0, 0, 0, 1])
    'rotation about the axis through (1, 0, 0) along z'
    >>> describe_twist([1e-12, -1, 0, 0, 0, 1])   # pitch 1e-12: a rotation, not "pitch 0"
    'rotation about the axis through (1, 0, 0) along z'
    >>> describe_twist([0, -1, 0, 0, 0, 1], planar=True)
    'counterclockwise rotation about (1, 0)'
    >>> describe_twist([0, -1700, 0, 0, 0, 1], near=([0, 0, 0], 0.1))
    'nearly a translation along -y (rotation about the axis through (1700, 0, 0) along z, 1700 away)'
    """
    s = scene_twist_screw(twist, at, point_names, near)
    if s.kind == "zero":
        return "no motion"
    if s.kind == "translation":
        return f"translation along {describe_direction(s.direction, planar=planar)}"
    if planar:  # a rotation in the plane: about a point, counterclockwise or clockwise
        sense = "counterclockwise" if s.direction[2] > 0 else "clockwise"
        words = f"{sense} rotation about {describe_plane_point(s.point, point_names)}"
    else:
        line = describe_line(s.point, s.direction, point_names)
        if s.kind == "rotation" or abs(s.pitch) <= GEOMETRY * _scene_length(point_names, near):
            words = f"rotation about {line}"
        else:
            words = f"screw motion of pitch {_pitch(s.pitch)} about {line}"
    far = _far_axis(s, near)
    if far is not None:
        v, away = far
        return f"nearly a translation along {describe_direction(v, planar=planar)} ({words}, {away} away)"
    return words


def _scene_length(point_names, near) -> float:
    """The length a twist's pitch is compared with: the size of ``near = (centre,
    size)`` when given, else the scale of the named points."""
    return float(near[1]) if near is not None and float(near[1]) > 0 else _length(point_names)


def scene_twist_screw(twist, at=None, point_names=None, near=None):
    """The screw of a twist as its words read it (:func:`describe_twist`): a
    rotation whose pitch is below :data:`GEOMETRY` of the scene's length is a
    rotation, and one whose rotation moves the scene's points by less than
    :data:`GEOMETRY` of its translation (a pitch beyond the length over GEOMETRY,
    as a null-space twist's rounding leaves it) is a translation
    (:func:`mobility.screws.twist_screw` with that length). The one place the
    words decide between translation, rotation and screw motion.

    >>> scene_twist_screw([0, 0, 1, 0, 0, 1.2e-8], near=([0, 0, 0], 0.1)).kind
    'translation'
    >>> scene_twist_screw([0, 0, 1, 0, 0, 1.2e-3], near=([0, 0, 0], 0.1)).kind
    'screw'
    """
    return twist_screw(twist, at, tol=GEOMETRY, length=_scene_length(point_names, near))


def _far_axis(s, near):
    """``(u, distance)`` when the axis of screw ``s`` (a rotation or a force, of any
    finite pitch) lies more than :data:`FAR_AXIS` sizes from the centre of
    ``near = (centre, size)``: u is the velocity (the moment) the screw gives at the
    centre, ``d × (centre − p) + pitch·d`` for the unit d along the axis through p
    [H §2], and the distance is in words; else None."""
    if near is None:
        return None
    centre, size = np.asarray(near[0], dtype=float), float(near[1])
    r = centre - s.point
    away = float(np.linalg.norm(r - (r @ s.direction) * s.direction))
    if not away > FAR_AXIS * size:
        return None
    pitch = s.pitch if np.isfinite(s.pitch) else 0.0
    return cross3(s.direction, r) + pitch * s.direction, format_number(float(f"{away:.4g}"))


def describe_wrench(wrench, at=None, point_names=None, planar: bool = False, screw=None,
                    near=None) -> str:
    """A wrench in words: a force on a line, a pure moment, or a wrench of
    some pitch (a force along a line with a moment about it). ``screw``: the
    wrench's :func:`~mobility.screws.wrench_screw`, when the caller has it.
    ``near = (centre, size)`` as in :func:`describe_twist`: a force on a line
    more than :data:`FAR_AXIS` sizes away is nearly a pure moment.

    >>> describe_wrench([0, 0, 0, 1, 0, 0])
    'a pure moment about x'
    >>> describe_wrench([0, 0, 1, 0, -1, 1e-13])
    'a force along the axis through (1, 0, 0) along z'
    >>> describe_wrench([0, 0, 1, 0, -5000, 0], near=([0, 0, 0], 1))
    'nearly a pure moment about -y (a force along the axis through (5000, 0, 0) along z, 5000 away)'
    """
    s = wrench_screw(wrench, at) if screw is None else screw
    if s.kind == "zero":
        return "no wrench"
    if s.kind == "moment":
        if planar:
            return "a pure moment (a couple in the plane)"
        return f"a pure moment about {describe_direction(s.direction)}"
    line = describe_line(s.point, s.direction, point_names, planar=planar)
    if s.kind == "force" or abs(s.pitch) <= GEOMETRY * _length(point_names):
        words = f"a force along {line}"
    else:
        words = (f"a wrench of pitch {_pitch(s.pitch)} on {line} (a force along it with a moment "
                 "about it)")
    far = _far_axis(s, near)
    if far is not None:
        m, away = far
        what = "a couple in the plane" if planar else f"a pure moment about {describe_direction(m)}"
        return f"nearly {what} ({words}, {away} away)"
    return words


def _length(point_names) -> float:
    if isinstance(point_names, NamedPoints):
        return point_names.scale
    return 1.0


class NamedPoints:
    """Named points for describing lines ("the line through c1 and c2"),
    held as one array so a lookup is one vectorised test; with many points,
    lines along a direction asked for more than once are looked up in a
    grid of the points projected across that direction (:meth:`on_line`), so
    describing every dependency of a big mechanism stays linear overall.
    Points coincide within ``GEOMETRY · scale``: ``scale`` is the model's length
    when given (a mechanism a millimetre across is judged at its own size), else
    the largest coordinate, at least 1.

    >>> pts = NamedPoints({f"P{i}": [i, 0, 0] for i in range(500)} | {"Q": [3, 1, 0]})
    >>> [pts.on_line([0, 1, 0], [1, 0, 0]) for _ in range(3)][-1]
    ['Q']
    >>> len(pts.on_line([0, 0, 0], [-1, 0, 0]))
    500
    """

    #: from this many points on, a direction asked for twice gets a grid
    INDEX_FROM = 8192

    def __init__(self, mapping, scale: float | None = None):
        self.names = list(mapping)
        self.P = np.array([np.asarray(p, dtype=float) for p in mapping.values()]).reshape(-1, 3)
        self.scale = scale if scale is not None else max(1.0, float(np.abs(self.P).max()) if len(self.P) else 1.0)
        self.index = {n: i for i, n in enumerate(self.names)}
        self._P2 = np.einsum("ij,ij->i", self.P, self.P)
        self._tuples = [tuple(p) for p in self.P.tolist()]
        self._grids: dict = {}  # direction key -> None (asked once) or its grid
        self._only: np.ndarray | None = None  # the indices a view of :meth:`among` may name

    def among(self, names) -> "NamedPoints":
        """The same points, naming only ``names`` (those of them that are points
        here): a view sharing the arrays, grids and scale, so tolerances stay
        the model's. A line is then named by the joints and contacts that define
        it physically, not by any point that happens to lie on it.

        >>> pts = NamedPoints({"l_wrist": [0, 0.2, 1], "r_wrist": [0, -0.2, 1]})
        >>> pts.on_line([0, 0, 1], [0, 1, 0]), pts.among(["r_wrist"]).on_line([0, 0, 1], [0, 1, 0])
        (['l_wrist', 'r_wrist'], ['r_wrist'])
        """
        view = object.__new__(NamedPoints)
        view.__dict__.update(self.__dict__)
        idx = sorted({self.index[n] for n in names if n in self.index})
        view._only = np.array(idx, dtype=np.int64)
        if self._only is not None:
            view._only = np.intersect1d(view._only, self._only)
        return view

    def point(self, name):
        return self.P[self.index[name]]

    def on_line(self, point, direction, tol=GEOMETRY) -> list:
        """Names of the points on the line (point, direction), in order: those
        within ``tol · scale`` of it."""
        return [self.names[i] for i in self.line_hits(point, direction, tol).tolist()]

    def line_hits(self, point, direction, tol=GEOMETRY) -> np.ndarray:
        """The indices (ascending) of the points of :meth:`on_line`."""
        none = np.zeros(0, dtype=np.int64)
        if not len(self.P) or (self._only is not None and not len(self._only)):
            return none
        p0, p1, p2 = (float(c) for c in point)
        d0, d1, d2 = (float(c) for c in direction)
        nd = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        d0, d1, d2 = d0 / nd, d1 / nd, d2 / nd
        R = tol * self.scale
        t = p0 * d0 + p1 * d1 + p2 * d2  # the line's point nearest the origin: p − (p·d) d
        p0, p1, p2 = p0 - t * d0, p1 - t * d1, p2 - t * d2
        pp = p0 * p0 + p1 * p1 + p2 * p2
        if pp > 16.0 * self.scale ** 2:
            return none  # every point is within √3·scale of the origin
        dp = np.array([[d0, p0], [d1, p1], [d2, p2]])
        if self._only is not None:  # a view: test only the points it may name
            cand = self._only
        else:
            cand = self._near_line(dp[:, 1], dp[:, 0], R) if len(self.P) >= self.INDEX_FROM else None
        P, P2 = (self.P, self._P2) if cand is None else (self.P[cand], self._P2[cand])
        # squared distance to the line: |x − p|² − ((x − p)·d)², with p·d = 0
        M = P @ dp
        dist2 = P2 - 2.0 * M[:, 1] + pp - M[:, 0] ** 2
        hit = np.nonzero(dist2 <= R ** 2)[0]
        if cand is not None:
            hit = np.sort(cand[hit])
        return hit

    _STEP = 2.0 ** -16  # the grid of direction keys

    def _near_line(self, p, d, R):
        """Indices of a superset of the points within R of the line (p, d), from
        the grid of its direction key; None for the whole set (a direction
        asked for the first time, or a query the grid cannot narrow).

        The grid holds the points projected on the plane across the key
        direction k (|d − k| ≤ δ); a point x within R of the line projects
        within R + |x − p|·δ of p's projection, so the cells around it hold
        every hit (candidates are then tested exactly)."""
        i = int(np.argmax(np.abs(d)))
        dk = d if d[i] > 0 else -d
        key = tuple(np.round(dk / self._STEP).astype(int).tolist())
        if key not in self._grids:
            self._grids[key] = None  # asked once: no grid yet (a one-off direction costs no grid)
            return None
        grid = self._grids[key]
        if grid is None:
            grid = self._grids[key] = _LineGrid(self.P, np.array(key, dtype=float) * self._STEP, R)
        return grid.near(p, d, R)

    def _close(self, P, x, tol=GEOMETRY) -> np.ndarray:
        """Which points (rows of P) are :func:`~mobility.tolerances.coincident` with x
        at this set's scale, in one vectorised test."""
        d = P - x
        return np.einsum("ij,ij->i", d, d) <= (tol * self.scale) ** 2

    def distinct(self, names) -> list:
        """Groups of names sitting at one point, in order of first appearance: each
        name joins the first earlier group whose first point it coincides with
        (:func:`mobility.tolerances.coincident`), one vectorised test a group.

        >>> NamedPoints({"a": [0, 0, 0], "b": [1, 0, 0], "c": [0, 0, 0]}).distinct(["a", "b", "c"])
        [['a', 'c'], ['b']]
        """
        names = list(names)
        P = self.P[[self.index[n] for n in names]] if names else np.zeros((0, 3))
        group = np.full(len(names), -1)
        groups: list = []
        for i in range(len(names)):
            if group[i] >= 0:
                continue
            take = i + np.flatnonzero(self._close(P[i:], P[i]) & (group[i:] < 0))
            group[take] = len(groups)
            groups.append([names[k] for k in take])
        return groups

    def spread(self, idx) -> bool:
        """The points of indices ``idx`` are at least two distinct points (some
        point is not :func:`~mobility.tolerances.coincident` with the first):
        :meth:`distinct` would give two groups or more, in one vectorised test."""
        if len(idx) < 2:
            return False
        if len(idx) <= _NAMED_AT_MOST:  # a few: plain floats (cheaper than arrays)
            first = self._tuples[idx[0]]
            return any(not coincident(first, self._tuples[k], self.scale) for k in idx[1:].tolist())
        return not bool(self._close(self.P[idx[1:]], self.P[idx[0]]).all())

    def at(self, x, tol=GEOMETRY) -> list:
        """Names of the points within ``tol · scale`` of x, in order."""
        if not len(self.P):
            return []
        x = np.asarray(x, dtype=float)
        if self._only is not None:
            hits = self._only[self._close(self.P[self._only], x, tol)]
        else:
            hits = np.flatnonzero(self._close(self.P, x, tol))
        return [self.names[i] for i in hits.tolist()]


class _LineGrid:
    """The points projected on the plane across direction k, hashed in square
    cells (for :meth:`NamedPoints.on_line`)."""

    def __init__(self, P, k, R):
        k = k / np.linalg.norm(k)
        self.k = k
        a = np.eye(3)[int(np.argmin(np.abs(k)))]
        u = cross3(k, a)
        u /= np.linalg.norm(u)
        self.uv = np.column_stack([u, cross3(k, u)])
        self.c = P.mean(axis=0)
        self.ext = float(np.sqrt(np.einsum("ij,ij->i", P - self.c, P - self.c).max()))
        X = (P - self.c) @ self.uv
        # cells no smaller than the spread that a key's rounding can cause
        self.h = max(R, 2.0 * self.ext * 2.0 ** -16, 1e-300)
        cells = np.floor(X / self.h).astype(np.int64)
        # each cell's points a run of the points sorted by cell (stable: in index order);
        # a cell named by one integer, (a0 − min0)·span + (a1 − min1), looked up by bisection
        # (a grid is built for NamedPoints.INDEX_FROM points or more: never empty)
        self.low, self.high = cells.min(axis=0), cells.max(axis=0)
        self.span = int(self.high[1] - self.low[1]) + 1
        key = (cells[:, 0] - self.low[0]) * self.span + (cells[:, 1] - self.low[1])
        self.order = np.argsort(key, kind="stable").astype(np.int64)
        sk = key[self.order]
        brk = np.flatnonzero(sk[1:] != sk[:-1]) + 1
        self.starts, self.ends = np.r_[0, brk], np.r_[brk, len(sk)]
        self.keys = sk[self.starts]

    def near(self, p, d, R):
        delta = float(np.linalg.norm(d - self.k * np.sign(d @ self.k)))
        reach = R + (self.ext + float(np.linalg.norm(p - self.c))) * delta
        q = (p - self.c) @ self.uv
        lo = np.floor((q - reach) / self.h).astype(np.int64)
        hi = np.floor((q + reach) / self.h).astype(np.int64)
        if (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) > 64:
            return None  # too wide to narrow: test every point
        lo, hi = np.maximum(lo, self.low), np.minimum(hi, self.high)  # no point beyond the cells held
        if np.any(lo > hi):
            return np.zeros(0, dtype=np.int64)
        a0 = np.arange(lo[0], hi[0] + 1) - self.low[0]
        a1 = np.arange(lo[1], hi[1] + 1) - self.low[1]
        want = (a0[:, None] * self.span + a1[None, :]).ravel()
        at = np.searchsorted(self.keys, want)
        found = at[(at < len(self.keys)) & (self.keys[np.minimum(at, len(self.keys) - 1)] == want)]
        return np.concatenate([self.order[b0:b1] for b0, b1 in zip(self.starts[found].tolist(),
                                                                  self.ends[found].tolist())] or
                              [np.zeros(0, dtype=np.int64)])


def describe_plane_point(point, point_names=None) -> str:
    """A point of the plane: by the names sitting there, else ``(x, y)``."""
    if point_names:
        named = point_names if isinstance(point_names, NamedPoints) else NamedPoints(point_names)
        at = named.on_line(point, [0.0, 0.0, 1.0])
        if at:
            return join_some(at)
    return format_vector(np.asarray(point, dtype=float)[:2])


def describe_line(point, direction, point_names=None, planar: bool = False) -> str:
    """A line in words. It is "the line through A, B and C" only when the
    named points on it are at least two distinct points (so the names fix the
    line); named points that coincide fix only a point, so the axis is named by
    that point and its direction.

    >>> pts = NamedPoints({"J1": [0, 0, 0], "J2": [0, 0, 0], "J3": [1, 0, 0]})
    >>> describe_line([0, 0, 0], [0, 0, 1], pts)
    'the axis through J1 and J2 (one point) along z'
    >>> describe_line([0, 0, 0], [1, 0, 0], pts)
    'the line through J1, J2 and J3'
    """
    on: list = []
    if point_names:
        named = point_names if isinstance(point_names, NamedPoints) else NamedPoints(point_names)
        hits = named.line_hits(point, direction)
        # a line through hundreds of named points is named by a few (join_some), and only
        # those few names are made: the words cost the same however many points lie on it
        on = [named.names[i] for i in hits[:_NAMED_AT_MOST].tolist()]
        if len(hits) > _NAMED_AT_MOST:
            on.append(f"{len(hits) - _NAMED_AT_MOST + 2} more")
            on = on[:_NAMED_AT_MOST - 2] + on[-1:]
        if len(hits) and named.spread(hits):
            return "the line through " + join_names(on)
    d = describe_direction(direction, planar=planar)
    if len(on) == 1:
        return f"the axis through {on[0]} along {d}"
    if on:
        return f"the axis through {join_names(on)} (one point) along {d}"
    p = np.asarray(point, dtype=float)
    return f"the axis through {format_vector(p[:2] if planar else p)} along {d}"


# -- grasp closure: the solver's sentences (JSON ``failing``) ------------------------

def form_closure_sentences(rank: int, d: int, margin: float, n: int, *, plain: bool = False
                           ) -> tuple[str, ...]:
    """Why first-order form closure fails, one sentence a failed condition (rank of the
    normals, LP optimum d* = 0): in the Handbook's terms (§28.4), or ``plain`` words
    for a person."""
    why = []
    if rank < d:
        why.append(f"the contact normals span only {rank} of the {d} wrench directions, so "
                   f"{plural(d - rank, 'independent motion')} of the object "
                   f"{'keeps' if d - rank == 1 else 'keep'} every contact" if plain else
                   f"rank(G_n) = {rank} < {d}: the contact normals span only {rank} of the {d} "
                   f"wrench directions, so {d - rank} independent twist(s) move the object without "
                   f"breaking or penetrating any contact")
    if margin <= 0 and plain:
        need = (f" (frictionless contacts need at least {d + 1}; there "
                f"{'is' if n == 1 else 'are'} {n})" if n <= d else "")
        why.append("no balance of normal forces has every contact pressing (d* = 0), so the "
                   "object can move off some contacts without pressing into any" + need)
    elif margin <= 0:
        need = f" (at least {d + 1} contacts are needed, there are {n})" if n <= d else ""
        why.append("the LP optimum d* = 0: no strictly positive combination of the contact normal "
                   "wrenches is zero, so some twist opens a contact without penetrating any" + need)
    return tuple(why)


def form_closure_failing(rank: int, d: int, margin: float, n: int) -> str:
    """The solver's sentence (JSON ``failing``): :func:`form_closure_sentences` joined."""
    return "; ".join(form_closure_sentences(rank, d, margin, n))


def frictional_rank_failing(rank: int, d: int, free_words: str | None) -> str:
    """The rank part of a failed frictional form closure: what no contact force resists."""
    return (f"rank(G) = {rank} < {d}: the contact forces span only {rank} of the {d} wrench "
            f"directions; no contact force resists the {free_words}")


def frictional_closure_failing(rank: int, d: int, margin: float, method: str,
                               free_words: str | None) -> str:
    """Why frictional form closure fails: the rank part (:func:`frictional_rank_failing`)
    and/or no internal force strictly inside the (exact or linearised) cones."""
    parts = []
    if rank < d:
        parts.append(frictional_rank_failing(rank, d, free_words))
    if margin <= 0:
        cone = "linearised friction cones" if method == "linear" else "friction cones"
        parts.append(f"no internal force G λ = 0 lies strictly inside the {cone} (margin 0)")
    return "; ".join(parts)


def force_closure_failing(frictional_failing: str | None, uncontrollable: int) -> str:
    """Why force closure fails: not frictionally form closed, and/or internal forces
    that load no joint (``N(G) ∩ N(Jᵀ)`` of dimension ``uncontrollable``)."""
    parts = []
    if frictional_failing is not None:
        parts.append(f"not frictionally form-closed: {frictional_failing}")
    if uncontrollable:
        parts.append(f"N(G) ∩ N(Jᵀ) has dimension {uncontrollable}: internal forces that load no joint, so "
                     f"the hand cannot control them")
    return "; ".join(parts)


# -- grasp closure: plain words for a person (the text report) ----------------------

def form_closure_reasons(rank: int, d: int, margin: float, n: int) -> tuple[str, ...]:
    """Why form closure fails, in plain words (:func:`form_closure_sentences`)."""
    return form_closure_sentences(rank, d, margin, n, plain=True)


def one_internal_force_words(words: str, need: dict, pulls: Sequence[str]) -> str:
    """The clause naming the one internal force of a grasp and where it fails
    (:func:`mobility.grasp.security.one_internal_force`): where it pulls, or the
    friction coefficient it needs at the worst contacts and how far its force leans
    from the normal there (atan of that coefficient)."""
    import math
    out = f"; the only internal force ({words})"
    if pulls:
        return out + f" pulls at {', '.join(pulls)}"
    worst = max(need.values()) if need else 0.0
    at = [c for c, v in need.items() if abs(v - worst) <= 1e-9 * max(1.0, worst)]
    return out + (f" needs a friction coefficient above {format_number(worst)} at {', '.join(at)} "
                  f"(its force leans {format_number(math.degrees(math.atan(worst)))}° from the normal there)")


def frictional_closure_reasons(rank: int, d: int, margin: float, free_words: Sequence[str],
                               cones: str, internal_dim: int, internal=None) -> tuple[str, ...]:
    """Why frictional form closure fails, in plain words: the motions no contact
    force resists (``free_words``, world units), and/or no strict squeeze
    (naming the one internal force, ``internal`` = ``(words, need, pulls)``, when
    there is exactly one)."""
    why = []
    if rank < d:
        k = d - rank
        what = free_words[0] if k == 1 else f"{k} independent motions: " + "; ".join(free_words)
        why.append(f"the contact forces span only {rank} of the {d} wrench directions, "
                   f"so no contact force resists {what}")
    if margin <= 0:
        if internal_dim == 0:
            why.append("the contacts admit no internal force (no squeeze), so some load pulls the "
                       "object off a contact")
        else:
            why.append(f"no internal force lies strictly inside the {cones} (margin 0): every "
                       "squeeze makes some contact slip or pull away"
                       + (one_internal_force_words(*internal) if internal is not None else ""))
    return tuple(why)


def force_closure_reasons(frictional_closed: bool, uncontrollable: int, no_joints: bool) -> tuple[str, ...]:
    """Why force closure fails, in plain words."""
    why = []
    if not frictional_closed:
        why.append("not frictionally form closed (above)")
    if uncontrollable:
        k = uncontrollable
        why.append(f"{plural(k, 'internal force')} {'loads' if k == 1 else 'load'} no joint, so the "
                   f"hand cannot squeeze or release {'it' if k == 1 else 'them'}"
                   + (" (the hand has no joint freedom)" if no_joints else ""))
    return tuple(why)
