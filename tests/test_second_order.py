"""Second-order mobility against an independent joint-space computation.

For a single loop the closure is Σ S_i q̇_i = 0 (S_i the joints' unit screws
in loop order); differentiating once more, Σ S_i q̈_i + Σ_i [V_{i−1}, S_i q̇_i] = 0
with V_{i−1} = Σ_{j<i} S_j q̇_j and [·,·] the Lie bracket of twists. A
first-order motion extends iff every left null vector of S annihilates the
bracket sum: quadratic forms in joint space, whose cone dimension must equal
the tool's (body-space, wrench-rate) second-order mobility.
"""
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from mobility.check import catalog_path
from mobility.format import load_model
from mobility.mechanism.analysis import analyze
from mobility.mechanism.second_order import cone_dimension, real_cone
from mechgen import freedom_matrix, model_of

SET = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def bracket(a, b):
    va, wa, vb, wb = a[:3], a[3:], b[:3], b[3:]
    return np.r_[np.cross(wa, vb) - np.cross(wb, va), np.cross(wa, wb)]


def joint_space_second_order(model):
    S = freedom_matrix(model)  # the joints' unit screws in loop (file) order, FORMAT.md order within
    u, s, vt = np.linalg.svd(S)
    r = int(np.sum(s > 1e-9 * s[0]))
    N = vt[r:].T          # joint-space first-order motions (F x k)
    L = u[:, r:]          # left null space of S (6 x s)
    k, F = N.shape[1], S.shape[1]

    def b(qa, qb):
        V, out = np.zeros(6), np.zeros(6)
        for i in range(F):
            out += bracket(V, S[:, i] * qb[i])
            V = V + S[:, i] * qa[i]
        return out

    M = np.zeros((L.shape[1], k, k))
    for p in range(k):
        for q in range(k):
            M[:, p, q] = L.T @ b(N[:, p], N[:, q])
    M = 0.5 * (M + M.transpose(0, 2, 1))
    if L.shape[1] == 0:
        return k, k
    return k, cone_dimension(M)


def planar_loop_in_space(points):
    names = ["ground"] + [f"b{i}" for i in range(1, len(points))]
    joints = [{"name": f"J{i + 1}", "type": "R", "bodies": [names[i], names[(i + 1) % len(points)]],
               "point": [float(p[0]), float(p[1]), 0.0], "axis": [0, 0, 1]} for i, p in enumerate(points)]
    return model_of({"bodies": names, "joints": joints})


@pytest.mark.parametrize("name,first,second", [
    ("four_bar_change_point", 2, 1), ("parallelogram_flat", 2, 1), ("planar_shaky_triad", 1, 0),
    ("four_bar_spatial_parallel", 1, 1), ("bennett", 1, 1), ("door_two_hinges", 1, 1),
    ("puma560_held_wrist_singular", 1, 1), ("sarrus", 1, 1), ("spherical_4r", 1, 1),
])
def test_catalog_second_order(name, first, second):
    r = analyze(load_model(catalog_path(name)))
    assert (r.mobility, r.second_order["mobility"]) == (first, second)


def test_change_point_in_space_matches_joint_space():
    m = planar_loop_in_space([(0, 0), (1, 0), (3, 0), (2, 0)])   # a=1, b=2, c=1, d=2 folded flat
    k, dim = joint_space_second_order(m)
    r = analyze(m)
    assert (r.mobility, r.second_order["mobility"]) == (k, dim) == (2, 1)


@SET
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(4, 6), collinear=st.booleans())
def test_planar_loops_agree_with_joint_space(seed, n, collinear):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n, 2)) * 2
    if collinear:  # all pivots on one line: singular poses with crossing branches or shakiness
        pts[:, 1] = 0.0
        pts[:, 0] = np.round(pts[:, 0] * 4) / 4 + np.arange(n) * 1e-3
    m = planar_loop_in_space(pts)
    k, dim = joint_space_second_order(m)
    r = analyze(m)
    assert r.mobility == k
    assert r.second_order["mobility"] == dim


