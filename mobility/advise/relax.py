"""Relaxing an over-constrained mechanism to exact constraint: joint (and
contact) substitutions built from the states of self-stress, each proposal
verified by re-analysis of the modified file.

A substitution adds freedoms ``t`` (twists) to a joint: a revolute that becomes
cylindrical gains the slide along its axis, a universal the rotation about a
second axis, a spherical the two rotations about axes normal to its own. What
it removes is, for every state of self-stress λ, the reciprocal product
``t · w_j(λ)`` of each added twist with the wrench ``w_j`` the joint carries in
that stress: a stress the joint carries through a removed component is no
longer a stress of the modified mechanism [PT, BL]. With ``S`` the matrix of
these products (one row a self-stress of the file, one column an added twist of
the proposal), a set of substitutions removing as many components as there are
dependent equations keeps every independent equation and frees every dependent
one exactly when ``S`` is square and nonsingular: then no stress survives
(the remaining equations are independent) and the rank, hence the mobility and
its motions, is kept, while the count rises to the mobility [KG]. A universal
joint's second axis (a slider's direction) is the direction the stresses load
the joint most (the leading right singular vector of its block of ``S``).

Nothing predicted is offered: each candidate is rebuilt as the file's
world-coordinate document with the changed joints rewritten, loaded, and
analysed (:func:`verify`) at the configuration, along its motion and with its
geometry perturbed generically: an exactly constrained design needs no special
geometry [BL, HA].

References
----------
.. [BL] D. L. Blanding, *Exact Constraint: Machine Design Using Kinematic
   Principles*, ASME Press 1999 (constraint lines, redundancy, the ball in a
   cylinder).
.. [HA] L. C. Hale, *Principles and Techniques for Designing Precision
   Machines*, PhD thesis, MIT 1999 (UCRL-LR-133066) (exact constraint).
.. [KG] X. Kong, C. M. Gosselin, *Type Synthesis of Parallel Mechanisms*,
   Springer 2007 (constraint wrench systems; over-constraint-free designs).
.. [MLS] R. M. Murray, Z. Li, S. S. Sastry, *A Mathematical Introduction to
   Robotic Manipulation*, CRC Press 1994, §5.4 (internal forces of a grasp: the
   null space of the grasp map).
.. [PT] S. Pellegrino, C. R. Calladine, "Matrix analysis of statically and
   kinematically indeterminate frameworks", Int. J. Solids Struct. 22 (1986):
   states of self-stress as the left null space.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import mobility.advise.perturb as perturb
from mobility.advise.motion_space import idle_kept, motions_kept
from mobility.advise.perturb import unit as _unit
from mobility.errors import InputError
from mobility.linalg import blas_threads
from mobility.mechanism.constraints import build_system
from mobility.screws import perpendiculars
from mobility.words import describe_direction, join_names

__all__ = ["Change", "Proposal", "Relaxation", "relax", "verify", "perturbed", "modified_document"]

#: σ_min of the normalised stress matrix below which a candidate is taken as singular
SINGULAR = 1e-6
MAX_NODES = 2000        # search steps before the candidate search stops
MAX_CANDIDATES = 16     # candidates kept from the search
CHECKED = 4             # candidates analysed at the configuration
OFFERED = 3             # proposals verified in full and offered
PERTURB = 1e-3          # generic perturbation: this fraction of the characteristic length / rad
TRIALS = 2              # perturbed copies analysed


@dataclass(frozen=True)
class Change:
    """One substitution: ``item`` (a joint or contact name) from ``old`` to ``new``;
    ``axis`` the direction that defines it (a cylindrical joint's axis, a universal
    joint's second axis, a slider's direction), or None. ``inserted`` when the new
    joint needs a body of its own (a ball in a cylinder: a spherical joint on a
    prismatic one; a pin in a slot: a revolute on a prismatic one)."""

    item: str
    kind: str  # "joint" or "contact"
    old: str
    new: str
    axis: tuple | None = None
    inserted: bool = False
    twists: np.ndarray = field(default=None, repr=False, compare=False)  # (k, 6) added freedoms

    @property
    def removes(self) -> int:
        return 0 if self.twists is None else len(self.twists)

    def to_dict(self) -> dict:
        d: dict = {"joint": self.item, "from": self.old, "to": self.new}
        if self.axis is not None:
            d["axis"] = [float(x) for x in self.axis]
        return d

    def text(self, planar: bool = False) -> str:
        """The short diff: ``C: revolute → cylindrical along z``."""
        where = "" if self.axis is None else describe_direction(self.axis, planar=planar)
        if self.new == "universal":
            tail = f", second axis along {where}"
        elif self.new == "spherical on prismatic":
            tail = f" along {where} (a ball in a cylinder)"
        elif self.new == "revolute on prismatic":
            tail = f" along {where} (a pin in a slot)"
        else:
            tail = f" along {where}" if where else ""
        return f"{self.item}: {self.old.replace('_', ' ')} → {self.new.replace('_', ' ')}{tail}"


@dataclass
class Proposal:
    """A set of changes and what the re-analysis of the modified file found:
    ``count``, ``rank``, ``dependent``, ``mobility``, ``idle`` at the file's
    configuration, and ``verified`` (:func:`verify`). ``document``: the modified
    world-coordinate document (``--write``)."""

    changes: tuple
    count: int = 0
    rank: int = 0
    dependent: int = 0
    mobility: int = 0
    idle: int = 0
    verified: dict = field(default_factory=dict)
    document: dict | None = field(default=None, repr=False)

    @property
    def ok(self) -> bool:
        return bool(self.verified.get("ok"))

    def to_dict(self) -> dict:
        return {"changes": [c.to_dict() for c in self.changes], "count": self.count, "rank": self.rank,
                "dependent": self.dependent, "mobility": self.mobility, "idle": self.idle,
                "verified": self.verified}


@dataclass
class Relaxation:
    """What :func:`relax` found: ``proposals`` (verified, best first),
    ``rejected`` (candidates that failed verification, with why), and
    ``status``: ``exact`` (nothing to relax), ``relaxed`` (proposals found),
    ``singular`` (the dependencies are of this configuration: a singular pose,
    not the design), ``none`` (no substitution of the kinds above works);
    ``reason`` says it in a sentence."""

    status: str
    reason: str
    proposals: list = field(default_factory=list)
    rejected: list = field(default_factory=list)
    searched: int = 0


# -- the substitutions a joint or contact allows ------------------------------------

def _rot(a, p) -> np.ndarray:
    """Unit rotation about the axis along a through p, at the world origin: [p × a; a]."""
    return np.concatenate([np.cross(p, a), a])


def _trans(d) -> np.ndarray:
    return np.concatenate([np.asarray(d, float), np.zeros(3)])


def _across(a) -> tuple:
    """Two unit directions normal to a and to each other."""
    return tuple(_unit(x) for x in perpendiculars(a))


def _leading(block: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """The combination of ``basis`` (rows) the stresses load most: the leading right
    singular vector of the stresses' products with the basis, as a unit direction."""
    _, _, vt = np.linalg.svd(block, full_matrices=False)
    d = vt[0] @ basis
    d = np.where(np.abs(d) < 1e-12 * np.abs(d).max(), 0.0, d)  # round-off written as 0
    return d / np.linalg.norm(d) * np.sign(d[np.argmax(np.abs(d))])  # an axis: its sign is free


