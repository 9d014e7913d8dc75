"""Form closure, frictional form closure and force closure on arrays.

Independent checks only: closed forms derived by hand (certificates λ > 0 with
G_n λ = 0 and exact ranks), literature examples, and properties.
"""
from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pytest
import sympy
from hypothesis import given, settings, strategies as st

from mobility.errors import InputError
from mobility.grasp.blocks import ContactBlock, blocks_from_models, normal_columns
from mobility.grasp.closure import (
    force_closure, form_closure, form_closure_batch, frictional_form_closure,
    twist_words_and_screw as describe_twist,
)


from graspgen import grasp_matrix  # noqa: E402  (independent G, docs/conventions.md)


def exact_rank(M):
    return sympy.Matrix([[sympy.Rational(Fraction(x).limit_denominator(10**6)) for x in row]
                         for row in np.asarray(M)]).rank()


# --------------------------------------------------------------------------- literature and closed forms

def lynch_park_12_7():
    """Rectangle [0, 2] x [0, 1]; Modern Robotics Ex. 12.7's wrenches, rows reordered to [fx, fy, mz]."""
    P = [(2, 0), (0, 1), (0, 1), (2, 0)]
    N = [(-1, 0), (0, -1), (1, 0), (0, 1)]
    return grasp_matrix(P, N, ["frictionless"] * 4)


def test_lynch_park_example_12_7():
    Gn = lynch_park_12_7()
    # the book's F = [[0, 0, -1, 2], [-1, 0, 1, 0], [0, -1, 0, 1]] in the order [m; fx; fy]
    F = np.array([[0, 0, -1, 2], [-1, 0, 1, 0], [0, -1, 0, 1]])
    assert np.allclose(Gn, F[[1, 2, 0]])
    # by hand: the null space is spanned by (2, 1, 2, 1)
    assert sympy.Matrix(F).nullspace()[0].T.tolist() == [[2, 1, 2, 1]]
    r = form_closure(Gn)
    assert r.closed and r.rank == 3 and r.failing is None and r.escape_twist is None
    lam = np.array(r.equilibrium)
    assert np.allclose(lam / lam[1], [2, 1, 2, 1])
    # λ ∝ (2, 1, 2, 1) with 1ᵀλ = 4 gives d* = min λ = 4/6 · 1
    assert r.margin == pytest.approx(2 / 3, abs=1e-9)
    assert r.closed_dim == 3 and r.free_dim == 0


def test_square_face_midpoints_rotation_escapes():
    P = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    N = [(-1, 0), (0, -1), (1, 0), (0, 1)]
    r = form_closure(grasp_matrix(P, N, ["frictionless"] * 4))
    assert not r.closed and r.rank == 2 and r.free_dim == 1
    assert r.margin == pytest.approx(1.0)          # λ = 1 balances: the LP alone would pass it
    assert r.escape_kind == "free" and r.escape_breaks == ()
    assert np.allclose(r.escape_twist, [0, 0, 1])
    assert r.escape_screw["kind"] == "rotation" and np.allclose(r.escape_screw["point"], [0, 0])
    assert "rank(G_n) = 2 < 3" in r.failing


def test_square_pinwheel_and_crossed_couples():
    N = [(-1, 0), (0, -1), (1, 0), (0, 1)]
    # C4-symmetric pinwheel: every normal line passes the centre on the same side, so every
    # contact moment is +1/2; force balance forces λ1 = λ3, λ2 = λ4, then Σ λ m > 0: no
    # equilibrium, and the counter-clockwise rotation about the centre opens all four contacts.
    pin = grasp_matrix([(1, .5), (-.5, 1), (-1, -.5), (.5, -1)], N, ["frictionless"] * 4)
    assert np.allclose(pin[2], 0.5)
    r = form_closure(pin)
    assert not r.closed and r.rank == 3 and r.margin == 0.0 and r.closed_dim == 0
    assert r.escape_kind == "breaking" and r.escape_breaks == (0, 1, 2, 3)
    assert np.allclose(r.escape_twist, [0, 0, 1], atol=1e-7)
    assert np.all(pin.T @ np.array(r.escape_twist) >= -1e-12)
    # crossed couples: the x-pair makes a +1 couple, the y-pair a -1 couple; λ = 1 is a
    # strictly positive certificate and rank 3, so closed with d* = 1 (d ≤ 1ᵀλ/n_c = 1).
    crossed = grasp_matrix([(1, .5), (.5, 1), (-1, -.5), (-.5, -1)], N, ["frictionless"] * 4)
    assert np.allclose(crossed @ np.ones(4), 0) and exact_rank(crossed) == 3
    r = form_closure(crossed)
    assert r.closed and r.margin == pytest.approx(1.0)


