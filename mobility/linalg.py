"""Rank decisions: the one place that decides what is zero.

Floating point: the singular values of a (dimensionless) matrix, a relative
tolerance ``rtol`` (default ``1e-9``: a singular value counts when
``σ > rtol · σ_max``), the gap ``σ_r / σ_{r+1}`` between the smallest kept and
the largest dropped value, and a flag when the decision is not clear-cut
(dropped values above ``1e-12 σ_max``, i.e. not at round-off, or kept values
below ``1e-6 σ_max``).

Exact: rank, pivots and null spaces over the rationals with sympy's
``DomainMatrix`` (never ``Matrix.rank()``, which is orders of magnitude slower).

References
----------
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §5.4
   (rank-deficient least squares, numerical rank), §5.2 (Gram–Schmidt).
"""
from __future__ import annotations

import os
from contextlib import contextmanager
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = ["RTOL", "RankInfo", "numeric_rank", "null_space", "independent_rows",
           "exact_rank", "exact_independent_rows", "orthonormal_complement", "canonical_basis",
           "RowFactorization", "factor_rows", "blas_threads", "BIG_MATRIX"]

RTOL = 1e-9
ROUNDOFF = 1e-12
SMALL_KEPT = 1e-6
BIG_MATRIX = 400_000  # entries (≈ 630 × 630): from here a factorisation gains from BLAS threads


@contextmanager
def blas_threads(entries: int = 0):
    """Limit the BLAS threads (threadpoolctl) for the factorisations inside:
    one thread for matrices below :data:`BIG_MATRIX` entries, where threads
    only add synchronisation (many small SVDs with the default thread pool ran
    5–24× slower than with one thread on a loaded 2-core machine), and every
    idle core for a bigger one (:func:`big_matrix_threads`). Without
    threadpoolctl, nothing changes.

    >>> with blas_threads(10):
    ...     float(np.linalg.svd(np.eye(3), compute_uv=False).sum())
    3.0
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        yield
        return
    n = 1 if entries < BIG_MATRIX else big_matrix_threads()
    with threadpool_limits(limits=n, user_api="blas"):
        yield


def big_matrix_threads() -> int:
    """BLAS threads for one big factorisation: ``MOBILITY_THREADS`` if set, else
    the cores left idle (usable cores minus the 1-minute load average, at least
    one). On a busy machine a second BLAS thread that has to wait for a core
    makes a big SVD several times slower (measured: comb of 400 cranks, 2-core
    machine at load 15, 9.7 s with one thread, 68 s with two)."""
    env = os.environ.get("MOBILITY_THREADS", "").strip()
    if env:
        try:
            return max(1, int(env))
        except ValueError:
            pass
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):  # pragma: no cover - no load average
        load = 0.0
    return max(1, min(cores, int(cores - load + 0.5)))


@dataclass(frozen=True)
class RankInfo:
    """Numerical rank of a matrix with the evidence for it.

    ``singular_values`` descending; ``tol`` the absolute threshold used;
    ``gap`` = σ_r / σ_{r+1} (``inf`` when nothing was dropped or σ_{r+1} = 0);
    ``clear`` False when the decision is in doubt.
    """

    rank: int
    singular_values: np.ndarray
    tol: float
    gap: float
    clear: bool

    @property
    def smallest_kept(self) -> float:
        return float(self.singular_values[self.rank - 1]) if self.rank else 0.0

    @property
    def largest_dropped(self) -> float:
        s = self.singular_values
        return float(s[self.rank]) if self.rank < len(s) else 0.0


def numeric_rank(A, rtol: float = RTOL, rank: int | None = None, svd=None) -> RankInfo:
    """Numerical rank of A from its singular values.

    ``rank`` forces the rank (e.g. to an exactly computed one) while still
    reporting the gap at that rank.

    >>> numeric_rank(np.array([[1.0, 0], [0, 1e-14]])).rank
    1
    """
    A = np.asarray(A, dtype=float)
    if A.size == 0:
        return RankInfo(0, np.zeros(0), 0.0, float("inf"), True)
    s = np.linalg.svd(A, compute_uv=False) if svd is None else svd
    smax = float(s[0]) if len(s) else 0.0
    tol = rtol * max(smax, 1e-300)
    r = int(np.sum(s > tol)) if rank is None else int(rank)
    kept = float(s[r - 1]) if r else 0.0
    dropped = float(s[r]) if r < len(s) else 0.0
    gap = float("inf") if dropped == 0.0 else (kept / dropped if r else 0.0)
    clear = True
    if smax > 0:
        if dropped > ROUNDOFF * smax:
            clear = False
        if r and kept < SMALL_KEPT * smax:
            clear = False
    return RankInfo(r, s, tol, gap, clear)


def null_space(A, rank: int) -> np.ndarray:
    """Orthonormal basis (n x (n - rank)) of the right null space of A (m x n),
    from the SVD with the rank given."""
    A = np.asarray(A, dtype=float)
    n = A.shape[1]
    if A.shape[0] == 0:
        return np.eye(n)
    _, _, vt = np.linalg.svd(A, full_matrices=True)
    return vt[rank:].T.copy()


def canonical_basis(N: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """A readable basis of span(N) (n x k): the reduced row echelon form of Nᵀ,
    so each basis vector has a 1 at its own pivot coordinate (the earliest
    coordinates first) and 0 at the others' pivots; columns scaled to unit
    length. A box free on a table gets vx, vy and ωz instead of a rotated mix.

    >>> canonical_basis(np.array([[0.6, 0.8], [0.8, -0.6], [0.0, 0.0]])).round(12).tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    N = np.asarray(N, dtype=float)
    if N.size == 0:
        return N
    M = N.T.copy()  # k x n
    k, n = M.shape
    row = 0
    scale = max(float(np.abs(M).max()), 1e-300)
    for col in range(n):
        if row == k:
            break
        p = row + int(np.argmax(np.abs(M[row:, col])))
        if abs(M[p, col]) <= tol * scale:
            continue
        M[[row, p]] = M[[p, row]]
        M[row] /= M[row, col]
        for r in range(k):
            if r != row:
                M[r] -= M[r, col] * M[row]
        row += 1
    B = M[:row].T
    return B / np.linalg.norm(B, axis=0)


