"""Files as they are distributed: URDF and MJCF written in the style of published
robot descriptions (several collision elements a link, an XML declaration of
version 0.0, ``<mimic>`` on fixed joints, primitive geoms fitted to a mesh,
keyframes that leave soft equality loops open), each checked against something
independent: MuJoCo's own compiler, kinematics and ``efc_J`` on the original
file (its meshes written here so MuJoCo can read it as is), joint counts read
with the standard library, the geometry the file was built from.
"""
from __future__ import annotations

import struct
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from mobility.cli import main
from mobility.errors import InputError
from mobility.format import load_model
from mobility.format import world_document as world_document_of
from mobility.mechanism.analysis import analyze

mujoco = pytest.importorskip("mujoco")


def cube_stl(path: Path, half: float = 0.01) -> None:
    """A binary STL of the cube [-half, half]^3 (12 triangles), written by hand."""
    c = np.array([[x, y, z] for x in (-half, half) for y in (-half, half) for z in (-half, half)])
    tris = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
            (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    out = bytearray(80) + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *c[i]) for i in t) + b"\0\0"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(bytes(out))


def movable_joints(urdf: Path) -> tuple[int, int]:
    """(revolute/continuous/prismatic joints, those with a mimic of a movable joint), by ElementTree."""
    root = ET.fromstring(urdf.read_bytes().replace(b'version="0.0"', b'version="1.0"'))
    kinds = {j.get("name"): j.get("type") for j in root.findall("joint")}
    movable = [j for j in root.findall("joint") if j.get("type") in ("revolute", "continuous", "prismatic")]
    coupled = [j for j in movable if j.find("mimic") is not None
               and kinds.get(j.find("mimic").get("joint")) in ("revolute", "continuous", "prismatic")]
    return len(movable), len(coupled)


# --- URDF: a LEAP-style hand ------------------------------------------------------------------

LEAP = """<?xml version="0.0" ?>
<!-- a two-finger hand: boxes on every link, a mesh that is absent, mimic on a fixed tip joint -->
<robot name="leap_like">
  <link name="palm">
    <collision><origin xyz="0 0 0.01"/><geometry><box size="0.08 0.04 0.02"/></geometry></collision>
    <collision><origin xyz="0.03 0 0.03"/><geometry><box size="0.02 0.04 0.02"/></geometry></collision>
    <collision><geometry><mesh filename="package://leap/meshes/palm_lower.stl"/></geometry></collision>
  </link>
  <link name="left"><collision><origin xyz="0 0 0.03"/><geometry><box size="0.01 0.02 0.06"/></geometry></collision>
    <collision><origin xyz="0.01 0 0.055"/><geometry><box size="0.01 0.02 0.01"/></geometry></collision></link>
  <link name="left_tip"><collision><geometry><mesh filename="meshes/absent_tip.stl"/></geometry></collision></link>
  <link name="right"><collision><origin xyz="0 0 0.03"/><geometry><box size="0.01 0.02 0.06"/></geometry></collision>
    <collision><origin xyz="-0.01 0 0.055"/><geometry><box size="0.01 0.02 0.01"/></geometry></collision></link>
  <joint name="left_j" type="revolute"><parent link="palm"/><child link="left"/>
    <origin xyz="-0.03 0 0.02"/><axis xyz="0 1 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="left_tip_j" type="fixed"><parent link="left"/><child link="left_tip"/>
    <origin xyz="0 0 0.06"/><mimic joint="left_j" multiplier="1"/></joint>
  <joint name="right_j" type="revolute"><parent link="palm"/><child link="right"/>
    <origin xyz="0.03 0 0.02"/><axis xyz="0 1 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
    <mimic joint="left_j" multiplier="-1"/></joint>
</robot>
"""


@pytest.fixture
def leap(tmp_path):
    p = tmp_path / "leap_like.urdf"
    p.write_text(LEAP)
    return p


