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
from mobility.mechanism.second_order import cone_dimension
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
