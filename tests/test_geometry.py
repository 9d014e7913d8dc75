"""Geometry layer: shapes, poses, the fcl adapter's traps, contact detection.

Every detection test checks analytic answers, then the same after a random rigid
move of the whole scene (hypothesis): points move with the scene, normals rotate.
"""
from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from mobility.errors import InputError
from mobility.geometry import (
    ContactScene,
    Pose,
    Shape,
    complete_frame,
    complete_frame_2d,
    detect_all,
    detect_contacts,
    parse_pose,
    parse_shape,
    to_planar,
)
from mobility.geometry import fcl_adapter as fa
from mobility.geometry.poses import rotation_from_quat, rotation_from_rpy

DATA = pathlib.Path(__file__).parent / "data"
I = Pose.identity()
S2 = math.sqrt(2.0)

FAST = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


# --------------------------------------------------------------------------- helpers

@st.composite
def rigid(draw):
    q = draw(st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: sum(x * x for x in v) > 0.05))
    p = draw(st.lists(st.floats(-5, 5), min_size=3, max_size=3))
    return Pose(rotation_from_quat(*q), p)


def pose(p=(0, 0, 0), R=None):
    return Pose(np.eye(3) if R is None else R, p)


def cube_mesh():
    return parse_shape({"mesh": "cube.stl"}, file="t.yaml", place="bodies[0].shape", base_dir=DATA)


def vblock_mesh():
    return parse_shape({"mesh": "vblock.obj"}, file="t.yaml", place="bodies[0].shape", base_dir=DATA)


def moved(T: Pose, *shape_poses):
    """Move every (shape, pose) of a scene by T."""
    out = []
    for s, P in shape_poses:
        out += [s, T.compose(P)]
    return out


def assert_points(got, expected, atol=1e-6):
    got = np.asarray(got, dtype=float).reshape(-1, 3)
    expected = np.asarray(expected, dtype=float).reshape(-1, 3)
    assert len(got) == len(expected), f"{len(got)} points, expected {len(expected)}:\n{got}\nvs\n{expected}"
    used = set()
    for e in expected:
        d = np.linalg.norm(got - e, axis=1)
        for i in np.argsort(d):
            if i not in used and d[i] <= atol:
                used.add(int(i))
                break
        else:
            raise AssertionError(f"no detected point near {e}:\n{got}")


def check_frames(contacts):
    for c in contacts:
        F = c.frame
        assert np.allclose(F.T @ F, np.eye(3), atol=1e-12)
        assert np.linalg.det(F) > 0
        assert np.allclose(F[:, 0], c.normal)
        assert np.allclose(F, complete_frame(c.normal))


# --------------------------------------------------------------------------- conventions

def test_complete_frame_conventions():
    x, y, z = np.eye(3)
    assert np.allclose(complete_frame(z), np.column_stack([z, x, y]))
    assert np.allclose(complete_frame(x), np.column_stack([x, y, z]))
    assert np.allclose(complete_frame(y), np.column_stack([y, z, x]))
    F = complete_frame([1, 1, 0])  # tie: first index wins (k = 0, e = z)
    assert np.allclose(F[:, 1], np.cross(z, [1, 1, 0]) / S2)
    assert np.allclose(complete_frame_2d([1, 0]), [[1, 0], [0, 1]])
    with pytest.raises(ValueError):
        complete_frame([0, 0, 0])


# --------------------------------------------------------------------------- detection

PLANE = (Shape.box(10, 10, 0.2), pose((0, 0, -0.1)))  # top face z = 0


@FAST
@given(T=rigid())
@example(T=I)
def test_sphere_on_plane(T):
    ball = (Shape.sphere(0.5), pose((0.3, 0.2, 0.5)))
    cs = detect_contacts(*moved(T, PLANE, ball))
    assert len(cs) == 1 and cs[0].kind == "point"
    assert_points([cs[0].point], [T.apply([0.3, 0.2, 0.0])])
    assert np.allclose(cs[0].normal, T.R[:, 2], atol=1e-9)  # from the plane into the ball: up
    assert abs(cs[0].depth) < 1e-9
    check_frames(cs)
    back = detect_contacts(*moved(T, ball, PLANE))  # the other order: normal flips
    assert np.allclose(back[0].normal, -T.R[:, 2], atol=1e-9)