def test_urdf_as_distributed_is_read(leap, capsys):
    """version="0.0", a mimic on a fixed joint, several collision elements: read, and the
    mobility is the movable joints less the couplings between movable joints."""
    m = load_model(leap)
    err = capsys.readouterr().err
    n, coupled = movable_joints(leap)
    assert analyze(m).mobility == n - coupled == 1
    assert "<mimic> on 1 fixed or floating joint ignored" in err and "'left_tip_j'" in err


def test_every_collision_element_is_a_shape(leap, capsys):
    """Each box is posed where the file puts it (link frame at q = 0 times the collision origin);
    the absent meshes leave out their element alone; one summary line, the list with --verbose."""
    doc = world_document_of(leap)
    err = capsys.readouterr().err

    def world(b):  # [(box size, world position)] of a body entry: one shape, or a compound's elements
        R, p = np.array(b["pose"]["rotation"]), np.array(b["pose"]["position"])
        if isinstance(b["shape"], dict):
            return [(b["shape"]["box"], p)]
        return [(e["box"], R @ np.array(e["pose"]["position"]) + p) for e in b["shape"]]

    placed = {b["name"]: world(b) for b in doc["bodies"] if isinstance(b, dict) and "shape" in b}
    expected = {"palm": [([0.08, 0.04, 0.02], [0, 0, 0.01]), ([0.02, 0.04, 0.02], [0.03, 0, 0.03])],
                "left": [([0.01, 0.02, 0.06], [-0.03, 0, 0.05]), ([0.01, 0.02, 0.01], [-0.02, 0, 0.075])],
                "right": [([0.01, 0.02, 0.06], [0.03, 0, 0.05]), ([0.01, 0.02, 0.01], [0.02, 0, 0.075])]}
    assert set(placed) == set(expected)  # the links themselves: no part bodies, no welds
    for name, elements in expected.items():
        assert len(placed[name]) == len(elements), name
        for (size, pos), (size_w, pos_w) in zip(elements, placed[name]):
            assert np.allclose(size_w, size) and np.allclose(pos_w, pos), name
    assert not [j for j in doc["joints"] if j["name"].endswith("_weld")]
    lines = [ln for ln in err.splitlines() if "collision mesh" in ln]
    assert len(lines) == 1 and "2 collision meshes left out" in lines[0]
    assert "1 keeps other collision shapes, 1 has none" in lines[0] and "--verbose" in lines[0]
    assert main(["--verbose", "convert", str(leap)]) == 0
    err = capsys.readouterr().err
    assert "link 'palm' collision 3 mesh 'package://leap/meshes/palm_lower.stl' not found; left out, " \
           "the link keeps 2 boxes" in err
    assert "link 'left_tip' collision 1 mesh 'meshes/absent_tip.stl' not found; left out, " \
           "the link keeps no collision shape" in err


def test_urdf_parts_do_not_change_the_answer(leap):
    """A link of several collision elements is one body: count, rank and mobility are
    those of the same file with one collision element a link."""
    import re
    single = leap.with_name("single.urdf")
    single.write_text(re.sub(r"(</collision>)\s*<collision>.*?</collision>", r"\1", LEAP, flags=re.S))
    a, b = analyze(load_model(leap)), analyze(load_model(single))
    assert (a.mobility, a.dependent, a.count) == (b.mobility, b.dependent, b.count)


def test_urdf_limits_warned(leap, capsys):
    load_model(leap, q={"left_j": "0.7"})
    err = capsys.readouterr().err
    # right_j mimics left_j with multiplier -1: -0.7, outside its limit as well
    assert "outside the URDF <limit>: left_j = 0.7 outside [-0.5, 0.5]; right_j = -0.7 outside" in err
    load_model(leap, q={"left_j": "0.4"})
    assert "outside" not in capsys.readouterr().err


