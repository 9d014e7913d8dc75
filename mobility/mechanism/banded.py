"""A banded basis of a large motion space (:func:`banded_null`, from
:data:`COMPACT_MOTIONS` motions on): a loop of n bodies moves with n − 6 freedoms,
and any dense basis of them (the readable one of
:func:`mobility.linalg.canonical_basis` moves body k and every body after it) has
O(n²) entries. Each motion here moves a short run of consecutive bodies (in file
order) with the others held still: for each body e, the motions of the bodies
s…e alone (the null space of J's columns of those bodies) whose part on body e is
not zero, s taken as close to e as gives them. The motions found at e have
independent parts on body e and the earlier ones none, so they are independent
(block triangular); a window never finds more at e than the motions of bodies
1…e alone that move e (ν_e − ν_{e−1}, ν_e the null dimension of J's first e
bodies' columns), so when they add up to the null dimension every window found
all of its body's, and they span the null space. A loop of n spatial revolutes
gets n − 6 motions of 6 bodies each (7 joints turning). When they do not add up
(a motion longer than :data:`_WINDOW` bodies), the dense orthonormal basis.

The windows of one length are factorised ahead, :data:`_AHEAD` at a time
(:func:`_windows_ahead`), by one batched complete QR or SVD.

References
----------
.. [GVL] G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., §2.3.2 (norms of
   the inverse), §5.2.1 (QR and the orthogonal complement of the rows).
"""
from __future__ import annotations

import numpy as np

__all__ = ["COMPACT_MOTIONS", "banded_null"]

#: A block with this many motions or more gets them as a banded basis (a scipy csc
#: matrix), not a dense orthonormal one.
COMPACT_MOTIONS = 64

#: The most consecutive bodies one banded motion may move.
_WINDOW = 16

#: A window that finds motions at body e is widened by this many bodies once, to see
#: whether more of body e's motions need a longer run.
_MARGIN = 2

#: Windows of the current length factorised at once (one batched SVD) in the first pass.
_AHEAD = 64

#: A body-e part of a window's null vectors below this (the vectors orthonormal) is zero.
_PART = 1e-7


class _Bodies:
    """A sparse block Jacobian by body: the rows touching each body and their d columns
    of that body, dense, so a window of consecutive bodies is assembled in O(its rows)."""

    def __init__(self, J, d: int):
        import scipy.sparse as sp

        Jc = sp.coo_matrix(J)
        Jc.sum_duplicates()  # each (row, column) once: a body's block entry is J's
        self.d = d
        nb = J.shape[1] // d
        body, within = np.divmod(Jc.col.astype(np.intp), d)
        key = body * J.shape[0] + Jc.row.astype(np.intp)  # (body, row), ordered body by body
        pairs, slot = np.unique(key, return_inverse=True)
        cols = np.zeros((len(pairs), d))
        cols[slot.ravel(), within] = Jc.data
        cut = np.searchsorted(pairs, np.arange(nb + 1) * J.shape[0])
        rows = pairs - np.repeat(np.arange(nb) * J.shape[0], np.diff(cut))
        self.rows: list = [rows[cut[b]:cut[b + 1]] for b in range(nb)]
        self.cols: list = [cols[cut[b]:cut[b + 1]] for b in range(nb)]

    def windows(self, first: int, count: int, L: int) -> list:
        """:meth:`window` of the windows of L bodies ending at first, first + 1, … (``count``
        of them), cut from one dense strip of their bodies' columns on the rows touching them."""
        d = self.d
        lo, hi = first - L + 1, first + count - 1
        rows = np.unique(np.concatenate(self.rows[lo:hi + 1]))
        A = np.zeros((len(rows), d * (hi - lo + 1)))
        touch = np.zeros((len(rows), hi - lo + 1), dtype=bool)
        for b in range(lo, hi + 1):
            p = np.searchsorted(rows, self.rows[b])
            A[p, d * (b - lo):d * (b - lo + 1)] = self.cols[b]
            touch[p, b - lo] = True
        out = []
        for s in range(first - L + 1 - lo, first - L + 1 - lo + count):
            idx = np.flatnonzero(touch[:, s:s + L].any(axis=1))
            out.append(A[idx, d * s:d * (s + L)])
        return out

    def window(self, s: int, e: int) -> np.ndarray:
        """J's columns of bodies s…e, on the rows touching them (dense)."""
        return self.windows(e, 1, e - s + 1)[0]


