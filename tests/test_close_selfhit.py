"""Closing a hand stops a finger at its first touch of another link of the hand (the palm, another
finger, its own non-adjacent links), checked against the angles computed here from the geometry
each test builds: hands of boxes turning in the x–z plane (every box spans the same y range unless
moved), so the first touch of two of them is the first time a corner of one reaches a face of the
other."""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from mobility.errors import InputError
from mobility.format import load_model, loads_model
from mobility.grasp import analyze_grasp
from tests.bhand import bhand_ball, needs_bhand

# closing stops within the touching tolerance (1e-6 of the scene's size): a few 1e-6 rad
ATOL = 1e-5

# --------------------------------------------------------------------------- the hand of boxes
# A palm (the ground) with its top face at z = 0, a block (the object) x ∈ [−X, X], z ∈ [Z0, Z1].
# A finger is a box of width W (along x) on a revolute joint at (p, 0, h) about −y: closing turns
# it by θ towards −x, taking a point (u, v) of the box (relative to the pivot, v along the finger)
# to (p + u cosθ − v sinθ, h + u sinθ + v cosθ). Its leftmost point for 0 < θ < π/2 is the top-left
# corner (−W/2, top), at x = p − (W/2) cosθ − top·sinθ = p − ρ sin(θ + φ), ρ = √(top² + W²/4),
# φ = atan2(W/2, top): it reaches a vertical face x = c when θ = asin((p − c)/ρ) − φ.
X, Z0, Z1 = 0.03, 0.01, 0.2
W, BOTTOM = 0.02, 0.005
A_PIVOT, A_TOP = 0.12, 0.1
B_PIVOT, B_TOP = 0.07, 0.12


def _reach(p, top, c):
    """The turn at which the top-left corner of a finger at pivot x = p reaches the face x = c."""
    return math.asin((p - c) / math.hypot(top, W / 2)) - math.atan2(W / 2, top)


def _corner(p, h, u, v, theta):
    return p + u * math.cos(theta) - v * math.sin(theta), h + u * math.sin(theta) + v * math.cos(theta)


def _box(name, center, size):
    return {"name": name, "shape": {"box": list(size)}, "pose": {"position": list(center)}}


def _finger(name, parent, pivot, top, y=0.0, h=0.0, bottom=BOTTOM):
    """A finger box from ``bottom`` to ``top`` above its pivot (x = pivot, height h), at y."""
    body = _box(name, [pivot, y, h + (bottom + top) / 2], [W, 0.02, top - bottom])
    joint = {"name": "J" + name, "type": "revolute", "bodies": [parent, name], "point": [pivot, y, h],
             "axis": [0, -1, 0]}
    return body, joint


def _hand(fingers, palm_x=0.15):
    """``fingers``: (name, pivot, top, y) on the palm, closed in this order."""
    bodies = [_box("palm", [0, 0, -0.01], [2 * palm_x, 0.1, 0.02]),
              _box("block", [0, 0, (Z0 + Z1) / 2], [2 * X, 0.1, Z1 - Z0])]
    joints = []
    for name, pivot, top, y in fingers:
        b, j = _finger(name, "palm", pivot, top, y)
        bodies.append(b)
        joints.append(j)
    return {"ground": "palm", "bodies": bodies, "joints": joints, "object": "block",
            "close": [{"name": name, "joints": ["J" + name], "friction": 0.5} for name, *_ in fingers]}


def _load(doc):
    return loads_model(yaml.safe_dump(doc), "hand.yaml")


def _polygon_gap(P, Q):
    """The distance of two disjoint convex polygons (corner lists): the smallest distance from a
    corner of one to an edge of the other."""
    def seg(p, a, b):
        p, a, b = (np.asarray(x, float) for x in (p, a, b))
        s = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
        return float(np.linalg.norm(p - a - s * (b - a)))
    return min(min(seg(p, R[k], R[(k + 1) % len(R)]) for p in S for k in range(len(R)))
               for S, R in ((P, Q), (Q, P)))


def _finger_corners(p, h, bottom, top, theta):
    return [_corner(p, h, u, v, theta) for u, v in ((-W / 2, bottom), (W / 2, bottom), (W / 2, top), (-W / 2, top))]


BLOCK = [(-X, Z0), (X, Z0), (X, Z1), (-X, Z1)]


