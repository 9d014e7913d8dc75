"""Certified lower bounds on the smallest singular value of sparse rows.

What the network route (:mod:`mobility.mechanism.network`) needs for its evidence:
σ_r(J) ≥ σ_min(J_keep) by interlacing, and σ_min(J_keep) bounded *below*, since a
value that is too large would certify a rank that is too high (fewer motions than the
mechanism has). The smallest eigenvalue θ of the Gram matrix G = J_keep J_keepᵀ is
estimated (:func:`gram_min_banded` when G is narrowly banded in the rows' order, a
loop's or a chain's joints in file order; else shift-invert Lanczos, ARPACK), and the
estimate, which lies above λ_min(G), is then proved a bound less a hair: a
factorisation of G − s·I, s a hair below θ, checked a posteriori
(:func:`certified_lower`, :func:`certified_lower_sparse`) shows λ_min(G) ≥ s − ‖Δ‖₂
whatever the factorisation's own round-off, and the round-off of forming G is
subtracted (:func:`gram_rounding`).

References
----------
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §2.3 (norms),
   §4.5 (block tridiagonal Cholesky), §8.1 (Courant–Fischer), §8.2.4 (orthogonal
   iteration), §10.1 (Lanczos).
.. [Higham] N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed.,
   SIAM 2002, §3.1 and §3.5 (round-off of inner and matrix products), Thm 9.3 (LU).
.. [Rump] S. M. Rump, "Verification of positive definiteness", BIT 46 (2006) 433–452.
.. [Parlett] B. N. Parlett, *The Symmetric Eigenvalue Problem*, SIAM 1998 (Kato–Temple).
"""
from __future__ import annotations

import numpy as np

__all__ = ["sigma_min_lower", "gram_min_banded", "certified_lower", "certified_lower_sparse", "gram_rounding"]

#: Below this many rows σ_min comes from a dense SVD of the rows.
DENSE_KEPT = 400


def sigma_min_lower(J) -> float | None:
    """A lower bound on σ_min of a sparse matrix with more columns than rows (its rows
    independent), or None when none is found (the caller then takes the dense path): a
    dense SVD of a few rows (backward stable: the computed σ_min is within a few units
    of round-off of σ₁ of the true one); for more, from the Gram matrix G = J Jᵀ: when G
    is narrowly banded in the rows' order (a loop's or a chain's joints in file order)
    the certified bound of :func:`gram_min_banded`, else shift-invert Lanczos (ARPACK)
    for an estimate that :func:`certified_lower_sparse` makes a bound; either less the
    round-off of forming G (:func:`gram_rounding`).

    >>> import scipy.sparse as sp
    >>> n = 600                                      # above DENSE_KEPT: the banded route
    >>> J = sp.diags([np.ones(n), -0.5 * np.ones(n)], [0, 1], shape=(n, n + 1), format="csr")
    >>> s = np.linalg.svd(J.toarray(), compute_uv=False)[-1]
    >>> bound = sigma_min_lower(J)
    >>> bool(bound <= s), round(float(bound / s), 3)
    (True, 1.0)
    """
    r = J.shape[0]
    if r == 0:
        return float("inf")
    if r <= DENSE_KEPT:
        return float(np.linalg.svd(J.toarray(), compute_uv=False)[-1])
    G = (J @ J.T).tocoo()
    found = gram_min_banded(G)
    # no banded bound (a wide band, no shift certified): ARPACK and the general certificate
    lower = found[1] if found is not None else _arpack_lower(G)
    if lower is None:
        return None
    lower -= gram_rounding(J)  # of the exact J Jᵀ, not of the G computed
    return float(np.sqrt(lower)) if lower > 0 else None


