"""What counts as zero, and what coincides: the package's named tolerances,
the doubt of a rank, and the geometric predicates every explanation and
detector relies on. The rank decisions that use them are in
:mod:`mobility.linalg` (floating point) and :mod:`mobility.exact_rank`.

Floating point: a singular value of a (dimensionless) matrix counts when
``σ > RTOL · σ_max`` (:data:`RTOL` ``1e-9``); the decision is not clear-cut
when dropped values lie above :data:`ROUNDOFF` ``· σ_max`` (``1e-12``, not at
round-off) or kept values below :data:`SMALL_KEPT` ``· σ_max`` (``1e-6``).

Geometry: one relative tolerance, :data:`GEOMETRY` (``1e-6``, the same number
as :data:`SMALL_KEPT`), decides every geometric coincidence the explanations
and detectors rely on, always relative to a length scale ``L`` (the model's
characteristic length) or to 1 for unit directions:

- :func:`parallel` -- two directions are parallel when ``|â × b̂| ≤ GEOMETRY``;
- :func:`coincident` -- two points coincide when ``|p − q| ≤ GEOMETRY · L``;
- :func:`on_line` -- a point lies on a line when its distance to it is
  ``≤ GEOMETRY · L``;
- :func:`same_value` -- two lengths (or sines) agree when they differ by at most
  ``GEOMETRY`` times the larger (or ``GEOMETRY · L``).

Why one number, and why this one: a geometric defect of relative size δ (a
pair of axes ``δ`` away from parallel) produces a singular value of order δ in
the dimensionless Jacobian. A defect below ``GEOMETRY`` therefore leaves a kept
singular value below ``SMALL_KEPT · σ_max``, which the rank decision already
flags as not clear-cut; so a pattern is named exactly when the rank decision
says the equations are dependent or in doubt, never on geometry the rank has
clearly ruled out.

Named tolerances of the other wings, here so one page lists them all:
:data:`CLOSURE_TOL` (grasp closure LPs and ranks) and :data:`CONTACT_GAP`
(contact detection, relative to the scene scale).

Doubt: a kept singular value is *doubtful* when it is small enough that the
decimals written in the file could have produced it by rounding a geometry
where it is zero. Rounding every entry of an m × n matrix by at most δ moves
each singular value by at most ``‖ΔA‖_F ≤ √(mn)·δ`` (Weyl's inequality
[GVL §8.6.1]); the rows are unit-size wrenches in coordinates divided by the
characteristic length L, so written decimals with a finest step ``h`` give
``δ ≈ h/(2L)`` (:func:`written_step`: only decimals of three or more places
count as rounded; ``0.5`` or ``0.75`` are taken as exact). The one rule (:func:`doubt_threshold`): a kept σ is doubtful
when ``σ ≤ max(SMALL_KEPT, √(mn)·δ) · σ_max``; a dropped σ is doubtful when
above ``ROUNDOFF · σ_max``. A rank with a doubtful value is *not clear-cut*;
every later stage (second order, patterns, wording) uses the rank decided here.

References
----------
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §8.6.1
   (perturbation of singular values).
"""
from __future__ import annotations

import math

import numpy as np

from mobility.vectors import cross, cross3

__all__ = ["RTOL", "ROUNDOFF", "SMALL_KEPT", "GEOMETRY", "CLOSURE_TOL", "CONTACT_GAP", "written_step",
           "doubt_threshold", "parallel", "parallel_classes", "axis_groups", "coincident", "on_line", "lines_cross", "same_value", "is_negligible"]

RTOL = 1e-9
ROUNDOFF = 1e-12
SMALL_KEPT = 1e-6
GEOMETRY = SMALL_KEPT
#: Grasp closure (mobility.grasp.closure): the relative singular-value threshold of G and G_n and
#: the margin below which an LP's optimum d* counts as 0 (a margin is a force ratio, order 1).
CLOSURE_TOL = 1e-8
#: Contact detection (mobility.detection): two shapes touch when their gap is below this fraction
#: of the scene scale (python-fcl misses a 1e-9 gap, FIELD.md; docs/geometry.md).
CONTACT_GAP = 1e-6


