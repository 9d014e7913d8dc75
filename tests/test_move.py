"""mobility move: idle freedoms projected out, freedoms of multi-freedom joints,
every branch point along the path, and the refusals — each against a closed form.

The closed forms:

- RSSR (mechanisms/rssr.yaml): crank point B(θ) = (cos θ, sin θ, 1/2) about z,
  rocker point C(φ) = (2, 3 − sin φ, cos φ) about the x axis through (3, 3, 0);
  the coupler keeps |BC|² = 10.25, i.e. 2(3 − sin θ) sin φ + cos φ =
  (2 − cos θ)² + (3 − sin θ)² − 9, solved as φ = atan2(a, 1) ± acos(c/√(a²+1)).
- Delta (mechanisms/delta.yaml): each arm carries a parallelogram, so the
  platform only translates: its rotation stays the identity.
- Change-point four-bar (mechanisms/four_bar_change_point.yaml): the pivots are
  collinear only when the crank points back along the ground line (the other
  collinear crank angle does not close: |BD| = 3 is neither 4 + 3 nor 4 − 3),
  so every change point is at crank angle ≡ the file's (mod 2π).
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from mobility.cli import main
from mobility.format import load_model, loads_model
from mobility.mechanism.continuation import move
from mobility.check import catalog_path


def _rot(axis, q):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(q) * K + (1 - np.cos(q)) * K @ K


def _cli(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


# -- idle freedoms projected out -------------------------------------------------------

def test_rssr_driven_by_its_crank_follows_the_closure_equation():
    m = load_model(catalog_path("rssr"))
    p = move(m, drive="R1", steps=40, step=0.1)
    assert p.idle == 1 and p.held == () and max(q.residual for q in p.path) < 1e-8
    th = np.array([q.joints["R1"] for q in p.path])
    assert th.max() > 2.0                                  # the crank turns (to its toggle)
    for q in p.path:
        t, phi = q.joints["R1"], -q.joints["R2"]          # R2's parent is the rocker
        a, c = 2 * (3 - np.sin(t)), (2 - np.cos(t)) ** 2 + (3 - np.sin(t)) ** 2 - 9
        base, half = np.arctan2(a, 1.0), np.arccos(np.clip(c / np.hypot(a, 1.0), -1, 1))
        roots = np.array([base + half, base - half])
        err = np.abs((roots - phi + np.pi) % (2 * np.pi) - np.pi)
        assert err.min() < 1e-8
    # toggles of the crank are found where its rate vanishes
    assert {e.kind for e in p.events} <= {"input_singularity"}


def test_rssr_along_one_turns_the_crank_not_the_coupler_spin():
    m = load_model(catalog_path("rssr"))
    p = move(m, steps=10, step=0.1)
    assert abs(p.path[-1].joints["R1"]) > 0.3 and abs(p.path[-1].joints["R2"]) > 0.05


@pytest.mark.parametrize("along", [1, 2, 3])
def test_delta_moves_and_its_platform_stays_parallel_to_the_base(along):
    m = load_model(catalog_path("delta"))
    p = move(m, along=along, steps=12, step=0.05)
    assert len(p.path) == 13 and not any(e.kind == "lock_up" for e in p.events)
    assert p.idle == 6 and len(p.held) == 2
    moved = np.linalg.norm(p.path[-1].poses["platform"][:3, 3])
    assert moved > 0.02
    for q in p.path:
        assert np.allclose(q.poses["platform"][:3, :3], np.eye(3), atol=1e-8)
        assert q.residual < 1e-8


BALL = """
name: ball between two universal-jointed fingers
space: spatial
bodies: [ground, f1, f2, ball]
joints:
  - {name: R1, type: revolute, bodies: [ground, f1], point: [-2, 0, 0], axis: [0, 1, 0]}
  - {name: R2, type: revolute, bodies: [ground, f2], point: [2, 0, 0], axis: [0, 1, 0]}
  - {name: U1, type: universal, bodies: [f1, ball], point: [-1, 0, 0], axes: [[0, 0, 1], [1, 0, 0]]}
  - {name: U2, type: universal, bodies: [f2, ball], point: [1, 0, 0], axes: [[0, 0, 1], [1, 0, 0]]}
