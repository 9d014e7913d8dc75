"""mobility batch on Dask against a plain loop, in the same run.

Writes N_GRASP grasp files (a disk held in the plane by 2-4 hard fingers at random points,
`mobility grasp`) and N_MECH mechanism files (random planar and spatial
four-bars, `mobility analyze`) to a temporary folder, then times

- the plain loop: ``[file_record(f, cmd) for f in files]`` in this process,
  again right before each batch run (the load of a shared machine drifts);
- ``mobility.parallel`` on a LocalCluster of 1 and 2 worker processes, with the
  cluster started beforehand and its workers warmed (imports done): the run
  alone; and the cluster start + warm-up + stop separately;
- the bare per-task overhead of Dask here: 300 tasks that do nothing;
- as a yardstick of the cores this job really gets, two plain loops side by side
  (each over half the mechanism files) against one alone.

Prints throughput (files/s) and the ratio ``batch time / (loop time / workers)``
(target: at most 1.3), and the seconds spent inside the files' work (the
records' ``seconds``) to tell Dask's overhead from slower work on a busy
machine; checks every record equals the loop's, apart from ``seconds``.

    python benchmarks/bench_batch.py [N_GRASP N_MECH]     # default 2000 500

Measured here, 2026-12-15 (2 cores shared with seven other jobs; two plain
loops side by side took 2.20× one alone, i.e. this job got about one core):
one worker 1.26 (2,000 grasps, 43.7 files/s) and 1.18 (500 mechanisms) of the
loop's time, Dask's own share (wall − in-task work) 5 %; two workers 32.97 s
(60.7 files/s) and 2.71 s against loops of 26.81 s and 3.10 s: 2.46 and 1.75
of loop/2, the in-task work grown to 2.3× and 1.6× the loop's (the workers
shared a core), Dask's share 6 % and 10 %. Per no-op task 2–4 ms; cluster start
with warm-up 1–2 s. On a busier minute (load ≈ 8) one worker took 0.91 of the
loop's time. The 1.3 target holds for the engine's overhead; the two-worker
ratio measures the cores this machine had to spare.

Measured again at the end of that day on the idle machine (two plain loops side by
side 1.05× one alone), default sizes: two workers 0.74 (2,000 grasps, 14.5 s, 138
files/s, against a 39.1 s loop) and 1.07 (500 mechanisms, 1.37 s against 2.55 s);
one worker 1.19 and 1.35 (the 500 four-bars take 5 ms each, so the per-task cost
of 3.4 ms shows; 1.01 at 300 files in the run before).
"""
import logging
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from mobility.parallel import batch, file_record


def grasp_doc(rng) -> dict:
    k = int(rng.integers(2, 5))
    angles = rng.uniform(0, 2 * np.pi, size=k)
    pts = np.column_stack([np.cos(angles), np.sin(angles)])
    return {"name": "disk grasp", "space": "planar",
            "bodies": ["ground", "disk"], "object": "disk",
            "contacts": [{"name": f"c{i}", "model": "hard_finger", "bodies": ["ground", "disk"],
                          "point": [round(float(x), 6) for x in p],
                          "normal": [round(float(-x), 6) for x in p], "friction": 0.5}
                         for i, p in enumerate(pts)]}


def four_bar_doc(rng) -> dict:
    A, B, C, D = (rng.uniform(-2, 2, size=2).round(4).tolist() for _ in range(4))
    planar = bool(rng.integers(2))
    pt = (lambda p: p) if planar else (lambda p: p + [0.0])
    joints = [{"name": n, "type": "R", "bodies": bs, "point": pt(p)}
              for n, bs, p in (("A", ["ground", "crank"], A), ("B", ["crank", "coupler"], B),
                               ("C", ["coupler", "rocker"], C), ("D", ["rocker", "ground"], D))]
    if not planar:
        for j in joints:
            j["axis"] = [0, 0, 1]
    return {"name": "four-bar", "space": "planar" if planar else "spatial",
            "bodies": ["ground", "crank", "coupler", "rocker"], "joints": joints}


