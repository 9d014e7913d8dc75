"""Scalable mechanisms for the benchmarks (and for tests that need big inputs).

Each generator returns the file as a dict (``*_dict``), as YAML text, or as a
validated :class:`mobility.model.Model` (``*_model``), so the load time can be
measured apart from the analysis.

- :func:`comb` — planar: N + 1 parallel cranks of equal length pinned to ground
  at (i, 0) and all pinned to one coupler. Count 2 − N, mobility 1, dependent
  N − 1: one biconnected block of 4(N + 1) rows × 3(N + 2) columns.
- :func:`chain` — spatial: N parallelogram four-bars (parallel z axes), each on
  its own base body, the bases joined in series by revolutes with axes along x
  (across the four-bars'). Mobility 2N, dependent 3N, 2N blocks (N four-bars,
  N single revolutes): 25 N rows × 24 N columns.
- :func:`net_model` — planar: a k × k net of bodies, each pinned to its right
  and upper neighbours at 3-decimal points off the cell centres, one body
  pinned to ground: one big block (2·2k(k − 1) rows × 3k² columns) whose
  elimination fills in, unlike the comb's (the stress case of ``--exact``).
- :func:`hand` — spatial: a unit sphere held by N fingers from ground, finger k a
  chain of three revolutes to a fingertip in hard-finger contact at the k-th
  Fibonacci point. Each finger's 3 × 3 block of J is invertible, so count 6,
  mobility 6, no dependent equation, J (3N × 3N) invertible and G of rank 6.
- :func:`ladder` — planar: N cells stacked, each a rung carried on the rung
  below by ``uprights`` parallel uprights of equal length (2 uprights: a
  parallelogram, 3: a double parallelogram with one dependent equation). Each
  rung is a cut vertex, so N planar blocks in series (4·uprights rows each);
  mobility N, dependent (uprights − 2)·N.
- :func:`loop` — one closed loop ground – b1 – … – b(N−1) – ground of N revolutes
  at points on a circle: spatial (axes tilted off the loop's plane, turning with the
  joint: mobility N − 6, no dependent equation) or planar (mobility N − 3). One
  block of 5N rows × 6(N − 1) columns (planar 2N × 3(N − 1)).

Examples
--------
>>> from mobility.mechanism.analysis import analyze
>>> r = analyze(comb_model(5)); (r.count, r.mobility, r.dependent)
(-3, 1, 4)
>>> r = analyze(chain_model(2)); (r.mobility, r.dependent, len(r.blocks))
(4, 6, 4)
>>> r = analyze(ladder_model(3)); (r.mobility, r.dependent)
(3, 3)
>>> r = analyze(hand_model(4)); (r.count, r.mobility, r.dependent)
(6, 6, 0)
>>> r = analyze(loop_model(12)); (r.mobility, r.dependent), analyze(loop_model(12, planar=True)).mobility
((6, 0), 9)
"""
from __future__ import annotations

import yaml

__all__ = ["comb", "comb_model", "chain", "chain_model", "ladder", "ladder_model", "to_model",
           "tree_model", "sphere_grasp", "sphere_grasp_model", "net_dict", "net_model", "hand_dict", "hand",
           "hand_model",
           "loop_dict", "loop", "loop_model"]


def _R(name, a, b, point, axis=None):
    j = {"name": name, "type": "R", "bodies": [a, b], "point": list(point)}
    if axis is not None:
        j["axis"] = list(axis)
    return j


def comb_dict(n: int) -> dict:
    """N + 1 cranks from (i, 0) to (i + 0.5, 1), all pinned to one coupler."""
    bodies = ["ground", "coupler"] + [f"crank{i}" for i in range(n + 1)]
    joints = []
    for i in range(n + 1):
        joints.append(_R(f"G{i}", "ground", f"crank{i}", (i, 0)))
        joints.append(_R(f"C{i}", f"crank{i}", "coupler", (i + 0.5, 1)))
    return {"name": f"comb of {n + 1} cranks", "space": "planar", "bodies": bodies, "joints": joints}


def chain_dict(n: int) -> dict:
    """N parallelograms in series, each on a base turning about x on the one before."""
    bodies, joints = ["ground"], []
    prev = "ground"
    for k in range(n):
        base, crank, coupler, rocker = f"base{k}", f"crank{k}", f"coupler{k}", f"rocker{k}"
        bodies += [base, crank, coupler, rocker]
        x0, z = 3.0 * k, 0.25 * k
        joints.append(_R(f"X{k}", prev, base, (x0, 0, z), (1, 0, 0)))
        pts = [(x0, 0), (x0 + 0.5, 1), (x0 + 2.5, 1), (x0 + 2, 0)]
        pairs = [(base, crank), (crank, coupler), (coupler, rocker), (rocker, base)]
        for i, ((x, y), (a, b)) in enumerate(zip(pts, pairs)):
            joints.append(_R(f"J{k}_{i}", a, b, (x, y, z), (0, 0, 1)))
        prev = base
    return {"name": f"chain of {n} parallelograms", "bodies": bodies, "joints": joints}


