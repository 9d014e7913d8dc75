"""Fuzz suite for model files: hostile URDF, MJCF, DH tables and ``robot:``
includes (strategies in tests/fuzzxml.py) never end in a traceback, a hang,
an internal error, or a message that leaks a file outside the model's folder.

Each case is written to a temporary folder (``model/`` next to ``outside/``,
whose files carry a marker) and run through ``analyze``, ``convert --to yaml``
and ``check`` (``report -o`` for a subset), with the working directory in the
temporary folder. Every run must: exit 0, 1 or 2; on exit 2 print exactly one
line ``mobility: error: …``; print no traceback or internal error; finish
within the time bound; never print the marker or the outside folder's
resolved path; leave no ``MUJOCO_LOG.TXT`` in the working directory.

Profiles (like tests/test_fuzz.py): by default (CI) a few examples run in
process (``--debug``, so a bug surfaces as its exception) and the cases with
special files (FIFOs, ``/dev/zero``, sparse files) in a subprocess;
``HYPOTHESIS_PROFILE=fuzz`` runs thousands, every one in a subprocess (the
real path, no ``--debug``: an internal error is exit 3), and
``FUZZ_STATS=path`` appends one JSON line per run (tools/fuzz_stats.py sums
them, with the peak RSS of each subprocess).

Shapes of known bugs are left out of the generators unless ``FUZZ_KNOWN_BUGS=1``
(fuzzxml.KNOWN_BUGS, empty now); the bugs it found have their minimal reproducers at the end.
"""
from __future__ import annotations

import contextlib
import hashlib
import html.parser
import io
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import fuzzxml
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mobility.cli import main

FAST = os.environ.get("HYPOTHESIS_PROFILE", "default") != "fuzz"
SUBPROCESS_ALL = not FAST or os.environ.get("FUZZ_SUBPROCESS", "") not in ("", "0")
TIME_LIMIT = 10  # the CLI's own --time-limit
TIME_BOUND = 25.0  # seconds a subprocess run may take (start-up ~1 s) before it counts as a hang
REPO = Path(__file__).resolve().parent.parent


@dataclass
class Run:
    rc: int
    out: str
    err: str
    seconds: float
    rss_kb: int | None = None
    hang: bool = False
    exception: str | None = None


def run_subprocess(argv, cwd, timeout=TIME_BOUND) -> Run:
    """``python -m mobility argv`` in ``cwd``; peak RSS from wait4 (per child)."""
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out_f, err_f = open(cwd / ".stdout", "w+b"), open(cwd / ".stderr", "w+b")  # noqa: SIM115 - closed below
    t0 = time.perf_counter()
    p = subprocess.Popen([sys.executable, "-m", "mobility", "--time-limit", str(TIME_LIMIT)] + argv,
                         cwd=cwd, stdin=subprocess.DEVNULL, stdout=out_f, stderr=err_f, env=env,
                         start_new_session=True)
    hang, status, usage = False, 0, None
    while True:
        pid, status, usage = os.wait4(p.pid, os.WNOHANG)
        if pid:
            break
        if time.perf_counter() - t0 > timeout:
            hang = True
            os.killpg(p.pid, signal.SIGKILL)
            _, status, usage = os.wait4(p.pid, 0)
            break
        time.sleep(0.01)
    p.returncode = os.waitstatus_to_exitcode(status)  # (keeps Popen from waiting again)
    seconds = time.perf_counter() - t0
    out_f.seek(0)
    err_f.seek(0)
    out, err = out_f.read().decode("utf-8", "replace"), err_f.read().decode("utf-8", "replace")
    out_f.close()
    err_f.close()
    return Run(p.returncode, out, err, seconds, usage.ru_maxrss if usage else None, hang)


def run_in_process(argv, cwd) -> Run:
    """main(argv) in process with ``--debug`` in ``cwd``: an exception out of
    main is a bug (recorded, then the test fails)."""
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    t0 = time.perf_counter()
    exc_text = None
    try:
        os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = main(["--debug", "--time-limit", str(TIME_LIMIT)] + argv)
            except SystemExit as exc:
                rc = exc.code if isinstance(exc.code, int) else 2
            except Exception as exc:  # noqa: BLE001 - the bug the fuzz looks for
                rc, exc_text = 3, f"{type(exc).__name__}: {exc}"
    finally:
        os.chdir(old)
    return Run(rc, out.getvalue(), err.getvalue(), time.perf_counter() - t0, exception=exc_text)


