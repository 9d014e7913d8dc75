"""Many files at once: one record a file, computed in parallel on Dask.

:func:`batch` runs ``analyze``, ``grasp`` or ``check`` on every file named
(folders walked) and returns one record a file, in input order whatever order
they finish in: the keys of that command's ``--json`` (built by the same
functions, :func:`command_json`) plus ``file``, ``ok``, ``error`` (the one-line
message of a refused file; a bad file never stops the others) and ``seconds``.

The engine is :mod:`dask.distributed`, nothing home-made: by default a
``LocalCluster`` of worker processes on this machine (``workers`` of them, one
thread each, quiet, no dashboard); with ``scheduler="tcp://host:8786"`` (or the
``DASK_SCHEDULER_ADDRESS`` environment variable) the same job runs on an existing
cluster. Workers receive file paths (or text) and build everything themselves:
python-fcl objects cannot be pickled. Workers must see the files at the same
paths (a shared file system on a cluster).

Tasks are chunks of files, not one task a file: a Dask task costs a few
milliseconds of scheduling and transfer (``benchmarks/bench_batch.py`` measures
it), as much as a small mechanism file takes to analyse. The first task on each
worker holds one item; from their measured seconds each later chunk is sized to
about :data:`TARGET_SECONDS` of work, but small enough that every worker gets
several chunks (load balance), and two chunks a worker are kept in flight.

Every file has its own time limit (:data:`FILE_TIME_LIMIT`, ``file_time_limit``;
the CLI's ``--file-time-limit``): a worker thread hands its files one at a time
to a child process of its own (started once, reused), waits for each record
at most that long, and on a file that overruns (a FIFO that never delivers,
an analysis that does not end) or a child that dies, ends the child, writes
that file's record (``ok: false``, ``error`` saying it was stopped after N s)
and starts a new child for the rest. One hanging file costs its limit, never
the other records.

A ``scheduler`` address must answer within :data:`CONNECT_TIMEOUT` seconds: a
TCP server that accepts the connection and never sends Dask's handshake is
refused then (Dask itself would wait for it forever).

Examples
--------
>>> from mobility.check import catalog_path
>>> recs = batch([catalog_path("four_bar_planar"), "no/such/file.yaml"], client="inline")
>>> [(r["ok"], r.get("mobility")) for r in recs]
[(True, 1), (False, None)]
>>> recs[1]["error"].startswith("no/such/file.yaml:")
True
"""
from __future__ import annotations

import json
import logging
import math
import os
import pickle
import selectors
import socket
import struct
import subprocess
import sys
import threading
import time
from collections import deque
from pathlib import Path
from typing import Callable, Iterable, Sequence

from mobility.errors import InputError

__all__ = ["COMMANDS", "TARGET_SECONDS", "FILE_TIME_LIMIT", "CONNECT_TIMEOUT", "batch", "command_json",
           "file_record", "input_files", "run_tasks", "to_plain", "write_records", "records_frame", "check_out"]

COMMANDS = ("analyze", "grasp", "check")
TARGET_SECONDS = 0.2    # work per task (≥ 50 ms: per-task overhead is a few ms)
FILE_TIME_LIMIT = 60.0  # seconds a file may take in a batch (the single command's --time-limit default)
CONNECT_TIMEOUT = 5.0   # seconds a --scheduler address has to answer
_CHILD_START = 120.0    # seconds a child process may take to start (imports), not counted to a file
BATCH_KEYS = ("file", "ok", "error", "seconds")


# -- one file -------------------------------------------------------------

def command_json(command: str, model, *, exact: bool = False, rtol: float | None = None,
                 finite: bool = False, epsilon: str = "bounded") -> dict:
    """The ``--json`` object of ``mobility COMMAND`` for one model (plain JSON types).

    ``command`` is ``"analyze"``, ``"grasp"`` or ``"check"``; ``epsilon`` the grasp's
    ε mode (``grasp --epsilon``). Raises InputError as the command does.
    """
    if command == "analyze":
        from mobility.tolerances import RTOL
        from mobility.mechanism.analysis import analyze

        d = analyze(model, exact=exact, rtol=RTOL if rtol is None else rtol, finite=finite).to_dict()
    elif command == "grasp":
        from mobility.grasp import analyze_grasp
        d = analyze_grasp(model, epsilon=epsilon).to_dict()
    elif command == "check":
        from mobility.check import check_model
        d = check_model(model, exact=exact).to_dict()
    else:
        raise InputError("<command line>", "--command", "one of " + ", ".join(COMMANDS), repr(command))
    return to_plain(d)


