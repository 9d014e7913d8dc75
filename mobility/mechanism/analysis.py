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

Here: :func:`analyze` block by block, its result records and the count
(:func:`tally`). One block's rank and the choice of its dependent equations are
in :mod:`mobility.mechanism.block_rank`; each dependency's self-stress, words
and count share in :mod:`mobility.mechanism.stresses`; the free motions in
:mod:`mobility.mechanism.motions`.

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

import os
import sys
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np

import mobility.contact_models as contact_models
from mobility.joints import JOINT_TYPES
from mobility.mechanism.block_rank import (BlockRank, block_jacobian, dense_null, listed_blocks, motion_basis,
                                           one_thread, rank_block,
                                           refactor, sigma_at, stable_choice, threads_for)
from mobility.mechanism.causes import near_pattern
from mobility.mechanism.constraints import build_system, one_body_ranks, scaling
from mobility.mechanism.motions import MOTIONS_LISTED, free_motions, origin_name
from mobility.mechanism.second_order import SecondOrder, block_second_order
from mobility.mechanism.stresses import BlockStress, count_shares, dependency_patterns, self_stress
from mobility.documents import collector_paused
from mobility.model import Model
from mobility.tolerances import RTOL, doubt_threshold, written_step
from mobility.words import NamedPoints

if TYPE_CHECKING:
    from mobility.mechanism.finite import FiniteResult

__all__ = ["analyze", "finite_mobility", "as_model", "MobilityResult", "BlockRank", "tally"]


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
    motions: Sequence  # mobility.mechanism.motions.Motions: each block's built when first read
    tally: tuple
    blocks: tuple
    floating: tuple
    rtol: float
    exact: dict | None = None
    notes: tuple = field(default=())
    second_order: dict | None = None
    _model_names: frozenset = field(default=frozenset(), repr=False, compare=False)
    finite: dict | None = None  # analyze(finite=True): mobility.mechanism.finite
    finite_result: FiniteResult | None = field(default=None, repr=False, compare=False)  # the object behind `finite`

    @property
    def effective_mobility(self) -> int:
        return self.mobility - self.idle

    def __str__(self) -> str:
        """The text report of ``mobility analyze`` (:func:`mobility.mechanism.report.mobility_text`)."""
        from mobility.mechanism.report import mobility_text

        return mobility_text(self)

    def _repr_html_(self) -> str:
        """Jupyter's display of a result: the text report in a ``<pre>`` block
        (:func:`mobility.plain.text_html`)."""
        from mobility.plain import text_html

        return text_html(str(self))

    def __repr__(self) -> str:
        return (f"MobilityResult({self.name!r}, {self.space}, count={self.count}, rank={self.rank}, "
                f"dependent={self.dependent}, mobility={self.mobility}, idle={self.idle})")

    @property
    def clear(self) -> bool:
        return all(b.clear for b in self.blocks)

    @property
    def readings(self) -> dict | None:
        """The two readings of a rank in doubt: ``as_written`` (the mobility of
        the decided rank) and ``special`` (the mobility if the doubtful kept
        singular values are zeros of the geometry the decimals approximate),
        with ``near`` the pattern that geometry would be; ``float_mobility``
        under ``--exact`` when the exact rank decided a block whose
        floating-point rank was not clear-cut and differs. None when clear-cut
        (a clear-cut floating-point rank that the exact one contradicts is the
        answer, the exact one is in ``exact``)."""
        if self.exact is not None and self.rank != self.exact["float_rank"]:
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


    def patterns(self) -> list:
        """The dependencies grouped by pattern (:func:`mobility.mechanism.stresses.dependency_patterns`)."""
        return dependency_patterns(self.dependencies, self._names())

    def listed_motions(self, detail: bool = False) -> tuple:
        """(the motions a report lists, how many it leaves out): every one with
        ``detail``, else the first :data:`mobility.mechanism.motions.MOTIONS_LISTED`."""
        if detail or len(self.motions) <= MOTIONS_LISTED:
            return self.motions, 0
        return self.motions[:MOTIONS_LISTED], len(self.motions) - MOTIONS_LISTED

    def _names(self) -> frozenset:
        return frozenset(self._model_names)

    def to_dict(self, detail: bool = False) -> dict:
        """The JSON of ``mobility analyze``. By default each repeated dependency
        pattern is given once, with ``count`` and ``where`` (the dependent
        equation of every occurrence), and each motion lists the bodies that
        move by themselves (see :meth:`mobility.mechanism.motions.Motion.to_dict`); ``detail=True`` gives
        one entry per dependent equation and every body of every motion. Beyond
        :data:`mobility.mechanism.motions.MOTIONS_LISTED` motions, the first ones are
        listed and ``motions_left_out`` says how many more there are (all with
        ``detail``); ``rank_evidence`` lists blocks the same way
        (:func:`mobility.mechanism.block_rank.listed_blocks`).
        ``dependent_constraints`` is always complete."""
        listed = listed_blocks(self.blocks, detail)
        if detail:
            deps = [dep.to_dict() for dep in self.dependencies]
        else:
            deps = []
            for first, members in self.patterns():
                e = first.to_dict()
                e["count"] = len(members)
                e["where"] = [m.row.to_dict() for m in members]
                deps.append(e)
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
            "rank_evidence": {"rtol": self.rtol, "clear": self.clear, "blocks": listed[0],
                              "readings": self.readings, **listed[1]},
            "dependencies": deps,
            "motions": [m.to_dict(detail) for m in self.listed_motions(detail)[0]],
            "floating": [list(c) for c in self.floating],
            "notes": list(self.notes),
        }
        left_out = self.listed_motions(detail)[1]
        if left_out:
            d["motions_left_out"] = left_out
        if self.exact is not None:
            d["exact"] = self.exact
        if self.finite is not None:
            d["finite"] = self.finite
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
    groups: Counter = Counter()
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
    couplings = model.extra.get("couplings", ())
    if couplings:
        rows.append((f"{len(couplings)} joint coupling{'s' if len(couplings) > 1 else ''} × 1",
                     -len(couplings)))
    cgroups = Counter(c.model for c in model.contacts)
    for m, k in cgroups.items():
        size = contact_models.n_components(m, model.planar)
        rows.append((f"{k} {m.replace('_', ' ')} contact{'s' if k > 1 else ''} × {size}", -k * size))
    return tuple(rows)