def _record(case, argv, r: Run | None, error=None):
    path = os.environ.get("FUZZ_STATS")
    if not path:
        return
    with open(path, "a") as fh:
        fh.write(json.dumps({
            "input": hashlib.sha1(case.digest_text).hexdigest()[:12], "base": case.base,
            "kind": f"{case.family}:{case.kind}", "where": case.where[:120], "command": argv[0],
            "rc": r.rc if r else -1, "seconds": round(r.seconds, 3) if r else 0.0,
            "rss_kb": r.rss_kb if r else None, "error": error}) + "\n")


def contract(case, argv, r: Run, forbidden, cwd) -> None:
    """The contract of every run, whatever the input."""
    assert not r.hang, f"hang: no answer within {TIME_BOUND} s"
    assert r.exception is None, f"internal error: {r.exception}"
    assert r.rc in (0, 1, 2), f"internal error: exit {r.rc}: {r.err[-2000:]}"
    assert "Traceback" not in r.err and "internal error" not in r.err, f"internal error: {r.err[-2000:]}"
    assert "stopped after" not in r.err, f"hang: {r.err}"
    if r.rc == 2:
        lines = r.err.strip().splitlines()
        errors = [ln for ln in lines if not ln.startswith("mobility: warning: ")]
        assert len(errors) == 1 and errors[0].startswith("mobility: error: ") and lines[-1] == errors[0], \
            f"not one error line: {r.err[-2000:]}"
    for s in forbidden:
        assert s not in r.out and s not in r.err, f"leak: {s!r} printed: {(r.out + r.err)[-1500:]}"
    assert not (cwd / "MUJOCO_LOG.TXT").exists(), "MUJOCO_LOG.TXT left in the working directory"


def run_case(case, tmp: Path, commands, report=False):
    main_file, forbidden = fuzzxml.materialize(case, tmp)
    cwd = tmp / "cwd"
    cwd.mkdir(exist_ok=True)
    runs = []
    todo = [list(c) for c in commands] + ([list(fuzzxml.REPORT)] if report else [])
    for argv in todo:
        argv = [str(main_file) if a == "FILE" else str(cwd / "out.html") if a == "OUT" else a for a in argv]
        if SUBPROCESS_ALL or case.subprocess_only:
            r = run_subprocess(argv, cwd)
        else:
            r = run_in_process(argv, cwd)
        try:
            contract(case, argv, r, forbidden, cwd)
        except AssertionError as exc:
            msg = str(exc).splitlines()[0][:300]
            _record(case, argv, r, msg if ("hang" in msg or "internal error" in msg) else f"contract: {msg}")
            raise
        _record(case, argv, r)
        runs.append((argv, r))
    return runs


def _pick(commands, pick):
    return commands if not FAST else [commands[pick % len(commands)]]


# -- the property tests -------------------------------------------------------------

@settings(max_examples=14 if FAST else 1500)
@given(case=fuzzxml.urdf_cases(), pick=st.integers(0, 10))
def test_hostile_urdf(case, pick, tmp_path_factory):
    run_case(case, tmp_path_factory.mktemp("urdf"), _pick(fuzzxml.COMMANDS, pick))


@settings(max_examples=14 if FAST else 1500)
@given(case=fuzzxml.mjcf_cases(), pick=st.integers(0, 10))
def test_hostile_mjcf(case, pick, tmp_path_factory):
    run_case(case, tmp_path_factory.mktemp("mjcf"), _pick(fuzzxml.COMMANDS, pick))


@settings(max_examples=10 if FAST else 800)
@given(case=fuzzxml.dh_cases(), pick=st.integers(0, 10))
def test_hostile_dh(case, pick, tmp_path_factory):
    run_case(case, tmp_path_factory.mktemp("dh"), _pick(fuzzxml.COMMANDS, pick))


@settings(max_examples=12 if FAST else 1200)
@given(case=fuzzxml.robot_cases(), pick=st.integers(0, 10))
def test_hostile_robot_includes(case, pick, tmp_path_factory):
    run_case(case, tmp_path_factory.mktemp("robot"), _pick(fuzzxml.COMMANDS, pick))


