"""Mobility: the Grübler–Kutzbach count next to the rank of the constraint
Jacobian, the dependent constraints and why, and the free motions.

- **count** = freedoms − constraints (6 or 3 per moving body, minus every
  joint's, lock's and contact's equations) [Grübler 1917; Kutzbach 1929;
  the lecture notes pp. 1–2];
- **rank** of the constraint Jacobian at the file's configuration, block by
  block (:mod:`mobility.mechanism.constraints`), with the singular-value gap;
- **mobility** = freedoms − rank, the *instantaneous* degrees of freedom (an
  upper bound on the finite mobility: the parallelogram four-bar in its flat
  pose has 2 instantaneously, 1 finitely);
- **dependent** = constraints − rank; the dependent equations are chosen
  deterministically (earlier equations in file order are kept, later ones are
  the dependent), and each comes with its *state of self-stress*: the
  combination of named equations it repeats, and the wrench that combination
  carries around the loop, as a screw in words, with the geometric cause;
- **idle** freedoms move one body alone inside a loop (the RSSR coupler spin);
  the effective mobility is mobility − idle.

References
----------
.. [GH] J. M. Hervé, "Analyse structurelle des mécanismes par groupe des
   déplacements", Mech. Mach. Theory 13 (1978): why counts fail.
.. [GMR] G. Gogu, "Mobility of mechanisms: a critical review", Mech. Mach.
   Theory 40 (2005) 1068–1097: count formulas, idle (passive) freedoms.
.. [PT] S. Pellegrino, C. R. Calladine, "Matrix analysis of statically and
   kinematically indeterminate frameworks", Int. J. Solids Struct. 22 (1986):
   states of self-stress as the left null space.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from mobility import contact_models
from mobility.mechanism.constraints import ConstraintRow, ConstraintSystem, build_system
from mobility.mechanism.causes import causes_of, count_cause, near_pattern
from mobility.joints import JOINT_TYPES
from mobility.linalg import (RTOL, canonical_basis, doubt_threshold, exact_field, exact_independent_rows,
                             exact_rank,
                             independent_rows, null_space, numeric_rank, written_step)
from mobility.model import Model
from mobility.mechanism.second_order import SecondOrder, block_second_order
from mobility.screws import wrench_screw
from mobility.words import NamedPoints, describe_twist, describe_wrench, json_vector

__all__ = ["analyze", "MobilityResult", "Dependency", "Motion", "tally"]


@dataclass(frozen=True)
class Dependency:
    """One dependent equation and its state of self-stress.

    ``repeats``: ``(row, coefficient)`` pairs with ``row_d = Σ coefficient · row``
    (as rows of the block Jacobian); ``carried``: ``(sources, wrench, words)`` the
    wrench (world units, at the world origin) each group of sources carries in
    the self-stress; ``causes``: :class:`~mobility.mechanism.causes.Cause`
    records (kind, members, sentence): ``count`` when counting forces it, then
    the geometric reasons for the dependencies beyond the count.
    """

    row: ConstraintRow
    repeats: tuple
    carried: tuple
    causes: tuple

    def to_dict(self) -> dict:
        return {
            "source": self.row.source,
            "component": self.row.component,
            "repeats": [{"source": r.source, "component": r.component, "coefficient": float(c)}
                        for r, c in self.repeats],
            "carried": [{"by": list(srcs), "wrench": json_vector(w),
                         "screw": wrench_screw(w).to_dict(), "description": words}
                        for srcs, w, words in self.carried],
            "causes": [c.to_dict() for c in self.causes],
        }


@dataclass(frozen=True)
class Motion:
    """A basis motion: ``kind`` is ``"effective"``, ``"idle"`` or ``"floating"``;
    ``twists`` maps each moving body to its twist (world units, at its
    ``origin``; bodies that do not move are left out); ``words`` per body."""

    kind: str
    twists: dict
    words: dict

    def to_dict(self) -> dict:
        return {"kind": self.kind,
                "bodies": {b: {"twist": json_vector(t), "description": self.words[b]}
                           for b, t in self.twists.items()}}


@dataclass(frozen=True)
class BlockRank:
    bodies: tuple
    root: str
    rows: int
    rank: int
    smallest_kept: float
    largest_dropped: float
    gap: float
    clear: bool
    float_rank: int = -1
    float_gap: float = float("inf")
    float_clear: bool = True
    doubtful_kept: int = 0
    doubtful_dropped: int = 0
    doubt: float = 0.0
    near: str | None = None

    def to_dict(self) -> dict:
        return {"bodies": list(self.bodies), "root": self.root, "equations": self.rows,
                "rank": self.rank, "smallest_kept": self.smallest_kept,
                "largest_dropped": self.largest_dropped,
                "gap": None if not np.isfinite(self.gap) else self.gap, "clear": self.clear,
                "doubt_threshold": self.doubt, "doubtful_kept": self.doubtful_kept,
                "doubtful_dropped": self.doubtful_dropped, "near_pattern": self.near}


@dataclass(frozen=True)
class MobilityResult:
    """What :func:`analyze` finds. ``to_dict()`` is the JSON of CLI.md
    (``mobility analyze --json``) plus extra keys."""

    name: str
    space: str
    bodies: int
    moving_bodies: int
    joints: int
    contacts: int
    freedoms: int
    constraints: int
    count: int
    rank: int
    dependent: int
    mobility: int
    idle: int
    dependent_constraints: tuple
    dependencies: tuple
    motions: tuple
    tally: tuple
    blocks: tuple
    floating: tuple
    rtol: float
    exact: dict | None = None
    notes: tuple = field(default=())
    second_order: dict | None = None

    @property
    def effective_mobility(self) -> int:
        return self.mobility - self.idle

    @property
    def clear(self) -> bool:
        return all(b.clear for b in self.blocks)

    @property
    def readings(self) -> dict | None:
        """The two readings of a rank in doubt: ``as_written`` (the mobility of
        the decided rank) and ``special`` (the mobility if the doubtful kept
        singular values are zeros of the geometry the decimals approximate),
        with ``near`` the pattern that geometry would be; ``float_mobility``
        under ``--exact`` when floating point disagrees. None when clear-cut."""
        if self.exact is not None and not self.exact["agrees"]:
            return {"as_written": self.mobility, "float_mobility": self.freedoms - self.exact["float_rank"],
                    "float_clear": all(b.float_clear for b in self.blocks),
                    "sigma": min(b.smallest_kept for b in self.blocks if b.rank != b.float_rank),
                    "near": next((b.near for b in self.blocks if b.near), None)}
        if self.clear:
            return None
        k = sum(b.doubtful_kept for b in self.blocks)
        dd = sum(b.doubtful_dropped for b in self.blocks)
        return {"as_written": self.mobility, "special": self.mobility + k if k else None,
                "tighter": self.mobility - dd if dd else None,
                "sigma": min((b.smallest_kept for b in self.blocks if b.doubtful_kept), default=None),
                "near": next((b.near for b in self.blocks if b.near), None)}

    def to_dict(self) -> dict:
        d = {
            "name": self.name, "space": self.space, "bodies": self.bodies,
            "moving_bodies": self.moving_bodies, "joints": self.joints, "contacts": self.contacts,
            "freedoms": self.freedoms, "constraints": self.constraints, "count": self.count,
            "rank": self.rank, "dependent": self.dependent, "mobility": self.mobility,
            "idle": self.idle,
            "dependent_constraints": [r.to_dict() for r in self.dependent_constraints],
            "effective_mobility": self.effective_mobility,
            "second_order_mobility": None if self.second_order is None else self.second_order["mobility"],
            "second_order": self.second_order,
            "instantaneous": True,
            "tally": [{"item": label, "value": v} for label, v in self.tally],
            "rank_evidence": {"rtol": self.rtol, "clear": self.clear,
                              "blocks": [b.to_dict() for b in self.blocks],
                              "readings": self.readings},
            "dependencies": [dep.to_dict() for dep in self.dependencies],
            "motions": [m.to_dict() for m in self.motions],
            "floating": [list(c) for c in self.floating],
            "notes": list(self.notes),
        }
        if self.exact is not None:
            d["exact"] = self.exact
        return d


def tally(model: Model) -> tuple:
    """The count itemised the way the lecture notes do it: ``(label, value)``
    rows, freedoms positive and constraints negative; their sum is the count.

    >>> from mobility.format import loads_model
    >>> m = loads_model("space: planar\\nbodies: [ground, a]\\n"
    ...                 "joints: [{type: R, bodies: [ground, a], point: [0, 0]}]")
    >>> tally(m)
    (('1 moving body × 3', 3), ('1 revolute joint × 2', -2))
    """
    d = model.body_dof
    n = len(model.moving_bodies)
    rows = [(f"{n} moving bod{'y' if n == 1 else 'ies'} × {d}", n * d)]
    groups = Counter()
    for j in model.joints:
        groups[(j.type, j.locked)] += 1
    for (t, locked), k in groups.items():
        jt = JOINT_TYPES[t]
        c = jt.n_constraints_planar if model.planar else jt.n_constraints
        free = jt.dof if not model.planar else len(jt.planar_freedoms)
        plural = "s" if k > 1 else ""
        if locked:
            rows.append((f"{k} {t} joint{plural}, locked, × ({c} + {free})", -k * (c + free)))
        else:
            rows.append((f"{k} {t} joint{plural} × {c}", -k * c))
    cgroups = Counter(c.model for c in model.contacts)
    for m, k in cgroups.items():
        size = contact_models.n_components(m, model.planar)
        rows.append((f"{k} {m.replace('_', ' ')} contact{'s' if k > 1 else ''} × {size}", -k * size))
    return tuple(rows)


def _written_values(model: Model) -> list:
    """Every geometric number of the file as written (exact rationals)."""
    out = []
    for j in model.joints:
        for v in (j.point_q, j.axis_q):
            if v is not None:
                out.extend(v)
        for ax in (j.axes_q or ()):
            out.extend(ax)
    for c in model.contacts:
        out.extend(c.point_q)
        out.extend(c.frame_q[0])
    return out


def _point_names(model: Model) -> NamedPoints:
    names = {}
    for j in model.joints:
        if j.point is not None:
            names[j.name] = j.point
    for c in model.contacts:
        names[c.name] = c.point
    return NamedPoints(names)


def analyze(model: Model, exact: bool = False, rtol: float = RTOL) -> MobilityResult:
    """Count, rank, dependent constraints, motions and idle freedoms of a model.

    Parameters
    ----------
    model : Model
    exact : bool
        Compute ranks and the dependent equations in exact rational arithmetic
        (sympy ``DomainMatrix``) from the file's values; the floating-point
        rank is computed too and the result says whether they agree.
    rtol : float
        Relative tolerance of the floating-point rank (``σ > rtol·σ_max``), on
        the dimensionless Jacobian.

    Examples
    --------
    >>> from mobility.format import loads_model
    >>> door = loads_model('''
    ... bodies: [ground, door]
    ... joints:
    ...   - {name: top, type: R, bodies: [ground, door], point: [0, 0, 2], axis: [0, 0, 1]}
    ...   - {name: bottom, type: R, bodies: [ground, door], point: [0, 0, 0], axis: [0, 0, 1]}
    ... ''')
    >>> r = analyze(door)
    >>> r.count, r.rank, r.dependent, r.mobility
    (-4, 5, 5, 1)
    >>> [row.label() for row in r.dependent_constraints]
    ['bottom force along x', 'bottom force along y', 'bottom force along z', 'bottom moment about x', 'bottom moment about y']
    """
    system = build_system(model)
    d = system.d
    freedoms = d * len(model.moving_bodies)
    constraints = len(system.rows)
    blocks, anchor, floating = system.blocks()
    notes = []

    rank = 0
    float_total = 0
    block_ranks = []
    dependent_rows: list[int] = []
    dependencies = []
    block_motions = []  # (block, null basis in block columns)
    second = []  # the second-order test of each block
    point_names = _point_names(model)
    written = _written_values(model)
    step = written_step(written)
    algebraic = any(not isinstance(v, (int, Fraction)) for v in written)
    fields: set | None = set() if exact else None
    for block in blocks:
        A = system.block_matrix(block)
        doubt = doubt_threshold(A.shape, step, system.L)
        info = numeric_rank(A, rtol, small_kept=doubt)
        r = info.rank
        float_total += r
        float_info = info
        if exact:
            Aq = system.block_matrix(block, exact=True)
            r = exact_rank(Aq)
            if fields is not None and algebraic:
                fields.add(exact_field(Aq))
            info = numeric_rank(A, rtol, rank=r, svd=info.singular_values, small_kept=doubt)
            keep = exact_independent_rows(Aq)
        else:
            keep = independent_rows(A, info.tol)
            if len(keep) != r:  # greedy and SVD disagree: the rank decision is marginal
                keep = _match_rank(A, keep, r)
                notes.append(f"block {block.root}–{','.join(block.bodies)}: the greedy choice of "
                             f"independent equations disagreed with the SVD rank {r}; the rank is marginal")
        rank += r
        near = None
        if not info.clear or r != float_info.rank:
            near = near_pattern(model, [system.rows[k].source for k in block.rows], point_names.scale,
                                doubt)
        block_ranks.append(BlockRank(block.bodies, block.root, len(block.rows), r,
                                     info.smallest_kept, info.largest_dropped, info.gap, info.clear,
                                     float_info.rank, float_info.gap, float_info.clear,
                                     info.doubtful_kept, info.doubtful_dropped, doubt, near))
        kept = set(keep)
        dep_local = [i for i in range(len(block.rows)) if i not in kept]
        counted = count_cause(len(block.rows), d * len(block.bodies), len(dep_local),
                              dict.fromkeys(system.rows[k].source for k in block.rows))
        beyond = len(dep_local) - max(0, len(block.rows) - d * len(block.bodies))
        for i in dep_local:
            dependent_rows.append(block.rows[i])
            dependencies.append(_self_stress(system, block, A, keep, i, point_names, counted, beyond,
                                             doubt))
        block_motions.append((block, canonical_basis(null_space(A, r))))
        if info.doubtful_dropped and len(block.rows) > r:
            # the first-order space itself is in doubt: a second-order verdict on it would
            # decide what the rank could not
            second.append(SecondOrder(A.shape[1] - r, None, False,
                                      "the rank is not clear-cut, so the second-order test is not run; "
                                      "decide the rank first with --exact or exact geometry"))
        else:
            second.append(block_second_order(system, block, A, r))

    dependent_rows.sort()
    order = {row: k for k, row in enumerate(dependent_rows)}
    dependencies.sort(key=lambda dep: order[dep.row.index])
    mobility = freedoms - rank
    second_order = _second_order_summary(second, mobility)
    motions, idle = _motions(system, model, blocks, anchor, floating, block_motions, point_names, rtol)
    exact_info = None
    if exact:
        exact_info = {"rank": rank, "float_rank": float_total, "agrees": rank == float_total,
                      "rounded_inputs": list(model.inexact),
                      "field": " and ".join(sorted(fields)) if fields else "QQ"}
        if model.inexact:
            notes.append("exact rank used rounded values for irrational expressions at: "
                         + ", ".join(model.inexact[:6]) + (" …" if len(model.inexact) > 6 else ""))
    return MobilityResult(
        name=model.name, space=model.space, bodies=len(model.bodies),
        moving_bodies=len(model.moving_bodies), joints=len(model.joints),
        contacts=len(model.contacts), freedoms=freedoms, constraints=constraints,
        count=freedoms - constraints, rank=rank, dependent=constraints - rank, mobility=mobility,
        idle=idle, dependent_constraints=tuple(system.rows[i] for i in dependent_rows),
        dependencies=tuple(dependencies), motions=tuple(motions), tally=tally(model),
        blocks=tuple(block_ranks), floating=tuple(tuple(c) for c in floating), rtol=rtol,
        exact=exact_info, notes=tuple(notes), second_order=second_order,
    )


def _second_order_summary(blocks, mobility) -> dict:
    """The second-order mobility of the whole system from its blocks' tests."""
    assessed = all(b.assessed for b in blocks)
    lost = sum(b.first - b.second for b in blocks if b.assessed)
    reasons = [b.reason for b in blocks if b.assessed and b.second != b.first or not b.assessed]
    return {"mobility": (mobility - lost) if assessed else None, "assessed": assessed,
            "reasons": reasons}