def v_plates(r_ball=0.5):
    """Two plates forming a 90° V along z with its bottom at (0, 1), and a ball in it."""
    plates = []
    for theta, s in ((math.pi / 4, 1.0), (-math.pi / 4, -1.0)):
        R = rotation_from_rpy(0, 0, theta)
        n = R[:, 1]  # the plate's top face normal
        q = np.array([0.0, 1.0, 0.0]) + np.array([s, 1.0, 0.0]) / S2  # face centre, 1 up the face
        plates.append((Shape.box(2.0, 0.5, 1.0), Pose(R, q - 0.25 * n)))
    ball = (Shape.sphere(r_ball), pose((0, 1 + r_ball * S2, 0)))
    return plates, ball


@FAST
@given(T=rigid())
@example(T=I)
def test_sphere_in_v_block_two_plates(T):
    plates, ball = v_plates()
    r = 0.5
    expect = {0: ([r / S2, 1 + r / S2, 0], [1 / S2, -1 / S2, 0]), 1: ([-r / S2, 1 + r / S2, 0], [-1 / S2, -1 / S2, 0])}
    bodies = {"ball": ball, "p0": plates[0], "p1": plates[1]}
    bodies = {k: (s, T.compose(P)) for k, (s, P) in bodies.items()}
    found = detect_all(bodies, [("ball", "p0"), ("ball", "p1")])
    for i in (0, 1):
        cs = found[("ball", f"p{i}")]
        assert len(cs) == 1
        assert_points([cs[0].point], [T.apply(expect[i][0])])
        assert np.allclose(cs[0].normal, T.rotate(expect[i][1]), atol=1e-9)  # into the plate
        check_frames(cs)


@FAST
@given(T=rigid())
@example(T=I)
def test_sphere_in_v_block_mesh(T):
    r = 0.5
    ball = (Shape.sphere(r), pose((0, 1 + r * S2, 0)))
    cs = detect_contacts(*moved(T, ball, (vblock_mesh(), I)))
    assert len(cs) == 2 and {c.region for c in cs} == {0, 1}
    assert_points([c.point for c in cs], [T.apply([r / S2, 1 + r / S2, 0]), T.apply([-r / S2, 1 + r / S2, 0])])
    want = [T.rotate([1 / S2, -1 / S2, 0]), T.rotate([-1 / S2, -1 / S2, 0])]
    for c in cs:
        assert min(np.linalg.norm(c.normal - w) for w in want) < 1e-9
        assert abs(c.depth) < 1e-9
    check_frames(cs)


@FAST
@given(T=rigid())
@example(T=I)
def test_box_on_box_overlap_rectangle(T):
    base = (Shape.box(2, 2, 1), I)  # top face z = 0.5, |x|, |y| <= 1
    top = (Shape.box(1, 1, 0.5), pose((0.8, 0.7, 0.75)))  # overhangs two edges
    cs = detect_contacts(*moved(T, base, top))
    assert {c.kind for c in cs} == {"patch"}
    corners = [[0.3, 0.2, 0.5], [1, 0.2, 0.5], [1, 1, 0.5], [0.3, 1, 0.5]]
    assert_points([c.point for c in cs], T.apply(corners))
    for c in cs:
        assert np.allclose(c.normal, T.R[:, 2], atol=1e-9)
    check_frames(cs)


@FAST
@given(T=rigid())
@example(T=I)
def test_box_on_box_rotated_inside(T):
    R = rotation_from_rpy(0, 0, math.radians(30))
    top = (Shape.box(1, 0.6, 0.5), Pose(R, (0.1, -0.2, 0.75)))
    cs = detect_contacts(*moved(T, (Shape.box(2, 2, 1), I), top))
    local = np.array([[sx * 0.5, sy * 0.3, -0.25] for sx in (-1, 1) for sy in (-1, 1)])
    assert_points([c.point for c in cs], T.apply(top[1].apply(local)))


@FAST
@given(T=rigid())
@example(T=I)
def test_cylinder_on_its_side_is_a_line(T):
    lying = rotation_from_rpy(0, math.pi / 2, 0)  # axis along x
    base = (Shape.box(2, 2, 1), I)
    for x0, ends in ((0.2, [-0.3, 0.7]), (0.8, [0.3, 1.0])):  # the second overhangs x = 1
        cyl = (Shape.cylinder(0.3, 1.0), Pose(lying, (x0, 0.1, 0.8)))
        cs = detect_contacts(*moved(T, base, cyl))
        assert [c.kind for c in cs] == ["line", "line"]
        assert_points([c.point for c in cs], T.apply([[ends[0], 0.1, 0.5], [ends[1], 0.1, 0.5]]))
        assert np.allclose(cs[0].normal, T.R[:, 2], atol=1e-9)


