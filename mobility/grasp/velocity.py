"""Forward and inverse velocity kinematics of a grasp through ``Gᵀ v = J q̇``.

The notes give ``v = G⁻ᵀ J q̇`` and ``q̇ = J⁻¹ Gᵀ v`` "true iff the inverse
exists" [LN p. 5]. Here the equation is solved in general:

- **forward** (q̇ → object twist v): an answer keeping every contact exists iff
  ``J q̇ ∈ range(Gᵀ)``; it is unique iff ``N(Gᵀ) = 0`` (the grasp is not
  indeterminate); all answers are ``v* + N(Gᵀ)``;
- **inverse** (v → q̇): exists iff ``Gᵀ v ∈ range(J)``; unique iff ``N(J) = 0``
  (not redundant); all answers are ``q̇* + N(J)``.

``v*`` (``q̇*``) is the minimum-norm least-squares solution of the
dimensionless system (lengths divided by the characteristic length, see
:meth:`GraspMatrices.dimensionless`), returned in world units; where no exact
answer exists it is the best one and ``residual`` says by how much the
contacts would break. The decisions (exists, unique) are rank decisions of
:func:`mobility.linalg.numeric_rank`: ``exists`` compares the rank of the
matrix with that of the matrix augmented by the right-hand side (normalised by
the size of the given rates), both judged against the size of ``[Gᵀ −J]``.

The object twist is ``[v; ω]`` at the object's ``origin`` in world coordinates
(planar ``[vx, vy, ωz]``); joint rates are in the order of J's columns.

Examples
--------
>>> from mobility.format import loads_model
>>> from mobility.grasp.matrices import grasp_matrices
>>> m = loads_model('''
... space: planar
... bodies: [ground, slider, {name: box, origin: [0, 0]}]
... object: box
... joints: [{name: s, type: P, bodies: [ground, slider], axis: [1, 0]}]
... contacts: [{name: c1, model: frictionless, bodies: [slider, box], point: [-1, 0], normal: [1, 0]}]
... ''')
>>> r = forward_velocity(grasp_matrices(m), [2.0])
>>> r.exists, r.unique, r.answer.round(12).tolist(), r.nullspace.shape[1]
(True, False, [2.0, 0.0, 0.0], 2)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mobility.errors import ArgumentError
from mobility.grasp.classes import embed_planar, terms, world_basis
from mobility.grasp.matrices import GraspMatrices, grasp_matrices
from mobility.linalg import null_space, numeric_rank
from mobility.tolerances import RTOL
from mobility.model import Model
from mobility.words import describe_twist

__all__ = ["VelocityResult", "forward_velocity", "inverse_velocity", "solve_grasp_velocity"]


@dataclass(frozen=True, eq=False)
class VelocityResult:
    """The answer of :func:`forward_velocity` or :func:`inverse_velocity`.

    Attributes
    ----------
    direction : ``"forward"`` (q̇ → twist) or ``"inverse"`` (twist → q̇)
    given, given_labels : the input and its components' names
    answer, answer_labels : the particular (minimum-norm least-squares)
        answer, world units, and its components' names
    exists : the contacts are kept exactly (``Gᵀ v = J q̇`` holds)
    unique : no other answer keeps them (the null space below is zero)
    residual : ‖Gᵀ v − J q̇‖ at the answer, world units
    mismatch : (m,) ``Gᵀ v − J q̇`` per contact component (labels
        ``component_labels``): which contacts would break, by how much
    nullspace : (n, k) basis of the answers' family: every
        ``answer + nullspace @ c`` is an answer as good as ``answer``
    words : the answer twist (forward) in words, or the family's words
    clear : the rank decisions were clear-cut
    """

    direction: str
    given: np.ndarray
    given_labels: tuple
    answer: np.ndarray
    answer_labels: tuple
    exists: bool
    unique: bool
    residual: float
    mismatch: np.ndarray
    component_labels: tuple
    nullspace: np.ndarray
    words: str
    nullspace_words: tuple
    clear: bool

    @property
    def key(self) -> str:
        """The CLI.md key of the answer: ``twist`` (forward) or ``qdot`` (inverse)."""
        return "twist" if self.direction == "forward" else "qdot"

    def family(self, coefficients) -> np.ndarray:
        """The answer ``answer + nullspace @ coefficients``."""
        return self.answer + self.nullspace @ np.asarray(coefficients, dtype=float)

    def to_dict(self) -> dict:
        given = "qdot" if self.direction == "forward" else "twist"
        return {
            self.key: self.answer.tolist(),
            "exists": bool(self.exists), "unique": bool(self.unique),
            "residual": float(self.residual),
            "direction": self.direction,
            "labels": list(self.answer_labels),
            "given": {given: self.given.tolist(), "labels": list(self.given_labels)},
            "particular": self.answer.tolist(),
            "nullspace": self.nullspace.T.tolist(),
            "family": "particular + any combination of the nullspace vectors",
            "mismatch": dict(zip(self.component_labels, self.mismatch.tolist())),
            "description": self.words,
            "nullspace_description": list(self.nullspace_words),
            "clear": bool(self.clear),
        }


def _as_matrices(grasp) -> GraspMatrices:
    if isinstance(grasp, GraspMatrices):
        return grasp
    if isinstance(grasp, Model):
        return grasp_matrices(grasp)
    gm = getattr(grasp, "matrices", None)   # a GraspResult
    if isinstance(gm, GraspMatrices):
        return gm
    raise TypeError(f"expected a Model, GraspMatrices or GraspResult, got {type(grasp).__name__}")


def _vector(x, n, place, labels) -> np.ndarray:
    try:
        v = np.asarray(x, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ArgumentError(place, f"{n} numbers", repr(x)) from None
    if v.size != n or not np.all(np.isfinite(v)):
        raise ArgumentError(place,
                         f"{n} finite number{'s' if n != 1 else ''} ({', '.join(labels)})",
                         f"{v.size} value{'s' if v.size != 1 else ''}: {', '.join(f'{a:g}' for a in v)}")
    return v


def _padded_rank(M: np.ndarray, scale: float, rtol: float):
    """numeric_rank of M judged against ``scale`` (the size of the whole
    equation), not M's own largest singular value: M padded block-diagonally
    with ``scale`` (which adds exactly one to the rank)."""
    m, n = M.shape
    P = np.zeros((m + 1, n + 1))
    P[:m, :n] = M
    P[m, n] = scale
    info = numeric_rank(P, rtol)
    return info.rank - 1, info.clear


def solve_grasp_velocity(A: np.ndarray, b: np.ndarray, given_norm: float, scale: float,
                         rtol: float = RTOL):
    """Solve ``A x = b`` (dimensionless) in general.

    Returns ``(x, exists, unique, N, clear)``: ``x`` the minimum-norm
    least-squares solution, ``exists`` whether ``b ∈ range(A)``: the rank of
    ``[A, b/given_norm]`` equals that of A, both judged against ``scale`` (the
    largest singular value of ``[Gᵀ −J]``, so that a hand Jacobian that is zero,
    or nearly, is not its own yardstick); ``unique`` whether N(A) = 0, ``N`` an
    orthonormal basis of N(A), ``clear`` whether the rank decisions were
    clear-cut.
    """
    m, n = A.shape
    info = numeric_rank(A, rtol)
    r = info.rank
    if n and m and r:
        U, s, Vt = np.linalg.svd(A, full_matrices=False)
        x = Vt[:r].T @ ((U[:, :r].T @ b) / s[:r])
    else:
        x = np.zeros(n)
    clear = info.clear
    if given_norm > 0 and m:
        with_b, clear_b = _padded_rank(np.column_stack([A, b / given_norm]), scale, rtol)
        without, clear_a = _padded_rank(A, scale, rtol)
        exists = with_b == without
        clear = clear and clear_a and clear_b
    else:
        exists = True   # zero rates keep every contact
    return x, exists, r == n, null_space(A, r), clear


def _scale(Gs: np.ndarray, Js: np.ndarray) -> float:
    """The size of the equation ``Gᵀ v = J q̇``: σ_max of ``[Gᵀ −J]`` (dimensionless)."""
    return float(np.linalg.norm(np.hstack([Gs.T, -Js]), 2))


def _family_words(gm: GraspMatrices, N, direction: str) -> tuple:
    if direction == "forward":
        return tuple(describe_twist(embed_planar(N[:, k]), at=gm.origin, point_names=gm.point_names, near=gm.near())
                     for k in range(N.shape[1]))
    return tuple(terms(N[:, k], gm.joint_labels) for k in range(N.shape[1]))


def _velocity(grasp, direction: str, given, rtol: float) -> VelocityResult:
    """Both directions: solve ``A x = B y`` for x given y, dimensionless, with
    (A, B) = (Gᵀ, J) forward (y = q̇, x = v) and (J, Gᵀ) inverse."""
    gm = _as_matrices(grasp)
    Gs, Js = gm.dimensionless()
    if direction == "forward":
        y = _vector(given, gm.n_q, "qdot", gm.joint_labels)
        A, B, y_scale, x_scale = Gs.T, Js, gm.rate_scale(), gm.twist_scale()
        in_labels, out_labels = gm.joint_labels, gm.twist_labels
    else:
        y = _vector(given, gm.d, "twist", gm.twist_labels)
        A, B, y_scale, x_scale = Js, Gs.T, gm.twist_scale(), gm.rate_scale()
        in_labels, out_labels = gm.twist_labels, gm.joint_labels
    y_s = y * y_scale
    x, exists, unique, N, clear = solve_grasp_velocity(A, B @ y_s, float(np.linalg.norm(y_s)),
                                                      _scale(Gs, Js), rtol)
    x = x / x_scale + 0.0
    N = world_basis(N, 1.0 / x_scale)
    v, q = (x, y) if direction == "forward" else (y, x)
    mismatch = gm.G.T @ v - gm.J @ q + 0.0
    if direction == "forward":
        words = describe_twist(embed_planar(v), at=gm.origin, point_names=gm.point_names, near=gm.near())
    else:
        words = terms(q, gm.joint_labels) if gm.n_q else "no joints"
    return VelocityResult(direction, y, in_labels, x, out_labels, exists, unique,
                          float(np.linalg.norm(mismatch)), mismatch, gm.component_labels, N,
                          words, _family_words(gm, N, direction), clear)


def forward_velocity(grasp, qdot, rtol: float = RTOL) -> VelocityResult:
    """Joint rates → object twist with every contact kept: ``Gᵀ v = J q̇``.

    Parameters
    ----------
    grasp : Model, GraspMatrices or GraspResult
    qdot : (n_q,) joint rates, in the order of ``grasp_matrices(model).joint_labels``
    rtol : relative tolerance of the rank decisions

    Returns
    -------
    VelocityResult
        ``answer`` the twist ``[v; ω]`` at the object's origin (planar
        ``[vx, vy, ωz]``); ``exists`` iff ``J q̇ ∈ range(Gᵀ)``, ``unique`` iff
        ``N(Gᵀ) = 0``, ``nullspace`` a basis of ``N(Gᵀ)``.

    Raises
    ------
    ArgumentError
        ``qdot`` of the wrong length or not finite (the error's ``parameter`` is
        ``"qdot"``; the command line reports it as ``--qdot``).
    """
    return _velocity(grasp, "forward", qdot, rtol)


def inverse_velocity(grasp, twist, rtol: float = RTOL) -> VelocityResult:
    """Object twist → joint rates with every contact kept: ``J q̇ = Gᵀ v``.

    Parameters
    ----------
    grasp : Model, GraspMatrices or GraspResult
    twist : (6,) ``[v; ω]`` at the object's origin, world coordinates
        (planar (3,) ``[vx, vy, ωz]``)
    rtol : relative tolerance of the rank decisions

    Returns
    -------
    VelocityResult
        ``answer`` the joint rates; ``exists`` iff ``Gᵀ v ∈ range(J)``,
        ``unique`` iff ``N(J) = 0``, ``nullspace`` a basis of ``N(J)``.

    Raises
    ------
    ArgumentError
        ``twist`` of the wrong length or not finite (``parameter`` ``"twist"``;
        ``--twist`` on the command line).
    """
    return _velocity(grasp, "inverse", twist, rtol)
