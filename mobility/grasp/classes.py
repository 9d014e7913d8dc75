"""The four grasp classes of Prattichizzo & Trinkle, each with a basis of its
subspace and what it means for this grasp in words.

==============  ===========  ====================================================
class           subspace     meaning
==============  ===========  ====================================================
redundant       N(J) ≠ 0     joint motions that move no contact (the hand moves,
                             the object and every contact stay still)
indeterminate   N(Gᵀ) ≠ 0    object motions that keep every contact with the hand
                             held still: the hand neither drives nor resists them
graspable       N(G) ≠ 0     internal forces: contact forces that squeeze the
                             object and exert no net wrench on it
defective       N(Jᵀ) ≠ 0    contact motions the hand cannot impart; contact
                             forces there load no joint (the hand's structure
                             bears them)
==============  ===========  ====================================================

Every rank decision is made by :func:`mobility.linalg.numeric_rank` on the
dimensionless G and J (:meth:`GraspMatrices.dimensionless`: lengths divided by
the characteristic length); the bases are returned in world units (twists at
the object's origin, forces and moments, joint rates in the joints' units).

References
----------
.. [PT] D. Prattichizzo, J. C. Trinkle, "Grasping", Springer Handbook of
   Robotics, 2008, §28.2.3 (Table 28.2: the four classes and their null spaces).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from mobility.grasp.matrices import GraspMatrices
from mobility.linalg import RTOL, RankInfo, null_space, numeric_rank
from mobility.words import format_number, describe_twist, describe_wrench

__all__ = ["GraspClass", "GraspClasses", "grasp_classes", "CLASSES", "MEANING", "SUBSPACE",
           "embed_planar", "readable_basis", "world_basis", "terms"]

CLASSES = ("redundant", "indeterminate", "graspable", "defective")
SUBSPACE = {"redundant": "N(J)", "indeterminate": "N(G^T)", "graspable": "N(G)",
            "defective": "N(J^T)"}
MEANING = {
    "redundant": "joint motions that move no contact point: the hand can move while the object "
                 "and every contact stay still",
    "indeterminate": "object motions that keep every contact while the hand is held still: the "
                     "hand can neither drive nor resist them",
    "graspable": "internal forces: contact forces that exert no net wrench on the object (a "
                 "squeeze the hand can hold without moving it)",
    "defective": "contact motions the hand cannot impart: contact forces along them load no "
                 "joint (the hand's structure bears them)",
}


@dataclass(frozen=True, eq=False)
class GraspClass:
    """One class: ``present`` when its subspace is not zero; ``basis`` a
    (n × k) matrix whose columns span it in world units, ``labels`` the n
    coordinates' names, ``words`` sentences on what the subspace means here
    (one a basis vector; for ``defective`` the components of the contacts
    no joint moves, the first basis vectors, share one sentence); ``rank`` the
    evidence of the rank decision on the dimensionless matrix."""

    name: str
    present: bool
    basis: np.ndarray
    labels: tuple
    words: tuple
    rank: RankInfo

    @property
    def dimension(self) -> int:
        return self.basis.shape[1]

    def to_dict(self) -> dict:
        gap = self.rank.gap
        return {"present": self.present, "subspace": SUBSPACE[self.name],
                "meaning": MEANING[self.name], "dimension": self.dimension,
                "labels": list(self.labels), "basis": self.basis.T.tolist(),
                "words": list(self.words),
                "rank": self.rank.rank, "gap": None if not np.isfinite(gap) else gap,
                "clear": self.rank.clear}


@dataclass(frozen=True, eq=False)
class GraspClasses:
    """The four classes of a grasp (:func:`grasp_classes`)."""

    redundant: GraspClass
    indeterminate: GraspClass
    graspable: GraspClass
    defective: GraspClass

    def __iter__(self):
        return iter((self.redundant, self.indeterminate, self.graspable, self.defective))

    def flags(self) -> dict:
        """The CLI.md ``classes``: the four booleans."""
        return {c.name: bool(c.present) for c in self}

    @property
    def clear(self) -> bool:
        return all(c.rank.clear for c in self)

    def to_dict(self) -> dict:
        return {c.name: c.to_dict() for c in self}


# -- helpers ---------------------------------------------------------------------------

def embed_planar(x) -> np.ndarray:
    """A planar twist [vx, vy, ωz] (wrench [fx, fy, mz]) as a 6-vector."""
    x = np.asarray(x, dtype=float)
    return np.array([x[0], x[1], 0.0, 0.0, 0.0, x[2]]) if x.size == 3 else x


def readable_basis(B: np.ndarray) -> np.ndarray:
    """The same subspace with a basis that reads well: k pivot coordinates
    (QR with column pivoting on Bᵀ) where the basis is the identity, so each
    vector involves as few coordinates as the subspace allows."""
    n, k = B.shape
    if k == 0:
        return B
    _, _, piv = scipy.linalg.qr(B.T, pivoting=True, mode="economic")
    P = piv[:k]
    out = B @ np.linalg.inv(B[P, :])
    out[np.abs(out) < 1e-12 * max(1.0, float(np.abs(out).max()))] = 0.0
    return out + 0.0


def world_basis(basis_s: np.ndarray, to_world: np.ndarray) -> np.ndarray:
    """A basis of a dimensionless subspace (columns) in world units
    (coordinates multiplied by ``to_world``), readable
    (:func:`readable_basis`), each vector's largest entry +1."""
    B = readable_basis(basis_s) * to_world[:, None] if basis_s.size else basis_s
    for k in range(B.shape[1]):
        i = int(np.argmax(np.abs(B[:, k])))
        B[:, k] /= B[i, k]
    return B + 0.0


