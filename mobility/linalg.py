"""Floating-point rank decisions: numeric rank from singular values, null
spaces and readable bases, the greedy factorisation of a matrix's rows, a rank
certified from that factorisation's bounds, and the BLAS threads they run on.
The tolerances they decide with are in :mod:`mobility.tolerances`; exact rank
over the rationals in :mod:`mobility.exact_rank`.

A singular value of a (dimensionless) matrix counts when ``σ > rtol · σ_max``
(default :data:`mobility.tolerances.RTOL`, ``1e-9``); the evidence is the gap
``σ_r / σ_{r+1}`` between the smallest kept and the largest dropped value, and a
flag when the decision is not clear-cut (dropped values above ``1e-12 σ_max``,
i.e. not at round-off, or kept values below the doubt threshold,
:func:`mobility.tolerances.doubt_threshold`).

References
----------
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §5.4
   (rank-deficient least squares, numerical rank), §5.2 (Gram–Schmidt),
   §5.3 (triangular solves), §2.3 (norm bounds).
"""
from __future__ import annotations

import math
import os
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from mobility.tolerances import ROUNDOFF, RTOL, SMALL_KEPT

__all__ = ["RankInfo", "numeric_rank", "numeric_ranks", "stacked_ranks", "null_space", "independent_rows",
           "orthonormal_complement", "canonical_basis", "RowFactorization", "factor_rows", "norm_bounds",
           "certified_rank", "blas_threads", "big_matrix_threads", "BIG_MATRIX"]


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
    ``clear`` False when the decision is in doubt; ``doubtful_kept`` /
    ``doubtful_dropped`` how many kept / dropped values are in doubt.
    ``evidence``: ``"singular values"`` (an SVD), or ``"bounds"``
    (:func:`certified_rank`: no singular values, ``kept_bound`` ≤ σ_r and
    ``dropped_bound`` ≥ σ_{r+1}, and ``gap`` a lower bound).
    """

    rank: int
    singular_values: np.ndarray
    tol: float
    gap: float
    clear: bool
    doubtful_kept: int = 0
    doubtful_dropped: int = 0
    kept_bound: float | None = None
    dropped_bound: float | None = None
    evidence: str = "singular values"

    @property
    def smallest_kept(self) -> float:
        """σ_r, or its lower bound (``evidence == "bounds"``)."""
        if self.kept_bound is not None:
            return float(self.kept_bound)
        return float(self.singular_values[self.rank - 1]) if self.rank else 0.0

    @property
    def largest_dropped(self) -> float:
        """σ_{r+1}, or its upper bound (``evidence == "bounds"``)."""
        if self.dropped_bound is not None:
            return float(self.dropped_bound)
        s = self.singular_values
        return float(s[self.rank]) if self.rank < len(s) else 0.0


def numeric_rank(A, rtol: float = RTOL, rank: int | None = None, svd=None,
                 small_kept: float = SMALL_KEPT) -> RankInfo:
    """Numerical rank of A from its singular values.

    ``rank`` forces the rank (e.g. to an exactly computed one) while still
    reporting the gap at that rank; ``small_kept`` is the relative threshold
    below which a kept value is doubtful (:func:`doubt_threshold`).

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
    dk = int(np.sum(s[:r] <= small_kept * smax)) if smax > 0 else 0
    dd = int(np.sum(s[r:] > ROUNDOFF * smax)) if smax > 0 else 0
    return RankInfo(r, s, tol, gap, dk == 0 and dd == 0, dk, dd)