def to_plain(d):
    """A result dict with numpy arrays and scalars turned into JSON types, as
    ``--json`` prints it (``json.loads(json.dumps(d))``)."""
    from mobility.plain import json_default
    return json.loads(json.dumps(d, default=json_default))


def file_record(path, command: str = "analyze", options: dict | None = None) -> dict:
    """One file's record: ``file``, ``ok``, ``error``, the command's JSON keys, ``seconds``.

    Never raises for a bad file: a refused file (InputError) gets its one-line
    message in ``error``; an internal failure gets ``"internal error: ..."``.
    For ``check``, ``ok`` is the check's verdict (false on a mismatch, ``error`` null).
    """
    import contextlib
    import io

    from mobility.format import load_model
    from mobility.importers import files as model_files

    options = dict(options or {})
    verbose = bool(options.pop("verbose", False))
    t0 = time.perf_counter()
    rec: dict = {"file": str(path), "ok": True, "error": None}
    said = io.StringIO()
    saved, model_files.VERBOSE = model_files.VERBOSE, verbose
    try:
        with contextlib.redirect_stderr(said):  # the file's warnings go in its record
            rec.update(command_json(command, load_model(path), **options))
    except InputError as exc:
        rec.update(ok=False, error=str(exc))
    except Exception as exc:  # noqa: BLE001 - one bad file never aborts the others
        rec.update(ok=False, error=_internal(f"{type(exc).__name__}: {exc}"))
    finally:
        model_files.VERBOSE = saved
    rec["file"] = str(path)
    rec["seconds"] = time.perf_counter() - t0
    lines = [ln[len(WARNING):] for ln in said.getvalue().splitlines() if ln.startswith(WARNING)]
    if lines:
        rec["warnings"] = lines
    return rec


#: The prefix of a warning line (:func:`mobility.errors.warn`), left out of a record's ``warnings``.
WARNING = "mobility: warning: "


def _internal(message: str) -> str:
    """An internal failure's one line, bounded like the command line's (300 characters)."""
    message = " ".join(message.split())
    return "internal error: " + (message if len(message) <= 300 else message[:297] + "...")


def stopped_record(path, seconds: float, limit: float) -> dict:
    """The record of a file stopped at its time limit."""
    return {"file": str(path), "ok": False,
            "error": f"{path}: stopped after {limit:g} s, the per-file time limit (raise it with "
                     "--file-time-limit SECONDS, 0 for none)",
            "seconds": seconds}


# -- one file in a child process, with a time limit ----------------------

class _ChildDied(Exception):
    """The child process ended (or its pipe broke) before it answered."""


class _Child:
    """A Python process of this installation that runs ``fn(item)`` for its
    parent, one at a time, over a pipe (length-prefixed pickles). It imports the
    analysis before it says it is ready, so a file's time counts only the file."""

    def __init__(self):
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)  # as this process imports
        self.proc = subprocess.Popen(
            [sys.executable, "-c", "from mobility.parallel import _child_main; _child_main()"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env,
            start_new_session=True)
        try:
            if self._read(_CHILD_START) != "ready":
                raise _ChildDied("no ready message")
        except BaseException:
            self.kill()
            raise

    def call(self, fn, item, limit: float | None):
        """``fn(item)`` in the child; TimeoutError after ``limit`` seconds (the
        child is then ended), _ChildDied if it ends."""
        data = pickle.dumps((fn, item))
        try:
            assert self.proc.stdin is not None
            self.proc.stdin.write(struct.pack("<Q", len(data)) + data)
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError) as exc:
            raise _ChildDied(str(exc)) from None
        return self._read(limit)

    def _read(self, limit: float | None):
        assert self.proc.stdout is not None
        fd = self.proc.stdout.fileno()
        deadline = None if limit is None else time.monotonic() + limit
        buf = bytearray()
        need = 8
        with selectors.DefaultSelector() as sel:
            sel.register(fd, selectors.EVENT_READ)
            while len(buf) < need:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0 or not sel.select(left):
                    raise TimeoutError()
                chunk = os.read(fd, max(need - len(buf), 1 << 16))
                if not chunk:
                    raise _ChildDied(f"exit status {self.proc.wait()}")
                buf += chunk
                if need == 8 and len(buf) >= 8:
                    need = 8 + struct.unpack("<Q", bytes(buf[:8]))[0]
        return pickle.loads(bytes(buf[8:need]))

    def kill(self):
        try:
            os.killpg(self.proc.pid, 9)  # the child and anything it started
        except OSError:
            pass
        self.proc.kill()
        self.proc.wait()
        for f in (self.proc.stdin, self.proc.stdout):
            try:
                f.close() if f else None
            except OSError:
                pass


