"""Where a model's things sit in its pictures: the named points on each body,
where a joint is drawn, the meshes of the bodies' shapes at their poses, the
drawing's bounds and its characteristic length (the size every glyph is scaled
by)."""
from __future__ import annotations

import numpy as np

from mobility.model import Model

__all__ = ["characteristic_length", "model_bounds", "shape_mesh", "body_points", "joint_point",
           "points_by_body"]


def characteristic_length(model: Model) -> float:
    """The size of the drawing: the diagonal of the bounding box of the
    file's points and shapes (1 when they all coincide)."""
    lo, hi = model_bounds(model)
    L = float(np.linalg.norm(hi - lo))
    return L if L > 1e-12 else 1.0


def model_bounds(model: Model) -> tuple:
    P = [model.points()]
    for b in model.bodies:
        if b.shape is not None:
            V, _ = shape_mesh(b.shape, b.pose)
            P.append(V)
    allp = np.vstack(P) if P else np.zeros((1, 3))
    return allp.min(axis=0), allp.max(axis=0)


def shape_mesh(shape, pose) -> tuple:
    """A shape's triangle mesh at its pose (trimesh's primitives; a compound's
    elements, each at its pose on the body, in one mesh)."""
    import trimesh

    k = shape.kind
    if k == "compound":
        from mobility.geometry.compound import world_parts
        from mobility.geometry.poses import Pose
        meshes = [shape_mesh(s, p) for s, p in world_parts(shape, pose if pose is not None else Pose.identity())]
        offsets = np.cumsum([0] + [len(V) for V, _ in meshes[:-1]])
        return (np.vstack([V for V, _ in meshes]),
                np.vstack([F + o for (_, F), o in zip(meshes, offsets)]))
    if k == "box":
        m = trimesh.creation.box(extents=shape.params)
    elif k == "sphere":
        m = trimesh.creation.icosphere(subdivisions=2, radius=shape.params[0])
    elif k == "cylinder":
        m = trimesh.creation.cylinder(radius=shape.params[0], height=shape.params[1], sections=24)
    elif k == "capsule":
        m = trimesh.creation.capsule(radius=shape.params[0], height=shape.params[1], count=[12, 12])
    else:
        m = trimesh.Trimesh(np.asarray(shape.vertices), np.asarray(shape.faces), process=False)
    V = np.asarray(m.vertices, float)
    if pose is not None:
        V = pose.apply(V)
    return V, np.asarray(m.faces)


def body_points(model: Model) -> dict:
    """The named points on each body (its joints' and contacts' points)."""
    pts: dict = {b.name: [] for b in model.bodies}
    for j in model.joints:
        p = j.point if j.point is not None else None
        if p is None:
            continue
        pts[j.parent].append((j.name, np.asarray(p, float)))
        pts[j.child].append((j.name, np.asarray(p, float)))
    for c in model.contacts:
        pts[c.hand].append((c.name, np.asarray(c.point, float)))
        pts[c.object].append((c.name, np.asarray(c.point, float)))
    return pts


def _prismatic_point(model: Model, j) -> np.ndarray:
    """Where to draw a prismatic joint given without a point: the mean of the
    other points of its two bodies (or of the file)."""
    pts = [p for b in (j.parent, j.child) for _, p in body_points(model)[b]]
    if not pts:
        pts = list(model.points())
    return np.mean(pts, axis=0) if pts else np.zeros(3)


def joint_point(model: Model, j) -> np.ndarray:
    return np.asarray(j.point, float) if j.point is not None else _prismatic_point(model, j)



def points_by_body(model: Model) -> dict:
    pts = body_points(model)
    out = {}
    for b in model.bodies:
        P = [p for _, p in pts[b.name]] + [np.asarray(b.origin, float)]
        if b.shape is not None:
            P += list(shape_mesh(b.shape, b.pose)[0])
        out[b.name] = np.array(P).reshape(-1, 3)
    return out
