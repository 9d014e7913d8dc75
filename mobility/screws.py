"""Screws: skew matrices, twist and wrench transforms, contact frames, and
the screw (axis, pitch) of a twist or wrench (in words: :mod:`mobility.words`).

Conventions (``docs/conventions.md``): a twist is ``[v; ω]`` with v the
velocity of the point at the reference point; a wrench is ``[f; m]`` with m the
moment about the reference point. The small vector functions here work on any
number type (floats or :class:`fractions.Fraction`), so exact rank uses the same
formulas as floating point.

References
----------
.. [PT] D. Prattichizzo, J. C. Trinkle, "Grasping", Springer Handbook of
   Robotics, 2008, ch. 28 (2nd ed. 2016, ch. 38): eqs. 28.2–28.5.
.. [H] K. H. Hunt, *Kinematic Geometry of Mechanisms*, Oxford 1978, § 2 (the axis and
   pitch of a twist).
.. [LN] The lecture notes, ``shared/seed/grasping-notes.md``, pp. 3–6.
"""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from mobility.vectors import cross, cross3

__all__ = [
    "dot", "skew", "twist_transform", "complete_frame", "complete_frame_q",
    "complete_frame_2d", "frame_from_normal",
    "perpendiculars", "frame_bar", "twist_screw", "wrench_screw", "Screw",
    "unit_direction", "direction_scaled",
]

# -- generic vector arithmetic (floats or Fractions) --------------------------

def direction_scaled(v) -> np.ndarray | None:
    """``v`` times a power of two (exact, no rounding) that brings its largest
    component near 1 when it is outside [1e-100, 1e100], else ``v`` itself; None
    when ``v`` is zero (``-0.0`` included) or not finite. The norm of the result
    neither overflows (``1e160 * a``) nor underflows (``1e-320 * a``), and a
    moderate vector keeps its exact bits.

    >>> direction_scaled([2.0 ** -1070, 0.0, 0.0]).tolist()   # a subnormal, times 2**1070
    [0.5, 0.0, 0.0]
    >>> direction_scaled([3e160, 0.0, 4e160]).tolist() == [3e160 / 2**534, 0.0, 4e160 / 2**534]
    True
    >>> direction_scaled([-0.0, 0.0, 0.0]) is None
    True
    """
    if isinstance(v, (list, tuple)) and 0 < len(v) <= 6:  # the common case, in plain floats
        xs = [float(x) for x in v]
        if all(math.isfinite(x) for x in xs):
            m = max(abs(x) for x in xs)
            if 1e-100 <= m <= 1e100:
                return np.array(xs)
    v = np.asarray(v, dtype=float)
    if not v.size or not np.all(np.isfinite(v)):
        return None
    m = float(np.max(np.abs(v)))
    if m == 0.0:
        return None
    if 1e-100 <= m <= 1e100:
        return v
    return np.ldexp(v, -math.frexp(m)[1])


def unit_direction(v) -> np.ndarray | None:
    """The unit vector along ``v``, scale-free (:func:`direction_scaled` first):
    ``1e160 * a`` (whose squares overflow) and ``1e-320 * a`` (a subnormal,
    whose squares vanish) both give ``a / |a|``. None when ``v`` is zero or not finite.

    >>> unit_direction([0.0, 3e160, 4e160]).tolist()
    [0.0, 0.6, 0.8]
    >>> unit_direction([1e-320, 0.0, 0.0]).tolist()
    [1.0, 0.0, 0.0]
    """
    w = direction_scaled(v)
    return None if w is None else w / np.linalg.norm(w)


def dot(a, b):
    """a · b for sequences of any number type."""
    return sum(x * y for x, y in zip(a, b))


def skew(r) -> np.ndarray:
    """The cross-product matrix S(r), S(r) x = r × x [LN p. 4].

    >>> (skew([2, 0, 0]).T + 0.0).tolist()   # the notes' Sᵀ(r) for r = [2 0 0]
    [[0.0, 0.0, 0.0], [0.0, 0.0, 2.0], [0.0, -2.0, 0.0]]
    """
    rx, ry, rz = (float(v) for v in r)
    return np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]]) + 0.0


def twist_transform(r) -> np.ndarray:
    """P_iᵀ = [[I, S(r)ᵀ], [0, I]] (6 x 6): moves a twist from the reference
    point p to the point c = p + r, v_c = v_p + ω × r [LN p. 5, PT eq. 28.3].

    Its transpose P_i = [[I, 0], [S(r), I]] moves a wrench at c to p
    (m_p = m_c + r × f).

    >>> twist_transform([2, 0, 0]) @ [0, 0, 0, 0, 0, 1]   # spin about z, point at x=2
    array([0., 2., 0., 0., 0., 1.])
    """
    out = np.eye(6)
    out[:3, 3:] = skew(r).T
    return out


