"""The tool against the singular linkages of tests/singular_cases.py, and
independent checks of those cases' closed forms.

Tool checks (one per case and per copy: original, moved, scaled x1000):
``analyze(model, finite=True)`` must give the instantaneous mobility, the idle
freedoms and the second-order cone's dimension, and its finite bracket must
either decide the expected finite mobility or stay undecided with
lower <= finite <= upper -- never decide a wrong value.

Independent checks: our own loop equations, written here from scratch from the
file's points and axes (body poses: planar angle + translation, spatial
rotation vector + translation; joint equations by type), their Jacobian's rank
by SVD, the second-order forms by finite differences, explicit real
configurations along the claimed branches (closed forms), and mpmath series for
the residual orders of the platforms. None of it calls the tool."""
from __future__ import annotations

import functools

import mpmath as mp
import numpy as np
import pytest
import yaml

import singular_cases as sc
from finitegen import four_bar_points
from mobility.format import loads_model
from mobility.mechanism.analysis import analyze

CASES = sc.all_cases()
BY_NAME = {c.name: c for c in CASES}
COPIES = ("original", "moved", "scaled")


def _copy(case, kind):
    if kind == "moved":
        return sc.moved(case.doc, seed=sum(map(ord, case.name)))
    if kind == "scaled":
        return sc.scaled(case.doc, 1000.0)
    return case.doc


@functools.lru_cache(maxsize=None)
def tool(name, kind):
    """The tool's answer (computed once per case and copy: the tally reuses it)."""
    r = analyze(loads_model(yaml.safe_dump(_copy(BY_NAME[name], kind), sort_keys=False)), finite=True)
    return r


def verdict(case, r):
    """'right' (decided and equal), 'undecided' (bracket holds the answer), 'WRONG'."""
    f = r.finite
    if f["lower"] > f["upper"]:
        return "WRONG"
    if case.finite is None:       # the tilted Bennett: a decided motion would be wrong
        return "WRONG" if f["decided"] and f["mobility"] >= 1 else ("right" if f["decided"] else "undecided")
    if f["decided"]:
        return "right" if f["mobility"] == case.finite else "WRONG"
    return "undecided" if f["lower"] <= case.finite <= f["upper"] else "WRONG"


PARAMS = [pytest.param(c.name, k, id=f"{c.name}-{k}") for c in CASES for k in COPIES]


@pytest.mark.parametrize("name, kind", PARAMS)
def test_tool_on_singular_case(name, kind):
    case = BY_NAME[name]
    r = tool(name, kind)
    f = r.finite
    problems = []
    if case.instantaneous is not None and r.mobility != case.instantaneous:
        problems.append(f"instantaneous {r.mobility}, expected {case.instantaneous}")
    if r.idle != case.idle:
        problems.append(f"idle {r.idle}, expected {case.idle}")
    if case.second_order is not None and r.second_order["mobility"] != case.second_order:
        problems.append(f"second order {r.second_order['mobility']}, expected {case.second_order}")
    v = verdict(case, r)
    print(f"{name}-{kind}: finite {v} (lower {f['lower']}, upper {f['upper']}, decided "
          f"{f['decided']}, mobility {f['mobility']}; expected {case.finite})")
    if v == "WRONG":
        problems.append(f"finite decided wrong or bracket misses: lower {f['lower']} upper {f['upper']} "
                        f"decided {f['decided']} mobility {f['mobility']}, expected {case.finite}")
    assert not problems, "; ".join(problems)


@pytest.mark.parametrize("name, kind", [p for p in PARAMS if BY_NAME[p.values[0]].branches is not None
                                        and BY_NAME[p.values[0]].finite is not None])
def test_tool_branches_when_decided(name, kind):
    """When the tool decides (right: test_tool_on_singular_case), its branch count
    and a cusp's one-sidedness must match; undecided is checked there, not here."""
    case = BY_NAME[name]
    f = tool(name, kind).finite
    if not f["decided"] or f["mobility"] != case.finite:
        return
    assert f["branch_count"] == case.branches
    if case.half:
        assert any(b["half"] for b in f["branches"])
    else:
        assert not any(b["half"] for b in f["branches"])


