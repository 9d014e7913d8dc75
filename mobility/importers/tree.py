"""Joint coordinates: a spanning tree of joints with joint values, plus
loop-closing joints, to the world-coordinate document of FORMAT.md.

Every importer (DH chains, URDF, MJCF) builds a :class:`Tree` and this module
does the rest, once:

- **forward kinematics on SE(3)** [MLS §2.4, product of exponentials in the
  local form of URDF]: ``T_child = T_parent · T_origin · M(q)`` where
  ``T_origin`` places the joint frame on the parent at q = 0 and ``M(q)`` is
  the joint's motion in its own frame (rotation ``exp(q [a]×)`` about the axis
  a for a revolute, translation ``q a`` for a prismatic, ``(x, y, θ)`` in the
  plane normal to a for a planar joint);
- the joint's world point and axis at the configuration are the origin and
  ``R · a`` of the world joint frame ``T_parent · T_origin``;
- **loop-closing joints** carry a frame on each of their two bodies; they must
  coincide in the assembled configuration. :func:`close_loops` is the one place
  where the configuration is made to close: today it measures each loop
  joint's residual and refuses (:class:`~mobility.errors.InputError` naming
  the joint and its residual) when it exceeds :data:`POSITION_TOL` × L or
  :data:`ANGLE_TOL`; an assembly solver (Levenberg–Marquardt projection onto
  the closure manifold) is to be called there.
- **couplings** (URDF ``mimic``, MJCF equality ``joint``) are kept as linear
  equations between two joints' rates, the document's ``couplings`` key.

References
----------
.. [MLS] R. M. Murray, Z. Li, S. S. Sastry, *A Mathematical Introduction to
   Robotic Manipulation*, CRC 1994, §2.2 (Rodrigues' formula), §3.2.

Examples
--------
>>> import numpy as np
>>> t = Tree(file="<string>", ground="ground")
>>> t.add_joint(TreeJoint("A", "revolute", "ground", "l1", np.eye(4), (0, 0, 1), (np.pi / 2,)))
>>> t.add_joint(TreeJoint("B", "revolute", "l1", "l2", translation((1, 0, 0)), (0, 0, 1), (0.0,)))
>>> doc = world_document(t)
>>> np.round(doc["joints"][1]["point"], 12).tolist()
[0.0, 1.0, 0.0]
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from mobility.errors import InputError
from mobility.screws import skew

__all__ = ["Tree", "TreeJoint", "LoopJoint", "Coupling", "forward_kinematics", "world_document",
           "close_loops", "translation", "rotation", "transform", "rpy_matrix", "POSITION_TOL",
           "ANGLE_TOL", "TREE_TYPES"]

#: A loop joint closes when its frames' origins differ by at most this times
#: the characteristic length L of the model (the largest distance of a body
#: frame from their centroid; 1 when all coincide) ...
POSITION_TOL = 1e-6
#: ... and their axes (fixed joints: their frames) by at most this angle, radians.
ANGLE_TOL = 1e-6

#: Tree joint types: freedoms of the child relative to the parent.
TREE_TYPES = {"revolute": 1, "prismatic": 1, "fixed": 0, "planar": 3, "spherical": 3,
              "floating": 6}


def translation(p) -> np.ndarray:
    """The homogeneous transform of a pure translation."""
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=float)
    return T


def rotation(axis, angle: float) -> np.ndarray:
    """Rodrigues' formula [MLS eq. 2.14]: exp(angle [a]×) for a unit axis a (3 x 3).

    >>> np.round(rotation((0, 0, 1), np.pi / 2) @ [1, 0, 0], 12).tolist()
    [0.0, 1.0, 0.0]
    """
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    K = skew(a)
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    """URDF fixed-axis roll–pitch–yaw: R = Rz(y) Ry(p) Rx(r)."""
    return rotation((0, 0, 1), y) @ rotation((0, 1, 0), p) @ rotation((1, 0, 0), r)


def transform(R=None, p=None) -> np.ndarray:
    """The 4 x 4 transform with rotation R (default I) and translation p (default 0)."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


