"""Mobility against independent answers, and its invariances (hypothesis)."""
import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st

import pytest

from mobility.check import catalog_files
from mobility.mechanism.analysis import analyze
from mechgen import freedom_matrix, model_of, random_rotation, rigid_move, single_loop

seeds = st.integers(0, 2**32 - 1)
SET = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])

FOUR_BAR = {
    "name": "four-bar",
    "bodies": ["ground", "crank", "coupler", "rocker"],
    "joints": [
        {"name": "A", "type": "R", "bodies": ["ground", "crank"], "point": [0, 0, 0], "axis": [0, 0, 1]},
        {"name": "B", "type": "R", "bodies": ["crank", "coupler"], "point": [1, 2, 0], "axis": [0, 0, 1]},
        {"name": "C", "type": "R", "bodies": ["coupler", "rocker"], "point": [4, 3, 0], "axis": [0, 0, 1]},
        {"name": "D", "type": "R", "bodies": ["rocker", "ground"], "point": [5, 0, 0], "axis": [0, 0, 1]},
    ],
}


def test_spatial_four_bar_parallel_axes():
    r = analyze(model_of(FOUR_BAR))
    assert (r.count, r.rank, r.dependent, r.mobility, r.idle) == (-2, 17, 3, 1, 0)
    names = [(d.source, d.component) for d in r.dependent_constraints]
    assert names == [("D", "force along z"), ("D", "moment about x"), ("D", "moment about y")]
    words = " ".join(c.text for dep in r.dependencies for c in dep.causes)
    assert "parallel" in words
    carried = [w for dep in r.dependencies for _, _, w in dep.carried]
    assert "a pure moment about x" in carried and "a pure moment about y" in carried


@SET
@given(seed=seeds, n=st.integers(3, 7), parallel=st.booleans())
def test_single_loop_matches_loop_closure_rank(seed, n, parallel):
    # Independent answer: a single loop moves with F − rank(S), S the 6 x F
    # matrix of its joints' freedom twists (the loop-closure velocity equation).
    rng = np.random.default_rng(seed)
    types = ["R"] * n if parallel else None
    m = model_of(single_loop(rng, n, types=types, parallel=parallel))
    S = freedom_matrix(m)
    expected = S.shape[1] - np.linalg.matrix_rank(S, tol=1e-9)
    r = analyze(m)
    assert r.mobility == expected
    assert r.mobility - r.count == r.dependent >= 0
    assert len(r.dependent_constraints) == r.dependent


@SET
@given(seed=seeds, n=st.integers(3, 6))
def test_rigid_motion_changes_nothing(seed, n):
    rng = np.random.default_rng(seed)
    doc = single_loop(rng, n, types=["R"] * n, parallel=bool(seed % 2))
    a = analyze(model_of(doc))
    b = analyze(model_of(rigid_move(doc, random_rotation(rng), rng.normal(size=3) * 10)))
    key = lambda r: (r.count, r.rank, r.dependent, r.mobility, r.idle,
                     [d.to_dict() for d in r.dependent_constraints])
    assert key(a)[:5] == key(b)[:5]


@SET
@given(seed=seeds)
def test_renaming_and_reordering_bodies_changes_no_number(seed):
    rng = np.random.default_rng(seed)
    doc = single_loop(rng, 5, types=["R", "S", "S", "R", "P"])
    perm = rng.permutation(len(doc["bodies"]))
    names = {b: f"x{k}" for k, b in enumerate(doc["bodies"]) if b != "ground"}
    names["ground"] = "ground"
    new = dict(doc)
    new["bodies"] = [names[doc["bodies"][k]] for k in perm]
    new["joints"] = [dict(j, bodies=[names[x] for x in j["bodies"]]) for j in doc["joints"]]
    a, b = analyze(model_of(doc)), analyze(model_of(new))
    assert (a.count, a.rank, a.dependent, a.mobility, a.idle) == (b.count, b.rank, b.dependent, b.mobility, b.idle)


@SET
@given(seed=seeds, which=st.integers(0, 4))
def test_duplicating_a_joint_adds_its_constraints_to_dependent(seed, which):
    rng = np.random.default_rng(seed)
    doc = single_loop(rng, 5)
    j = dict(doc["joints"][which], name="dup")
    a = analyze(model_of(doc))
    doc2 = dict(doc, joints=doc["joints"] + [j])
    b = analyze(model_of(doc2))
    added = b.constraints - a.constraints
    assert b.dependent == a.dependent + added and b.mobility == a.mobility
    assert any(d.source == "dup" for d in b.dependent_constraints)