def _arpack_lower(G) -> float | None:
    """A certified lower bound on λ_min(G) from ARPACK's shift-invert estimate
    (:func:`certified_lower_sparse` at the :data:`SHIFTS` of it), or None."""
    from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, eigsh

    try:
        # a fixed generic start vector: ARPACK's default is random, and the report's
        # smallest kept singular value then changed in its last digits from run to run
        v0 = np.random.default_rng(0).standard_normal(G.shape[0])
        lam = float(eigsh(G.tocsc(), k=1, sigma=0.0, which="LM", return_eigenvectors=False, tol=1e-10,
                          v0=v0)[0])
    except (ArpackError, ArpackNoConvergence, RuntimeError, ValueError):
        return None
    if not lam > 0:
        return None
    for f in SHIFTS:  # the estimate made a bound, as on the banded route
        lower = certified_lower_sparse(G, lam * f)
        if lower is not None:
            return lower
    return None


#: The widest band (largest |i − j| of a nonzero G_ij) :func:`gram_min_banded` takes.
BAND = 24

#: Vectors of :func:`gram_min_banded`'s orthogonal iteration, and its most steps.
_SUBSPACE = 12
_ITERATIONS = 60

#: The fewest rows of a block of :func:`gram_min_banded` (a wider block than the band
#: needs is still block tridiagonal; fewer blocks are fewer steps of its loops).
_BLOCK = 20

#: The shifts s = θ·f tried for the certificate of :func:`gram_min_banded`, tightest first;
#: when the iteration has not converged, the wider ones (θ then lies further above λ_min).
SHIFTS = (1.0 - 2.0 ** -20, 1.0 - 2.0 ** -10, 0.5)
UNCONVERGED_SHIFTS = (1.0 - 2.0 ** -10, 0.5, 0.125)

_UNIT = 2.0 ** -53  # the unit round-off of IEEE double


def _gamma(n: int) -> float:
    """γ_n = n·u / (1 − n·u), the bound on the relative round-off of a sum of n
    products [Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., §3.1]."""
    return n * _UNIT / (1.0 - n * _UNIT)


def band(G) -> int:
    """The largest |i − j| of a stored entry of G (scipy coo)."""
    return int(np.max(np.abs(G.row.astype(np.intp) - G.col.astype(np.intp)), initial=0))


def gram_rounding(J) -> float:
    """A bound on ‖fl(J Jᵀ) − J Jᵀ‖₂: each entry is a sum of at most w products (w the
    most nonzeros of a row of J), so |fl(G) − G| ≤ γ_w |J||J|ᵀ entrywise [Higham §3.5],
    and the 2-norm of that symmetric matrix is at most its largest row sum."""
    A = abs(J)
    w = int(np.max(np.diff(J.indptr), initial=0)) if hasattr(J, "indptr") else J.shape[1]
    sums = A @ (A.T @ np.ones(J.shape[0]))
    return _gamma(w + 1) * float(np.max(sums, initial=0.0)) * (1.0 + 1e-10)


def block_cholesky(D, E, shift: float):
    """(L, L⁻¹, M): the block Cholesky factor of the block tridiagonal matrix with
    diagonal blocks D[k] − shift·I and below-diagonal blocks E[k] [GVL §4.5]:
    L_kk L_kkᵀ = D_k − shift·I − M_{k−1} M_{k−1}ᵀ, M_k = E_k L_kk⁻ᵀ (the factor's block
    below L_kk); None when a block is not numerically positive definite."""
    nb, b, _ = D.shape
    eye = np.eye(b)
    L = np.empty_like(D)
    Linv = np.empty_like(D)
    M = np.zeros_like(D)
    S = D[0] - shift * eye
    try:
        for k in range(nb):
            L[k] = np.linalg.cholesky(S)
            Linv[k] = np.linalg.inv(L[k])
            if k + 1 < nb:
                M[k] = E[k] @ Linv[k].T
                S = D[k + 1] - shift * eye - M[k] @ M[k].T
    except np.linalg.LinAlgError:
        return None
    if not (np.all(np.isfinite(Linv)) and np.all(np.isfinite(M))):
        return None
    return L, Linv, M