def test_three_concurrent_normals_rank_fails():
    q = np.array([0.3, -0.2])
    ang = np.deg2rad([90, 210, 330])
    dirs = np.c_[np.cos(ang), np.sin(ang)]
    P = q - 2 * dirs                      # on the lines through q
    r = form_closure(grasp_matrix(P, dirs, ["frictionless"] * 3))
    assert r.margin == pytest.approx(1.0)  # Σ n_i = 0 and Σ q × n_i = 0: λ = 1
    assert r.rank == 2 and not r.closed
    assert r.escape_screw["kind"] == "rotation" and np.allclose(r.escape_screw["point"], q)


CUBE_P = [(-1, .5, .5), (1, -.5, -.5), (.5, -1, .5), (-.5, 1, -.5), (.5, .5, -1), (-.5, 0, 1), (-.5, .5, -1)]
CUBE_N = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1), (0, 0, 1)]


def test_cube_seven_contacts_closed():
    Gn = grasp_matrix(CUBE_P, CUBE_N, ["frictionless"] * 7)
    lam = np.array([1, 1, 1, 1, 1, 2, 1.0])   # designed by hand: forces and moments balance
    assert np.allclose(Gn @ lam, 0) and exact_rank(Gn) == 6
    r = form_closure(Gn)
    assert r.closed and r.rank == 6
    # N(G_n) is one-dimensional, so λ* ∝ lam with 1ᵀλ* = 7: d* = 7/8
    assert r.margin == pytest.approx(7 / 8, abs=1e-9)


def test_cube_six_contacts_never():
    Gn = grasp_matrix(CUBE_P[:6], CUBE_N[:6], ["frictionless"] * 6)
    assert exact_rank(Gn) == 6            # full rank, so G_n λ = 0 forces λ = 0
    r = form_closure(Gn)
    assert not r.closed and r.rank == 6 and r.margin == 0.0
    assert "at least 7 contacts" in r.failing
    assert r.escape_kind == "breaking" and np.all(Gn.T @ np.array(r.escape_twist) >= -1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_too_few_contacts_never_close(seed, planar):
    rng = np.random.default_rng(seed)
    d = 3 if planar else 6
    n = int(rng.integers(1, d + 1))
    Gn = rng.normal(size=(d, n))
    r = form_closure(Gn)
    assert not r.closed
    assert r.rank < d or r.margin == 0.0
    assert r.escape_twist is not None and np.all(Gn.T @ np.array(r.escape_twist) >= -1e-7)


def cylinder_seven():
    lat = np.deg2rad([0, 120, 240])
    P = [(.5, 0, 1), (-.5, 0, 1), (0, .5, -1), (0, -.5, -1)] + [(math.cos(a), math.sin(a), 0) for a in lat]
    N = [(0, 0, -1), (0, 0, -1), (0, 0, 1), (0, 0, 1)] + [(-math.cos(a), -math.sin(a), 0) for a in lat]
    return grasp_matrix(P, N, ["frictionless"] * 7)


def test_cylinder_seven_contacts_closed_in_five():
    Gn = cylinder_seven()
    assert np.allclose(Gn @ np.ones(7), 0) and exact_rank(Gn) == 5
    r = form_closure(Gn)
    assert not r.closed and r.rank == 5 and r.closed_dim == 5 and r.free_dim == 1
    assert r.margin == pytest.approx(1.0)
    assert r.escape_kind == "free"
    sc = r.escape_screw
    assert sc["kind"] == "rotation" and np.allclose(sc["point"], 0) and np.allclose(sc["direction"], [0, 0, 1])


def test_closed_dim_counts_held_directions():
    # one contact: a half-space of twists, nothing is held both ways
    assert form_closure(np.array([[1.0], [0], [0]])).closed_dim == 0
    # two opposed collinear contacts on a planar body: the translation along x is held
    r = form_closure(grasp_matrix([(-1, 0), (1, 0)], [(1, 0), (-1, 0)], ["frictionless"] * 2))
    assert r.closed_dim == 1 and r.free_dim == 2
    # plus a third contact pushing up: held x only; y up escapes by breaking it
    r = form_closure(grasp_matrix([(-1, 0), (1, 0), (0, -1)], [(1, 0), (-1, 0), (0, 1)], ["frictionless"] * 3))
    assert r.closed_dim == 1 and r.margin == 0.0


def test_sphere_antipodal_hard_fingers_spin_free():
    P, N = [(0, 0, 1), (0, 0, -1)], [(0, 0, -1), (0, 0, 1)]
    G = grasp_matrix(P, N, ["hard_finger"] * 2)
    for method in ("exact", "linear"):
        r = frictional_form_closure(G, blocks_from_models(["hard_finger"] * 2, 0.5), method=method)
        assert not r.closed and r.rank == 5
        assert r.margin == pytest.approx(1.0, abs=1e-6)   # the squeeze is inside the cones
        assert r.free_description == "rotation about the axis through (0, 0, 0) along z"
        assert "rank(G) = 5 < 6" in r.failing


@pytest.mark.parametrize("method", ["exact", "linear"])
def test_sphere_antipodal_soft_fingers(method):
    P, N = [(0, 0, 1), (0, 0, -1)], [(0, 0, -1), (0, 0, 1)]
    G = grasp_matrix(P, N, ["soft_finger"] * 2)
    r = frictional_form_closure(G, blocks_from_models(["soft_finger"] * 2, 0.5, 0.1), method=method)
    assert r.closed and r.rank == 6 and r.margin == pytest.approx(1.0, abs=1e-6)
    r0 = frictional_form_closure(G, blocks_from_models(["soft_finger"] * 2, 0.5, 0.0), method=method)
    assert not r0.closed and r0.rank == 5


def two_on_disk(phi, model="hard_finger"):
    """p1 = (-cos φ, sin φ), p2 = (cos φ, sin φ) on the unit disk: the segment makes φ with both normals."""
    P = [(-math.cos(phi), math.sin(phi)), (math.cos(phi), math.sin(phi))]
    return grasp_matrix(P, [(-x, -y) for x, y in P], [model] * 2)


@pytest.mark.parametrize("method", ["exact", "linear"])
def test_disk_antipodal_flips_at_zero_friction(method):
    G = two_on_disk(0.0)
    assert not frictional_form_closure(G, blocks_from_models(["hard_finger"] * 2, 0.0, planar=True),
                                       method=method).closed
    r = frictional_form_closure(G, blocks_from_models(["hard_finger"] * 2, 1e-3, planar=True), method=method)
    assert r.closed and r.margin == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("phi", [0.1, 0.4, 0.8, 1.2])
@pytest.mark.parametrize("method", ["exact", "linear"])
def test_disk_nguyen_mu_greater_than_tan_phi(phi, method):
    G = two_on_disk(phi)
    mu0 = math.tan(phi)
    for mu, expect in ((mu0 * 1.01, True), (mu0 * 0.99, False), (mu0 * 3, True)):
        r = frictional_form_closure(G, blocks_from_models(["hard_finger"] * 2, mu, planar=True), method=method)
        assert r.closed is expect
        # the internal force along the segment has λn = 1, |λt| = tan φ: margin 1 − tan φ / μ
        assert r.margin == pytest.approx(max(0.0, 1 - mu0 / mu), abs=1e-6)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.02, 1.45), st.floats(0.02, 3.0))
