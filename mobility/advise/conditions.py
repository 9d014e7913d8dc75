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
   of its value (:func:`mobility.sweeps.with_params`), and for a held DH chain
   file each row's a, α, d and θ (by ε·L or ε rad), the file re-built through
   the loader (:func:`_file_moves`). World-coordinate models
   are assembled by construction (the Jacobian reads only the joints' lines and
   points at the configuration), so a perturbed model is again valid; models
   from DH chains are perturbed through their world-coordinate joints;
2. for each perturbation (of the items of blocks whose rank can rise) the rank of
   the one block holding the moved item is decided again from the moved rows
   alone, against the null space of the block's other rows (:class:`_Base`):
   one that raises the rank belongs to a condition, one that keeps it not;
3. they are grouped by the causes of the dependencies
   (:mod:`mobility.mechanism.causes`), each cause worded as what must stay true,
   and those no cause names form a ``special`` condition;
4. the order at which the motion is lost: the singular value that becomes
   non-zero grows as εᵏ, k fitted from σ at ε, ε/2, ε/4, measured only for the
   perturbations that lowered the mobility (k = 1: the
   self-stress does work on the motion, uᵀ(∂J/∂ε)v ≠ 0 [S §IV.2; PC]).

For a 4R loop Bennett's condition [B; Ba] is checked from the common normals
(:func:`mobility.advise.condition_words.bennett_condition`):
a₁ = a₃, a₂ = a₄, α₁ = α₃, α₂ = α₄, offsets dᵢ = 0, a₁/sin α₁ = a₂/sin α₂.

References
----------
.. [B] G. T. Bennett, "A new mechanism", Engineering 76 (1903) 777–778.
.. [Ba] J. E. Baker, "The Bennett, Goldberg and Myard linkages — in perspective",
   Mech. Mach. Theory 14 (1979) 239–253.
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., Johns
   Hopkins 2013, §2.4–2.5 (the SVD, null spaces and the rank of a stacked matrix).
.. [PC] S. Pellegrino, C. R. Calladine, "Matrix analysis of statically and
   kinematically indeterminate frameworks", Int. J. Solids Struct. 22 (1986) 409–428.
.. [S] G. W. Stewart, J.-G. Sun, *Matrix Perturbation Theory*, Academic Press
   1990, §IV.2 (perturbation of singular values).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from mobility.advise.condition_words import (Condition, Perturbation, bennett_condition, condition,
                                             conditions_lines, worded)
from mobility.advise.perturb import EPSILON, contact_moves, joint_moves, with_item
from mobility.errors import InputError
from mobility.linalg import blas_threads
from mobility.mechanism.analysis import MobilityResult, analyze
from mobility.mechanism.block_rank import block_jacobian
from mobility.mechanism.constraints import build_system, scaling
from mobility.model import Joint, Model
from mobility.words import join_names

__all__ = ["Condition", "Perturbation", "geometric_conditions", "conditions_lines", "EPSILON",
           "bennett_condition"]

#: the ε fractions at which the new singular value is measured for the order
ORDER_STEPS = (1.0, 0.5, 0.25)
#: causes no geometry removes: counting, and two balls between two bodies (always a revolute)
_STRUCTURAL = ("count", "spherical_pair")


