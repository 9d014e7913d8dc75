"""Model files: DH chains, URDF, MJCF, robots with objects (mobility.importers).

Each import is checked against the same mechanism written by hand in world
coordinates (tests/data/models/*_world.yaml, or the catalog), and MJCF models
against MuJoCo's own constraint Jacobian (efc_J rank, mobility = nv − rank).
"""
from __future__ import annotations

import json

from pathlib import Path

import numpy as np
import pytest

from mobility.cli import main
from mobility.errors import InputError
from mobility.format import load_model, loads_model
from mobility.format import world_document as world_document_of
from mobility.mechanism.analysis import analyze

DATA = Path(__file__).parent / "data" / "models"
CATALOG = Path(__file__).parent.parent / "mechanisms"


def answers(path, **kw):
    r = analyze(load_model(path, **kw))
    return r.count, r.rank, r.dependent, r.mobility


@pytest.mark.parametrize("dh, world", [
    ("wam_held_dh.yaml", "wam_held.yaml"),
    ("puma560_held_craig.yaml", "puma560_held.yaml"),
    ("puma560_held_craig_wrist_singular.yaml", "puma560_held_wrist_singular.yaml"),
])
def test_dh_tables_agree_with_catalog(dh, world):
    assert answers(DATA / dh) == answers(CATALOG / world)


def test_wam_dh_geometry_equals_catalog_axes():
    """The standard-DH forward kinematics reproduces the catalog's axes and points."""
    a, b = load_model(DATA / "wam_held_dh.yaml"), load_model(CATALOG / "wam_held.yaml")
    for ja, jb in zip(a.joints[:7], b.joints[:7]):
        assert np.allclose(ja.axis, jb.axis, atol=1e-12)
        assert np.allclose(ja.point, jb.point, atol=1e-12)


@pytest.mark.parametrize("model, world", [
    ("four_bar_urdf.yaml", "four_bar_world.yaml"),
    ("four_bar_connect.xml", "four_bar_connect_world.yaml"),
    ("gripper_mimic.urdf", "gripper_mimic_world.yaml"),
    ("gripper_linkage.xml", "gripper_linkage_world.yaml"),
    ("planar_slider.urdf", "planar_slider_world.yaml"),
    ("five_bar_dh.yaml", "five_bar_world.yaml"),
])
def test_model_files_agree_with_world_yaml(model, world):
    assert answers(DATA / model) == answers(DATA / world)


@pytest.mark.parametrize("name", ["four_bar_connect.xml", "gripper_linkage.xml", "mixed_joints.xml"])
def test_mjcf_mobility_equals_mujoco_efc_rank(name):
    from mobility.importers.mujoco_oracle import mujoco_mobility
    nv, rank = mujoco_mobility(DATA / name)
    assert answers(DATA / name)[3] == nv - rank


def test_two_connects_show_the_redundant_closure():
    r = analyze(load_model(DATA / "four_bar_connect.xml"))
    # 18 freedoms, 15 + 6 equations, rank 17: the two connects give 6 equations where a
    # revolute needs 5, and the planar loop adds its out-of-plane repeats
    assert (r.freedoms, r.constraints, r.rank, r.mobility) == (18, 21, 17, 1)
    sources = {row.source for row in r.dependent_constraints}
    assert sources & {"C_front", "C_back"}
    assert any({"C_front", "C_back"} <= set(s for g in d.carried for s in g[0]) for d in r.dependencies)
    assert any("two spherical joints" in c.text and c.kind == "spherical_pair"
               for d in r.dependencies for c in d.causes)


def test_door_on_two_connects_six_equations_for_five():
    from mobility.importers.mujoco_oracle import mujoco_mobility
    r = analyze(load_model(DATA / "door_two_connects.xml"))
    assert (r.freedoms, r.constraints, r.rank, r.dependent, r.mobility) == (6, 6, 5, 1, 1)
    nv, rank = mujoco_mobility(DATA / "door_two_connects.xml")
    assert nv - rank == r.mobility
    (dep,) = r.dependencies
    assert "two spherical joints between world and door" in " ".join(c.text for c in dep.causes) or \
        "two spherical joints between door and world" in " ".join(c.text for c in dep.causes)
    # the repeated equation is the force along the hinge line, carried by both
    assert {s for g in dep.carried for s in g[0]} == {"top", "bottom"}


