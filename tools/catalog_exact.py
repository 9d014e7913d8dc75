"""Exact geometry for the catalog generator (sympy): rational angles, DH frames, vectors.

Angles are given by a rational half-angle tangent t, so cos and sin are rational; DH twists of
+-90 degrees are exact; 120-degree layouts use sqrt(3). See tools/make_catalog.py.
"""
from __future__ import annotations

import sympy as sp

Q = sp.Rational
SQRT3 = sp.sqrt(3)


def ht(t):
    """(cos, sin) of the angle whose half-angle tangent is t: rational for rational t."""
    t = sp.sympify(t)
    return ((1 - t**2) / (1 + t**2), 2 * t / (1 + t**2))


ZERO = (sp.Integer(1), sp.Integer(0))    # 0 degrees
PLUS90 = (sp.Integer(0), sp.Integer(1))  # +90 degrees
MINUS90 = (sp.Integer(0), sp.Integer(-1))
DEG120 = (Q(-1, 2), SQRT3 / 2)
DEG240 = (Q(-1, 2), -SQRT3 / 2)


def add(a, b):
    """Angle sum on (cos, sin) pairs."""
    return (sp.expand(a[0] * b[0] - a[1] * b[1]), sp.expand(a[1] * b[0] + a[0] * b[1]))


def neg(a):
    return (a[0], -a[1])


def vec(*xs):
    xs = [sp.sympify(x) for x in xs]
    assert not any(x.has(sp.Float) for x in xs), xs  # exact numbers only
    return sp.Matrix(xs)


def dh(theta, d, a, alpha):
    """Standard DH transform Rz(theta) Tz(d) Tx(a) Rx(alpha); angles as exact (cos, sin) pairs."""
    ct, st = theta
    ca, sa = alpha
    d, a = sp.sympify(d), sp.sympify(a)
    return sp.Matrix([[ct, -st * ca, st * sa, a * ct],
                      [st, ct * ca, -ct * sa, a * st],
                      [0, sa, ca, d],
                      [0, 0, 0, 1]])


def dh_frames(rows):
    """Frames F0 = world, F_i = F_{i-1} * dh(row_i); joint i's axis is F_{i-1}'s z through its origin."""
    frames = [sp.eye(4)]
    for row in rows:
        frames.append((frames[-1] * dh(*row)).applyfunc(sp.expand))
    return frames


def axis_of(frame):
    """(point, direction) of a frame's z axis."""
    return frame[:3, 3], frame[:3, 2]


def rot_x(cs):
    c, s = cs
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def cross(a, b):
    return sp.Matrix(a).cross(sp.Matrix(b)).applyfunc(sp.expand)


# ---------------------------------------------------------------------------------------------


def p2(x, y):
    return vec(x, y)


def p3(x, y, z):
    return vec(x, y, z)
