"""The words of a grasp's motions against the geometry built here: a translation is worded
as a translation (however the rounding of a null space leaves a tiny rotation in it), and a
rotation of the object about an axis through its centre is said to be about the object's
centre, wherever that centre is."""
import json

import numpy as np
import yaml

from mobility.check import catalog_path
from mobility.format import load_model, loads_model
from mobility.grasp import grasp_classes, grasp_matrices
from mobility.grasp.security import grasp_security, world_twist
from mobility.words import describe_twist, scene_twist_screw

CENTRE = np.array([0.3, -0.2, 0.5])
SIZE = 0.05  # the sphere's radius; the fingers scaled with it


def _moved(p):
    return (CENTRE + SIZE * np.asarray(p, float)).tolist()


def pinch_off_origin():
    """The catalog's two-finger pinch (unit sphere at the origin, contacts at ±x) scaled by
    SIZE and moved to CENTRE: the sphere of radius SIZE centred at CENTRE, pinched at
    CENTRE ± SIZE·x with normals ∓x."""
    doc = yaml.safe_load(catalog_path("grasp_two_finger_spin").read_text())
    doc.pop("expect", None)
    for b in doc["bodies"]:
        if isinstance(b, dict):
            b["origin"] = CENTRE.tolist()
            b["shape"] = {"sphere": SIZE}
    for j in doc["joints"]:
        j["point"] = _moved(j["point"])
    for c in doc["contacts"]:
        c["point"] = _moved(c["point"])
    return loads_model(json.dumps(doc))


def _axis_distance(t, point):
    """The distance of the axis of twist t = [v; ω] (at the world origin, ω ≠ 0) from point:
    the axis passes through ω × v / |ω|² along ω (Hunt §2)."""
    v, w = np.asarray(t[:3]), np.asarray(t[3:])
    on = np.cross(w, v) / (w @ w)
    r = point - on
    u = w / np.linalg.norm(w)
    return float(np.linalg.norm(r - (r @ u) * u))


def test_rotations_about_the_centre_are_named_by_it():
    m = pinch_off_origin()
    gm = grasp_matrices(m)
    s = grasp_security(gm, m)
    assert len(s.form.free_twists) == 5  # rank G_n = 1: the two normals are one line
    words = [n for n in s.notes if n.startswith("free with every contact kept")][0]
    seen = 0
    for v in s.form.free_twists:
        t = world_twist(gm, v)
        w = describe_twist(t, point_names=gm.point_names, near=gm.near())
        assert w in words
        if np.linalg.norm(t[3:]) < 1e-12:
            assert w.startswith("translation along")
        elif _axis_distance(t, CENTRE) < 1e-12:
            seen += 1
            assert "the object's centre" in w, w
            assert "(0.3, -0.2, 0.5)" not in w
    assert seen >= 1
    # the spin N(Gᵀ) = rotation about the x axis through both contacts and the centre
    (spin,) = grasp_classes(gm).indeterminate.words
    assert "rotation about the line through c1, c2 and the object's centre" in spin


def test_a_translation_with_a_rounding_rotation_is_a_translation():
    # A translation along z with a rotation |ω| = 1.2e-6 along it (pitch 8.3e5): over the
    # pinch (size ~ SIZE) the rotation moves points by ~6e-8 of the translation.
    gm = grasp_matrices(pinch_off_origin())
    t = np.r_[0, 0, 1, 0, 0, 1 / 8.25e5]
    assert describe_twist(t, point_names=gm.point_names, near=gm.near()) == "translation along z"
    assert scene_twist_screw(t, point_names=gm.point_names, near=gm.near()).kind == "translation"
    # a real screw motion stays one: pitch 0.01 (a fifth of the sphere's radius)
    t = np.r_[CENTRE[1] * 100, -CENTRE[0] * 100, 1, 0, 0, 100]  # ω = 100 z through CENTRE, v_z = 1
    w = describe_twist(t, point_names=gm.point_names, near=gm.near())
    assert w == "screw motion of pitch 0.01 about the axis through the object's centre along z"


def test_catalog_pinch_says_its_centre():
    m = load_model(catalog_path("grasp_two_finger_spin"))
    gm = grasp_matrices(m)
    notes = " ".join(grasp_security(gm, m).notes)
    assert "through (0, 0, 0)" not in notes
    assert "rotation about the axis through the object's centre along y" in notes
