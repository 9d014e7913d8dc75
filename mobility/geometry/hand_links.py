"""Closing a hand, its own links: a closing finger must not pass through the rest
of the hand (docs/geometry.md, *Closing a hand*; :func:`mobility.geometry.close.close_hand`).

- **Pairs never checked** (:func:`unchecked_pairs`), as MoveIt's SRDF disables
  collisions (``disable_collisions`` reasons ``Adjacent`` and ``Default``): the
  parent and child of one joint, and a pair touching or overlapping at the
  file's configuration within the contact tolerance.
- **A finger's pairs** (:func:`finger_pairs`): its links against the other hand
  links whose pose relative to them its joints change.
- **The first touch** (:class:`HandCheck`): conservative advancement (Mirtich,
  "Impulse-based dynamic simulation of rigid body systems", PhD thesis, UC
  Berkeley 1996: steps of gap / closing-speed bound) over the smallest
  gap of the pairs, found exactly by branch and bound on lower bounds (the
  separating-axis bound of oriented boxes, :func:`box_separation`; a pair's last
  exact gap less what its speed bound lets it close since), and ``brentq`` in a
  step that overlaps, as for the object.
- **The safety net** (:func:`overlap_left`): an overlap left after closing is
  refused.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Sequence

import numpy as np

from mobility.errors import InputError
from mobility.model import Joint

__all__ = ["unchecked_pairs", "finger_pairs", "HandCheck", "box_separation", "overlap_left"]

#: The corners of the cube [-1, 1]³.
_CUBE = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])


def unchecked_pairs(scene, hand_links: list, joints: Sequence[Joint]) -> set:
    """The pairs of hand links never checked against each other, as MoveIt's SRDF
    disables collisions ("Adjacent": the parent and child of one joint; "Default":
    a pair touching or overlapping, within the contact tolerance, at the file's
    configuration)."""
    out = {frozenset((j.parent, j.child)) for j in joints}
    for a, b in _link_pairs(scene, hand_links):
        key = frozenset((a, b))
        if key not in out and scene.gap(a, b) <= scene.tol_abs:
            out.add(key)
    return out


def _link_pairs(scene, hand_links: list):
    """The scene's candidate pairs (its broad phase) of two hand links."""
    inside = set(hand_links)
    return ((a, b) for a, b in scene.candidate_pairs() if a in inside and b in inside)


def finger_pairs(hand: Any, rates: dict, posed: list, hand_links: list, unchecked: set) -> list:
    """The checked pairs (its link, another hand link) a closing finger can press
    together: those whose relative pose its joints change (``hand``: the closing's
    kinematics, each body's ``paths`` of joints from ground; ``posed``: the shaped
    links its joints move). Two links whose paths from ground hold the same
    closing joints move as one (the joints lie on their common path, T_a⁻¹·T_b
    stays), so only pairs whose sets differ are followed."""
    closing = {j for j, r in rates.items() if r != 0.0}
    movers = {b: frozenset(j for j, _ in hand.paths[b] if j in closing) for b in hand_links}
    out, seen = [], set()
    for a in posed:
        if a not in movers:
            continue
        for b in hand_links:
            key = frozenset((a, b))
            if a == b or key in seen or key in unchecked or movers[a] == movers[b]:
                continue
            seen.add(key)
            out.append((a, b))
    return out


