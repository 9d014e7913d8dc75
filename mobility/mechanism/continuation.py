"""Moving along the motion: continuation of Φ(x) = 0 from the file's configuration.

Moore–Penrose pseudo-arclength continuation on the full, redundant equations
[Allgower & Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003,
§2–3, §8.1; Dhooge, Govaerts, Kuznetsov, MATCONT, ACM TOMS 29 (2003) (the
Moore–Penrose corrector)]:

- **idle freedoms** (one body moving alone inside a loop: the RSSR coupler
  spinning about its ball-to-ball line, a Delta rod about its own axis; found by
  :mod:`mobility.mechanism.motions`, the rule of ``analyze``) are projected out
  first: the drive, the held joints and the start tangent are chosen among the
  *effective* motions, and along the path the tangent is kept orthogonal to the
  idle directions of the current configuration (the *gauge* rows; each idle
  direction is the null space of its body's own columns of J, carried from step
  to step without flipping);
- the curve is Φ(x) = 0 plus, when k > 1 effective freedoms are free, k − 1
  held joint freedoms (listed in the result): a joint of one freedom by its
  name, a freedom of a universal, spherical, cylindrical or planar joint as
  ``NAME:I`` (the freedom order of FORMAT.md);
- the **tangent** τ is the null vector of [J_aug; Gᵀ] (J_aug: Φ and the held
  joints, G the idle directions), oriented to keep τ·τ_prev > 0;
- **predictor** x̃ = exp(h τ) x on SE(3); **corrector**
  :func:`mobility.mechanism.newton.project` with ``keep`` = the curve's rank
  (the Moore–Penrose corrector: each correction orthogonal to the tangent);
  a point is accepted only when it converged;
- **step control**: the step grows after a quick contraction and shrinks when
  the corrector needs many iterations, fails, the tangent turns by more than
  :data:`MAX_TURN`, or the corrector lands farther than
  :data:`MAX_CORRECTION` · h from its prediction — a jump that would silently
  flip the mechanism to its mirror assembly branch is refused;
- **events**, each located by bisection inside its step on converged points
  only: an *input singularity* where the driving joint's rate along the path
  changes sign (a toggle), the end of a joint range, and every **branch point**
  passed: the test function det[Wᵀ J_aug; Gᵀ; τᵀ] (W an orthonormal basis of
  the range of J_aug at the step's start, held fixed over the step, so
  redundant equations cost nothing) changes sign exactly at a simple branch
  point [AG03 §8.1]; the path stays on the branch it came along, and
  ``switch=K`` leaves the K-th branch point along the other branch (its tangent
  a root of the algebraic bifurcation equation, the quadratic form of the new
  self-stress on the null space [AG03 §8.3]);
- at a start where branches cross (a change point), the branches' tangents
  come from :mod:`mobility.mechanism.finite` and ``along`` chooses one;
  *lock-up* when no step, however small, continues;
- a start that :func:`~mobility.mechanism.analysis.finite_mobility` finds rigid
  (finite mobility 0, a shaky structure) is refused: it moves
  instantaneously only.

Examples
--------
>>> from mobility.format import loads_model
>>> m = loads_model('''
... space: planar
... bodies: [ground, crank]
... joints: [{name: A, type: R, bodies: [ground, crank], point: [0, 0]}]
... ''')
>>> p = move(m, drive="A", steps=4, step=0.1, max_step=0.1)
>>> [round(s.joints["A"], 6) for s in p.path]
[0.0, 0.1, 0.2, 0.3, 0.4]
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

import numpy as np

from mobility.errors import InputError
from mobility.linalg import canonical_basis, null_space, numeric_rank
from mobility.tolerances import RTOL
from mobility.mechanism.newton import PATH_RESIDUAL, ROUNDOFF_RESIDUAL, project
from mobility.mechanism.position import Poses, PositionSystem, freedom_names, wrap_angle

__all__ = ["move", "Path", "PathPoint", "Event", "Freedom", "freedoms_of", "path_text",
           "path_csv", "EVENT_WORDS"]

#: Joint types whose single freedom drives or is held by the joint's name
#: (the cylindrical joint's name alone is its rotation, as before ``NAME:I``).
DRIVABLE = ("revolute", "prismatic", "helical", "cylindrical")
#: Joint types with several freedoms, driven or held one at a time as ``NAME:I``
#: (FORMAT.md's freedom order; :meth:`PositionSystem.freedom_value`).
MULTI = ("cylindrical", "universal", "spherical", "planar")
#: The longest first step (dimensionless arclength, radians of a turn): a longer
#: one is no local prediction, and is refused rather than halved a thousand times.
LONGEST_STEP = 1.0

#: A point is on the curve when its equations' residual (dimensionless) is at
#: most this: the kernel's convergence test, 100 units of its round-off level.
RESIDUAL_TOL = PATH_RESIDUAL
#: Corrector iterations before a step is refused (and halved): a good predictor
#: converges quadratically in 2–4.
CORRECTOR_ITER = 8
#: Largest turn (radians) of the tangent over one accepted step: more means the
#: step jumped across a sharp bend or onto another branch.
MAX_TURN = 0.3
#: Largest distance of the corrected point from its prediction, as a fraction
#: of the step h: a corrector that travels farther has landed elsewhere (often
#: the mirror assembly branch).
MAX_CORRECTION = 0.5
#: The smallest step (dimensionless arclength) tried before declaring lock-up.
MIN_STEP = 1e-7
#: Step growth after a quick contraction (≤ FAST_ITER iterations) and shrink
#: after a slow one (≥ SLOW_ITER).
GROW, SHRINK, FAST_ITER, SLOW_ITER = 1.5, 0.7, 2, 5
#: The largest step, unless given: this many times the first step, at least
#: DEFAULT_MAX_STEP_FLOOR.
MAX_STEP_FACTOR, DEFAULT_MAX_STEP_FLOOR = 4.0, 0.2
#: Bisection halvings of an event's step: its place to 2⁻³⁰ of a step.
BISECT_ITER = 30
#: The residual a bisection point must reach: Φ is quadratic about a branch
#: point, so a point with residual r is only placed to ~√r there; the kernel's
#: round-off level (1e-12) places a branch point to ~1e-6, where the path's
#: RESIDUAL_TOL would give ~1e-5. Twice the iterations are allowed for it.
BISECT_TOL = ROUNDOFF_RESIDUAL
#: The rank reported at a located branch point: singular values below this
#: fraction of the largest count as dropped there, since the point is only
#: placed to ~√BISECT_TOL (1e-6) of the singular configuration (ten times that).
BRANCH_RANK_RTOL = 10 * np.sqrt(BISECT_TOL)
#: When a bisection point does not converge, how many nearer points (each
#: halfway back to the converged end) are tried before the event stays at the
#: bracket's converged end.
BISECT_RETRIES = 3
#: A branch's direction off the idle freedoms counts when its singular value is at least
#: this fraction of the largest (its tangent from a cone piece is exact; one from secants
#: is within ~1/8 rad).
EFFECTIVE_SHARE = 0.5
#: Relative step of the central differences of the algebraic bifurcation
#: equation (second derivatives of Φ at a branch point): F ~ ε² against
#: round-off 1e-16 leaves 8 digits.
ABE_STEP = 1e-4


def _direction_tol(rtol: float) -> float:
    """Relative size below which a component of a direction (a joint's rate
    on the free motions, a tangent's part on them) is round-off: √rtol, the
    accuracy of a null space computed with rank tolerance rtol."""
    return float(np.sqrt(rtol))


@dataclass(frozen=True)
class PathPoint:
    step: int
    s: float                 # arclength (dimensionless tangent norm)
    poses: dict              # body -> 4 x 4 world pose
    joints: dict             # joint -> value (radians, or length for prismatic)
    residual: float          # world units
    rank: int
    singular_values: tuple   # the smallest singular values of J (dimensionless)
    iterations: int

    def to_dict(self) -> dict:
        return {"step": self.step, "s": self.s,
                "configuration": {b: np.round(T, 12).tolist() for b, T in self.poses.items()},
                "joints": self.joints, "residual": self.residual, "rank": self.rank,
                "singular_values": list(self.singular_values), "iterations": self.iterations}


@dataclass(frozen=True)
class Event:
    at: float            # fractional step where it happens
    kind: str            # input_singularity, branch_point, singular_start, range_end, lock_up
    rank: int
    detail: str
    joints: dict = field(default_factory=dict)
    passage: int | None = None   # branch points: 1, 2, … along the path (0: the start)
    follows: str | None = None   # branch points: "same" (the branch it came along) or "other"

    def to_dict(self) -> dict:
        out = {"at": self.at, "kind": self.kind, "rank": self.rank, "detail": self.detail,
               "joints": self.joints}
        if self.kind == "branch_point":
            out["passage"], out["follows"] = self.passage, self.follows
        return out


@dataclass(frozen=True)
class Path:
    name: str
    drive: str | None
    held: tuple
    path: tuple
    events: tuple
    seconds: float = 0.0
    idle: int = 0            # idle freedoms projected out (their spins held by the gauge)

    def to_dict(self) -> dict:
        return {"name": self.name, "drive": self.drive, "held": list(self.held),
                "idle": self.idle, "steps": len(self.path) - 1,
                "path": [p.to_dict() for p in self.path],
                "events": [e.to_dict() for e in self.events]}


# -- joint freedoms ----------------------------------------------------------------

@dataclass(frozen=True)
class Freedom:
    """One freedom of a joint: ``label`` is the joint's name (one-freedom joints,
    and a cylindrical joint's rotation) or ``NAME:I`` (1-based, FORMAT.md order);
    ``length`` when its value is a slide (world units), else an angle."""

    joint: object
    index: int           # 0: the joint's one value (PositionSystem.joint_value)
    label: str
    length: bool

    def value(self, ps: PositionSystem, x) -> tuple:
        """(q, dq): the value relative to the file's and its rate row (n,)."""
        return ps.freedom_value(x, self.joint, self.index)


def freedoms_of(model, joint) -> list:
    """The freedoms of an unlocked joint, each a :class:`Freedom`."""
    if joint.locked:
        return []
    if joint.type in MULTI and not model.planar:
        names = freedom_names(joint)
        return [Freedom(joint, i + 1, f"{joint.name}:{i + 1}",
                        names[i].startswith("translation")) for i in range(len(names))]
    if joint.type in DRIVABLE:
        return [Freedom(joint, 0, joint.name, joint.type == "prismatic")]
    return []


def _parse_freedom(model, spec: str, place: str) -> Freedom:
    """``NAME`` or ``NAME:I`` (also ``NAME.I``) to a :class:`Freedom`; InputError
    naming what exists otherwise."""
    name, index = spec, None
    for sep in (":", "."):
        if sep in spec and spec.rsplit(sep, 1)[1].isdigit():
            name, tail = spec.rsplit(sep, 1)
            index = int(tail)
            break
    j = next((j for j in model.joints if j.name == name), None)
    if j is None and index is not None:   # a joint whose own name ends in ":2"
        j, index = next((j for j in model.joints if j.name == spec), None), None
    if j is None or j.locked or not freedoms_of(model, j):
        raise InputError(model.file, place, "the name of an unlocked joint with a freedom "
                         "(R, P, H or C by name; a freedom of a U, S, C or E joint as NAME:I)",
                         repr(spec))
    fr = freedoms_of(model, j)
    if index is None:
        if j.type == "cylindrical" or len(fr) == 1:
            return Freedom(j, 0, j.name, j.type == "prismatic")
        names = freedom_names(j)
        listed = ", ".join(f"{f.label} ({names[f.index - 1]})" for f in fr)
        raise InputError(model.file, place, f"one freedom of the {j.type} joint {j.name}: {listed}",
                         repr(spec))
    if not 1 <= index <= len(fr) or fr[0].index == 0:
        have = ", ".join(f.label for f in fr)
        raise InputError(model.file, place, f"a freedom of {j.name}: {have}", repr(spec))
    return fr[index - 1]


# -- idle freedoms: the gauge ----------------------------------------------------------

class _Idle:
    """The idle freedoms of the model (bodies and how many each, found once by
    :func:`mobility.mechanism.motions.idle_motions`, the rule of ``analyze``)
    and their directions at a configuration: the null space of the body's own
    columns of J there, carried from the previous basis without flipping."""

    def __init__(self, ps: PositionSystem, J0, rtol):
        from mobility.mechanism.motions import idle_motions

        sy = ps.system
        d = ps.d
        self.d = d
        vecs = idle_motions(sy, sy.blocks()[0], rtol)
        counts: dict = {}
        for v in vecs:
            k = int(np.argmax([np.linalg.norm(v[d * b:d * b + d]) for b in range(ps.nb)]))
            counts[k] = counts.get(k, 0) + 1
        self.bodies = sorted(counts.items())       # [(column block, count)]
        self.vectors = vecs                         # at the file's configuration
        self.count = len(vecs)
        self.skip = None                            # a body whose idle spin is followed
        self.n = ps.n

    def active(self):
        return [(k, c) for k, c in self.bodies if k != self.skip]

    def basis(self, J, ref=None) -> np.ndarray:
        """(n, i): the idle directions at the configuration of J (orthonormal),
        each body's block rotated onto ``ref`` (the previous basis)."""
        d = self.d
        act = self.active()
        G = np.zeros((self.n, sum(c for _, c in act)))
        col = 0
        for k, c in act:
            B = J[:, d * k:d * k + d]
            _, _, vt = np.linalg.svd(B, full_matrices=True)
            N = vt[d - c:].T                        # (d, c): the c smallest directions
            if ref is not None:
                P = ref[d * k:d * k + d, col:col + c]
                u, _, wt = np.linalg.svd(N.T @ P)
                N = N @ (u @ wt)                    # the nearest orthonormal basis to ref
            G[d * k:d * k + d, col:col + c] = N
            col += c
        return G


class _Curve:
    """Φ plus the held joint freedoms: the equations of the traced curve (the
    ``system`` of :func:`mobility.mechanism.newton.project`), and the idle gauge."""

    def __init__(self, ps: PositionSystem, x0, held, idle: _Idle):
        self.ps, self.held, self.idle = ps, held, idle
        self.q0 = [f.value(ps, x0)[0] for f in held]
        self.n = ps.n
        self.scale = [ps.system.L if f.length else 1.0 for f in held]

    def evaluate(self, x, jacobian=True):
        phi, J = self.ps.evaluate(x)
        if not self.held:
            return phi, J
        vals = [f.value(self.ps, x) for f in self.held]
        extra = np.array([(q - q0 if f.length else wrap_angle(q - q0)) / s
                          for (q, _), q0, f, s in zip(vals, self.q0, self.held, self.scale)])
        C = np.array([c / s for (_, c), s in zip(vals, self.scale)])
        return np.concatenate([phi, extra]), np.vstack([J, C])

    def retract(self, x, dx):
        return self.ps.retract(x, dx)

    def local(self, x0, x):
        return self.ps.local(x0, x)

    @property
    def rank(self) -> int:
        """The rank of J_aug on the curve: n − 1 − (idle directions gauged)."""
        return self.n - 1 - sum(c for _, c in self.idle.active())

    def tangent(self, JF, G, prev=None):
        """(τ, the SVD's (U, σ) of J_aug when it is the matrix factorised, else None):
        τ the null vector of [J_aug; Gᵀ], signed along ``prev``. Full matrices only
        when rows < columns, where the null vector needs the whole Vᵀ; otherwise the
        thin SVD's Vᵀ is the same square matrix and U, left thin, is what
        :func:`_test_frame` takes (one SVD a point instead of two, the same factors)."""
        A = np.vstack([JF, G.T]) if G.shape[1] else JF
        u, s, vt = np.linalg.svd(A, full_matrices=A.shape[0] < A.shape[1])
        t = vt[-1]
        if prev is not None:
            rank = int(np.sum(s > RTOL * s[0])) if len(s) and s[0] > 0 else 0
            if vt.shape[0] - rank >= 2:
                # a curve of singular points (a flat platform's lift keeps its three stresses):
                # the null space holds more than the curve's tangent, so continue the previous one
                N = vt[rank:]
                p = N.T @ (N @ prev)
                if float(np.linalg.norm(p)) > 0.5 * float(np.linalg.norm(prev)):
                    t = p / np.linalg.norm(p)
            if float(t @ prev) < 0:
                t = -t
        return t, ((u, s) if A is JF else None)

    def correct(self, x, tol=RESIDUAL_TOL, max_iter=CORRECTOR_ITER):
        return project(self, x, tol=tol, max_iter=max_iter, keep=self.rank)


@dataclass
class _State:
    """A converged point of the curve with what the next step needs."""

    x: Poses
    JF: np.ndarray
    G: np.ndarray
    tau: np.ndarray
    iterations: int = 0
    svd: tuple | None = None  # (U, σ) of JF when the tangent's SVD was of JF itself


def _state(curve: _Curve, x, G_ref, tau_ref, it=0) -> _State:
    _, JF = curve.evaluate(x)
    G = curve.idle.basis(JF[:curve.ps.m], G_ref)
    tau, svd = curve.tangent(JF, G, tau_ref)
    return _State(x, JF, G, tau, it, svd)


def _test_frame(curve: _Curve, st: _State, rtol):
    """W: an orthonormal basis of the range of J_aug at ``st`` (its rank
    columns), or None where that rank is short by the caller's rank rule
    (σ_r ≤ rtol·σ₁: the step starts at a branch point itself)."""
    u, s = st.svd if st.svd is not None else np.linalg.svd(st.JF, full_matrices=False)[:2]
    r = curve.rank
    if len(s) < r or r <= 0 or s[r - 1] <= rtol * s[0]:
        return None
    return u[:, :r]


def _test_value(W, st: _State) -> float:
    """det[Wᵀ J_aug; Gᵀ; τᵀ]: changes sign at a simple branch point."""
    rows = [W.T @ st.JF]
    if st.G.shape[1]:
        rows.append(st.G.T)
    rows.append(st.tau[None])
    return float(np.linalg.det(np.vstack(rows)))


def _candidates(model, exclude=()) -> list:
    """Freedoms that may be held: one-freedom joints (file order) first, then
    each freedom of the multi-freedom joints."""
    one: list = []
    multi: list = []
    for j in model.joints:
        for f in freedoms_of(model, j):
            if f.joint in exclude:
                continue
            (one if f.index == 0 else multi).append(f)
    return one + multi


def _effective_basis(ps, K, idle: _Idle, rtol) -> tuple:
    """(E, N): an orthonormal basis E of the effective motions (the instantaneous
    motions K orthogonal to the idle directions G0) and the readable basis N of
    them that ``along`` counts (as ``analyze`` lists the effective motions:
    :func:`mobility.mechanism.motions.without_idle` when idle freedoms exist,
    else the canonical basis), each projected orthogonal to G0."""
    k = K.shape[1]
    if idle.count == 0:
        N = canonical_basis(K) if k > 1 else K
        return K, N
    from mobility.mechanism.motions import without_idle

    G0 = np.array(idle.vectors).T
    Gq, _ = np.linalg.qr(G0)
    P = K - Gq @ (Gq.T @ K)
    u, s, _ = np.linalg.svd(P, full_matrices=False)
    ke = k - idle.count
    E = u[:, :ke]
    N = without_idle(ps.system, list(K.T), idle.vectors, ke) if ke > 0 else E
    N = N - Gq @ (Gq.T @ N)
    N = N / np.maximum(np.linalg.norm(N, axis=0), 1e-300)
    return E, N


def _hold(ps, x, E, base_rows, order, need, rtol) -> list:
    """``need`` freedoms from ``order`` whose rates on E, with ``base_rows``,
    are independent."""
    held: list = []
    rows = list(base_rows)
    tol = _direction_tol(rtol)
    for f in order:
        if len(held) == need:
            break
        r = f.value(ps, x)[1] @ E
        cand = np.array(rows + [r])
        if numeric_rank(cand, tol).rank == len(cand):
            held.append(f)
            rows.append(r)
    return held


def _choose(ps, model, x, J, idle: _Idle, drive, along, rtol, tangent):
    """Held freedoms and the start direction at a regular start, in the
    complement of the idle freedoms; ``(held, t, K)``."""
    r = numeric_rank(J, rtol).rank if J.size else 0
    K = null_space(J, r) if J.size else np.eye(ps.n)
    k = K.shape[1]
    if k == 0:
        raise InputError(model.file, "", "a mechanism that moves (instantaneous mobility ≥ 1)",
                         "no instantaneous motion")
    E, N = _effective_basis(ps, K, idle, rtol)
    ke = E.shape[1]
    tol = _direction_tol(rtol)
    if drive is not None:
        if ke == 0:
            raise InputError(model.file, "--drive", "a mechanism with an effective motion to drive",
                             f"only {idle.count} idle freedom(s) (a body spinning alone)")
        c = drive.value(ps, x)[1]
        rate = c @ E
        if float(np.linalg.norm(rate)) <= tol * max(float(np.linalg.norm(c)), 1e-300):
            raise InputError(model.file, "--drive", "a joint that moves along the free motion",
                             f"{drive.label}: it stays still along every effective motion")
        order = [f for f in _candidates(model) if f.label != drive.label]
        held = _hold(ps, x, E, [rate], order, ke - 1, rtol)
        if len(held) < ke - 1:
            raise InputError(model.file, "--drive", f"a joint that, with {ke - 1} others held, "
                             f"drives the {ke} effective freedoms",
                             f"{drive.label}: no such set of joints")
        return held, None, K
    if tangent is not None:
        tangent = np.asarray(tangent, float)
        tn = max(float(np.linalg.norm(tangent)), 1e-300)
        te = E @ (E.T @ tangent)
        if float(np.linalg.norm(te)) > tol * tn or idle.count == 0:
            t = te
        else:            # the tangent is an idle spin: follow it, hold the effective motions
            return _choose_idle(ps, model, x, E, idle, tangent, rtol, K)
        if float(np.linalg.norm(t)) < tol * tn:
            raise InputError(model.file, "tangent", "a direction with a component along the "
                             "instantaneous motions", "one orthogonal to all of them")
        t = t / np.linalg.norm(t)
    elif ke == 0:
        if along > idle.count:
            raise InputError(model.file, "--along", f"a motion number from 1 to {idle.count} "
                             "(the idle freedoms: it has no other motion)", str(along))
        return _choose_idle(ps, model, x, E, idle, idle.vectors[along - 1], rtol, K)
    else:
        if along > ke:
            more = f" (its {idle.count} idle freedom(s) projected out)" if idle.count else ""
            want = ("--along 1: it has one effective freedom" if ke == 1 else
                    f"a motion number from 1 to {ke}: it has {ke} effective freedoms")
            raise InputError(model.file, "--along", want + more, f"{along}")
        t = N[:, along - 1]
    held = _hold(ps, x, E, [], _least_moving(ps, x, t, _candidates(model)), ke - 1, rtol)
    return held, t, K


def _least_moving(ps, x, t, cands):
    """The candidates that move least along t first: the one-freedom joints,
    then (computed only when those do not suffice) the multi-freedom ones."""
    def rate(f):
        return abs(float(f.value(ps, x)[1] @ t))

    yield from sorted((f for f in cands if f.index == 0), key=rate)
    yield from sorted((f for f in cands if f.index != 0), key=rate)


def _choose_idle(ps, model, x, E, idle: _Idle, t, rtol, K):
    """Follow an idle spin: hold freedoms that stop every effective motion and
    gauge the other idle bodies."""
    d = ps.d
    t = np.asarray(t, float)
    idle.skip = max((k for k, _ in idle.bodies),
                    key=lambda k: float(np.linalg.norm(t[d * k:d * k + d])))
    ke = E.shape[1]
    held = _hold(ps, x, E, [], _candidates(model), ke, rtol) if ke else []
    if len(held) < ke:
        raise InputError(model.file, "tangent", "an idle spin that joints can isolate",
                         "no joints stop the effective motions")
    return held, t / np.linalg.norm(t), K


def move(model, *, drive: str | None = None, along: int = 1, steps: int = 100,
         step: float = 0.05, joint_range: tuple | None = None, rtol: float = RTOL,
         max_step: float | None = None, tangent=None, time_limit: float | None = None,
         switch: Iterable[int] | int | None = None) -> Path:
    """Trace the motion of ``model`` from its file's configuration.

    Parameters
    ----------
    drive : joint name, optional
        The joint freedom whose value drives the motion: a revolute, prismatic,
        helical or cylindrical (its rotation) joint by name, or one freedom of a
        universal, spherical, cylindrical or planar joint as ``NAME:I``
        (1-based, FORMAT.md order; ``NAME.I`` too). The path goes the way that
        value increases at the start. Default: the ``along``-th effective motion.
    along : int
        Which effective motion to follow (1-based; the idle freedoms projected
        out; the basis ``analyze`` lists) when no joint drives; at a start where
        branches cross (a change point), which branch. Out of range: InputError.
    steps : int
        Number of accepted steps.
    step : float
        Initial step length (dimensionless: arclength over the characteristic
        length, i.e. radians for a rotation).
    joint_range : (lo, hi), optional
        Stop when the driving joint leaves this range (event ``range_end``);
        it must contain the start value 0.
    tangent : array (n,), optional
        Instead of ``along``: start along this direction of the configuration's
        tangent space (:class:`~mobility.mechanism.position.PositionSystem`
        coordinates), projected on the effective motions (an idle spin is
        followed as such, the effective motions held); the joints held are
        those that move least along it.
    time_limit : float, optional
        Stop after this many seconds (the path so far is returned).
    switch : int or iterable of int, optional
        At these branch points along the path (1 the first passed), leave along
        the other branch instead of staying on the one the path came along.

    BLAS is held to one thread while it runs.

    Raises
    ------
    InputError
        Unknown or non-drivable joint, ``along`` out of range, a range without
        the start, a rigid mechanism (also a shaky one: finite mobility 0),
        bad step sizes.
    """
    from mobility.mechanism.position import one_blas_thread

    if switch is None:
        sw: set = set()
    elif isinstance(switch, (int, np.integer)):
        sw = {int(switch)}
    else:
        sw = {int(k) for k in switch}
    with one_blas_thread():
        return _move(model, drive=drive, along=along, steps=steps, step=step,
                     joint_range=joint_range, rtol=rtol, max_step=max_step, tangent=tangent,
                     time_limit=time_limit, switch=sw)


def _move(model, *, drive, along, steps, step, joint_range, rtol, max_step, tangent=None,
          time_limit=None, switch=frozenset()) -> Path:
    """The body of :func:`move`."""
    import time

    t0 = time.perf_counter()
    if steps < 0 or not (0 < step <= LONGEST_STEP):
        raise InputError("<command line>", "--steps/--step",
                         f"steps ≥ 0 and a step in (0, {LONGEST_STEP:g}] (dimensionless arclength: "
                         "radians of a turn)", f"{steps}, {step:g}")
    if along < 1:
        raise InputError("<command line>", "--along", "a motion number ≥ 1", str(along))
    ps = PositionSystem(model)
    x = ps.identity()
    phi, J = ps.evaluate(x)
    dj = _parse_freedom(model, drive, "--drive") if drive is not None else None
    if joint_range is not None:
        lo, hi = joint_range
        if dj is None:
            raise InputError("<command line>", "--range", "a range of the driving joint (--drive)",
                             f"{lo:g},{hi:g} without --drive")
        if not lo <= 0.0 <= hi:
            raise InputError(model.file, "--range", f"a range containing the start value of "
                             f"{dj.label} (0: values are relative to the file's)",
                             f"[{lo:g}, {hi:g}]")
    from mobility.mechanism.analysis import finite_mobility

    fin = finite_mobility(model, rtol=rtol)      # once: rigidity and the branches at the start
    if fin.decided and fin.mobility == 0:
        raise InputError(model.file, "", "a mechanism with a finite motion",
                         "rigid: it moves instantaneously only (finite mobility 0)")
    idle = _Idle(ps, J, rtol)
    if fin.decided and 0 < fin.mobility <= idle.count < fin.instantaneous and tangent is None:
        # every finite motion is an idle spin, yet first order offers more: those more are spurious
        raise InputError(model.file, "", "a mechanism with a finite effective motion",
                         f"rigid but for {_plural(idle.count, 'idle freedom')}: its other "
                         + ("motion moves" if fin.instantaneous - idle.count == 1 else
                            f"{fin.instantaneous - idle.count} motions move")
                         + f" instantaneously only (finite mobility {fin.mobility}, all idle)")
    branch_tau, events = _start_branch(ps, model, J, along, dj, rtol, tangent, fin, idle)
    if branch_tau is not None:
        held, t_along = [], branch_tau
    else:
        held, t_along, _ = _choose(ps, model, x, J, idle, dj, along, rtol, tangent)
    curve = _Curve(ps, x, held, idle)
    st = _state(curve, x, None, None)
    if branch_tau is not None:
        st.tau = branch_tau.copy()
    if t_along is not None and float(st.tau @ t_along) < 0:
        st.tau = -st.tau
    if dj is not None and float(dj.value(ps, x)[1] @ st.tau) < 0:
        st.tau = -st.tau
    hmax = max_step if max_step is not None else max(MAX_STEP_FACTOR * step,
                                                     DEFAULT_MAX_STEP_FLOOR)
    h = step
    path = [_point(ps, model, x, J, 0, 0.0, 0, rtol, dj=dj, held=held)]
    s_total = 0.0
    prev_rate = float(dj.value(ps, x)[1] @ st.tau) if dj is not None else None
    at_branch = branch_tau is not None      # the step's start is itself a branch point
    passages = 0
    k = 0
    while k < steps:
        if time_limit is not None and time.perf_counter() - t0 > time_limit:
            break
        new = None
        while h >= MIN_STEP:
            pr = curve.correct(ps.retract(st.x, h * st.tau))
            # the corrector's path length bounds its distance from the prediction
            if pr.converged and pr.moved <= MAX_CORRECTION * h:
                cand = _state(curve, pr.x, st.G, st.tau, pr.iterations)
                if float(cand.tau @ st.tau) > np.cos(MAX_TURN):
                    new = cand
                    break
            h *= 0.5
        if new is None:
            events.append(Event(float(k), "lock_up", path[-1].rank,
                                "no step continues the motion: lock-up (or a cusp of the path)"))
            break
        k += 1
        prev = st
        W = None if at_branch else _test_frame(curve, prev, rtol)
        at_branch = False
        if W is not None and _test_value(W, prev) * _test_value(W, new) < 0:
            frac, bp = _bisect(curve, prev, new, h, lambda z: _test_value(W, z))
            passages += 1
            other = passages in switch
            jv = _joint_values(ps, model, bp.x, dj, held, path[-1].joints)
            bp_rank = _rank(ps, bp.x, max(rtol, BRANCH_RANK_RTOL))
            if other:
                tau_o = _other_branch(curve, bp, W, dj, _incoming(ps, prev, bp))
            if other and tau_o is not None:
                detail = (f"passage {passages}: the constraint Jacobian loses rank, branches cross; "
                          f"leaves along the other branch (as asked: --switch {passages})")
                events.append(Event(k - 1 + frac, "branch_point", bp_rank, detail,
                                    jv, passages, "other"))
                bp.tau = tau_o
                new = bp
                h_used = frac * h
                at_branch = True
            else:
                why = ("; no other branch found there" if other else "")
                detail = (f"passage {passages}: the constraint Jacobian loses rank, branches cross; "
                          f"stays on the branch it came along (--switch {passages} leaves along the "
                          f"other){why}")
                events.append(Event(k - 1 + frac, "branch_point", bp_rank, detail,
                                    jv, passages, "same"))
                h_used = h
        else:
            h_used = h
        s_total += h_used
        st = new
        Jn = st.JF[:ps.m]
        sv = np.linalg.svd(Jn, compute_uv=False)
        pt = _point(ps, model, st.x, Jn, k, s_total, st.iterations, rtol, sv, dj, held,
                    path[-1].joints)
        path.append(pt)
        if dj is not None and not at_branch:
            rate = float(dj.value(ps, st.x)[1] @ st.tau)
            if prev_rate is not None and rate * prev_rate < 0:
                frac, z = _bisect(curve, prev, st, h,
                                  lambda z: float(dj.value(ps, z.x)[1] @ z.tau))
                events.append(Event(k - 1 + frac, "input_singularity", _rank(ps, z.x, rtol),
                                    f"{dj.label} reaches an extreme value and turns back: "
                                    "a toggle, it cannot drive through here",
                                    _joint_values(ps, model, z.x, dj, held, path[-2].joints)))
            prev_rate = rate
            if joint_range is not None:
                q = pt.joints[dj.label]  # unwrapped along the path: a turning crank passes ±π
                lo, hi = joint_range
                if q < lo or q > hi:
                    bound = hi if q > hi else lo
                    q_prev = path[-2].joints[dj.label]
                    frac, z = _bisect(curve, prev, st, h, lambda z: (
                        dj.value(ps, z.x)[0] if dj.length else
                        _nearest_turn(dj.value(ps, z.x)[0], q_prev)) - bound)
                    events.append(Event(k - 1 + frac, "range_end", pt.rank,
                                        f"{dj.label} reaches the end of its range ({bound:g})",
                                        _joint_values(ps, model, z.x, dj, held, path[-2].joints)))
                    break
        elif dj is not None:
            prev_rate = float(dj.value(ps, st.x)[1] @ st.tau)
        if st.iterations <= FAST_ITER:
            h = min(h * GROW, hmax)
        elif st.iterations >= SLOW_ITER:
            h *= SHRINK
    return Path(model.name, dj.label if dj is not None else None, tuple(f.label for f in held),
                tuple(path), tuple(events), time.perf_counter() - t0, idle.count)


def _start_branch(ps, model, J, along, drive, rtol, tangent, fin, idle):
    """At a singular start, the tangent the finite-mobility bracket gives and an
    event at step 0; (None, []) at a regular start. Where branches cross (a
    change point), the ``along``-th branch (``branch_point``); where one branch
    alone leaves a larger first-order space (a shaky start: a flat platform on
    six bars lifts, it does not tilt), that branch (``singular_start``). A
    branch is read without the idle freedoms it holds (an RSSR's coupler spin
    turns with each of its branches): its effective tangent, one direction."""
    sv = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(0)
    r = numeric_rank(J, rtol, svd=sv).rank if J.size else 0
    inst = J.shape[1] - r - idle.count          # effective instantaneous freedoms
    if J.shape[0] - r == 0 or inst < 2:
        return None, []
    if fin.mobility is None or fin.mobility - idle.count != 1:
        return None, []
    sy = ps.system
    G = np.linalg.qr(np.array(idle.vectors).T)[0] if idle.count else np.zeros((ps.n, 0))
    groups: dict = {}
    for root, bodies, br in fin.branches:
        T = np.zeros((br.dimension, ps.n))
        for i, b in enumerate(bodies):
            k = sy.col_of[b]
            T[:, sy.d * k:sy.d * k + sy.d] = np.asarray(br.tangent)[:, sy.d * i:sy.d * i + sy.d]
        E = T - (T @ G) @ G.T                   # the branch's directions off the idle ones
        if br.dimension == 1:
            n1 = float(np.linalg.norm(E[0]))
            if n1 > EFFECTIVE_SHARE * float(np.linalg.norm(T[0])):
                groups.setdefault((root, tuple(bodies)), []).append(E[0] / n1)
            continue
        _, s, vt = np.linalg.svd(E, full_matrices=False)
        if s[0] > 0 and int(np.sum(s > EFFECTIVE_SHARE * s[0])) == 1:
            groups.setdefault((root, tuple(bodies)), []).append(vt[0])
    crossing = [g for g in groups.values() if len(g) >= 2]
    single = [g for g in groups.values() if len(g) == 1]
    if not crossing and not single:
        return None, []
    tangents = crossing[0] if crossing else single[0]
    if tangent is not None:  # the branch nearest the given direction, oriented along it
        dots = [float(t @ tangent) for t in tangents]
        i = int(np.argmax(np.abs(dots)))
        tangents[i] = tangents[i] * (1.0 if dots[i] >= 0 else -1.0)
    else:
        if along > len(tangents):
            raise InputError(model.file, "--along", f"a branch number from 1 to {len(tangents)}: "
                             f"{len(tangents)} branches cross at the start" if crossing else
                             "--along 1: one branch leaves the start", str(along))
        i = along - 1
    jv = _joint_values(ps, model, ps.identity())
    if crossing:
        ev = Event(0.0, "branch_point", r, f"{len(tangents)} branches cross at the start; following "
                   f"branch {i + 1} (choose with --along K)", jv, 0, f"branch {i + 1}")
    else:
        ev = Event(0.0, "singular_start", r, f"a singular start: of {inst} effective instantaneous "
                   "directions only one extends to a motion (one branch, the finite-mobility "
                   "bracket's); following it", jv, 0, "branch 1")
    return tangents[i], [ev]


def _incoming(ps, prev: _State, bp: _State) -> np.ndarray:
    """The direction the path came into the branch point along: the secant
    from the step's start (the tangent computed at a point ~√residual from a
    branch point mixes the two branches; the secant over the step does not)."""
    d = ps.local(prev.x, bp.x)
    n = float(np.linalg.norm(d))
    return d / n if n > 0 else prev.tau


def _other_branch(curve: _Curve, bp: _State, W, drive, came):
    """At a simple branch point, the tangent of the branch the path did not come
    along: the other root of the algebraic bifurcation equation
    ψᵀ Φ''[v, v] = 0 on the 2-dimensional null space of [J_aug; Gᵀ] (ψ the new
    left null vector of Wᵀ J_aug) [AG03 §8.3]; None when it is not simple."""
    ps = curve.ps
    A = np.vstack([bp.JF, bp.G.T]) if bp.G.shape[1] else bp.JF
    _, s, vt = np.linalg.svd(A, full_matrices=True)
    N = vt[-2:].T
    R = W.T @ bp.JF
    u, _, _ = np.linalg.svd(R, full_matrices=True)
    psi = W @ u[:, -1]
    F0 = curve.evaluate(bp.x)[0]

    def q(v):
        Fp = curve.evaluate(ps.retract(bp.x, ABE_STEP * v))[0]
        Fm = curve.evaluate(ps.retract(bp.x, -ABE_STEP * v))[0]
        return float(psi @ (Fp + Fm - 2 * F0)) / ABE_STEP**2

    n1, n2 = N[:, 0], N[:, 1]
    q11, q22 = q(n1), q(n2)
    q12 = 0.5 * (q((n1 + n2) / np.sqrt(2)) * 2 - q11 - q22)
    disc = q12**2 - q11 * q22
    if not disc > 0:
        return None
    # the roots (a, b) of q11 a² + 2 q12 a b + q22 b² = 0
    if abs(q11) >= abs(q22):
        roots = [np.array([-q12 + sg * np.sqrt(disc), q11]) for sg in (1, -1)]
    else:
        roots = [np.array([q22, -q12 + sg * np.sqrt(disc)]) for sg in (1, -1)]
    cs = [N @ (r / np.linalg.norm(r)) for r in roots]
    here = [abs(float(c @ came)) for c in cs]
    t = cs[int(np.argmin(here))]      # the root farther from the branch it came along
    if drive is not None and abs(float(drive.value(ps, bp.x)[1] @ t)) > 0:
        t = t * np.sign(float(drive.value(ps, bp.x)[1] @ t))
    elif float(t @ came) < 0:
        t = -t
    return t / np.linalg.norm(t)


def _at(curve, st: _State, s):
    """The converged point at arclength s along the step from ``st`` (None if
    the corrector does not converge there)."""
    pr = curve.correct(curve.ps.retract(st.x, s * st.tau), BISECT_TOL, 2 * CORRECTOR_ITER)
    if not pr.converged:
        return None
    return _state(curve, pr.x, st.G, st.tau, pr.iterations)


def _bisect(curve, a: _State, b: _State, h, f):
    """(θ, point): the fraction θ ∈ [0, 1] of the step from ``a`` (to ``b``, both
    converged) where f(point) changes sign, and the converged point there. A
    trial point where the corrector does not converge is refused: nearer points
    are tried, and the bracket stops shrinking if none converges."""
    lo, hi = 0.0, 1.0
    flo = f(a)
    phi_ = b
    for _ in range(BISECT_ITER):
        mid = 0.5 * (lo + hi)
        z = _at(curve, a, mid * h)
        tries = 0
        while z is None and tries < BISECT_RETRIES:
            mid = 0.5 * (lo + mid)
            z = _at(curve, a, mid * h)
            tries += 1
        if z is None:
            break
        fm = f(z)
        if fm * flo <= 0:
            hi, phi_ = mid, z
        else:
            lo, flo = mid, fm
    # the converged end of the bracket nearer its middle: the later one (on the far side)
    return hi, phi_


def _rank(ps, x, rtol):
    return numeric_rank(ps.jacobian(x), rtol).rank


def _extra(ps, x, dj, held) -> dict:
    """Values of the multi-freedom freedoms driven or held (``NAME:I``)."""
    out = {}
    for f in ([dj] if dj is not None else []) + list(held):
        if f.index:
            out[f.label] = f.value(ps, x)[0]
    return out


def _joint_values(ps, model, x, dj=None, held=(), near=None) -> dict:
    """The values of the drivable joints and of the driven or held freedoms at
    ``x``; each angle the one nearest its value in ``near`` (the previous
    point's), so that a crank turning round and round reads 0, 2.1, 4.2, 6.3 …
    along the path, not wrapped into (−π, π]."""
    out = ps.joint_values(x, [j for j in model.joints if j.type in DRIVABLE])
    out.update(_extra(ps, x, dj, held))
    if near:
        angles = {j.name for j in model.joints if j.type in DRIVABLE and j.type != "prismatic"}
        angles |= {f.label for f in ([dj] if dj is not None else []) + list(held) if f.index and not f.length}
        out = {k: _nearest_turn(v, near[k]) if k in angles and k in near else v for k, v in out.items()}
    return out


def _nearest_turn(q: float, ref: float) -> float:
    """The angle q + 2πk nearest ``ref``."""
    return float(q + 2 * np.pi * np.round((ref - q) / (2 * np.pi)))


def _point(ps, model, x, J, k, s, it, rtol, sv=None, dj=None, held=(), near=None) -> PathPoint:
    if sv is None:
        sv = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(0)
    info = numeric_rank(J, rtol, svd=sv) if J.size else None
    r = info.rank if info else 0
    phi = ps.residual(x)
    res = float(np.abs(ps.world_residual(phi)).max()) if len(phi) else 0.0
    smallest = tuple(float(v) for v in sv[max(r - 1, 0):][:3]) if len(sv) else ()
    joints = _joint_values(ps, model, x, dj, held, near)
    return PathPoint(k, float(s), ps.world_poses(x), joints, res, r, smallest, it)


def _rotation_vector(R) -> np.ndarray:
    """The rotation vector of a rotation matrix: its log, by position.log_poses."""
    from mobility.mechanism.position import log_poses

    return log_poses(R[None], np.zeros((1, 3)))[0, 3:]


def path_csv(p: Path) -> str:
    """One row a step: step, s, residual, rank, smallest σ, joint values, then
    each body's position (x, y, z of its frame origin) and rotation vector."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf)
    first = p.path[0]
    joints = list(first.joints)
    bodies = list(first.poses)
    head = ["step", "s", "residual", "rank", "sigma_min"] + [f"q_{j}" for j in joints]
    for b in bodies:
        head += [f"{b}_{c}" for c in ("x", "y", "z", "rx", "ry", "rz")]
    w.writerow(head)
    for pt in p.path:
        row = [pt.step, f"{pt.s:.9g}", f"{pt.residual:.3g}", pt.rank,
               f"{pt.singular_values[0]:.6g}" if pt.singular_values else ""]
        row += [f"{pt.joints[j]:.9g}" for j in joints]
        for b in bodies:
            T = pt.poses[b]
            row += [f"{v:.9g}" for v in T[:3, 3]] + [f"{v:.9g}" for v in _rotation_vector(T[:3, :3])]
        w.writerow(row)
    return buf.getvalue()


#: The words of each event kind in the text (``lock_up`` is a *lock-up*, as the docs write it).
EVENT_WORDS = {"input_singularity": "input singularity", "branch_point": "branch point",
               "singular_start": "singular start", "range_end": "range end", "lock_up": "lock-up"}
#: About this many rows of joint values in the text, the first and the last step among them.
TEXT_ROWS = 10


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def _ordinal(n: int) -> str:
    """1st, 2nd, 3rd, 4th, …, 11th, 12th, 13th, 21st."""
    tail = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{tail}"


def path_text(p: Path) -> str:
    """The report of ``mobility move``: a summary, the events, a few steps
    (about :data:`TEXT_ROWS`: the first, every k-th and the last, k said)."""
    out = [p.name]
    how = f"driven by {p.drive}" if p.drive else "along its free motion"
    held = f"; held: {', '.join(p.held)}" if p.held else ""
    if p.idle:
        held += f"; {_plural(p.idle, 'idle freedom')} projected out"
    last = p.path[-1]
    out.append(f"  {_plural(len(p.path) - 1, 'step')} {how}{held}; arclength {last.s:.4g}; "
               f"largest residual {max(q.residual for q in p.path):.2g}")
    ranks = sorted({q.rank for q in p.path})
    out.append(f"  rank of the constraint Jacobian along the path: {', '.join(map(str, ranks))}")
    if p.events:
        out.append("  Events")
        for e in p.events:
            out.append(f"    step {e.at:.3f}: {EVENT_WORDS.get(e.kind, e.kind.replace('_', ' '))} "
                       f"(rank {e.rank}): {e.detail}")
    else:
        out.append("  No events: the rank stays, no joint toggles, no lock-up")
    n = len(p.path) - 1
    every = max(1, n // TEXT_ROWS)
    shown = list(range(0, n + 1, every))
    if shown[-1] != n:
        shown.append(n)
    if n == 0:
        which = "the file's configuration"
    elif every == 1:
        which = "every step"
    else:
        which = f"the first, every {_ordinal(every)} and the last step"
    out.append(f"  Joint values ({which}; angles in radians, unwrapped)")
    names = list(p.path[0].joints)
    out.append("    step  " + "  ".join(f"{n:>9}" for n in names))
    for k in shown:
        q = p.path[k]
        out.append(f"    {q.step:4d}  " + "  ".join(f"{q.joints[n]:9.4f}" for n in names))
    return "\n".join(out)
