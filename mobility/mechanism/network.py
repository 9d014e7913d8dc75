"""Big blocks in joint rates: a spanning tree, and the loop closures on the tree's freedoms.

A block's Jacobian J (rows: the joints', couplings' and contacts' equations in file
order; columns: 6 or 3 per body) is sparse: a row touches one or two bodies. Factorising
it densely costs m·r·n; this module decides the same rank, the same dependent equations
(named the same way) and the same motions from a matrix of one row per *loop-closure*
equation and one column per tree freedom, the formulation of Davies' network method
[Davies 1981; Davies 1983] in the body-twist coordinates of
:mod:`mobility.mechanism.constraints`:

1. **A spanning tree in file order** (Kruskal's rule on the edges in the order of their
   equations): a joint or contact whose two bodies are already connected is a *chord*,
   every other one a *tree edge*. A coupling (mobility.couplings) is never an edge.
2. **Tree coordinates.** A tree edge e with equations W_e (k × d, full row rank) and
   freedoms S_e (an orthonormal basis of the twists W_e annihilates) splits the
   relative twist of its bodies as δ_e = W_e⁺ z_e + S_e q_e, with z_e = W_e δ_e the
   values of its own equations and q_e its freedom rates ([W_e; S_eᵀ]⁻¹ = [W_e⁺ S_e]
   because S_e ⟂ rows of W_e). A body's twist is the sum of ±δ_e along its tree path
   from the block's root; the change of variables t ↦ (z, q) is invertible.
3. **Loop closures.** In (z, q) every tree equation is a unit row on its own z, and a
   chord equation wᵀ(t_s − t_f) = Σ_{e on the tree path f→s} ±wᵀδ_e is a row
   (r_z, r_q) with r_z only on the path's edges. Those edges were all added before the
   chord (Kruskal), so every tree equation is independent of the equations before it,
   and a chord equation depends on the equations before it exactly when its r_q
   depends on the earlier chords' r_q. Hence the greedy choice of
   :func:`mobility.linalg.factor_rows` on J (earliest independent rows kept) is: every
   tree equation, and the greedy choice on the loop-closure matrix R_q (rows: chord
   equations, columns: tree freedoms), in exact arithmetic. A dependent chord row's
   coefficients are its R_q coefficients c on the kept chords and r_z − c·R_z on the
   tree equations. The null space is R_q's, carried up the tree (t_b = Σ ±S_e q_e).
4. **The same evidence as the dense path** (:func:`mobility.linalg.certified_rank`'s
   rule, on J itself): the dependent rows' residual Δ = J_dep − C·J_keep bounds
   σ_{r+1}(J) ≤ ‖Δ‖_F (Weyl: J − Δ has rank r), and σ_r(J) ≥ σ_min(J_keep)
   (interlacing), bounded below from the sparse Gram matrix G = J_keep J_keepᵀ
   (:func:`mobility.sparse_bounds.sigma_min_lower`: an estimate of λ_min(G), from a
   banded block Cholesky and orthogonal iteration for a loop or a chain in file order,
   else from ARPACK, which a factorisation of G − s·I a hair below it, checked a
   posteriori, proves a bound). ‖Δ‖_F carries the round-off of large coefficients C (a
   comb of N cranks has coefficients of N); the loop-closure rows give a second bound
   without them (:func:`_closure_bound`), and the smaller of the two is taken. Clear-cut when σ_min(J_keep) > doubt·σ₁ and
   ‖Δ‖_F ≤ ROUNDOFF·σ₁ (σ₁ bracketed by :func:`mobility.linalg.norm_bounds`); otherwise
   :func:`factor_block` returns None and the block takes the dense path, which says
   what is in doubt.

A single loop of n bodies is then a 5 × n (planar 2 × n) matrix instead of 5n × 6n.

The banded basis of a large motion space (:mod:`mobility.mechanism.banded`) lists
the motions of a block with many of them.

References
----------
.. [Davies 1981] T. H. Davies, "Kirchhoff's circulation law applied to multi-loop
   kinematic chains", Mech. Mach. Theory 16 (1981) 171–183.
.. [Davies 1983] T. H. Davies, "Mechanical networks—I: Passivity and redundancy",
   Mech. Mach. Theory 18 (1983) 95–101.
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §8.6.1
   (Weyl), §8.6.2 (interlacing).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mobility.linalg import RankInfo, RowFactorization, factor_rows, norm_bounds
import mobility.mechanism.banded as banded
from mobility.sparse_bounds import sigma_min_lower
from mobility.tolerances import ROUNDOFF

__all__ = ["NETWORK_ENTRIES", "NetworkFactor", "factor_block"]

#: Blocks whose dense Jacobian would have this many entries or more (≈ 700 × 700)
#: take the network route (a dense greedy costs m·r·n; measured in docs/performance.md).
NETWORK_ENTRIES = 500_000

#: A tree edge's own equations must be independent with this margin (σ_min/σ_max of
#: W_e); otherwise the block takes the dense path.
EDGE_MARGIN = 1e-6

#: Dependent rows whose residual Δ is formed at once (bounds the memory of C·J_keep).
_CHUNK = 256



@dataclass(frozen=True)
class NetworkFactor:
    """What :func:`factor_block` decided: the rank, the factorisation in the dense
    path's form (:class:`mobility.linalg.RowFactorization`, block-local rows) and the
    rank evidence (``evidence="bounds"``: ``kept_bound`` ≤ σ_r(J), ``dropped_bound`` ≥
    σ_{r+1}(J)); ``closures`` the shape of the loop-closure matrix R_q."""

    rank: int
    fac: RowFactorization
    info: RankInfo
    closures: tuple


class _Tree:
    """The file-order spanning tree of one block (step 1): tree edges with their
    rows, W⁺ and S; chord rows; each body's tree parent edge and orientation."""

    def __init__(self, system, block):
        d = system.d
        self.d = d
        bodies = block.bodies
        self.node = {b: i for i, b in enumerate(bodies)}  # any other body is held still
        fixed = len(bodies)
        self.fixed = fixed
        uf = list(range(fixed + 1))

        def find(a):
            while uf[a] != a:
                uf[a] = uf[uf[a]]
                a = uf[a]
            return a

        rows = block.rows
        m = len(rows)
        self.edges: list = []  # (first row, end row, first node, second node, W⁺, S)
        self.chords: list = []  # block-local rows that are not tree equations
        self.wmax = 0.0
        self.ok = True
        spans = []  # the tree edges' (first row, end row, first node, second node)
        srows = system.rows
        i = 0
        while i < m:
            row = srows[rows[i]]
            if row.kind == "coupling":
                self.chords.append(i)
                i += 1
                continue
            j = i + 1
            while j < m and srows[rows[j]].source == row.source and srows[rows[j]].kind == row.kind:
                j += 1
            a, b = self.node.get(row.first, fixed), self.node.get(row.second, fixed)
            ra, rb = find(a), find(b)
            if ra == rb:
                self.chords.extend(range(i, j))
            else:
                uf[ra] = rb
                spans.append((i, j, a, b))
            i = j
        # each edge's W_e factorised: one batched SVD for the edges of k equations (the same
        # LAPACK call on each matrix as one at a time)
        svds: list = [None] * len(spans)
        by_k: dict = {}
        for t, (i, j, _, _) in enumerate(spans):
            by_k.setdefault(j - i, []).append(t)
        for k, ts in by_k.items():
            Ws = system.W[np.array([rows[spans[t][0]:spans[t][1]] for t in ts], dtype=np.intp)]
            us, ss, vts = np.linalg.svd(np.asarray(Ws, dtype=float))
            for t, u, s_, vt in zip(ts, us, ss, vts):
                svds[t] = (u, s_, vt)
        for (i, j, a, b), (u, s, vt) in zip(spans, svds):
            if len(s) == 0 or len(s) > d or s[-1] <= EDGE_MARGIN * s[0]:
                self.ok = False
                return
            self.wmax = max(self.wmax, float(s[0]))  # the largest ‖W_e‖₂ (step 4's bound)
            pinv = (vt[:len(s)].T / s) @ u.T  # W⁺ (d × k)
            S = vt[len(s):].T  # orthonormal freedoms (d × (d − k))
            self.edges.append((i, j, a, b, pinv, S))
        # root the tree at the held body: parent edge and orientation of each body
        adj: list = [[] for _ in range(fixed + 1)]
        for e, (_, _, a, b, _, _) in enumerate(self.edges):
            adj[a].append((e, b, 1.0))  # from a to b: t_b = t_a + δ_e
            adj[b].append((e, a, -1.0))
        self.parent = [-1] * (fixed + 1)
        self.up = [-1] * (fixed + 1)  # the node above
        self.sign = [0.0] * (fixed + 1)
        self.depth = [0] * (fixed + 1)
        self.order = [fixed]
        seen = [False] * (fixed + 1)
        seen[fixed] = True
        for v in self.order:  # grows while iterated: a breadth-first walk
            for e, u, sg in adj[v]:
                if not seen[u]:
                    seen[u] = True
                    self.parent[u], self.up[u], self.sign[u], self.depth[u] = e, v, sg, self.depth[v] + 1
                    self.order.append(u)
        if not all(seen):
            self.ok = False
            return
        self.zoff, self.qoff = [], []
        nz = nq = 0
        for (i, j, _, _, _, S) in self.edges:
            self.zoff.append(nz)
            self.qoff.append(nq)
            nz += j - i
            nq += S.shape[1]
        self.nz, self.nq = nz, nq
        # every edge's S and W⁺ in one zero-padded stack, for the closures (step 3)
        ne = len(self.edges)
        self.qw = np.array([e[5].shape[1] for e in self.edges], dtype=np.intp)
        self.zw = np.array([e[1] - e[0] for e in self.edges], dtype=np.intp)
        self.Spad = np.zeros((ne, d, int(self.qw.max(initial=0))))
        self.Ppad = np.zeros((ne, d, int(self.zw.max(initial=0))))
        for e, (_, _, _, _, pinv, S) in enumerate(self.edges):
            self.Spad[e, :, :S.shape[1]] = S
            self.Ppad[e, :, :pinv.shape[1]] = pinv
        self.qoff_a = np.array(self.qoff, dtype=np.intp)
        self.zoff_a = np.array(self.zoff, dtype=np.intp)

    def path(self, first, second) -> list:
        """(edge, sign) pairs with t_second − t_first = Σ sign·δ_edge."""
        a, b = self.node.get(first, self.fixed), self.node.get(second, self.fixed)
        out = []
        while a != b:
            if self.depth[b] >= self.depth[a]:
                out.append((self.parent[b], self.sign[b]))
                b = self.up[b]
            else:
                out.append((self.parent[a], -self.sign[a]))
                a = self.up[a]
        return out


