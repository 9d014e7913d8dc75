"""Contacts from geometry: files with shapes and no contact points.

Done when a grasp with shapes and no points gives the same ``mobility analyze``
numbers, the same ``mobility grasp`` verdicts and the same G and J (up to contact
order) as the same grasp written with explicit contacts by hand from the analytic
geometry; ``contacts --write`` round-trips exactly; all of it also after a random
rigid move of the whole scene.
"""
from __future__ import annotations

import copy
import json
from fractions import Fraction

import numpy as np
import pytest
import yaml

from mobility.check import catalog_dir
from mobility.cli import main
from mechgen import rigid_move
from mobility.contacts_report import contacts_report, explicit_document, write_explicit
from mobility.errors import ArgumentError, InputError
from mobility.documents import read_document
from mobility.format import load_model, loads_model
from mobility.screws import frame_from_normal
from mobility.geometry.poses import rotation_from_quat
from mobility.grasp import analyze_grasp, grasp_matrices
from mobility.mechanism.analysis import analyze
from mobility.model import Contact

CAT = catalog_dir()
ANALYZE = ("freedoms", "constraints", "count", "rank", "dependent", "mobility", "idle")
VERDICTS = ("classes", "form_closure", "frictional_form_closure", "force_closure")

# --------------------------------------------------------------------------- the explicit twins
# Written by hand from the analytic geometry stated at the head of each catalog file.

S3 = "sqrt(3)"
TWIN_CONTACTS = {
    "geo_three_sphere_grasp_box": [
        {"name": "c1", "model": "hard_finger", "bodies": ["f1", "box"], "point": [1, 0, 0], "normal": [-1, 0, 0], "friction": 0.5},
        {"name": "c2", "model": "hard_finger", "bodies": ["f2", "box"], "point": [-1, 0, 0], "normal": [1, 0, 0], "friction": 0.5},
        {"name": "c3", "model": "hard_finger", "bodies": ["f3", "box"], "point": [0, 1, 0], "normal": [0, -1, 0], "friction": 0.5},
    ],
    "geo_box_on_table": [
        {"name": f"k{i}", "model": "frictionless", "bodies": ["ground", "box"], "point": [x, y, 0], "normal": [0, 0, 1]}
        for i, (x, y) in enumerate([(0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5), (0.5, -0.5)])
    ],
    "geo_sphere_v_block": [
        {"name": "left", "model": "hard_finger", "bodies": ["ground", "ball"], "point": [0, -2.4, -1.8], "normal": [0, 0.8, 0.6], "friction": 0.5},
        {"name": "right", "model": "hard_finger", "bodies": ["ground", "ball"], "point": [0, 2.4, -1.8], "normal": [0, -0.8, 0.6], "friction": 0.5},
    ],
    # the unit cube's bottom corners (sx/2, sy/2) turned by 30 degrees about z
    "geo_mesh_cube_on_table": [
        {"name": f"k{i}", "model": "hard_finger", "bodies": ["ground", "cube"], "friction": 0.5, "normal": [0, 0, 1],
         "point": [f"({sx}*{S3} - ({sy}))/4", f"({sx} + ({sy})*{S3})/4", 0]}
        for i, (sx, sy) in enumerate([(1, 1), (-1, 1), (-1, -1), (1, -1)])
    ],
    "geo_planar_block_on_floor": [
        {"name": "right", "model": "frictionless", "bodies": ["ground", "block"], "point": [1, 0], "normal": [0, 1]},
        {"name": "left", "model": "frictionless", "bodies": ["ground", "block"], "point": [-1, 0], "normal": [0, 1]},
    ],
}
SCENES = sorted(TWIN_CONTACTS)


def source_doc(stem: str) -> dict:
    path = CAT / f"{stem}.yaml"
    return read_document(path.read_text(encoding="utf-8"), str(path))


def twin_doc(stem: str) -> dict:
    doc = source_doc(stem)
    doc["contacts"] = copy.deepcopy(TWIN_CONTACTS[stem])
    return doc


