"""Closing a hand onto its object (``close:``), checked against closed forms:
the joint value at the first touch computed by hand from the geometry."""
from __future__ import annotations

import math

import numpy as np
import pytest

from mobility.errors import InputError
from mobility.format import loads_model
from mobility.grasp import analyze_grasp

# fingertip spheres of radius r on links of length l, pivots at distance a from
# the object's axis, rotating towards it: the tip centre after a turn θ is at
# distance a − l·sinθ from the axis and at height l·cosθ.
a, l, r = 0.1, 0.1, 0.01


def _finger(name, angle, pivot_r=a):
    c, s = math.cos(angle), math.sin(angle)
    p = [pivot_r * c, pivot_r * s, 0.0]
    tip = [pivot_r * c, pivot_r * s, l]
    body = {"name": name, "shape": {"sphere": r}, "pose": {"position": tip}}
    # turning about the tangent -(−s, c) moves the tip towards the axis
    joint = {"name": "J" + name, "type": "revolute", "bodies": ["ground", name], "point": p,
             "axis": [s, -c, 0.0]}
    return body, joint


def _hand(n, obj, angles=None):
    angles = angles or [2 * math.pi * k / n for k in range(n)]
    fs = [_finger(f"f{k + 1}", t) for k, t in enumerate(angles)]
    return {"bodies": ["ground"] + [b for b, _ in fs] + [obj], "joints": [j for _, j in fs],
            "object": obj["name"],
            "close": {"joints": [j["name"] for _, j in fs], "friction": 0.5}}


def _load(doc):
    import yaml

    return loads_model(yaml.safe_dump(doc), "hand.yaml")


def _turns(m):
    return m.extra["close"].to_dict()["closed_q"]


@pytest.mark.parametrize("n", [2, 3])
def test_sphere(n):
    R, h = 0.03, 0.05
    obj = {"name": "ball", "origin": [0, 0, h], "shape": {"sphere": R}, "pose": {"position": [0, 0, h]}}
    m = _load(_hand(n, obj))
    # |tip − centre| = R + r: (a − l sinθ)² + (l cosθ − h)² = (R + r)²
    # ⇔ a sinθ + h cosθ = (a² + l² + h² − (R + r)²) / (2l)
    C = (a * a + l * l + h * h - (R + r) ** 2) / (2 * l)
    theta = math.asin(C / math.hypot(a, h)) - math.atan2(h, a)
    q = _turns(m)
    assert len(q) == n
    for v in q.values():
        assert v == pytest.approx(theta, abs=1e-5)
    assert len(m.contacts) == n
    for c in m.contacts:  # normals point at the centre
        d = np.array([0, 0, h]) - c.point
        assert np.allclose(c.frame[:, 0], d / np.linalg.norm(d), atol=1e-5)


@pytest.mark.parametrize("n", [2, 3])
def test_cylinder(n):
    R = 0.04
    obj = {"name": "can", "shape": {"cylinder": {"radius": R, "length": 0.4}}}
    m = _load(_hand(n, obj))
    theta = math.asin((a - R - r) / l)  # a − l sinθ = R + r
    for v in _turns(m).values():
        assert v == pytest.approx(theta, abs=1e-5)
    res = analyze_grasp(m)
    d = res.to_dict()
    assert d["close"]["never_touch"] == []
    if n == 3:
        assert d["force_closure"] or d["frictional_form_closure"]


@pytest.mark.parametrize("n", [2, 3])
def test_box(n):
    w = 0.03  # tips hit the faces x = ±w (two fingers) or the faces met head-on
    if n == 2:
        obj = {"name": "box", "shape": {"box": [2 * w, 0.05, 0.4]}}
        m = _load(_hand(2, obj, [0.0, math.pi]))
        theta = math.asin((a - w - r) / l)  # a − l sinθ − r = w
        for v in _turns(m).values():
            assert v == pytest.approx(theta, abs=1e-5)
    else:  # three fingers on a box: two on the ±x faces, one on the +y face
        obj = {"name": "box", "shape": {"box": [2 * w, 2 * w, 0.4]}}
        m = _load(_hand(3, obj, [0.0, math.pi / 2, math.pi]))
        theta = math.asin((a - w - r) / l)
        for v in _turns(m).values():
            assert v == pytest.approx(theta, abs=1e-5)
    for c in m.contacts:
        assert abs(abs(c.point[0 if abs(c.frame[0, 0]) > 0.5 else 1]) - w) < 1e-6


