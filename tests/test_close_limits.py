"""Closing a hand stops at its joints' limits (URDF ``<limit>``, MJCF ``range``, a file's
``limits: [lower, upper]``; followers' too): checked against the touching angle and the gap at a
limit computed here from the geometry each test builds, and on the Barrett hand."""
from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from mobility.errors import InputError
from mobility.format import load_model, loads_model
from mobility.grasp import analyze_grasp
from tests.bhand import bhand_ball, needs_bhand

# closing stops within the touching tolerance (1e-6 of the scene's size): a few 1e-6 rad
ATOL = 1e-5

# --------------------------------------------------------------------------- one-joint fingers
# as tests/test_close.py: fingertip spheres of radius r on links of length l, pivots at distance a
# from a cylinder's axis (radius R), turning towards it: the tip centre is at a − l·sinθ from the
# axis, so the tip touches when a − l·sinθ = R + r, and at θ short of that the gap is
# a − l·sinθ − R − r.
a, l, r, R = 0.1, 0.1, 0.01, 0.04
THETA = math.asin((a - R - r) / l)


def _gap_at(theta):
    return a - l * math.sin(theta) - R - r


def _hand(limits):
    """Three fingers at 120° around the can, finger k's joint with ``limits[k]`` (None: none)."""
    bodies, joints = ["ground"], []
    for k in range(3):
        phi = 2 * math.pi * k / 3
        c, s = math.cos(phi), math.sin(phi)
        bodies.append({"name": f"f{k + 1}", "shape": {"sphere": r}, "pose": {"position": [a * c, a * s, l]}})
        j = {"name": f"J{k + 1}", "type": "revolute", "bodies": ["ground", f"f{k + 1}"],
             "point": [a * c, a * s, 0.0], "axis": [s, -c, 0.0]}
        if limits[k] is not None:
            j["limits"] = limits[k]
        joints.append(j)
    bodies.append({"name": "can", "shape": {"cylinder": {"radius": R, "length": 0.4}}})
    return {"bodies": bodies, "joints": joints, "object": "can",
            "close": [{"name": f"finger {k + 1}", "joints": [f"J{k + 1}"], "friction": 0.5} for k in range(3)]}


def _load(doc, name="hand.yaml"):
    return loads_model(yaml.safe_dump(doc), name)


def test_a_limit_beyond_the_touch_changes_nothing():
    free = _load(_hand([None, None, None])).extra["close"].to_dict()
    for lim in ([None, THETA + 1e-4], [-1, THETA], [None, THETA + 1.0]):  # the touch within (or at) the limit
        d = _load(_hand([lim, lim, lim])).extra["close"].to_dict()
        assert d["never_touch"] == [] and d["stopped_at_limit"] == []
        for j in ("J1", "J2", "J3"):
            assert d["closed_q"][j] == pytest.approx(THETA, abs=ATOL)
            # the same closing as without limits (a limit at the touch itself: within the tolerance)
            assert d["closed_q"][j] == pytest.approx(free["closed_q"][j], abs=0 if lim[1] != THETA else ATOL)
        assert all(f["limit"] is None and f["touched"] for f in d["fingers"])


def test_a_limit_short_of_the_touch_stops_the_finger_there():
    short = THETA - 1e-4  # the gap there, l·(sinθ* − sin(θ* − 1e-4)) ≈ 8.7e-6, is well above the tolerance
    m = _load(_hand([[None, short], None, [0, short - 0.2]]))
    res = m.extra["close"]
    d = res.to_dict()
    assert d["never_touch"] == d["stopped_at_limit"] == ["finger 1", "finger 3"]
    assert d["closed_q"]["J1"] == pytest.approx(short, abs=1e-12)  # exactly at the limit
    assert d["closed_q"]["J3"] == pytest.approx(short - 0.2, abs=1e-12)
    assert d["closed_q"]["J2"] == pytest.approx(THETA, abs=ATOL)
    f1, f2, f3 = d["fingers"]
    assert f1["touched"] is False and f1["links"] == [] and f1["gap"] is None
    assert f1["limit"] == {"joint": "J1", "side": "upper", "value": short, "gap": pytest.approx(_gap_at(short), rel=1e-6),
                           "started_outside": False}
    assert f3["limit"]["gap"] == pytest.approx(_gap_at(short - 0.2), rel=1e-9)
    assert f2["limit"] is None and f2["touched"]
    # no contact from the stopped fingers: only finger 2's
    assert {c.hand for c in m.contacts} == {"f2"}
    text = res.text()
    # (a world-coordinate file gives its joints no coordinate: the moves, from 0)
    assert f"finger 1: J1 +{short:.6g}; stopped at the upper limit {short:.6g} of J1 before touching" in text
    assert f"(gap {_gap_at(short):.3g}; no contact)" in text
    # the moved link sits where the limit puts it: the tip's centre at a − l·sin(limit) from the axis
    f1_body = {b.name: b for b in m.bodies}["f1"]
    assert float(np.hypot(*f1_body.pose.p[:2])) == pytest.approx(a - l * math.sin(short), abs=1e-12)


