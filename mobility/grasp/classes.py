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

import itertools
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from mobility.grasp.blocks import block_singular_values
from mobility.grasp.matrices import GraspMatrices
from mobility.linalg import RankInfo, null_space, numeric_rank
from mobility.tolerances import RTOL
from mobility.words import NamedPoints, format_number, describe_twist, describe_wrench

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
    #: graspable: when the basis is pairwise squeezes, the two contacts of each
    #: (``to_dict`` key ``pairs``), else empty.
    pairs: tuple = ()

    @property
    def dimension(self) -> int:
        return self.basis.shape[1]

    def to_dict(self, limit: int | None = None, omitted: dict | None = None) -> dict:
        """The class's JSON; ``basis`` left out (its shape put in ``omitted``) when it
        holds more than ``limit`` numbers (``GraspResult.to_dict``)."""
        gap = self.rank.gap
        big = limit is not None and self.basis.size > limit
        d = {"present": self.present, "subspace": SUBSPACE[self.name],
             "meaning": MEANING[self.name], "dimension": self.dimension,
             "labels": list(self.labels), "basis": None if big else self.basis.T.tolist(),
             "words": list(self.words),
             "rank": self.rank.rank, "gap": None if not np.isfinite(gap) else gap,
             "clear": self.rank.clear}
        if big:
            del d["basis"]
            if omitted is not None:
                omitted[f"class_details.{self.name}.basis"] = [self.basis.shape[1], self.basis.shape[0]]
        if self.pairs:
            d["pairs"] = [list(p) for p in self.pairs]
        return d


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

    def to_dict(self, limit: int | None = None, omitted: dict | None = None) -> dict:
        return {c.name: c.to_dict(limit, omitted) for c in self}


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


def terms(vec, labels, digits=3, nonzero=None) -> str:
    """``J1 = 1, J2 = -0.5`` for the nonzero entries (``nonzero``: their indices,
    when the caller has them: the entries above 1e-9 of the largest)."""
    vec = np.asarray(vec, dtype=float)
    if nonzero is None:
        big = float(np.abs(vec).max()) if vec.size else 0.0
        nonzero = np.flatnonzero(np.abs(vec) > 1e-9 * max(big, 1e-300))
    parts = [f"{labels[i]} = {format_number(vec[i], digits)}" for i in nonzero]
    return ", ".join(parts) if parts else "0"


def _words_redundant(gm: GraspMatrices, B) -> tuple:
    return tuple(f"the joint rates {terms(B[:, k], gm.joint_labels)} move no contact point: "
                 "the hand reconfigures while the object and every contact stay still"
                 for k in range(B.shape[1]))


def _words_indeterminate(gm: GraspMatrices, B) -> tuple:
    out = []
    for k in range(B.shape[1]):
        motion = describe_twist(embed_planar(B[:, k]), at=gm.origin, point_names=gm.point_names, near=gm.near())
        out.append(f"the object can move by {motion} while the hand is held still and every "
                   f"contact is kept: the contacts neither drive nor resist it "
                   f"({terms(B[:, k], gm.twist_labels)})")
    return tuple(out)


#: Work budget (floating-point operations) of the search for pairwise squeezes: a
#: grasp whose pairs are mostly dependent (thousands of contacts, few of them
#: spanning) keeps the plain basis instead of searching for minutes.
SQUEEZE_FLOPS = 2e11
_SQUEEZE_TOL = 1e-9     # a candidate is independent when its residual exceeds this (world units)