def test_prismatic_mimic_pads_on_box():
    """A parallel gripper: the second pad follows the first (a mimic coupling);
    the slide at touch is the gap between pad and box."""
    doc = {
        "bodies": ["ground",
                   {"name": "left", "shape": {"box": [0.01, 0.04, 0.04]}, "pose": {"position": [-0.1, 0, 0]}},
                   {"name": "right", "shape": {"box": [0.01, 0.04, 0.04]}, "pose": {"position": [0.1, 0, 0]}},
                   {"name": "box", "shape": {"box": [0.06, 0.02, 0.02]}}],
        "joints": [{"name": "L", "type": "prismatic", "bodies": ["ground", "left"], "axis": [1, 0, 0]},
                   {"name": "Rt", "type": "prismatic", "bodies": ["ground", "right"], "axis": [1, 0, 0]}],
        "couplings": [{"joints": ["Rt", "L"], "ratio": -1}],
        "object": "box",
        "close": {"joints": ["L"], "friction": 0.3},
    }
    m = _load(doc)
    q = _turns(m)
    gap = 0.1 - 0.005 - 0.03  # pad face at 0.095, box face at 0.03
    assert q["L"] == pytest.approx(gap, abs=1e-6)
    assert q["Rt"] == pytest.approx(-gap, abs=1e-6)
    # each pad face on a box face: a patch of 4 corners each
    assert len(m.contacts) == 8


def test_never_touching_finger_is_named():
    R = 0.04
    obj = {"name": "can", "shape": {"cylinder": {"radius": R, "length": 0.4}}}
    doc = _hand(3, obj)
    doc["close"] = [{"name": "opens", "joints": ["Jf1"], "direction": [-1]},
                    {"joints": ["Jf2"], "friction": 0.5}, {"joints": ["Jf3"], "friction": 0.5}]
    m = _load(doc)
    d = m.extra["close"].to_dict()
    assert d["never_touch"] == ["opens"]
    assert d["closed_q"]["Jf1"] == 0.0
    assert {c.hand for c in m.contacts} == {"f2", "f3"}
    assert "never touches" in m.extra["close"].text()


def test_contact_tol_and_errors():
    R = 0.04
    obj = {"name": "can", "shape": {"cylinder": {"radius": R, "length": 0.4}}}
    import yaml
    import mobility.validate as validate

    saved = validate.CONTACT_TOL
    try:
        validate.CONTACT_TOL = 1e-3
        m = loads_model(yaml.safe_dump(_hand(3, obj)), "hand.yaml")
    finally:
        validate.CONTACT_TOL = saved
    d = m.extra["close"].to_dict()
    assert d["tolerance"] == pytest.approx(1e-3 * m.extra["close"].scale)
    for f in d["fingers"]:
        assert 0 <= f["gap"] <= d["tolerance"]
    bad = _hand(2, obj)
    bad["close"] = {"joints": ["nope"]}
    with pytest.raises(InputError, match="close.joints"):
        _load(bad)
    bad["close"] = {"joints": ["Jf1"], "direction": [1, 1]}
    with pytest.raises(InputError, match="close.direction"):
        _load(bad)


def test_a_joint_or_a_name_in_two_fingers_is_refused():
    """Each joint is closed by one finger, and each finger has its own name (the
    reports and the JSON's never_touch, stopped_at_limit and blocked name fingers):
    a second use is refused where it is written, naming the first."""
    obj = {"name": "can", "shape": {"cylinder": {"radius": 0.04, "length": 0.4}}}
    doc = _hand(2, obj)
    doc["close"] = [{"joints": ["Jf1"]}, {"joints": ["Jf2", "Jf1"]}]
    with pytest.raises(InputError, match=r"close\[1\]\.joints\[1\]: expected a joint that one finger closes, "
                                         r"found 'Jf1', closed by close\[0\] as well"):
        _load(doc)
    doc["close"] = [{"joints": ["Jf1"], "name": "thumb"}, {"joints": ["Jf2"], "name": "thumb"}]
    with pytest.raises(InputError, match=r"close\[1\]\.name: expected a finger name no other finger has .* "
                                         r"found 'thumb', the name of close\[0\]$"):
        _load(doc)
    # a default name (the first joint) meets an explicit one: the entry is named, not its name key
    doc["close"] = [{"joints": ["Jf2"], "name": "Jf1"}, {"joints": ["Jf1"]}]
    with pytest.raises(InputError, match=r"close\[1\]: expected a finger name .* found 'Jf1', the name of "
                                         r"close\[0\] \(this one's default: its first joint\)"):
        _load(doc)
    doc["close"] = [{"joints": ["Jf1"], "name": "one"}, {"joints": ["Jf2"], "name": "two"}]
    assert [f["name"] for f in _load(doc).extra["close"].to_dict()["fingers"]] == ["one", "two"]


