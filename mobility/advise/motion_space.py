"""Whether a modified mechanism keeps the original's motions: the space of its
instantaneous motions (every basis motion of
:func:`mobility.mechanism.analysis.analyze`, idle ones too), restricted to the
original bodies' twists, against the original's.

Each motion is the vector of the original moving bodies' twists [v; ω], moved to
the world origin (v₀ = v − ω × o for a twist given at a body's origin o) with v
divided by the characteristic length L, so lengths and angles weigh alike. Two
spaces are the same when they have the same dimension and their largest
principal angle (:func:`scipy.linalg.subspace_angles`, [BG]) is below
:data:`ANGLE`. An idle freedom of the modified mechanism whose restricted twist
lies in the original's space is one of the original's motions (a door on a ball
and a ball in a cylinder turns about the line through the two centres, which is
the door's own turn on its hinges [BL]), not a new spin.

References
----------
.. [BG] Å. Björck, G. H. Golub, "Numerical methods for computing angles between
   linear subspaces", Math. Comp. 27 (1973) 579–594.
.. [BL] D. L. Blanding, *Exact Constraint: Machine Design Using Kinematic
   Principles*, ASME Press 1999.
"""
from __future__ import annotations

import numpy as np

from mobility.mechanism.constraints import scaling

__all__ = ["ANGLE", "motion_vectors", "motions_kept", "idle_kept"]

#: the largest principal angle (rad) between two motion spaces taken as equal
ANGLE = 1e-6


def motion_vectors(model, motions, bodies, L: float) -> np.ndarray:
    """(motions, 6·bodies): each motion's twists of ``bodies`` (zero for a body it
    does not move) at the world origin, v scaled by 1/L."""
    out = np.zeros((len(motions), 6 * len(bodies)))
    for i, m in enumerate(motions):
        for k, b in enumerate(bodies):
            t = m.twists.get(b)
            if t is None:
                continue
            t = np.asarray(t, float)
            d = len(t)
            v, w = (np.array([t[0], t[1], 0.0]), np.array([0.0, 0.0, t[2]])) if d == 3 else (t[:3], t[3:])
            o = np.asarray(model.body(b).origin, float)
            out[i, 6 * k:6 * k + 3] = (v - np.cross(w, o)) / L
            out[i, 6 * k + 3:6 * k + 6] = w
    return out


def _basis(M: np.ndarray) -> np.ndarray:
    """An orthonormal basis (columns) of the row space of M."""
    if M.size == 0:
        return np.zeros((M.shape[1], 0))
    u, s, vt = np.linalg.svd(M, full_matrices=False)
    r = int(np.sum(s > 1e-9 * max(float(s[0]), 1e-300)))
    return vt[:r].T


def motions_kept(original, r0, modified, r1) -> dict:
    """``kept`` (the same space), ``dimension`` [original, modified] and ``angle``
    (the largest principal angle, rad; None when the dimensions differ) of the
    two mechanisms' motions on the original moving bodies."""
    from scipy.linalg import subspace_angles

    bodies = list(original.moving_bodies)
    L = scaling(original)[1]
    A = _basis(motion_vectors(original, r0.motions, bodies, L))
    B = _basis(motion_vectors(modified, r1.motions, bodies, L))
    dims = [A.shape[1], B.shape[1]]
    if dims[0] != dims[1]:
        return {"kept": False, "dimension": dims, "angle": None}
    angle = float(np.max(subspace_angles(A, B))) if dims[0] else 0.0
    return {"kept": bool(angle < ANGLE), "dimension": dims, "angle": angle}


def idle_kept(original, r0, modified, r1) -> list:
    """Each idle freedom of the modified mechanism: ``words`` (what moves, the
    analysis' words) and ``original`` (its twist on the original bodies lies in
    the original's motions: it is one of them, not a new spin)."""
    bodies = list(original.moving_bodies)
    L = scaling(original)[1]
    A = _basis(motion_vectors(original, r0.motions, bodies, L))
    out = []
    for m in r1.motions:
        if m.kind != "idle":
            continue
        x = motion_vectors(modified, [m], bodies, L)[0]
        size = float(np.linalg.norm(x))
        inside = size > 0 and float(np.linalg.norm(x - A @ (A.T @ x))) <= ANGLE * size
        words = "; ".join(f"{b}: {w}" for b, w in m.words.items())
        out.append({"words": words, "original": bool(inside)})
    return out