def test_direction_minus_one_stops_at_the_lower_limit():
    # the mirror: joints about the opposite axis close with direction -1 and meet their lower limit
    doc = _hand([[-(THETA - 0.01), None], [-(THETA + 0.01), None], None])
    for j in doc["joints"]:
        j["axis"] = [-x for x in j["axis"]]
    doc["close"] = [{"name": f"finger {k + 1}", "joints": [f"J{k + 1}"], "direction": [-1]} for k in range(3)]
    d = _load(doc).extra["close"].to_dict()
    assert d["stopped_at_limit"] == ["finger 1"]
    assert d["fingers"][0]["limit"]["side"] == "lower"
    assert d["closed_q"]["J1"] == pytest.approx(-(THETA - 0.01), abs=1e-12)
    assert d["closed_q"]["J2"] == pytest.approx(-THETA, abs=ATOL)


def test_a_joint_already_outside_its_limit_is_warned_and_not_moved_further_out(capsys):
    doc = _hand([[None, 0.2], None, [None, 0.2]])
    doc["joint_values"] = {"J1": 0.3, "J3": 0.1}  # J1 beyond its upper limit, J3 within
    m = _load(doc)
    err = capsys.readouterr().err
    assert "closing from joint value outside the limits: J1 = 0.3 outside [-inf, 0.2]" in err
    d = m.extra["close"].to_dict()
    assert d["closed_q"]["J1"] == 0.3 and d["fingers"][0]["moved"] == {"J1": 0.0}
    assert d["fingers"][0]["limit"]["started_outside"] is True
    assert d["closed_q"]["J3"] == pytest.approx(0.2, abs=1e-12)  # from 0.1 to its limit
    assert "stopped beyond the upper limit 0.2 of J1" in m.extra["close"].text()
    # closing it back inwards (direction -1) is free: it opens away from the can, never touching
    doc["close"][0]["direction"] = [-1]
    d = _load(doc).extra["close"].to_dict()
    assert d["fingers"][0]["limit"] is None and d["closed_q"]["J1"] == 0.3  # left at the file's value


def test_every_finger_at_a_limit_is_refused_naming_the_limits():
    short = THETA - 0.1
    with pytest.raises(InputError) as e:
        _load(_hand([[None, short]] * 3))
    assert e.value.place == "close"
    assert f"finger 1 (stopped at the upper limit {short:.6g} of J1)" in e.value.found
    assert "finger 3 (stopped at the upper limit" in e.value.found


# --------------------------------------------------------------------------- the `limits` key

@pytest.mark.parametrize("limits, place, found", [
    ([1, 0], "joints[0].limits", "lower 1 > upper 0"),
    ([0], "joints[0].limits", "[0]"),
    ([0, 1, 2], "joints[0].limits", "[0, 1, 2]"),
    ("0 1", "joints[0].limits", "'0 1'"),
    (["abc", 1], "joints[0].limits[0]", "abc"),
    ([0, float("inf")], "joints[0].limits[1]", "inf"),
    ([float("nan"), 1], "joints[0].limits[0]", "nan"),
])
def test_limits_refusals_name_the_place(limits, place, found):
    doc = _hand([limits, None, None])
    with pytest.raises(InputError) as e:
        _load(doc)
    assert e.value.place == place
    assert found in e.value.found


