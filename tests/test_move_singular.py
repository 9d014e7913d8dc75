"""mobility move from singular starts whose branches carry idle spins or leave a
larger first-order space, and its refusal where only idle spins move — each path
checked against a closed form of its geometry, never the tool's earlier output.

- The six-fold symmetric flat platform on six S–S bars (base radius 2 turned by
  25°, platform radius 1, all in z = 0): lifted by h and turned by ψ every bar
  keeps its length exactly when cos(25° − ψ) = cos 25° + h²/4; the tilts, first-order
  free, are not motions. Every point of that curve keeps the three stresses (rank
  33): the tangent is the previous one's nearest in a larger null space.
- The RSSR of tests/singular_cases.py at its saddle (crank pivot (2, 0, 0) about z,
  ball (1, 0, 0); rocker about y through (4, 0, 0), ball (3, 0, 0); coupler 2):
  (2 − cos t₂ + cos t₁)² + sin² t₁ + sin² t₂ = 4, whose two branches leave the start
  along t₁ = ±√3 t₂, each with the coupler's spin.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from mobility.cli import main
from mobility.format import loads_model
from mobility.mechanism.continuation import move
from tests.mechgen import bar_platform
from tests.singular_cases import rssr_through_axes

TWIST = math.radians(25)


def _flat_platform():
    t = np.radians(60.0 * np.arange(6))
    base = np.c_[2 * np.cos(t + TWIST), 2 * np.sin(t + TWIST), np.zeros(6)]
    return bar_platform(base, np.c_[np.cos(t), np.sin(t), np.zeros(6)], "symmetric flat platform")


def _model(doc):
    return loads_model(yaml.safe_dump(doc, sort_keys=False))


def test_flat_platform_lifts_and_twists_along_the_closed_form():
    p = move(_model(_flat_platform()), steps=30)
    assert p.idle == 6 and [e.kind for e in p.events] == ["singular_start"]
    assert len(p.path) == 31 and max(q.residual for q in p.path) < 1e-8
    assert {q.rank for q in p.path} == {33}
    hs = []
    for q in p.path:
        T = np.asarray(q.poses["platform"])
        h, R = T[2, 3], T[:3, :3]
        psi = math.atan2(R[1, 0], R[0, 0])
        hs.append(h)
        assert np.hypot(T[0, 3], T[1, 3]) < 1e-8 and np.hypot(R[2, 0], R[2, 1]) < 1e-8  # no slide, no tilt
        # the curve: h² = 4(cos(25° − ψ) − cos 25°), both sides of ψ = 25° (where |h| is largest)
        assert abs(h * h - 4 * (math.cos(TWIST - psi) - math.cos(TWIST))) < 1e-8
    assert max(abs(h) for h in hs) > 0.6   # past the highest point, 2·sqrt(1 − cos 25°) = 0.612


@pytest.mark.parametrize("along", [1, 2])
def test_saddle_rssr_leaves_along_either_branch_with_its_spin(along):
    p = move(_model(rssr_through_axes(saddle=True).doc), steps=20, along=along)
    assert p.idle == 1 and p.events[0].kind == "branch_point" and p.events[0].at == 0
    assert len(p.path) == 21 and max(q.residual for q in p.path) < 1e-8
    for q in p.path:
        t1, t2 = q.joints["R1"], q.joints["R2"]
        assert abs((2 - math.cos(t2) + math.cos(t1)) ** 2 + math.sin(t1) ** 2 + math.sin(t2) ** 2 - 4) < 1e-8
    q = p.path[1]
    assert abs(abs(q.joints["R1"] / q.joints["R2"]) - math.sqrt(3)) < 0.05


def test_branches_of_the_saddle_differ():
    doc = rssr_through_axes(saddle=True).doc
    r = [move(_model(doc), steps=3, along=k).path[1].joints for k in (1, 2)]
    assert np.sign(r[0]["R1"] * r[0]["R2"]) != np.sign(r[1]["R1"] * r[1]["R2"])


def test_rigid_but_for_idle_spins_is_refused(tmp_path, capsys):
    # The RSSR whose coupler line crosses both hinge axes: crank and rocker move to first order,
    # but |S2 − S1|² − 4 = 3(t1² + t2²) + O(4) is definite: only the coupler spins.
    f = tmp_path / "rssr.yaml"
    f.write_text(yaml.safe_dump(rssr_through_axes().doc, sort_keys=False))
    assert main(["move", str(f)]) == 2
    err = capsys.readouterr().err
    assert "found rigid but for 1 idle freedom: its other 2 motions move instantaneously only" in err
    assert err.count("\n") == 1
