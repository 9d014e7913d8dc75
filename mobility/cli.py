"""The command line: parse, call, render. Exit 0 done, 1 a check found a
mismatch, 2 refused input or usage (``shared/spec/CLI.md``)."""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from mobility.errors import InputError

EXIT_OK, EXIT_MISMATCH, EXIT_REFUSED = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors: one line, exit 2
        self.print_usage(sys.stderr)
        print(f"mobility: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_REFUSED)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="mobility", description="How a mechanism or a grasp can move, and why.")
    p.add_argument("--version", action="version", version="mobility " + _version())
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    a = sub.add_parser("analyze", help="count against rank, dependent constraints, motions")
    a.add_argument("files", nargs="+", metavar="FILE")
    a.add_argument("--json", action="store_true", help="one JSON object (an array for several files)")
    a.add_argument("--exact", action="store_true", help="rank in exact rational arithmetic (sympy)")
    a.add_argument("--rtol", type=float, default=None,
                   help="relative singular-value tolerance of the floating rank (default 1e-9)")

    c = sub.add_parser("check", help="run the files' expect blocks")
    c.add_argument("paths", nargs="*", metavar="PATH")
    c.add_argument("--catalog", action="store_true", help="check the bundled catalog")
    c.add_argument("--json", action="store_true")
    c.add_argument("--exact", action="store_true", help="use exact rank for the checks")

    g = sub.add_parser("grasp", help="grasp matrices G, J, classes and closure")
    g.add_argument("file", metavar="FILE")
    g.add_argument("--json", action="store_true")

    v = sub.add_parser("velocity", help="forward or inverse velocity kinematics of a grasp")
    v.add_argument("file", metavar="FILE")
    grp = v.add_mutually_exclusive_group(required=True)
    grp.add_argument("--qdot", metavar="Q1,Q2,...", help="joint rates: find the object twist")
    grp.add_argument("--twist", metavar="V1,...,V6", help="object twist [v; w]: find joint rates")
    v.add_argument("--json", action="store_true")

    k = sub.add_parser("contacts", help="contacts detected from the bodies' shapes")
    k.add_argument("file", metavar="FILE")
    k.add_argument("--json", action="store_true")
    k.add_argument("--write", metavar="OUT", help="write the file with explicit contacts to OUT")

    sub.add_parser("catalog", help="list the bundled catalog")

    # -- batch and sweep (issue 15): mobility.parallel, mobility.sweeps --
    b = sub.add_parser("batch", help="many files in parallel (Dask): one JSON record a file")
    b.add_argument("paths", nargs="+", metavar="PATH", help="files, or folders (walked)")
    b.add_argument("--command", dest="batch_command", choices=("analyze", "grasp", "check"),
                   default="analyze", help="what to run on each file (default analyze)")
    b.add_argument("--exact", action="store_true", help="exact rank (analyze, check)")
    b.add_argument("--finite", action="store_true", help="finite mobility (analyze --finite)")
    b.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes of the local Dask cluster (default: the CPU count)")
    b.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="an existing Dask scheduler, e.g. tcp://host:8786 (or DASK_SCHEDULER_ADDRESS)")
    b.add_argument("--out", metavar="F.jsonl|F.parquet", default=None,
                   help="write the records there (default: JSON lines on stdout)")
    s = sub.add_parser("sweep", help="one file with its params varied over a grid")
    s.add_argument("file", metavar="FILE")
    s.add_argument("--vary", action="append", required=True, metavar="NAME=START:STOP:COUNT",
                   help="a parameter of the file's params and its grid (repeat for a product grid)")
    s.add_argument("--along-motion", type=int, default=None, metavar="STEPS",
                   help="sample along the traced motion instead (needs mobility move)")
    s.add_argument("--finite", action="store_true", help="finite mobility of each sample")
    s.add_argument("--workers", type=int, default=None, metavar="N")
    s.add_argument("--scheduler", metavar="ADDRESS", default=None)
    s.add_argument("--json", action="store_true")
    return p


def _version() -> str:
    from mobility import __version__
    return __version__


def _emit_json(items, many: bool):
    obj = items if many else items[0]
    print(json.dumps(obj, indent=2, default=_json_default))


