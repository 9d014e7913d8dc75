"""The rank of one block of the constraint Jacobian and the choice of its
dependent equations: the block's Jacobian (dense, or sparse for a big block),
its rank decision with the evidence for it (singular values, or a rank
certified from one factorisation's bounds, or the loop equations in joint
rates of :mod:`mobility.mechanism.network` for a big sparse block; under
``--exact``, the exact rows' pivots), the one factorisation behind the kept
rows, coefficients, self-stresses and null space, and the stable re-choice of
the dependent rows within each source (:func:`stable_choice`). The BLAS
threads each block gets are chosen here too.

:func:`mobility.mechanism.analysis.analyze` runs this block by block.

References
----------
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §5.4.1
   (QR with column pivoting).
.. [Oxley] J. Oxley, *Matroid Theory*, 2nd ed., Oxford 2011, §1.2 (basis exchange).
"""
from __future__ import annotations

from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

import mobility.mechanism.banded as banded
import mobility.mechanism.network as network
from mobility.exact_rank import exact_row_profile
from mobility.linalg import BIG_MATRIX, blas_threads, certified_rank, factor_rows, norm_bounds, numeric_rank

__all__ = ["BlockRank", "BLOCKS_LISTED", "listed_blocks", "CERTIFY_ENTRIES", "one_thread", "threads_for", "block_jacobian", "rank_block", "match_rank",
           "sigma_at", "refactor", "stable_choice", "most_carrying", "dense_null", "motion_basis"]


#: Blocks of this many entries or more (≈ 200 × 200) are factored before any
#: SVD: their rank is taken from the factorisation's bounds when those certify
#: it (:func:`mobility.linalg.certified_rank`); smaller blocks' SVDs cost less
#: than the bounds' bookkeeping.
CERTIFY_ENTRIES = 40_000


#: The blocks ``rank_evidence`` lists unless ``--detail`` (a chain of 5,000 bodies has
#: 5,000 one-body blocks); it says how many more and what they add up to.
BLOCKS_LISTED = 100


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
    evidence: str = "singular values"
    columns: int = 0  # the block's freedoms (its bodies × 6, or × 3 in the plane)
    loops: int = 0  # independent loops of bodies: joints and contacts beyond a tree (:func:`_loops`)
    exact_rank: int | None = None  # under --exact, the exact rank of the numbers as written
    exact_sigma: float | None = None  # σ at the exact rank, when floating point keeps fewer

    @property
    def dropped(self) -> bool:
        """Whether the rank drops a singular value (rank below min(equations, freedoms))."""
        return self.rank < min(self.rows, self.columns)

    def to_dict(self) -> dict:
        d = {"bodies": list(self.bodies), "root": self.root, "equations": self.rows,
             "rank": self.rank, "smallest_kept": self.smallest_kept,
             "largest_dropped": self.largest_dropped,
             "gap": None if not np.isfinite(self.gap) else self.gap, "clear": self.clear,
             "evidence": self.evidence,
             "doubt_threshold": self.doubt, "doubtful_kept": self.doubtful_kept,
             "doubtful_dropped": self.doubtful_dropped, "near_pattern": self.near,
             "freedoms": self.columns, "loops": self.loops}
        if self.exact_rank is not None:
            d["exact_rank"] = self.exact_rank
        return d


def listed_blocks(blocks, detail: bool = False) -> tuple:
    """(the blocks ``rank_evidence`` lists, as JSON; what it adds about the others): every
    block with ``detail`` or up to :data:`BLOCKS_LISTED`, and nothing to add; beyond that
    the first ones, with ``blocks_left_out`` (how many more) and ``left_out`` (what those
    add up to: ``equations``, ``freedoms``, ``rank``, ``loops``; ``clear`` whether every
    one is clear-cut; ``smallest_gap`` the smallest singular-value gap of those that drop
    a value, null if none does)."""
    listed = blocks if detail or len(blocks) <= BLOCKS_LISTED else blocks[:BLOCKS_LISTED]
    rest = blocks[len(listed):]
    more: dict = {}
    if rest:
        gaps = [b.gap for b in rest if b.rows and b.dropped and np.isfinite(b.gap)]
        more["blocks_left_out"] = len(rest)
        more["left_out"] = {"equations": sum(b.rows for b in rest), "freedoms": sum(b.columns for b in rest),
                            "rank": sum(b.rank for b in rest), "loops": sum(b.loops for b in rest),
                            "clear": all(b.clear for b in rest), "smallest_gap": min(gaps, default=None)}
    return [b.to_dict() for b in listed], more


def one_thread(system, blocks):
    """One BLAS thread (:func:`mobility.linalg.blas_threads`) unless the model is
    so small that nothing is worth limiting (threadpoolctl costs 0.07 s to
    import, a quarter of a small file's whole run; BLAS does not thread tiny
    matrices anyway)."""
    if len(blocks) <= 16 and len(system.rows) * system.d * len(system.columns) <= 40_000:
        return nullcontext()
    return blas_threads(0)


def threads_for(A):
    """All cores for a big block's factorisation (:func:`mobility.linalg.blas_threads`)."""
    return blas_threads(A.size) if A.size >= BIG_MATRIX else nullcontext()


