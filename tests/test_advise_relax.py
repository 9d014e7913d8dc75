"""``mobility advise``: proposals that make an over-constrained mechanism exactly
constrained. Every proposal is checked by writing it (``--write``) and analysing
the written file afresh (``mobility analyze --json``), and by perturbing the
written file's geometry here (not with the advisor's own perturbation): an
exactly constrained design keeps its mobility under any small change of its
geometry, an over-constrained one loses it."""
import json

import numpy as np
import pytest
import yaml

from mobility.check import catalog_path
from mobility.cli import main
from mobility.format import loads_model
from mobility.mechanism.analysis import analyze


def cli(capsys, *args):
    rc = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return rc, out, err


def advise_json(capsys, path, *more):
    rc, out, err = cli(capsys, "advise", path, "--json", *more)
    assert rc == 0, err
    return json.loads(out)


def analyzed(capsys, path) -> dict:
    rc, out, err = cli(capsys, "analyze", path, "--json")
    assert rc == 0, err
    return json.loads(out)


def shaken(doc: dict, seed: int, eps: float = 1e-3) -> dict:
    """The document with every joint point and axis (and contact point and normal)
    moved at random by eps: generic geometry near the written one."""
    rng = np.random.default_rng(seed)
    doc = json.loads(json.dumps(doc))

    def move(v):
        return (np.asarray(v, float) + eps * rng.standard_normal(len(v))).tolist()

    planar = doc.get("space") == "planar"
    for j in doc.get("joints") or []:
        for key in ("point",) + (() if planar and j.get("type") in ("R", "revolute") else ("axis",)):
            if key in j:
                j[key] = move(j[key])
        if "axes" in j:
            j["axes"] = [move(a) for a in j["axes"]]
    for c in doc.get("contacts") or []:
        for key in ("point", "normal"):
            if key in c:
                c[key] = move(c[key])
    return doc


def check_written(capsys, tmp_path, source, pick=1, mobility=None, trials=2):
    """Write proposal ``pick`` of ``source`` and check the written file independently:
    exactly constrained (dependent 0, count = mobility = the source's), and so under
    perturbation. Returns (the advice JSON, the written document)."""
    before = analyzed(capsys, source)
    target = before["mobility"] if mobility is None else mobility
    out = tmp_path / f"fixed_{pick}.yaml"
    adv = advise_json(capsys, source, "--write", out, "--pick", pick)
    after = analyzed(capsys, out)
    assert (after["dependent"], after["count"], after["mobility"]) == (0, target, target)
    doc = yaml.safe_load(out.read_text())
    for seed in range(trials):
        r = analyze(loads_model(yaml.safe_dump(shaken(doc, seed))))
        assert (r.dependent, r.mobility) == (0, target), seed
    p = adv["advice"][pick - 1]
    assert (p["dependent"], p["count"], p["mobility"]) == (0, target, target)
    assert p["verified"]["ok"] is True
    return adv, doc


# -- the classic answers -------------------------------------------------------------


def test_spatial_four_bar_two_substitutions(capsys, tmp_path):
    src = catalog_path("four_bar_spatial_parallel")
    d = analyzed(capsys, src)
    assert (d["count"], d["mobility"], d["dependent"]) == (-2, 1, 3)
    adv, doc = check_written(capsys, tmp_path, src)
    best = adv["advice"][0]
    assert len(best["changes"]) == 2 and best["idle"] == 0
    assert {c["from"] for c in best["changes"]} == {"revolute"}
    # R-S-U-R or R-R-C-S: the new joints together free 3 equations (S 2, U or C 1)
    assert sorted(c["to"] for c in best["changes"]) in (["spherical", "universal"], ["cylindrical", "spherical"])
    # the original, perturbed the same way, locks: the fix does not rely on the parallel axes
    orig = yaml.safe_load(open(src).read())
    assert analyze(loads_model(yaml.safe_dump(shaken(orig, 0)))).mobility == 0
    for k in range(1, len(adv["advice"]) + 1):
        check_written(capsys, tmp_path, src, pick=k, trials=1)