def _block_row_sums(Dg, Ls) -> np.ndarray:
    """Row sums of the symmetric block tridiagonal matrix of nonnegative diagonal blocks
    Dg[k] and below-diagonal blocks Ls[k] (block (k + 1, k); the last unused)."""
    out = Dg.sum(axis=2)
    out[1:] += Ls[:-1].sum(axis=2)   # block (k, k − 1)
    out[:-1] += Ls[:-1].sum(axis=1)  # block (k, k + 1) = Ls[k]ᵀ
    return out


def certified_lower(D, E, shift: float) -> float | None:
    """A rigorous lower bound on the smallest eigenvalue of the block tridiagonal
    matrix G (diagonal blocks D, below-diagonal blocks E), or None: with L̂ the computed
    block Cholesky factor of H = G − shift·I (:func:`block_cholesky`) and Δ = L̂L̂ᵀ − H,
    H = L̂L̂ᵀ − Δ ⪰ −‖Δ‖₂ I because L̂L̂ᵀ is positive semidefinite for any real L̂, so
    λ_min(G) ≥ shift − ‖Δ‖₂ whatever the factorisation's own round-off [the a-posteriori
    form of Rump's test of positive definiteness, BIT 46 (2006)]. ‖Δ‖₂ is bounded by the
    largest row sum of |Δ̂| (Δ̂ the Δ computed) plus the round-off of computing it,
    γ_{2b+1}(|L̂||L̂|ᵀ + |H|) entrywise [Higham §3.5]."""
    fac = block_cholesky(D, E, shift)
    if fac is None:
        return None
    L, _, M = fac
    nb, b, _ = D.shape
    H = D - shift * np.eye(b)
    MT = M.transpose(0, 2, 1)
    LT = L.transpose(0, 2, 1)
    Dd = L @ LT - H
    Dd[1:] += M[:-1] @ MT[:-1]
    Ds = M @ LT - E  # block (k + 1, k); the last unused
    Ds[-1] = 0.0
    aL, aM = np.abs(L), np.abs(M)
    aM[-1] = 0.0
    u = aL.sum(axis=1)  # |L̂|ᵀ 1, block column k: |L_kk|ᵀ 1 + |M_k|ᵀ 1
    u += aM.sum(axis=1)
    w = np.einsum("kij,kj->ki", aL, u)  # |L̂| u, block row k: |L_kk| u_k + |M_{k−1}| u_{k−1}
    w[1:] += np.einsum("kij,kj->ki", aM[:-1], u[:-1])
    Eh = np.abs(E).copy()
    Eh[-1] = 0.0
    slack = w + _block_row_sums(np.abs(H), Eh)
    err = float(np.max(_block_row_sums(np.abs(Dd), np.abs(Ds)) + _gamma(2 * b + 1) * slack))
    lower = shift - err * (1.0 + 1e-10)
    return lower if lower > 0 else None


