"""Closing a hand onto its object: GraspIt!'s auto-grasp for a grasp file.

``close: {joints: [names], direction: [signs or rates], links: [names]?}`` (or a
list of such entries, one a finger; FORMAT.md, docs/geometry.md *Closing a hand*)
moves the named joints together along their closing direction, ``Δq_j = t·d_j``
for a closing parameter ``t ≥ 0``, until one of the finger's links touches the
object, then the file's contacts are detected at the configuration reached.
Couplings are followed (``Δq_follower = ratio · Δq_leader``, exact for a URDF
mimic). Each finger stops on its own (Miller & Allen, "GraspIt!", IEEE RAM 11(4)
2004, §III: every joint of a finger closes until a link of it touches).

How:

- **Kinematics.** The hand is a tree of joints at its file configuration; a
  body's pose after the joint motions Δq is the product of exponentials over
  the joints from ground to it, ``T_b = Π exp(ξ_j s_j Δq_j)`` with the joints'
  world twists ξ_j at the file configuration (Murray, Li & Sastry, *A
  Mathematical Introduction to Robotic Manipulation*, eq. 3.3; ``s_j = −1``
  where the path crosses a joint from its child to its parent).
- **Touch.** The signed gap ``g(t)`` of the finger (the smallest exact gap
  between one of its links and the object: :meth:`ContactScene.gap`) is first
  followed by conservative advancement (Mirtich 1996: a step of ``g / v`` with
  ``v`` a bound on the speed of every point of the links, so the step cannot
  pass the first touch); a step that overlaps brackets the touch, and
  ``scipy.optimize.brentq`` finds ``g(t) = tol/2`` in the bracket. A finger
  stops with a gap between 0 and the contact tolerance.
- **Joint limits.** The joints' ``limits`` (a URDF ``<limit>``, an MJCF
  ``range``, a file's ``limits: [lower, upper]``; followers' too) bound the
  closing parameter: ``t ≤ (upper − q_j)/d_j`` for a joint closing upwards,
  ``(lower − q_j)/d_j`` downwards, from its value ``q_j`` at the file's
  configuration, so no joint is taken past a limit, and one already outside
  (warned) is not moved further out. A finger that reaches a limit before it
  touches stops there, as GraspIt!'s auto-grasp stops a joint at its limit
  (Miller & Allen 2004, §III): it stays at that configuration (the one the hand
  reaches), does not touch, and is reported with the joint and the limit; its
  contacts are those detected there, none.
- **The hand's own links.** On its way a finger must not pass through the rest
  of the hand (the palm, the other fingers as they stand when it closes: in the
  file's order, earlier ones closed, later ones open; its own links), but for
  the pairs MoveIt's SRDF never checks (joined by a joint, or touching at the
  file's configuration): :mod:`.hand_links`. The finger stops at the earlier of
  its first touches of the object (computed exactly as without the hand) and of
  a hand link; one stopped by a hand link stays there, touches nothing and is
  reported (``blocked_by``). An overlap left after closing is refused.
- **Never touching.** A finger whose links do not touch before its fastest
  revolute joint has turned half a turn (a slide: the scene's diameter) is
  left at the file's values and named.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Callable, Sequence

import numpy as np

from mobility.couplings import COUPLED_TYPES, one_freedom_joint
from mobility.errors import InputError, describe
from mobility.importers.values import limits_warning, outside_limits
from mobility.model import Body, Joint

__all__ = ["CloseFinger", "CloseResult", "parse_close", "close_hand", "CLOSE_KEYS"]

CLOSE_KEYS = {"name", "joints", "direction", "links", "model", "friction", "torsion"}
#: Joint types a closing joint may have (one freedom).
CLOSING_TYPES = COUPLED_TYPES  # the joints a closing finger drives: those a coupling can tie
#: How far a finger closes at most: its fastest revolute joint half a turn.
MAX_TURN = math.pi
#: Conservative-advancement steps before giving up on a finger.
MAX_STEPS = 2000


@dataclass
class CloseFinger:
    """One finger of a ``close`` entry (parsed)."""

    name: str
    joints: tuple
    direction: tuple
    links: tuple | None
    model: str | None
    friction: float | None
    torsion: float | None
    place: str
    split: bool = False  # one mapping for the whole hand: split into fingers by the tree
    # results
    moved: dict = field(default_factory=dict)  # joint -> Δq (couplings included)
    touching: tuple = ()  # links within the tolerance after closing
    touched: bool = False
    gap: float | None = None
    t: float = 0.0
    #: (joint, "lower" or "upper", its limit value) when a joint limit stopped the finger before it
    #: touched; ``limit_gap`` the finger's gap to the object there; ``limit_outside``: that joint
    #: started beyond the limit (it is held where it started)
    limit: tuple | None = None
    limit_gap: float | None = None
    limit_outside: bool = False
    #: (the hand link it touched, its own link that touched it, its gap to the object there) when
    #: another link of the hand stopped the finger before it touched the object
    blocked_by: tuple | None = None

    def stop_words(self) -> str:
        """Why the finger stopped short, in words (a joint limit, a hand link)."""
        if self.blocked_by is not None:
            return f"blocked by {self.blocked_by[0]}"
        if self.limit is None:
            return ""
        j, side, v = self.limit
        where = "beyond" if self.limit_outside else "at"
        return f"stopped {where} its {side} limit {v:.6g}" if j == self.name else \
            f"stopped {where} the {side} limit {v:.6g} of {j}"


@dataclass
class CloseResult:
    """What closing did: the fingers, the joint motions and the scale used."""

    fingers: list
    scale: float
    tol: float
    #: the joints' values at the file's configuration (the document's ``joint_values``:
    #: a model file's or a ``robot:`` include's, ``robot.q`` and ``--q`` included)
    start: dict = field(default_factory=dict)

    @property
    def moved(self) -> dict:
        out: dict = {}
        for f in self.fingers:
            out.update(f.moved)
        return out

    @property
    def reached(self) -> dict:
        """The joint values reached: the start value plus the move where the start is
        known, else the move from the file's configuration (a world-coordinate file
        gives its joints no coordinate)."""
        return {k: self.start.get(k, 0.0) + v for k, v in self.moved.items()}

    def untouched(self) -> list:
        """The fingers that do not touch the object (at a joint limit, blocked by the
        hand or never)."""
        return [f.name for f in self.fingers if not f.touched]

    def to_dict(self) -> dict:
        return {
            "closed_q": {k: float(v) for k, v in self.reached.items()},
            "closed_from": {k: float(self.start[k]) for k in self.moved if k in self.start},
            "fingers": [{"name": f.name, "joints": list(f.joints), "touched": f.touched,
                         "links": list(f.touching), "gap": f.gap,
                         "moved": {k: float(v) for k, v in f.moved.items()},
                         "limit": None if f.limit is None else {
                             "joint": f.limit[0], "side": f.limit[1], "value": float(f.limit[2]),
                             "gap": f.limit_gap, "started_outside": f.limit_outside},
                         "blocked_by": None if f.blocked_by is None else {
                             "link": f.blocked_by[0], "by": f.blocked_by[1], "gap": f.blocked_by[2]}}
                        for f in self.fingers],
            "never_touch": self.untouched(),
            "stopped_at_limit": [f.name for f in self.fingers if f.limit is not None],
            "blocked": [f.name for f in self.fingers if f.blocked_by is not None],
            "tolerance": self.tol * self.scale,
        }

    def text(self) -> str:
        lines = ["Closed onto the object (joint values reached" + (
            "; the move from the file's values in brackets):" if self.start else
            ", moves from the file's configuration):")]
        for f in self.fingers:
            vals = ", ".join(f"{k} {self.start[k] + v:.6g} ({'+' if v >= 0 else ''}{v:.6g})" if k in self.start
                             else f"{k} {'+' if v >= 0 else ''}{v:.6g}" for k, v in f.moved.items())
            # a finger named after its first joint (the default) is named by its values' first joint
            head = vals if next(iter(f.moved), None) == f.name else f"{f.name}: {vals}"
            if f.touched:
                lines.append(f"  {head}; touches with {', '.join(f.touching)} (gap {f.gap:.3g})")
            elif f.blocked_by is not None:
                lines.append(f"  {head}; {f.stop_words()} before touching (gap {f.blocked_by[2]:.3g} to the "
                             "object; no contact)")
            elif f.limit is not None:
                lines.append(f"  {head}; {f.stop_words()} before touching (gap {f.limit_gap:.3g}; no contact)")
            else:
                lines.append(f"  {f.name}: never touches the object (left open)")
        return "\n".join(lines)


def parse_close(raw, joints: Sequence[Joint], bodies: dict, couplings, *, file: str, number,
                obj: str | None) -> list[CloseFinger]:
    """Validate the ``close`` key: a mapping or a list of mappings.

    ``number(x, place)`` parses a number (an object with ``value``).
    """
    from mobility.contact_models import canonical_model

    if obj is None:
        raise InputError(file, "close", "an 'object' to close the hand onto", "no 'object' key")
    if bodies[obj].shape is None:
        raise InputError(file, "close", f"a shape on the object {obj!r} to close onto", "no shape")
    entries = raw if isinstance(raw, list) else [raw]
    if not entries:
        raise InputError(file, "close", "a mapping {joints, direction} or a list of them", "an empty list")
    by_name = {j.name: j for j in joints}
    followers = {c.follower: c for c in couplings}
    out = []
    joint_place: dict = {}  # a joint -> the entry that closes it: one finger a joint
    name_place: dict = {}  # a finger's name -> its entry: the reports name fingers
    for i, e in enumerate(entries):
        place = f"close[{i}]" if isinstance(raw, list) else "close"
        if not isinstance(e, dict):
            raise InputError(file, place, "a mapping {joints: [names], direction: [signs or rates]}",
                             describe(e))
        for k in e:
            if k not in CLOSE_KEYS:
                raise InputError(file, f"{place}.{k}", "one of the keys " + ", ".join(sorted(CLOSE_KEYS)),
                                 describe(k))
        names = e.get("joints")
        if not isinstance(names, list) or not names:
            raise InputError(file, f"{place}.joints", "a non-empty list of joint names", describe(names))
        for k, n in enumerate(names):
            one_freedom_joint(by_name, n, file, f"{place}.joints[{k}]")
            if n in followers:
                raise InputError(file, f"{place}.joints[{k}]", "a joint that follows no coupling "
                                 f"(close its leader {followers[n].leader!r})", repr(n))
            if names.index(n) != k:
                raise InputError(file, f"{place}.joints[{k}]", "each joint once", repr(n))
            if n in joint_place:
                raise InputError(file, f"{place}.joints[{k}]", "a joint that one finger closes",
                                 f"{n!r}, closed by {joint_place[n]} as well")
            joint_place[n] = place
        d = e.get("direction", [1] * len(names))
        if not isinstance(d, list) or len(d) != len(names):
            raise InputError(file, f"{place}.direction",
                             f"a list of {len(names)} signs or rates (one a joint)", describe(d))
        rates = tuple(float(number(x, f"{place}.direction[{k}]").value) for k, x in enumerate(d))
        if all(r == 0 for r in rates):
            raise InputError(file, f"{place}.direction", "at least one non-zero rate", describe(d))
        links = e.get("links")
        if links is not None:
            if not isinstance(links, list) or not links:
                raise InputError(file, f"{place}.links", "a non-empty list of link names", describe(links))
            for k, n in enumerate(links):
                if not isinstance(n, str) or n not in bodies or bodies[n].shape is None or n == obj:
                    raise InputError(file, f"{place}.links[{k}]", "the name of a hand body with a shape",
                                     describe(n))
            links = tuple(links)
        model = e.get("model")
        if model is not None:
            m = canonical_model(model)
            if m is None:
                raise InputError(file, f"{place}.model", "a contact model (frictionless, hard_finger, "
                                 "soft_finger)", describe(model))
            model = m
        coef = {}
        for key in ("friction", "torsion"):
            if key in e:
                v = float(number(e[key], f"{place}.{key}").value)
                if v < 0:
                    raise InputError(file, f"{place}.{key}", "a coefficient >= 0", describe(e[key]))
                coef[key] = v
        name = e.get("name", names[0])
        if not isinstance(name, str) or not name:
            raise InputError(file, f"{place}.name", "a non-empty name", describe(name))
        if name in name_place:
            raise InputError(file, f"{place}.name" if "name" in e else place,
                             "a finger name no other finger has (the reports name fingers)",
                             f"{name!r}, the name of {name_place[name]}" + ("" if "name" in e else
                                                                           " (this one's default: its first joint)"))
        name_place[name] = place
        out.append(CloseFinger(name, tuple(names), rates, links, model, coef.get("friction"),
                               coef.get("torsion"), place, split=not isinstance(raw, list) and "name" not in e))
    return out


# --------------------------------------------------------------------------- kinematics

class _Hand:
    """The hand's joint tree at the file configuration, posed by joint motions."""

    def __init__(self, bodies: dict, joints: Sequence[Joint], couplings, ground: str, obj: str,
                 file: str):
        import networkx as nx

        from mobility.joints import JOINT_TYPES, joint_freedoms, unit_float
        from mobility.mechanism.constraints import joint_geometry

        self.bodies = bodies
        self.joints = {j.name: j for j in joints}
        self.couplings = list(couplings)
        g = nx.Graph()
        g.add_nodes_from(b for b in bodies if b != obj)
        for j in joints:
            if obj in (j.parent, j.child):
                continue
            if g.has_edge(j.parent, j.child) or (j.parent in g and j.child in g
                                                  and nx.has_path(g, j.parent, j.child)):
                raise InputError(file, "close", "a tree-structured hand (no closed chain) to close",
                                 f"a loop through joint {j.name!r}")
            g.add_edge(j.parent, j.child, joint=j)
        self.paths: dict[str, tuple] = {}
        reach = nx.single_source_shortest_path(g, ground) if ground in g else {ground: [ground]}
        for b, nodes in reach.items():
            path = []
            for u, v in zip(nodes, nodes[1:]):
                j = g.edges[u, v]["joint"]
                path.append((j.name, 1.0 if (j.parent, j.child) == (u, v) else -1.0))
            self.paths[b] = tuple(path)
        self.twist: dict[str, np.ndarray] = {}
        for j in joints:
            if j.type in CLOSING_TYPES:
                P, a, axes, h = joint_geometry(j, np.zeros(3), 1.0)
                (_, xi), = joint_freedoms(JOINT_TYPES[j.type], P, a, axes, h, False, unit_float)
                self.twist[j.name] = np.array(xi, dtype=float)

    def motion(self, rates: dict) -> dict:
        """Joint rates with couplings followed (followers of followers too)."""
        out = dict(rates)
        for _ in range(len(self.couplings) + 1):
            changed = False
            for c in self.couplings:
                if c.leader in out:
                    v = c.ratio * out[c.leader]
                    if out.get(c.follower) != v:
                        out[c.follower] = v
                        changed = True
            if not changed:
                break
        return out

    def moved_bodies(self, joints) -> list:
        js = set(joints)
        return [b for b, path in self.paths.items() if any(j in js for j, _ in path)]

    def transform(self, body: str, dq: dict) -> np.ndarray:
        """T_b = Π exp(ξ_j s_j Δq_j) over the path from ground (MLS eq. 3.3)."""
        from mobility.mechanism.position import exp_twists

        T = np.eye(4)
        for j, s in self.paths.get(body, ()):
            d = dq.get(j, 0.0)
            if d == 0.0:
                continue
            R, t = exp_twists((self.twist[j] * (s * d))[None, :])
            E = np.eye(4)
            E[:3, :3], E[:3, 3] = R[0], t[0]
            T = T @ E
        return T

    def speed(self, body: str, rates: dict, corners: np.ndarray, dq: dict) -> float:
        """A bound on the speed of the body's points (its bounding-box corners)
        per unit closing parameter: Σ |rate_j| (|ω_j| · distance to axis j + |v_j|)."""
        return float(self.speeds(body, rates, corners[None], dq)[0])

    def speeds(self, body: str, rates: dict, corners: np.ndarray, dq: dict) -> np.ndarray:
        """:meth:`speed` for k sets of corners (k, m, 3) of pieces of one body: (k,)."""
        v = np.zeros(len(corners))
        for j, s in self.paths.get(body, ()):
            r = rates.get(j, 0.0)
            if r == 0.0:
                continue
            jt = self.joints[j]
            Tj = self.transform(jt.parent if s > 0 else jt.child, dq)
            xi = self.twist[j]
            w = Tj[:3, :3] @ xi[3:]
            if np.linalg.norm(w) == 0.0:
                v += abs(r) * float(np.linalg.norm(xi[:3]))
                continue
            P = Tj[:3, :3] @ np.asarray(jt.point, float) + Tj[:3, 3]
            rel = corners - P
            dist = np.linalg.norm(rel - (rel @ w)[..., None] * w, axis=-1).max(axis=-1)
            v += abs(r) * (dist + abs(float(jt.pitch)))
        return v


