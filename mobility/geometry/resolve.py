"""Contacts of a file from geometry: the loader's step into :mod:`mobility.geometry`.

A contact written without ``point`` (FORMAT.md; both bodies have shapes) is found
by collision detection between the two bodies' shapes at their poses. The loader
(:mod:`mobility.validate`) hands the file's contacts (given
:class:`~mobility.model.Contact`\\ s and :class:`~mobility.model.PendingContact`\\ s)
to :func:`resolve_contacts`, which returns Contacts; each detected one carries
what the detector found in ``Contact.detection``
(:class:`~mobility.model.Detection`). The ``mobility contacts`` report and
``--write`` are :mod:`mobility.contacts_report`.

Rules (docs/geometry.md, *Contacts of a file*):

- **One scene a file.** Every body with a shape goes into one
  :class:`~mobility.geometry.ContactScene` (each collision object built once), so
  all contacts of a file share the tolerance ``1e-6`` of the scene scale.
- **Touching, within the tolerance.** A gap or an overlap larger than the
  tolerance is refused: ``InputError(file, "contacts[i]", ...)``.
- **Expansion.** A contact region with several corners (a line contact's two
  ends, a patch's polygon; a non-convex mesh may give several regions) becomes
  several contacts with the file contact's model, friction and torsion, named
  ``c1#1, c1#2, …, c1#k`` in the order below; a single detected point keeps the
  name ``c1``. All contacts, given and detected, keep the file order, and
  ``index`` is renumbered to follow it.
- **Order.** Regions in the detector's order (for meshes, the order of the mesh's
  triangles). Within a region, corners counter-clockwise about the normal ``n``
  around the corners' centre ``m``, starting from the reference direction
  ``u``: the first of the object's (second body's) pose axes x, y, z with
  ``|axis·n| ≤ cos 45°``, projected on the contact plane. Angles within 1e-9 rad
  below a full turn count as 0. The rule uses only the object's frame, so the
  order survives a rigid move of the whole scene (except where a corner lies on
  the reference ray or an axis is at exactly 45° to ``n``). Planar files: the two
  ends of a line contact in the order of increasing ``t·p``, ``t = (−n_y, n_x)``
  (``to_planar``).
- **Frames.** :func:`mobility.screws.frame_from_normal` of the detected normal,
  i.e. the completion rule of docs/conventions.md:
  a detected contact has exactly the frame of the same contact written with only
  its point and normal. Exact values (``point_q``, ``frame_q``) are those of the
  float results as written by ``--write`` (``Fraction(repr(x))``): exact rank of
  detected geometry is exact rank of the rounded values.
"""
from __future__ import annotations

import math
from dataclasses import replace
from fractions import Fraction
from typing import Mapping, Sequence

import numpy as np

from mobility.errors import InputError
from mobility.tolerances import CONTACT_GAP
from mobility.model import Body, Contact, Detection, PendingContact
from mobility.screws import frame_from_normal

__all__ = ["DETECTION_TOL", "resolve_contacts", "expanded_name", "normal_points_out"]

#: Contact tolerance, relative to the scene scale (docs/geometry.md).
DETECTION_TOL = CONTACT_GAP
#: Below a full turn by less than this (radians), a corner's angle counts as 0.
_ANGLE_SNAP = 1e-9
#: Components smaller than this (unit normals; points: times the scene scale) are
#: written as 0: rounding noise of the detector, so that exact rank sees 0.
_SNAP = 1e-15


def expanded_name(name: str, k: int, count: int) -> str:
    """The name of corner ``k`` (0-based) of ``count`` detected for contact ``name``:
    ``name`` itself when ``count == 1``, else ``name#1 … name#count``.

    >>> expanded_name("c1", 0, 1), expanded_name("c1", 1, 3)
    ('c1', 'c1#2')
    """
    return name if count == 1 else f"{name}#{k + 1}"