def _options(model, wrench: np.ndarray, item, kind: str) -> list:
    """The substitutions of one joint or contact, each a :class:`Change` with its
    added twists. ``wrench``: (stresses, 6) the wrench the item carries in each
    self-stress (world units, at the world origin)."""
    out = []
    planar = model.planar
    if kind == "contact":
        c = item
        p, n, t, o = np.asarray(c.point, float), c.frame[:, 0], c.frame[:, 1], c.frame[:, 2]
        if c.detected:
            return []  # its point comes from the shapes: a change is not stated on the file
        if c.model == "hard_finger":
            tw = np.array([_trans(t)]) if planar else np.array([_trans(t), _trans(o)])
            out.append(Change(c.name, kind, "hard_finger", "frictionless", twists=tw))
        elif c.model == "soft_finger":
            out.append(Change(c.name, kind, "soft_finger", "hard_finger", twists=np.array([_rot(n, p)])))
            out.append(Change(c.name, kind, "soft_finger", "frictionless",
                              twists=np.array([_rot(n, p), _trans(t), _trans(o)])))
        return out
    j = item
    if j.locked:
        return []
    if planar:
        if j.type == "revolute":
            basis = np.array([[1.0, 0, 0], [0, 1.0, 0]])
            d = _leading(wrench @ np.array([_trans(b) for b in basis]).T, basis)
            out.append(Change(j.name, kind, "revolute", "revolute on prismatic", tuple(d), True,
                              np.array([_trans(d)])))
        elif j.type == "prismatic" and j.point is not None:
            out.append(Change(j.name, kind, "prismatic", "revolute on prismatic", tuple(j.axis), True,
                              np.array([_rot(np.array([0, 0, 1.0]), np.asarray(j.point, float))])))
        return out
    p = None if j.point is None else np.asarray(j.point, float)
    if j.type == "revolute":
        a = np.asarray(j.axis, float)
        u, w = _across(a)
        rots = np.array([_rot(u, p), _rot(w, p)])
        b = _leading(wrench @ rots.T, np.array([u, w]))
        out.append(Change(j.name, kind, "revolute", "cylindrical", tuple(a), twists=np.array([_trans(a)])))
        out.append(Change(j.name, kind, "revolute", "universal", tuple(b), twists=np.array([_rot(b, p)])))
        out.append(Change(j.name, kind, "revolute", "spherical", twists=rots))
        out.append(Change(j.name, kind, "revolute", "spherical on prismatic", tuple(a), True,
                          np.vstack([rots, [_trans(a)]])))
    elif j.type == "prismatic" and p is not None:
        a = np.asarray(j.axis, float)
        out.append(Change(j.name, kind, "prismatic", "cylindrical", tuple(a), twists=np.array([_rot(a, p)])))
    elif j.type == "cylindrical":
        u, w = _across(j.axis)
        rots = np.array([_rot(u, p), _rot(w, p)])
        out.append(Change(j.name, kind, "cylindrical", "spherical on prismatic", tuple(j.axis), True, rots))
    elif j.type == "universal":
        n = _unit(np.cross(j.axes[0], j.axes[1]))
        out.append(Change(j.name, kind, "universal", "spherical", twists=np.array([_rot(n, p)])))
    elif j.type == "spherical":
        basis = np.eye(3)
        d = _leading(wrench @ np.array([_trans(e) for e in basis]).T, basis)
        out.append(Change(j.name, kind, "spherical", "spherical on prismatic", tuple(d), True,
                          np.array([_trans(d)])))
    return out


