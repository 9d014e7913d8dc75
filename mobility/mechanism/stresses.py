"""Self-stresses: each dependent equation of a block as a
:class:`Dependency` (the named equations it repeats, the wrench each group of
sources carries around the loop, in words, and its causes), the count share of
each dependency (:func:`count_shares`: the count per part of the block that
carries self-stress), and the grouping of dependencies that repeat one pattern
(:func:`dependency_patterns`).

References
----------
.. [PT] S. Pellegrino, C. R. Calladine, "Matrix analysis of statically and
   kinematically indeterminate frameworks", Int. J. Solids Struct. 22 (1986):
   states of self-stress as the left null space.
.. [Oxley] J. Oxley, *Matroid Theory*, 2nd ed., Oxford 2011, §4.2 (connected
   components from the circuits of a basis).
"""
from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass

import numpy as np

from mobility.mechanism.causes import causes_of, count_cause
from mobility.mechanism.constraints import ConstraintRow, ConstraintSystem
from mobility.plain import json_vector
from mobility.screws import wrench_screw
from mobility.words import describe_wrench

__all__ = ["Dependency", "dependency_patterns", "count_shares", "BlockStress", "self_stress"]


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


_TOKEN = re.compile(r"([\w.\-]+)")


_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$", re.IGNORECASE)


def _pattern_key(dep: Dependency, names, texts: dict) -> tuple:
    """What a dependency looks like with its names and numbers taken out: the
    dependent component, the components of the equations it repeats, and the
    words of what is carried and why (as :mod:`mobility.mechanism.causes` and
    :mod:`mobility.screws` wrote them); in the equations, each joint or
    contact name replaced by its order of first appearance, in the words every
    name by ``<>`` and every number by ``#``. The
    same cause in another loop of the same shape gives the same key. ``texts``: the
    words already so rewritten (the same sentence recurs in every loop of a comb)."""
    seen: dict = {}

    def name(n: str) -> str:
        return seen.setdefault(n, f"<{len(seen)}>")

    def text(t: str) -> str:
        got = texts.get(t)
        if got is None:
            got = texts[t] = _pattern_text(t, names)
        return got

    return (dep.row.kind, name(dep.row.source), dep.row.component,
            tuple((name(r.source), r.component) for r, _ in dep.repeats),
            tuple((tuple(name(x) for x in srcs), text(words)) for srcs, _, words in dep.carried),
            tuple((c.kind, text(c.text)) for c in dep.causes))


def _pattern_text(t: str, names) -> str:
    """Words with every name (of ``names``) as ``<>`` and every number as ``#``."""
    parts = _TOKEN.split(t)
    for k in range(1, len(parts), 2):
        tok = parts[k]
        if tok in names:  # in words, any name (their order follows the points')
            parts[k] = "<>"
        elif _NUMBER.match(tok):
            parts[k] = "#"
    return "".join(parts)


def dependency_patterns(dependencies, names) -> list:
    """Group dependencies that repeat one pattern (:func:`_pattern_key`):
    ``[(first, members)]`` in order of first appearance, ``members`` all of the
    group's dependencies (``first`` included) in order. ``names``: the model's
    joint, contact and body names.

    Two doors, each on two hinges with one axis: the same five dependencies twice.

    >>> from mobility.format import loads_model
    >>> from mobility.mechanism.analysis import analyze
    >>> doors = loads_model('''
    ... bodies: [ground, d1, d2]
    ... joints:
    ...   - {name: top1, type: R, bodies: [ground, d1], point: [0, 0, 2], axis: [0, 0, 1]}
    ...   - {name: bottom1, type: R, bodies: [ground, d1], point: [0, 0, 0], axis: [0, 0, 1]}
    ...   - {name: top2, type: R, bodies: [ground, d2], point: [3, 0, 2], axis: [0, 0, 1]}
    ...   - {name: bottom2, type: R, bodies: [ground, d2], point: [3, 0, 0], axis: [0, 0, 1]}
    ... ''')
    >>> r = analyze(doors)
    >>> [(first.row.label(), [m.row.source for m in members]) for first, members in r.patterns()][:2]
    [('bottom1 force along x', ['bottom1', 'bottom2']), ('bottom1 force along y', ['bottom1', 'bottom2'])]
    >>> len(r.patterns()), r.dependent
    (5, 10)
    """
    groups: dict = {}
    texts: dict = {}
    for dep in dependencies:
        groups.setdefault(_pattern_key(dep, names, texts), []).append(dep)
    return [(members[0], members) for members in groups.values()]