def test_seven_r_urdf_held_keeps_its_self_motion():
    r = analyze(load_model(DATA / "wam7_held.yaml"))
    c = analyze(load_model(CATALOG / "wam_held.yaml"))
    assert (r.count, r.dependent, r.mobility) == (c.count, c.dependent, c.mobility) == (1, 0, 1)


def test_floating_base_only_when_asked():
    fixed, floating = analyze(load_model(DATA / "wam7.urdf")), analyze(load_model(DATA / "floating_arm.yaml"))
    assert (fixed.mobility, floating.mobility) == (7, 13)


def test_mjcf_joint_kinds():
    m = load_model(DATA / "mixed_joints.xml")
    kinds = {j.name: (j.type, j.locked) for j in m.joints}
    assert kinds["u1"] == kinds["u2"] == ("revolute", False)
    assert kinds["slide"][0] == "prismatic" and kinds["ball"][0] == "spherical"
    assert kinds["glue"][0] == "fixed" and kinds["tipj"] == ("revolute", True)
    assert "fly" not in kinds and "loose" in m.moving_bodies  # a free joint: a free body
    # the second hinge of body u goes through a virtual body
    assert [j.bodies if hasattr(j, "bodies") else (j.parent, j.child) for j in m.joints[:2]] == \
        [("world", "u/u1"), ("u/u1", "u")]


def test_real_world_urdf_loads_with_absent_meshes(capsys):
    m = load_model(DATA / "wam7.urdf")
    assert len(m.joints) == 8 and m.ground == "base"
    assert "not found" in capsys.readouterr().err


def test_mimic_coupling_counted_and_explained_when_dependent():
    # a parallelogram: the loop already makes the rocker turn with the crank, so a
    # coupling saying so is a dependent equation, and the analysis names it
    parallelogram = """
ground: g
bodies: [g, crank, coupler, rocker]
joints:
  - {name: A, type: R, bodies: [g, crank], point: [0, 0, 0], axis: [0, 0, 1]}
  - {name: B, type: R, bodies: [crank, coupler], point: [0, 1, 0], axis: [0, 0, 1]}
  - {name: C, type: R, bodies: [coupler, rocker], point: [2, 1, 0], axis: [0, 0, 1]}
  - {name: D, type: R, bodies: [g, rocker], point: [2, 0, 0], axis: [0, 0, 1]}
couplings: [{name: tie, joints: [D, A], ratio: """
    m = loads_model(parallelogram + "1}]\n")
    r = analyze(m)
    assert ("1 joint coupling × 1", -1) in r.tally
    assert r.mobility == 1  # the parallelogram's own freedom survives (ratio 1 is consistent)
    assert (r.count, r.rank, r.dependent) == (-3, 17, 4)  # 3 planar-loop repeats + the coupling
    tie = [d for d in r.dependencies if d.row.source == "tie"]
    assert tie and {"A", "D"} <= {s for g in tie[0].carried for s in g[0]}
    # a coupling the loop forbids (ratio 2) removes the motion
    m2 = loads_model(parallelogram + "2}]\n")
    assert analyze(m2).mobility == 0


def test_mimic_exact_rank_agrees():
    r = analyze(load_model(DATA / "gripper_mimic_world.yaml"), exact=True)
    assert r.mobility == 1 and r.exact["agrees"]


def test_grasp_jacobian_combines_mimic_columns():
    """J of the coupled hand = J_left − J_right of the same hand without the coupling."""
    from mobility.grasp import grasp_matrices
    coupled = grasp_matrices(load_model(DATA / "gripper_grasp_sphere.yaml"))
    doc = world_document_of(DATA / "gripper_grasp_sphere.yaml")
    del doc["couplings"]
    import yaml
    free = grasp_matrices(loads_model(yaml.safe_dump(doc), file="free", base_dir=DATA))
    assert coupled.J.shape[1] == 1 and free.J.shape[1] == 2
    assert np.allclose(coupled.J[:, 0], free.J[:, 0] - free.J[:, 1])
    # contacts detected on the pads' inner faces
    assert np.allclose(coupled.points, [[-0.04, 0, 0.1], [0.04, 0, 0.1]], atol=1e-6)


@pytest.mark.parametrize("name", ["gripper_grasp_box.yaml", "gripper_grasp_sphere.yaml",
                                  "gripper_grasp_mesh.yaml"])
