"""Random mechanisms for property tests, as plain file dictionaries."""
import copy

import numpy as np
import yaml

from mobility.format import loads_model
from mobility.geometry.poses import parse_pose
from mobility.literals import parse_number

TYPES = ["R", "P", "H", "C", "U", "S", "E"]


def joint_dict(name, t, a, b, rng, parallel=None):
    axis = parallel if parallel is not None else rng.normal(size=3)
    d = {"name": name, "type": t, "bodies": [a, b]}
    if t in ("R", "H", "C", "S", "U", "E"):
        d["point"] = [float(x) for x in rng.normal(size=3) * 2]
    if t in ("R", "P", "H", "C", "E"):
        d["axis"] = [float(x) for x in axis]
    if t == "H":
        d["pitch"] = float(rng.uniform(-0.5, 0.5))
    if t == "U":
        a1 = np.asarray(axis, float)
        a2 = np.cross(a1, rng.normal(size=3))
        d["axes"] = [[float(x) for x in a1], [float(x) for x in a2]]
    return d


def single_loop(rng, n, types=None, parallel=False):
    """A loop ground – b1 – … – b(n-1) – ground of n joints."""
    bodies = ["ground"] + [f"b{i}" for i in range(1, n)]
    axis = rng.normal(size=3) if parallel else None
    joints = []
    for i in range(n):
        a, b = bodies[i], bodies[(i + 1) % n]
        t = types[i] if types else TYPES[rng.integers(len(TYPES))]
        joints.append(joint_dict(f"J{i + 1}", t, a, b, rng, parallel=axis))
    return {"name": "loop", "bodies": bodies, "joints": joints}


def bar_platform(base, platform, name):
    """A platform held by S–S bars from ``base[i]`` (on ground) to ``platform[i]``: bodies
    ``platform`` and ``leg0`` …, joints ``B{i}`` and ``P{i}`` (a Stewart platform with its
    legs locked, a Delta robot's rods with its arms held)."""
    bodies, joints = ["ground", "platform"], []
    for i, (b, p) in enumerate(zip(base, platform)):
        bodies.append(f"leg{i}")
        joints.append({"name": f"B{i}", "type": "S", "bodies": ["ground", f"leg{i}"], "point": [float(x) for x in b]})
        joints.append({"name": f"P{i}", "type": "S", "bodies": [f"leg{i}", "platform"], "point": [float(x) for x in p]})
    return {"name": name, "bodies": bodies, "joints": joints}


def model_of(doc):
    return loads_model(yaml.safe_dump(doc, sort_keys=False))


def freedom_matrix(model):
    """6 x F matrix of all joints' freedom twists at the world origin (an
    independent assembly: written here from the screw formulas)."""
    cols = []
    for j in model.joints:
        P = j.point if j.point is not None else np.zeros(3)
        if j.type in ("revolute", "cylindrical"):
            cols.append(np.r_[np.cross(P, j.axis), j.axis])
        if j.type in ("prismatic", "cylindrical"):
            cols.append(np.r_[j.axis, 0, 0, 0])
        if j.type == "helical":
            cols.append(np.r_[np.cross(P, j.axis) + j.pitch * j.axis, j.axis])
        if j.type == "universal":
            for a in j.axes:
                cols.append(np.r_[np.cross(P, a), a])
        if j.type == "spherical":
            for a in np.eye(3):
                cols.append(np.r_[np.cross(P, a), a])
        if j.type == "planar":
            n = j.axis
            u = np.cross(n, [0.3, 0.7, 0.1]); u /= np.linalg.norm(u)
            w = np.cross(n, u)
            cols += [np.r_[u, 0, 0, 0], np.r_[w, 0, 0, 0], np.r_[np.cross(P, n), n]]
    return np.array(cols).T


def rigid_move(doc, R, t):
    """The same file with the whole scene moved rigidly, x -> R x + t: body origins
    and shape poses, joint points and axes, contact points, normals and frames.
    Planar files take a 2 x 2 (or 3 x 3) R and a 2- (or 3-) vector t. Numbers may be
    written as the format allows (``"3/5"``); the moved file has floats."""
    doc = copy.deepcopy(doc)
    planar = doc.get("space") == "planar"
    d = 2 if planar else 3
    R3, t3 = np.eye(3), np.zeros(3)
    R = np.asarray(R, float)
    R3[:len(R), :len(R)] = R
    t3[:len(t)] = np.asarray(t, float)

    def vec(v):
        return np.append([parse_number(x).value for x in v], [0.0] * (3 - len(v)))

    def point(v):
        return [float(x) for x in (R3 @ vec(v) + t3)[:d]]

    def direction(v):
        return [float(x) for x in (R3 @ vec(v))[:d]]

    for i, b in enumerate(doc["bodies"]):
        if isinstance(b, str):
            b = doc["bodies"][i] = {"name": b}
        b["origin"] = point(b.get("origin", [0] * d))
        if "shape" in b:
            pose = parse_pose(b.get("pose"), file="t", place="pose", planar=planar,
                              number=lambda text, where: parse_number(text).value)
            Rn, pn = R3 @ pose.R, R3 @ pose.p + t3
            b["pose"] = {"position": [float(x) for x in pn[:d]],
                         "rotation": [[float(x) for x in row[:d]] for row in Rn[:d]]}
    for j in doc.get("joints") or []:
        if "point" in j:
            j["point"] = point(j["point"])
        if "axis" in j:
            j["axis"] = direction(j["axis"])
        if "axes" in j:
            j["axes"] = [direction(a) for a in j["axes"]]
    for c in doc.get("contacts") or []:
        if "point" in c:
            c["point"] = point(c["point"])
        if "normal" in c:
            c["normal"] = direction(c["normal"])
        if "frame" in c:
            F = np.array([[parse_number(x).value for x in row] for row in c["frame"]])
            c["frame"] = (R3[:d, :d] @ F).tolist()
    return doc


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q
