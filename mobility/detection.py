"""Contacts from geometry: between the file loader and :mod:`mobility.geometry`.

A contact written without ``point`` (FORMAT.md; both bodies have shapes) is found
by collision detection between the two bodies' shapes at their poses. The loader
(:mod:`mobility.format`) hands the file's contacts to :func:`resolve_contacts`,
which returns :class:`~mobility.model.Contact`\\ s; :func:`contacts_report` and
:func:`write_explicit` serve ``mobility contacts FILE [--json] [--write OUT]``.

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
- **Frames.** ``mobility.format.frame_from_normal`` of the detected normal, i.e.
  the completion rule of docs/conventions.md (:func:`mobility.screws.complete_frame`):
  a detected contact has exactly the frame of the same contact written with only
  its point and normal. Exact values (``point_q``, ``frame_q``) are those of the
  float results as written by ``--write`` (``Fraction(repr(x))``): exact rank of
  detected geometry is exact rank of the rounded values.
"""
from __future__ import annotations

import json
import math
import os
from fractions import Fraction
from pathlib import Path
from weakref import WeakKeyDictionary

import numpy as np

from mobility.errors import InputError
from mobility.linalg import CONTACT_GAP
from mobility.model import Contact, Model

__all__ = ["DETECTION_TOL", "resolve_contacts", "contacts_report", "contacts_text", "explicit_document",
           "write_explicit", "expanded_name", "detection_info"]

#: Contact tolerance, relative to the scene scale (docs/geometry.md).
DETECTION_TOL = CONTACT_GAP
#: Below a full turn by less than this (radians), a corner's angle counts as 0.
_ANGLE_SNAP = 1e-9
#: Components smaller than this (unit normals; points: times the scene scale) are
#: written as 0: rounding noise of the detector, so that exact rank sees 0.
_SNAP = 1e-15

# What detection knew about a detected contact (its file contact, region, depth,
# the normal as detected): kept beside the Contact, which the model defines.
_INFO: "WeakKeyDictionary[Contact, dict]" = WeakKeyDictionary()


def expanded_name(name: str, k: int, count: int) -> str:
    """The name of corner ``k`` (0-based) of ``count`` detected for contact ``name``:
    ``name`` itself when ``count == 1``, else ``name#1 … name#count``."""
    return name if count == 1 else f"{name}#{k + 1}"


def detection_info(contact: Contact) -> dict | None:
    """What detection recorded for a detected contact (``source``: the file
    contact's name; ``region``, ``corner``, ``corners``, ``kind``, ``depth``,
    ``tolerance``, ``scale``), or None for a given one."""
    return _INFO.get(contact)


# --------------------------------------------------------------------------- loading

def resolve_contacts(items, bodies_by_name, *, file: str, planar: bool,
                     tol: float = DETECTION_TOL) -> list[Contact]:
    """The file's contacts with every pending one detected and expanded.

    Parameters
    ----------
    items : list of :class:`~mobility.model.Contact` (given) and pending contacts
        (``mobility.format._Pending``: ``name, index, model, hand, object, friction,
        torsion, place``), in file order.
    bodies_by_name : mapping name -> :class:`~mobility.model.Body` (shape, pose).
    file : the file's name, for messages.
    planar : the file is planar: contacts come from :func:`mobility.geometry.to_planar`.
    tol : contact tolerance relative to the scene scale.

    Returns
    -------
    list of Contact, in file order, detected ones with ``detected=True``.

    Raises
    ------
    InputError
        At ``contacts[i]``: the two bodies are apart (the gap is given) or overlap
        by more than the tolerance, or (planar) the contact leaves the plane.
    """
    items = list(items)
    offset = next((it.index - k for k, it in enumerate(items) if isinstance(it, Contact)),
                  items[0].index if items else 0)
    pending = [it for it in items if not isinstance(it, Contact)]
    out: list[Contact] = []
    if pending:
        scene = _scene(bodies_by_name, file, pending[0].place, tol)
        for it in items:
            if isinstance(it, Contact):
                out.append(it)
            else:
                out += _detected(scene, it, bodies_by_name, file, planar)
    else:
        out = items
    return [c if c.index == offset + k else _reindexed(c, offset + k) for k, c in enumerate(out)]


def _reindexed(c: Contact, index: int) -> Contact:
    new = Contact(c.name, index, c.model, c.hand, c.object, c.point, c.frame, c.point_q, c.frame_q,
                  c.friction, c.torsion, c.place, c.detected)
    info = _INFO.get(c)
    if info is not None:
        _INFO[new] = info
    return new


