"""The geometric conditions a mechanism's mobility needs (mobility.advise.conditions),
checked against geometry built or read here: which axes are parallel or coaxial,
Bennett's proportions computed from the file's axes, and files re-written here with
one joint moved and analysed again."""
from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

from mobility.advise.conditions import Condition, conditions_lines, geometric_conditions
from mobility.check import catalog_path
from mobility.format import load_model, loads_model, world_document
from mobility.mechanism.analysis import analyze

SET = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def catalog(name):
    return load_model(catalog_path(name))


def moved(name, joint, point=None, axis=None):
    """The catalog file ``name`` written with one joint's point or axis replaced,
    loaded as a file (the loader's every check runs) and analysed."""
    doc = copy.deepcopy(world_document(catalog_path(name)))
    for j in doc["joints"]:
        if j["name"] == joint:
            if point is not None:
                j["point"] = [float(x) for x in point]
            if axis is not None:
                j["axis"] = [float(x) for x in axis]
    return analyze(loads_model(json.dumps(doc, default=str)))


def joint(model, name):
    return model.joints_by_name[name]


def tilted(axis, angle=0.01):
    """``axis`` turned by ``angle`` about a direction across it, chosen off every
    world axis (a tilt within a special plane may keep the motion)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.cross(a, [0.31, -0.52, 0.79])
    k /= np.linalg.norm(k)
    return a * math.cos(angle) + np.cross(k, a) * math.sin(angle)


def only(conds, kind):
    got = [c for c in conds if c.kind == kind]
    assert len(got) == 1, [c.text for c in conds]
    return got[0]


# -- the classic cases ------------------------------------------------------------------------

def test_spatial_four_bar_parallel_axes():
    m = catalog("four_bar_spatial_parallel")
    conds = geometric_conditions(m)
    assert len(conds) == 1
    c = only(conds, "parallel")
    assert set(c.members) == {"A", "B", "C", "D"}
    # the four axes of the file are parallel (cross products vanish): the condition is true of it
    axes = [joint(m, n).axis for n in "ABCD"]
    assert all(np.linalg.norm(np.cross(axes[0], a)) < 1e-12 for a in axes)
    assert c.mobility == (1, 0) and c.rank == (17, 18) and c.order == 1
    assert {p.kind for p in c.perturbations} == {"tilt"}
    assert "must stay parallel" in c.text and "locks it" in c.text
    # independent re-analysis of the file with one hinge tilted: it locks
    assert moved("four_bar_spatial_parallel", "C", axis=tilted(joint(m, "C").axis)).mobility == 0
    # a hinge moved sideways stays parallel: it still moves, and no shift is reported
    assert moved("four_bar_spatial_parallel", "C", point=joint(m, "C").point + [0.01, -0.02, 0.3]).mobility == 1


def test_door_on_two_coaxial_hinges():
    m = catalog("door_two_hinges")
    c = only(geometric_conditions(m), "coaxial")
    assert set(c.members) == {"lower", "upper"}
    assert {p.kind for p in c.perturbations} == {"tilt", "shift"}
    assert c.mobility == (1, 0) and c.order == 1
    # the common axis: both hinges on the z axis of the file
    for n in ("lower", "upper"):
        j = joint(m, n)
        assert np.linalg.norm(np.cross(j.axis, [0, 0, 1])) < 1e-12 and np.linalg.norm(j.point[:2]) < 1e-12
    # moving one hinge off the common axis locks the door; along it, nothing changes
    assert moved("door_two_hinges", "upper", point=[0.01, 0, 2]).mobility == 0
    assert moved("door_two_hinges", "upper", point=[0, 0, 3.5]).mobility == 1
    assert c.rank == (5, moved("door_two_hinges", "upper", point=[0.01, 0, 2]).rank)


def test_sarrus_two_chains_of_parallel_hinges():
    m = catalog("sarrus")
    c = only(geometric_conditions(m), "parallel")
    assert set(c.members) == {"A1", "A2", "A3", "B1", "B2", "B3"}
    assert c.mobility == (1, 0) and {p.kind for p in c.perturbations} == {"tilt"}
    # two limbs, each of parallel hinges, the limbs' directions across each other (built here)
    for limb in ("A", "B"):
        a = [joint(m, f"{limb}{i}").axis for i in (1, 2, 3)]
        assert all(np.linalg.norm(np.cross(a[0], x)) < 1e-12 for x in a)
    assert abs(joint(m, "A1").axis @ joint(m, "B1").axis) < 1e-12
    assert "each chain" in c.text
    assert moved("sarrus", "B2", axis=tilted(joint(m, "B2").axis)).mobility == 0


def test_bennett_condition_against_the_closed_form():
    m = catalog("bennett")
    c = only(geometric_conditions(m), "bennett")
    assert set(c.members) == {"J1", "J2", "J3", "J4"}
    assert c.mobility == (1, 0) and c.order == 1
    # the closed form from the file's axes: a_i the distance between consecutive axes along
    # their common normal, alpha_i the angle between them [Bennett 1903]
    loop = [joint(m, n) for n in c.data["order"]]
    a, s = [], []
    for i in range(4):
        j, k = loop[i], loop[(i + 1) % 4]
        u, w = j.axis / np.linalg.norm(j.axis), k.axis / np.linalg.norm(k.axis)
        n = np.cross(u, w)
        a.append(abs((k.point - j.point) @ n) / np.linalg.norm(n))
        s.append(np.linalg.norm(n))
    assert np.allclose(c.data["a"], a, atol=1e-12)
    assert np.allclose([math.sin(math.radians(x)) for x in c.data["alpha"]], s, atol=1e-12)
    # the file is Bennett's: a1 = a3, a2 = a4, sines equal, and a/sin(alpha) = b/sin(beta) = 5/4
    assert a[0] == pytest.approx(a[2]) and a[1] == pytest.approx(a[3])
    assert a[0] / s[0] == pytest.approx(1.25) and a[1] / s[1] == pytest.approx(1.25)
    assert c.data["ratio"][:2] == pytest.approx([1.25, 1.25])
    assert all(c.data["holds"].values()) and c.data["d"] == pytest.approx([0] * 4, abs=1e-9)
    assert "a₁/sin α₁ = a₂/sin α₂" in c.text
    assert json.loads(json.dumps(c.to_dict()))["data"]["holds"]["a1/sin alpha1 = a2/sin alpha2"] is True
    # one link lengthened: the 4R loop of the file no longer moves (re-analysed here)
    j2 = joint(m, "J2")
    assert moved("bennett", "J2", point=j2.point + 0.01 * np.cross(j2.axis, [0, 0, 1])).mobility == 0


def test_planar_parallelograms():
    flat = only(geometric_conditions(catalog("parallelogram_flat")), "collinear")
    assert set(flat.members) == {"A", "B", "C", "D"} and flat.mobility == (2, 1)
    assert "on one line" in flat.text and "takes 1 freedom away" in flat.text
    m = catalog("double_parallelogram")
    c = only(geometric_conditions(m), "parallel")
    assert set(c.members) == {"A1", "B1", "A2", "B2", "A3", "B3"} and c.mobility == (1, 0)
    # the three bars A_i–B_i are parallel in the file (built here)
    bars = [joint(m, f"B{i}").point - joint(m, f"A{i}").point for i in (1, 2, 3)]
    assert all(abs(bars[0][0] * b[1] - bars[0][1] * b[0]) < 1e-12 for b in bars)
    assert "A1–B1" in c.text
    p = joint(m, "B3").point
    assert moved("double_parallelogram", "B3", point=p[:2] + [0.02, 0]).mobility == 0


def test_spherical_four_bar_concurrent_axes():
    c = only(geometric_conditions(catalog("spherical_4r")), "concurrent")
    assert set(c.members) == {"J1", "J2", "J3", "J4"}
    # every point of the file is the centre: a tilt about it keeps the axes concurrent
    assert {p.kind for p in c.perturbations} == {"shift"} and c.order == 1


@pytest.mark.parametrize("name", ["delta", "spatial_4r_generic", "rssr", "four_bar_planar", "stewart_gough_6ups"])
def test_exactly_constrained_or_counted_give_no_conditions(name):
    m = catalog(name)
    r = analyze(m)
    # nothing beyond the count depends on geometry: no dependency, or (spatial 4R) the mobility
    # is 0 and stays 0
    assert r.dependent == 0 or r.mobility == 0
    assert geometric_conditions(m, r) == ()


# -- built here ---------------------------------------------------------------------------

def _revolute(name, a, b, point, axis):
    return {"name": name, "type": "R", "bodies": [a, b], "point": [float(x) for x in point],
            "axis": [float(x) for x in axis]}


def test_random_loop_with_special_geometry_names_exactly_its_joints():
    """A planar four-bar written in space (four parallel hinges, random points and
    direction) with a generic 7R loop hung from its coupler: the condition is on
    the four hinges only."""
    rng = np.random.default_rng(7)
    d = rng.normal(size=3)
    bodies = ["ground", "crank", "coupler", "rocker"] + [f"c{i}" for i in range(1, 7)]
    chain = ["ground", "crank", "coupler", "rocker", "ground"]
    joints = [_revolute(f"P{i + 1}", chain[i], chain[i + 1], rng.normal(size=3) * 2, d) for i in range(4)]
    seven = ["coupler"] + [f"c{i}" for i in range(1, 7)] + ["ground"]
    joints += [_revolute(f"G{i + 1}", seven[i], seven[i + 1], rng.normal(size=3) * 2, rng.normal(size=3))
               for i in range(7)]
    m = loads_model(yaml.safe_dump({"bodies": bodies, "joints": joints}))
    r = analyze(m)
    assert (r.count, r.dependent, r.mobility) == (-1, 3, 2)
    conds = geometric_conditions(m, r)
    assert len(conds) == 1
    assert set(conds[0].members) == {"P1", "P2", "P3", "P4"} and conds[0].kind == "parallel"
    assert conds[0].mobility == (2, 1)


@SET
@given(st.integers(4, 6), st.integers(0, 2 ** 31 - 1))
def test_planar_loops_written_in_space_every_axis_in_a_parallel_condition(n, seed):
    rng = np.random.default_rng(seed)
    d = rng.normal(size=3)
    d /= np.linalg.norm(d)
    e1 = np.cross(d, rng.normal(size=3))
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(d, e1)
    bodies = ["ground"] + [f"b{i}" for i in range(1, n)]
    ring = bodies + ["ground"]
    # points in one plane across d, then each moved along its own axis (which changes nothing)
    pts = [rng.normal() * e1 * 2 + rng.normal() * e2 * 2 + rng.normal() * d for _ in range(n)]
    doc = {"bodies": bodies,
           "joints": [_revolute(f"J{i + 1}", ring[i], ring[i + 1], pts[i], d) for i in range(n)]}
    m = loads_model(yaml.safe_dump(doc))
    r = analyze(m)
    assert r.dependent == 3 and r.mobility == n - 3
    conds = geometric_conditions(m, r, seed=seed)
    par = [c for c in conds if c.kind == "parallel"]
    assert len(par) == 1 and set(par[0].members) == {f"J{i + 1}" for i in range(n)}
    assert {p.kind for p in par[0].perturbations} == {"tilt"}
    assert par[0].mobility == (n - 3, n - 4)


def test_params_that_keep_the_bars_parallel(tmp_path):
    """A double parallelogram written with params: its third crank has an angle of
    its own (th3, equal to th in the file). Changing th or th3 alone turns the bars
    apart and locks it; the lengths and places keep the bars parallel and do not."""
    text = """