def _split(f: CloseFinger, hand: _Hand) -> list[CloseFinger]:
    """The joints of one ``close`` mapping as fingers: two joints belong to one
    finger when one lies on the other's path from ground (or a coupling ties
    them); each finger is named after its first joint."""
    groups: list[list[int]] = []
    moved = [set(hand.moved_bodies(hand.motion({j: 1.0}))) for j in f.joints]
    for i in range(len(f.joints)):
        hit = [g for g in groups if any(moved[i] & moved[k] for k in g)]
        merged = [i] + [k for g in hit for k in g]
        groups = [g for g in groups if g not in hit] + [sorted(merged)]
    groups.sort(key=lambda g: g[0])
    if len(groups) == 1:
        return [f]
    out = []
    for g in groups:
        js = tuple(f.joints[k] for k in g)
        links = None if f.links is None else tuple(
            b for b in f.links if any(b in moved[k] for k in g))
        if links == ():
            continue
        out.append(CloseFinger(js[0], js, tuple(f.direction[k] for k in g), links, f.model, f.friction,
                               f.torsion, f.place))
    return out


def _moved_body(b: Body, T: np.ndarray) -> Body:
    from mobility.geometry.poses import Pose

    o = T[:3, :3] @ np.asarray(b.origin, float) + T[:3, 3]
    pose = b.pose if b.pose is not None else Pose.identity() if b.shape is not None else None
    if pose is not None:
        pose = Pose.from_matrix(T @ pose.as_matrix())
    return replace(b, origin=o, origin_q=tuple(Fraction(repr(float(x))) for x in o), pose=pose)


