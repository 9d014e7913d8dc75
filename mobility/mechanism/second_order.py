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

``dim C₂ = 0`` means the system is rigid although it moves instantaneously:
second-order rigidity implies rigidity [CW96], for any analytic Φ by the same
argument — a configuration that is not isolated has an analytic arc
x(t) = x₀ + tᵏa + tᵏ⁺¹b + … on Φ = 0 with a ≠ 0 (the curve selection lemma),
whose orders k and 2k read J a = 0 and J x₂ₖ + ½ Φ''[a, a] = 0, so
λᵀΦ''[a, a] = 0 for every self-stress λ: a is a nonzero point of C₂. ``dim C₂`` below the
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

The cone itself is :func:`real_cone`: facial reduction first (a semidefinite
combination of the forms confines C₂ to its kernel: exact for idle spins and
definite forms), splitting along forms that are products of two linear forms,
exact tests on a plane and for a single form, and only then sampling, whose
local dimensions are measured (independent gradients, or secants), not assumed.
A dimension of 0 always comes from a certificate; sampling that finds nothing
leaves the dimension undecided (None).

References
----------
.. [CW96] R. Connelly, W. Whiteley, "Second-order rigidity and prestress
   stability for tensegrity frameworks", SIAM J. Discrete Math. 9(3) (1996):
   first-order rigidity implies prestress stability implies second-order
   rigidity implies rigidity (the hierarchy of its abstract).
.. [M16] A. Müller, "Local kinematic analysis of closed-loop linkages —
   mobility, singularities, and shakiness", J. Mech. Robot. 8 (2016).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from mobility.linalg import null_space, numeric_rank
from mobility.vectors import cross3

__all__ = [
    "Cone",
    "SecondOrder",
    "block_second_order",
    "cone_dimension",
    "quadratic_forms",
    "real_cone",
]


@dataclass(frozen=True)
class SecondOrder:
    """The second-order test of one block: ``first`` = instantaneous mobility of
    the block, ``second`` = dim C₂ (None when not assessed, or when the cone's
    dimension is undecided: then ``assessed`` is False too and ``reason`` says
    why), ``assessed``, ``reason`` in words, ``cone`` the :class:`Cone` when one
    was computed (its lines are the directions a finite-mobility search follows)."""

    first: int
    second: int | None
    assessed: bool
    reason: str
    cone: Cone | None = field(default=None, compare=False, repr=False)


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
    self-stress (columns of ``stresses``, block rows), on the null basis K.

    Entry (p, q) of row r's form is ẇ_r(motion p) · δt_r(motion q): the rate of the
    row's wrench as its first body moves along basis motion p, applied to the relative
    twist of its bodies along motion q (a universal joint's moment row turns with both
    its axes); M_i = Σ_r λ_ir B_r, formed for every row at once (one contraction over
    rows and twist components, linear in the rows)."""
    d = system.d
    planar = system.planar
    col = {b: i for i, b in enumerate(block.bodies)}
    joints = system.model.joints_by_name
    k = K.shape[1]
    s = stresses.shape[1]
    nb = len(block.bodies)
    # each body's twist along each basis motion, as 6-vectors (a last, zero body for the others)
    T6 = np.zeros((nb + 1, k, 6))
    Kb = np.asarray(K, dtype=float).reshape(nb, d, k).transpose(0, 2, 1)
    if planar:
        T6[:nb, :, [0, 1, 5]] = Kb
    else:
        T6[:nb] = Kb
    live = np.flatnonzero(np.any(stresses != 0.0, axis=1))
    firsts, seconds, wrenches, lams, uni = [], [], [], [], []
    for n in live.tolist():
        r = block.rows[n]
        row = system.rows[r]
        j = joints.get(row.source)
        is_uni = j is not None and j.type == "universal" and row.component.startswith("moment")
        for first, second, w in system.row_terms(r):  # couplings: 2 terms
            firsts.append(col.get(first, nb))
            seconds.append(col.get(second, nb))
            wrenches.append(_embed(np.asarray(w, dtype=float), planar))
            lams.append(stresses[n])
            uni.append(j if is_uni else None)
    if not firsts:
        return np.zeros((s, k, k))
    W = np.array(wrenches)[:, None, :]  # t x 1 x 6
    V1 = T6[firsts]  # t x k x 6
    V2 = T6[seconds]
    dt = V2 - V1
    v, om = V1[..., :3], V1[..., 3:]
    f, m = W[..., :3], W[..., 3:]
    wd = np.concatenate([np.cross(om, f), np.cross(v, f) + np.cross(om, m)], axis=-1)
    for t, j in enumerate(uni):
        if j is None:
            continue
        a1, a2 = (np.asarray(a, dtype=float) for a in j.axes)
        om1, om2 = V1[t, :, 3:], V2[t, :, 3:]
        dn = np.cross(np.cross(om1, a1), a2) + np.cross(a1, np.cross(om2, a2))
        wd[t, :, :3] = 0.0
        wd[t, :, 3:] = dn / np.linalg.norm(cross3(a1, a2))
    lam = np.array(lams)
    D = dt.transpose(1, 0, 2).reshape(k, -1)  # k x 6t: one matrix product per stress
    M = np.stack([(wd * lam[:, i, None, None]).transpose(1, 0, 2).reshape(k, -1) @ D.T for i in range(s)])
    return 0.5 * (M + np.transpose(M, (0, 2, 1)))


# --- The real second-order cone -------------------------------------------------------------
#
# Every tolerance below is relative: the forms are first divided by their largest entry
# (so multiplying all M_i by 1e-6 or 1e6 changes nothing), and on each subspace the forms
# are replaced by a Frobenius-orthonormal basis of their span.

CONE_RTOL = 1e-9
"""Relative size below which a form (a singular value of the stacked forms, against the
largest) is zero, and the relative semidefiniteness margin of a single form's eigenvalues."""