def resolve_contacts(items: Sequence[Contact | PendingContact], bodies_by_name: Mapping[str, Body], *,
                     file: str, planar: bool, tol: float = DETECTION_TOL,
                     scale: float | None = None) -> list[Contact]:
    """The file's contacts with every pending one detected and expanded.

    Parameters
    ----------
    items : :class:`~mobility.model.Contact`\\ s (given) and
        :class:`~mobility.model.PendingContact`\\ s (to detect), in file order.
    bodies_by_name : mapping name -> :class:`~mobility.model.Body` (shape, pose).
    file : the file's name, for messages.
    planar : the file is planar: contacts come from :func:`mobility.geometry.to_planar`.
    tol : contact tolerance relative to the scene scale.
    scale : the scene scale (default: that of the bodies given; closing a hand
        fixes it at the file's configuration).

    Returns
    -------
    list of Contact, in file order, detected ones with ``detected=True`` and
    their :class:`~mobility.model.Detection` in ``detection``.

    Raises
    ------
    InputError
        At ``contacts[i]``: the two bodies are apart (the gap is given) or overlap
        by more than the tolerance, or (planar) the contact leaves the plane.
    """
    items = list(items)
    offset = next((it.index - k for k, it in enumerate(items) if isinstance(it, Contact)),
                  items[0].index if items else 0)
    pending = [it for it in items if isinstance(it, PendingContact)]
    out: list = []
    if pending:
        scene = _scene(bodies_by_name, file, pending[0].place, tol, scale)
        for it in items:
            if isinstance(it, PendingContact):
                out += _detected(scene, it, bodies_by_name, file, planar)
            else:
                out.append(it)
    else:
        out = items
    return [c if c.index == offset + k else replace(c, index=offset + k) for k, c in enumerate(out)]


def _scene(bodies_by_name, file, place, tol, scale=None):
    from mobility.geometry.detect import ContactScene
    from mobility.geometry.poses import Pose

    shaped = {name: (b.shape, b.pose if b.pose is not None else Pose.identity())
              for name, b in bodies_by_name.items() if b.shape is not None}
    try:
        return ContactScene(shaped, tol=tol, scale=scale)
    except InputError:  # a mesh read now (MeshFile) that cannot be: its own place
        raise
    except ValueError as exc:  # e.g. a degenerate scene scale
        raise InputError(file, place, "shapes that make a contact scene", str(exc)) from None


def _q(x: float) -> Fraction:
    return Fraction(repr(float(x)))


def _clean(v, snap: float) -> list[float]:
    """Floats with -0.0 and rounding noise below ``snap`` made 0.0."""
    return [0.0 if abs(float(x)) <= snap else float(x) + 0.0 for x in v]