params: {L: 1, M: 1.5, g: 2, x: 3.5, th: 0.9, th3: 0.9}
space: planar
bodies: [ground, k1, k2, k3, coupler]
joints:
  - {name: A1, type: R, bodies: [ground, k1], point: [0, 0]}
  - {name: B1, type: R, bodies: [k1, coupler], point: [L*cos(th), L*sin(th)]}
  - {name: A2, type: R, bodies: [ground, k2], point: [g, 0]}
  - {name: B2, type: R, bodies: [k2, coupler], point: [g + L*cos(th), L*sin(th)]}
  - {name: A3, type: R, bodies: [ground, k3], point: [x, 0]}
  - {name: B3, type: R, bodies: [k3, coupler], point: [x + M*cos(th3), M*sin(th3)]}
"""
    f = tmp_path / "three_cranks.yaml"
    f.write_text(text)
    m = load_model(f)
    conds = geometric_conditions(m)
    c = only(conds, "param")
    assert set(c.members) == {"params.th", "params.th3"}
    assert c.mobility == (1, 0)
    # independent: th3 changed in the text, loaded and analysed; M changed, not
    assert analyze(loads_model(text.replace("th3: 0.9", "th3: 0.91"))).mobility == 0
    assert analyze(loads_model(text.replace("M: 1.5", "M: 1.6"))).mobility == 1


def test_perturbed_model_is_the_file_written_with_the_joint_moved():
    """The perturbation is made on the model; the same joint moved in the file and
    loaded gives the same rank (the model stays valid at its configuration)."""
    from mobility.advise import perturb as C

    m = catalog("four_bar_spatial_parallel")
    rng = np.random.default_rng(3)
    j = joint(m, "B")
    (_, tilt), (_, shift) = C.joint_moves(j, rng, False)
    t = tilt(0.01, 1.0)
    assert analyze(C.with_item(m, t)).rank == moved("four_bar_spatial_parallel", "B", axis=t.axis).rank
    s = shift(0.01, 1.0)
    assert analyze(C.with_item(m, s)).rank == moved("four_bar_spatial_parallel", "B", point=s.point).rank


def test_the_answer_does_not_depend_on_the_seed():
    m = catalog("goldberg_5r")
    got = {tuple((c.kind, c.members, c.mobility) for c in geometric_conditions(m, seed=s)) for s in range(3)}
    assert len(got) == 1


def test_json_and_text():
    c = geometric_conditions(catalog("door_two_hinges"))[0]
    assert isinstance(c, Condition)
    d = json.loads(json.dumps(c.to_dict()))
    assert {"kind", "members", "text"} <= set(d)
    assert d["mobility"] == {"before": 1, "after": 0} and d["order"] == 1
    assert d["explains"] and all(p["member"] in ("lower", "upper") for p in d["perturbations"])
    lines = conditions_lines([c])
    assert lines[0].startswith("Geometric conditions") and c.text in lines[1]
    assert conditions_lines([]) == []


def test_contact_normals():
    """A grasp's contacts are perturbed too: the cylinder's four parallel normals
    (its flat end) and the square's opposite midpoint contacts on one line."""
    m = catalog("closure_cylinder_seven_contacts")
    c = only(geometric_conditions(m), "parallel")
    assert set(c.members) == {"c1", "c2", "c3", "c4"} and c.mobility == (1, 0)
    normals = [m.contacts_by_name[n].normal for n in c.members]
    assert all(np.linalg.norm(np.cross(normals[0], x)) < 1e-12 for x in normals)
    assert {p.kind for p in c.perturbations} == {"tilt"}  # moved across the normal, it stays parallel
    sq = catalog("closure_square_face_midpoints")
    pairs = {frozenset(c.members) for c in geometric_conditions(sq) if c.kind == "collinear"}
    assert pairs == {frozenset({"c1", "c3"}), frozenset({"c2", "c4"})}
    for a, b in pairs:
        ca, cb = sq.contacts_by_name[a], sq.contacts_by_name[b]
        d = cb.point - ca.point  # the two points on the line of the normal (built here)
        assert np.linalg.norm(np.cross(d, ca.normal)) < 1e-12


