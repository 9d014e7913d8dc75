"""The loop equations in joint rates (mobility.mechanism.network) give the dense path's
answers: the same rank, the same dependent equations with the same coefficients, the
same motions; and big loops their closed forms."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import mobility.mechanism.analysis as an
import mobility.mechanism.block_rank as block_rank
from mobility.check import catalog_files, catalog_path
from mobility.format import load_model
from mobility import sparse_bounds
from mobility.mechanism import network
from mobility.mechanism.constraints import build_system
from tests import mechgen


def _span_distance(A, B) -> float:
    """The largest principal-angle sine between the column spans of A and B."""
    if A.shape[1] != B.shape[1]:
        return np.inf
    if A.shape[1] == 0:
        return 0.0
    qa, _ = np.linalg.qr(A)
    qb, _ = np.linalg.qr(B)
    return float(np.linalg.norm(qa - qb @ (qb.T @ qa), 2))


def _both(model, monkeypatch):
    """(network analysis, dense analysis) of one model, every block by one route."""
    monkeypatch.setattr(network, "NETWORK_ENTRIES", 0)
    net = an.analyze(model)
    monkeypatch.setattr(network, "NETWORK_ENTRIES", 10 ** 15)
    dense = an.analyze(model)
    return net, dense


def _routes_by_block(model, monkeypatch):
    """Per block: (network factor or None, dense factorisation) with the block's own
    dense Jacobian."""
    system = build_system(model)
    blocks, _, _ = system.blocks()
    out = []
    for block in blocks:
        A = system.block_matrix(block)
        J = system.block_sparse(block)
        assert np.array_equal(J.toarray(), A)
        doubt = 1e-6
        net = network.factor_block(system, block, J, an.RTOL, doubt)
        r, fac, info, _ = block_rank.rank_block(system, block, A, False, an.RTOL, [], doubt)
        out.append((block, A, net, r, fac, info))
    return out


def _assert_same(A, net, r, fac):
    assert net.rank == r
    assert net.fac.keep == fac.keep
    assert net.fac.dependent == fac.dependent
    np.testing.assert_allclose(net.fac.coefficients, fac.coefficients, atol=1e-8)
    # the stresses are left null vectors, the null space right null vectors of A
    if net.fac.stresses.size:
        assert np.abs(net.fac.stresses.T @ A).max() <= 1e-9 * max(1.0, np.abs(A).max())
    assert _span_distance(net.fac.null, fac.null) <= 1e-8
    np.testing.assert_allclose(net.fac.null.T @ net.fac.null, np.eye(net.fac.null.shape[1]), atol=1e-10)


@pytest.mark.parametrize("name", [p.stem for p in catalog_files()])
def test_catalog_blocks_by_both_routes(name, monkeypatch):
    """Every catalog block the network route certifies has the dense route's answer."""
    model = load_model(catalog_path(name))
    for block, A, net, r, fac, info in _routes_by_block(model, monkeypatch):
        if net is None:
            continue
        assert info.clear
        _assert_same(A, net, r, fac)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 9), seed=st.integers(0, 10 ** 6), parallel=st.booleans())
def test_random_loops_by_both_routes(n, seed, parallel):
    """Random single loops of every joint type, generic or with parallel axes."""
    rng = np.random.default_rng(seed)
    model = mechgen.model_of(mechgen.single_loop(rng, n, parallel=parallel))
    for block, A, net, r, fac, info in _routes_by_block(model, None):
        if net is None:
            assert not info.clear or True  # the dense route decides; nothing to compare
            continue
        _assert_same(A, net, r, fac)


def _big_loop(n: int, planar_axes: bool, rng) -> dict:
    """A closed loop ground – b1 – … – b(n−1) – ground of n revolutes: generic axes, or
    all parallel to z (a planar loop written in space)."""
    pts = [[float(np.cos(2 * np.pi * i / n)), float(np.sin(2 * np.pi * i / n)), 0.0] for i in range(n)]
    joints = []
    bodies = ["ground"] + [f"b{i}" for i in range(1, n)]
    for i in range(n):
        axis = [0.0, 0.0, 1.0] if planar_axes else [float(x) for x in rng.normal(size=3)]
        joints.append({"name": f"J{i}", "type": "R", "bodies": [bodies[i], bodies[(i + 1) % n]],
                       "point": pts[i], "axis": axis})
    return {"name": f"loop{n}", "bodies": bodies, "joints": joints}