# -- the stresses and the candidate search --------------------------------------------

def _stress_wrenches(model, result) -> tuple[list, dict]:
    """The self-stresses of ``result`` (one per dependent equation, λ_i = 1 on it
    and −x on the equations it repeats): the sources in the order they first
    carry one, and for each source its (stresses, 6) carried wrenches."""
    system = build_system(model)
    W = system.unscale_wrench(system.W)
    carried: dict = {}
    for s, dep in enumerate(result.dependencies):
        terms = [(dep.row.index, 1.0)] + [(r.index, -c) for r, c in dep.repeats]
        for k, lam in terms:
            row = system.rows[k]
            if row.kind == "coupling":
                continue
            m = carried.setdefault(row.source, np.zeros((len(result.dependencies), 6)))
            m[s] += lam * W[k]
    return list(carried), carried


def _search(columns: list, nd: int) -> tuple[list, int]:
    """Sets of options (one at most an item) whose added twists make the stress
    matrix square and nonsingular. ``columns``: per item a list of (option,
    normalised (nd, k) block). Best first and depth first: at each step the
    options that keep the chosen columns independent are tried in order of
    equations freed per change (:func:`_cost`), then without an added body, then
    a kind of change already chosen (symmetry), then file order; a step is cut
    when the items left cannot span the stresses still free; a step's independence (an
    SVD) is tested as it is taken. Returns (candidates, steps taken)."""
    found: list = []
    seen: set = set()
    nodes = 0
    whole = [np.hstack([b for _, b in opts]) for opts in columns]

    def full(M) -> bool:
        return M.shape[1] == 0 or bool(np.linalg.svd(M, compute_uv=False)[-1] > SINGULAR)

    def walk(chosen: tuple, blocks: list, width: int) -> None:
        nonlocal nodes
        key = frozenset(chosen)
        if key in seen or nodes >= MAX_NODES or len(found) >= MAX_CANDIDATES:
            return
        seen.add(key)
        nodes += 1
        if width == nd:
            found.append(tuple(columns[i][k][0] for i, k in sorted(chosen)))
            return
        used = {i for i, _ in chosen}
        rest = [i for i in range(len(columns)) if i not in used]
        if np.linalg.matrix_rank(np.hstack(blocks + [whole[i] for i in rest])) < nd:
            return  # the items left cannot free every stress
        kinds = {(columns[i][k][0].old, columns[i][k][0].new) for i, k in chosen}
        steps = []
        for i in rest:
            for k, (opt, b) in enumerate(columns[i]):
                if width + b.shape[1] <= nd:
                    steps.append(((-b.shape[1] / _cost(opt), opt.inserted, (opt.old, opt.new) not in kinds, i),
                                  i, k, b))
        steps.sort(key=lambda t: t[0])  # stable: ties in the order generated
        for _, i, k, b in steps:
            if nodes >= MAX_NODES or len(found) >= MAX_CANDIDATES:
                return
            if frozenset(chosen + ((i, k),)) in seen or not full(np.hstack(blocks + [b])):
                continue
            walk(chosen + ((i, k),), blocks + [b], width + b.shape[1])

    walk((), [], 0)
    return found, nodes


