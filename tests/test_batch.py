"""mobility batch / sweep on Dask: records equal the single-file --json, bad files
are reported and never stop the others, input order is kept, a Grashof sweep finds
the closed-form change point, and a real scheduler + worker pair runs the job."""
import contextlib
import io
import json
import os
import random
import shutil
import socket
import subprocess
import sys
import time
from fractions import Fraction
from pathlib import Path

import pytest

from mobility import cli
from mobility.parallel import BATCH_KEYS, batch, check_out, write_records
from mobility.check import catalog_files
from mobility.errors import InputError
from mobility.format import loads_model
from mobility.sweeps import parse_vary, sweep, with_params

GRASHOF = Path(__file__).parent / "data" / "four_bar_grashof.yaml"


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    import logging
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def single_json(*argv):
    """What `mobility ... --json` prints for one file, run in this process: (exit, obj or stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(list(argv))
    return code, (json.loads(out.getvalue()) if code == 0 else err.getvalue().strip())


def without_batch_keys(rec):
    return {k: v for k, v in rec.items() if k not in BATCH_KEYS}


def test_catalog_analyze_records_equal_the_cli_json(client):
    files = catalog_files()
    records = batch(files, client=client)
    # the CLI itself, a separate process, all files at once: an array in argument order
    p = subprocess.run([sys.executable, "-m", "mobility", "analyze", *map(str, files), "--json"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    expected = json.loads(p.stdout)
    assert [r["file"] for r in records] == [str(f) for f in files]
    for rec, exp in zip(records, expected):
        assert rec["ok"] and rec["error"] is None and rec["seconds"] > 0
        assert without_batch_keys(rec) == exp, rec["file"]


def test_catalog_grasp_records_equal_the_cli_json_or_its_refusal(client):
    files = catalog_files()
    records = batch(files, "grasp", client=client)
    n_ok = 0
    for f, rec in zip(files, records):
        code, exp = single_json("grasp", str(f), "--json")
        if code == 0:
            n_ok += 1
            assert rec["ok"] and without_batch_keys(rec) == exp, f
        else:
            assert code == 2 and not rec["ok"] and exp == f"mobility: error: {rec['error']}", f
            assert set(rec) == set(BATCH_KEYS)
    assert 0 < n_ok < len(files)  # the catalog holds both grasps and mechanisms


def test_check_records_and_a_mismatch(client, tmp_path):
    good = catalog_files()[:3]
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(GRASHOF.read_text().replace("mobility: 1}", "mobility: 2}"))
    records = batch([*good, wrong], "check", client=client)
    for f, rec in zip(good, records):
        code, exp = single_json("check", str(f), "--json")
        assert code == 0 and without_batch_keys(rec) == {k: v for k, v in exp[0].items() if k not in BATCH_KEYS}
        assert rec["ok"]
    last = records[-1]
    assert not last["ok"] and last["error"] is None
    assert last["mismatches"] == [{"key": "mobility", "expected": 2, "found": 1}]


def test_folder_with_one_bad_file_gives_one_error_and_all_the_others(client, tmp_path):
    picked = catalog_files()[::6]
    for f in picked:
        shutil.copy(f, tmp_path / f.name)
    sub = tmp_path / "more"
    sub.mkdir()
    shutil.copy(GRASHOF, sub / GRASHOF.name)
    (tmp_path / "broken.yaml").write_text("bodies: [ground, a]\njoints: [{type: R, bodies: [a, a]}]\n")
    (tmp_path / "notes.txt").write_text("not a model file")
    records = batch([tmp_path], client=client)
    names = sorted([f.name for f in picked] + ["broken.yaml"]) + ["more/" + GRASHOF.name]
    assert [Path(r["file"]).relative_to(tmp_path).as_posix() for r in records] == names
    bad = [r for r in records if not r["ok"]]
    assert len(bad) == 1 and bad[0]["file"].endswith("broken.yaml")
    assert bad[0]["error"].startswith(str(tmp_path / "broken.yaml") + ": joints[0]")
    assert "\n" not in bad[0]["error"]
    assert all(r["ok"] and isinstance(r["mobility"], int) for r in records if r is not bad[0])


def test_input_order_kept_whatever_order_they_finish(client):
    files = catalog_files()
    slow = [f for f in files if f.stem in ("planar_shaky_triad", "closure_cube_seven_contacts")]
    order = slow + random.Random(7).sample(files, 12) * 2
    records = batch(order, client=client)
    assert [r["file"] for r in records] == [str(f) for f in order]
    by_file = {}
    for r in records:  # the same file twice gives the same answer
        assert without_batch_keys(by_file.setdefault(r["file"], r)) == without_batch_keys(r)


def test_outputs_and_refusals(tmp_path):
    recs = batch([GRASHOF, tmp_path / "missing.yaml"], client="inline")
    write_records(recs, tmp_path / "r.jsonl")
    lines = (tmp_path / "r.jsonl").read_text().splitlines()
    assert [json.loads(x) for x in lines] == recs
    pq = pytest.importorskip("pyarrow.parquet")
    write_records(recs, tmp_path / "r.parquet")
    table = pq.read_table(tmp_path / "r.parquet").to_pylist()
    assert [t["ok"] for t in table] == [True, False] and table[0]["mobility"] == 1
    assert json.loads(table[0]["dependent_constraints"]) == recs[0]["dependent_constraints"]
    with pytest.raises(InputError, match=r"\.jsonl or \.parquet"):
        check_out(tmp_path / "r.csv")


def test_batch_finite_equals_analyze_finite():
    # batch --finite gives each file's `analyze --finite --json` (here the change-point
    # four-bar: finite 1 on two branches, closed form; the Bennett linkage: finite 1)
    from mobility.check import catalog_path
    files = [catalog_path("four_bar_change_point"), catalog_path("bennett")]
    recs = batch(files, finite=True, client="inline")
    p = subprocess.run([sys.executable, "-m", "mobility", "analyze", *map(str, files), "--json", "--finite"],
                       capture_output=True, text=True, timeout=300)
    want = json.loads(p.stdout)
    for rec, w in zip(recs, want):
        assert rec["ok"] and rec["finite"] == w["finite"]
    assert [(r["finite"]["mobility"], r["finite"]["branch_count"]) for r in recs] == [(1, 2), (1, 1)]
    samples = sweep(GRASHOF, [parse_vary("g=3:3.5:2")], finite=True, client="inline").samples
    assert [s["finite_mobility"] for s in samples] == [1, 1]  # crank-rocker; change point: 1 (two branches)


def test_sweep_along_motion_finds_the_change_point():
    # Traced from the change point of the 5-2-4-3 four-bar (all pivots collinear): there
    # the instantaneous mobility is 2 (one dependent equation); any pose off the line has
    # rank 8 and mobility 1 (no three pivots collinear: closed form of a planar 4R)
    from mobility.check import catalog_path
    r = sweep(catalog_path("four_bar_change_point"), [], along_motion=6)
    assert [x["mobility"] for x in r.samples] == [2] + [1] * 6
    assert [c["changes"]["mobility"] for c in r.changes] == [[2, 1]]
    assert r.changes[0]["between"][0] == 0.0 and r.to_dict()["events"]
    # a crank-rocker traced from a regular pose stays regular
    r = sweep(catalog_path("four_bar_planar"), [], along_motion=8)
    assert all(x["ok"] and x["mobility"] == 1 and x["rank"] == 8 for x in r.samples) and not r.changes
    with pytest.raises(InputError, match="either --vary or --along-motion"):
        sweep(GRASHOF, [parse_vary("g=3:4:2")], along_motion=3)


def test_as_frame():
    pd = pytest.importorskip("pandas")
    import mobility
    df = mobility.batch([GRASHOF, GRASHOF], as_frame=True, client="inline")  # the lazy table
    assert isinstance(df, pd.DataFrame) and list(df["mobility"]) == [1, 1]


def test_parquet_refused_without_pyarrow(monkeypatch, tmp_path):
    import importlib.util
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "pyarrow" else real(n, *a))
    with pytest.raises(InputError, match="pyarrow"):
        check_out(tmp_path / "r.parquet")


# -- params ------------------------------------------------------------------

PARAMS = """
params: {L: 2, h: L/2}
space: planar
bodies: [ground, a]
joints: [{type: R, bodies: [ground, a], point: [h, "L*sqrt(3)/2"]}]
"""


def test_params_bind_names_in_order_and_are_overridden():
    m = loads_model(PARAMS)
    assert m.joints[0].point_q[0] == 1 and m.joints[0].point[1] == pytest.approx(3 ** 0.5)
    m = with_params(PARAMS, "<s>", None, {"L": 5})
    assert m.joints[0].point[0] == 2.5 and m.joints[0].point_q[0] == Fraction(5, 2)
    with pytest.raises(InputError, match=r"params\.x: expected a parameter the file declares"):
        with_params(PARAMS, "<s>", None, {"x": 1})
    with pytest.raises(InputError, match=r"params\.h: expected a finite number"):
        loads_model(PARAMS.replace("{L: 2, h: L/2}", "{h: L/2, L: 2}"))  # used before bound
    with pytest.raises(InputError, match=r"params\.pi: expected a parameter name"):
        loads_model(PARAMS.replace("{L: 2,", "{pi: 3, L: 2,"))
    # a chain of params squaring each other stays bounded (rounded to floats once large)
    chain = "{L: 2, p0: 3/7, " + ", ".join(f"p{k + 1}: p{k}*p{k}" for k in range(40)) + "}"
    m = loads_model(PARAMS.replace("{L: 2, h: L/2}", chain).replace("[h, ", "[p40, "))
    assert m.joints[0].point[0] == 0.0 and "joints[0].point[0]" in m.inexact
    with pytest.raises(InputError, match=r"params: expected a mapping"):
        loads_model(PARAMS.replace("{L: 2, h: L/2}", "[1, 2]"))


# -- sweeps --------------------------------------------------------------------

def grashof_file(tmp_path, a, b, c):
    text = GRASHOF.read_text().replace("a: 1\n", f"a: {a}\n").replace("b: 2.5\n", f"b: {b}\n") \
        .replace("c: 2\n", f"c: {c}\n")
    f = tmp_path / f"fourbar_{a}_{b}_{c}.yaml"
    f.write_text(text)
    return f


@pytest.mark.parametrize("a,b,c", [(1, 2.5, 2), (0.7, 3.1, 2.2), (1.3, 2.9, 3.4)])
def test_grashof_sweep_finds_the_change_point(tmp_path, client, a, b, c):
    # crank a shortest, ground g longest: the crank reaches 180° iff a + g <= b + c
    g_star = b + c - a
    start, stop, count = g_star - 0.83, g_star + 0.61, 13
    step = (stop - start) / (count - 1)
    r = sweep(grashof_file(tmp_path, a, b, c), [parse_vary(f"g={start}:{stop}:{count}")], client=client)
    ok_changes = [ch for ch in r.changes if "ok" in ch["changes"]]
    assert len(ok_changes) == 1
    lo, hi = ok_changes[0]["between"]
    assert lo < g_star < hi and hi - lo == pytest.approx(step)
    assert ok_changes[0]["changes"]["ok"] == [True, False]
    for s in r.samples:
        assert s["ok"] == (s["params"]["g"] < g_star)
        if s["ok"]:  # off the flat pose: one freedom, the loop's 3 × 3 block of full rank
            assert (s["mobility"], s["rank"], s["dependent"]) == (1, 8, 0) and s["smallest_kept"] > 0


def test_grashof_sweep_on_the_change_point_is_flat():
    # g = b + c − a = 3.5 is a sample: the four joints collinear, mobility 2 (rank 2 loop)
    r = sweep(GRASHOF, [parse_vary("g=3:4:5")], client="inline")
    by_g = {s["params"]["g"]: s for s in r.samples}
    assert (by_g[3.5]["mobility"], by_g[3.5]["dependent"]) == (2, 1)
    assert [s["ok"] for s in r.samples] == [True, True, True, False, False]
    assert [c["between"] for c in r.changes] == [[3.25, 3.5], [3.5, 3.75]]


def test_sweep_product_grid_and_refusals(tmp_path):
    r = sweep(GRASHOF, [parse_vary("g=3:3.5:2"), parse_vary("c=2:2.5:2")], client="inline")
    assert [tuple(s["params"].values()) for s in r.samples] == [(3, 2), (3, 2.5), (3.5, 2), (3.5, 2.5)]
    # g = 3.5, c = 2 flat (a + g = b + c); g = 3, c = 2.5: a + g = 4 < 5 fine
    assert [s["mobility"] for s in r.samples] == [1, 1, 2, 1]
    assert {(c["param"], tuple(c["between"])) for c in r.changes} == {("g", (3, 3.5)), ("c", (2, 2.5))}
    with pytest.raises(InputError, match=r"params\.zz: expected a parameter the file declares"):
        sweep(GRASHOF, [parse_vary("zz=0:1:3")], client="inline")
    for bad in ("g=1:2", "g=1:2:0", "g:1:2:3", "g=a:2:3", "g=1:2:1"):
        with pytest.raises(InputError, match="--vary"):
            parse_vary(bad)


# -- an existing cluster: a real scheduler and worker, as separate processes ---

def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_batch_on_a_separate_scheduler_and_worker(tmp_path):
    pytest.importorskip("distributed")
    bindir = Path(sys.executable).parent
    dask_cmd = [str(bindir / "dask")] if (bindir / "dask").exists() else [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ)
    env.pop("DASK_SCHEDULER_ADDRESS", None)
    procs = []
    try:
        procs.append(subprocess.Popen(dask_cmd + ["scheduler", "--host", "127.0.0.1", "--port", str(port),
                                                  "--no-dashboard"], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        procs.append(subprocess.Popen(dask_cmd + ["worker", address, "--nthreads", "1", "--no-dashboard",
                                                  "--host", "127.0.0.1"], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        from distributed import Client
        deadline = time.time() + 60
        while True:  # the scheduler up, then its worker registered
            try:
                with Client(address, timeout="5s") as c:
                    c.wait_for_workers(1, timeout=60)
                break
            except (OSError, TimeoutError):
                if time.time() > deadline:
                    raise
                time.sleep(0.5)
        files = [f for f in catalog_files() if f.stem.startswith(("four_bar", "planar", "door"))]
        out = tmp_path / "r.jsonl"
        p = subprocess.run([sys.executable, "-m", "mobility", "batch", *map(str, files), str(tmp_path / "nope.yaml"),
                            "--scheduler", address, "--out", str(out)], capture_output=True, text=True, env=env)
        assert p.returncode == 2, p.stderr  # one refused file
        assert f"{len(files) + 1} files: {len(files)} done, 1 refused" in p.stderr
        records = [json.loads(x) for x in out.read_text().splitlines()]
        expected = batch(files, client="inline")
        assert [without_batch_keys(r) for r in records[:-1]] == [without_batch_keys(r) for r in expected]
        assert not records[-1]["ok"] and "nope.yaml" in records[-1]["error"]
        # the environment variable picks the same cluster: its scheduler sees new transitions
        with Client(address, timeout="5s") as c:
            def transitions():
                return c.run_on_scheduler(lambda dask_scheduler: dask_scheduler.transition_counter)
            before = transitions()
            os.environ["DASK_SCHEDULER_ADDRESS"] = address
            try:
                again = batch(files[:2])
            finally:
                del os.environ["DASK_SCHEDULER_ADDRESS"]
            assert [without_batch_keys(r) for r in again] == [without_batch_keys(r) for r in expected[:2]]
            assert transitions() > before
    finally:
        for pr in reversed(procs):
            pr.terminate()
        for pr in procs:
            try:
                pr.wait(timeout=20)
            except subprocess.TimeoutExpired:
                pr.kill()


PINCH = """
name: disk pinched by two jaws, contacts at ±beta from the top, friction mu
params: {beta: 0.5, mu: 0.3}
space: planar
bodies: [ground, jaw1, jaw2, {name: disk, origin: [0, 0]}]
joints:
  - {name: slide1, type: prismatic, bodies: [ground, jaw1], axis: [1, 0]}
  - {name: slide2, type: prismatic, bodies: [ground, jaw2], axis: [1, 0]}
