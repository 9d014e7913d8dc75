"""Contact detection between posed shapes: points, normals, patches.

For each pair of bodies (A, B) the result is a list of :class:`DetectedContact`:
every corner of every contact region, with the region's unit normal directed from
A **into B** (B = the contact's second body, the object), its depth and its
contact frame.

How (see docs/geometry.md):

1. **Reject** with fcl (through :mod:`.fcl_adapter`): bodies further apart than
   ``tol + margin`` have no contact.
2. **Normal.** Candidate directions — fcl's (oriented) contact normals and
   nearest-point direction, the centre direction, every flat face normal of A and
   of B, and cross products of their straight edges — are scored by the exact gap
   ``g(n) = min_B n·x − max_A n·x`` from the shapes' own support functions. For
   convex bodies ``max_n g(n)`` is the signed distance (positive gap, negative
   penetration depth) and its maximiser the contact normal. A candidate reaching
   fcl's distance is optimal; otherwise the best ones are refined (fcl distance
   with B pulled apart along them, a pattern search on the exact ``g``, straight
   edge directions projected out), a step kept only when ``g`` increases. Flat
   and edge contacts thus get exact normals, curved ones ~1e-8 rad.
3. **Contact** iff the best gap ≤ ``tol`` (absolute: ``tol × scale``).
4. **Patch.** The support features of A along n and of B along −n (vertices within
   ``tol + depth`` of the support plane; circles sampled with ``circle_points``)
   are projected on the contact plane, their convex hulls intersected, and the
   intersection's corners lifted to the mid-plane between the two surfaces
   (:func:`.patches.contact_patch`, on the 2-D sets of :mod:`.polygons`).

Non-convex meshes are handled triangle by triangle (each triangle is convex);
regions with the same normal and plane are merged into one patch (their convex
hull: for a common normal the contact wrenches of the hull's corners span and
generate the same set as those of all the points; :func:`.patches.merge_regions`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Hashable, Iterable, Mapping, Sequence

import numpy as np

from mobility.screws import complete_frame, complete_frame_2d

from .fcl_adapter import FclScene
from .patches import Region, contact_patch, in_normal_cone, merge_regions
from .poses import Pose
from .compound import Compound, shape_aabb
from .shapes import MeshBody, Piece, Shape, SpherePiece, world_piece

__all__ = [
    "DEFAULT_TOL",
    "CIRCLE_POINTS",
    "DetectedContact",
    "PlanarContact",
    "ContactScene",
    "detect_contacts",
    "detect_all",
    "scene_scale",
    "to_planar",
]

#: Default contact tolerance, relative to the scene's characteristic length.
DEFAULT_TOL = 1e-6
#: Points sampled on a circular rim (cylinder caps) for patches.
CIRCLE_POINTS = 16
#: Pre-filter slack for fcl's distance error (relative to the scene scale).
_MARGIN = 1e-4
#: How far B is pulled apart (relative) to measure a normal with fcl.
_SHIFT = 1e-3


# --------------------------------------------------------------------------- results

@dataclass(frozen=True, eq=False)
class _Found:
    """The fields of a detected contact, spatial or planar."""

    point: np.ndarray
    normal: np.ndarray
    depth: float
    frame: np.ndarray
    bodies: tuple[Hashable, Hashable] | None = None
    region: int = 0
    kind: str = "point"


@dataclass(frozen=True, eq=False)
class DetectedContact(_Found):
    """One detected contact point.

    point : (3,) on the mid-plane between the two surfaces.
    normal : (3,) unit, directed from body A into body B (the object).
    depth : ≥ 0 penetration; negative = a gap (within tol).
    frame : (3, 3), columns n, t, o (:func:`complete_frame`).
    bodies : the pair's names (A, B), when known.
    region : index of the contact region within the pair; the points of one region
        share normal and depth and are the corners of its patch.
    kind : ``point`` (1 corner), ``line`` (2: a line contact's end points) or
        ``patch`` (≥ 3: a polygon's corners, counter-clockwise about n).
    """


@dataclass(frozen=True, eq=False)
class PlanarContact(_Found):
    """A detected contact of a planar scene: 2-D point, normal and frame ``[n t]``
    (the fields of :class:`DetectedContact`, in the plane)."""


def _unit(v) -> np.ndarray | None:
    v = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-300 and math.isfinite(n) else None


# --------------------------------------------------------------------------- the scene

def scene_scale(bodies: Mapping[Hashable, tuple[Shape, Pose]]) -> float:
    """Characteristic length: half the diagonal of all bodies' world bounding box (1 if 0)."""
    los, his = [], []
    for shape, pose in bodies.values():
        lo, hi = shape_aabb(shape, pose)
        los.append(lo)
        his.append(hi)
    if not los:
        return 1.0
    L = float(np.linalg.norm(np.max(his, axis=0) - np.min(los, axis=0))) / 2
    return L if L > 0 and math.isfinite(L) else 1.0


@dataclass(frozen=True)
class Part:
    """The key of element ``index`` of a compound body ``body`` in a scene."""

    body: Hashable
    index: int

    def __repr__(self) -> str:
        return f"{self.body!r}[{self.index}]"


class ContactScene:
    """Bodies with shapes and poses, ready for contact queries.

    Builds each body's fcl object once (on first use) and its exact world
    geometry once; reuse one scene for all the contacts of a file.

    Parameters
    ----------
    bodies : mapping name -> (Shape, Pose)
    tol : contact tolerance relative to ``scale`` (bodies closer than
        ``tol * scale`` touch).
    scale : characteristic length; default :func:`scene_scale` of the bodies.
    circle_points : samples on a circular rim (cylinder caps) for patches.
    """

    def __init__(
        self,
        bodies: Mapping[Hashable, tuple[Shape, Pose]],
        *,
        tol: float = DEFAULT_TOL,
        scale: float | None = None,
        circle_points: int = CIRCLE_POINTS,
    ):
        if not (tol >= 0 and math.isfinite(tol)):
            raise ValueError(f"tol must be a finite number >= 0, got {tol!r}")
        # every element a key of its own: a compound body's shapes are Part(body, k)
        # (docs/geometry.md, compounds); ``parts`` maps each body to its keys
        self.bodies: dict[Hashable, tuple[Shape, Pose]] = {}
        self.parts: dict[Hashable, list] = {}
        self.compounds: dict[Hashable, Compound] = {}
        for name, (shape, pose) in bodies.items():
            if isinstance(shape, Compound):
                self.compounds[name] = shape
                self.parts[name] = [Part(name, k) for k in range(len(shape.parts))]
                for key, (s, local) in zip(self.parts[name], shape.parts):
                    self.bodies[key] = (s, pose.compose(local))
            else:
                self.parts[name] = [name]
                self.bodies[name] = (shape, pose)
        self.scale = float(scale) if scale is not None else scene_scale(self.bodies)
        if not (self.scale > 0 and math.isfinite(self.scale)):
            raise ValueError(f"scale must be positive, got {scale!r}")
        self.tol = float(tol)
        self.tol_abs = self.tol * self.scale
        self.margin = _MARGIN * self.scale
        self.shift = _SHIFT * self.scale
        self.circle_points = int(circle_points)
        self.fcl = FclScene(unit=self.scale)
        for name, (shape, pose) in self.bodies.items():
            self.fcl.add(name, shape, pose)
        self._pieces: dict[Hashable, Piece | MeshBody] = {}
        self._boxes: dict[Hashable, tuple[np.ndarray, np.ndarray]] = {}

    # ------------------------------------------------------------------ pieces
    def piece(self, name: Hashable) -> Piece | MeshBody:
        p = self._pieces.get(name)
        if p is None:
            shape, pose = self.bodies[name]
            p = world_piece(shape, pose, circle_points=self.circle_points)
            self._pieces[name] = p
        return p

    def aabb(self, name: Hashable) -> tuple[np.ndarray, np.ndarray]:
        """World bounds of a body (of all its elements)."""
        boxes = [self.piece(k).aabb() for k in self.parts.get(name, [name])]
        if len(boxes) == 1:
            return boxes[0]
        return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)

    def boxes(self, keys: Sequence) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Oriented boxes holding the given elements (keys of :attr:`bodies`, as
        :attr:`parts` lists them) at their current poses: each element's own
        bounding box in its frame, posed. Centres (k, 3), axes (k, 3, 3: the
        columns) and half extents (k, 3). The separation of two boxes' projections
        on any axis bounds the signed gap of their elements from below, apart or
        overlapping (a translation along that axis by the projections' overlap
        separates them): a broad phase before :meth:`gap_elements`."""
        C, R, E = np.empty((len(keys), 3)), np.empty((len(keys), 3, 3)), np.empty((len(keys), 3))
        for i, k in enumerate(keys):
            local = self._boxes.get(k)
            shape, pose = self.bodies[k]
            if local is None:
                lo, hi = shape_aabb(shape, Pose.identity())
                local = self._boxes[k] = ((lo + hi) / 2, (hi - lo) / 2)
            C[i], R[i], E[i] = pose.apply(local[0]), pose.R, local[1]
        return C, R, E

    def move(self, name: Hashable, pose: Pose) -> None:
        """Give a body a new pose (its fcl geometry is kept, its exact geometry
        rebuilt when next needed); the scene's scale and tolerance stay. A
        compound's elements keep their poses on the body."""
        compound = self.compounds.get(name)
        if compound is None:
            self._move(name, pose)
            return
        for key, (_, local) in zip(self.parts[name], compound.parts):
            self._move(key, pose.compose(local))

    def _move(self, key: Hashable, pose: Pose) -> None:
        shape, _ = self.bodies[key]
        self.bodies[key] = (shape, pose)
        self._pieces.pop(key, None)
        self.fcl.move(key, pose)

    def _element_pairs(self, a: Hashable, b: Hashable) -> list:
        for k in (a, b):
            if k not in self.parts:
                raise KeyError(f"body {k!r} has no shape in this scene")
        return [(ka, kb) for ka in self.parts[a] for kb in self.parts[b]]

    def gap(self, a: Hashable, b: Hashable) -> float:
        """The signed gap between two bodies (:meth:`gap_elements`; compounds: the
        smallest over their elements)."""
        return min(self.gap_elements(ka, kb) for ka, kb in self._element_pairs(a, b))

    def gap_elements(self, a: Hashable, b: Hashable) -> float:
        """The signed gap between two bodies: their distance when apart, minus the
        penetration depth when they overlap (convex pieces: the exact maximum of
        the support gap over directions, as in :meth:`detect`; a mesh: the
        smallest over its triangles near the other body). Far apart (beyond the
        tolerance and fcl's margin) it is fcl's distance."""
        A, B = self.piece(a), self.piece(b)
        sep = self.fcl.separation(a, b)
        if not sep.overlap and sep.distance > self.tol_abs + self.margin:
            return float(sep.distance)
        if not isinstance(A, MeshBody) and not isinstance(B, MeshBody):
            return self._normal_gap(a, b, A, B, sep)[1]
        pad = self.tol_abs + self.margin
        gaps = []
        if isinstance(A, MeshBody) and isinstance(B, MeshBody):
            loB, hiB = B.aabb()
            for ta in A.triangles_near(loB - pad, hiB + pad):  # against the whole mesh B (fcl)
                gaps.append(self.gap_pieces((a, int(ta)), b, A.triangle(int(ta)), None))
        elif isinstance(A, MeshBody):
            lo, hi = B.aabb()
            for t in A.triangles_near(lo - pad, hi + pad):
                gaps.append(self.gap_pieces((a, int(t)), b, A.triangle(int(t)), B))
        elif isinstance(B, MeshBody):
            lo, hi = A.aabb()
            for t in B.triangles_near(lo - pad, hi + pad):
                gaps.append(self.gap_pieces(a, (b, int(t)), A, B.triangle(int(t))))
        return min(gaps) if gaps else float(sep.distance)

    def gap_pieces(self, ka, kb, A, B) -> float:
        """Signed gap of two convex pieces (``B`` None: a mesh body, by fcl's distance)."""
        sep = self.fcl.separation(ka, kb)
        if B is None or (not sep.overlap and sep.distance > self.tol_abs + self.margin):
            return float(sep.distance) if not sep.overlap or B is None else 0.0
        return self._normal_gap(ka, kb, A, B, sep)[1]

    # ------------------------------------------------------------------ queries
    def detect(self, a: Hashable, b: Hashable) -> list[DetectedContact]:
        """Contacts between bodies ``a`` and ``b``; normals from a into b. A
        compound's elements are each tested, their regions merged where they share
        a plane and a normal (:func:`.patches.merge_regions`: the boxes of one link
        lying on one face are one patch) and the contacts named on the body."""
        if a == b:
            raise ValueError(f"a body cannot touch itself: {a!r}")
        pairs = self._element_pairs(a, b)
        regions = [r for ka, kb in pairs for r in self._regions(ka, kb)]
        if len(pairs) > 1:
            regions = merge_regions(regions, self.tol_abs, self.scale)
        out = []
        for i, r in enumerate(regions):
            kind = "point" if len(r.points) == 1 else "line" if len(r.points) == 2 else "patch"
            F = complete_frame(r.normal)
            F.setflags(write=False)
            n = F[:, 0].copy()
            n.setflags(write=False)
            for p in r.points:
                p = np.array(p, dtype=float)
                p.setflags(write=False)
                out.append(DetectedContact(p, n, float(-r.gap), F, (a, b), i, kind))
        return out

    def _regions(self, a: Hashable, b: Hashable) -> list[Region]:
        """The contact regions of two elements (one shape each)."""
        A, B = self.piece(a), self.piece(b)
        if isinstance(A, MeshBody) or isinstance(B, MeshBody):
            return self._mesh_regions(a, b, A, B)
        r = self._convex_region(a, b, A, B)
        return [] if r is None else [r]

    def distance(self, a: Hashable, b: Hashable) -> float:
        """fcl's distance between two bodies (0 when they touch or overlap): for
        messages such as "contacts[2]: expected touching shapes, found a gap of 0.013"."""
        return min(self.fcl.separation(ka, kb).distance for ka, kb in self._element_pairs(a, b))

    def candidate_pairs(self) -> list[tuple[Hashable, Hashable]]:
        """Pairs whose bounding boxes, inflated by ``tol + margin``, overlap (fcl broadphase)."""
        names = list(self.parts)
        return self.fcl.broadphase_pairs(names, [self.aabb(n) for n in names], self.tol_abs + self.margin)

    def detect_all(
        self, pairs: Iterable[tuple[Hashable, Hashable]] | None = None
    ) -> dict[tuple[Hashable, Hashable], list[DetectedContact]]:
        """Contacts of the given pairs (every pair listed, possibly with ``[]``), or,
        with ``pairs=None``, of every touching pair found through the broadphase."""
        if pairs is None:
            found = {}
            for a, b in self.candidate_pairs():
                cs = self.detect(a, b)
                if cs:
                    found[(a, b)] = cs
            return found
        return {(a, b): self.detect(a, b) for a, b in pairs}

    # ------------------------------------------------------------------ internals
    def _gaps(self, A: Piece, B: Piece, D: np.ndarray) -> np.ndarray:
        return -(A.heights(D) + B.heights(-D))

    def _best_normal(self, ka, kb, A: Piece, B: Piece, hints: list, exact: list, upper: float) -> tuple[np.ndarray, float]:
        """The candidate direction with the largest exact gap, refined.

        ``exact`` hints (analytic closest points), face normals and edge crosses
        are exact directions; ``hints`` (fcl's) are approximate. ``upper`` bounds
        the true maximum gap (fcl's distance, 0 on overlap): a candidate reaching
        it is optimal. Otherwise the best candidate and the best fcl hint are
        refined — fcl measurements with B pulled apart, edge directions projected
        out, a pattern search on the exact gap — and the better result is kept.
        """
        approx = [u for u in (_unit(h) for h in hints) if u is not None]
        exact_d = [u for u in (_unit(h) for h in exact) if u is not None]
        ref = (exact_d + approx + [np.array([0.0, 0.0, 1.0])])[0]
        cand = [np.array(approx).reshape(-1, 3), np.array(exact_d).reshape(-1, 3), A.face_normals(), -B.face_normals()]
        eA, eB = A.edge_dirs(ref), B.edge_dirs(-ref)
        if len(eA) and len(eB):
            X = np.cross(eA[:, None, :], eB[None, :, :]).reshape(-1, 3)
            ln = np.linalg.norm(X, axis=1)
            X = X[ln > 1e-9] / ln[ln > 1e-9, None]
            cand += [X, -X]
        D = np.vstack(cand)
        G = self._gaps(A, B, D)
        i = int(np.argmax(G))
        k = len(approx)
        rounding = 1e-12 * self.scale
        if i < k and len(D) > k:  # an exact direction as good (up to rounding) wins
            j = k + int(np.argmax(G[k:]))
            if G[j] >= G[i] - rounding:
                i = j
        if i >= k and G[i] >= upper - rounding:
            return D[i], float(G[i])
        starts = [i] + ([int(np.argmax(G[:k]))] if 0 < k and int(np.argmax(G[:k])) != i else [])
        E = np.vstack([eA.reshape(-1, 3), eB.reshape(-1, 3)])
        results = [self._refine(ka, kb, A, B, D[s], float(G[s]), E) for s in starts]
        return max(results, key=lambda r: r[1])

    def _refine(self, ka, kb, A, B, best, gbest, E):
        thresh = 1e-14 * self.scale
        # pull B apart along the direction and let fcl measure the normal there
        for _ in range(3):
            s = self.shift + max(0.0, -gbest)
            sep = self.fcl.separation(ka, kb, shift_b=s * best)
            if sep.point_a is None:
                break
            v = _unit(sep.point_b - sep.point_a)
            if v is None:
                break
            gv = float(self._gaps(A, B, v[None, :])[0])
            if gv > gbest + thresh:
                best, gbest = v, gv
            else:
                break
        best, gbest = self._project_edges(A, B, best, gbest, E)
        best, gbest = self._polish(A, B, best, gbest, E)
        best, gbest = self._project_edges(A, B, best, gbest, E)
        return best, gbest

    def _project_edges(self, A, B, n, g, E):
        """A line contact along a straight edge or ruling e has its normal ⟂ e:
        try n with each edge direction projected out (exact for parallel axes)."""
        if len(E) == 0:
            return n, g
        X = n - (E @ n)[:, None] * E
        ln = np.linalg.norm(X, axis=1)
        X = X[ln > 1e-12] / ln[ln > 1e-12, None]
        if len(X):
            G = self._gaps(A, B, X)
            i = int(np.argmax(G))
            if G[i] > g + 1e-14 * self.scale:
                return X[i], float(G[i])
        return n, g

    def _polish(self, A: Piece, B: Piece, n: np.ndarray, g: float, E: np.ndarray) -> tuple[np.ndarray, float]:
        """Pattern search for the maximum of the exact gap around n (curved contacts).

        Moves: the tangent-plane axes and diagonals, and rotations about each edge
        direction (along the kink of a line contact, where g is smooth)."""
        F = complete_frame(n)
        t, o = F[:, 1], F[:, 2]
        c = math.sqrt(0.5)
        W = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [c, c], [c, -c], [-c, c], [-c, -c]])
        W3 = W[:, :1] * t + W[:, 1:] * o
        if len(E):
            R = np.cross(E, n)
            ln = np.linalg.norm(R, axis=1)
            R = R[ln > 1e-9] / ln[ln > 1e-9, None]
            W3 = np.vstack([W3, R, -R])
        step = 1e-2
        for _ in range(200):
            if step < 1e-11:
                break
            C = n + step * W3
            C /= np.linalg.norm(C, axis=1)[:, None]
            G = self._gaps(A, B, C)
            i = int(np.argmax(G))
            if G[i] > g:
                n, g = C[i], float(G[i])
            else:
                step *= 0.5
        return n, g

    def _convex_region(self, ka, kb, A: Piece, B: Piece) -> Region | None:
        sep = self.fcl.separation(ka, kb)
        if not sep.overlap and sep.distance > self.tol_abs + self.margin:
            return None
        n, g = self._normal_gap(ka, kb, A, B, sep)
        if g > self.tol_abs:
            return None
        return Region(n, g, contact_patch(A, B, n, g, self.tol_abs, self.scale))

    def _normal_gap(self, ka, kb, A: Piece, B: Piece, sep) -> tuple[np.ndarray, float]:
        """The contact normal and the exact signed gap of two convex pieces near each other."""
        hints = []
        if sep.point_a is not None:
            hints.append(sep.point_b - sep.point_a)
        if sep.overlap:
            hints += [c.normal for c in self.fcl.collide(ka, kb, max_contacts=4)]
        # a sphere against a body with an analytic closest point: the exact normal
        exact = []
        if isinstance(A, SpherePiece):
            q = B.closest_point(A.center)
            if q is not None:
                exact.append(q - A.center)
        if isinstance(B, SpherePiece):
            q = A.closest_point(B.center)
            if q is not None:
                exact.append(B.center - q)
        hints.append(B.center - A.center)
        upper = 0.0 if sep.overlap else sep.distance
        return self._best_normal(ka, kb, A, B, hints, exact, upper)

    def _mesh_regions(self, a, b, A, B) -> list[Region]:
        sep = self.fcl.separation(a, b)
        if not sep.overlap and sep.distance > self.tol_abs + self.margin:
            return []
        pad = self.tol_abs + self.margin
        regions: list[Region] = []
        if isinstance(A, MeshBody) and isinstance(B, MeshBody):
            loB, hiB = B.aabb()
            loA, hiA = A.aabb()
            ia = A.triangles_near(loB - pad, hiB + pad)
            ib = B.triangles_near(loA - pad, hiA + pad)
            pairs = []
            step = max(1, 200_000 // max(1, len(ib)))  # bound the overlap matrix's memory
            for c0 in range(0, len(ia), step):
                ic = ia[c0:c0 + step]
                ok = np.all(A.hi[ic][:, None, :] >= B.lo[ib][None, :, :] - pad, axis=2) & np.all(
                    A.lo[ic][:, None, :] <= B.hi[ib][None, :, :] + pad, axis=2
                )
                pairs += [(int(ic[i]), int(ib[j])) for i, j in zip(*np.nonzero(ok))]
            if pairs:
                for ta, tb in pairs:
                    TA, TB = A.triangle(ta), B.triangle(tb)
                    r = self._convex_region((a, ta), (b, tb), TA, TB)
                    if r is not None and in_normal_cone(r, ta, A, +1, self.tol_abs) and in_normal_cone(
                        r, tb, B, -1, self.tol_abs
                    ):
                        regions.append(r)
        elif isinstance(A, MeshBody):
            lo, hi = B.aabb()
            for t in A.triangles_near(lo - pad, hi + pad):
                TA = A.triangle(int(t))
                r = self._convex_region((a, int(t)), b, TA, B)
                if r is not None and in_normal_cone(r, int(t), A, +1, self.tol_abs):
                    regions.append(r)
        else:
            lo, hi = A.aabb()
            for t in B.triangles_near(lo - pad, hi + pad):
                TB = B.triangle(int(t))
                r = self._convex_region(a, (b, int(t)), A, TB)
                if r is not None and in_normal_cone(r, int(t), B, -1, self.tol_abs):
                    regions.append(r)
        return merge_regions(regions, self.tol_abs, self.scale)

# --------------------------------------------------------------------------- functions

def detect_contacts(
    shape_a: Shape,
    pose_a: Pose,
    shape_b: Shape,
    pose_b: Pose,
    *,
    tol: float = DEFAULT_TOL,
    scale: float | None = None,
    circle_points: int = CIRCLE_POINTS,
) -> list[DetectedContact]:
    """Contacts between two posed shapes; normals from A into B.

    ``tol`` is relative to ``scale`` (default: half the diagonal of the pair's
    bounding box); see :class:`ContactScene`.
    """
    scene = ContactScene({"A": (shape_a, pose_a), "B": (shape_b, pose_b)}, tol=tol, scale=scale,
                         circle_points=circle_points)
    return [DetectedContact(c.point, c.normal, c.depth, c.frame, None, c.region, c.kind)
            for c in scene.detect("A", "B")]


def detect_all(
    bodies: Mapping[Hashable, tuple[Shape, Pose]],
    pairs: Sequence[tuple[Hashable, Hashable]] | None = None,
    tol: float = DEFAULT_TOL,
    *,
    scale: float | None = None,
    circle_points: int = CIRCLE_POINTS,
) -> dict[tuple[Hashable, Hashable], list[DetectedContact]]:
    """Contacts of a scene: ``{(a, b): [DetectedContact, ...]}``.

    With ``pairs`` every listed pair is a key (its list may be empty); with
    ``pairs=None`` the broadphase finds candidates and only touching pairs appear.
    ``tol`` is relative to the scene's scale (:func:`scene_scale`).
    """
    scene = ContactScene(bodies, tol=tol, scale=scale, circle_points=circle_points)
    return scene.detect_all(pairs)


def to_planar(contacts: Sequence[DetectedContact], *, tol: float = 1e-9) -> list[PlanarContact]:
    """Contacts of a planar scene (shapes extruded along z, motion in z = 0) as 2-D.

    Each region's corners are projected to the x–y plane and reduced to the extreme
    points along its tangent (the ±z corners of a patch coincide there). Refused
    (ValueError) when a normal leaves the plane by more than 1e-6.
    """
    by_region: dict[tuple, list[DetectedContact]] = {}
    for c in contacts:
        by_region.setdefault((c.bodies, c.region), []).append(c)
    out = []
    for (bodies, region), cs in by_region.items():
        n3 = cs[0].normal
        if abs(float(n3[2])) > 1e-6:
            raise ValueError(f"contact normal {n3.tolist()!r} is not in the x-y plane")
        F = complete_frame_2d(n3[:2])
        t = F[:, 1]
        P = np.array([c.point[:2] for c in cs])
        s = P @ t
        ends = [P[int(np.argmin(s))], P[int(np.argmax(s))]]
        if float(np.hypot(*(ends[1] - ends[0]))) <= tol:
            ends = [ends[0]]
        kind = "point" if len(ends) == 1 else "line"
        for p in ends:
            out.append(PlanarContact(np.array(p), F[:, 0].copy(), cs[0].depth, F, bodies, region, kind))
    return out