@FAST
@given(T=rigid())
@example(T=I)
def test_mesh_cube_against_sphere(T):
    cube = (cube_mesh(), I)
    assert cube[0].convex and cube[0].kind == "mesh"
    ball = (Shape.sphere(0.25), pose((0.1, 0.2, 0.75)))  # on the top face
    cs = detect_contacts(*moved(T, cube, ball))
    assert len(cs) == 1
    assert_points([cs[0].point], [T.apply([0.1, 0.2, 0.5])])
    assert np.allclose(cs[0].normal, T.R[:, 2], atol=1e-9)
    k = 0.25 / S2  # on the edge x = z = 0.5
    ball = (Shape.sphere(0.25), pose((0.5 + k, 0.2, 0.5 + k)))
    cs = detect_contacts(*moved(T, cube, ball))
    assert len(cs) == 1
    assert_points([cs[0].point], [T.apply([0.5, 0.2, 0.5])])
    assert np.allclose(cs[0].normal, T.rotate([1 / S2, 0, 1 / S2]), atol=1e-6)


@FAST
@given(T=rigid())
@example(T=I)
def test_three_finger_grasp_of_a_box(T):
    fingers = {
        "f1": ((1.1, 0.2, 0.1), (1.0, 0.2, 0.1), (-1, 0, 0)),
        "f2": ((-1.1, -0.3, 0.0), (-1.0, -0.3, 0.0), (1, 0, 0)),
        "f3": ((0.4, 0.6, -0.2), (0.4, 0.5, -0.2), (0, -1, 0)),
    }
    bodies = {"object": (Shape.box(2, 1, 1), T)}
    for name, (c, _, _) in fingers.items():
        bodies[name] = (Shape.sphere(0.1), T.compose(pose(c)))
    found = detect_all(bodies, [(f, "object") for f in fingers])
    for name, (_, point, normal) in fingers.items():
        cs = found[(name, "object")]
        assert len(cs) == 1 and cs[0].bodies == (name, "object")
        assert_points([cs[0].point], [T.apply(point)])
        assert np.allclose(cs[0].normal, T.rotate(normal), atol=1e-9)  # into the object
    # the same scene through the broadphase: exactly the three finger pairs (in body order)
    assert sorted(detect_all(bodies)) == [("object", f) for f in sorted(fingers)]


@FAST
@given(T=rigid())
@example(T=I)
def test_curved_contacts_parallel_cylinders_and_rim(T):
    along_x = rotation_from_rpy(0, math.pi / 2, 0)
    a = (Shape.cylinder(0.2, 2.0), Pose(along_x, (0, 0, 0)))
    b = (Shape.cylinder(0.3, 1.0), Pose(along_x, (0.3, 0, 0.5)))  # resting on a, axes parallel
    cs = detect_contacts(*moved(T, a, b))
    assert [c.kind for c in cs] == ["line", "line"]
    assert_points([c.point for c in cs], T.apply([[-0.2, 0, 0.2], [0.8, 0, 0.2]]), atol=1e-6)
    assert np.allclose(cs[0].normal, T.R[:, 2], atol=1e-6)
    # a tilted cylinder standing on its rim: one point, the lowest rim point
    tilt = 0.5
    c = (Shape.cylinder(0.3, 1.0), Pose(rotation_from_rpy(tilt, 0, 0), (0, 0, 0.5 + 0.5 * math.cos(tilt) + 0.3 * math.sin(tilt))))
    cs = detect_contacts(*moved(T, (Shape.box(2, 2, 1), I), c))
    assert len(cs) == 1
    assert_points([cs[0].point], [T.apply([0, 0.5 * math.sin(tilt) - 0.3 * math.cos(tilt), 0.5])])
    assert np.allclose(cs[0].normal, T.R[:, 2], atol=1e-9)


def test_nonconvex_mesh_pair_merges_coplanar_regions():
    vb = vblock_mesh()
    cs = detect_contacts(vb, I, vb, pose((0, 2, 0)))  # stacked: the two shoulders touch the bottom face
    assert {c.region for c in cs} == {0}  # coplanar regions with one normal: one patch (their hull)
    assert_points([c.point for c in cs], [[-2, 2, -0.5], [-2, 2, 0.5], [2, 2, 0.5], [2, 2, -0.5]])
    assert all(np.allclose(c.normal, [0, 1, 0]) for c in cs)


