"""`mobility advise` on every catalog file: CPU seconds each (the search, the
re-analysis at the configuration, along the motion and perturbed, the
geometric conditions, a grasp's removable and closing contacts) against the
baseline of one `analyze` of the same model in the same run, the status, and for the over-constrained files (dependent > 0) whether a verified
proposal was found, and why not; then chains of n planar four-bars written in
space (3n dependencies, `bench_finite.loop_chain`), CPU seconds against n,
against one analyze of the same chain, and the growth exponent.

    python benchmarks/bench_advise.py
"""
import time

import yaml

from mobility.advise.advice import advise
from mobility.check import catalog_files
from mobility.format import load_model, world_document
from mobility.mechanism.analysis import analyze


def main() -> None:
    rows = []
    for f in catalog_files():
        model = load_model(f)
        doc = world_document(f)
        t = time.process_time()
        analyze(model)
        base = time.process_time() - t
        t = time.process_time()
        a = advise(model, doc)
        rows.append((f.stem, time.process_time() - t, a, base))
    print(f"{'file':44s} {'CPU s':>6s} {'x analyze':>9s}  dep  status    proposals conditions grasp")
    for name, s, a, base in rows:
        grasp = ("" if a.removal is None else
                 f"removable {len(a.removal.removable)}" + ("" if a.closing is None else
                                                            f", closing {len(a.closing.proposals)}"))
        print(f"{name:44s} {s:6.2f} {s / max(base, 1e-3):9.1f} {a.dependent:4d}  {a.relaxation.status:9s} "
              f"{len(a.advice):9d} {len(a.conditions):10d} {grasp}")
    rows = [r[:3] for r in rows]
    over = [(n, a) for n, _, a in rows if a.dependent > 0]
    done = [n for n, a in over if a.advice]
    print(f"\nover-constrained files: {len(over)}; with a verified proposal: {len(done)}")
    for n, a in over:
        if not a.advice:
            print(f"  {n}: {a.relaxation.status}: {a.relaxation.reason}")
    print(f"slowest: {max(s for _, s, _ in rows):.2f} CPU s; total {sum(s for _, s, _ in rows):.1f} CPU s")
    chains()


def chains(sizes=(5, 10, 20)) -> None:
    """Chains of n four-bars with parallel axes, counted in space: advise against
    one analyze of the same model, and the growth exponent d log t / d log n
    between successive sizes."""
    import math
    import tempfile
    from pathlib import Path

    from bench_finite import loop_chain

    print("\nchain of n four-bars written in space: dependent, changes of the best proposal, CPU s, "
          "x analyze, growth exponent of advise (and of analyze) since the previous n")
    last = None
    analyze(load_model(catalog_files()[0]))  # the imports, outside the timings
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            doc = yaml.safe_load(loop_chain(n))
            doc["space"] = "spatial"
            for j in doc["joints"]:
                j["point"], j["axis"] = list(j["point"]) + [0], [0, 0, 1]
            f = Path(tmp) / f"chain{n}.yaml"
            f.write_text(yaml.safe_dump(doc))
            model = load_model(f)
            t = time.process_time()
            analyze(model)
            base = time.process_time() - t
            t = time.process_time()
            a = advise(model)
            s = time.process_time() - t
            best = len(a.advice[0].changes) if a.advice else None
            grow = ("" if last is None else
                    f", exponent {math.log(s / last[1]) / math.log(n / last[0]):.2f} "
                    f"(analyze {math.log(max(base, 1e-3) / max(last[2], 1e-3)) / math.log(n / last[0]):.2f})")
            print(f"  n = {n:3d}: dependent {a.dependent:4d}, changes {best}, {s:.2f} CPU s, "
                  f"{s / max(base, 1e-3):.1f} x analyze ({base:.2f} s){grow}")
            last = (n, s, base)


if __name__ == "__main__":
    main()