def test_rssr_idle_coupler_spin():
    doc = {"bodies": ["ground", "crank", "coupler", "rocker"], "joints": [
        {"name": "R1", "type": "R", "bodies": ["ground", "crank"], "point": [0, 0, 0], "axis": [0, 0, 1]},
        {"name": "S1", "type": "S", "bodies": ["crank", "coupler"], "point": [1, 0, 0]},
        {"name": "S2", "type": "S", "bodies": ["coupler", "rocker"], "point": [2, 3, 1]},
        {"name": "R2", "type": "R", "bodies": ["rocker", "ground"], "point": [4, 0, 0], "axis": [0, 1, 0]}]}
    r = analyze(model_of(doc))
    assert (r.count, r.mobility, r.idle, r.effective_mobility) == (2, 2, 1, 1)
    idle = [m for m in r.motions if m.kind == "idle"]
    assert len(idle) == 1 and list(idle[0].twists) == ["coupler"]
    assert "S1 and S2" in idle[0].words["coupler"]
    # the idle twist is the spin about the S1–S2 line: the velocity of both centres is zero
    t = idle[0].twists["coupler"]
    for p in ([1, 0, 0], [2, 3, 1]):
        assert np.allclose(t[:3] + np.cross(t[3:], p), 0, atol=1e-9)


def test_floating_body_and_isolated_body():
    doc = {"bodies": ["ground", "a", "b", "c"], "joints": [
        {"name": "J1", "type": "R", "bodies": ["ground", "a"], "point": [0, 0, 0], "axis": [0, 0, 1]},
        {"name": "J2", "type": "S", "bodies": ["b", "c"], "point": [1, 1, 1]}]}
    r = analyze(model_of(doc))
    assert r.mobility == 1 + 6 + 3 and r.floating == (("b", "c"),)
    assert sum(m.kind == "floating" for m in r.motions) == 6


def test_motions_satisfy_constraints():
    from mobility.mechanism.constraints import build_system

    m = model_of(FOUR_BAR)
    r = analyze(m)
    sysm = build_system(m)
    J = sysm.jacobian().toarray()
    for mot in r.motions:
        vec = np.zeros(J.shape[1])
        for k, b in enumerate(sysm.columns):
            if b in mot.twists:
                t = mot.twists[b]
                origin = m.body(b).origin
                # back to the scaled reference point c0 (see ConstraintSystem.unscale_twist)
                v0 = t[:3] - np.cross(t[3:], origin)
                v_c0 = v0 + np.cross(t[3:], sysm.c0)
                vec[6 * k:6 * k + 6] = np.r_[v_c0 / sysm.L, t[3:]]
        assert np.linalg.norm(J @ vec) < 1e-9 * max(1, np.linalg.norm(vec))


def test_exact_agrees_and_planar():
    r = analyze(model_of(FOUR_BAR), exact=True)
    assert r.exact["agrees"] and r.rank == 17
    planar = model_of({"space": "planar", "bodies": ["ground", "a", "b", "c"], "joints": [
        {"type": "R", "bodies": ["ground", "a"], "point": [0, 0]},
        {"type": "R", "bodies": ["a", "b"], "point": [1, 2]},
        {"type": "R", "bodies": ["b", "c"], "point": [4, 3]},
        {"type": "R", "bodies": ["c", "ground"], "point": [5, 0]}]})
    r = analyze(planar, exact=True)
    assert (r.freedoms, r.constraints, r.count, r.mobility, r.dependent) == (9, 8, 1, 1, 0)


def test_near_dependency_is_flagged_not_hidden():
    doc = dict(FOUR_BAR)
    doc["joints"] = [dict(j) for j in FOUR_BAR["joints"]]
    doc["joints"][2]["axis"] = [0, 1e-7, 1]   # almost parallel: a near-dependency
    r = analyze(model_of(doc))
    assert not r.clear


@pytest.mark.parametrize("path", catalog_files(), ids=lambda p: p.stem)
def test_tally_rows_add_up_to_the_count(path):
    """The itemised count is the count: its rows add up to freedoms minus the
    constraint equations actually built (a planar prismatic joint is 2 of them)."""
    from mobility.mechanism.analysis import analyze

    r = analyze(path)
    assert sum(v for _, v in r.tally) == r.count == r.freedoms - r.constraints
