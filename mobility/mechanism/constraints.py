"""The constraint Jacobian of a model: its named rows, its sparse assembly, and
its blocks.

Each joint and contact contributes named constraint wrenches w (joints from
:mod:`mobility.joints`, contacts from :mod:`mobility.contact_models`); a row is the
equation ``wᵀ (t_second − t_first) = 0`` on the twists of its two bodies
(joint: child minus parent; contact: object minus hand), all twists at one
reference point. The Jacobian has one block of 6 (planar 3) columns per moving
body, in file order; ground has none.

Floating-point rows are built in dimensionless coordinates: points centred on
the centroid ``c0`` of the file's points and divided by the characteristic
length ``L`` (the largest distance from ``c0``), so the tolerance does not
depend on units. Exact rows are built from the file's rationals, unscaled.

Blocks: constraints only couple bodies within a biconnected component of the
body graph; in relative twists (each body's twist relative to its block's root
body) the Jacobian is block diagonal, so ranks and null spaces add over blocks
[Gross & Yellen, *Graph Theory*, §4.4; the change of variables is triangular].
A tree's blocks are one body each: their Jacobians are stacked and their ranks
decided together (:func:`one_body_ranks`, one batched SVD a shape).
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from fractions import Fraction

from typing import TYPE_CHECKING

import numpy as np

from mobility.vectors import cross3
if TYPE_CHECKING:  # networkx and scipy.sparse are imported where used: the CLI starts faster
    import networkx as nx
    import scipy.sparse as sp

import mobility.contact_models as contact_models
from mobility.joints import JOINT_TYPES, joint_freedoms, joint_rows, project_planar, unit_float
from mobility.linalg import RowFactorization, stacked_ranks
from mobility.model import Model
from mobility.tolerances import doubt_threshold

__all__ = ["ConstraintRow", "Block", "ConstraintSystem", "build_system", "scaling", "joint_geometry",
           "connected_components", "biconnected_components", "one_body_ranks", "BATCH_BLOCKS"]


@dataclass(frozen=True)
class ConstraintRow:
    """One constraint equation: ``source`` (joint or contact name) and its
    ``component`` (e.g. ``"force along z"``), between ``first`` and ``second``."""

    index: int
    source: str
    kind: str  # "joint", "coupling" or "contact"
    component: str
    first: str
    second: str

    def label(self) -> str:
        return f"{self.source} {self.component}"

    def to_dict(self) -> dict:
        return {"source": self.source, "component": self.component}


@dataclass(frozen=True)
class Block:
    """A biconnected block: ``rows`` (indices, file order), ``root`` body held
    still, ``bodies`` the other bodies (their columns, file order)."""

    rows: tuple
    root: str
    bodies: tuple


def scaling(model: Model):
    """(c0, L): the centroid of the file's points and the characteristic length."""
    pts = model.points()
    if len(pts) == 0:
        return np.zeros(3), 1.0
    c0 = pts.mean(axis=0)
    L = float(np.max(np.linalg.norm(pts - c0, axis=1)))
    if not np.isfinite(L) or L <= 1e-300:
        L = 1.0
    return c0, L


def _scaled(v, c0, L):
    """(v − c0) / L as a tuple of floats (the same IEEE operations as the array's)."""
    return None if v is None else tuple((float(x) - float(c)) / float(L) for x, c in zip(v, c0))


def joint_geometry(j, c0=None, L=None, exact=False):
    """(P, a, axes, h) of a joint: floats in scaled coordinates, or exact."""
    if exact:
        zero = (Fraction(0),) * 3
        P = j.point_q if j.point_q is not None else zero
        return P, j.axis_q, j.axes_q, j.pitch_q
    P = _scaled(j.point, c0, L) if j.point is not None else _scaled(c0, c0, L)
    a = None if j.axis is None else tuple(float(x) for x in j.axis)
    axes = None if j.axes is None else tuple(tuple(float(x) for x in ax) for ax in j.axes)
    return P, a, axes, j.pitch / L


def contact_rows(c, planar, c0=None, L=None, exact=False):
    """The named rows of one contact: the columns of G̃_i its model keeps."""
    if exact:
        P, cols = c.point_q, c.frame_q
    else:
        P = _scaled(c.point, c0, L)
        cols = tuple(tuple(float(x) for x in c.frame[:, k]) for k in range(3))
    wr = contact_models.contact_wrenches(P, cols, planar=planar)
    names = contact_models.component_names(c.model, planar)
    return [(n, wr[k]) for n, k in zip(names, contact_models.selected(c.model, planar))]