RANK_GAP = 1e3
"""The kernel of a semidefinite combination Z is cut where the eigenvalues drop by at least
this factor (the largest such drop; eigenvalues below ``CONE_RTOL`` · λ_max count as that
floor): an interior-point Z has kernel eigenvalues of 1e-9…1e-6, not 0."""
#: The forms restricted to the kernel of an interior-point Z err by about the tilt of that kernel,
#: which the Davis–Kahan bound of :func:`_kernel_of` gives only to its order: forms below this many
#: times the bound count as zero on it (the cone is then an upper bound, said so: never a wrong 0).
REDUCTION_MARGIN = 10.0

ON_CONE = 1e-11
"""A unit vector c is on the cone when ‖(Q_i(c))_i‖ ≤ ON_CONE, the forms scaled to largest entry 1
(:func:`_residual`): round-off."""

OFF_CONE = 1e-6
"""…and certainly off it when the residual is ≥ OFF_CONE (used by the exact two-dimensional test;
in between the answer is undecided)."""

GRADIENT_RTOL = 1e-6
"""Relative rank threshold of the forms' gradients at a cone point (the upper bound k′ − rank)."""

SAME_LINE = 1e-6
"""Two unit vectors are the same line when ‖c ∓ l‖ ≤ SAME_LINE; a vector lies in a sheet when
its distance to the sheet's span is below it."""

SECANT_RADII = (1e-3, 1e-4)
"""Radii (on the unit sphere) of the balls whose points are projected back onto the cone for the
secant test of the local dimension."""

SECANT_SHARE = 0.05
"""A secant singular value counts when above SECANT_SHARE · the largest: tangent directions give
O(1), the cone's curvature O(radius)."""

FLAT_RTOL = 1e-7
"""Points projected from a candidate sheet span a linear piece when their (d+1)-th singular value
is below FLAT_RTOL · the largest."""

GN_ITERS = 100
"""Gauss–Newton iterations per start (quadratic convergence at regular points: ~6 suffice)."""

QUIET_MIN, QUIET_PER_DIM, MAX_STARTS = 32, 8, 2000
"""Sampling stops after max(QUIET_MIN, QUIET_PER_DIM · k′) consecutive starts bring nothing new
(no new line, sheet or wider sheet), or after MAX_STARTS starts."""

POLISH_ITERS = 20
"""Gauss–Newton iterations polishing a point of W on all the forms in ℝᵏ."""

_BATCH = 32  # starts run together (one batched pseudo-inverse per Gauss–Newton iteration)


@dataclass(frozen=True, eq=False)
class Cone:
    """The real second-order cone C₂ = {c ∈ ℝᵏ : cᵀ M_i c = 0 ∀ i} (:func:`real_cone`).

    ``dimension``: dim C₂, or None when undecided (sampling found no point and nothing
    certifies that there is none). ``certified``: the dimension follows from a certificate
    (a definite or vanishing restriction after facial reduction, a single form, the exact
    two-dimensional test, or a smooth point of the largest possible dimension), not from
    sampling alone. ``how``: what decided it. ``lines``: unit vectors of ℝᵏ, one per
    1-dimensional piece found (up to sign; the largest component positive). ``upper``: not
    certified, yet an upper bound (forms as small as an interior-point reduction's error were
    taken as zero: the cone may only be smaller; :attr:`bounds`). ``sheets``:
    ``(dimension, basis)`` of the pieces of dimension ≥ 2 found, basis orthonormal (k x d):
    the piece itself when it is linear, the span of the points found on it when curved (then
    ``how`` says so). ``subspace``: orthonormal basis (k x k′) of the subspace W the cone was
    reduced to (C₂ ⊂ W). ``samples``: random starts run. ``points``: the cone points found,
    ``(c, local dimension)`` with c ∈ ℝᵏ unit."""

    dimension: int | None
    certified: bool
    how: str
    lines: tuple = ()
    sheets: tuple = ()
    subspace: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    samples: int = 0
    points: tuple = ()
    upper: bool = False

    @property
    def bounds(self) -> bool:
        """``dimension`` is an upper bound on dim C₂ (certified, or certified
        but for forms at an interior-point reduction's error taken as zero): what
        a finite-mobility bracket may use as its upper end."""
        return self.dimension is not None and (self.certified or self.upper)

    def __repr__(self) -> str:
        return (f"Cone(dimension={self.dimension}, certified={self.certified}, "
                f"lines={len(self.lines)}, sheets={[d for d, _ in self.sheets]}, "
                f"subspace={self.subspace.shape[1]}, samples={self.samples}, how={self.how!r})")