def test_grasp_cli_runs(name, capsys):
    assert main(["grasp", str(DATA / name), "--json"]) == 0
    assert '"G"' in capsys.readouterr().out


def test_convert_round_trip(tmp_path, capsys):
    for name in ("gripper_mimic.urdf", "four_bar_connect.xml", "wam_held_dh.yaml"):
        out = tmp_path / (Path(name).stem + ".yaml")
        assert main(["convert", str(DATA / name), "-o", str(out)]) == 0
        assert answers(out) == answers(DATA / name)


def test_q_and_keyframe(capsys):
    # a --q that keeps the mimic gripper assembled moves its fingers
    m = load_model(DATA / "gripper_mimic.urdf", q={"left": "0.2"})
    assert m.joints[1].point.tolist() == [0.045, 0, 0]
    # a keyframe that opens the connect loop is refused, naming the equality
    with pytest.raises(InputError, match="equality 'C_front'"):
        load_model(DATA / "four_bar_connect.xml", keyframe="open")


def test_loop_residual_refused():
    doc = """
chains:
  - {name: a, rows: [{type: R, a: 1, alpha: 0, d: 0, q: 0}]}
  - {name: b, base: {position: [3, 0, 0]}, rows: [{type: R, a: 1, alpha: 0, d: 0, q: pi}]}
closures: [{name: meet, type: R, bodies: [a, b]}]
"""
    with pytest.raises(InputError, match="closures\\[0\\].*residual of 1 in position"):
        loads_model(doc)


