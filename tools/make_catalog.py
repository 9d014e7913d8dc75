#!/usr/bin/env python3
"""Generate the catalog of classic mechanisms, ``mechanisms/*.yaml``, from their parameters.

Every file is built here from the parameters that define it (DH tables, link lengths and twists,
platform radii, joint angles), so its numbers are reproducible and documented: the parameters are
repeated as comments at the head of each file. Edit this script, not the files, and run it again.

Exactness. The tool computes the rank both in floating point and exactly from the decimal values in
the file, and the test suite asks the two to agree on every catalog file. So all geometry is built
in exact arithmetic (sympy): angles are chosen with a rational half-angle tangent t, which makes
cos = (1 - t^2)/(1 + t^2) and sin = 2t/(1 + t^2) rational; DH twists of +-90 degrees are exact; every
special condition a mechanism's mobility relies on (Bennett's a/sin(alpha) = b/sin(beta), a Goldberg
or Bricard linkage's symmetry, parallel or coaxial axes, collinear pivots) then holds exactly in the
rationals written to the file. Numbers are written as integers, exact decimals (0.4318) or quoted
rationals ("3/13"). Only the Delta robot, the Stewart-Gough platform and the 3-RPS platform use
sqrt(3) (their 120-degree layouts), written as expressions such as "1/2*sqrt(3)"; their mobility is
that of general position and relies on no exact special condition.

The ``expect`` block of each file comes from the literature or closed-form counting, never from
running the tool: ``freedoms`` and ``constraints`` are tallied here from the joint table of
FORMAT.md (the same arithmetic as the lecture notes), ``mobility`` and ``idle`` are the published or
hand-derived values given below with each mechanism, and ``rank = freedoms - mobility`` and
``dependent = constraints - rank`` follow. Where a source states the Grubler-Kutzbach count it is
given too, and the script asserts that the tally agrees with it. The loop closures of the DH-built
linkages (Bennett and the two Bennett loops of the Goldberg linkage) are asserted exactly as well.

Layout: ``catalog_exact.py`` (exact geometry), ``catalog_tally.py`` (the ``Mechanism`` record and
the independent tally), ``catalog_mechanisms.py`` (one record a mechanism, with its citation and
reason), ``catalog_render.py`` (YAML and docs/catalog.md); this script writes or checks them.

Usage::

    python tools/make_catalog.py              # (re)write mechanisms/*.yaml
    python tools/make_catalog.py --check      # exit 1 if any file differs from what would be written
    python tools/make_catalog.py --out DIR    # write somewhere else
    python tools/make_catalog.py --list       # print file, name and the expected numbers
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the catalog_* modules beside this script

from catalog_mechanisms import CATALOG  # noqa: E402
from catalog_render import ROOT, render, render_docs  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "mechanisms", help="folder to write to")
    ap.add_argument("--check", action="store_true",
                    help="write nothing; exit 1 if a file differs from what would be written")
    ap.add_argument("--list", action="store_true", help="print each file's expected numbers")
    ap.add_argument("--docs", type=Path, default=ROOT / "docs" / "catalog.md",
                    help="where to write the catalog table (docs/catalog.md)")
    args = ap.parse_args(argv)
    if args.list:
        for m in CATALOG:
            e = m.expect
            print(f"{m.file:36s} " + " ".join(f"{k}={v}" for k, v in e.items()))
        return 0
    stale = []
    for m in CATALOG:
        path = args.out / m.file
        text = render(m)
        if args.check:
            if not path.exists() or path.read_text(encoding="utf-8") != text:
                stale.append(path.name)
        else:
            args.out.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
    docs = render_docs(CATALOG)
    if args.check:
        if not args.docs.exists() or args.docs.read_text(encoding="utf-8") != docs:
            stale.append(args.docs.name)
    else:
        args.docs.parent.mkdir(parents=True, exist_ok=True)
        args.docs.write_text(docs, encoding="utf-8")
    if args.check and stale:
        print("out of date: " + ", ".join(stale), file=sys.stderr)
        return 1
    if not args.check:
        print(f"wrote {len(CATALOG)} files to {args.out} and the table to {args.docs}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