def test_door_ball_and_ball_in_cylinder(capsys, tmp_path):
    src = catalog_path("door_two_hinges")
    d = analyzed(capsys, src)
    assert (d["count"], d["mobility"]) == (-4, 1)
    adv, doc = check_written(capsys, tmp_path, src)
    assert sorted(c["to"] for c in adv["advice"][0]["changes"]) == ["spherical", "spherical on prismatic"]
    # the written file holds the slider body and its prismatic joint along the hinge axis
    slide = [j for j in doc["joints"] if j["type"] == "prismatic"]
    assert len(slide) == 1 and np.allclose(np.abs(slide[0]["axis"]), [0, 0, 1])
    types = sorted(j["type"] for j in doc["joints"])
    assert types == ["prismatic", "spherical", "spherical"]


def test_sarrus(capsys, tmp_path):
    adv, _ = check_written(capsys, tmp_path, catalog_path("sarrus"))
    assert len(adv["advice"][0]["changes"]) == 1


def test_planar_double_parallelogram_pin_in_slot(capsys, tmp_path):
    """The planar parallelogram with a redundant link: one pin goes into a slot (a
    revolute on an added prismatic joint), written as a planar file."""
    adv, doc = check_written(capsys, tmp_path, catalog_path("double_parallelogram"))
    assert adv["advice"][0]["changes"][0]["to"] == "revolute on prismatic"
    assert doc["space"] == "planar" and sum(j["type"] == "prismatic" for j in doc["joints"]) == 1


def delta_with_parallelograms() -> dict:
    """A Delta robot whose parallelograms are four revolute joints each (Clavel's
    design with the balls replaced by hinges): each leg a base hinge, an elbow hinge,
    a 4R parallelogram and a wrist hinge, all at exact special geometry: count −9,
    mobility 3 (the platform translates)."""
    bodies, joints = ["ground", "platform"], []
    z = np.array([0.0, 0.0, 1.0])
    for i in range(3):
        phi = 2 * np.pi * i / 3 + 0.3
        r, t = np.array([np.cos(phi), np.sin(phi), 0.0]), np.array([-np.sin(phi), np.cos(phi), 0.0])
        A = 1.0 * r
        E = A + 0.8 * r - 0.6 * z
        F = 0.4 * r - 2.0 * z
        n = np.cross(t, F - E)
        n /= np.linalg.norm(n)
        arm, top, r1, r2, bot = (f"{x}{i}" for x in ("arm", "top", "rodA", "rodB", "bot"))
        bodies += [arm, top, r1, r2, bot]
        w = 0.2
        J = [("base", "ground", arm, A, t), ("elbow", arm, top, E, t),
             ("pa", top, r1, E + w * t, n), ("pb", top, r2, E - w * t, n),
             ("pc", r1, bot, F + w * t, n), ("pd", r2, bot, F - w * t, n),
             ("wrist", bot, "platform", F, t)]
        for name, a, b, p, ax in J:
            joints.append({"name": f"{name}{i}", "type": "R", "bodies": [a, b], "point": p.tolist(),
                           "axis": ax.tolist()})
    return {"name": "Delta with revolute parallelograms", "bodies": bodies, "joints": joints}


def test_delta_parallelograms(capsys, tmp_path):
    src = tmp_path / "delta_r.yaml"
    src.write_text(yaml.safe_dump(delta_with_parallelograms()))
    d = analyzed(capsys, src)
    assert (d["count"], d["mobility"]) == (-9, 3)
    check_written(capsys, tmp_path, src, trials=1)


def spatial_of_planar(name: str) -> dict:
    """A planar catalog file written in space: points in z = 0, every axis along z."""
    doc = yaml.safe_load(open(catalog_path(name)).read())
    doc.pop("expect", None)
    doc["space"] = "spatial"
    for j in doc["joints"]:
        j["point"] = list(j["point"]) + [0]
        j["axis"] = [0, 0, 1]
    return doc


@pytest.mark.parametrize("name", ["watt_six_bar", "stephenson_six_bar"])
def test_planar_six_bar_in_space(capsys, tmp_path, name):
    src = tmp_path / f"{name}_spatial.yaml"
    src.write_text(yaml.safe_dump(spatial_of_planar(name)))
    d = analyzed(capsys, src)
    assert (d["count"], d["mobility"], d["dependent"]) == (-5, 1, 6)
    check_written(capsys, tmp_path, src)