def _exact_entry(x):
    """A Fraction, or a sympy algebraic number (inputs like ``sqrt(2)/2``)."""
    if isinstance(x, Fraction):
        return x  # Fraction(x) would build a copy
    if isinstance(x, int):
        return Fraction(x)
    return x


class ConstraintSystem:
    """The named constraint rows of a model and their matrices.

    Attributes
    ----------
    rows : list[ConstraintRow]
        In file order: joints (constraints, then locks), then contacts.
    W : (m, d) float
        Each row's wrench in scaled coordinates (d = 6, planar 3).
    columns : tuple[str]
        Moving bodies, file order; body k owns columns ``d*k : d*(k+1)``.
    c0, L : the scaling.
    """

    def __init__(self, model: Model, scale: tuple | None = None):
        self.model = model
        self.d = model.body_dof
        self.planar = model.planar
        self.c0, self.L = scaling(model) if scale is None else scale
        self.columns = model.moving_bodies
        self.col_of = {b: k for k, b in enumerate(self.columns)}
        self.rows: list[ConstraintRow] = []
        wrenches = []
        for j in model.joints:
            jt = JOINT_TYPES[j.type]
            P, a, axes, h = joint_geometry(j, self.c0, self.L)
            for name, w in joint_rows(jt, P, a, axes, h, j.locked, self.planar, unit_float):
                self.rows.append(ConstraintRow(len(self.rows), j.name, "joint", name, j.parent, j.child))
                wrenches.append(w)
        # couplings: one row on up to four bodies (mobility.couplings); W holds the
        # follower's term, self.terms all of them
        self.terms: dict = {}
        joints = {j.name: j for j in model.joints}
        for cp in model.extra.get("couplings", ()):
            jf, jl = joints[cp.follower], joints[cp.leader]
            r = len(self.rows)
            self.rows.append(ConstraintRow(r, cp.name, "coupling", cp.describe(), jf.parent, jf.child))
            self.terms[r] = [(jf.parent, jf.child, self._rate(jf)),
                             (jl.parent, jl.child, -cp.ratio * self._rate(jl))]
            wrenches.append(self.terms[r][0][2])
        for c in model.contacts:
            for name, w in contact_rows(c, self.planar, self.c0, self.L):
                self.rows.append(ConstraintRow(len(self.rows), c.name, "contact", name, c.hand, c.object))
                wrenches.append(w)
        self.W = np.array(wrenches, dtype=float).reshape(len(wrenches), self.d)
        self._exact: list | None = None

    def _rate(self, j, exact=False):
        """The joint-rate functional λ/(λ·ξ) of a 1-freedom joint (mobility.couplings)."""
        jt = JOINT_TYPES[j.type]
        unit = tuple if exact else unit_float
        P, a, axes, h = joint_geometry(j, exact=True) if exact else joint_geometry(j, self.c0, self.L)
        lock = jt.locks(P, a, axes, h, unit)[0][1]
        xi = jt.freedoms(P, a, axes, h, unit)[0][1]
        if self.planar:
            lock, xi = project_planar(lock), project_planar(xi)
        if exact:
            lock = [Fraction(x) for x in lock]
            s = sum(x * Fraction(y) for x, y in zip(lock, xi))
            return [x / s for x in lock]
        lock = np.asarray(lock, dtype=float)
        return lock / float(lock @ np.asarray(xi, dtype=float))

    def row_terms(self, r: int, exact: bool = False) -> list:
        """The (first, second, wrench) terms of row r: the row is the sum of
        ``wrench·(t_second − t_first)``; one term except for couplings."""
        row = self.rows[r]
        if r not in self.terms:
            W = self.exact_wrenches() if exact else self.W
            return [(row.first, row.second, W[r])]
        if not exact:
            return self.terms[r]
        joints = {j.name: j for j in self.model.joints}
        cp = next(c for c in self.model.extra["couplings"] if c.name == row.source)
        jf, jl = joints[cp.follower], joints[cp.leader]
        return [(jf.parent, jf.child, self._rate(jf, True)),
                (jl.parent, jl.child, [-cp.ratio_q * x for x in self._rate(jl, True)])]

    def body_wrench(self, r: int, body: str) -> np.ndarray:
        """Row r's coefficients on one body's twist (its columns of the Jacobian)."""
        out = np.zeros(self.d)
        for first, second, w in self.row_terms(r):
            out += (body == second) * np.asarray(w, dtype=float) - (body == first) * np.asarray(w, dtype=float)
        return out

    def row_bodies(self, r: int) -> set:
        """Every body row r touches."""
        return {b for f, s, _ in self.row_terms(r) for b in (f, s)}

    # -- exact rows ---------------------------------------------------------
    def exact_wrenches(self) -> list:
        """Each row's wrench as exact rationals (unscaled), same order as rows."""
        if self._exact is None:
            out = []
            ident = tuple
            for j in self.model.joints:
                jt = JOINT_TYPES[j.type]
                P, a, axes, h = joint_geometry(j, exact=True)
                out += [w for _, w in joint_rows(jt, P, a, axes, h, j.locked, self.planar, ident)]
            for cp in self.model.extra.get("couplings", ()):
                jf = next(j for j in self.model.joints if j.name == cp.follower)
                out.append(self._rate(jf, True))
            for c in self.model.contacts:
                out += [w for _, w in contact_rows(c, self.planar, exact=True)]
            self._exact = [tuple(_exact_entry(x) for x in w) for w in out]
        return self._exact

    # -- matrices -----------------------------------------------------------
    def jacobian(self) -> sp.csr_matrix:
        """The constraint Jacobian (m x d·n_moving), sparse: row i has +wᵢ in
        its second body's columns and −wᵢ in its first body's (none for ground)."""
        import scipy.sparse as sp

        d = self.d
        ri: list[int] = []
        ci: list[int] = []
        vals: list[float] = []
        for row in self.rows:
            for first, second, w in self.row_terms(row.index):
                for body, sign in ((second, 1.0), (first, -1.0)):
                    k = self.col_of.get(body)
                    if k is None:
                        continue
                    ri += [row.index] * d
                    ci += range(d * k, d * k + d)
                    vals += list(sign * np.asarray(w, dtype=float))
        shape = (len(self.rows), d * len(self.columns))
        return sp.csr_matrix((vals, (ri, ci)), shape=shape)

    def block_matrix(self, block: Block, exact: bool = False):
        """The dense Jacobian of one block with its root held still: rows
        ``block.rows``, columns ``block.bodies``. Exact: a list of rows of
        Fractions (or sympy algebraic numbers; the zeros as the int 0)."""
        d = self.d
        col = {b: k for k, b in enumerate(block.bodies)}
        if exact:
            n = d * len(block.bodies)
            rows = []
            for row in self.exact_block_rows(block):
                dense: list = [0] * n
                for c, x in row.items():
                    dense[c] = x
                rows.append(dense)
            return rows
        out = np.zeros((len(block.rows), d * len(block.bodies)))
        for i, r in enumerate(block.rows):
            for first, second, w in self.row_terms(r):
                for body, sign in ((second, 1), (first, -1)):
                    k = col.get(body)
                    if k is None:
                        continue
                    for e in range(d):
                        out[i][d * k + e] += sign * w[e]
        return out

    def one_body_blocks(self, blocks) -> list:
        """The blocks of one body whose rows are joints' or contacts' (one term
        each, no coupling), grouped by shape: ``[(block indices, stack)]``, the
        stack (k × m × d) holding each block's :meth:`block_matrix` (the same
        entries: 0 plus the wrench, signed by the side the body is on), built
        for all of them at once. A tree's blocks are all of this kind."""
        d = self.d
        groups: dict = {}
        for k, b in enumerate(blocks):
            if len(b.bodies) == 1 and b.rows and not any(r in self.terms for r in b.rows):
                groups.setdefault(len(b.rows), []).append(k)
        out = []
        for m, ks in groups.items():
            rows = np.array([blocks[k].rows for k in ks], dtype=np.intp)  # k x m
            body = [blocks[k].bodies[0] for k in ks]
            sign = np.array([[1.0 if self.rows[r].second == b else -1.0 for r in blocks[k].rows]
                             for k, b in zip(ks, body)]).reshape(len(ks), m)
            stack = np.zeros((len(ks), m, d))
            stack += sign[:, :, None] * self.W[rows]
            out.append((ks, stack))
        return out

    def block_sparse(self, block: Block) -> "sp.csr_matrix":
        """:meth:`block_matrix` as a scipy csr matrix (the same entries; duplicates summed).
        The rows of one term (joints, contacts) are placed all at once; a coupling's
        terms one by one, each row's entries in the order of its terms (the order
        duplicates are summed in)."""
        import scipy.sparse as sp

        d = self.d
        col = {b: k for k, b in enumerate(block.bodies)}
        rows = np.asarray(block.rows, dtype=np.intp)
        one = np.array([r not in self.terms for r in block.rows], dtype=bool)
        ri, ci, vals = [], [], []
        if one.any():
            idx = np.flatnonzero(one)
            W = self.W[rows[idx]]
            for side, sign in (("second", 1.0), ("first", -1.0)):  # a row's second body's entries first
                ks = np.array([col.get(getattr(self.rows[r], side), -1) for r in rows[idx].tolist()],
                              dtype=np.intp)
                on = ks >= 0
                ri.append(np.repeat(idx[on], d))
                ci.append((d * ks[on, None] + np.arange(d)).ravel())
                vals.append((sign * W[on]).ravel())
        for i in np.flatnonzero(~one).tolist():
            for first, second, w in self.row_terms(block.rows[i]):
                w = np.asarray(w, dtype=float)
                for body, sign in ((second, 1.0), (first, -1.0)):
                    k = col.get(body)
                    if k is None:
                        continue
                    ri.append(np.full(d, i, dtype=np.intp))
                    ci.append(np.arange(d * k, d * k + d))
                    vals.append(sign * w)
        shape = (len(block.rows), d * len(block.bodies))
        if not ri:
            return sp.csr_matrix(shape)
        # each row's entries in their order (the csr conversion sums a row's duplicates so)
        r_all = np.concatenate(ri)
        order = np.argsort(r_all, kind="stable")
        return sp.csr_matrix((np.concatenate(vals)[order], (r_all[order], np.concatenate(ci)[order])),
                             shape=shape)

    def block_shape(self, block: Block) -> tuple[int, int]:
        """The shape of :meth:`block_matrix` without building it."""
        return len(block.rows), self.d * len(block.bodies)

    def exact_block_rows(self, block: Block) -> list[dict]:
        """The exact Jacobian of one block (:meth:`block_matrix`), sparse: each
        row as ``{column: value}`` of its nonzeros (Fractions, or sympy
        algebraic numbers). Built without arithmetic where a cell has one term
        (every row but a coupling's): the wrench's own Fractions, negated for
        the first body (a big block's dense rows of Fraction sums cost more
        than its exact elimination)."""
        d = self.d
        col = {b: k for k, b in enumerate(block.bodies)}
        out = []
        for r in block.rows:
            row: dict = {}
            for first, second, w in self.row_terms(r, True):
                for body, sign in ((second, 1), (first, -1)):
                    k = col.get(body)
                    if k is None:
                        continue
                    for e, x in enumerate(w):
                        if x:
                            c = d * k + e
                            v = x if sign > 0 else -x
                            row[c] = row[c] + v if c in row else v
            out.append({c: x for c, x in row.items() if x})
        return out

    # -- structure ----------------------------------------------------------
    def body_graph(self) -> "nx.Graph":
        """The body graph (:meth:`adjacency`) as a networkx ``Graph``."""
        import networkx as nx

        g = nx.Graph()
        g.add_nodes_from(b.name for b in self.model.bodies)
        g.add_edges_from((u, v) for u, nbrs in self.adjacency().items() for v in nbrs)
        return g

    def adjacency(self) -> dict:
        """The body graph as ``{body: {neighbour: None}}``, bodies in file order and
        neighbours in order of their first equation (the order networkx keeps)."""
        adj: dict = {b.name: {} for b in self.model.bodies}
        edges = [(row.first, row.second) for row in self.rows]
        for r, terms in self.terms.items():  # a coupling ties its joints' bodies in one cycle
            (pf, cf, _), (pl, cl, _) = terms
            edges += [(cf, cl), (pl, pf)]
        for u, v in edges:
            if u != v:
                adj.setdefault(u, {})[v] = None
                adj.setdefault(v, {})[u] = None
        return adj

    def blocks(self) -> tuple[list[Block], dict, list]:
        """The biconnected blocks, each with its root (the body nearer ground);
        the parent body of each non-root body's block (``anchor``); and the
        floating components (lists of bodies not connected to ground, with the
        body held still in the block analysis first).

        Returns ``(blocks, anchor, floating)`` with ``anchor[body] = (block index,
        root)`` for every moving body that lies in some block.
        """
        g = self.adjacency()
        order = {b.name: b.index for b in self.model.bodies}
        edge_rows: dict = {}
        for row in self.rows:
            edge_rows.setdefault(frozenset((row.first, row.second)), []).append(row.index)
        # (a coupling row's bodies lie in one block: adjacency closes them in a cycle)
        comps = biconnected_components(g)
        # Only components with edges: isolated vertices have no block.
        comps = [c for c in comps if len(c) >= 2]
        vertex_blocks: dict = {}
        for k, c in enumerate(comps):
            for v in c:
                vertex_blocks.setdefault(v, []).append(k)
        # Two vertices share at most one block: an edge lies in the block of both ends.
        block_rows: dict = {}
        in_blocks = {v: set(ks) for v, ks in vertex_blocks.items()}  # once: ground is in every block of a star
        for pair, rows in edge_rows.items():
            a, b = tuple(pair)
            (k,) = in_blocks[a] & in_blocks[b]  # O(the smaller set)
            block_rows.setdefault(k, []).extend(rows)
        for k in block_rows:
            block_rows[k].sort()
        blocks: list = [None] * len(comps)
        anchor: dict = {}
        floating = []
        seen_vertices = set()
        for comp in sorted(connected_components(g), key=lambda c: min(order[v] for v in c)):
            if self.model.ground in comp:
                root = self.model.ground
            else:
                root = min(comp, key=order.get)
                floating.append(sorted(comp, key=order.get))
            queue = deque([root])
            seen_vertices.add(root)
            while queue:
                v = queue.popleft()
                for k in vertex_blocks.get(v, []):
                    if blocks[k] is not None:
                        continue
                    members = sorted(comps[k] - {v}, key=order.get)
                    blocks[k] = Block(tuple(block_rows.get(k, ())), v, tuple(members))
                    for u in members:
                        anchor[u] = (k, v)
                        if u not in seen_vertices:
                            seen_vertices.add(u)
                            queue.append(u)
        return blocks, anchor, floating

    # -- freedoms of joints (for grasps and motions) ---------------------------
    def joint_freedom_twists(self, j) -> list:
        """The joint's named freedom twists in scaled coordinates."""
        jt = JOINT_TYPES[j.type]
        P, a, axes, h = joint_geometry(j, self.c0, self.L)
        return joint_freedoms(jt, P, a, axes, h, self.planar, unit_float)

    def unscale_twist(self, t, at=None) -> np.ndarray:
        """A scaled twist (reference c0) in world units at point ``at``
        (default the world origin): v_at = L v' + ω × (at − c0)."""
        t = np.asarray(t, dtype=float)
        if self.planar:
            v = np.array([t[0], t[1], 0.0]) * self.L
            w = np.array([0.0, 0.0, t[2]])
        else:
            v, w = t[:3] * self.L, t[3:]
        at = np.zeros(3) if at is None else np.asarray(at, dtype=float)
        return np.concatenate([v + cross3(w, at - self.c0), w])

    def unscale_wrench(self, w, at=None) -> np.ndarray:
        """A scaled wrench (reference c0, moments in units of L) in world units
        at point ``at``: m_at = L m' + (c0 − at) × f. ``w`` may be a stack
        (k x d) of wrenches: the result is then k x 6."""
        w = np.asarray(w, dtype=float)
        if self.planar:
            f = np.zeros(w.shape[:-1] + (3,))
            f[..., :2] = w[..., :2]
            m = np.zeros_like(f)
            m[..., 2] = w[..., 2] * self.L
        else:
            f, m = w[..., :3], w[..., 3:] * self.L
        at = np.zeros(3) if at is None else np.asarray(at, dtype=float)
        return np.concatenate([f, m + cross3(self.c0 - at, f)], axis=-1)