def test_cylinder_cap_on_face_is_a_polygon():
    cs = detect_contacts(Shape.box(2, 2, 1), I, Shape.cylinder(0.3, 1.0), pose((0.2, 0.1, 1.0)), circle_points=16)
    assert len(cs) == 16 and cs[0].kind == "patch"
    P = np.array([c.point for c in cs])
    assert np.allclose(P[:, 2], 0.5)
    assert np.allclose(np.hypot(P[:, 0] - 0.2, P[:, 1] - 0.1), 0.3)


def test_capsule_lying_and_standing():
    lying = (Shape.capsule(0.2, 1.0), Pose(rotation_from_rpy(math.pi / 2, 0, 0), (0.0, 0.0, 0.7)))
    cs = detect_contacts(Shape.box(2, 2, 1), I, *lying)
    assert_points([c.point for c in cs], [[0, -0.5, 0.5], [0, 0.5, 0.5]])
    cs = detect_contacts(Shape.box(2, 2, 1), I, Shape.capsule(0.2, 1.0), pose((0.1, 0, 1.2)))
    assert_points([c.point for c in cs], [[0.1, 0, 0.5]])


def test_penetration_depth_and_gap_sign():
    sunk = detect_contacts(Shape.box(2, 2, 1), I, Shape.box(1, 1, 0.5), pose((0, 0, 0.74)))
    assert len(sunk) == 4 and all(abs(c.depth - 0.01) < 1e-12 for c in sunk)
    assert np.allclose([c.point[2] for c in sunk], 0.495)  # mid-plane
    apart = detect_contacts(Shape.box(2, 2, 1), I, Shape.box(1, 1, 0.5), pose((0, 0, 0.75 + 1e-7)))
    assert len(apart) == 4 and all(abs(c.depth + 1e-7) < 1e-12 for c in apart)
    far = detect_contacts(Shape.box(2, 2, 1), I, Shape.box(1, 1, 0.5), pose((0, 0, 0.75 + 1e-3)))
    assert far == []


def test_mesh_on_mesh_and_box_on_nonconvex_mesh():
    vb = (vblock_mesh(), I)
    cs = detect_contacts(*vb, cube_mesh(), pose((1.5, 2.5, 0.0)))  # on the right shoulder, y = 2
    assert_points([c.point for c in cs], [[1, 2, -0.5], [1, 2, 0.5], [2, 2, 0.5], [2, 2, -0.5]])
    cs = detect_contacts(*vb, Shape.box(0.6, 0.4, 0.4), pose((-1.5, 2.2, 0.1)))  # two triangles merge
    assert_points([c.point for c in cs], [[-1.8, 2, -0.1], [-1.2, 2, -0.1], [-1.2, 2, 0.3], [-1.8, 2, 0.3]])
    assert {c.region for c in cs} == {0}


def test_to_planar_merges_extruded_corners():
    cs = detect_contacts(Shape.box(2, 2, 1), I, Shape.box(1, 1, 1), pose((0.8, 1.5, 0)))
    pc = to_planar(cs)
    assert [c.kind for c in pc] == ["line", "line"]
    assert np.allclose(sorted(c.point[0] for c in pc), [0.3, 1.0])
    assert np.allclose(pc[0].point[1], 1.0) and np.allclose(pc[0].normal, [0, 1])


# --------------------------------------------------------------------------- adapter traps

def scene(**bodies):
    s = fa.FclScene()
    for k, v in bodies.items():
        s.add(k, *v)
    return s


def test_trap_normal_direction_by_identity():
    mesh = (cube_mesh(), I)
    ball = (Shape.sphere(0.25), pose((0.1, 0.2, 0.7)))  # 0.05 deep into the top face
    raw_ab = fa.raw_collide(*mesh, *ball)
    raw_ba = fa.raw_collide(*ball, *mesh)
    # fcl: c.o1 is always the mesh, so the normal does not flip with the call order
    assert all(c["o1_is_a"] for c in raw_ab) and not any(c["o1_is_a"] for c in raw_ba)
    assert np.allclose(raw_ab[0]["normal"], raw_ba[0]["normal"])
    s = scene(mesh=mesh, ball=ball)
    for c in s.collide("mesh", "ball"):
        assert c.normal[2] > 0.9  # from the mesh into the ball
    for c in s.collide("ball", "mesh"):
        assert c.normal[2] < -0.9  # from the ball into the mesh
    # primitive pairs follow call order; the adapter agrees
    s2 = scene(box=(Shape.box(1, 1, 1), I), ball=ball)
    assert s2.collide("box", "ball")[0].normal[2] > 0.9 and s2.collide("ball", "box")[0].normal[2] < -0.9