def write_files(folder: Path, n_grasp: int, n_mech: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    grasps, mechs = [], []
    for i in range(n_grasp):
        f = folder / f"g{i:05d}.yaml"
        f.write_text(yaml.safe_dump(grasp_doc(rng)))
        grasps.append(f)
    for i in range(n_mech):
        f = folder / f"m{i:05d}.yaml"
        f.write_text(yaml.safe_dump(four_bar_doc(rng)))
        mechs.append(f)
    return grasps, mechs


def strip(recs):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in recs]


def _timed_loop(args):
    cmd, files = args
    t = time.perf_counter()
    for f in files:
        file_record(f, cmd)
    return time.perf_counter() - t


def capacity(cmd, files) -> float:
    """How much slower each of two plain loops runs side by side than one alone
    (1.0: two free cores; 2.0: the two share one). Not the engine: a yardstick."""
    import multiprocessing as mp

    half = files[: len(files) // 2]
    _timed_loop((cmd, half[:2]))
    alone = _timed_loop((cmd, half))
    with mp.get_context("spawn").Pool(2) as pool:
        pool.map(_timed_loop, [(cmd, half[:2])] * 2)  # imports
        both = pool.map(_timed_loop, [(cmd, half)] * 2)
    return sum(both) / 2 / alone


def main(n_grasp: int = 2000, n_mech: int = 500):
    from distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp:
        grasps, mechs = write_files(Path(tmp), n_grasp, n_mech)
        jobs = [("grasp", grasps), ("analyze", mechs)]
        file_record(grasps[0], "grasp"), file_record(mechs[0], "analyze")  # imports, in the loop too

        def plain_loop(cmd, files):
            t = time.perf_counter()
            recs = [file_record(f, cmd) for f in files]
            return time.perf_counter() - t, recs

        print(f"this machine: each of two plain loops side by side takes "
              f"{capacity('analyze', mechs):.2f}× one alone (1.0 = two free cores)", flush=True)
        for workers in (1, 2):
            t = time.perf_counter()
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.ERROR)
            client = Client(cluster)
            for cmd, files in jobs:  # warm: imports done on every worker
                client.run(file_record, str(files[0]), cmd)
            start = time.perf_counter() - t
            t = time.perf_counter()
            client.gather(client.map(lambda x: None, range(300), pure=False))
            overhead = (time.perf_counter() - t) / 300
            for cmd, files in jobs:
                # the loop again just before each batch: this machine's load drifts by minutes
                loop_dt, loop_recs = plain_loop(cmd, files)
                loop_work = sum(r["seconds"] for r in loop_recs)
                print(f"plain loop  {cmd:8s} {len(files):5d} files  {loop_dt:7.2f} s  "
                      f"{len(files) / loop_dt:7.1f} files/s", flush=True)
                t = time.perf_counter()
                recs = batch(files, cmd, client=client)
                dt = time.perf_counter() - t
                assert strip(recs) == strip(loop_recs), "batch records differ from the loop's"
                assert all(r["ok"] for r in recs)
                ideal = loop_dt / workers
                work = sum(r["seconds"] for r in recs)
                print(f"batch w={workers} {cmd:8s} {len(files):5d} files  {dt:7.2f} s  "
                      f"{len(files) / dt:7.1f} files/s  ratio to loop/workers {dt / ideal:5.2f}"
                      f"  (target <= 1.3); in-task work {work:.2f} s (loop's {loop_work:.2f} s),"
                      f" wall - work/workers {dt - work / workers:.2f} s", flush=True)
            t = time.perf_counter()
            client.close()
            cluster.close()
            stop = time.perf_counter() - t
            print(f"  cluster of {workers}: start + warm-up {start:.2f} s, stop {stop:.2f} s, "
                  f"per-task overhead {overhead * 1e3:.1f} ms (no-op tasks)", flush=True)


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    main(*args)