def connected_components(adj: dict) -> list:
    """The connected components (sets of vertices) of a graph ``{v: {u: ...}}``."""
    seen: set = set()
    out = []
    for start in adj:
        if start in seen:
            continue
        comp, queue = {start}, deque([start])
        seen.add(start)
        while queue:
            v = queue.popleft()
            for u in adj[v]:
                if u not in seen:
                    seen.add(u)
                    comp.add(u)
                    queue.append(u)
        out.append(comp)
    return out


def biconnected_components(adj: dict) -> list:
    """The biconnected components (vertex sets of two or more vertices) of a
    simple graph ``{v: {u: ...}}``, in the order networkx's
    ``biconnected_components`` gives them: Hopcroft–Tarjan's depth-first search
    with an edge stack, iterative (no recursion limit) and linear in the size
    of the graph [J. Hopcroft, R. Tarjan, "Algorithm 447", CACM 16 (1973)].

    >>> g = {"a": {"b": 0, "c": 0}, "b": {"a": 0, "c": 0}, "c": {"a": 0, "b": 0, "d": 0}, "d": {"c": 0}}
    >>> [sorted(c) for c in biconnected_components(g)]
    [['c', 'd'], ['a', 'b', 'c']]
    """
    visited: set = set()
    out = []
    for start in adj:
        if start in visited:
            continue
        discovery = {start: 0}
        low = {start: 0}
        visited.add(start)
        edge_stack: list = []
        where: dict = {}  # tree edge -> its position on the edge stack
        stack = [(start, start, iter(adj[start]))]
        while stack:
            grandparent, parent, children = stack[-1]
            try:
                child = next(children)
                if grandparent == child:
                    continue
                if child in visited:
                    if discovery[child] <= discovery[parent]:  # back edge
                        low[parent] = min(low[parent], discovery[child])
                        edge_stack.append((parent, child))
                else:
                    low[child] = discovery[child] = len(discovery)
                    visited.add(child)
                    stack.append((parent, child, iter(adj[child])))
                    where[(parent, child)] = len(edge_stack)
                    edge_stack.append((parent, child))
            except StopIteration:
                stack.pop()
                if len(stack) > 1:
                    if low[parent] >= discovery[grandparent]:
                        ind = where[(grandparent, parent)]
                        out.append({v for e in edge_stack[ind:] for v in e})
                        del edge_stack[ind:]
                    low[grandparent] = min(low[parent], low[grandparent])
                elif stack:  # the root: each child subtree is a component
                    ind = where[(grandparent, parent)]
                    out.append({v for e in edge_stack[ind:] for v in e})
                    del edge_stack[ind:]
    return out


