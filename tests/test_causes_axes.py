"""The collinear cause in space with revolute axes: a force line that crosses
hinge axes is named only where that is a coincidence (a line has 4 parameters:
a point on it costs 2, crossing an axis 1, so 2b + a ≥ 5; or parallel axes in
one plane). Each expectation is a closed form of the geometry written here
(where lines cross, which lines a force runs along), not the tool's output."""
import numpy as np

from mobility.advise.conditions import geometric_conditions
from mobility.check import catalog_path
from mobility.format import load_model
from mobility.mechanism.analysis import analyze
from mobility.screws import wrench_screw
from tests.mechgen import model_of
from tests.singular_cases import rssr_through_axes


def _R(name, a, b, point, axis):
    return {"name": name, "type": "revolute", "bodies": [a, b], "point": list(point), "axis": list(axis)}


def _S(name, a, b, point):
    return {"name": name, "type": "spherical", "bodies": [a, b], "point": list(point)}


def _crossing(p, d, q, a):
    """Distance between the lines (p, d) and (q, a); they cross when it is 0."""
    p, d, q, a = (np.asarray(x, dtype=float) for x in (p, d, q, a))
    n = np.cross(d, a)
    if np.linalg.norm(n) < 1e-12:
        return float(np.linalg.norm(np.cross(q - p, d)) / np.linalg.norm(d))
    return float(abs((q - p) @ n) / np.linalg.norm(n))


def _causes(r, kind):
    return [(dep, c) for dep in r.dependencies for c in dep.causes if c.kind == kind]


def test_rssr_coupler_line_through_both_hinge_axes():
    # Crank on the z axis through O, ball S1 = (1,0,0); rocker on an axis along y through
    # (4,0,0), ball S2 = (3,0,0). The coupler line is the x axis: it passes through both ball
    # centres (2 × 2 conditions) and crosses both hinge axes (2 × 1): 6 > 4, a coincidence.
    r = analyze(model_of(rssr_through_axes().doc))
    assert (r.count, r.dependent, r.mobility) == (2, 1, 3)
    ((dep, c),) = _causes(r, "collinear")
    assert set(c.members) == {"R1", "S1", "S2", "R2"}
    assert "the centres of S1 and S2 lie on one line that crosses the axes of R1 and R2" in c.text
    # the carried wrench is the force along the x axis, which crosses both axes (closed form)
    (_, w), = [(s, w) for s, w, _ in dep.carried]
    sc = wrench_screw(w)
    assert sc.kind == "force" and abs(abs(sc.direction[0]) - 1) < 1e-9
    assert _crossing(sc.point, sc.direction, [0, 0, 0], [0, 0, 1]) < 1e-9
    assert _crossing(sc.point, sc.direction, [4, 0, 0], [0, 1, 0]) < 1e-9
    assert not _causes(r, "special")


def test_bricard_six_axes_cross_one_line():
    # Six lines in general position have no common transversal; the line-symmetric Bricard
    # linkage's six hinge axes all cross the line through J2 and J5 (checked here by the
    # distance between lines), and its one dependency is the force along that line.
    m = load_model(catalog_path("bricard_line_symmetric"))
    J = {j.name: j for j in m.joints}
    p2, p5 = np.asarray(J["J2"].point, dtype=float), np.asarray(J["J5"].point, dtype=float)
    assert all(_crossing(p2, p5 - p2, j.point, j.axis) < 1e-12 for j in m.joints)
    r = analyze(m)
    ((dep, c),) = _causes(r, "collinear")
    assert set(c.members) == set(J)
    assert "cross one line (five or more lines in general position" in c.text
    (conds,) = [k for k in geometric_conditions(m) if k.kind == "collinear"]
    assert conds.text.startswith("the axes of J1, J2, J3, J4, J5 and J6 must keep crossing one line")


def test_bennett_transversal_is_the_count_not_a_coincidence():
    # Four lines always have common transversals: a force on one is a self-stress that the count
    # (20 equations on 18 freedoms) already forces, so no collinear cause is named; the one
    # geometric dependency is Bennett's.
    r = analyze(catalog_path("bennett"))
    assert (r.count, r.dependent) == (-2, 3)
    assert not _causes(r, "collinear")
    assert _causes(r, "bennett")


def test_four_bar_in_space_at_its_change_point():
    # Ground 5, crank 2, coupler 4, rocker 3 with every pivot on the x axis, modelled in space
    # with hinges along z: the parallel axes explain 3 dependencies (force along z, moments
    # about x and y); the fourth, the force along x, runs along a line crossing all four axes,
    # which lie in one plane (y = 0) only because the pivots are collinear.
    bodies = ["ground", "crank", "coupler", "rocker"]
    pts = [[0, 0, 0], [-2, 0, 0], [2, 0, 0], [5, 0, 0]]
    joints = [_R(n, bodies[i], bodies[(i + 1) % 4], pts[i], [0, 0, 1]) for i, n in enumerate("ABCD")]
    r = analyze(model_of({"name": "four-bar in space", "bodies": bodies, "joints": joints}))
    assert (r.count, r.dependent, r.mobility) == (-2, 4, 2)
    ((dep, c),) = _causes(r, "collinear")
    assert set(c.members) == set("ABCD")
    assert "the parallel axes of A, B, C and D lie in one plane" in c.text
    ((_, w),) = [(s, w) for s, w, _ in dep.carried]
    sc = wrench_screw(w)
    assert sc.kind == "force" and abs(abs(sc.direction[0]) - 1) < 1e-9 and abs(sc.point[1]) < 1e-9


