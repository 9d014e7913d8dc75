"""Links of several collision elements are one body with a compound shape (contacts per element,
named on the link; close: moves the whole), and close: reports absolute joint values when the
file gives the starting ones. Checked against URDFs written here and closed forms."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from mobility.errors import InputError
from mobility.format import load_model, loads_model

# One link "tip" of three 0.02-cubes stacked along its z (centres at z = 0.01, 0.03, 0.05), as LEAP
# writes its links, on a revolute joint about y at the palm's origin.
CUBES = "".join(f'<collision><origin xyz="0 0 {z}" rpy="0 0 0"/><geometry><box size="0.02 0.02 0.02"/>'
                f'</geometry></collision>' for z in (0.01, 0.03, 0.05))
LEAP = f"""<robot name="leap_style">
  <link name="palm"/>
  <link name="tip">{CUBES}</link>
  <link name="tip2"><collision><geometry><sphere radius="0.005"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="k" type="fixed"><parent link="tip"/><child link="tip2"/><origin xyz="0 0 0.2"/></joint>
</robot>"""


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "mobility", *map(str, args)], capture_output=True, text=True)


def test_links_are_bodies_and_contacts_are_the_union_face(tmp_path):
    urdf = _write(tmp_path, "leap.urdf", LEAP)
    m = load_model(urdf)
    # the URDF's 3 links and 2 joints, no welded part bodies
    assert sorted(b.name for b in m.bodies) == ["palm", "tip", "tip2"]
    assert sorted(j.name for j in m.joints) == ["j", "k"]
    tip = {b.name: b for b in m.bodies}["tip"]
    assert tip.shape.kind == "compound" and len(tip.shape.parts) == 3
    # a block whose face x = 0.01 touches the cubes' +x faces: the contact is the union of the three
    # faces, the rectangle x = 0.01, |y| ≤ 0.01, 0 ≤ z ≤ 0.06, normal +x (into the block)
    _write(tmp_path, "g.yaml", yaml.safe_dump({
        "name": "leap tip on a block", "robot": {"file": "leap.urdf"},
        "bodies": [{"name": "block", "origin": [0.02, 0, 0.03], "shape": {"box": [0.02, 0.1, 0.1]},
                    "pose": {"position": [0.02, 0, 0.03]}}],
        "object": "block",
        "contacts": [{"name": "c", "bodies": ["tip", "block"], "model": "hard_finger", "friction": 0.5}]}))
    g = load_model(tmp_path / "g.yaml")
    pts = sorted(tuple(round(float(x), 12) for x in c.point) for c in g.contacts)
    assert pts == sorted((0.01, y, z) for y in (-0.01, 0.01) for z in (0.0, 0.06))
    assert all(np.allclose(c.frame[:, 0], [1, 0, 0]) for c in g.contacts)
    assert {c.hand for c in g.contacts} == {"tip"}


def test_compound_written_back_reads_the_same(tmp_path):
    urdf = _write(tmp_path, "leap.urdf", LEAP)
    p = _cli("convert", urdf, "-o", tmp_path / "leap.yaml")
    assert p.returncode == 0, p.stderr
    doc = yaml.safe_load((tmp_path / "leap.yaml").read_text())
    tip = [b for b in doc["bodies"] if isinstance(b, dict) and b["name"] == "tip"][0]
    assert [list(e) for e in tip["shape"]] == [["box", "pose"]] * 3
    assert [e["pose"]["position"][2] for e in tip["shape"]] == [0.01, 0.03, 0.05]
    a, b = load_model(urdf), load_model(tmp_path / "leap.yaml")
    assert [x.name for x in a.bodies] == [x.name for x in b.bodies]
    pa = [(s.kind, s.params, p.p.tolist()) for s, p in a.bodies[1].shape.parts]
    pb = [(s.kind, s.params, p.p.tolist()) for s, p in b.bodies[1].shape.parts]
    assert pa == pb


@pytest.mark.parametrize("shape, place, expected", [
    ([], "bodies[1].shape", "a non-empty list"),
    ([{"box": [1, 1, 1]}, 3], "bodies[1].shape[1]", "a shape mapping with an optional pose"),
    ([{"box": [1, 1]}], "bodies[1].shape[0].box", "three positive finite lengths"),
    ([{"sphere": 1, "pose": {"rpy": [0, 0]}}], "bodies[1].shape[0].pose.rpy", ""),
])
def test_compound_refusals_name_the_element(shape, place, expected):
    doc = {"name": "c", "bodies": ["ground", {"name": "b", "shape": shape}],
           "joints": [{"name": "J", "type": "fixed", "bodies": ["ground", "b"]}]}
    with pytest.raises(InputError) as e:
        loads_model(json.dumps(doc))
    assert e.value.place == place and expected in e.value.expected


# Two one-link fingers on revolute joints at (±0.15, 0, 0), each link a sphere of radius r = 0.01
# at 0.1 along the link's z, closing towards a box whose faces are x = ±0.06: the tip centre of
# finger 1 (axis −y) is at x = 0.15 − 0.1 sin q, touching when 0.15 − 0.1 sin q − r = 0.06, so
# sin q* = 0.8 for both (finger 2 mirrored, axis +y).
def _finger(k, sign):
    return (f'<link name="f{k}"><collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.01"/>'
            f'</geometry></collision></link><joint name="q{k}" type="revolute"><parent link="palm"/>'
            f'<child link="f{k}"/><origin xyz="{0.15 * sign} 0 0"/><axis xyz="0 {-sign} 0"/>'
            f'<limit lower="-2" upper="2" effort="1" velocity="1"/></joint>')


PINCH = f'<robot name="pinch"><link name="palm"/>{_finger(1, 1)}{_finger(2, -1)}</robot>'
Q_STAR = math.asin(0.8)
# closing stops within the touching tolerance (1e-6 of the scene's size, ~0.2): ~2e-7 of gap, over
# the tip's speed 0.1 cos q* = 0.06 per radian, a few 1e-6 rad
ATOL = 1e-5


def _pinch(tmp_path, q):
    _write(tmp_path, "pinch.urdf", PINCH)
    _write(tmp_path, "g.yaml", yaml.safe_dump({
        "name": "pinch", "robot": {"file": "pinch.urdf", "q": q},
        "bodies": [{"name": "block", "origin": [0, 0, 0.1], "shape": {"box": [0.12, 0.1, 0.3]},
                    "pose": {"position": [0, 0, 0.1]}}],
        "object": "block", "close": {"joints": ["q1", "q2"], "friction": 0.5}}))
    return load_model(tmp_path / "g.yaml")


def test_closed_q_is_absolute_from_the_files_values(tmp_path):
    m = _pinch(tmp_path, {"q1": 0.3, "q2": 0.5})
    d = m.extra["close"].to_dict()
    assert d["closed_q"]["q1"] == pytest.approx(Q_STAR, abs=ATOL)
    assert d["closed_q"]["q2"] == pytest.approx(Q_STAR, abs=ATOL)
    assert d["closed_from"] == {"q1": 0.3, "q2": 0.5}
    moved = {k: v for f in d["fingers"] for k, v in f["moved"].items()}
    assert moved["q1"] == pytest.approx(Q_STAR - 0.3, abs=ATOL)
    assert moved["q2"] == pytest.approx(Q_STAR - 0.5, abs=ATOL)
    text = m.extra["close"].text()
    q1 = d["closed_q"]["q1"]
    assert f"q1 {q1:.6g} (+{q1 - 0.3:.6g})" in text
    # without robot.q the start is the URDF's zero: the same absolute values
    d0 = _pinch(tmp_path, {}).extra["close"].to_dict()
    assert d0["closed_q"]["q1"] == pytest.approx(Q_STAR, abs=ATOL)


def test_close_moves_a_compound_link(tmp_path):
    # the LEAP-style link turned about y by q: its cubes' +x faces lie at x = 0.01 cos q + z sin q
    # for z in [0, 0.06]; a wall x = 0.04 is first reached by the top corner (z = 0.06, the corner
    # x-offset 0.01): 0.01 cos q + 0.06 sin q = 0.04
    _write(tmp_path, "leap.urdf", LEAP)
    _write(tmp_path, "w.yaml", yaml.safe_dump({
        "name": "wall", "robot": {"file": "leap.urdf"},
        "bodies": [{"name": "wall", "origin": [0.09, 0, 0.03], "shape": {"box": [0.1, 0.2, 0.2]},
                    "pose": {"position": [0.09, 0, 0.03]}}],
        "object": "wall", "close": {"joints": ["j"], "links": ["tip"], "friction": 0.5}}))
    m = load_model(tmp_path / "w.yaml")
    q = m.extra["close"].to_dict()["closed_q"]["j"]
    # 0.01 cos q + 0.06 sin q = 0.04  ⇔  sin(q + φ) = 0.04 / √(0.01² + 0.06²), φ = atan2(0.01, 0.06)
    want = math.asin(0.04 / math.hypot(0.01, 0.06)) - math.atan2(0.01, 0.06)
    assert q == pytest.approx(want, abs=ATOL)
    assert {c.hand for c in m.contacts} == {"tip"}