def count_shares(system, block, fac) -> list:
    """For each dependency of a block (``fac.dependent`` order): its count cause
    (:func:`mobility.mechanism.causes.count_cause`, or None) and how many dependencies
    of its part lie beyond the count.

    Counting is done per part of the block that carries self-stress, each part's
    equations against its own freedoms, so that identical loops get identical words.
    The parts: rows are joined when they lie on one circuit (the rows of one
    dependency's self-stress), and with the bodies they touch; so two loops joined only
    by an equation that carries no stress (a coupling of their drivers) are two parts,
    and two loops sharing a body one. Circuits of a basis give the matroid's connected
    components, which do not depend on the basis [Oxley, Matroid Theory, §4.2]. A
    part's equations are every row of the block that touches only its bodies (the
    part's stressed rows and the others among them); its freedoms are those bodies'.
    The block's own count, m − n, still bounds its dependencies from below; a part
    over-counted by itself is forced whatever the geometry, the others come from it."""
    dep = list(fac.dependent)
    if not dep:
        return []
    d = system.d
    inside = set(block.bodies)
    bodies_of = [system.row_bodies(k) & inside for k in block.rows]
    # the nodes: the block's bodies, and each row that touches none of them (it joins only
    # the circuits it is on)
    node: dict = {b: n for n, b in enumerate(block.bodies)}
    row_node = [None if bs else node.setdefault(("row", k), len(node)) for k, bs in enumerate(bodies_of)]
    parent = list(range(len(node)))

    def find(x: int) -> int:
        root = x
        while parent[root] != root:
            root = parent[root]
        while x != root:  # path compression
            parent[x], x = root, parent[x]
        return root

    jj, tt, _ = _support(np.asarray(fac.coefficients, dtype=float), 1e-9)
    cut = np.searchsorted(jj, np.arange(len(dep) + 1)).tolist()
    keep = fac.keep
    heads = []  # each dependency's first node: its circuit's rows and their bodies are one part
    for j, i in enumerate(dep):
        nodes: dict = {}
        for k in [i] + [keep[t] for t in tt[cut[j]:cut[j + 1]].tolist()]:
            if row_node[k] is not None:
                nodes[row_node[k]] = None
            else:
                for b in bodies_of[k]:
                    nodes[node[b]] = None
        it = iter(nodes)
        head = find(next(it))
        for n in it:
            r = find(n)
            if r != head:
                parent[r] = head
        heads.append(head)
    part_of = [find(h) for h in heads]
    parts = set(part_of)
    freedoms = Counter(find(node[b]) for b in block.bodies)
    equations: Counter = Counter()
    members: dict = {p: {} for p in parts}
    for k, bs in enumerate(bodies_of):
        ps = {find(node[b]) for b in bs}
        if len(ps) == 1 and (p := next(iter(ps))) in parts:
            equations[p] += 1
            members[p][system.rows[block.rows[k]].source] = None
    ndep = Counter(part_of)
    cause = {p: count_cause(equations[p], d * freedoms[p], ndep[p], members[p]) for p in parts}
    return [(cause[p], ndep[p] - max(0, equations[p] - d * freedoms[p])) for p in part_of]


def _support(X: np.ndarray, rel: float, rows: int = 256) -> tuple:
    """(j, k, big) of the coefficients X[j, k] (a dependency's on the kept rows) above
    ``rel`` times big[j] = max(1, max_k |X[j, k]|), by j then k; a few rows of X at a time
    (a comb of 1,600 cranks has 1,599 × 4,805 coefficients, a dozen of them nonzero a row)."""
    if X.shape[1] == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.ones(X.shape[0])
    if X.shape[0] <= rows:
        ax = np.abs(X)
        big = np.maximum(1.0, ax.max(axis=1))
        j, k = np.nonzero(ax > rel * big[:, None])
        return j, k, big
    js, ks, bigs = [], [], []
    for s0 in range(0, X.shape[0], rows):
        j, k, big = _support(X[s0:s0 + rows], rel, rows)
        js.append(j + s0)
        ks.append(k)
        bigs.append(big)
    return np.concatenate(js), np.concatenate(ks), np.concatenate(bigs)