"""


def test_ball_spinning_between_two_universal_fingertips_is_a_finite_motion():
    """The ball's only motion is its spin about the centre line (x) through the
    two fingertip universal joints: traced, the ball turns about x by the
    arclength, the fingers stay."""
    m = loads_model(BALL)
    p = move(m, steps=20, step=0.1)
    assert len(p.path) == 21 and not p.events
    angles = []
    for q in p.path:
        R = q.poses["ball"][:3, :3]
        assert np.allclose(R[:, 0], [1, 0, 0], atol=1e-9)            # about the centre line
        angles.append(np.arctan2(R[2, 1], R[1, 1]))
        assert np.allclose(q.poses["ball"][:3, 3], 0, atol=1e-8)     # centre stays
        assert abs(q.joints["R1"]) < 1e-9 and abs(q.joints["R2"]) < 1e-9
    turn = np.unwrap(angles) * np.sign(np.unwrap(angles)[-1])
    assert np.all(np.diff(turn) > 0) and turn[-1] > 1.0


# -- freedoms of multi-freedom joints --------------------------------------------------

def _single(jtype, extra):
    return loads_model(f"""
space: spatial
bodies: [ground, b]
joints:
  - {{name: J, type: {jtype}, bodies: [ground, b], point: [0.5, 0, 0], {extra}}}