def test_two_balls_making_one_hinge():
    """MuJoCo's two ``connect`` equalities for a hinge: two balls between the same
    two bodies are a revolute wherever they are, so moving one is no condition on
    a door; in a four-bar it tilts the hinge line, and the balls join the parallel
    axes' condition."""
    from pathlib import Path

    data = Path(__file__).parent / "data" / "models"
    door = load_model(data / "door_two_connects.xml")
    r = analyze(door)
    assert r.dependent == 1 and r.mobility == 1
    assert geometric_conditions(door, r) == ()
    # a ball moved, re-analysed here: still the door's one hinge
    top = door.joints_by_name["top"]
    from dataclasses import replace
    shifted = replace(top, point=top.point + [0.05, -0.02, 0.01])
    again = analyze(replace(door, joints=tuple(shifted if j.name == "top" else j for j in door.joints)))
    assert again.mobility == 1
    m = load_model(data / "four_bar_connect.xml")
    c = only(geometric_conditions(m), "parallel")
    assert set(c.members) == {"A", "B", "D", "C_front", "C_back"} and c.mobility == (1, 0)
    assert {p.kind for p in c.perturbations if p.member.startswith("C_")} == {"move"}


@pytest.mark.parametrize("k", [1, 2, 3])
def test_order_fit_on_a_power_law(k):
    """The order is the power of ε: σ = c εᵏ at the steps of the fit gives k."""
    from mobility.advise.conditions import EPSILON, ORDER_STEPS, _order

    order, slope = _order([0.37 * (EPSILON * f) ** k for f in ORDER_STEPS])
    assert order == k and slope == pytest.approx(k)
    assert _order([1e-3, 1e-3 * 0.5 ** 1.5, 1e-3 * 0.25 ** 1.5])[0] is None  # between orders: not said