def _canonical(c):
    """c with its largest-magnitude component positive (a line's representative)."""
    c = np.asarray(c, dtype=float)
    return c if c[np.argmax(np.abs(c))] >= 0 else -c


def _basis_of_forms(M, rtol):
    """A Frobenius-orthonormal basis of the span of the forms M (s x k x k) and the singular
    values kept: those above rtol (the forms are already scaled to largest entry 1)."""
    s, k, _ = M.shape
    if s == 0 or k == 0:
        return np.zeros((0, k, k)), np.zeros(0)
    _, sv, vt = np.linalg.svd(M.reshape(s, k * k), full_matrices=False)
    keep = sv > rtol
    F = vt[keep].reshape(-1, k, k)
    return 0.5 * (F + np.transpose(F, (0, 2, 1))), sv[keep]


def _residual(F, C, w=None):
    """The residual of the rows of C (n): ‖(w_i Q_i(c))_i‖₂ — with ``w`` the singular values of the
    forms' basis, the 2-norm of the original (scaled) forms' values, whatever basis of self-stresses
    they came in (an orthonormal basis of ill-conditioned forms would blow round-off up by 1/σ)."""
    r = _values(F, C)
    return np.linalg.norm(r if w is None else r * w, axis=1)


def _values(F, C):
    """Q_i(c) for each row c of C: (n x s)."""
    return np.einsum("bi,sij,bj->bs", C, F, C)


def _semidefinite(form, rtol):
    """+1 / −1 when the form is positive / negative semidefinite (within rtol · max |λ|), else 0."""
    ev = np.linalg.eigvalsh(form)
    top = max(float(np.abs(ev).max()), 1e-300)
    if ev[0] >= -rtol * top:
        return 1
    if ev[-1] <= rtol * top:
        return -1
    return 0


def _svec(X):
    """Clarabel's PSDTriangleConeT vectorisation: the upper triangle by columns, off-diagonal
    entries times √2 (so ⟨svec X, svec Y⟩ = tr(XY))."""
    n = X.shape[-1]
    iu, ju = np.triu_indices(n)
    order = np.lexsort((iu, ju))  # column-major: by column j, then row i
    iu, ju = iu[order], ju[order]
    w = np.where(iu == ju, 1.0, np.sqrt(2.0))
    return X[..., iu, ju] * w


def _psd_combination(F, rtol, given=()):
    """A nonzero positive semidefinite Z = Σ a_i F_i of trace 1, or None, and a word on how.

    One form: its eigenvalues. Several: first each form alone — the ``given`` forms as they
    came (one a self-stress: the caller's stresses live on few rows, and an idle spin's or a
    coaxial pair's form is semidefinite by itself), then those of the basis F —, then the
    traces (a nonzero PSD matrix has positive trace: all forms traceless ⇒ none), then the SDP
    max tr Z s.t. Z ⪰ 0, tr Z ≤ 1 (Clarabel), whose optimum is 1 when such a Z exists and 0
    otherwise (the feasible set is a cone cut by tr Z ≤ 1) [BW81; DW17, §3.1]. A form that is
    semidefinite by itself is exact where the SDP's optimum is not: an interior point mixes
    in about √tol of the other forms, which tilts the kernel, and the forms left on it then
    read ~1e-6 where they are 0 (a PR2 arm held at q = 0: its two exact spins were taken for
    a definite form, and the arm for second-order rigid)."""
    scaled = [g / float(np.abs(g).max()) for g in given if g.size and float(np.abs(g).max()) > rtol]
    for form in scaled + list(F):
        sg = _semidefinite(form, rtol)
        if sg:
            Z = sg * form
            return Z / np.trace(Z), "a semidefinite form"
    if len(F) == 1:
        return None, "the form is indefinite"
    t = np.einsum("sii->s", F)
    if np.abs(t).max() <= rtol:
        return None, "every combination is traceless, so none is semidefinite"
    import clarabel
    import scipy.sparse as sp

    s, n, _ = F.shape
    Sv = _svec(F).T  # (n(n+1)/2) x s
    A = sp.csc_matrix(np.vstack([t[None, :], -Sv]))
    b = np.zeros(A.shape[0])
    b[0] = 1.0
    st = clarabel.DefaultSettings()
    st.verbose = False
    st.tol_gap_abs = st.tol_gap_rel = st.tol_feas = 1e-10
    solver = clarabel.DefaultSolver(sp.csc_matrix((s, s)), -t, A, b,
                                    [clarabel.NonnegativeConeT(1), clarabel.PSDTriangleConeT(n)], st)
    sol = solver.solve()
    status = str(sol.status)
    if status not in ("Solved", "AlmostSolved"):
        return None, f"the SDP for a semidefinite combination ended {status}"
    a = np.asarray(sol.x, dtype=float)
    opt = float(t @ a)
    if opt < 0.5:  # the optimum is 0 or 1
        return None, f"no semidefinite combination (SDP optimum {opt:.1e})"
    Z = np.einsum("s,sij->ij", a, F)
    return Z / np.trace(Z), f"a semidefinite combination of {s} forms (SDP)"