def _closures(system, block, tree):
    """(R_z sparse csr, R_q dense) of the chord rows (step 3). A chord row's term
    wᵀ(t_s − t_f) gives each edge e on the tree path f→s the share c_e = ±w (summed over
    a coupling's terms), whose R_q entries are c_e S_e and R_z entries c_e W_e⁺; the
    path of a pair of bodies is walked once (a chord joint's equations share it) and
    the shares of a path are multiplied by the edges' zero-padded S and W⁺ at once."""
    import scipy.sparse as sp

    nc = len(tree.chords)
    Rq = np.zeros((nc, tree.nq))
    if nc == 0:
        return sp.csr_matrix((nc, tree.nz)), Rq
    paths: dict = {}
    zi: list = []
    zj: list = []
    zv: list = []
    qcol = np.arange(tree.Spad.shape[2])
    zcol = np.arange(tree.Ppad.shape[2])
    for t, i in enumerate(tree.chords):
        es, cs = [], []
        for first, second, w in system.row_terms(block.rows[i]):
            key = (first, second)
            if key not in paths:
                p = tree.path(first, second)
                paths[key] = (np.array([e for e, _ in p], dtype=np.intp), np.array([sg for _, sg in p]))
            E, sg = paths[key]
            es.append(E)
            cs.append(sg[:, None] * np.asarray(w, dtype=float)[None, :])
        if len(es) == 1:
            E, c = es[0], cs[0]
        else:  # a coupling: the shares of an edge on both terms' paths summed, term by term
            E, inv = np.unique(np.concatenate(es), return_inverse=True)
            c = np.zeros((len(E), tree.d))
            np.add.at(c, inv, np.concatenate(cs))
        if len(E) == 0:
            continue
        q = np.einsum("pd,pdw->pw", c, tree.Spad[E])
        mq = qcol[None, :] < tree.qw[E][:, None]
        Rq[t, (tree.qoff_a[E][:, None] + qcol[None, :])[mq]] = q[mq]
        z = np.einsum("pd,pdk->pk", c, tree.Ppad[E])
        mz = zcol[None, :] < tree.zw[E][:, None]
        zj.append((tree.zoff_a[E][:, None] + zcol[None, :])[mz])
        zv.append(z[mz])
        zi.append(np.full(len(zv[-1]), t, dtype=np.intp))
    if zv:
        Rz = sp.csr_matrix((np.concatenate(zv), (np.concatenate(zi), np.concatenate(zj))), shape=(nc, tree.nz))
    else:
        Rz = sp.csr_matrix((nc, tree.nz))
    return Rz, Rq


