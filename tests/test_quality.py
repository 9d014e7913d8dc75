"""Grasp quality: Ferrari–Canny ε (L1, L∞), GWS volume, σ_min, batch scoring.

Independent checks: closed forms derived by hand, the support function of the wrench
set sampled on the sphere, and the LP of frictional form closure.
"""
from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from mobility.errors import InputError
from mobility.grasp.blocks import ContactBlock, blocks_from_models
from mobility.grasp.closure import frictional_form_closure
from mobility.grasp.quality import (
    contact_offsets, default_torque_scale, epsilon, epsilon_batch, grasp_quality, gws_volume,
    primitive_forces, primitive_wrenches, sigma_min, sigma_min_batch,
)


from graspgen import grasp_matrix  # noqa: E402  (independent G, docs/conventions.md)


def disk_antipodal(radius=1.0):
    P = [(-radius, 0.0), (radius, 0.0)]
    return grasp_matrix(P, [(1, 0), (-1, 0)], ["hard_finger"] * 2)


def hf(mu, n, planar=True):
    return blocks_from_models(["hard_finger"] * n, mu, planar=planar)


# --------------------------------------------------------------------------- closed forms

@pytest.mark.parametrize("mu", [0.1, 0.5, 1.0, 2.0])
def test_disk_antipodal_epsilon_field_value(mu):
    # FIELD.md: L1 ε = μ / sqrt(μ² + 2), which holds with torque scale 1 = the disk radius,
    # the default (largest contact distance from the reference point).
    r = epsilon(disk_antipodal(), hf(mu, 2))
    assert r.torque_scale == pytest.approx(1.0)
    assert r.epsilon == pytest.approx(mu / math.sqrt(mu ** 2 + 2), rel=1e-9)
    assert r.origin_inside and not r.degenerate and r.n_wrenches == 4


@pytest.mark.parametrize("rho", [0.5, 2.0, 3.0])
def test_disk_antipodal_epsilon_and_volume_with_torque_scale(rho):
    # primitive wrenches (±1, ±μ, ±μ/ρ) form a tetrahedron; in (x, y/μ, zρ/μ) it is the
    # regular one inscribed in [-1, 1]³ (volume 8/3) with faces ±x ± y' ± z' = 1.
    mu = 0.7
    r = epsilon(disk_antipodal(), hf(mu, 2), torque_scale=rho)
    assert r.torque_scale == rho
    assert r.epsilon == pytest.approx(mu / math.sqrt(mu ** 2 + 1 + rho ** 2), rel=1e-9)
    assert r.volume == pytest.approx(8 / 3 * mu * mu / rho, rel=1e-9)
    assert gws_volume(disk_antipodal(), hf(mu, 2), torque_scale=rho) == pytest.approx(r.volume)


def test_default_torque_scale_makes_epsilon_size_free():
    for R in (0.01, 1.0, 250.0):
        G = disk_antipodal(R)
        assert default_torque_scale(G, hf(0.5, 2)) == pytest.approx(R)
        assert epsilon(G, hf(0.5, 2)).epsilon == pytest.approx(0.5 / math.sqrt(2.25), rel=1e-9)


def test_sigma_min_three_fingers_on_sphere_equator():
    th = np.deg2rad([0, 120, 240])
    P = np.c_[np.cos(th), np.sin(th), np.zeros(3)]
    G = grasp_matrix(P, -P, ["hard_finger"] * 3)
    assert sigma_min(G) == pytest.approx(math.sqrt(1.5), rel=1e-12)
    R = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0.0]])
    G2 = grasp_matrix(P @ R.T, -P @ R.T, ["hard_finger"] * 3)
    assert sigma_min(G2) == pytest.approx(math.sqrt(1.5), rel=1e-12)
    assert sigma_min(G, torque_scale=2.0) < sigma_min(G)
    assert sigma_min(G[:, :5]) == 0.0