def _kernel_of(Z, rtol):
    """Orthonormal basis of the kernel of a semidefinite Z (trace 1), cut at the largest relative
    drop of its eigenvalues (at least RANK_GAP), or None when no clear drop exists or Z is not
    semidefinite after all; and a bound on the error of the forms restricted to it."""
    ev, V = np.linalg.eigh(Z)
    ev, V = ev[::-1], V[:, ::-1]
    top = float(ev[0])
    if top <= 0:
        return None, 0.0
    floor = rtol * top
    ext = np.r_[ev, 0.0]
    gaps = ext[:-1] / np.maximum(ext[1:], floor)
    r = int(np.argmax(gaps)) + 1
    if gaps[r - 1] < RANK_GAP or ev[-1] < -ev[r - 1] / RANK_GAP:
        return None, 0.0
    # how far the computed kernel may be from the exact one: for a semidefinite Z the block
    # coupling range and kernel is at most √(μ λ_max) (μ the largest kernel eigenvalue), so the
    # angle is at most √(μ λ_max) / λ_r (Davis–Kahan); the forms restricted to it err as much
    mu = float(np.abs(ev[r:]).max()) if r < len(ev) else 0.0
    return V[:, r:], 2 * np.sqrt(mu * top) / float(ev[r - 1])


def _gn_sphere(F, C, iters=GN_ITERS, w=None):
    """Gauss–Newton on the unit sphere from the rows of C: the forms' gradients projected on the
    sphere's tangent plane (a radial step would be undone by the normalisation), minimum-norm
    steps. Returns the points and their residuals (:func:`_residual`, weights ``w``)."""
    C = C / np.linalg.norm(C, axis=1, keepdims=True)
    for _ in range(iters):
        r = _values(F, C)
        live = np.linalg.norm(r if w is None else r * w, axis=1) > ON_CONE * 1e-2
        if not live.any():
            break
        c, rl = C[live], r[live]
        G = 2 * np.einsum("sij,bj->bsi", F, c)
        Jg = G - np.einsum("bs,bi->bsi", np.einsum("bsi,bi->bs", G, c), c)
        step = -np.einsum("bis,bs->bi", np.linalg.pinv(Jg, rcond=1e-10), rl)
        c = c + step
        nc = np.linalg.norm(c, axis=1, keepdims=True)
        ok = (nc[:, 0] > 1e-12) & np.isfinite(nc[:, 0])
        c[ok] /= nc[ok]
        c[~ok] = C[live][~ok]
        C[live] = c
    res = _residual(F, C, w)
    return C, np.where(np.isfinite(res), res, np.inf)


def _project(F, Y, iters=30, w=None):
    """Nearby cone points of the rows of Y (minimum-norm Gauss–Newton steps, off the sphere)."""
    Y = Y.copy()
    for _ in range(iters):
        r = _values(F, Y)
        scale = np.einsum("bi,bi->b", Y, Y)
        if (np.linalg.norm(r if w is None else r * w, axis=1) <= ON_CONE * 1e-2 * scale).all():
            break
        G = 2 * np.einsum("sij,bj->bsi", F, Y)
        Y = Y - np.einsum("bis,bs->bi", np.linalg.pinv(G, rcond=1e-10), r)
    res = _residual(F, Y, w) / np.maximum(np.einsum("bi,bi->b", Y, Y), 1e-300)
    return Y, res


def _secant_rank(F, w, p, rng, radius):
    """The rank of the secants from p to points of a ball of the given radius around p projected
    back onto the cone, and the secants' leading directions (k x rank)."""
    k = len(p)
    m = 2 * k + 4
    U = rng.normal(size=(m, k))
    U /= np.linalg.norm(U, axis=1, keepdims=True)
    Y, res = _project(F, p + radius * U, w=w)
    D = Y - p
    dist = np.linalg.norm(D, axis=1)
    ok = (res <= 100 * ON_CONE) & (dist > 0) & (dist <= 4 * radius)
    if ok.sum() < 2:
        return None, None
    S = D[ok] / dist[ok, None]
    _, sv, vt = np.linalg.svd(S, full_matrices=False)
    rank = int(np.sum(sv > SECANT_SHARE * sv[0]))
    return rank, vt[:rank].T


def _flat_piece(F, w, T, rng):
    """An orthonormal basis of the linear piece of the cone spanned near T (k x d), or None when
    the points projected from span T do not lie in a d-dimensional subspace inside the cone."""
    d = T.shape[1]
    C, res = _gn_sphere(F, (T @ rng.normal(size=(d, 2 * d + 2))).T, w=w)
    if (res > ON_CONE).any():
        return None
    u, sv, _ = np.linalg.svd(C.T, full_matrices=False)
    if d < len(sv) and sv[d] > FLAT_RTOL * sv[0]:
        return None
    B = u[:, :d]
    G = (B @ rng.normal(size=(d, 2 * d + 2))).T
    G /= np.linalg.norm(G, axis=1, keepdims=True)
    if _residual(F, G, w).max() > 100 * ON_CONE:
        return None
    return B


def _in_span(c, B):
    return float(np.linalg.norm(c - B @ (B.T @ c))) <= SAME_LINE