def test_collection_tally():
    rows, wrong = [], 0
    for c in CASES:
        for k in COPIES:
            r = tool(c.name, k)
            f = r.finite
            v = verdict(c, r)
            wrong += v == "WRONG"
            exp = f"{c.instantaneous}/{c.idle}/{c.second_order}/{c.finite}/{c.branches}"
            got = (f"{r.mobility}/{r.idle}/{r.second_order['mobility']}/"
                   f"{f['mobility'] if f['decided'] else str(f['lower']) + '..' + str(f['upper'])}/"
                   f"{f['branch_count']}")
            rows.append((f"{c.name}-{k}", exp, got, v))
    w = max(len(r[0]) for r in rows)
    print(f"\n{'case':<{w}}  expected inst/idle/2nd/finite/branches   got                 verdict")
    for n, e, g, v in rows:
        print(f"{n:<{w}}  {e:<38} {g:<19} {v}")
    print(f"right {sum(r[3] == 'right' for r in rows)}, undecided {sum(r[3] == 'undecided' for r in rows)}, "
          f"WRONG {wrong}")
    assert wrong == 0


# ---------------------------------------------------------------------------------
# Independent checks: our own loop equations
# ---------------------------------------------------------------------------------

def _rot2(a):
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def _rodrigues(w):
    th = np.linalg.norm(w)
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if th < 1e-14:
        return np.eye(3) + K
    return np.eye(3) + np.sin(th) / th * K + (1 - np.cos(th)) / th**2 * K @ K


def _perp_pair(u):
    u = u / np.linalg.norm(u)
    a = np.array([1.0, 0, 0]) if abs(u[0]) < 0.9 else np.array([0, 1.0, 0])
    v1 = np.cross(u, a)
    v1 /= np.linalg.norm(v1)
    return u, v1, np.cross(u, v1)


class Loops:
    """Position equations of a mechanism file, from scratch. Variables: for each moving
    body its pose relative to the file's (planar: angle, tx, ty; spatial: rotation
    vector, translation); x = 0 is the file's configuration."""

    def __init__(self, doc):
        self.planar = doc.get("space") == "planar"
        self.d = 3 if self.planar else 6
        names = [b if isinstance(b, str) else b["name"] for b in doc["bodies"]]
        self.ground = doc.get("ground", "ground")
        self.bodies = [b for b in names if b != self.ground]
        self.index = {b: i for i, b in enumerate(self.bodies)}
        self.joints = doc["joints"]
        self.n = self.d * len(self.bodies)

    def pose(self, x, body):
        if body == self.ground:
            return (np.eye(2), np.zeros(2)) if self.planar else (np.eye(3), np.zeros(3))
        v = x[self.d * self.index[body]:self.d * (self.index[body] + 1)]
        if self.planar:
            return _rot2(v[0]), v[1:3]
        return _rodrigues(v[:3]), v[3:6]

    def residual(self, x):
        out = []
        for j in self.joints:
            (Ra, ta), (Rb, tb) = (self.pose(x, b) for b in j["bodies"])
            p = np.asarray(j.get("point", [0.0] * (2 if self.planar else 3)), float)
            pa, pb = Ra @ p + ta, Rb @ p + tb
            typ = j["type"]
            if self.planar:
                if typ in ("R", "revolute"):
                    out += list(pa - pb)
                elif typ in ("P", "prismatic"):
                    t = np.asarray(j["axis"], float)
                    nrm = np.array([-t[1], t[0]]) / np.linalg.norm(t)
                    ca, cb = Ra[:, 0], Rb[:, 0]
                    out += [ca[0] * cb[1] - ca[1] * cb[0], (pb - pa) @ (Ra @ nrm)]
                else:
                    raise NotImplementedError(typ)
            else:
                if typ in ("S", "spherical"):
                    out += list(pa - pb)
                elif typ in ("R", "revolute"):
                    u, v1, v2 = _perp_pair(np.asarray(j["axis"], float))
                    out += list(pa - pb) + [(Ra @ u) @ (Rb @ v1), (Ra @ u) @ (Rb @ v2)]
                else:
                    raise NotImplementedError(typ)
        return np.array(out)

    def jacobian(self, x=None, h=1e-6):
        x = np.zeros(self.n) if x is None else x
        cols = []
        for k in range(self.n):
            e = np.zeros(self.n)
            e[k] = h
            cols.append((self.residual(x + e) - self.residual(x - e)) / (2 * h))
        return np.array(cols).T