def write(doc: dict, path) -> str:
    """Write ``doc`` to ``path``, its meshes (catalog files) copied next to it:
    mesh paths stay inside the file's folder."""
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    for b in doc["bodies"]:
        if isinstance(b, dict) and "mesh" in b.get("shape", {}):
            (path.parent / b["shape"]["mesh"]).write_bytes((CAT / b["shape"]["mesh"]).read_bytes())
    return str(path)


def random_move(seed: int, planar: bool):
    rng = np.random.default_rng(seed)
    if planar:
        a = rng.uniform(-np.pi, np.pi)
        R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        t = np.append(rng.uniform(-3, 3, 2), 0.0)
    else:
        R = rotation_from_quat(*rng.normal(size=4))
        t = rng.uniform(-3, 3, 3)
    return R, t


def blocks(model):
    """Per contact: (point, normal, G's columns, J's rows), from the grasp matrices."""
    gm = grasp_matrices(model)
    comp = np.asarray(gm.component_of)
    return [(c.point, c.normal, gm.G[:, comp == k], gm.J[comp == k, :]) for k, c in enumerate(model.contacts)]


def assert_same_grasp(a, b, matrices=True, atol=1e-9):
    """Same analyze numbers, grasp verdicts, and G, J up to contact order."""
    ra, rb = analyze(a).to_dict(), analyze(b).to_dict()
    assert {k: ra[k] for k in ANALYZE} == {k: rb[k] for k in ANALYZE}
    assert ra["contacts"] == rb["contacts"]
    ga, gb = analyze_grasp(a).to_dict(), analyze_grasp(b).to_dict()
    assert {k: ga[k] for k in VERDICTS} == {k: gb[k] for k in VERDICTS}
    if not matrices:
        return
    Ba, Bb = blocks(a), blocks(b)
    used = set()
    for p, n, G, J in Ba:
        k = min((k for k in range(len(Bb)) if k not in used), key=lambda k: np.linalg.norm(Bb[k][0] - p))
        used.add(k)
        q, m, H, K = Bb[k]
        assert np.allclose(p, q, atol=atol) and np.allclose(n, m, atol=atol)
        assert np.allclose(G, H, atol=atol) and np.allclose(J, K, atol=atol)


# --------------------------------------------------------------------------- done-when

@pytest.mark.parametrize("stem", SCENES)
def test_detected_grasp_equals_explicit_twin(stem, tmp_path):
    detected = load_model(CAT / f"{stem}.yaml")
    twin = load_model(write(twin_doc(stem), tmp_path / "twin.yaml"))
    assert all(c.detected for c in detected.contacts) and not any(c.detected for c in twin.contacts)
    assert len(detected.contacts) == len(TWIN_CONTACTS[stem])
    assert_same_grasp(detected, twin)


@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("stem", SCENES)
def test_same_after_a_rigid_move(stem, seed, tmp_path):
    src = source_doc(stem)
    R, t = random_move(seed, src.get("space") == "planar")
    base = load_model(write(src, tmp_path / "src.yaml"))
    detected = load_model(write(rigid_move(src, R, t), tmp_path / "moved.yaml"))
    twin = load_model(write(rigid_move(twin_doc(stem), R, t), tmp_path / "twin.yaml"))
    assert_same_grasp(detected, twin)
    assert_same_grasp(detected, base, matrices=False)  # numbers and verdicts (G is in world axes)
    # the order of the expanded contacts follows the scene: contact k moved = contact k moved
    assert [c.name for c in detected.contacts] == [c.name for c in base.contacts]
    for c, c0 in zip(detected.contacts, base.contacts):
        assert np.allclose(c.point, R @ c0.point + t, atol=1e-9)
        assert np.allclose(c.normal, R @ c0.normal, atol=1e-9)