def test_declaration_only_at_the_start_is_touched(tmp_path):
    p = tmp_path / "x.urdf"
    p.write_text('<robot name="x"><link name="a"/></robot>\n<?xml version="0.0"?>')
    with pytest.raises(InputError):
        load_model(p)


# --- MJCF: a Piper/Cassie-style model ---------------------------------------------------------

PIPER = """<mujoco model="piper_like">
  <compiler meshdir="assets" angle="radian"/>
  <default>
    <default class="visual"><geom contype="0" conaffinity="0" group="2"/></default>
    <default class="collision"><geom group="3"/></default>
  </default>
  <asset>
    <mesh name="link_mesh" file="link.stl"/>
    <mesh name="pad_mesh" file="pad.stl" scale="2 2 2"/>
    <mesh name="gone" file="gone.stl"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <body name="base" pos="0 0 0.1">
      <geom class="visual" type="mesh" mesh="link_mesh"/>
      <geom class="collision" type="box" size="0.05 0.05 0.02"/>
      <body name="crank" pos="0 0 0.02">
        <joint name="A" type="hinge" axis="0 1 0"/>
        <geom class="collision" type="capsule" fromto="0 0 0 0 0 0.1" size="0.01"/>
        <geom class="collision" type="capsule" mesh="link_mesh"/>
        <body name="coupler" pos="0 0 0.1">
          <joint name="B" type="hinge" axis="0 1 0"/>
          <geom class="collision" type="cylinder" fromto="0 0 0 0.1 0 0" size="0.01"/>
          <geom class="collision" type="ellipsoid" size="0.01 0.02 0.03" pos="0.05 0 0"/>
        </body>
      </body>
      <body name="rocker" pos="0.1 0 0.02">
        <joint name="D" type="hinge" axis="0 1 0"/>
        <geom class="collision" type="sphere" size="0.015" pos="0 0 0.1"/>
        <geom class="collision" type="mesh" mesh="pad_mesh" pos="0 0.02 0.05" euler="0 0 1.5707963267948966"/>
        <geom class="collision" type="mesh" mesh="gone"/>
        <body name="finger" pos="0 0 0.1">
          <joint name="F" type="hinge" axis="0 1 0" range="-0.3 0.3"/>
          <joint name="G" type="hinge" axis="1 0 0"/>
          <geom class="collision" type="box" size="0.005 0.01 0.02" pos="0 0 0.02"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="loop" body1="coupler" body2="rocker" anchor="0.1 0 0"/>
    <joint name="tie" joint1="G" joint2="F" polycoef="0 -0.5 0 0 0"/>
  </equality>
  <keyframe>
    <key name="recorded" qpos="0.2 -0.197 0.2 0 0"/>
  </keyframe>
</mujoco>
"""


@pytest.fixture
def piper(tmp_path):
    p = tmp_path / "piper_like.xml"
    p.write_text(PIPER)
    cube_stl(tmp_path / "assets" / "link.stl")
    cube_stl(tmp_path / "assets" / "pad.stl")
    return p


def raw_mujoco(path: Path):
    """MuJoCo on the original file, its meshes read (gone.stl written empty of meaning: a cube)."""
    cube_stl(path.parent / "assets" / "gone.stl")
    try:
        return mujoco.MjModel.from_xml_path(str(path))
    finally:
        (path.parent / "assets" / "gone.stl").unlink()


def raw_rank(model, qpos) -> tuple[int, int]:
    """nv and rank of MuJoCo's efc_J at qpos after MuJoCo's own projection: Newton steps on
    efc_pos with mj_integratePos, written here (contacts and limits off)."""
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT) | int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    d = mujoco.MjData(model)
    d.qpos[:] = qpos
    for _ in range(50):
        mujoco.mj_forward(model, d)
        J = np.array(d.efc_J).reshape(d.nefc, model.nv)
        r = np.array(d.efc_pos[:d.nefc])
        if np.abs(r).max() < 1e-13:
            break
        mujoco.mj_integratePos(model, d.qpos, -np.linalg.pinv(J) @ r, 1.0)
    s = np.linalg.svd(J, compute_uv=False)
    return model.nv, int((s > 1e-9 * s[0]).sum()), np.abs(r).max()


