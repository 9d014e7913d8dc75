"""The causes' grouping of axes (coaxial lines, parallel classes) by cells gives the
groups of the plain scan (each joint joins the earliest group whose first member
matches it), on axes built to sit at, just inside and just outside the tolerance."""
from types import SimpleNamespace

import numpy as np
from hypothesis import given, settings, strategies as st

from mobility.tolerances import axis_groups
from mobility.tolerances import GEOMETRY, on_line, parallel


def _scan(ax, L, coaxial):
    groups: list = []
    for j in ax:
        for g in groups:
            if parallel(g[0].axis, j.axis) and (not coaxial or on_line(j.point, g[0].point, g[0].axis, L)):
                g.append(j)
                break
        else:
            groups.append([j])
    return groups


def _axes(rng, n):
    """Joints on a few lines and directions, some axes reversed, some tilted by a multiple
    of GEOMETRY (inside or outside the tolerance), some points slid along or off the line."""
    bases = [rng.standard_normal(3) for _ in range(3)]
    points = [rng.standard_normal(3) * 3 for _ in range(3)]
    out = []
    for i in range(n):
        a = bases[rng.integers(3)].copy()
        a /= np.linalg.norm(a)
        p = points[rng.integers(3)] + rng.standard_normal() * a
        kind = rng.integers(5)
        if kind == 1:
            a = -a * rng.uniform(0.1, 10)
        elif kind == 2:
            a = a + rng.choice([0.3, 0.9, 1.1, 3.0]) * GEOMETRY * np.cross(a, rng.standard_normal(3))
        elif kind == 3:
            p = p + rng.choice([0.3, 0.9, 1.1, 3.0]) * GEOMETRY * np.cross(a, rng.standard_normal(3))
        elif kind == 4:
            a = rng.standard_normal(3)
        out.append(SimpleNamespace(name=f"J{i}", axis=a.tolist(), point=p.tolist()))
    return out


@settings(max_examples=60, deadline=None)
@given(n=st.integers(2, 60), seed=st.integers(0, 10 ** 6), coaxial=st.booleans(),
       L=st.sampled_from([0.5, 1.0, 7.0]))
def test_cells_give_the_scans_groups(n, seed, coaxial, L):
    ax = _axes(np.random.default_rng(seed), n)
    got = [[j.name for j in g] for g in axis_groups(ax, L, coaxial)]
    want = [[j.name for j in g] for g in _scan(ax, L, coaxial)]
    assert got == want


def test_a_long_planar_loop_is_one_class_of_distinct_lines():
    """1,000 hinges along z at distinct points: one parallel class, 1,000 lines."""
    ax = [SimpleNamespace(name=f"J{i}", axis=[0.0, 0.0, 1.0], point=[np.cos(i), np.sin(i), 0.0])
          for i in range(1000)]
    assert len(axis_groups(ax, 1.0, False)) == 1
    assert len(axis_groups(ax, 1.0, True)) == 1000
