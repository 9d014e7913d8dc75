"""Hostile input that must not leak or break anything.

1. A refusal never echoes a file's content: a ``.yaml`` that is a symlink to a
   text file (a password file's format, written here) is described by its kind
   and size, on the command line, from JSON, and in a ``batch`` record.
2. The HTML pages (``report``, ``move --html``) embed names from the file in
   ``<script>`` elements and in plotly strings: hostile names (``<!--<script>``,
   ``</script><script>alert(1)</script>``, ``A<i>``, ``&amp;``, quotes, 10,000
   characters) must leave exactly the page's three scripts, each holding the
   intended JSON, and plotly must show them as text (in Chromium when present).
8. ``batch`` keeps every good record when one file hangs (a FIFO include), and
   a scheduler that accepts the connection but never answers fails within the
   connect timeout.
"""
from __future__ import annotations

import contextlib
import html
import html.parser
import io
import json
import os
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from mobility.check import catalog_path
from mobility.cli import main
from mobility.errors import FOUND_CHARS, InputError, describe
from mobility.format import load_model, loads_model

ROOT = Path(__file__).resolve().parents[1]

# A password file's format, written here (not a copy of this machine's).
PASSWD = "\n".join(["root:x:0:0:root:/root:/bin/bash", "daemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin"]
                   + [f"user{i}:x:{1000 + i}:{1000 + i}:User {i},,,:/home/user{i}:/bin/sh" for i in range(40)]) + "\n"
SECRETS = ("root:x:0:0", "daemon", "/bin/bash", "user7", "/home/")


def run_cli(*args) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    return code, out.getvalue(), err.getvalue()


# =========================================================================== 1. no file content

def test_describe_shows_short_field_values_and_only_the_kind_of_anything_larger():
    assert describe("Q") == "'Q'"
    assert describe("x" * FOUND_CHARS) == repr("x" * FOUND_CHARS)
    assert describe("x" * (FOUND_CHARS + 1)) == f"a string of {FOUND_CHARS + 1} characters"
    assert describe("a\nb") == "a string of 3 characters"  # not one printable line
    assert describe([0, 0, 0]) == "[0, 0, 0]"
    assert describe([[1, 0, 0], [0, 1, 0], [0, 0, 1]]) == "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"
    assert describe(["a", "a"]) == "['a', 'a']"
    assert describe(["y" * 50, 1, 2]) == "a list of 3 items"
    assert describe(list(range(100))) == "a list of 100 items"
    assert describe({"k": "v" * 60}) == "a mapping of 1 key"
    assert describe(10 ** 60) == "an integer of 61 digits"
    assert describe(1.5) == "1.5" and describe(None) == "None" and describe(True) == "True"
    # a whole document: never its content, however short
    assert describe("hello", whole=True) == "a string of 5 characters"
    assert describe([1, 2], whole=True) == "a list of 2 items"
    assert describe({"a": 1, "b": 2}, whole=True) == "a mapping of 2 keys"


@pytest.fixture
def passwd_link(tmp_path):
    target = tmp_path / "passwd"
    target.write_text(PASSWD)
    link = tmp_path / "model.yaml"
    link.symlink_to(target)
    return link


def _no_secret(text: str):
    for s in SECRETS:
        assert s not in text, (s, text)


def test_symlink_to_a_text_file_is_refused_by_kind_not_content(passwd_link):
    code, out, err = run_cli("analyze", passwd_link)
    assert code == 2 and not out
    assert err.count("\n") == 1
    n = len(yaml.safe_load(PASSWD))
    assert f"found a string of {n:,} characters" in err, err
    assert "expected a mapping with at least the key 'bodies'" in err
    _no_secret(err)


