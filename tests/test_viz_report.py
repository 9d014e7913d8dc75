"""``mobility report`` on every catalog file: a self-contained page under
5 MB that references nothing on the network and carries the text report's
sentences; static PNG/SVG figures; the command line's refusals."""
import re

import pytest

from mobility.check import catalog_files, catalog_path
from mobility.cli import main
from mobility.format import load_model
from mobility.mechanism.analysis import analyze
from mobility.mechanism.report import mobility_text, verdict
from mobility.viz import analyse_for_pictures
from mobility.viz.html import report_html

pytest.importorskip("plotly")
pytest.importorskip("matplotlib")

REMOTE = re.compile(r"""<(script|link|img|iframe)[^>]*\b(src|href)\s*=|https?://""", re.I)


def test_every_catalog_file_makes_a_small_offline_report():
    files = catalog_files()
    assert len(files) >= 50
    for f in files:
        m = load_model(f)
        result, grasp, text = analyse_for_pictures(m)
        page = report_html(m, result, grasp, text)
        size = len(page.encode("utf-8"))
        assert size < 5_000_000, (f.name, size)
        assert not REMOTE.search(page), (f.name, REMOTE.search(page).group(0))
        import html as _html
        assert _html.escape(verdict(result)) in page, f.name
        assert _html.escape(mobility_text(result, m.file).splitlines()[3]) in page
        for dep in result.dependencies:
            for _, _, words in dep.carried:
                assert _html.escape(words) in page


def test_report_html_carries_the_grasp_text():
    from mobility.grasp import analyze_grasp
    from mobility.grasp.report import grasp_text
    import html as _html

    m = load_model(catalog_path("grasp_two_finger_spin"))
    _, grasp, text = analyse_for_pictures(m)
    assert grasp is not None
    page = report_html(m, analyze(m), grasp, text)
    for line in grasp_text(analyze_grasp(m)).splitlines()[:3] + ["force closure"]:
        assert _html.escape(line) in page


def test_cli_report_html_png_svg(tmp_path, capsys):
    f = catalog_path("four_bar_spatial_parallel")
    out = tmp_path / "r.html"
    assert main(["report", str(f), "-o", str(out)]) == 0
    assert out.stat().st_size > 100_000 and out.read_text().startswith("<!DOCTYPE html>")
    png = tmp_path / "r.png"
    assert main(["report", str(catalog_path("planar_shaky_triad")), "--png", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = tmp_path / "r.svg"
    assert main(["report", str(f), "--svg", str(svg)]) == 0
    assert "<svg" in svg.read_text()[:2000]
    assert "wrote" in capsys.readouterr().out


def test_cli_report_refusals(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("bodies: [ground, a]\njoints: [{type: R, bodies: [ground, a], point: [0, 0, 0], axis: [0, 0, 0]}]\n")
    assert main(["report", str(bad), "-o", str(tmp_path / "x.html")]) == 2
    assert not (tmp_path / "x.html").exists()
    f = str(catalog_path("bennett"))
    assert main(["report", f, "-o", str(tmp_path / "no" / "such" / "x.html")]) == 2
    err = capsys.readouterr().err
    assert ": -o: " in err and "existing folder" in err and err.count("\n") == 2
    with pytest.raises(SystemExit) as e:
        main(["report", f, "--png", "a.png", "--svg", "a.svg"])
    assert e.value.code == 2


def test_static_figure_draws_motion_and_self_stress(tmp_path):
    from mobility.viz.scene import build_scene
    from mobility.viz.static import figure, motion_arrows

    m = load_model(catalog_path("bennett"))
    r = analyze(m)
    scene = build_scene(m, r)
    arrows = motion_arrows(scene)
    assert arrows and max(float((v ** 2).sum()) for _, v in arrows) > 0
    fig = figure(scene)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]  # the legend under the drawing
    assert sum(lab.startswith("self-stress") for lab in labels) == r.dependent
    assert any("free motion" in lab for lab in labels)


def test_gallery_shows_every_catalog_file():
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    text = (root / "docs" / "gallery.md").read_text()
    for f in catalog_files():
        assert f"(gallery/{f.stem}.png)" in text, f.stem
        png = root / "docs" / "gallery" / f"{f.stem}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size < 60_000


def test_long_carrier_lists_fold_into_details():
    """A planar loop of 12 revolutes written in space: its 3 dependencies are carried
    alike by all 12 hinges. The panel names the first 8 in the line and folds the other
    4 into a <details>; every hinge of the file is still on the page."""
    import math

    from mobility.format import loads_model
    from mobility.mechanism.report import NAMES_LISTED

    n = 12
    lines = ["bodies: [ground, " + ", ".join(f"b{i}" for i in range(1, n)) + "]", "joints:"]
    names = ["ground"] + [f"b{i}" for i in range(1, n)]
    for i in range(n):
        t = 2 * math.pi * i / n
        lines.append(f"  - {{name: J{i}, type: R, bodies: [{names[i]}, {names[(i + 1) % n]}], "
                     f"point: [{math.cos(t)!r}, {math.sin(t)!r}, 0], axis: [0, 0, 1]}}")
    m = loads_model("\n".join(lines) + "\n")
    r, grasp, text = analyse_for_pictures(m)
    assert r.dependent == 3
    page = report_html(m, r, grasp, text)
    panel = page[page.index("Dependent constraints and their self-stresses"):]
    first = ", ".join(f"J{i}" for i in range(NAMES_LISTED))
    rest = ", ".join(f"J{i}" for i in range(NAMES_LISTED, n))
    folded = f"{first} <details class='more'><summary>and {n - NAMES_LISTED} more</summary>{rest}</details>"
    assert panel.count("alike by " + folded) == 3
    assert f"carried by the joints and contacts {folded}" in panel