""")


@pytest.mark.parametrize("jtype, extra, spec, axis", [
    ("universal", "axes: [[0, 0, 1], [1, 0, 0]]", "J:1", [0, 0, 1]),
    ("universal", "axes: [[0, 0, 1], [1, 0, 0]]", "J:2", [1, 0, 0]),
    ("spherical", "", "J:1", [1, 0, 0]),
    ("spherical", "", "J:3", [0, 0, 1]),
    ("cylindrical", "axis: [0, 1, 0]", "J:1", [0, 1, 0]),
    ("planar", "axis: [0, 0, 1]", "J:3", [0, 0, 1]),
])
def test_rotation_freedom_drives_with_the_others_held(jtype, extra, spec, axis):
    m = _single(jtype, extra)
    p = move(m, drive=spec, steps=8, step=0.1, max_step=0.1)
    assert p.drive == spec and len(p.path) == 9
    q = np.array([pt.joints.get(spec, pt.joints.get("J")) for pt in p.path])
    assert np.all(np.diff(q) > 0)                           # the driven value increases
    for pt, qk in zip(p.path, q):
        T = pt.poses["b"]
        assert np.allclose(T[:3, :3], _rot(axis, qk), atol=1e-8)
        # the joint point stays put: a rotation through it
        P = np.array([0.5, 0, 0])
        assert np.allclose(T[:3, :3] @ P + T[:3, 3], P, atol=1e-8)


@pytest.mark.parametrize("jtype, extra, spec, direction", [
    ("cylindrical", "axis: [0, 1, 0]", "J:2", [0, 1, 0]),
    ("planar", "axis: [0, 0, 1]", "J:1", [1, 0, 0]),     # u = x for a normal along z
    ("planar", "axis: [0, 0, 1]", "J:2", [0, 1, 0]),
])
def test_slide_freedom_drives(jtype, extra, spec, direction):
    m = _single(jtype, extra)
    p = move(m, drive=spec, steps=6, step=0.1, max_step=0.1)
    for pt in p.path:
        T = pt.poses["b"]
        assert np.allclose(T[:3, :3], np.eye(3), atol=1e-9)
        assert np.allclose(T[:3, 3], pt.joints[spec] * np.array(direction, float), atol=1e-9)
    assert p.path[-1].joints[spec] > 0.1


def test_rssr_held_by_a_ball_joint_freedom():
    """The RSSR driven by the rocker's ball joint about x (a freedom of S2)
    still obeys the closure equation."""
    m = load_model(catalog_path("rssr"))
    p = move(m, drive="S2:1", steps=10, step=0.05)
    assert len(p.path) == 11
    for q in p.path:
        t, phi = q.joints["R1"], -q.joints["R2"]
        B = np.array([np.cos(t), np.sin(t), 0.5])
        C = np.array([2, 3 - np.sin(phi), np.cos(phi)])
        assert np.isclose(np.sum((C - B) ** 2), 10.25, atol=1e-8)


# -- every branch point along the path -------------------------------------------------

def _flat_crank_angle(m):
    """The crank angles (relative to the file's) where the four pivots are
    collinear, from the link lengths (closed form, see the module docstring)."""
    P = {j.name: np.asarray(j.point, float)[:2] for j in m.joints}
    g = np.linalg.norm(P["D"] - P["A"])
    a, b, c = (np.linalg.norm(P[u] - P[v]) for u, v in (("B", "A"), ("C", "B"), ("D", "C")))
    start = np.arctan2(*(P["B"] - P["A"])[::-1])
    out = []
    for th in (0.0, np.pi):                 # crank along the ground line, towards D or away
        bd = abs(g - a) if th == 0.0 else g + a
        if np.isclose(bd, b + c) or np.isclose(bd, abs(b - c)):
            out.append(th - start)
    return out


def test_change_point_four_bar_every_passage_is_a_branch_point_at_the_flat_angle():
    m = load_model(catalog_path("four_bar_change_point"))
    flat = _flat_crank_angle(m)
    assert len(flat) == 1
    p = move(m, along=1, steps=300, step=0.05)
    bps = [e for e in p.events if e.kind == "branch_point" and e.passage]
    assert len(bps) == 6 and p.events[0].passage == 0
    for i, e in enumerate(bps, 1):
        assert e.passage == i and e.follows == "same" and "came along" in e.detail
        assert e.rank == 7                      # the Jacobian loses rank there (8 elsewhere)
        d = (e.joints["A"] - flat[0] + np.pi) % (2 * np.pi) - np.pi
        assert abs(d) < 1e-5
    assert not any(e.kind == "lock_up" for e in p.events)


def _ratio(path, k):
    a, b = path[k].joints, path[k + 1].joints
    return (b["B"] - a["B"]) / (b["A"] - a["A"])


def test_switch_leaves_a_branch_point_along_the_other_branch():
    m = load_model(catalog_path("four_bar_change_point"))
    # the two branches' rate ratios B/A at the change point (the start)
    r1, r2 = (_ratio(move(m, along=k, steps=1, step=1e-4, max_step=1e-4).path, 0) for k in (1, 2))
    assert not np.isclose(r1, r2, rtol=0.1)
    same = move(m, along=1, steps=60, step=0.05)
    sw = move(m, along=1, steps=60, step=0.05, switch=1)
    e_same = next(e for e in same.events if e.passage == 1)
    e_sw = next(e for e in sw.events if e.passage == 1)
    assert e_sw.follows == "other" and np.isclose(e_sw.at, e_same.at, atol=1e-6)
    k = int(e_sw.at)
    before = _ratio(same.path, k - 2)
    after_same, after_sw = _ratio(same.path, k + 1), _ratio(sw.path, k + 1)
    assert np.isclose(after_same, before, rtol=0.05)
    other = r1 if np.isclose(before, r2, rtol=0.05) else r2
    assert np.isclose(after_sw, other, rtol=0.05)


# -- refusals --------------------------------------------------------------------------

@pytest.mark.parametrize("name, args, words", [
    ("four_bar_change_point", ["--along", "3"], "2 branches cross"),
    ("four_bar_planar", ["--along", "2"], "--along"),
    ("rssr", ["--along", "2"], "idle"),
    ("four_bar_planar", ["--drive", "A", "--range", "0.5,1"], "containing the start value"),
    ("planar_shaky_triad", [], "rigid: it moves instantaneously only (finite mobility 0)"),
    ("delta", ["--drive", "S1a_arm"], "S1a_arm:3"),
    ("delta", ["--drive", "S1a_arm:4"], "S1a_arm:1"),
    ("four_bar_change_point", ["--switch", "0"], "--switch"),
])
def test_refusals_exit_2_with_one_clear_message(capsys, name, args, words):
    code, out, err = _cli(capsys, "move", str(catalog_path(name)), "--steps", "3", *args)
    assert code == 2 and out == ""
    assert words in err and err.count("\n") == 1
    if "--switch" not in args:
        assert name in err                        # the file is named


def test_cli_json_events_carry_passage_and_branch_followed(capsys):
    code, out, _ = _cli(capsys, "move", str(catalog_path("four_bar_change_point")), "--steps", "60",
                        "--json", "--switch", "1")
    assert code == 0
    js = json.loads(out)
    js = js[0] if isinstance(js, list) else js
    bps = [e for e in js["events"] if e["kind"] == "branch_point"]
    assert [e["passage"] for e in bps] == [0, 1] and bps[1]["follows"] == "other"
    assert {"at", "kind", "rank", "joints"} <= set(bps[1])
