"""Assembly: project a configuration onto Φ(x) = 0.

The package's one nonlinear kernel, :func:`mobility.mechanism.newton.project`
(damped minimum-norm Gauss–Newton on the full, redundant equations of
:mod:`mobility.mechanism.position`, steps clamped to 0.25): the minimum-norm
step moves the configuration as little as possible, so the projection lands on
the nearest part of the configuration set.

A file written in world coordinates is assembled by construction (residual at
round-off). A configuration reached by a step, set by joint values, or read from
a robot model with loop closures is not; :func:`assemble` reports the residual
and refuses (``InputError``, exit 2 on the command line) when it cannot close
the loops within the tolerance, naming the joint that stays off and by how much.

Examples
--------
>>> from mobility.format import loads_model
>>> m = loads_model('''
... space: planar
... bodies: [ground, link]
... joints: [{name: A, type: R, bodies: [ground, link], point: [1, 0]}]
... ''')
>>> ps = PositionSystem(m)
>>> off = ps.retract(ps.identity(), np.array([0.1, 0.0, 0.0]))   # the pin pulled apart
>>> a = assemble(Configuration(m, ps, off))
>>> a.residual < 1e-9, a.iterations > 0
(True, True)
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mobility.errors import InputError
from mobility.mechanism.newton import PATH_RESIDUAL, project
from mobility.mechanism.position import Poses, PositionSystem
from mobility.model import Model

__all__ = ["Configuration", "Assembly", "assemble", "configured_model", "TOL"]

TOL = PATH_RESIDUAL   # on the dimensionless residual (lengths / L, angles)


@dataclass
class Configuration:
    """A model with its bodies placed: ``poses`` (dimensionless, see
    :class:`~mobility.mechanism.position.Poses`; None = the file's
    configuration). ``system`` is the model's :class:`PositionSystem` (built
    when not given; give ``child_ends`` there for loop closures whose child end
    differs from the parent end)."""

    model: Model
    system: PositionSystem | None = None
    poses: Poses | None = None

    def __post_init__(self):
        if self.system is None:
            self.system = PositionSystem(self.model)
        if self.poses is None:
            self.poses = self.system.identity()

    @classmethod
    def from_world_poses(cls, model, poses: dict, child_ends: dict | None = None) -> "Configuration":
        """Bodies placed by world 4 x 4 poses ``{body: T}`` (T maps a body's points
        at the file's configuration to their place; missing bodies stay)."""
        ps = PositionSystem(model, child_ends=child_ends)
        x = ps.identity()
        c0, L = ps.system.c0, ps.system.L
        for k, b in enumerate(ps.system.columns):
            if b in poses:
                T = np.asarray(poses[b], float)
                x.R[k] = T[:3, :3]
                x.t[k] = (T[:3, :3] @ c0 + T[:3, 3] - c0) / L
        return cls(model, ps, x)


@dataclass(frozen=True)
class Assembly:
    """The result of :func:`assemble`: the assembled ``configuration``, the
    largest ``residual`` (dimensionless) and ``residual_world`` (lengths in the
    file's units, angles as sines), the ``iterations`` and the distance moved
    (dimensionless tangent norm). ``model`` is the world-coordinate model at the
    assembled configuration (what a file written there would say)."""

    configuration: Configuration
    residual: float
    residual_world: float
    iterations: int
    moved: float
    model: Model | None = field(default=None, compare=False)  # the configured model (world_model=True)


def assemble(model_or_configuration, *, tol: float = TOL, max_iter: int = 100,
             child_ends: dict | None = None, world_model: bool = True) -> Assembly:
    """Close the loops: project a configuration onto Φ(x) = 0.

    Parameters
    ----------
    model_or_configuration : Model or Configuration
        A model (its file's configuration is the start; with ``child_ends``
        the loop-closing joints' child ends may differ from their parent ends,
        see :class:`~mobility.mechanism.position.PositionSystem`) or a
        :class:`Configuration` (bodies already placed, e.g. by joint values).
    tol : float
        Largest dimensionless residual accepted (lengths divided by the
        characteristic length L, angles as sines).
    world_model : bool
        Also build the world-coordinate model at the assembled configuration
        (:func:`configured_model`), ready for :func:`mobility.analyze`.

    Returns
    -------
    Assembly

    Raises
    ------
    InputError
        When the loops do not close within ``tol``: the message names the joint
        (or contact) with the largest residual, its component and the size of
        the gap in the file's units.
    """
    conf = model_or_configuration
    if not isinstance(conf, Configuration):
        conf = Configuration(conf, PositionSystem(conf, child_ends=child_ends))
    ps = conf.system
    x0 = conf.poses
    p = project(ps, x0, tol=tol, max_iter=max_iter, max_step=0.25)
    x, r, it = p.x, p.residual, p.iterations
    phi = ps.residual(x)
    if r > tol:
        k = int(np.argmax(np.abs(phi)))
        row = ps.system.rows[k]
        item = _item(conf.model, row.source)
        gap = float(ps.world_residual(phi)[k])
        unit = "length" if ps.is_length[k] else "angle (sine)"
        place = getattr(item, "place", "") or row.source
        raise InputError(conf.model.file, place,
                         f"a configuration that assembles (every joint closed within {tol:g} of the "
                         "characteristic length)",
                         f"{row.kind} {row.source} off by {abs(gap):.3g} ({unit}, {row.component}) "
                         f"after {it} Gauss–Newton steps")
    moved = float(np.linalg.norm(ps.local(x0, x)))
    world = ps.world_residual(phi)
    conf2 = Configuration(conf.model, ps, x)
    wm = configured_model(conf2) if world_model else None
    return Assembly(conf2, r, float(np.abs(world).max()) if len(world) else 0.0, it, moved, wm)


def _item(model, name):
    for it in list(model.joints) + list(model.contacts):
        if it.name == name:
            return it
    return None


def configured_model(conf: Configuration):
    """The model as a file written at this configuration would give it: every
    point, axis, contact frame, body origin and shape pose moved with its body
    (joints with their parent, contacts with their hand). Exact values are
    re-derived from the floats (``inexact`` lists every moved place)."""
    from dataclasses import replace
    from fractions import Fraction

    model = conf.model
    T = conf.system.world_poses(conf.poses)

    def pose_of(body):
        return T.get(body, np.eye(4))

    def q(v):
        return None if v is None else tuple(Fraction(float(x)) for x in v)

    def pt(Tb, p):
        return None if p is None else Tb[:3, :3] @ np.asarray(p, float) + Tb[:3, 3]

    def dr(Tb, a):
        return None if a is None else Tb[:3, :3] @ np.asarray(a, float)

    bodies = []
    for b in model.bodies:
        Tb = pose_of(b.name)
        pose = b.pose
        if pose is not None and hasattr(pose, "R"):
            try:
                pose = replace(pose, R=Tb[:3, :3] @ pose.R, p=Tb[:3, :3] @ pose.p + Tb[:3, 3])
            except TypeError:
                pass
        o = pt(Tb, b.origin)
        bodies.append(replace(b, origin=o, origin_q=q(o), pose=pose))
    joints = []
    for j in model.joints:
        Tp = pose_of(j.parent)
        P, a = pt(Tp, j.point), dr(Tp, j.axis)
        axes = None
        if j.axes is not None:
            Tc = pose_of(j.child)
            axes = (dr(Tp, j.axes[0]), dr(Tc, j.axes[1]))
        joints.append(replace(j, point=P, axis=a, axes=axes, point_q=q(P), axis_q=q(a),
                              axes_q=None if axes is None else (q(axes[0]), q(axes[1]))))
    contacts = []
    for c in model.contacts:
        Th = pose_of(c.hand)
        P = pt(Th, c.point)
        F = Th[:3, :3] @ c.frame
        contacts.append(replace(c, point=P, frame=F, point_q=q(P),
                                frame_q=tuple(q(F[:, k]) for k in range(3))))
    moved = tuple(f"joints[{k}]" for k in range(len(joints)))
    return replace(model, bodies=tuple(bodies), joints=tuple(joints), contacts=tuple(contacts),
                   inexact=tuple(model.inexact) + moved)
