"""Rank of big mechanisms: block decomposition against one dense SVD.

A chain of N spatial four-bars with parallel axes, each hanging from the
rocker of the one before (so the body graph has N biconnected blocks). Timed:
the whole `mobility.analyze` (ranks, self-stresses, motions, second order,
words), the rank alone block by block, and, as the baseline measured in the
same run, one dense SVD of the whole constraint Jacobian. Prints times and the
ratio of the two rank computations; all ranks must agree.

    python benchmarks/bench_rank.py [N ...]
"""
import sys
import time

import yaml

from mobility.mechanism.constraints import build_system
from mobility.format import loads_model
from mobility.linalg import numeric_rank
from mobility.mechanism.analysis import analyze


def chain_of_four_bars(n: int) -> str:
    bodies, joints = ["ground"], []
    base, x0 = "ground", 0.0
    for k in range(n):
        crank, coupler, rocker = f"a{k}", f"b{k}", f"c{k}"
        bodies += [crank, coupler, rocker]
        pts = [(x0, 0), (x0 + 1, 2), (x0 + 4, 3), (x0 + 5, 0)]
        pairs = [(base, crank), (crank, coupler), (coupler, rocker), (rocker, base)]
        for i, ((x, y), (p, c)) in enumerate(zip(pts, pairs)):
            joints.append({"name": f"J{k}_{i}", "type": "R", "bodies": [p, c],
                           "point": [x, y, 0.1 * k], "axis": [0, 0, 1]})
        base, x0 = rocker, x0 + 5
    return yaml.safe_dump({"name": f"chain of {n} four-bars", "bodies": bodies, "joints": joints})


def main(sizes):
    print(f"{'loops':>6} {'rows':>6} {'cols':>6} {'analyze (s)':>12} {'block ranks (s)':>16} "
          f"{'dense SVD (s)':>14} {'rank speed-up':>14}")
    for n in sizes:
        model = loads_model(chain_of_four_bars(n))
        t0 = time.perf_counter()
        r = analyze(model)
        t_blocks = time.perf_counter() - t0
        t0 = time.perf_counter()
        system = build_system(model)
        blocks, _, _ = system.blocks()
        block_rank = sum(numeric_rank(system.block_matrix(b)).rank for b in blocks)
        t_block_rank = time.perf_counter() - t0
        t0 = time.perf_counter()
        J = build_system(model).jacobian().toarray()
        dense = numeric_rank(J).rank
        t_dense = time.perf_counter() - t0
        assert dense == r.rank == block_rank, (dense, r.rank, block_rank)
        print(f"{n:>6} {J.shape[0]:>6} {J.shape[1]:>6} {t_blocks:>12.3f} {t_block_rank:>16.3f} "
              f"{t_dense:>14.3f} {t_dense / t_block_rank:>13.1f}x")


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [10, 50, 150])