def _rank(J, rel=1e-7):
    s = np.linalg.svd(J, compute_uv=False)
    r = int(np.sum(s > rel * s[0]))
    gap = s[r - 1] / s[r] if r < len(s) and s[r] > 0 else np.inf
    return r, s, gap


def _kernels(L):
    J = L.jacobian()
    U, s, Vt = np.linalg.svd(J)
    r = int(np.sum(s > 1e-7 * s[0]))
    return J, Vt[r:].T, U[:, r:]


def _forms(L, K, S, h=1e-4):
    """Q_i = lambda_i' Phi''[K., K.] by second differences (Phi(0) = 0)."""
    k = K.shape[1]

    def d2(u):
        return (L.residual(h * u) + L.residual(-h * u)) / h**2

    D = np.zeros((S.shape[1], k, k))
    for a in range(k):
        D[:, a, a] = S.T @ d2(K[:, a])
        for b in range(a + 1, k):
            D[:, a, b] = D[:, b, a] = S.T @ (d2(K[:, a] + K[:, b]) - d2(K[:, a] - K[:, b])) / 4
    return D


def cone_dimension(Q, rng, tries=60):
    """Dimension of the real cone {c : c'Q_i c = 0 for all i}. One form: from its signature
    (indefinite: k - 1; semidefinite: its nullity). Several: Gauss-Newton from random unit
    starts onto the cone's trace on the sphere; at each point found, perturb by 1e-3,
    project back and count the secants' rank (the gradients' rank overcounts where the
    forms' gradients vanish on a component, e.g. the N-four-bar's last line), plus 1."""
    s, k, _ = Q.shape
    if s == 0 or np.abs(Q).max() < 1e-6:
        return k
    if s == 1:
        ev = np.linalg.eigvalsh(Q[0])
        tol = 1e-6      # lengths of order 1 in the original files: absolute tolerances
        pos, neg = np.sum(ev > tol), np.sum(ev < -tol)
        return k - 1 if pos and neg else int(k - pos - neg)

    def project(c):
        for _ in range(80):
            F = np.append(np.einsum("iab,a,b->i", Q, c, c), 0.5 * (c @ c - 1))
            G = np.vstack([2 * np.einsum("iab,b->ia", Q, c), c])
            c = c - np.linalg.lstsq(G, F, rcond=None)[0]
        ok = np.abs(np.einsum("iab,a,b->i", Q, c, c)).max() < 1e-11
        return c, ok

    best = 0
    for _ in range(tries):
        c0, ok = project(rng.normal(size=k))
        if not ok:
            continue
        sec = []
        for _ in range(3 * k):
            c1, ok = project(c0 + 1e-3 * rng.normal(size=k))
            if ok and np.linalg.norm(c1 - c0) < 1e-2:
                sec.append(c1 - c0)
        if sec:
            sv = np.linalg.svd(np.array(sec), compute_uv=False)
            best = max(best, 1 + int(np.sum(sv > 2e-4)))
    return best


INDEP = [c for c in CASES if c.instantaneous is not None]


