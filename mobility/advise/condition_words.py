"""The geometric conditions in words: the :class:`Condition` and
:class:`Perturbation` records of :mod:`mobility.advise.conditions`, the sentence
of each kind of cause (what must stay true, what breaks it, how the rank
changes, at what order), Bennett's condition checked from the common normals
[B; Ba], and the text lines of ``mobility advise``.

For a 4R loop Bennett's condition is a₁ = a₃, a₂ = a₄, α₁ = α₃, α₂ = α₄,
offsets dᵢ = 0, a₁/sin α₁ = a₂/sin α₂.

References
----------
.. [B] G. T. Bennett, "A new mechanism", Engineering 76 (1903) 777–778.
.. [Ba] J. E. Baker, "The Bennett, Goldberg and Myard linkages — in perspective",
   Mech. Mach. Theory 14 (1979) 239–253.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from mobility.advise.perturb import AXIAL, EPSILON
from mobility.mechanism.causes import bennett_parameters, describe_point, lines_meet
from mobility.tolerances import GEOMETRY, parallel_classes
from mobility.words import NamedPoints, describe_direction, describe_line, join_names, plural

__all__ = ["Condition", "Perturbation", "worded", "condition", "bennett_condition", "conditions_lines"]

_WORDS = {"tilt": "a tilt", "shift": "a shift across its axis", "move": "a move",
          "param": "a change", "dh": "a change"}


@dataclass(frozen=True)
class Perturbation:
    """One generic perturbation that lowered the mobility: ``member`` (a joint,
    or ``params.NAME``), ``kind`` (``tilt``, ``shift``, ``move``, ``param``),
    the re-analysis' ``rank``, ``mobility`` and ``dependent``, and ``order``
    (the fitted power of ε of the new singular value, None when the fit is not
    near an integer) with its ``slope``."""

    member: str
    kind: str
    rank: int
    mobility: int
    dependent: int
    order: int | None
    slope: float | None
    #: the kinds of cause it removed (fewer dependencies of that kind after), found by a whole
    #: re-analysis only for a perturbation no cause names (None otherwise)
    broken: tuple | None = None

    def to_dict(self) -> dict:
        return {"member": self.member, "kind": self.kind, "rank": self.rank, "mobility": self.mobility,
                "dependent": self.dependent, "order": self.order,
                "slope": None if self.slope is None else round(self.slope, 3),
                **({} if self.broken is None else {"broken": list(self.broken)})}


@dataclass(frozen=True)
class Condition:
    """A geometric condition the mobility needs: ``kind`` (the cause's kind of
    :mod:`mobility.mechanism.causes`, or ``special``/``param``), ``members`` the
    joints (or ``params.NAME``) whose perturbation breaks it, ``text`` the
    sentence; ``rank`` and ``mobility`` as (before, after a perturbation of a
    member); ``order`` the order at which the motion is lost (None when the
    members differ or the fit is unclear); ``explains`` the dependent equations
    (labels) whose causes it is; ``perturbations`` each one found; ``data`` the
    numbers checked (Bennett's lengths and twists)."""

    kind: str
    members: tuple
    text: str
    rank: tuple
    mobility: tuple
    order: int | None
    explains: tuple
    perturbations: tuple = ()
    data: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        d = {"kind": self.kind, "members": list(self.members), "text": self.text,
             "rank": {"before": self.rank[0], "after": self.rank[1]},
             "mobility": {"before": self.mobility[0], "after": self.mobility[1]},
             "order": self.order, "explains": list(self.explains),
             "perturbations": [p.to_dict() for p in self.perturbations]}
        if self.data:
            d["data"] = self.data
        return d

    def __str__(self) -> str:
        return self.text


def worded(model, kind, members, ps, before, explains, L, carried, extra) -> Condition:
    """The condition of one cause (``carried``: the source groups of its first
    dependency's self-stress, for patterns of the lines of force carried;
    ``extra``: members the cause does not name whose perturbation removed it)."""
    joints = [model.joints_by_name[m] for m in members if m in model.joints_by_name]
    data: dict = {}
    what = None
    axial = all(j.type in AXIAL and j.axis is not None for j in joints)
    lines = {"parallel": "must stay parallel", "concurrent": "must keep meeting at one point",
             "coplanar": "must keep meeting at one point in one plane", "collinear": "must stay on one line",
             "meet_line": "must keep meeting one line", "in_plane": "must stay in one plane",
             "couples": "must stay parallel in pairs, in planes across one direction"}
    if not joints and kind in lines:  # contacts only
        what = f"the normals of {join_names(members)} {lines[kind]}"
    elif len(joints) < len(members):
        what = None  # joints and contacts together: the words of special geometry below
    elif kind in ("parallel", "concurrent", "coplanar", "meet_line", "in_plane", "couples") \
            and (model.planar or not axial) and len(carried) > 1:
        bars = join_names("–".join(g) if len(g) == 2 else "the line of force of " + join_names(g)
                          for g in carried)
        what = f"the lines {bars} {lines[kind]}"
    elif kind == "parallel":
        what = _parallel_words(joints)
    elif kind == "coaxial":
        what = (f"the axes of {join_names(members)} must stay on one line "
                f"({describe_line(joints[0].point, joints[0].axis, _names(joints))})")
    elif kind in ("concurrent", "coplanar"):
        x = lines_meet([j.point for j in joints], [j.axis for j in joints], L)
        at = "" if x is None else f" {describe_point(x, _names(joints), model.planar)}"
        what = (f"the axes of {join_names(members)} must keep meeting at one point{at}"
                + (" and lying in one plane" if kind == "coplanar" else ""))
    elif kind == "collinear":
        axes = [] if model.planar else [j.name for j in joints if j.type == "revolute"]  # crossed by the line
        balls = [m for m in members if m not in axes]
        if not axes:
            what = (f"the {'pivots' if model.planar else 'centres'} of {join_names(members)} "
                    "must stay on one line")
        elif balls:
            what = (f"the centres of {join_names(balls)} must stay on one line that crosses the axes "
                    f"of {join_names(axes)}" if len(balls) > 1 else
                    f"a line through the centre of {balls[0]} must keep crossing the axes of {join_names(axes)}")
        else:
            what = f"the axes of {join_names(axes)} must keep crossing one line"
    elif kind == "perpendicular":
        what = f"the axes of {join_names(members)} must keep their directions in one plane"
    elif kind == "repeated":
        what = f"{join_names(members)} must stay one and the same joint (one point, one axis)"
    elif kind == "bennett":
        got = bennett_condition(joints, L)
        if got is not None:
            data = got
            what = _bennett_words(got)
    if what is None:
        what = (f"the special geometry of {join_names(members)} must be kept (found by "
                f"perturbation{'' if kind == 'special' else f'; the cause: {kind}'})")
    if extra:
        what += (f", and {join_names(extra)} with {'it' if len(members) == 1 else 'them'} (moving "
                 f"{'it' if len(extra) == 1 else 'either' if len(extra) == 2 else 'any'} breaks it too)")
    return condition(kind, members + extra, ps, before, what, explains, L, data)


def condition(kind, members, ps, before, what, explains, L, data=None) -> Condition:
    after_m = max(p.mobility for p in ps)
    after_r = min(p.rank for p in ps)
    orders = {p.order for p in ps}
    order = orders.pop() if len(orders) == 1 else None
    text = f"{what}: {_breakers(ps, len(members), L)} {_effect(before, after_r, after_m)}{_order_words(ps)}"
    return Condition(kind, tuple(members), text, (before.rank, after_r), (before.mobility, after_m),
                     order, tuple(explains), tuple(ps), data or {})


def _amount(kinds, L: float) -> str:
    """How big ε is for the kinds of perturbation named."""
    sizes = []
    if "tilt" in kinds:
        sizes.append("rad for a tilt")
    if kinds & {"shift", "move"}:
        sizes.append(f"× the size L = {L:.3g} for a move")
    if "param" in kinds:
        sizes.append("of the value for a parameter")
    if "dh" in kinds:
        sizes.append(f"rad for a DH angle, × L = {L:.3g} for a DH length")
    return f"ε = {EPSILON:g} ({', '.join(sizes)})"


def _breakers(ps, n: int, L: float) -> str:
    """``a tilt of any of them by ε`` / ``a tilt of A or C, a shift across its axis of B by ε``."""
    kinds: dict = {}
    for p in ps:
        kinds.setdefault(p.member, set()).add(p.kind)
    groups: dict = {}
    for m, ks in kinds.items():
        groups.setdefault(" or ".join(_WORDS[k] for k in sorted(ks, key=list(_WORDS).index)), []).append(m)
    eps = _amount({p.kind for p in ps}, L)
    if len(groups) == 1:
        words, ms = next(iter(groups.items()))
        who = "of it" if n == 1 else ("of any of them" if len(ms) == n else f"of {join_names(ms)}")
        return f"{words} {who} by {eps}"
    return ", ".join(f"{w} of {join_names(ms)}" for w, ms in groups.items()) + f" by {eps}"


def _effect(before, rank, mobility) -> str:
    nums = f"(rank {before.rank} → {rank}, mobility {before.mobility} → {mobility})"
    if mobility == 0:
        return f"locks it {nums}"
    lost = before.mobility - mobility
    return f"takes {plural(lost, 'freedom')} away {nums}"


def _order_words(ps) -> str:
    orders = {p.order for p in ps}
    if orders == {1}:
        return ", at first order (the new singular value grows as ε)"
    if len(orders) == 1 and None not in orders:
        k = orders.pop()
        return f", at order {k} only (the new singular value grows as ε^{k})"
    known = sorted({p.order for p in ps if p.order is not None})
    if known:
        return ", at order " + " or ".join(map(str, known)) + " depending on the perturbation"
    return ""


def _names(joints):
    return NamedPoints({j.name: j.point for j in joints if j.point is not None})


def _parallel_words(joints) -> str | None:
    """The parallel classes of the members' axes, as what must stay."""
    classes = parallel_classes(joints)
    if not classes:
        return None
    if len(classes) == 1:
        g = classes[0]
        return f"the axes of {join_names(j.name for j in g)} must stay parallel (along {describe_direction(g[0].axis)})"
    parts = "; ".join(f"{join_names(j.name for j in g)} along {describe_direction(g[0].axis)}"
                      for g in classes)
    return f"the axes of each chain must stay parallel ({parts})"


# -- Bennett ------------------------------------------------------------------------------

def bennett_condition(joints, L: float) -> dict | None:
    """A 4R loop's Bennett parameters [B; Ba] and its condition checked: ``order``
    (the joints in loop order), ``a`` the common normals' lengths (link i: joint i
    to i+1), ``alpha`` the twists (degrees), ``d`` each axis' offset between the
    feet of its two common normals, ``ratio`` aᵢ/sin αᵢ, ``holds`` each equality
    within :data:`GEOMETRY`. None unless four revolutes, no two axes parallel."""
    if len(joints) != 4 or any(j.type != "revolute" for j in joints):
        return None
    got = bennett_parameters(joints, L)
    if got is None:
        return None
    loop, a, _ = got
    alpha, feet = [], []
    for i in range(4):
        j, k = loop[i], loop[(i + 1) % 4]
        u, w = np.asarray(j.axis, float), np.asarray(k.axis, float)
        u, w = u / np.linalg.norm(u), w / np.linalg.norm(w)
        n = np.cross(u, w)
        alpha.append(math.degrees(math.atan2(np.linalg.norm(n), float(u @ w))) % 180.0)
        # feet of the common normal: p + s u and q + t w with (p + s u - q - t w) ⟂ u, w
        r = np.asarray(k.point, float) - np.asarray(j.point, float)
        M = np.array([[u @ u, -(u @ w)], [u @ w, -(w @ w)]])
        s, t = np.linalg.solve(M, np.array([r @ u, r @ w]))
        feet.append((float(s), float(t)))  # on axis i at s, on axis i+1 at t
    d = [feet[i][0] - feet[i - 1][1] for i in range(4)]  # along axis i: from normal i-1 to normal i
    ratio = [a[i] / math.sin(math.radians(alpha[i])) for i in range(4)]
    tol = GEOMETRY

    def same(x, y, scale):
        return bool(abs(x - y) <= tol * max(abs(x), abs(y), scale))

    holds = {"a1 = a3": same(a[0], a[2], L), "a2 = a4": same(a[1], a[3], L),
             "alpha1 = alpha3": same(alpha[0], alpha[2], 1.0), "alpha2 = alpha4": same(alpha[1], alpha[3], 1.0),
             "d = 0": all(abs(x) <= tol * L for x in d),
             "a1/sin alpha1 = a2/sin alpha2": same(ratio[0], ratio[1], L)}
    return {"order": [j.name for j in loop], "a": a, "alpha": alpha, "d": d, "ratio": ratio, "holds": holds}


def _bennett_words(b: dict) -> str:
    a, al, r = b["a"], b["alpha"], b["ratio"]
    names = join_names(b["order"])
    ok = all(b["holds"].values())
    checked = "checked" if ok else "not all within tolerance: " + ", ".join(k for k, v in b["holds"].items() if not v)
    return (f"{names} must stay a Bennett linkage: opposite links equal (a₁ = a₃ = {a[0]:.4g}, "
            f"a₂ = a₄ = {a[1]:.4g}), opposite twists equal (α₁ = α₃ = {al[0]:.4g}°, α₂ = α₄ = {al[1]:.4g}°), "
            f"no offsets along the axes (d = 0), and a₁/sin α₁ = a₂/sin α₂ (= {r[0]:.4g}; {checked})")


# -- text ---------------------------------------------------------------------------------

def conditions_lines(conditions) -> list[str]:
    """The conditions as text lines: each sentence, then the dependent equations
    it explains."""
    lines = ["Geometric conditions (the mobility needs them):"] if conditions else []
    for c in conditions:
        lines.append(f"  - {c.text}")
        if c.explains:
            shown = list(c.explains[:4]) + ([f"{len(c.explains) - 4} more"] if len(c.explains) > 4 else [])
            lines.append(f"    explains the dependent {'equation' if len(c.explains) == 1 else 'equations'} "
                         f"{join_names(shown)}")
    return lines