def _squeeze_rows(gm: GraspMatrices):
    """Per contact i, the candidates (i, j > i) of :func:`_pairwise_squeezes` in file
    order, vectorised over j: yields ``(i, js, lam_i, lam_j)`` with ``lam_i`` (b × 3)
    the components along (n, t, o) at contact i (0 where it transmits none) and
    ``lam_j`` those at the contacts ``js``; only the pairs whose squeeze the
    contacts transmit and that exert no net wrench."""
    n = gm.n_c
    comp = gm.component_of
    suffix = [lab.split(".")[-1] for lab in gm.component_labels]
    col = np.full((n, 3), -1, dtype=int)        # G's column of (n, t, o) at each contact, or -1
    for m_, (c, nm) in enumerate(zip(comp, suffix)):
        if nm in ("n", "t", "o"):
            col[c, "nto".index(nm)] = m_
    kept = col >= 0
    Gc = np.where(kept[:, None, :], gm.G[:, np.maximum(col, 0)].transpose(1, 0, 2), 0.0)  # (n, 6, 3)
    R = gm.frames                                                                          # (n, 3, 3)
    pts = gm.points
    tiny = 1e-9 * max(gm.length, 1e-300)
    gmax = 1e-9 * max(1.0, float(np.abs(gm.G).max()) if gm.G.size else 1.0)
    for i in range(n - 1):
        js = np.arange(i + 1, n)
        u = pts[js] - pts[i]
        nu = np.linalg.norm(u, axis=1)
        far = nu > tiny
        js, u = js[far], u[far] / nu[far, None]
        loc_i = u @ R[i]                                   # Rᵢᵀ u, one row a pair
        loc_j = -np.einsum("bk,bkl->bl", u, R[js])         # Rⱼᵀ (−u)
        miss_i = np.linalg.norm(np.where(kept[i], 0.0, loc_i), axis=1)
        miss_j = np.linalg.norm(np.where(kept[js], 0.0, loc_j), axis=1)
        lam_i = np.where(kept[i], loc_i, 0.0)
        lam_j = np.where(kept[js], loc_j, 0.0)
        wrench = lam_i @ Gc[i].T + np.einsum("bij,bj->bi", Gc[js], lam_j)
        ok = (miss_i <= 1e-9) & (miss_j <= 1e-9) & (np.linalg.norm(wrench, axis=1) <= gmax)
        if np.any(ok):
            yield i, js[ok], lam_i[ok], lam_j[ok], col


#: Contacts whose pairs :func:`_pairwise_squeezes` searches before it checks that
#: the squeezes can span N(G) at all (a check over all n² pairs): contacts in general
#: position are done after the pairs of the first three.
_SQUEEZE_HEAD = 3


def _squeezes_checked(gm: GraspMatrices, k: int):
    """The rows of :func:`_squeeze_rows`, then ``None`` where they are found unable to
    span N(G) (dimension k): fewer than k pairs qualify, or a component some internal
    force loads is loaded by no squeeze (a frictionless contact's squeezes run only
    along its normal). The check needs every pair, so it is made only once the pairs
    of the first :data:`_SQUEEZE_HEAD` contacts have not sufficed; the search ends
    there the same either way, since squeezes that span N(G) pass it."""
    gen = _squeeze_rows(gm)
    head = list(itertools.islice(gen, _SQUEEZE_HEAD))
    yield from head
    rows = head + list(gen)
    m = gm.m
    covered = np.zeros(m, dtype=bool)
    count = 0
    for i, js, lam_i, lam_j, col in rows:
        ci, cj = col[i], col[js]
        for a in range(3):
            if ci[a] >= 0 and np.any(lam_i[:, a] != 0):
                covered[ci[a]] = True
            sel = (cj[:, a] >= 0) & (lam_j[:, a] != 0)
            covered[cj[sel, a]] = True
        count += len(js)
    # a component with |row of N(G)| > 0, i.e. e_l not in range(Gᵀ), that no squeeze
    # touches shows at once that they cannot span N(G)
    _, sv, vt = np.linalg.svd(gm.G, full_matrices=False)
    rg = int(np.sum(sv > 1e-9 * max(1.0, float(sv[0]) if sv.size else 0.0)))
    in_null = 1.0 - np.einsum("ij,ij->j", vt[:rg], vt[:rg]) > 1e-9
    if count < k or np.any(in_null & ~covered):
        yield None
        return
    yield from rows[len(head):]