class _Pieces:
    """Lines and sheets found on the cone (coordinates of W), with the novelty rule."""

    def __init__(self, F, w, rng):
        self.F, self.w, self.rng = F, w, rng
        self.k = F.shape[1]
        self.lines: list = []
        self.flats: list = []     # (d, B)
        self.curved: dict = {}    # d -> span of the points found on curved pieces
        self.points: list = []
        self.smooth = 0           # the largest dimension at a smooth point
        self.notes: set = set()

    def known(self, c):
        return (any(min(np.linalg.norm(c - l), np.linalg.norm(c + l)) <= SAME_LINE for l in self.lines)
                or any(_in_span(c, B) for _, B in self.flats))

    def add(self, c) -> bool:
        """Classify a cone point; True when it brings something new."""
        if self.known(c):
            return False
        F, k = self.F, self.k
        G = 2 * np.einsum("sij,j->si", F, c)
        rg = numeric_rank(G, GRADIENT_RTOL).rank
        upper = k - rg
        T = None
        if upper == 1:     # the radial line is in the cone: local dimension ≥ 1
            dim = 1
        elif rg == len(F):  # independent gradients: a manifold of dimension k′ − s′ (IFT)
            dim = upper
            T = null_space(G, rg)
            self.smooth = max(self.smooth, dim)
        else:
            r1, T1 = _secant_rank(F, self.w, c, self.rng, SECANT_RADII[0])
            r2, T2 = _secant_rank(F, self.w, c, self.rng, SECANT_RADII[1])
            if r2 is None and r1 is None:
                self.notes.add("a secant test failed (projections did not converge); the gradient "
                               "bound was used")
                dim, T = upper, null_space(G, rg)
            else:
                dim, T = (r2, T2) if r2 is not None else (r1, T1)
                if r1 is not None and r2 is not None and r1 != r2:
                    self.notes.add("the secant ranks on the two radii disagreed at some point; "
                                   "the smaller radius was taken")
                if dim > upper:
                    self.notes.add("a secant rank exceeded the gradient bound (a crossing); "
                                   "the bound was taken")
                    dim, T = upper, null_space(G, rg)
                elif dim < upper:
                    self.notes.add("the gradient bound exceeded the secant rank at singular points; "
                                   "the secant rank was taken")
                dim = max(dim, 1)
        self.points.append((c, dim))
        if dim == 1:
            self.lines.append(_canonical(c))
            return True
        B = _flat_piece(F, self.w, T, self.rng)
        if B is not None:
            self.flats.append((dim, B))
            self.lines = [l for l in self.lines if not _in_span(l, B)]
            return True
        H = self.curved.get(dim)
        stack = T if H is None else np.hstack([H, T])
        u, sv, _ = np.linalg.svd(stack, full_matrices=False)
        H2 = u[:, sv > 1e-6 * sv[0]]
        self.curved[dim] = H2
        return H is None or H2.shape[1] > H.shape[1]

    def sheets(self):
        return [(d, B) for d, B in self.flats] + sorted(self.curved.items())

    def dimension(self):
        dims = [d for _, d in self.points]
        return max(dims) if dims else None


def _whole(W):
    """lines/sheets of the cone that is all of W."""
    k = W.shape[1]
    if k == 0:
        return (), ()
    if k == 1:
        return (_canonical(W[:, 0]),), ()
    return (), ((k, W),)


def _two_dimensional(F, polish):
    """The exact cone of forms on ℝ² with no semidefinite combination: the first form is indefinite,
    its two lines are the only candidates; keep those where every form vanishes. Returns the lines
    and whether every candidate was decided."""
    ev, V = np.linalg.eigh(F[0])
    lo, hi = ev[0], ev[-1]  # lo < 0 < hi
    cands = [np.sqrt(hi) * V[:, 0] + sg * np.sqrt(-lo) * V[:, 1] for sg in (1.0, -1.0)]
    lines, decided = [], True
    for c in cands:
        c = c / np.linalg.norm(c)
        r = float(polish(c[None])[1][0])
        if r <= 100 * ON_CONE:
            lines.append(c)
        elif r < OFF_CONE:
            decided = False
    return lines, decided


def _rank_two(form, rtol):
    """The two linear factors p, q of an indefinite rank-2 form (cᵀ form c = (p·c)(q·c)), or None."""
    ev, V = np.linalg.eigh(form)
    top = float(np.abs(ev).max())
    small = np.abs(ev) <= rtol * top
    if np.sum(~small) != 2 or not (ev[0] < 0 < ev[-1]):
        return None
    a, b = np.sqrt(ev[-1]) * V[:, -1], np.sqrt(-ev[0]) * V[:, 0]
    return a + b, a - b