def _part_motions(N: np.ndarray, d: int) -> np.ndarray:
    """Of a window's motions ``N`` (orthonormal columns), those that move its last body:
    their parts on it made the readable basis (:func:`mobility.linalg.canonical_basis`)
    of what they give it, each the least-norm combination with its part (none: 0 columns)."""
    from mobility.linalg import canonical_basis

    if N.shape[1] == 0:
        return N
    if N.shape[1] == 1:  # one motion: its part's first clear entry positive, the part of unit length
        P = N[-d:, 0]
        pn = float(np.linalg.norm(P))
        if pn <= _PART:
            return N[:, :0]
        sign = 1.0 if P[int(np.argmax(np.abs(P) > 1e-9 * np.abs(P).max()))] > 0 else -1.0
        return N * (sign / pn)
    u, ps, pvt = np.linalg.svd(N[-d:], full_matrices=False)
    p = int(np.sum(ps > _PART))
    if p == 0:
        return N[:, :0]
    C = canonical_basis(u[:, :p])
    return N @ (pvt[:p].T @ ((u[:, :p].T @ C) / ps[:p, None]))  # P X = C, X of least norm


def _window_motions(by: _Bodies, s: int, e: int, tol: float):
    """The motions of bodies s…e alone (the others held still) that move body e
    (:func:`_part_motions` of the window's null space)."""
    A = by.window(s, e)
    if A.shape[0]:
        _, sv, vt = np.linalg.svd(A, full_matrices=True)
        N = vt[int(np.sum(sv > tol)):].T
    else:
        N = np.eye(A.shape[1])
    return _part_motions(N, by.d)


def _windows_ahead(by: _Bodies, first: int, count: int, L: int, tol: float) -> list:
    """:func:`_window_motions` of the windows of L bodies ending at first, first + 1, …
    (``count`` of them), batched. The windows with the most rows (all of them, in the
    steady run of a loop), when they are no more than the columns, take one batched
    complete QR of Aᵀ = Q R: when R's rows are independent with a margin,
    σ_min(A) = σ_min(R) ≥ 1/‖R⁻¹‖_F > 2·tol ([GVL §2.3.2]: ‖R⁻¹‖₂ ≤ ‖R⁻¹‖_F), so every
    singular value is above ``tol`` (the SVD's rank is the number of rows) and the null
    space is the orthogonal complement of the rows, Q's trailing columns (the first
    columns of Q span those of Aᵀ [GVL §5.2.1]). The other windows take one batched SVD
    (rows padded with zero rows, which change no null space) and its vectors."""
    As = by.windows(first, count, L)
    R = max(a.shape[0] for a in As)
    n = As[0].shape[1]
    if R == 0:
        return [_part_motions(np.eye(a.shape[1]), by.d) for a in As]
    out: list = [None] * len(As)
    tall = [t for t, a in enumerate(As) if a.shape[0] == R] if R <= n else []
    if tall:
        q, r = np.linalg.qr(np.stack([As[t].T for t in tall]), mode="complete")
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            bound = 1.0 / np.sqrt(_inverse_norm2(r[:, :R, :R]))
        sure = bound > 2.0 * tol  # false for a NaN: an exactly singular R goes to the SVD
        if n - R == 1:  # one motion a window (a loop's steady run): _part_motions' rule, batched
            d = by.d
            N = q[:, :, R]
            P = N[:, -d:]
            pn = np.linalg.norm(P, axis=1)
            aP = np.abs(P)
            first = np.argmax(aP > 1e-9 * aP.max(axis=1, keepdims=True), axis=1)
            sign = np.where(P[np.arange(len(P)), first] > 0, 1.0, -1.0)
            with np.errstate(divide="ignore", invalid="ignore"):
                M = N * (sign / pn)[:, None]
            for i, t in enumerate(tall):
                if sure[i]:
                    out[t] = M[i, :, None] if pn[i] > _PART else N[i, :, None][:, :0]
        else:
            for t, Q, b in zip(tall, q, sure):
                if b:
                    out[t] = _part_motions(Q[:, R:], by.d)
    rest = [t for t in range(len(As)) if out[t] is None]
    if rest:
        stack = np.zeros((len(rest), R, n))
        for i, t in enumerate(rest):
            stack[i, :As[t].shape[0]] = As[t]
        _, sv, vt = np.linalg.svd(stack, full_matrices=True)
        ranks = np.sum(sv > tol, axis=1)
        for i, t in enumerate(rest):
            out[t] = _part_motions(vt[i, ranks[i]:].T, by.d)
    return out