def _pairwise_squeezes(gm: GraspMatrices, k: int) -> tuple[np.ndarray, list] | None:
    """N(G) (dimension k) in the natural basis of pairwise squeezes when they span
    it: for each pair of contacts, equal and opposite forces along the line through
    their points, pushing both (kept when both contacts transmit that force and it
    exerts no net wrench), with the pairs (contact indices); None otherwise.

    The pairs are taken greedily in file order ((c1, c2), (c1, c3), …, (c2, c3), …),
    each kept when it is independent of those kept before: its residual after the
    projection onto their span exceeds 1e-9 (the squeezes have unit forces). The
    search runs one contact's pairs at a time, as one block: the block is projected
    onto the kept squeezes' orthonormal basis (twice, for orthogonality), then one
    Householder QR of the residuals accepts every pair up to the first dependent one
    (its R diagonal is each pair's distance to the span of those before it), which is
    dropped, and the rest of the block is taken up again. It stops as soon as k are
    kept: for contacts in general position that is after the pairs of the first three
    contacts (the stars of c1, c2 and c3, a Henneberg construction of the complete
    framework), O(m·k·n) operations instead of a rank decision per pair.

    Hard fingers only (every contact transmitting n, t, o): the squeezes are the bars
    of the complete framework on the contact points, rigid exactly when the points
    span 3-D (Asimow & Roth 1978); coplanar or collinear points have internal forces
    out of the squeezes' span, so no search is made. Nor is one when fewer pairs
    than k qualify, or when a component some internal force loads is loaded by no
    squeeze (a frictionless contact with no contact on its normal line: checked once the
    first contacts' pairs have not sufficed, :func:`_squeezes_checked`); and a search
    past :data:`SQUEEZE_FLOPS` gives up (the plain basis then). The projection's first
    pass takes Qᵀ C from each squeeze's six nonzeros.
    """
    if k == 0 or gm.G.shape[0] != 6 or gm.frames.shape[1:] != (3, 3):
        return None
    m = gm.m
    suffix = [lab.split(".")[-1] for lab in gm.component_labels]
    forces = np.array([s in ("n", "t", "o") for s in suffix])
    # the squeezes live in the force components: they span at most N(G) ∩ {torsions = 0}
    Gf = gm.G[:, forces]
    if forces.sum() - (np.linalg.matrix_rank(Gf, tol=1e-9) if Gf.size else 0) < k:
        return None
    if forces.all() and len(suffix) == 3 * gm.n_c and gm.n_c >= 4:
        spread = np.linalg.svd(gm.points - gm.points.mean(axis=0), compute_uv=False)
        if spread[2] <= 1e-9 * max(1.0, spread[0]):
            return None
    rows = _squeezes_checked(gm, k)                 # small vectors, not m-long ones
    Q = np.zeros((m, k))
    r = 0
    picked = np.zeros((m, k))
    pairs: list = []
    flops = 0.0
    for row in rows:
        if row is None:                             # they cannot span N(G)
            return None
        i, js, lam_i, lam_j, col = row
        C = np.zeros((m, len(js)))                  # this contact's squeezes, one a column
        ci, cj = col[i], col[js]
        for a in range(3):
            if ci[a] >= 0:
                C[ci[a], :] = lam_i[:, a]
            sel = cj[:, a] >= 0
            C[cj[sel, a], np.flatnonzero(sel)] = lam_j[sel, a]
        Qr = Q[:, :r]
        # Qrᵀ C from C's six nonzeros a column (the pair's two contacts): O(r·b), not O(m·r·b)
        lam_iz = np.where(ci >= 0, lam_i, 0.0)
        lam_jz = np.where(cj >= 0, lam_j, 0.0)
        QtC = lam_iz @ Qr[np.maximum(ci, 0)] + np.einsum("ba,bar->br", lam_jz, Qr[np.maximum(cj, 0)])
        X = C - Qr @ QtC.T
        X = X - Qr @ (Qr.T @ X)                     # projected twice, for orthogonality
        flops += 4.0 * m * X.shape[1] * max(r, 1)
        # a pair already in the span of those kept stays there: drop all such at once
        live = np.flatnonzero(np.linalg.norm(X, axis=0) > _SQUEEZE_TOL)
        start = 0
        while start < len(live) and r < k:
            cols = live[start:]
            Qr = Q[:, :r]
            if start == 0:                          # the same projection as X's
                Y = X[:, cols]
            else:
                Y = C[:, cols]
                for _ in range(2):
                    Y = Y - Qr @ (Qr.T @ Y)
            q, rr = np.linalg.qr(Y)
            flops += 4.0 * m * Y.shape[1] * (r + Y.shape[1])
            diag = np.abs(np.diag(rr))
            bad = np.flatnonzero(diag <= _SQUEEZE_TOL)
            stop = int(bad[0]) if bad.size else Y.shape[1]
            take = min(stop, k - r)
            Q[:, r:r + take] = q[:, :take]
            picked[:, r:r + take] = C[:, cols[:take]]
            pairs += [(i, int(j)) for j in js[cols[:take]]]
            r += take
            start += take + (1 if take == stop else 0)
        if r == k:
            return picked, pairs
        if flops > SQUEEZE_FLOPS:
            return None
    return None