def real_cone(M, *, tol: float = 0.0, rtol: float = CONE_RTOL, seed: int = 0,
              quiet: int | None = None, max_starts: int = MAX_STARTS) -> Cone:
    """The real cone C₂ = {c ∈ ℝᵏ : cᵀ M_i c = 0 ∀ i} of the forms M (s x k x k): its dimension,
    certified where possible, and its pieces (lines and sheets).

    Method
    ------
    1. *Facial reduction* [BW81; DW17]. If some combination Z = Σ a_i M_i is positive
       semidefinite and nonzero, every real cone point has cᵀZc = 0, hence Zc = 0: C₂ ⊂ ker Z.
       Restrict the forms to W = ker Z and repeat; Z definite on W ⇒ C₂ = {0} (certified:
       second-order rigid, hence rigid [CW96]). One form is tested by its eigenvalues,
       several by the SDP max tr Z s.t. Z ⪰ 0, tr Z ≤ 1 (Clarabel), whose interior-point
       optimum lies in the relative interior of the optimal face (the largest-rank Z); its kernel
       is cut at the largest relative eigenvalue drop (``RANK_GAP``). This is exact on
       semidefinite forms: idle spins, positive forms on crank and rocker.
    2. On W (dimension k′): forms all zero ⇒ C₂ = W (certified). k′ = 2 ⇒ the candidate lines of
       one indefinite form are tested against the others (certified, 0 or 1). One indefinite form
       ⇒ dim k′ − 1 (certified; a rank-2 form is two hyperplanes, given exactly). Else sample:
       Gauss–Newton on the unit sphere of W from random starts, until max(32, 8k′) consecutive
       starts bring no new line or sheet (at most ``max_starts``). At each point found the local
       dimension is k′ − rank(∇Q) when the gradients are independent (implicit function
       theorem), 1 when that bound is 1 (the radial line), else the rank of the secants to a
       ball around the point projected back onto the cone, on two radii [M18, §3] (the gradient
       bound overstates the dimension where the gradients are dependent).
    3. dim C₂ = the largest local dimension found; certified when it is k′ − 1 at a smooth point
       (a nonzero form bounds it by k′ − 1). With no point found: ``None`` (undecided) — a
       sampled-only zero is never reported as 0.

    Parameters
    ----------
    M : array (s x k x k), or (k x k) for one form.
    tol : absolute size below which all forms count as zero (the caller's units).
    rtol : relative size below which a form, or a combination, is zero (``CONE_RTOL``).
    seed : the random starts' seed. quiet : override of the no-novelty run length.
    max_starts : the cap on random starts.

    References
    ----------
    [BW81] J. M. Borwein, H. Wolkowicz, "Facial reduction for a cone-convex programming problem",
    J. Austral. Math. Soc. A 30 (1981). [DW17] D. Drusvyatskiy, H. Wolkowicz, "The many faces of
    degeneracy in conic optimization", Found. Trends Optim. 3 (2017). [CW96], [M16] (module).
    [M18] A. Müller, "Higher-order analysis of kinematic singularities of lower pair linkages and
    serial manipulators", J. Mech. Robot. 10 (2018).

    Examples
    --------
    >>> real_cone(np.diag([1.0, -1.0])).dimension              # x² − y²: two lines
    1
    >>> c = real_cone(np.diag([1.0, 1.0])); c.dimension, c.certified   # x² + y²: the origin
    (0, True)
    >>> real_cone(np.diag([1.0, 0.0])).dimension               # x² = 0 in ℝ²: the y axis
    1
    >>> pencil = np.array([np.diag([1.0, -1.0]), [[0.0, 1.0], [1.0, 0.0]]])  # (x + iy)² = 0
    >>> c = real_cone(pencil); c.dimension, c.certified
    (0, True)
    >>> c = real_cone(np.diag([0.0, 1.0, 1.0, 0.0]))           # y² + z² in ℝ⁴: the spin plane
    >>> c.dimension, c.certified, c.subspace.shape
    (2, True, (4, 2))
    """
    M = np.asarray(M, dtype=float)
    if M.ndim == 2:
        M = M[None]
    s, k = M.shape[0], M.shape[-1]
    if k == 0:
        return Cone(0, True, "no motion to extend", subspace=np.zeros((0, 0)))
    scale = float(np.abs(M).max()) if M.size else 0.0
    I = np.eye(k)
    if s == 0 or scale <= tol or scale == 0.0:
        lines, sheets = _whole(I)
        return Cone(k, True, "no (nonzero) forms: every direction extends", lines, sheets, I)
    Mh = M / scale
    Mh = 0.5 * (Mh + np.transpose(Mh, (0, 2, 1)))
    quiet_run = quiet
    full = _basis_of_forms(Mh, rtol)
    return _solve(Mh, I, rtol, np.random.default_rng(seed), quiet_run, max_starts, [MAX_SPLITS, {}], full)


MAX_SPLITS = 1024
MAX_POINTS = 256
"""At most this many cone points are kept in a result (they are examples, not the cone)."""
"""At most this many splits of the cone along rank-2 forms (each a product of two linear forms)
in one :func:`real_cone` call (a subspace reached twice is solved once); beyond, the remaining
pieces are sampled."""


def _split(Mh, W, rtol):
    """A form of the given family, restricted to W, that is indefinite of rank 2 — the product of
    two linear forms (p·c)(q·c) — as (p, q) in W's coordinates, or None."""
    N = np.einsum("ia,sij,jb->sab", W, Mh, W)
    F, _ = _basis_of_forms(N, rtol)
    for form in list(N) + list(F):
        if np.abs(form).max() <= rtol:
            continue
        pq = _rank_two(form, rtol)
        if pq is not None:
            return pq
    return None