def test_universal_joint_loop_agrees_with_joint_space():
    # A spatial RUUR-like loop: ground–R–U–U–R–ground; the U's cross moment turns with both bodies.
    m = model_of({"bodies": ["ground", "a", "b", "c"], "joints": [
        {"name": "R1", "type": "R", "bodies": ["ground", "a"], "point": [0, 0, 0], "axis": [0, 0, 1]},
        {"name": "U1", "type": "U", "bodies": ["a", "b"], "point": [1, 0, 0], "axes": [[0, 0, 1], [0, 1, 0]]},
        {"name": "U2", "type": "U", "bodies": ["b", "c"], "point": [2, 0, 0], "axes": [[0, 1, 0], [0, 0, 1]]},
        {"name": "R2", "type": "R", "bodies": ["c", "ground"], "point": [3, 0, 0], "axis": [0, 0, 1]}]})
    k, dim = joint_space_second_order(m)
    r = analyze(m)
    assert r.mobility == k and r.second_order["mobility"] == dim


def test_cone_dimension_examples():
    assert cone_dimension(np.zeros((1, 3, 3))) == 3
    assert cone_dimension(np.array([np.diag([1.0, -1.0, 0.0])])) == 2   # planes c1 = ±c2
    assert cone_dimension(np.array([np.diag([1.0, 1.0, 1.0])])) == 0


DIRS = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0]]


@SET
@given(seed=st.integers(0, 2**32 - 1))
def test_degenerate_spatial_loops_agree_with_joint_space(seed):
    # Loops of R, P, C, S, U joints on integer points of a plane with axes among
    # a few directions: dependent constraints and crossing branches are common.
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 7))
    names = ["ground"] + [f"b{i}" for i in range(1, n)]
    joints = []
    for i in range(n):
        t = ["R", "P", "C", "S", "U"][rng.integers(5)]
        d = {"name": f"J{i + 1}", "type": t, "bodies": [names[i], names[(i + 1) % n]]}
        if t in ("R", "C", "S", "U"):
            d["point"] = [float(rng.integers(-2, 3)), float(rng.integers(-1, 2) * (seed % 2)), 0.0]
        if t in ("R", "P", "C"):
            d["axis"] = DIRS[rng.integers(4)]
        if t == "U":
            a = int(rng.integers(3))
            d["axes"] = [DIRS[a], DIRS[(a + 1) % 3]]
        joints.append(d)
    m = model_of({"bodies": names, "joints": joints})
    k, dim = joint_space_second_order(m)
    r = analyze(m)
    assert (r.mobility, r.second_order["mobility"]) == (k, dim)


def test_definite_forms_on_a_two_dimensional_motion_space_give_zero():
    # P = (0, 0) held by two straight two-bar legs P–M1–G1 (along x) and P–M2–G2
    # (along y), each of length 2, and one bar P–G3 to G3 = (−1, −1); pins are R joints.
    # By hand: v_P = 0 (legs give v_P·x = v_P·y = 0; the bar's v_P·(1, 1) = 0 is the
    # dependent row, one self-stress); the first-order motions are M1 moving along y
    # at m1 and M2 along x at m2 (2-D). The self-stress is tension t1 = t2 = 1 in both
    # bars of each leg, t3 = √2 in P–G3 (equilibrium at P: t1 x + t2 y + t3 (−1,−1)/√2 = 0).
    # The second-order condition [CW96] Σ_bars (t/L) |v_i − v_j|² = 0 reads
    # 2 m1² + 2 m2² = 0: definite, so only m = 0 extends and second-order mobility is 0
    # (indeed rigid: the straight legs cannot shorten). Instantaneous mobility 2.
    pts = {"G1": [2, 0], "M1": [1, 0], "G2": [0, 2], "M2": [0, 1], "G3": [-1, -1], "P": [0, 0]}
    joints = [("A1", "ground", "a1", "G1"), ("B1", "a1", "b1", "M1"), ("A2", "ground", "a2", "G2"),
              ("B2", "a2", "b2", "M2"), ("C", "ground", "c", "G3"), ("P1", "b1", "b2", "P"),
              ("P2", "b1", "c", "P")]
    m = model_of({"space": "planar", "bodies": ["ground", "a1", "b1", "a2", "b2", "c"],
                  "joints": [{"name": n, "type": "R", "bodies": [a, b], "point": pts[p]}
                             for n, a, b, p in joints]})
    r = analyze(m)
    assert (r.count, r.dependent, r.mobility) == (1, 1, 2)
    assert r.second_order["mobility"] == 0