def test_trap_depth_sign_and_pinned_solver():
    assert fa.SOLVER == fa.fcl.GJKSolverType.GST_LIBCCD
    mesh = (cube_mesh(), I)
    ball = (Shape.sphere(0.25), pose((0.1, 0.2, 0.7)))
    assert all(c["depth"] < 0 for c in fa.raw_collide(*mesh, *ball))  # fcl: negative for mesh–sphere
    lying = Pose(rotation_from_rpy(math.pi / 2, 0, 0), (0.1, 0.2, 0.5 + 0.5 - 0.05))
    raw = fa.raw_collide(Shape.box(2, 2, 1), I, Shape.cylinder(0.5, 2.0), lying, solver="indep")
    assert raw[0]["depth"] < 0  # GST_INDEP: sign flipped (and the normal is off)
    for a, b in ((mesh, ball), ((Shape.box(2, 2, 1), I), (Shape.cylinder(0.5, 2.0), lying))):
        cs = scene(a=a, b=b).collide("a", "b")  # per triangle for the mesh: the deepest is the face's
        assert all(c.depth >= 0 for c in cs) and abs(max(c.depth for c in cs) - 0.05) < 1e-3


def test_trap_nearest_points_in_local_frames():
    Tm = Pose(rotation_from_rpy(0.3, -0.2, 0.5), (1.0, 2.0, 3.0))
    mesh = (cube_mesh(), Tm)
    ball = (Shape.sphere(0.25), Pose(I.R, Tm.apply([0.1, 0.2, 1.0])))  # 0.25 above the top face
    raw = fa.raw_distance(*mesh, *ball)
    assert abs(raw["distance"] - 0.25) < 1e-9
    q0, q1 = raw["points"]
    assert abs(np.linalg.norm(q0 - q1) - 0.25) > 0.1  # fcl's points are not world points
    sep = scene(mesh=mesh, ball=ball).separation("mesh", "ball")
    assert abs(sep.distance - 0.25) < 1e-9 and not sep.overlap
    assert np.allclose(sep.point_a, Tm.apply([0.1, 0.2, 0.5]), atol=1e-9)
    assert np.allclose(sep.point_b, Tm.apply([0.1, 0.2, 0.75]), atol=1e-9)
    # penetrating: fcl's nearest points are garbage; the adapter returns none
    deep = (Shape.sphere(0.25), Pose(I.R, Tm.apply([0.1, 0.2, 0.6])))
    sep = scene(mesh=mesh, ball=deep).separation("mesh", "ball")
    assert sep.overlap and sep.point_a is None and sep.point_b is None


def test_trap_small_gap_and_missed_exact_touch():
    box = (Shape.box(2, 2, 2), I)
    ball = (Shape.sphere(0.5), pose((0, 0, 1.5 + 1e-9)))
    assert fa.raw_collide(*box, *ball) == []  # fcl: a 1e-9 gap is no contact
    assert scene(a=box, b=ball).touching("a", "b", tol=1e-6)
    cs = detect_contacts(*box, *ball)
    assert len(cs) == 1 and abs(cs[0].depth + 1e-9) < 1e-12
    # an exact box–cylinder touch: fcl's collide misses it, its distance says overlap
    cyl = (Shape.cylinder(0.5, 2.0), Pose(rotation_from_rpy(math.pi / 2, 0, 0), (0.1, 0.2, 1.5)))
    assert fa.raw_collide(*box, *cyl) == []
    cs = detect_contacts(*box, *cyl)
    assert_points([c.point for c in cs], [[0.1, -0.8, 1.0], [0.1, 1.0, 1.0]])  # clipped at y = 1