def _match_rank(A, keep, r) -> list:
    """Make the kept (independent) rows exactly r, when the greedy threshold and
    the SVD disagree: drop the latest kept rows, or add the dependent rows that
    raise the smallest singular value most, earliest first."""
    keep = list(keep)
    if len(keep) > r:
        return keep[:r]
    rest = [i for i in range(A.shape[0]) if i not in set(keep)]
    while len(keep) < r and rest:
        best = max(rest, key=lambda i: np.linalg.svd(A[sorted(keep + [i])], compute_uv=False)[-1])
        keep = sorted(keep + [best])
        rest.remove(best)
    return keep


def _self_stress(system: ConstraintSystem, block, A, keep, i, point_names, counted=None,
                 beyond=1, doubt=1e-7) -> Dependency:
    """The self-stress of dependent row i of a block: λ_i = 1 and the kept rows
    solve Σ λ_k a_k = 0 in least squares. Its causes: ``counted`` (the block's
    count cause, or None) and, when the block has dependencies ``beyond`` the
    count, the geometric causes checked against the carried wrenches."""
    rows = [system.rows[r] for r in block.rows]
    if keep:
        AI = A[keep]
        x, *_ = np.linalg.lstsq(AI.T, A[i], rcond=None)
    else:
        x = np.zeros(0)
    lam = np.zeros(len(block.rows))
    lam[i] = 1.0
    lam[keep] = -x
    big = max(1.0, float(np.abs(x).max()) if len(x) else 1.0)
    repeats = tuple((rows[k], float(c)) for k, c in zip(keep, x) if abs(c) > 1e-9 * big)
    # The wrench each source carries: the λ-weighted sum of its equations' wrenches.
    carried: dict = {}
    for k, lk in enumerate(lam):
        if abs(lk) <= 1e-12 * big:
            continue
        src = rows[k].source
        w = system.W[block.rows[k]] * lk
        carried[src] = carried.get(src, 0) + w
    groups = []  # (sources, wrench)
    for src, w in carried.items():
        ww = system.unscale_wrench(w)
        if np.linalg.norm(ww) < 1e-12:
            continue
        for g in groups:
            ref = g[1]
            scale = np.linalg.norm(ref)
            s = float(ref @ ww) / scale**2
            # one wrench carried by several sources is listed once: alike within the
            # block's doubt threshold (the rank's own tolerance rule)
            if np.linalg.norm(ww - s * ref) <= max(1e-7, doubt) * max(scale, np.linalg.norm(ww)):
                g[0].append(src)
                break
        else:
            groups.append(([src], ww / np.linalg.norm(ww)))
    carried_out = tuple((tuple(srcs), w, describe_wrench(w, point_names=point_names, planar=system.planar))
                        for srcs, w in groups)
    causes = [] if counted is None else [counted]
    if beyond > 0 or counted is None:
        row_wrenches: dict = {}
        for k in block.rows:
            row = system.rows[k]
            if row.kind == "contact":
                row_wrenches.setdefault(row.source, []).append(system.unscale_wrench(system.W[k]))
        causes += causes_of(system.model, [(tuple(srcs), w) for srcs, w in groups], point_names,
                            row_wrenches=row_wrenches, tol=doubt)
    return Dependency(rows[i], repeats, carried_out, tuple(causes))