def test_the_command_as_a_process_says_the_same(passwd_link):
    p = subprocess.run([sys.executable, "-m", "mobility", "analyze", str(passwd_link)], capture_output=True,
                       text=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert p.returncode == 2, p.stderr
    assert "found a string of" in p.stderr
    _no_secret(p.stderr)


@pytest.mark.parametrize("doc", [
    PASSWD.splitlines(),                                   # a list of lines: a JSON document
    {"root": PASSWD},                                      # a mapping without bodies
    PASSWD,                                                # a JSON string
])
def test_json_documents_that_are_not_models_are_described(tmp_path, doc):
    f = tmp_path / "model.json"
    f.write_text(json.dumps(doc))
    with pytest.raises(InputError) as e:
        load_model(f)
    _no_secret(str(e.value))
    assert describe(doc, whole=True) in str(e.value)


@pytest.mark.parametrize("text,place", [
    # long values in fields: described, the place still named
    ("bodies: [ground, a]\njoints:\n  - {type: '%s', bodies: [ground, a], point: [0, 0, 0]}\n" % PASSWD[:200],
     "joints[0].type"),
    ("bodies: [ground, a]\njoints:\n  - {type: R, bodies: [ground, '%s'], point: [0, 0, 0], axis: [0, 0, 1]}\n"
     % PASSWD[:200], "joints[0].bodies[1]"),
    ("bodies: [ground, a]\njoints:\n  - {type: R, bodies: [ground, a], point: [0, 0, '%s'], axis: [0, 0, 1]}\n"
     % PASSWD[:200], "joints[0].point"),
    ("bodies: [ground, a]\nspace: '%s'\n" % PASSWD[:200], "space"),
    ("bodies: [ground, a]\n'%s': 1\n" % PASSWD[:200].replace("\n", " "), "<a string of 200 characters>"),
    ("name: [%s]\nbodies: [ground]\n" % ", ".join(f"'{line}'" for line in PASSWD.splitlines()[:5]), "name"),
])
def test_long_field_values_are_described_not_quoted(text, place):
    with pytest.raises(InputError) as e:
        loads_model(text, "m.yaml")
    msg = str(e.value)
    assert msg.startswith(f"m.yaml: {place}"), msg
    _no_secret(msg)
    assert "characters" in msg or "items" in msg, msg


def test_short_field_values_are_still_quoted():
    with pytest.raises(InputError) as e:
        loads_model("bodies: [ground, a]\njoints:\n  - {type: Q, bodies: [ground, a], point: [0, 0, 0]}\n", "m.yaml")
    assert str(e.value).endswith("found 'Q'")
    with pytest.raises(InputError) as e:
        loads_model("bodies: [ground, a]\njoints:\n  - {type: R, bodies: [ground, a], point: [0, 0, 0], "
                    "axis: [0, 0, 0]}\n", "m.yaml")
    assert str(e.value).endswith("found [0, 0, 0]")


def test_a_yaml_syntax_error_quoting_a_long_token_is_bounded():
    tag = "!<tag:" + "x" * 500 + ">"
    with pytest.raises(InputError) as e:
        loads_model(f"bodies: {tag} [ground]\n", "m.yaml")
    assert "x" * (FOUND_CHARS + 1) not in str(e.value)
    assert len(str(e.value)) < 400


def test_batch_record_of_the_symlink_holds_no_content(passwd_link):
    from mobility.parallel import batch

    good = catalog_path("four_bar_planar")
    recs = batch([good, passwd_link, good], client="inline")
    assert [r["ok"] for r in recs] == [True, False, True]
    assert "found a string of" in recs[1]["error"]
    _no_secret(json.dumps(recs[1]))


# =========================================================================== 2. hostile names in pages

HOSTILE = ["<!--<script>", "</script><script>alert(1)</script>", "A<i>B</i>", "&amp;", "q\"u'o`te",
           "<!-- x", "x" * 10_000, "]]></script>", "a $x^{$ b"]


def _rename(doc: dict, names: list[str]) -> dict:
    """The document with its file name, bodies, joints and contacts renamed
    (cycling through ``names``, the file's name first; each made unique by a suffix)."""
    it = iter(range(10 ** 6))

    def fresh():
        k = next(it)
        return names[k % len(names)] + ("" if k < len(names) else f" {k}")

    out = dict(doc, name=fresh())  # the file's name is names[0]
    bodies = {}
    for b in doc["bodies"]:
        n = b if isinstance(b, str) else b["name"]
        bodies[n] = "ground" if n == "ground" else fresh()
    out["bodies"] = [bodies[b] if isinstance(b, str) else dict(b, name=bodies[b["name"]]) for b in doc["bodies"]]
    for key in ("joints", "contacts"):
        if key in doc:
            out[key] = [dict(j, name=fresh(), bodies=[bodies[x] for x in j["bodies"]]) for j in doc[key]]
    if "object" in doc:
        out["object"] = bodies[doc["object"]]
    out.pop("expect", None)
    return out


def hostile_file(tmp_path, stem: str, names=HOSTILE) -> Path:
    doc = _rename(yaml.safe_load(catalog_path(stem).read_text()), names)
    f = tmp_path / f"{stem}.yaml"
    f.write_text(yaml.safe_dump(doc, allow_unicode=True, width=10 ** 6))
    return f


class _Scripts(html.parser.HTMLParser):
    """Every <script> element: its attributes and its text, as an HTML parser sees them."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.scripts: list = []
        self._in = None

    def handle_starttag(self, tag, attrs):
        if tag == "script":
            self._in = [dict(attrs), ""]
            self.scripts.append(self._in)

    def handle_data(self, data):
        if self._in is not None:
            self._in[1] += data

    def handle_endtag(self, tag):
        if tag == "script":
            self._in = None


def check_page(page: str, figures_expected=None) -> dict:
    """The page's scripts are exactly the three it writes, none can be swallowed
    (no ``<!--``, ``<script``, ``</script`` in any script's text: an HTML parser
    leaves script data only at ``</script``, and enters its escaped states only at
    ``<!--``), and the data script's JSON parses; returns that JSON."""
    from mobility.viz import html as vh

    p = _Scripts()
    p.feed(page)
    p.close()
    kinds = [(a.get("type"), a.get("id")) for a, _ in p.scripts]
    assert kinds == [("application/json", "figures"), ("application/octet-stream", "plotly-gz"), (None, None)], kinds
    for _, text in p.scripts:
        low = text.lower()
        assert "<!--" not in low and "<script" not in low and "</script" not in low
    data, packed, code = (t for _, t in p.scripts)
    assert not set("<>&") & set(data)
    assert code == vh._JS
    assert packed == vh._plotly_js_packed()
    figures = json.loads(data)
    if figures_expected is not None:
        assert figures == json.loads(json.dumps(figures_expected))
    return figures


def _analysed(f):
    from mobility.viz import analyse_for_pictures

    m = load_model(f)
    return m, *analyse_for_pictures(m)


@pytest.mark.parametrize("stem", ["four_bar_planar", "bennett", "grasp_two_finger_spin"])
def test_report_with_hostile_names_keeps_its_scripts_and_json(tmp_path, stem):
    from mobility.viz.html import animation_figure, report_html, scene_figure
    from mobility.viz.scene import build_scene

    pytest.importorskip("plotly")
    f = hostile_file(tmp_path, stem)
    m, result, grasp, text = _analysed(f)
    assert any(b.name == HOSTILE[1] for b in m.bodies)
    page = report_html(m, result, grasp, text)
    scene = build_scene(m, result, grasp)
    main_fig = scene_figure(scene)
    figures = check_page(page)
    assert figures["figures"][0]["fig"] == json.loads(json.dumps(main_fig))
    assert [a["fig"] for a in figures["animations"]] == json.loads(json.dumps(
        [animation_figure(scene, a) for a in scene.animations]))
    # plotly strings are HTML-escaped: a name is shown as written, never as markup
    names = {t["name"] for t in main_fig["data"]}
    hovers = " ".join(t.get("hovertext", "") for t in main_fig["data"])
    for n in (b.name for b in m.bodies if b.name != "ground"):
        assert html.escape(n, quote=False) in names
        assert html.escape(n, quote=False) in hovers
    for t in main_fig["data"]:
        assert "<" not in t["name"] and "<" not in t.get("hovertext", "")
    assert main_fig["layout"]["title"]["text"] == html.escape(m.name, quote=False)
    # the HTML around the scripts shows the names escaped too
    assert html.escape(m.name) in page and m.name not in page.replace(html.escape(m.name), "")


def test_the_main_page_text_parts_have_no_raw_markup(tmp_path):
    """Outside the scripts, the page holds no element made from a name."""
    pytest.importorskip("plotly")
    from mobility.viz.html import report_html

    m, result, grasp, text = _analysed(hostile_file(tmp_path, "bennett"))
    page = report_html(m, result, grasp, text)
    assert "<i>B</i>" not in page and "<script>alert" not in page and "<!--" not in page


def test_move_page_with_hostile_names(tmp_path):
    pytest.importorskip("plotly")
    f = hostile_file(tmp_path, "four_bar_planar")
    m = load_model(f)
    drive = m.joints[-1].name
    out = tmp_path / "move.html"
    code, _, err = run_cli("move", f, "--drive", drive, "--steps", "8", "--step", "0.1", "--html", out)
    assert code == 0, err
    page = out.read_text(encoding="utf-8")
    figures = check_page(page)
    fig = figures["animations"][0]["fig"]
    assert all("<" not in t["name"] for t in fig["data"])
    assert html.escape(m.name) in page


@pytest.mark.parametrize("stem", ["four_bar_planar", "bennett"])
def test_static_pictures_with_hostile_names(tmp_path, stem):
    """PNG and SVG (matplotlib): a name is text, never mathtext ("$x^{$" made exit 3)."""
    import xml.etree.ElementTree as ET

    pytest.importorskip("matplotlib")
    f = hostile_file(tmp_path, stem, names=["a $x^{$ b $\\frac{$", *HOSTILE])  # the file's name first
    assert load_model(f).name.startswith("a $x^{$")
    png, svg = tmp_path / "r.png", tmp_path / "r.svg"
    for flag, out in (("--png", png), ("--svg", svg)):
        code, _, err = run_cli("report", f, flag, out, "-o", tmp_path / "r.html")
        assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ET.parse(svg)  # well-formed XML whatever the names


# --------------------------------------------------------------------------- in a real browser

# the real Chromium of the report's browser test, started once a module (skips saying why)
import test_viz_browser  # noqa: E402

browser = test_viz_browser.browser   # a pytest fixture, found by its name here


def _open(browser, path: Path):
    page, errors = test_viz_browser.open_page(browser)
    dialogs: list = []
    page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
    page.goto(path.as_uri())
    page.wait_for_function("document.body.dataset.ready", timeout=90_000)
    return page, errors, dialogs


@pytest.mark.parametrize("stem", ["four_bar_planar", "bennett", "grasp_two_finger_spin"])
def test_hostile_report_renders_in_chromium(browser, tmp_path, stem):
    import numpy as np
    from PIL import Image

    from mobility.viz import write_report

    f = hostile_file(tmp_path, stem)
    m = load_model(f)
    out = tmp_path / "report.html"
    write_report(m, out)
    page, errors, dialogs = _open(browser, out)
    try:
        assert page.evaluate("document.body.dataset.ready") == "1", errors
        assert not errors and not dialogs, (errors, dialogs)
        assert page.evaluate("document.scripts.length") == 4  # the page's three and plotly's, added by it
        px = np.asarray(Image.open(io.BytesIO(page.locator("#fig-main").screenshot())).convert("RGB"), float)
        assert px.std() > 10 and len(np.unique(px.reshape(-1, 3), axis=0)) > 30  # the plot drew
        # the title is the name as text: no italic made from "<i>", the characters shown as written
        title = page.evaluate("document.querySelector('#fig-main .gtitle').textContent")
        assert title == m.name, title[:80]
        italic = page.evaluate("document.querySelectorAll('#fig-main tspan[style*=\"italic\"]').length")
        assert italic == 0
        assert page.evaluate("document.querySelector('h1').textContent") == m.name
        assert page.evaluate("typeof window.alert === 'function' && !window.__pwned")
    finally:
        page.close()


def test_hostile_move_page_renders_in_chromium(browser, tmp_path):
    f = hostile_file(tmp_path, "four_bar_planar")
    m = load_model(f)
    out = tmp_path / "move.html"
    code, _, err = run_cli("move", f, "--drive", m.joints[-1].name, "--steps", "8", "--step", "0.1", "--html", out)
    assert code == 0, err
    page, errors, dialogs = _open(browser, out)
    try:
        assert page.evaluate("document.body.dataset.ready") == "1", errors
        assert not errors and not dialogs, (errors, dialogs)
        assert page.evaluate("document.querySelector('h1').textContent") == f"{m.name}: traced motion"
    finally:
        page.close()


# =========================================================================== 8. batch keeps every good record

@pytest.fixture
def hanging(tmp_path):
    """A model that takes far longer than the per-file limits below (one spatial
    loop of 1,000 revolutes written with 6 decimals: valid, but its smallest kept
    singular value, about π/1,000, is within what rounding those digits can do,
    so the sparse route does not certify it and one dense factorisation of a
    5,000 × 6,000 Jacobian decides: tens of seconds), a YAML whose robot include
    is a FIFO (refused before it is opened: it would block for ever), and a
    ``.yaml`` that is itself a FIFO (refused likewise)."""
    import math

    n = 1000
    bodies = ["ground"] + [f"b{i}" for i in range(1, n)]
    joints = [{"name": f"J{i}", "type": "R", "bodies": [bodies[i], bodies[(i + 1) % n]],
               "point": [round(math.cos(2 * math.pi * i / n), 6), round(math.sin(2 * math.pi * i / n), 6), 0.0],
               "axis": [round(math.sin(0.6) * math.cos(3.7 * i), 6), round(math.sin(0.6) * math.sin(3.7 * i), 6),
                        round(math.cos(0.6), 6)]} for i in range(n)]
    slow = tmp_path / "slow_loop.json"
    slow.write_text(json.dumps({"bodies": bodies, "joints": joints}))
    fifo = tmp_path / "fifo.urdf"
    os.mkfifo(fifo)
    include = tmp_path / "include_fifo.yaml"
    include.write_text("name: waits for a writer\nrobot: {file: fifo.urdf}\n")
    itself = tmp_path / "itself.yaml"
    os.mkfifo(itself)
    return slow, include, itself


def test_batch_inline_stops_the_hanging_file_and_keeps_the_others(hanging):
    from mobility.parallel import batch

    slow, include, itself = hanging
    good = [catalog_path("four_bar_planar"), catalog_path("bennett"), catalog_path("grasp_two_finger_spin")]
    files = [good[0], slow, good[1], itself, include, good[2]]
    t0 = time.monotonic()
    recs = batch(files, client="inline", file_time_limit=1.5)
    assert time.monotonic() - t0 < 60
    assert [r["file"] for r in recs] == [str(f) for f in files]
    assert [r["ok"] for r in recs] == [True, False, True, False, False, True]
    assert "stopped after 1.5 s, the per-file time limit" in recs[1]["error"]
    assert recs[1]["seconds"] >= 1.5
    assert "expected a regular file" in recs[3]["error"]
    assert "robot.file" in recs[4]["error"] and "not a regular file" in recs[4]["error"]
    recs = [recs[0], recs[1], recs[2], recs[3], recs[5]]
    # the good records are the ones the files give alone
    alone = batch(good, client="inline", file_time_limit=0)
    for a, r in zip(alone, [recs[0], recs[2], recs[4]]):
        assert {k: v for k, v in a.items() if k != "seconds"} == {k: v for k, v in r.items() if k != "seconds"}


def test_batch_command_on_dask_writes_every_record_in_order(hanging, tmp_path):
    slow, include, itself = hanging
    good = [catalog_path(n) for n in ("four_bar_planar", "bennett", "planar_shaky_triad")]
    files = [good[0], slow, good[1], slow, itself, good[2]]
    out = tmp_path / "records.jsonl"
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-m", "mobility", "batch", *map(str, files), "--workers", "2",
                        "--file-time-limit", "2", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                       timeout=240)
    elapsed = time.monotonic() - t0
    assert p.returncode == 2, p.stderr  # some files refused; every record written
    recs = [json.loads(line) for line in out.read_text().splitlines()]
    assert [r["file"] for r in recs] == [str(f) for f in files]
    assert [r["ok"] for r in recs] == [True, False, True, False, False, True]
    for k in (1, 3):
        assert recs[k]["error"] == f"{slow}: stopped after 2 s, the per-file time limit (raise it with " \
                                   "--file-time-limit SECONDS, 0 for none)"
    assert [r["mobility"] for r in recs if r["ok"]] == [yaml.safe_load(f.read_text())["expect"]["mobility"]
                                                         for f in good]
    assert "6 files: 3 done, 3 refused" in p.stderr
    assert elapsed < 120, elapsed


