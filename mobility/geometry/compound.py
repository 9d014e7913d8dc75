"""Compound shapes: one body made of several shapes, each at its own pose on the body.

A URDF link with several ``<collision>`` elements, an MJCF body with several geoms,
or a YAML body whose ``shape`` is a list::

    shape:
      - {box: [0.02, 0.02, 0.04], pose: {position: [0, 0, 0.02]}}
      - {sphere: 0.01, pose: {position: [0, 0, 0.05]}}

Each element is a shape mapping (docs/geometry.md) with an optional ``pose`` placing it
on the body: a point ``x`` of the element's frame is at ``R_b (R_e x + p_e) + p_b`` in the
world, with ``(R_b, p_b)`` the body's ``pose`` and ``(R_e, p_e)`` the element's
(:meth:`mobility.geometry.poses.Pose.compose`). Contacts are detected per element
(:class:`mobility.geometry.detect.ContactScene`) and named on the body; the body stays
one body (one set of six freedoms, one name).

>>> from mobility.geometry.poses import Pose
>>> c = parse_compound([{"box": [1, 1, 1]}, {"sphere": 0.5, "pose": {"position": [0, 0, 2]}}],
...                    file="m.yaml", place="bodies[1].shape", base_dir=None)
>>> [s.kind for s, _ in c.parts], [p.p.tolist() for _, p in world_parts(c, Pose.identity())]
(['box', 'sphere'], [[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]])
>>> [float(x) for x in compound_aabb(c, Pose.identity())[1]]
[0.5, 0.5, 2.5]
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mobility.errors import InputError
from mobility.geometry.poses import Pose, parse_pose
from mobility.geometry.shapes import Shape, parse_shape, world_aabb

__all__ = ["Compound", "parse_compound", "world_parts", "compound_aabb", "shape_aabb", "MAX_PARTS"]

#: Elements of one compound (a LEAP link has 3–10 boxes; the body budget bounds the rest).
MAX_PARTS = 10_000


@dataclass(frozen=True, eq=False)
class Compound:
    """A body's shape made of ``parts``: ``(Shape, Pose on the body)`` pairs, at least one."""

    parts: tuple

    kind = "compound"

    @property
    def convex(self) -> bool:
        return False


def parse_compound(value: Any, *, file: str, place: str, base_dir, number=None, planar: bool = False
                   ) -> Compound:
    """Read a list under a body's ``shape`` key: each element a shape mapping with
    an optional ``pose``; errors name the element (``bodies[2].shape[1].box``)."""
    if not isinstance(value, list) or not value:
        raise InputError(file, place, "a shape mapping, or a non-empty list of them (a compound)",
                         repr(value)[:80])
    if len(value) > MAX_PARTS:
        raise InputError(file, place, f"at most {MAX_PARTS} shapes in a compound", f"{len(value)}")
    parts = []
    for k, el in enumerate(value):
        where = f"{place}[{k}]"
        if not isinstance(el, dict):
            raise InputError(file, where, "a shape mapping with an optional pose "
                             "({box: [lx, ly, lz], pose: {...}})", repr(el)[:80])
        rest = {key: v for key, v in el.items() if key != "pose"}
        shape = parse_shape(rest, file=file, place=where, base_dir=base_dir, number=number)
        pose = parse_pose(el.get("pose"), file=file, place=f"{where}.pose", planar=planar, number=number)
        parts.append((shape, pose))
    return Compound(tuple(parts))


def world_parts(shape, pose: Pose) -> list:
    """``[(Shape, world Pose)]`` of a body's shape at the body's ``pose``: the
    elements of a :class:`Compound`, or the one shape."""
    if isinstance(shape, Compound):
        return [(s, pose.compose(local)) for s, local in shape.parts]
    return [(shape, pose)]


def compound_aabb(shape: Compound, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """World bounds of a posed compound: the union of its elements' bounds."""
    boxes = [world_aabb(s, p) for s, p in world_parts(shape, pose)]
    return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)


def shape_aabb(shape: Shape | Compound, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """World bounds of a body's shape, one shape or a compound."""
    return compound_aabb(shape, pose) if isinstance(shape, Compound) else world_aabb(shape, pose)