class _Base:
    """What a perturbation is measured against: the unperturbed model's analysis
    ``before``, its ``scale`` (c0, L), its constraint system's ``blocks`` and
    rows' ``sources``.

    A perturbation of one joint or contact changes only its rows R of one block
    A. With A_O the other rows and Q an orthonormal basis of their null space,
    rank [A_O; A'_R] = rank A_O + rank A'_R Q (the rows of A'_R count by what
    they constrain of the motions the others leave, [GVL §2.5]); Q is null(A)
    with A⁺e for each e on R in the range of A (no self-stress loads it), from
    one SVD of A. So a
    perturbation costs a product of |R| rows, not a block's SVD. A rebuilt
    model (a parameter changed) takes R = every row of the block: Q = I."""

    def __init__(self, model: Model, before: MobilityResult):
        self.model, self.before = model, before
        self.scale = scaling(model)
        self.system = build_system(model, self.scale)
        self.blocks = tuple(self.system.blocks()[0])
        self.sources = tuple(r.source for r in self.system.rows)
        self.coupled = {x for cp in model.extra.get("couplings", ()) for x in (cp.follower, cp.leader)}
        self._svd: dict = {}
        self._others: dict = {}

    def deficient(self) -> tuple:
        """The indices of the blocks whose rank can rise."""
        return tuple(k for k, b in enumerate(self.before.blocks) if b.rank < min(b.rows, b.columns))

    def _block(self, k: int):
        """(A, U, σ, Vᵀ, tol) of block k: its Jacobian, its SVD and the rank threshold
        rtol·σ_max of :func:`mobility.linalg.numeric_rank`; None for a sparse block."""
        if k not in self._svd:
            A = block_jacobian(self.system, self.blocks[k])
            if not isinstance(A, np.ndarray):
                self._svd[k] = None
            else:
                U, S, Vt = np.linalg.svd(A)
                self._svd[k] = (A, U, S, Vt, self.before.rtol * max(float(S[0]) if len(S) else 0.0, 1e-300))
        return self._svd[k]

    def _null_of_others(self, k: int, member):
        """(R, Q, rank A_R Q) of block k for ``member``'s rows R (all the block's rows
        when ``member`` is None): see the class doc."""
        key = (k, member)
        if key not in self._others:
            A, U, S, Vt, tol = self._block(k)
            rows = self.blocks[k].rows
            R = [i for i, r in enumerate(rows) if member is None or self.sources[r] == member]
            r = int(np.sum(S > tol))
            if len(R) == len(rows):
                Q = np.eye(A.shape[1])
            else:
                # A x = e with e on R and in the range of A (no self-stress load it): c ⟂ U[R, r:]
                _, sn, cn = np.linalg.svd(U[R, r:].T, full_matrices=True)
                c = cn[int(np.sum(sn > self.before.rtol)):].T
                X = Vt[:r].T @ ((U[R, :r] / S[:r]).T @ c)  # A⁺ e
                ux, sx, _ = np.linalg.svd(X, full_matrices=False)
                keep = sx > self.before.rtol * max(float(sx[0]) if len(sx) else 0.0, 1e-300)
                Q = np.hstack([Vt[r:].T, ux[:, keep]])
            self._others[key] = (R, Q, _rank(A[R] @ Q, tol))
        return self._others[key]

    def change(self, model: Model, touched, member=None) -> tuple:
        """(rank rise, σ) of a perturbed ``model``: the rise of the rank summed over
        the ``touched`` blocks (a perturbation moves no body from one block to
        another), each decided as :func:`mobility.mechanism.analysis.analyze`
        decides it (σ > rtol·σ_max, :func:`mobility.linalg.numeric_rank`); σ the
        largest over them of the first new singular value of A'_R Q relative to
        A's largest (zero before). ``member``: the one joint or contact moved
        (None: any row may have changed). On the unperturbed model's scale: axes
        through one point have no length of their own, a shift would set L. The
        rise is None when the rows are not the unperturbed model's (a parameter
        rebuilt the file otherwise) or a block is sparse (too big for a dense
        SVD): the caller re-analyses the whole model, σ is then 0."""
        if member in self.coupled:
            member = None  # a coupling's row reads the joint too
        if member is None:
            system = build_system(model, self.scale)
            if tuple(r.source for r in system.rows) != self.sources:
                return None, 0.0
        else:  # the moved item's rows alone, in the block's columns
            item = model.joints_by_name.get(member) or model.contacts_by_name[member]
            alone = (replace(model, joints=(item,), contacts=(), extra={}) if isinstance(item, Joint) else
                     replace(model, joints=(), contacts=(item,), extra={}))
            system = build_system(alone, self.scale)
        rise, best = 0, 0.0
        for k in touched:
            got = self._block(k)
            if got is None:
                return None, 0.0
            R, Q, was = self._null_of_others(k, member)
            block = self.blocks[k]
            new = system.block_matrix(block if member is None else
                                      replace(block, rows=tuple(range(len(system.rows)))))
            if member is None:
                new = new[R]
            s = np.linalg.svd(new @ Q, compute_uv=False)
            rise += _rank(None, got[4], s) - was
            if len(s) > was:
                best = max(best, float(s[was] / got[2][0]))
        return rise, best