def _null(tree, Qn: np.ndarray) -> np.ndarray:
    """The body twists (block columns) of the tree freedoms Qn (nq × k), orthonormalised."""
    d = tree.d
    k = Qn.shape[1]
    T = np.zeros((tree.fixed + 1, d, k))
    for v in tree.order[1:]:
        e = tree.parent[v]
        S = tree.edges[e][5]
        T[v] = T[tree.up[v]]
        if S.shape[1]:
            T[v] += tree.sign[v] * (S @ Qn[tree.qoff[e]:tree.qoff[e] + S.shape[1]])
    N = T[:tree.fixed].reshape(tree.fixed * d, k)
    if k == 0:
        return N
    q, _ = np.linalg.qr(N)
    return q


def _closure_bound(tree, Rq: np.ndarray, kept_c: list, dep_c: list) -> float:
    """A second bound on σ_{r+1}(J) (step 4), from the loop-closure rows: in the tree
    coordinates J = J̃ T, T the map t ↦ (z, q); J̃'s tree rows are unit rows on z, so a
    chord row's distance to the kept rows' span is its R_q row's distance to the kept
    R_q rows' span (projected off an orthonormal basis of them, not through the
    coefficients: a comb of 1,600 cranks has coefficients of 1,600, whose round-off
    the residual J_dep − C·J_keep carries), and σ_{r+1}(J) ≤ σ_{r+1}(J̃)·‖T‖ with
    ‖T‖ ≤ max_e max(‖W_e‖, 1)·√(2·deg) ([W_e; S_eᵀ] has norm max(‖W_e‖, 1) as
    W_e S_e = 0; the tree's incidence matrix norm at most √(2·its largest degree))
    [GVL §2.3.2; Horn–Johnson, Topics in Matrix Analysis, Thm 3.3.16]."""
    if not dep_c:
        return 0.0
    D = Rq[dep_c]
    if kept_c:
        Q, _ = np.linalg.qr(Rq[kept_c].T)
        D = D - (D @ Q) @ Q.T
    deg = np.bincount([v for (_, _, a, b, _, _) in tree.edges for v in (a, b)], minlength=1)
    return float(np.linalg.norm(D)) * max(tree.wmax, 1.0) * float(np.sqrt(2.0 * deg.max()))


