"""Grasp matrices against independent answers: the notes' examples worked by
hand, rigid-body velocities of the contact points, finite differences of the
hand's motion (own Rodrigues formula), the mobility count, refusals, and the
vectorised batch."""
import json

import networkx as nx
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from mechgen import joint_dict, random_rotation, rigid_move
from mobility.check import catalog_path
from mobility.contact_models import contact_wrenches
from mobility.errors import InputError
from mobility.format import load_model, loads_model
from mobility.grasp import analyze_grasp, grasp_classes, grasp_matrices, grasp_matrix_batch
from mobility.linalg import numeric_rank
from mobility.mechanism.analysis import analyze
from mobility.screws import perpendiculars

seeds = st.integers(0, 2**32 - 1)
SET = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SPATIAL_TYPES = ["R", "P", "H", "C", "U", "S", "E"]


def model_of(doc):
    return loads_model(json.dumps(doc))


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def frame_of(n, rng):
    """A random right-handed contact frame with first column n."""
    n = unit(n)
    t = unit(np.cross(n, rng.normal(size=3)))
    return np.column_stack([n, t, np.cross(n, t)])


def random_hand(rng, n_bodies=None, types=SPATIAL_TYPES, n_contacts=None, frames=True):
    """A random tree-structured hand and an object: each hand body hangs from
    an earlier one (or ground) by a random joint, listed either way round;
    some joints fixed or locked; contacts on random hand bodies (or ground)."""
    n_bodies = n_bodies or int(rng.integers(1, 6))
    bodies = ["ground"] + [f"h{i}" for i in range(1, n_bodies + 1)]
    joints = []
    for i in range(1, n_bodies + 1):
        up = bodies[int(rng.integers(0, i))]
        pair = (up, bodies[i]) if rng.random() < 0.6 else (bodies[i], up)
        roll = rng.random()
        if roll < 0.1:
            joints.append({"name": f"F{i}", "type": "F", "bodies": list(pair)})
            continue
        t = types[int(rng.integers(len(types)))]
        j = joint_dict(f"{t}{i}", t, pair[0], pair[1], rng)
        if roll < 0.2:
            j["locked"] = True
        joints.append(j)
    origin = rng.normal(size=3)
    contacts = []
    for k in range(n_contacts or int(rng.integers(1, 5))):
        hand = bodies[int(rng.integers(0, len(bodies)))] if rng.random() < 0.85 else "ground"
        c = {"name": f"c{k + 1}", "model": ["frictionless", "hard_finger", "soft_finger"][int(rng.integers(3))],
             "bodies": [hand, "obj"], "point": [float(x) for x in rng.normal(size=3) * 1.5]}
        n = rng.normal(size=3)
        if frames:
            c["frame"] = [[float(x) for x in row] for row in frame_of(n, rng)]
        else:
            c["normal"] = [float(x) for x in n]
        contacts.append(c)
    return {"bodies": bodies + [{"name": "obj", "origin": [float(x) for x in origin]}],
            "joints": joints, "contacts": contacts, "object": "obj"}


# -- the notes' examples, by hand ----------------------------------------------------

NOTES_R = np.array([[-0.8, -0.6, 0], [0.6, -0.8, 0], [0, 0, 1]])
# G~_i^T of the notes' example, rows worked by hand from R_i and r_i = [2 0 0]:
# [n^T (r x n)^T; t^T (r x t)^T; o^T (r x o)^T; 0 n^T; 0 t^T; 0 o^T]
NOTES_GT_T = np.array([
    [-0.8, 0.6, 0, 0, 0, 1.2],
    [-0.6, -0.8, 0, 0, 0, -1.6],
    [0, 0, 1, 0, -2, 0],
    [0, 0, 0, -0.8, 0.6, 0],
    [0, 0, 0, -0.6, -0.8, 0],
    [0, 0, 0, 0, 0, 1],
])