contacts:
  - {name: c1, model: hard_finger, bodies: [jaw1, disk], point: [cos(beta), sin(beta)],
     normal: [-cos(beta), -sin(beta)], friction: mu}
  - {name: c2, model: hard_finger, bodies: [jaw2, disk], point: [-cos(beta), sin(beta)],
     normal: [cos(beta), -sin(beta)], friction: mu}
object: disk
"""


def test_friction_sweep_finds_the_two_finger_closure_threshold(tmp_path):
    # Nguyen: two point contacts close the grasp iff the segment joining them lies strictly
    # inside both friction cones; here the chord is horizontal, at angle beta to each normal,
    # so force closure iff mu > tan(beta).
    import math
    f = tmp_path / "pinch.yaml"
    f.write_text(PINCH)
    r = sweep(f, [parse_vary("beta=0.3:0.7:3"), parse_vary("mu=0.2:0.9:15")], client="inline")
    for s in r.samples:
        assert s["ok"] and s["force_closure"] == (s["params"]["mu"] > math.tan(s["params"]["beta"]))
    fc = [c for c in r.changes if c["param"] == "mu" and "force_closure" in c["changes"]]
    assert len(fc) == 3
    for c in fc:
        lo, hi = c["between"]
        assert lo < math.tan(c["fixed"]["beta"]) < hi and hi - lo == pytest.approx(0.05)
        assert c["changes"]["force_closure"] == [False, True]


def test_progress_bar_only_when_asked_or_on_a_terminal(capsys):
    batch([GRASHOF], client="inline")  # stderr is not a terminal under pytest: no bar
    assert capsys.readouterr().err == ""
    batch([GRASHOF, GRASHOF], client="inline", progress=True)
    err = capsys.readouterr().err
    assert "files:" in err and "0/2" in err  # tqdm's bar (cleared when done)


def test_batch_grasp_epsilon_exact_equals_the_single_command(tmp_path):
    """A hand of 40 fingers: its ε is bracketed within the analysis' facet budget by
    default and exact with --epsilon exact, in batch as in `grasp --epsilon exact`;
    the mode with another command is refused."""
    from benchmarks.generators import hand

    f = tmp_path / "hand40.yaml"
    f.write_text(hand(40))
    default, = batch([f], "grasp", client="inline")
    exact, = batch([f], "grasp", epsilon="exact", client="inline")
    assert default["ok"] and exact["ok"]
    lo, hi = default["quality"]["epsilon_l1"]["epsilon"], default["quality"]["epsilon_l1"]["epsilon_upper"]
    assert default["quality"]["epsilon_l1"]["exact"] is False and lo < hi
    assert exact["quality"]["epsilon_l1"]["exact"] is True
    assert lo <= exact["quality"]["epsilon_l1"]["epsilon"] <= hi
    code, single = single_json("grasp", str(f), "--json", "--epsilon", "exact")
    assert code == 0 and without_batch_keys(exact) == single
    with pytest.raises(InputError, match="epsilon"):
        batch([f], "analyze", epsilon="exact", client="inline")
    code, err = single_json("batch", str(f), "--epsilon", "exact")
    assert code == 2 and "epsilon" in err
