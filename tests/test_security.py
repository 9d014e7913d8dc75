"""Grasp security end to end: grasp files through the command line.

Every check here is independent of the numerics it tests: verdicts come from the
literature or from closed forms derived by hand (Nguyen's μ > tan φ, exact ranks
and positive certificates with sympy, C3/C4 symmetry), and the invariances
(rigid motion of the whole grasp, reordering of the contacts) need no answer at
all. Files go through ``mobility.cli.main`` in process (the same parsing and
rendering as the command) and, for a few, through ``python -m mobility``.
"""
from __future__ import annotations

import contextlib
import io
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy
import yaml

from mechgen import rigid_move
from mobility.check import catalog_files, catalog_path
from mobility.cli import main
from mobility.format import load_model
from mobility.literals import parse_number

CLOSURE_FILES = sorted(p for p in catalog_files() if p.stem.startswith("closure_"))
GRASP_FILES = [p for p in catalog_files() if "object" in (yaml.safe_load(p.read_text()) or {})]

# (form closure, frictional form closure, force closure) from the literature / by hand:
# see each file's header and source. Fixtures (no joints) cannot control internal forces.
VERDICTS = {
    "closure_square_crossed_couples": (True, True, False),
    "closure_square_pinwheel": (False, False, False),
    "closure_square_face_midpoints": (False, False, False),
    "closure_disk_two_fingers_above_threshold": (False, True, True),
    "closure_disk_two_fingers_below_threshold": (False, False, False),
    "closure_cube_seven_contacts": (True, True, False),
    "closure_cube_six_contacts": (False, False, False),
    "closure_cylinder_seven_contacts": (False, False, False),
    "closure_sphere_two_hard_fingers": (False, False, False),
    "closure_sphere_two_soft_fingers": (False, True, False),
    "grasp_three_finger_sphere": (False, True, True),
}


# --------------------------------------------------------------------------- helpers