def ladder_dict(n: int, uprights: int = 3) -> dict:
    """N rungs, rung k (k = 1..N) carried on the rung below by ``uprights`` equal uprights."""
    if uprights < 2:
        raise ValueError("a ladder cell needs at least two uprights")
    bodies, joints = ["ground"], []
    below = "ground"
    for k in range(1, n + 1):
        rung = f"rung{k}"
        bodies.append(rung)
        for u in range(uprights):
            up = f"up{k}_{u}"
            bodies.append(up)
            joints.append(_R(f"L{k}_{u}", below, up, (2 * u + 0.3 * (k - 1), k - 1)))
            joints.append(_R(f"U{k}_{u}", up, rung, (2 * u + 0.3 * k, k)))
        below = rung
    return {"name": f"ladder of {n} cells", "space": "planar", "bodies": bodies, "joints": joints}


def to_yaml(d: dict) -> str:
    return yaml.safe_dump(d, sort_keys=False)


def to_model(d: dict):
    """The validated model of a generated file (through the ordinary reader)."""
    from mobility.format import loads_model
    return loads_model(to_yaml(d), file=d["name"])


def comb(n: int) -> str:
    return to_yaml(comb_dict(n))


def chain(n: int) -> str:
    return to_yaml(chain_dict(n))


def ladder(n: int, uprights: int = 3) -> str:
    return to_yaml(ladder_dict(n, uprights))


def comb_model(n: int):
    return to_model(comb_dict(n))


def chain_model(n: int):
    return to_model(chain_dict(n))


def ladder_model(n: int, uprights: int = 3):
    return to_model(ladder_dict(n, uprights))


def tree_dict(n: int, shape: str = "serial") -> dict:
    """Trees: ``serial`` (n revolutes in series), ``star`` (n bodies pinned to
    ground), ``binary`` (body i turning on body (i − 1) // 2, the first on
    ground), ``floating`` (n free bodies, no joints)."""
    bodies = ["ground"] + [f"b{i}" for i in range(n)]
    joints = []
    if shape == "serial":
        prev = "ground"
        for i in range(n):
            joints.append(_R(f"R{i}", prev, f"b{i}", (i, 0.1 * (i % 7), 0), (0, (i % 2), 1 - (i % 2))))
            prev = f"b{i}"
    elif shape == "binary":
        for i in range(n):
            parent = "ground" if i == 0 else f"b{(i - 1) // 2}"
            joints.append(_R(f"R{i}", parent, f"b{i}", (0.01 * i, 0.1 * (i % 5), 0.2 * (i % 3)),
                             (i % 2, 1 - (i % 2), 0.5)))
    elif shape == "star":
        joints = [_R(f"R{i}", "ground", f"b{i}", (i, 0, 0), (0, 0, 1)) for i in range(n)]
    elif shape != "floating":
        raise ValueError(shape)
    return {"name": f"{shape} tree of {n}", "bodies": bodies, "joints": joints}


def tree_model(n: int, shape: str = "serial"):
    return to_model(tree_dict(n, shape))


def sphere_grasp_dict(n: int, friction: float = 0.5) -> dict:
    """A unit sphere held by ``n`` hard-finger contacts from ground, at points
    spread by the Fibonacci lattice, normals into the sphere."""
    import math
    contacts = []
    golden = math.pi * (3 - math.sqrt(5))
    for i in range(n):
        z = 1 - 2 * (i + 0.5) / n
        rho = math.sqrt(max(0.0, 1 - z * z))
        p = [round(rho * math.cos(golden * i), 6), round(rho * math.sin(golden * i), 6), round(z, 6)]
        contacts.append({"name": f"c{i}", "model": "hard_finger", "bodies": ["ground", "ball"],
                         "point": p, "normal": [-x for x in p], "friction": friction})
    return {"name": f"sphere held by {n} hard fingers", "bodies": ["ground", {"name": "ball", "origin": [0, 0, 0]}],
            "object": "ball", "contacts": contacts}


def sphere_grasp(n: int, friction: float = 0.5) -> str:
    return to_yaml(sphere_grasp_dict(n, friction))


def sphere_grasp_model(n: int, friction: float = 0.5):
    return to_model(sphere_grasp_dict(n, friction))


def _fibonacci(i: int, n: int) -> list[float]:
    """The i-th of n Fibonacci-lattice points on the unit sphere (rounded to 6 decimals)."""
    import math
    golden = math.pi * (3 - math.sqrt(5))
    z = 1 - 2 * (i + 0.5) / n
    rho = math.sqrt(max(0.0, 1 - z * z))
    return [round(rho * math.cos(golden * i), 6), round(rho * math.sin(golden * i), 6), round(z, 6)]