def _bad(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


URDF_HEAD = '<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'


@pytest.mark.parametrize("name, text, where", [
    ("bad.urdf", "<robot name='r'><link name='a'>", "well-formed XML"),
    ("bad.urdf", URDF_HEAD + '<joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint></robot>',
     "joint 'j' type"),
    ("bad.urdf", URDF_HEAD + '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>'
     '<mimic joint="j2"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>'
     '<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><mimic joint="j1"/>'
     '<limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>', "mimic joints without a cycle"),
    ("bad.yaml", "chains: [{rows: [{type: R, a: 0, d: 0}]}]", "chains[0].rows[0].alpha"),
    ("bad.xml", "<mujoco><worldbody><body><joint type='hinge'/></body></worldbody", "MJCF"),
])
def test_bad_input_one_line_exit_2(tmp_path, capsys, name, text, where):
    p = _bad(tmp_path, name, text)
    assert main(["analyze", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(p) in err and where in err


def test_mimic_of_a_missing_joint_is_ignored_with_one_warning(tmp_path, capsys):
    """A <mimic> naming no joint of the model couples nothing (as ROS and MoveIt
    read it): one warning line, and the joint moves on its own (mobility 1: the
    one revolute; the fixed joint adds none)."""
    p = _bad(tmp_path, "m.urdf", URDF_HEAD + '<joint name="finger_2" type="revolute"><parent link="a"/>'
             '<child link="b"/><mimic joint="nope"/><limit lower="0" upper="1" effort="1" velocity="1"/>'
             '</joint><joint name="k" type="fixed"><parent link="b"/><child link="c"/></joint></robot>')
    assert main(["analyze", str(p), "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["mobility"] == 1
    assert len(err.strip().splitlines()) == 1 and "'finger_2' mimics 'nope'" in err


def test_unknown_q_name_exit_2(capsys):
    assert main(["analyze", str(DATA / "gripper_mimic.urdf"), "--q", "elbow=1"]) == 2
    err = capsys.readouterr().err
    assert "q.elbow" in err and "left" in err
    assert main(["analyze", str(DATA / "gripper_mimic.urdf"), "--q", "right=1"]) == 2
    assert "mimics 'left'" in capsys.readouterr().err


def test_three_finger_hand_couplings_and_closure():
    from mobility.grasp import analyze_grasp, grasp_matrices
    path = DATA / "three_finger_sphere.yaml"
    gm = grasp_matrices(load_model(path))
    doc = world_document_of(path)
    assert len(doc["couplings"]) == 3
    import yaml
    del doc["couplings"]
    free = grasp_matrices(loads_model(yaml.safe_dump(doc), file="free", base_dir=DATA))
    # each finger's column is its proximal plus its distal column (multiplier 1)
    assert gm.J.shape[1] == 3 and free.J.shape[1] == 6
    for k in range(3):
        assert np.allclose(gm.J[:, k], free.J[:, 2 * k] + free.J[:, 2 * k + 1])
    # fingertips touch the sphere on its equator at 0, 120, 240 degrees
    phi = 2 * np.pi * np.arange(3) / 3
    expected = np.column_stack([0.03 * np.cos(phi), 0.03 * np.sin(phi), np.full(3, 0.12)])
    assert np.allclose(gm.points, expected, atol=1e-6)
    # a frictionless 3-contact grasp can never be form closed (6 + 1 contacts needed)
    assert analyze_grasp(load_model(path)).to_dict()["force_closure"] is True
    fl = [dict(c) for c in doc["contacts"]]
    for c in fl:
        c.pop("friction", None)
        c["model"] = "frictionless"
    r = analyze_grasp(loads_model(yaml.safe_dump(dict(doc, contacts=fl)), file="fl", base_dir=DATA))
    assert r.to_dict()["force_closure"] is False


def test_palm_shape_kept_on_ground():
    doc = world_document_of(DATA / "gripper_mimic.urdf")
    assert doc["bodies"][0]["name"] == "palm" and "box" in doc["bodies"][0]["shape"]


def test_dh_q_option_and_json_convert(tmp_path, capsys):
    assert main(["analyze", str(DATA / "five_bar_dh.yaml"), "--q", "a_J1=pi/3", "--json"]) == 2
    assert "closures[0]" in capsys.readouterr().err  # moving one joint alone opens the loop
    out = tmp_path / "w.json"
    assert main(["convert", str(DATA / "five_bar_dh.yaml"), "--to", "json", "-o", str(out)]) == 0
    assert answers(out) == answers(DATA / "five_bar_world.yaml")


def test_mjcf_tree_kinematics_equal_mujoco():
    """Our forward kinematics of the MJCF tree reproduces MuJoCo's own xanchor,
    xaxis and body poses at a random configuration (hinge, slide, ball, free)."""
    import mujoco

    from mobility.importers.mjcf import compile_mjcf, mjcf_tree
    from mobility.importers.tree import forward_kinematics
    model, data = compile_mjcf(DATA / "mixed_joints.xml")
    rng = np.random.default_rng(7)
    for _ in range(3):
        qpos = model.qpos0 + rng.normal(size=model.nq) * 0.5
        for j in range(model.njnt):  # quaternions of ball and free joints normalised
            a = model.jnt_qposadr[j]
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL:
                qpos[a:a + 4] /= np.linalg.norm(qpos[a:a + 4])
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                qpos[a + 3:a + 7] /= np.linalg.norm(qpos[a + 3:a + 7])
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        tree = mjcf_tree(model, qpos, "mixed")
        poses = forward_kinematics(tree)
        joints = {j.name: j for j in tree.joints}
        for j in range(model.njnt):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
            tj = joints[name]
            T = poses[tj.parent] @ tj.origin
            if tj.type != "floating":
                assert np.allclose(T[:3, 3], data.xanchor[j], atol=1e-12)
            if tj.axis is not None:
                assert np.allclose(T[:3, :3] @ tj.axis, data.xaxis[j], atol=1e-12)
        for b in range(1, model.nbody):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
            child = poses[name]
            # MuJoCo's body frame is the tree frame times the last joint's anchor offset
            jn = model.body_jntnum[b]
            off = np.eye(4)
            if jn and model.jnt_type[model.body_jntadr[b] + jn - 1] != mujoco.mjtJoint.mjJNT_FREE:
                off[:3, 3] = -model.jnt_pos[model.body_jntadr[b] + jn - 1]
            M = child @ off
            assert np.allclose(M[:3, 3], data.xpos[b], atol=1e-12)
            assert np.allclose(M[:3, :3], data.xmat[b].reshape(3, 3), atol=1e-12)


def test_dh_prismatic_row_and_branch_from_a_link():
    """Hand-computed standard DH: link 1 turned by pi/2 puts frame 1 at (0, 1, 0); the P row
    slides along z_1 = z; a chain branching from link 1 starts at frame 1."""
    m = loads_model("""
chains:
  - {name: arm, rows: [{type: R, a: 1, alpha: 0, d: 0, q: pi/2}, {type: P, a: 0, alpha: 0, d: 0.5, q: 0.2}]}
  - {name: branch, parent: arm_link1, rows: [{type: R, a: 0.3, alpha: pi/2, d: 0}]}
""")
    j = {x.name: x for x in m.joints}
    assert j["arm_J2"].type == "prismatic" and np.allclose(j["arm_J2"].axis, [0, 0, 1])
    assert np.allclose(np.cross(j["arm_J2"].point - [0, 1, 0], [0, 0, 1]), 0, atol=1e-12)
    assert j["branch_J1"].parent == "arm_link1" and np.allclose(j["branch_J1"].point, [0, 1, 0], atol=1e-12)
    assert analyze(m).mobility == 3


# --- assembly of open loops ---------------------------------------------------------------------

def _circles(B, D, b, c):
    """C on the circles |C − B| = b, |C − D| = c, left of B→D (closed-form four-bar position)."""
    B, D = np.asarray(B, float), np.asarray(D, float)
    d = float(np.linalg.norm(D - B))
    l = (b * b - c * c + d * d) / (2 * d)
    e = (D - B) / d
    return B + l * e + np.sqrt(b * b - l * l) * np.array([-e[1], e[0]])


def _four_bar_points(m, names):
    pts = {j.name: np.asarray(j.point, float) for j in m.joints}
    return [pts[n] for n in names]


def test_mjcf_keyframe_assembles_to_the_closed_four_bar(capsys):
    """A keyframe with the crank 0.01 rad off (loop open by 0.017) assembles: the
    joints satisfy the closure equations and sit where the closed-form four-bar
    puts the coupler and rocker for the assembled crank angle."""
    from mobility.importers.mujoco_oracle import mujoco_mobility

    path = DATA / "crank_rocker_keyframe.xml"
    closed = load_model(path, keyframe="closed")
    assert capsys.readouterr().err == ""          # a closed keyframe assembles silently
    A, B, C, D = _four_bar_points(closed, ["A", "B", "C_front", "D"])
    assert np.allclose(B[:2], 0.5 * np.array([np.cos(0.6), np.sin(0.6)]), atol=1e-12)
    assert np.allclose(C[:2], _circles(B[:2], D[:2], 1.2, 0.8), atol=1e-9)

    m = load_model(path, keyframe="recorded")
    err = capsys.readouterr().err
    assert "assembled: loop joint 'C_front' was off by 0.0168 (position)" in err
    assert "joints moved B " in err and "largest loop residual now" in err
    A, B, C, Cb, D = _four_bar_points(m, ["A", "B", "C_front", "C_back", "D"])
    assert np.allclose(A, 0) and np.allclose(D, [1, 0, 0])
    assert np.allclose([C[2], Cb[2]], [0.1, -0.1], atol=1e-9) and np.allclose(C[:2], Cb[:2], atol=1e-9)
    for P, Q, length in ((A, B, 0.5), (B, C, 1.2), (D, C, 0.8)):   # the closure equations
        assert abs(np.linalg.norm((Q - P)[:2]) - length) < 1e-9
    theta = float(np.arctan2(B[1], B[0]))
    assert 0.6 < theta < 0.61                       # between the recorded joints' two angles
    C_closed = _circles(0.5 * np.array([np.cos(theta), np.sin(theta)]), [1, 0], 1.2, 0.8)
    assert np.allclose(C[:2], C_closed, atol=1e-9)  # coupler and rocker angles of the closed form
    assert all(np.allclose(j.axis, [0, 0, 1]) for j in m.joints if j.type == "revolute")
    r = analyze(m)
    assert (r.count, r.mobility) == (-3, 1)
    nv, rank = mujoco_mobility(path, keyframe="closed")
    assert nv - rank == r.mobility == 1


def test_mjcf_keyframe_too_far_refused(capsys):
    assert main(["analyze", str(DATA / "crank_rocker_keyframe.xml"), "--keyframe", "wrong"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "equality 'C_front'" in err and "residual of 0.666 in position" in err
    assert "closing it would move B" in err and "not imprecise" in err


def test_dh_q_assembles_or_refuses(capsys):
    path = DATA / "four_bar_dh.yaml"
    m = load_model(path, q={"a_J1": "0.03"})
    err = capsys.readouterr().err
    assert "assembled: loop joint 'meet' was off by" in err and "a_J1 " in err
    A, B, D = _four_bar_points(m, ["a_J1", "a_J2", "b_J1"])
    C = _four_bar_points(m, ["meet"])[0]
    for P, Q, length in ((A, B, 0.5), (B, C, 1.2), (D, C, 0.6)):
        assert abs(np.linalg.norm(Q - P) - length) < 1e-9
    theta = float(np.arctan2(B[1], B[0]))
    assert 0 < theta < 0.03
    assert np.allclose(C[:2], _circles(B[:2], D[:2], 1.2, 0.6), atol=1e-9)
    assert analyze(m).mobility == 1
    # crank at pi: coupler + rocker (1.8) cannot reach across ground + crank (2.5)
    assert main(["analyze", str(path), "--q", "a_J1=pi"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "closures[0]" in err and "residual of 3.35 in position" in err and "assembly cannot close it" in err


def test_held_arm_q_off_assembles_back(capsys):
    """The held PUMA is rigid at a regular pose: its closure has one solution
    nearby, so a joint set 0.01 rad off by --q opens the fixed hold in position
    and rotation and assembles back to the file's configuration exactly."""
    path = DATA / "puma560_held_craig.yaml"
    ref = load_model(path)
    m = load_model(path, q={"puma_J1": "2*atan(1/3) + 0.01"})
    err = capsys.readouterr().err
    assert "loop joint 'puma_held' was off by" in err and "and 0.01 rad (angle)" in err
    assert "joints moved puma_J1 -0.01 rad;" in err
    for j, k in zip(m.joints, ref.joints):
        assert np.allclose(j.point, k.point, atol=1e-9)
        assert (j.axis is None) == (k.axis is None)
        assert j.axis is None or np.allclose(j.axis, k.axis, atol=1e-9)


def test_assembly_keeps_couplings(capsys):
    """The MJCF gripper's drivers are tied (right = −left, equality joint): given
    off-tie and open, the assembly keeps the tie's ratio (the sum of the two
    crank angles stays what was given) while it closes both loops."""
    m = load_model(DATA / "gripper_linkage.xml", q={"l_drive": "0.02", "r_drive": "-0.01"})
    err = capsys.readouterr().err
    assert "assembled:" in err and "l_drive" in err and "r_drive" in err
    pts = {j.name: np.asarray(j.point, float) for j in m.joints}
    A_l, A_r = np.zeros(3), np.array([1.0, 0, 0])
    # a hinge about y turns the crank tip (0, 0, 1) to (sin φ, 0, cos φ)
    phi_l = np.arctan2(*(pts["l_B"] - A_l)[[0, 2]])
    phi_r = np.arctan2(*(pts["r_B"] - A_r)[[0, 2]])
    assert abs(phi_l - 0.02) > 1e-4 and abs(phi_r + 0.01) > 1e-4      # both cranks moved
    assert abs((phi_l + phi_r) - 0.01) < 1e-9                           # by opposite amounts
    assert analyze(m).mobility == 1


def test_weld_of_a_free_body_assembles_within_the_bound(capsys):
    """A weld left open in position and rotation by a keyframe (the fixed loop
    joint's child-end rotation) closes, the free body and the hinge sharing the
    0.05 rad (the minimum-norm correction: the hinge's and the box's turns add
    up to the gap); too far open is refused naming the equality."""
    import re as _re

    m = load_model(DATA / "free_box_weld.xml", keyframe="drift")
    err = capsys.readouterr().err
    assert "loop joint 'hold' was off by" in err and "and 0.05 rad (angle)" in err
    box = float(_re.search(r"box_free \+?(-?[0-9.e-]+) rad", err).group(1))
    arm = float(_re.search(r" A (-?[+]?[0-9.e-]+) rad", err).group(1))
    assert abs(box + abs(arm) - 0.05) < 2e-3 and box > 0.01 and abs(arm) > 0.01
    assert float(_re.search(r"residual now ([0-9.e+-]+)", err).group(1)) < 1e-12
    r = analyze(m)
    assert r.mobility == 1 and r.dependent == 0
    with pytest.raises(InputError, match="equality 'hold'.*closing it would move box_free"):
        load_model(DATA / "free_box_weld.xml", keyframe="far")


# --- joint values, rotations and DH link transforms, one definition each ----------------------

def _settable_urdf(path):
    """Revolute, continuous and prismatic joints without <mimic>, read with the standard library."""
    import xml.etree.ElementTree as ET
    return [j.get("name") for j in ET.parse(path).getroot().findall("joint")
            if j.get("type") in ("revolute", "continuous", "prismatic") and j.find("mimic") is None]


def _settable_mjcf(path):
    import mujoco
    m = mujoco.MjModel.from_xml_path(str(path))
    kinds = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    held = {int(m.eq_obj1id[e]) for e in range(m.neq)  # an equality joint sets its joint1
            if m.eq_active0[e] and int(m.eq_type[e]) == int(mujoco.mjtEq.mjEQ_JOINT)}
    return [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(m.njnt)
            if int(m.jnt_type[i]) in kinds and i not in held]


@pytest.mark.parametrize("path, settable, kinds", [
    (DATA / "gripper_mimic.urdf", _settable_urdf, "a revolute, continuous or prismatic joint"),
    (DATA / "mixed_joints.xml", _settable_mjcf, "a hinge or slide joint"),
    (DATA / "five_bar_dh.yaml", lambda p: ["a_J1", "a_J2", "b_J1", "b_J2"], "a revolute or prismatic joint"),
])
def test_q_checked_alike_by_every_reader(path, settable, kinds):
    # The same refusals, worded alike, whatever reads the file: an unknown name lists the
    # joints that can be set (found here from the file itself), a value beyond 1e100 or not
    # a number is refused at q.NAME.
    names = settable(path)
    with pytest.raises(InputError) as e:
        load_model(path, q={"nope": "1"})
    assert e.value.place == "q.nope" and e.value.expected == f"the name of {kinds} of the model: " + ", ".join(names)
    for bad in ("1e200", "x", "inf"):
        with pytest.raises(InputError) as e:
            load_model(path, q={names[0]: bad})
        assert e.value.place == f"q.{names[0]}"
        assert e.value.expected == "a finite number of magnitude at most 1e+100"


def _spong(a, alpha, d, theta):
    """Standard DH link matrix, written out [Spong, Hutchinson, Vidyasagar eq. 3.10]."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                     [0, sa, ca, d], [0, 0, 0, 1]])


def _craig(a, alpha, d, theta):
    """Modified DH link matrix, written out [Craig, Introduction to Robotics, eq. 3.6]."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d],
                     [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


@pytest.mark.parametrize("convention, closed", [("standard", _spong), ("modified", _craig)])
@pytest.mark.parametrize("revolute", [True, False])
def test_dh_link_split_at_the_joint_is_the_textbook_matrix(convention, closed, revolute):
    # before · M(q) · after is the textbook link matrix with θ + q (revolute) or d + q
    # (prismatic), M(q) the joint's motion about / along z of the frame `before` ends in.
    from mobility.importers.dh import dh_split, dh_transform
    from mobility.importers.tree import rotation, transform, translation
    rng = np.random.default_rng(3)
    for _ in range(5):
        a, alpha, d, theta, q = rng.uniform(-2, 2, 5)
        before, after = dh_split(convention, revolute, a, alpha, d, theta)
        assert np.allclose(before @ after, closed(a, alpha, d, theta), atol=1e-12)
        assert np.allclose(dh_transform(convention, a, alpha, d, theta), closed(a, alpha, d, theta), atol=1e-12)
        M = transform(rotation((0, 0, 1), q)) if revolute else translation((0, 0, q))
        moved = closed(a, alpha, d, theta + q) if revolute else closed(a, alpha, d + q, theta)
        assert np.allclose(before @ M @ after, moved, atol=1e-12)


def test_tree_rotations_are_the_matrix_exponential():
    # exp(θ [a]×) by scipy's Padé matrix exponential, for axes of any length and angles of
    # any size (0, tiny, past π), all in one call.
    from scipy.linalg import expm

    from mobility.importers.tree import rotations
    from mobility.screws import skew
    rng = np.random.default_rng(5)
    axes = rng.normal(size=(8, 3)) * rng.uniform(0.1, 10, (8, 1))
    angles = np.array([0.0, 1e-9, 0.3, -1.2, np.pi, 3.5, -7.0, 40.0])
    R = rotations(axes, angles)
    for a, th, Rk in zip(axes, angles, R):
        assert np.allclose(Rk, expm(th * skew(a / np.linalg.norm(a))), atol=1e-12)