@dataclass
class TreeJoint:
    """A joint of the spanning tree: ``child``'s frame is
    ``T_parent · origin · M(q)``. ``axis`` is in the joint frame; ``q`` holds
    the joint's values (0, 1 or 3 numbers; a floating joint: the 4 x 4 pose
    as ``origin`` and no values). ``place`` names it in messages
    (``joint 'finger_2'``)."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: tuple | None = None
    q: tuple = ()
    place: str = ""
    locked: bool = False


@dataclass
class LoopJoint:
    """A loop-closing joint between ``body_a`` and ``body_b``: its frame is
    ``frame_a`` on body a and ``frame_b`` on body b (4 x 4, in the bodies'
    frames); ``axis`` in the joint frame. Types: revolute, prismatic,
    spherical, fixed."""

    name: str
    type: str
    body_a: str
    body_b: str
    frame_a: np.ndarray
    frame_b: np.ndarray
    axis: tuple | None = None
    place: str = ""


@dataclass
class Coupling:
    """``rate(follower) = ratio · rate(leader)``: a linear equation between
    two 1-freedom joints' rates (URDF ``mimic``, MJCF equality ``joint``
    linearised at the configuration)."""

    name: str
    follower: str
    leader: str
    ratio: float
    place: str = ""


@dataclass
class Tree:
    """A model in joint coordinates; see the module docstring."""

    file: str
    ground: str = "ground"
    name: str = ""
    description: str = ""
    source: str = ""
    joints: list = field(default_factory=list)
    loops: list = field(default_factory=list)
    couplings: list = field(default_factory=list)
    bodies: list = field(default_factory=list)  # names, in order of appearance
    shapes: dict = field(default_factory=dict)  # body -> (shape mapping, 4x4 pose on the body)
    free: list = field(default_factory=list)  # bodies whose floating joint was kept free
    extra_bodies: list = field(default_factory=list)  # world-document body mappings (objects)

    def add_body(self, name: str) -> None:
        if name != self.ground and name not in self.bodies:
            self.bodies.append(name)

    def add_joint(self, j: TreeJoint) -> None:
        self.add_body(j.parent)
        self.add_body(j.child)
        self.joints.append(j)


def _motion(j: TreeJoint) -> np.ndarray:
    """M(q): the child's motion in the joint frame."""
    if j.type in ("fixed", "floating") or j.locked and not j.q:
        return np.eye(4)
    if j.type == "revolute":
        return transform(rotation(j.axis, j.q[0]))
    if j.type == "prismatic":
        a = np.asarray(j.axis, dtype=float)
        return translation(j.q[0] * a / np.linalg.norm(a))
    if j.type == "planar":
        from mobility.screws import perpendiculars
        u, w = (np.asarray(v, dtype=float) for v in perpendiculars(np.asarray(j.axis, dtype=float)))
        u, w = u / np.linalg.norm(u), w / np.linalg.norm(w)
        x, y, th = (tuple(j.q) + (0.0, 0.0, 0.0))[:3]
        return transform(rotation(j.axis, th), x * u + y * w)
    if j.type == "spherical":
        return transform(_rotvec(j.q)) if j.q else np.eye(4)
    raise InputError("<tree>", j.place or f"joint {j.name!r}", "a tree joint type", repr(j.type))


def _rotvec(q) -> np.ndarray:
    v = np.asarray(q, dtype=float)
    n = float(np.linalg.norm(v))
    return np.eye(3) if n == 0 else rotation(v / n, n)


def forward_kinematics(tree: Tree) -> dict:
    """World pose (4 x 4) of every body: ground at I, then each joint's child
    from its parent (joints in any order; each body is the child of one joint).

    Raises InputError for a body that is the child of two tree joints or is
    not reached from ground.
    """
    by_child: dict[str, TreeJoint] = {}
    for j in tree.joints:
        if j.child in by_child:
            raise InputError(tree.file, j.place or f"joint {j.name!r}",
                             "one parent joint per body (a tree); close loops with a loop joint",
                             f"{j.child!r} is also the child of {by_child[j.child].name!r}")
        if j.child == tree.ground:
            raise InputError(tree.file, j.place or f"joint {j.name!r}", "ground never a child",
                             f"{j.child!r}")
        by_child[j.child] = j
    poses = {tree.ground: np.eye(4)}
    for b in tree.bodies:  # iterative: deep trees (hundreds of links) need no recursion
        chain, seen = [], set()
        while b not in poses:
            if b not in by_child or b in seen:
                raise InputError(tree.file, f"body {b!r}", "a body joined to ground by tree joints",
                                 "no path to ground" if b not in by_child else "a cycle of parents")
            seen.add(b)
            chain.append(by_child[b])
            b = by_child[b].parent
        for j in reversed(chain):
            poses[j.child] = poses[j.parent] @ j.origin @ _motion(j)
    return poses


def _angle(u, v) -> float:
    u = np.asarray(u, dtype=float) / np.linalg.norm(u)
    v = np.asarray(v, dtype=float) / np.linalg.norm(v)
    return float(math.atan2(np.linalg.norm(np.cross(u, v)), abs(float(u @ v))))


def loop_residual(lj: LoopJoint, poses: dict) -> tuple[float, float]:
    """(position error, angle error) of a loop joint's two world frames.

    Position: the distance of the frame origins (prismatic: of origin b from
    the line through origin a along the axis). Angle: between the two axes
    (revolute, prismatic), the rotation angle of R_aᵀ R_b (fixed), none
    (spherical).
    """
    Ta = poses[lj.body_a] @ lj.frame_a
    Tb = poses[lj.body_b] @ lj.frame_b
    d = Tb[:3, 3] - Ta[:3, 3]
    if lj.type == "prismatic":
        a = Ta[:3, :3] @ np.asarray(lj.axis, dtype=float)
        a = a / np.linalg.norm(a)
        d = d - (d @ a) * a
    pos = float(np.linalg.norm(d))
    if lj.type in ("revolute", "prismatic"):
        ax = np.asarray(lj.axis, dtype=float)
        ang = _angle(Ta[:3, :3] @ ax, Tb[:3, :3] @ ax)
    elif lj.type == "fixed":
        Rr = Ta[:3, :3].T @ Tb[:3, :3]
        ang = float(math.acos(max(-1.0, min(1.0, (np.trace(Rr) - 1) / 2))))
    else:
        ang = 0.0
    return pos, ang