def terms(vec, labels, digits=3) -> str:
    """``J1 = 1, J2 = -0.5`` for the nonzero entries."""
    big = float(np.abs(vec).max()) if vec.size else 0.0
    parts = [f"{lab} = {format_number(x, digits)}" for lab, x in zip(labels, vec)
             if abs(x) > 1e-9 * max(big, 1e-300)]
    return ", ".join(parts) if parts else "0"


def _words_redundant(gm: GraspMatrices, B) -> tuple:
    return tuple(f"the joint rates {terms(B[:, k], gm.joint_labels)} move no contact point: "
                 "the hand reconfigures while the object and every contact stay still"
                 for k in range(B.shape[1]))


def _words_indeterminate(gm: GraspMatrices, B) -> tuple:
    out = []
    for k in range(B.shape[1]):
        motion = describe_twist(embed_planar(B[:, k]), at=gm.origin, point_names=gm.point_names)
        out.append(f"the object can move by {motion} while the hand is held still and every "
                   f"contact is kept: the contacts neither drive nor resist it "
                   f"({terms(B[:, k], gm.twist_labels)})")
    return tuple(out)


def _pairwise_squeezes(gm: GraspMatrices, B) -> np.ndarray:
    """N(G) in the natural basis of pairwise squezes when they span it: for each
    pair of contacts, equal and opposite forces along the line through their
    points, pushing both (kept when both contacts transmit that force and it
    exerts no net wrench). Otherwise B unchanged."""
    k = B.shape[1]
    if k == 0 or gm.G.shape[0] != 6 or gm.frames.shape[1:] != (3, 3):
        return B
    cands = []
    for i in range(gm.n_c):
        for j in range(i + 1, gm.n_c):
            u = gm.points[j] - gm.points[i]
            nu = np.linalg.norm(u)
            if nu <= 1e-9 * max(gm.length, 1e-300):
                continue
            u = u / nu
            lam = np.zeros(len(gm.component_labels))
            ok = True
            for c, f in ((i, u), (j, -u)):
                local = gm.frames[c].T @ f  # components along n, t, o
                sl = np.flatnonzero(gm.component_of == c)
                names = [gm.component_labels[m].split(".")[-1] for m in sl]
                got = np.zeros(3)
                for m, name in zip(sl, names):
                    if name in ("n", "t", "o"):
                        idx = "nto".index(name)
                        lam[m] = local[idx]
                        got[idx] = local[idx]
                if np.linalg.norm(got - local) > 1e-9:
                    ok = False
            if ok and np.linalg.norm(gm.G @ lam) <= 1e-9 * max(1.0, np.abs(gm.G).max()):
                cands.append(lam)
    if len(cands) < k:
        return B
    pick: list = []
    for lam in cands:
        M = np.array(pick + [lam]).T
        if np.linalg.matrix_rank(M, tol=1e-9) == len(pick) + 1:
            pick.append(lam)
        if len(pick) == k:
            return np.array(pick).T
    return B


