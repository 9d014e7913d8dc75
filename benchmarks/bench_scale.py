"""Scale benchmark: every table with its baseline measured in the
same run (CPU seconds of this process, medians of ``--repeat`` runs).

    python benchmarks/bench_scale.py            # everything (several minutes)
    python benchmarks/bench_scale.py --quick    # smaller sizes, for a look
    python benchmarks/bench_scale.py chain comb # some tables only

Tables: ``chain`` (N parallelograms in series: analyze against one dense SVD of
the whole Jacobian, growth exponents), ``ladder`` (N cells of three parallel
uprights, the same), ``loop`` (one closed loop of N revolutes, spatial and planar:
analyze in process and the whole ``mobility analyze --json`` command, CPU, growth
exponents and the command's peak memory), ``comb`` (one big block: analyze and the
whole command against one dense SVD and one pivoted QR of that block), ``threads`` (the default BLAS
threads against one thread and all cores), ``trees`` (the whole ``analyze --json``
command on trees of 5,000 and 10,000 bodies against ``import numpy`` and PyYAML's C loader,
and a 40,000-link URDF's refusal), ``exact`` (``--exact``
against the float analysis), ``output`` (JSON size), ``startup`` (wall time of
``mobility analyze`` on a small file) and ``grasp`` (form closure, frictional
form closure, force closure and quality at 64 and 256 hard fingers) and ``hand``
(a sphere held by N three-joint fingers: ``mobility grasp`` against one dense SVD
of the hand Jacobian J of the same size, growth exponents, with ε within the
analysis' facet budget and exactly) and ``summary`` (each scale target at its size,
against its baseline, met or not).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.generators import (chain_model, comb, comb_model, ladder_model, loop, loop_model,  # noqa: E402
                                   net_model, sphere_grasp_model)
from mobility.mechanism.analysis import analyze  # noqa: E402
from mobility.mechanism.constraints import build_system  # noqa: E402


def cpu(f, repeat=1):
    """Median CPU seconds of f() and its last result."""
    times, out = [], None
    for _ in range(repeat):
        t = time.process_time()
        out = f()
        times.append(time.process_time() - t)
    return statistics.median(times), out


def one_thread():
    from threadpoolctl import threadpool_limits
    return threadpool_limits(limits=1, user_api="blas")


def exponent(sizes, times):
    return [math.log(times[i + 1] / times[i]) / math.log(sizes[i + 1] / sizes[i]) if times[i] > 0 else float("nan")
            for i in range(len(sizes) - 1)]


def table(title, head, rows):
    print(f"\n## {title}\n")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(str(x) for x in r) + " |")
    sys.stdout.flush()


def bench_series(title, gen, sizes, dense_upto, repeat):
    """A family of many small blocks (``gen(n)``): analyze against one dense SVD of
    the whole Jacobian, with growth exponents."""
    rows, ts = [], []
    for n in sizes:
        m = gen(n)
        t, r = cpu(lambda: analyze(m), repeat)
        ts.append(t)
        J = build_system(m).jacobian()
        dense = ""
        ratio = ""
        if n <= dense_upto:
            with one_thread():
                td, s = cpu(lambda: np.linalg.svd(J.toarray(), compute_uv=False))
            rank = int(np.sum(s > 1e-9 * s[0]))
            assert rank == r.rank, (rank, r.rank)
            dense, ratio = f"{td:.2f}", f"{td / t:.0f}× faster"
        rows.append([n, f"{J.shape[0]} × {J.shape[1]}", len(r.blocks), r.mobility, r.dependent, f"{t:.2f}",
                     dense, ratio])
    ex = exponent(sizes, ts)
    for i, e in enumerate(ex):
        rows[i + 1].append(f"{e:.2f}")
    rows[0].append("")
    fit = float(np.polyfit(np.log(sizes), np.log(ts), 1)[0]) if len(sizes) > 1 else float("nan")
    table(f"{title} (one-thread dense SVD of the whole Jacobian as baseline); "
          f"least-squares growth exponent over all N: {fit:.2f}",
          ["N", "rows × cols", "blocks", "mobility", "dependent", "analyze (s)", "dense SVD (s)", "ratio",
           "growth exponent"], rows)


#: ``python -m mobility ARGS`` that writes its peak resident memory (VmHWM, kB) to stderr at
#: exit: the child's own rusage maxrss would include the benchmark's memory at the fork.
_PEAK = ("import runpy, sys\nsys.argv = ['mobility'] + sys.argv[1:]\ntry:\n"
         "    runpy.run_module('mobility', run_name='__main__')\nfinally:\n"
         "    hwm = [l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM')]\n"
         "    print('peak_kb', hwm[0] if hwm else 0, file=sys.stderr)\n")


def command_cpu(path, repeat=1, command="analyze"):
    """(median CPU s, peak resident MB) of ``python -m mobility COMMAND --json path``, one
    BLAS thread: CPU from the child's rusage (os.wait4), file to output; the peak from
    the child's VmHWM (Linux; 0 elsewhere)."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1",
               PYTHONPATH=str(ROOT))
    cpus, peak = [], 0.0
    for _ in range(repeat):
        proc = subprocess.Popen([sys.executable, "-c", _PEAK, command, "--json", str(path)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, text=True)
        err = proc.stderr.read()
        _, status, ru = os.wait4(proc.pid, 0)
        assert status == 0, (status, err[-2000:])
        cpus.append(ru.ru_utime + ru.ru_stime)
        kb = [line.split()[1] for line in err.splitlines() if line.startswith("peak_kb")]
        peak = max(peak, float(kb[-1]) / 1024.0 if kb else 0.0)
    return statistics.median(cpus), peak


def bench_loop(sizes, repeat):
    """One closed loop of N revolutes (generators.loop), spatial and planar: analyze in
    process (one BLAS thread) and the whole command, with growth exponents and the
    command's peak memory. Targets: exponent ≤ 1.2, ≤ 1 s CPU and ≤ 300 MB at N = 1,000."""
    import tempfile

    rows = []
    with one_thread():
        analyze(loop_model(330))  # lazy imports out of the timing (the network route's, from 317 bodies)
        analyze(loop_model(330, planar=True))
    for planar in (False, True):
        ts, tcs = [], []
        for n in sizes:
            m = loop_model(n, planar)
            with one_thread():
                t, r = cpu(lambda: analyze(m), repeat)
            assert r.mobility == n - (3 if planar else 6) and r.dependent == 0 and r.clear, (n, r)
            with tempfile.TemporaryDirectory() as tmp:
                f = Path(tmp) / f"loop{n}.yaml"
                f.write_text(loop(n, planar))
                tc, mb = command_cpu(f, repeat)
            ts.append(t)
            tcs.append(tc)
            b = r.blocks[0]
            rows.append([f"{'planar' if planar else 'spatial'} {n}", f"{b.rows} × {b.columns}", r.mobility,
                         b.evidence, f"{t:.2f}", "", f"{tc:.2f}", "", f"{mb:.0f}"])
            print("  loop", " | ".join(str(x) for x in rows[-1]), file=sys.stderr, flush=True)
        for i, (ea, ec) in enumerate(zip(exponent(sizes, ts), exponent(sizes, tcs))):
            rows[len(rows) - len(sizes) + i + 1][5] = f"{ea:.2f}"
            rows[len(rows) - len(sizes) + i + 1][7] = f"{ec:.2f}"
        if len(sizes) > 1:  # the least-squares exponent over all N (single steps are noisy under load)
            fa = float(np.polyfit(np.log(sizes), np.log(ts), 1)[0])
            fc = float(np.polyfit(np.log(sizes), np.log(tcs), 1)[0])
            rows.append([f"{'planar' if planar else 'spatial'}: fit over all N", "", "", "", "", f"{fa:.2f}",
                         "", f"{fc:.2f}", ""])
    table("one closed loop of N revolutes (CPU s, one BLAS thread; targets: exponent ≤ 1.2, "
          "≤ 1 s and ≤ 300 MB at N = 1,000)",
          ["loop", "block", "mobility", "evidence", "analyze (s)", "growth exponent",
           "`analyze --json` command (s)", "growth exponent", "command peak (MB)"], rows)


def bench_comb(sizes, repeat):
    """One big block: analyze and the whole command against one dense SVD and one pivoted
    QR of the block, one BLAS thread. Targets: analyze ≤ 1× one SVD, the command ≤ 2× one
    SVD + 0.3 s. Each ratio is of figures from the same run (medians of ``repeat``; an SVD
    or QR over 5 s is run once), and the table says the load average it ran at."""
    import scipy.linalg
    import tempfile

    rows = []
    loads = [os.getloadavg()[0]]
    for n in sizes:
        m = comb_model(n)
        s = build_system(m)
        (block,), _, _ = s.blocks()
        A = s.block_matrix(block)
        with one_thread():
            if n == sizes[0]:
                analyze(comb_model(60))  # lazy imports out of the timing
            t, r = cpu(lambda: analyze(m), repeat)
            t_svd, _ = cpu(lambda: np.linalg.svd(A, compute_uv=False), 1)
            if repeat > 1 and t_svd < 5.0:
                t_svd, _ = cpu(lambda: np.linalg.svd(A, compute_uv=False), repeat)
            t_qr, _ = cpu(lambda: scipy.linalg.qr(A, pivoting=True, mode="r"), 1 if t_svd >= 5.0 else repeat)
        assert r.dependent == n - 1 and r.mobility == 1 and len(r.dependencies) == n - 1
        with tempfile.TemporaryDirectory() as tmp:
            f = Path(tmp) / f"comb{n}.yaml"
            f.write_text(comb(n))
            tc, mb = command_cpu(f, repeat)
        loads.append(os.getloadavg()[0])
        rows.append([n, f"{A.shape[0]} × {A.shape[1]}", r.blocks[0].evidence, f"{t:.2f}", f"{t_svd:.2f}",
                     f"{t_qr:.2f}", f"{t / t_svd:.2f}×", f"{t / t_qr:.2f}×", f"{tc:.2f}",
                     f"{tc / (2 * t_svd + 0.3):.2f}×", f"{mb:.0f}"])
        print("  comb", " | ".join(str(x) for x in rows[-1]), file=sys.stderr, flush=True)
    table("comb of N + 1 cranks: one block (one BLAS thread); analyze names every dependent and its self-stress "
          f"(targets: analyze / SVD ≤ 1, command / (2 SVD + 0.3 s) ≤ 1; load average "
          f"{min(loads):.1f}–{max(loads):.1f})",
          ["N", "block", "evidence", "analyze (s)", "SVD of block (s)", "pivoted QR (s)", "analyze / SVD",
           "analyze / QR", "`analyze --json` command (s)", "command / (2 SVD + 0.3 s)", "command peak (MB)"], rows)


def bench_threads(n, repeat):
    from threadpoolctl import threadpool_limits

    from mobility.linalg import big_matrix_threads
    m = comb_model(n)
    c = chain_model(n // 2)
    analyze(m)  # warm up (imports, thread pools)
    out = []
    for label, env in (("default (chooses)", None), ("one thread", "1"), ("all cores", str(os.cpu_count()))):
        if env is None:
            os.environ.pop("MOBILITY_THREADS", None)
        else:
            os.environ["MOBILITY_THREADS"] = env
        with threadpool_limits(limits=os.cpu_count(), user_api="blas"):
            t1 = time.perf_counter()
            analyze(m)
            w1 = time.perf_counter() - t1
            t2 = time.perf_counter()
            analyze(c)
            w2 = time.perf_counter() - t2
        out.append([label, big_matrix_threads(), f"{w1:.2f}", f"{w2:.2f}"])
    os.environ.pop("MOBILITY_THREADS", None)
    table(f"BLAS threads (wall seconds; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)",
          ["setting", "threads for a big block", f"comb {n}", f"chain {n // 2}"], out)


def _child_cpu(cmd, repeat=1):
    """Median CPU seconds (user + system, the child's rusage) of a command, and its exit status."""
    import resource
    times, rc = [], 0
    for _ in range(repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        times.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(times), rc


def bench_trees(repeat, quick=False):
    """Trees (and free bodies), file to output: the CPU of ``python -m mobility analyze --json FILE``
    (a child process: interpreter, imports, reading, validation, analysis, report),
    its stages in process, and two baselines of the same run: ``python -c "import
    numpy"`` (the floor of any command) and ``yaml.load`` of the same file with
    PyYAML's C loader (the floor of reading it). The 10,000-body tree is the model
    budget's (10,000 bodies with ground) and, named joints with points and axes,
    199,988 values: just within the document budget of 200,000 (docs/format.md).
    The 40,000-link URDF is above the model budget: its refusal is timed."""
    import tempfile

    import yaml

    from benchmarks.bench_importers import urdf_chain
    from benchmarks.generators import to_yaml, tree_dict
    from mobility.documents import read_document
    from mobility.validate import document_model

    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    t_numpy, _ = _child_cpu([sys.executable, "-c", "import numpy"], max(3, repeat))
    cases = [("open spatial chain", "serial", 1000 if quick else 5000),
             ("binary tree", "binary", 2000 if quick else 9999),
             ("star", "star", 1000 if quick else 5000),
             ("floating bodies", "floating", 1000 if quick else 5000)]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, shape, n in cases:
            d = tree_dict(n, shape)
            f = Path(tmp) / f"{shape}{n}.yaml"
            f.write_text(to_yaml(d))
            text = f.read_text()
            t_yaml, _ = cpu(lambda: yaml.load(text, Loader=loader), repeat)
            t_read, doc = cpu(lambda: read_document(text, str(f)), repeat)
            t_val, m = cpu(lambda: document_model(doc, str(f), Path(tmp)), repeat)
            t_an, r = cpu(lambda: analyze(m), repeat)
            t_rep, _ = cpu(lambda: json.dumps(r.to_dict(), indent=2), repeat)
            t_cmd, rc = _child_cpu([sys.executable, "-m", "mobility", "analyze", "--json", str(f)], repeat)
            assert rc == 0 and r.dependent == 0 and r.mobility == n * (6 if shape == "floating" else 1), rc
            rows.append([f"{label} of {n + 1:,} bodies", r.mobility, len(r.blocks), f"{t_cmd:.2f}",
                         f"{1e3 * t_cmd / n:.2f}", f"{t_read:.2f}", f"{t_val:.2f}", f"{t_an:.2f}", f"{t_rep:.2f}",
                         f"{t_yaml:.2f}", f"{t_cmd / t_yaml:.1f}×", f"{t_cmd / t_numpy:.1f}×"])
            print("  trees", " | ".join(str(x) for x in rows[-1]), file=sys.stderr, flush=True)
        f = Path(tmp) / "chain_40000.urdf"
        f.write_text(urdf_chain(40_000))
        t_urdf, rc = _child_cpu([sys.executable, "-m", "mobility", "analyze", "--json", str(f),
                                 "--max-bytes", str(64 * 2**20)], repeat)
        assert rc == 2, rc
        rows.append(["URDF chain of 40,001 links (refused: above the model budget)", "-", "-", f"{t_urdf:.2f}",
                     "-", "-", "-", "-", "-", "-", "-", f"{t_urdf / t_numpy:.1f}×"])
    table(f"trees, file to output (CPU s; `python -c 'import numpy'`: {t_numpy:.2f} s in this run)",
          ["model", "mobility", "blocks", "`analyze --json` (whole command)", "ms per body", "read", "validate",
           "analyze", "report (to_dict + JSON)", "yaml.load, C loader", "command / C loader",
           "command / import numpy"], rows)


def bench_exact(sizes, repeat):
    """--exact against the float analysis of the same model (one BLAS thread),
    with the exact elimination of every block alone, by the route ``auto``
    picks and without python-flint (MOBILITY_FLINT=0: the pure-Python/sympy
    fallback)."""
    import mobility.exact_rank as exact

    analyze(comb_model(2), exact=True)  # sympy's and flint's imports out of the timing
    for method in ("sparse", "flint", "sympy") if exact._flint() else ("sparse", "sympy"):
        exact.exact_row_profile([[1, 2], [3, 4]], method=method)
    rows = []
    for name, gen, n in [("comb", comb_model, k) for k in sizes] + [("chain", chain_model, k) for k in sizes]:
        m = gen(n)
        s = build_system(m)
        blocks, _, _ = s.blocks()
        exact_rows = [s.exact_block_rows(b) for b in blocks]
        with one_thread():
            tf, rf = cpu(lambda: analyze(m), repeat)
            te, re_ = cpu(lambda: analyze(m, exact=True), repeat)
            tx, _ = cpu(lambda: [exact.exact_row_profile(a) for a in exact_rows], repeat)
            exact.USE_FLINT = False
            try:
                tn, rn = cpu(lambda: analyze(m, exact=True), repeat)
            finally:
                exact.USE_FLINT = True
        assert re_.rank == rf.rank == rn.rank and re_.exact["agrees"]
        assert [c.index for c in re_.dependent_constraints] == [c.index for c in rf.dependent_constraints]
        big = max(blocks, key=lambda b: len(b.rows))
        rows.append([f"{name} {n}", f"{len(blocks)} (largest {len(big.rows)} × {s.d * len(big.bodies)})",
                     f"{tf:.2f}", f"{te:.2f}", f"{te / tf:.2f}×", f"{tx:.3f}", f"{tn:.2f}", f"{tn / tf:.2f}×"])
        print("  exact", " | ".join(str(x) for x in rows[-1]), file=sys.stderr, flush=True)
    table("--exact against the float analysis (one BLAS thread; every dependent equation named the same)",
          ["model", "blocks", "float (s)", "exact (s)", "ratio", "exact elimination alone (s)",
           "exact without flint (s)", "ratio without flint"], rows)
    # The routes of the exact elimination on one block that fills in (a net of four-bars,
    # 3-decimal geometry): the sparse fraction-free greedy, flint's dense rref, sympy's rref.
    flint = exact._flint()
    rows = []
    for k in ([6, 8] if max(sizes) < 50 else [8, 12, 16]):
        m = net_model(k)
        s = build_system(m)
        blocks, _, _ = s.blocks()
        big = max(blocks, key=lambda b: len(b.rows))
        A = s.exact_block_rows(big)
        with one_thread():
            tf, rf = cpu(lambda: analyze(m), 1)
            te, re_ = cpu(lambda: analyze(m, exact=True), 1)
        assert re_.rank == rf.rank
        ts, keep = cpu(lambda: exact.exact_row_profile(A, method="sparse"), repeat)
        tl = tq = "(not run)"
        if flint is not None:
            t, (kl, _) = cpu(lambda: exact.exact_row_profile(A, method="flint"), 1)
            assert kl == keep[0]
            tl = f"{t:.2f}"
        if k <= 12:  # sympy's sparse Gauss-Jordan over QQ: 190 s at k = 16
            t, (kq, _) = cpu(lambda: exact.exact_row_profile(A, method="sympy"), 1)
            assert kq == keep[0]
            tq = f"{t:.2f}"
        rows.append([f"net {k}", f"{len(A)} × {s.d * len(big.bodies)}", f"{tf:.2f}", f"{te:.2f}",
                     f"{te / tf:.2f}×", f"{ts:.3f}", tl, tq])
        print("  exact", " | ".join(str(x) for x in rows[-1]), file=sys.stderr, flush=True)
    table("--exact routes on a block that fills in (net of k × k bodies, 3-decimal points)",
          ["model", "block", "float (s)", "exact (s)", "ratio", "sparse fraction-free (s)",
           "flint fmpz_mat.rref (s)", "sympy DomainMatrix.rref (s)"], rows)


def bench_output(n):
    m = chain_model(n)
    r = analyze(m)
    t0 = time.process_time()
    default = json.dumps(r.to_dict(), indent=2)
    t_default = time.process_time() - t0
    small = chain_model(50)
    rs = analyze(small)
    d50 = len(json.dumps(rs.to_dict(detail=True), indent=2))
    c50 = len(json.dumps(rs.to_dict(), indent=2))
    table("output size (JSON, indent 2)",
          ["model", "default", "--detail", "encode default (s)"],
          [[f"chain {n}", f"{len(default) / 1e6:.2f} MB", "(not built: grows as N²)", f"{t_default:.2f}"],
           ["chain 50", f"{c50 / 1e3:.0f} kB", f"{d50 / 1e3:.0f} kB", ""]])


def bench_startup(repeat):
    f = ROOT / "mechanisms" / "four_bar_planar.yaml"
    walls = []
    for _ in range(max(3, repeat)):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "mobility", "analyze", str(f)], check=True, capture_output=True)
        walls.append(time.perf_counter() - t)
    t = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import numpy"], check=True)
    numpy_only = time.perf_counter() - t
    table("startup (wall seconds)", ["command", "median", "python -c 'import numpy' alone"],
          [["mobility analyze four_bar_planar.yaml", f"{statistics.median(walls):.2f}", f"{numpy_only:.2f}"]])


def bench_grasp(sizes, repeat=1):
    """A unit sphere held by N hard fingers (generators.sphere_grasp): each analysis
    of ``mobility grasp`` alone, the whole command (wall, JSON and text), and two
    baselines of the same run: one dense SVD of G with its full null space (what
    any N(G) basis costs) and, up to 64 contacts, the whole 6-D Qhull hull that ε
    used to need."""
    import tempfile
    from mobility.grasp import analyze_grasp
    from mobility.grasp import closure as cl
    from mobility.grasp.blocks import normal_columns
    from mobility.grasp import quality as ql
    from mobility.grasp import security as se
    from mobility.grasp.classes import grasp_classes
    from mobility.grasp.matrices import grasp_matrices
    from mobility.linalg import blas_threads
    from benchmarks.generators import sphere_grasp

    rows, base = [], []
    for n in sizes:
        m = sphere_grasp_model(n)
        with blas_threads(0):
            t_m, gm = cpu(lambda: grasp_matrices(m), repeat)
            t_c, _ = cpu(lambda: grasp_classes(gm), repeat)
            Gs, Js = gm.dimensionless()
            bs, _ = se.contact_blocks(gm, m, scaled=True)
            bw, _ = se.contact_blocks(gm, m, scaled=False)
            t_f, _ = cpu(lambda: cl.form_closure(normal_columns(Gs, bs)), repeat)
            t_ffc, _ = cpu(lambda: (cl.frictional_form_closure(Gs, bs, method="exact"),
                                    cl.frictional_form_closure(Gs, bs, method="linear")), repeat)
            t_fc, _ = cpu(lambda: cl.force_closure(Gs, Js, bs), repeat)
            t_q, e = cpu(lambda: (ql.epsilon(gm.G, bw, norm="L1", edges=8, torque_scale=1.0),
                                  ql.sigma_min(gm.G, torque_scale=1.0)), repeat)
            t_all, res = cpu(lambda: analyze_grasp(m), repeat)
            t_svd, _ = cpu(lambda: np.linalg.svd(Gs, full_matrices=True), max(repeat, 3))
            t_hull = None
            if n <= 64:
                W = ql.primitive_wrenches(gm.G, bw, edges=8, torque_scale=1.0)
                t_hull, _ = cpu(lambda: ql._qhull(W.T), repeat)
        with tempfile.TemporaryDirectory() as tmp:
            f = Path(tmp) / f"sphere{n}.yaml"
            f.write_text(sphere_grasp(n))
            walls, sizes_out = [], {}
            for flag in ("--json", None):
                t = time.perf_counter()
                out = subprocess.run([sys.executable, "-m", "mobility", "grasp", str(f)] + ([flag] if flag else []),
                                     capture_output=True, text=True, check=True).stdout
                walls.append(time.perf_counter() - t)
                sizes_out[flag or "text"] = (len(out.encode()), out.count("\n"))
        rows.append([n, f"{t_m + t_c:.3f}", f"{t_f:.3f}", f"{t_ffc:.3f}", f"{t_fc:.3f}", f"{t_q:.3f}",
                     f"{t_all:.2f}", bracket(res.security.epsilon_l1), f"{walls[0]:.2f}",
                     f"{sizes_out['--json'][0] / 1e6:.2f} MB",
                     f"{sizes_out['text'][1]} lines"])
        base.append([n, f"{t_svd:.4f}", f"{(t_m + t_c) / t_svd:.0f}x" if t_svd > 0 else "-",
                     "-" if t_hull is None else f"{t_hull:.2f}",
                     "-" if t_hull is None else f"{t_q / t_hull:.2f}x", f"{e[0].epsilon:.6f}"])
    table("grasps: a sphere held by N hard fingers (CPU s, one BLAS thread; target: each analysis < 1 s at 64)",
          ["contacts", "matrices + classes", "form closure", "frictional form closure (exact + 8-edge)",
           "force closure", "quality (ε L1 exact + σ_min)", "analyze_grasp in all",
           "its ε L1 (exact within its facet budget, else certified bounds)", "`mobility grasp --json` wall",
           "JSON", "text"], rows)
    table("grasp baselines in the same run",
          ["contacts", "one dense SVD of G (full V)", "matrices + classes / SVD",
           "whole 6-D hull (Qhull, the old ε)", "ε now / whole hull", "ε L1"], base)


def bracket(e):
    """An EpsilonResult's ε, or its certified bounds [lower, upper]."""
    return f"{e.epsilon:.6f}" if e.exact else f"[{e.epsilon:.4f}, {e.epsilon_upper:.4f}]"


def bench_hand(sizes, repeat=1):
    """A unit sphere held by N three-revolute fingers from ground (generators.hand):
    the grasp matrices and classes, closure (form, frictional both ways, force), ε as
    the analysis finds it (exact within ``quality.ANALYSIS_FACET_BUDGET`` facets,
    else certified bounds), ``analyze_grasp`` in all, the exact ε (``--epsilon
    exact``, ``quality.epsilon``'s default) and the mechanism analysis (``analyze``,
    in process, without the report), against the baseline of the same run: one dense
    SVD of J (3N × 3N) with its vectors, what any dense treatment of J costs."""
    from mobility.grasp import analyze_grasp
    from mobility.grasp import closure as cl
    from mobility.grasp import quality as ql
    from mobility.grasp import security as se
    from mobility.grasp.blocks import normal_columns
    from mobility.grasp.classes import grasp_classes
    from mobility.grasp.matrices import grasp_matrices
    from mobility.linalg import blas_threads
    from benchmarks.generators import hand_model

    rows, t_alls, t_ne = [], [], []
    for n in sizes:
        m = hand_model(n)
        with blas_threads(0):
            t_mc, gm = cpu(lambda: (lambda g: (grasp_classes(g), g)[1])(grasp_matrices(m)), repeat)
            Gs, Js = gm.dimensionless()
            bs, _ = se.contact_blocks(gm, m, scaled=True)
            bw, _ = se.contact_blocks(gm, m, scaled=False)
            t_cl, _ = cpu(lambda: (cl.form_closure(normal_columns(Gs, bs)),
                                   cl.frictional_form_closure(Gs, bs, method="exact"),
                                   cl.frictional_form_closure(Gs, bs, method="linear"),
                                   cl.force_closure(Gs, Js, bs)), repeat)
            t_e, e = cpu(lambda: ql.epsilon(gm.G, bw, norm="L1", edges=8, torque_scale=1.0,
                                            facet_budget=ql.ANALYSIS_FACET_BUDGET), repeat)
            t_all, _ = cpu(lambda: analyze_grasp(m), repeat)
            t_ex, ex = cpu(lambda: ql.epsilon(gm.G, bw, norm="L1", edges=8, torque_scale=1.0), 1)
            t_an, _ = cpu(lambda: analyze(m), repeat)
            t_svd, _ = cpu(lambda: np.linalg.svd(Js, full_matrices=True), max(repeat, 3))
        t_alls.append(t_all)
        t_ne.append(t_mc + t_cl)
        rows.append([n, f"{gm.J.shape[0]} × {gm.J.shape[1]}", f"{t_mc:.3f}", f"{t_cl:.3f}", f"{t_e:.2f}",
                     bracket(e), f"{t_all:.2f}", f"{t_ex:.2f}", bracket(ex), f"{t_svd:.3f}",
                     f"{(t_mc + t_cl) / t_svd:.2f}x" if t_svd > 0 else "-", f"{t_an:.2f}"])
    ex_all, ex_ne = exponent(sizes, t_alls), exponent(sizes, t_ne)
    for i, r in enumerate(rows):
        r.insert(9, "" if i == 0 else f"{ex_all[i - 1]:.2f} / {ex_ne[i - 1]:.2f}")
    table(f"hand of N three-joint fingers on a sphere (CPU s, one BLAS thread, load average "
          f"{os.getloadavg()[0]:.1f}; target: analyze_grasp ≤ 1 s at 300)",
          ["fingers", "J", "matrices + classes", "closure (form, frictional ×2, force)",
           f"ε L1 in the analysis ({ql.ANALYSIS_FACET_BUDGET:,}-facet budget)", "its ε (or certified bounds)",
           "`analyze_grasp` in all", "exact ε L1 (`--epsilon exact`)", "exact ε",
           "growth exponent (all / matrices + classes + closure)",
           "one dense SVD of J (with vectors)", "(matrices + classes + closure) / SVD",
           "`analyze` (mechanism, no report)"], rows)


def _sparse_limit(A):
    """CPU s of a Q-less rank-revealing sparse QR of the sparse A (SuiteSparseQR
    through the optional ``sparseqr`` package), or None when it is not installed."""
    try:
        import sparseqr  # type: ignore[import-not-found]
    except ImportError:
        return None
    t, _ = cpu(lambda: sparseqr.rz(A, np.zeros(A.shape[0])), 3)
    return t


def bench_summary(repeat):
    """The scale targets in one table, each against its baseline of the same run:
    one closed loop of 1,000 revolutes (spatial and planar: the whole command ≤ 1 s CPU
    and ≤ 300 MB; within 5× of a sparse QR when the optional package is installed),
    the comb of 200, 400 and 1,600 cranks (analyze ≤ 1× one dense SVD of its block, the
    command ≤ 2 SVD + 0.3 s), the open chain of 5,000 bodies (the command ≤ 1 s) and the hand of
    300 fingers (``analyze_grasp`` ≤ 1 s). The growth exponents are the ``loop``,
    ``comb`` and ``hand`` tables'."""
    import tempfile

    from benchmarks.generators import hand, hand_model, to_yaml, tree_dict
    from mobility.grasp import analyze_grasp

    rows = []
    t_numpy, _ = _child_cpu([sys.executable, "-c", "import numpy"], max(3, repeat))
    with tempfile.TemporaryDirectory() as tmp:
        for planar in (False, True):
            n = 1000
            m = loop_model(n, planar)
            s = build_system(m)
            (block,), _, _ = s.blocks()
            A = s.block_sparse(block)  # its sparse limit's input: not the 240 MB of the dense block
            with one_thread():
                analyze(loop_model(330, planar))
                t, r = cpu(lambda: analyze(m), repeat)
            f = Path(tmp) / f"loop{n}.yaml"
            f.write_text(loop(n, planar))
            tc, mb = command_cpu(f, repeat)
            limit = _sparse_limit(A)
            rows.append([f"one {'planar' if planar else 'spatial'} closed loop of {n:,} bodies",
                         f"{A.shape[0]} × {A.shape[1]}", f"{t:.2f}", f"{tc:.2f}", f"{mb:.0f}",
                         "not installed" if limit is None else f"{limit:.3f}",
                         f"command {tc:.2f} s {'≤' if tc <= 1.0 else '>'} 1 s" if limit is None else
                         f"command / sparse QR {tc / limit:.1f}× (≤ 5×)",
                         "met" if (tc <= 1.0 if limit is None else tc <= 5 * limit) and mb <= 300 else "not met"])
            print("  summary", " | ".join(rows[-1]), file=sys.stderr, flush=True)
        for n in (200, 400, 1600):  # the target holds "at every N" of 200 … 1,600: its ends and 400
            m = comb_model(n)
            s = build_system(m)
            (block,), _, _ = s.blocks()
            A = s.block_matrix(block)
            with one_thread():
                analyze(comb_model(60))
                t_svd, _ = cpu(lambda: np.linalg.svd(A, compute_uv=False), repeat if n < 1600 else min(repeat, 2))
                t, r = cpu(lambda: analyze(m), repeat)
            f = Path(tmp) / f"comb{n}.yaml"
            f.write_text(comb(n))
            tc, mb = command_cpu(f, repeat)
            ok = t <= t_svd and tc <= 2 * t_svd + 0.3
            rows.append([f"comb of {n:,} cranks", f"{A.shape[0]} × {A.shape[1]}", f"{t:.2f}", f"{tc:.2f}",
                         f"{mb:.0f}", f"one dense SVD {t_svd:.3f}", f"analyze / SVD {t / t_svd:.2f}×, command / "
                         f"(2 SVD + 0.3 s) {tc / (2 * t_svd + 0.3):.2f}×", "met" if ok else "not met"])
            print("  summary", " | ".join(rows[-1]), file=sys.stderr, flush=True)
        n = 5000
        f = Path(tmp) / f"chain{n}.yaml"
        d = tree_dict(n, "serial")
        f.write_text(to_yaml(d))
        tc, mb = command_cpu(f, repeat)
        rows.append([f"open spatial chain of {n:,} bodies", "a tree", "", f"{tc:.2f}", f"{mb:.0f}", "",
                     f"command {tc:.2f} s {'≤' if tc <= 1.0 else '>'} 1 s", "met" if tc <= 1.0 else "not met"])
        print("  summary", " | ".join(rows[-1]), file=sys.stderr, flush=True)
        n = 300
        m = hand_model(n)
        t, res = cpu(lambda: analyze_grasp(m), repeat)
        t_exact, ex = cpu(lambda: analyze_grasp(m, epsilon="exact"), 1)
        e, e_ex = res.security.epsilon_l1, ex.security.epsilon_l1
        assert e.epsilon <= e_ex.epsilon <= e.epsilon_upper, (e, e_ex)
        f = Path(tmp) / f"hand{n}.yaml"
        f.write_text(hand(n))
        tc, mb = command_cpu(f, repeat, command="grasp")
        rows.append([f"hand of {n} fingers on one object", f"J {3 * n} × {3 * n}", f"{t:.2f}", f"{tc:.2f}",
                     f"{mb:.0f}", f"ε in [{e.epsilon:.4f}, {e.epsilon_upper:.4f}]; exact {e_ex.epsilon:.6f} "
                     f"({t_exact:.2f} s with it)", f"analyze_grasp {t:.2f} s {'≤' if t <= 1.0 else '>'} 1 s",
                     "met" if t <= 1.0 else "not met"])
    for r in rows:  # the machine's speed in this run: the floor of any command
        r.insert(4, f"{float(r[3]) / t_numpy:.1f}×")
    table("the scale targets (CPU s, one BLAS thread; commands: `mobility analyze --json`, the hand "
          f"`mobility grasp --json`, file to output; `python -c 'import numpy'` took {t_numpy:.2f} s in this run)",
          ["workload", "size", "in process (s)", "whole command (s)", "command / import numpy",
           "command peak (MB)", "baseline", "ratio / target", "target"], rows)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("tables", nargs="*", default=["chain", "ladder", "loop", "comb", "threads", "trees", "exact", "output",
                                                  "startup", "grasp", "hand", "summary"])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--comb", type=int, nargs="*", help="comb sizes (default 200 400 800 1600)")
    a = p.parse_args(argv)
    q = a.quick
    print(f"# bench_scale ({os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f})")
    for name in a.tables:
        if name == "chain":
            bench_series("chain of N parallelograms", chain_model, [50, 100, 200] if q else [100, 200, 400, 800],
                         100 if q else 200, a.repeat)
        elif name == "ladder":
            bench_series("ladder of N cells of three parallel uprights", ladder_model,
                         [50, 100, 200] if q else [100, 200, 400, 800], 100 if q else 200, a.repeat)
        elif name == "loop":
            bench_loop([250, 500] if q else [250, 500, 1000, 2000], 1)
        elif name == "comb":
            bench_comb(a.comb or ([100, 200] if q else [200, 400, 800, 1600]), 1 if q else a.repeat)
        elif name == "threads":
            bench_threads(200 if q else 400, a.repeat)
        elif name == "trees":
            bench_trees(1 if q else a.repeat, q)
        elif name == "exact":
            bench_exact([10, 20] if q else [25, 50, 100, 200], a.repeat)
        elif name == "output":
            bench_output(100 if q else 400)
        elif name == "startup":
            bench_startup(a.repeat)
        elif name == "grasp":
            bench_grasp([16, 64] if q else [64, 256], 1 if q else a.repeat)
        elif name == "summary":
            bench_summary(1 if q else a.repeat)
        elif name == "hand":
            bench_hand([25, 50, 100] if q else [50, 100, 200, 300], 1 if q else a.repeat)
        else:
            p.error(f"unknown table {name}")


if __name__ == "__main__":
    main()