def test_cone_dimension_of_definite_forms_is_zero():
    # c1² + c2² (and any positive multiple, in any orthonormal basis) vanishes only at 0.
    rng = np.random.default_rng(3)
    for k in (2, 3):
        Q, _ = np.linalg.qr(rng.normal(size=(k, k)))
        for M in (np.eye(k), 0.12 * np.eye(k), Q @ np.diag(rng.uniform(1, 2, k)) @ Q.T):
            assert cone_dimension(np.array([M])) == 0
            assert cone_dimension(np.array([-M, M @ M])) == 0


# --- real_cone against closed forms ---------------------------------------------------------

def _sym(i, j, k):
    A = np.zeros((k, k))
    A[i, j] += 0.5
    A[j, i] += 0.5
    return A


def _star(loops=3):
    """(φ, a_1 … a_n): forms a_i (a_i − 2φ); the real cone is the 2ⁿ lines a_i ∈ {0, 2φ}."""
    k = loops + 1
    forms, lines = [], []
    for i in range(1, k):
        A = np.zeros((k, k))
        A[i, i] = 1.0
        A[0, i] = A[i, 0] = -1.0
        forms.append(A)
    for bits in range(2 ** loops):
        v = np.r_[1.0, [2.0 * ((bits >> j) & 1) for j in range(loops)]]
        lines.append(v / np.linalg.norm(v))
    return np.array(forms), lines


def _plane_and_line():
    """(x, y, z, w): the plane z = w = 0 and the line x = y = 0, z = w (products of linear forms)."""
    x, y, z, w = range(4)
    M = np.array([2 * _sym(x, z, 4), 2 * _sym(y, z, 4), 2 * _sym(x, w, 4), 2 * _sym(y, w, 4),
                  np.diag([0, 0, 1.0, 0]) - _sym(z, w, 4), _sym(z, w, 4) - np.diag([0, 0, 0, 1.0])])
    return M, np.array([0, 0, 1.0, 1.0]) / np.sqrt(2), np.eye(4)[:, :2]


CASES = {  # name: (forms, dimension, certified, number of lines or None)
    "two lines": (np.array([np.diag([1.0, -1.0])]), 1, True, 2),
    "origin": (np.array([np.eye(2)]), 0, True, 0),
    "x² = 0": (np.array([np.diag([1.0, 0.0])]), 1, True, 1),
    "(x + iy)² = 0": (np.array([np.diag([1.0, -1.0]), [[0, 1.0], [1.0, 0]]]), 0, True, 0),
    # three bars on spherical joints in a straight line: 2(y'² + z'²), two idle spins
    "spins": (np.array([np.diag([0, 2.0, 2.0, 0])]), 2, True, 0),
    # RSSR, coupler meeting both axes: positive on crank and rocker, zero on the spin
    "RSSR": (np.array([np.diag([1.0, 3.0, 0.0])]), 1, True, 1),
    "star of three loops": (_star()[0], 1, True, 8),
    "plane and line": (_plane_and_line()[0], 2, True, 1),
    "definite pair": (np.array([np.diag([1.0, 2, 3]), np.diag([1.0, -1, 0])]), 0, True, 0),
}


def _rotate(M, Q):
    return np.einsum("ai,sij,jb->sab", Q.T, M, Q)


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("scale", [1.0, 1e-6, 1e6])
@pytest.mark.parametrize("rotate", [False, True])
def test_real_cone_closed_forms(name, scale, rotate):
    M, dim, certified, n_lines = CASES[name]
    k = M.shape[1]
    Q = np.linalg.qr(np.random.default_rng(7).normal(size=(k, k)))[0] if rotate else np.eye(k)
    c = real_cone(_rotate(M, Q) * scale)
    assert (c.dimension, c.certified, len(c.lines)) == (dim, certified, n_lines), c.how
    for line in c.lines:   # every line is on the cone
        assert np.abs(np.einsum("i,sij,j->s", line, _rotate(M, Q), line)).max() < 1e-9


def test_star_lines_are_the_eight_given_ones():
    M, lines = _star()
    rng = np.random.default_rng(1)
    Q = np.linalg.qr(rng.normal(size=(4, 4)))[0]
    for forms in (M, np.einsum("ts,sij->tij", rng.normal(size=(3, 3)), M)):  # the second: mixed forms
        c = real_cone(_rotate(forms, Q))
        assert c.dimension == 1 and len(c.lines) == 8, c.how
        want = [Q.T @ v for v in lines]
        for v in want:
            assert min(min(np.linalg.norm(v - l), np.linalg.norm(v + l)) for l in c.lines) < 1e-6