def _json_default(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


json_default = _json_default  # public: mobility.parallel renders records as --json does


def _floats(text: str, what: str) -> np.ndarray:
    try:
        vals = [float(t) for t in text.replace(" ", "").split(",") if t != ""]
    except ValueError:
        raise InputError("<command line>", what, "comma-separated numbers", repr(text)) from None
    if not vals or not all(np.isfinite(vals)):
        raise InputError("<command line>", what, "comma-separated finite numbers", repr(text))
    return np.array(vals)


def cmd_analyze(args) -> int:
    from mobility.format import load_model
    from mobility.linalg import RTOL
    from mobility.mechanism.analysis import analyze
    from mobility.mechanism.report import mobility_text

    rtol = RTOL if args.rtol is None else args.rtol
    if not (0 < rtol < 1):
        raise InputError("<command line>", "--rtol", "a tolerance between 0 and 1", repr(args.rtol))
    models = [load_model(f) for f in args.files]  # refuse before computing anything
    results = [analyze(m, exact=args.exact, rtol=rtol) for m in models]
    if args.json:
        _emit_json([r.to_dict() for r in results], len(results) > 1)
    else:
        print("\n\n".join(mobility_text(r, m.file) for r, m in zip(results, models)))
    return EXIT_OK


def cmd_check(args) -> int:
    from mobility.check import catalog_files, check_model, collect_files
    from mobility.format import load_model

    files = list(catalog_files()) if args.catalog else []
    files += collect_files(args.paths)
    if not files:
        raise InputError("<command line>", "PATH", "a mechanism file or folder, or --catalog", "nothing")
    models = [load_model(f) for f in files]
    results = [check_model(m, exact=args.exact) for m in models]
    if args.json:
        _emit_json([r.to_dict() for r in results], True)
    else:
        width = max(len(str(getattr(f, "name", f))) for f in files)
        for f, r in zip(files, results):
            shown = ", ".join(f"{k} {_short(r.found[k])}" for k in r.checked)
            name = getattr(f, "name", str(f))
            if r.ok:
                print(f"ok    {name:<{width}}  {shown}")
            else:
                bad = "; ".join(f"{k}: expected {_short(e)}, found {_short(v)}" for k, e, v in r.mismatches)
                print(f"FAIL  {name:<{width}}  {bad}")
        n_bad = sum(not r.ok for r in results)
        print(f"{len(results)} files: {len(results) - n_bad} ok, {n_bad} failed")
    return EXIT_MISMATCH if any(not r.ok for r in results) else EXIT_OK


def _short(x) -> str:
    s = json.dumps(x, default=_json_default)
    return s if len(s) <= 60 else s[:57] + "..."


def cmd_grasp(args) -> int:
    from mobility.format import load_model
    from mobility.grasp import analyze_grasp
    from mobility.grasp.report import grasp_text

    model = load_model(args.file)
    result = analyze_grasp(model)
    if args.json:
        _emit_json([result.to_dict()], False)
    else:
        print(grasp_text(result))
    return EXIT_OK


def cmd_velocity(args) -> int:
    from mobility.format import load_model
    from mobility.grasp import forward_velocity, grasp_matrices, inverse_velocity
    from mobility.grasp.report import velocity_text

    model = load_model(args.file)
    gm = grasp_matrices(model)
    if args.qdot is not None:
        result = forward_velocity(gm, _floats(args.qdot, "--qdot"))
    else:
        result = inverse_velocity(gm, _floats(args.twist, "--twist"))
    if args.json:
        _emit_json([result.to_dict()], False)
    else:
        print(velocity_text(result))
    return EXIT_OK


def cmd_contacts(args) -> int:
    from mobility.detection import contacts_report, contacts_text, write_explicit
    from mobility.format import load_model

    model = load_model(args.file)
    if args.write:
        write_explicit(model, args.file, args.write)
    if args.json:
        report = contacts_report(model)
        if args.write:
            report["written"] = args.write
        _emit_json([report], False)
    else:
        print(contacts_text(model))
        if args.write:
            print(f"wrote {args.write}")
    return EXIT_OK


def cmd_catalog(args) -> int:
    from mobility.check import catalog_files
    from mobility.format import load_model

    for f in catalog_files():
        m = load_model(f)
        print(f"{f.stem:<40} {m.name}")
    return EXIT_OK


COMMANDS = {"analyze": cmd_analyze, "check": cmd_check, "grasp": cmd_grasp,
            "velocity": cmd_velocity, "contacts": cmd_contacts, "catalog": cmd_catalog}


def _join_vector_options(argv: list) -> list:
    """``--qdot -0.1,0.2`` would read -0.1,0.2 as an option: join such a value
    to its option (``--qdot=-0.1,0.2``) before argparse sees it."""
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if tok in ("--qdot", "--twist") and i + 1 < len(argv) and argv[i + 1].startswith("-"):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def cmd_batch(args) -> int:
    from mobility.parallel import batch, check_out, write_records

    check_out(args.out)
    if args.workers is not None and args.workers < 1:
        raise InputError("<command line>", "--workers", "a number of processes >= 1", repr(args.workers))
    records = batch(args.paths, args.batch_command, exact=args.exact, finite=args.finite,
                    workers=args.workers, scheduler=args.scheduler)
    if args.out:
        write_records(records, args.out)
    else:
        for r in records:
            print(json.dumps(r, default=_json_default))
    refused = [r for r in records if r["error"]]
    bad = [r for r in records if not r["ok"] and not r["error"]]
    if args.out or refused:
        print(f"{len(records)} files: {len(records) - len(refused)} done, {len(refused)} refused"
              + (f", {len(bad)} failed the check" if args.batch_command == "check" else "")
              + (f"; wrote {args.out}" if args.out else ""), file=sys.stderr)
    return EXIT_REFUSED if refused else EXIT_MISMATCH if bad else EXIT_OK


def cmd_sweep(args) -> int:
    from mobility.sweeps import parse_vary, sweep, sweep_text

    result = sweep(args.file, [parse_vary(v) for v in args.vary], along_motion=args.along_motion,
                   finite=args.finite, workers=args.workers, scheduler=args.scheduler)
    if args.json:
        _emit_json([result.to_dict()], False)
    else:
        print(sweep_text(result))
    return EXIT_OK


COMMANDS.update(batch=cmd_batch, sweep=cmd_sweep)


def main(argv=None) -> int:
    """Entry point of the ``mobility`` command."""
    parser = _parser()
    args = parser.parse_args(_join_vector_options(sys.argv[1:] if argv is None else list(argv)))
    if not args.command:
        parser.print_help(sys.stderr)
        return EXIT_REFUSED
    try:
        return COMMANDS[args.command](args)
    except InputError as exc:
        print(f"mobility: error: {exc}", file=sys.stderr)
        return EXIT_REFUSED
    except BrokenPipeError:
        return EXIT_OK


if __name__ == "__main__":
    raise SystemExit(main())