def test_nguyen_property(phi, mu):
    if abs(mu - math.tan(phi)) < 1e-3 * max(1.0, mu):
        return
    G = two_on_disk(phi)
    r = frictional_form_closure(G, blocks_from_models(["hard_finger"] * 2, mu, planar=True))
    assert r.closed is (mu > math.tan(phi))


def test_frictionless_margin_equals_form_closure_margin():
    Gn = lynch_park_12_7()
    r = frictional_form_closure(Gn, [ContactBlock("frictionless")] * 4)
    assert r.closed and r.margin == pytest.approx(form_closure(Gn).margin, abs=1e-6)


# --------------------------------------------------------------------------- force closure

def test_force_closure_parallel_jaw():
    G = two_on_disk(0.0)
    cs = blocks_from_models(["hard_finger"] * 2, 0.5, planar=True)
    # one prismatic joint closing both jaws: contact velocities +x and -x, i.e. +n at both
    squeeze = np.array([[1.0], [0.0], [1.0], [0.0]])
    r = force_closure(G, squeeze, cs)
    assert r.closed and r.internal_dim == 1 and r.uncontrollable_dim == 0
    # a joint translating both jaws the same way cannot load the squeeze
    shift = np.array([[1.0], [0.0], [-1.0], [0.0]])
    r = force_closure(G, shift, cs)
    assert not r.closed and r.frictional.closed and r.uncontrollable_dim == 1
    assert np.allclose(np.abs(r.uncontrollable_forces[0]), np.array([1, 0, 1, 0]) / math.sqrt(2))
    assert "N(G) ∩ N(Jᵀ)" in r.failing


