"""Long reports built lazily and listed capped, checked against what the test builds
itself:

- a serial chain's motions (:class:`mobility.mechanism.motions.Motions`, built when
  read) are, one by one and in any reading order, the turn about each joint's own
  axis (the line through its point: twist ``[p × a; a]`` at the world origin, up to
  scale), carrying every later body, and the sequence behaves as a tuple would;
- ``rank_evidence`` lists the first 100 blocks, counts the others and sums their
  equations, freedoms, ranks and loops as the joints of the file give them;
- the one-pass rank decisions of many one-body blocks (``linalg.stacked_ranks``)
  are :func:`mobility.linalg.numeric_rank`'s, and the block triangular solve and
  inverse of :mod:`mobility.linalg` solve their systems to round-off.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from mobility.linalg import _inverse_lower, _solve_upper, numeric_rank, stacked_ranks
from mobility.mechanism.analysis import analyze
from mobility.mechanism.block_rank import BLOCKS_LISTED
from mobility.mechanism.motions import MOTIONS_LISTED
from mobility.mechanism.report import mobility_text
from tests import mechgen


def _chain(n: int, seed: int = 0, hinges: int = 1) -> dict:
    """ground – b0 – … – b(n−1), each body on the one before by ``hinges`` coaxial
    revolutes at a random point with a random axis (two hinges: a door on each)."""
    rng = np.random.default_rng(seed)
    bodies = ["ground"] + [f"b{i}" for i in range(n)]
    joints = []
    for i in range(n):
        p = [round(float(x), 3) for x in rng.uniform(-2, 2, 3)]
        a = [round(float(x), 3) for x in rng.uniform(-1, 1, 3)]
        if np.linalg.norm(a) < 0.2:
            a = [0.0, 0.0, 1.0]
        for h in range(hinges):
            q = [p[k] + 0.5 * h * a[k] for k in range(3)]
            joints.append({"name": f"R{i}_{h}", "type": "R", "bodies": [bodies[i], bodies[i + 1]],
                           "point": q, "axis": a})
    return {"name": f"chain {n}", "bodies": bodies, "joints": joints}


def _turn(j) -> np.ndarray:
    """The twist at the world origin of a unit turn about revolute ``j``'s line."""
    p, a = np.array(j["point"], float), np.array(j["axis"], float)
    a /= np.linalg.norm(a)
    return np.concatenate([np.cross(p, a), a])


def test_lazy_motions_are_the_joint_turns_in_any_order():
    n = 130
    doc = _chain(n, seed=3)
    r = analyze(mechgen.model_of(doc))
    assert r.mobility == n and len(r.motions) == n
    order = [117, 0, 129, 64, -1, 5]  # read out of order: later groups first
    for i in order:
        m = r.motions[i]
        moving = list(m.twists)
        k = int(moving[0][1:])  # the body turned: b(k), on joint k
        assert moving[0] == r.blocks[i % n].bodies[0]  # motions in block order
        assert moving == [f"b{i}" for i in range(k, n)]  # the turned body and every later one
        want = _turn(doc["joints"][k])
        for b in (moving[0], moving[-1]):
            # every body's origin is the world origin here, so each twist is the same turn
            t = np.asarray(m.twists[b], float)
            cos = abs(float(t @ want)) / (np.linalg.norm(t) * np.linalg.norm(want))
            assert cos == pytest.approx(1.0, abs=1e-9)
        assert m.carried_counts() == ([(f"b{k}", n - 1 - k)] if k < n - 1 else [])
    # the sequence as a tuple: slices, iteration, negative indices, equality
    assert r.motions[-1] is r.motions[n - 1]
    assert isinstance(r.motions[:3], tuple) and len(r.motions[:MOTIONS_LISTED]) == MOTIONS_LISTED
    assert list(r.motions) == [r.motions[k] for k in range(n)]
    assert r.motions == tuple(r.motions)
    assert sorted(int(list(m.twists)[0][1:]) for m in r.motions) == list(range(n))  # each joint's turn once
    with pytest.raises(IndexError):
        r.motions[n]