@pytest.mark.parametrize("seed", [None, 3])
@pytest.mark.parametrize("stem", SCENES)
def test_write_round_trip(stem, seed, tmp_path):
    src = source_doc(stem)
    if seed is not None:
        src = rigid_move(src, *random_move(seed, src.get("space") == "planar"))
    (tmp_path / "scene").mkdir()
    path = write(src, tmp_path / "scene" / "src.yaml")
    model = load_model(path)
    out = tmp_path / "explicit.yaml"  # a folder above: mesh paths rebased into scene/
    write_explicit(model, path, out)
    again = load_model(out)
    assert not any(c.detected for c in again.contacts)
    for c, d in zip(model.contacts, again.contacts, strict=True):
        assert (c.name, c.model, c.hand, c.object, c.friction, c.torsion) == \
               (d.name, d.model, d.hand, d.object, d.friction, d.torsion)
        assert np.array_equal(c.point, d.point) and np.array_equal(c.frame, d.frame)
        assert c.point_q == d.point_q and c.frame_q == d.frame_q
    for exact in (False, True):
        a, b = analyze(model, exact=exact).to_dict(), analyze(again, exact=exact).to_dict()
        assert a == b
    assert analyze_grasp(model).to_dict() == analyze_grasp(again).to_dict()
    # writing it again changes nothing
    write_explicit(again, out, tmp_path / "twice.yaml")
    assert explicit_document(again, out) == read_document((tmp_path / "twice.yaml").read_text())


def test_catalog_meshes_written_elsewhere(tmp_path):
    """Mesh paths are relative to the file and stay inside its folder: --write
    in a folder above rebases them, in a folder that does not hold the meshes it
    is refused before anything is written."""
    (tmp_path / "cat").mkdir()
    src = tmp_path / "cat" / "v.yaml"
    write(source_doc("geo_sphere_v_block"), src)
    out = tmp_path / "v.yaml"
    write_explicit(load_model(src), src, out)
    doc = read_document(out.read_text())
    assert doc["bodies"][0]["shape"]["mesh"] == "cat/geo_v_block.obj"
    assert analyze(load_model(out)).mobility == 1
    for elsewhere in (tmp_path / "other" / "v.yaml", tmp_path / "cat" / "sub" / "v.yaml"):
        elsewhere.parent.mkdir()
        with pytest.raises(ArgumentError) as e:
            write_explicit(load_model(src), src, elsewhere)
        assert e.value.parameter == "out" and "mesh 'geo_v_block.obj' outside" in str(e.value)
        assert not elsewhere.exists()
    # the catalog's own file, written elsewhere: its folder does not hold the new file
    with pytest.raises(ArgumentError):
        write_explicit(load_model(CAT / "geo_sphere_v_block.yaml"), CAT / "geo_sphere_v_block.yaml", out)


# --------------------------------------------------------------------------- the rules

TABLE = """
bodies:
  - {name: ground, shape: {box: [4, 4, 1]}, pose: {position: [0, 0, -0.5]}}
  - {name: box, origin: [0, 0, 0.5], shape: {box: [1, 1, 1]}, pose: {position: [0, 0, %s]}}
joints: [{name: J, type: fixed, bodies: [ground, ground2]}]
contacts:
  - {name: e1, model: hard_finger, bodies: [ground2, box], point: [0.5, 0, 0.5], normal: [-1, 0, 0]}
  - {model: frictionless, bodies: [ground, box], friction: 0.3}
  - {model: soft_finger, bodies: [ground2, box], point: [-0.5, 0, 0.5], normal: [1, 0, 0], torsion: 0.1}
object: box
"""
TABLE = TABLE.replace("bodies:\n", "bodies:\n  - ground2\n", 1)


def test_expansion_names_order_and_frames():
    m = loads_model(TABLE % 0.5)
    names = [c.name for c in m.contacts]
    assert names == ["e1", "c2#1", "c2#2", "c2#3", "c2#4", "c3"]
    assert [c.index for c in m.contacts] == list(range(1, 7))  # after the one joint, file order
    assert [c.detected for c in m.contacts] == [False, True, True, True, True, False]
    pts = [c.point.tolist() for c in m.contacts[1:5]]
    # counter-clockwise about n = z from the box's x axis, around the patch centre
    assert pts == [[0.5, 0.5, 0.0], [-0.5, 0.5, 0.0], [-0.5, -0.5, 0.0], [0.5, -0.5, 0.0]]
    for c in m.contacts[1:5]:
        assert (c.model, c.friction, c.torsion, c.place) == ("frictionless", 0.3, None, "contacts[1]")
        R, cols = frame_from_normal(c.normal, tuple(Fraction(repr(float(x))) for x in c.normal), False)
        assert np.array_equal(c.frame, R) and c.frame_q == cols
        assert all(isinstance(q, Fraction) for q in c.point_q)
    # a detected contact has the frame of the same contact written with its point and normal
    p = m.contacts[1].point.tolist()
    written = TABLE.replace("{model: frictionless, bodies: [ground, box], friction: 0.3}",
                            f"{{model: frictionless, bodies: [ground, box], point: {p}, normal: [0, 0, 1]}}")
    w = loads_model(written % 0.5)
    assert np.array_equal(w.contacts[1].frame, m.contacts[1].frame)
    assert w.contacts[1].frame_q == m.contacts[1].frame_q