def _contact_columns(gm: GraspMatrices) -> list:
    """Per contact, the indices of its columns of G (``component_of`` is
    recomputed from H on every access: read it once)."""
    comp = gm.component_of                          # grouped by contact, in order
    edges = np.searchsorted(comp, np.arange(gm.n_c + 1))
    return [np.arange(edges[i], edges[i + 1]) for i in range(gm.n_c)]


def _words_graspable(gm: GraspMatrices, B) -> tuple:
    """Each internal force in words, contact by contact: whether the contact
    pushes or pulls (the sign of its normal component), the line of its force,
    and a soft finger's torsion as a torsion about its normal."""
    out = []
    columns = _contact_columns(gm)
    comp = gm.component_of
    # The named points, indexed once for the thousands of sentences of a big grasp.
    # describe_wrench judges a pitch against the named points' scale when given
    # NamedPoints but against 1 when given a mapping: only when the two agree is the
    # index passed (the same words either way).
    named = NamedPoints(gm.point_names)
    where = named if named.scale == 1.0 else gm.point_names
    labels = gm.component_labels
    per_contact = []                                  # (force, torsion, normal) columns, read once
    for sl in columns:
        names = [labels[m].split(".")[-1] for m in sl]
        per_contact.append(([m for m, nm in zip(sl, names) if nm in ("n", "t", "o")],
                            [m for m, nm in zip(sl, names) if nm == "wn"],
                            [m for m, nm in zip(sl, names) if nm == "n"]))
    absB = np.abs(B)
    bigs = absB.max(axis=0) if B.size else np.zeros(B.shape[1])
    loaded = absB > 1e-9 * np.maximum(bigs, 1e-300)  # each vector's nonzero entries, at once
    for k in range(B.shape[1]):
        lam = B[:, k]
        big = float(bigs[k])
        parts = []
        nz = np.flatnonzero(loaded[:, k])
        lv = dict(zip(nz.tolist(), lam[nz].tolist()))  # its nonzero entries (the rest are below 1e-9·big)
        for i in sorted(set(comp[nz].tolist())):    # the contacts it loads, in order
            force, torsion, normal_col = per_contact[i]
            normal = [lv.get(m, float(lam[m])) for m in normal_col]
            verb = ("pushes" if normal and normal[0] > 1e-9 * big else
                    "pulls" if normal and normal[0] < -1e-9 * big else
                    "twists" if not any(m in lv for m in force) else "acts")
            words = []
            if any(m in lv for m in force):
                wrench = gm.G[:, force] @ lam[force]
                words.append(describe_wrench(embed_planar(wrench), at=gm.origin, point_names=where))
            for m in torsion:
                if m in lv:
                    words.append(f"a torsion of {format_number(lam[m])} about its normal")
            parts.append(f"{gm.contacts[i]} {verb}: {' with '.join(words)}")
        out.append("; ".join(parts) + f" ({terms(lam, labels, nonzero=nz)})")
    return tuple(out)


