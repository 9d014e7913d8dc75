"""The reasons given for dependent constraints name the classic causes."""
import pytest

from mobility.check import catalog_path
from mobility.format import load_model
from mobility.mechanism.analysis import analyze


def words(name):
    r = analyze(load_model(catalog_path(name)))
    causes = " ".join(c.text for d in r.dependencies for c in d.causes)
    carried = " ".join(w for d in r.dependencies for _, _, w in d.carried)
    return r, causes, carried


@pytest.mark.parametrize("name,cause", [
    ("four_bar_spatial_parallel", "parallel"),
    ("door_two_hinges", "coaxial"),
    ("bennett", "Bennett linkage"),
    ("spherical_4r", "meet at one point"),
    ("double_parallelogram", "parallel"),
    ("grasp_spatial_two_contacts_locked", "point contacts"),
])
def test_cause_named(name, cause):
    r, causes, _ = words(name)
    assert r.dependent > 0 and cause in causes


def test_two_contacts_carry_force_on_their_line():
    r, _, carried = words("grasp_spatial_two_contacts_locked")
    assert "a force along the line through c1 and c2" in carried
    spin = [m for m in r.motions if m.kind != "idle"]
    assert len(spin) == 1 and "rotation about the line through c1 and c2" in " ".join(spin[0].words.values())


def test_every_dependency_has_a_reason_and_a_combination():
    r, _, _ = words("sarrus")
    for d in r.dependencies:
        assert d.causes and d.carried and d.repeats