_CHILDREN = threading.local()  # one child a thread of a worker (or of this process)


def _in_child(fn, item, limit: float | None):
    """``fn(item)`` in this thread's child process within ``limit`` seconds:
    ``("ok", result)``, ``("stopped", seconds)`` or ``("died", reason)``."""
    child = getattr(_CHILDREN, "child", None)
    if child is None or child.proc.poll() is not None:
        child = _CHILDREN.child = _Child()
    t0 = time.perf_counter()
    try:
        return "ok", child.call(fn, item, limit)
    except TimeoutError:
        child.kill()
        _CHILDREN.child = None
        return "stopped", time.perf_counter() - t0
    except _ChildDied as exc:
        child.kill()
        _CHILDREN.child = None
        return "died", str(exc)


def _child_main() -> None:
    """The child's loop: read ``(fn, item)``, write ``fn(item)``; ends at EOF."""
    import numpy as np

    inp = sys.stdin.buffer
    out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)  # a stray print cannot corrupt the pipe
    sys.stdout = sys.stderr
    import mobility.format  # noqa: F401 - the analysis' imports, before "ready"
    import mobility.mechanism.analysis  # noqa: F401

    def send(obj):
        data = pickle.dumps(obj)
        out.write(struct.pack("<Q", len(data)) + data)
        out.flush()

    send("ready")
    with np.errstate(all="ignore"):
        while True:
            head = inp.read(8)
            if len(head) < 8:
                return
            fn, item = pickle.loads(inp.read(struct.unpack("<Q", head)[0]))
            send(fn(item))


def input_files(paths: Iterable) -> list[Path]:
    """The files named, and the model files inside folders and their subfolders
    (:func:`mobility.check.collect_files` on each), in order."""
    from mobility.check import collect_files

    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():  # the folder's files, then each subfolder's, in sorted order
            folders = [p] + sorted(d for d in p.rglob("*") if d.is_dir())
            out += collect_files(folders)
        else:
            out.append(p)
    return out


# -- the engine -----------------------------------------------------------

def _run_chunk(fn: Callable, items: list) -> list:
    """A Dask task: ``fn`` on each ``(index, item)``; returns ``(index, record)``."""
    return [(i, fn(item)) for i, item in items]


def _client(workers: int | None, scheduler: str | None):
    """An existing cluster's Client (``scheduler`` or DASK_SCHEDULER_ADDRESS), or a
    LocalCluster of processes; returns (client, cluster or None)."""
    from distributed import Client, LocalCluster

    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    if address:
        expected = f"the address of a running Dask scheduler (answering within {CONNECT_TIMEOUT:g} s)"
        try:
            _answers(address, CONNECT_TIMEOUT)
            return Client(address, timeout=CONNECT_TIMEOUT), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError("<command line>", "--scheduler", expected,
                             f"{address!r} ({type(exc).__name__}: {exc})".splitlines()[0]) from None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def _answers(address: str, timeout: float) -> None:
    """A TCP scheduler address (``tcp://host:port`` or ``host:port``) that
    accepts a connection and sends the first bytes of Dask's handshake (the
    scheduler speaks first) within ``timeout`` seconds; raises TimeoutError or
    OSError otherwise. Dask's own connect bounds the connection, not the
    handshake, and would wait for a silent server forever. Other schemes (tls,
    ucx, inproc) are left to Dask."""
    from distributed.comm import parse_address, parse_host_port

    scheme, loc = parse_address(address)
    if scheme != "tcp":
        return
    host, port = parse_host_port(loc)
    deadline = time.monotonic() + timeout
    with socket.create_connection((host, port), timeout=timeout) as sock:
        sock.settimeout(max(deadline - time.monotonic(), 0.01))
        try:
            if not sock.recv(1):
                raise OSError("the server closed the connection without a word")
        except socket.timeout:
            raise TimeoutError(f"accepted the connection but sent nothing in {timeout:g} s "
                               "(not a Dask scheduler?)") from None


