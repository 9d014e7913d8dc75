"""Friction cones of the contact models, exact and linearised.

A hard finger's cone ``{λ : ‖(λt, λo)‖ ≤ μ λn}`` (planar ``|λt| ≤ μ λn``), a soft
finger's ``‖(λt, λo)‖ ≤ μ λn, |λs| ≤ μ_t λn`` (docs/closure.md: the soft-finger
cone), a frictionless contact's ``λn ≥ 0``. :func:`polyhedral_cone` gives the
inscribed polyhedral cone used by the linearised closure and the quality
measures; :func:`cone_kind` and :func:`kept_components` tell which components a
contact's cone keeps (``mu = 0`` keeps only the normal).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from mobility.grasp.blocks import ContactBlock

__all__ = ["polyhedral_cone", "cone_kind", "kept_components", "sphere_polytope"]


@lru_cache(maxsize=32)
def sphere_polytope(edges: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertices on the unit sphere and the facets (a·x ≤ b) of their hull.

    Rings of ``edges`` points at latitudes 0 and ±45° (the 45° rings turned by half
    a step) plus the poles: an inscribed polytope, used for the soft-finger cone.
    """
    from scipy.spatial import ConvexHull

    th = 2 * np.pi * np.arange(edges) / edges
    half = th + np.pi / edges
    c45 = math.sqrt(0.5)
    pts = [np.c_[np.cos(th), np.sin(th), np.zeros(edges)],
           np.c_[c45 * np.cos(half), c45 * np.sin(half), np.full(edges, c45)],
           np.c_[c45 * np.cos(half), c45 * np.sin(half), np.full(edges, -c45)],
           np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])]
    V = np.vstack(pts)
    hull = ConvexHull(V)
    eq = hull.equations
    a, b = eq[:, :3], -eq[:, 3]
    # merge coplanar triangles
    key = np.round(np.c_[a, b], 10)
    _, idx = np.unique(key, axis=0, return_index=True)
    return V, a[np.sort(idx)], b[np.sort(idx)]


def polyhedral_cone(block: ContactBlock, d: int, edges: int = 8) -> np.ndarray:
    """Generators (edges) of the linearised friction cone of one contact.

    Returns ``(size, n_e) float``: columns are contact-force vectors in the
    contact's component order with unit normal component. The cone is inscribed in
    the exact one (never more optimistic): hard finger ``n + μ(cos θ_j t + sin θ_j o)``,
    ``θ_j = 2πj/edges``; planar hard finger ``n ± μ t`` (exact); soft finger
    ``n + μ x_j t + μ y_j o + μ_t z_j m`` for the vertices ``(x, y, z)`` of a polytope
    inscribed in the unit sphere (``edges`` per ring, rings at 0 and ±45°, poles).
    A contact with ``μ = 0`` keeps only its normal (and a soft finger its torsion).

    >>> polyhedral_cone(ContactBlock("hard_finger", 0.5), 3).tolist()
    [[1.0, 1.0], [0.5, -0.5]]
    """
    size = block.size(d)
    kind = cone_kind(block, d)
    out = []
    if kind == "ray":
        out = [np.eye(size)[:, 0]]
    elif kind == "planar":
        out = [np.r_[1.0, block.mu], np.r_[1.0, -block.mu]]
    elif kind == "cone":
        th = 2 * np.pi * np.arange(edges) / edges
        for t in th:
            g = np.zeros(size)
            g[0], g[1], g[2] = 1.0, block.mu * math.cos(t), block.mu * math.sin(t)
            out.append(g)
    elif kind == "torsion":
        for sgn in (1.0, -1.0):
            g = np.zeros(size)
            g[0], g[3] = 1.0, sgn * block.torsion
            out.append(g)
    elif kind == "ellipse":
        V, _, _ = sphere_polytope(edges)
        for x, y, z in V:
            out.append(np.array([1.0, block.mu * x, block.mu * y, block.torsion * z]))
    return np.array(out).T


def cone_kind(block: ContactBlock, d: int) -> str:
    if block.model == "frictionless":
        return "ray"
    mu = block.mu or 0.0
    if d == 3:
        return "planar" if mu > 0 else "ray"
    if block.model == "hard_finger":
        return "cone" if mu > 0 else "ray"
    tor = block.torsion or 0.0
    if mu > 0 and tor > 0:
        return "ellipse"
    if mu > 0:
        return "cone"
    return "torsion" if tor > 0 else "ray"


def kept_components(kind: str) -> tuple[int, ...]:
    return {"ray": (0,), "planar": (0, 1), "cone": (0, 1, 2), "torsion": (0, 3),
            "ellipse": (0, 1, 2, 3)}[kind]