def factor_block(system, block, J, rtol: float, doubt: float, keep: list | None = None) -> NetworkFactor | None:
    """The rank, factorisation and evidence of one block (module docstring), from its
    sparse Jacobian ``J`` (scipy csr, block rows × block columns, as
    :meth:`ConstraintSystem.block_matrix` would give densely); None when the block must
    take the dense path (a tree edge's equations not clearly independent, a given
    ``keep`` without every tree equation, or a rank the bounds do not certify).
    The factorisation's ``null`` is a banded scipy csc basis (:func:`mobility.mechanism.banded.banded_null`)
    from :data:`mobility.mechanism.banded.COMPACT_MOTIONS` motions on when one is found, else dense
    orthonormal."""
    tree = _Tree(system, block)
    if not tree.ok:
        return None
    tree_rows = [i for (i0, i1, *_rest) in tree.edges for i in range(i0, i1)]
    chords = tree.chords
    keep_c = None
    if keep is not None:
        kept = set(keep)
        if not kept.issuperset(tree_rows):
            return None
        pos_c = {i: t for t, i in enumerate(chords)}
        keep_c = [pos_c[i] for i in keep if i in pos_c]
    Rz, Rq = _closures(system, block, tree)
    if len(chords):
        lo_q, hi_q = norm_bounds(Rq)
        fc = factor_rows(Rq, rtol * max(hi_q, 1e-300), keep=keep_c)
        kept_c, dep_c, Cc, Qn = fc.keep, fc.dependent, fc.coefficients, fc.null
    else:
        kept_c, dep_c, Cc, Qn = [], [], np.zeros((0, 0)), np.eye(tree.nq)
    keep_local = sorted(tree_rows + [chords[t] for t in kept_c])
    dependent = [chords[t] for t in dep_c]
    r = len(keep_local)
    pos = {i: c for c, i in enumerate(keep_local)}
    C = np.zeros((len(dependent), r))
    if dependent:
        Y = Rz[dep_c].toarray()
        if kept_c:
            Y -= (Rz[kept_c].T @ Cc.T).T
            C[:, [pos[chords[t]] for t in kept_c]] = Cc
        C[:, [pos[i] for i in tree_rows]] = Y  # z is numbered edge by edge, row by row: tree_rows
    # the evidence, on J itself
    lo, hi = norm_bounds(J)
    Jk = J if r == J.shape[0] else J[keep_local]  # every row kept (a loop): J itself, not a copy
    rho2 = 0.0
    for s in range(0, len(dependent), _CHUNK):
        part = dependent[s:s + _CHUNK]
        D = J[part].toarray() - (Jk.T @ C[s:s + _CHUNK].T).T
        rho2 += float(np.einsum("ij,ij->", D, D))
    rho = min(float(np.sqrt(rho2)), _closure_bound(tree, Rq, kept_c, dep_c))
    smin = sigma_min_lower(Jk)
    if smin is None or not (smin > doubt * hi) or not (rho <= ROUNDOFF * lo):
        return None
    m = len(block.rows)
    S = np.zeros((m, len(dependent)))
    if dependent:
        S[dependent, np.arange(len(dependent))] = 1.0
        S[keep_local, :] = -C.T
    null = None
    if Qn.shape[1] >= banded.COMPACT_MOTIONS:
        null = banded.banded_null(J, tree.d, Qn.shape[1], rtol * hi)
    if null is None:
        null = _null(tree, Qn)
    fac = RowFactorization(keep_local, dependent, C, S, null, None, smin)
    gap = float("inf") if rho == 0.0 else smin / rho
    info = RankInfo(r, np.zeros(0), rtol * hi, gap, True, kept_bound=smin, dropped_bound=rho,
                    evidence="bounds")
    return NetworkFactor(r, fac, info, Rq.shape)