def test_every_catalog_file_gives_json_conditions_on_its_own_items():
    from mobility.check import catalog_files

    for path in catalog_files():
        m = load_model(path)
        r = analyze(m)
        conds = geometric_conditions(m, r)
        assert not conds or r.dependent > 0, path.name
        names = {j.name for j in m.joints} | {c.name for c in m.contacts}
        for c in conds:
            d = json.loads(json.dumps(c.to_dict()))
            assert set(d["members"]) <= names and d["members"], path.name
            assert c.mobility[1] < c.mobility[0] == r.mobility and c.rank[1] > c.rank[0] == r.rank


# -- DH values ----------------------------------------------------------------------------

FOUR = [(0.0, 0.0), (1.0, 0.0), (1.5, 1.0), (0.0, 1.2)]


def held_four_bar(tmp_path):
    """A planar four-bar as one held standard-DH chain: row i runs from the pivot
    V(i-1) to V(i) (a = the side, joint value = the turn between sides), the
    fourth link welded to ground where it is."""
    rows, before = [], 0.0
    for i in range(4):
        (x0, y0), (x1, y1) = FOUR[i], FOUR[(i + 1) % 4]
        phi = math.atan2(y1 - y0, x1 - x0)
        rows.append({"type": "R", "a": math.hypot(x1 - x0, y1 - y0), "alpha": 0, "d": 0, "q": phi - before})
        before = phi
    doc = {"name": "held four-bar", "chains": [{"name": "arm", "rows": rows}], "hold": ["arm"]}
    f = tmp_path / "four_dh.yaml"
    f.write_text(yaml.safe_dump(doc))
    return f, doc