def cli(*args) -> str:
    """``mobility ARGS`` in process; its standard output."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main([str(a) for a in args]) == 0
    return buf.getvalue()


def grasp_json(path) -> dict:
    return json.loads(cli("grasp", path, "--json"))


def write(tmp_path, name, doc) -> Path:
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


def fixture_grasp(points, normals, model, mu=None, torsion=None, planar=False, origin=None):
    """A grasp document: one object held by contacts on the ground."""
    dim = 2 if planar else 3
    contacts = []
    for k, (p, n) in enumerate(zip(points, normals)):
        c = {"name": f"c{k + 1}", "model": model, "bodies": ["ground", "object"],
             "point": [float(x) for x in p], "normal": [float(x) for x in n]}
        if mu is not None:
            c["friction"] = float(mu)
        if torsion is not None:
            c["torsion"] = float(torsion)
        contacts.append(c)
    return {"name": "test grasp", "space": "planar" if planar else "spatial",
            "bodies": ["ground", {"name": "object", "origin": list(origin or [0.0] * dim)}],
            "contacts": contacts, "object": "object"}


def num(x) -> float:
    return parse_number(x).value


def rigid_copy(doc, R, t, reverse=True) -> dict:
    """The grasp moved rigidly (points p -> R p + t, directions d -> R d), the contacts reversed,
    shapes dropped (the contacts are explicit)."""
    out = rigid_move(doc, R, t)
    out.pop("expect", None)
    for b in out["bodies"]:
        b.pop("shape", None)
        b.pop("pose", None)
    if reverse:
        out["contacts"] = out["contacts"][::-1]
    return out


def rotation(planar: bool, seed: int = 7):
    rng = np.random.default_rng(seed)
    if planar:
        a = rng.uniform(0, 2 * np.pi)
        return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]), rng.normal(size=2) * 3
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q * np.sign(np.linalg.det(Q)), rng.normal(size=3) * 3


def normal_wrenches(points, normals):
    """G_n by hand, exactly: columns [n; r × n] (planar [n; r_x n_y − r_y n_x])."""
    cols = []
    for p, n in zip(points, normals):
        p = [sympy.nsimplify(x) for x in p]
        n = [sympy.nsimplify(x) for x in n]
        if len(p) == 2:
            cols.append([n[0], n[1], p[0] * n[1] - p[1] * n[0]])
        else:
            cols.append(list(n) + list(sympy.Matrix(p).cross(sympy.Matrix(n))))
    return sympy.Matrix(cols).T


def file_contacts(path):
    doc = yaml.safe_load(Path(path).read_text())
    return ([[num(x) for x in c["point"]] for c in doc["contacts"]],
            [[num(x) for x in c["normal"]] for c in doc["contacts"]])


# --------------------------------------------------------------------------- the catalog files

def test_every_closure_file_has_a_verdict_here():
    assert {p.stem for p in CLOSURE_FILES} | {"grasp_three_finger_sphere"} == set(VERDICTS)
    for p in CLOSURE_FILES:
        m = load_model(p)
        assert m.source and m.description and m.expect, p.name


@pytest.mark.parametrize("stem", sorted(VERDICTS))
def test_catalog_verdicts_from_the_literature(stem):
    d = grasp_json(catalog_path(stem))
    assert (d["form_closure"], d["frictional_form_closure"], d["force_closure"]) == VERDICTS[stem]
    # the booleans are the nested results' verdicts
    assert d["closure"]["form"]["closed"] is d["form_closure"]
    assert d["closure"]["frictional"]["closed"] is d["frictional_form_closure"]
    assert d["closure"]["force"]["closed"] is d["force_closure"]


def test_command_line_json_and_text():
    """The real command: JSON keys of CLI.md and the escape in words."""
    run = lambda *a: subprocess.run([sys.executable, "-m", "mobility", *map(str, a)],
                                    capture_output=True, text=True)
    p = run("grasp", catalog_path("closure_cylinder_seven_contacts"), "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert {"form_closure", "frictional_form_closure", "force_closure", "closure", "quality"} <= set(d)
    assert d["closure"]["form"]["closed_dim"] == 5
    assert d["closure"]["escape"]["description"] == "rotation about the axis through the object's centre along z"
    p = run("grasp", catalog_path("closure_sphere_two_hard_fingers"))
    assert p.returncode == 0, p.stderr
    assert "no contact force resists rotation about the line through c1, c2 and the object's centre" in p.stdout
    p = run("check", *CLOSURE_FILES, catalog_path("grasp_three_finger_sphere"))
    assert p.returncode == 0, p.stdout + p.stderr


def test_square_crossed_couples_certificate_by_hand():
    Gn = normal_wrenches(*file_contacts(catalog_path("closure_square_crossed_couples")))
    assert Gn.rank() == 3 and Gn.nullspace()[0].T.tolist() == [[1, 1, 1, 1]]
    d = grasp_json(catalog_path("closure_square_crossed_couples"))
    assert d["closure"]["form"]["margin"] == pytest.approx(1.0, abs=1e-9)


def test_square_pinwheel_escapes_by_turning():
    path = catalog_path("closure_square_pinwheel")
    Gn = normal_wrenches(*file_contacts(path))
    (null,) = Gn.nullspace()                                # one-dimensional, of mixed signs:
    assert Gn.rank() == 3 and min(null) < 0 < max(null)      # no λ ≥ 0 but λ = 0 balances
    assert list(Gn.row(2)) == [sympy.Rational(1, 2)] * 4     # every moment +1/2: one sign
    d = grasp_json(path)
    e = d["closure"]["escape"]
    # C4 symmetry: the least-norm escape is the turn about the centre, opening all four
    assert e["keeps_contacts"] is False and sorted(e["breaks"]) == ["c1", "c2", "c3", "c4"]
    assert e["screw"]["kind"] == "rotation" and np.allclose(e["screw"]["point"], 0, atol=1e-7)
    assert np.allclose(e["screw"]["direction"], [0, 0, 1])
    assert "which opens c1, c2, c3 and c4 and presses into none" in cli("grasp", path)


def test_square_face_midpoints_rank_fails_with_balance():
    path = catalog_path("closure_square_face_midpoints")
    d = grasp_json(path)
    f = d["closure"]["form"]
    assert (f["rank"], f["free_dim"]) == (2, 1) and f["margin"] == pytest.approx(1.0)
    assert d["closure"]["escape"]["keeps_contacts"] is True
    assert d["closure"]["escape"]["description"] == "rotation about the axis through the object's centre along z"
    text = cli("grasp", path)
    assert "the contact normals span only 2 of the 3 wrench directions" in text
    assert "escape: rotation about the axis through the object's centre along z, which keeps every contact" in text


def test_cube_seven_and_six_by_hand():
    P, N = file_contacts(catalog_path("closure_cube_seven_contacts"))
    Gn = normal_wrenches(P, N)
    assert Gn.rank() == 6
    lam = Gn.nullspace()[0]
    lam = lam / lam[0]
    assert lam.T.tolist() == [[1, 1, 1, 1, 1, 2, 1]]         # strictly positive: closed
    d = grasp_json(catalog_path("closure_cube_seven_contacts"))
    assert d["closure"]["form"]["margin"] == pytest.approx(7 / 8, abs=1e-9)   # 7 / (1ᵀλ/min λ)
    # six contacts: full rank 6 x 6, so only λ = 0 balances: never closed (n_c ≤ d)
    P6, N6 = file_contacts(catalog_path("closure_cube_six_contacts"))
    assert (P6, N6) == (P[:6], N[:6]) and normal_wrenches(P6, N6).rank() == 6
    d6 = grasp_json(catalog_path("closure_cube_six_contacts"))
    assert d6["form_closure"] is False and d6["closure"]["form"]["margin"] == 0.0
    assert sorted(d6["closure"]["escape"]["breaks"]) == [f"c{k}" for k in range(1, 7)]
    assert "frictionless contacts need at least 7; there are 6" in cli("grasp", catalog_path("closure_cube_six_contacts"))


def test_cylinder_closed_in_five_escapes_about_its_axis(tmp_path):
    path = catalog_path("closure_cylinder_seven_contacts")
    Gn = normal_wrenches(*file_contacts(path))
    assert Gn.rank() == 5 and list(Gn.row(5)) == [0] * 7     # no normal has a moment about z
    d = grasp_json(path)
    f, e = d["closure"]["form"], d["closure"]["escape"]
    assert (f["closed"], f["closed_dim"], f["free_dim"]) == (False, 5, 1)
    assert f["margin"] == pytest.approx(35 / 36, abs=1e-9)
    assert e["keeps_contacts"] is True and e["breaks"] == []
    assert e["description"] == "rotation about the axis through the object's centre along z"
    # moved: the escape is reported in world units, about the moved axis
    doc = yaml.safe_load(path.read_text())
    moved = rigid_copy(doc, np.eye(3), [2, -1, 3], reverse=False)
    e2 = grasp_json(write(tmp_path, "cyl_moved", moved))["closure"]["escape"]
    assert e2["description"] == "rotation about the axis through the object's centre along z"


def test_sphere_hard_fingers_spin_soft_fingers_close(tmp_path):
    d = grasp_json(catalog_path("closure_sphere_two_hard_fingers"))
    fr = d["closure"]["frictional"]
    assert fr["closed"] is False and fr["rank"] == 5
    assert fr["margin"] == pytest.approx(1.0, abs=1e-6)      # the squeeze is inside the cones
    assert np.allclose(fr["free_twists"], [[0, 0, 0, 1, 0, 0]], atol=1e-9)
    text = cli("grasp", catalog_path("closure_sphere_two_hard_fingers"))
    assert "no contact force resists rotation about the line through c1, c2 and the object's centre" in text
    d = grasp_json(catalog_path("closure_sphere_two_soft_fingers"))
    assert d["frictional_form_closure"] is True and d["closure"]["frictional"]["rank"] == 6
    # torsion 0: the soft fingers are hard fingers again
    doc = yaml.safe_load(catalog_path("closure_sphere_two_soft_fingers").read_text())
    for c in doc["contacts"]:
        c["torsion"] = 0
    d0 = grasp_json(write(tmp_path, "soft0", doc))
    assert d0["frictional_form_closure"] is False and d0["closure"]["frictional"]["rank"] == 5


def test_three_finger_sphere_sigma_min_and_force_closure():
    d = grasp_json(catalog_path("grasp_three_finger_sphere"))
    assert d["quality"]["sigma_min"] == pytest.approx(math.sqrt(1.5), rel=1e-12)   # FIELD.md
    G, J = np.array(d["G"]), np.array(d["J"])
    # by hand: G Gᵀ = blockdiag(3 I, diag(3/2, 3/2, 3)); J square and invertible
    assert np.allclose(G @ G.T, np.diag([3, 3, 3, 1.5, 1.5, 3]))
    assert J.shape == (9, 9) and abs(np.linalg.det(J)) > 1e-6
    assert d["force_closure"] is True and d["closure"]["force"]["internal_dim"] == 3
    assert d["closure"]["force"]["uncontrollable_dim"] == 0


def test_missing_friction_is_taken_as_zero(tmp_path):
    doc = yaml.safe_load(catalog_path("closure_disk_two_fingers_above_threshold").read_text())
    for c in doc["contacts"]:
        del c["friction"]
    doc.pop("expect")
    d = grasp_json(write(tmp_path, "nofriction", doc))
    assert d["frictional_form_closure"] is False
    assert "c1: no friction given, taken as μ = 0" in d["security_notes"]
    assert "note: c2: no friction given, taken as μ = 0" in cli("grasp", tmp_path / "nofriction.yaml")


# --------------------------------------------------------------------------- Nguyen's threshold

def disk_pair(phi):
    """Unit disk, c1 = (cos φ, sin φ), c2 = (−cos φ, sin φ), normals through the centre:
    the segment c1 c2 makes φ with both normals."""
    P = [(math.cos(phi), math.sin(phi)), (-math.cos(phi), math.sin(phi))]
    return P, [(-x, -y) for x, y in P], math.tan(phi)


def square_pair(a):
    """Square [−1, 1]², c1 = (1, a) pushed by −x, c2 = (−1, −a) pushed by +x: the segment
    (−2, −2a) makes the angle atan(a) with both normals."""
    return [(1, a), (-1, -a)], [(-1, 0), (1, 0)], a


@pytest.mark.parametrize("shape, param", [("disk", 0.3), ("disk", 0.9), ("square", 0.25), ("square", 0.6)])
def test_nguyen_threshold_sweep(tmp_path, shape, param):
    P, N, tan_phi = disk_pair(param) if shape == "disk" else square_pair(param)
    for f in (0.5, 0.98, 1.02, 2.0):
        mu = f * tan_phi
        d = grasp_json(write(tmp_path, f"{shape}_{f}", fixture_grasp(P, N, "hard_finger", mu, planar=True)))
        assert d["frictional_form_closure"] is (mu > tan_phi), (shape, param, mu)
        # the squeeze along the segment: λn = 1, |λt| = tan φ at both contacts
        for key in ("frictional", "frictional_linearised"):
            r = d["closure"][key]
            assert r["closed"] is (mu > tan_phi) and r["rank"] == 3
            assert r["margin"] == pytest.approx(max(0.0, 1 - tan_phi / mu), abs=1e-7)


# --------------------------------------------------------------------------- exact and linearised cones

def tilted_three(mu, theta):
    """Three hard fingers on a unit sphere at latitude θ, 120° apart: the symmetric internal
    force is the horizontal squeeze, at the angle θ from each normal, so (the margin problem being
    convex and C3-symmetric) the exact margin is max(0, 1 − tan θ / μ)."""
    P = [(math.cos(theta) * math.cos(a), math.cos(theta) * math.sin(a), math.sin(theta))
         for a in np.deg2rad([0, 120, 240])]
    return fixture_grasp(P, [(-x, -y, -z) for x, y, z in P], "hard_finger", mu)


def test_exact_and_linearised_agree_away_from_the_cone_boundary(tmp_path):
    theta, k = math.atan(0.5), 8
    c = math.cos(math.pi / k)           # the 8-edge polygon is inscribed: facets at μ cos(π/8)
    exact_margin = lambda mu: max(0.0, 1 - math.tan(theta) / mu)
    for mu in (0.3, 0.49, 0.52, 0.6, 1.0, 2.0):
        d = grasp_json(write(tmp_path, f"tilted_{mu}", tilted_three(mu, theta)))
        ex, lin = d["closure"]["frictional"], d["closure"]["frictional_linearised"]
        assert ex["margin"] == pytest.approx(exact_margin(mu), abs=1e-6)
        assert ex["closed"] is (mu > math.tan(theta))
        # sandwich: exact(μ cos π/k) ≤ linear(μ) ≤ exact(μ)
        assert exact_margin(mu * c) - 1e-6 <= lin["margin"] <= ex["margin"] + 1e-6
        if exact_margin(mu * c) > 0 or exact_margin(mu) == 0:   # away from the boundary band
            assert lin["closed"] is ex["closed"], mu


@pytest.mark.parametrize("path", GRASP_FILES, ids=[p.stem for p in GRASP_FILES])
def test_catalog_grasp_implications(path):
    """On every catalog grasp: form closure ⇒ frictional form closure (the frictionless cones
    lie inside the friction cones; the margin can only grow); force ⇒ frictional; the
    linearised (inscribed) cones are never more optimistic, and agree here (no catalog grasp
    sits in the boundary band)."""
    d = grasp_json(path)
    c = d["closure"]
    if d["form_closure"]:
        assert d["frictional_form_closure"]
    if d["force_closure"]:
        assert d["frictional_form_closure"]
    if c["form"]["rank"] == c["form"]["dim"]:
        assert c["frictional"]["margin"] >= c["form"]["margin"] - 1e-7
    assert c["frictional_linearised"]["margin"] <= c["frictional"]["margin"] + 1e-7
    assert c["frictional_linearised"]["closed"] is c["frictional"]["closed"]


# --------------------------------------------------------------------------- invariances

MOVED = ["closure_square_crossed_couples", "closure_square_pinwheel", "closure_square_face_midpoints",
         "closure_disk_two_fingers_above_threshold", "closure_disk_two_fingers_below_threshold",
         "closure_cube_seven_contacts", "closure_cube_six_contacts", "closure_cylinder_seven_contacts",
         "closure_sphere_two_hard_fingers", "closure_sphere_two_soft_fingers", "grasp_three_finger_sphere"]


def _summary(d):
    c = d["closure"]
    return {"verdicts": (d["form_closure"], d["frictional_form_closure"], d["force_closure"]),
            "form": (c["form"]["rank"], c["form"]["closed_dim"], c["form"]["free_dim"]),
            "frictional": (c["frictional"]["rank"], c["frictional_linearised"]["closed"]),
            "force": (c["force"]["internal_dim"], c["force"]["uncontrollable_dim"]),
            "escape": None if c["escape"] is None else (c["escape"]["keeps_contacts"],
                                                        sorted(c["escape"]["breaks"]))}


@pytest.mark.parametrize("stem", MOVED)
def test_rigid_motion_and_contact_order_change_nothing(tmp_path, stem):
    path = catalog_path(stem)
    doc = yaml.safe_load(path.read_text())
    planar = doc.get("space") == "planar"
    R, t = rotation(planar)
    a = grasp_json(path)
    b = grasp_json(write(tmp_path, stem, rigid_copy(doc, R, t)))
    assert _summary(a) == _summary(b)
    for key in ("form", "frictional"):
        assert b["closure"][key]["margin"] == pytest.approx(a["closure"][key]["margin"], abs=1e-7)
    assert b["quality"]["sigma_min"] == pytest.approx(a["quality"]["sigma_min"], rel=1e-7)
    ea, eb = a["closure"]["escape"], b["closure"]["escape"]
    unique = ea is not None and (not ea["keeps_contacts"] or a["closure"]["form"]["free_dim"] == 1)
    if unique:
        # a breaking escape (the least-norm QP solution) or the one free motion is fixed by the
        # geometry: its screw moves with the grasp (a free motion's sign is a convention)
        sa, sb = ea["screw"], eb["screw"]
        R3 = np.eye(3)
        R3[: len(R), : len(R)] = R
        t3 = np.r_[t, np.zeros(3 - len(t))]
        assert sa["kind"] == sb["kind"] and sa["kind"] in ("rotation", "screw")
        da, db = R3 @ np.array(sa["direction"]), np.array(sb["direction"])
        assert abs(abs(db @ da) - 1) < 1e-6 and (ea["keeps_contacts"] or db @ da > 0)
        q = R3 @ np.array(sa["point"]) + t3         # a point of the moved axis
        assert np.linalg.norm(np.cross(q - np.array(sb["point"]), db)) < 1e-6
        assert (sb["pitch"] or 0.0) == pytest.approx(sa["pitch"] or 0.0, abs=1e-6)