#: The one-body blocks of one shape decided together (:func:`one_body_ranks`) from
#: this many on: a tree's thousands of blocks cost one batched SVD instead of a
#: factorisation each; a few blocks stay on the per-block route.
BATCH_BLOCKS = 32


def one_body_ranks(system, blocks, rtol: float, step: float) -> dict:
    """``{block index: (A, rank, factorisation, rank evidence)}`` for the blocks of one
    body (a tree's: one joint each, :meth:`ConstraintSystem.one_body_blocks`) whose
    equations are clearly independent, decided for all blocks of one shape at once:
    one batched SVD of their stacked Jacobians gives each block's singular values
    (the per-block route's, bit for bit: the same LAPACK call on the same matrix) and
    its null space. A block of full row rank with a clear-cut gap has no dependent
    equation and no self-stress, so its factorisation is its null space; any other
    block (a dependent equation, a doubtful singular value) is left to
    :func:`mobility.mechanism.block_rank.rank_block`."""
    out: dict = {}
    for ks, stack in system.one_body_blocks(blocks):
        n_blocks, m, n = stack.shape
        if n_blocks < BATCH_BLOCKS or m > n:
            continue
        sv = np.linalg.svd(stack, compute_uv=False)
        vt = np.linalg.svd(stack, full_matrices=True)[2]
        doubt = doubt_threshold((m, n), step, system.L)
        none, no_stress = np.zeros((0, m)), np.zeros((m, 0))
        for i, (k, info) in enumerate(zip(ks, stacked_ranks(sv, rtol, doubt))):
            if info.rank == m and info.clear:
                out[k] = (stack[i], m, RowFactorization(list(range(m)), [], none, no_stress,
                                                        vt[i, m:].T.copy()), info)
    return out


def build_system(model: Model, scale: tuple | None = None) -> ConstraintSystem:
    """The constraint system of a model (see :class:`ConstraintSystem`);
    ``scale`` = (c0, L) sets the centre and length of the dimensionless
    coordinates (default :func:`scaling`: the model's own), so two models'
    Jacobians compare on one scale."""
    return ConstraintSystem(model, scale)