def hand_dict(n: int, friction: float = 0.5) -> dict:
    """A unit sphere held by ``n`` three-joint fingers from ground (the palm).

    Finger k touches the sphere at c = the k-th Fibonacci point (normal −c, into
    the sphere). With {c, t, o} right-handed (t ⟂ c), its joints are a knuckle at
    2.2 c about t, a middle joint at 1.8 c + 0.3 t about o and a distal joint at
    1.4 c about o; at c they move the fingertip by t × 1.2c = −1.2 o,
    o × (−0.8 c − 0.3 t) = 0.3 c − 0.8 t and o × (−0.4 c) = −0.4 t: three
    independent directions, so each finger's block of J is invertible.
    """
    import math
    bodies: list = ["ground"]
    joints, contacts = [], []
    for k in range(n):
        c = _fibonacci(k, n)
        cn = math.sqrt(sum(x * x for x in c))
        cu = [x / cn for x in c]
        e = [0.0, 0.0, 1.0] if abs(cu[2]) < 0.9 else [1.0, 0.0, 0.0]
        t = [e[1] * cu[2] - e[2] * cu[1], e[2] * cu[0] - e[0] * cu[2], e[0] * cu[1] - e[1] * cu[0]]
        tn = math.sqrt(sum(x * x for x in t))
        t = [x / tn for x in t]
        o = [cu[1] * t[2] - cu[2] * t[1], cu[2] * t[0] - cu[0] * t[2], cu[0] * t[1] - cu[1] * t[0]]

        def at(a, b=0.0):
            return [round(a * ci + b * ti, 6) for ci, ti in zip(cu, t)]

        def ax(v):
            return [round(x, 6) for x in v]

        prox, mid, tip = f"prox{k}", f"mid{k}", f"tip{k}"
        bodies += [prox, mid, tip]
        joints += [_R(f"K{k}", "ground", prox, at(2.2), ax(t)),
                   _R(f"M{k}", prox, mid, at(1.8, 0.3), ax(o)),
                   _R(f"D{k}", mid, tip, at(1.4), ax(o))]
        contacts.append({"name": f"c{k}", "model": "hard_finger", "bodies": [tip, "ball"],
                         "point": c, "normal": [-x for x in c], "friction": friction})
    bodies.append({"name": "ball", "origin": [0, 0, 0]})
    return {"name": f"hand of {n} fingers on a sphere", "bodies": bodies, "joints": joints,
            "object": "ball", "contacts": contacts}


def hand(n: int, friction: float = 0.5) -> str:
    return to_yaml(hand_dict(n, friction))


def hand_model(n: int, friction: float = 0.5):
    return to_model(hand_dict(n, friction))


def net_dict(k: int, seed: int = 0) -> dict:
    """A planar k × k net of bodies pinned to their right and upper neighbours."""
    import random

    rnd = random.Random(seed)

    def off():
        return round(rnd.uniform(-0.3, 0.3), 3)

    bodies = ["ground"] + [f"b{i}_{j}" for i in range(k) for j in range(k)]
    joints = [_R("G", "ground", "b0_0", (0, 0))]
    for i in range(k):
        for j in range(k):
            for di, dj in ((1, 0), (0, 1)):
                if i + di < k and j + dj < k:
                    joints.append(_R(f"J{i}_{j}_{di}", f"b{i}_{j}", f"b{i + di}_{j + dj}",
                                     (i + di / 2 + off(), j + dj / 2 + off())))
    return {"name": f"net {k}", "space": "planar", "bodies": bodies, "joints": joints}


def net_model(k: int, seed: int = 0):
    return to_model(net_dict(k, seed))


def loop_dict(n: int, planar: bool = False) -> dict:
    """One closed loop of ``n`` revolutes (n − 1 moving bodies) at points on the unit
    circle; spatial axes tilted by 0.6 rad off z, turning with the joint (12 decimals:
    a loop of 1,000 bodies has σ_min ≈ π/1,000, which 6 decimals could not certify)."""
    import math

    bodies = ["ground"] + [f"b{i}" for i in range(1, n)]
    joints = []
    for i in range(n):
        a, b = bodies[i], bodies[(i + 1) % n]
        t = 2 * math.pi * i / n
        if planar:
            joints.append(_R(f"J{i}", a, b, (round(math.cos(t), 12), round(math.sin(t), 12))))
        else:
            u = 3.7 * i  # the axis' azimuth: generic, not periodic with the loop
            axis = (round(math.sin(0.6) * math.cos(u), 12), round(math.sin(0.6) * math.sin(u), 12),
                    round(math.cos(0.6), 12))
            joints.append(_R(f"J{i}", a, b, (round(math.cos(t), 12), round(math.sin(t), 12), 0.0), axis))
    d = {"name": f"{'planar' if planar else 'spatial'} loop of {n}", "bodies": bodies, "joints": joints}
    if planar:
        d["space"] = "planar"
    return d


def loop(n: int, planar: bool = False) -> str:
    return to_yaml(loop_dict(n, planar))


def loop_model(n: int, planar: bool = False):
    return to_model(loop_dict(n, planar))