def stacked_ranks(s, rtol: float = RTOL, small_kept: float = SMALL_KEPT) -> list[RankInfo]:
    """:func:`numeric_rank` of many matrices of one shape from their singular values
    ``s`` (one row a matrix, descending), the same decisions and numbers worked out
    for all rows at once (a tree's thousands of one-body blocks).

    >>> [(i.rank, i.clear) for i in stacked_ranks(np.array([[2.0, 1.0], [1.0, 1e-14], [0.0, 0.0]]))]
    [(2, True), (1, True), (0, True)]
    """
    s = np.asarray(s, dtype=float)
    k, p = s.shape
    if p == 0:
        return [numeric_rank(np.zeros((0, 0))) for _ in range(k)]
    smax = s[:, 0]
    tol = rtol * np.maximum(smax, 1e-300)
    r = np.sum(s > tol[:, None], axis=1)
    at = np.arange(k)
    kept = np.where(r > 0, s[at, np.maximum(r - 1, 0)], 0.0)
    dropped = np.concatenate([s, np.zeros((k, 1))], axis=1)[at, r]
    with np.errstate(divide="ignore", invalid="ignore"):
        gap = np.where(dropped == 0.0, np.inf, np.where(r > 0, kept / np.where(dropped == 0.0, 1.0, dropped), 0.0))
    below = np.arange(p)[None, :] < r[:, None]
    dk = np.where(smax > 0, np.sum(below & (s <= (small_kept * smax)[:, None]), axis=1), 0)
    dd = np.where(smax > 0, np.sum(~below & (s > (ROUNDOFF * smax)[:, None]), axis=1), 0)
    return [RankInfo(int(r[i]), s[i], float(tol[i]), float(gap[i]), bool(dk[i] == 0 and dd[i] == 0),
                     int(dk[i]), int(dd[i])) for i in range(k)]


def numeric_ranks(mats, rtol: float = RTOL) -> list[int]:
    """The :func:`numeric_rank` of each matrix of a list, with one batched SVD
    per shape (many small matrices: one LAPACK call instead of one each).

    >>> numeric_ranks([np.eye(3), np.ones((3, 3)), np.zeros((2, 3))])
    [3, 1, 0]
    """
    out = [0] * len(mats)
    by_shape: dict = {}
    for i, M in enumerate(mats):
        M = np.asarray(M, dtype=float)
        if M.size:
            by_shape.setdefault(M.shape, []).append((i, M))
    for items in by_shape.values():
        s = np.linalg.svd(np.stack([M for _, M in items]), compute_uv=False)
        for (i, _), info in zip(items, stacked_ranks(s, rtol)):
            out[i] = info.rank
    return out


def null_space(A, rank: int) -> np.ndarray:
    """Orthonormal basis (n x (n - rank)) of the right null space of A (m x n),
    from the SVD with the rank given."""
    A = np.asarray(A, dtype=float)
    n = A.shape[1]
    if A.shape[0] == 0:
        return np.eye(n)
    if rank >= n:              # full column rank: no null space, no SVD
        return np.zeros((n, 0))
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
        f = M[:, col].copy()
        f[row] = 0.0
        # every other row's entry in this column to 0: one rank-1 update (the columns
        # before this one are 0 in M[row] already)
        M[:, col:] -= np.outer(f, M[row, col:])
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