def _length(poses: dict) -> float:
    pts = np.array([T[:3, 3] for T in poses.values()])
    L = float(np.max(np.linalg.norm(pts - pts.mean(axis=0), axis=1))) if len(pts) else 0.0
    return L if L > 1e-12 else 1.0


def close_loops(tree: Tree, poses: dict) -> dict:
    """Make the configuration close every loop joint; return the body poses.

    The one place where assembly belongs: an assembly solver would project
    the tree's joint values onto the closure manifold here and return the
    assembled poses. Today the configuration must already close: each loop
    joint's residual (:func:`loop_residual`) must be within
    :data:`POSITION_TOL` · L and :data:`ANGLE_TOL`, else InputError naming the
    loop joint and its residual.
    """
    L = _length(poses)
    for lj in tree.loops:
        pos, ang = loop_residual(lj, poses)
        if pos > POSITION_TOL * L or ang > ANGLE_TOL:
            raise InputError(
                tree.file, lj.place or f"loop joint {lj.name!r}",
                f"a loop joint whose two frames coincide at the given joint values (within "
                f"{POSITION_TOL:g}·L = {POSITION_TOL * L:.3g} in position, {ANGLE_TOL:g} rad in angle)",
                f"a residual of {pos:.3g} in position and {ang:.3g} rad in angle between "
                f"{lj.body_a!r} and {lj.body_b!r}")
    return poses


def _vec(v) -> list:
    return [float(x) for x in np.asarray(v, dtype=float)]


def _clean(v, scale: float = 1.0) -> list:
    """Floats with round-off below 1e-14·scale set to 0 (so a DH axis that is
    exactly z stays exactly z)."""
    return [0.0 if abs(x) < 1e-14 * max(scale, 1.0) else float(x) for x in np.asarray(v, dtype=float)]


def _world_joint(name, jtype, parent, child, T, axis, locked=False) -> dict:
    d = {"name": name, "type": jtype, "bodies": [parent, child]}
    p = _clean(T[:3, 3], float(np.abs(T[:3, 3]).max()))
    if jtype in ("revolute", "prismatic", "planar"):
        a = T[:3, :3] @ np.asarray(axis, dtype=float)
        d["axis"] = _clean(a / np.linalg.norm(a))
    d["point"] = p
    if locked:
        d["locked"] = True
    return d


def world_document(tree: Tree) -> dict:
    """The world-coordinate document (FORMAT.md) of a tree at its joint values.

    Floating joints give no joint (the child is a free body); a body welded
    by a tree ``fixed`` joint keeps its own name and a fixed joint.
    """
    poses = close_loops(tree, forward_kinematics(tree))
    bodies = []
    for b in tree.bodies:
        entry: dict = {"name": b}
        if b in tree.shapes:
            shape, local = tree.shapes[b]
            Tw = poses[b] @ local
            entry["shape"] = shape
            entry["pose"] = {"position": _clean(Tw[:3, 3]),
                             "rotation": [_clean(r) for r in Tw[:3, :3]]}
        bodies.append(entry)
    bodies += tree.extra_bodies
    joints = []
    for j in tree.joints:
        if j.type == "floating":
            continue
        Tj = poses[j.parent] @ j.origin
        joints.append(_world_joint(j.name, j.type, j.parent, j.child, Tj, j.axis, j.locked))
    for lj in tree.loops:
        Tj = poses[lj.body_a] @ lj.frame_a
        joints.append(_world_joint(lj.name, lj.type, lj.body_a, lj.body_b, Tj, lj.axis))
    ground: str | dict = tree.ground  # a name, or the ground body's entry with its shape
    if ground in tree.shapes:  # e.g. a palm: contacts with it are found too
        shape, local = tree.shapes[ground]
        ground = {"name": ground, "shape": shape,
                  "pose": {"position": _clean(local[:3, 3]), "rotation": [_clean(r) for r in local[:3, :3]]}}
    doc: dict = {"name": tree.name or tree.file, "bodies": [ground] + bodies, "joints": joints}
    if tree.ground != "ground":
        doc["ground"] = tree.ground
    if tree.description:
        doc["description"] = tree.description
    if tree.source:
        doc["source"] = tree.source
    if tree.couplings:
        doc["couplings"] = [{"name": c.name, "joints": [c.follower, c.leader], "ratio": float(c.ratio)}
                            for c in tree.couplings]
    return doc