def orthonormal_complement(basis: np.ndarray, within: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the part of span(``within``) orthogonal to
    span(``basis``) (both column bases, ``within`` orthonormal)."""
    if basis.size == 0:
        return within
    q, _ = np.linalg.qr(basis)
    rest = within - q @ (q.T @ within)
    u, s, _ = np.linalg.svd(rest, full_matrices=False)
    k = within.shape[1] - basis.shape[1]
    return u[:, :max(k, 0)]


def independent_rows(A, tol: float) -> list[int]:
    """Rows of A that are independent of the rows before them, in order
    (greedy Gram–Schmidt with re-orthogonalisation, see :func:`factor_rows`):
    the earliest rows are kept, so later rows in file order are the dependent
    ones. A row counts as new when its residual after projection exceeds ``tol``.

    >>> independent_rows(np.array([[1.0, 0], [2, 0], [0, 1]]), 1e-9)
    [0, 2]
    """
    return _greedy_rows(np.asarray(A, dtype=float), tol)[0]


def _greedy_rows(A: np.ndarray, tol: float, chunk: int = 48):
    """(kept rows, Q): the greedy choice of :func:`independent_rows` and an
    orthonormal basis Q (n x r) of the kept rows' span, column j built from
    kept row j (so ``A[keep] @ Q`` is lower triangular).

    Blocked classical Gram–Schmidt, twice ("CGS2", numerically equivalent to
    modified Gram–Schmidt with re-orthogonalisation [GVL §5.2.9; Giraud et
    al., Numer. Math. 101 (2005)]): each chunk of rows is projected on the
    basis so far with two matrix products, then rows are taken one by one
    against the chunk's own new vectors. Same decisions as the row-by-row
    loop, at the cost of matrix products instead of m·r Python steps.
    """
    m, n = A.shape
    Q = np.zeros((n, min(m, n)))
    r = 0
    keep: list[int] = []
    for s0 in range(0, m, chunk):
        C = A[s0:s0 + chunk].copy()
        if r:
            Qr = Q[:, :r]
            C -= (C @ Qr) @ Qr.T
            C -= (C @ Qr) @ Qr.T
        start = r
        for t in range(C.shape[0]):
            v = C[t]
            if r > start:
                Qc = Q[:, start:r]
                v = v - Qc @ (v @ Qc)
                v = v - Qc @ (v @ Qc)
            nv = float(np.linalg.norm(v))
            if nv > tol and r < n:
                Q[:, r] = v / nv
                r += 1
                keep.append(s0 + t)
    return keep, Q[:, :r]


def _complement(Q: np.ndarray, n: int) -> np.ndarray:
    """An orthonormal basis (n x (n − r)) of the orthogonal complement of the
    orthonormal columns Q (n x r)."""
    r = Q.shape[1]
    k = n - r
    if k <= 0:
        return np.zeros((n, 0))
    if r == 0:
        return np.eye(n)
    if n <= 400 or 4 * k > n:
        full, _ = np.linalg.qr(Q, mode="complete")
        return full[:, r:].copy()
    # Big with a small complement: project k + 8 fixed pseudo-random vectors
    # off Q (twice) and keep their k leading left singular vectors.
    X = np.random.default_rng(0).standard_normal((n, k + 8))
    X -= Q @ (Q.T @ X)
    X -= Q @ (Q.T @ X)
    u, _, _ = np.linalg.svd(X, full_matrices=False)
    return u[:, :k].copy()


@dataclass(frozen=True)
class RowFactorization:
    """Everything the mechanism analysis needs from one matrix A (m x n), from
    one greedy orthogonalisation of its rows.

    ``keep``: the independent rows (earliest first); ``dependent``: the others;
    ``coefficients`` (len(dependent) x len(keep)): ``A[dependent] =
    coefficients @ A[keep]``; ``stresses`` (m x len(dependent)): a basis of
    the left null space, column j with 1 at ``dependent[j]``, ``−coefficients[j]``
    at ``keep`` and 0 elsewhere; ``null``: an orthonormal basis (n x (n − r))
    of the right null space.
    """

    keep: list
    dependent: list
    coefficients: np.ndarray
    stresses: np.ndarray
    null: np.ndarray


def factor_rows(A, tol: float, keep: list | None = None) -> RowFactorization:
    """Independent rows, dependent rows' coefficients, the states of
    self-stress and the null space of A from one factorisation.

    With the kept rows' orthonormal basis Q (their Gram–Schmidt), A[keep] = T Qᵀ
    with T lower triangular, and every dependent row a = c·A[keep] satisfies
    a Q = c T: all coefficients come from one triangular solve with many
    right-hand sides (Tᵀ Cᵀ = (A[dependent] Q)ᵀ) instead of a least-squares
    solve each [GVL §5.3]. ``keep`` may be given (an exact or corrected
    choice); Q is then rebuilt from those rows.

    >>> f = factor_rows(np.array([[1.0, 0], [2, 0], [0, 1]]), 1e-9)
    >>> f.keep, f.dependent, f.coefficients.round(12).tolist()
    ([0, 2], [1], [[2.0, 0.0]])
    >>> (f.stresses[:, 0].round(12) + 0.0).tolist(), f.null.shape
    ([-2.0, 1.0, 0.0], (2, 0))
    """
    A = np.asarray(A, dtype=float)
    m, n = A.shape
    if keep is None:
        keep, Q = _greedy_rows(A, tol)
    else:
        keep = list(keep)
        Q, _ = np.linalg.qr(A[keep].T) if keep else (np.zeros((n, 0)), None)
    kept = set(keep)
    dependent = [i for i in range(m) if i not in kept]
    r = len(keep)
    if dependent and r:
        T = A[keep] @ Q
        B = A[dependent] @ Q
        if r > 200:  # scipy.linalg costs 0.3 s to import: only where the triangular solve pays
            from scipy.linalg import solve_triangular
            C = solve_triangular(T, B.T, trans="T", lower=True).T
        else:
            C = np.linalg.solve(T.T, B.T).T
    else:
        C = np.zeros((len(dependent), r))
    S = np.zeros((m, len(dependent)))
    if dependent:
        S[dependent, np.arange(len(dependent))] = 1.0
        if r:
            S[keep, :] = -C.T
    return RowFactorization(keep, dependent, C, S, _complement(Q, n))


def _domain_matrix(rows):
    from sympy import QQ
    from sympy.polys.matrices import DomainMatrix

    rows = [[QQ(int(Fraction(x).numerator), int(Fraction(x).denominator)) for x in r] for r in rows]
    ncols = len(rows[0]) if rows else 0
    return DomainMatrix(rows, (len(rows), ncols), QQ)


def exact_rank(rows) -> int:
    """Exact rank of a matrix of rationals (a list of rows of Fractions/ints).

    >>> from fractions import Fraction as F
    >>> exact_rank([[F(1, 3), 1], [1, 3]])
    1
    """
    if not rows or not rows[0]:
        return 0
    return int(_domain_matrix(rows).rank())


def exact_independent_rows(rows) -> list[int]:
    """The earliest independent rows, exactly: the pivot columns of the reduced
    row echelon form of the transpose."""
    if not rows or not rows[0]:
        return []
    dm = _domain_matrix(rows).transpose()
    _, pivots = dm.rref()
    return sorted(int(p) for p in pivots)
