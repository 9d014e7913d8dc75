"""Moving along the motion: continuation of Φ(x) = 0 from the file's configuration.

Moore–Penrose pseudo-arclength continuation on the full, redundant equations
[Allgower & Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003,
§2–3; Dhooge, Govaerts, Kuznetsov, MATCONT, ACM TOMS 29 (2003) (the
Moore–Penrose corrector)]:

- the curve is Φ(x) = 0 plus, when the mechanism has k > 1 freedoms, k − 1
  held joints (chosen so one motion is left; listed in the result);
- the **tangent** τ is the null vector of the augmented Jacobian (its SVD, no
  equation dropped), oriented to keep τ·τ_prev > 0 (never turning back);
- **predictor** x̃ = exp(h τ) x on SE(3); **corrector** Newton with the
  pseudo-inverse (each correction orthogonal to the current null space);
- **step control**: the step grows after a quick contraction and shrinks when
  the corrector needs many iterations, the tangent turns by more than 0.3 rad,
  or the corrector lands farther than h/2 from its prediction — a jump that
  would silently flip the mechanism to its mirror assembly branch is refused;
- **events**: an *input singularity* where the driving joint's rate along the
  path changes sign (a toggle: the joint cannot drive through it) and the end
  of a joint range are located by bisection inside the step; a *branch point*
  is reported at the step where the smallest kept singular value of J has a
  minimum below 1 % of its starting value (not refined further: run
  ``analyze --finite`` there for the branches); at a start where branches
  cross, the branches' tangents come from :mod:`mobility.mechanism.finite` and
  ``along`` chooses one (branch switching); *lock-up* when no step, however
  small, continues.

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

import numpy as np

from mobility.errors import InputError
from mobility.linalg import RTOL, canonical_basis, null_space, numeric_rank
from mobility.mechanism.position import PositionSystem

__all__ = ["move", "Path", "PathPoint", "Event", "path_text", "path_csv"]

DRIVABLE = ("revolute", "prismatic", "helical", "cylindrical")
TOL = 1e-10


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
    kind: str            # input_singularity, branch_point, range_end, lock_up
    rank: int
    detail: str
    joints: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"at": self.at, "kind": self.kind, "rank": self.rank, "detail": self.detail,
                "joints": self.joints}


@dataclass(frozen=True)
class Path:
    name: str
    drive: str | None
    held: tuple
    path: tuple
    events: tuple
    seconds: float = 0.0

    def to_dict(self) -> dict:
        return {"name": self.name, "drive": self.drive, "held": list(self.held),
                "steps": len(self.path) - 1, "path": [p.to_dict() for p in self.path],
                "events": [e.to_dict() for e in self.events]}


class _Curve:
    """Φ plus the held joints: the equations of the traced curve."""

    def __init__(self, ps: PositionSystem, x0, held):
        self.ps, self.held = ps, held
        self.q0 = [ps.joint_value(x0, j)[0] for j in held]
        self.n = ps.n

    def evaluate(self, x):
        phi, J = self.ps.evaluate(x)
        if not self.held:
            return phi, J, J
        rows = [self.ps.joint_value(x, j) for j in self.held]
        L = self.ps.system.L
        extra = np.array([(q - q0) / (L if j.type == "prismatic" else 1.0)
                          for (q, _), q0, j in zip(rows, self.q0, self.held)])
        C = np.array([c / (L if j.type == "prismatic" else 1.0) for (_, c), j in zip(rows, self.held)])
        return np.concatenate([phi, extra]), np.vstack([J, C]), J


def _tangent(JF, prev=None):
    _, s, vt = np.linalg.svd(JF, full_matrices=True)
    t = vt[-1]
    if prev is not None and float(t @ prev) < 0:
        t = -t
    return t


def _correct(curve, x, tol=TOL, max_iter=8):
    """Moore–Penrose corrector: y ← y − JF⁺ F, the pseudo-inverse of rank n − 1."""
    ps = curve.ps
    moved = 0.0
    for it in range(max_iter + 1):
        F, JF, J = curve.evaluate(x)
        r = float(np.abs(F).max()) if len(F) else 0.0
        if r <= tol:
            return x, r, it, JF, J, moved
        if it == max_iter:
            break
        u, s, vt = np.linalg.svd(JF, full_matrices=False)
        k = min(len(s), curve.n - 1)
        keep = s[:k] > 1e-12 * s[0]
        coef = np.zeros(len(s))
        coef[:k][keep] = (u[:, :k][:, keep].T @ F) / s[:k][keep]
        dx = vt.T @ coef
        moved += float(np.linalg.norm(dx))
        x = ps.retract(x, -dx)
    return x, r, max_iter, JF, J, moved


def _choose_held(ps, x, J, drive, along, rtol, tangent=None):
    """Joints to hold so that one motion is left, and the start tangent
    (``tangent``: the given direction projected on the instantaneous motions)."""
    r = numeric_rank(J, rtol).rank if J.size else 0
    K = null_space(J, r) if J.size else np.eye(ps.n)
    k = K.shape[1]
    model = ps.model
    drivable = [j for j in model.joints if j.type in DRIVABLE and not j.locked]
    rates = {j.name: ps.joint_value(x, j)[1] @ K for j in drivable}
    if k == 0:
        return [], None, K
    if drive is not None:
        base = [rates[drive.name]]
    else:
        if tangent is not None:
            t = K @ (K.T @ np.asarray(tangent, float))
            if float(np.linalg.norm(t)) < 1e-9 * max(float(np.linalg.norm(tangent)), 1e-300):
                raise InputError(model.file, "tangent", "a direction with a component along the "
                                 "instantaneous motions", "one orthogonal to all of them")
            t = t / np.linalg.norm(t)
        else:
            N = canonical_basis(K) if k > 1 else K
            t = N[:, min(along, k) - 1]
        base = []
        # hold joints that do not move along the chosen motion first
        order = sorted(drivable, key=lambda j: abs(float(ps.joint_value(x, j)[1] @ t)))
        held = []
        for j in order:
            if len(held) == k - 1:
                break
            cand = np.array([rates[h.name] for h in held] + [rates[j.name]])
            if numeric_rank(cand, 1e-6).rank == len(held) + 1:
                held.append(j)
        return held, t, K
    held = []
    for j in drivable:
        if len(held) == k - 1:
            break
        if j is drive:
            continue
        cand = np.array(base + [rates[h.name] for h in held] + [rates[j.name]])
        if numeric_rank(cand, 1e-6).rank == len(cand):
            held.append(j)
    if len(held) < k - 1:
        raise InputError(model.file, "--drive", f"a joint that, with {k - 1} others held, drives "
                         f"the {k} freedoms", f"{drive.name}: no such set of joints")
    return held, None, K


def move(model, *, drive: str | None = None, along: int = 1, steps: int = 100,
         step: float = 0.05, joint_range: tuple | None = None, rtol: float = RTOL,
         max_step: float | None = None, tangent=None, time_limit: float | None = None) -> Path:
    """Trace the motion of ``model`` from its file's configuration.

    Parameters
    ----------
    drive : joint name, optional
        The joint whose value drives the motion (revolute, prismatic, helical,
        cylindrical); the path goes the way that joint's value increases at the
        start. Default: the ``along``-th basis motion.
    along : int
        Which free motion to follow (1-based, the canonical basis of the
        instantaneous motions) when no joint drives; at a start where branches
        cross (a change point), which branch (branch switching).
    steps : int
        Number of accepted steps.
    step : float
        Initial step length (dimensionless: arclength over the characteristic
        length, i.e. radians for a rotation).
    joint_range : (lo, hi), optional
        Stop when the driving joint leaves this range (event ``range_end``).
    tangent : array (n,), optional
        Instead of ``along``: start along this direction of the configuration's
        tangent space (:class:`~mobility.mechanism.position.PositionSystem`
        coordinates), projected on the instantaneous motions; the joints held
        (when several motions are free) are those that move least along it.
    time_limit : float, optional
        Stop after this many seconds (the path so far is returned).

    BLAS is held to one thread while it runs.

    Raises
    ------
    InputError
        Unknown or non-drivable joint, a rigid mechanism, bad step sizes.
    """
    from mobility.mechanism.position import one_blas_thread

    with one_blas_thread():
        return _move(model, drive=drive, along=along, steps=steps, step=step,
                     joint_range=joint_range, rtol=rtol, max_step=max_step, tangent=tangent,
                     time_limit=time_limit)


def _move(model, *, drive, along, steps, step, joint_range, rtol, max_step, tangent=None,
          time_limit=None) -> Path:
    """The body of :func:`move`."""
    import time

    t0 = time.perf_counter()
    if steps < 0 or not (step > 0) or not np.isfinite(step):
        raise InputError("<command line>", "--steps/--step", "steps ≥ 0 and a positive step",
                         f"{steps}, {step}")
    ps = PositionSystem(model)
    x = ps.identity()
    phi, J = ps.evaluate(x)
    dj = None
    if drive is not None:
        dj = next((j for j in model.joints if j.name == drive), None)
        if dj is None or dj.type not in DRIVABLE or dj.locked:
            raise InputError(model.file, "--drive", "the name of an unlocked revolute, prismatic, "
                             "helical or cylindrical joint", repr(drive))
    branch_tau, events = _start_branch(ps, model, J, along, dj, rtol, tangent)
    if branch_tau is not None:
        held, t_along, K = [], branch_tau, null_space(J, numeric_rank(J, rtol).rank)
    else:
        held, t_along, K = _choose_held(ps, x, J, dj, along, rtol, tangent)
    if K.shape[1] == 0:
        raise InputError(model.file, "", "a mechanism that moves (instantaneous mobility ≥ 1)",
                         "no instantaneous motion")
    curve = _Curve(ps, x, held)
    F, JF, J = curve.evaluate(x)
    tau = _tangent(JF) if branch_tau is None else branch_tau.copy()
    if t_along is not None and float(tau @ t_along) < 0:
        tau = -tau
    if dj is not None:
        c = ps.joint_value(x, dj)[1]
        if float(c @ tau) < 0:
            tau = -tau
    hmax = max_step if max_step is not None else max(4 * step, 0.2)
    h = step
    path = [_point(ps, model, x, J, 0, 0.0, 0, rtol)]
    s_total = 0.0
    prev_rate = float(ps.joint_value(x, dj)[1] @ tau) if dj is not None else None
    sig_hist = [_sigma_kept(J, rtol)]
    k = 0
    while k < steps:
        if time_limit is not None and time.perf_counter() - t0 > time_limit:
            break
        ok = False
        while h >= 1e-7:
            xp = ps.retract(x, h * tau)
            y, r, it, JF_new, J_new, moved = _correct(curve, xp)
            # the corrector's path length bounds its distance from the prediction
            if r <= TOL and moved <= 0.5 * h:
                tau_new = _tangent(JF_new, tau)
                if float(tau_new @ tau) > np.cos(0.3):
                    ok = True
                    break
            h *= 0.5
        if not ok:
            events.append(Event(float(k), "lock_up", path[-1].rank,
                                "no step continues the motion: lock-up (or a cusp of the path)"))
            break
        k += 1
        s_total += h
        x_prev, tau_prev = x, tau
        x, tau, J = y, tau_new, J_new
        sv = np.linalg.svd(J, compute_uv=False)
        pt = _point(ps, model, x, J, k, s_total, it, rtol, sv)
        path.append(pt)
        if dj is not None:
            rate = float(ps.joint_value(x, dj)[1] @ tau)
            if prev_rate is not None and rate * prev_rate < 0:
                frac = _bisect(curve, x_prev, tau_prev, h,
                               lambda z, tz: float(ps.joint_value(z, dj)[1] @ tz))
                zq = _at(curve, x_prev, tau_prev, frac * h)
                events.append(Event(k - 1 + frac, "input_singularity", _rank(ps, zq[0], rtol),
                                    f"{dj.name} reaches an extreme value and turns back: "
                                    "a toggle, it cannot drive through here",
                                    _joint_values(ps, model, zq[0])))
            prev_rate = rate
            if joint_range is not None:
                q = ps.joint_value(x, dj)[0]
                lo, hi = joint_range
                if q < lo or q > hi:
                    bound = hi if q > hi else lo
                    frac = _bisect(curve, x_prev, tau_prev, h,
                                   lambda z, tz: ps.joint_value(z, dj)[0] - bound)
                    events.append(Event(k - 1 + frac, "range_end", pt.rank,
                                        f"{dj.name} reaches the end of its range ({bound:g})"))
                    break
        sig_hist.append(_sigma_kept(J, rtol, sv))
        if len(sig_hist) >= 3 and sig_hist[-2] < sig_hist[-3] and sig_hist[-2] < sig_hist[-1] \
                and sig_hist[-2] < 1e-2 * max(sig_hist[0], 1e-300):
            events.append(_branch_event(ps, curve, path, k - 1, rtol))
        if it <= 2:
            h = min(h * 1.5, hmax)
        elif it >= 5:
            h *= 0.7
    return Path(model.name, drive, tuple(j.name for j in held), tuple(path), tuple(events),
                time.perf_counter() - t0)


def _start_branch(ps, model, J, along, drive, rtol, tangent=None):
    """At a start with self-stress where branches cross (a change point), the
    tangent of the ``along``-th branch found by the finite-mobility bracket
    (branch switching on request), and a ``branch_point`` event at step 0;
    (None, []) at a regular start or one with a single branch."""
    sv = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(0)
    r = numeric_rank(J, rtol, svd=sv).rank if J.size else 0
    if J.shape[0] - r == 0 or J.shape[1] - r < 2:
        return None, []
    from mobility.mechanism.finite import finite_mobility

    fin = finite_mobility(model, rtol=rtol)
    if fin.mobility != 1 or len(fin.branches) < 2:
        return None, []
    sy = ps.system
    tangents = []
    for root, bodies, br in fin.branches:
        if br.dimension != 1:
            continue
        t = np.zeros(ps.n)
        for i, b in enumerate(bodies):
            k = sy.col_of[b]
            t[sy.d * k:sy.d * k + sy.d] = br.tangent[0][sy.d * i:sy.d * i + sy.d]
        tangents.append(t / np.linalg.norm(t))
    if len(tangents) < 2:
        return None, []
    i = (along - 1) % len(tangents)
    if tangent is not None:  # the branch nearest the given direction, oriented along it
        dots = [float(t @ tangent) for t in tangents]
        i = int(np.argmax(np.abs(dots)))
        tangents[i] = tangents[i] * (1.0 if dots[i] >= 0 else -1.0)
    pick = tangents[i]
    ev = Event(0.0, "branch_point", r, f"{len(tangents)} branches cross at the start; following "
               f"branch {i + 1} (choose with --along K)")
    return pick, [ev]


def _sigma_kept(J, rtol, s=None):
    s = np.linalg.svd(J, compute_uv=False) if s is None else s
    r = numeric_rank(J, rtol, svd=s).rank
    return float(s[r - 1]) if r else 0.0


def _branch_event(ps, curve, path, k, rtol):
    p = path[k]
    return Event(float(k), "branch_point", p.rank,
                 "the constraint Jacobian nearly loses rank here (smallest kept singular value "
                 f"{p.singular_values[0]:.2g} at a minimum): a change point or branch point nearby; "
                 "run analyze --finite on the configuration to see its branches", p.joints)


def _at(curve, x, tau, s):
    y, r, it, JF, J, _ = _correct(curve, curve.ps.retract(x, s * tau))
    return y, _tangent(JF, tau)


def _bisect(curve, x, tau, h, f, iters=30):
    """The fraction θ ∈ [0, 1] of the step where f(point, tangent) changes sign."""
    lo, hi = 0.0, 1.0
    flo = f(x, tau)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        z, tz = _at(curve, x, tau, mid * h)
        fm = f(z, tz)
        if fm * flo <= 0:
            hi = mid
        else:
            lo, flo = mid, fm
    return 0.5 * (lo + hi)


def _rank(ps, x, rtol):
    return numeric_rank(ps.jacobian(x), rtol).rank


def _joint_values(ps, model, x) -> dict:
    return ps.joint_values(x, [j for j in model.joints if j.type in DRIVABLE])


def _point(ps, model, x, J, k, s, it, rtol, sv=None) -> PathPoint:
    if sv is None:
        sv = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(0)
    info = numeric_rank(J, rtol, svd=sv) if J.size else None
    r = info.rank if info else 0
    phi = ps.residual(x)
    res = float(np.abs(ps.world_residual(phi)).max()) if len(phi) else 0.0
    smallest = tuple(float(v) for v in sv[max(r - 1, 0):][:3]) if len(sv) else ()
    return PathPoint(k, float(s), ps.world_poses(x), _joint_values(ps, model, x), res, r,
                     smallest, it)


def _rotvec(R) -> np.ndarray:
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
            row += [f"{v:.9g}" for v in T[:3, 3]] + [f"{v:.9g}" for v in _rotvec(T[:3, :3])]
        w.writerow(row)
    return buf.getvalue()


def path_text(p: Path) -> str:
    """The report of ``mobility move``: a summary, the events, a few steps."""
    out = [p.name]
    how = f"driven by {p.drive}" if p.drive else "along its free motion"
    held = f"; held: {', '.join(p.held)}" if p.held else ""
    last = p.path[-1]
    out.append(f"  {len(p.path) - 1} steps {how}{held}; arclength {last.s:.4g}; "
               f"largest residual {max(q.residual for q in p.path):.2g}")
    ranks = sorted({q.rank for q in p.path})
    out.append(f"  rank of the constraint Jacobian along the path: {', '.join(map(str, ranks))}")
    if p.events:
        out.append("  Events")
        for e in p.events:
            out.append(f"    step {e.at:.3f}: {e.kind.replace('_', ' ')} (rank {e.rank}): {e.detail}")
    else:
        out.append("  No events: the rank stays, no joint toggles, no lock-up")
    out.append("  Joint values (first, every tenth, last step)")
    names = list(p.path[0].joints)
    out.append("    step  " + "  ".join(f"{n:>9}" for n in names))
    shown = list(range(0, len(p.path), max(1, (len(p.path) - 1) // 10 or 1)))
    if shown[-1] != len(p.path) - 1:
        shown.append(len(p.path) - 1)
    for k in shown:
        q = p.path[k]
        out.append(f"    {q.step:4d}  " + "  ".join(f"{q.joints[n]:9.4f}" for n in names))
    return "\n".join(out)