def test_listed_motions_and_text_say_how_many_are_left_out():
    n = 130
    r = analyze(mechgen.model_of(_chain(n, seed=5)))
    d = r.to_dict()
    assert len(d["motions"]) == MOTIONS_LISTED and d["motions_left_out"] == n - MOTIONS_LISTED
    assert len(r.to_dict(detail=True)["motions"]) == n
    assert f"… and {n - MOTIONS_LISTED} more motions (all listed with --detail)" in mobility_text(r)


@pytest.mark.parametrize("hinges", [1, 2])
def test_rank_evidence_lists_the_first_blocks_and_sums_the_rest(hinges):
    """One block a body (a tree of one or two coaxial hinges a body): each hinge 5
    equations; one body 6 freedoms, rank 5; two hinges close one loop."""
    n = BLOCKS_LISTED + 23
    doc = _chain(n, seed=7, hinges=hinges)
    r = analyze(mechgen.model_of(doc))
    ev = json.loads(json.dumps(r.to_dict()))["rank_evidence"]
    rest = n - BLOCKS_LISTED
    assert len(ev["blocks"]) == BLOCKS_LISTED and ev["blocks_left_out"] == rest
    listed = [b["bodies"] for b in ev["blocks"]]
    assert all(len(b) == 1 for b in listed) and len({b[0] for b in listed}) == BLOCKS_LISTED  # one body each
    assert ev["left_out"] == {"equations": 5 * hinges * rest, "freedoms": 6 * rest, "rank": 5 * rest,
                              "loops": (hinges - 1) * rest, "clear": True,
                              "smallest_gap": ev["left_out"]["smallest_gap"]}
    gap = ev["left_out"]["smallest_gap"]
    if hinges == 1:
        assert gap is None  # nothing dropped: 5 equations on 6 freedoms, full row rank
    else:  # a door's sixth singular value is round-off: a gap of at least 1e9 (or exactly 0: none)
        assert gap is None or gap > 1e9
    full = r.to_dict(detail=True)["rank_evidence"]
    assert len(full["blocks"]) == n and "blocks_left_out" not in full and "left_out" not in full


def test_stacked_ranks_are_numeric_ranks():
    rng = np.random.default_rng(0)
    S = []
    for i in range(600):
        s = np.sort(np.abs(rng.standard_normal(5)))[::-1]
        c = int(rng.integers(0, 6))
        s[c:] *= 10.0 ** -int(rng.integers(4, 17))  # a drop of 4 to 16 decades after c values
        if i % 97 == 0:
            s[:] = 0.0
        S.append(s)
    S = np.array(S)
    for s, got in zip(S, stacked_ranks(S, 1e-9, 1e-6)):
        want = numeric_rank(np.diag(s), 1e-9, svd=s, small_kept=1e-6)
        assert (got.rank, got.tol, got.gap, got.clear, got.doubtful_kept, got.doubtful_dropped) == \
            (want.rank, want.tol, want.gap, want.clear, want.doubtful_kept, want.doubtful_dropped)


@pytest.mark.parametrize("r", [1, 64, 65, 257, 600])
def test_block_triangular_solve_and_inverse(r):
    rng = np.random.default_rng(r)
    T = np.tril(rng.standard_normal((r, r))) / np.sqrt(r) + 2.0 * np.eye(r)  # well conditioned
    Y = rng.standard_normal((r, 9))
    X = _solve_upper(T.T, Y)
    assert np.abs(T.T @ X - Y).max() <= 1e-12 * np.abs(Y).max() * r
    Ti = _inverse_lower(T)
    assert np.abs(np.triu(Ti, 1)).max(initial=0.0) <= 1e-14 * np.abs(Ti).max()  # lower triangular
    assert np.abs(Ti @ T - np.eye(r)).max() <= 1e-12 * r
