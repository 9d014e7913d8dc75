"""`mobility advise` on every catalog file: CPU seconds each (the search, the
re-analysis at the configuration, along the motion and perturbed), the
status, and for the over-constrained files (dependent > 0) whether a verified
proposal was found, and why not; then chains of n planar four-bars written in
space (3n dependencies, `bench_finite.loop_chain`), CPU seconds against n.

    python benchmarks/bench_advise.py
"""
import time

import yaml

from mobility.advise.advice import advise
from mobility.check import catalog_files
from mobility.format import load_model, world_document


def main() -> None:
    rows = []
    for f in catalog_files():
        model = load_model(f)
        doc = world_document(f)
        t = time.process_time()
        a = advise(model, doc)
        rows.append((f.stem, time.process_time() - t, a))
    print(f"{'file':44s} {'CPU s':>6s}  dep  status    proposals")
    for name, s, a in rows:
        print(f"{name:44s} {s:6.2f} {a.dependent:4d}  {a.relaxation.status:9s} {len(a.advice)}")
    over = [(n, a) for n, _, a in rows if a.dependent > 0]
    done = [n for n, a in over if a.advice]
    print(f"\nover-constrained files: {len(over)}; with a verified proposal: {len(done)}")
    for n, a in over:
        if not a.advice:
            print(f"  {n}: {a.relaxation.status}: {a.relaxation.reason}")
    print(f"slowest: {max(s for _, s, _ in rows):.2f} CPU s; total {sum(s for _, s, _ in rows):.1f} CPU s")
    chains()


def chains(sizes=(5, 10, 20)) -> None:
    """Chains of n four-bars with parallel axes, counted in space."""
    import tempfile
    from pathlib import Path

    from bench_finite import loop_chain

    print("\nchain of n four-bars written in space: dependent, changes of the best proposal, CPU s")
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
            a = advise(model)
            best = len(a.advice[0].changes) if a.advice else None
            print(f"  n = {n:3d}: dependent {a.dependent:4d}, changes {best}, {time.process_time() - t:.2f} CPU s")


if __name__ == "__main__":
    main()