def written_step(values) -> float:
    """Half the finest decimal step among numbers written as decimals with
    three or more decimal places (Fractions whose denominator is 2^a 5^b with
    max(a, b) ≥ 3, e.g. ``0.8660`` = 433/500: step 10⁻³); 0 when there are
    none. Integers, non-decimal rationals (``"1/3"``) and short decimals
    (``0.5``, ``0.75``, ``0.64``: at most two places) are taken as exact.

    >>> from fractions import Fraction as F
    >>> written_step([F(1, 2), F(433, 500), F(3)]), written_step([F(1, 3), F(3, 4)])
    (0.0005, 0.0)
    """
    from fractions import Fraction
    k = 0
    for v in values:
        if not isinstance(v, (int, Fraction)):
            continue  # an exact algebraic input (sqrt(2)/2): not a rounded decimal
        d = Fraction(v).denominator
        if d == 1:
            continue
        a = b = 0
        while d % 2 == 0:
            d //= 2
            a += 1
        while d % 5 == 0:
            d //= 5
            b += 1
        if d == 1 and max(a, b) >= 3:
            k = max(k, a, b)
    return 0.5 * 10.0 ** (-k) if k else 0.0


def doubt_threshold(shape, step: float = 0.0, L: float = 1.0) -> float:
    """The relative threshold below which a kept singular value of a block of
    ``shape`` (m, n) is doubtful: ``max(SMALL_KEPT, √(mn)·step/L)``.

    >>> doubt_threshold((20, 18)), round(doubt_threshold((20, 18), 5e-5), 6)
    (1e-06, 0.000949)
    """
    m, n = shape
    return max(SMALL_KEPT, float(np.sqrt(m * n)) * step / max(L, 1e-300))


def _floats3(v) -> tuple:
    x, y, z = (float(c) for c in v)
    return x, y, z


def _norm3(x: float, y: float, z: float) -> float:
    return math.sqrt(x * x + y * y + z * z)


def parallel(a, b, tol: float = GEOMETRY) -> bool:
    """Directions a and b (any length, nonzero) are parallel or antiparallel:
    ``|â × b̂| ≤ tol``. (Plain floats: the causes test many pairs.)

    >>> parallel([0, 0, 1], [0, 0, -2]), parallel([0, 0, 1], [0, 1e-3, 1])
    (True, False)
    """
    a0, a1, a2 = _floats3(a)
    b0, b1, b2 = _floats3(b)
    na, nb = _norm3(a0, a1, a2), _norm3(b0, b1, b2)
    if na == 0 or nb == 0:
        return False
    if not (1e-100 < na < 1e100 and 1e-100 < nb < 1e100):  # normalise first: no over/underflow
        return bool(np.linalg.norm(cross3(np.array((a0, a1, a2)) / na, np.array((b0, b1, b2)) / nb)) <= tol)
    return _norm3(*cross((a0, a1, a2), (b0, b1, b2))) <= tol * na * nb


def parallel_classes(joints) -> list:
    """The joints with an axis grouped by :func:`parallel` axes, each class in the
    joints' order (a joint joins the first class whose first axis is parallel to
    its own): :func:`axis_groups` of those joints.

    >>> from types import SimpleNamespace as J
    >>> [[j.name for j in g] for g in parallel_classes([J(name="A", axis=(0, 0, 1)),
    ...     J(name="B", axis=(1, 0, 0)), J(name="C", axis=(0, 0, -1)), J(name="D", axis=None)])]
    [['A', 'C'], ['B']]
    """
    return axis_groups([j for j in joints if j.axis is not None])


def axis_groups(ax, L: float = 1.0, coaxial: bool = False) -> list:
    """The joints ``ax`` grouped in order, each joining the earliest group whose first
    member's axis is parallel to its own (and, if ``coaxial``, whose line its point is
    on: :func:`parallel`, :func:`on_line`), or
    starting a group: the scan of every group for every joint, with the groups worth
    testing looked up by cells instead (linear in the joints, not quadratic).

    Parallel unit axes â, b̂ (|â × b̂| = sin θ ≤ GEOMETRY) are within 1.01·GEOMETRY of
    each other or of −b̂ (the chord 2 sin(θ/2) = sin θ / cos(θ/2)), so they fall in
    neighbouring cells of a grid of 2·GEOMETRY; a point within GEOMETRY·L of a line
    whose direction is that close has a foot on the line through the origin
    (x − (x·â)â) within GEOMETRY·(L + 4.1·R) of the line's own (R the largest point
    norm), so within neighbouring cells of a grid twice that. Every group the scan
    would accept is among the neighbours; they are tested in the scan's order."""
    from itertools import product

    h = 2.0 * GEOMETRY
    R = max([float(np.linalg.norm(np.asarray(j.point, dtype=float))) for j in ax] + [0.0]) if coaxial else 0.0
    hp = 2.0 * GEOMETRY * (L + 4.1 * R)
    near = list(product((-1, 0, 1), repeat=3))

    def unit(j):
        a = np.asarray(j.axis, dtype=float)
        n = float(np.linalg.norm(a))
        return a / n if n > 0 and np.isfinite(n) else None

    def cell(v, size) -> tuple:
        return tuple(np.floor(v / size).astype(np.int64).tolist())

    def foot(j, u) -> tuple:
        if not coaxial:
            return ()
        x = np.asarray(j.point, dtype=float)
        return cell(x - float(x @ u) * u, hp)

    groups: list = []
    index: dict = {}  # direction cell -> foot cell -> the groups whose first member is there
    for j in ax:
        u = unit(j)
        candidates: set = set()
        if u is not None:
            d0, f0 = cell(u, h), foot(j, u)
            for dd in near:
                sub = index.get(tuple(k + e for k, e in zip(d0, dd)))
                if sub is None:
                    continue
                for fd in (near if coaxial else [()]):
                    candidates.update(sub.get(tuple(k + e for k, e in zip(f0, fd)), ()))
        for g in sorted(candidates):
            first = groups[g][0]
            if parallel(first.axis, j.axis) and (not coaxial or on_line(j.point, first.point, first.axis, L)):
                groups[g].append(j)
                break
        else:
            groups.append([j])
            if u is not None:
                f0 = foot(j, u)
                for sign in (1.0, -1.0):
                    index.setdefault(cell(sign * u, h), {}).setdefault(f0, []).append(len(groups) - 1)
    return groups