def _written_values(model: Model) -> list:
    """Every geometric number of the file as written (exact rationals), each object
    once: a file's repeated numbers and directions are read into shared objects
    (:mod:`mobility.validate`), and a tree of 5,000 joints repeats its axes."""
    out: dict = {}
    for j in model.joints:
        for v in (j.point_q, j.axis_q, *(j.axes_q or ())):
            if v is not None:
                for x in v:
                    out[id(x)] = x
    for c in model.contacts:
        for x in (*c.point_q, *c.frame_q[0]):
            out[id(x)] = x
    return list(out.values())


def _point_names(model: Model, L: float | None = None) -> NamedPoints:
    """The named points: joints, contacts, and the origins of the moving bodies
    that have one of their own (the grasped object's, or one written away from
    the world origin); every description names only the points of the members
    it is about (:meth:`NamedPoints.among`). Their tolerances are at the model's
    characteristic length ``L`` (:func:`mobility.mechanism.constraints.scaling`, the
    default), as the rank's are."""
    names = {}
    for j in model.joints:
        if j.point is not None:
            names[j.name] = j.point
    for c in model.contacts:
        names[c.name] = c.point
    moving = [b for b in model.bodies if b.name != model.ground]
    away = np.any(np.array([b.origin for b in moving], dtype=float).reshape(-1, 3) != 0, axis=1).tolist()
    for b, off in zip(moving, away):
        if b.name == model.object or off:
            names[origin_name(b.name)] = b.origin
    return NamedPoints(names, scale=scaling(model)[1] if L is None else L)


def as_model(model: Model | str | os.PathLike) -> Model:
    """``model`` itself, or the file at that path loaded; TypeError otherwise.

    >>> as_model(3)
    Traceback (most recent call last):
    ...
    TypeError: expected a Model or the path of a mechanism file (str or Path), got int
    """
    if isinstance(model, Model):
        return model
    if isinstance(model, (str, os.PathLike)):
        from mobility.format import load_model

        return load_model(model)
    raise TypeError("expected a Model or the path of a mechanism file (str or Path), "
                    f"got {type(model).__name__}")