def test_star_found_by_sampling_when_no_form_factors():
    # A random mix of the star's forms has no rank-2 member in general: the cone is sampled.
    M, _ = _star()
    rng = np.random.default_rng(5)
    mixed = np.einsum("ts,sij->tij", np.linalg.qr(rng.normal(size=(3, 3)))[0] + 0.3 * rng.normal(size=(3, 3)), M)
    c = real_cone(mixed)
    assert c.dimension == 1 and len(c.lines) == 8 and c.samples > 0, c.how


def test_plane_and_line_pieces():
    M, line, plane = _plane_and_line()
    c = real_cone(M)
    assert c.dimension == 2 and [d for d, _ in c.sheets] == [2]
    B = c.sheets[0][1]
    assert np.allclose(B @ B.T, plane @ plane.T, atol=1e-8)
    assert len(c.lines) == 1 and min(np.linalg.norm(c.lines[0] - line), np.linalg.norm(c.lines[0] + line)) < 1e-8


def test_spin_subspace_is_the_spin_plane():
    c = real_cone(np.array([np.diag([0, 2.0, 2.0, 0])]))
    P = c.subspace @ c.subspace.T
    assert np.allclose(P, np.diag([1.0, 0, 0, 1.0]), atol=1e-12)
    assert c.sheets[0][0] == 2 and c.lines == ()


def test_curved_cone_and_intersection():
    c = real_cone(np.array([np.diag([1.0, 1.0, -1.0])]))   # the circular cone x² + y² = z²
    assert (c.dimension, c.certified) == (2, True)
    c = real_cone(np.array([np.diag([1.0, 1, -1, 0]), np.diag([0, 1.0, 0, -1]),
                            np.diag([1.0, 0, 0, -1]) + _sym(0, 1, 4)]))
    assert c.dimension == 1   # three quadrics in ℝ⁴: finitely many lines, if any


def test_undecided_is_not_zero():
    # Sampling with a single start that cannot converge: no point, no certificate ⇒ None, not 0.
    rng = np.random.default_rng(0)
    M = rng.normal(size=(3, 5, 5))
    M = M + M.transpose(0, 2, 1)
    c = real_cone(M, max_starts=1, quiet=1)
    assert c.dimension in (None, 2) and (c.dimension is not None or not c.certified)
    assert c.dimension != 0


@SET
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(3, 5), data=st.data())
def test_coordinate_lines_in_any_basis(seed, k, data):
    """The forms vanishing at m coordinate points (all x_i x_j, i ≠ j, and x_j², j > m) cut out exactly
    the m coordinate lines; in a random (non-orthogonal) basis, with mixed and scaled forms: found
    exactly, or — where the mixing leaves forms within the interior-point reduction's error — an
    upper bound that says so and holds every line (never a certified wrong answer)."""
    m = data.draw(st.integers(1, k))
    rng = np.random.default_rng(seed)
    E = [2 * _sym(i, j, k) for i in range(k) for j in range(i + 1, k)] + \
        [np.diag(np.eye(k)[j]) for j in range(m, k)]
    T = rng.normal(size=(k, k)) + 2 * np.eye(k)   # c = T y: forms T⁻ᵀ E T⁻¹
    Ti = np.linalg.inv(T)
    M = np.einsum("ai,sij,jb->sab", Ti.T, np.array(E), Ti)
    M = np.einsum("ts,sij->tij", rng.normal(size=(len(E), len(E))), M) * 10.0 ** rng.uniform(-6, 6)
    c = real_cone(M, seed=seed % 1000)
    want = [T[:, i] / np.linalg.norm(T[:, i]) for i in range(m)]
    if not c.certified and c.upper:
        # an ill-conditioned mixing left forms at the interior point's own error: an upper bound
        # that says so is the answer (as in test_subspace_cones_in_any_basis), and it must hold
        # every true line (seed 10320, k 5, m 2 gives one on the code before this margin too)
        assert c.dimension >= 1, c.how
        for v in want:
            assert any(np.linalg.norm(v - B @ (B.T @ v)) < 1e-6 for _, B in c.sheets) or \
                min((min(np.linalg.norm(v - l), np.linalg.norm(v + l)) for l in c.lines), default=1) < 1e-6, c.how
        return
    assert c.dimension == 1 and len(c.lines) == m, c.how
    for v in want:
        assert min(min(np.linalg.norm(v - l), np.linalg.norm(v + l)) for l in c.lines) < 1e-6


