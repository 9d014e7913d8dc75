"""Candidate contact points on a body's surface, from its shape: where
:func:`mobility.advise.grasp_advice.closing_contacts` tries one added contact.

The shapes are those of :mod:`mobility.geometry.shapes` (box, sphere,
cylinder, capsule, mesh), posed by the body's pose; each point comes with the
shape's inward unit normal there (the direction a contact force pushes the
object, FORMAT.md). Points stay off edges and rims, where the normal is not
defined.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["surface_candidates"]


def surface_candidates(body, planar: bool, *, n: int = 7) -> tuple[np.ndarray, np.ndarray, str]:
    """Points on a body's surface with the inward unit normals there, in world
    coordinates, from its shape and pose: ``(points (k, 3), normals (k, 3), note)``.

    Box: an ``n × n`` grid inside every face (fractions ±1/4, ±1/2, ±3/4 and 0
    of the half side for ``n = 7``: no edge, where the normal is undefined);
    sphere: ``n`` latitudes × 12 longitudes and the poles; cylinder and capsule:
    12 directions around × ``n`` heights on the side, and rings on the caps (the
    hemispheres of a capsule); a closed mesh: four points inside each face (its
    centroid and three towards its corners; at most 100 faces, evenly spread
    over the face list) with the inward face normals. Planar
    files: the shape's section by the plane z = 0 (a rectangle's sides, a
    circle of 24 points), normals in the plane. ``note`` says why there are
    none (no shape, an open mesh, a planar mesh, no section).
    """
    from mobility.geometry.poses import Pose

    shape = body.shape
    if shape is None:
        return np.zeros((0, 3)), np.zeros((0, 3)), f"the object {body.name!r} has no shape"
    pose = body.pose if body.pose is not None else Pose.identity()
    F = np.linspace(-1.0, 1.0, n + 2)[1:-1]
    P: list = []
    N: list = []

    def add(p, nrm):
        P.append(np.asarray(p, float))
        N.append(np.asarray(nrm, float))

    def box_faces(h, axes, heights):  # grid points inside the faces ±axis a, at the heights along the others
        for a in axes:
            b, c = [i for i in range(3) if i != a]
            for s_, u, v in ((s_, u, v) for s_ in (1.0, -1.0) for u in F for v in heights(c)):
                p = np.zeros(3)
                p[a], p[b], p[c] = s_ * h[a], u * h[b], v * (h[c] if c != 2 or not planar else 1.0)
                add(p, -s_ * np.eye(3)[a])

    def around(r, z, inward, k=12):  # k points on the circle of radius r at height z
        for t in 2 * np.pi * np.arange(k) / k:
            u = np.array([math.cos(t), math.sin(t), 0.0])
            add(r * u + [0, 0, z], -u if inward is None else inward)

    kind = shape.kind
    if planar:
        if kind == "mesh":
            return np.zeros((0, 3)), np.zeros((0, 3)), "candidate points on a mesh in a planar file are not sampled"
        z0 = -float(pose.p[2])  # the plane z = 0 in the body frame (planar poses turn about z)
        if kind == "box" and abs(z0) < shape.params[2] / 2:
            box_faces(np.asarray(shape.params) / 2, (0, 1), lambda c: F if c != 2 else [z0])
        elif kind != "box":
            r, half = shape.params[0], (shape.params[1] / 2 if len(shape.params) > 1 else 0.0)
            over = max(abs(z0) - half, 0.0) if kind == "capsule" else abs(z0) if kind == "sphere" else 0.0
            rho = r if kind == "cylinder" and abs(z0) < half else math.sqrt(max(r * r - over ** 2, 0.0))
            if rho > 0 and (kind != "cylinder" or abs(z0) < half):
                around(rho, z0, None, 24)
    elif kind == "box":
        box_faces(np.asarray(shape.params) / 2, (0, 1, 2), lambda c: F)
    elif kind == "sphere":
        r = shape.params[0]
        for z in (1.0, -1.0):
            add([0, 0, r * z], [0, 0, -z])
        for th in math.pi * np.arange(1, n + 1) / (n + 1):
            for t in 2 * np.pi * np.arange(12) / 12:
                u = np.array([math.sin(th) * math.cos(t), math.sin(th) * math.sin(t), math.cos(th)])
                add(r * u, -u)
    elif kind in ("cylinder", "capsule"):
        r, half = shape.params[0], shape.params[1] / 2
        for z in F * half:
            around(r, z, None)
        for s_ in (1.0, -1.0):
            if kind == "cylinder":
                add([0, 0, s_ * half], [0, 0, -s_])
                for frac in (1 / 3, 2 / 3):
                    around(frac * r, s_ * half, [0, 0, -s_])
            else:
                add([0, 0, s_ * (half + r)], [0, 0, -s_])
                for th in (math.pi / 6, math.pi / 3):
                    for t in 2 * np.pi * np.arange(12) / 12:
                        u = np.array([math.sin(th) * math.cos(t), math.sin(th) * math.sin(t), s_ * math.cos(th)])
                        add(r * u + [0, 0, s_ * half], -u)
    else:  # mesh
        if not shape.closed:
            return np.zeros((0, 3)), np.zeros((0, 3)), "the object's mesh is not closed: no inward normal"
        T = np.asarray(shape.vertices)[np.asarray(shape.faces)]
        cross = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
        sign = -1.0 if float(np.einsum("ij,ij->", T[:, 0], cross)) >= 0 else 1.0  # outward winding: flip
        bary = np.array([[2, 2, 2], [4, 1, 1], [1, 4, 1], [1, 1, 4]]) / 6  # the centroid, three towards the corners
        for i in np.unique(np.linspace(0, len(T) - 1, min(len(T), 100)).round().astype(int)):
            if np.linalg.norm(cross[i]) > 0:
                for b in bary:
                    add(b @ T[i], sign * cross[i] / np.linalg.norm(cross[i]))
    if not P:
        return np.zeros((0, 3)), np.zeros((0, 3)), "the object's shape does not meet the plane z = 0"
    pts = pose.apply(np.array(P))
    nrm = pose.rotate(np.array(N))
    nrm = nrm / np.linalg.norm(nrm, axis=1)[:, None]
    scale = max(1.0, float(np.abs(pts).max()))
    return np.where(np.abs(pts) < 1e-12 * scale, 0.0, pts) + 0.0, np.where(np.abs(nrm) < 1e-12, 0.0, nrm) + 0.0, ""