def _union(parts, W, steps_how):
    """The cone that is the union of the cones ``parts`` (of hyperplanes of W), or None when a part
    is undecided."""
    if any(c.dimension is None for c in parts):
        return None
    sheets: list = []
    for c in parts:
        for d, B in c.sheets:
            if not any(d == d2 and np.allclose(B @ B.T, B2 @ B2.T, atol=SAME_LINE) for d2, B2 in sheets):
                sheets.append((d, B))
    lines: list = []
    for c in parts:
        for l in c.lines:
            if any(min(np.linalg.norm(l - m), np.linalg.norm(l + m)) <= SAME_LINE for m in lines):
                continue
            if any(_in_span(l, B) for _, B in sheets):
                continue
            lines.append(l)
    dim = max(c.dimension for c in parts)
    cert = all(c.certified for c in parts)
    upper = not cert and all(c.certified or c.upper for c in parts)
    leaves = [h for c in parts for h in (c.how.split(" | ")[1:] if c.how.startswith("split:") else [c.how])]
    how = (f"split: {steps_how}: split along products of two linear forms into {len(lines)} line(s) "
           f"and {len(sheets)} sheet(s) | " + " | ".join(dict.fromkeys(leaves)))
    points: dict = {}   # each point once (pieces shared by several splits hold the same points)
    for c in parts:
        for pt in c.points:
            points.setdefault((tuple(np.round(_canonical(pt[0]), 9)), pt[1]), pt)
    return Cone(dim, cert, how, tuple(lines), tuple(sheets), W, sum(c.samples for c in parts),
                tuple(list(points.values())[:MAX_POINTS]), upper)


def _solve_once(Mh, W, rtol, rng, quiet, max_starts, splits, full, noise) -> Cone:
    """:func:`_solve` on W, or its answer when the same subspace was already solved
    in this call (splits along products of linear forms reach one subspace by many
    orders: the N-four-bar's N forms give 2ᴺ paths to N + 1 lines)."""
    key = tuple(np.round(W @ W.T, 8).ravel())
    memo = splits[1]
    if key not in memo:
        memo[key] = _solve(Mh, W, rtol, rng, quiet, max_starts, splits, full, noise)
    return memo[key]


def _solve(Mh, W, rtol, rng, quiet, max_starts, splits, full, noise=None) -> Cone:
    """:func:`real_cone` of the forms Mh (largest entry 1) on the subspace W (orthonormal); ``full``
    an orthonormal basis of all the forms on ℝᵏ."""
    steps: list[str] = []
    noise = rtol if noise is None else noise  # forms below this on W are zero (grows with inexact reductions)
    dropped = [0.0]  # the floor at which forms above rtol were dropped (0: none)

    def done(dim, certified, how, lines=(), sheets=(), samples=0, points=()):
        reduced = f"facial reduction to dimension {W.shape[1]} ({'; '.join(steps)}); " if steps else ""
        upper = False
        if certified and dim and dropped[0]:
            # forms below the raised floor were dropped: the cone may be smaller (never a wrong 0)
            certified, upper = False, True
            how += (f" (an upper bound only: forms below {dropped[0]:.1e}, the error of an interior-point "
                    "reduction, were taken as zero)")
        return Cone(dim, certified, reduced + how, tuple(lines), tuple(sheets), W, samples, tuple(points),
                    upper)

    while True:
        kk = W.shape[1]
        if kk == 0:
            return done(0, True, "nothing is left: the cone is {0} (second-order rigid)")
        N = np.einsum("ia,sij,jb->sab", W, Mh, W)
        F, wF = _basis_of_forms(N, noise)
        if noise > rtol and len(_basis_of_forms(N, rtol)[1]) > len(wF):
            dropped[0] = max(dropped[0], noise)
        if len(F) == 0:
            lines, sheets = _whole(W)
            return done(kk, True, f"every form vanishes on W: the cone is W, dimension {kk}",
                        lines, sheets)
        Z, why = _psd_combination(F, rtol, N)
        if Z is None:
            break
        V, err = _kernel_of(Z, rtol)
        noise = max(noise, REDUCTION_MARGIN * err)
        if V is None:
            steps.append(f"{why} without a clear kernel: not used")
            break
        steps.append(f"{why}, kernel {V.shape[1]} of {kk}")
        if V.shape[1] == 0:
            W = W @ V
            return done(0, True, "a positive definite combination: the cone is {0}, second-order rigid")
        W = W @ V
    def polish(C):
        """Points of W (rows of C) polished on the sphere of ℝᵏ with all the forms, and their
        residuals there: W from an interior-point Z is exact only to ~1e-10, so the cone's points
        may lie that far outside it; a point counts when the original forms vanish to round-off."""
        X, res = _gn_sphere(full[0], C @ W.T, iters=POLISH_ITERS, w=full[1])
        Y = X @ W
        n = np.linalg.norm(Y, axis=1, keepdims=True)
        return Y / np.maximum(n, 1e-300), res

    kk = W.shape[1]
    to_k = lambda c: _canonical(W @ c)
    if kk == 2:
        lines, decided = _two_dimensional(F, polish)
        if not decided:
            return done(None, False, "on the plane W, a candidate line is neither on nor clearly off "
                                     "the cone: undecided")
        return done(len(lines) and 1, True,
                    f"exact on the plane W: {len(lines)} common real line(s) of the forms",
                    [to_k(c) for c in lines], points=[(W @ c, 1) for c in lines])
    if len(F) == 1:
        pq = _rank_two(F[0], rtol)
        if pq is not None:
            sheets = [(kk - 1, W @ null_space(v[None], 1)) for v in pq]
            if kk - 1 == 1:
                return done(1, True, "one rank-2 form: two lines", [_canonical(B[:, 0]) for _, B in sheets])
            return done(kk - 1, True, f"one rank-2 form: two hyperplanes of W, dimension {kk - 1}",
                        sheets=sheets)
    if len(F) > 1 and splits[0] > 0:
        pq = _split(Mh, W, noise)
        if pq is not None:
            splits[0] -= 1
            parts = [_solve_once(Mh, W @ null_space(v[None], 1), rtol, rng, quiet, max_starts, splits,
                                 full, noise) for v in pq]
            u = _union(parts, W, "; ".join(steps) or "on W")
            if u is not None:
                if u.certified and u.dimension and dropped[0]:
                    u = replace(u, certified=False, upper=True, how=u.how + f" (an upper bound only: forms below "
                                f"{dropped[0]:.1e} were taken as zero)")
                return u
            steps.append("a split along a rank-2 form left a piece undecided: sampled instead")
    pieces = _Pieces(F, wF, rng)
    quiet = quiet if quiet is not None else max(QUIET_MIN, QUIET_PER_DIM * kk)
    starts = run = 0
    least = np.inf
    while starts < max_starts and run < quiet:
        C, res = polish(_gn_sphere(F, rng.normal(size=(min(_BATCH, max_starts - starts), kk)))[0])
        for c, r in zip(C, res):
            starts += 1
            least = min(least, float(r))
            new = r <= ON_CONE and pieces.add(c)
            run = 0 if new else run + 1
            if run >= quiet:
                break
    dim = pieces.dimension()
    lines = [to_k(l) for l in pieces.lines]
    sheets = [(d, W @ B) for d, B in pieces.sheets()]
    points = [(W @ c, d) for c, d in pieces.points]
    curved = [d for d in pieces.curved]
    notes = "".join(f"; {n}" for n in sorted(pieces.notes))
    if curved:
        notes += f"; curved pieces of dimension {curved}: their sheets are the spans of the points found"
    if len(F) == 1:
        return done(kk - 1, True, f"one indefinite form: a hypersurface of W, dimension {kk - 1}{notes}",
                    lines, sheets, starts, points)
    if dim is None:
        return done(None, False, f"no cone point reached from {starts} starts (least residual "
                                 f"{least:.1e}) and no certificate that there is none: undecided",
                    samples=starts)
    cert = dim == kk - 1 and pieces.smooth == dim
    how = (f"sampled {starts} starts: {len(lines)} line(s), sheets of dimension "
           f"{[d for d, _ in sheets]}; the largest local dimension {dim}"
           + (" at a smooth point, the most a nonzero form allows (certified)" if cert else
              " (sampled, not certified)") + notes)
    return done(dim, cert, how, lines, sheets, starts, points)