def random_parallel_loop(n: int, seed: int) -> dict:
    """A loop of n revolutes with parallel axes (a planar n-bar written in space),
    turned by a random rotation so no axis is a world axis: mobility n − 3, count n − 6."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    pts = [q @ np.array([np.cos(a) * rr, np.sin(a) * rr, 0.0])
           for a, rr in zip(np.sort(rng.uniform(0, 2 * np.pi, n)), rng.uniform(1, 2, n))]
    bodies = ["ground"] + [f"b{k}" for k in range(1, n)]
    ring = bodies + ["ground"]
    joints = [{"name": f"J{k}", "type": "R", "bodies": [ring[k], ring[k + 1]], "point": pts[k].tolist(),
               "axis": q[:, 2].tolist()} for k in range(n)]
    return {"name": f"{n}R loop", "bodies": bodies, "joints": joints}


def random_spherical_loop(n: int, seed: int) -> dict:
    """A loop of n revolutes whose axes all pass through one point (a spherical n-bar),
    random directions: mobility n − 3, count n − 6, three dependencies (the forces
    through the common point)."""
    rng = np.random.default_rng(seed)
    centre = rng.uniform(-1, 1, 3)
    bodies = ["ground"] + [f"b{k}" for k in range(1, n)]
    ring = bodies + ["ground"]
    joints = []
    for k in range(n):
        a = rng.standard_normal(3)
        a /= np.linalg.norm(a)
        joints.append({"name": f"J{k}", "type": "R", "bodies": [ring[k], ring[k + 1]],
                       "point": (centre + rng.uniform(0.5, 2) * a).tolist(), "axis": a.tolist()})
    return {"name": f"spherical {n}R loop", "bodies": bodies, "joints": joints}


@pytest.mark.parametrize("build,n,seed", [(random_parallel_loop, 4, 1), (random_parallel_loop, 5, 2),
                                          (random_parallel_loop, 6, 3), (random_spherical_loop, 4, 4),
                                          (random_spherical_loop, 5, 5)])
def test_random_special_loops_every_proposal(capsys, tmp_path, build, n, seed):
    """Planar-in-space and spherical nR loops: count n − 6, mobility n − 3, three
    dependencies; every proposal written and re-analysed (check_written)."""
    src = tmp_path / "loop.yaml"
    src.write_text(yaml.safe_dump(build(n, seed)))
    d = analyzed(capsys, src)
    assert (d["count"], d["mobility"], d["dependent"]) == (n - 6, n - 3, 3)
    adv = advise_json(capsys, src)
    assert adv["advice"]
    for k in range(1, len(adv["advice"]) + 1):
        check_written(capsys, tmp_path, src, pick=k)


def test_mjcf_connects_named_on_the_models_joints(capsys, tmp_path):
    from pathlib import Path

    src = Path(__file__).parent / "data" / "models" / "four_bar_connect.xml"
    adv, _ = check_written(capsys, tmp_path, src, trials=1)
    from mobility.format import load_model

    names = {j.name for j in load_model(src).joints}
    assert all(c["joint"] in names for p in adv["advice"] for c in p["changes"])


def test_urdf_four_bar_drops_the_changed_joints_coordinates(capsys, tmp_path):
    """A four-bar from a URDF tree (its world document carries `joint_values` and
    `limits` of the revolutes): a joint made spherical or cylindrical has neither, so
    the modified file drops them and is not refused; every proposal is written and
    checked independently (count = mobility = 1 under perturbation)."""
    from pathlib import Path

    src = Path(__file__).parent / "data" / "models" / "four_bar_urdf.yaml"
    adv = advise_json(capsys, src)
    assert adv["advice"], adv.get("not_offered")
    for k in range(1, len(adv["advice"]) + 1):
        _, doc = check_written(capsys, tmp_path, src, pick=k, trials=1)
        kinds = {j["name"]: j["type"] for j in doc["joints"]}
        assert all(kinds[name] in ("revolute", "prismatic") for name in doc.get("joint_values", {}))
        assert all(j["type"] in ("revolute", "prismatic") for j in doc["joints"] if "limits" in j)


# -- the JSON and text contract ---------------------------------------------------------


def test_json_keys_and_text_diff(capsys):
    adv = advise_json(capsys, "four_bar_spatial_parallel")
    for p in adv["advice"]:
        assert {"changes", "count", "rank", "dependent", "mobility", "idle", "verified"} <= set(p)
        assert {"configuration", "motion", "perturbed", "ok"} <= set(p["verified"])
        for c in p["changes"]:
            assert {"joint", "from", "to"} <= set(c)
    rc, out, _ = cli(capsys, "advise", "four_bar_spatial_parallel")
    assert rc == 0
    first = adv["advice"][0]["changes"][0]
    assert f"{first['joint']}: revolute → {first['to']}" in out


def test_hard_finger_becomes_frictionless(capsys, tmp_path):
    """A block on a floor at two hard-finger corners (planar): the two friction
    forces along the floor hold one freedom twice; one contact loses its friction
    (one constraint a freedom: Blanding's rule)."""
    doc = {"name": "block on two hard fingers", "space": "planar", "bodies": ["ground", "block"],
           "object": "block",
           "contacts": [{"name": f"c{k}", "model": "hard_finger", "bodies": ["ground", "block"],
                         "point": [x, 0], "normal": [0, 1], "friction": 0.5} for k, x in enumerate((-1, 1))]}
    src = tmp_path / "block.yaml"
    src.write_text(yaml.safe_dump(doc))
    d = analyzed(capsys, src)
    assert (d["count"], d["mobility"], d["dependent"]) == (-1, 0, 1)
    adv, written = check_written(capsys, tmp_path, src)
    assert sorted(c["model"] for c in written["contacts"]) == ["frictionless", "hard_finger"]
    assert adv["advice"][0]["changes"][0]["to"] == "frictionless"


def test_table_on_four_legs_no_substitution(capsys, tmp_path):
    """A box on four hard-finger corners of a table: besides the friction forces, the
    four parallel normal forces hold three freedoms (the wobbly table); no contact
    model frees a normal force, so no proposal, and the reason names the contacts."""
    corners = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    doc = {"name": "box on four hard fingers", "bodies": ["ground", "box"], "object": "box",
           "contacts": [{"name": f"c{k}", "model": "hard_finger", "bodies": ["ground", "box"],
                         "point": [x, y, 0], "normal": [0, 0, 1], "friction": 0.5}
                        for k, (x, y) in enumerate(corners)]}
    src = tmp_path / "box.yaml"
    src.write_text(yaml.safe_dump(doc))
    adv = advise_json(capsys, src)
    assert adv["dependent"] == 6 and adv["advice"] == [] and adv["status"] == "none"
    assert all(f"c{k}" in adv["summary"] for k in range(4))


def test_already_exact_and_singular_pose(capsys, tmp_path):
    for name in ("four_bar_planar", "rssr"):
        adv = advise_json(capsys, name)
        assert adv["advice"] == [] and adv["exact"] is True
        assert "already exactly constrained" in adv["summary"]
    rc, out, _ = cli(capsys, "advise", "four_bar_planar")
    assert rc == 0 and "already exactly constrained" in out
    adv = advise_json(capsys, "planar_shaky_triad")
    assert adv["advice"] == [] and adv["status"] == "singular"


def test_bad_input_one_line_exit_2(capsys, tmp_path):
    for args in (("advise", tmp_path / "missing.yaml"),
                 ("advise", "four_bar_planar", "--write", tmp_path / "x.yaml"),
                 ("advise", "four_bar_spatial_parallel", "--write", tmp_path / "x.yaml", "--pick", "9"),
                 ("advise", "four_bar_spatial_parallel", "--pick", "0"),
                 ("advise", "four_bar_spatial_parallel", "--write", tmp_path / "no" / "x.yaml")):
        rc, out, err = cli(capsys, *args)
        assert rc == 2, args
        assert len(err.strip().splitlines()) == 1 and err.startswith("mobility: error:"), err
    bad = tmp_path / "bad.yaml"
    bad.write_text("bodies: [ground, a]\njoints: [{type: Q, bodies: [ground, a]}]\n")
    rc, _, err = cli(capsys, "advise", bad)
    assert rc == 2 and "joints[0].type" in err


def test_readme_example_is_the_real_output(capsys, tmp_path):
    """The README's advice on the spatial four-bar is what the command prints."""
    from pathlib import Path

    readme = (Path(__file__).parent.parent / "README.md").read_text(encoding="utf-8")
    rc, out, _ = cli(capsys, "advise", catalog_path("four_bar_spatial_parallel"))
    assert rc == 0
    assert out.strip() in readme


def test_report_has_the_advice_panel(tmp_path):
    pytest.importorskip("plotly")
    from mobility.format import load_model
    from mobility.viz import write_report

    out = tmp_path / "r.html"
    write_report(load_model(catalog_path("door_two_hinges")), out)
    page = out.read_text(encoding="utf-8")
    assert "Design advice" in page and "ball in a cylinder" in page
    write_report(load_model(catalog_path("four_bar_planar")), out)
    assert "Design advice" not in out.read_text(encoding="utf-8")