def test_order_follows_the_objects_frame():
    """A box turned about z: its corners start from its own x axis."""
    m = loads_model(TABLE.replace("position: [0, 0, %s]", "position: [0, 0, 0.5], rpy: [0, 0, 0.3]"))
    c, s = np.cos(0.3), np.sin(0.3)
    first = m.contacts[1].point[:2]
    assert np.allclose(first, [0.5 * (c - s), 0.5 * (s + c)])  # the box's (+1/2, +1/2) corner


def test_single_point_keeps_its_name_and_explicit_contacts_are_kept():
    m = load_model(CAT / "geo_three_sphere_grasp_box.yaml")
    assert [c.name for c in m.contacts] == ["c1", "c2", "c3"]
    # indices follow the file order (after the joints once format.py hands pending
    # contacts their item index, as it does for given ones)
    assert np.all(np.diff([c.index for c in m.contacts]) == 1)


@pytest.mark.parametrize("z, found", [(0.6, "a gap of 0.1"), (0.4, "an overlap of 0.1")])
def test_refused_when_not_touching(z, found):
    with pytest.raises(InputError) as e:
        loads_model(TABLE % z, file="t.yaml")
    assert e.value.place == "contacts[1]"
    assert "'ground' and 'box' touching" in e.value.expected
    assert e.value.found == found


def test_refused_without_shapes_or_with_a_normal_and_no_point():
    no_shape = TABLE.replace("{name: box, origin: [0, 0, 0.5], shape: {box: [1, 1, 1]}, pose: {position: [0, 0, %s]}}",
                             "{name: box, origin: [0, 0, 0.5]}")
    with pytest.raises(InputError) as e:
        loads_model(no_shape, file="t.yaml")
    assert e.value.place == "contacts[1].point" and "'box' without a shape" in e.value.found
    for extra in ("normal: [0, 0, 1]", "frame: [[0, 1, 0], [0, 0, 1], [1, 0, 0]]"):
        bad = TABLE.replace("friction: 0.3}", f"friction: 0.3, {extra}}}")
        with pytest.raises(InputError) as e:
            loads_model(bad % 0.5, file="t.yaml")
        assert e.value.place == "contacts[1]" and "no normal or frame" in e.value.expected


# --------------------------------------------------------------------------- the command line