def test_force_closure_reports_ffc_failure():
    G = two_on_disk(0.8)
    r = force_closure(G, np.eye(4), blocks_from_models(["hard_finger"] * 2, 0.1, planar=True))
    assert not r.closed and not r.frictional.closed and r.uncontrollable_dim == 0
    assert "not frictionally form-closed" in r.failing


# --------------------------------------------------------------------------- properties

def random_spatial(rng, n, models):
    P = rng.normal(size=(n, 3))
    P /= np.linalg.norm(P, axis=1, keepdims=True)
    N = -P + 0.4 * rng.normal(size=(n, 3))
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    return P, N


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_linear_inscribed_sandwich(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 5))
    P, N = random_spatial(rng, n, None)
    mu = float(rng.uniform(0.1, 1.2))
    edges = int(rng.choice([4, 6, 8]))
    G = grasp_matrix(P, N, ["hard_finger"] * n)
    ex = frictional_form_closure(G, blocks_from_models(["hard_finger"] * n, mu))
    lin = frictional_form_closure(G, blocks_from_models(["hard_finger"] * n, mu), method="linear", edges=edges)
    inner = frictional_form_closure(G, blocks_from_models(["hard_finger"] * n, mu * math.cos(math.pi / edges)))
    assert inner.margin <= lin.margin + 1e-6 and lin.margin <= ex.margin + 1e-6
    assert not lin.closed or ex.closed          # never more optimistic
    assert not inner.closed or lin.closed       # agree away from the boundary


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_soft_linear_never_more_optimistic(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 4))
    P, N = random_spatial(rng, n, None)
    cs = blocks_from_models(["soft_finger"] * n, float(rng.uniform(0.1, 1.0)), float(rng.uniform(0.02, 0.5)))
    G = grasp_matrix(P, N, ["soft_finger"] * n)
    ex = frictional_form_closure(G, cs)
    lin = frictional_form_closure(G, cs, method="linear")
    assert lin.margin <= ex.margin + 1e-6 and (not lin.closed or ex.closed)


MODEL_MIX = ["frictionless", "hard_finger", "soft_finger"]


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_rigid_motion_and_reordering_invariance(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 8))
    models = [MODEL_MIX[i] for i in rng.integers(0, 3, size=n)]
    P, N = random_spatial(rng, n, models)
    cs = blocks_from_models(models, float(rng.uniform(0.1, 1.0)), 0.2)
    ref = rng.normal(size=3) * 0.3
    G = grasp_matrix(P, N, models, ref=ref)
    R, p = random_rotation(rng), rng.normal(size=3)
    G2 = grasp_matrix(P @ R.T + p, N @ R.T, models, ref=R @ ref + p)     # frames re-completed
    perm = rng.permutation(n)
    G3 = grasp_matrix(P[perm], N[perm], [models[i] for i in perm], ref=ref)
    cs3 = tuple(cs[i] for i in perm)
    a, b, c = (frictional_form_closure(g, k) for g, k in ((G, cs), (G2, cs), (G3, cs3)))
    assert a.closed == b.closed == c.closed and a.rank == b.rank == c.rank
    assert b.margin == pytest.approx(a.margin, abs=1e-6) and c.margin == pytest.approx(a.margin, abs=1e-6)
    # the linearised cones are anisotropic: carry the frames along (G' = R̄ G)
    Rb = np.kron(np.eye(2), R)
    la = frictional_form_closure(G, cs, method="linear")
    lb = frictional_form_closure(Rb @ G, cs, method="linear")
    assert la.closed == lb.closed and lb.margin == pytest.approx(la.margin, abs=1e-7)
    # form closure: rigid motion, reordering and the choice of reference point
    fa = form_closure(normal_columns(G, cs))
    for g, k in ((G2, cs), (G3, cs3), (grasp_matrix(P, N, models), cs)):
        f = form_closure(normal_columns(g, k))
        assert f.closed == fa.closed and f.rank == fa.rank and f.closed_dim == fa.closed_dim
        assert f.margin == pytest.approx(fa.margin, abs=1e-7)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.0, 2.0), st.booleans())
def test_form_closure_implies_frictional(seed, mu, soft):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(7, 11))
    P, N = random_spatial(rng, n, None)
    model = "soft_finger" if soft else "hard_finger"
    G = grasp_matrix(P, N, [model] * n)
    cs = blocks_from_models([model] * n, mu, 0.1)
    fc = form_closure(normal_columns(G, cs))
    if fc.closed:
        for method in ("exact", "linear"):
            r = frictional_form_closure(G, cs, method=method)
            assert r.closed and r.margin >= fc.margin - 1e-6