def test_contact_offsets_recovered_from_G():
    rng = np.random.default_rng(3)
    P = rng.normal(size=(3, 3))
    N = rng.normal(size=(3, 3))
    G = grasp_matrix(P, N, ["hard_finger", "soft_finger", "frictionless"], ref=[0.1, 0.2, 0.3])
    cs = blocks_from_models(["hard_finger", "soft_finger", "frictionless"], 0.5, 0.1)
    r = contact_offsets(G, cs)
    assert np.allclose(r[:2], P[:2] - [0.1, 0.2, 0.3])
    n = N[2] / np.linalg.norm(N[2])
    true = P[2] - [0.1, 0.2, 0.3]
    assert np.allclose(r[2], true - (true @ n) * n)       # foot of the normal line


# --------------------------------------------------------------------------- brute-force facets

def brute_force_epsilon(X):
    """Min distance from the origin to the facets of conv(X) in 3-D, by trying every triple.

    A triple spans a facet plane iff all points lie on one side; no Qhull involved.
    """
    X = np.unique(np.round(X, 12), axis=0)
    best = math.inf
    for i, j, k in itertools.combinations(range(len(X)), 3):
        nrm = np.cross(X[j] - X[i], X[k] - X[i])
        ln = np.linalg.norm(nrm)
        if ln < 1e-9:
            continue
        nrm /= ln
        off = nrm @ X[i]
        side = X @ nrm - off
        if np.all(side <= 1e-9):        # outward normal nrm: signed distance off
            best = min(best, off)
        elif np.all(side >= -1e-9):     # outward normal -nrm
            best = min(best, -off)
    return best


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_epsilon_equals_brute_force_facets(seed):
    rng = np.random.default_rng(seed)
    ang = np.sort(rng.uniform(0, 2 * np.pi, 3)) + np.array([0, 0.5, 1.0])
    P = np.c_[np.cos(ang), np.sin(ang)]
    N = -P + 0.3 * rng.normal(size=(3, 2))
    G = grasp_matrix(P, N, ["hard_finger"] * 3)
    cs = hf(0.8, 3)
    W = primitive_wrenches(G, cs, torque_scale=1.0)
    _, owner = primitive_forces(cs, 3)
    e1 = epsilon(G, cs, torque_scale=1.0)
    einf = epsilon(G, cs, norm="Linf", torque_scale=1.0)
    # L∞ set by hand: every choice of one point of {0} ∪ W_i per contact, summed
    sets = [np.vstack([np.zeros(3), W[:, owner == i].T]) for i in range(3)]
    sums = np.array([a + b + c for a in sets[0] for b in sets[1] for c in sets[2]])
    b1, binf = brute_force_epsilon(W.T), brute_force_epsilon(sums)
    assert e1.epsilon == pytest.approx(max(0.0, b1), abs=1e-9)
    assert einf.epsilon == pytest.approx(max(0.0, binf), abs=1e-9)


# --------------------------------------------------------------------------- properties

def random_grasp(rng, planar, models=None):
    n = len(models) if models else int(rng.integers(2, 5))
    if planar:
        ang = rng.uniform(0, 2 * np.pi, n)
        P = np.c_[np.cos(ang), np.sin(ang)]
        models = models or [["frictionless", "hard_finger"][i] for i in rng.integers(0, 2, n)]
    else:
        P = rng.normal(size=(n, 3))
        P /= np.linalg.norm(P, axis=1, keepdims=True)
        models = models or [["frictionless", "hard_finger", "soft_finger"][i] for i in rng.integers(0, 3, n)]
    N = -P + 0.5 * rng.normal(size=P.shape)
    cs = blocks_from_models(models, float(rng.uniform(0.05, 1.2)), float(rng.uniform(0.05, 0.5)), planar=planar)
    return grasp_matrix(P, N, models), cs, P, N, models


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_epsilon_positive_iff_linearised_closure(seed, planar):
    rng = np.random.default_rng(seed)
    G, cs, *_ = random_grasp(rng, planar)
    e1 = epsilon(G, cs, edges=6)
    lin = frictional_form_closure(G, cs, method="linear", edges=6)
    if lin.margin > 1e-6 or e1.epsilon > 1e-6:                   # away from the decision boundary
        assert (e1.epsilon > 0) == lin.closed
    if planar:   # (spatial L∞ hulls are costly; see test_linf_spatial)
        einf = epsilon(G, cs, norm="Linf", edges=6)
        assert einf.epsilon >= e1.epsilon - 1e-9                  # W_L1 ⊆ W_L∞
        assert (einf.epsilon > 0) == (e1.epsilon > 0)