def _contact_columns(gm: GraspMatrices) -> list:
    """Per contact, the indices of its columns of G (``component_of`` is
    recomputed from H on every access: read it once)."""
    comp = gm.component_of
    return [np.flatnonzero(comp == i) for i in range(gm.n_c)]


def _words_graspable(gm: GraspMatrices, B) -> tuple:
    """Each internal force in words, contact by contact: whether the contact
    pushes or pulls (the sign of its normal component), the line of its force,
    and a soft finger's torsion as a torsion about its normal."""
    out = []
    columns = _contact_columns(gm)
    for k in range(B.shape[1]):
        lam = B[:, k]
        big = float(np.abs(lam).max())
        parts = []
        for i in range(gm.n_c):
            sl = columns[i]
            if not len(sl) or not np.any(np.abs(lam[sl]) > 1e-9 * big):
                continue
            names = [gm.component_labels[m].split(".")[-1] for m in sl]
            force = [m for m, nm in zip(sl, names) if nm in ("n", "t", "o")]
            torsion = [m for m, nm in zip(sl, names) if nm == "wn"]
            normal = [lam[m] for m, nm in zip(sl, names) if nm == "n"]
            verb = ("pushes" if normal and normal[0] > 1e-9 * big else
                    "pulls" if normal and normal[0] < -1e-9 * big else
                    "twists" if all(abs(lam[m]) <= 1e-9 * big for m in force) else "acts")
            words = []
            if any(abs(lam[m]) > 1e-9 * big for m in force):
                wrench = gm.G[:, force] @ lam[force]
                words.append(describe_wrench(embed_planar(wrench), at=gm.origin,
                                             point_names=gm.point_names))
            for m in torsion:
                if abs(lam[m]) > 1e-9 * big:
                    words.append(f"a torsion of {format_number(lam[m])} about its normal")
            parts.append(f"{gm.contacts[i]} {verb}: {' with '.join(words)}")
        out.append("; ".join(parts) + f" ({terms(lam, gm.component_labels)})")
    return tuple(out)


def _words_defective(gm: GraspMatrices, B, fixed: np.ndarray) -> tuple:
    """Sentences on N(Jᵀ): the components of the contacts no joint moves
    together (the first ``fixed.sum()`` basis vectors), then one a further vector."""
    out = []
    n_fixed = int(fixed.sum())
    if n_fixed:
        on = [f"{c} (on {h})" for c, h, still in zip(gm.contacts, gm.hands, gm.immobile) if still]
        out.append(f"no joint moves {', '.join(on)}: the hand cannot move "
                   f"{'them' if len(on) > 1 else 'it'} at all "
                   f"({', '.join(np.array(gm.component_labels)[fixed])}), and contact forces there "
                   "load no joint")
    columns = _contact_columns(gm)
    for k in range(n_fixed, B.shape[1]):
        mu = B[:, k]
        on = [c for c, sl in zip(gm.contacts, columns) if np.any(np.abs(mu[sl]) > 1e-9)]
        out.append(f"the hand cannot move {', '.join(on)} along {terms(mu, gm.component_labels)}: "
                   "contact forces along it load no joint, the hand's structure bears them")
    return tuple(out)