def _spin_pencil(rng, k, z):
    """(M1, M2, Q): M1 semidefinite with kernel P = span(e_1 … e_z), M2 zero on P but coupling it
    to the rest, and a random orthonormal Q to put them in any basis."""
    M1 = np.diag([0.0] * z + list(rng.uniform(0.5, 2, k - z)))
    C, R = rng.normal(size=(z, k - z)), rng.normal(size=(k - z, k - z))
    M2 = np.block([[np.zeros((z, z)), C], [C.T, R + R.T]])
    return M1, M2, np.linalg.qr(rng.normal(size=(k, k)))[0]


@SET
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(3, 6), data=st.data())
def test_a_semidefinite_stress_and_one_vanishing_on_its_kernel(seed, k, data):
    """Two self-stress forms as a mechanism gives them: M1 semidefinite with kernel P (an idle
    spin's, a coaxial pair's form) and M2 zero on P but coupling P to the rest, in any orthonormal
    basis and scale: every direction of P extends, and nothing else (M1 is definite off P), so the
    cone is P, certified. (Mixed by the SDP, the interior point tilted P by ~1e-6 and M2 read as
    definite on it: a certified {0}, the PR2 arm held at q = 0 called second-order rigid.)"""
    z = data.draw(st.integers(1, k - 1))
    rng = np.random.default_rng(seed)
    M1, M2, Q = _spin_pencil(rng, k, z)
    c = real_cone(_rotate(np.array([M1, M2]), Q) * rng.uniform(0.1, 10, (2, 1, 1)) * 10.0 ** rng.uniform(-6, 6))
    assert c.dimension == z and c.certified, c.how
    P = c.subspace @ c.subspace.T
    assert np.allclose(P, Q.T[:, :z] @ Q.T[:, :z].T, atol=1e-9)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(3, 6), data=st.data())
def test_mixed_stress_forms_never_certify_a_smaller_cone(seed, k, data):
    """The same pencil with its two forms mixed at random (no single one semidefinite: the
    SDP finds the combination, its kernel tilted by the interior point): the cone P is found
    certified, or bounded from above with P inside — never certified smaller. (At the bare
    Davis–Kahan bound 18 of 300 such pencils were certified {0} or a line.)"""
    z = data.draw(st.integers(1, k - 1))
    rng = np.random.default_rng(seed)
    M1, M2, Q = _spin_pencil(rng, k, z)
    c = real_cone(_rotate(np.einsum("ab,bij->aij", rng.normal(size=(2, 2)), np.array([M1, M2])), Q))
    P = Q.T[:, :z]
    if c.certified:
        assert c.dimension == z, c.how
    else:
        assert c.upper and c.dimension >= z, c.how
    B = c.subspace  # from an interior-point kernel: exact only to that point's tilt when uncertified
    assert np.allclose(B @ (B.T @ P), P, atol=1e-6 if c.certified else 1e-3)


@SET
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(2, 5), data=st.data())
def test_subspace_cones_in_any_basis(seed, k, data):
    """The forms x_i x_j with j ≥ d (all i) vanish exactly on span(e_1 … e_d): dimension d, found by
    facial reduction (Σ_{j ≥ d} x_j² is a semidefinite combination): certified, or — when the
    random mixing of the forms is ill-conditioned and the interior-point kernel is inexact — an
    upper bound that says so (never a certified wrong answer)."""
    d = data.draw(st.integers(0, k - 1))
    rng = np.random.default_rng(seed)
    E = np.array([2 * _sym(i, j, k) for j in range(d, k) for i in range(k)])
    Q = np.linalg.qr(rng.normal(size=(k, k)))[0]
    M = np.einsum("ts,sij->tij", rng.normal(size=(len(E), len(E))), _rotate(E, Q))
    c = real_cone(M * 10.0 ** rng.uniform(-6, 6))
    assert c.dimension == d and c.bounds, c.how
    if d and c.certified:
        P = c.subspace @ c.subspace.T
        assert np.allclose(P, Q.T[:, :d] @ Q.T[:, :d].T, atol=1e-6)
