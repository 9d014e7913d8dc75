"""Which geometry a mechanism's motion depends on: the conditions found by
generic perturbation.

A mechanism that moves more than its count allows moves because of special
geometry: parallel hinges, coaxial or concurrent axes, collinear pivots,
Bennett's proportions. Which geometry is found by breaking it (the method in
full: ``docs/advise.md``, Geometric conditions):

1. each unlocked joint's axis is tilted by a small angle ε about a random
   direction across it, and its point moved by ε·L across its axis (L the
   model's length); each contact's normal tilted and its point moved across the
   normal; for a file with ``params``, each number-valued parameter changed by ε
   of its value (:func:`mobility.sweeps.with_params`). World-coordinate models
   are assembled by construction (the Jacobian reads only the joints' lines and
   points at the configuration), so a perturbed model is again valid; models
   from DH chains are perturbed through their world-coordinate joints;
2. each perturbed model (of the items of blocks whose rank can rise) is analysed
   again: one that raises the rank belongs to a condition, one that keeps it not;
3. they are grouped by the causes of the dependencies
   (:mod:`mobility.mechanism.causes`), each cause worded as what must stay true,
   and those no cause names form a ``special`` condition;
4. the order at which the motion is lost: the singular value that becomes
   non-zero grows as εᵏ, k fitted from σ at ε, ε/2, ε/4 (k = 1: the
   self-stress does work on the motion, uᵀ(∂J/∂ε)v ≠ 0 [S §IV.2; PC]).

For a 4R loop Bennett's condition [B; Ba] is computed from the common normals:
a₁ = a₃, a₂ = a₄, α₁ = α₃, α₂ = α₄, offsets dᵢ = 0, a₁/sin α₁ = a₂/sin α₂.

References
----------
.. [B] G. T. Bennett, "A new mechanism", Engineering 76 (1903) 777–778.
.. [Ba] J. E. Baker, "The Bennett, Goldberg and Myard linkages — in perspective",
   Mech. Mach. Theory 14 (1979) 239–253.
.. [PC] S. Pellegrino, C. R. Calladine, "Matrix analysis of statically and
   kinematically indeterminate frameworks", Int. J. Solids Struct. 22 (1986) 409–428.
.. [S] G. W. Stewart, J.-G. Sun, *Matrix Perturbation Theory*, Academic Press
   1990, §IV.2 (perturbation of singular values).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from fractions import Fraction

import numpy as np

from mobility.errors import InputError
from mobility.mechanism.analysis import MobilityResult, analyze
from mobility.mechanism.block_rank import block_jacobian
from mobility.mechanism.causes import bennett_parameters, describe_point, lines_meet
from mobility.mechanism.constraints import build_system, scaling
from mobility.model import Contact, Joint, Model
from mobility.tolerances import GEOMETRY, parallel
from mobility.words import NamedPoints, describe_direction, describe_line, join_names, plural

__all__ = ["Condition", "Perturbation", "geometric_conditions", "conditions_lines", "EPSILON",
           "bennett_condition"]

#: the size of a perturbation: a tilt of EPSILON radians, a shift of EPSILON · L, a
#: parameter changed by EPSILON of its value
EPSILON = 1e-2
#: the ε fractions at which the new singular value is measured for the order
ORDER_STEPS = (1.0, 0.5, 0.25)
_AXIAL = ("revolute", "helical", "cylindrical")
#: causes no geometry removes: counting, and two balls between two bodies (always a revolute)
_STRUCTURAL = ("count", "spherical_pair")
_WORDS = {"tilt": "a tilt", "shift": "a shift across its axis", "move": "a move",
          "param": "a change"}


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
    broken: tuple = ()  # the kinds of cause it removed (fewer dependencies of that kind after)

    def to_dict(self) -> dict:
        return {"member": self.member, "kind": self.kind, "rank": self.rank, "mobility": self.mobility,
                "dependent": self.dependent, "order": self.order,
                "slope": None if self.slope is None else round(self.slope, 3), "broken": list(self.broken)}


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


# -- perturbations ------------------------------------------------------------------------

def _q(v):
    return None if v is None else tuple(Fraction(float(x)) for x in v)


def _rotate(v, k, angle):
    """v turned by ``angle`` about the unit axis k (Rodrigues' formula)."""
    v = np.asarray(v, dtype=float)
    return v * math.cos(angle) + np.cross(k, v) * math.sin(angle) + k * (k @ v) * (1 - math.cos(angle))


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


def _moves(j: Joint, rng, planar):
    """The kinds of generic perturbation of joint ``j``, each as (kind, function of
    ε and the length L giving the moved joint). Directions are drawn once, so the
    ε steps of the order fit move the joint along one line."""
    out: list[tuple[str, Callable]] = []
    if j.locked or j.type == "fixed":
        return out  # a rigid connection carries every component wherever it is
    axis = None if j.axis is None else np.asarray(j.axis, dtype=float)
    if axis is not None and not (planar and j.type in _AXIAL):
        k = np.array([0.0, 0.0, 1.0]) if planar else _across(axis, rng, False)

        def tilt(eps, L, j=j, axis=axis, k=k):
            a = _rotate(axis, k, eps)
            return replace(j, axis=a, axis_q=_q(a))
        out.append(("tilt", tilt))
    if j.axes is not None:
        k = _across(np.asarray(j.axes[0], float), rng, False)

        def tilt_cross(eps, L, j=j, k=k):
            axes = tuple(_rotate(np.asarray(x, float), k, eps) for x in j.axes)
            return replace(j, axes=axes, axes_q=(_q(axes[0]), _q(axes[1])))
        out.append(("tilt", tilt_cross))
    if j.point is not None and j.type != "prismatic":
        if axis is not None and j.type in _AXIAL and not planar:
            out.append(("shift", _point_move(j, _across(axis, rng, False))))
        else:
            w = rng.normal(size=3) * (1, 1, 0 if planar else 1)
            out.append(("move", _point_move(j, w / np.linalg.norm(w))))
    return out


def _point_move(x, w):
    """The function of (ε, L) moving the point of joint or contact ``x`` by ε·L along w."""
    def move(eps, L):
        p = np.asarray(x.point, dtype=float) + eps * L * w
        return replace(x, point=p, point_q=_q(p))
    return move


def _with_joint(model: Model, j) -> Model:
    """The model with joint (or contact) ``j`` in place of its namesake."""
    if isinstance(j, Contact):
        return replace(model, contacts=tuple(j if x.name == j.name else x for x in model.contacts))
    return replace(model, joints=tuple(j if x.name == j.name else x for x in model.joints),
                   inexact=tuple(model.inexact) + (j.place or j.name,))


def _contact_moves(c: Contact, rng, planar):
    """A contact's perturbations (as :func:`_moves`): its frame turned about a
    direction across the normal (in a planar model, about z), its point moved
    across the normal (along it the line of the normal force stays)."""
    n = np.asarray(c.normal, dtype=float)
    k = np.array([0.0, 0.0, 1.0]) if planar else _across(n, rng, False)
    w = _across(n, rng, planar)

    def tilt(eps, L, c=c, k=k):
        F = np.column_stack([_rotate(c.frame[:, i], k, eps) for i in range(3)])
        return replace(c, frame=F, frame_q=tuple(_q(F[:, i]) for i in range(3)))
    return [("tilt", tilt), ("move", _point_move(c, w))]


def _new_sigma(model: Model, before: MobilityResult, scale) -> float:
    """The largest over blocks of σ at the block's former rank (zero before),
    relative to its largest, on the unperturbed model's ``scale`` (c0, L): axes
    through one point have no length of their own, a shift would set L."""
    system = build_system(model, scale)
    blocks, _, _ = system.blocks()
    best = 0.0
    for block, old in zip(blocks, before.blocks):
        if old.rank >= min(old.rows, old.columns):
            continue
        A = block_jacobian(system, block)
        A = A.toarray() if hasattr(A, "toarray") else np.asarray(A)
        s = np.linalg.svd(A, compute_uv=False)
        if len(s) > old.rank and s[0] > 0:
            best = max(best, float(s[old.rank] / s[0]))
    return best


def _order(sigmas) -> tuple[int | None, float | None]:
    """(order, slope) of σ(ε) over :data:`ORDER_STEPS`: the least-squares slope of
    log σ on log ε, and its integer when within 0.25 of one."""
    if any(s <= 0 for s in sigmas):
        return None, None
    x = np.log(np.array(ORDER_STEPS))
    y = np.log(np.array(sigmas))
    slope = float(np.polyfit(x, y, 1)[0])
    k = round(slope)
    return (k if k >= 1 and abs(slope - k) <= 0.25 else None), slope


def _found(member, kind, build, before: MobilityResult, scale):
    """The :class:`Perturbation` of ``build(ε)`` when it lowers the mobility, else None."""
    try:
        moved = build(EPSILON)
    except InputError:  # a parameter value the file cannot be built at is no answer
        return None
    after = analyze(moved)
    if after.mobility >= before.mobility:
        return None
    sig = [_new_sigma(moved, before, scale)]
    for f in ORDER_STEPS[1:]:
        try:
            sig.append(_new_sigma(build(EPSILON * f), before, scale))
        except InputError:  # as above
            sig.append(0.0)
    order, slope = _order(sig)
    was, now = _kinds(before), _kinds(after)
    broken = tuple(k for k in was if now.get(k, 0) < was[k])
    return Perturbation(member, kind, after.rank, after.mobility, after.dependent, order, slope, broken)


def _kinds(result: MobilityResult) -> dict:
    """How many dependencies have each geometric kind of cause."""
    out: dict = {}
    for dep in result.dependencies:
        for k in {c.kind for c in dep.causes if c.kind not in _STRUCTURAL}:
            out[k] = out.get(k, 0) + 1
    return out


def _param_moves(model: Model):
    """(name, function of ε giving the model re-built with that parameter changed
    by ε of its value) for each number-valued ``params`` entry of the model's file;
    none when the model has no readable file with params."""
    from pathlib import Path

    from mobility.documents import read_document, read_text
    from mobility.literals import NumberError, parse_number
    from mobility.sweeps import with_params

    path = Path(model.file)
    try:
        if not path.is_file() or path.suffix.lower() not in (".yaml", ".yml", ".json"):
            return []
        text = read_text(path, str(path))
        params = read_document(text, str(path)).get("params")
    except (InputError, OSError):  # no readable file: there are no params to change
        return []
    if not isinstance(params, dict):
        return []
    out = []
    for name, raw in params.items():
        try:
            v = parse_number(raw).value
        except (NumberError, TypeError, ValueError):
            continue  # an expression of other params: it follows them
        step = abs(float(v)) if v else 1.0

        def build(eps, name=name, v=float(v), step=step):
            return with_params(text, str(path), path.parent, {name: v + eps * step})
        out.append((f"params.{name}", build))
    return out


# -- the conditions -----------------------------------------------------------------------

def geometric_conditions(model: Model, result: MobilityResult | None = None, *,
                         seed: int = 0) -> tuple[Condition, ...]:
    """The geometric conditions the mobility of ``model`` depends on (see the
    module doc), best first: those explaining the most dependencies, then file
    order. ``result`` is ``analyze(model)`` when the caller has it; ``seed`` the
    seed of the random perturbation directions (the conditions found must not
    depend on it). Empty when nothing is dependent beyond what the geometry
    cannot change (no dependency, or every one forced by counting and none a
    perturbation removes).

    >>> from mobility.format import loads_model
    >>> door = loads_model('''
    ... bodies: [ground, door]
    ... joints:
    ...   - {name: top, type: R, bodies: [ground, door], point: [0, 0, 2], axis: [0, 0, 1]}
    ...   - {name: bottom, type: R, bodies: [ground, door], point: [0, 0, 0], axis: [0, 0, 1]}
    ... ''')
    >>> [(c.kind, c.members, c.mobility) for c in geometric_conditions(door)]
    [('coaxial', ('top', 'bottom'), (1, 0))]
    """
    before = analyze(model) if result is None else result
    if before.dependent == 0 or before.mobility == 0:
        return ()
    rng = np.random.default_rng(seed)
    scale = scaling(model)
    L = scale[1]
    found: list[Perturbation] = []
    # only the joints and contacts of blocks whose rank can rise (the rest are independent)
    system = build_system(model)
    live = {system.rows[i].source for b, old in zip(system.blocks()[0], before.blocks)
            if old.rank < min(old.rows, old.columns) for i in b.rows}
    items = [(j, _moves(j, rng, model.planar)) for j in model.joints if j.name in live]
    items += [(c, _contact_moves(c, rng, model.planar)) for c in model.contacts if c.name in live]
    for j, moves in items:
        for kind, move in moves:
            def build(eps, move=move):
                return _with_joint(model, move(eps, L))
            p = _found(j.name, kind, build, before, scale)
            if p is not None:
                found.append(p)
    params = []
    for name, build in _param_moves(model):
        p = _found(name, "param", build, before, scale)
        if p is not None:
            params.append(p)
    out = _grouped(model, before, found, L)
    if params:
        out.append(_condition("param", tuple(p.member for p in params), params, before,
                              f"the parameters {join_names(p.member for p in params)} must keep "
                              "their values", (), L))
    return tuple(out)


def _grouped(model: Model, before: MobilityResult, found: list, L: float) -> list:
    """The perturbations grouped by the causes of the dependencies (first
    occurrence of each cause), then those no cause names."""
    causes: dict = {}
    for dep in before.dependencies:
        for c in dep.causes:
            if c.kind in _STRUCTURAL:
                continue
            key = (c.kind, frozenset(c.members))
            entry = causes.setdefault(key, [c, [], dep])
            entry[1].append(dep.row.label())
    # each perturbation goes to the causes that name its member, else to the first cause of
    # a kind it removed (a ball of a pair moved tilts the pair's hinge line)
    assigned: dict = {key: [] for key in causes}
    for p in found:
        keys = [k for k, (c, _, _) in causes.items() if p.member in c.members]
        keys = keys or [k for k, (c, _, _) in causes.items() if c.kind in p.broken][:1]
        for k in keys:
            assigned[k].append(p)
    out = []
    named: set = set()
    for key, (cause, explains, dep) in causes.items():
        ps = assigned[key]
        if not ps:
            continue
        members = tuple(dict.fromkeys([m for m in cause.members if any(p.member == m for p in ps)]
                                      + [p.member for p in ps]))
        named.update(members)
        carried = [srcs for srcs, _, _ in dep.carried]
        c = _worded(model, cause.kind, tuple(m for m in members if m in cause.members), ps, before,
                    tuple(explains), L, carried, tuple(m for m in members if m not in cause.members))
        out.append(c)
    rest = tuple(dict.fromkeys(p.member for p in found if p.member not in named))
    if rest:
        out.append(_worded(model, "special", rest, [p for p in found if p.member in rest], before,
                           tuple(dep.row.label() for dep in before.dependencies), L, [], ()))
    out.sort(key=lambda c: -len(c.explains))
    return out


def _worded(model, kind, members, ps, before, explains, L, carried, extra) -> Condition:
    """The condition of one cause (``carried``: the source groups of its first
    dependency's self-stress, for patterns of the lines of force carried;
    ``extra``: members the cause does not name whose perturbation removed it)."""
    joints = [model.joints_by_name[m] for m in members if m in model.joints_by_name]
    data: dict = {}
    what = None
    axial = all(j.type in _AXIAL and j.axis is not None for j in joints)
    lines = {"parallel": "must stay parallel", "concurrent": "must keep meeting at one point",
             "coplanar": "must keep meeting at one point in one plane", "collinear": "must stay on one line",
             "meet_line": "must keep meeting one line"}
    if not joints and kind in lines:  # contacts only
        what = f"the normals of {join_names(members)} {lines[kind]}"
    elif len(joints) < len(members):
        what = None  # joints and contacts together: the words of special geometry below
    elif kind in ("parallel", "concurrent", "coplanar") and (model.planar or not axial) and len(carried) > 1:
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
        what = (f"the {'pivots' if model.planar else 'centres'} of {join_names(members)} "
                "must stay on one line")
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
    return _condition(kind, members + extra, ps, before, what, explains, L, data)


def _condition(kind, members, ps, before, what, explains, L, data=None) -> Condition:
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
    classes: list = []
    for j in joints:
        if j.axis is None:
            continue
        for g in classes:
            if parallel(g[0].axis, j.axis):
                g.append(j)
                break
        else:
            classes.append([j])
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