def test_limits_only_on_revolute_and_prismatic_joints():
    doc = _hand([None, None, None])
    doc["joints"][0]["type"] = "spherical"
    doc["joints"][0].pop("axis")
    doc["joints"][0]["limits"] = [0, 1]
    with pytest.raises(InputError) as e:
        _load(doc)
    assert e.value.place == "joints[0].limits" and "one of the keys" in e.value.expected


def test_limits_as_expressions_and_open_sides():
    d = _load(_hand([["-pi", "pi/8"], [None, None], None])).extra["close"].to_dict()
    assert d["closed_q"]["J1"] == pytest.approx(math.pi / 8, abs=1e-12)  # π/8 < θ* ≈ 0.41
    assert d["closed_q"]["J2"] == pytest.approx(THETA, abs=ATOL)


def test_cli_refusal_is_one_line_exit_2(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(_hand([[0.5, 0.1], None, None])))
    out = subprocess.run([sys.executable, "-m", "mobility", "grasp", str(p)], capture_output=True, text=True)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0] == (f"mobility: error: {p}: joints[0].limits: expected [lower, upper]: two numbers "
                        "(null for an open side) with lower <= upper, found lower 0.5 > upper 0.1")


def test_limits_without_close_change_no_analysis():
    from mobility.mechanism.analysis import analyze

    doc = _hand([[0, 1], [0, 1], None])
    doc.pop("close")
    doc.pop("object")
    plain = _hand([None, None, None])
    plain.pop("close")
    plain.pop("object")
    a, b = analyze(_load(doc)), analyze(_load(plain))
    # three fingers on revolutes and the free can: 4 × 6 − 3 × 5 = 9
    assert (a.mobility, a.rank) == (b.mobility, b.rank) == (9, 15)


# --------------------------------------------------------------------------- URDF: a mimic follower's limit

# Two one-link fingers on revolute joints at (±0.15, 0, 0) (tests/test_close_compound.py), each link a
# sphere of radius 0.01 at 0.1 along the link's z, closing towards a box whose faces are x = ±0.06:
# finger k's tip centre is at |x| = 0.15 − 0.1 sin q_k, touching when sin q_k = 0.8. Here q2 mimics q1
# with multiplier 2, so finger 2 touches first, at q1 = asin(0.8)/2. A third finger (q3, about +x, at
# y = 0.15) turns its tip to y = 0.15 − 0.1 sin q3 and touches the face y = 0.05 when sin q3 = 0.9.
def _finger(k, origin, axis, limit):
    return (f'<link name="f{k}"><collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.01"/>'
            f'</geometry></collision></link><joint name="q{k}" type="revolute"><parent link="palm"/>'
            f'<child link="f{k}"/><origin xyz="{origin}"/><axis xyz="{axis}"/>{limit}</joint>')


def _mimic_urdf(upper2):
    lim = '<limit lower="-2" upper="2" effort="1" velocity="1"/>'
    f2 = _finger(2, "-0.15 0 0", "0 1 0", f'<limit lower="-2" upper="{upper2}" effort="1" velocity="1"/>'
                 '<mimic joint="q1" multiplier="2" offset="0"/>')
    return (f'<robot name="pinch"><link name="palm"/>{_finger(1, "0.15 0 0", "0 -1 0", lim)}{f2}'
            f'{_finger(3, "0 0.15 0", "1 0 0", lim)}</robot>')


def _mimic_grasp(tmp_path, upper2):
    (tmp_path / "pinch.urdf").write_text(_mimic_urdf(upper2))
    (tmp_path / "g.yaml").write_text(yaml.safe_dump({
        "name": "pinch", "robot": {"file": "pinch.urdf"},
        "bodies": [{"name": "block", "origin": [0, 0, 0.1], "shape": {"box": [0.12, 0.1, 0.3]},
                    "pose": {"position": [0, 0, 0.1]}}],
        "object": "block",
        "close": [{"name": "pinch", "joints": ["q1"], "friction": 0.5},
                  {"name": "side", "joints": ["q3"], "friction": 0.5}]}))
    return load_model(tmp_path / "g.yaml")