def analyze(model: Model | str | os.PathLike, exact: bool = False, rtol: float = RTOL,
            finite: bool = False, progress: bool = False, finite_seed: int = 0) -> MobilityResult:
    """Count, rank, dependent constraints, motions and idle freedoms of a model.

    Parameters
    ----------
    model : Model, or the path (str or Path) of a mechanism file to load
        (:func:`mobility.format.load_model`); another type: TypeError.
    exact : bool
        Compute ranks and the dependent equations in exact rational arithmetic
        (sympy ``DomainMatrix``) from the file's values; the floating-point
        rank is computed too and the result says whether they agree.
    rtol : float
        Relative tolerance of the floating-point rank (``σ > rtol·σ_max``), on
        the dimensionless Jacobian.
    finite : bool
        Also bracket the finite mobility (:func:`mobility.mechanism.finite.finite_from_blocks`):
        the result's ``finite`` (JSON key ``finite``).
    progress : bool
        Show a progress bar on stderr (tqdm) when the analysis takes more than
        two seconds.
    finite_seed : int
        Seed of the finite-mobility sampling (the answer must not depend on it).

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
    with collector_paused():
        return _analyze(as_model(model), exact, rtol, finite, progress, finite_seed)


def _analyze(model: Model, exact: bool, rtol: float, finite: bool, progress: bool,
             finite_seed: int) -> MobilityResult:
    """:func:`analyze` of a model."""
    system = build_system(model)
    d = system.d
    freedoms = d * len(model.moving_bodies)
    constraints = len(system.rows)
    blocks, anchor, floating = system.blocks()
    notes: list[str] = []

    rank = 0
    float_total = 0
    exact_total = 0
    block_ranks = []
    dependent_rows: list[int] = []
    dependencies = []
    block_motions = []  # (block, null basis in block columns)
    second = []  # the second-order test of each block
    linear = []  # what the finite-mobility bracket takes of each block
    point_names = _point_names(model, system.L)
    written = _written_values(model)
    step = written_step(written)
    algebraic = any(not isinstance(v, (int, Fraction)) for v in written)
    doubts: dict = {}  # block shape -> its doubt threshold
    fields: set | None = set() if exact else None
    bar = _Bar(progress, len(system.rows))
    with one_thread(system, blocks):  # one BLAS thread for the many small blocks
        batched = {} if exact or finite else one_body_ranks(system, blocks, rtol, step)
        for k, block in enumerate(blocks):
            decided = batched.pop(k, None)
            A = block_jacobian(system, block) if decided is None else decided[0]
            doubt = doubts.get(A.shape)
            if doubt is None:
                doubt = doubts[A.shape] = doubt_threshold(A.shape, step, system.L)
            with threads_for(A):
                if decided is None:
                    r, fac, info, float_info = rank_block(system, block, A, exact, rtol, notes, doubt,
                                                             fields if algebraic else None, bar)
                else:
                    _, r, fac, info = decided
                    float_info = info
                    bar.step(A.shape[0])
                exact_r = exact_sigma = None
                if exact:
                    exact_r = r
                    if r != float_info.rank and float_info.clear:
                        # the numbers as written are exactly another mechanism, a clear-cut σ away:
                        # the floating-point rank is the answer, the exact one is said apart
                        exact_sigma = sigma_at(float_info, r)
                        r, fac, info, float_info = rank_block(system, block, A, False, rtol, notes, doubt)
                if decided is None:  # a batched block has no dependent equation to re-choose
                    sources = [system.rows[k].source for k in block.rows]
                    fac = stable_choice(A, fac, rtol, sources, None if r != exact_r else
                                         (lambda: system.exact_block_rows(block)),
                                         lambda keep: refactor(system, block, A, rtol, doubt, keep))
            float_total += float_info.rank
            exact_total += r if exact_r is None else exact_r
            rank += r
            near = None
            if not info.clear or r != float_info.rank or exact_sigma is not None:
                near = near_pattern(model, [system.rows[k].source for k in block.rows], point_names.scale, doubt)
            block_ranks.append(BlockRank(block.bodies, block.root, len(block.rows), r,
                                         info.smallest_kept, info.largest_dropped, info.gap, info.clear,
                                         float_info.rank, float_info.gap, float_info.clear,
                                         info.doubtful_kept, info.doubtful_dropped, doubt, near,
                                         info.evidence, A.shape[1], _loops(system, block),
                                         exact_r, exact_sigma))
            dep_local = list(fac.dependent)
            if dep_local:
                shares = count_shares(system, block, fac)
                stress = BlockStress(system, block, fac)
                bar.more(len(dep_local))
            for j, i in enumerate(dep_local):
                dependent_rows.append(block.rows[i])
                counted, beyond = shares[j]
                dependencies.append(self_stress(stress, j, point_names, counted, beyond, doubt))
                bar.step()
            block_motions.append((block, motion_basis(system, A, fac.null, rtol)))
            if info.doubtful_dropped and len(block.rows) > r:
                # the first-order space itself is in doubt: a second-order verdict on it would
                # decide what the rank could not
                second.append(SecondOrder(A.shape[1] - r, None, False,
                                          "the rank is not clear-cut, so the second-order test is not run; "
                                          "decide the rank first with --exact or exact geometry"))
            else:
                with threads_for(A):
                    second.append(block_second_order(system, block, A, r, null=(
                        dense_null(fac.null) if len(block.rows) > r else None), stresses=fac.stresses))
            if finite:
                unclear = bool(info.doubtful_dropped or info.doubtful_kept or r != float_info.rank)
                from mobility.mechanism.finite import BlockLinear  # only with --finite

                linear.append(BlockLinear(block, r, not unclear, int(info.doubtful_kept), dense_null(fac.null),
                                          len(block.rows), second[-1]))
    bar.close()
    dependent_rows.sort()
    order = {row: k for k, row in enumerate(dependent_rows)}
    dependencies.sort(key=lambda dep: order[dep.row.index])
    mobility = freedoms - rank
    second_order = _second_order_summary(second, mobility)
    with one_thread(system, blocks):
        motions, idle = free_motions(system, model, blocks, anchor, floating, block_motions, point_names, rtol)
    exact_info = None
    if exact:
        exact_info = _exact_summary(block_ranks, freedoms, constraints, rank, exact_total, float_total)
        exact_info.update({"rounded_inputs": list(model.inexact),
                           "field": " and ".join(sorted(fields)) if fields else "QQ"})
        if exact_info["note"]:
            notes.append(exact_info["note"])
        if model.inexact:
            notes.append("exact rank used rounded values for irrational expressions at: "
                         + ", ".join(model.inexact[:6]) + (" …" if len(model.inexact) > 6 else ""))
    fin = None
    if finite:
        from mobility.mechanism.finite import finite_from_blocks

        fin = finite_from_blocks(model, system, linear, rtol, finite_seed)
    return MobilityResult(
        name=model.name, space=model.space, bodies=len(model.bodies),
        moving_bodies=len(model.moving_bodies), joints=len(model.joints),
        contacts=len(model.contacts), freedoms=freedoms, constraints=constraints,
        count=freedoms - constraints, rank=rank, dependent=constraints - rank, mobility=mobility,
        idle=idle, dependent_constraints=tuple(system.rows[i] for i in dependent_rows),
        dependencies=tuple(dependencies), motions=motions, tally=tally(model),
        blocks=tuple(block_ranks), floating=tuple(tuple(c) for c in floating), rtol=rtol,
        exact=exact_info, notes=tuple(notes), second_order=second_order,
        _model_names=frozenset([b.name for b in model.bodies] + [j.name for j in model.joints]
                               + [c.name for c in model.contacts]),
        finite=fin.to_dict() if fin is not None else None, finite_result=fin,
    )


def finite_mobility(model, rtol: float = RTOL, seed: int = 0) -> FiniteResult:
    """Bracket the finite mobility of a model at its file's configuration,
    block by block (blocks couple only through cut bodies, so the
    configuration set is locally a product and dimensions add). The blocks'
    ranks, null spaces and second-order cones are those of
    :func:`mobility.mechanism.analysis.analyze`, which this runs.

    Blocks without self-stress are regular: their finite mobility is their
    instantaneous one, with no sampling. Blocks with contacts and self-stress are
    not decided beyond first order (their second order needs the surfaces'
    curvature), nor blocks whose rank is not clear-cut: lower bound 0.

    The shaky triad moves instantaneously but is rigid, decided at second order:

    >>> from mobility.check import catalog_path
    >>> f = finite_mobility(catalog_path("planar_shaky_triad"))
    >>> f.instantaneous, f.mobility, f.order, f.shaky
    (1, 0, 2, True)
    """
    return analyze(model, rtol=rtol, finite=True, finite_seed=seed).finite_result


class _Bar:
    """The analysis's progress on stderr (a tqdm bar): equations factorised, then
    dependencies named, shown only when ``show``, stderr is a terminal and the
    analysis has lasted :attr:`DELAY` seconds."""

    DELAY = 2.0

    def __init__(self, show: bool, total: int):
        self._bar = None
        if show and total and sys.stderr.isatty():
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - tqdm is a dependency
                return
            self._bar = tqdm(total=total, desc="mobility: equations", unit=" eq", delay=self.DELAY,
                             leave=False, file=sys.stderr)

    def more(self, n: int) -> None:
        """``n`` more steps to come (the dependencies, once a block's are known)."""
        if self._bar is not None and n:
            self._bar.total += n

    def step(self, n: int = 1) -> None:
        if self._bar is not None:
            self._bar.update(n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _loops(system, block) -> int:
    """The independent loops of a block's bodies (its cyclomatic number): joints and
    contacts beyond a spanning tree of the block's bodies and root. A coupling ties two
    joints' rates and closes no loop of bodies (a tree with mimic joints has none)."""
    edges = {system.rows[k].source for k in block.rows if system.rows[k].kind != "coupling"}
    return max(0, len(edges) - len(block.bodies))


def _exact_summary(blocks, freedoms: int, constraints: int, rank: int, exact_rank: int,
                   float_rank: int) -> dict:
    """The ``exact`` record of ``analyze(exact=True)``: the exact rank of the numbers as
    written, the floating-point rank, and which of them the result's ``rank``,
    ``dependent`` and ``mobility`` follow (``answer``): the exact rank decides a block whose
    floating-point rank is not clear-cut; a clear-cut floating-point rank is kept where the
    exact one differs (the numbers as written are then exactly another mechanism, a
    round-off away from the one they approximate), and ``note`` says so."""
    kept = [b for b in blocks if b.exact_sigma is not None]  # clear-cut float against exact
    decided = [b for b in blocks if b.exact_rank is not None and b.exact_sigma is None
               and b.exact_rank != b.float_rank]
    note = None
    if kept:
        sigma = min(b.exact_sigma for b in kept)
        near = next((f"the {b.near} linkage" for b in kept if b.near), "the special geometry")
        note = (f"exact arithmetic (--exact): the numbers as written are exactly a different mechanism, "
                f"of rank {exact_rank} and mobility {freedoms - exact_rank} (not {rank} and "
                f"{freedoms - rank}): they break {near} by σ = {sigma:.2g}, within floating-point "
                "round-off, so every figure above is the clear-cut floating-point answer. Write the "
                "geometry exactly (rationals such as \"3/5\", or algebraic expressions such as "
                "\"sqrt(3)/2\", \"sin(pi/3)\") to decide the mechanism you meant")
    return {"rank": exact_rank, "float_rank": float_rank, "agrees": exact_rank == float_rank,
            "mobility": freedoms - exact_rank, "dependent": constraints - exact_rank,
            "answer": ("exact" if not kept else "floating point" if not decided else "exact and floating point"),
            "note": note}


def _second_order_summary(blocks, mobility) -> dict:
    """The second-order mobility of the whole system from its blocks' tests."""
    assessed = all(b.assessed for b in blocks)
    lost = sum(b.first - b.second for b in blocks if b.assessed)
    reasons = [b.reason for b in blocks if b.assessed and b.second != b.first or not b.assessed]
    return {"mobility": (mobility - lost) if assessed else None, "assessed": assessed,
            "reasons": reasons}