class BlockStress:
    """What the self-stresses of one block share: its rows, their sources and
    wrenches, (only when a contact pattern is looked for) each contact's
    constraint wrenches in world units, and, from the block's factorisation
    ``fac`` (:func:`mobility.linalg.factor_rows`), what every dependency repeats and
    carries (:meth:`carried`), worked out for all of them at once."""

    def __init__(self, system: ConstraintSystem, block, fac=None):
        self.system, self.block, self.fac = system, block, fac
        self.rows = [system.rows[k] for k in block.rows]
        self.W = system.W[list(block.rows)]
        self._row_wrenches: dict | None = None
        self._carried: list | None = None
        self._among: dict = {}  # sources -> the named points they may name

    def row_wrenches(self) -> dict:
        if self._row_wrenches is None:
            self._row_wrenches = {}
            for row, w in zip(self.rows, self.W):
                if row.kind == "contact":
                    self._row_wrenches.setdefault(row.source, []).append(self.system.unscale_wrench(w))
        return self._row_wrenches

    def among(self, point_names, sources: tuple):
        """``point_names.among(sources)``, made once for each group of sources (a comb's
        first two cranks carry a wrench in every one of its dependencies)."""
        key = (id(point_names), sources)
        view = self._among.get(key)
        if view is None:
            view = self._among[key] = point_names.among(sources)
        return view

    def carried(self, doubt: float) -> list:
        """For each dependency j of ``fac`` (``fac.dependent`` order): ``(repeats, groups)``,
        the ``(row, coefficient)`` pairs it repeats and the ``(sources, unit wrench)``
        groups its self-stress carries (:func:`_carried`), computed once for the block."""
        if self._carried is None:
            self._carried = _carried(self, doubt)
        return self._carried