class HandCheck:
    """A closing finger against the rest of its hand: the signed gap of the checked
    pairs of links, element by element (a compound link's shapes each), the
    smallest found exactly by branch and bound: the pairs in order of a lower bound
    of their gap, an exact gap (:meth:`ContactScene.gap_elements`) computed only
    while the bound can still beat the best found, so far-away links cost no fcl
    query. The bound is the larger of the elements' oriented boxes' separation
    (:meth:`ContactScene.boxes`, :func:`box_separation`) and the pair's last exact
    gap less the most its closing-speed bound (the largest of the steps so far,
    the bound conservative advancement steps by) lets it close since."""

    def __init__(self, scene, pairs: list):
        self.scene = scene
        self.keys = [(ka, kb) for a, b in pairs for ka in scene.parts[a] for kb in scene.parts[b]]
        self.links = [(a, b) for a, b in pairs for _ in scene.parts[a] for _ in scene.parts[b]]
        self.elements = list(dict.fromkeys(k for pair in self.keys for k in pair))
        where = {k: i for i, k in enumerate(self.elements)}
        self.ea = np.array([where[ka] for ka, _ in self.keys], dtype=int)
        self.eb = np.array([where[kb] for _, kb in self.keys], dtype=int)
        self.moving = list(dict.fromkeys(a for a, _ in pairs))
        self.element_of = {b: [where[k] for k in scene.parts[b]] for b in self.moving}
        self.moving_elements = [i for b in self.moving for i in self.element_of[b]]
        # the elements' boxes: the other links' stay while the finger closes
        self.C, self.R, self.E = scene.boxes(self.elements)
        self.boxed_at: float | None = None
        self.box_bound = np.zeros(len(self.keys))
        self.active = np.ones(len(self.keys), dtype=bool)
        self.known_g = np.full(len(self.keys), -np.inf)  # the last exact gaps, at known_t
        self.known_t = np.zeros(len(self.keys))
        self.w = np.zeros(len(self.keys))  # the closing-speed bounds: the largest of the steps so far
        self.t = 0.0
        self.steps = 0
        self.queries = 0  # exact gaps computed

    def _boxes(self) -> None:
        """The moving elements' boxes and every pair's box bound at the current ``t``."""
        if self.boxed_at == self.t:
            return
        m = self.moving_elements
        self.C[m], self.R[m], self.E[m] = self.scene.boxes([self.elements[i] for i in m])
        C, R, E, a, b = self.C, self.R, self.E, self.ea, self.eb
        self.box_bound = box_separation(C[a], R[a], E[a], C[b], R[b], E[b])
        self.boxed_at = self.t

    def bounds(self) -> np.ndarray:
        self._boxes()
        return np.maximum(self.box_bound, self.known_g - self.w * np.abs(self.t - self.known_t))

    def exact(self, i: int) -> float:
        if self.known_t[i] == self.t and self.known_g[i] > -np.inf:
            return float(self.known_g[i])
        self.queries += 1
        g = self.scene.gap_elements(*self.keys[i])
        self.known_g[i], self.known_t[i] = g, self.t
        return g

    def nearest(self, w: np.ndarray | None = None) -> tuple[float, int]:
        """The smallest gap of the active pairs (``w``: of gap / w, pairs with
        w = 0 left out) and its pair; (inf, -1) when there is none."""
        lb = self.bounds()
        idx = np.flatnonzero(self.active)
        if w is None:
            key = lb[idx]
        else:
            idx = idx[w[idx] > 0]
            key = lb[idx] / w[idx]
        best, who = math.inf, -1
        for o in np.argsort(key, kind="stable"):
            if key[o] >= best:
                break
            i = int(idx[o])
            g = self.exact(i)
            val = g if w is None else g / w[i]
            if val < best:
                best, who = val, i
        return best, who

    def speeds(self, hand: Any, rates: dict, dq: dict) -> np.ndarray:
        """Each pair's bound on how fast its gap closes per unit closing parameter
        at the current ``t`` (``dq`` its joint motions): the sum of its two
        elements' point-speed bounds (``hand.speeds``, the closing's kinematics,
        over the corners of the element's box; 0 for an element of a link that does
        not move)."""
        self._boxes()
        v = np.zeros(len(self.elements))
        for link in self.moving:
            idx = self.element_of[link]
            C, R, E = self.C[idx], self.R[idx], self.E[idx]
            corners = C[:, None, :] + np.einsum("kij,kmj->kmi", R, _CUBE[None, :, :] * E[:, None, :])
            v[idx] = hand.speeds(link, rates, corners, dq)
        return v[self.ea] + v[self.eb]

    def first_touch(self, pose: Callable[[float], None], speeds: Callable[[float], np.ndarray], t_stop: float,
                    t_max: float, tol_abs: float, max_steps: int) -> tuple[float, int] | None:
        """The first closing parameter in [0, t_stop] at which a checked pair comes
        within the tolerance, and the pair; None when none does. Conservative
        advancement (Mirtich 1996: steps of min gap/w, w the pair's closing-speed
        bound) and brentq on ``min gap = tol/2`` in a step that overlaps, as the
        object's touch. A pair already within the tolerance when the finger starts
        (an earlier finger stopped against this one) stops it at once when the
        finger's motion presses the two together (their gap decreases over the
        parameter in which it could close by the tolerance), and is not followed
        further when it parts them; a finger out of steps stops where it got, at its
        nearest pair (after ``max_steps``)."""
        from scipy.optimize import brentq

        if not self.keys:
            return None

        def go(t: float) -> None:
            pose(t)
            self.t = t

        go(0.0)
        lb = self.bounds()
        near = {int(i): g for i in np.flatnonzero(lb <= tol_abs) if (g := self.exact(int(i))) <= tol_abs}
        if near:
            w = speeds(0.0)
            wmax = max(float(w[i]) for i in near)
            if wmax > 0:
                go(tol_abs / wmax)
                pressed = [i for i, g0 in near.items() if self.exact(i) < g0 - 1e-12 * self.scene.scale]
                go(0.0)
                if pressed:
                    return 0.0, pressed[0]
            self.active[list(near)] = False
        t = 0.0
        while t < t_stop and self.steps < max_steps:
            self.steps += 1
            w = speeds(t)
            self.w = np.maximum(self.w, w)
            s, _ = self.nearest(w)
            if not math.isfinite(s):
                return None  # no active pair moves
            t_new = min(t_stop, t + max(s, 1e-12 * t_max))
            go(t_new)
            h, i = self.nearest()
            if h < 0:  # the step overlapped: the touch is bracketed
                vmax = float(w[self.active].max())

                def excess(x: float) -> float:
                    go(x)
                    return self.nearest()[0] - tol_abs / 2

                t_hit = brentq(excess, t, t_new, xtol=tol_abs / (8 * vmax), rtol=1e-15)
                go(t_hit)
                return t_hit, self.nearest()[1]
            if h <= tol_abs:
                return t_new, i
            t = t_new
        if t < t_stop:
            go(t)
            return t, self.nearest()[1]
        return None