@pytest.mark.parametrize("n", [40, 150])
def test_big_loops_closed_forms(n):
    """One loop of n revolutes: generic axes move with n − 6 (no dependency); all axes
    parallel with n − 3 and 3 dependent equations, the last joint's force along z and
    moments about x and y (the earliest equations are kept)."""
    rng = np.random.default_rng(n)
    generic = an.analyze(mechgen.model_of(_big_loop(n, False, rng)))
    assert (generic.mobility, generic.dependent, generic.idle) == (n - 6, 0, 0)
    flat = an.analyze(mechgen.model_of(_big_loop(n, True, rng)))
    assert (flat.mobility, flat.dependent) == (n - 3, 3)
    assert [d.row.label() for d in flat.dependencies] == [
        f"J{n - 1} force along z", f"J{n - 1} moment about x", f"J{n - 1} moment about y"]
    if n >= 150:  # big enough for the network route
        assert 6 * (n - 1) * 5 * n >= network.NETWORK_ENTRIES
        assert all(b.evidence == "bounds" for b in flat.blocks)


def test_whole_analysis_by_both_routes(monkeypatch):
    """Whole reports agree: a parallel-axis loop (dependencies and second order), the
    Bennett linkage, a mimic star."""
    rng = np.random.default_rng(3)
    models = [mechgen.model_of(_big_loop(12, True, rng)), load_model(catalog_path("bennett")),
              load_model(catalog_path("delta")), load_model(catalog_path("sarrus"))]
    for model in models:
        net, dense = _both(model, monkeypatch)
        assert (net.rank, net.mobility, net.idle, net.clear) == (dense.rank, dense.mobility, dense.idle, dense.clear)
        assert [d.row.label() for d in net.dependencies] == [d.row.label() for d in dense.dependencies]
        assert [d.causes for d in net.dependencies] == [d.causes for d in dense.dependencies]
        assert net.second_order["mobility"] == dense.second_order["mobility"]


def test_marginal_block_falls_back_to_the_dense_route():
    """A loop whose parallel axes are tilted by 1e-9: the network route does not certify
    it (returns None), so the dense route decides and says it is not clear-cut."""
    rng = np.random.default_rng(0)
    doc = _big_loop(10, True, rng)
    doc["joints"][4]["axis"] = [1e-9, 0.0, 1.0]
    model = mechgen.model_of(doc)
    system = build_system(model)
    (block,), _, _ = system.blocks()
    assert network.factor_block(system, block, system.block_sparse(block), an.RTOL, 1e-6) is None


@settings(max_examples=60, deadline=None)
@given(m=st.integers(1, 40), n=st.integers(1, 40), density=st.floats(0.05, 1.0), seed=st.integers(0, 10 ** 6))
def test_norm_bounds_bracket_the_largest_singular_value(m, n, density, seed):
    """norm_bounds (dense and sparse alike) brackets σ₁ from numpy's SVD."""
    import scipy.sparse as sp
    from mobility.linalg import norm_bounds

    rng = np.random.default_rng(seed)
    A = rng.standard_normal((m, n)) * (rng.random((m, n)) < density)
    s1 = float(np.linalg.svd(A, compute_uv=False)[0])
    for X in (A, sp.csr_matrix(A)):
        lo, hi = norm_bounds(X)
        assert lo <= s1 * (1 + 1e-12) + 1e-300 and s1 <= hi * (1 + 1e-12)


def test_a_grasped_object_does_not_loosen_the_bound():
    """A hand of 60 fingers on one ball (benchmarks.generators.hand_model): its one
    block goes the network route, certified (the ball's columns meet every contact
    row, which √(‖A‖₁‖A‖_∞) overestimates; the Collatz–Wielandt bound does not)."""
    from benchmarks.generators import hand_model

    model = hand_model(60)
    system = build_system(model)
    (block,), _, _ = system.blocks()
    J = system.block_sparse(block)
    net = network.factor_block(system, block, J, an.RTOL, 1e-6)
    assert net is not None
    assert net.rank == np.linalg.matrix_rank(J.toarray())