def _ancestor_in(body, anchor, block_members):
    """The member of a block (``block_members``) that carries ``body`` (body
    itself, or the cut vertex of the block it hangs from), or None."""
    seen = 0
    while body is not None and seen < 10_000:
        if body in block_members:
            return body
        a = anchor.get(body)
        if a is None:
            return None
        body = a[1]
        seen += 1
    return None


def _motions(system: ConstraintSystem, model, blocks, anchor, floating, block_motions,
             point_names, rtol):
    """Basis of the free motions (global twists), idle ones first, and the idle count."""
    d = system.d
    cols = system.columns
    nb = len(cols)
    col = system.col_of
    raw = []  # (kind, global vector)
    for block, N in block_motions:
        members = set(block.bodies)
        carrier = {b: _ancestor_in(b, anchor, members) for b in cols}
        for m in range(N.shape[1]):
            vec = np.zeros(nb * d)
            local = {b: N[d * i:d * i + d, m] for i, b in enumerate(block.bodies)}
            for b in cols:
                c = carrier[b]
                if c is not None:
                    vec[d * col[b]:d * col[b] + d] = local[c]
            raw.append(("effective", vec, carrier))
    for comp in floating:
        moving = [b for b in comp if b in col]
        for e in range(d):
            vec = np.zeros(nb * d)
            for b in moving:
                vec[d * col[b] + e] = 1.0
            raw.append(("floating", vec, None))

    idle_vecs = _idle_motions(system, blocks, rtol)
    idle = len(idle_vecs)
    motions = []
    for vec in idle_vecs:
        motions.append(_as_motion(system, model, "idle", vec, point_names))
    eff = [(v, c) for kind, v, c in raw if kind == "effective"]
    flo = [v for kind, v, _ in raw if kind == "floating"]
    if idle and eff:
        keep = len(eff) - idle
        E = _without_idle(system, [v for v, _ in eff], idle_vecs, keep)
        eff = [(E[:, i], None) for i in range(E.shape[1])]
    for v, carrier in eff:
        motions.append(_as_motion(system, model, "effective", v, point_names, carrier))
    for v in flo:
        motions.append(_as_motion(system, model, "floating", v, point_names))
    return motions, idle