def test_form_closure_property_found_closed_examples():
    # the property above must not be vacuous: the generator produces closed grasps
    closed = 0
    for seed in range(40):
        rng = np.random.default_rng(seed)
        n = int(rng.integers(7, 11))
        P, N = random_spatial(rng, n, None)
        closed += form_closure(grasp_matrix(P, N, ["frictionless"] * n)).closed
    assert closed >= 3


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_batch_matches_single(seed, planar):
    rng = np.random.default_rng(seed)
    d = 3 if planar else 6
    n = int(rng.integers(d + 1, d + 4))
    k = 6
    stack = rng.normal(size=(k, d, n))
    stack[0, :, -1] = -stack[0, :, :-1].sum(axis=1)          # a closed-ish one
    stack[1, -1, :] = 0.0                                      # a rank-deficient one
    b = form_closure_batch(stack, chunk=4)
    for i in range(k):
        r = form_closure(stack[i])
        assert b.closed[i] == r.closed and b.rank[i] == r.rank
        assert b.margin[i] == pytest.approx(r.margin, abs=1e-8)


# --------------------------------------------------------------------------- results, screws, errors

def test_results_are_json_ready():
    r1 = form_closure(cylinder_seven())
    G = two_on_disk(0.3)
    cs = blocks_from_models(["hard_finger"] * 2, 0.5, planar=True)
    r2 = frictional_form_closure(G, cs)
    r3 = force_closure(G, np.eye(4), cs)
    r4 = form_closure_batch(np.stack([lynch_park_12_7()] * 2))
    for r in (r1, r2, r3, r4):
        d = r.to_dict()
        assert json.loads(json.dumps(d)) == d
    assert r3.to_dict()["frictional"]["closed"] is True


def test_describe_twist_screws():
    assert describe_twist([1, 0, 0, 0, 0, 0])[1]["kind"] == "translation"
    text, sc = describe_twist([0, 0, 0.5, 0, 0, 1])        # ω = z, v = 0.5 z: pitch 0.5 about z
    assert sc["kind"] == "screw" and sc["pitch"] == pytest.approx(0.5) and "pitch 0.5" in text
    # rotation about the line through (1, 0, 0) along z: v = ω × (p − q) at p = 0 is (0, -1, 0)
    _, sc = describe_twist([0, -1, 0, 0, 0, 1])
    assert np.allclose(sc["point"], [1, 0, 0]) and sc["pitch"] == 0.0
    text, sc = describe_twist([0, 0, -2])                   # planar: clockwise about the origin
    assert text == "rotation about the axis through (0, 0, 0) along -z"
    assert np.allclose(sc["point"], [0, 0]) and np.allclose(sc["direction"], [0, 0, -1])


def test_blocks_from_models_and_normals():
    cs = blocks_from_models(["frictionless", "hard_finger", "soft_finger"], [None, 0.5, 0.4], 0.1)
    assert cs[0] == ContactBlock("frictionless") and cs[1].mu == 0.5 and cs[2].torsion == 0.1
    G = np.arange(48.0).reshape(6, 8)
    assert np.array_equal(normal_columns(G, cs), G[:, [0, 1, 4]])


@pytest.mark.parametrize("call, place", [
    (lambda: ContactBlock("hard_finger", -0.1), "contacts.mu"),
    (lambda: ContactBlock("hard_finger"), "contacts.mu"),
    (lambda: ContactBlock("soft_finger", 0.5), "contacts.torsion"),
    (lambda: ContactBlock("sticky", 0.5), "contacts.model"),
    (lambda: blocks_from_models(["soft_finger"], 0.5, 0.1, planar=True), "models[0]"),
    (lambda: blocks_from_models(["hard_finger"] * 2, [0.5]), "mus"),
    (lambda: form_closure(np.zeros((4, 5))), "G_n"),
    (lambda: form_closure(np.zeros(6)), "G_n"),
    (lambda: form_closure(np.full((3, 4), np.nan)), "G_n"),
    (lambda: frictional_form_closure(np.zeros((3, 3)), [ContactBlock("hard_finger", 0.5)]), "G"),
    (lambda: frictional_form_closure(np.zeros((3, 2)), [ContactBlock("hard_finger", 0.5)], method="x"),
     "method"),
    (lambda: frictional_form_closure(np.zeros((6, 3)), [ContactBlock("hard_finger", 0.5)], edges=2), "edges"),
    (lambda: force_closure(np.zeros((3, 2)), np.zeros((3, 1)), [ContactBlock("hard_finger", 0.5)]), "J"),
    (lambda: normal_columns(np.zeros((3, 4)), [ContactBlock("soft_finger", 0.5, 0.1)]), "contacts.model"),
])
def test_input_errors(call, place):
    with pytest.raises(InputError) as e:
        call()
    assert e.value.place == place