def test_notes_single_contact_example():
    gm = grasp_matrices(load_model(catalog_path("grasp_notes_single_contact")))
    assert np.allclose(gm.G_tilde_T, NOTES_GT_T, atol=1e-12)
    assert np.allclose(gm.G_tilde, NOTES_GT_T.T, atol=1e-12)
    # the expansion of v_t and w_t with v = (vx, vy, 0) and w = (wx, wy, wz)
    v = np.array([0.3, -1.1, 0, 0.7, 0.2, -0.5])
    vt = -0.6 * v[0] - 0.8 * v[1] - 1.6 * v[5]
    wt = -0.6 * v[3] - 0.8 * v[4]
    assert np.isclose((gm.G_tilde_T @ v)[1], vt) and np.isclose((gm.G_tilde_T @ v)[4], wt)
    # the notes' written first row [0.8, 0.6, 0, 0, 0, 1.2] is not the map of this R_i
    assert not np.allclose(gm.G_tilde_T[0], [0.8, 0.6, 0, 0, 0, 1.2])
    # the columns of G~ are the unit contact wrenches (the constraint rows' own formula)
    cols = contact_wrenches(gm.points[0], [gm.frames[0][:, k] for k in range(3)], ref=gm.origin)
    assert np.allclose(gm.G_tilde, np.array(cols).T)


def test_notes_hand_jacobian_example():
    gm = grasp_matrices(load_model(catalog_path("grasp_notes_hand_jacobian")))
    assert gm.joint_labels == ("J1", "J2", "J3")
    assert np.allclose(gm.J_tilde[gm.contact_rows("c1")], 0)
    assert np.allclose(gm.J_tilde[gm.contact_rows("c2")], np.outer([3, 0, 0, 0, 0, 1], [0, 1, 0]))
    assert np.allclose(gm.J_tilde[gm.contact_rows("c3")], np.outer([1, 0, 0, 0, 0, 0], [1, 0, 0]))
    # the physical motion: the finger turning about z through xi2 = (1, -3, 0) moves the fingertip
    # c2 = (1, 0, 0) by z x (0, 3, 0) = (-3, 0, 0), i.e. along n2 = -x into the box
    R2 = gm.frames[1]
    assert np.allclose(R2 @ gm.J_tilde[gm.contact_rows("c2")][:3, 1], [-3, 0, 0])
    # the notes' slip, S(c - xi) z instead of S^T(c - xi) z, gives the opposite world velocity
    assert np.allclose(np.cross([0, 3, 0], [0, 0, 1]), [3, 0, 0])
    cl = grasp_classes(gm)
    assert cl.flags() == {"redundant": True, "indeterminate": False, "graspable": True,
                          "defective": True}
    assert np.allclose(cl.redundant.basis[:, 0], [0, 0, 1])


# -- G~^T against the rigid-body velocity of the contact points -----------------------------

@SET
@given(seed=seeds)
def test_G_tilde_T_is_the_rigid_velocity_in_the_contact_frames(seed):
    rng = np.random.default_rng(seed)
    doc = random_hand(rng, frames=bool(seed % 2))
    gm = grasp_matrices(model_of(doc))
    v, w = rng.normal(size=3), rng.normal(size=3)
    out = gm.G_tilde_T @ np.r_[v, w]
    for i, (c, R) in enumerate(zip(gm.points, gm.frames)):
        vc = v + np.cross(w, c - gm.origin)
        assert np.allclose(out[6 * i:6 * i + 3], R.T @ vc)
        assert np.allclose(out[6 * i + 3:6 * i + 6], R.T @ w)
    assert np.allclose(gm.G, gm.G_tilde @ gm.H.T) and np.allclose(gm.J, gm.H @ gm.J_tilde)


# -- J~ against finite differences -----------------------------------------------------------