@settings(max_examples=4 if FAST else int(os.environ.get("FUZZ_EXAMPLES", "20000")))
@given(case=fuzzxml.model_cases(), pick=st.integers(0, 10), report=st.integers(0, 19))
def test_hostile_models_mixed(case, pick, report, tmp_path_factory):
    # The long run's entry point: every family interleaved (stopped by a time box),
    # each case through every command, one in twenty through the report too.
    run_case(case, tmp_path_factory.mktemp("mixed"), _pick(fuzzxml.COMMANDS, pick), report=report == 0)


def test_every_seed_is_accepted(tmp_path):
    # The strategies start from valid files: each seed is analysed unmutated.
    seeds = [fuzzxml.Case("urdf", n, "seed", "", "main.urdf", (("main.urdf", d),)) for n, d in fuzzxml.URDF_SEEDS.items()]
    seeds += [fuzzxml.Case("mjcf", n, "seed", "", "main.xml", (("main.xml", d),)) for n, d in fuzzxml.MJCF_SEEDS.items()]
    seeds += [fuzzxml.Case("dh", n, "seed", "", "main.yaml", (("main.yaml", d.encode()),)) for n, d in fuzzxml.DH_SEEDS.items()]
    seeds += [fuzzxml.Case("robot", n, "seed", "", "main.yaml", (("main.yaml", d.encode()),), fuzzxml._robot_deps(d))
              for n, d in fuzzxml.ROBOT_SEEDS.items()]
    for i, case in enumerate(seeds):
        (_, r), = run_case(case, tmp_path / str(i), [["analyze", "FILE"]])
        assert r.rc == 0, (case.base, r.err)


# -- hostile names through the HTML report -------------------------------------------

