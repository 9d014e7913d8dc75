"""Second-order mobility: which instantaneous motions extend to second order.

The rank of the constraint Jacobian J gives the *instantaneous* mobility, an
upper bound on the finite one. Where constraints are dependent (states of
self-stress λ exist, λᵀJ = 0), a first-order motion t (J t = 0) extends to
second order only if some acceleration a solves J a = −Ḟ(t, t), where Ḟ(t, t)
is the rate of change of the constraint equations along t. That is solvable
exactly when every self-stress annihilates the right-hand side:

    Q_i(t) = λ_iᵀ Ḟ(t, t) = 0    for every self-stress λ_i,

a system of quadratic forms on the null space of J [Connelly & Whiteley 1996,
§3; Müller 2016]. Its real solution cone C₂ contains the tangent cone of the
configuration set, so

    instantaneous mobility  ≥  dim C₂  ≥  finite (local) mobility.

``dim C₂ = 0`` means the system is rigid although it moves instantaneously
(second-order rigidity implies rigidity [CW96, Thm. 5.1]). ``dim C₂`` below the
instantaneous mobility means some first-order motions are spurious: the planar
four-bar at its change point (instantaneous 2) has two branches crossing, so
C₂ is two lines and the second-order mobility is 1.

How Ḟ is computed: a joint's constraint wrench w = [f; m] moves with the
joint's first body (its parent), whose twist is V = [v; ω]; in spatial
coordinates ẇ = [ω × f; v × f + ω × m], so the rate of the equation
wᵀ(t₂ − t₁) along t is ẇ(t₁)ᵀ(t₂ − t₁). A universal joint's cross moment about
a₁ × a₂ turns with both bodies (a₁ on the parent, a₂ on the child):
ṅ = (ω₁ × a₁) × a₂ + a₁ × (ω₂ × a₂). Contacts are not assessed (their second
order involves the surfaces' curvature), nor is anything beyond second order.

The dimension of C₂ is found as the largest local dimension at sampled points of
C₂ (random starts projected onto the quadrics by Gauss–Newton; the local
dimension is k minus the rank of the quadrics' gradients there).

References
----------
.. [CW96] R. Connelly, W. Whiteley, "Second-order rigidity and prestress
   stability for tensegrity frameworks", SIAM J. Discrete Math. 9 (1996).
.. [M16] A. Müller, "Local kinematic analysis of closed-loop linkages —
   mobility, singularities, and shakiness", J. Mech. Robot. 8 (2016).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mobility.linalg import cross3, null_space, numeric_rank

__all__ = ["SecondOrder", "Cone", "real_cone", "block_second_order", "quadratic_forms", "cone_dimension",
           "cone_points"]


@dataclass(frozen=True)
class SecondOrder:
    """The second-order test of one block: ``first`` = instantaneous mobility of
    the block, ``second`` = dim C₂ (None when not assessed), ``assessed``,
    ``reason`` in words."""

    first: int
    second: int | None
    assessed: bool
    reason: str
    cone: "Cone | None" = field(default=None, compare=False)


@dataclass(frozen=True)
class Cone:
    """The real second-order cone: ``dimension`` (None: undecided),
    ``certified``, ``how`` it was decided, the unit ``lines`` (1-dimensional
    pieces, up to sign) and ``sheets`` ((dimension, basis) pairs) found, the
    ``subspace`` it was reduced to and how many ``samples`` were run."""

    dimension: int | None
    certified: bool
    how: str
    lines: tuple = ()
    sheets: tuple = ()
    subspace: np.ndarray | None = None
    samples: int = 0


def real_cone(M, *, tol=1e-8, seed=0, samples=64) -> Cone:
    """Interim: semidefinite single forms reduced, then sampled."""
    M = np.asarray(M, dtype=float)
    s, k, _ = M.shape
    W = np.eye(k)
    if s == 0 or k == 0 or np.abs(M).max() <= tol:
        return Cone(k, True, "every form vanishes", subspace=W)
    for _ in range(k):
        R = np.einsum("ia,sij,jb->sab", W, M, W) if W.shape[1] else M[:, :0, :0]
        changed = False
        for form in R:
            ev, V = np.linalg.eigh(form)
            big = max(abs(ev).max(), 1e-300)
            if ev[0] > -tol * big or ev[-1] < tol * big:
                if abs(ev).max() <= tol:
                    continue
                ker = V[:, np.abs(ev) <= 1e-7 * big]
                W = W @ ker
                changed = True
                break
        if not changed or W.shape[1] == 0:
            break
    if W.shape[1] == 0:
        return Cone(0, True, "a definite combination of the forms", subspace=W)
    R = np.einsum("ia,sij,jb->sab", W, M, W)
    if np.abs(R).max() <= tol * max(np.abs(M).max(), 1e-300):
        kw = W.shape[1]
        return Cone(kw, True, "the forms vanish on the subspace left", subspace=W,
                    lines=(W[:, 0],) if kw == 1 else (), sheets=((kw, W),) if kw > 1 else ())
    pts = cone_points(R, samples=samples, seed=seed, stop_early=False)
    if not pts:
        return Cone(None, False, f"no real point found in {samples} starts", subspace=W, samples=samples)
    lines = []
    for c, d in pts:
        v = W @ c
        v /= np.linalg.norm(v)
        if all(abs(float(v @ u)) < 0.999 for u in lines):
            lines.append(v)
    dim = max(d for _, d in pts)
    return Cone(dim, False, "sampled", lines=tuple(lines), subspace=W, samples=samples)


def _embed(x, planar):
    """A planar 3-vector twist/wrench as a 6-vector."""
    x = np.asarray(x, dtype=float)
    if planar:
        return np.array([x[0], x[1], 0.0, 0.0, 0.0, x[2]])
    return x


def _wrench_rate(w, V):
    """ẇ of a wrench [f; m] carried by a body of twist V = [v; ω] (world origin)."""
    f, m = w[:3], w[3:]
    v, om = V[:3], V[3:]
    return np.concatenate([cross3(om, f), cross3(v, f) + cross3(om, m)])


def quadratic_forms(system, block, A, K, stresses) -> np.ndarray:
    """The matrices M_i (s x k x k) of the forms Q_i(K c) = cᵀ M_i c, one per
    self-stress (columns of ``stresses``, block rows), on the null basis K."""
    d = system.d
    planar = system.planar
    col = {b: i for i, b in enumerate(block.bodies)}
    joints = system.model.joints_by_name
    k = K.shape[1]
    rows = [system.rows[r] for r in block.rows]

    def twist(vec, body):
        i = col.get(body)
        return np.zeros(6) if i is None else _embed(vec[d * i:d * i + d], planar)

    # B[r, p, q] = rate of row r along basis motion p, applied to relative twist of q
    B = np.zeros((len(rows), k, k))
    for p in range(k):
        for q in range(k):
            xp, xq = K[:, p], K[:, q]
            for n, row in enumerate(rows):
                for first, second, w in system.row_terms(block.rows[n]):  # couplings: 2 terms
                    w = _embed(np.asarray(w, dtype=float), planar)
                    V1 = twist(xp, first)
                    dt = twist(xq, second) - twist(xq, first)
                    j = joints.get(row.source)
                    if (j is not None and j.type == "universal" and row.component.startswith("moment")):
                        a1, a2 = j.axes
                        om1, om2 = V1[3:], twist(xp, second)[3:]
                        n_raw = cross3(a1, a2)
                        dn = cross3(cross3(om1, a1), a2) + cross3(a1, cross3(om2, a2))
                        wd = np.concatenate([np.zeros(3), dn / np.linalg.norm(n_raw)])
                    else:
                        wd = _wrench_rate(w, V1)
                    B[n, p, q] += wd @ dt
    M = np.einsum("rs,rpq->spq", stresses, B)
    return 0.5 * (M + np.transpose(M, (0, 2, 1)))


def cone_points(M, tol=1e-8, samples=64, seed=0, stop_early=True) -> list:
    """Sampled points of the real cone {c : cᵀ M_i c = 0 ∀ i} (M: s x k x k):
    ``(c, local dimension)`` pairs, c on the unit sphere, reached by Gauss–Newton
    on the sphere from random starts; the local dimension is k − rank of the
    forms' gradients there. ``stop_early`` stops once a (k−1)-dimensional point
    is found (enough for the dimension). With no forms (or all zero) every
    direction is in the cone: random unit vectors of local dimension k.
    """
    M = np.asarray(M, dtype=float)
    s, k, _ = M.shape
    rng = np.random.default_rng(seed)
    if k == 0:
        return []
    if s == 0 or np.abs(M).max() <= tol:
        out = []
        for _ in range(min(samples, 2 * k + 2)):
            c = rng.normal(size=k)
            out.append((c / np.linalg.norm(c), k))
        return out
    scale = max(float(np.abs(M).max()), 1e-300)
    M = M / scale
    # Keep an independent set of forms: dependent ones (say, the same form from
    # two self-stresses) add nothing but ill-conditioned Newton steps.
    u, sv, vt = np.linalg.svd(M.reshape(s, k * k), full_matrices=False)
    keep = sv > 1e-9 * sv[0]
    M = (vt[keep] * sv[keep, None]).reshape(-1, k, k)
    M = 0.5 * (M + np.transpose(M, (0, 2, 1)))
    # A definite form (all eigenvalues of one sign) vanishes only at c = 0: no cone point.
    for form in M:
        ev = np.linalg.eigvalsh(form)
        if ev[0] > tol or ev[-1] < -tol:  # definite (the forms are scaled to max entry ~1)
            return []
    out = []
    for _ in range(samples):
        c = rng.normal(size=k)
        c /= np.linalg.norm(c)
        for _ in range(100):
            r = np.einsum("i,sij,j->s", c, M, c)
            if np.linalg.norm(r) < 1e-13:
                break
            # Newton on the sphere: the gradients projected on its tangent plane
            # (a radial step would be undone by the normalisation)
            G = 2 * np.einsum("sij,j->si", M, c)
            Jg = G - np.outer(G @ c, c)
            if np.abs(Jg).max() <= 1e-9 * max(float(np.abs(G).max()), 1e-300):
                break  # the gradients are radial: no move on the sphere lowers the forms
            step, *_ = np.linalg.lstsq(Jg, -r, rcond=1e-10)
            c = c + step
            nc = np.linalg.norm(c)
            if not 1e-12 <= nc < np.inf:
                break
            c /= nc
        r = np.einsum("i,sij,j->s", c, M, c)
        if not np.linalg.norm(r) <= 1e-9:  # also drops a non-finite point
            continue
        Jg = 2 * np.einsum("sij,j->si", M, c)
        rank = numeric_rank(Jg, 1e-6).rank if Jg.size else 0
        out.append((c, k - rank))
        if stop_early and k - rank == k - 1:
            break
    return out


_FORM_ZERO = 1e-8  # a form whose entries are all below this (orthonormal stresses) is zero


def cone_dimension(M, tol=_FORM_ZERO, samples=64, seed=0) -> int:
    """dim of the real cone {c : cᵀ M_i c = 0 ∀ i} (M: s x k x k), from sampled
    points of it (:func:`cone_points`): the largest local dimension found; 0 if
    no point is reached.

    >>> cone_dimension(np.array([[[1.0, 0], [0, -1]]]))   # c1² − c2² = 0: two lines
    1
    >>> cone_dimension(np.array([[[1.0, 0], [0, 1]]]))    # c1² + c2² = 0: the origin
    0
    """
    M = np.asarray(M, dtype=float)
    s, k, _ = M.shape
    if s == 0 or k == 0 or np.abs(M).max() <= tol:
        return k
    pts = cone_points(M, tol, samples, seed)
    return max((d for _, d in pts), default=0)


def block_second_order(system, block, A, rank, null=None, stresses=None) -> SecondOrder:
    """The second-order test of one block (``A`` its Jacobian, ``rank`` its rank;
    ``null`` an orthonormal basis of its null space and ``stresses`` a basis of
    its left null space when already known, e.g. from
    :func:`mobility.linalg.factor_rows`)."""
    n_first = A.shape[1] - rank
    dependent = A.shape[0] - rank
    if dependent == 0:
        return SecondOrder(n_first, n_first, True,
                           "no dependent equations: a regular point, the motions extend")
    if n_first == 0:
        return SecondOrder(0, 0, True, "no instantaneous motion")
    if any(system.rows[r].kind == "contact" for r in block.rows):
        return SecondOrder(n_first, None, False,
                           "a loop with contacts: their second order needs the surfaces' curvature")
    K = null_space(A, rank) if null is None else null
    if stresses is None:
        stresses = null_space(A.T, rank)  # the states of self-stress: left null space of A
        M = quadratic_forms(system, block, A, K, stresses)
    else:
        # factor_rows' basis S has the identity at the dependent rows, so σ_min(S) ≥ 1 and
        # the forms of an orthonormal basis S R⁻¹ are combinations (R⁻¹)ᵀ M of these with
        # ‖R⁻¹‖ ≤ 1: entries at most √s times these. All below the cone test's zero: done
        # without orthonormalising; else orthonormalise the forms themselves.
        M = quadratic_forms(system, block, A, K, stresses)
        s = M.shape[0]
        if M.size and np.abs(M).max() * np.sqrt(s) > _FORM_ZERO:
            R = np.asarray(np.linalg.qr(stresses, mode="r"))
            M = np.linalg.solve(R.T, M.reshape(s, -1)).reshape(M.shape)
    dim = cone_dimension(M)
    if dim == n_first:
        why = "every instantaneous motion extends to second order"
    elif dim == 0:
        why = ("no instantaneous motion extends to second order: rigid, though it moves "
               "instantaneously (second-order rigid)")
    else:
        why = (f"only {dim} of the {n_first} instantaneous directions extend{'s' if dim == 1 else ''} "
               "to second order (branches meet here)")
    return SecondOrder(n_first, dim, True, why)