def _cost(change: Change) -> int:
    """A change counts once, twice when it adds a body and a joint."""
    return 1 + int(change.inserted)


def _unfreed(blocks: list, carried: dict, nd: int) -> list:
    """The sources of a self-stress no option touches (a combination of the stresses
    orthogonal to every added twist; every source when no option is offered), or [] when
    the options span them all."""
    if not blocks:
        return list(carried)
    u, sv, _ = np.linalg.svd(np.hstack(blocks), full_matrices=True)
    rank = int(np.sum(sv > 1e-9 * max(sv[0], 1e-300))) if len(sv) else 0
    if rank >= nd:
        return []
    y = u[:, rank]
    size = max(float(np.abs(w).max()) for w in carried.values())
    return [src for src, w in carried.items() if np.linalg.norm(y @ w) > 1e-9 * size]


def _rank_key(changes: tuple, order: dict) -> tuple:
    """Fewest changes (:func:`_cost`), then fewest added bodies, then the most
    symmetric (fewest kinds of change), then file order."""
    return (sum(_cost(c) for c in changes), sum(c.inserted for c in changes), len({(c.old, c.new) for c in changes}),
            sorted(order[c.item] for c in changes))


# -- the modified document ------------------------------------------------------------

def _vec(v, planar: bool) -> list:
    v = [float(x) for x in v]
    return v[:2] if planar else v