class _Scripts(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.scripts, self._in = [], None

    def handle_starttag(self, tag, attrs):
        if tag == "script":
            self._in = [dict(attrs), ""]

    def handle_data(self, data):
        if self._in is not None:
            self._in[1] += data

    def handle_endtag(self, tag):
        if tag == "script" and self._in is not None:
            self.scripts.append(tuple(self._in))
            self._in = None


def _report_scripts(page: str):
    p = _Scripts()
    p.feed(page)
    p.close()
    return p.scripts


HOSTILE_LINKS = ["<!--<script>", "</script>", "A<i>", "</SCRIPT ><script>alert(1)</script>", "]]>&amp;"]


def _named_urdf(names):
    from xml.sax.saxutils import quoteattr
    links = "".join(f"<link name={quoteattr(n)}/>" for n in ["base"] + names)
    joints = "".join(f"<joint name={quoteattr('j_' + n)} type='revolute'><parent link='base'/>"
                     f"<child link={quoteattr(n)}/><origin xyz='{i} 0 0'/><axis xyz='0 0 1'/></joint>"
                     for i, n in enumerate(names))
    return f"<robot name={quoteattr(names[0])}>{links}{joints}</robot>".encode()


@pytest.mark.parametrize("name", HOSTILE_LINKS)
def test_hostile_names_in_the_report_stay_data(tmp_path, name):
    # The page has the same script elements whatever the names, and the figures'
    # JSON, read back through html.parser, still holds every name as written.
    pages = {}
    for tag, names in (("plain", ["plain_a", "plain_b"]), ("hostile", [name, name + "_2"])):
        case = fuzzxml.Case("urdf", "names", "report", tag, "main.urdf", (("main.urdf", _named_urdf(names)),))
        runs = run_case(case, tmp_path / tag, [], report=True)
        (argv, r), = runs
        assert r.rc == 0, r.err
        pages[tag] = (Path(argv[-1]).read_text(encoding="utf-8"), names)
    plain = _report_scripts(pages["plain"][0])
    hostile = _report_scripts(pages["hostile"][0])
    assert [a for a, _ in hostile] == [a for a, _ in plain]
    figures = next(body for a, body in hostile if a.get("id") == "figures")
    text = json.dumps(json.loads(figures), ensure_ascii=False)
    for n in pages["hostile"][1]:
        assert n in text or json.dumps(n)[1:-1] in text


@settings(max_examples=3 if FAST else 150)
@given(case=st.one_of(fuzzxml.urdf_cases(kinds=["names", "confuse", "mimic"]),
                      fuzzxml.mjcf_cases(kinds=["names", "confuse"])))
def test_hostile_models_report(case, tmp_path_factory):
    runs = run_case(case, tmp_path_factory.mktemp("report"), [], report=True)
    (argv, r), = runs
    if r.rc == 0:
        page = Path(argv[-1]).read_text(encoding="utf-8")
        ids = [a.get("id") for a, _ in _report_scripts(page)]
        assert ids == ["figures", "plotly-gz", None], ids


# -- minimal reproducers of the bugs the model fuzz found (all fixed) -------------------
# A robot: include outside the folder or through a symlink read and printed; a URDF
# mesh outside the folder (../, package:// found in an ancestor) printed; a FIFO
# include blocking; robot.ground as a list and robot.q as a string ending in exit 3;
# a NUL byte refused on two lines. Their shapes are back in the generators above.

_ONE_LINK_MESH = ('<robot name="r"><link name="a"><collision><geometry><mesh filename="{}"/></geometry>'
                  '</collision></link><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
                  '<child link="b"/><axis xyz="0 0 1"/></joint></robot>\n')
KNOWN = [
    pytest.param(fuzzxml.Case("robot", "repro", "robot_outside", "robot.file ../outside/secret.urdf", "main.yaml",
                              (("main.yaml", b"robot: {file: ../outside/secret.urdf}\n"),)),
                 ["analyze", "FILE"], id="robot-include-outside-read"),
    pytest.param(fuzzxml.Case("robot", "repro", "robot_outside", "robot.file symlink", "main.yaml",
                              (("main.yaml", b"robot: {file: link.urdf}\n"),), (("link.urdf", "link:secret.urdf"),)),
                 ["analyze", "FILE"], id="robot-include-symlink-outside-read"),
    pytest.param(fuzzxml.Case("urdf", "repro", "urdf_mesh_outside", "mesh ../outside/secret.stl", "main.urdf",
                              (("main.urdf", _ONE_LINK_MESH.format("../outside/secret.stl").encode()),)),
                 ["convert", "FILE", "--to", "yaml"], id="urdf-mesh-outside-path-printed"),
    pytest.param(fuzzxml.Case("urdf", "repro", "urdf_mesh_outside", "mesh package://outside/secret.stl", "main.urdf",
                              (("main.urdf", _ONE_LINK_MESH.format("package://outside/secret.stl").encode()),)),
                 ["convert", "FILE", "--to", "yaml"], id="urdf-mesh-package-ancestor-path-printed"),
    pytest.param(fuzzxml.Case("robot", "repro", "robot_fifo", "robot.file fifo.urdf", "main.yaml",
                              (("main.yaml", b"robot: {file: fifo.urdf}\n"),), (("fifo.urdf", "fifo"),), False, True),
                 ["analyze", "FILE"], id="robot-include-fifo-hangs"),
    pytest.param(fuzzxml.Case("robot", "repro", "robot_option_types", "robot.ground [1]", "main.yaml",
                              (("main.yaml", b"robot: {file: g.urdf, ground: [1]}\n"),),
                              (("g.urdf", "copy:gripper_mimic.urdf"),)),
                 ["analyze", "FILE"], id="robot-ground-list-internal-error"),
    pytest.param(fuzzxml.Case("robot", "repro", "robot_option_types", "robot.q x", "main.yaml",
                              (("main.yaml", b"robot: {file: g.urdf, q: x}\n"),),
                              (("g.urdf", "copy:gripper_mimic.urdf"),)),
                 ["analyze", "FILE"], id="robot-q-string-internal-error"),
    pytest.param(fuzzxml.Case("urdf", "repro", "urdf_nul", "NUL byte", "main.urdf",
                              (("main.urdf", b'<robot name="r">\x00<link name="a"/></robot>\n'),)),
                 ["analyze", "FILE"], id="urdf-nul-two-line-refusal"),
]


@pytest.mark.parametrize("case, argv", KNOWN)
def test_fuzz_found_bug_reproducers(case, argv, tmp_path, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "TIME_BOUND", 8.0)
    if case.subprocess_only:  # a hang: a short bound
        main_file, forbidden = fuzzxml.materialize(case, tmp_path)
        (tmp_path / "cwd").mkdir()
        argv = [str(main_file) if a == "FILE" else a for a in argv]
        r = run_subprocess(argv, tmp_path / "cwd", timeout=8.0)
        contract(case, argv, r, forbidden, tmp_path / "cwd")
    else:
        run_case(case, tmp_path, [argv])