def test_urdf_mimic_follower_limit_binds(tmp_path):
    q_touch = math.asin(0.8) / 2  # 0.4636: finger 2 (q2 = 2 q1) reaches the block
    # q2's upper limit 0.9 reached first, at q1 = 0.45 (a leader-only bound, or the follower's bound
    # without its rate, would not stop it there)
    m = _mimic_grasp(tmp_path, 0.9)
    d = m.extra["close"].to_dict()
    assert d["stopped_at_limit"] == ["pinch"]
    assert d["closed_q"]["q1"] == pytest.approx(0.45, abs=1e-12)
    assert d["closed_q"]["q2"] == pytest.approx(0.9, abs=1e-12)
    lim = d["fingers"][0]["limit"]
    assert (lim["joint"], lim["side"], lim["value"]) == ("q2", "upper", 0.9)
    # the pinch's gap there: finger 2's tip (finger 1 at 0.45 is farther)
    assert lim["gap"] == pytest.approx(min(0.15 - 0.1 * math.sin(q) - 0.07 for q in (0.45, 0.9)), rel=1e-6)
    assert d["closed_q"]["q3"] == pytest.approx(math.asin(0.9), abs=ATOL)
    assert {c.hand for c in m.contacts} == {"f3"}
    assert "pinch: q1 0.45 (+0.45), q2 0.9 (+0.9); stopped at the upper limit 0.9 of q2" in m.extra["close"].text()
    # a limit beyond the touch: finger 2 touches at q1 = asin(0.8)/2
    d = _mimic_grasp(tmp_path, 1.0).extra["close"].to_dict()
    assert d["stopped_at_limit"] == []
    assert d["closed_q"]["q1"] == pytest.approx(q_touch, abs=ATOL)
    assert d["fingers"][0]["links"] == ["f2"]


def test_urdf_limits_reach_the_world_document(tmp_path):
    from mobility.format import world_document

    (tmp_path / "pinch.urdf").write_text(_mimic_urdf(0.9).replace(
        '<joint name="q3" type="revolute">', '<joint name="q3" type="continuous">'))
    doc = world_document(tmp_path / "pinch.urdf")
    lims = {j["name"]: j.get("limits") for j in doc["joints"]}
    assert lims == {"q1": [-2.0, 2.0], "q2": [-2.0, 0.9], "q3": None}  # a continuous joint has none


def test_urdf_missing_lower_or_upper_is_zero(tmp_path, capsys):
    """The URDF specification (and ROS's urdfdom) reads a `<limit>` without `lower` or
    `upper` as 0 on that side: the world joint's limits say so, and a value beyond is
    warned as any other."""
    from mobility.format import world_document

    text = _mimic_urdf(0.9).replace('<limit lower="-2" upper="2" effort="1" velocity="1"/>',
                                    '<limit upper="2" effort="1" velocity="1"/>', 1)
    assert text != _mimic_urdf(0.9)
    (tmp_path / "pinch.urdf").write_text(text)
    lims = {j["name"]: j.get("limits") for j in world_document(tmp_path / "pinch.urdf")["joints"]}
    assert lims["q1"] == [0.0, 2.0]
    capsys.readouterr()
    load_model(tmp_path / "pinch.urdf", q={"q1": -0.5})
    assert "q1 = -0.5 outside [0, 2]" in capsys.readouterr().err


def test_urdf_lower_above_upper_is_refused(tmp_path):
    (tmp_path / "bad.urdf").write_text(_mimic_urdf(-3))
    with pytest.raises(InputError) as e:
        load_model(tmp_path / "bad.urdf")
    assert e.value.place.startswith("joint 'q2' limit") and e.value.found == "lower -2 > upper -3"


# --------------------------------------------------------------------------- MJCF: a hinge's range