def test_mjcf_fitted_primitive_and_keyframe(piper, capsys):
    """A capsule fitted to a mesh and absent meshes do not stop the import; the keyframe's open
    loop is assembled; the mobility is MuJoCo's nv − rank(efc_J) at the closed configuration,
    and the package's own oracle assembles the same way."""
    from mobility.importers.mujoco_oracle import mujoco_mobility
    raw = raw_mujoco(piper)
    nv, rank, residual = raw_rank(raw, raw.key_qpos[0])
    assert residual < 1e-12
    r = analyze(load_model(piper, keyframe="recorded"))
    err = capsys.readouterr().err
    assert "assembled:" in err and "1 of them primitive geoms fitted to a mesh" in err
    assert r.mobility == nv - rank == 2
    assert mujoco_mobility(piper, "recorded") == (nv, rank)
    assert analyze(load_model(piper)).mobility == nv - rank


def test_mjcf_geoms_are_shapes(piper, capsys):
    """Every colliding geom but the fitted capsule, the ellipsoid of unequal radii and the absent
    mesh is a shape, where MuJoCo's own kinematics puts it (geom_xpos, geom_xmat at qpos0;
    a mesh at its written frame: MuJoCo recentres the mesh, so the written pose is checked)."""
    raw = raw_mujoco(piper)
    d = mujoco.MjData(raw)
    mujoco.mj_kinematics(raw, d)
    doc = world_document_of(piper)
    err = capsys.readouterr().err
    assert "1 meshes absent" in err and "1 ellipsoids of unequal radii" in err
    bodies = {b["name"]: b for b in doc["bodies"] if isinstance(b, dict)}
    gid: dict = {}  # (body, type) -> its first geom of that type
    for g in range(raw.ngeom):
        gid.setdefault((raw.body(int(raw.geom_bodyid[g])).name, int(raw.geom_type[g])), g)
    G = mujoco.mjtGeom

    def placed(b, k=0):  # (shape, world position, world rotation) of element k of a body entry
        R, p = np.array(b["pose"]["rotation"]), np.array(b["pose"]["position"])
        if isinstance(b["shape"], dict):
            return b["shape"], p, R
        e = b["shape"][k]
        Re, pe = np.array(e["pose"]["rotation"]), np.array(e["pose"]["position"])
        return {key: v for key, v in e.items() if key != "pose"}, R @ pe + p, R @ Re

    def at(name, body, kind, shape):
        g = gid[(body, int(kind))]
        got, p, R = placed(bodies[name])
        assert got == shape, name
        assert np.allclose(p, d.geom_xpos[g], atol=1e-12), name
        assert np.allclose(R, d.geom_xmat[g].reshape(3, 3), atol=1e-12), name

    at("base", "base", G.mjGEOM_BOX, {"box": [0.1, 0.1, 0.04]})
    at("crank", "crank", G.mjGEOM_CAPSULE, {"capsule": {"radius": 0.01, "length": 0.1}})
    at("coupler", "coupler", G.mjGEOM_CYLINDER, {"cylinder": {"radius": 0.01, "length": pytest.approx(0.1)}})
    at("rocker", "rocker", G.mjGEOM_SPHERE, {"sphere": 0.015})
    at("finger", "finger", G.mjGEOM_BOX, {"box": [0.01, 0.02, 0.04]})
    assert len(bodies["rocker"]["shape"]) == 2  # the rocker's sphere and pad: one compound
    pad, p, R = placed(bodies["rocker"], 1)
    assert pad == {"mesh": {"path": "assets/pad.stl", "scale": 2.0}}
    assert np.allclose(p, [0.1, 0.02, 0.17])
    assert np.allclose(R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)
    floor = doc["bodies"][0]  # the plane: a box whose top face is z = 0
    assert floor["shape"] == {"box": [1.0, 1.0, 1.0]} and np.allclose(floor["pose"]["position"], [0, 0, -0.5])
    assert isinstance(bodies["crank"]["shape"], dict)  # the fitted capsule: left out with its mesh
    assert set(bodies) - {"world", "base", "crank", "coupler", "rocker", "finger"} \
        == {"finger/F"}  # the virtual body of the first of finger's two joints: no geom


