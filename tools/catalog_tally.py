"""The catalog's records and their independent tally.

A :class:`Mechanism` is one catalog file: its geometry (bodies, joints and contacts built by
:func:`R`, :func:`P`, ... in exact numbers), its citation and the reason count and mobility differ
(the row of docs/catalog.md), and its ``expect`` block. ``freedoms`` and ``constraints`` are tallied
here in closed form from the joint table of FORMAT.md (the lecture notes' arithmetic), never by the
tool; ``mobility`` and ``idle`` come from the cited source.
"""
from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Mechanism", "mechanism", "tally", "R", "P", "S", "U", "F", "contact", "FREEDOMS", "CONTACT"]


FREEDOMS = {"revolute": 1, "prismatic": 1, "helical": 1, "cylindrical": 2, "universal": 2,
            "spherical": 3, "planar": 3, "fixed": 0}
CONTACT = {"spatial": {"frictionless": 1, "hard_finger": 3, "soft_finger": 4},
           "planar": {"frictionless": 1, "hard_finger": 2}}


def R(name, parent, child, point, axis=None, locked=False):
    j = {"name": name, "type": "revolute", "bodies": [parent, child], "point": point}
    if axis is not None:
        j["axis"] = axis
    if locked:
        j["locked"] = True
    return j


def P(name, parent, child, axis, point=None):
    j = {"name": name, "type": "prismatic", "bodies": [parent, child]}
    if point is not None:
        j["point"] = point
    j["axis"] = axis
    return j


def S(name, parent, child, point):
    return {"name": name, "type": "spherical", "bodies": [parent, child], "point": point}


def U(name, parent, child, point, axes):
    return {"name": name, "type": "universal", "bodies": [parent, child], "point": point,
            "axes": axes}


def F(name, parent, child):
    return {"name": name, "type": "fixed", "bodies": [parent, child]}


def contact(name, model, hand, obj, point, normal, friction=None):
    c = {"name": name, "model": model, "bodies": [hand, obj], "point": point, "normal": normal}
    if friction is not None:
        c["friction"] = friction
    return c


def tally(space, bodies, joints, contacts, ground="ground"):
    """Closed-form Grubler-Kutzbach tally with the table of FORMAT.md."""
    per_body = 3 if space == "planar" else 6
    names = [b if isinstance(b, str) else b["name"] for b in bodies]
    moving = sum(1 for n in names if n != ground)
    cons = 0
    for j in joints:
        f = FREEDOMS[j["type"]]
        if space == "planar":
            c = {"revolute": 2, "prismatic": 2, "fixed": 3}[j["type"]]
        else:
            c = 6 - f
        cons += c + (f if j.get("locked") else 0)
    for c in contacts:
        cons += CONTACT[space][c["model"]]
    return per_body * moving, cons


@dataclass(frozen=True)
class Mechanism:
    """One catalog file: what it is, where its numbers come from, and what it expects."""

    file: str
    name: str
    space: str
    description: str
    source: str
    cite: str  # the short source of docs/catalog.md
    why: str   # why count and mobility differ (or agree), for docs/catalog.md
    bodies: list
    joints: list
    contacts: list
    object: str | None
    expect: dict
    params: list = field(default_factory=list)


def mechanism(file, *, name, space="spatial", description, source, cite, why, bodies, joints=(),
              contacts=(), obj=None, mobility, idle=0, count=None, params=(), second_order=None,
              finite=None, branches=None) -> Mechanism:
    """One catalog record. ``mobility`` and ``idle`` come from the source; the rest follows.
    ``second_order``: the dimension of the second-order cone where the source gives it (two motion
    branches crossing: the cone is their two tangent lines, dimension 1). ``finite`` and
    ``branches``: the finite (local) mobility and the number of motion branches through the
    configuration as the source gives them; a record that gives ``second_order`` (instantaneous
    and finite differ there) must give both, and otherwise the source's degrees of freedom are
    the finite mobility, on one branch (none when rigid)."""
    joints, contacts = list(joints), list(contacts)
    freedoms, constraints = tally(space, bodies, joints, contacts)
    rank = freedoms - mobility
    expect = {"freedoms": freedoms, "constraints": constraints, "count": freedoms - constraints,
              "rank": rank, "dependent": constraints - rank, "mobility": mobility, "idle": idle}
    if second_order is not None:
        expect["second_order_mobility"] = second_order
        assert finite is not None and branches is not None, (file, "give finite and branches")
    if not (contacts and expect["dependent"] > 0):  # contact loops in doubt need curvature: not assessed
        expect["finite_mobility"] = mobility if finite is None else finite
        expect["branches"] = (1 if expect["finite_mobility"] > 0 else 0) if branches is None else branches
    if count is not None:
        assert expect["count"] == count, (file, expect["count"], count)
    assert expect["dependent"] >= 0 and 0 <= idle <= mobility, (file, expect)
    return Mechanism(file=file, name=name, space=space, description=description, source=source, cite=cite,
                     why=why, bodies=bodies, joints=joints, contacts=contacts, object=obj, expect=expect,
                     params=list(params))