# The pinch above in MJCF: finger 1's hinge limited to [0, 40] degrees (MJCF's default angle unit),
# short of its touch at asin(0.8) = 53.13°; finger 2's range [0, 60] degrees lies beyond it.
MJCF = """<mujoco model="pinch">
  <worldbody>
    <body name="f1" pos="0.15 0 0"><joint name="q1" type="hinge" axis="0 -1 0" range="0 40"/>
      <geom type="sphere" size="0.01" pos="0 0 0.1"/></body>
    <body name="f2" pos="-0.15 0 0"><joint name="q2" type="hinge" axis="0 1 0" range="0 60"/>
      <geom type="sphere" size="0.01" pos="0 0 0.1"/></body>
    <body name="f3" pos="0 0.15 0"><joint name="q3" type="hinge" axis="1 0 0" limited="false" range="0 10"/>
      <geom type="sphere" size="0.01" pos="0 0 0.1"/></body>
  </worldbody>
</mujoco>"""


def test_mjcf_range_stops_the_finger(tmp_path):
    pytest.importorskip("mujoco")
    (tmp_path / "pinch.xml").write_text(MJCF)
    (tmp_path / "g.yaml").write_text(yaml.safe_dump({
        "name": "pinch", "robot": {"file": "pinch.xml"},
        "bodies": [{"name": "block", "origin": [0, 0, 0.1], "shape": {"box": [0.12, 0.1, 0.3]},
                    "pose": {"position": [0, 0, 0.1]}}],
        "object": "block",
        "close": [{"joints": ["q1"]}, {"joints": ["q2"]}, {"joints": ["q3"]}]}))
    m = load_model(tmp_path / "g.yaml")
    d = m.extra["close"].to_dict()
    assert d["stopped_at_limit"] == ["q1"]
    assert d["closed_q"]["q1"] == pytest.approx(math.radians(40), abs=1e-12)
    assert d["fingers"][0]["limit"]["value"] == pytest.approx(math.radians(40), abs=1e-12)
    assert d["fingers"][0]["limit"]["gap"] == pytest.approx(0.15 - 0.1 * math.sin(math.radians(40)) - 0.07,
                                                            rel=1e-6)
    assert d["closed_q"]["q2"] == pytest.approx(math.asin(0.8), abs=ATOL)
    assert d["closed_q"]["q3"] == pytest.approx(math.asin(0.9), abs=ATOL)  # limited="false": its range unused
    assert {c.hand for c in m.contacts} == {"f2", "f3"}
    text = m.extra["close"].text()
    assert f"  q1 {math.radians(40):.6g} (+{math.radians(40):.6g}); stopped at its upper limit" in text


def test_mjcf_range_is_shifted_by_the_reference(tmp_path):
    # q2 with ref="10" (degrees): the body's pose as written is qpos = 10°, the document's coordinate
    # is qpos − qpos0, so its range [0°, 60°] allows 50° of turn from the pose written, short of
    # the touch at asin(0.8) = 53.13°
    pytest.importorskip("mujoco")
    (tmp_path / "pinch.xml").write_text(MJCF.replace('range="0 60"', 'range="0 60" ref="10"'))
    (tmp_path / "g.yaml").write_text(yaml.safe_dump({
        "name": "pinch", "robot": {"file": "pinch.xml"},
        "bodies": [{"name": "block", "origin": [0, 0, 0.1], "shape": {"box": [0.12, 0.1, 0.3]},
                    "pose": {"position": [0, 0, 0.1]}}],
        "object": "block", "close": [{"joints": ["q2"]}, {"joints": ["q3"]}]}))
    d = load_model(tmp_path / "g.yaml").extra["close"].to_dict()
    assert d["stopped_at_limit"] == ["q2"]
    assert d["fingers"][0]["limit"]["value"] == pytest.approx(math.radians(50), abs=1e-12)
    assert d["closed_q"]["q2"] == pytest.approx(math.radians(50), abs=1e-12)


# --------------------------------------------------------------------------- the Barrett hand

def _bhand(tmp_path, direction, q=None, close=None):
    return load_model(bhand_ball(tmp_path, direction=direction, q=q, close=close))