def _without_idle(system: ConstraintSystem, vecs, idle_vecs, keep: int) -> np.ndarray:
    """A basis of the effective motions with the idle freedoms projected out.

    Each idle motion moves one body alone (a rod spinning about its own axis);
    from every motion, remove the multiple of it that cancels that body's spin
    about the idle axis (or its slide along it), so no effective motion carries
    an idle spin. Of the ``keep`` independent motions left, the basis is then
    made clean for the output body (the moving body whose twists span the most,
    the last in file order on a tie): its twists become the readable basis of
    :func:`mobility.linalg.canonical_basis` (translations along x, y, z for a
    Delta's platform)."""
    d = system.d
    ang = slice(d - 1, d) if system.planar else slice(3, 6)
    lin = slice(0, d - 1) if system.planar else slice(0, 3)
    out = [np.array(v, dtype=float) for v in vecs]
    for iv in idle_vecs:
        body = int(np.argmax([np.linalg.norm(iv[d * k:d * k + d]) for k in range(len(system.columns))]))
        t = iv[d * body:d * body + d]
        part = ang if np.linalg.norm(t[ang]) > 1e-9 * np.linalg.norm(t) else lin
        axis = t[part] / np.linalg.norm(t[part])
        for v in out:
            tb = v[d * body:d * body + d]
            v -= (float(tb[part] @ axis) / float(t[part] @ axis)) * iv
    u, sv, _ = np.linalg.svd(np.array(out).T, full_matrices=False)
    E = u[:, :max(keep, 0)]
    if E.shape[1] == 0:
        return E
    ranks = []
    for k in range(len(system.columns)):
        P = E[d * k:d * k + d]
        ranks.append(numeric_rank(P).rank if np.abs(P).max() > 1e-12 else 0)
    best = max(range(len(ranks)), key=lambda k: (ranks[k], k))
    if ranks[best] == E.shape[1]:
        P = E[d * best:d * best + d]
        B = canonical_basis(P)
        C, *_ = np.linalg.lstsq(P, B, rcond=None)
        E = E @ C
    return E