def _scene(bodies_by_name, file, place, tol):
    from mobility.geometry.detect import ContactScene
    from mobility.geometry.poses import Pose

    shaped = {name: (b.shape, b.pose if b.pose is not None else Pose.identity())
              for name, b in bodies_by_name.items() if b.shape is not None}
    try:
        return ContactScene(shaped, tol=tol)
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


def _detected(scene, it, bodies_by_name, file, planar) -> list[Contact]:
    from mobility.format import frame_from_normal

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
            n = np.asarray(cs[0].normal, dtype=float)
            P = np.array([c.point for c in cs], dtype=float)
            for i in _order(P, n, R):
                corners.append((P[i], n, r, cs[i].kind, float(cs[i].depth)))
    count = len(corners)
    per_region: dict[int, int] = {}
    for _, _, r, _, _ in corners:
        per_region[r] = per_region.get(r, 0) + 1
    seen: dict[int, int] = {}
    dims = 2 if planar else 3
    out = []
    for k, (p, n, r, kind, dep) in enumerate(corners):
        p = _clean(p[:dims], _SNAP * scene.scale) + [0.0] * (3 - dims)
        n = _clean(n[:dims], _SNAP) + [0.0] * (3 - dims)
        nq = tuple(_q(x) for x in n)
        R_c, cols = frame_from_normal(np.array(n), nq, planar)
        point = np.array(p)
        c = Contact(expanded_name(it.name, k, count), it.index, it.model, a, b, point, R_c,
                    tuple(_q(x) for x in p), cols, it.friction, it.torsion, it.place, True)
        seen[r] = seen.get(r, 0) + 1
        _INFO[c] = {"source": it.name, "region": int(r), "corner": seen[r], "corners": per_region[r],
                    "kind": kind, "depth": dep, "normal": n[:dims], "tolerance": tol_abs,
                    "scale": float(scene.scale)}
        out.append(c)
    return out


# --------------------------------------------------------------------------- reporting

def _vec(v, planar: bool) -> list[float]:
    return [float(x) + 0.0 for x in (v[:2] if planar else v[:3])]


def _written_normal(c: Contact, planar: bool) -> list[float]:
    info = _INFO.get(c)
    if info is not None:
        return list(info["normal"])
    return _vec(c.normal, planar)


def contacts_report(model: Model) -> dict:
    """The contacts of a model as plain JSON: ``mobility contacts FILE --json``.

    Keys: ``file``, ``name``, ``space``, ``given`` and ``detected`` (counts), and
    ``contacts``: one row a contact, in file order, with ``name``, ``model``,
    ``bodies`` (hand, object), ``point``, ``normal`` (into the object), ``frame``
    (rows of R = [n t o]; planar [n t]), ``friction``, ``torsion``, ``detected``,
    ``source`` (the file contact it came from), ``place``; detected rows add
    ``kind`` (point, line, patch), ``region``, ``corner`` (1-based, of
    ``corners``), ``depth`` (penetration; negative: a gap) and ``tolerance``.
    """
    planar = model.planar
    rows = []
    for c in model.contacts:
        info = _INFO.get(c)
        F = np.asarray(c.frame, dtype=float)
        frame = F[:2, :2] if planar else F
        row = {
            "name": c.name, "model": c.model, "bodies": [c.hand, c.object],
            "point": _vec(c.point, planar), "normal": _written_normal(c, planar),
            "frame": [[float(x) + 0.0 for x in r] for r in frame],
            "friction": c.friction, "torsion": c.torsion, "detected": bool(c.detected),
            "source": info["source"] if info else c.name, "place": c.place,
        }
        if info:
            row.update({k: info[k] for k in ("kind", "region", "corner", "corners", "depth", "tolerance")})
        rows.append(row)
    n_det = sum(r["detected"] for r in rows)
    return {"file": model.file, "name": model.name, "space": model.space,
            "given": len(rows) - n_det, "detected": n_det, "contacts": rows}