def box_separation(Ca, Ra, Ea, Cb, Rb, Eb) -> np.ndarray:
    """A lower bound of the signed gap of elements in oriented boxes (centres C,
    axes R as columns, half extents E; pairs along the first index): the largest
    separation of the boxes' projections on their six face axes (Gottschalk, Lin
    & Manocha, "OBBTree", SIGGRAPH 1996, the separating-axis test), which bounds
    the distance from below when apart and minus the penetration depth when
    overlapping."""
    U = np.concatenate([np.swapaxes(Ra, 1, 2), np.swapaxes(Rb, 1, 2)], axis=1)  # (P, 6, 3): rows the axes
    d = np.abs(np.einsum("pkj,pj->pk", U, Cb - Ca))
    ra = np.einsum("pki,pi->pk", np.abs(U @ Ra), Ea)
    rb = np.einsum("pki,pi->pk", np.abs(U @ Rb), Eb)
    return (d - ra - rb).max(axis=1)


def overlap_left(scene, hand_links: list, unchecked: set, file: str) -> None:
    """The closed hand's checked pairs of links (every finger's, not only a moving
    one's): an overlap beyond the tolerance left after closing is refused, naming
    the two links (a safety net: each finger stops at its first touch)."""
    for a, b in _link_pairs(scene, hand_links):
        if frozenset((a, b)) not in unchecked:
            g = scene.gap(a, b)
            if g < -scene.tol_abs:
                raise InputError(file, "close", "a closed hand whose links do not overlap (each finger stops "
                                 "at its first touch of another hand link)",
                                 f"{a} overlapping {b} by {-g:.3g} after closing")