def run_tasks(fn: Callable, items: Sequence, *, workers: int | None = None, scheduler: str | None = None,
              client=None, progress: bool | None = None, desc: str = "files",
              target_seconds: float = TARGET_SECONDS) -> list:
    """``[fn(x) for x in items]`` on Dask, in chunks, results in input order.

    ``fn`` must be a module-level function returning a dict with ``seconds``
    and never raising for bad input. ``client``: a ``distributed.Client`` to
    use, or ``"inline"`` (no Dask, this process: doctests, debugging).
    ``progress``: a tqdm bar on stderr; ``None`` means only on a terminal.
    """
    items = list(items)
    n = len(items)
    out: list = [None] * n
    if progress is None:
        progress = sys.stderr.isatty()
    bar = None
    if progress and n:
        from tqdm import tqdm
        bar = tqdm(total=n, unit=desc.rstrip("s") or "item", desc=desc, file=sys.stderr, leave=False)
    try:
        if client == "inline":
            for i, x in enumerate(items):
                out[i] = fn(x)
                if bar:
                    bar.update(1)
            return out
        own = None
        if client is None:
            client, own = _client(workers, scheduler)
            own = (client, own)
        try:
            _dask_loop(client, fn, items, out, bar, target_seconds)
        finally:
            if own:
                own[0].close()
                if own[1] is not None:
                    own[1].close()
        return out
    finally:
        if bar:
            bar.close()


def _dask_loop(client, fn, items, out, bar, target_seconds):
    from distributed import as_completed

    n = len(items)
    nw = max(1, len(client.scheduler_info().get("workers", {})))
    # At least ~4 chunks a worker for load balance, at most target_seconds of work each.
    cap = max(1, math.ceil(n / (4 * nw)))
    queue = deque(enumerate(items))
    done_items, done_seconds = 0, 0.0
    ac = as_completed()

    def submit(size):
        chunk = [queue.popleft() for _ in range(min(size, len(queue)))]
        ac.add(client.submit(_run_chunk, fn, chunk, pure=False))

    for _ in range(min(nw, n)):  # first round: one item each, to measure
        submit(1)
    for fut in ac:
        results = fut.result()
        for i, rec in results:
            out[i] = rec
            done_seconds += rec.get("seconds", 0.0) if isinstance(rec, dict) else 0.0
        done_items += len(results)
        if bar:
            bar.update(len(results))
        per_item = max(done_seconds / max(done_items, 1), 1e-4)
        size = max(1, min(cap, round(target_seconds / per_item)))
        # keep two chunks a worker in flight
        while queue and ac.count() < 2 * nw:
            submit(size)


# -- the batch ------------------------------------------------------------