def _reference(R: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u, w): the object's first pose axis at most 45° off the contact plane,
    projected on it and normalised, and w = n × u."""
    c45 = math.sqrt(0.5)
    for k in range(3):
        a = R[:, k]
        if abs(float(a @ n)) <= c45 + 1e-12:
            break
    u = a - float(a @ n) * n
    u = u / np.linalg.norm(u)
    return u, np.cross(n, u)


def _order(points: np.ndarray, n: np.ndarray, R: np.ndarray) -> list[int]:
    """Corners counter-clockwise about n around their centre, from the reference."""
    if len(points) == 1:
        return [0]
    u, w = _reference(R, n)
    d = points - points.mean(axis=0)
    ang = np.mod(np.arctan2(d @ w, d @ u), 2 * math.pi)
    ang[ang >= 2 * math.pi - _ANGLE_SNAP] = 0.0
    return [int(i) for i in np.argsort(ang, kind="stable")]


def _detected(scene, it: PendingContact, bodies_by_name, file, planar) -> list[Contact]:
    a, b = it.hand, it.object
    found = scene.detect(a, b)
    tol_abs = scene.tol_abs
    within = f"within the tolerance {tol_abs:.3g} ({scene.tol:g} of the scene size {scene.scale:.3g})"
    if not found:
        raise InputError(file, it.place, f"bodies {a!r} and {b!r} touching {within}, to detect "
                         "the contact (or a point and normal)", f"a gap of {scene.distance(a, b):.3g}")
    depth = max(float(c.depth) for c in found)
    if depth > tol_abs:
        raise InputError(file, it.place, f"bodies {a!r} and {b!r} touching {within}, not overlapping",
                         f"an overlap of {depth:.3g}")
    # regions in the detector's order, each region's corners in the documented order
    regions: dict[int, list] = {}
    for c in found:
        regions.setdefault(c.region, []).append(c)
    pose_b = bodies_by_name[b].pose
    R = np.eye(3) if pose_b is None else np.asarray(pose_b.R, dtype=float)
    corners = []  # (point (3,), normal (3,), region, kind, depth)
    if planar:
        from mobility.geometry.detect import to_planar

        try:
            flat = to_planar(found)
        except ValueError as exc:
            raise InputError(file, it.place, "a contact normal in the x-y plane (a planar file)",
                             str(exc)) from None
        for c in flat:
            corners.append((np.append(c.point, 0.0), np.append(c.normal, 0.0), c.region, c.kind,
                            float(c.depth)))
    else:
        for r, cs in regions.items():
            n_r = np.asarray(cs[0].normal, dtype=float)
            P = np.array([c.point for c in cs], dtype=float)
            for i in _order(P, n_r, R):
                corners.append((P[i], n_r, r, cs[i].kind, float(cs[i].depth)))
    count = len(corners)
    per_region: dict[int, int] = {}
    for _, _, r, _, _ in corners:
        per_region[r] = per_region.get(r, 0) + 1
    seen: dict[int, int] = {}
    dims = 2 if planar else 3
    out = []
    for k, (p_raw, n_raw, r, kind, dep) in enumerate(corners):
        p = _clean(p_raw[:dims], _SNAP * scene.scale) + [0.0] * (3 - dims)
        n = _clean(n_raw[:dims], _SNAP) + [0.0] * (3 - dims)
        nq = tuple(_q(x) for x in n)
        R_c, cols = frame_from_normal(np.array(n), nq, planar)
        point = np.array(p)
        seen[r] = seen.get(r, 0) + 1
        found_here = Detection(source=it.name, region=int(r), corner=seen[r], corners=per_region[r],
                               kind=kind, depth=dep, normal=tuple(n[:dims]), tolerance=tol_abs,
                               scale=float(scene.scale))
        out.append(Contact(expanded_name(it.name, k, count), it.index, it.model, a, b, point, R_c,
                           tuple(_q(x) for x in p), cols, it.friction, it.torsion, it.place, True,
                           found_here))
    return out


#: The shapes whose exact support function the normal check reads (a mesh or a compound
#: is not checked: a point of a non-convex surface has no one side).
_CHECKED_SHAPES = ("box", "sphere", "cylinder", "capsule")


def normal_points_out(body: Body, point, normal) -> bool:
    """Whether a given contact's normal, which runs into ``body`` (the object), points
    out of the body's shape instead: the point lies on the shape's far side along the
    normal, within a tenth of the shape's width there, where an outward surface normal
    would put it (a sign slip the numbers alone do not show). Only for a box, sphere,
    cylinder or capsule, from its exact support function h(d) = max d·x: with n the unit
    normal and s = n·p, an inward normal has s near −h(−n), an outward one s near h(n).

    >>> from mobility.model import Body
    >>> from mobility.geometry.shapes import Shape
    >>> ball = Body("o", 1, np.zeros(3), (0, 0, 0), Shape.sphere(1.0))
    >>> normal_points_out(ball, [1, 0, 0], [-1, 0, 0]), normal_points_out(ball, [1, 0, 0], [1, 0, 0])
    (False, True)
    """
    from mobility.geometry.poses import Pose
    from mobility.geometry.shapes import Piece, world_piece

    shape = body.shape
    if shape is None or getattr(shape, "kind", None) not in _CHECKED_SHAPES:
        return False
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    piece = world_piece(shape, body.pose if body.pose is not None else Pose.identity())
    if not isinstance(piece, Piece):  # a primitive is always one convex piece
        return False
    high, low = piece.height(n), -piece.height(-n)
    width = high - low
    s = float(n @ np.asarray(point, dtype=float))
    return width > 0 and abs(high - s) < 0.1 * width