def test_a_finger_closing_into_anothers_path_is_blocked_there():
    # A (pivot x = 0.12) closes first; B stands upright between it and the block, its right face at
    # x = 0.08: A's top-left corner reaches that face at θ_AB, before the block's face x = 0.03
    m = _load(_hand([("A", A_PIVOT, A_TOP, 0.0), ("B", B_PIVOT, B_TOP, 0.0)]))
    res = m.extra["close"]
    d = res.to_dict()
    theta_ab = _reach(A_PIVOT, A_TOP, B_PIVOT + W / 2)
    assert theta_ab < _reach(A_PIVOT, A_TOP, X)
    assert BOTTOM < _corner(A_PIVOT, 0, -W / 2, A_TOP, theta_ab)[1] < B_TOP  # the corner meets B's face
    assert d["closed_q"]["JA"] == pytest.approx(theta_ab, abs=ATOL)
    fa, fb = d["fingers"]
    assert fa["touched"] is False and fa["links"] == [] and fa["gap"] is None and fa["limit"] is None
    # its gap to the block there: from its corner on B's face to the block's face
    # (plus its gap to B, within the tolerance)
    assert fa["blocked_by"] == {"link": "B", "by": "A", "gap": pytest.approx(B_PIVOT + W / 2 - X, abs=d["tolerance"])}
    assert d["blocked"] == ["A"] and d["never_touch"] == ["A"] and d["stopped_at_limit"] == []
    # B then closes from its upright pose away from A onto the block
    assert fb["touched"] and fb["blocked_by"] is None
    assert d["closed_q"]["JB"] == pytest.approx(_reach(B_PIVOT, B_TOP, X), abs=ATOL)
    assert {c.hand for c in m.contacts} == {"B"}  # no contact from the blocked finger
    text = res.text()
    assert (f"  A: JA +{d['closed_q']['JA']:.6g}; blocked by B before touching (gap "
            f"{fa['blocked_by']['gap']:.3g} to the object; no contact)") in text
    # A stays where it stopped: its body is posed there
    body = {b.name: b for b in m.bodies}["A"]
    assert body.pose.R[0, 2] == pytest.approx(-math.sin(theta_ab), abs=ATOL)


def test_the_other_finger_moved_away_leaves_the_touch_unchanged():
    # B moved along y out of A's sweep (inside the scene's bounding box: the same scale and tolerance):
    # A reaches the block at the angle of the block alone, to the last bit as without B at all
    m = _load(_hand([("A", A_PIVOT, A_TOP, 0.0), ("B", B_PIVOT, B_TOP, 0.03)]))
    d = m.extra["close"].to_dict()
    assert d["blocked"] == [] and d["never_touch"] == []
    assert d["closed_q"]["JA"] == pytest.approx(_reach(A_PIVOT, A_TOP, X), abs=ATOL)
    assert d["closed_q"]["JB"] == pytest.approx(_reach(B_PIVOT, B_TOP, X), abs=ATOL)
    alone = _load(_hand([("A", A_PIVOT, A_TOP, 0.0)])).extra["close"].to_dict()
    assert alone["tolerance"] == d["tolerance"]
    assert alone["closed_q"]["JA"] == d["closed_q"]["JA"]
    assert alone["fingers"][0]["gap"] == d["fingers"][0]["gap"]


def test_adjacent_links_overlapping_at_the_joint_are_not_checked():
    # A's bottom-left corner (−W/2, BOTTOM) dips below the palm's top face once tanθ > 2·BOTTOM/W,
    # well before A reaches the block: the palm is A's joint's parent, so that is not a touch
    m = _load(_hand([("A", A_PIVOT, A_TOP, 0.0)]))
    d = m.extra["close"].to_dict()
    theta = _reach(A_PIVOT, A_TOP, X)
    assert math.atan(2 * BOTTOM / W) < theta
    assert _corner(A_PIVOT, 0, -W / 2, BOTTOM, theta)[1] < 0  # inside the palm there
    assert d["blocked"] == [] and d["fingers"][0]["touched"]
    assert d["closed_q"]["JA"] == pytest.approx(theta, abs=ATOL)


