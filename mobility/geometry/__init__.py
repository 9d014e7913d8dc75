"""Geometry for contact detection: shapes, poses, and contacts from python-fcl.

Parsing (for the file loader)::

    shape = parse_shape(body["shape"], file=path, place=f"bodies[{i}].shape", base_dir=folder)
    pose = parse_pose(body.get("pose"), file=path, place=f"bodies[{i}].pose", planar=planar)

Detection::

    scene = ContactScene({name: (shape, pose), ...}, tol=1e-6)
    contacts = scene.detect("finger1", "object")     # normals from finger1 into object

Attributes are loaded lazily: parsing does not import fcl.
"""
from __future__ import annotations

_LAZY = {
    "Shape": ".shapes",
    "parse_shape": ".shapes",
    "load_mesh": ".shapes",
    "SHAPE_KINDS": ".shapes",
    "Pose": ".poses",
    "parse_pose": ".poses",
    "rotation_from_rpy": ".poses",
    "rotation_from_quat": ".poses",
    "DetectedContact": ".detect",
    "PlanarContact": ".detect",
    "ContactScene": ".detect",
    "complete_frame": "mobility.screws",  # the frame rule lives with the screw maths
    "complete_frame_2d": "mobility.screws",
    "detect_contacts": ".detect",
    "detect_all": ".detect",
    "scene_scale": ".detect",
    "to_planar": ".detect",
    "DEFAULT_TOL": ".detect",
    "CIRCLE_POINTS": ".detect",
}

__all__ = sorted(_LAZY)


def __getattr__(name):
    mod = _LAZY.get(name)
    if mod is None:
        raise AttributeError(f"module 'mobility.geometry' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(mod, __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