@pytest.mark.parametrize("name", [c.name for c in INDEP])
def test_our_jacobian_has_the_claimed_rank(name):
    """n - rank of our own Jacobian = the expected instantaneous mobility, with a clear gap,
    on the original and the moved copy."""
    case = BY_NAME[name]
    for doc in (case.doc, sc.moved(case.doc, 3)):
        L = Loops(doc)
        assert np.abs(L.residual(np.zeros(L.n))).max() < 1e-12
        r, s, gap = _rank(L.jacobian())
        assert L.n - r == case.instantaneous, (name, s)
        assert gap > 1e4, (name, s)


# The N-four-bar's forms vanish with their gradients along its lines (non-reduced points)
# and our sampler overcounts there; for these the claimed cone components are checked as
# a lower bound in test_rhombus_and_n_four_bar_branches_close (the upper bound is the hand
# algebra in singular_cases.py).
SAMPLER_UNRELIABLE = {"n_four_bar_2", "n_four_bar_3", "n_four_bar_4", "kinematotropic_rhombus_dyad"}


@pytest.mark.parametrize("name", [c.name for c in CASES if c.second_order is not None
                                  and c.name not in SAMPLER_UNRELIABLE])
def test_our_second_order_cone_has_the_claimed_dimension(name):
    case = BY_NAME[name]
    L = Loops(case.doc)
    J, K, S = _kernels(L)
    Q = _forms(L, K, S)
    assert cone_dimension(Q, np.random.default_rng(5)) == case.second_order


def test_bennett_closes_and_tilted_is_ambiguous():
    doc, T = sc._bennett_doc()
    assert np.allclose(T, np.eye(4), atol=1e-12)         # Bennett's closure relation
    L = Loops(doc)
    r, s, _ = _rank(L.jacobian())
    assert r == 17 and s[-1] / s[0] < 1e-9
    t = BY_NAME["bennett_tilted"]
    L = Loops(t.doc)
    r, s, _ = _rank(L.jacobian(), rel=1e-12)
    assert r == 18                                         # generic 4R: full rank ...
    assert 1e-6 < s[-1] / s[0] < 1e-2                      # ... by a margin of order eps


# -- explicit configurations along the claimed branches --------------------------------

def _planar_pose(p0, q0, p1, q1):
    """(angle, translation) of the planar rigid motion taking p0, q0 to p1, q1."""
    a = np.arctan2(*(q1 - p1)[::-1]) - np.arctan2(*(q0 - p0)[::-1])
    return a, p1 - _rot2(a) @ p0


def _x_from(L, poses):
    x = np.zeros(L.n)
    for b, (a, t) in poses.items():
        i = L.index[b]
        x[3 * i] = a
        x[3 * i + 1:3 * i + 3] = t
    return x


def _fb_poses(A, B, C, D, B1, C1):
    return {"crank": _planar_pose(A, B, A, B1), "coupler": _planar_pose(B, C, B1, C1),
            "rocker": _planar_pose(D, C, D, C1)}


def _arm_poses(case, tau):
    """Configurations of the inflection cases at crank angle theta0 + tau: the four-bar by
    its circle intersection, the bar's angle w from rho(1 - cos w) = (P - P0).a, the slider
    by translation. None where no real w exists."""
    e, fb = case.extra, case.extra["fb"]
    A, B, C, D = four_bar_points(fb["ground"], fb["crank"], fb["coupler"], fb["rocker"], fb["theta"])
    A1, B1, C1, D1 = four_bar_points(fb["ground"], fb["crank"], fb["coupler"], fb["rocker"], fb["theta"] + tau)
    poses = _fb_poses(A, B, C, D, B1, C1)
    a, rho = e["normal"], e["rho"]
    ca, ta = poses["coupler"]
    P0 = np.asarray(case.doc["joints"][4]["point"])
    Q0 = P0 + rho * a
    P1 = _rot2(ca) @ P0 + ta
    cosw = 1 - (P1 - P0) @ a / rho
    if abs(cosw) > 1:
        return None
    w = np.arccos(cosw)
    Q1 = P1 + rho * (_rot2(w) @ a)
    poses["arm"] = _planar_pose(P0, Q0, P1, Q1)
    poses["slider"] = (0.0, Q1 - Q0)
    return poses


