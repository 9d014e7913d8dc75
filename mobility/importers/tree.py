"""Joint coordinates: a spanning tree of joints with joint values, plus
loop-closing joints, to the world-coordinate document of FORMAT.md.

Every importer (DH chains, URDF, MJCF) builds a :class:`Tree` and this module
does the rest, once:

- **forward kinematics on SE(3)** [MLS §2.4, product of exponentials in the
  local form of URDF]: ``T_child = T_parent · T_origin · M(q)`` where
  ``T_origin`` places the joint frame on the parent at q = 0 and ``M(q)`` is
  the joint's motion in its own frame (rotation ``exp(q [a]×)`` about the axis
  a for a revolute, translation ``q a`` for a prismatic, ``(x, y, θ)`` in the
  plane normal to a for a planar joint, the rotation of a unit quaternion for
  a spherical joint); every rotation about an axis is the package's one
  exponential map, :func:`mobility.mechanism.position.exp_twists`, for all
  joints at once;
- the joint's world point and axis at the configuration are the origin and
  ``R · a`` of the world joint frame ``T_parent · T_origin``;
- **loop-closing joints** carry a frame on each of their two bodies; they must
  coincide in the assembled configuration. :func:`close_loops` is the one place
  where the configuration is made to close: it measures each loop joint's
  residual; above :data:`POSITION_TOL` × L or :data:`ANGLE_TOL` it assembles
  (:func:`mobility.mechanism.assembly.assemble`, Levenberg–Marquardt
  projection onto the closure manifold), warns with the residual before and
  after and the joints moved, and refuses
  (:class:`~mobility.errors.InputError` naming the loop joint and its
  residual) when the loops do not close or closing them would move a joint by
  more than :data:`ASSEMBLY_MAX_MOVE` (the input is then wrong, not imprecise).
- **couplings** (URDF ``mimic``, MJCF equality ``joint``) are kept as linear
  equations between two joints' rates, the document's ``couplings`` key.

References
----------
.. [MLS] R. M. Murray, Z. Li, S. S. Sastry, *A Mathematical Introduction to
   Robotic Manipulation*, CRC 1994, §2.2 (exponential coordinates of rotation), §3.2.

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

from mobility.errors import InputError, warn
from mobility.geometry.poses import rotation_from_quat
from mobility.mechanism.position import exp_twists

__all__ = ["Tree", "TreeJoint", "LoopJoint", "Coupling", "forward_kinematics", "world_document", "body_shape",
           "close_loops", "translation", "rotation", "rotations", "transform", "POSITION_TOL",
           "ANGLE_TOL", "ASSEMBLY_MAX_MOVE", "TREE_TYPES"]

#: A loop joint closes when its frames' origins differ by at most this times
#: the characteristic length L of the model (the largest distance of a body
#: frame from their centroid; 1 when all coincide) ...
POSITION_TOL = 1e-6
#: ... and their axes (fixed joints: their frames) by at most this angle, radians.
ANGLE_TOL = 1e-6
#: A loop that is open is assembled when that moves no joint by more than this:
#: radians for a rotation, times L for a slide (docs/format.md "Model files").
#: A keyframe recorded from a soft-constraint simulation or joint values rounded
#: from a drawing are off by far less; a joint that would have to move more was
#: given wrong (another assembly branch, a wrong sign or unit), not imprecisely.
ASSEMBLY_MAX_MOVE = 0.1

#: Tree joint types: freedoms of the child relative to the parent.
TREE_TYPES = {"revolute": 1, "prismatic": 1, "fixed": 0, "planar": 3, "spherical": 3,
              "floating": 6}


def translation(p) -> np.ndarray:
    """The homogeneous transform of a pure translation."""
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=float)
    return T


def rotations(axes, angles) -> np.ndarray:
    """exp(θ_k [a_k]×) for the unit axes a_k along ``axes`` (k, 3) and the angles
    θ_k (k,): the rotations (k, 3, 3) of :func:`mobility.mechanism.position.exp_twists`
    [MLS eq. 2.14], the package's one exponential map, in one call.

    >>> R = rotations([(0, 0, 2), (1, 0, 0)], [np.pi / 2, np.pi])
    >>> np.round(R @ [0, 1, 0], 12).tolist()
    [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]
    """
    a = np.asarray(axes, dtype=float).reshape(-1, 3)
    th = np.asarray(angles, dtype=float).reshape(-1)
    if not len(a):
        return np.zeros((0, 3, 3))
    w = a / np.linalg.norm(a, axis=1)[:, None] * th[:, None]
    return exp_twists(np.concatenate([np.zeros_like(w), w], axis=1))[0]


def rotation(axis, angle: float) -> np.ndarray:
    """exp(angle [a]×) for the unit axis a along ``axis`` (3 x 3): :func:`rotations` of one.

    >>> np.round(rotation((0, 0, 1), np.pi / 2) @ [1, 0, 0], 12).tolist()
    [0.0, 1.0, 0.0]
    """
    return rotations([axis], [angle])[0]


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
    as ``origin`` and no values; a spherical joint: its rotation as a unit
    quaternion (w, x, y, z), MuJoCo's ball ``qpos``). ``place`` names it in messages
    (``joint 'finger_2'``). ``limits``: (lower, upper) of a revolute or prismatic
    joint's value, in the coordinate of ``q`` (None: no limit; a side None: open),
    written as the world joint's ``limits`` for ``close:`` (docs/format.md)."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: tuple | None = None
    q: tuple = ()
    place: str = ""
    locked: bool = False
    limits: tuple | None = None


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
    shapes: dict = field(default_factory=dict)  # body -> [(shape mapping, 4x4 pose on the body), ...]
    free: list = field(default_factory=list)  # bodies whose floating joint was kept free
    extra_bodies: list = field(default_factory=list)  # world-document body mappings (objects)
    _body_set: set = field(default_factory=set, repr=False, compare=False)

    def has_body(self, name: str) -> bool:
        """``name`` is a body of the tree (ground excluded); constant time."""
        if len(self._body_set) != len(self.bodies):  # bodies appended directly
            self._body_set = set(self.bodies)
        return name in self._body_set

    def add_body(self, name: str) -> None:
        if name != self.ground and not self.has_body(name):
            self.bodies.append(name)
            self._body_set.add(name)

    def add_joint(self, j: TreeJoint) -> None:
        self.add_body(j.parent)
        self.add_body(j.child)
        self.joints.append(j)


def _motions(joints) -> list:
    """M(q) of each joint: the child's motion in the joint frame (4 x 4), the
    rotations about axes all from one :func:`rotations` call."""
    out: list = []
    turn: list = []  # (index in out, axis, angle): revolute and planar joints
    for j in joints:
        M = np.eye(4)
        if j.type in ("fixed", "floating") or j.locked and not j.q:
            pass
        elif j.type == "revolute":
            turn.append((len(out), j.axis, j.q[0]))
        elif j.type == "prismatic":
            a = np.asarray(j.axis, dtype=float)
            M[:3, 3] = j.q[0] * a / np.linalg.norm(a)
        elif j.type == "planar":
            from mobility.screws import perpendiculars
            u, w = (np.asarray(v, dtype=float) for v in perpendiculars(np.asarray(j.axis, dtype=float)))
            u, w = u / np.linalg.norm(u), w / np.linalg.norm(w)
            x, y, th = (tuple(j.q) + (0.0, 0.0, 0.0))[:3]
            M[:3, 3] = x * u + y * w
            turn.append((len(out), j.axis, th))
        elif j.type == "spherical":  # q: a unit quaternion (w, x, y, z), as MuJoCo's ball qpos
            if j.q:
                M[:3, :3] = rotation_from_quat(*j.q)
        else:
            raise InputError("<tree>", j.place or f"joint {j.name!r}", "a tree joint type", repr(j.type))
        out.append(M)
    if turn:
        R = rotations([a for _, a, _ in turn], [th for _, _, th in turn])
        for (k, _, _), Rk in zip(turn, R):
            out[k][:3, :3] = Rk
    return out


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
    motion = dict(zip((j.child for j in tree.joints), _motions(tree.joints)))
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
            poses[j.child] = poses[j.parent] @ j.origin @ motion[j.child]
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
        if lj.type == "prismatic":
            ang = max(ang, _rotation_angle(Ta[:3, :3].T @ Tb[:3, :3]))
    elif lj.type == "fixed":
        ang = _rotation_angle(Ta[:3, :3].T @ Tb[:3, :3])
    else:
        ang = 0.0
    return pos, ang


def _rotation_angle(R) -> float:
    """The angle of a rotation matrix, acos((tr R − 1)/2)."""
    return float(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2))))


def _length(poses: dict) -> float:
    pts = np.array([T[:3, 3] for T in poses.values()])
    L = float(np.max(np.linalg.norm(pts - pts.mean(axis=0), axis=1))) if len(pts) else 0.0
    return L if L > 1e-12 else 1.0


def close_loops(tree: Tree, poses: dict) -> dict:
    """Make the configuration close every loop joint; return the body poses.

    Each loop joint's residual (:func:`loop_residual`) within
    :data:`POSITION_TOL` · L and :data:`ANGLE_TOL`: the poses as they are.
    Otherwise the configuration is assembled (:func:`_assemble`): projected
    onto the closure equations by :func:`mobility.mechanism.assembly.assemble`
    with every tree joint kept, a warning on stderr gives each open loop
    joint's residual before, the residual after and the joints moved; refused
    (InputError naming the loop joint and its residual) when the loops do not
    close or a joint would move by more than :data:`ASSEMBLY_MAX_MOVE`.
    """
    L = _length(poses)
    gaps = [(lj, *loop_residual(lj, poses)) for lj in tree.loops]
    open_ = [(lj, pos, ang) for lj, pos, ang in gaps if pos > POSITION_TOL * L or ang > ANGLE_TOL]
    if not open_:
        return poses
    return _assemble(tree, poses, open_, L)


def _gap_words(lj: LoopJoint, pos: float, ang: float) -> str:
    return (f"a residual of {pos:.3g} in position and {ang:.3g} rad in angle between "
            f"{lj.body_a!r} and {lj.body_b!r}")


def _refuse(tree: Tree, worst, L: float, why: str):
    lj, pos, ang = worst
    raise InputError(
        tree.file, lj.place or f"loop joint {lj.name!r}",
        f"a loop joint whose two frames coincide at the given joint values (within "
        f"{POSITION_TOL:g}·L = {POSITION_TOL * L:.3g} in position, {ANGLE_TOL:g} rad in angle), "
        f"or that assembly closes moving no joint more than {ASSEMBLY_MAX_MOVE:g} rad "
        f"(slides {ASSEMBLY_MAX_MOVE:g}·L = {ASSEMBLY_MAX_MOVE * L:.3g})",
        f"{_gap_words(lj, pos, ang)}; {why}")


def _child_end(lj: LoopJoint, poses: dict) -> dict:
    """Where a loop joint sits on its second body (``child_ends`` of
    :class:`~mobility.mechanism.position.PositionSystem`; the world document
    puts the joint where it sits on its first body)."""
    Ta = poses[lj.body_a] @ lj.frame_a
    Tb = poses[lj.body_b] @ lj.frame_b
    end: dict = {"point": Tb[:3, 3].tolist()}
    if lj.axis is not None:
        end["axis"] = (Tb[:3, :3] @ np.asarray(lj.axis, dtype=float)).tolist()
    if lj.type in ("fixed", "prismatic"):
        end["rotation"] = Tb[:3, :3] @ Ta[:3, :3].T
    return end


def _joint_moves(tree: Tree, old: dict, new: dict, L: float) -> list:
    """(joint name, signed change, unit, change over its bound) of every tree
    joint that moved: revolute angle about its axis, prismatic slide along it,
    the rotation angle (and slide) of spherical, planar and floating joints (a
    free body is moved within the same bound); from the
    relative pose D = M_old⁻¹ M_new of child to joint frame."""
    out = []
    for j in tree.joints:
        if j.type == "fixed":
            continue
        M = [np.linalg.inv(P[j.parent] @ j.origin) @ P[j.child] for P in (old, new)]
        D = np.linalg.inv(M[0]) @ M[1]
        R, t = D[:3, :3], D[:3, 3]
        if j.type == "revolute":
            a = np.asarray(j.axis, dtype=float) / np.linalg.norm(j.axis)
            s = 0.5 * float(a @ [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
            v = math.atan2(s, (np.trace(R) - 1) / 2)
            out.append((j.name, v, "rad", abs(v) / ASSEMBLY_MAX_MOVE))
        elif j.type == "prismatic":
            a = np.asarray(j.axis, dtype=float) / np.linalg.norm(j.axis)
            v = float(a @ t)
            out.append((j.name, v, "", abs(v) / (ASSEMBLY_MAX_MOVE * L)))
        else:
            v = _rotation_angle(R)
            out.append((j.name, v, "rad", max(v / ASSEMBLY_MAX_MOVE,
                                             float(np.linalg.norm(t)) / (ASSEMBLY_MAX_MOVE * L))))
    return out


def _kinematic_model(tree: Tree, poses: dict):
    """The Model of the tree's bodies and joints at ``poses`` (loop joints
    where they sit on their first body), built directly: the document of
    :func:`_document` with ``kinematics_only``, whose values need no validation
    (importers never import the file reader, :mod:`mobility.format`), with
    the couplings between its joints."""
    from fractions import Fraction

    from mobility.model import Body, Joint, Model

    def q(v):
        return None if v is None else tuple(Fraction(float(x)) for x in v)

    doc = _document(tree, poses, kinematics_only=True)
    zero = (Fraction(0),) * 3
    bodies = tuple(Body(b if isinstance(b, str) else b["name"], i, np.zeros(3), zero)
                   for i, b in enumerate(doc["bodies"]))
    joints = []
    for i, d in enumerate(doc["joints"]):
        P = np.asarray(d["point"], dtype=float)
        a = np.asarray(d["axis"], dtype=float) if "axis" in d else None
        joints.append(Joint(d["name"], i, d["type"], d["bodies"][0], d["bodies"][1], P, a, None, 0.0,
                            bool(d.get("locked", False)), q(P), q(a), None, Fraction(0), f"joints[{i}]"))
    from mobility.couplings import Coupling as RateCoupling

    names = {j.name for j in joints}
    couplings = tuple(RateCoupling(c.name, c.follower, c.leader, float(c.ratio), Fraction(float(c.ratio)),
                                   c.place) for c in tree.couplings if {c.follower, c.leader} <= names)
    return Model(file=tree.file, name=doc["name"], space="spatial", ground=tree.ground, bodies=bodies,
                 joints=tuple(joints), contacts=(), extra={"couplings": couplings} if couplings else {})


def _assemble(tree: Tree, poses: dict, open_: list, L: float) -> dict:
    """Close the open loops by :func:`mobility.mechanism.assembly.assemble` on
    the kinematic model (every joint and coupling, no shapes: a coupling holds
    its joints' changes in its ratio, exactly for a URDF mimic, to first order
    for an MJCF polynomial); see :func:`close_loops`."""
    from mobility.mechanism.assembly import assemble

    worst = max(open_, key=lambda g: max(g[1] / L, g[2]))
    ends = {lj.name: _child_end(lj, poses) for lj in tree.loops}
    try:
        a = assemble(_kinematic_model(tree, poses), child_ends=ends, world_model=False)
    except InputError as exc:
        _refuse(tree, worst, L, f"assembly cannot close it ({exc.found})")
    T = a.configuration.system.world_poses(a.configuration.poses)
    new = {b: T[b] @ P if b in T else P for b, P in poses.items()}
    moves = sorted(_joint_moves(tree, poses, new, L), key=lambda m: -m[3])
    moved = [m for m in moves if abs(m[1]) > 1e-9]

    def words(ms):
        return ", ".join(f"{n} {v:+.3g}{' ' + u if u else ''}" for n, v, u, _ in ms[:8]) + (
            f" and {len(ms) - 8} more" if len(ms) > 8 else "")

    if moves and moves[0][3] > 1.0:
        far = [m for m in moves if m[3] > 1.0]
        _refuse(tree, worst, L, f"closing it would move {words(far)} (more than the "
                f"{ASSEMBLY_MAX_MOVE:g} allowed: the joint values are wrong, not imprecise)")
    after = max(max(loop_residual(lj, new)[0] for lj in tree.loops), 0.0)
    gaps = "; ".join(f"loop joint {lj.name!r} was off by {pos:.3g} (position) and {ang:.3g} rad (angle)"
                     for lj, pos, ang in open_)
    warn(f"{tree.file}: assembled: {gaps}; joints moved {words(moved) or 'none'}; "
         f"largest loop residual now {after:.2g} ({a.iterations} Gauss–Newton steps)")
    return new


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
    return _document(tree, close_loops(tree, forward_kinematics(tree)))


def _pose_entry(T) -> dict:
    return {"position": _clean(T[:3, 3]), "rotation": [_clean(r) for r in T[:3, :3]]}


def _placed(shape, T) -> dict:
    return {"shape": shape, "pose": _pose_entry(T)}


def body_shape(tree: Tree, body: str, T) -> dict:
    """The ``shape`` and ``pose`` entries of a tree body at world pose ``T``
    (empty without shapes): one shape placed in the world, or several (a URDF
    link with several ``<collision>`` elements, an MJCF body with several geoms)
    as a compound, each with its pose on the body and the body's frame as the
    ``pose`` (docs/format.md: a body's ``shape`` as a list)."""
    shapes = tree.shapes.get(body, ())
    if not shapes:
        return {}
    if len(shapes) == 1:
        shape, local = shapes[0]
        return _placed(shape, T @ local)
    return {"shape": [{**shape, "pose": _pose_entry(local)} for shape, local in shapes],
            "pose": _pose_entry(T)}


def _document(tree: Tree, poses: dict, kinematics_only: bool = False) -> dict:
    """The world document at the body ``poses``; ``kinematics_only``: bodies,
    joints and loop joints alone (no shapes, objects, couplings, shape parts)."""
    bodies = []
    for b in tree.bodies:
        entry: dict = {"name": b}
        if not kinematics_only:
            entry.update(body_shape(tree, b, poses[b]))
        bodies.append(entry)
    if not kinematics_only:
        bodies += tree.extra_bodies
    joints = []
    for j in tree.joints:
        if j.type == "floating":
            continue
        Tj = poses[j.parent] @ j.origin
        joints.append(_world_joint(j.name, j.type, j.parent, j.child, Tj, j.axis, j.locked))
        if j.limits is not None and not kinematics_only and not tree.loops and len(j.q) == 1 \
                and j.type in ("revolute", "prismatic"):  # in the coordinate of joint_values (below)
            joints[-1]["limits"] = [None if v is None else float(v) for v in j.limits]
    for lj in tree.loops:
        Tj = poses[lj.body_a] @ lj.frame_a
        joints.append(_world_joint(lj.name, lj.type, lj.body_a, lj.body_b, Tj, lj.axis))
    ground: str | dict = tree.ground  # a name, or the ground body's entry with its shape
    if kinematics_only:
        return {"name": tree.name or tree.file, "ground": ground, "bodies": [ground] + bodies,
                "joints": joints}
    placed = body_shape(tree, tree.ground, poses.get(tree.ground, np.eye(4)))
    if placed:  # e.g. a palm: contacts with it are found too
        ground = {"name": ground, **placed}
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
    values = {j.name: float(j.q[0]) for j in tree.joints if j.type in ("revolute", "prismatic") and len(j.q) == 1}
    if values and not tree.loops:  # (a closed loop's assembly moves the joints off these values)
        doc["joint_values"] = values
    return doc