def _left_null_J(gm: GraspMatrices, Js: np.ndarray, rank: int, dc: np.ndarray):
    """N(Jᵀ) in world units, the components of the contacts no joint moves
    (:attr:`GraspMatrices.immobile`) first.

    Those rows of J are zero by construction, so N(Jᵀ) = span(their unit
    vectors) ⊕ (its part on the other components); the split needs no
    further rank decision (the dimensions are known)."""
    immobile = gm.immobile  # a property that recomputes: read it once
    fixed = np.array([immobile[i] for i in gm.component_of], dtype=bool)
    N = null_space(Js.T, rank)
    k_fixed = int(fixed.sum())
    rest = N[~fixed]
    k_rest = N.shape[1] - k_fixed
    B = np.zeros((len(fixed), N.shape[1]))
    B[np.flatnonzero(fixed), np.arange(k_fixed)] = 1.0
    if k_rest > 0:
        u, _, _ = np.linalg.svd(rest, full_matrices=False)
        B[np.ix_(~fixed, np.arange(k_fixed, N.shape[1]))] = world_basis(u[:, :k_rest], dc[~fixed])
    return B + 0.0, fixed


def grasp_classes(gm: GraspMatrices, rtol: float = RTOL) -> GraspClasses:
    """The four classes of a grasp (redundant, indeterminate, graspable,
    defective) with bases and words.

    Parameters
    ----------
    gm : GraspMatrices
    rtol : float
        Relative singular-value tolerance (:func:`mobility.linalg.numeric_rank`).

    Returns
    -------
    GraspClasses

    Examples
    --------
    >>> from mobility.format import loads_model
    >>> from mobility.grasp.matrices import grasp_matrices
    >>> m = loads_model('''
    ... bodies: [ground, ball]
    ... object: ball
    ... contacts:
    ...   - {name: c1, bodies: [ground, ball], point: [-1, 0, 0], normal: [1, 0, 0]}
    ...   - {name: c2, bodies: [ground, ball], point: [1, 0, 0], normal: [-1, 0, 0]}
    ... ''')
    >>> cl = grasp_classes(grasp_matrices(m))
    >>> cl.flags()
    {'redundant': False, 'indeterminate': True, 'graspable': True, 'defective': True}
    >>> print(cl.indeterminate.words[0].split(" while")[0])
    the object can move by rotation about the line through c1, c2 and the object's origin
    """
    Gs, Js = gm.dimensionless()
    dc = gm.component_scale()
    info_G = numeric_rank(Gs, rtol)
    info_J = numeric_rank(Js, rtol)
    # world units: q̇ = E⁻¹ q̇_s, v = Dv⁻¹ v_s, contact forces λ = Dc λ_s (see dimensionless())
    N_J = world_basis(null_space(Js, info_J.rank), 1.0 / gm.rate_scale())
    N_Gt = world_basis(null_space(Gs.T, info_G.rank), 1.0 / gm.twist_scale())
    N_G = _pairwise_squeezes(gm, world_basis(null_space(Gs, info_G.rank), dc))
    N_Jt, fixed = _left_null_J(gm, Js, info_J.rank, dc)
    return GraspClasses(
        redundant=GraspClass("redundant", N_J.shape[1] > 0, N_J, gm.joint_labels,
                             _words_redundant(gm, N_J), info_J),
        indeterminate=GraspClass("indeterminate", N_Gt.shape[1] > 0, N_Gt, gm.twist_labels,
                                 _words_indeterminate(gm, N_Gt), info_G),
        graspable=GraspClass("graspable", N_G.shape[1] > 0, N_G, gm.component_labels,
                             _words_graspable(gm, N_G), info_G),
        defective=GraspClass("defective", N_Jt.shape[1] > 0, N_Jt, gm.component_labels,
                             _words_defective(gm, N_Jt, fixed), info_J),
    )