@needs_bhand
def test_bhand_closes_onto_the_ball_within_its_limits(tmp_path):
    m = _bhand(tmp_path, -1)
    d = m.extra["close"].to_dict()
    assert d["never_touch"] == [] and d["stopped_at_limit"] == []
    for j, v in d["closed_q"].items():  # the URDF's <limit lower="-2.44" upper="0">
        assert -2.44 <= v <= 0
    assert len(m.contacts) == 3 and {c.model for c in m.contacts} == {"hard_finger"}
    for c in m.contacts:  # on the ball's surface
        assert float(np.linalg.norm(c.point - [0, 0, 0.10])) == pytest.approx(0.035, abs=1e-6)
    assert analyze_grasp(m).to_dict()["force_closure"] is True
    # the text names each finger once (a finger named after its first joint)
    line = [x for x in m.extra["close"].text().splitlines() if "finger_1_med_joint" in x][0]
    assert line.startswith("  finger_1_med_joint -1.") and line.count("finger_1_med_joint") == 1


@needs_bhand
def test_bhand_closing_the_wrong_way_stops_at_the_zero_limit(tmp_path):
    # +1 from 0 would turn each medial link backwards round onto the ball (at 2.69–2.81 rad, past the
    # URDF's upper limit 0): refused, every finger at its limit
    with pytest.raises(InputError) as e:
        _bhand(tmp_path, 1)
    for k in (1, 2, 3):
        assert f"finger_{k}_med_joint (stopped at its upper limit 0)" in e.value.found
    # two fingers closing, the third the wrong way from -0.5: it stops at 0, no contact from it
    m = _bhand(tmp_path, 1, q={"finger_3_med_joint": -0.5}, close=[
        {"joints": ["finger_1_med_joint"], "direction": [-1], "friction": 0.5},
        {"joints": ["finger_2_med_joint"], "direction": [-1], "friction": 0.5},
        {"name": "third", "joints": ["finger_3_med_joint"], "direction": [1], "friction": 0.5}])
    d = m.extra["close"].to_dict()
    assert d["stopped_at_limit"] == d["never_touch"] == ["third"]
    assert d["closed_q"]["finger_3_med_joint"] == 0.0
    lim = d["fingers"][2]["limit"]
    assert (lim["joint"], lim["side"], lim["value"]) == ("finger_3_med_joint", "upper", 0.0)
    assert len(m.contacts) == 2
    assert not any(c.hand.startswith("finger_3") for c in m.contacts)
    assert ("third: finger_3_med_joint 0 (+0.5); stopped at the upper limit 0 of finger_3_med_joint "
            "before touching") in m.extra["close"].text()


def test_mjcf_equality_follower_range_binds(tmp_path):
    # the URDF mimic case above in MJCF, in radians: q2 = 2·q1 by an equality joint, q2's range
    # [0, 0.9] reached at q1 = 0.45, before finger 2 touches at q1 = asin(0.8)/2 = 0.4636
    pytest.importorskip("mujoco")
    xml = MJCF.replace("<mujoco model=\"pinch\">", "<mujoco model=\"pinch\"><compiler angle=\"radian\"/>")
    xml = xml.replace('range="0 40"', 'range="-2 2"').replace('range="0 60"', 'range="0 0.9"')
    xml = xml.replace("</worldbody>", '</worldbody><equality><joint joint1="q2" joint2="q1" '
                      'polycoef="0 2 0 0 0"/></equality>')
    (tmp_path / "pinch.xml").write_text(xml)
    (tmp_path / "g.yaml").write_text(yaml.safe_dump({
        "name": "pinch", "robot": {"file": "pinch.xml"},
        "bodies": [{"name": "block", "origin": [0, 0, 0.1], "shape": {"box": [0.12, 0.1, 0.3]},
                    "pose": {"position": [0, 0, 0.1]}}],
        "object": "block", "close": [{"name": "pinch", "joints": ["q1"]}, {"joints": ["q3"]}]}))
    d = load_model(tmp_path / "g.yaml").extra["close"].to_dict()
    assert d["stopped_at_limit"] == ["pinch"]
    lim = d["fingers"][0]["limit"]
    assert (lim["joint"], lim["side"]) == ("q2", "upper") and lim["value"] == pytest.approx(0.9, abs=1e-12)
    assert d["closed_q"]["q1"] == pytest.approx(0.45, abs=1e-12)
    assert d["closed_q"]["q2"] == pytest.approx(0.9, abs=1e-12)