def _words_defective(gm: GraspMatrices, B, fixed: np.ndarray) -> tuple:
    """Sentences on N(Jᵀ): the components of the contacts no joint moves
    together (the first ``fixed.sum()`` basis vectors), then one a further vector."""
    out = []
    n_fixed = int(fixed.sum())
    if n_fixed:
        on = [f"{c} (on {h})" for c, h, still in zip(gm.contacts, gm.hands, gm.immobile) if still]
        several = len(on) > 1
        labels = list(np.array(gm.component_labels)[fixed])
        if len(on) > 6:          # many: grouped by the hand body they are on
            groups: dict = {}
            for c, h, still in zip(gm.contacts, gm.hands, gm.immobile):
                if still:
                    groups.setdefault(h, []).append(c)
            on = [f"{', '.join(cs[:3])}, …, {cs[-1]} ({len(cs)} contacts on {h})" if len(cs) > 6 else
                  f"{', '.join(cs)} (on {h})" for h, cs in groups.items()]
            labels = labels[:3] + ["…", labels[-1]]
        out.append(f"no joint moves {', '.join(on)}: the hand cannot move "
                   f"{'them' if several else 'it'} at all "
                   f"({', '.join(labels)}), and contact forces there "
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


def _rank_J(Js: np.ndarray, rtol: float) -> RankInfo:
    """:func:`numeric_rank` of J, from its finger blocks' singular values
    (:func:`~mobility.grasp.blocks.block_singular_values`: linear in the fingers)
    when they give full rank min(m, n): then there is no σ_{r+1}, and the rank, gap
    (infinite) and doubt are the dense SVD's; otherwise from the dense SVD."""
    s = block_singular_values(Js)
    if s is not None:
        info = numeric_rank(Js, rtol, svd=s)
        if info.rank == min(Js.shape):
            return info
    return numeric_rank(Js, rtol)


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
    the object can move by rotation about the line through c1, c2 and the object's centre
    """
    Gs, Js = gm.dimensionless()
    dc = gm.component_scale()
    info_G = numeric_rank(Gs, rtol)
    info_J = _rank_J(Js, rtol)
    # world units: q̇ = E⁻¹ q̇_s, v = Dv⁻¹ v_s, contact forces λ = Dc λ_s (see dimensionless())
    N_J = world_basis(null_space(Js, info_J.rank), 1.0 / gm.rate_scale())
    N_Gt = world_basis(null_space(Gs.T, info_G.rank), 1.0 / gm.twist_scale())
    k_G = Gs.shape[1] - info_G.rank
    squeezes = _pairwise_squeezes(gm, k_G)
    N_G, pairs = squeezes if squeezes is not None else (world_basis(null_space(Gs, info_G.rank), dc), [])
    N_Jt, fixed = _left_null_J(gm, Js, info_J.rank, dc)
    return GraspClasses(
        redundant=GraspClass("redundant", N_J.shape[1] > 0, N_J, gm.joint_labels,
                             _words_redundant(gm, N_J), info_J),
        indeterminate=GraspClass("indeterminate", N_Gt.shape[1] > 0, N_Gt, gm.twist_labels,
                                 _words_indeterminate(gm, N_Gt), info_G),
        graspable=GraspClass("graspable", N_G.shape[1] > 0, N_G, gm.component_labels,
                             _words_graspable(gm, N_G), info_G,
                             tuple((gm.contacts[i], gm.contacts[j]) for i, j in pairs)),
        defective=GraspClass("defective", N_Jt.shape[1] > 0, N_Jt, gm.component_labels,
                             _words_defective(gm, N_Jt, fixed), info_J),
    )
