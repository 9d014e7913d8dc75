"""Geometry for the finite-mobility tests: four-bars from their link lengths,
Bennett linkages from standard DH parameters (built here from closed forms)."""
import numpy as np
import yaml

from mobility.format import loads_model


def four_bar_points(ground, crank, coupler, rocker, theta, elbow=1):
    """A = (0, 0), D = (ground, 0), B on the crank at angle theta, C the
    intersection of the circles |C - B| = coupler, |C - D| = rocker (elbow ±1)."""
    A = np.array([0.0, 0.0])
    D = np.array([ground, 0.0])
    B = crank * np.array([np.cos(theta), np.sin(theta)])
    d = np.linalg.norm(D - B)
    a = (coupler**2 - rocker**2 + d**2) / (2 * d)
    h2 = coupler**2 - a**2
    h = np.sqrt(max(h2, 0.0))
    u = (D - B) / d
    C = B + a * u + elbow * h * np.array([-u[1], u[0]])
    return A, B, C, D


def four_bar_doc(A, B, C, D, name="four-bar"):
    f = lambda p: [float(p[0]), float(p[1])]
    return {"name": name, "space": "planar", "bodies": ["ground", "crank", "coupler", "rocker"],
            "joints": [{"name": "A", "type": "R", "bodies": ["ground", "crank"], "point": f(A)},
                       {"name": "B", "type": "R", "bodies": ["crank", "coupler"], "point": f(B)},
                       {"name": "C", "type": "R", "bodies": ["coupler", "rocker"], "point": f(C)},
                       {"name": "D", "type": "R", "bodies": ["rocker", "ground"], "point": f(D)}]}


def model(doc):
    return loads_model(yaml.safe_dump(doc, sort_keys=False))


def dh_loop_doc(a, alpha, theta, name="loop"):
    """A closed 4R chain from standard DH parameters (d = 0): frame i+1 = frame i
    · Rz(θᵢ) · Tx(aᵢ) · Rx(αᵢ); joint i on the z axis of frame i; the loop is
    closed when the product of the four transforms is the identity."""
    T = np.eye(4)
    frames = [T.copy()]
    for ai, al, th in zip(a, alpha, theta):
        ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(al), np.sin(al)
        Ti = np.array([[ct, -st * ca, st * sa, ai * ct], [st, ct * ca, -ct * sa, ai * st],
                       [0, sa, ca, 0], [0, 0, 0, 1]])
        T = T @ Ti
        frames.append(T.copy())
    bodies = ["ground", "l1", "l2", "l3"]
    pairs = [("ground", "l1"), ("l1", "l2"), ("l2", "l3"), ("l3", "ground")]
    joints = [{"name": f"J{i + 1}", "type": "R", "bodies": list(pairs[i]),
               "point": [float(x) for x in frames[i][:3, 3]],
               "axis": [float(x) for x in frames[i][:3, 2]]} for i in range(4)]
    return {"name": name, "bodies": bodies, "joints": joints}, frames[-1]


def bennett_theta2(theta1, alpha, beta):
    """tan(θ₁/2) tan(θ₂/2) = sin((β+α)/2) / sin((β−α)/2) (FIELD.md, Bennett)."""
    k = np.sin((beta + alpha) / 2) / np.sin((beta - alpha) / 2)
    return 2 * np.arctan(k / np.tan(theta1 / 2))


def assert_dphi_is_the_jacobian(ps, seed: int, spread: float = 0.3) -> None:
    """At the file's configuration Φ = 0 and dΦ is the assembled constraint Jacobian row for
    row; at a random (unassembled) configuration the analytic derivative matches central
    differences along exp-map steps (an independent check of the derivative)."""
    x0 = ps.identity()
    phi, J = ps.evaluate(x0)
    assert np.abs(phi).max(initial=0) < 1e-12
    assert np.allclose(J, ps.system.jacobian().toarray(), atol=1e-12)
    x = ps.retract(x0, spread * np.random.default_rng(seed).normal(size=ps.n))
    _, J = ps.evaluate(x)
    h = 1e-6
    for k in range(ps.n):
        dx = np.zeros(ps.n)
        dx[k] = h
        fd = (ps.residual(ps.retract(x, dx)) - ps.residual(ps.retract(x, -dx))) / (2 * h)
        assert np.allclose(J[:, k], fd, atol=1e-7)