def dh_axes(rows):
    """The joint axes z0..z3 of a standard DH chain, by the closed form
    T_i = Rz(θ+q) Tz(d) Tx(a) Rx(α) (joint i about z_{i-1})."""
    T, axes = np.eye(4), []
    for r in rows:
        axes.append(T[:3, 2].copy())
        t, al = r.get("theta", 0) + r["q"], r["alpha"]
        ct, st_, ca, sa = math.cos(t), math.sin(t), math.cos(al), math.sin(al)
        T = T @ np.array([[ct, -st_ * ca, st_ * sa, r["a"] * ct], [st_, ct * ca, -ct * sa, r["a"] * st_],
                          [0, sa, ca, r["d"]], [0, 0, 0, 1]])
    return axes


def test_dh_values_the_mobility_needs_are_the_twists_of_the_loop(tmp_path):
    """Only the twists α1..α3 keep the four hinge axes parallel (the axes computed
    here from the DH closed form with each value changed): those are the DH
    values named; lengths, offsets, angles and the welded fourth row's values are
    not."""
    f, doc = held_four_bar(tmp_path)
    m = load_model(f)
    assert analyze(m).mobility == 1
    cs = [c for c in geometric_conditions(m) if c.kind == "dh"]
    assert len(cs) == 1
    want = set()
    for i in range(4):
        for key in ("a", "alpha", "d", "theta"):
            rows = copy.deepcopy(doc["chains"][0]["rows"])
            rows[i][key] = rows[i].get(key, 0) + 0.01
            axes = dh_axes(rows)
            if any(np.linalg.norm(np.cross(axes[0], z)) > 1e-9 for z in axes[1:]):
                want.add(f"arm_J{i + 1}.{key}")
    assert want == {"arm_J1.alpha", "arm_J2.alpha", "arm_J3.alpha"}
    assert set(cs[0].members) == want
    assert cs[0].mobility == (1, 0) and "DH values" in cs[0].text
    # independent: one named value changed in the file and loaded locks it, one not named does not
    for key, value, mob in (("alpha", 0.01, 0), ("a", doc["chains"][0]["rows"][1]["a"] + 0.01, 1)):
        moved_doc = copy.deepcopy(doc)
        moved_doc["chains"][0]["rows"][1][key] = value
        g = tmp_path / f"moved_{key}.yaml"
        g.write_text(yaml.safe_dump(moved_doc))
        assert analyze(load_model(g)).mobility == mob