def _rank(M, tol: float, s=None) -> int:
    """The number of singular values of M (or ``s``) above ``tol``."""
    s = np.linalg.svd(M, compute_uv=False) if s is None else s
    return int(np.sum(s > tol))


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


def _found(member, kind, build, base: _Base, touched, item=None):
    """The :class:`Perturbation` of ``build(ε)`` when it lowers the mobility, else
    None: only the ``touched`` blocks' ranks are decided again (``item``: the one
    joint or contact moved, None when the model was rebuilt)
    (:meth:`_Base.change`), and σ is measured at ε/2 and ε/4 for the order fit
    only when the mobility dropped."""
    before = base.before
    try:
        moved = build(EPSILON)
    except InputError:  # a parameter value the file cannot be built at is no answer
        return None
    rise, sigma = base.change(moved, touched, item)
    if rise is None:
        rise = before.mobility - analyze(moved).mobility
    if rise <= 0:
        return None
    sig = [sigma]
    for f in ORDER_STEPS[1:]:
        try:
            sig.append(base.change(build(EPSILON * f), touched, item)[1])
        except InputError:  # as above
            sig.append(0.0)
    order, slope = _order(sig)
    return Perturbation(member, kind, before.rank + rise, before.mobility - rise, before.dependent - rise,
                        order, slope)


def _broken(p: Perturbation, build, before: MobilityResult) -> Perturbation:
    """``p`` with ``broken`` filled in from the whole re-analysis of ``build(ε)``:
    the kinds of cause of which fewer dependencies remain."""
    was, now = _kinds(before), _kinds(analyze(build(EPSILON)))
    return replace(p, broken=tuple(k for k in was if now.get(k, 0) < was[k]))


def _kinds(result: MobilityResult) -> dict:
    """How many dependencies have each geometric kind of cause."""
    out: dict = {}
    for dep in result.dependencies:
        for k in {c.kind for c in dep.causes if c.kind not in _STRUCTURAL}:
            out[k] = out.get(k, 0) + 1
    return out