def rodrigues(a, angle):
    """Rotation by ``angle`` about the unit axis a."""
    a = unit(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def freedom_motions(j):
    """The joint's freedoms as rigid motions of the child relative to the
    parent, from the file's description: (axis, point, pitch) rotations or
    ("slide", direction) translations, FORMAT.md order."""
    P = j.point if j.point is not None else np.zeros(3)
    if j.type == "revolute":
        return [("turn", j.axis, P, 0.0)]
    if j.type == "prismatic":
        return [("slide", j.axis)]
    if j.type == "helical":
        return [("turn", j.axis, P, j.pitch)]
    if j.type == "cylindrical":
        return [("turn", j.axis, P, 0.0), ("slide", j.axis)]
    if j.type == "universal":
        return [("turn", j.axes[0], P, 0.0), ("turn", j.axes[1], P, 0.0)]
    if j.type == "spherical":
        return [("turn", e, P, 0.0) for e in np.eye(3)]
    if j.type == "planar":
        u, w = (unit(np.array(x, float)) for x in perpendiculars(tuple(j.axis)))
        return [("slide", u), ("slide", w), ("turn", j.axis, P, 0.0)]
    return []


def displaced(motion, eps, x):
    """(position of point x, rotation) after the motion by eps."""
    if motion[0] == "slide":
        return x + eps * unit(motion[1]), np.eye(3)
    _, a, P, h = motion
    Rot = rodrigues(a, eps)
    return P + Rot @ (x - P) + h * eps * unit(a), Rot


def finite_difference_J_tilde(model, eps=1e-6):
    """J~ column by column: move each free joint by ±eps, carrying the bodies
    on its far side from ground, and difference the contact points' positions
    and orientations; express them in the contact frames."""
    g = nx.Graph()
    g.add_nodes_from(b.name for b in model.bodies if b.name != model.object)
    for j in model.joints:
        g.add_edge(j.parent, j.child)
    cols = []
    for j in model.joints:
        if j.locked:
            continue
        h = g.copy()
        h.remove_edge(j.parent, j.child)
        far = nx.node_connected_component(h, j.child)
        sign = 1.0
        if model.ground in far:   # the parent side is the moving one: it moves by the inverse
            far = nx.node_connected_component(h, j.parent)
            sign = -1.0
        for motion in freedom_motions(j):
            col = []
            for c in model.contacts:
                if c.hand in far:
                    (p1, R1), (p0, R0) = (displaced(motion, sign * eps, c.point),
                                          displaced(motion, -sign * eps, c.point))
                    v = (p1 - p0) / (2 * eps)
                    W = (R1 - R0) / (2 * eps)
                    w = np.array([W[2, 1], W[0, 2], W[1, 0]])
                else:
                    v, w = np.zeros(3), np.zeros(3)
                col.append(np.r_[c.frame.T @ v, c.frame.T @ w])
            cols.append(np.concatenate(col))
    return np.array(cols).T.reshape(6 * len(model.contacts), -1)


@SET
@given(seed=seeds)
def test_J_tilde_matches_finite_differences(seed):
    rng = np.random.default_rng(seed)
    model = model_of(random_hand(rng))
    gm = grasp_matrices(model)
    fd = finite_difference_J_tilde(model)
    assert gm.J_tilde.shape == fd.shape
    assert np.allclose(gm.J_tilde, fd, atol=1e-6 * np.abs(fd).max(initial=1.0))


def test_planar_matches_the_spatial_restriction():
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(6, 2))
    doc = {"space": "planar", "bodies": ["ground", "a", "b", {"name": "o", "origin": [0.2, 0.1]}],
           "joints": [{"name": "A", "type": "R", "bodies": ["ground", "a"], "point": pts[0].tolist()},
                      {"name": "B", "type": "P", "bodies": ["b", "a"], "axis": [0.6, 0.8]}],
           "contacts": [{"name": "c1", "model": "hard_finger", "bodies": ["b", "o"], "point": pts[1].tolist(),
                         "normal": [0.28, -0.96]},
                        {"name": "c2", "model": "frictionless", "bodies": ["a", "o"], "point": pts[2].tolist(),
                         "normal": [-1, 0]}],
           "object": "o"}
    planar = grasp_matrices(model_of(doc))
    spatial_doc = json.loads(json.dumps(doc))
    del spatial_doc["space"]
    spatial_doc["bodies"][-1]["origin"] = [0.2, 0.1, 0]
    spatial_doc["joints"][0]["point"] += [0]
    spatial_doc["joints"][0]["axis"] = [0, 0, 1]
    spatial_doc["joints"][1]["axis"] += [0]
    for c in spatial_doc["contacts"]:
        c["point"] += [0]
        n = np.r_[c.pop("normal"), 0]
        c["frame"] = np.column_stack([n, [-n[1], n[0], 0], [0, 0, 1]]).tolist()
    spatial = grasp_matrices(model_of(spatial_doc))
    keep = [0, 1, 5]
    rows = [6 * i + k for i in range(2) for k in keep]
    assert np.allclose(planar.G_tilde, spatial.G_tilde[np.ix_(keep, rows)])
    assert np.allclose(planar.J_tilde, spatial.J_tilde[rows])
    assert planar.component_labels == ("c1.n", "c1.t", "c2.n")
    assert planar.G.shape == (3, 3) and planar.J.shape == (3, 2)
    assert planar.contact_labels == ("c1.n", "c1.t", "c1.wz", "c2.n", "c2.t", "c2.wz")


# -- the mobility count: nullity of [G^T  -J] ------------------------------------------------