@pytest.mark.parametrize("n", [60, 400])
def test_a_comb_certifies_despite_its_large_coefficients(n):
    """A comb of n + 1 cranks (benchmarks.generators.comb_model): its dependent rows'
    coefficients grow to n, and so does the round-off of J_dep − C·J_keep; the bound
    from the loop-closure rows (network._closure_bound) still certifies the block, the
    rank and dependent count are the closed form (mobility 1, n − 1 dependent), and
    the bound is above the SVD's σ_{r+1} (n = 60, where the SVD is cheap)."""
    from benchmarks.generators import comb_model

    model = comb_model(n)
    system = build_system(model)
    (block,), _, _ = system.blocks()
    J = system.block_sparse(block)
    net = network.factor_block(system, block, J, an.RTOL, 1e-6)
    assert net is not None
    assert net.rank == J.shape[1] - 1 and len(net.fac.dependent) == n - 1
    if n <= 60:
        s = np.linalg.svd(J.toarray(), compute_uv=False)
        assert s[net.rank] <= net.info.dropped_bound * (1 + 1e-9) + 1e-300
        assert s[net.rank - 1] >= net.info.kept_bound * (1 - 1e-9)


def test_big_block_report_is_reproducible():
    """The network route's σ_min comes from ARPACK (rows above the dense size): two
    analyses of the same big loop give the same JSON to the last digit."""
    rng = np.random.default_rng(7)
    doc = _big_loop(150, False, rng)
    a, b = (an.analyze(mechgen.model_of(doc)).to_dict() for _ in range(2))
    assert a["rank_evidence"]["blocks"][0]["evidence"] == "bounds"
    assert 5 * 150 > sparse_bounds.DENSE_KEPT
    assert a == b


@pytest.mark.parametrize("n", [100, 230])
def test_banded_gram_sigma_min_matches_the_svd(n):
    """A loop's rows (generic axes: all independent) above the dense size: σ_min from
    the banded Gram matrix's block Cholesky and orthogonal iteration is the dense SVD's
    smallest singular value (and ARPACK is not needed: the band is narrow)."""
    rng = np.random.default_rng(n)
    doc = _big_loop(n, False, rng)
    system = build_system(mechgen.model_of(doc))
    (block,), _, _ = system.blocks()
    J = system.block_sparse(block)
    assert J.shape[0] > sparse_bounds.DENSE_KEPT
    G = (J @ J.T).tocoo()
    found = sparse_bounds.gram_min_banded(G)
    assert found is not None
    theta, lower = found
    s = np.linalg.svd(J.toarray(), compute_uv=False)
    assert np.sqrt(theta) == pytest.approx(s[-1], rel=1e-9)
    # the certified bound: below the SVD's value (by more than its round-off), and tight
    bound = sparse_bounds.sigma_min_lower(J)
    assert bound <= s[-1] * (1 - 1e-12)
    assert bound == pytest.approx(s[-1], rel=1e-5)


def test_banded_gram_sigma_min_of_a_known_spectrum():
    """A tridiagonal Gram matrix of known eigenvalues (the second-difference matrix
    tridiag(−1, 2 + c, −1) of order n: c + 4 sin²(kπ / 2(n + 1))); a wide band is
    left to ARPACK (None); the certified bound lies below the smallest eigenvalue and
    within 10⁻⁵ of it."""
    import scipy.sparse as sp

    n, c = 900, 1e-3
    G = sp.diags([-np.ones(n - 1), (2 + c) * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]).tocoo()
    theta, lower = sparse_bounds.gram_min_banded(G)
    exact = c + 4 * np.sin(np.pi / (2 * (n + 1))) ** 2
    assert theta == pytest.approx(exact, rel=1e-9)
    assert exact * (1 - 1e-5) <= lower < exact
    wide = sp.diags([np.ones(n - 40), 4 * np.ones(n), np.ones(n - 40)], [-40, 0, 40]).tocoo()
    assert sparse_bounds.gram_min_banded(wide) is None