def _moved_joint(j: Joint, T: np.ndarray) -> Joint:
    R, p = T[:3, :3], T[:3, 3]
    q = lambda v: tuple(Fraction(repr(float(x))) for x in v)  # noqa: E731
    point = None if j.point is None else R @ np.asarray(j.point, float) + p
    axis = None if j.axis is None else R @ np.asarray(j.axis, float)
    axes = None if j.axes is None else tuple(R @ np.asarray(a, float) for a in j.axes)
    return replace(j, point=point, axis=axis, axes=axes,
                   point_q=None if point is None else q(point), axis_q=None if axis is None else q(axis),
                   axes_q=None if axes is None else tuple(q(a) for a in axes))


# --------------------------------------------------------------------------- closing

def close_hand(fingers: list[CloseFinger], bodies: list, joints: list, couplings, *, ground: str,
               obj: str, file: str, tol: float, log: Callable[[str], None] | None = None,
               start: dict | None = None, limits: dict | None = None) -> tuple[list, list, CloseResult]:
    """Close every finger onto the object; the moved bodies and joints and the result.

    ``tol`` is the contact tolerance relative to the scene scale (the scale of
    the file's configuration, kept for the detection after closing); ``start``
    the joints' values at that configuration, when known (``closed_q`` is then
    absolute; a joint without one is at 0); ``limits`` joint -> (lower, upper)
    in that coordinate, a side None when open: no joint is taken past one.
    """
    from scipy.optimize import brentq

    from mobility.geometry.detect import ContactScene
    from mobility.geometry.hand_links import HandCheck, finger_pairs, overlap_left, unchecked_pairs
    from mobility.geometry.poses import Pose

    by_name = {b.name: b for b in bodies}
    hand = _Hand(by_name, joints, couplings, ground, obj, file)
    shaped = {b.name: (b.shape, b.pose if b.pose is not None else Pose.identity())
              for b in bodies if b.shape is not None}
    scene = ContactScene(shaped, tol=tol)
    tol_abs = scene.tol_abs
    dq: dict = {}
    fingers = [g for f in fingers for g in (_split(f, hand) if f.split else [f])]
    start, limits = dict(start or {}), dict(limits or {})
    _outside_warning(file, fingers, hand, start, limits)
    hand_links = [b for b in hand.paths if b in shaped and b != obj]
    unchecked = unchecked_pairs(scene, hand_links, joints)

    for f in fingers:
        rates = hand.motion(dict(zip(f.joints, f.direction)))
        moving = hand.moved_bodies(rates)
        links = f.links if f.links is not None else tuple(b for b in moving if b in shaped and b != obj)
        for k, link in enumerate(links):
            if link not in moving:
                raise InputError(file, f"{f.place}.links[{k}]" if f.links else f.place,
                                 f"a link that the joints {', '.join(f.joints)} move", repr(link))
        if not links:
            raise InputError(file, f"{f.place}.joints", "joints that move a link with a shape",
                             f"no shaped link beyond {', '.join(f.joints)}")
        f.links = links
        posed = [b for b in moving if b in shaped]
        base = dict(dq)

        def at(t: float) -> dict:
            out = dict(base)
            for j, r in rates.items():
                out[j] = base.get(j, 0.0) + t * r
            return out

        def pose(t: float) -> None:
            q = at(t)
            for b in posed:
                T = hand.transform(b, q)
                P0 = shaped[b][1]
                scene.move(b, Pose.from_matrix(T @ P0.as_matrix()))

        def gap(t: float) -> float:
            pose(t)
            return min(scene.gap(link, obj) for link in links)

        def speed(t: float) -> float:
            q = at(t)
            v = 0.0
            for link in links:
                lo, hi = scene.aabb(link)
                C = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
                v = max(v, hand.speed(link, rates, C, q))
            return v

        t_max = min((MAX_TURN if np.linalg.norm(hand.twist[j][3:]) > 0 else 2 * scene.scale) / abs(r)
                    for j, r in rates.items() if r != 0.0)
        q_from = {j: start.get(j, 0.0) + base.get(j, 0.0) for j in rates}
        t_lim, stop = _limit_bound(rates, q_from, limits)
        t_end = min(t_max, t_lim)
        # the object: the first touch of the finger's links (its `links`)
        t, g = 0.0, gap(0.0)
        if g < -tol_abs:
            raise InputError(file, f.place, f"finger {f.name!r} apart from the object {obj!r} at the "
                             "file's configuration (closing starts open)", f"an overlap of {-g:.3g}")
        touched = g <= tol_abs
        steps = 0
        while not touched and t < t_end and steps < MAX_STEPS:
            steps += 1
            v = speed(t)
            if v <= 0:
                break
            t_new = min(t_end, t + max(g / v, 1e-12 * t_max))
            g_new = gap(t_new)
            if g_new < 0:  # the step overlapped: the touch is bracketed
                t = brentq(lambda s: gap(s) - tol_abs / 2, t, t_new, xtol=tol_abs / (8 * v), rtol=1e-15)
                g = gap(t)
                touched = -tol_abs <= g <= tol_abs
                break
            t, g = t_new, g_new
            touched = g <= tol_abs
        limited = not touched and stop is not None and t >= t_end and t_lim <= t_max
        # the rest of the hand: the first touch of a checked pair on the way there, [0, t]
        # (the first touch of the minimum of both gaps is the earlier of the two first touches)
        check = HandCheck(scene, finger_pairs(hand, rates, posed, hand_links, unchecked))
        hit = check.first_touch(pose, lambda s: check.speeds(hand, rates, at(s)), t, t_max, tol_abs, MAX_STEPS)
        blocked = None
        if hit is not None and (hit[0] < t or not (touched or limited)):
            t_hit, i = hit
            g_hit = gap(t_hit)
            if -tol_abs <= g_hit <= tol_abs:  # it touches the object there as well: a touch
                touched, limited, t, g = True, False, t_hit, g_hit
            else:
                own, other = check.links[i]
                touched, limited, blocked, t = False, False, (other, own, float(g_hit)), t_hit
        if touched:
            f.touched, f.t, f.gap = True, t, float(g)
        elif blocked is not None:  # a hand link first: it stays there
            f.t, f.blocked_by = t, blocked
        elif limited:  # a joint limit first: it stays there
            f.t, f.limit, f.limit_gap = t_lim, stop, float(g)
            f.limit_outside = outside_limits(q_from[stop[0]], *limits[stop[0]])
        if touched or blocked is not None or limited:  # the finger stays where it stopped
            f.moved = {j: f.t * r for j, r in rates.items()}
            dq = at(f.t)
            pose(f.t)
            if touched:
                f.touching = tuple(link for link in links if scene.gap(link, obj) <= tol_abs)
        else:  # it never touches: left at the file's values
            pose(0.0)
            f.moved = {j: 0.0 for j in rates}
        if log is not None:
            log(f"{f.name}: {'touched' if f.touched else f.stop_words() or 'never touches'} after {steps} "
                f"steps, {check.steps} steps and {check.queries} exact gaps for the hand's links")

    overlap_left(scene, hand_links, unchecked, file)

    moved_bodies = [_moved_body(b, hand.transform(b.name, dq)) if hand.paths.get(b.name) and any(
        dq.get(j, 0.0) for j, _ in hand.paths[b.name]) else b for b in bodies]
    moved_joints = []
    for j in joints:
        prox = j.parent if j.parent in hand.paths and (
            j.child not in hand.paths or len(hand.paths[j.parent]) < len(hand.paths[j.child])) else j.child
        T = hand.transform(prox, dq)
        moved_joints.append(j if np.array_equal(T, np.eye(4)) else _moved_joint(j, T))
    return moved_bodies, moved_joints, CloseResult(fingers, scene.scale, tol, start)