def test_linf_spatial_three_fingers():
    th = np.deg2rad([0, 120, 240])
    P = np.c_[np.cos(th), np.sin(th), np.zeros(3)]
    G = grasp_matrix(P, -P, ["hard_finger"] * 3)
    cs = hf(0.5, 3, planar=False)
    e1 = epsilon(G, cs, edges=4)
    einf = epsilon(G, cs, norm="Linf", edges=4)
    assert e1.epsilon > 0 and einf.epsilon >= e1.epsilon and einf.volume > e1.volume
    assert frictional_form_closure(G, cs, method="linear", edges=4).closed
    # L∞ ⊆ n_c · L1 (Σ normal forces ≤ n_c): ε_∞ ≤ 3 ε_1
    assert einf.epsilon <= 3 * e1.epsilon + 1e-9


@settings(max_examples=8, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_epsilon_rigid_motion_and_reordering(seed):
    rng = np.random.default_rng(seed)
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    R = q * np.sign(np.diag(r))
    R = R if np.linalg.det(R) > 0 else -R
    Rb = np.kron(np.eye(2), R)                     # frames carried along: G' = R̄ G
    perm = [2, 0, 1]
    th = np.deg2rad([0, 120, 240]) + 0.2 * rng.normal(size=3)
    P3 = np.c_[np.cos(th), np.sin(th), 0.2 * rng.normal(size=3)]
    near_equator = (grasp_matrix(P3, -P3 + 0.1 * rng.normal(size=(3, 3)), ["hard_finger"] * 3),
                    hf(0.5, 3, planar=False))      # closed: exercises the L∞ hull
    for norm, models, edges in (("L1", ["hard_finger", "soft_finger", "hard_finger"], 8),
                                ("Linf", None, 4)):
        if models:
            G, cs, *_ = random_grasp(rng, planar=False, models=models)
        else:
            G, cs = near_equator
        sizes = [c.size(6) for c in cs]
        cols = np.split(np.arange(G.shape[1]), np.cumsum(sizes)[:-1])
        Gp = G[:, np.concatenate([cols[i] for i in perm])]
        csp = tuple(cs[i] for i in perm)
        a = epsilon(G, cs, norm=norm, edges=edges)
        b = epsilon(Rb @ G, cs, norm=norm, edges=edges)
        c = epsilon(Gp, csp, norm=norm, edges=edges)
        # Qhull's facet offsets carry ~1e-8 relative round-off on hulls of many
        # points (the L∞ Minkowski sum), so compare at 1e-6 relative.
        assert b.epsilon == pytest.approx(a.epsilon, rel=1e-6, abs=1e-9)
        assert c.epsilon == pytest.approx(a.epsilon, rel=1e-6, abs=1e-9)
        assert b.torque_scale == pytest.approx(a.torque_scale)
        assert sigma_min(Rb @ G) == pytest.approx(sigma_min(G))


def test_degenerate_sets_give_zero():
    # two frictionless contacts (planar): 2 wrenches in 3-D, no hull
    G = grasp_matrix([(-1, 0), (1, 0)], [(1, 0), (-1, 0)], ["frictionless"] * 2)
    r = epsilon(G, [ContactBlock("frictionless")] * 2)
    assert r.epsilon == 0.0 and r.degenerate and r.volume == 0.0 and not r.origin_inside
    # antipodal hard fingers on a sphere: the wrenches lie in a 5-D subspace
    G = grasp_matrix([(0, 0, 1), (0, 0, -1)], [(0, 0, -1), (0, 0, 1)], ["hard_finger"] * 2)
    for norm in ("L1", "Linf"):
        r = epsilon(G, hf(0.5, 2, planar=False), norm=norm)
        assert r.epsilon == 0.0 and r.degenerate
    # full-dimensional but the origin outside: ε = 0, not degenerate
    G = grasp_matrix([(-1, 0), (1, 0.0), (0, -1)], [(1, 0.2), (-1, 0.2), (0.1, 1)], ["hard_finger"] * 3)
    r = epsilon(G, hf(0.05, 3))
    assert r.epsilon == 0.0 and not r.degenerate and not r.origin_inside


def test_grasp_quality_bundle():
    q = grasp_quality(disk_antipodal(), hf(1.0, 2))
    assert q.epsilon_l1 == pytest.approx(1 / math.sqrt(3))
    assert q.volume_l1 == pytest.approx(8 / 3)
    assert q.sigma_min == pytest.approx(math.sqrt(2)) and q.torque_scale == pytest.approx(1.0)
    assert q.epsilon_linf >= q.epsilon_l1


# --------------------------------------------------------------------------- batch

def test_batch_matches_single():
    rng = np.random.default_rng(7)
    models = ["hard_finger", "soft_finger", "frictionless", "hard_finger"]
    cs = blocks_from_models(models, 0.6, 0.2)
    models_inf = ["hard_finger", "frictionless", "hard_finger", "frictionless"]
    cs_inf = blocks_from_models(models_inf, 0.6)
    stack = []
    for _ in range(8):
        P = rng.normal(size=(4, 3))
        P /= np.linalg.norm(P, axis=1, keepdims=True)
        stack.append(grasp_matrix(P, -P + 0.4 * rng.normal(size=(4, 3)), models))
    stack = np.array(stack)
    stack_inf = np.array([grasp_matrix(P, -P + 0.2 * rng.normal(size=(4, 3)), models_inf)
                          for P in rng.normal(size=(8, 4, 3))])
    for norm, st_, c_ in (("L1", stack, cs), ("Linf", stack_inf, cs_inf)):
        b = epsilon_batch(st_, c_, norm=norm, edges=4)
        rho = max(default_torque_scale(g, c_) for g in st_)
        assert np.allclose(b.torque_scale, rho)
        single = [epsilon(g, c_, norm=norm, torque_scale=rho, edges=4) for g in st_]
        assert np.allclose(b.epsilon, [s.epsilon for s in single])
        assert np.allclose(b.volume, [s.volume for s in single], equal_nan=True)
    b = epsilon_batch(stack, cs, torque_scale=np.linspace(0.5, 2, 8))
    assert b.epsilon[3] == pytest.approx(epsilon(stack[3], cs, torque_scale=np.linspace(0.5, 2, 8)[3]).epsilon)
    assert np.allclose(sigma_min_batch(stack), [sigma_min(g) for g in stack])
    assert np.allclose(sigma_min_batch(stack, torque_scale=2.0), [sigma_min(g, torque_scale=2.0) for g in stack])
    assert json.loads(json.dumps(b.to_dict())) == b.to_dict()


def test_results_json_ready():
    for r in (epsilon(disk_antipodal(), hf(0.5, 2)), grasp_quality(disk_antipodal(), hf(0.5, 2))):
        d = r.to_dict()
        assert json.loads(json.dumps(d)) == d


@pytest.mark.parametrize("call, place", [
    (lambda: epsilon(disk_antipodal(), hf(0.5, 2), norm="L2"), "norm"),
    (lambda: epsilon(disk_antipodal(), hf(0.5, 2), torque_scale=0.0), "torque_scale"),
    (lambda: epsilon(disk_antipodal(), hf(0.5, 2), torque_scale=-1.0), "torque_scale"),
    (lambda: epsilon(disk_antipodal()[:, :3], hf(0.5, 2)), "G"),
    (lambda: sigma_min(np.zeros((4, 4))), "G"),
    (lambda: epsilon_batch(disk_antipodal(), hf(0.5, 2)), "G"),
    (lambda: epsilon_batch(np.stack([disk_antipodal()] * 2), hf(0.5, 2), torque_scale=[1.0]), "torque_scale"),
    (lambda: sigma_min_batch(np.zeros((2, 3, 4)), torque_scale=[1.0, -1.0]), "torque_scale"),
])
def test_input_errors(call, place):
    with pytest.raises(InputError) as e:
        call()
    assert e.value.place == place
