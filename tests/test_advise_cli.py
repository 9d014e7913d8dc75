"""`mobility advise` end to end: the conditions and the grasp keys of the CLI
contract, each checked against the file's own geometry or an independent LP,
and the text and HTML blocks they give."""
from __future__ import annotations

import json

import numpy as np
import yaml
from scipy.optimize import linprog

from mobility.check import catalog_path
from mobility.cli import main


def advise_json(capsys, *args) -> dict:
    rc = main(["advise", *map(str, args), "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    return json.loads(out)


def test_conditions_name_the_parallel_axes_of_the_file(capsys):
    """The spatial four-bar's condition names exactly the joints whose axes the
    file writes parallel, and a tilt locks it (mobility 1 → 0)."""
    d = advise_json(capsys, "four_bar_spatial_parallel")
    doc = yaml.safe_load(catalog_path("four_bar_spatial_parallel").read_text())
    axes = {j["name"]: np.array(j["axis"], float) / np.linalg.norm(j["axis"]) for j in doc["joints"]}
    ref = next(iter(axes.values()))
    parallel = {n for n, a in axes.items() if np.linalg.norm(np.cross(a, ref)) < 1e-12}
    [c] = d["conditions"]
    assert {"kind", "members", "text"} <= set(c)
    assert set(c["members"]) == parallel == {"A", "B", "C", "D"}
    assert c["mobility"] == {"before": 1, "after": 0}


def test_exact_mechanism_has_no_conditions(capsys):
    d = advise_json(capsys, "four_bar_planar")
    assert d["exact"] and d["advice"] == [] and d["conditions"] == []
    assert "removable_contacts" not in d and "closing_contacts" not in d


def _form_closed(W: np.ndarray) -> bool:
    """Frictionless form closure: the wrenches (columns) positively span R^6, i.e.
    rank 6 and some strictly positive combination sums to zero (an LP)."""
    if np.linalg.matrix_rank(W) < W.shape[0]:
        return False
    k = W.shape[1]
    r = linprog(-np.ones(k), A_eq=W, b_eq=np.zeros(W.shape[0]), bounds=[(0, 1)] * k, method="highs")
    return r.status == 0 and bool(np.all(r.x > 1e-9))


def _wrench(p, n) -> np.ndarray:
    p, n = np.asarray(p, float), np.asarray(n, float)
    return np.concatenate([n, np.cross(p, n)])


def test_open_grasp_gets_a_closing_contact_the_lp_confirms(capsys):
    """The cube with six frictionless contacts is open; every proposed seventh
    contact closes it by an LP written here from the file's points and normals."""
    d = advise_json(capsys, "closure_cube_six_contacts")
    assert d["removable_contacts"]["closed"] is False
    props = d["closing_contacts"]["proposals"]
    assert props
    doc = yaml.safe_load(catalog_path("closure_cube_six_contacts").read_text())
    base = [_wrench(c["point"], c["normal"]) for c in doc["contacts"]]
    assert not _form_closed(np.array(base).T)
    for p in props:
        assert _form_closed(np.array(base + [_wrench(p["point"], p["normal"])]).T)


def test_closed_grasp_lists_the_contacts_that_may_go(capsys):
    """The cube with seven frictionless contacts: removing any one opens it (LP)."""
    d = advise_json(capsys, "closure_cube_seven_contacts")
    doc = yaml.safe_load(catalog_path("closure_cube_seven_contacts").read_text())
    W = [_wrench(c["point"], c["normal"]) for c in doc["contacts"]]
    may_go = {c["name"] for k, c in enumerate(doc["contacts"])
              if _form_closed(np.array(W[:k] + W[k + 1:]).T)}
    assert set(d["removable_contacts"]["removable"]) == may_go == set()
    assert d["removable_contacts"]["already_minimal"]
    assert "closing_contacts" not in d


def test_text_and_report_panel_carry_the_conditions(capsys, tmp_path):
    assert main(["advise", "door_two_hinges"]) == 0
    out = capsys.readouterr().out
    assert "Geometric conditions" in out and "lower" in out and "upper" in out
    page = tmp_path / "door.html"
    assert main(["report", "door_two_hinges", "-o", str(page)]) == 0
    html = page.read_text()
    assert "Design advice" in html and "Geometric conditions" in html