def _file_moves(model: Model, L: float) -> list:
    """(member, kind, function of ε giving the model re-built from its file with one
    value changed) for each value of the model's file the loader reads again:
    ``param`` for each number-valued ``params`` entry (changed by ε of its value,
    :func:`mobility.sweeps.with_params`), ``dh`` for each DH row's a, α, d and θ
    of a held chain file (``chains:`` with ``hold``, no ``closures``: a moved
    chain no longer meets a closure, which the loader refuses), a length changed
    by ε·L and an angle by ε rad, member ``JOINT.a`` (the row's joint). Values
    written as expressions of params follow them. None for a model without a
    readable YAML or JSON file."""
    import copy
    import json
    from pathlib import Path

    from mobility.documents import read_document, read_text
    from mobility.format import loads_model
    from mobility.literals import NumberError, parse_number
    from mobility.sweeps import with_params

    path = Path(model.file)
    try:
        if not path.is_file() or path.suffix.lower() not in (".yaml", ".yml", ".json"):
            return []
        text = read_text(path, str(path))
        doc = read_document(text, str(path))
    except (InputError, OSError):  # no readable file: there are no values to change
        return []
    if not isinstance(doc, dict):
        return []

    def number(raw):
        try:
            return float(parse_number(raw).value)
        except (NumberError, TypeError, ValueError):
            return None  # an expression of params: it follows them

    out: list[tuple[str, str, Callable]] = []
    params = doc.get("params")
    for name, raw in (params.items() if isinstance(params, dict) else ()):
        v = number(raw)
        if v is not None:
            def build(eps, name=name, v=v, step=abs(v) if v else 1.0):
                return with_params(text, str(path), path.parent, {name: v + eps * step})
            out.append((f"params.{name}", "param", build))
    chains = doc.get("chains")
    if isinstance(chains, list) and doc.get("hold") and not doc.get("closures"):
        for c, chain in enumerate(chains):
            for i, row in enumerate(chain.get("rows") or ()):
                joint = row.get("name", f"{chain.get('name', f'chain{c + 1}')}_J{i + 1}")
                for key, step in (("a", L), ("alpha", 1.0), ("d", L), ("theta", 1.0)):
                    v = number(row.get(key, 0))
                    if v is None:
                        continue

                    def rebuild(eps, c=c, i=i, key=key, v=v, step=step):
                        moved = copy.deepcopy(doc)
                        moved["chains"][c]["rows"][i][key] = v + eps * step
                        # JSON is YAML: the safe reader and every check of the file run on it
                        return loads_model(json.dumps(moved, default=str), file=str(path), base_dir=path.parent)
                    out.append((f"{joint}.{key}", "dh", rebuild))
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

    >>> from mobility.check import catalog_path
    >>> from mobility.format import load_model
    >>> door = load_model(catalog_path("door_two_hinges"))
    >>> [(c.kind, c.members, c.mobility) for c in geometric_conditions(door)]
    [('coaxial', ('lower', 'upper'), (1, 0))]
    """
    before = analyze(model) if result is None else result
    if before.dependent == 0 or before.mobility == 0:
        return ()
    rng = np.random.default_rng(seed)
    base = _Base(model, before)
    L = base.scale[1]
    found: list[Perturbation] = []
    builds: dict = {}
    # only the joints and contacts of blocks whose rank can rise (the rest are independent);
    # a joint's or contact's rows lie in one block, the only one its perturbation touches
    where = {base.sources[i]: k for k in base.deficient() for i in base.blocks[k].rows}
    items = [(j, joint_moves(j, rng, model.planar)) for j in model.joints if j.name in where]
    items += [(c, contact_moves(c, rng, model.planar)) for c in model.contacts if c.name in where]
    with blas_threads(0):  # many small SVDs: one BLAS thread each (mobility.linalg)
        for j, moves in items:
            for kind, move in moves:
                def build(eps, move=move):
                    return with_item(model, move(eps, L))
                p = _found(j.name, kind, build, base, (where[j.name],), j.name)
                if p is not None:
                    found.append(p)
                    builds[p.member, p.kind] = build
    rebuilt: dict = {"param": [], "dh": []}
    every = tuple(range(len(base.blocks)))  # a value of the file may move any joint
    for name, kind, build in _file_moves(model, L):
        p = _found(name, kind, build, base, every)
        if p is not None:
            rebuilt[kind].append(p)
    out = _grouped(model, before, found, L, builds)
    for kind, ps in rebuilt.items():
        if ps:
            what = "parameters" if kind == "param" else "DH values"
            out.append(condition(kind, tuple(p.member for p in ps), ps, before,
                                 f"the {what} {join_names(p.member for p in ps)} must keep their values", (), L))
    return tuple(out)


def _grouped(model: Model, before: MobilityResult, found: list, L: float, builds: dict) -> list:
    """The perturbations grouped by the causes of the dependencies (first
    occurrence of each cause), then those no cause names. ``builds``: the
    function of ε of each perturbation (by member and kind), for the kinds of
    cause it removed (:func:`_broken`), which only a perturbation no cause names
    needs."""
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
    for i, p in enumerate(found):
        keys = [k for k, (c, _, _) in causes.items() if p.member in c.members]
        if not keys:
            found[i] = p = _broken(p, builds[p.member, p.kind], before)
            keys = [k for k, (c, _, _) in causes.items() if c.kind in (p.broken or ())][:1]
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
        c = worded(model, cause.kind, tuple(m for m in members if m in cause.members), ps, before,
                    tuple(explains), L, carried, tuple(m for m in members if m not in cause.members))
        out.append(c)
    rest = tuple(dict.fromkeys(p.member for p in found if p.member not in named))
    if rest:
        out.append(worded(model, "special", rest, [p for p in found if p.member in rest], before,
                           tuple(dep.row.label() for dep in before.dependencies), L, [], ()))
    out.sort(key=lambda c: -len(c.explains))
    return out