def test_pairs_overlapping_at_the_files_configuration_are_not_checked():
    # B's right face 2 mm inside A at the file's configuration (a pair already in collision, as
    # MoveIt's "Default" disabling): A sweeps through B onto the block, B then closes onto it
    b = A_PIVOT - W / 2 + 0.002 - W / 2
    m = _load(_hand([("A", A_PIVOT, A_TOP, 0.0), ("B", b, B_TOP, 0.0)]))
    d = m.extra["close"].to_dict()
    assert d["blocked"] == [] and d["never_touch"] == []
    assert d["closed_q"]["JA"] == pytest.approx(_reach(A_PIVOT, A_TOP, X), abs=ATOL)
    assert d["closed_q"]["JB"] == pytest.approx(_reach(b, B_TOP, X), abs=ATOL)


def test_a_finger_starting_against_one_stopped_on_it_moves_only_away():
    # A stops against B's face (as above); B closing the other way (towards +x, direction -1) presses
    # into A at once: it stays at the file's value, blocked by A (closing towards the block it parts
    # from A and is free: the first test). D, A's mirror image at x = −0.12, touches the block.
    doc = _hand([("A", A_PIVOT, A_TOP, 0.0), ("B", B_PIVOT, B_TOP, 0.0), ("D", -A_PIVOT, A_TOP, 0.0)])
    doc["joints"][2]["axis"] = [0, 1, 0]
    doc["close"][1]["direction"] = [-1]
    d = _load(doc).extra["close"].to_dict()
    assert d["closed_q"]["JB"] == 0.0
    assert d["fingers"][1]["blocked_by"]["link"] == "A" and d["fingers"][1]["blocked_by"]["by"] == "B"
    assert d["blocked"] == ["A", "B"]
    assert d["closed_q"]["JA"] == pytest.approx(_reach(A_PIVOT, A_TOP, B_PIVOT + W / 2), abs=ATOL)
    assert d["closed_q"]["JD"] == pytest.approx(_reach(A_PIVOT, A_TOP, X), abs=ATOL)


# --------------------------------------------------------------------------- through the palm
# Finger C: a knuckle C1 on joint JC1 at (−0.12, 0, 0) (not closed) and a distal box C2 on joint JC2
# at the knuckle's top (height H), from BOTTOM to L2 along it. Closing JC2 turns C2 away from the
# block and down; for π/2 < θ < π its lowest point is the corner (−W/2, L2), at height
# H − (W/2) sinθ + L2 cosθ = H − ρ sin(θ − ψ), ρ = √(L2² + W²/4), ψ = atan2(L2, W/2): it reaches
# the palm's top face when θ = ψ + asin(H/ρ). The palm is not C2's joint's parent: it is checked.
C_PIVOT, H, L2 = -0.12, 0.04, 0.1


def _palm_hand(extra=()):
    doc = _hand(list(extra), palm_x=0.3)
    b1, j1 = _finger("C1", "palm", C_PIVOT, H - 0.001)
    b2, j2 = _finger("C2", "C1", C_PIVOT, L2, h=H)
    doc["bodies"] += [b1, b2]
    doc["joints"] += [j1, j2]
    doc["close"] = [{"name": "C", "joints": ["JC2"]}] + doc["close"]
    return doc


def test_a_finger_sweeping_through_the_palm_stops_on_it():
    m = _load(_palm_hand([("A", A_PIVOT, A_TOP, 0.0)]))
    d = m.extra["close"].to_dict()
    rho = math.hypot(L2, W / 2)
    theta = math.atan2(L2, W / 2) + math.asin(H / rho)
    assert math.pi / 2 < theta < math.pi
    x, _ = _corner(C_PIVOT, H, -W / 2, L2, theta)
    assert -0.3 < x < -X  # over the palm, clear of the block
    assert d["closed_q"]["JC2"] == pytest.approx(theta, abs=ATOL)
    assert d["blocked"] == ["C"] and d["never_touch"] == ["C"]
    gap = _polygon_gap(_finger_corners(C_PIVOT, H, BOTTOM, L2, theta), BLOCK)
    assert d["fingers"][0]["blocked_by"] == {"link": "palm", "by": "C2", "gap": pytest.approx(gap, rel=1e-6)}
    assert d["closed_q"]["JA"] == pytest.approx(_reach(A_PIVOT, A_TOP, X), abs=ATOL)
    assert f"blocked by palm before touching (gap {gap:.3g} to the object; no contact)" in m.extra["close"].text()