def test_dh_files_with_closures_are_not_perturbed_by_row():
    from pathlib import Path

    m = load_model(Path(__file__).parent / "data" / "models" / "four_bar_dh.yaml")
    assert all(c.kind != "dh" for c in geometric_conditions(m))


@pytest.mark.parametrize("name", ["four_bar_spatial_parallel", "bennett", "sarrus", "door_two_hinges",
                                  "closure_cylinder_seven_contacts", "double_parallelogram", "goldberg_5r"])
def test_the_block_rank_update_is_the_whole_analysis(name):
    """Each perturbation's rank rise from the moved rows alone (against the null
    space of the block's other rows) is the rise a whole re-analysis of the moved
    model finds, for every joint and contact and every kind of move."""
    from mobility.advise import conditions as C
    from mobility.advise.perturb import contact_moves, joint_moves, with_item

    m = catalog(name)
    before = analyze(m)
    base = C._Base(m, before)
    where = {base.sources[i]: k for k in base.deficient() for i in base.blocks[k].rows}
    rng = np.random.default_rng(5)
    items = [(j, joint_moves(j, rng, m.planar)) for j in m.joints if j.name in where]
    items += [(c, contact_moves(c, rng, m.planar)) for c in m.contacts if c.name in where]
    tried = 0
    for x, moves in items:
        for _, move in moves:
            for eps in (1e-2, 1e-3):
                moved = with_item(m, move(eps, base.scale[1]))
                rise, sigma = base.change(moved, (where[x.name],), x.name)
                assert rise == analyze(moved).rank - before.rank
                assert rise == 0 or sigma > 0  # a rise has its new singular value
                tried += 1
    assert tried >= 4