def test_trap_flat_contacts_one_point_or_four():
    box = (Shape.box(2, 2, 1), I)
    cap = (Shape.cylinder(0.3, 1.0), pose((0.2, 0.1, 1.0 - 1e-4)))
    assert len(fa.raw_collide(*box, *cap)) == 1  # fcl: one arbitrary point of the disc
    assert len(detect_contacts(*box, *cap)) == 16
    # box–box: fcl gives at most four points; here the patch is a pentagon
    top = (Shape.box(1, 1, 0.5), Pose(rotation_from_rpy(0, 0, 0.5), (0.8, 0.7, 0.75 - 1e-4)))
    raw = np.array([c["pos"] for c in fa.raw_collide(*box, *top)])
    ours = np.array([c.point for c in detect_contacts(*box, *top)])
    assert len(raw) == 4 and len(ours) == 5
    for p in raw:  # fcl's points are corners of the true patch, but not all of them
        assert np.min(np.linalg.norm(ours[:, :2] - p[:2], axis=1)) < 1e-6
    # axis-aligned overhang: fcl's four are exactly the rectangle's corners
    top = (Shape.box(1, 1, 0.5), pose((0.8, 0.7, 0.75 - 1e-4)))
    raw = np.array([c["pos"] for c in fa.raw_collide(*box, *top)])
    assert_points(np.c_[raw[:, :2], np.full(4, 0.5)], [c.point for c in detect_contacts(*box, *top)], atol=1e-4)


def test_objects_built_once_per_body():
    bodies = {"base": (Shape.box(2, 2, 1), I), "ball": (Shape.sphere(0.25), pose((0, 0, 0.75))),
              "cube": (cube_mesh(), pose((0.5, 0.5, 1.0)))}
    sc = ContactScene(bodies)
    for _ in range(3):
        sc.detect_all([("base", "ball"), ("base", "cube"), ("ball", "cube")])
    assert sc.fcl.builds == 3


def test_broadphase_agrees_with_all_pairs():
    rng = np.random.default_rng(7)
    bodies = {}
    for i in range(40):
        shape = [Shape.sphere(0.3), Shape.box(0.5, 0.4, 0.3), Shape.capsule(0.15, 0.4)][i % 3]
        R = rotation_from_quat(*rng.normal(size=4))
        bodies[f"b{i}"] = (shape, Pose(R, rng.uniform(0, 3, size=3)))
    sc = ContactScene(bodies)
    names = list(bodies)
    brute = {(a, b) for i, a in enumerate(names) for b in names[i + 1:] if sc.detect(a, b)}
    assert brute  # some bodies overlap
    assert brute <= set(sc.candidate_pairs())
    assert set(sc.detect_all()) == brute


# --------------------------------------------------------------------------- parsing

def test_parse_shapes_ok(tmp_path):
    f = dict(file="m.yaml", place="bodies[1].shape", base_dir=DATA)
    assert parse_shape({"box": [1, 2, 3]}, **f) == Shape.box(1, 2, 3)
    assert parse_shape({"sphere": 0.5}, **f).params == (0.5,)
    assert parse_shape({"cylinder": {"radius": 1, "length": 2.0}}, **f) == Shape.cylinder(1, 2)
    assert parse_shape({"capsule": {"radius": 1, "length": 2}}, **f).kind == "capsule"
    m = parse_shape({"mesh": "cube.stl"}, **f)
    assert m.path == DATA / "cube.stl" and m.convex and len(m.faces) == 12
    # the same file through a subfolder and back, and a copy in a subfolder: same content
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "cube.stl").write_bytes((DATA / "cube.stl").read_bytes())
    inside = dict(f, base_dir=tmp_path)
    assert m == parse_shape({"mesh": "parts/cube.stl"}, **inside)
    assert m == parse_shape({"mesh": "parts/../parts/./cube.stl"}, **inside)
    v = parse_shape({"mesh": {"path": "vblock.obj", "scale": 0.001}}, **f)
    assert not v.convex and v.closed and np.isclose(v.vertices[:, 0].max(), 0.002)


