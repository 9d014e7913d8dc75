"""Finite mobility where idle spins and an effective motion share one branch:
a flat platform on six S–S bars, every pivot in the plane z = 0. The bars spin
idly (6); the out-of-plane motions (lift h, tilts) are first-order free; the
in-plane self-stresses (3) decide which extend. Expectations are closed forms of
the geometry written here, never the tool's earlier output."""
import math

import numpy as np

from mobility.mechanism.analysis import analyze
from tests.mechgen import bar_platform, model_of

TWIST = math.radians(25)   # the base pivots turned by this from the platform's


def _flat(base, platform, name):
    return model_of(bar_platform(base, platform, name))


def _hexagons():
    t = np.radians(60.0 * np.arange(6))
    base = np.c_[2 * np.cos(t + TWIST), 2 * np.sin(t + TWIST), np.zeros(6)]
    platform = np.c_[np.cos(t), np.sin(t), np.zeros(6)]
    return base, platform


def test_symmetric_flat_platform_lifts_and_twists():
    base, platform = _hexagons()
    L0 = np.linalg.norm(base - platform, axis=1)
    # Closed form of the motion: by the six-fold symmetry every bar has length² 5 − 4cos(25° − ψ) + h²
    # with the platform turned by ψ and lifted by h, so cos(25° − ψ) = cos 25° + h²/4 keeps all six
    # lengths: a real curve through the pose (ψ = O(h²)), one effective freedom beside the 6 spins.
    for h in (0.3, 0.05, 1e-3):
        psi = TWIST - math.acos(math.cos(TWIST) + h * h / 4)
        c, s = math.cos(psi), math.sin(psi)
        moved = platform @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]]) + [0, 0, h]
        assert np.allclose(np.linalg.norm(base - moved, axis=1), L0, rtol=0, atol=1e-12)
        assert abs(psi) < h * h
    r = analyze(_flat(base, platform, "symmetric flat platform"), finite=True)
    # first order: 3 out-of-plane motions + 6 spins; the stresses (in-plane equilibria, zero mean
    # by symmetry) stop the tilts at second order but not the lift (h² equal on every bar)
    assert (r.count, r.dependent, r.mobility, r.idle) == (6, 3, 9, 6)
    assert r.second_order["mobility"] == 7
    f = r.finite
    assert f["decided"] and f["mobility"] == 7 and f["branch_count"] == 1 and f["shaky"]


def test_generic_flat_platform_keeps_only_the_spins():
    # Pivots in general position in the plane: three conics Σ ω_i w_i² = 0 in (h : a : b) have no
    # common real point, so only the spins extend (second-order rigid apart from them).
    rng = np.random.default_rng(3)
    base = np.c_[rng.uniform(-2, 2, (6, 2)), np.zeros(6)]
    platform = np.c_[rng.uniform(-0.7, 0.7, (6, 2)), np.zeros(6)]
    r = analyze(_flat(base, platform, "generic flat platform"), finite=True)
    assert (r.dependent, r.mobility, r.idle) == (3, 9, 6)
    assert r.second_order["mobility"] == 6
    assert r.finite["decided"] and r.finite["mobility"] == 6