def block_jacobian(system, block):
    """A block's Jacobian: dense, or scipy sparse (csr) from
    :data:`mobility.mechanism.network.NETWORK_ENTRIES` dense entries on, where
    :func:`rank_block` takes the loop equations in joint rates."""
    m, n = system.block_shape(block)
    if m * n >= network.NETWORK_ENTRIES:
        return system.block_sparse(block)
    return system.block_matrix(block)


def rank_block(system, block, A, exact, rtol, notes, doubt, fields=None, bar=None):
    """(rank, factorisation, rank evidence, floating-point rank evidence) of one
    block: the singular values for the rank and its evidence (``doubt`` the
    block's doubt threshold, :func:`mobility.tolerances.doubt_threshold`), then one
    factorisation for the kept rows, the dependent rows' coefficients, the
    self-stresses and the null space (:func:`mobility.linalg.factor_rows`).
    A block of :data:`CERTIFY_ENTRIES` entries or more is factored first, and
    when that factorisation's bounds certify a clear-cut rank
    (:func:`mobility.linalg.certified_rank`) the SVD is not computed: one
    factorisation instead of two.
    Under ``exact``, the field of the exact rank is added to ``fields``. ``bar``
    (the analysis' progress bar: its ``step(n)``) counts the block's equations as they
    are factorised."""
    keep = None
    if exact:
        # one exact elimination of the sparse exact rows: the pivots give the rank too
        keep, field = exact_row_profile(system.exact_block_rows(block))
        if fields is not None:
            fields.add(field)
    if not isinstance(A, np.ndarray):  # a big block, sparse: the loop equations first
        net = network.factor_block(system, block, A, rtol, doubt, keep)
        if net is not None:
            if bar is not None:
                bar.step(A.shape[0])
            return net.rank, net.fac, net.info, net.info
        A = A.toarray()  # not certified: the dense path decides, and says what is in doubt
        with threads_for(A):
            return rank_block(system, block, A, exact, rtol, notes, doubt, fields, bar)
    if A.size >= CERTIFY_ENTRIES:
        lo, hi = norm_bounds(A)
        fac = factor_rows(A, rtol * hi, step=None if bar is None else bar.step)
        certified = certified_rank(fac, A.shape, rtol, lo, hi, small_kept=doubt)
        if certified is not None and (keep is None or fac.keep == keep):
            # no SVD needed: the factorisation's bounds decide (and agree with the exact rows)
            return certified.rank, fac, certified, certified
    elif bar is not None:
        bar.step(A.shape[0])
    info = float_info = numeric_rank(A, rtol, small_kept=doubt)
    r = info.rank
    if keep is not None:
        r = len(keep)
        info = numeric_rank(A, rtol, rank=r, svd=info.singular_values, small_kept=doubt)
        fac = factor_rows(A, info.tol, keep=keep)
    else:
        fac = factor_rows(A, info.tol)
        if len(fac.keep) != r:  # greedy and SVD disagree: the rank decision is marginal
            fac = factor_rows(A, info.tol, keep=match_rank(A, fac.keep, r))
            notes.append(f"block {block.root}–{','.join(block.bodies)}: the greedy choice of "
                         f"independent equations disagreed with the SVD rank {r}; the rank is marginal")
    return r, fac, info, float_info


def match_rank(A, keep, r) -> list:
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


def dense_null(null) -> np.ndarray:
    """A block's null basis as a dense orthonormal matrix: itself, or a banded sparse
    one (:func:`mobility.mechanism.banded.banded_null`) orthonormalised, for what needs
    an orthonormal basis (the second-order test, the finite-mobility bracket)."""
    if isinstance(null, np.ndarray):
        return null
    N = null.toarray()
    return np.linalg.qr(N)[0] if N.shape[1] else N


def motion_basis(system, A, null, rtol: float):
    """The basis a block's motions are listed in: from
    :data:`mobility.mechanism.banded.COMPACT_MOTIONS` motions on, the banded one
    (:func:`mobility.mechanism.banded.banded_null`: each motion a short run of bodies,
    a scipy csc matrix), whichever route decided the rank, when one is found; else the
    orthonormal null basis itself, which :mod:`mobility.mechanism.motions` makes
    readable (:func:`mobility.linalg.canonical_basis`) when the block's motions are
    first read (a chain of 5,000 one-body blocks lists 100)."""
    if not isinstance(null, np.ndarray):
        return null  # already banded (the network route)
    if null.shape[1] >= banded.COMPACT_MOTIONS:
        import scipy.sparse as sp

        basis = banded.banded_null(sp.csr_matrix(A), system.d, null.shape[1], rtol * norm_bounds(A)[1])
        if basis is not None:
            return basis
    return null


def sigma_at(info, r: int) -> float | None:
    """σ_r of a block's singular values (the smallest a rank r keeps), None without an SVD."""
    s = info.singular_values
    return float(s[r - 1]) if 0 < r <= len(s) else None