def test_a_finger_folding_onto_its_own_link_stops_on_it():
    # a finger of three links on a ground without a shape: L1 upright at x = 0 (x ∈ [−W/2, W/2],
    # z ∈ [BOTTOM, H1]), L2 across its top towards −x, L3 hanging from L2's end at (−D, H1) down to
    # H1 − LEN. Closing J3 swings L3's foot towards +x: its corner (W/2, −LEN) from the pivot is at
    # x = −D + (W/2) cosθ + LEN sinθ and reaches L1's face x = −W/2 when
    # θ = asin((D − W/2)/ρ) − atan2(W/2, LEN), ρ = √(LEN² + W²/4). L1 and L3 are not joined by a
    # joint. A, a finger on the ground, closes onto the block at the far left.
    H1, D, LEN = 0.15, 0.06, 0.1
    doc = {"bodies": [_box("L1", [0, 0, (BOTTOM + H1) / 2], [W, 0.02, H1 - BOTTOM]),
                      _box("L2", [-D / 2, 0, H1 + 0.002 + W / 2], [D, 0.02, W]),
                      _box("L3", [-D, 0, H1 - 0.002 - (LEN - 0.002) / 2], [W, 0.02, LEN - 0.002]),
                      _box("block", [-0.25, 0, (Z0 + Z1) / 2], [0.1, 0.1, Z1 - Z0])],
           "joints": [{"name": "J1", "type": "revolute", "bodies": ["ground", "L1"], "point": [0, 0, 0],
                       "axis": [0, -1, 0]},
                      {"name": "J2", "type": "revolute", "bodies": ["L1", "L2"], "point": [0, 0, H1],
                       "axis": [0, -1, 0]},
                      {"name": "J3", "type": "revolute", "bodies": ["L2", "L3"], "point": [-D, 0, H1],
                       "axis": [0, -1, 0]}],
           "object": "block",
           "close": [{"name": "fold", "joints": ["J3"]}, {"name": "A", "joints": ["JA"]}]}
    b, j = _finger("A", "ground", -0.11, A_TOP)
    doc["bodies"].append(b)
    doc["joints"].append(j)
    d = _load(doc).extra["close"].to_dict()
    theta = math.asin((D - W / 2) / math.hypot(LEN, W / 2)) - math.atan2(W / 2, LEN)
    assert BOTTOM < H1 + (W / 2) * math.sin(theta) - LEN * math.cos(theta) < H1  # on L1's face
    assert d["closed_q"]["J3"] == pytest.approx(theta, abs=ATOL)
    assert d["fingers"][0]["blocked_by"]["link"] == "L1" and d["fingers"][0]["blocked_by"]["by"] == "L3"
    assert d["closed_q"]["JA"] == pytest.approx(_reach(-0.11, A_TOP, -0.2), abs=ATOL)


def test_no_finger_touching_names_what_stopped_each():
    with pytest.raises(InputError) as e:
        _load(_palm_hand())
    assert e.value.place == "close"
    assert "none touches: C (blocked by palm)" in e.value.found


def test_an_overlap_left_after_closing_is_refused(monkeypatch):
    # the safety net: with the finger-by-finger check switched off, A passes through B onto the
    # block and B closes into A; the overlap left is refused, naming both links
    from mobility.geometry import hand_links

    monkeypatch.setattr(hand_links.HandCheck, "first_touch", lambda self, *a, **k: None)
    with pytest.raises(InputError) as e:
        _load(_hand([("A", A_PIVOT, A_TOP, 0.0), ("B", B_PIVOT, B_TOP, 0.0)]))
    assert e.value.place == "close" and "do not overlap" in e.value.expected
    assert e.value.found.startswith(("A overlapping B by", "B overlapping A by"))