_FORM_ZERO = 1e-8  # a form whose entries are all below this (orthonormal stresses) is zero


def cone_dimension(M, tol=_FORM_ZERO, samples=64, seed=0) -> int | None:
    """dim of the real cone {c : cᵀ M_i c = 0 ∀ i} (M: s x k x k): ``real_cone(M).dimension``
    (``tol`` the absolute zero of the forms; ``samples`` is kept for old callers and ignored).
    None when undecided (no point found and no certificate of {0}); 0 only when certified.

    >>> cone_dimension(np.array([[[1.0, 0], [0, -1]]]))   # c1² − c2² = 0: two lines
    1
    >>> cone_dimension(np.array([[[1.0, 0], [0, 1]]]))    # c1² + c2² = 0: the origin
    0
    """
    M = np.asarray(M, dtype=float)
    if M.ndim == 3 and (M.shape[0] == 0 or M.shape[-1] == 0):
        return M.shape[-1]
    return real_cone(M, tol=tol, seed=seed).dimension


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
        # factor_rows' basis S has the identity at the dependent rows (σ_min(S) ≥ 1), so these
        # forms are at least as large as those of an orthonormal basis: the zero test holds for
        # both. They are kept unmixed: each of S's stresses lives on few rows (one loop of a
        # chain), so its form is often a product of two linear forms, along which the cone splits
        # exactly; real_cone orthonormalises their span itself.
        M = quadratic_forms(system, block, A, K, stresses)
    cone = real_cone(M, tol=_FORM_ZERO)
    dim = cone.dimension
    if dim is None:
        return SecondOrder(n_first, None, False,
                           f"the second-order cone is undecided: {cone.how}", cone)
    if dim == n_first:
        why = "every instantaneous motion extends to second order"
    elif dim == 0:
        why = ("no instantaneous motion extends to second order: rigid, though it moves "
               "instantaneously (second-order rigid)")
    else:
        why = (f"only {dim} of the {n_first} instantaneous directions extend{'s' if dim == 1 else ''} "
               "to second order (a singular pose; --finite says on how many branches it moves)")
    if not cone.certified:
        why += " [sampled, not certified]"
    return SecondOrder(n_first, dim, True, why, cone)