@pytest.mark.parametrize(
    "value, message",
    [
        ({"box": [1, 2]}, "m.yaml: bodies[1].shape.box: expected three positive finite lengths [lx, ly, lz], found [1, 2]"),
        ({"box": [1, 0, 3]}, "m.yaml: bodies[1].shape.box: expected three positive finite lengths [lx, ly, lz], found [1, 0, 3]"),
        ({"box": [1, float("nan"), 3]}, "m.yaml: bodies[1].shape.box: expected three positive finite lengths [lx, ly, lz], found [1, nan, 3]"),
        ({"box": [1, True, 3]}, "m.yaml: bodies[1].shape.box: expected three positive finite lengths [lx, ly, lz], found [1, True, 3]"),
        ({"sphere": -1}, "m.yaml: bodies[1].shape.sphere: expected a positive finite radius, found -1"),
        ({"sphere": "1"}, "m.yaml: bodies[1].shape.sphere: expected a positive finite radius, found '1'"),
        ({"sphere": float("inf")}, "m.yaml: bodies[1].shape.sphere: expected a positive finite radius, found inf"),
        ({"cylinder": {"radius": 1}}, "m.yaml: bodies[1].shape.cylinder: expected a mapping {radius: r, length: l} with a length, found {'radius': 1}"),
        ({"cylinder": {"radius": 1, "length": 0}}, "m.yaml: bodies[1].shape.cylinder.length: expected a positive finite number, found 0"),
        ({"capsule": {"radius": 1, "length": 1, "r": 2}}, "m.yaml: bodies[1].shape.capsule.r: expected one of the capsule keys radius, length, found 'r'"),
        ({"capsule": [1, 2]}, "m.yaml: bodies[1].shape.capsule: expected a mapping {radius: r, length: l} of positive finite numbers, found [1, 2]"),
        ({"cone": 1}, "m.yaml: bodies[1].shape: expected one of the shape keys box, sphere, cylinder, capsule, mesh, found 'cone'"),
        ({"box": [1, 1, 1], "sphere": 1}, "m.yaml: bodies[1].shape: expected a mapping with exactly one shape key (box, sphere, cylinder, capsule, mesh), found ['box', 'sphere']"),
        ([1, 2, 3], "m.yaml: bodies[1].shape: expected a mapping with exactly one shape key (box, sphere, cylinder, capsule, mesh), found [1, 2, 3]"),
        ({"mesh": "cube.ply"}, "m.yaml: bodies[1].shape.mesh: expected a mesh file ending in .stl or .obj, found 'cube.ply'"),
        ({"mesh": 3}, "m.yaml: bodies[1].shape.mesh: expected a path to an STL or OBJ file (relative to the file's folder), or {path: .., scale: s}, found 3"),
        ({"mesh": {"path": "cube.stl", "scale": 0}}, "m.yaml: bodies[1].shape.mesh.scale: expected a positive finite number, found 0"),
    ],
)
def test_malformed_shapes_refused(value, message):
    with pytest.raises(InputError) as e:
        parse_shape(value, file="m.yaml", place="bodies[1].shape", base_dir=DATA)
    assert str(e.value) == message


def test_bad_mesh_files_refused(tmp_path):
    f = dict(file="m.yaml", place="bodies[0].shape", base_dir=tmp_path)
    with pytest.raises(InputError) as e:
        parse_shape({"mesh": "missing.stl"}, **f)
    assert str(e.value) == "m.yaml: bodies[0].shape.mesh: expected an STL or OBJ mesh file that exists, found 'missing.stl' (no such file)"
    (tmp_path / "empty.obj").write_text("# nothing here\n")
    with pytest.raises(InputError) as e:  # the content is read when first used (MeshFile)
        parse_shape({"mesh": "empty.obj"}, **f).load()
    assert str(e.value) == "m.yaml: bodies[0].shape.mesh: expected a readable, non-empty STL or OBJ mesh, found 'empty.obj' (no triangles in the file)"
    (tmp_path / "junk.stl").write_bytes(b"solid x\n garbage \x00\x01")
    with pytest.raises(InputError) as e:
        parse_shape({"mesh": {"path": "junk.stl"}}, **f).vertices
    assert e.value.place == "bodies[0].shape.mesh.path"


