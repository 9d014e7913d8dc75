"""Hostile command lines: every bad option is one line, exit 2,
before anything is computed — never an internal error (exit 3)."""
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from mobility.check import catalog_path

FOUR_BAR = str(catalog_path("four_bar_planar"))


def _run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "mobility", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=120)


def _refused(p, *words):
    assert p.returncode == 2, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("mobility: error:"), p.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize("args, words", [
    (["convert", FOUR_BAR, "--to", "yaml", "-o", "{tmp}"], ["-o", "a folder"]),
    (["convert", FOUR_BAR, "--to", "yaml", "-o", "{tmp}/missing/x.yaml"], ["-o", "existing folder"]),
    (["report", FOUR_BAR, "-o", "{tmp}"], ["-o", "a folder"]),
    (["report", FOUR_BAR, "-o", "{tmp}/missing/x.html"], ["-o", "existing folder"]),
    (["report", FOUR_BAR, "--png", "{tmp}/missing/x.png"], ["--png", "existing folder"]),
    (["report", FOUR_BAR, "--svg", "{tmp}"], ["--svg", "a folder"]),
    (["move", FOUR_BAR, "--steps", "2", "--html", "{tmp}/missing/x.html"], ["--html", "existing folder"]),
    (["move", FOUR_BAR, "--steps", "2", "--html", "{tmp}"], ["--html", "a folder"]),
    (["batch", FOUR_BAR, "--out", "{tmp}/missing/x.jsonl"], ["--out", "existing folder"]),
])
def test_output_paths_are_refused_before_computing(tmp_path, args, words):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    _refused(_run(*args), *words)
    assert list(tmp_path.iterdir()) == []     # nothing half-written


@pytest.mark.parametrize("command, option", [
    (["convert", "{src}", "--to", "yaml"], "-o"), (["report", "{src}"], "-o"), (["report", "{src}"], "--png"),
    (["move", "{src}", "--steps", "2"], "--html"), (["advise", "{src}"], "--write"), (["contacts", "{src}"], "--write"),
])
def test_writing_over_the_input_is_refused(tmp_path, command, option):
    """Every writer refuses to write over the file it reads (by another spelling of its
    path too, or a link to it): the input would be lost (with `advise --write`, its
    design); the file is left byte for byte."""
    import os
    import shutil

    src = tmp_path / "mech.yaml"
    shutil.copy(FOUR_BAR, src)
    before = src.read_bytes()
    os.symlink(src, tmp_path / "link.yaml")
    for out in (str(src), f"{tmp_path}/./mech.yaml", str(tmp_path / "link.yaml")):
        args = [a.replace("{src}", str(src)) for a in command] + [option, out]
        _refused(_run(*args), option, "a file other than the input it reads")
        assert src.read_bytes() == before
    # a catalog name is the file it names
    name_args = [a.replace("{src}", "four_bar_planar") for a in command] + [option, FOUR_BAR]
    _refused(_run(*name_args), option, "a file other than the input")


@pytest.mark.parametrize("address", ["garbage", "http://localhost:8786", "tcp://", "tcp://host:",
                                     "x" * 500, "tcp://host:8786/path"])
def test_scheduler_addresses_that_are_not_addresses(address):
    line = _refused(_run("batch", FOUR_BAR, "--scheduler", address), "--scheduler")
    assert len(line) < 300    # a long address is described, not echoed


def test_scheduler_address_forms_accepted_by_the_check():
    from mobility.cli import scheduler_address

    for ok in ("tcp://127.0.0.1:8786", "tls://scheduler.example:8786", "localhost:8786", "tcp://[::1]:8786"):
        scheduler_address(ok)


def test_huge_max_bytes_and_step():
    _refused(_run("analyze", FOUR_BAR, "--max-bytes", "9" * 23), "--max-bytes", "23 digits")
    _refused(_run("move", FOUR_BAR, "--step", "1e300", "--steps", "2"), "--step")
    _refused(_run("move", FOUR_BAR, "--step", "nan", "--steps", "2"), "--step")


def test_a_free_port_refuses_fast():
    """Nothing listens: the scheduler connection fails within the connect timeout (one line)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    p = _run("batch", FOUR_BAR, "--scheduler", f"tcp://127.0.0.1:{port}")
    assert p.returncode == 2 and "scheduler" in p.stderr.lower(), p.stderr
    assert "Traceback" not in p.stderr


def test_good_output_paths_still_work(tmp_path):
    out = tmp_path / "four_bar.yaml"
    assert _run("convert", FOUR_BAR, "--to", "yaml", "-o", str(out)).returncode == 0
    assert Path(out).read_text().startswith("name:")


def test_undecodable_file_names_in_report_and_parquet(tmp_path):
    """A file name with a byte that is not UTF-8 (kept by Python as a lone
    surrogate) is written as \\xNN in the report and the Parquet records, never
    an internal error."""
    import os
    import shutil

    pytest.importorskip("pyarrow")
    name = os.fsdecode(b"bad\xff.yaml")
    shutil.copy(FOUR_BAR, tmp_path / name)
    env = {**os.environ}

    def run(*args):
        return subprocess.run([sys.executable, "-m", "mobility", *[os.fsencode(a) for a in args]],
                              capture_output=True, cwd=tmp_path, env=env, timeout=120)

    assert run("report", name, "-o", "out.html").returncode == 0
    assert "bad\\xff.yaml" in (tmp_path / "out.html").read_text(encoding="utf-8")
    assert run("batch", name, "--out", "x.parquet").returncode == 0
    import pyarrow.parquet as pq
    assert pq.read_table(tmp_path / "x.parquet").column("file").to_pylist() == ["bad\\xff.yaml"]


def test_a_missing_yaml_mesh_is_named_as_written(tmp_path):
    """The refusal names the mesh path as written, not where it resolved to."""
    f = tmp_path / "m.yaml"
    f.write_text("bodies: [ground, {name: a, shape: {mesh: nowhere/thing.stl}}]\n"
                 "joints: [{type: R, bodies: [ground, a], point: [0, 0, 0], axis: [0, 0, 1]}]\n")
    line = _refused(_run("analyze", str(f)), "'nowhere/thing.stl'")
    assert str(tmp_path) not in line.split(", found ", 1)[1]