def contacts_text(model: Model) -> str:
    """The text of ``mobility contacts FILE``: one line a contact."""
    rep = contacts_report(model)
    rows = rep["contacts"]
    head = (f"{model.file}: {len(rows)} contact{'s' if len(rows) != 1 else ''}"
            f" ({rep['detected']} detected from the shapes, {rep['given']} given)")
    if not rows:
        return head

    def nums(v):
        return "(" + ", ".join(f"{x:.6g}" for x in v) + ")"

    table = [("name", "model", "bodies", "point", "normal (into object)", "")]
    for r in rows:
        if r["detected"]:
            how = f"detected: {r['kind']}"
            if r["corners"] > 1:
                how += f" corner {r['corner']}/{r['corners']}"
            how += f" of {r['source']}"
        else:
            how = "given"
        table.append((r["name"], r["model"], f"{r['bodies'][0]} -> {r['bodies'][1]}",
                      nums(r["point"]), nums(r["normal"]), how))
    widths = [max(len(t[i]) for t in table) for i in range(5)]
    lines = [head]
    for t in table:
        lines.append("  ".join(s.ljust(w) for s, w in zip(t, widths)) + "  " + t[5])
    return "\n".join(s.rstrip() for s in lines)


# --------------------------------------------------------------------------- writing

def _contact_index(place: str) -> int:
    return int(place[len("contacts["):-1])


def explicit_document(model: Model, src_file) -> dict:
    """The source file's document with its ``contacts`` made explicit.

    Detected contacts become ``{name, model, bodies, point, normal, friction,
    torsion}`` (numbers as floats, written with full precision); given ones are
    kept as written (with their name made explicit, since expansion moves the
    positions that default names depend on). Everything else is kept; a missing
    ``name`` is set to the model's, so reports name the same system.
    """
    from mobility.format import read_document

    src = Path(src_file)
    doc = read_document(src.read_text(encoding="utf-8"), str(src_file))
    raw = doc.get("contacts") or []
    planar = model.planar
    new = []
    for c in model.contacts:
        i = _contact_index(c.place)
        item = raw[i]
        if not c.detected:
            entry = {"name": c.name}
            entry.update({k: v for k, v in item.items() if k != "name"})
        else:
            entry = {"name": c.name, "model": item.get("model", c.model), "bodies": [c.hand, c.object],
                     "point": _vec(c.point, planar), "normal": _written_normal(c, planar)}
            for key in ("friction", "torsion"):
                if key in item:
                    entry[key] = item[key]
        new.append(entry)
    out = {}
    if "name" not in doc:
        out["name"] = model.name
    for k, v in doc.items():
        out[k] = new if k == "contacts" else v
    return out


def _rebase_meshes(doc: dict, src_dir: Path, out_dir: Path) -> None:
    """Mesh paths are relative to the file's folder: rewrite them for OUT's."""
    if src_dir.resolve() == out_dir.resolve():
        return
    for b in doc.get("bodies") or []:
        shape = b.get("shape") if isinstance(b, dict) else None
        if not isinstance(shape, dict) or "mesh" not in shape:
            continue
        m = shape["mesh"]
        path = m if isinstance(m, str) else m.get("path") if isinstance(m, dict) else None
        if not isinstance(path, str) or Path(path).is_absolute():
            continue
        target = (src_dir / path).resolve()
        here = out_dir.resolve()
        try:  # relative when the two share a folder below the root, else absolute
            common = Path(os.path.commonpath([target, here]))
            rel = os.path.relpath(target, here) if common != Path(common.anchor) else str(target)
        except ValueError:  # another drive
            rel = str(target)
        rel = Path(rel).as_posix()
        if isinstance(m, str):
            shape["mesh"] = rel
        else:
            m["path"] = rel


def write_explicit(model: Model, src_file, out) -> None:
    """Write ``src_file`` with its contacts made explicit (:func:`explicit_document`)
    to ``out``: YAML (``yaml.safe_dump``, keys in file order), or JSON when ``out``
    ends in ``.json``. Mesh paths are rewritten relative to ``out``'s folder.
    ``mobility analyze``/``grasp`` on ``out`` give the results of ``src_file``."""
    import yaml

    doc = explicit_document(model, src_file)
    out = Path(out)
    _rebase_meshes(doc, Path(src_file).parent, out.parent)
    if out.suffix.lower() == ".json":
        text = json.dumps(doc, indent=2, ensure_ascii=False) + "\n"
    else:
        text = (f"# Written by `mobility contacts --write` from {Path(src_file).name}: "
                "the contacts detected from the shapes, made explicit.\n"
                + yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, default_flow_style=None,
                                 width=100))
    try:
        out.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise InputError("<command line>", "--write", "a writable file",
                         f"{out}: {exc.strerror or exc}") from None