def test_cusp_is_a_real_half_branch():
    """Inflection four-bar: real configurations exist for tau of one sign only, they
    satisfy our loop equations, and w^2 / tau^3 -> 2c/rho with c = a.P'''/6 != 0."""
    case = BY_NAME["inflection_cusp"]
    L = Loops(case.doc)
    p = mp.matrix(case.extra["p_local"])
    d1, d2, d3 = sc.path_derivs(p, mp.mpf(case.extra["fb"]["theta"]))
    assert abs(float(sc._cross(d1, d2))) < 1e-12 * float(mp.norm(d1)) ** 3   # zero curvature
    a = case.extra["normal"]
    c = float(a @ np.array([float(d3[0]), float(d3[1])])) / 6
    assert c > 0.05                                                          # c != 0 (not a Ball point)
    sides = {}
    for tau in (1e-2, 3e-3, 1e-3, -1e-2, -3e-3, -1e-3):
        poses = _arm_poses(case, tau)
        if poses is None:
            sides.setdefault(np.sign(tau), []).append(None)
            continue
        x = _x_from(L, poses)
        assert np.abs(L.residual(x)).max() < 1e-12
        w = poses["arm"][0]
        sides.setdefault(np.sign(tau), []).append(w**2 / tau**3)
    assert all(v is None for v in sides[-1.0])                               # one side only
    ratios = sides[1.0]
    assert np.isclose(ratios[-1], 2 * c / case.extra["rho"], rtol=1e-2)


def test_node_control_moves_and_rigid_control_does_not():
    """Off the inflection circle: concave side, real w on both sides of tau (two lines
    w = +-sqrt(a.P''/rho) tau); convex side, no real w at all."""
    node, rigid = BY_NAME["inflection_control_node"], BY_NAME["inflection_control_rigid"]
    L = Loops(node.doc)
    for tau in (1e-3, -1e-3):
        poses = _arm_poses(node, tau)
        assert poses is not None
        assert np.abs(L.residual(_x_from(L, poses))).max() < 1e-12
        assert abs(poses["arm"][0]) > 0.1 * abs(tau)
    assert all(_arm_poses(rigid, tau) is None for tau in (1e-2, 1e-3, -1e-3, -1e-2))


def test_watt_midpoint_path_is_centrally_symmetric_with_fifth_order_term():
    """The half-turn about O maps the path of O onto itself (a point at rocker angle alpha
    has its mirror image on the path at another angle alpha2); the third derivative of x
    vanishes and the fifth is 30 (r = 1, m = 1/2)."""
    with mp.workdps(40):
        mid = lambda al: (sc.watt_points(al)[1] + sc.watt_points(al)[2]) / 2
        for al in (mp.mpf("0.1"), mp.mpf("0.03")):
            P = mid(al)
            al2 = mp.findroot(lambda b: mid(b)[1] + P[1], -al)
            assert abs(mid(al2)[0] + P[0]) < mp.mpf(10) ** -30          # central symmetry
        x3 = mp.diff(lambda al: mid(al)[0], 0, 3)
        x5 = mp.diff(lambda al: mid(al)[0], 0, 5)
    assert abs(x3) < 1e-25 and abs(float(x5) - 30) < 1e-6
    case = BY_NAME["watt_cusp"]
    assert case.extra["c5"] * case.extra["normal"][0] > 0


def _platform_r(xs, Ls, u):
    """Residual of the middle bar once the outer two hold the platform (mpmath Newton)."""
    def F(v, ph):
        out = []
        for x, L in zip(xs, Ls):
            X = mp.cos(ph) * x - mp.sin(ph) * L + u
            Y = mp.sin(ph) * x + mp.cos(ph) * L + v
            out.append((X - x) ** 2 + Y ** 2 - L ** 2)
        return out
    v, ph = mp.findroot(lambda v, ph: F(v, ph)[0::2], (mp.mpf(0), mp.mpf(0)))
    return F(v, ph)[1]