def modified_document(doc: dict, model, changes) -> dict:
    """The world-coordinate document ``doc`` (the file's, :func:`mobility.format.world_document`)
    with ``changes`` made: a changed joint's or contact's entry rewritten in place
    (its name kept), an inserted slider body added after the bodies and its prismatic
    joint just before the changed joint. ``expect`` is left out (it states the
    original design)."""
    out = copy.deepcopy(doc)
    out.pop("expect", None)
    joints = list(out.get("joints") or [])
    contacts = list(out.get("contacts") or [])
    taken = {b.name for b in model.bodies} | set(model.joints_by_name) | set(model.contacts_by_name)
    by_joint, by_contact = model.joints_by_name, model.contacts_by_name
    planar = model.planar
    inserts: dict = {}

    def fresh(name: str) -> str:
        while name in taken:
            name += "_"
        taken.add(name)
        return name

    for c in changes:
        if c.kind == "contact":
            k = int(by_contact[c.item].place[len("contacts["):-1])
            e = dict(contacts[k])
            e["model"] = c.new
            for key in ("torsion",) + (("friction",) if c.new == "frictionless" else ()):
                e.pop(key, None)
            contacts[k] = e
            continue
        j = by_joint[c.item]
        k = int(j.place[len("joints["):-1])
        e = dict(joints[k])
        e["name"] = j.name
        if c.new != "cylindrical":
            e.pop("axis", None)
            e.pop("axes", None)
        e["type"] = {"spherical on prismatic": "spherical", "revolute on prismatic": "revolute"}.get(c.new, c.new)
        if e["type"] != j.type:
            # the old joint's coordinate and range of values: a joint of another type has neither
            e.pop("limits", None)
            values = out.get("joint_values")
            if isinstance(values, dict) and j.name in values:
                out["joint_values"] = {k: v for k, v in values.items() if k != j.name}
        if c.new == "universal":
            e["axes"] = [_vec(j.axis, planar), _vec(c.axis, planar)]
        if j.type == "prismatic" or c.inserted:
            e["point"] = _vec(j.point, planar)
        if c.inserted:  # the joint on a slider body of its own, the slider on a prismatic joint
            slider = fresh(f"{j.name}_slider")
            out["bodies"] = list(out["bodies"]) + [slider]
            inserts[k] = {"name": fresh(f"{j.name}_slide"), "type": "prismatic", "bodies": [j.parent, slider],
                          "point": _vec(j.point, planar), "axis": _vec(c.axis, planar)}
            e["bodies"] = [slider, j.child]
        joints[k] = e
    if joints:
        out["joints"] = [x for k, e in enumerate(joints) for x in ([inserts[k]] if k in inserts else []) + [e]]
    if contacts:
        out["contacts"] = contacts
    return out


# -- verification --------------------------------------------------------------------------

def perturbed(model, seed: int, eps: float = PERTURB):
    """The model with every joint point and axis, contact point and normal moved at
    random by ``eps`` (:func:`mobility.advise.perturb.perturbed`). World-coordinate
    data describe an assembled configuration whatever the numbers, so the copy is
    assembled too (:func:`verify` checks the residual)."""
    return perturb.perturbed(model, seed, eps)


def _figures(r) -> dict:
    return {"count": r.count, "rank": r.rank, "dependent": r.dependent, "mobility": r.mobility,
            "idle": r.idle}


def _exact(r, mobility: int) -> bool:
    return r.dependent == 0 and r.mobility == mobility and r.count == mobility


