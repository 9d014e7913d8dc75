"""The ``mobility contacts`` report and ``--write``: a file's contacts, given and
detected, as text and JSON, and the file rewritten with its contacts explicit.

Detected contacts come from :mod:`mobility.geometry.resolve` when the file is
loaded; what the detector found is each contact's ``detection``
(:class:`~mobility.model.Detection`). See docs/geometry.md, *Contacts of a file*.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from mobility.errors import ArgumentError
from mobility.model import Contact, Model

__all__ = ["contacts_report", "contacts_text", "explicit_document", "write_explicit"]


def _vec(v, planar: bool) -> list[float]:
    return [float(x) + 0.0 for x in (v[:2] if planar else v[:3])]


def _written_normal(c: Contact, planar: bool) -> list[float]:
    if c.detection is not None:
        return list(c.detection.normal)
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
        info = c.detection
        F = np.asarray(c.frame, dtype=float)
        frame = F[:2, :2] if planar else F
        row = {
            "name": c.name, "model": c.model, "bodies": [c.hand, c.object],
            "point": _vec(c.point, planar), "normal": _written_normal(c, planar),
            "frame": [[float(x) + 0.0 for x in r] for r in frame],
            "friction": c.friction, "torsion": c.torsion, "detected": bool(c.detected),
            "source": info.source if info else c.name, "place": c.place,
        }
        if info:
            row.update({k: getattr(info, k) for k in ("kind", "region", "corner", "corners", "depth",
                                                      "tolerance")})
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
    from mobility.documents import read_document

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
    out: dict = {}
    if "name" not in doc:
        out["name"] = model.name
    for k, v in doc.items():
        out[k] = new if k == "contacts" else v
    return out


def _rebase_meshes(doc: dict, src_dir: Path, out_dir: Path) -> None:
    """Mesh paths are relative to the file's folder and stay inside it
    (:mod:`mobility.importers.files`): rewrite them for OUT's folder, which must
    hold them (else :class:`ArgumentError` ``out``, before anything is written)."""
    from mobility.errors import InputError, describe
    from mobility.importers.files import document_path, resolve_inside

    if src_dir.resolve() == out_dir.resolve():
        return
    shapes = []
    for b in doc.get("bodies") or []:
        shape = b.get("shape") if isinstance(b, dict) else None
        shapes += shape if isinstance(shape, list) else [shape]  # a compound: each element
    for shape in shapes:
        if not isinstance(shape, dict) or "mesh" not in shape:
            continue
        m = shape["mesh"]
        path = m if isinstance(m, str) else m.get("path") if isinstance(m, dict) else None
        if not isinstance(path, str):
            continue
        p = resolve_inside(path, model_dir=src_dir, what="a mesh file")  # the source was read: it resolves
        rel = document_path(p, path, out_dir)
        try:
            same = os.path.realpath(resolve_inside(rel, model_dir=out_dir, what="a mesh file")) == os.path.realpath(p)
        except InputError:
            same = False
        if not same:
            raise ArgumentError("out", "a file in a folder that holds the model's meshes (mesh paths stay "
                                "inside the folder of the file naming them)",
                                f"mesh {describe(path)} outside {describe(out_dir.as_posix())}")
        if isinstance(m, str):
            shape["mesh"] = rel
        else:
            m["path"] = rel


def write_explicit(model: Model, src_file, out) -> None:
    """Write ``src_file`` with its contacts made explicit (:func:`explicit_document`)
    to ``out``: YAML (``yaml.safe_dump``, keys in file order), or JSON when ``out``
    ends in ``.json``. Mesh paths are rewritten relative to ``out``'s folder,
    which must hold them (:func:`_rebase_meshes`).
    ``mobility analyze``/``grasp`` on ``out`` give the results of ``src_file``.
    An unwritable ``out``: :class:`~mobility.errors.ArgumentError` (``out``)."""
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
        raise ArgumentError("out", "a writable file", f"{out}: {exc.strerror or exc}") from None