def certified_lower_sparse(G, shift: float) -> float | None:
    """:func:`certified_lower` for any sparse symmetric G (scipy), by SuperLU: H = G −
    shift·I is factored P H Pᵀ + ΔA = L̂ Û with a symmetric ordering and diagonal pivots
    only (``SymmetricMode``, ``diag_pivot_thresh=0``; refused when it pivoted off the
    diagonal or a pivot is not positive), |ΔA| ≤ γ_n |L̂||Û| [Higham, Thm 9.3]. With D̂
    the pivots, P H Pᵀ = L̂ D̂ L̂ᵀ + N, N = L̂(Û − D̂ L̂ᵀ) − ΔA symmetric, and L̂ D̂ L̂ᵀ
    positive semidefinite, so λ_min(G) ≥ shift − ‖N‖₂, with ‖N‖₂ ≤ ‖L̂‖₂ ‖Û − D̂ L̂ᵀ‖₂ +
    ‖ΔA‖₂ and each 2-norm at most √(‖·‖₁‖·‖∞) [GVL §2.3]: sparse products with vectors
    only, never L̂ D̂ L̂ᵀ itself (12 s for the comb of 1,600 cranks, where the factorisation
    takes 1 s). None when the factorisation fails or the bound is not positive."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu

    n = G.shape[0]
    H = (sp.csc_matrix(G) - shift * sp.identity(n, format="csc")).tocsc()
    try:
        lu = splu(H, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                  options={"SymmetricMode": True})
    except (RuntimeError, ValueError):
        return None
    if not np.array_equal(lu.perm_r, lu.perm_c):
        return None
    L, U = lu.L.tocsr(), lu.U.tocsr()
    d = U.diagonal()
    if not (np.all(d > 0) and np.all(np.isfinite(L.data)) and np.all(np.isfinite(U.data))):
        return None
    ones = np.ones(n)

    def two_norm(A):  # √(‖A‖₁‖A‖∞) of a nonnegative sparse A
        return float(np.sqrt(np.max(A @ ones, initial=0.0) * np.max(A.T @ ones, initial=0.0)))

    aL, aU = abs(L), abs(U)
    skew = abs(U - sp.diags(d) @ L.T)
    gl = _gamma(n)
    ga = (gl * float(np.sqrt(np.max(aL @ (aU @ ones), initial=0.0) *
                             np.max(aU.T @ (aL.T @ ones), initial=0.0))))
    err = (two_norm(aL) * two_norm(skew) + ga) * (1.0 + 1e-10) + gl * float(np.max(skew @ ones, initial=0.0))
    lower = shift - err
    return lower if lower > 0 else None


def gram_min_banded(G) -> tuple[float, float] | None:
    """(θ, a certified lower bound on λ_min): the smallest eigenvalue θ of a symmetric
    positive definite sparse G (scipy coo) whose nonzeros lie within :data:`BAND` of
    the diagonal, and a rigorous lower bound on it; or None (a wider band, G not
    numerically positive definite, or no shift certified: :func:`sigma_min_lower` then
    takes ARPACK and :func:`certified_lower_sparse`).

    G is cut into blocks of b ≥ band + 1 rows, so it is block tridiagonal, and factored
    G = L Lᵀ block by block (:func:`block_cholesky`). Orthogonal iteration on G⁻¹ [GVL §8.2.4] from
    :data:`_SUBSPACE` fixed pseudo-random vectors (each step two block triangular solves,
    an orthonormalisation and the Rayleigh–Ritz values of G on the subspace) converges to
    the smallest eigenvalues, for any start not orthogonal to the smallest one's
    eigenvector (ARPACK's own assumption). It stops when the smallest Ritz value θ changes
    by less than 10⁻¹² of itself in a step (or than the round-off 64·u·‖G‖, for a θ far
    below ‖G‖) and its residual ‖G x − θ x‖ (x of unit length)
    is below 10⁻⁵·θ: θ is never below the smallest eigenvalue λ (Courant–Fischer), and
    θ − λ is of the order of the residual's square over the gap to the next eigenvalue
    [GVL §8.1; Parlett (Kato–Temple)], the accuracy ARPACK's tolerance 10⁻¹⁰ asks for.
    That is an estimate (a start nearly orthogonal to the smallest eigenvector would
    converge above it); the bound comes from factoring G − s·I, s = θ·f for f in
    :data:`SHIFTS` (:func:`certified_lower`): the factorisation succeeds only when
    λ ≳ s, and then proves λ ≥ s − ‖Δ‖₂. An iteration that has not converged in
    :data:`_ITERATIONS` steps (a cluster of smallest eigenvalues, as in a long uniform
    chain) still gives a θ above λ: it is certified with the wider
    :data:`UNCONVERGED_SHIFTS`, a bound within a factor of 8 at worst.

    >>> import scipy.sparse as sp
    >>> n = 600                                 # λ_min 0.25 + 1.4e-5, the next ones 1e-5 apart
    >>> G = sp.diags([-0.5 * np.ones(n - 1), 1.25 * np.ones(n), -0.5 * np.ones(n - 1)], [-1, 0, 1]).tocoo()
    >>> exact = 1.25 - np.cos(np.pi / (n + 1))
    >>> theta, lower = gram_min_banded(G)
    >>> bool(lower <= exact <= theta), bool(lower >= exact / 8)
    (True, True)
    """
    r = G.shape[0]
    rows, cols, vals = G.row.astype(np.intp), G.col.astype(np.intp), G.data
    width = band(G)
    if width > BAND or r < 2 * (width + 1):
        return None
    b = max(width + 1, _BLOCK)  # blocks of at least _BLOCK rows: fewer, larger steps
    nb = -(-r // b)
    top = float(np.max(np.abs(vals), initial=0.0)) * (2 * width + 1)  # ≥ ‖G‖₂ (Gershgorin)
    D = np.zeros((nb, b, b))
    E = np.zeros((nb, b, b))  # E[k] = G[block k + 1, block k]; the last one unused
    br, bc = rows // b, cols // b
    on = br == bc
    np.add.at(D, (br[on], rows[on] % b, cols[on] % b), vals[on])
    low = br == bc + 1
    np.add.at(E, (bc[low], rows[low] % b, cols[low] % b), vals[low])
    pad = np.arange(r, nb * b)  # rows beyond r: decoupled, with eigenvalue 2‖G‖ (never the smallest)
    D[pad // b, pad % b, pad % b] = 2.0 * top + 1.0
    fac = block_cholesky(D, E, 0.0)
    if fac is None:
        return None
    _, Linv, M = fac

    LinvT = np.ascontiguousarray(Linv.transpose(0, 2, 1))
    # the solves' steps with their triangular factor applied ahead: y_k = L_kk⁻¹ x_k − F_k y_{k−1},
    # z_k = L_kk⁻ᵀ y_k − B_k z_{k+1}, F_k = L_kk⁻¹ M_{k−1}, B_k = L_kk⁻ᵀ M_kᵀ
    F = np.zeros_like(M)
    F[1:] = Linv[1:] @ M[:-1]
    B = LinvT @ M.transpose(0, 2, 1)
    ET = np.ascontiguousarray(E[:-1].transpose(0, 2, 1))

    def solve(X):  # G⁻¹ X: L Y = X forward, Lᵀ Z = Y backward
        Y = Linv @ X
        for k in range(1, nb):
            Y[k] -= F[k] @ Y[k - 1]
        Z = LinvT @ Y
        for k in range(nb - 2, -1, -1):
            Z[k] -= B[k] @ Z[k + 1]
        return Z

    def times(X):  # G X (padded)
        out = D @ X
        out[1:] += E[:-1] @ X[:-1]
        out[:-1] += ET @ X[1:]
        return out

    p = min(_SUBSPACE, r)
    X = np.random.default_rng(0).standard_normal((nb * b, p))
    X[r:] = 0.0
    X = X.reshape(nb, b, p)
    last = np.inf
    shifts = SHIFTS
    still = 64.0 * _UNIT * top  # a step's round-off in θ (for a θ far below ‖G‖)
    for _ in range(_ITERATIONS):
        Q, _ = np.linalg.qr(solve(X).reshape(nb * b, p))
        GQ = times(Q.reshape(nb, b, p)).reshape(nb * b, p)
        H = Q.T @ GQ
        theta, V = np.linalg.eigh((H + H.T) / 2.0)
        res = float(np.linalg.norm(GQ @ V[:, 0] - theta[0] * (Q @ V[:, 0])))
        if theta[0] > 0 and abs(last - theta[0]) <= 1e-12 * theta[0] + still and res <= 1e-5 * theta[0]:
            break
        last = float(theta[0])
        X = (Q @ V).reshape(nb, b, p)
    else:  # not converged (a cluster of smallest eigenvalues): θ is still above λ_min, by how much
        shifts = UNCONVERGED_SHIFTS  # unknown, so the shifts reach lower
    th = float(theta[0])
    if not th > 0:
        return None
    for f in shifts:
        lower = certified_lower(D, E, th * f)
        if lower is not None:
            return th, lower
    return None