def coincident(p, q, L: float = 1.0, tol: float = GEOMETRY) -> bool:
    """Points p and q coincide at length scale L.

    >>> coincident([1, 0, 0], [1, 1e-9, 0]), coincident([1, 0, 0], [1, 1e-3, 0])
    (True, False)
    """
    p0, p1, p2 = _floats3(p)
    q0, q1, q2 = _floats3(q)
    return _norm3(p0 - q0, p1 - q1, p2 - q2) <= tol * L


def on_line(x, point, direction, L: float = 1.0, tol: float = GEOMETRY) -> bool:
    """Point x lies on the line through ``point`` along ``direction``:
    ``|(x − point) × d̂| ≤ tol·L``.

    >>> on_line([2, 0, 0], [0, 0, 0], [1, 0, 0]), on_line([2, 1, 0], [0, 0, 0], [1, 0, 0])
    (True, False)
    """
    d0, d1, d2 = _floats3(direction)
    n = _norm3(d0, d1, d2)
    d0, d1, d2 = d0 / n, d1 / n, d2 / n
    x0, x1, x2 = _floats3(x)
    p0, p1, p2 = _floats3(point)
    return _norm3(*cross((x0 - p0, x1 - p1, x2 - p2), (d0, d1, d2))) <= tol * L


def lines_cross(p, d, q, a, L: float = 1.0, tol: float = GEOMETRY) -> bool:
    """The lines (``p``, ``d``) and (``q``, ``a``) cross at one point: not
    :func:`parallel`, and their common perpendicular ``|(q − p)·(d̂ × â)|/|d̂ × â|``
    at most ``tol·L`` (plain floats: the causes test every hinge of a carried force).

    >>> lines_cross([0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]), lines_cross([0, 0, 0], [1, 0, 0], [2, 0, 1], [0, 1, 0])
    (True, False)
    >>> lines_cross([0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0])  # parallel: no one point
    False
    """
    d0, d1, d2 = _floats3(d)
    a0, a1, a2 = _floats3(a)
    nd, na = _norm3(d0, d1, d2), _norm3(a0, a1, a2)
    if nd == 0 or na == 0:
        return False
    n0, n1, n2 = cross((d0 / nd, d1 / nd, d2 / nd), (a0 / na, a1 / na, a2 / na))
    s = _norm3(n0, n1, n2)
    if s <= tol:
        return False
    p0, p1, p2 = _floats3(p)
    q0, q1, q2 = _floats3(q)
    return abs((q0 - p0) * n0 + (q1 - p1) * n1 + (q2 - p2) * n2) <= tol * L * s


def same_value(x: float, y: float, L: float = 1.0, tol: float = GEOMETRY) -> bool:
    """Two lengths agree: ``|x − y| ≤ tol · max(|x|, |y|, L)``.

    >>> same_value(1.0, 1.0 + 1e-9), same_value(1.0, 1.001)
    (True, False)
    """
    return bool(abs(x - y) <= tol * max(abs(x), abs(y), L))


def is_negligible(x, scale: float, tol: float = ROUNDOFF) -> bool:
    """``|x|`` is at round-off relative to ``scale`` (for printing: a 1e-17 in
    a unit-size result is a zero)."""
    return bool(abs(x) <= tol * max(abs(scale), 1e-300))