def test_file_time_limit_refused_when_negative():
    code, out, err = run_cli("batch", catalog_path("four_bar_planar"), "--file-time-limit", "-1")
    assert code == 2 and not out and "--file-time-limit: expected a number of seconds >= 0" in err


@pytest.fixture
def silent_server():
    """A TCP server that accepts every connection and never says a word."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    conns, stop = [], threading.Event()

    def serve():
        srv.settimeout(0.2)
        while not stop.is_set():
            try:
                conns.append(srv.accept()[0])
            except OSError:
                continue

    t = threading.Thread(target=serve, daemon=True)
    t.start()
    yield srv.getsockname()[1], conns
    stop.set()
    t.join()
    for c in conns:
        c.close()
    srv.close()


def test_a_scheduler_that_never_answers_fails_after_the_connect_timeout(silent_server):
    from mobility.parallel import CONNECT_TIMEOUT

    port, conns = silent_server
    t0 = time.monotonic()
    code, out, err = run_cli("batch", catalog_path("four_bar_planar"), "--scheduler", f"tcp://127.0.0.1:{port}")
    elapsed = time.monotonic() - t0
    assert code == 2 and not out, err
    assert err.startswith("mobility: error: <command line>: --scheduler: expected the address of a running "
                          f"Dask scheduler (answering within {CONNECT_TIMEOUT:g} s)"), err
    assert "sent nothing" in err and err.count("\n") == 1
    assert conns, "the server was never reached"
    assert CONNECT_TIMEOUT - 0.5 <= elapsed < CONNECT_TIMEOUT + 10, elapsed


def test_a_scheduler_address_with_nothing_listening_is_refused():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    t0 = time.monotonic()
    code, out, err = run_cli("batch", catalog_path("four_bar_planar"), "--scheduler", f"tcp://127.0.0.1:{port}")
    assert code == 2 and "--scheduler" in err and time.monotonic() - t0 < 15


@pytest.mark.parametrize("text", [
    "bodies: [ground, a]\njoints: []\n",                       # a free body, nothing to draw
    "space: planar\nbodies: [ground, a]\njoints: []\n",
    "bodies: [ground, a, b]\njoints: [{type: R, bodies: [ground, a], point: [0, 0, 0], axis: [0, 0, 1]}]\n",
])
def test_report_of_free_bodies_without_shapes(tmp_path, text):
    """A body with neither a shape nor a joint has nothing drawn, yet it moves (6 or 3
    freedoms): the report animates it in the scene's bounds (it was an internal error, exit 3,
    from stacking no points), and its page holds one animation a motion."""
    pytest.importorskip("plotly")
    f = tmp_path / "free.yaml"
    f.write_text(text)
    out = tmp_path / "free.html"
    p = subprocess.run([sys.executable, "-m", "mobility", "report", str(f), "-o", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    page = out.read_text(encoding="utf-8")
    assert page.count('"frames"') >= 1 and "motion" in page