def verify(model, mobility: int, steps: int = 4, seed: int = 0, result=None, original=None) -> dict:
    """Re-analysis of a modified model (:func:`mobility.mechanism.analysis.analyze`):
    ``configuration`` (count, rank, dependent, mobility, idle at the file's
    configuration), ``motion`` (the same at configurations along its first motion,
    :func:`~mobility.mechanism.continuation.move`; none when it cannot move),
    ``perturbed`` (the same with the geometry perturbed generically,
    :func:`perturbed`, with the assembly residual), and ``ok``: at each, no
    dependent equation and the mobility ``mobility`` equal to the count. Idle
    freedoms are recorded, not refused: a door on a ball and a ball in a cylinder
    turns about the line through the two centres, which is its motion [BL].
    ``result``: the model's analysis at its configuration, when already made.
    ``original``: (the unmodified model, its analysis): then ``motions_kept``
    (:func:`mobility.advise.motion_space.motions_kept`: the motions, restricted
    to the original bodies, span the original's; ``ok`` needs it) and
    ``idle_motions`` (each idle freedom's words, and whether it is one of the
    original's motions, :func:`~mobility.advise.motion_space.idle_kept`)."""
    from mobility.mechanism.analysis import analyze
    from mobility.mechanism.assembly import Configuration, configured_model
    from mobility.mechanism.continuation import move
    from mobility.mechanism.position import PositionSystem

    r = analyze(model) if result is None else result
    out: dict = {"configuration": _figures(r)}
    ok = _exact(r, mobility)
    if original is not None:
        model0, r0 = original
        kept = motions_kept(model0, r0, model, r)
        out["motions_kept"] = kept["kept"]
        out["motion_space"] = {"dimension": kept["dimension"], "angle": kept["angle"]}
        out["idle_motions"] = idle_kept(model0, r0, model, r)
        ok = ok and kept["kept"]
    motion: dict = {"configurations": 0}
    if ok and mobility > 0:
        try:
            path = move(model, steps=steps, time_limit=5.0)
            rows = []
            for p in path.path[2::2]:
                rows.append(analyze(configured_model(Configuration.from_world_poses(model, p.poses))))
            motion = {"configurations": len(rows), "steps": len(path.path) - 1,
                      "dependent": max((x.dependent for x in rows), default=0),
                      "mobility": sorted({x.mobility for x in rows}),
                      "idle": max((x.idle for x in rows), default=0)}
            ok = ok and all(_exact(x, mobility) for x in rows)
        except InputError as exc:
            motion = {"configurations": 0, "note": f"not traced: {exc}"}
    elif mobility == 0:
        motion["note"] = "mobility 0: no motion to follow"
    out["motion"] = motion
    trials = []
    if ok:
        for t in range(TRIALS):
            m = perturbed(model, seed + t)
            ps = PositionSystem(m)
            res = float(np.abs(ps.residual(ps.identity())).max())
            x = analyze(m)
            trials.append(dict(_figures(x), residual=res))
            ok = ok and _exact(x, mobility) and res < 1e-9
    out["perturbed"] = {"trials": len(trials), "size": PERTURB, "results": trials}
    out["ok"] = bool(ok)
    return out


def _internal_force(carriers: list, nd: int, unfreed: bool = False) -> str:
    """A grasp's dependent equations as its internal forces [MLS §5.4]: ``carriers`` of the part no option frees, or of any."""
    what, be, force = ("the dependent equation", "is", "force") if nd == 1 else (f"the {nd} dependent equations", "are", "forces")
    through = (f", {'among them ' if nd > 1 else ''}a squeeze carried by {join_names(carriers)} that no "
               "substitution frees," if unfreed else f" through the contacts {join_names(carriers)}")
    return (f"{what}{through} {be} the grasp's internal {force} (the squeeze that force closure needs), not a design fault: "
            "the contacts that may go are below (removable_contacts), and for an open grasp the one that would close it (closing_contacts)")


# -- the whole ------------------------------------------------------------------------------

