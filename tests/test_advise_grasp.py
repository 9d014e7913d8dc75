"""Grasp advice (mobility.advise.grasp_advice): contacts that may go with closure
kept, and one added contact that closes an open grasp.

Every verdict here is checked against an LP written in the test from the
geometry (contact wrenches [n; p × n] built by hand, scipy's linprog), never
against the advisor's own output: form closure is rank G_n = d and a strictly
positive λ with G_n λ = 0 (Prattichizzo & Trinkle, Springer Handbook of
Robotics, §28.4); planar frictional closure uses the two edges n ± μ t of each
cone; spatial hard fingers an inscribed 64-edge cone (sufficient for the exact
cone).
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from scipy.optimize import linprog

from mobility.advise.grasp_advice import closing_contacts, closing_text, removable_contacts, removal_text
from mobility.check import catalog_path
from mobility.format import load_model

# The cube [-1, 1]^3 of closure_cube_seven_contacts.yaml: seven frictionless contacts (point, inward normal).
CUBE7 = [((-1, .5, .5), (1, 0, 0)), ((1, -.5, -.5), (-1, 0, 0)), ((.5, -1, .5), (0, 1, 0)),
         ((-.5, 1, -.5), (0, -1, 0)), ((.5, .5, -1), (0, 0, 1)), ((-.5, 0, 1), (0, 0, -1)),
         ((-.5, .5, -1), (0, 0, 1))]


def wrench(p, f, planar=False):
    """The wrench of force f at point p about the origin: [f; p × f] (planar [fx, fy, (p × f)_z])."""
    p3 = np.r_[np.asarray(p, float), np.zeros(3 - len(p))]
    f3 = np.r_[np.asarray(f, float), np.zeros(3 - len(f))]
    w = np.r_[f3, np.cross(p3, f3)]
    return w[[0, 1, 5]] if planar else w


def positively_spanning(W) -> bool:
    """rank W = d and W α = 0 for some α > 0 (every column strictly positive): the
    columns positively span the wrench space."""
    W = np.asarray(W, float)
    d, k = W.shape
    if np.linalg.matrix_rank(W, tol=1e-9) < d:
        return False
    # max t  s.t.  W α = 0, α_i ≥ t, Σ α = 1, t ≤ 1
    c = np.r_[np.zeros(k), -1.0]
    A_ub = np.hstack([-np.eye(k), np.ones((k, 1))])
    A_eq = np.vstack([np.hstack([W, np.zeros((d, 1))]), np.r_[np.ones(k), 0.0]])
    res = linprog(c, A_ub=A_ub, b_ub=np.zeros(k), A_eq=A_eq, b_eq=np.r_[np.zeros(d), 1.0],
                  bounds=[(0, None)] * k + [(None, 1)], method="highs")
    return res.status == 0 and -res.fun > 1e-9


def form_closed(contacts, planar=False) -> bool:
    return positively_spanning(np.column_stack([wrench(p, n, planar) for p, n in contacts]))


def tangents(n):
    n = np.asarray(n, float)
    e = np.eye(3)[int(np.argmin(np.abs(n)))]
    t = np.cross(n, e)
    t /= np.linalg.norm(t)
    return t, np.cross(n, t)


def hard_closed(contacts, mu, planar=False, edges=64) -> bool:
    """Frictional form closure of hard fingers with polyhedral cones: planar the two
    edges n ± μ t (exact), spatial ``edges`` edges inscribed in the circular cone."""
    cols = []
    for p, n in contacts:
        n = np.asarray(n, float)
        if planar:
            t = np.array([-n[1], n[0]])
            cols += [wrench(p, n + mu * t, True), wrench(p, n - mu * t, True)]
        else:
            t, o = tangents(n)
            cols += [wrench(p, n + mu * (math.cos(a) * t + math.sin(a) * o))
                     for a in 2 * np.pi * np.arange(edges) / edges]
    return positively_spanning(np.column_stack(cols))


def write(tmp_path, name, doc) -> str:
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return str(path)


def cube_file(tmp_path, contacts, name="cube"):
    return write(tmp_path, name, {
        "name": name, "bodies": ["ground", {"name": "cube", "origin": [0, 0, 0], "shape": {"box": [2, 2, 2]}}],
        "contacts": [{"name": f"c{i + 1}", "model": "frictionless", "bodies": ["ground", "cube"],
                      "point": list(map(float, p)), "normal": list(map(float, n))}
                     for i, (p, n) in enumerate(contacts)],
        "object": "cube"})


# --------------------------------------------------------------------------- removal

def test_cube_eight_contacts_which_may_go(tmp_path):
    # the seven of the catalog cube plus an eighth on the top face
    contacts = CUBE7 + [((.5, -.5, 1), (0, 0, -1))]
    names = [f"c{i + 1}" for i in range(8)]
    assert form_closed(contacts)
    expected = tuple(nm for i, nm in enumerate(names) if form_closed(contacts[:i] + contacts[i + 1:]))
    assert 0 < len(expected) < 8  # the construction has both kinds
    adv = removable_contacts(cube_file(tmp_path, contacts))
    assert adv.closure == "form"
    assert adv.removable == expected
    assert not adv.already_minimal
    # the minimal subset: closed, and no contact of it can go (independent LP); 7 = d + 1 is the fewest
    sub = [contacts[names.index(nm)] for nm in adv.minimal]
    assert len(sub) == 7 and form_closed(sub)
    assert not any(form_closed(sub[:i] + sub[i + 1:]) for i in range(len(sub)))
    assert all(not r.closed for r in adv.minimality) and len(adv.minimality) == 7
    d = json.loads(json.dumps(adv.to_dict(), allow_nan=False))
    assert d["removable"] == list(expected) and d["minimal_subset"] == list(adv.minimal)
    text = removal_text(adv)
    assert all(f"{nm}: may go" in text for nm in expected)


def test_cube_seven_is_already_minimal():
    # seven frictionless contacts are the fewest that form close a body in space
    # (n_c >= d + 1 = 7, Handbook §28.4): none may go; the LP agrees for each six
    assert not any(form_closed(CUBE7[:i] + CUBE7[i + 1:]) for i in range(7))
    adv = removable_contacts(catalog_path("closure_cube_seven_contacts"))
    assert adv.closure == "form" and adv.removable == () and adv.already_minimal
    assert adv.minimal == tuple(f"c{i + 1}" for i in range(7))
    assert "already minimal" in adv.note and "already minimal" in str(adv)


def test_square_crossed_couples_is_already_minimal():
    # planar: four frictionless contacts are the fewest (d + 1 = 4)
    adv = removable_contacts(catalog_path("closure_square_crossed_couples"))
    assert adv.closure == "form" and adv.already_minimal and len(adv.minimal) == 4


def test_open_grasp_has_nothing_to_remove():
    adv = removable_contacts(catalog_path("closure_cube_six_contacts"))
    assert adv.closure is None and adv.removable == () and "not closed" in adv.note


def test_force_closed_disk_two_jaws_needs_both():
    # two contacts of a planar grasp: without one, a single contact cannot close (rank G <= 2 < 3)
    adv = removable_contacts(catalog_path("closure_disk_two_fingers_above_threshold"))
    assert adv.closure == "force" and adv.already_minimal


# --------------------------------------------------------------------------- closing

def on_box_surface(p, n, half):
    """p on the surface of the box [-half, half] and n the inward normal of its face."""
    p, n = np.asarray(p, float), np.asarray(n, float)
    k = int(np.argmax(np.abs(p) / half))
    return (abs(abs(p[k]) - half[k]) < 1e-12 and np.all(np.abs(p) <= half + 1e-12)
            and np.allclose(n, -np.sign(p[k]) * np.eye(len(p))[k]))


def test_cube_six_contacts_one_more_closes(tmp_path):
    six = CUBE7[:6]
    assert not form_closed(six)
    adv = closing_contacts(catalog_path("closure_cube_six_contacts"), limit=6)
    assert adv.closure == "form" and 1 <= len(adv) <= 6
    eps = [p.epsilon for p in adv]
    assert eps == sorted(eps, reverse=True) and eps[-1] > 0
    for p in adv:
        assert on_box_surface(p.point, p.normal, np.ones(3))
        assert p.model == "frictionless" and p.hand == "ground"
        assert form_closed(six + [(p.point, p.normal)]), p
        assert p.check.form
    d = json.loads(json.dumps(adv.to_dict(), allow_nan=False))
    assert d["proposals"][0]["bodies"] == ["ground", "cube"] and d["closed"] is False
    assert closing_text(adv).count("verified form closure") == len(adv)


def test_cube_five_contacts_needs_two(tmp_path):
    adv = closing_contacts(cube_file(tmp_path, CUBE7[:5], "cube5"))
    assert len(adv) == 0 and adv.more_needed == 2
    assert "at least 2 more" in adv.note


def square_file(tmp_path, contacts, name):
    return write(tmp_path, name, {
        "name": name, "space": "planar",
        "bodies": ["ground", {"name": "square", "origin": [0, 0], "shape": {"box": [2, 2, 1]}}],
        "contacts": [{"name": f"c{i + 1}", "model": "frictionless", "bodies": ["ground", "square"],
                      "point": list(map(float, p)), "normal": list(map(float, n))}
                     for i, (p, n) in enumerate(contacts)],
        "object": "square"})


SQUARE3 = [((1, .5), (-1, 0)), ((.5, 1), (0, -1)), ((-1, -.5), (1, 0))]  # crossed couples without c4


def test_square_three_contacts_fourth_closes(tmp_path):
    assert not form_closed(SQUARE3, planar=True)
    assert form_closed(SQUARE3 + [((-.5, -1), (0, 1))], planar=True)  # the catalog's c4: one exists
    adv = closing_contacts(square_file(tmp_path, SQUARE3, "square3"), limit=8)
    assert adv.closure == "form" and len(adv) >= 1
    for p in adv:
        assert len(p.point) == 2 and on_box_surface(p.point, p.normal, np.ones(2))
        assert form_closed(SQUARE3 + [(p.point, p.normal)], planar=True), p


def test_square_two_contacts_needs_two_more(tmp_path):
    adv = closing_contacts(square_file(tmp_path, SQUARE3[:2], "square2"))
    assert len(adv) == 0 and adv.more_needed == 2


def test_disk_two_fingers_below_threshold(tmp_path):
    # the catalog disk with a shape (a cylinder whose section is the unit circle):
    # mu = 0.74 < tan(phi) = 3/4, not closed (Nguyen 1988); a ground contact closes it.
    # Force closure is out of reach: 3 contacts x 2 components - 3 = 3 internal forces
    # for the 2 slides, so N(G) ∩ N(J^T) ≠ 0 (checked below from G and J built here).
    doc = yaml.safe_load(open(catalog_path("closure_disk_two_fingers_below_threshold"), encoding="utf-8"))
    doc.pop("expect")
    doc["bodies"][-1]["shape"] = {"cylinder": {"radius": 1, "length": 1}}
    path = write(tmp_path, "disk", doc)
    mu = 0.74
    jaws = [((.8, .6), (-.8, -.6)), ((-.8, .6), (.8, -.6))]
    assert not hard_closed(jaws, mu, planar=True)
    assert hard_closed(jaws + [((0, -1), (0, 1))], mu, planar=True)  # a support below: one exists
    adv = closing_contacts(path, limit=4)
    assert adv.closure == "frictional_form" and len(adv) >= 1
    assert "force closure is out of reach" in adv.note
    for p in adv:
        pt, n = np.asarray(p.point), np.asarray(p.normal)
        assert abs(np.linalg.norm(pt) - 1) < 1e-12 and np.allclose(n, -pt)
        assert p.model == "hard_finger" and p.friction == mu
        contacts = jaws + [(p.point, p.normal)]
        assert hard_closed(contacts, mu, planar=True), p
        # N(G) ∩ N(J^T): G columns (n, t) per contact, J rows the jaws' slides along x
        G = np.column_stack([wrench(c, v, True) for c, nn in contacts
                             for v in (np.asarray(nn, float), np.array([-nn[1], nn[0]]))])
        J = np.zeros((6, 2))
        for i, (c, nn) in enumerate(jaws):
            J[2 * i, i], J[2 * i + 1, i] = np.dot(nn, [1, 0]), np.dot([-nn[1], nn[0]], [1, 0])
        assert np.linalg.matrix_rank(np.vstack([G, J.T]), tol=1e-9) < 6
        assert p.check.frictional_form and not p.check.force


def test_sphere_two_hard_fingers_third_closes():
    mu = 0.5
    two = [((1, 0, 0), (-1, 0, 0)), ((-1, 0, 0), (1, 0, 0))]
    assert not hard_closed(two, mu)   # the rotation about the x axis is free
    adv = closing_contacts(catalog_path("closure_sphere_two_hard_fingers"), limit=3)
    assert adv.closure == "frictional_form" and len(adv) >= 1
    for p in adv:
        pt = np.asarray(p.point)
        assert abs(np.linalg.norm(pt) - 1) < 1e-12 and np.allclose(p.normal, -pt)
        assert hard_closed(two + [(p.point, p.normal)], mu), p


def test_no_shape_says_so():
    adv = closing_contacts(catalog_path("closure_square_face_midpoints"))
    assert len(adv) == 0 and "has no shape" in adv.note and "has no shape" in str(adv)


def test_body_of_revolution_frictionless_says_so():
    # every normal of a cylinder meets its axis (or is parallel to it): no frictionless
    # contact resists the turn about the axis; the file's contacts do not either
    for p, n in [((0.5, 0, 1), (0, 0, -1)), ((-0.6, 0.8, 0), (0.6, -0.8, 0))]:
        assert abs(np.cross(p, n)[2]) < 1e-12
    adv = closing_contacts(catalog_path("closure_cylinder_seven_contacts"))
    assert len(adv) == 0 and "body of revolution" in adv.note


def test_already_closed_says_so():
    adv = closing_contacts(catalog_path("closure_cube_seven_contacts"))
    assert len(adv) == 0 and "already" in adv.note


# --------------------------------------------------------------------------- every catalog grasp

def _catalog_grasps():
    from mobility.check import catalog_files
    return [f.stem for f in catalog_files() if load_model(f).object is not None]


@pytest.mark.parametrize("name", _catalog_grasps())
def test_catalog_grasp_advice_is_verified(name):
    m = load_model(catalog_path(name))
    rem = removable_contacts(m)
    close = closing_contacts(m)
    json.dumps(rem.to_dict(), allow_nan=False)
    json.dumps(close.to_dict(), allow_nan=False)
    assert removal_text(rem) and closing_text(close)
    if rem.closure is not None:
        assert rem.minimal_check is not None and rem.minimal_check.closed(rem.closure)
        assert set(rem.minimal) <= {c.name for c in m.contacts}
        for r in rem.singles:
            assert r.closed == r.check.closed(rem.closure)
            assert r.contact not in r.check.contacts
    for p in close:
        assert p.check.closed(close.closure) and p.name in p.check.contacts
        assert abs(np.linalg.norm(p.normal) - 1) < 1e-9


# --------------------------------------------------------------------------- candidate points

def _posed(shape, planar=False):
    from mobility.format import loads_model
    pose = "{position: [0.3, -0.2], rotation: [[0.6, -0.8], [0.8, 0.6]]}" if planar else \
        "{position: [0.3, -0.2, 0.5], rpy: [0.4, -0.3, 1.1]}"
    m = loads_model(f"space: {'planar' if planar else 'spatial'}\n"
                    f"bodies: [ground, {{name: b, shape: {shape}, pose: {pose}}}]\n")
    return m.body("b")


@pytest.mark.parametrize("shape, planar", [
    ("{box: [2, 1, 0.5]}", False), ("{sphere: 0.7}", False), ("{cylinder: {radius: 0.5, length: 2}}", False),
    ("{capsule: {radius: 0.4, length: 1}}", False), ("{box: [2, 1, 0.5]}", True), ("{sphere: 0.7}", True),
    ("{cylinder: {radius: 0.5, length: 2}}", True)])
def test_surface_points_lie_on_the_shape_with_inward_normals(shape, planar):
    # the body frame: x_local = R^T (x - p); each shape's implicit surface and gradient written here
    from mobility.advise.surface import surface_candidates
    body = _posed(shape, planar)
    pts, nrm, note = surface_candidates(body, planar)
    assert len(pts) >= 12 and note == ""
    R, p = body.pose.R, body.pose.p
    kind = body.shape.kind
    for x, n in zip(pts, nrm):
        xl, nl = R.T @ (x - p), R.T @ n
        if planar:
            assert abs(x[2]) < 1e-12 and abs(n[2]) < 1e-12
        if kind == "box":
            h = np.array(body.shape.params) / 2
            k = int(np.argmax(np.abs(xl) / h))
            assert abs(abs(xl[k]) - h[k]) < 1e-9 and np.all(np.abs(xl) < h + 1e-9)
            assert np.allclose(nl, -np.sign(xl[k]) * np.eye(3)[k])
            assert np.all(np.delete(np.abs(xl) / h, k) < 1 - 1e-9)   # off the edges
        elif kind == "sphere":
            assert abs(np.linalg.norm(xl) - body.shape.params[0]) < 1e-9 and np.allclose(nl, -xl / np.linalg.norm(xl))
        elif kind == "cylinder":
            r, half = body.shape.params[0], body.shape.params[1] / 2
            rho = np.hypot(xl[0], xl[1])
            if abs(abs(xl[2]) - half) < 1e-9:       # a cap, off its rim
                assert rho < r - 1e-9 and np.allclose(nl, [0, 0, -np.sign(xl[2])])
            else:                                   # the side, off the rims
                assert abs(rho - r) < 1e-9 and abs(xl[2]) < half - 1e-9
                assert np.allclose(nl, -np.r_[xl[:2], 0] / rho)
        else:  # capsule: at distance r from the axis segment, normal towards its nearest point
            r, half = body.shape.params[0], body.shape.params[1] / 2
            q = np.array([0, 0, np.clip(xl[2], -half, half)])
            assert abs(np.linalg.norm(xl - q) - r) < 1e-9 and np.allclose(nl, (q - xl) / r)


def test_mesh_cube_on_table_proposals_on_its_faces():
    # the catalog's mesh cube [-1/2, 1/2]^3 turned 30 degrees about z and lifted by 1/2, on a table
    # held by one detected contact (a face: its four corners); a clamp from above closes it
    adv = closing_contacts(catalog_path("geo_mesh_cube_on_table"))
    assert adv.closure == "frictional_form" and len(adv) >= 1
    c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    for p in adv:
        xl, nl = R.T @ (np.asarray(p.point) - [0, 0, 0.5]), R.T @ np.asarray(p.normal)
        assert on_box_surface(xl, nl, np.full(3, 0.5)), p
    from mobility.advise.surface import surface_candidates
    pts, nrm, _ = surface_candidates(load_model(catalog_path("geo_mesh_cube_on_table")).body("cube"), False)
    assert len(pts) == 48   # 12 triangles, four points each
    for x, n in zip(pts, nrm):
        assert on_box_surface(R.T @ (x - [0, 0, 0.5]), R.T @ n, np.full(3, 0.5))


def test_hand_closed_by_close_gets_a_note():
    # its contacts come from closing the hand: they cannot be removed or added in the file
    from pathlib import Path
    path = Path(__file__).parent / "data" / "models" / "three_finger_close.yaml"
    adv = removable_contacts(path)
    assert adv.singles == () and "close:" in adv.note
    json.dumps(adv.to_dict(), allow_nan=False)


def test_model_without_a_file_is_refused():
    from mobility.errors import ArgumentError
    from mobility.format import loads_model
    text = open(catalog_path("closure_cube_seven_contacts"), encoding="utf-8").read()
    with pytest.raises(ArgumentError, match="loaded from a file"):
        removable_contacts(loads_model(text))
    with pytest.raises(ArgumentError, match="grasp file"):
        closing_contacts(catalog_path("four_bar_spatial_parallel"))


def test_relax_names_the_grasps_internal_force_not_a_fault():
    """The cube's dependent equation is its internal force: the null space of the
    grasp matrix built here has dimension 1 with every contact carrying it (a
    strictly positive squeeze), and relax says so and points to the contact
    blocks instead of proposing a change."""
    from mobility.advise.advice import advise

    G = np.column_stack([wrench(p, n) for p, n in CUBE7])
    _, s, vt = np.linalg.svd(G)
    null = vt[int(np.sum(s > 1e-9 * s[0])):]
    assert null.shape[0] == 1 and (np.all(null[0] > 1e-9) or np.all(null[0] < -1e-9))
    a = advise(catalog_path("closure_cube_seven_contacts"))
    assert a.dependent == null.shape[0] and a.advice == []
    reason = a.relaxation.reason
    assert "internal force" in reason and "not a design fault" in reason
    assert "removable_contacts" in reason and "closing_contacts" in reason
    assert "passes through no freedom" not in reason
    assert all(f"c{k}" in reason for k in range(1, 8))


def test_relax_says_which_squeeze_no_substitution_frees():
    """Two soft fingers pinching a sphere at (±1, 0, 0): 2 dependent equations (the normal
    squeeze and the pair of torsions about the normal). Each soft finger may become a hard
    finger (adds the spin about its normal through its point) or frictionless (that spin and
    the two slides across the normal): the squeeze along the line c1-c2 does no work on any
    of those twists (checked here from the contact points and normals), so it is the part no
    substitution frees, and the reason says it is among the 2, carried by c1 and c2. A grasp
    whose contacts come from shapes offers no substitution at all: its reason lists every
    contact carrying a dependent equation, with no such part."""
    from mobility.advise.advice import advise

    p = {"c1": np.array([1.0, 0, 0]), "c2": np.array([-1.0, 0, 0])}
    n = {"c1": np.array([-1.0, 0, 0]), "c2": np.array([1.0, 0, 0])}
    f = {c: n[c] for c in p}  # the squeeze: each finger pushes along its normal
    assert np.allclose(sum(f.values()), 0) and np.allclose(sum(np.cross(p[c], f[c]) for c in p), 0)
    for c in p:
        t, o = np.array([0, 1.0, 0]), np.array([0, 0, 1.0])  # across the normal x
        twists = [(np.cross(p[c], n[c]), n[c]), (t, np.zeros(3)), (o, np.zeros(3))]  # (v at origin, ω)
        # power of a force f through p on a twist (v0, ω): f · (v0 + ω × p)
        assert all(abs(f[c] @ (v + np.cross(w, p[c]))) < 1e-12 for v, w in twists)
    reason = advise(catalog_path("closure_sphere_two_soft_fingers")).relaxation.reason
    assert reason.startswith("the 2 dependent equations, among them a squeeze carried by c2 and c1 that no "
                             "substitution frees, are the grasp's internal forces")
    v_block = advise(catalog_path("geo_sphere_v_block")).relaxation.reason
    assert v_block.startswith("the dependent equation through the contacts c1#2 and c1#1 is the grasp's internal force")
    assert "no substitution frees" not in v_block