@pytest.mark.parametrize("name, lead", [("fourth_order_platform", -mp.mpf(1) / 12),
                                        ("second_order_platform", -mp.mpf(1) / 3),
                                        ("fifth_order_platform", None),
                                        ("parallel_motion_platform", 0)])
def test_platform_residual_orders(name, lead):
    case = BY_NAME[name]
    xs, order = case.extra["xs"], case.extra["order"]
    with mp.workdps(60):
        Ls = [mp.mpf(q.numerator) / q.denominator for q in case.extra["lengths"]]
        us = [mp.mpf(10) ** -k for k in (3, 4, 5)]
        rs = [_platform_r(xs, Ls, u) for u in us]
        if order is None:
            assert all(abs(r) < mp.mpf(10) ** -50 for r in rs)
            return
        slopes = [mp.log(abs(rs[i] / rs[i + 1]), 10) for i in range(2)]
        assert all(abs(s - order) < 1e-2 for s in slopes)
        coef = rs[-1] / us[-1] ** order
        if lead is not None:
            assert abs(coef - lead) < 1e-4
        else:
            assert abs(coef - mp.mpf("0.405")) < 1e-2
    # and the bars are where the file says: vertical, of the stated lengths
    L = Loops(case.doc)
    for i in range(3):
        g, t = (np.asarray(j["point"]) for j in case.doc["joints"][2 * i:2 * i + 2])
        assert np.isclose(g[0], t[0]) and np.isclose(t[1] - g[1], float(Ls[i]))
    assert L.n == 12


def test_second_order_cancellation_closed_form():
    assert 1 / 1 - 2 / 1.5 + 1 / 3 == pytest.approx(0, abs=1e-15)
    assert 1 / 1 - 2 / 2 + 1 / 3 != pytest.approx(0)
    # unequal spacing 0, 1, 4: drops 1/(2L) affine in x: 1/L1 = 1/L0 + (1/L2 - 1/L0)/4
    assert 1 / 2.5 == pytest.approx(1 + (-7 / 5 - 1) / 4)


def _second_order_ok(L, xp, xm, s):
    """The tangent of a branch through x(+-s) lies in ker J and in the second-order cone."""
    J, K, S = _kernels(L)
    t = (xp - xm) / (2 * s)
    t /= np.linalg.norm(t)
    h = 1e-4
    q = S.T @ (L.residual(h * t) + L.residual(-h * t)) / h**2
    return np.abs(J @ t).max() < 1e-6 and np.abs(q).max() < 1e-5