def _edge_grasp(yaw):
    """Three square bars lying with an edge along a cylinder's axis (x), at 120°
    around it; each bar's edge is its local y edge turned by ``yaw`` about z
    (π/2 written exactly, or as a URDF writes it, 1.5708)."""
    from mobility.geometry.poses import rotation_from_rpy

    Rc, s = 0.02, 0.02
    base = rotation_from_rpy(0, math.pi / 4, yaw)
    bodies, joints, contacts = ["ground"], [], []
    for k in range(3):
        phi = 2 * math.pi * k / 3
        Rx = rotation_from_rpy(phi, 0, 0)
        p = Rx @ np.array([0, 0, -Rc - s * math.sqrt(2) / 2])
        bodies.append({"name": f"bar{k}", "shape": {"box": [s, 0.1, s]},
                       "pose": {"position": p.tolist(), "rotation": (Rx @ base).tolist()}})
        joints.append({"name": f"F{k}", "type": "fixed", "bodies": ["ground", f"bar{k}"]})
        contacts.append({"name": f"c{k}", "bodies": [f"bar{k}", "can"], "friction": 0.5})
    bodies.append({"name": "can", "shape": {"cylinder": {"radius": Rc, "length": 0.2}},
                   "pose": {"rpy": [0, math.pi / 2, 0]}})
    return {"bodies": bodies, "joints": joints, "contacts": contacts, "object": "can"}


def test_edge_on_cylinder_is_a_line_for_every_spelling_of_a_right_angle():
    verdicts = []
    for yaw in (1.5708, math.pi / 2):
        m = _load(_edge_grasp(yaw))
        assert len(m.contacts) == 6  # three lines, two ends each
        assert {c.detection.kind for c in m.contacts} == {"line"}
        xs = sorted(round(float(c.point[0]), 6) for c in m.contacts)
        assert xs == [-0.05] * 3 + [0.05] * 3  # the bars' ends (the bars are shorter)
        d = analyze_grasp(m).to_dict()
        verdicts.append((d["form_closure"], d["frictional_form_closure"], d["force_closure"]))
    assert verdicts[0] == verdicts[1]


def test_crossing_edge_is_a_point():
    """A bar across the cylinder (at 90°) touches at one point, whatever the spelling."""
    from mobility.geometry import Pose, Shape, detect_contacts
    from mobility.geometry.poses import rotation_from_rpy

    for yaw in (0.0, 3.7e-6):
        cyl = Pose(rotation_from_rpy(0, math.pi / 2, 0), np.zeros(3))
        bar = Pose(rotation_from_rpy(0, math.pi / 4, yaw), np.array([0, 0, -0.02 - 0.01 * math.sqrt(2)]))
        cs = detect_contacts(Shape.box(0.02, 0.1, 0.02), bar, Shape.cylinder(0.02, 0.2), cyl)
        assert [c.kind for c in cs] == ["point"]


def test_readme_hand_closes_onto_the_ball_at_the_hand_computed_angle():
    """The README's hand (tests/data/models/three_finger_close.yaml): each finger's
    flex joint and its mimicking tip joint turn by θ about y until the fingertip
    sphere (radius 0.01, at (−0.02, 0, 0.04) on the distal link, 0.08 above the flex
    joint at radius 0.06) touches the ball (radius 0.02 at height 0.12): the centre
    distance is 0.03. θ solved here from that geometry."""
    from pathlib import Path

    from scipy.optimize import brentq

    from mobility.format import load_model

    def Ry(t):
        c, s = math.cos(t), math.sin(t)
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])

    def gap(t):
        tip = np.array([0.06, 0, 0]) + Ry(t) @ [0, 0, 0.08] + Ry(2 * t) @ [-0.02, 0, 0.04]
        return float(np.linalg.norm(tip - [0, 0, 0.12])) - 0.03

    lo = next(t for t in np.arange(0.0, -0.5, -0.01) if gap(t) < 0)  # the first overlap, closing
    theta = brentq(gap, lo, lo + 0.01)
    path = Path(__file__).parent / "data" / "models" / "three_finger_close.yaml"
    m = load_model(path)
    q = m.extra["close"].to_dict()
    moved = {k: v for f in q["fingers"] for k, v in f["moved"].items()} if "fingers" in q else {}
    for j in ("flex_1", "flex_2", "flex_3", "tip_1", "tip_2", "tip_3"):
        assert moved[j] == pytest.approx(theta, abs=1e-5)
    assert analyze_grasp(m).to_dict()["force_closure"] is True


def test_contact_names_with_dots_read_like_any_other():
    """Contacts named after links such as Allegro's ``link_3.0_tip`` (``close:`` names a
    touching link's contact after the link): the disk held below its friction threshold
    has one internal force, described the same whatever dots its contacts' names hold."""
    from mobility.check import catalog_path

    text = catalog_path("closure_disk_two_fingers_below_threshold").read_text()
    plain = analyze_grasp(loads_model(text, "disk.yaml"))
    dotted = analyze_grasp(loads_model(text.replace("name: c1,", "name: link_1.0_tip,")
                                       .replace("name: c2,", "name: link_2.0_tip,"), "disk.yaml"))
    a, b = plain.to_dict(), dotted.to_dict()
    assert a["force_closure"] is b["force_closure"] is False
    import json
    renamed = json.dumps(b).replace("link_1.0_tip", "c1").replace("link_2.0_tip", "c2")
    assert renamed == json.dumps(a)