def _idle_motions(system: ConstraintSystem, blocks, rtol) -> list:
    """Motions of one body alone inside a loop: a body with at least two
    distinct neighbours, in a block with a cycle through three or more bodies,
    held by joints only, that can move while every other body stays still. A
    body touched by a contact is never idle (its lone motion is a real,
    indeterminate motion of the grasped object), so the rule does not depend
    on whether the fingers are modelled as ground or as locked bodies."""
    d = system.d
    g = system.body_graph()
    in_loop = set()
    for b in blocks:
        if len(b.bodies) + 1 >= 3:
            in_loop.update(b.bodies)
            in_loop.add(b.root)
    out = []
    touching_rows: dict = {}
    for row in system.rows:
        touching_rows.setdefault(row.first, []).append(row.index)
        touching_rows.setdefault(row.second, []).append(row.index)
    for body in system.columns:
        if body not in in_loop or g.degree(body) < 2:
            continue
        touching = touching_rows[body]
        if any(system.rows[k].kind == "contact" for k in touching):
            # A body held by contacts that moves alone (an object spinning between two
            # fingertips) is the grasp's indeterminate motion, not an idle freedom: the same
            # answer whether the fingers are ground or bodies on locked joints.
            continue
        Wb = system.W[touching]
        info = numeric_rank(Wb, rtol)
        if info.rank >= d:
            continue
        N = null_space(Wb, info.rank)
        k = system.col_of[body]
        for m in range(N.shape[1]):
            vec = np.zeros(len(system.columns) * d)
            vec[d * k:d * k + d] = N[:, m]
            out.append(vec)
    return out


