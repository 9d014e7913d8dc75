"""The bundled catalog is a test suite: every file's expect block holds, and
exact and floating-point rank agree on every mechanism."""
import pytest

from mobility.check import catalog_files, check_model
from mobility.format import load_model
from mobility.mechanism.analysis import analyze

FILES = catalog_files()


def test_catalog_is_big_enough():
    assert len(FILES) >= 24


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_expectations(path):
    model = load_model(path)
    assert model.expect, f"{path.name} has no expect block"
    assert model.source, f"{path.name} cites no source"
    result = check_model(model)
    assert result.ok, result.mismatches


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_exact_rank_agrees_with_float(path):
    model = load_model(path)
    r = analyze(model, exact=True)
    assert r.exact["agrees"], (r.exact, r.rank)
    assert r.mobility - r.count == r.dependent >= 0


def test_generated_files_match_their_generator():
    # The generated catalog files (and docs/catalog.md) are what tools/make_catalog.py
    # writes from its parameters: nobody edited a number by hand.
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    p = subprocess.run([sys.executable, str(root / "tools" / "make_catalog.py"), "--check"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