def relax(model, document: dict, result=None, offered: int = OFFERED) -> Relaxation:
    """Proposals that make ``model`` exactly constrained (see the module's
    docstring): candidates from its self-stresses, the best :data:`CHECKED`
    analysed at the configuration and ranked (fewest changes, no new idle
    freedom, fewest added bodies, most symmetric), then verified in full
    (:func:`verify`) until ``offered`` pass. ``document``: the model's
    world-coordinate document (:func:`mobility.format.world_document`);
    ``result``: its analysis, when already computed."""
    from mobility.mechanism.analysis import analyze
    from mobility.validate import document_model

    r = analyze(model) if result is None else result
    if r.dependent == 0:
        return Relaxation("exact", "no dependent constraint: nothing to relax")
    so = (r.second_order or {}).get("mobility")
    if so is not None and so < r.mobility:
        return Relaxation("singular", (
            f"{'the dependent equation belongs' if r.dependent == 1 else f'the {r.dependent} dependent equations belong'} to this "
            f"configuration: its mobility {r.mobility} is {so} at second order (a singular pose, not an "
            "over-constrained design), so freeing a joint would add a freedom"))
    sources, carried = _stress_wrenches(model, r)
    nd = r.dependent
    coupled = {x for cp in model.extra.get("couplings", ()) for x in (cp.follower, cp.leader)}
    if model.extra.get("close"):  # the file's joints are written open, the model's are closed
        coupled |= {j.name for j in model.joints}
    joints, contacts = model.joints_by_name, model.contacts_by_name
    columns: list = []
    order: dict = {}
    full: list = []
    for src in sources:
        if src in joints:
            item, kind = joints[src], "joint"
            if src in coupled:
                continue
        elif src in contacts:
            item, kind = contacts[src], "contact"
        else:
            continue
        w = carried[src]
        opts = []
        for opt in _options(model, w, item, kind):
            opts.append((opt, w @ opt.twists.T))
        if opts:
            order[src] = item.index + (len(joints) if kind == "contact" else 0)  # file order
            columns.append(opts)
            full.extend(b for _, b in opts)
    carriers = [src for src in sources if src in contacts]  # the contacts carrying a dependent equation
    stuck = _unfreed(full, carried, nd)
    if stuck and model.object is not None and any(src in contacts for src in stuck):
        return Relaxation("none", _internal_force(stuck, nd, True) if full else _internal_force(carriers, nd))
    if stuck:
        return Relaxation("none", f"a self-stress carried by {', '.join(stuck)} passes through no freedom a "
                          "substitution here adds (a revolute, prismatic, cylindrical, universal or spherical "
                          "joint loosened, a contact's friction or torsion taken away); a fixed or locked "
                          "joint, a frictionless contact and a normal force stay, and which contact may go "
                          "is grasp advice")
    # normalise: each stress (row) by its largest product, then each column to unit length
    scale = np.abs(np.hstack(full)).max(axis=1)
    scale[scale == 0] = 1.0
    normed = []
    for opts in columns:
        row = []
        for opt, b in opts:
            b = b / scale[:, None]
            n = np.linalg.norm(b, axis=0)
            row.append((opt, b / np.where(n > 0, n, 1.0)))
        normed.append(row)
    with blas_threads(0):  # many small SVDs: one BLAS thread each (mobility.linalg)
        found, nodes = _search(normed, nd)
    found = sorted((tuple(sorted(ch, key=lambda c: order[c.item])) for ch in found),
                   key=lambda ch: _rank_key(ch, order))
    if not found and model.object is not None and carriers:
        return Relaxation("none", _internal_force(carriers, nd), searched=nodes)
    if not found:
        what = "the dependent equation" if nd == 1 else f"the {nd} dependent equations"
        return Relaxation("none", f"no set of substitutions frees exactly {what}: those that reach the "
                          "self-stresses free more at once (a hard finger made frictionless frees two), "
                          "which would add a freedom", searched=nodes)
    checked = []
    rejected: list = []
    for changes in found[:CHECKED]:
        doc = modified_document(document, model, changes)
        try:
            m = document_model(copy.deepcopy(doc), model.file, Path(model.file).parent)
        except InputError as exc:  # the rewritten file is refused (a name a `close:` needs…)
            rejected.append(Proposal(changes, verified={"ok": False, "error": str(exc)}, document=doc))
            continue
        checked.append((changes, doc, m, analyze(m)))
    # an idle freedom that is none of the original's motions (a new spin) ranks a candidate lower
    checked.sort(key=lambda t: (_rank_key(t[0], order)[0],
                                any(not x["original"] for x in idle_kept(model, r, t[2], t[3])))
                 + _rank_key(t[0], order)[1:])
    proposals: list = []
    for changes, doc, m, x in checked:
        if len(proposals) >= offered:
            break
        v = verify(m, r.mobility, result=x, original=(model, r))
        p = Proposal(changes, x.count, x.rank, x.dependent, x.mobility, x.idle, v, doc)
        (proposals if p.ok else rejected).append(p)
    status = "relaxed" if proposals else "none"
    reason = (f"{len(proposals)} verified proposal{'s' if len(proposals) != 1 else ''}" if proposals else
              f"the {len(rejected)} best candidates failed verification")
    return Relaxation(status, reason, proposals, rejected, nodes)