def _limit_bound(rates: dict, q: dict, limits: dict) -> tuple[float, tuple | None]:
    """The largest closing parameter no joint's limit forbids, and the joint that
    sets it: joint j at ``q_j + t·d_j`` stays within [lower, upper] while
    ``t ≤ (upper − q_j)/d_j`` (d_j > 0) or ``t ≤ (lower − q_j)/d_j`` (d_j < 0); a joint
    already beyond the limit it moves towards allows no motion, t = 0.
    (inf, None) when no limit lies ahead."""
    best, stop = math.inf, None
    for j, r in rates.items():
        lo, hi = limits.get(j, (None, None))
        side, bound = ("upper", hi) if r > 0 else ("lower", lo) if r < 0 else ("", None)
        if bound is None:
            continue
        t = max(0.0, (bound - q[j]) / r)
        if t < best:
            best, stop = t, (j, side, float(bound))
    return best, stop


def _outside_warning(file: str, fingers: list, hand: _Hand, start: dict, limits: dict) -> None:
    """One warning line naming the closing joints (followers included) whose value
    at the file's configuration lies outside their limits, as ``--q`` beyond a
    URDF ``<limit>`` is warned: closing moves none of them further out."""
    values = {j: start.get(j, 0.0) for f in fingers for j in hand.motion(dict(zip(f.joints, f.direction)))}
    limits_warning(file, values, limits, lead="closing from joint value",
                   tail="(closing moves no joint further out)")