def test_an_earlier_finger_is_met_where_it_closed():
    # B closes first, onto the block; A closes second and meets B where B now stands (B tilted by
    # θ_B): A is blocked by B there, computed as the first touch of A's top-left corner with B's
    # right face, found here by bisection on the corner's signed distance to that face
    m = _load(_hand([("B", B_PIVOT, B_TOP, 0.0), ("A", A_PIVOT, A_TOP, 0.0)]))
    d = m.extra["close"].to_dict()
    tb = _reach(B_PIVOT, B_TOP, X)
    assert d["closed_q"]["JB"] == pytest.approx(tb, abs=ATOL)
    # B's right face: through its corner (W/2, BOTTOM), outward normal (cos tb, sin tb) in x–z
    ox, oz = _corner(B_PIVOT, 0, W / 2, BOTTOM, tb)
    n = (math.cos(tb), math.sin(tb))

    def side(theta):  # A's nearest corner to B's face: its top-left one (checked at the root)
        return min((cx - ox) * n[0] + (cz - oz) * n[1] for cx, cz in _finger_corners(A_PIVOT, 0, BOTTOM, A_TOP, theta))

    lo, hi = 0.0, _reach(A_PIVOT, A_TOP, X)
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if side(mid) > 0 else (lo, mid)
    assert d["closed_q"]["JA"] == pytest.approx(lo, abs=ATOL)
    assert d["blocked"] == ["A"] and d["fingers"][1]["blocked_by"]["link"] == "B"


# --------------------------------------------------------------------------- the Barrett hand

@needs_bhand
def test_bhand_onto_the_ball_is_not_blocked(tmp_path):
    m = load_model(bhand_ball(tmp_path))
    d = m.extra["close"].to_dict()
    assert d["never_touch"] == [] and d["blocked"] == [] and d["stopped_at_limit"] == []
    assert all(f["blocked_by"] is None for f in d["fingers"])
    assert len(m.contacts) == 3
    for c in m.contacts:  # on the ball's surface
        assert float(np.linalg.norm(c.point - [0, 0, 0.10])) == pytest.approx(0.035, abs=1e-6)
    assert analyze_grasp(m).to_dict()["force_closure"] is True


def _raw_overlap(model, a, b):
    """Whether two links of a posed model overlap, by python-fcl's own collide on their boxes
    (each element of a compound link; independent of the closing and of ContactScene)."""
    import fcl

    def objects(body):
        parts = body.shape.parts if hasattr(body.shape, "parts") else [(body.shape, None)]
        out = []
        for shape, local in parts:
            if shape.kind != "box":
                continue
            pose = body.pose if local is None else body.pose.compose(local)
            out.append(fcl.CollisionObject(fcl.Box(*shape.params), fcl.Transform(pose.R, pose.p)))
        return out

    by = {x.name: x for x in model.bodies}
    return any(fcl.collide(oa, ob, fcl.CollisionRequest(), fcl.CollisionResult())
               for oa in objects(by[a]) for ob in objects(by[b]))


@needs_bhand
def test_bhand_onto_a_small_ball_meets_its_palm_before_the_limit(tmp_path):
    # a ball of radius 0.01 lets fingers 1 and 2 turn on towards their lower limit -2.44; their
    # medial links meet the palm (base_link) before it. python-fcl alone, on the URDF posed at the
    # values: the medial link inside base_link at the limit, clear of it where the finger stops
    d = load_model(bhand_ball(tmp_path, radius=0.01)).extra["close"].to_dict()
    assert d["blocked"] == ["finger_1_med_joint", "finger_2_med_joint"] and d["stopped_at_limit"] == []
    med = {1: "finger_1_med_liink", 2: "finger_2_med_link"}  # (the URDF's spelling)
    for k in (1, 2):
        f = d["fingers"][k - 1]
        assert f["blocked_by"]["link"] == "base_link" and f["blocked_by"]["by"] == med[k]
        stop = d["closed_q"][f"finger_{k}_med_joint"]
        assert -2.44 < stop < -2.3
        urdf = tmp_path / "bhand_model.urdf"
        assert _raw_overlap(load_model(urdf, q={f"finger_{k}_med_joint": -2.44}), med[k], "base_link")
        # at the touch: clear 1e-4 rad before, inside 1e-3 rad after
        assert not _raw_overlap(load_model(urdf, q={f"finger_{k}_med_joint": stop + 1e-4}), med[k], "base_link")
        assert _raw_overlap(load_model(urdf, q={f"finger_{k}_med_joint": stop - 1e-3}), med[k], "base_link")
    assert d["fingers"][2]["touched"]  # finger 3 reaches the ball
