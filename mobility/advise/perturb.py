"""Generic perturbations of a world-coordinate model: a joint's or contact's
point, axis or frame moved, with the exact twins (``point_q``, ``axis_q``, …)
written from the moved floats, so the moved model is the file written with
those numbers.

World-coordinate models are assembled by construction (the Jacobian reads only
the joints' lines and points at the configuration), so a perturbed model is
again valid. Two uses, one implementation: the geometric conditions move one
item at a time along a drawn direction (:func:`joint_moves`,
:func:`contact_moves`, :mod:`mobility.advise.conditions`); the verification of
a proposal moves every item at random at once (:func:`perturbed`,
:mod:`mobility.advise.relax`).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from fractions import Fraction

import numpy as np

from mobility.model import Contact, Joint, Model

__all__ = ["exact_of", "rotate", "unit", "placed", "joint_moves", "contact_moves", "with_item", "perturbed",
           "AXIAL", "EPSILON"]

#: the size of a perturbation of the geometric conditions: a tilt of EPSILON radians, a
#: shift of EPSILON · L, a parameter changed by EPSILON of its value
EPSILON = 1e-2
#: joint types with an axis of rotation (in a planar model the axis is the plane's normal)
AXIAL = ("revolute", "helical", "cylindrical")


def exact_of(v):
    """The exact twin of a float vector: each float's exact binary value."""
    return None if v is None else tuple(Fraction(float(x)) for x in v)


def unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def rotate(v, k, angle):
    """v turned by ``angle`` about the unit axis k (Rodrigues' formula)."""
    v = np.asarray(v, dtype=float)
    return v * math.cos(angle) + np.cross(k, v) * math.sin(angle) + k * (k @ v) * (1 - math.cos(angle))


def placed(x, *, point=None, axis=None, axes=None, frame=None):
    """Joint or contact ``x`` with the given point, axis, axes (a joint's) or frame
    (a contact's, columns normal, tangents) in place of its own, their exact twins
    written from the floats."""
    change: dict = {}
    if point is not None:
        change.update(point=np.asarray(point, float), point_q=exact_of(point))
    if axis is not None:
        change.update(axis=np.asarray(axis, float), axis_q=exact_of(axis))
    if axes is not None:
        change.update(axes=tuple(axes), axes_q=tuple(exact_of(a) for a in axes))
    if frame is not None:
        change.update(frame=frame, frame_q=tuple(exact_of(frame[:, i]) for i in range(3)))
    return replace(x, **change)


def _across(a, rng, planar):
    """A random unit direction across ``a`` (in the plane z = 0 for a planar model)."""
    if planar:
        u = np.array([-a[1], a[0], 0.0]) if abs(a[2]) < 0.5 else np.array([*rng.normal(size=2), 0.0])
        return u / np.linalg.norm(u)
    while True:  # a draw along a (or nearly) is drawn again
        u = rng.normal(size=3)
        u -= (u @ a) * a
        if np.linalg.norm(u) > 1e-3:
            return u / np.linalg.norm(u)


def joint_moves(j: Joint, rng, planar):
    """The kinds of generic perturbation of joint ``j``, each as (kind, function of
    ε and the length L giving the moved joint): ``tilt`` (its axis, or a
    universal joint's two axes, turned by ε about a random direction across it),
    ``shift`` (an axial joint's point moved by ε·L across its axis), ``move``
    (another joint's point moved by ε·L). Directions are drawn once, so the ε
    steps of an order fit move the joint along one line."""
    out: list[tuple[str, Callable]] = []
    if j.locked or j.type == "fixed":
        return out  # a rigid connection carries every component wherever it is
    axis = None if j.axis is None else np.asarray(j.axis, dtype=float)
    if axis is not None and not (planar and j.type in AXIAL):
        k = np.array([0.0, 0.0, 1.0]) if planar else _across(axis, rng, False)
        out.append(("tilt", lambda eps, L, j=j, axis=axis, k=k: placed(j, axis=rotate(axis, k, eps))))
    if j.axes is not None:
        k = _across(np.asarray(j.axes[0], float), rng, False)
        out.append(("tilt", lambda eps, L, j=j, k=k: placed(
            j, axes=tuple(rotate(np.asarray(x, float), k, eps) for x in j.axes))))
    if j.point is not None and j.type != "prismatic":
        if axis is not None and j.type in AXIAL and not planar:
            out.append(("shift", _point_move(j, _across(axis, rng, False))))
        else:
            w = rng.normal(size=3) * (1, 1, 0 if planar else 1)
            out.append(("move", _point_move(j, w / np.linalg.norm(w))))
    return out


def _point_move(x, w):
    """The function of (ε, L) moving the point of joint or contact ``x`` by ε·L along w."""
    return lambda eps, L: placed(x, point=np.asarray(x.point, dtype=float) + eps * L * w)


def contact_moves(c: Contact, rng, planar):
    """A contact's perturbations (as :func:`joint_moves`): its frame turned about a
    direction across the normal (in a planar model, about z), its point moved
    across the normal (along it the line of the normal force stays)."""
    n = np.asarray(c.normal, dtype=float)
    k = np.array([0.0, 0.0, 1.0]) if planar else _across(n, rng, False)
    w = _across(n, rng, planar)

    def tilt(eps, L, c=c, k=k):
        return placed(c, frame=np.column_stack([rotate(c.frame[:, i], k, eps) for i in range(3)]))
    return [("tilt", tilt), ("move", _point_move(c, w))]


def with_item(model: Model, x) -> Model:
    """The model with joint (or contact) ``x`` in place of its namesake."""
    if isinstance(x, Contact):
        return replace(model, contacts=tuple(x if c.name == x.name else c for c in model.contacts))
    return replace(model, joints=tuple(x if j.name == x.name else j for j in model.joints),
                   inexact=tuple(model.inexact) + (x.place or x.name,))


def perturbed(model: Model, seed: int, eps: float) -> Model:
    """The model with every joint point and axis, contact point and normal moved at
    random by ``eps`` (relative to the characteristic length; radians for
    directions); a planar model's revolute axes stay normal to the plane."""
    from mobility.mechanism.constraints import scaling

    rng = np.random.default_rng(seed)
    L = scaling(model)[1]
    mask = np.array([1.0, 1.0, 0.0]) if model.planar else np.ones(3)

    def point(p):
        return None if p is None else np.asarray(p, float) + eps * L * mask * rng.standard_normal(3)

    def direction(a):
        return None if a is None else unit(np.asarray(a, float) + eps * mask * rng.standard_normal(3))

    joints = []
    for j in model.joints:
        P = point(j.point)
        a = None if (model.planar and j.type == "revolute") else direction(j.axis)
        axes = None if j.axes is None else tuple(direction(x) for x in j.axes)
        joints.append(placed(j, point=P, axis=a, axes=axes))
    contacts = []
    for c in model.contacts:
        P = point(c.point)
        n = direction(c.frame[:, 0])
        t = unit(c.frame[:, 1] - (c.frame[:, 1] @ n) * n)
        contacts.append(placed(c, point=P, frame=np.column_stack([n, t, np.cross(n, t)])))
    return replace(model, joints=tuple(joints), contacts=tuple(contacts))
