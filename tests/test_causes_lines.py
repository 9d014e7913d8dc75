"""Lines of force carried in space that lie in one plane, or that all meet one
line: the singularities of a Gough–Stewart platform on six S–S bars [Merlet,
"Singular configurations of parallel manipulators and Grassmann geometry",
Int. J. Robot. Res. 8(5) (1989)]. The geometry is written here; each expectation
is a closed form of it (where lines meet, the stress of six bars, its
second-order form), never the tool's earlier output."""
import numpy as np
import pytest
import yaml

from mobility.mechanism.analysis import analyze
from tests.mechgen import bar_platform, model_of


def _platform(base, platform, name):
    return model_of(bar_platform(base, platform, name))


def _legs_meeting_the_z_axis(seed=7):
    """Six legs, each on the line from its base pivot to a point (0, 0, z_i) of the z axis."""
    rng = np.random.default_rng(seed)
    base, platform = [], []
    for i in range(6):
        t = np.radians(60 * i + rng.uniform(-15, 15))
        b = np.array([2 * np.cos(t), 2 * np.sin(t), 0.0])
        z = np.array([0.0, 0.0, rng.uniform(1.5, 3.0)])
        base.append(b)
        platform.append(b + (z - b) * rng.uniform(0.3, 0.6))
    return np.array(base), np.array(platform)


def test_stewart_legs_meeting_one_line():
    base, platform = _legs_meeting_the_z_axis()
    r = analyze(_platform(base, platform, "legs meeting the z axis"), finite=True)
    assert (r.count, r.dependent, r.mobility, r.idle) == (6, 1, 7, 6)
    (dep,) = r.dependencies
    (cause,) = [c for c in dep.causes if c.kind == "meet_line"]
    assert "all meet one line, the axis through (0, 0, 0) along z" in cause.text
    assert len(cause.members) == 12
    # The stress by hand: leg tensions ω_i with Σ ω_i (P_i − B_i) = 0 and Σ ω_i P_i × (P_i − B_i) = 0
    # (one solution); on the platform's turn about z (P_i' = e_z × P_i, the bases fixed) the
    # second-order form Σ ω_i |P_i'|² is not 0, so the turn does not extend: only the spins do.
    E = np.vstack([(platform - base).T, np.cross(platform, platform - base).T])
    _, s, vt = np.linalg.svd(E)
    assert s[-1] < 1e-9 * s[0] < s[-2]
    w = vt[-1]
    Q = float(np.sum(w * np.sum(np.cross([0, 0, 1], platform) ** 2, axis=1)))
    assert abs(Q) > 1e-3 * np.abs(w).max()
    assert r.second_order["mobility"] == 6 and r.finite["mobility"] == 6


def test_flat_platform_lines_of_force_in_one_plane():
    t = np.radians(60.0 * np.arange(6))
    rng = np.random.default_rng(1)
    base = np.c_[2 * np.cos(t), 2 * np.sin(t), np.zeros(6)] + np.c_[rng.uniform(-0.2, 0.2, (6, 2)), np.zeros(6)]
    platform = np.c_[np.cos(t + 0.4), np.sin(t + 0.4), np.zeros(6)]
    r = analyze(_platform(base, platform, "flat platform"))
    assert (r.dependent, r.mobility, r.idle) == (3, 9, 6)   # forces in the plane z = 0 span 3
    for dep in r.dependencies:
        (cause,) = [c for c in dep.causes if c.kind == "in_plane"]
        assert "lie in one plane (its normal along z)" in cause.text


def test_generic_platform_has_nothing_to_explain():
    # each platform pivot moved across the vertical plane of its leg and the z axis (a lift would
    # keep the leg in that plane, so still meeting the axis): the six lines meet no common line
    base, platform = _legs_meeting_the_z_axis()
    across = np.cross([0, 0, 1], base) / 2
    platform = platform + 0.05 * across * np.array([1, -1, 2, 1, -2, 1])[:, None]
    r = analyze(_platform(base, platform, "legs off the z axis"))
    assert (r.dependent, r.mobility, r.idle) == (0, 6, 6)


def _delta_rods_across(heights=(0.0, 0.3, -0.2)):
    """A Delta robot's six rods with the arms held (each rod an S–S link from an arm tip to the
    platform): pair i radial at 120° i, its rods 0.1 apart across the radius, at height h_i, so
    every rod is horizontal and each pair's plane is across z."""
    base, platform = [], []
    for i, h in enumerate(heights):
        t = np.radians(120 * i)
        r, tg = np.array([np.cos(t), np.sin(t), 0.0]), np.array([-np.sin(t), np.cos(t), 0.0])
        for sgn in (1, -1):
            base.append(1.0 * r + 0.05 * sgn * tg + [0, 0, h])
            platform.append(0.1 * r + 0.05 * sgn * tg + [0, 0, h])
    return np.array(base), np.array(platform)


def test_delta_rod_pairs_all_across_one_direction():
    base, platform = _delta_rods_across()
    d = platform - base
    d /= np.linalg.norm(d, axis=1)[:, None]
    plucker = np.hstack([np.cross(base, d), d])
    assert np.linalg.matrix_rank(plucker, 1e-9) == 4   # six rod lines, two dependencies
    # each pair's equal and opposite forces: a couple (p_a − p_b) × d_a, along z for every pair
    couples = [np.cross(base[2 * i] - base[2 * i + 1], d[2 * i]) for i in range(3)]
    assert all(np.linalg.norm(c[:2]) < 1e-12 < abs(c[2]) for c in couples)
    r = analyze(_platform(base, platform, "Delta rods across z"))
    assert (r.dependent, r.mobility, r.idle) == (2, 8, 6)
    for dep in r.dependencies:
        (cause,) = [c for c in dep.causes if c.kind == "couples"]
        assert "whose planes are parallel (across z)" in cause.text and "hold the couple about z twice" in cause.text
    # tilted out of the horizontal, the pairs' planes are no longer across one direction
    base, platform = _delta_rods_across()
    platform[:, 2] += np.repeat([0.2, -0.1, 0.3], 2)
    r = analyze(_platform(base, platform, "Delta rods tilted"))
    assert r.dependent == 0


def _words(r):
    """What a reader gets of each dependency: the groups carrying alike, and the causes' kinds."""
    return [([tuple(s) for s, _, _ in dep.carried], sorted(c.kind for c in dep.causes)) for dep in r.dependencies]


def _scaled(model_doc, k, shift):
    doc = yaml.safe_load(yaml.safe_dump(model_doc))
    for j in doc["joints"]:
        j["point"] = [float(x) * k + s for x, s in zip(j["point"], shift)]
    return model_of(doc)


@pytest.mark.parametrize("k, shift", [(1e-6, (0, 0, 0)), (1e-4, (0.3, -0.2, 0.1)), (1e3, (5e3, 0, -2e3))])
@pytest.mark.parametrize("build", [_legs_meeting_the_z_axis, _delta_rods_across])
def test_causes_and_groups_do_not_depend_on_the_unit(build, k, shift):
    # A linkage in micrometres is the same linkage in metres: the same dependencies, carried
    # by the same groups, for the same reasons. (Parallel rods 0.1 of the size apart were
    # "carried alike" below a millimetre: the alike test read world-unit moments.)
    doc = bar_platform(*build(), build.__name__)
    r0, r1 = analyze(model_of(doc)), analyze(_scaled(doc, k, shift))
    assert r1.dependent == r0.dependent > 0 and _words(r1) == _words(r0)
    assert all(len(groups) >= 4 for groups, _ in _words(r0))