def _as_motion(system: ConstraintSystem, model, kind, vec, point_names, carrier=None) -> Motion:
    """A global motion vector (scaled) as world twists per moving body, at each
    body's origin, with words. Bodies carried rigidly by another body of the
    motion (``carrier[b] != b``) are said to move with it."""
    d = system.d
    T = vec.reshape(len(system.columns), d)
    if system.planar:
        V = np.column_stack([T[:, 0], T[:, 1], np.zeros(len(T))]) * system.L
        W = np.column_stack([np.zeros(len(T)), np.zeros(len(T)), T[:, 2]])
    else:
        V, W = T[:, :3] * system.L, T[:, 3:].copy()
    V = V + np.cross(W, -system.c0)  # at the world origin
    size = np.maximum(np.linalg.norm(W, axis=1), np.linalg.norm(V, axis=1) / system.L)
    scale = float(size.max()) if len(size) else 1.0
    if scale <= 0:
        scale = 1.0
    V, W, size = V / scale, W / scale, size / scale
    origins = np.array([model.body(b).origin for b in system.columns]).reshape(-1, 3)
    Vo = V + np.cross(W, origins)
    twists, words = {}, {}
    for k, b in enumerate(system.columns):
        if size[k] < 1e-9:
            continue
        twists[b] = np.concatenate([Vo[k], W[k]])
        c = None if carrier is None else carrier.get(b)
        if c is not None and c != b:
            words[b] = f"moves rigidly with {c}"
        else:
            words[b] = describe_twist(np.concatenate([V[k], W[k]]), point_names=point_names,
                                      planar=system.planar)
    return Motion(kind, twists, words)
