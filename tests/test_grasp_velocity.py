"""Velocity kinematics through G^T v = J qdot: answers that exist or not, unique
or a family, round trips, rigid motion, the CLI's JSON and the text."""
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from mechgen import random_rotation
from mobility.check import catalog_path
from mobility.cli import main
from mobility.errors import InputError
from mobility.format import load_model
from mobility.grasp import analyze_grasp, forward_velocity, grasp_matrices, inverse_velocity
from mobility.grasp.report import grasp_text, velocity_text
from mobility.linalg import null_space, numeric_rank
from mechgen import rigid_move
from test_grasp_matrices import model_of, random_hand

seeds = st.integers(0, 2**32 - 1)
SET = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def catalog(name):
    return grasp_matrices(load_model(catalog_path(name)))


def keeps_contacts(gm, v, q):
    return np.allclose(gm.G.T @ v, gm.J @ q, atol=1e-9 * max(np.abs(v).max(initial=1.0), np.abs(q).max(initial=1.0)))


@SET
@given(seed=seeds)
def test_motions_from_the_null_space_keep_the_contacts(seed):
    rng = np.random.default_rng(seed)
    gm = grasp_matrices(model_of(random_hand(rng)))
    Gs, Js = gm.dimensionless()
    K = np.hstack([Gs.T, -Js])
    N = null_space(K, numeric_rank(K).rank)
    for x in N.T:
        x = np.where(np.abs(x) < 1e-12, 0.0, x)   # a part that is round-off is zero
        v = x[:gm.d] / gm.twist_scale()          # back to world units
        q = x[gm.d:] / gm.rate_scale()
        assert keeps_contacts(gm, v, q)
        f = forward_velocity(gm, q)
        assert f.exists and f.residual < 1e-8
        assert keeps_contacts(gm, f.answer, q)
        # v and the particular answer differ by an object twist that keeps every contact
        assert np.allclose(gm.G.T @ (v - f.answer), 0, atol=1e-8)
        i = inverse_velocity(gm, v)
        assert i.exists and keeps_contacts(gm, v, i.answer)
        assert f.unique == (numeric_rank(Gs).rank == gm.d)
        assert i.unique == (numeric_rank(Js).rank == gm.n_q)


def test_three_finger_sphere_round_trip():
    gm = catalog("grasp_three_finger_sphere")
    rng = np.random.default_rng(0)
    for _ in range(5):
        v = rng.normal(size=6)
        inv = inverse_velocity(gm, v)
        assert inv.exists and inv.unique and inv.nullspace.shape == (9, 0)
        fwd = forward_velocity(gm, inv.answer)
        assert fwd.exists and fwd.unique
        assert np.allclose(fwd.answer, v)


def test_three_finger_sphere_round_trip_through_the_cli(capsys):
    path = str(catalog_path("grasp_three_finger_sphere"))
    twist = [0.1, -0.2, 0.3, 0.5, 0.0, -0.4]
    assert main(["velocity", path, "--twist", ",".join(map(str, twist)), "--json"]) == 0
    inv = json.loads(capsys.readouterr().out)
    assert {"qdot", "exists", "unique", "residual"} <= set(inv)
    assert inv["exists"] is True and inv["unique"] is True
    qdot = ",".join(repr(x) for x in inv["qdot"])
    assert main(["velocity", path, "--qdot", qdot, "--json"]) == 0
    fwd = json.loads(capsys.readouterr().out)
    assert {"twist", "exists", "unique", "residual", "particular", "nullspace"} <= set(fwd)
    assert np.allclose(fwd["twist"], twist) and fwd["unique"] is True


def test_indeterminate_grasp_gives_the_family_of_twists():
    gm = catalog("grasp_two_finger_spin")
    v0 = np.array([0.1, -0.3, 0.2, 0.4, -0.1, 0.6])
    q = inverse_velocity(gm, v0)
    assert q.exists and q.unique   # J is invertible
    r = forward_velocity(gm, q.answer)
    assert r.exists and not r.unique
    assert r.nullspace.shape == (6, 1)
    assert np.allclose(r.nullspace[:, 0], [0, 0, 0, 1, 0, 0])   # spin about the c1-c2 line
    assert "line through c1, c2" in r.nullspace_words[0]
    for c in (-2.0, 0.3, 5.0):
        assert keeps_contacts(gm, r.family([c]), q.answer)
    # v0 is in the family: the particular answer plus some spin
    assert np.allclose(r.answer[[0, 1, 2, 4, 5]], v0[[0, 1, 2, 4, 5]])
    assert abs(r.answer[3]) < 1e-12   # the least-norm member adds no spin
    d = r.to_dict()
    assert d["unique"] is False and len(d["nullspace"]) == 1 and d["particular"] == d["twist"]
    # rates that squeeze the sphere (knuckle1.child pushes c1 along its normal) break a contact
    s = forward_velocity(gm, [0, 1, 0, 0, 0, 0])
    assert not s.exists and s.residual > 0.1


def test_redundant_grasp_gives_the_family_of_joint_rates():
    gm = catalog("grasp_planar_redundant_finger")
    r = inverse_velocity(gm, [0.1, 0.0, 0.2])
    assert r.exists and not r.unique and r.nullspace.shape == (5, 1)
    assert np.allclose(gm.J @ r.nullspace, 0)
    assert np.allclose(r.nullspace[3:, 0], 0)   # the self-motion is the 3R finger's
    for c in (-1.0, 2.5):
        assert keeps_contacts(gm, np.array(r.given), r.family([c]))
    f = forward_velocity(gm, r.family([0.7]))
    assert f.exists and f.unique and np.allclose(f.answer, [0.1, 0.0, 0.2])