def test_rhombus_and_n_four_bar_branches_close():
    """The branches claimed for the N-four-bar (t_0..t_{a-1} = 0, t_a..t_N = s) and for the
    kinematotropic rhombus + dyad (parallelogram line; kite plane) satisfy our equations."""
    for N in (2, 3, 4):
        case = BY_NAME[f"n_four_bar_{N}"]
        L = Loops(case.doc)
        s = 0.3
        for a in range(N + 1):
            th = [0.0] * a + [s] * (N + 1 - a)
            tip = lambda i: np.array([i, 0.0]) + np.array([np.cos(th[i]), np.sin(th[i])])
            poses = {f"crank{i}": (th[i], np.array([i, 0.0]) - _rot2(th[i]) @ [i, 0.0]) for i in range(N + 1)}
            for j in range(1, N + 1):
                poses[f"coupler{j}"] = _planar_pose(np.array([j, 0.0]), np.array([j + 1.0, 0]), tip(j - 1), tip(j))
            assert np.abs(L.residual(_x_from(L, poses))).max() < 1e-12, (N, a)
        # tangents of the N + 1 lines: in the second-order cone
        for a in range(N + 1):
            xs = []
            for s_ in (1e-4, -1e-4):
                th = [0.0] * a + [s_] * (N + 1 - a)
                tip = lambda i: np.array([i, 0.0]) + np.array([np.cos(th[i]), np.sin(th[i])])
                poses = {f"crank{i}": (th[i], np.array([i, 0.0]) - _rot2(th[i]) @ [i, 0.0]) for i in range(N + 1)}
                for j in range(1, N + 1):
                    poses[f"coupler{j}"] = _planar_pose(np.array([j, 0.0]), np.array([j + 1.0, 0]), tip(j - 1), tip(j))
                xs.append(_x_from(L, poses))
            assert _second_order_ok(L, xs[0], xs[1], 1e-4), (N, a)
    case = BY_NAME["kinematotropic_rhombus_dyad"]
    L = Loops(case.doc)
    A, B, C, D, E = (np.array(p) for p in ([0.0, 0], [1.0, 0], [2.0, 0], [1.0, 0], [1.7, 0]))
    l = 0.7
    # kite plane: crank still, coupler and rocker turn together by phi about D, dyad by psi
    for phi, psi in ((0.3, -0.2), (-0.4, 0.5)):
        C1, E1 = D + _rot2(phi) @ (C - D), D + _rot2(psi) @ (E - D)
        poses = {"crank": (0.0, np.zeros(2)), "coupler": _planar_pose(B, C, B, C1),
                 "rocker": _planar_pose(D, C, D, C1), "e1": _planar_pose(B, E, B, E1),
                 "e2": _planar_pose(D, E, D, E1)}
        assert np.abs(L.residual(_x_from(L, poses))).max() < 1e-12
    # parallelogram line: crank theta, coupler translates, E on the bisector of BD
    for th in (0.2, -0.2):
        B1 = _rot2(th) @ B
        C1 = B1 + (D - A)
        mid, dv = (B1 + D) / 2, D - B1
        nrm = np.array([dv[1], -dv[0]]) / np.linalg.norm(dv)
        nrm *= np.sign(nrm[0])
        E1 = mid + np.sqrt(l**2 - (dv @ dv) / 4) * nrm
        poses = {"crank": (th, np.zeros(2)), "coupler": _planar_pose(B, C, B1, C1),
                 "rocker": _planar_pose(D, C, D, C1), "e1": _planar_pose(B, E, B1, E1),
                 "e2": _planar_pose(D, E, D, E1)}
        assert np.abs(L.residual(_x_from(L, poses))).max() < 1e-12
        assert np.linalg.norm(E1 - E) < 0.5                 # it continues through the pose


def test_rssr_reach_function_closed_form():
    """|S2 - S1|^2 - 4 along crank t1 and rocker t2: 3(t1^2 + t2^2) (at the reach limit)
    and 3 t2^2 - t1^2 (saddle), to fourth order."""
    for c, (k1, k2) in ((np.zeros(3), (3, 3)), (np.array([2.0, 0, 0]), (-1, 3))):
        S1, S2 = np.array([1.0, 0, 0]), np.array([3.0, 0, 0])
        H = np.array([4.0, 0, 0])
        for t1, t2 in ((1e-3, 0), (0, 1e-3), (1e-3, 2e-3)):
            s1 = c + _rodrigues(np.array([0, 0, t1])) @ (S1 - c)
            s2 = H + _rodrigues(np.array([0, t2, 0])) @ (S2 - H)
            f = (s2 - s1) @ (s2 - s1) - 4
            assert np.isclose(f, k1 * t1**2 + k2 * t2**2, rtol=1e-4, atol=1e-14)


def test_copies_are_rigid_motions_and_scalings():
    for case in CASES:
        for doc, k in ((sc.moved(case.doc, 11), 1.0), (sc.scaled(case.doc, 1000.0), 1000.0)):
            P0 = np.array([j["point"] for j in case.doc["joints"]], float)
            P1 = np.array([j["point"] for j in doc["joints"]], float)
            d0 = np.linalg.norm(P0[:, None] - P0[None], axis=-1)
            d1 = np.linalg.norm(P1[:, None] - P1[None], axis=-1)
            assert np.allclose(d1, k * d0, atol=1e-9 * k)