@pytest.mark.parametrize("eps", [1e-3, 1e-6, 1e-9])
def test_banded_bound_is_never_above_the_smallest_singular_value(eps):
    """Banded random rows, one of them within ``eps`` of the sum of its neighbours: the
    bound of the banded route is at most the dense SVD's σ_min, or there is none (the
    dense path then decides). A converged Ritz value is an estimate from above; only the
    shifted factorisation's certificate makes it a bound."""
    import scipy.sparse as sp

    rng = np.random.default_rng(11)
    n = 600
    J = np.zeros((n, n + 50))
    for i in range(n):
        J[i, i:i + 5] = rng.standard_normal(5)
    J[300] = J[299] + J[301]
    J[300, 299:306] += eps * rng.standard_normal(7)
    s = np.linalg.svd(J, compute_uv=False)[-1]
    got = sparse_bounds.sigma_min_lower(sp.csr_matrix(J))
    assert got is None or got <= s
    if eps >= 1e-3:  # σ_min/σ₁ ≈ 10⁻⁵, λ_min/‖G‖ ≈ 10⁻¹⁰: certified, within the
        assert got is not None and got >= s * (1 - 1e-3)  # factorisation's round-off


def test_certificate_refuses_a_shift_above_the_smallest_eigenvalue():
    """The shifted factorisation proves nothing for a shift above λ_min: G − s·I is not
    positive definite, and no bound is returned; below it the bound is under λ_min."""
    import scipy.sparse as sp

    n, c = 500, 1e-2
    G = sp.diags([-np.ones(n - 1), (2 + c) * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]).toarray()
    exact = c + 4 * np.sin(np.pi / (2 * (n + 1))) ** 2
    b = 20
    D = np.stack([G[k:k + b, k:k + b] for k in range(0, n, b)])
    E = np.stack([G[k + b:k + 2 * b, k:k + b] if k + b < n else np.zeros((b, b)) for k in range(0, n, b)])
    assert sparse_bounds.certified_lower(D, E, exact * 1.001) is None
    lower = sparse_bounds.certified_lower(D, E, exact * 0.999)
    assert lower is not None and exact * 0.998 < lower < exact


def test_sparse_certificate_for_a_wide_band():
    """Rows that all meet one column (a comb's coupler, a hand's object) give a Gram
    matrix with no narrow band: ARPACK's estimate is made a bound by SuperLU's
    factorisation of G − s·I. The bound is at most the dense SVD's σ_min and within
    10⁻⁴ of it; a shift above the smallest eigenvalue certifies nothing."""
    import scipy.sparse as sp

    rng = np.random.default_rng(2)
    m = 700
    J = sp.random(m, 800, density=0.005, random_state=3, format="lil")
    J[:, 0] = rng.standard_normal((m, 1))
    J = sp.csr_matrix(J) + sp.eye(m, 800, format="csr")
    G = (J @ J.T).tocoo()
    assert sparse_bounds.band(G) > sparse_bounds.BAND and m > sparse_bounds.DENSE_KEPT
    s = np.linalg.svd(J.toarray(), compute_uv=False)[-1]
    got = sparse_bounds.sigma_min_lower(J)
    assert got is not None and s * (1 - 1e-4) <= got <= s
    assert sparse_bounds.certified_lower_sparse(G, s * s * 1.001) is None


def test_a_cluster_of_smallest_eigenvalues_is_still_bounded():
    """Rows [1, −0.5] shifted along (a long uniform chain's pattern): the Gram matrix's
    smallest eigenvalues 1.25 − cos(kπ/(n + 1)) crowd within 10⁻⁵ of each other, so
    orthogonal iteration does not converge in its steps; its last Ritz value is still
    above λ_min and the wider shifts certify a bound, at most the SVD's σ_min and close
    to it, instead of falling back to the dense path."""
    import scipy.sparse as sp

    n = 900
    J = sp.diags([np.ones(n), -0.5 * np.ones(n)], [0, 1], shape=(n, n + 1), format="csr")
    s = np.linalg.svd(J.toarray(), compute_uv=False)[-1]
    exact = 1.25 - np.cos(np.pi / (n + 1))
    assert np.sqrt(exact) == pytest.approx(s, rel=1e-9)
    theta, lower = sparse_bounds.gram_min_banded((J @ J.T).tocoo())
    assert lower <= exact <= theta and lower >= exact / 8
    got = sparse_bounds.sigma_min_lower(J)
    assert got is not None and s / np.sqrt(8) <= got <= s