def _inverse_norm2(R: np.ndarray) -> np.ndarray:
    """‖R_t⁻¹‖_F² of a stack of upper triangular matrices (one batched inverse; the LU
    of a triangular matrix with a nonzero diagonal pivots on that diagonal, so it is the
    triangular inverse), infinite for an R_t with a zero on its diagonal."""
    t, n, _ = R.shape
    ok = np.all(np.diagonal(R, axis1=1, axis2=2) != 0, axis=1)
    with np.errstate(over="ignore", invalid="ignore"):
        X = np.linalg.inv(np.where(ok[:, None, None], R, np.eye(n)))
        out = np.einsum("tij,tij->t", X, X)
    out[~ok] = np.inf
    return out


def banded_null(J, d: int, k: int, tol: float):
    """A basis of the null space of the block Jacobian ``J`` (scipy sparse, d columns
    a body) whose motions each move a short run of consecutive bodies (the module
    docstring), as a scipy csc matrix with unit columns; None when the windows
    do not find ``k`` motions (the null dimension) or a motion is not one to ``tol``.
    A first pass takes for each body the shortest run that moves it (starting from the
    last body's); when that falls short of ``k``, a second widens each run by
    :data:`_MARGIN` bodies to look for more of the body's motions."""
    import scipy.sparse as sp

    by = _Bodies(J, d)
    for widen in (False, True):
        N = _banded_pass(by, J.shape[1] // d, k, tol, widen)
        if N is not None:
            break
    else:
        return None
    N = sp.csc_matrix(N, shape=(J.shape[1], k))
    R = J @ N
    res = np.sqrt(np.asarray(R.multiply(R).sum(axis=0)).ravel())
    if res.size and float(res.max()) > tol:
        return None
    return N


def _banded_pass(by: _Bodies, nb: int, k: int, tol: float, widen: bool):
    """One pass of :func:`banded_null`: (values, (rows, columns)) of the motions, or None."""
    parts: list = []  # (first row, first motion, the motions) of each body that has some
    found = 0
    length = 1
    budget = 6 * nb + 200  # window factorisations before giving up (a mechanism not banded)
    ahead: list = []  # windows of the current length, factorised ahead of their turn
    for e in range(nb):
        top = min(_WINDOW, e + 1)
        L = min(length, top)
        if not widen and L > 1 and L == length:
            if not ahead:
                ahead = _windows_ahead(by, e, min(_AHEAD, nb - e), L, tol)
            M = ahead.pop(0)
        else:
            ahead = []
            M = _window_motions(by, e - L + 1, e, tol)
        budget -= 1
        if M.shape[1] == 0:
            ahead = []  # the length may change: the windows ahead are factorised again
        while M.shape[1] == 0 and L < top and budget > 0:
            L += 1
            M = _window_motions(by, e - L + 1, e, tol)
            budget -= 1
        if M.shape[1] == 0:
            continue
        while widen and L < top and budget > 0:  # do more of body e's motions need more bodies?
            L2 = min(L + _MARGIN, top)
            M2 = _window_motions(by, e - L2 + 1, e, tol)
            budget -= 1
            if M2.shape[1] <= M.shape[1]:
                break
            L, M = L2, M2
        if budget <= 0:
            return None
        length = L
        parts.append((by.d * (e - L + 1), found, M))
        found += M.shape[1]
        if found > k:
            return None
    if found != k:
        return None
    # the motions made unit columns and their nonzeros listed, all of one shape at once
    by_shape: dict = {}
    for part in parts:
        by_shape.setdefault(part[2].shape, []).append(part)
    ri, ci, vals = [], [], []
    for group in by_shape.values():
        S = np.stack([M for _, _, M in group])
        S = S / np.linalg.norm(S, axis=1, keepdims=True)
        g, rr, cc = np.nonzero(S)
        ri.append(np.array([r0 for r0, _, _ in group], dtype=np.intp)[g] + rr)
        ci.append(np.array([f for _, f, _ in group], dtype=np.intp)[g] + cc)
        vals.append(S[g, rr, cc])
    if not ri:
        return [], ([], [])
    return np.concatenate(vals), (np.concatenate(ri), np.concatenate(ci))