def frame_bar(R) -> np.ndarray:
    """R̄_i = blockdiag(R_i, R_i) (6 x 6) [LN p. 5, PT eq. 28.4]."""
    R = np.asarray(R, dtype=float)
    out = np.zeros((6, 6))
    out[:3, :3] = R
    out[3:, 3:] = R
    return out


def _completion_axis(n) -> int:
    mags = [abs(v) for v in n]
    k = mags.index(max(mags))
    return (k + 2) % 3


# -- the frame-completion rule (docs/conventions.md): float, exact, planar -----
#
# One rule, three forms: k = index of the largest |n_k| (first on ties),
# e = world axis (k + 2) mod 3, t = e × n, o = n × t; planar t = (−n_y, n_x).

def complete_frame_q(n):
    """Exact completion of a normal to mutually orthogonal (n, t, o), not unit:
    ``t = e × n``, ``o = n × t`` with e the world axis chosen as in
    :func:`complete_frame`. Works on Fractions.

    >>> from fractions import Fraction as F
    >>> complete_frame_q((F(0), F(0), F(2)))[1:]
    ((Fraction(2, 1), Fraction(0, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(4, 1), Fraction(0, 1)))
    """
    e = [0, 0, 0]
    e[_completion_axis(n)] = 1
    t = cross(e, n)
    o = cross(n, t)
    return tuple(n), t, o


def _unit_normal(n, dim: int) -> np.ndarray:
    n = np.asarray(n, dtype=float).reshape(dim)
    nn = float(np.linalg.norm(n))
    if not nn > 0 or not np.isfinite(nn):
        raise ValueError(f"cannot complete a frame around {n.tolist()!r}")
    return n / nn


def complete_frame(n) -> np.ndarray:
    """The contact frame R = [n t o] (columns) completed from a normal (made
    unit), the documented way: k = argmax |n_k|, e = world axis (k + 2) mod 3,
    t = e × n / |e × n|, o = n × t. A zero or non-finite ``n`` is refused
    (ValueError).

    >>> complete_frame([0, 0, 1]).round(12).tolist()
    [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
    """
    n = _unit_normal(n, 3)
    _, t, o = complete_frame_q(list(n))
    t = np.array(t, dtype=float)
    t /= np.linalg.norm(t)
    o = cross3(n, t)
    return np.column_stack([n, t, o])


def complete_frame_2d(n) -> np.ndarray:
    """Planar contact frame ``[n t]`` (2 x 2) with ``t = (−n_y, n_x)``: the normal
    (made unit) turned a quarter turn counter-clockwise. Zero or non-finite
    ``n``: ValueError.

    >>> complete_frame_2d([0, 2]).tolist()
    [[0.0, -1.0], [1.0, 0.0]]
    """
    n = _unit_normal(n, 2)
    return np.column_stack([n, [-n[1], n[0]]])


def frame_from_normal(n, nq, planar: bool) -> tuple[np.ndarray, tuple]:
    """The contact frame of a normal, float and exact: ``(R, (n_q, t_q, o_q))``.

    ``R`` (3 x 3, columns n t o) is :func:`complete_frame` of the float normal
    ``n``; the exact columns (mutually orthogonal, not unit) come from the exact
    normal ``nq`` by :func:`complete_frame_q`. Planar (``planar=True``, z = 0
    embedding): t = (−n_y, n_x, 0) as :func:`complete_frame_2d`, o = z.

    >>> from fractions import Fraction as F
    >>> R, cols = frame_from_normal([1, 0, 0], (F(1), F(0), F(0)), True)
    >>> (R + 0.0).tolist(), cols[1]
    ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], (Fraction(0, 1), Fraction(1, 1), Fraction(0, 1)))
    """
    n = _unit_normal(n, 3)  # then complete_frame normalises again: kept, results are unchanged
    if planar:
        R = np.column_stack([n, [-n[1], n[0], 0.0], [0.0, 0.0, 1.0]])
        cols = (tuple(nq), (-nq[1], nq[0], Fraction(0)), (Fraction(0), Fraction(0), Fraction(1)))
        return R, cols
    return complete_frame(n), complete_frame_q(tuple(nq))


def perpendiculars(a):
    """Two directions u, w completing axis a (u = e × a, w = a × u, exact for
    Fractions, not normalised). For a along a world axis they are the other two
    world axes: a = z gives u = x, w = y."""
    _, u, w = complete_frame_q(a)
    return u, w