def _greedy_rows(A: np.ndarray, tol: float, chunk: int = 48, step=None):
    """(kept rows, Q, H, residuals): the greedy choice of
    :func:`independent_rows`; an orthonormal basis Q (n x r) of the kept rows'
    span, column j built from kept row j; the coefficients H (m x r) of every
    row on Q as the orthogonalisation found them (``A ≈ H Qᵀ``: ``H[keep]`` is
    lower triangular with the kept rows' residuals on its diagonal; a
    dependent row lacks only its components on vectors added after it, which
    are below its residual); and each row's residual norm when it was decided
    (its distance to the span of the rows kept before it: the greedy's
    evidence, :func:`certified_rank`).

    Blocked classical Gram–Schmidt, twice ("CGS2", numerically equivalent to
    modified Gram–Schmidt with re-orthogonalisation [GVL §5.2.9; Giraud et
    al., Numer. Math. 101 (2005)]): each chunk of rows is projected on the
    basis so far with two matrix products, then rows are taken one by one
    against the chunk's own new vectors, twice. A row within ``tol`` of the
    basis after the first projection is dependent whatever the second finds
    (a projection only shortens it), so it is not projected again. Same
    decisions as the row-by-row loop, at the cost of matrix products instead
    of m·r Python steps. (A selective second pass, DGKS's 1/√2 test, was
    measured: it lost orthogonality to 3e-11 on the comb, whose rows shrink
    again against their chunk's own vectors, so every row gets both passes.)
    """
    m, n = A.shape
    Qt = np.zeros((min(m, n), n))  # the basis as rows: contiguous to read and to extend
    H = np.zeros((m, min(m, n)))
    r = 0
    keep: list[int] = []
    res = np.zeros(m)
    tol2 = tol * tol
    for s0 in range(0, m, chunk):
        C = A[s0:s0 + chunk].copy()
        Hc = H[s0:s0 + chunk]
        if r:
            Qr = Qt[:r]
            cols = np.flatnonzero(np.any(C != 0.0, axis=0))  # a Jacobian's rows touch few columns
            P = C[:, cols] @ Qr[:, cols].T if 2 * len(cols) < n else C @ Qr.T
            C -= P @ Qr
            Hc[:, :r] = P
            again = np.flatnonzero(np.einsum("ij,ij->i", C, C) > tol2)  # CGS2; within tol: dependent
            if len(again):
                P2 = C[again] @ Qr.T
                C[again] -= P2 @ Qr
                Hc[again, :r] += P2
        start = r
        for t in range(C.shape[0]):
            v = C[t]
            if r > start:
                Qc = Qt[start:r]
                p = Qc @ v
                v = v - p @ Qc
                if float(v @ v) > tol2:
                    p2 = Qc @ v
                    v = v - p2 @ Qc
                    p = p + p2
                Hc[t, start:r] = p
            nv = math.sqrt(float(v @ v))
            res[s0 + t] = nv
            if nv > tol and r < n:
                Qt[r] = v / nv
                Hc[t, r] = nv
                r += 1
                keep.append(s0 + t)
        if step is not None:
            step(C.shape[0])
    return keep, Qt[:r].T, H[:, :r], res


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
    of the right null space. From the greedy choice (``keep`` not given):
    ``residuals``, each row's distance to the span of the rows kept before it,
    and ``kept_lower``, a lower bound on the smallest singular value of
    ``A[keep]`` (:func:`certified_rank`); else None.
    """

    keep: list
    dependent: list
    coefficients: np.ndarray
    stresses: np.ndarray
    null: np.ndarray
    residuals: np.ndarray | None = None
    kept_lower: float | None = None


def factor_rows(A, tol: float, keep: list | None = None, step=None) -> RowFactorization:
    """Independent rows, dependent rows' coefficients, the states of
    self-stress and the null space of A from one factorisation.

    With the kept rows' orthonormal basis Q (their Gram–Schmidt), A[keep] = T Qᵀ
    with T lower triangular, and every dependent row a = c·A[keep] satisfies
    a Q = c T: all coefficients come from one triangular solve with many
    right-hand sides (Tᵀ Cᵀ = (A[dependent] Q)ᵀ) instead of a least-squares
    solve each [GVL §5.3]. ``keep`` may be given (an exact or corrected
    choice); Q is then rebuilt from those rows. ``step(n)``, if given, is
    called as the greedy finishes each chunk of n rows (a progress bar).

    >>> f = factor_rows(np.array([[1.0, 0], [2, 0], [0, 1]]), 1e-9)
    >>> f.keep, f.dependent, f.coefficients.round(12).tolist()
    ([0, 2], [1], [[2.0, 0.0]])
    >>> (f.stresses[:, 0].round(12) + 0.0).tolist(), f.null.shape
    ([-2.0, 1.0, 0.0], (2, 0))
    """
    A = np.asarray(A, dtype=float)
    m, n = A.shape
    res = H = None
    if keep is None:
        keep, Q, H, res = _greedy_rows(A, tol, step=step)
    else:
        keep = list(keep)
        Q, _ = np.linalg.qr(A[keep].T) if keep else (np.zeros((n, 0)), None)
    kept = set(keep)
    dependent = [i for i in range(m) if i not in kept]
    r = len(keep)
    # T = A[keep] Q and B = A[dependent] Q: from the orthogonalisation's own coefficients
    T = (H[keep] if H is not None else A[keep] @ Q) if r else np.zeros((0, 0))
    lower = _triangular_sigma_min_lower(T) if res is not None else None
    if dependent and r:
        B = H[dependent] if H is not None else A[dependent] @ Q
        if r > 200:  # where the triangular solve pays (LU's 2r³/3 flops avoided)
            C = _solve_upper(T.T, B.T).T
        else:
            C = np.linalg.solve(T.T, B.T).T
    else:
        C = np.zeros((len(dependent), r))
    S = np.zeros((m, len(dependent)))
    if dependent:
        S[dependent, np.arange(len(dependent))] = 1.0
        if r:
            S[keep, :] = -C.T
    return RowFactorization(keep, dependent, C, S, _complement(Q, n), res, lower)


#: Triangular systems up to this order are solved (inverted) by LAPACK through numpy;
#: bigger ones split in two, their off-diagonal block applied by one matrix product.
_TRIANGLE_BASE = 64


def _solve_upper(U: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """X with U X = Y, U upper triangular (r x r), by blocks: [U11 U12; 0 U22] gives
    X2 = U22⁻¹ Y2, then X1 = U11⁻¹ (Y1 − U12 X2) [GVL §3.1.4, block back substitution]:
    r²k flops, nearly all in matrix products (numpy has no triangular solve, and
    scipy.linalg costs 0.3 s to import)."""
    r = U.shape[0]
    if r <= _TRIANGLE_BASE:
        return np.linalg.solve(U, Y)
    h = r // 2
    X2 = _solve_upper(U[h:, h:], Y[h:])
    X1 = _solve_upper(U[:h, :h], Y[:h] - U[:h, h:] @ X2)
    return np.concatenate([X1, X2])


def _inverse_lower(T: np.ndarray) -> np.ndarray:
    """T⁻¹ of a lower triangular T with a nonzero diagonal, by blocks:
    [T11 0; T21 T22]⁻¹ = [T11⁻¹ 0; −T22⁻¹ T21 T11⁻¹ T22⁻¹] (r³/3 flops, in matrix products).

    >>> _inverse_lower(np.array([[2.0, 0], [1, 4]])).tolist()
    [[0.5, 0.0], [-0.125, 0.25]]
    """
    r = T.shape[0]
    if r <= _TRIANGLE_BASE:
        return np.linalg.inv(T)
    h = r // 2
    A, D = _inverse_lower(T[:h, :h]), _inverse_lower(T[h:, h:])
    out = np.zeros_like(T)
    out[:h, :h], out[h:, h:] = A, D
    out[h:, :h] = -D @ (T[h:, :h] @ A)
    return out


def _triangular_sigma_min_lower(T: np.ndarray) -> float:
    """A lower bound on the smallest singular value of the lower triangular T
    (r x r, its upper triangle zero): ``1/‖T⁻¹‖₂ ≥ 1/min(‖T⁻¹‖_F, √(‖T⁻¹‖₁‖T⁻¹‖_∞))`` [GVL §2.3.3] with
    T⁻¹ from one triangular inversion (r³/3 flops, :func:`_inverse_lower`);
    0 when T is singular.

    >>> _triangular_sigma_min_lower(np.array([[2.0, 0], [0, 0.5]]))
    0.5
    """
    r = T.shape[0]
    if r == 0:
        return float("inf")
    if not np.all(np.isfinite(T)) or np.any(np.diag(T) == 0):
        return 0.0
    Ti = _inverse_lower(T)
    fro = float(np.linalg.norm(Ti))
    a = np.abs(Ti, out=Ti)  # in place: T⁻¹ is not needed beyond its norms
    bound = min(fro, float(np.sqrt(a.sum(axis=0).max() * a.sum(axis=1).max())))
    return 1.0 / bound if bound > 0 and np.isfinite(bound) else 0.0


def norm_bounds(A, steps: int = 3) -> tuple[float, float]:
    """(lower, upper) bounds on the largest singular value σ₁ of A (dense, or a
    scipy sparse matrix), without an SVD: the lower from the largest row norm and
    a few power steps (‖Aᵀ A x‖/‖A x‖ ≤ σ₁), the upper
    ``min(‖A‖_F, √(‖A‖₁‖A‖_∞))`` [GVL §2.3.2].

    >>> lo, hi = norm_bounds(np.diag([3.0, 1.0]))
    >>> bool(lo <= 3.0 <= hi), round(lo, 6)
    (True, 3.0)
    >>> import scipy.sparse as sp
    >>> norm_bounds(sp.csr_matrix(np.diag([3.0, 1.0]))) == (lo, hi)
    True
    """
    if hasattr(A, "tocsr"):  # a scipy sparse matrix: the same bounds from its nonzeros
        if A.nnz == 0:
            return 0.0, 0.0
        a = abs(A)
        rows = np.asarray(A.multiply(A).sum(axis=1), dtype=float).ravel()
        fro = float(np.sqrt(rows.sum()))
        x = np.asarray(A[int(np.argmax(rows))].toarray(), dtype=float).ravel()
    else:
        A = np.asarray(A, dtype=float)
        if A.size == 0:
            return 0.0, 0.0
        a = np.abs(A)
        rows = np.einsum("ij,ij->i", A, A)
        fro = float(np.linalg.norm(A))
        x = A[int(np.argmax(rows))].copy()
    hi = min(fro, float(np.sqrt(a.sum(axis=0).max() * a.sum(axis=1).max())), _collatz_wielandt(a))
    lo = float(np.sqrt(rows.max()))
    for _ in range(steps):
        y = A @ x
        ny = float(np.linalg.norm(y))
        if ny == 0:
            break
        x = A.T @ y
        nx = float(np.linalg.norm(x))
        lo = max(lo, nx / ny)
        x /= max(nx, 1e-300)
    return min(lo, hi), hi


def _collatz_wielandt(a, steps: int = 4) -> float:
    """An upper bound on σ₁ of A from ``a`` = |A| (entrywise): σ₁(A)² = ρ(AᵀA) ≤
    ρ(|A|ᵀ|A|) ≤ max_i (C x)_i / x_i for C = |A|ᵀ|A| and any x > 0 (Collatz–Wielandt
    [Horn & Johnson, *Matrix Analysis*, 2nd ed., Cor. 8.1.29]), x taken from a few
    power steps on C; tighter than √(‖A‖₁‖A‖_∞) where a column meets many rows (a
    grasped object's columns)."""
    x = np.ones(a.shape[1])
    best = float("inf")
    for _ in range(steps):
        y = np.asarray(a.T @ (a @ x), dtype=float).ravel()
        best = min(best, float(np.max(y / x)))
        top = float(y.max())
        if not top > 0:
            return 0.0
        x = y / top + 1e-12  # positive: the bound holds for any x > 0
    return float(np.sqrt(best))


def certified_rank(fac: RowFactorization, shape, rtol: float, lo: float, hi: float,
                   small_kept: float = SMALL_KEPT) -> RankInfo | None:
    """The rank :func:`numeric_rank` would give, with a clear decision,
    certified from one greedy row factorisation instead of an SVD; None when
    the bounds cannot certify it (then take the SVD).

    With σ₁ ∈ [``lo``, ``hi``] (:func:`norm_bounds`), the kept rows' Q and
    ``T = A[keep] Q``, and the residual rows ``R = A − A Q Qᵀ``:

    - σ_r(A) ≥ σ_r(A Q) ≥ σ_min(T) ≥ ``fac.kept_lower`` (interlacing: rows
      removed or columns projected away lower singular values);
    - σ_{r+1}(A) ≤ ‖R‖₂ ≤ ρ = (Σ residual² of the dependent rows)^½ (Weyl:
      A Q Qᵀ has rank r);
    - every greedy decision lies outside the band [rtol·lo, rtol·hi], so the
      greedy at the SVD's own threshold rtol·σ₁ keeps the same rows.

    Clear-cut as :func:`numeric_rank` means: no kept σ at or below
    ``small_kept``·σ₁ and no dropped σ above ROUNDOFF·σ₁; certified when
    ``kept_lower > small_kept·hi`` and ``ρ ≤ ROUNDOFF·lo``. The RankInfo then
    has no singular values: ``kept_bound`` and ``dropped_bound`` are the
    bounds, ``gap`` their ratio (a lower bound on σ_r/σ_{r+1}).

    >>> A = np.array([[1.0, 0, 0], [0, 1, 0], [1, 1, 0]])
    >>> lo, hi = norm_bounds(A)
    >>> info = certified_rank(factor_rows(A, 1e-9 * hi), A.shape, 1e-9, lo, hi)
    >>> info.rank, info.clear, info.evidence
    (2, True, 'bounds')
    """
    if fac.residuals is None or fac.kept_lower is None or hi <= 0 or lo <= 0:
        return None
    res = fac.residuals
    if np.any((res >= rtol * lo) & (res <= rtol * hi)):
        return None
    rho = float(np.sqrt(np.sum(res[fac.dependent] ** 2))) if fac.dependent else 0.0
    r = len(fac.keep)
    kept = fac.kept_lower if r else 0.0
    if r and not kept > small_kept * hi:
        return None
    if not rho <= ROUNDOFF * lo:
        return None
    gap = float("inf") if rho == 0.0 else (kept / rho if r else 0.0)
    return RankInfo(r, np.zeros(0), rtol * hi, gap, True, kept_bound=kept, dropped_bound=rho,
                    evidence="bounds")


#: python-flint for dense rational blocks when it is installed; False (or the