def test_mjcf_equality_joint_moves_its_partner(piper, capsys):
    """--q F moves G by the equality's polynomial (G = −0.5 F); G alone is refused, naming F;
    the refusal of an unknown name lists the joints that may be set; F outside its range: warned."""
    doc = world_document_of(piper, q={"F": "0.4"})
    err = capsys.readouterr().err
    assert "F = 0.4 outside [-0.3, 0.3]" in err
    raw = raw_mujoco(piper)
    d = mujoco.MjData(raw)
    d.qpos[:] = [0, 0, 0, 0.4, -0.2]
    mujoco.mj_kinematics(raw, d)
    box = raw.body("finger").id
    g = next(g for g in range(raw.ngeom) if raw.geom_bodyid[g] == box)
    assert np.allclose(next(b for b in doc["bodies"] if isinstance(b, dict) and b["name"] == "finger")
                       ["pose"]["position"], d.geom_xpos[g], atol=1e-12)
    with pytest.raises(InputError, match="follows 'F'"):
        load_model(piper, q={"G": "0.1"})
    with pytest.raises(InputError) as e:
        load_model(piper, q={"nope": "1"})
    assert e.value.expected.endswith("model: A, B, D, F")


def test_mjcf_hand_grasps(tmp_path, capsys):
    """An MJCF two-finger hand with box pads closed on a sphere: the contacts are found from the
    geoms (the pads' inner faces touch the sphere at x = ±r), and the grasp is analysed."""
    from mobility.grasp import grasp_matrices
    (tmp_path / "hand.xml").write_text("""<mujoco model="pinch">
  <worldbody>
    <body name="palm"><geom type="box" size="0.05 0.01 0.005" pos="0 0 -0.005"/>
      <body name="left" pos="-0.04 0 0"><joint name="l" type="slide" axis="1 0 0"/>
        <geom type="box" size="0.005 0.01 0.03" pos="-0.005 0 0.03"/></body>
      <body name="right" pos="0.04 0 0"><joint name="r" type="slide" axis="-1 0 0"/>
        <geom type="box" size="0.005 0.01 0.03" pos="0.005 0 0.03"/></body>
    </body>
  </worldbody>
</mujoco>""")
    (tmp_path / "grasp.yaml").write_text("""name: pinch
robot: {file: hand.xml}
bodies:
  - {name: ball, shape: {sphere: 0.04}, pose: {position: [0, 0, 0.03]}}
object: ball
contacts:
  - {name: left_tip, bodies: [left, ball], model: hard_finger, friction: 0.5}
  - {name: right_tip, bodies: [right, ball], model: hard_finger, friction: 0.5}
""")
    g = grasp_matrices(load_model(tmp_path / "grasp.yaml"))
    assert np.allclose(sorted(g.points.tolist()), [[-0.04, 0, 0.03], [0.04, 0, 0.03]], atol=1e-9)
    assert main(["grasp", str(tmp_path / "grasp.yaml")]) == 0


# --- batch walks model files -----------------------------------------------------------------

def test_batch_walks_model_files(tmp_path, leap, piper):
    from mobility.check import collect_files
    (tmp_path / "notes.txt").write_text("x")
    (tmp_path / "CAPS.URDF").write_text(LEAP)
    got = [p.name for p in collect_files([tmp_path])]
    assert got == sorted(["CAPS.URDF", "leap_like.urdf", "piper_like.xml"])
