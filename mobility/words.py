"""Words: results as sentences for a person.

One home for the sentences the reports print, each composed once from data.

References
----------
.. [H] K. H. Hunt, *Kinematic Geometry of Mechanisms*, Oxford 1978, §§ 2–4 (screws,
   their axes and pitches).
"""
from __future__ import annotations

import numpy as np

from mobility.linalg import GEOMETRY, coincident
from mobility.screws import twist_screw, wrench_screw

__all__ = ["describe_direction", "describe_twist", "describe_wrench", "describe_line",
           "describe_plane_point", "NamedPoints", "format_number", "format_vector", "join_names",
           "json_vector"]


# == mechanism sentences: screws, lines and named points (helper h2) =========

def join_names(items) -> str:
    """``"A"``, ``"A and B"``, ``"A, B and C"``.

    >>> join_names(["J1", "J2", "J3"])
    'J1, J2 and J3'
    """
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def json_vector(v) -> list:
    """A vector for JSON: entries at round-off relative to its largest entry
    (:data:`mobility.linalg.ROUNDOFF`) written as 0, so 1e-17 noise is not
    printed as a number.

    >>> json_vector([1.0, 1e-17, -0.5])
    [1.0, 0.0, -0.5]
    """
    from mobility.linalg import is_negligible
    v = [float(x) for x in v]
    big = max((abs(x) for x in v), default=0.0)
    return [0.0 if is_negligible(x, big) else x for x in v]


def describe_direction(d, digits=3, planar: bool = False) -> str:
    """``"x"``, ``"-z"`` for world axes, else the rounded vector (in the plane
    of a planar model, two components).

    >>> describe_direction([0, 0, -1]), describe_direction([0.6, 0.8, 0])
    ('-z', '(0.6, 0.8, 0)')
    >>> describe_direction([0.6, 0.8, 0], planar=True)
    '(0.6, 0.8)'
    """
    d = np.asarray(d, dtype=float)
    d = d / np.linalg.norm(d)
    for k, name in enumerate("xyz"):
        if abs(abs(d[k]) - 1.0) < GEOMETRY:
            return name if d[k] > 0 else "-" + name
    return format_vector(d[:2] if planar else d, digits)


def format_number(x, digits=3) -> str:
    """A number with at most ``digits`` decimals, trailing zeros dropped.

    >>> format_number(0.1200), format_number(-1e-17)
    ('0.12', '0')
    """
    x = float(x)
    if abs(x) < 0.5 * 10 ** (-digits):
        return "0"
    s = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return s


def format_vector(v, digits=3) -> str:
    """A vector as ``(x, y, z)`` with :func:`format_number` entries.

    >>> format_vector([1, 0.5, 1e-12])
    '(1, 0.5, 0)'
    """
    return "(" + ", ".join(format_number(x, digits) for x in v) + ")"


def _pitch(p: float) -> str:
    return f"{p:.3g}"


def describe_twist(twist, at=None, point_names=None, planar: bool = False) -> str:
    """A twist in words: rotation/translation/screw motion and its axis.

    ``point_names`` maps names to points; an axis through two of them is said
    to pass through them by name.

    >>> describe_twist([0, -1, 0, 0, 0, 1])
    'rotation about the axis through (1, 0, 0) along z'
    >>> describe_twist([1e-12, -1, 0, 0, 0, 1])   # pitch 1e-12: a rotation, not "pitch 0"
    'rotation about the axis through (1, 0, 0) along z'
    >>> describe_twist([0, -1, 0, 0, 0, 1], planar=True)
    'counterclockwise rotation about (1, 0)'
    """
    s = twist_screw(twist, at)
    if s.kind == "zero":
        return "no motion"
    if s.kind == "translation":
        return f"translation along {describe_direction(s.direction, planar=planar)}"
    if planar:  # a rotation in the plane: about a point, counterclockwise or clockwise
        sense = "counterclockwise" if s.direction[2] > 0 else "clockwise"
        return f"{sense} rotation about {describe_plane_point(s.point, point_names)}"
    line = describe_line(s.point, s.direction, point_names)
    if s.kind == "rotation" or abs(s.pitch) <= GEOMETRY * _length(point_names):
        return f"rotation about {line}"
    return f"screw motion of pitch {_pitch(s.pitch)} about {line}"


def describe_wrench(wrench, at=None, point_names=None, planar: bool = False) -> str:
    """A wrench in words: a force on a line, a pure moment, or a wrench of
    some pitch (a force along a line with a moment about it).

    >>> describe_wrench([0, 0, 0, 1, 0, 0])
    'a pure moment about x'
    >>> describe_wrench([0, 0, 1, 0, -1, 1e-13])
    'a force along the axis through (1, 0, 0) along z'
    """
    s = wrench_screw(wrench, at)
    if s.kind == "zero":
        return "no wrench"
    if s.kind == "moment":
        if planar:
            return "a pure moment (a couple in the plane)"
        return f"a pure moment about {describe_direction(s.direction)}"
    line = describe_line(s.point, s.direction, point_names, planar=planar)
    if s.kind == "force" or abs(s.pitch) <= GEOMETRY * _length(point_names):
        return f"a force along {line}"
    return (f"a wrench of pitch {_pitch(s.pitch)} on {line} (a force along it with a moment "
            "about it)")


def _length(point_names) -> float:
    if isinstance(point_names, NamedPoints):
        return point_names.scale
    return 1.0


class NamedPoints:
    """Named points for describing lines ("the line through c1 and c2"),
    held as one array so a lookup is one vectorised test."""

    def __init__(self, mapping):
        self.names = list(mapping)
        self.P = np.array([np.asarray(p, dtype=float) for p in mapping.values()]).reshape(-1, 3)
        self.scale = max(1.0, float(np.abs(self.P).max()) if len(self.P) else 1.0)
        self.index = {n: i for i, n in enumerate(self.names)}

    def point(self, name):
        return self.P[self.index[name]]

    def on_line(self, point, direction, tol=GEOMETRY) -> list:
        """Names of the points on the line (point, direction), in order."""
        if not len(self.P):
            return []
        r = self.P - np.asarray(point, dtype=float)
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        c = np.cross(r, d)
        hit = np.einsum("ij,ij->i", c, c) <= (tol * self.scale) ** 2
        return [self.names[i] for i in np.nonzero(hit)[0]]

    def distinct(self, names) -> list:
        """Groups of names sitting at one point, in order of first appearance."""
        groups: list = []
        for n in names:
            p = self.point(n)
            for g in groups:
                if coincident(self.point(g[0]), p, self.scale):
                    g.append(n)
                    break
            else:
                groups.append([n])
        return groups


def describe_plane_point(point, point_names=None) -> str:
    """A point of the plane: by the names sitting there, else ``(x, y)``."""
    if point_names:
        named = point_names if isinstance(point_names, NamedPoints) else NamedPoints(point_names)
        at = named.on_line(point, [0.0, 0.0, 1.0])
        if at:
            return join_names(at)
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
    on = []
    named = None
    if point_names:
        named = point_names if isinstance(point_names, NamedPoints) else NamedPoints(point_names)
        on = named.on_line(point, direction)
    if on and len(named.distinct(on)) >= 2:
        return "the line through " + join_names(on)
    d = describe_direction(direction, planar=planar)
    if len(on) == 1:
        return f"the axis through {on[0]} along {d}"
    if on:
        return f"the axis through {join_names(on)} (one point) along {d}"
    p = np.asarray(point, dtype=float)
    return f"the axis through {format_vector(p[:2] if planar else p)} along {d}"

# == end of mechanism sentences (helper h2) ==================================