# -- screws of twists and wrenches --------------------------------------------

class Screw:
    """The screw of a twist or a wrench: ``kind`` is ``"rotation"``/``"force"``
    (pitch 0), ``"screw"`` (finite pitch), ``"translation"``/``"moment"``
    (infinite pitch) or ``"zero"``; ``point`` is the point of the axis nearest
    the reference point (None for infinite pitch), ``direction`` a unit vector,
    ``pitch`` length per radian (``inf`` for pure translation or moment) and
    ``magnitude`` |ω| (|f|) or |v| (|m|) for infinite pitch."""

    __slots__ = ("kind", "point", "direction", "pitch", "magnitude")

    def __init__(self, kind, point, direction, pitch, magnitude):
        self.kind, self.point, self.direction = kind, point, direction
        self.pitch, self.magnitude = pitch, magnitude

    def to_dict(self) -> dict:
        from mobility.plain import json_vector
        return {
            "kind": self.kind,
            "point": None if self.point is None else json_vector(self.point),
            "direction": None if self.direction is None else json_vector(self.direction),
            "pitch": None if not np.isfinite(self.pitch) else float(self.pitch),
            "magnitude": float(self.magnitude),
        }


def _screw(lin, ang, at, tol, names, length=1.0):
    """Common part of twist/wrench screws: (lin, ang) = (v, ω) or (m, f).
    The screw has infinite pitch (a translation, a pure moment) when
    ``|ω|·length ≤ tol·max(|ω|·length, |v|)``: over a scene of that size the
    rotation moves no point by more than ``tol`` of the translation (the pitch
    |v|/|ω| is beyond ``length/tol``), so the two are compared in one unit.
    (Plain floats: it runs for every wrench and twist put in words.)"""
    l0, l1, l2 = (float(x) for x in lin)
    a0, a1, a2 = (float(x) for x in ang)
    na, nl = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2), math.sqrt(l0 * l0 + l1 * l1 + l2 * l2)
    scale = max(na * length, nl, 1e-300)
    if na * length <= tol * scale or na < 1e-14:
        if nl < 1e-14:
            return Screw("zero", None, None, 0.0, 0.0)
        return Screw(names[1], None, np.array((l0 / nl, l1 / nl, l2 / nl)), np.inf, nl)
    pitch = (a0 * l0 + a1 * l1 + a2 * l2) / na ** 2
    t0, t1, t2 = (0.0, 0.0, 0.0) if at is None else (float(x) for x in at)
    n2 = na ** 2
    point = np.array((t0 + (a1 * l2 - a2 * l1) / n2, t1 + (a2 * l0 - a0 * l2) / n2,
                      t2 + (a0 * l1 - a1 * l0) / n2))
    kind = names[0] if abs(pitch) <= 1e-9 * max(1.0, math.sqrt(float(point @ point))) else "screw"
    return Screw(kind, point, np.array((a0 / na, a1 / na, a2 / na)), pitch if kind == "screw" else 0.0, na)


def twist_screw(twist, at=None, tol=1e-9, length=1.0) -> Screw:
    """The screw axis of a twist [v; ω] given at reference point ``at``.

    The axis passes through ``at + ω × v / |ω|²`` along ω with pitch
    ``ω·v / |ω|²`` [H §2]; ω = 0 is a translation along v, and so is a twist
    whose rotation moves points of a scene of size ``length`` by at most ``tol``
    of its translation (``|ω|·length ≤ tol·|v|``: a pitch beyond ``length/tol``).

    >>> s = twist_screw([0, -1, 0, 0, 0, 1])   # spin about z through (1, 0, 0)
    >>> s.kind, s.point.round(12).tolist(), s.pitch
    ('rotation', [1.0, 0.0, 0.0], 0.0)
    """
    t = np.asarray(twist, dtype=float)
    return _screw(t[:3], t[3:], at, tol, ("rotation", "translation"), float(length))


def wrench_screw(wrench, at=None, tol=1e-9) -> Screw:
    """The screw of a wrench [f; m] given at reference point ``at``: a force on
    the line through ``at + f × m / |f|²`` with pitch ``f·m / |f|²``; f = 0 is a
    pure moment.

    >>> s = wrench_screw([0, 0, 1, 0, -1, 0])   # force along z through (1, 0, 0)
    >>> s.kind, s.point.round(12).tolist()
    ('force', [1.0, 0.0, 0.0])
    """
    w = np.asarray(wrench, dtype=float)
    return _screw(w[3:], w[:3], at, tol, ("force", "moment"))