def batch(paths, command: str = "analyze", *, exact: bool = False, finite: bool = False,
          epsilon: str = "bounded", workers: int | None = None, scheduler: str | None = None, client=None,
          progress: bool | None = None, as_frame: bool = False,
          file_time_limit: float | None = FILE_TIME_LIMIT, verbose: bool = False):
    """One record a file for ``mobility COMMAND --json``, computed on Dask.

    Parameters
    ----------
    paths : iterable of str or Path
        Files and folders (walked for model files).
    command : ``"analyze"``, ``"grasp"`` or ``"check"``
    exact, finite : bool
        Passed to ``analyze``/``check`` as their flags.
    epsilon : ``"bounded"`` or ``"exact"``
        A grasp's Ferrari–Canny ε (``grasp --epsilon``; the grasp command only).
    workers : int, optional
        Processes of the local cluster (default: the CPU count).
    scheduler : str, optional
        Address of an existing Dask scheduler (default ``DASK_SCHEDULER_ADDRESS``).
    client : distributed.Client or ``"inline"``, optional
        Use this client (its cluster stays up), or run in this process.
    progress : bool, optional
        Progress bar on stderr (default: when stderr is a terminal).
    as_frame : bool
        Return a pandas DataFrame (needs pandas) instead of the list of records.
    file_time_limit : float, optional
        Seconds each file may take (default :data:`FILE_TIME_LIMIT`); each file
        runs in a child process of its worker, ended at the limit, and the
        file's record says so. 0 or None: no limit, files run in the worker.
    verbose : bool
        The warnings of each file in full (``--verbose``: every missing mesh of a
        URDF, one line each, besides the summary line) in its ``warnings``.

    Returns
    -------
    list of dict, or pandas.DataFrame
        In input order; keys as the command's JSON plus ``file``, ``ok``,
        ``error``, ``seconds``.
    """
    if command not in COMMANDS:
        raise InputError("<arguments>", "command", "one of " + ", ".join(COMMANDS), repr(command))
    if finite and command != "analyze":
        raise InputError("<arguments>", "finite", "finite mobility with the analyze command", command)
    if exact and command == "grasp":
        raise InputError("<arguments>", "exact", "exact rank with the analyze or check command", command)
    from mobility.grasp.security import check_epsilon_mode

    check_epsilon_mode(epsilon)
    if epsilon != "bounded" and command != "grasp":
        raise InputError("<arguments>", "epsilon", "an epsilon mode with the grasp command", command)
    if file_time_limit is not None and not file_time_limit >= 0:
        raise InputError("<arguments>", "file_time_limit", "a number of seconds >= 0 (0: no limit)",
                         repr(file_time_limit))
    if as_frame:
        _need("pandas", "as_frame=True")
    options: dict = {"exact": exact} if command != "grasp" else {"epsilon": epsilon}
    if finite:  # (analyze only: refused above for the others)
        options["finite"] = True
    if verbose:
        options["verbose"] = True
    files = input_files(paths)
    limit = file_time_limit if file_time_limit and file_time_limit < 1e6 else None
    records = run_tasks(_FileTask(command, options, limit), files, workers=workers, scheduler=scheduler,
                        client=client, progress=progress)
    return records_frame(records) if as_frame else records


class _FileTask:
    """``file_record`` with fixed command and options (picklable by value); with
    a ``limit``, in this thread's child process, stopped after ``limit`` seconds."""

    def __init__(self, command, options, limit: float | None = None):
        self.command, self.options, self.limit = command, options, limit

    def __call__(self, path):
        if self.limit is None:
            return file_record(path, self.command, self.options)
        status, value = _in_child(_FileTask(self.command, self.options), path, self.limit)
        if status == "ok":
            return value
        if status == "stopped":
            return stopped_record(path, value, self.limit)
        return {"file": str(path), "ok": False, "seconds": 0.0,
                "error": _internal(f"the process analysing {path} ended ({value})")}


def _need(module: str, what: str):
    import importlib.util
    if importlib.util.find_spec(module) is None:
        raise InputError("<command line>", what, f"the package {module} installed "
                         f"(pip install 'mechanism-mobility[frame]')", f"no module named {module!r}")


def records_frame(records: list):
    """The records as a pandas DataFrame, one row a file."""
    import pandas as pd
    return pd.DataFrame.from_records(records)


def write_records(records: list, out) -> None:
    """Write records as JSON lines (``.jsonl``) or Parquet (``.parquet``, needs
    pyarrow; nested values, e.g. matrices, as JSON text columns)."""
    out = Path(out)
    if out.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        keys: list = []
        for r in records:
            keys += [k for k in r if k not in keys]
        from mobility.plain import text_of
        cols = {}
        for k in keys:   # file names may hold undecodable bytes: Arrow strings are UTF-8
            vals = [text_of(v) if isinstance(v, str) else v for v in (r.get(k) for r in records)]
            if any(isinstance(v, (dict, list)) for v in vals):
                vals = [None if v is None else json.dumps(v) for v in vals]
            try:
                cols[k] = pa.array(vals)
            except (pa.ArrowInvalid, pa.ArrowTypeError):  # mixed types: as JSON text
                cols[k] = pa.array([None if v is None else json.dumps(v) for v in vals])
        pq.write_table(pa.table(cols), out)
    else:
        with out.open("w", encoding="utf-8") as fh:
            for r in records:
                fh.write(json.dumps(r) + "\n")


def check_out(out) -> None:
    """Refuse an output file name the batch cannot write, before computing."""
    if out is None:
        return
    suffix = Path(out).suffix
    if suffix not in (".jsonl", ".parquet"):
        raise InputError("<command line>", "--out", "a file name ending in .jsonl or .parquet", repr(str(out)))
    if suffix == ".parquet":
        _need("pyarrow", "--out .parquet")