def test_parse_poses_ok():
    f = dict(file="m.yaml", place="bodies[0].pose")
    assert parse_pose(None, **f).allclose(I)
    assert parse_pose({}, **f).allclose(I)
    P = parse_pose({"position": [1, 2, 3], "rpy": [0.1, 0.2, 0.3]}, **f)
    Rx = rotation_from_rpy(0.1, 0, 0)
    Ry = rotation_from_rpy(0, 0.2, 0)
    Rz = rotation_from_rpy(0, 0, 0.3)
    assert np.allclose(P.R, Rz @ Ry @ Rx) and np.allclose(P.p, [1, 2, 3])
    assert np.allclose(Rx, [[1, 0, 0], [0, math.cos(0.1), -math.sin(0.1)], [0, math.sin(0.1), math.cos(0.1)]])
    Q = parse_pose({"quat": [2, 0, 0, 2]}, **f)  # normalised: 90° about z
    assert np.allclose(Q.R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    c, s = math.cos(0.4), math.sin(0.4)
    M = parse_pose({"rotation": [[c, -s, 0], [s, c, 0], [0, 0, 1 + 3e-7]]}, **f)
    assert np.allclose(M.R.T @ M.R, np.eye(3), atol=1e-14)  # re-orthonormalised
    planar = parse_pose({"position": [1, 2], "rotation": [[c, -s], [s, c]]}, planar=True, **f)
    assert np.allclose(planar.p, [1, 2, 0]) and np.allclose(planar.R[:2, :2], [[c, -s], [s, c]])


def test_number_hook_converts_strings():
    seen = []

    def number(text, place):
        seen.append(place)
        if text == "bad":
            raise InputError("m.yaml", place, "a number or an expression", repr(text))
        return {"1/2": 0.5, "pi/2": math.pi / 2}[text]

    f = dict(file="m.yaml", place="bodies[0].shape", base_dir=DATA, number=number)
    assert parse_shape({"box": [1, "1/2", 2]}, **f) == Shape.box(1, 0.5, 2)
    assert parse_shape({"cylinder": {"radius": "1/2", "length": 1}}, **f).params == (0.5, 1.0)
    P = parse_pose({"rpy": [0, 0, "pi/2"]}, file="m.yaml", place="bodies[0].pose", number=number)
    assert np.allclose(P.R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert seen == ["bodies[0].shape.box[1]", "bodies[0].shape.cylinder.radius", "bodies[0].pose.rpy[2]"]
    with pytest.raises(InputError) as e:
        parse_shape({"sphere": "bad"}, **f)
    assert e.value.place == "bodies[0].shape.sphere"
    with pytest.raises(InputError):  # without the hook a string is not a number
        parse_shape({"sphere": "1/2"}, file="m.yaml", place="s", base_dir=DATA)


@pytest.mark.parametrize(
    "value, message",
    [
        ([0, 0, 0], "m.yaml: bodies[0].pose: expected a pose mapping {position: [x, y, z], rotation | rpy | quat}, found [0, 0, 0]"),
        ({"position": [0, 0]}, "m.yaml: bodies[0].pose.position: expected a list of three finite numbers [x, y, z], found [0, 0]"),
        ({"position": [0, 0, "a"]}, "m.yaml: bodies[0].pose.position: expected a list of three finite numbers [x, y, z], found [0, 0, 'a']"),
        ({"position": [0, 0, False]}, "m.yaml: bodies[0].pose.position: expected a list of three finite numbers [x, y, z], found [0, 0, False]"),
        ({"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}, "m.yaml: bodies[0].pose.rotation: expected a rotation matrix as 3 rows of 3 finite numbers, orthonormal with determinant +1 within 1e-06, found [[1, 0, 0], [0, 1, 0], [0, 0, -1]]"),
        ({"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1.01]]}, "m.yaml: bodies[0].pose.rotation: expected a rotation matrix as 3 rows of 3 finite numbers, orthonormal with determinant +1 within 1e-06, found [[1, 0, 0], [0, 1, 0], [0, 0, 1.01]]"),
        ({"rotation": [[1, 0], [0, 1]]}, "m.yaml: bodies[0].pose.rotation: expected a rotation matrix as 3 rows of 3 finite numbers, orthonormal with determinant +1 within 1e-06, found [[1, 0], [0, 1]]"),
        ({"rpy": [0, 0]}, "m.yaml: bodies[0].pose.rpy: expected three finite angles [roll, pitch, yaw] in radians, found [0, 0]"),
        ({"quat": [0, 0, 0, 0]}, "m.yaml: bodies[0].pose.quat: expected a nonzero quaternion [w, x, y, z] of four finite numbers, found [0, 0, 0, 0]"),
        ({"quat": [1, 0, 0]}, "m.yaml: bodies[0].pose.quat: expected a nonzero quaternion [w, x, y, z] of four finite numbers, found [1, 0, 0]"),
        ({"rpy": [0, 0, 0], "quat": [1, 0, 0, 0]}, "m.yaml: bodies[0].pose: expected at most one of rotation, rpy, quat, found ['rpy', 'quat']"),
        ({"orientation": [1, 0, 0, 0]}, "m.yaml: bodies[0].pose.orientation: expected one of the pose keys position, rotation, rpy, quat, found 'orientation'"),
    ],
)
def test_malformed_poses_refused(value, message):
    with pytest.raises(InputError) as e:
        parse_pose(value, file="m.yaml", place="bodies[0].pose")
    assert str(e.value) == message