@SET
@given(seed=seeds)
def test_nullity_of_G_T_minus_J_is_the_mobility(seed):
    # For a tree-structured hand, the joint rates parametrise the hand's motions one to one,
    # so the motions keeping every contact are exactly the null space of [G^T  -J].
    rng = np.random.default_rng(seed)
    model = model_of(random_hand(rng))
    gm = grasp_matrices(model)
    Gs, Js = gm.dimensionless()
    K = np.hstack([Gs.T, -Js])
    nullity = K.shape[1] - numeric_rank(K).rank
    assert nullity == analyze(model).mobility


# -- rigid motion of the whole grasp ---------------------------------------------------------

@SET
@given(seed=seeds)
def test_rigid_motion_of_the_grasp(seed):
    rng = np.random.default_rng(seed)
    covariant = bool(seed % 2)   # S and E freedoms are about world axes: only J's range is kept
    doc = random_hand(rng, types=["R", "P", "H", "C", "U"] if covariant else SPATIAL_TYPES)
    Q, d = random_rotation(rng), rng.normal(size=3) * 5
    a, b = analyze_grasp(model_of(doc)), analyze_grasp(model_of(rigid_move(doc, Q, d)))
    Ad = np.kron(np.eye(2), Q)   # twists and wrenches at the moved origin rotate with the grasp
    assert np.allclose(b.matrices.G_tilde, Ad @ a.matrices.G_tilde)
    assert np.allclose(b.matrices.G, Ad @ a.matrices.G)
    Ja, Jb = a.matrices.J_tilde, b.matrices.J_tilde
    if covariant:
        assert np.allclose(Ja, Jb)
    else:
        both = numeric_rank(np.hstack([Ja, Jb])).rank
        assert both == numeric_rank(Ja).rank == numeric_rank(Jb).rank
    assert a.classes.flags() == b.classes.flags()
    for ca, cb in zip(a.classes, b.classes):
        assert ca.dimension == cb.dimension


# -- structure: labels, paths, ground contacts, locked joints ---------------------------------

LABELLED = """
bodies: [ground, a, b, c, d, {name: o, origin: [0, 0, 0]}]
object: o
joints:
  - {name: U1, type: U, bodies: [ground, a], point: [2, 0, 0], axes: [[0, 0, 1], [0, 1, 0]]}
  - {name: S2, type: S, bodies: [b, a], point: [2, 0, 1]}
  - {name: K, type: R, bodies: [b, c], point: [2, 1, 1], axis: [1, 0, 0], locked: true}
  - {name: W, type: F, bodies: [c, d]}
  - {name: C3, type: C, bodies: [ground, a], point: [0, 0, 0], axis: [1, 0, 0]}
contacts:
  - {name: c1, bodies: [d, o], point: [1, 0, 0], normal: [-1, 0, 0]}
  - {name: c2, model: pwof, bodies: [ground, o], point: [0, 0, -1], normal: [0, 0, 1]}
"""


def test_refuses_closed_chain_and_names_the_loop():
    with pytest.raises(InputError) as e:
        grasp_matrices(loads_model(LABELLED))
    assert e.value.place == "joints" and "tree-structured hand" in e.value.expected
    assert "U1" in e.value.found and "C3" in e.value.found and "loop" in e.value.found


def test_labels_paths_locked_and_ground_contacts():
    gm = grasp_matrices(loads_model(LABELLED.replace("  - {name: C3, type: C, bodies: [ground, a], "
                                                     "point: [0, 0, 0], axis: [1, 0, 0]}\n", "")))
    assert gm.joint_labels == ("U1.parent", "U1.child", "S2.x", "S2.y", "S2.z")
    assert gm.component_labels == ("c1.n", "c1.t", "c1.o", "c2.n")
    assert gm.paths["c1"] == (("U1", 1), ("S2", -1), ("K", 1), ("W", 1))
    assert gm.paths["c2"] == ()
    assert np.allclose(gm.J_tilde[gm.contact_rows("c2")], 0)
    # the locked hinge and the weld keep c1 rigidly on b: S2 about y through (2, 0, 1) moves
    # c1 = (1, 0, 0) by -(y x (c1 - (2, 0, 1))) (crossed child to parent)
    v = -np.cross([0, 1, 0], np.array([1, 0, 0]) - [2, 0, 1])
    R1 = gm.frames[0]
    assert np.allclose(R1 @ gm.J_tilde[:3, 3], v)


