"""Proposals keep the original motions: the modified mechanism's motions,
restricted to the original bodies, span the original's. Checked against twists
built here from the file's geometry (a rotation about the line through p along
a is [p × a; a] at the world origin) and principal angles computed here."""
import math

import numpy as np
from scipy.linalg import subspace_angles

from mobility.advise.advice import advise
from mobility.advise.motion_space import idle_kept, motion_vectors, motions_kept
from mobility.check import catalog_path
from mobility.format import loads_model
from mobility.mechanism.analysis import analyze
from mobility.mechanism.constraints import scaling

ONE = """
name: one body
space: spatial
bodies: [ground, b]
joints:
  - {{name: J, type: revolute, bodies: [ground, b], point: {p}, axis: {a}}}
  - {{name: K, type: spherical, bodies: [ground, b], point: [0, 0, 3]}}
"""


def one(p, a):
    return loads_model(ONE.format(p=list(p), a=list(a)))


def rotation(p, a, L):
    a = np.asarray(a, float) / np.linalg.norm(a)
    return np.concatenate([np.cross(p, a) / L, a])


def test_the_same_hinge_keeps_the_motion_a_moved_one_does_not():
    # a body on a revolute about z through the origin and a ball on that axis: it turns about z
    m0 = one([0, 0, 0], [0, 0, 1])
    r0 = analyze(m0)
    assert r0.mobility == 1
    assert motions_kept(m0, r0, m0, r0)["kept"]
    # the hinge turned to the line through the ball centre (0, 0, 3) along x: another motion
    m1 = one([0, 0, 3], [1, 0, 0])
    r1 = analyze(m1)
    got = motions_kept(m0, r0, m1, r1)
    L = scaling(m0)[1]
    want = float(subspace_angles(rotation([0, 0, 0], [0, 0, 1], L)[:, None],
                                 rotation([0, 0, 3], [1, 0, 0], L)[:, None])[0])
    assert not got["kept"] and got["dimension"] == [1, 1]
    assert math.isclose(got["angle"], want, rel_tol=1e-9)
    assert math.isclose(want, math.pi / 2, rel_tol=1e-9)  # z against x, through one point on z


def test_motion_vectors_are_the_hinge_rotation_at_the_world_origin():
    m = catalog_path("door_two_hinges")
    model = loads_model(open(m).read())
    r = analyze(model)
    L = scaling(model)[1]
    j = model.joints_by_name["lower"]
    v = motion_vectors(model, r.motions, list(model.moving_bodies), L)
    want = rotation(np.asarray(j.point, float), j.axis, L)
    assert float(np.max(subspace_angles(v.T, want[:, None]))) < 1e-9


def test_door_fix_keeps_its_motion_and_says_its_idle_turn_is_that_motion():
    a = advise(catalog_path("door_two_hinges"))
    p = a.advice[0]
    v = p.verified
    assert v["motions_kept"] and v["motion_space"]["dimension"] == [1, 1]
    assert p.idle == 1 and v["idle_motions"] == [
        {"words": "door: rotation about the line through lower and upper", "original": True}]
    assert "idle 1 — door: rotation about the line through lower and upper, which is its motion: kept" in a.text()
    assert "motions_kept" in a.to_dict()["advice"][0]["verified"]


def test_a_coupler_spin_is_a_new_idle_freedom():
    """R-S-S-R: the coupler between two balls spins about the line through their
    centres, which the four-bar never did."""
    text = open(catalog_path("four_bar_spatial_parallel")).read()
    m0 = loads_model(text)
    m1 = loads_model(text.replace("type: revolute, bodies: [crank, coupler], point: [0.6, 0.8, 0], axis: [0, 0, 1]",
                                  "type: spherical, bodies: [crank, coupler], point: [0.6, 0.8, 0]")
                     .replace("type: revolute, bodies: [coupler, rocker], point: [2.2, 2.4, 0], axis: [0, 0, 1]",
                              "type: spherical, bodies: [coupler, rocker], point: [2.2, 2.4, 0]"))
    r0, r1 = analyze(m0), analyze(m1)
    assert r1.idle == 1
    idle = idle_kept(m0, r0, m1, r1)
    assert [x["original"] for x in idle] == [False]
    # and the coupler's spin about B–C is not in the four-bar's motion space (built here)
    L = scaling(m0)[1]
    B, C = np.array([0.6, 0.8, 0]), np.array([2.2, 2.4, 0])
    spin = rotation(B, C - B, L)
    coupler = list(m0.moving_bodies).index("coupler")
    V = motion_vectors(m0, r0.motions, list(m0.moving_bodies), L)[:, 6 * coupler:6 * coupler + 6]
    assert float(np.max(subspace_angles(V.T, spin[:, None]))) > 0.1


def test_every_offered_proposal_keeps_the_motions():
    for name in ("four_bar_spatial_parallel", "sarrus", "door_two_hinges"):
        for p in advise(catalog_path(name)).advice:
            assert p.verified["motions_kept"] is True
