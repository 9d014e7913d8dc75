"""Finite mobility and continuation: cost against plain `analyze`, same run.

1. `analyze(finite=True)` on every catalog file against plain `analyze`
   (ratio per file; regular configurations — no self-stress — should cost
   about the same, singular ones pay for the shell sampling).
2. `move` for 1,000 steps of a planar chain of 20 four-bar loops (each loop's
   rocker drives the next: one freedom, 41 moving bodies) and of a single
   four-bar, in steps per second, against plain `analyze` of the same file.

    python benchmarks/bench_finite.py [STEPS]
"""
import sys
import time

import yaml

from mobility.check import catalog_files
from mobility.format import load_model, loads_model
from mobility.mechanism.analysis import analyze
from mobility.mechanism.continuation import move


def loop_chain(n: int) -> str:
    """n Grashof crank-rocker loops (ground 1.0, crank 0.5, coupler 1.2, rocker
    0.8) in series: loop k's crank is pivoted on ground at (k, 0) and is the
    previous loop's rocker (the first is a crank a0), its rocker ck pivoted at
    (k + 1, 0). Each crank turns fully whatever its input does: one freedom, no
    toggle when driven by the first crank."""
    import numpy as np

    def circle(B, D, r1, r2):
        d = np.linalg.norm(D - B)
        a = (r1**2 - r2**2 + d**2) / (2 * d)
        h = np.sqrt(r1**2 - a**2)
        u = (D - B) / d
        return B + a * u + h * np.array([-u[1], u[0]])

    bodies = ["ground", "a0"]
    joints = [{"name": "A", "type": "R", "bodies": ["ground", "a0"], "point": [0, 0]}]
    prev = "a0"
    for k in range(n):
        b, c = f"b{k}", f"c{k}"
        bodies += [b, c]
        G0, G1 = np.array([k, 0.0]), np.array([k + 1.0, 0.0])
        phi = 0.7 + 0.9 * k
        B = G0 + 0.5 * np.array([np.cos(phi), np.sin(phi)])
        C = circle(B, G1, 1.2, 0.8)
        joints += [{"name": f"P{k}", "type": "R", "bodies": [prev, b], "point": B.tolist()},
                   {"name": f"Q{k}", "type": "R", "bodies": [b, c], "point": C.tolist()},
                   {"name": f"G{k}", "type": "R", "bodies": [c, "ground"], "point": G1.tolist()}]
        prev = c
    return yaml.safe_dump({"name": f"chain of {n} loops", "space": "planar", "bodies": bodies,
                           "joints": joints}, sort_keys=False)


def timed(f, repeat=1, cpu=False):
    """Mean seconds of f() (wall clock, or CPU time of this process: on a
    shared, loaded machine the wall clock mostly measures the others)."""
    clock = time.process_time if cpu else time.perf_counter
    t = clock()
    for _ in range(repeat):
        out = f()
    return (clock() - t) / repeat, out


def singular_collection():
    """analyze --finite on the singular linkages of tests/singular_cases.py
    (CPU seconds each), against plain analyze of the same file."""
    import os

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
    import singular_cases as sc

    print("analyze --finite on the singular collection (tests/singular_cases.py), CPU s")
    total = 0.0
    for case in sc.all_cases():
        m = loads_model(yaml.safe_dump(case.doc))
        ta, _ = timed(lambda: analyze(m), 3, cpu=True)
        tf, r = timed(lambda: analyze(m, finite=True), 1, cpu=True)
        total += tf
        f = r.finite
        print(f"  {case.name:32s} plain {ta * 1e3:7.1f} ms  finite {tf:6.2f} s  "
              f"[{f['lower']}, {f['upper']}] order {f['order']}")
    print(f"  whole collection: {total:.1f} s")


def main():
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    print("analyze --finite against plain analyze (catalog)")
    tot_a = tot_f = 0.0
    ratios = []
    for p in catalog_files():
        m = load_model(p)
        ta, r = timed(lambda: analyze(m), 3)
        tf, rf = timed(lambda: analyze(m, finite=True), 1)
        tot_a += ta
        tot_f += tf
        kind = "regular" if r.dependent == 0 else "self-stressed"
        ratios.append((kind, tf / ta))
        print(f"  {p.stem:42s} {kind:13s} plain {ta * 1e3:7.1f} ms  finite {tf * 1e3:7.1f} ms  "
              f"x{tf / ta:5.1f}  finite={rf.finite['mobility']}")
    print(f"  whole catalog: plain {tot_a:.2f} s, finite {tot_f:.2f} s, x{tot_f / tot_a:.1f}")
    for kind in ("regular", "self-stressed"):
        q = sorted(r for k, r in ratios if k == kind)
        if q:
            print(f"  {kind}: {len(q)} files, ratio finite/plain median x{q[len(q) // 2]:.1f}, "
                  f"largest x{q[-1]:.1f}")
    singular_collection()
    for name, text, drive in (("20-loop chain", loop_chain(20), "A"),
                              ("single four-bar", loop_chain(1), "A")):
        m = loads_model(text)
        ta, r = timed(lambda: analyze(m), 3)
        tc, _ = timed(lambda: analyze(m), 3, cpu=True)
        tw = time.perf_counter()
        tm, path = timed(lambda: move(m, drive=drive, steps=steps, step=0.05), cpu=True)
        tw = time.perf_counter() - tw
        n = len(path.path) - 1
        print(f"{name}: mobility {r.mobility}; plain analyze {tc * 1e3:.1f} ms CPU; move {n} steps "
              f"{tm:.2f} s CPU = {n / tm:.0f} steps/s CPU, {n / tw:.0f} steps/s wall "
              f"({tm / n / tc:.2f} x analyze a step); events {len(path.events)}; "
              f"largest residual {max(q.residual for q in path.path):.1e}")


if __name__ == "__main__":
    main()
