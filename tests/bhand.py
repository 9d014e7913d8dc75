"""The Barrett hand of ../shared/hands closing onto a ball: one grasp file for the
tests of `close:` (its limits, its hand links). Tests using it skip when the shared
hands are not here (``needs_bhand``)."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

HANDS = Path("/work/shared/hands")
FINGERS = ["finger_1_med_joint", "finger_2_med_joint", "finger_3_med_joint"]

needs_bhand = pytest.mark.skipif(not (HANDS / "bhand_model.urdf").exists(),
                                 reason="the shared hands are not here")


def bhand_ball(tmp_path: Path, *, radius: float = 0.035, direction: int = -1, q=None, close=None) -> Path:
    """A grasp file in ``tmp_path``: the Barrett hand (its URDF copied beside it, at
    ``q``) and a ball of ``radius`` at z = 0.10, its three medial joints closing along
    ``direction`` with friction 0.5 (or the ``close`` entry given)."""
    shutil.copy(HANDS / "bhand_model.urdf", tmp_path / "bhand_model.urdf")
    doc = {"name": "bhand on a ball", "robot": {"file": "bhand_model.urdf", **({"q": q} if q else {})},
           "bodies": [{"name": "ball", "origin": [0, 0, 0.10], "shape": {"sphere": radius},
                       "pose": {"position": [0, 0, 0.10]}}],
           "object": "ball",
           "close": close or {"joints": FINGERS, "direction": [direction] * 3, "friction": 0.5}}
    path = tmp_path / "ball.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path