def refactor(system, block, A, rtol: float, doubt: float, keep: list):
    """The factorisation of a block's Jacobian ``A`` with the kept rows ``keep`` given:
    by the loop equations when ``A`` is sparse (a big block), densely otherwise or
    when those do not certify it."""
    if not isinstance(A, np.ndarray):
        net = network.factor_block(system, block, A, rtol, doubt, keep)
        if net is not None:
            return net.fac
        A = A.toarray()
    return factor_rows(A, rtol, keep=keep)


def stable_choice(A, fac, rtol: float, sources, exact_rows=None, refactor=None):
    """The factorisation ``fac`` of a block's Jacobian ``A`` with its dependent rows
    chosen stably: within each source (a joint, contact or coupling, ``sources[i]``
    naming row i's), as many rows as ``fac`` makes dependent there, but the rows that
    carry the most of the self-stress, not the latest ones.

    The greedy choice (earliest rows kept, :func:`mobility.linalg.factor_rows`) names the
    latest row of a source with any share of the stress, however small: a spherical joint
    carrying a force along (0, 1, 10⁻⁶) is named by its equation along z, with
    coefficients of 10⁶, and by its equation along y when the 10⁻⁶ is 0. Here the
    source's share of the stresses (their rows of that source: a subspace, so the choice
    does not depend on the basis ``fac`` found) is made orthonormal, and its rows are
    taken by largest remaining norm (QR with column pivoting on its transpose [GVL
    §5.4.1]; within ``rtol`` of a tie, the later row): for one dependency, the row with the
    largest |λ|, so that row's coefficients on its own source are at most 1 and the
    choice moves only where two shares are equal. The sources named, and how many rows
    each, are the greedy's (the later sources in file order). A basis-exchange:
    the new dependent rows still complement a basis, since each source's share is
    invertible on its chosen rows and the shares are triangular by source [Oxley,
    Matroid Theory, §1.2].

    Returns ``fac`` when nothing changes, else ``factor_rows(A, ·, keep=…)`` of the new
    kept rows. ``exact_rows`` (a callable giving the block's exact rows, under
    ``--exact``): the new kept rows are checked independent in exact arithmetic first,
    and ``fac`` is kept if they are not. ``refactor(keep)``, when given, factorises
    instead of ``factor_rows`` (:func:`refactor`: a big block's loop equations)."""
    if not fac.dependent or not fac.keep:
        return fac
    rows_of: dict = {}
    for i, s in enumerate(sources):
        rows_of.setdefault(s, []).append(i)
    cols_of: dict = {}
    for j, i in enumerate(fac.dependent):
        cols_of.setdefault(sources[i], []).append(j)
    dependent = []
    single: dict = {}  # sources with one dependent row, by their number of rows
    for s, cols in cols_of.items():
        rows = rows_of[s]
        if len(cols) == len(rows):
            dependent += rows
        elif len(cols) == 1:
            single.setdefault(len(rows), []).append((rows, cols[0]))
        else:
            share = np.linalg.qr(fac.stresses[np.ix_(rows, cols)])[0]
            dependent += [rows[p] for p in most_carrying(share, rtol)]
    for group in single.values():
        # a one-column share: its row of largest |λ|, the last within the tie (most_carrying's
        # first step), for all of them at once (one stacked QR: LAPACK on each, as one by one)
        R = np.array([rows for rows, _ in group])
        share = np.linalg.qr(fac.stresses[R, np.array([c for _, c in group])[:, None]][:, :, None])[0][:, :, 0]
        dependent += R[np.arange(len(group)), _last_largest(share * share, rtol)].tolist()
    dependent.sort()
    if dependent == list(fac.dependent):
        return fac
    chosen = set(dependent)
    keep = [i for i in range(A.shape[0]) if i not in chosen]
    if exact_rows is not None:
        ex = exact_rows()
        if len(exact_row_profile([ex[i] for i in keep])[0]) != len(keep):
            return fac
    return refactor(keep) if refactor is not None else factor_rows(A, rtol, keep=keep)


def _last_largest(norms: np.ndarray, tie: float) -> np.ndarray:
    """For each row of ``norms`` (t × n), the last index of the entries within the
    relative ``tie`` of the row's largest."""
    top = norms.max(axis=1, keepdims=True)
    return norms.shape[1] - 1 - np.argmax((norms >= top * (1.0 - tie))[:, ::-1], axis=1)


def most_carrying(Q, tie: float) -> list:
    """Rows of the orthonormal columns Q (n × k), k of them, each the row of largest
    norm after the ones chosen are projected out (pivoted QR of Qᵀ); of rows tied within
    the relative ``tie``, the last.

    >>> most_carrying(np.array([[0.0], [1.0], [1e-6]]), 1e-9), most_carrying(np.eye(3)[:, :2], 1e-9)
    ([1], [1, 0])
    """
    Q = np.array(Q, dtype=float)
    chosen: list = []
    for _ in range(Q.shape[1]):
        norms = np.einsum("ij,ij->i", Q, Q)
        norms[chosen] = -1.0
        p = int(_last_largest(norms[None, :], tie)[0])
        chosen.append(p)
        u = Q[p] / np.sqrt(norms[p])
        Q -= np.outer(Q @ u, u)
    return chosen