def test_a_ball_and_three_hinges_on_one_line():
    # An RRRS loop (count 18 − 18 = 0) whose ball sits at O and whose three hinges cross the
    # x axis at (1,0,0), (2,0,0), (3,0,0) along z, y and (0,1,1): lines through a point cost 2,
    # crossing three axes 3, 5 > 4, so the force along the x axis is a coincidence: it is
    # reciprocal to every hinge twist (it meets each axis) and passes through the ball, so it is
    # a self-stress, 1 dependent and mobility 1.
    bodies = ["ground", "a", "b", "c"]
    joints = [_R("H1", "ground", "a", [1, 0, 0], [0, 0, 1]), _R("H2", "a", "b", [2, 0, 0], [0, 1, 0]),
              _R("H3", "b", "c", [3, 0, 0], [0, 1, 1]), _S("B", "c", "ground", [0, 0, 0])]
    r = analyze(model_of({"name": "RRRS", "bodies": bodies, "joints": joints}))
    assert (r.count, r.dependent, r.mobility) == (0, 1, 1)
    ((dep, c),) = _causes(r, "collinear")
    assert set(c.members) == {"H1", "H2", "H3", "B"}
    assert "a line through the centre of B crosses the axes of H1, H2 and H3" in c.text
    ((_, w),) = [(s, w) for s, w, _ in dep.carried]
    sc = wrench_screw(w)
    assert sc.kind == "force" and abs(abs(sc.direction[0]) - 1) < 1e-9 and np.linalg.norm(sc.point[1:]) < 1e-9
    # moved off the line, the ball breaks the coincidence: independent, rigid
    joints[3]["point"] = [0, 0.3, 0.1]
    r = analyze(model_of({"name": "RRRS moved", "bodies": bodies, "joints": joints}))
    assert (r.dependent, r.mobility) == (0, 0)


def test_spherical_four_bar_folded_flat():
    # Axes through O in the xy plane at 0°, -30°, 30° and 80° (links of 30°, 60°, 50° and a ground
    # of 80°: 30 + 80 = 60 + 50, a change point). The axes meet at O (3 forces through it repeat:
    # concurrent) and their directions lie in one plane, so the pure moment about z is reciprocal
    # to every rotation about them (m·ω = 0): a fourth dependency, instantaneous 2, and the two
    # branches of a change point (finite 1).
    bodies = ["ground", "crank", "coupler", "rocker"]
    ang = [0, -30, 30, 80]
    joints = [_R(n, bodies[i], bodies[(i + 1) % 4], [0, 0, 0],
                 [float(np.cos(np.radians(a))), float(np.sin(np.radians(a))), 0.0])
              for i, (n, a) in enumerate(zip("ABCD", ang))]
    m = model_of({"name": "spherical four-bar folded flat", "bodies": bodies, "joints": joints})
    r = analyze(m, finite=True)
    assert (r.count, r.dependent, r.mobility) == (-2, 4, 2)
    assert r.finite["mobility"] == 1 and r.finite["branch_count"] == 2
    ((dep, c),) = _causes(r, "perpendicular")
    assert set(c.members) == set("ABCD") and "run across z" in c.text
    ((_, w),) = [(s, w) for s, w, _ in dep.carried]
    assert np.linalg.norm(w[:3]) < 1e-9 and abs(abs(w[5]) - np.linalg.norm(w[3:])) < 1e-9
    assert len(_causes(r, "concurrent")) == 3 and not _causes(r, "special")
    (cond,) = [k for k in geometric_conditions(m) if k.kind == "perpendicular"]
    assert cond.text.startswith("the axes of A, B, C and D must keep their directions in one plane")


def test_coaxial_arm_is_not_also_said_to_cross_one_line():
    # The TALOS left arm (talos_data, joints 2 to 7) at q = 0, held at its wrist: joints 3 and 5
    # are coaxial (the vertical through x = 0.00493, y = 0.1365), so the arm turns about that
    # line with its end held: one dependency, a force that every hinge resists and so crosses
    # every axis. The cause is the coaxial pair; that the axes cross the force's line follows
    # from it and is not named as a second cause.
    S, W = [0.00493, 0.1365, 0.04673], [0.00493, 0.1365, -0.49057]
    geometry = [(S, [1, 0, 0]), (S, [0, 0, 1]), ([0.02493, 0.1365, -0.22627], [0, 1, 0]),
                (W, [0, 0, 1]), (W, [1, 0, 0]), (W, [0, 1, 0])]
    bodies = ["ground"] + [f"l{i}" for i in range(2, 8)]
    joints = [_R(f"j{i + 2}", bodies[i], bodies[i + 1], p, a) for i, (p, a) in enumerate(geometry)]
    joints.append({"name": "hold", "type": "fixed", "bodies": ["l7", "ground"], "point": W})
    r = analyze(model_of({"name": "arm held", "bodies": bodies, "joints": joints}))
    assert (r.count, r.dependent, r.mobility) == (0, 1, 1)
    (dep,) = r.dependencies
    kinds = [c.kind for c in dep.causes]
    assert "coaxial" in kinds and "collinear" not in kinds
    (coax,) = [c for c in dep.causes if c.kind == "coaxial"]
    assert set(coax.members) == {"j3", "j5"}