def _carried(bs: BlockStress, doubt: float) -> list:
    """What each self-stress of a block repeats and carries, all dependencies at once.

    The self-stress of dependent row i is λ_i = 1, λ_keep = −x (x its coefficients on
    the kept rows, ``a_i = Σ x_k a_k``) [PT]: a left null vector of the block. It repeats
    the kept rows whose |x_k| exceeds 10⁻⁹ of max(1, max|x|); the wrench each source carries
    is the λ-weighted sum of its equations' wrenches (λ below 10⁻¹² of that dropped, the
    terms added in row order), in world units, and sources come in order of their first
    equation. Sources carrying one wrench are listed once: w_b is alike w_a when w_b off
    the line of the unit u_a is within the block's doubt threshold (the rank's own
    tolerance rule, on the dimensionless wrenches the rank was decided on), each source
    joining the first group whose first member it is alike; a group carries its first
    member's unit wrench (world units)."""
    system, rows, fac = bs.system, bs.rows, bs.fac
    X = np.asarray(fac.coefficients, dtype=float)
    nd = len(fac.dependent)
    if nd == 0:
        return []
    keep = np.asarray(fac.keep, dtype=np.int64)
    dep = np.asarray(fac.dependent, dtype=np.int64)
    # the λ of every dependency on its rows (coefficients above 1e-12 of its largest); what
    # each dependency repeats: the kept rows of coefficient above 1e-9 of its largest
    jn, kn, big = _support(X, 1e-12)
    x = X[jn, kn]
    rep = np.abs(x) > 1e-9 * big[jn]
    jr = jn[rep]
    vals = x[rep].tolist()
    repeated = [rows[k] for k in keep[kn[rep]].tolist()]
    cut = np.searchsorted(jr, np.arange(nd + 1)).tolist()
    repeats = [tuple(zip(repeated[cut[j]:cut[j + 1]], vals[cut[j]:cut[j + 1]])) for j in range(nd)]
    dj = np.concatenate([jn, np.arange(nd)])
    di = np.concatenate([keep[kn], dep])
    lam = np.concatenate([-x, np.ones(nd)])
    order = np.lexsort((di, dj))
    dj, di, lam = dj[order], di[order], lam[order]
    # the sources: the terms of one (dependency, source) together, rows ascending, then the
    # groups ordered by each one's first row within its dependency (already so when each
    # source's rows are consecutive in the block, as a joint's are)
    codes: dict = {}
    src_code = np.array([codes.setdefault(r.source, len(codes)) for r in rows], dtype=np.int64)
    sc = src_code[di]
    together = bool(np.all(src_code[1:] >= src_code[:-1]))
    if not together:
        by = np.lexsort((di, sc, dj))
        dj, di, lam, sc = dj[by], di[by], lam[by], sc[by]
    first = np.ones(len(dj), dtype=bool)
    first[1:] = (dj[1:] != dj[:-1]) | (sc[1:] != sc[:-1])
    starts = np.flatnonzero(first)
    terms = bs.W[di] * lam[:, None]
    # a running sum from zero in row order, one step for the k-th term of every (dependency,
    # source) (a source has a few equations; np.add.reduceat would add in another order)
    seg = np.cumsum(first) - 1
    pos = np.arange(len(dj)) - starts[seg]
    sums = np.zeros((len(starts), system.d))
    for k in range(int(pos.max()) + 1):
        at = pos == k
        sums[seg[at]] += terms[at]
    slot_dep, slot_src = dj[starts], sc[starts]
    if not together:
        so = np.lexsort((di[starts], slot_dep))
        sums, slot_dep, slot_src = sums[so], slot_dep[so], slot_src[so]
    # alike and live are judged on the dimensionless wrenches (forces, and moments about the
    # centroid over L, as the rank is): in world units a millimetre mechanism's moments are a
    # thousandth of its forces, and parallel forces a tenth of its size apart looked alike
    sn = np.sqrt(np.einsum("ij,ij->i", sums, sums))
    live = sn >= 1e-12
    sums, sn, slot_dep, slot_src = sums[live], sn[live], slot_dep[live], slot_src[live]
    world = system.unscale_wrench(sums)
    U = world / np.sqrt(np.einsum("ij,ij->i", world, world))[:, None]
    Us = sums / sn[:, None]
    names = list(codes)
    bounds = np.searchsorted(slot_dep, np.arange(nd + 1))
    count = (bounds[1:] - bounds[:-1]).tolist()
    tol = max(1e-7, doubt)
    by_size: dict = {}
    for j, c in enumerate(count):
        by_size.setdefault(c, []).append(j)
    alike_of: dict = {}  # dependency -> its alike matrix (a list of rows)
    for c, js in by_size.items():
        if c < 2:
            continue
        step = max(1, 200_000 // (c * c))  # dependencies at a time: the pairs' arrays stay small
        for c0 in range(0, len(js), step):
            part = js[c0:c0 + step]
            at = bounds[part][:, None] + np.arange(c)[None, :]  # (dependencies, c) slots
            alike_of.update(zip(part, _alike(Us[at], sums[at], sn[at], tol).tolist()))
    src_l = slot_src.tolist()
    out = []
    for j in range(nd):
        b0 = int(bounds[j])
        alike = alike_of.get(j)
        groups: list = []  # (sources, the first member's slot within the dependency)
        for t in range(count[j]):
            for g in groups:
                if alike[g[1]][t]:
                    g[0].append(names[src_l[b0 + t]])
                    break
            else:
                groups.append(([names[src_l[b0 + t]]], t))
        out.append((repeats[j], [(tuple(srcs), U[b0 + t]) for srcs, t in groups]))
    return out


def _alike(Us: np.ndarray, Ws: np.ndarray, ns: np.ndarray, tol: float) -> np.ndarray:
    """For dependencies of c live sources each (unit wrenches ``Us``, wrenches ``Ws`` and
    their norms ``ns``, one row a dependency): alike[j, a, b], w_b off the line of u_a by at
    most ``tol`` of max(1, |w_b|) (:func:`_carried`'s rule)."""
    # off[a, b] = w_b − (u_a·w_b) u_a, per dependency
    proj = np.einsum("jak,jbk->jab", Us, Ws)
    off = Ws[:, None, :, :] - proj[:, :, :, None] * Us[:, :, None, :]
    return np.sqrt(np.einsum("jabk,jabk->jab", off, off)) <= tol * np.maximum(1.0, ns)[:, None, :]


def self_stress(bs: BlockStress, j: int, point_names, counted=None, beyond=1,
                doubt=1e-7) -> Dependency:
    """The self-stress of the j-th dependent row of a block (``bs.fac.dependent[j]``):
    what it repeats and carries (:meth:`BlockStress.carried`), the carried wrenches in
    words, and its causes: ``counted`` (the block's count cause, or None) and, when the
    block has dependencies ``beyond`` the count, the geometric causes checked against
    the carried wrenches."""
    system = bs.system
    repeats, groups = bs.carried(doubt)[j]
    screws = [wrench_screw(w) for _, w in groups]
    near = (system.c0, system.L)
    carried_out = tuple((srcs, w, describe_wrench(w, point_names=bs.among(point_names, srcs),
                                                  planar=system.planar, screw=sc, near=near))
                        for (srcs, w), sc in zip(groups, screws))
    causes = [] if counted is None else [counted]
    if beyond > 0 or counted is None:
        causes += causes_of(system.model, list(groups), point_names,
                            row_wrenches=bs.row_wrenches(), tol=doubt, screws=screws, near=near)
    return Dependency(bs.rows[bs.fac.dependent[j]], repeats, carried_out, tuple(causes))
