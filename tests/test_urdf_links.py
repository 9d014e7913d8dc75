"""URDF links as the file has them: a mimic naming no joint of the model couples nothing (the joint
moves on its own, warned), and a link of several collision elements stays one body, so the model
has the URDF's links and joints (checked by counting them in the file)."""
import re
from pathlib import Path

import pytest

from mobility.format import load_model
from mobility.mechanism.analysis import analyze

CHAIN = """<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
<joint name="q1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="Left_q2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/>
  <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  <mimic joint="q2_typo" multiplier="2" offset="0.1"/></joint></robot>"""


def test_mimic_of_an_unknown_joint_is_ignored(tmp_path, capsys):
    p = tmp_path / "r.urdf"
    p.write_text(CHAIN)
    m = load_model(p)
    err = capsys.readouterr().err
    assert "<mimic> naming a joint not in the model ignored on 1 joint" in err
    assert "'Left_q2' mimics 'q2_typo'" in err
    assert not m.extra.get("couplings")
    # two revolutes in a serial chain, no coupling: 2 × 6 − 2 × 5 = 2 freedoms
    assert analyze(m).mobility == 2
    # and it may be set like any joint
    load_model(p, q={"Left_q2": "0.3"})


HANDS = Path("/work/shared/hands")


@pytest.mark.skipif(not (HANDS / "bhand_model.urdf").exists(), reason="the shared hands are not here")
@pytest.mark.parametrize("name", ["bhand_model.urdf", "allegro_hand_right.urdf"])
def test_published_hands_have_their_links_as_bodies(name):
    text = (HANDS / name).read_text()
    links = len(re.findall(r"<link\b", text))
    joints = len(re.findall(r"<joint\b", text))
    m = load_model(HANDS / name)
    assert (len(m.bodies), len(m.joints)) == (links, joints)


def test_meshes_are_read_only_when_needed(tmp_path):
    # a link with a mesh (a tetrahedron written here) and no contact to detect: the mesh is not read
    (tmp_path / "t.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    (tmp_path / "m.urdf").write_text(CHAIN.replace('<link name="b"/>', '<link name="b"><collision><geometry>'
                                                   '<mesh filename="t.obj"/></geometry></collision></link>'))
    import subprocess
    import sys
    code = ("import sys; from mobility.format import load_model; from mobility.mechanism.analysis import analyze; "
            f"m = load_model({str(tmp_path / 'm.urdf')!r}); analyze(m); print('trimesh' in sys.modules); "
            "b = [b for b in m.bodies if b.name == 'b'][0]; print(len(b.shape.vertices))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["False", "4"]  # unread by the analysis; read (4 vertices) when asked