@pytest.mark.parametrize("text, place, words", [
    ("bodies: [ground, o]\ncontacts: [{bodies: [ground, o], point: [0, 0, 0], normal: [0, 0, 1]}]",
     "object", "grasped body"),
    ("bodies: [ground, o]\nobject: o\n", "contacts", "at least one contact"),
    ("bodies: [ground, a, o]\nobject: o\n"
     "joints: [{name: A, type: R, bodies: [a, o], point: [0, 0, 0], axis: [0, 0, 1]}]\n"
     "contacts: [{bodies: [ground, o], point: [0, 0, 0], normal: [0, 0, 1]}]", "joints[0].bodies", "held by contacts"),
    ("bodies: [ground, a, o]\nobject: o\n"
     "contacts: [{bodies: [o, ground], point: [0, 0, 0], normal: [0, 0, 1]}]", "contacts[0].bodies", "the object second"),
    ("bodies: [ground, a, o]\nobject: o\n"
     "contacts: [{bodies: [a, o], point: [0, 0, 0], normal: [0, 0, 1]}]", "bodies[1]", "joined to ground"),
    ("bodies: [ground, a, o]\nobject: o\n"
     "joints: [{name: A, type: R, bodies: [ground, a], point: [0, 0, 0], axis: [0, 0, 1]},\n"
     "         {name: B, type: P, bodies: [a, ground], axis: [0, 0, 1]}]\n"
     "contacts: [{bodies: [a, o], point: [0, 0, 0], normal: [0, 0, 1]}]", "joints", "no closed chain"),
])
def test_refusals(text, place, words):
    with pytest.raises(InputError) as e:
        grasp_matrices(loads_model(text))
    assert e.value.place == place and words in str(e.value)


# -- many grasps at once ----------------------------------------------------------------------

@pytest.mark.parametrize("planar", [False, True])
def test_batch_matches_the_per_grasp_function(planar):
    rng = np.random.default_rng(3)
    k, n_c = 25, 4
    models = ["frictionless", "hard_finger", "soft_finger", "hard_finger"]
    if planar:
        models[2] = "frictionless"
        pts = np.concatenate([rng.normal(size=(k, n_c, 2)), np.zeros((k, n_c, 1))], axis=2)
        ang = rng.uniform(0, 2 * np.pi, size=(k, n_c))
        frames = np.zeros((k, n_c, 3, 3))
        frames[..., 0, 0], frames[..., 1, 0] = np.cos(ang), np.sin(ang)
        frames[..., 0, 1], frames[..., 1, 1] = -np.sin(ang), np.cos(ang)
        frames[..., 2, 2] = 1
        origin = np.array([0.3, -0.2, 0])
    else:
        pts = rng.normal(size=(k, n_c, 3))
        frames = np.array([[frame_of(rng.normal(size=3), rng) for _ in range(n_c)] for _ in range(k)])
        origin = rng.normal(size=3)
    batch = grasp_matrix_batch(pts, frames, origin, models, planar=planar)
    for g in range(0, k, 6):
        dim = slice(0, 2) if planar else slice(0, 3)
        doc = {"bodies": ["ground", {"name": "o", "origin": origin[dim].tolist()}], "object": "o",
               "contacts": [{"name": f"c{i}", "model": models[i], "bodies": ["ground", "o"],
                             "point": pts[g, i, dim].tolist(),
                             "frame": frames[g, i][dim, dim].tolist()} for i in range(n_c)]}
        if planar:
            doc["space"] = "planar"
        gm = grasp_matrices(model_of(doc))
        assert batch.shape == (k,) + gm.G.shape
        assert np.allclose(batch[g], gm.G)


def test_batch_refuses_bad_shapes():
    with pytest.raises(InputError):
        grasp_matrix_batch(np.zeros((2, 3)), np.zeros((2, 3, 3)), [0, 0, 0], "hard_finger")
    with pytest.raises(InputError):
        grasp_matrix_batch(np.zeros((1, 2, 3)), np.tile(np.eye(3), (1, 2, 1, 1)), [0, 0, 0], ["hf"])


def test_to_dict_has_the_cli_keys():
    d = analyze_grasp(load_model(catalog_path("grasp_three_finger_sphere"))).to_dict()
    for key in ("G", "J", "G_tilde", "J_tilde", "classes"):
        assert key in d
    assert np.array(d["G_tilde"]).shape == (6, 18) and np.array(d["J_tilde"]).shape == (18, 9)
    assert np.array(d["G"]).shape == (6, 9) and np.array(d["J"]).shape == (9, 9)
    assert set(d["classes"]) == {"redundant", "indeterminate", "graspable", "defective"}
    assert all(isinstance(v, bool) for v in d["classes"].values())
    json.dumps(d)
