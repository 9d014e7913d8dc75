"""Singular linkages from the literature, each built from its closed form, with
the answers an expert would sign (tests/test_singular.py checks the tool
against them and checks the closed forms independently of the tool).

Every expected value comes from a closed form, hand algebra written in the
comment next to the case, or a small computation of our own in
tests/test_singular.py (loop equations written from scratch) -- never from the
tool's output.

Expected values of a ``Case``:
  instantaneous  n - rank of the constraint Jacobian (None: not clear-cut)
  idle           idle freedoms (a bar spinning about its own axis)
  second_order   dimension of the real second-order cone {x in ker J : x'Q_i x = 0}
  finite         local dimension of the real configuration set at the pose
                 (None: the tool must not decide it, see the case's note)
  branches       branches of motion through the pose (None if not sure)
  half           True when a branch leaves to one side only (a cusp)
  order          the order at which rigidity is decided when it is above 2
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field
from fractions import Fraction as F
from pathlib import Path

import mpmath as mp
import numpy as np
import yaml

from finitegen import bennett_theta2, dh_loop_doc, four_bar_doc, four_bar_points

ROOT = Path(__file__).resolve().parent.parent


@dataclass
class Case:
    name: str
    doc: dict
    reference: str
    instantaneous: int | None
    idle: int
    second_order: int | None
    finite: int | None
    branches: int | None = None
    half: bool = False
    order: int | None = None
    note: str = ""
    extra: dict = field(default_factory=dict)   # closed-form data for the independent checks


# -- copies -------------------------------------------------------------------------

def _rotation(rng):
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _map_doc(doc, point, vector, length=None):
    out = copy.deepcopy(doc)
    for j in out.get("joints", []):
        if "point" in j:
            j["point"] = [float(v) for v in point(np.asarray(j["point"], float))]
        if "axis" in j:
            j["axis"] = [float(v) for v in vector(np.asarray(j["axis"], float))]
        if "axes" in j:
            j["axes"] = [[float(v) for v in vector(np.asarray(a, float))] for a in j["axes"]]
        if "pitch" in j and length is not None:
            j["pitch"] = float(length(j["pitch"]))
    bodies = []
    for b in out["bodies"]:
        if isinstance(b, dict) and "origin" in b:
            b = dict(b, origin=[float(v) for v in point(np.asarray(b["origin"], float))])
        bodies.append(b)
    out["bodies"] = bodies
    out.pop("expect", None)
    return out


def moved(doc, seed):
    """The same mechanism rigidly moved: a random rotation and translation
    (planar files: a rotation in the plane and a planar translation)."""
    rng = np.random.default_rng(seed)
    if doc.get("space") == "planar":
        a = rng.uniform(0, 2 * np.pi)
        R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        t = rng.uniform(-5, 5, size=2)
    else:
        R = _rotation(rng)
        t = rng.uniform(-5, 5, size=3)
    return _map_doc(doc, lambda p: R @ p + t, lambda v: R @ v)


def scaled(doc, factor=1000.0):
    """All lengths times ``factor`` (directions unchanged)."""
    return _map_doc(doc, lambda p: factor * p, lambda v: v, lambda s: factor * s)


# -- small builders -------------------------------------------------------------------

def _f(p):
    return [float(x) for x in p]


def _R(name, a, b, p, axis=None):
    j = {"name": name, "type": "R", "bodies": [a, b], "point": _f(p)}
    if axis is not None:
        j["axis"] = _f(axis)
    return j


def _S(name, a, b, p):
    return {"name": name, "type": "S", "bodies": [a, b], "point": _f(p)}


def _P(name, a, b, p, axis):
    return {"name": name, "type": "P", "bodies": [a, b], "point": _f(p), "axis": _f(axis)}


def _planar(name, bodies, joints):
    return {"name": name, "space": "planar", "bodies": ["ground"] + bodies, "joints": joints}


# -- 1. collinear spherical bars --------------------------------------------------------

def collinear_s_bars():
    # ground -S(0)- b1 -S(1)- b2 -S(2)- ground, all on the x axis. Count 12 - 9 = 3.
    # b1 turns about S1 with w1, b2 about S3 with w2; S2: (w1 + w2) x e_x = 0 gives two
    # equations (the y, z parts): kernel 6 - 2 = 4 = 2 spins (w1x, w2x) + 2 transverse
    # motions of the middle joint (w2 = -w1 transverse). One self-stress (tension along
    # the line); on the transverse motion both bars lengthen: Q = 2(y'^2 + z'^2) > 0,
    # Q = 0 on the spins: second-order cone = the spins (dim 2), finite 2 (the spins,
    # a 2-torus through the pose: one branch), effective 0.
    doc = {"name": "three collinear S joints", "bodies": ["ground", "b1", "b2"],
           "joints": [_S("S1", "ground", "b1", [0, 0, 0]), _S("S2", "b1", "b2", [1, 0, 0]),
                      _S("S3", "b2", "ground", [2, 0, 0])]}
    return Case("collinear_s_bars", doc,
                "Connelly & Whiteley 1996 (collinear bars, second-order rigid transverse motion); "
                "FIELD.md (spins of bars between two S joints)",
                instantaneous=4, idle=2, second_order=2, finite=2, branches=1)


# -- 2. RSSR with the coupler line through both hinge axes -------------------------------

def rssr_through_axes(saddle=False):
    # Crank on the z axis through O with its ball at S1 = (1,0,0); rocker on an axis along
    # y through H = (4,0,0) with its ball at S2 = (3,0,0): the coupler line (the x axis)
    # meets both hinge axes, so both balls move perpendicular to it and the coupler length
    # equation has zero derivative: rank 15, instantaneous 3 (crank, rocker, coupler spin),
    # count 18 - 16 = 2, one dependent. Closed form: |S2 - S1|^2 - 4 =
    # (4 - cos t2 - cos t1)^2 + sin^2 t1 + sin^2 t2 - 4 = 3(t1^2 + t2^2) + O(4): positive
    # definite on crank and rocker (the coupler is at its longest reach), zero on the spin:
    # second order 1 (the spin), finite 1 (the spin), idle 1.
    # saddle=True: the crank pivot at (2,0,0) (its ball points back towards the rocker):
    # |S2 - S1|^2 - 4 = 3 t2^2 - t1^2 + O(4): indefinite, a node in (t1, t2) times the
    # spin: second order 2, finite 2, two branches (t1 = +-sqrt(3) t2, each with the spin).
    c = np.array([2.0, 0, 0]) if saddle else np.zeros(3)
    doc = {"name": "RSSR coupler through both axes" + (" (saddle)" if saddle else ""),
           "bodies": ["ground", "crank", "coupler", "rocker"],
           "joints": [_R("R1", "ground", "crank", c, [0, 0, 1]),
                      _S("S1", "crank", "coupler", [1, 0, 0]),
                      _S("S2", "coupler", "rocker", [3, 0, 0]),
                      _R("R2", "rocker", "ground", [4, 0, 0], [0, 1, 0])]}
    ref = "Gogu 2005 (idle coupler spin); distance function of an RSSR at a reach limit (hand algebra)"
    if saddle:
        return Case("rssr_through_axes_saddle", doc, ref, instantaneous=3, idle=1,
                    second_order=2, finite=2, branches=2)
    return Case("rssr_through_axes", doc, ref, instantaneous=3, idle=1, second_order=1,
                finite=1, branches=1,
                note="the brief said instantaneous 2; with the coupler line meeting both axes the "
                     "length equation's gradient vanishes on crank and rocker: 3")


# -- 3. IFToMM A02, the N-four-bar at its horizontal position ----------------------------

def n_four_bar(N):
    # Cranks of length 1 pivoted at (i, 0), i = 0..N, couplers of length 1 joining the tips
    # of cranks j-1 and j, all horizontal (crank i from (i,0) to (i+1,0)): each loop is a
    # rhombus whose crank tip lies on the next pivot (B = D). Loop j in the crank angles
    # (a, b) = (t_{j-1}, t_j): |C - B|^2 - 1 = 2 + 2cos b - 2cos a - 2cos(a - b), zero on
    # a = b (parallelogram) and on a = 0 (crank j and coupler j turn together about (j,0)),
    # second order 2a(a - b). Instantaneous N + 1 (every crank), N self-stresses. The
    # configuration set: t_0 = .. = t_{a-1} = 0, t_a = .. = t_N free, a = 0..N: N + 1 lines;
    # the second-order cone is the same N + 1 lines (dim 1). Finite 1, N + 1 branches.
    bodies = [f"crank{i}" for i in range(N + 1)] + [f"coupler{j}" for j in range(1, N + 1)]
    joints = [_R(f"G{i}", "ground", f"crank{i}", [i, 0]) for i in range(N + 1)]
    for j in range(1, N + 1):
        joints.append(_R(f"B{j}", f"crank{j - 1}", f"coupler{j}", [j, 0]))
        joints.append(_R(f"C{j}", f"coupler{j}", f"crank{j}", [j + 1, 0]))
    return Case(f"n_four_bar_{N}", _planar(f"N-four-bar N={N}, horizontal", bodies, joints),
                "IFToMM multibody benchmark library A02 (N-four-bar, horizontal position: N+1)",
                instantaneous=N + 1, idle=0, second_order=1, finite=1, branches=N + 1)


# -- 4, 5. change-point four-bars: separate blocks, a star on one rocker ------------------

def _cp_loop(tag, origin, direction, rocker="rocker", rocker_pin=True):
    """A 2-1-2-1 parallelogram folded flat along `direction` from `origin`: A = o,
    B = o + u, C = o + 3u, D = o + 2u (ground AD 2, crank AB 1, coupler BC 2, rocker DC 1)."""
    o, u = np.asarray(origin, float), np.asarray(direction, float)
    A, B, C, D = o, o + u, o + 3 * u, o + 2 * u
    js = [_R(f"A{tag}", "ground", f"crank{tag}", A), _R(f"B{tag}", f"crank{tag}", f"coupler{tag}", B),
          _R(f"C{tag}", f"coupler{tag}", rocker, C)]
    if rocker_pin:
        js.append(_R(f"D{tag}", rocker, "ground", D))
    return js


def two_change_points():
    # Two 2-1-2-1 parallelograms folded flat with no body in common: two blocks, each
    # instantaneous 2, second order 1, finite 1 with 2 branches (parallelogram and
    # anti-parallelogram: rocker/crank rate 1 or -3). Totals: 4, 2, 2, 2 x 2 = 4 branches.
    joints = _cp_loop("1", [0, 0], [1, 0], rocker="rocker1") + _cp_loop("2", [0, 5], [1, 0], rocker="rocker2")
    doc = _planar("two independent change points", ["crank1", "coupler1", "rocker1",
                                                    "crank2", "coupler2", "rocker2"], joints)
    return Case("two_change_points", doc, "Müller 2016 JMR (change point of a four-bar); blocks add",
                instantaneous=4, idle=0, second_order=2, finite=2, branches=4)


def star_change_points():
    # One rocker pivoted at D = (0,0) with three arms of length 1 at 0, 120, 240 degrees;
    # each arm closes a 2-1-2-1 loop folded flat along its own line through D (crank pivot
    # A_k = D - 2u_k). Shared rocker angle t; each loop: crank rate = t' or -t'/3 (the two
    # branches of a change point), so 2^3 = 8 lines through the pose, all 1-dimensional
    # (t = 0 forces every crank to 0: each loop's equation is a node). Instantaneous 4
    # (rocker + 3 cranks), 3 self-stresses, second-order cone the 8 lines: dim 1.
    joints, bodies = [_R("D", "rocker", "ground", [0, 0])], ["rocker"]
    for k in range(3):
        a = 2 * np.pi * k / 3
        u = np.array([np.cos(a), np.sin(a)])
        joints += _cp_loop(str(k), -2 * u, u, rocker_pin=False)
        bodies += [f"crank{k}", f"coupler{k}"]
    return Case("star_change_points", _planar("three change points on one rocker", bodies, joints),
                "Müller 2016/2018 JMR (branches multiply over loops at a common singularity)",
                instantaneous=4, idle=0, second_order=1, finite=1, branches=8)


# -- 6, 9c. platform on three parallel bars -----------------------------------------------

def parallel_bars(lengths, xs=(0, 1, 2), name=None):
    # Bars i from (x_i, 0) to (x_i, L_i) (vertical), a platform pinned to their tips.
    # First order: the platform translates along x (instantaneous 1, count 0, one
    # self-stress). Tip i drops u^2/(2 L_i) + O(u^4); the platform keeps the drops affine in
    # x_i, so second order needs  sum_i w_i / L_i = 0  with the second-difference weights w
    # of the x_i (equally spaced: 1/L0 - 2/L1 + 1/L2). Eliminating the platform's vertical
    # shift and turn by the outer two bars (implicit function theorem) leaves one
    # equation r(u) = 0 in the slide u; its leading order decides (mpmath series in
    # test_singular.py): (1, 3/2, 3): r = -u^4/12 + ..: rigid at 4th order;
    # (1, 2, 3): r = -u^2/3: second-order rigid; (1, 1, 1): r = 0 (parallel motion);
    # x = (0, 1, 4), L = (1, 5/2, -5/7) (the third bar hangs down): r = 0.405 u^5 + ..:
    # the u^2 and u^4 terms both cancel, rigid at 5th order.
    bars = [f"bar{i}" for i in range(3)]
    joints = []
    for i, (x, L) in enumerate(zip(xs, lengths)):
        joints.append(_R(f"G{i}", "ground", bars[i], [x, 0]))
        joints.append(_R(f"T{i}", bars[i], "platform", [x, L]))
    return _planar(name or f"platform on bars {lengths}", bars + ["platform"], joints)


def fourth_order_platform():
    return Case("fourth_order_platform", parallel_bars((1.0, 1.5, 3.0)),
                "FIELD.md (platform on bars 1, 3/2, 3 cancels at second order, rigid at fourth); "
                "Müller 2018 JMR (higher-order analysis)",
                instantaneous=1, idle=0, second_order=1, finite=0, branches=0, order=4,
                extra={"xs": (0, 1, 2), "lengths": (F(1), F(3, 2), F(3)), "order": 4})


def second_order_platform():
    return Case("second_order_platform", parallel_bars((1.0, 2.0, 3.0)),
                "1/1 - 2/2 + 1/3 != 0: the drops are not affine, second-order rigid",
                instantaneous=1, idle=0, second_order=0, finite=0, branches=0,
                extra={"xs": (0, 1, 2), "lengths": (F(1), F(2), F(3)), "order": 2})


def parallel_motion_platform():
    return Case("parallel_motion_platform", parallel_bars((1.0, 1.0, 1.0)),
                "equal parallel bars: the platform translates on a circle (finite 1)",
                instantaneous=1, idle=0, second_order=1, finite=1, branches=1,
                extra={"xs": (0, 1, 2), "lengths": (F(1), F(1), F(1)), "order": None})


def fifth_order_platform():
    return Case("fifth_order_platform", parallel_bars((1.0, 2.5, -5.0 / 7.0), xs=(0, 1, 4)),
                "our series (mpmath): x = (0,1,4), L = (1, 5/2, -5/7) cancels u^2 and u^4, "
                "r = 0.405 u^5: residual falls like rho^5 on shrinking spheres, rigid",
                instantaneous=1, idle=0, second_order=1, finite=0, branches=0, order=5,
                extra={"xs": (0, 1, 4), "lengths": (F(1), F(5, 2), F(-5, 7)), "order": 5})


# -- 7. cusps: a coupler point on the inflection circle, held by a bar to a slider -------

FB = dict(ground=1.0, crank=0.5, coupler=1.2, rocker=0.8, theta=2.8)


def _fb_pose_mp(theta, g, a, b, c):
    """Closed form (mpmath): B on the crank at theta, C the circle intersection (elbow +1),
    coupler frame = (origin B, angle of BC)."""
    B = mp.matrix([a * mp.cos(theta), a * mp.sin(theta)])
    D = mp.matrix([g, 0])
    dv = D - B
    d = mp.sqrt(dv[0] ** 2 + dv[1] ** 2)
    s = (b ** 2 - c ** 2 + d ** 2) / (2 * d)
    h = mp.sqrt(b ** 2 - s ** 2)
    u = dv / d
    C = B + s * u + h * mp.matrix([-u[1], u[0]])
    return B, mp.atan2(C[1] - B[1], C[0] - B[0])


def coupler_path(p, theta, fb=FB):
    """World position of the coupler point with coupler-frame coordinates p at crank angle theta."""
    B, phi = _fb_pose_mp(theta, fb["ground"], fb["crank"], fb["coupler"], fb["rocker"])
    return mp.matrix([B[0] + mp.cos(phi) * p[0] - mp.sin(phi) * p[1],
                      B[1] + mp.sin(phi) * p[0] + mp.cos(phi) * p[1]])


def path_derivs(p, theta0, fb=FB, upto=3):
    with mp.workdps(50):
        return [mp.matrix([mp.diff(lambda t: coupler_path(p, t, fb)[i], theta0, k) for i in range(2)])
                for k in range(1, upto + 1)]


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def inflection_point(fb=FB):
    """A coupler point (coupler-frame coordinates) whose path has zero curvature at the pose:
    on the ray from the coupler's pole, g(r) = P' x P'' = r (alpha + beta r) (quadratic in
    the point, zero at the pole); take r = -alpha/beta. In mpmath (50 digits)."""
    with mp.workdps(50):
        th = mp.mpf(fb["theta"])
        B, phi = _fb_pose_mp(th, fb["ground"], fb["crank"], fb["coupler"], fb["rocker"])
        # the pole: zero velocity point. P' = B' + phi' J (P - B): solve for P in world, then frame
        Bp = mp.matrix([mp.diff(lambda t: _fb_pose_mp(t, fb["ground"], fb["crank"], fb["coupler"], fb["rocker"])[0][i], th) for i in range(2)])
        php = mp.diff(lambda t: _fb_pose_mp(t, fb["ground"], fb["crank"], fb["coupler"], fb["rocker"])[1], th)
        # 0 = B' + php J r  =>  r = J B' / php  (J r = (-r_y, r_x), J^-1 = -J)
        rw = mp.matrix([-Bp[1] / php, Bp[0] / php])
        Rt = lambda v: mp.matrix([mp.cos(phi) * v[0] + mp.sin(phi) * v[1], -mp.sin(phi) * v[0] + mp.cos(phi) * v[1]])
        pole = Rt(rw)
        e = mp.matrix([0, 1])

        def g(r):
            q = pole + r * e
            d1, d2 = path_derivs(q, th, fb, upto=2)
            return _cross(d1, d2)

        g1, g2 = g(1), g(2)
        beta = g2 / 2 - g1
        alpha = g1 - beta
        r = -alpha / beta
        return pole + r * e, pole


def _arm_slider(P, n, t, rho):
    """R at P (coupler - arm), an arm of length rho along n to Q, R at Q (arm - slider), a
    slider on ground along t (P joint)."""
    Q = np.asarray(P, float) + rho * np.asarray(n, float)
    return [_R("Parm", "coupler", "arm", P), _R("Qarm", "arm", "slider", Q),
            _P("slide", "slider", "ground", Q, t)]


def _fb_case_points(p_local, fb=FB):
    A, B, C, D = four_bar_points(fb["ground"], fb["crank"], fb["coupler"], fb["rocker"], fb["theta"])
    phi = np.arctan2(C[1] - B[1], C[0] - B[0])
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    return A, B, C, D, B + R @ np.asarray(p_local, float)


def inflection_four_bar(kind="cusp", rho=0.5):
    # Coupler point P on the inflection circle: in the crank angle tau, P(tau) - P0 =
    # P' tau + P'' tau^2/2 + P''' tau^3/6 with P'' parallel to P' (zero curvature). A bar of
    # length rho from P along the unit normal a to Q, Q on a slider along the tangent t:
    # the slider's equation (Q - Q0).a = 0 reads (P - P0).a + rho (cos w - 1) = 0 (w the
    # bar's angle, the slide s takes the tangential part), i.e.
    #   c tau^3 - rho w^2/2 + O(4) = 0,  c = a.P'''/6 != 0:  w^2 = (2c/rho) tau^3, a cusp.
    # Instantaneous 2 (tau, w), one self-stress, the form -rho w^2/2 is semidefinite:
    # second order 1 (the tau line), finite 1, one branch, leaving to one side (half).
    # kind "node": P halfway to the pole on the same ray (curvature k != 0), the bar on the
    # concave side: (a.P''/2) tau^2 - rho w^2/2 with a.P'' > 0: two lines, finite 1,
    # second order 1, 2 branches. kind "rigid": the bar on the convex side: definite, rigid.
    pinf, pole = inflection_point()
    p = pinf if kind == "cusp" else (pinf + pole) / 2
    p = [float(p[0]), float(p[1])]
    A, B, C, D, P = _fb_case_points(p)
    d1, d2, d3 = path_derivs(mp.matrix(p), mp.mpf(FB["theta"]))
    t = np.array([float(d1[0]), float(d1[1])])
    t /= np.linalg.norm(t)
    a = np.array([-t[1], t[0]])
    if kind == "cusp":
        c = float(a @ np.array([float(d3[0]), float(d3[1])])) / 6
        if c < 0:
            a = -a
    else:
        k2 = float(a @ np.array([float(d2[0]), float(d2[1])]))
        if (k2 < 0) == (kind == "node"):
            a = -a
    doc = four_bar_doc(A, B, C, D, name=f"inflection four-bar ({kind})")
    doc["bodies"] += ["arm", "slider"]
    doc["joints"] += _arm_slider(P, a, t, rho)
    extra = {"p_local": p, "rho": rho, "normal": a, "tangent": t, "fb": FB}
    ref = ("Connelly & Servatius 1994 (cusp: higher-order 'rigidity' does not imply rigidity); "
           "Müller 2019 JMR (cusp); inflection circle (Bobillier/Euler-Savary, our numeric closed form)")
    if kind == "cusp":
        return Case("inflection_cusp", doc, ref, instantaneous=2, idle=0, second_order=1, finite=1,
                    branches=1, half=True, extra=extra)
    if kind == "node":
        return Case("inflection_control_node", doc, "off the inflection circle, bar on the concave side: "
                    "k tau^2/2 = rho w^2/2, two lines", instantaneous=2, idle=0, second_order=1,
                    finite=1, branches=2, extra=extra)
    return Case("inflection_control_rigid", doc, "off the inflection circle, bar on the convex side: "
                "-|k| tau^2/2 - rho w^2/2 definite, rigid", instantaneous=2, idle=0, second_order=0,
                finite=0, branches=0, extra=extra)


WATT = dict(r=1.0, m=0.5)


def watt_points(alpha, r=WATT["r"], m=WATT["m"]):
    """Watt's straight-line linkage: rockers A = (-r, m) -> B and D = (r, -m) -> C of length
    r, coupler BC of length 2m; at alpha = 0: B = (0, m), C = (0, -m), midpoint O = origin.
    B at rocker angle alpha, C the circle intersection on the branch through the pose."""
    A, D = mp.matrix([-r, m]), mp.matrix([r, -m])
    B = A + r * mp.matrix([mp.cos(alpha), mp.sin(alpha)])
    dv = D - B
    d = mp.sqrt(dv[0] ** 2 + dv[1] ** 2)
    s = (4 * m * m - r * r + d * d) / (2 * d)
    h = mp.sqrt(4 * m * m - s * s)
    u = dv / d
    C = B + s * u - h * mp.matrix([-u[1], u[0]])
    return A, B, C, D


def watt_cusp(rho=0.4):
    # Central symmetry: the half-turn about O maps the linkage to itself (A<->D, B<->C),
    # so O(-alpha) = -O(alpha) on the branch: the even Taylor terms vanish and O is an
    # inflection point of its path, tangent t = y, normal a = x. More: the cubic term
    # vanishes too (x''' = 0 to 50 digits for every r, m we tried: Watt's midpoint is a Ball
    # point at the symmetric pose) and x = x5 alpha^5/120 + .., x5 = 30 for r = 1, m = 1/2
    # (test_singular.py). The bar from O along a (the side of x5 > 0) to a slider along y
    # gives rho w^2/2 = (x5/120) alpha^5 + ..: a higher cusp (w^2 ~ alpha^5), still one
    # branch leaving to one side; second order semidefinite (w^2): cone the alpha line.
    r, m = WATT["r"], WATT["m"]
    with mp.workdps(40):
        mid = lambda al: (watt_points(al)[1] + watt_points(al)[2]) / 2
        c3 = float(mp.diff(lambda al: mid(al)[0], 0, 3)) / 6
        c5 = float(mp.diff(lambda al: mid(al)[0], 0, 5)) / 120
    a = np.array([1.0, 0.0]) if c5 > 0 else np.array([-1.0, 0.0])
    doc = _planar("Watt straight-line linkage, cusp", ["rockerA", "coupler", "rockerD", "arm", "slider"],
                  [_R("A", "ground", "rockerA", [-r, m]), _R("B", "rockerA", "coupler", [0, m]),
                   _R("C", "coupler", "rockerD", [0, -m]), _R("D", "rockerD", "ground", [r, -m])]
                  + _arm_slider([0, 0], a, [0, 1], rho))
    return Case("watt_cusp", doc, "Watt's straight-line linkage (midpoint an inflection point by "
                "central symmetry, here a Ball point); Connelly & Servatius 1994; Müller 2019 JMR",
                instantaneous=2, idle=0, second_order=1, finite=1, branches=1, half=True,
                note="the cubic coefficient vanishes at Watt's symmetric pose: w^2 ~ alpha^5, not alpha^3",
                extra={"c3": c3, "c5": c5, "rho": rho, "normal": a})


# -- 8. rhombus folded flat; kinematotropic ---------------------------------------------

def rhombus_double_fold():
    # Equilateral four-bar, A = (0,0), D = (1,0), all links 1. Its configuration set has
    # three curves: parallelogram C = B + D - A; kite K1: B = D (crank at 0, coupler and
    # rocker turn together about D); kite K2: C = A (rocker at pi, crank and coupler turn
    # together about A). Pairwise meetings: P^K1 at C = (2,0), P^K2 at B = (-1,0), K1^K2 at
    # B = D, C = A: no triple point, so every flat pose is a change point with 2 branches.
    # Here the doubly folded pose K1^K2: A = C = (0,0), B = D = (1,0); joint x's 0,1,0,1:
    # rank of the loop's joint-rate matrix 2, instantaneous 2, second order 1, finite 1.
    doc = four_bar_doc(np.array([0.0, 0]), np.array([1.0, 0]), np.array([0.0, 0]), np.array([1.0, 0]),
                       name="rhombus folded twice")
    return Case("rhombus_double_fold", doc, "equilateral four-bar (rhombus) branches: parallelogram and two "
                "kites (e.g. Müller 2016 JMR; Wampler-Hauenstein-Sommese 2011)",
                instantaneous=2, idle=0, second_order=1, finite=1, branches=2)


def rhombus_kite_flat():
    # The same rhombus at P^K1 (= N-four-bar with N = 1 written with its own names):
    # A = (0,0), B = D = (1,0), C = (2,0). Two branches (parallelogram, kite K1).
    doc = four_bar_doc(np.array([0.0, 0]), np.array([1.0, 0]), np.array([2.0, 0]), np.array([1.0, 0]),
                       name="rhombus folded, crank on the rocker pivot")
    return Case("rhombus_kite_flat", doc, "rhombus P^K1 (IFToMM A02 with N = 1)",
                instantaneous=2, idle=0, second_order=1, finite=1, branches=2)


def kinematotropic_rhombus_dyad(l=0.7):
    # The rhombus at P^K1 (A = (0,0), B = D = (1,0), C = (2,0)) plus a dyad e1 (pinned to
    # the crank at B) - E - e2 (pinned to ground at D), |BE| = |ED| = l, folded at
    # E = (1 + l, 0). Away from B = D the dyad has isolated positions (E continues
    # smoothly along the parallelogram branch: the bisector of BD tends to the x axis);
    # with B = D, E can go anywhere on the circle of radius l. So the parallelogram branch
    # (dimension 1) meets K1 x (dyad circle) (dimension 2): kinematotropic, finite 2, two
    # branches. Count 15 - 14 = 1; both loops are flat (joints on the x axis):
    # joint-rate rank 4 of 6 equations, 7 rates: instantaneous 3, two self-stresses; the
    # second-order cone is the plane and the line (dim 2; checked numerically).
    A, B, C, D = (np.array(p) for p in ([0.0, 0], [1.0, 0], [2.0, 0], [1.0, 0]))
    E = np.array([1.0 + l, 0])
    doc = four_bar_doc(A, B, C, D, name="rhombus with a folded dyad (kinematotropic)")
    doc["bodies"] += ["e1", "e2"]
    doc["joints"] += [_R("Be", "crank", "e1", B), _R("E", "e1", "e2", E), _R("De", "e2", "ground", D)]
    return Case("kinematotropic_rhombus_dyad", doc,
                "kinematotropic linkages (Wohlhart 1996; Galletti & Fanghella 2001); our closed form",
                instantaneous=3, idle=0, second_order=2, finite=2, branches=2)


# -- 9. rigid controls ---------------------------------------------------------------------

def shaky_triad():
    doc = yaml.safe_load((ROOT / "mechanisms" / "planar_shaky_triad.yaml").read_text())
    return Case("shaky_triad", _map_doc(doc, lambda p: p, lambda v: v),
                "Connelly & Whiteley 1996: collinear two-bar, second-order rigid",
                instantaneous=1, idle=0, second_order=0, finite=0, branches=0)


def four_bar_3_111():
    # Ground 3 = 1 + 1 + 1 stretched flat: the only real configuration with these lengths
    # (|AD| = sum of the others); a real isolated point of a complex curve. Joint-rate rank 2:
    # instantaneous 2; the form is definite (every motion shortens the reach): second order 0.
    pts = [np.array([x, 0.0]) for x in (0.0, 1.0, 2.0, 3.0)]
    return Case("four_bar_3_111", four_bar_doc(*pts, name="four-bar 3 = 1+1+1 stretched"),
                "FIELD.md (3 = 1+1+1 four-bar: real isolated point of a complex curve)",
                instantaneous=2, idle=0, second_order=0, finite=0, branches=0)


# -- 10. regular controls ------------------------------------------------------------------

def generic_four_bar():
    return Case("generic_four_bar", four_bar_doc(*four_bar_points(1.0, 0.5, 1.2, 0.8, 1.0)),
                "Grashof crank-rocker at a regular pose", instantaneous=1, idle=0, second_order=1,
                finite=1, branches=1)


BENNETT = dict(a=0.22, b=0.11, alpha=np.radians(90), beta=np.radians(150), t1=0.7)


def _bennett_doc():
    B = BENNETT
    t2 = bennett_theta2(B["t1"], B["alpha"], B["beta"])
    return dh_loop_doc([B["a"], B["b"], B["a"], B["b"]], [B["alpha"], B["beta"], B["alpha"], B["beta"]],
                       [B["t1"], t2, -B["t1"], -t2], name="Bennett")


def bennett():
    # a/sin(alpha) = b/sin(beta) (0.22/1 = 0.11/0.5), theta3 = -theta1, theta4 = -theta2:
    # the loop closes (checked) and moves with one freedom everywhere: count -2, rank 17.
    doc, _ = _bennett_doc()
    return Case("bennett", doc, "Bennett 1903; FIELD.md (DH closed form)",
                instantaneous=1, idle=0, second_order=1, finite=1, branches=1)


def bennett_tilted(eps=5e-4):
    # Bennett with J3's axis turned by eps about an axis perpendicular to it through its
    # point: the loop still closes (points unchanged) but is a generic 4R: rank 18 in exact
    # arithmetic (rigid), yet sigma_min ~ eps: the rank is not clear-cut at a relative
    # tolerance. Mathematically finite 0; the brief asks that the tool not decide 1 (we
    # accept "undecided" or a decided 0, never a decided 1). Instantaneous not checked.
    doc, _ = _bennett_doc()
    j = doc["joints"][2]
    ax = np.asarray(j["axis"])
    perp = np.cross(ax, [1.0, 0, 0])
    perp /= np.linalg.norm(perp)
    new = np.cos(eps) * ax + np.sin(eps) * perp
    j["axis"] = _f(new)
    doc["name"] = "Bennett with one axis tilted 5e-4"
    return Case("bennett_tilted", doc, "generic 4R (count -2) near a Bennett: ambiguous rank",
                instantaneous=None, idle=0, second_order=None, finite=None, branches=None,
                note="true finite 0 (a generic 4R is rigid) but sigma_min ~ 5e-4: the tool must "
                     "not decide 1", extra={"eps": eps})


def all_cases():
    return [collinear_s_bars(), rssr_through_axes(), rssr_through_axes(saddle=True),
            n_four_bar(2), n_four_bar(3), n_four_bar(4),
            two_change_points(), star_change_points(),
            fourth_order_platform(), second_order_platform(), parallel_motion_platform(),
            inflection_four_bar("cusp"), watt_cusp(), inflection_four_bar("node"),
            inflection_four_bar("rigid"),
            rhombus_double_fold(), rhombus_kite_flat(), kinematotropic_rhombus_dyad(),
            shaky_triad(), four_bar_3_111(), fifth_order_platform(),
            generic_four_bar(), bennett(), bennett_tilted()]