def test_rates_that_break_a_contact_do_not_exist():
    gm = catalog("grasp_notes_hand_jacobian")
    # J2 alone pushes c2 into the box, held still by the palm (c1) and the slider (c3)
    f = forward_velocity(gm, [0, 1, 0])
    assert not f.exists and f.residual > 1
    assert f.to_dict()["exists"] is False
    worst = gm.component_labels[int(np.argmax(np.abs(f.mismatch)))]
    assert worst == "c2.n"
    # J3 moves no contact: the box stays still, exactly
    g = forward_velocity(gm, [0, 0, 1])
    assert g.exists and g.unique and np.allclose(g.answer, 0)
    # lifting the box off the palm is no motion of the hand's
    i = inverse_velocity(gm, [0, 1, 0, 0, 0, 0])
    assert not i.exists and i.residual > 0.5 and not i.unique
    assert np.allclose(i.nullspace[:, 0], [0, 0, 1])


@SET
@given(seed=seeds)
def test_rigid_motion_keeps_the_velocity_answers(seed):
    rng = np.random.default_rng(seed)
    doc = random_hand(rng, types=["R", "P", "H", "C", "U"])
    Q, d = random_rotation(rng), rng.normal(size=3) * 5
    a, b = grasp_matrices(model_of(doc)), grasp_matrices(model_of(rigid_move(doc, Q, d)))
    Ad = np.kron(np.eye(2), Q)
    q = rng.normal(size=a.n_q)
    fa, fb = forward_velocity(a, q), forward_velocity(b, q)
    assert (fa.exists, fa.unique) == (fb.exists, fb.unique)
    # the same family of answers (the particular members may differ: the least-norm choice
    # weighs v by the file's characteristic length, and bodies without an origin do not move
    # with the grasp; where no answer exists, the least-squares weights differ likewise)
    if fa.exists:
        same_family(fb, Ad @ fa.answer, Ad @ fa.nullspace)
        assert fa.residual < 1e-8 and fb.residual < 1e-8
    v = rng.normal(size=6)
    ia, ib = inverse_velocity(a, v), inverse_velocity(b, Ad @ v)
    assert (ia.exists, ia.unique) == (ib.exists, ib.unique)
    if ia.exists:
        same_family(ib, ia.answer, ia.nullspace)


def same_family(r, particular, nullspace):
    """r's answers are particular + span(nullspace), for least squares too."""
    assert r.nullspace.shape == nullspace.shape
    both = np.hstack([r.nullspace, nullspace])
    assert numeric_rank(both).rank == r.nullspace.shape[1]
    diff = r.answer - particular
    if r.nullspace.shape[1]:
        c, *_ = np.linalg.lstsq(r.nullspace, diff, rcond=None)
        diff = diff - r.nullspace @ c
    assert np.allclose(diff, 0, atol=1e-7 * np.abs(particular).max(initial=1.0))


def test_wrong_number_of_values_is_refused():
    gm = catalog("grasp_three_finger_sphere")
    with pytest.raises(InputError) as e:
        forward_velocity(gm, [1, 2])
    assert e.value.place == "qdot" and "knuckle1.parent" in e.value.expected
    with pytest.raises(InputError):
        inverse_velocity(gm, [1, 2, 3])
    planar = catalog("grasp_planar_redundant_finger")
    with pytest.raises(InputError):
        inverse_velocity(planar, [0, 0, 0, 0, 0, 1])


def test_zero_rates_and_model_input():
    model = load_model(catalog_path("grasp_three_finger_sphere"))
    r = forward_velocity(model, np.zeros(9))
    assert r.exists and r.unique and np.allclose(r.answer, 0)
    r2 = inverse_velocity(analyze_grasp(model), np.zeros(6))
    assert r2.exists and np.allclose(r2.answer, 0)


def test_text_reports():
    res = analyze_grasp(load_model(catalog_path("grasp_notes_hand_jacobian")))
    text = grasp_text(res)
    for part in ("G~^T", "J~", "c2.wo", "redundant      yes", "indeterminate  no", "J3 = 1"):
        assert part in text
    gm = catalog("grasp_two_finger_spin")
    t = velocity_text(forward_velocity(gm, [1, 0, 0, 0, 0, 0]))
    assert "unique: NO" in t and "line through c1, c2" in t
    t = velocity_text(forward_velocity(catalog("grasp_notes_hand_jacobian"), [0, 1, 0]))
    assert "exists: NO" in t and "c2.n" in t
    t = velocity_text(inverse_velocity(catalog("grasp_planar_redundant_finger"), [0.1, 0, 0.2]))
    assert "joint motions that move no contact" in t


def test_library_errors_name_parameters_and_the_cli_names_flags(capsys):
    # Called from Python, the error names the parameter (no "<command line>", no flag);
    # the command line reports the same refusal at its flag.
    from mobility.check import catalog_path
    from mobility.cli import main
    from mobility.errors import ArgumentError

    gm = catalog("grasp_three_finger_sphere")
    with pytest.raises(ArgumentError) as e:
        inverse_velocity(gm, [1, 2, 3])
    assert e.value.parameter == "twist" and str(e.value).startswith("twist: expected 6 finite numbers")
    assert "<command line>" not in str(e.value) and "--" not in str(e.value)
    assert main(["velocity", str(catalog_path("grasp_three_finger_sphere")), "--twist", "1,2,3"]) == 2
    err = capsys.readouterr().err
    assert "<command line>: --twist: expected 6 finite numbers" in err