def test_cli_contacts_text(capsys):
    assert main(["contacts", str(CAT / "geo_box_on_table.yaml")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].endswith("geo_box_on_table.yaml: 4 contacts (4 detected from the shapes, 0 given)")
    assert out[1].split()[:4] == ["name", "model", "bodies", "point"]
    row = out[2].split()
    assert row[:5] == ["c1#1", "frictionless", "ground", "->", "box"]
    assert "(0.5, 0.5, 0)" in out[2] and "(0, 0, 1)" in out[2] and "detected: patch corner 1/4 of c1" in out[2]
    assert len(out) == 6


def test_cli_contacts_json_and_write(capsys, tmp_path):
    out = tmp_path / "explicit.yaml"
    src = CAT / "geo_planar_block_on_floor.yaml"
    assert main(["contacts", str(src), "--json", "--write", str(out)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["written"] == str(out) and d["space"] == "planar" and (d["detected"], d["given"]) == (2, 0)
    assert [r["name"] for r in d["contacts"]] == ["c1#1", "c1#2"]
    r = d["contacts"][0]
    assert r["point"] == [1.0, 0.0] and r["normal"] == [0.0, 1.0] and r["bodies"] == ["ground", "block"]
    assert r["detected"] is True and r["source"] == "c1" and r["kind"] == "line" and r["frame"] == [[0.0, -1.0], [1.0, 0.0]]
    assert contacts_report(load_model(src)) == {k: v for k, v in d.items() if k != "written"}
    again = json.loads(json.dumps(contacts_report(load_model(out))))
    assert [(r["point"], r["normal"], r["detected"]) for r in again["contacts"]] == \
           [(r["point"], r["normal"], False) for r in d["contacts"]]
    # text with --write says so; a gap is refused with exit 2 and one line
    assert main(["contacts", str(src), "--write", str(tmp_path / "b.yaml")]) == 0
    assert capsys.readouterr().out.rstrip().endswith(f"wrote {tmp_path / 'b.yaml'}")
    bad = tmp_path / "gap.yaml"
    bad.write_text(TABLE % 0.75)
    assert main(["contacts", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "contacts[1]: expected bodies 'ground' and 'box' touching" in err and "found a gap of 0.25" in err


def test_geometry_uses_the_one_frame_rule():
    from mobility import screws
    from mobility.geometry import complete_frame

    for n in np.random.default_rng(0).normal(size=(20, 3)):
        assert np.array_equal(complete_frame(n), screws.complete_frame(n))
    with pytest.raises(ValueError):
        complete_frame([0, 0, 0])


def test_detected_contacts_are_model_contacts():
    m = loads_model(TABLE % 0.5)
    assert all(isinstance(c, Contact) for c in m.contacts)
    assert {k for _, _, k in m.graph().edges(keys=True)} >= {"J", "e1", "c2#1", "c2#4", "c3"}


def test_a_given_normal_pointing_out_of_the_objects_shape_is_warned(capsys):
    """A given contact's normal runs into the object (docs/format.md). On a sphere the
    outward normal at p is p/|p| (by hand); a normal along it is a sign slip, warned at the
    contact's place and analysed as written; the inward normal, a normal tangent to a
    cylinder's side, and a box face's inward frame say nothing."""
    def doc(shape, contacts):
        return yaml.safe_dump({"bodies": ["ground", {"name": "o", "shape": shape}], "object": "o",
                               "contacts": contacts})

    p1, p2 = np.array([0.6, 0.8, 0.0]), np.array([-0.6, -0.8, 0.0])
    out1, out2 = p1 / np.linalg.norm(p1), p2 / np.linalg.norm(p2)  # the sphere's outward normals
    pair = lambda n1, n2: [{"name": "c1", "bodies": ["ground", "o"], "point": p1.tolist(), "normal": n1},
                           {"name": "c2", "bodies": ["ground", "o"], "point": p2.tolist(), "normal": n2}]
    loads_model(doc({"sphere": 1.0}, pair(out1.tolist(), (-out2).tolist())), "slip.yaml")
    err = capsys.readouterr().err
    assert err.count("warning") == 1 and "slip.yaml: contacts[0].normal: the normal points out of 'o'" in err
    m = loads_model(doc({"sphere": 1.0}, pair((-out1).tolist(), (-out2).tolist())), "good.yaml")
    assert capsys.readouterr().err == "" and len(m.contacts) == 2
    # tangent to a cylinder's side (along its axis z) at mid-height: no side to point out of
    loads_model(doc({"cylinder": {"radius": 1.0, "length": 2.0}},
                    [{"bodies": ["ground", "o"], "point": [1, 0, 0], "normal": [0, 0, 1]}]), "tangent.yaml")
    assert capsys.readouterr().err == ""
    # a box's top face z = 0.5: the frame's first column is the normal; +z points out
    # (rows of R = [n t o], t = x, o = n × t)
    for frame, warned in (([[0, 1, 0], [0, 0, 1], [1, 0, 0]], True), ([[0, 1, 0], [0, 0, -1], [-1, 0, 0]], False)):
        loads_model(doc({"box": [1, 1, 1]}, [{"bodies": ["ground", "o"], "point": [0.2, 0.1, 0.5],
                                              "frame": frame}]), "box.yaml")
        err = capsys.readouterr().err
        assert ("box.yaml: contacts[0].frame: the normal points out of 'o'" in err) is warned, err
