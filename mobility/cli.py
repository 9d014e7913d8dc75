"""The command line: parse, call, render. Exit 0 done, 1 a check found a
mismatch, 2 refused input or usage (``shared/spec/CLI.md``), 3 an internal
error (a bug: one line asking for a report; the traceback with ``--debug``)."""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from mobility.errors import ArgumentError, InputError, warnings_once

__all__ = ["main"]

EXIT_OK, EXIT_MISMATCH, EXIT_REFUSED, EXIT_INTERNAL = 0, 1, 2, 3
TIME_LIMIT = 60.0  # seconds a command may run (--time-limit), docs/cli.md
_FOREVER = 1e6  # a longer limit (inf included) is no limit
MAX_BYTES_OPTION = 2**40  # --max-bytes: at most 1 TiB (a larger number is a typo, not a budget)


class _TimeLimit(BaseException):
    """Raised by the alarm; a BaseException so no ``except Exception`` swallows it."""


def _on_alarm(signum, frame):
    raise _TimeLimit()


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors: one line, exit 2
        print(f"mobility: error: {message} (see: {self.prog} --help)", file=sys.stderr)
        raise SystemExit(EXIT_REFUSED)


def _global_options() -> argparse.ArgumentParser:
    """Options accepted before or after the command (docs/cli.md)."""
    g = _Parser(add_help=False)
    g.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show the traceback of an internal error (and numpy's warnings)")
    g.add_argument("--verbose", action="store_true", default=argparse.SUPPRESS,
                   help="list each file a model names but was left out (absent meshes), not only their count")
    g.add_argument("--max-bytes", type=int, metavar="N", default=argparse.SUPPRESS,
                   help="largest mechanism file read, in bytes (default 4 MiB)")
    g.add_argument("--contact-tol", type=float, metavar="T", default=argparse.SUPPRESS,
                   help="touching tolerance of detected contacts and closing, relative to the scene "
                        "size (default 1e-6)")
    g.add_argument("--time-limit", type=float, metavar="SECONDS", default=argparse.SUPPRESS,
                   help=f"stop a command running longer (default {TIME_LIMIT:g} s; 0: no limit)")
    return g


class _CommandParser(_Parser):
    """A command's parser: the global options are accepted after the command too."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, parents=[_global_options()], **kwargs)


def _parser() -> argparse.ArgumentParser:
    common = _global_options()
    p = _Parser(prog="mobility", description="How a mechanism or a grasp can move, and why.",
                parents=[common])
    p.add_argument("--version", action="version", version="mobility " + _version())
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_CommandParser)

    a = sub.add_parser("analyze", aliases=["analyse"],
                       help="count against rank, dependent constraints, motions")
    a.add_argument("files", nargs="+", metavar="FILE", help="a file, or a catalog name (bennett)")
    a.add_argument("--json", action="store_true", help="one JSON object (an array for several files)")
    a.add_argument("--exact", action="store_true", help="rank in exact rational arithmetic (sympy)")
    a.add_argument("--rtol", type=float, default=None,
                   help="relative singular-value tolerance of the floating rank (default 1e-9)")
    a.add_argument("--detail", action="store_true",
                   help="every dependent equation and every carried body in full (default: repeated "
                        "patterns once, with where)")
    a.add_argument("--finite", action="store_true",
                   help="bracket the finite mobility: branches, shaky, kinematotropic")

    c = sub.add_parser("check", help="run the files' expect blocks")
    c.add_argument("paths", nargs="*", metavar="PATH")
    c.add_argument("--catalog", action="store_true", help="check the bundled catalog")
    c.add_argument("--json", action="store_true")
    c.add_argument("--exact", action="store_true", help="use exact rank for the checks")

    g = sub.add_parser("grasp", help="grasp matrices G, J, classes and closure")
    g.add_argument("file", metavar="FILE")
    g.add_argument("--json", action="store_true")
    g.add_argument("--detail", action="store_true",
                   help="every basis and matrix in full (default: those of more than 20,000 "
                        "numbers left out of --json, repeated lines of the text grouped)")
    g.add_argument("--epsilon", choices=("bounded", "exact"), default="bounded",
                   help="the Ferrari-Canny epsilon: exact within a work budget, else certified bounds "
                        "(bounded, the default), or always exact (exact: seconds for a big round grasp)")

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

    mv = sub.add_parser("move", help="trace the motion by continuation: path and events")
    mv.add_argument("file", metavar="FILE")
    how = mv.add_mutually_exclusive_group()
    how.add_argument("--along", type=int, default=1, metavar="K",
                     help="follow the K-th free motion (default 1)")
    how.add_argument("--drive", metavar="JOINT",
                     help="drive by this joint's value; one freedom of a U, S, C or E joint as "
                          "JOINT:I (1-based, FORMAT.md order)")
    mv.add_argument("--steps", type=int, default=100, metavar="N", help="steps (default 100)")
    mv.add_argument("--step", type=float, default=0.05, metavar="H",
                    help="initial step, dimensionless arclength (default 0.05)")
    mv.add_argument("--range", metavar="LO,HI", help="stop when the driving joint leaves [LO, HI]")
    mv.add_argument("--switch", metavar="K[,K...]",
                    help="at the K-th branch point passed (1 the first), leave along the other "
                         "branch (default: stay on the branch the path came along)")
    out = mv.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="path and events as JSON")
    out.add_argument("--csv", action="store_true", help="one row a step")
    mv.add_argument("--html", metavar="OUT.html",
                    help="also write a self-contained page: the motion animated, rank and smallest "
                         "singular values along the path, the events")

    sub.add_parser("catalog", help="list the bundled catalog")

    # model files (URDF, MJCF, DH chains, robot:): joint values and conversion
    cv = sub.add_parser("convert", help="write the world-coordinate YAML of a model file")
    cv.add_argument("file", metavar="FILE")
    cv.add_argument("--to", choices=["yaml", "json"], default="yaml")
    cv.add_argument("-o", "--output", metavar="OUT", help="write to OUT instead of stdout")

    r = sub.add_parser("report", help="a self-contained HTML report, or a static figure (--png/--svg)")
    r.add_argument("file", metavar="FILE")
    r.add_argument("-o", "--output", metavar="OUT.html", help="the HTML report (default FILE's name .html)")
    fig = r.add_mutually_exclusive_group()
    fig.add_argument("--png", metavar="OUT.png", help="a static figure instead (matplotlib)")
    fig.add_argument("--svg", metavar="OUT.svg", help="a static figure instead (matplotlib)")
    r.add_argument("--epsilon", choices=("bounded", "exact"), default="bounded",
                   help="a grasp's Ferrari-Canny epsilon, as for grasp --epsilon")

    ad = sub.add_parser("advise", help="proposals that make an over-constrained mechanism exactly "
                        "constrained, each verified")
    ad.add_argument("file", metavar="FILE")
    ad.add_argument("--json", action="store_true")
    ad.add_argument("--write", metavar="FIXED.yaml", help="write proposal --pick K as a world-coordinate YAML")
    ad.add_argument("--pick", type=int, default=1, metavar="K", help="the proposal --write writes (default 1)")

    for sp in (a, c, g, cv, r, mv, ad):
        sp.add_argument("--q", action="append", default=[], metavar="NAME=VALUE",
                        help="a joint value of a model file (repeatable)")
        sp.add_argument("--keyframe", metavar="NAME", help="an MJCF keyframe")

    # -- batch and sweep: mobility.parallel, mobility.sweeps --
    b = sub.add_parser("batch", help="many files in parallel (Dask): one JSON record a file")
    b.add_argument("paths", nargs="+", metavar="PATH", help="files, or folders (walked)")
    b.add_argument("--command", dest="batch_command", choices=("analyze", "grasp", "check"),
                   default="analyze", help="what to run on each file (default analyze)")
    b.add_argument("--exact", action="store_true", help="exact rank (analyze, check)")
    b.add_argument("--finite", action="store_true", help="finite mobility (analyze --finite)")
    b.add_argument("--epsilon", choices=("bounded", "exact"), default="bounded",
                   help="a grasp's Ferrari-Canny epsilon (--command grasp), as for grasp --epsilon")
    b.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes of the local Dask cluster (default: the CPU count)")
    b.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="an existing Dask scheduler, e.g. tcp://host:8786 (or DASK_SCHEDULER_ADDRESS)")
    b.add_argument("--out", metavar="F.jsonl|F.parquet", default=None,
                   help="write the records there (default: JSON lines on stdout)")
    b.add_argument("--file-time-limit", type=float, metavar="SECONDS", default=None,
                   help="stop a file running longer and write its error record (default 60 s; 0: no "
                        "limit); the whole run has no --time-limit unless one is given")
    s = sub.add_parser("sweep", help="one file with its params varied over a grid")
    s.add_argument("file", metavar="FILE")
    s.add_argument("--vary", action="append", default=[], metavar="NAME=START:STOP:COUNT",
                   help="a parameter of the file's params and its grid (repeat for a product grid)")
    s.add_argument("--along-motion", type=int, default=None, metavar="STEPS",
                   help="sample the file along its traced motion (mobility move) instead of a grid")
    s.add_argument("--finite", action="store_true", help="finite mobility of each sample")
    s.add_argument("--workers", type=int, default=None, metavar="N")
    s.add_argument("--scheduler", metavar="ADDRESS", default=None)
    s.add_argument("--json", action="store_true")
    return p


def _load(path, args):
    """Read any input file with the command's --q/--keyframe."""
    return _load_with_document(path, args)[0]


def _load_with_document(path, args):
    """(model, world document) of any input file with the command's --q/--keyframe, read once."""
    from mobility.format import load_model_document
    from mobility.importers import parse_q_options
    q = parse_q_options(getattr(args, "q", None))
    keyframe = getattr(args, "keyframe", None)
    return load_model_document(path, q=q or None, keyframe=keyframe)


def writable_path(path, option: str, source=None) -> None:
    """Refuse, before anything is computed, an output path that cannot be
    written: a folder, a path in a missing folder, or one holding a NUL byte
    (every output option: convert -o, report -o/--png/--svg, move --html,
    advise and contacts --write, batch --out); and the command's input file
    ``source`` itself (a catalog name as the file it names), which writing would
    overwrite: the file's comments, and with ``advise --write`` its design, lost."""
    import os
    import pathlib

    if path is None:
        return
    text = str(path)
    if "\0" in text or not text:
        raise InputError("<command line>", option, "a file name", f"a name of {len(text)} characters "
                         "holding a NUL byte" if text else "an empty name")
    p = pathlib.Path(text)
    if p.is_dir():
        raise InputError("<command line>", option, "a file to write", f"{text!r}, a folder")
    if not p.resolve().parent.is_dir():
        raise InputError("<command line>", option, "a path in an existing folder", repr(text))
    src = None if source is None else pathlib.Path(_model_path(source))
    if src is not None and (p.resolve() == src.resolve() or (p.exists() and src.exists() and os.path.samefile(p, src))):
        raise InputError("<command line>", option, "a file other than the input it reads (writing there would "
                         "overwrite it)", f"{text!r}, the input {str(source)!r}")


def scheduler_address(text) -> None:
    """Refuse a ``--scheduler`` that is not a Dask scheduler address
    (``tcp://HOST:PORT``, ``tls://HOST:PORT`` or ``HOST:PORT``) before
    anything is computed."""
    import re

    if text is None:
        return
    if not re.fullmatch(r"((tcp|tls)://)?[A-Za-z0-9._\-\[\]:]*[A-Za-z0-9.\]]:\d{1,5}", str(text)):
        shown = repr(text) if len(str(text)) <= 60 else f"a text of {len(str(text))} characters"
        raise InputError("<command line>", "--scheduler", "a Dask scheduler address such as "
                         "tcp://host:8786", shown)


def cmd_convert(args) -> int:
    writable_path(args.output, "-o", args.file)
    _, doc = _load_with_document(args.file, args)  # validated: refused before anything is written
    text = json.dumps(doc, indent=2) if args.to == "json" else _yaml_text(doc)
    if args.output:
        with open(args.output, "w", encoding="utf-8") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)
    return EXIT_OK


def _yaml_text(doc: dict) -> str:
    """A world-coordinate document as YAML (``convert``, ``advise --write``)."""
    import yaml
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)


def cmd_advise(args) -> int:
    from mobility.advise.advice import advise
    writable_path(args.write, "--write", args.file)
    if args.pick < 1:
        raise InputError("<command line>", "--pick", "a proposal number >= 1", str(args.pick))
    model, document = _load_with_document(args.file, args)
    result = advise(model, document)
    if args.write:
        with _flags(pick="--pick"):
            doc = result.document(args.pick)
        with open(args.write, "w", encoding="utf-8") as fh:
            fh.write(_yaml_text(doc))
    if args.json:
        _emit_json([result.to_dict()], False)
    else:
        print(result.text())
        if args.write:
            print(f"wrote proposal {args.pick} to {args.write}")
    return EXIT_OK


def _version() -> str:
    from mobility import __version__
    return __version__


def _emit_json(items, many: bool):
    obj = items if many else items[0]
    from mobility.plain import json_text
    print(json_text(obj))  # strict JSON, a list of numbers a line


def _json_default(x):
    from mobility.plain import json_default

    return json_default(x)


class _flags:
    """Library argument errors as the command line words them: parameter -> flag."""

    def __init__(self, **flags: str):
        self.flags = flags

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        if isinstance(exc, ArgumentError) and exc.parameter in self.flags:
            raise exc.as_flag(self.flags[exc.parameter]) from None
        return False




def _floats(text: str, what: str) -> np.ndarray:
    if not isinstance(text, str):  # argparse hands `--twist --` over as a list
        raise InputError("<command line>", what, "comma-separated numbers", repr(" ".join(map(str, text))))
    try:
        vals = [float(t) for t in text.replace(" ", "").split(",") if t != ""]
    except ValueError:
        raise InputError("<command line>", what, "comma-separated numbers", repr(text)) from None
    from mobility.literals import MAGNITUDE_LIMIT
    if not vals or not all(np.isfinite(vals)) or max(abs(v) for v in vals) > MAGNITUDE_LIMIT:
        raise InputError("<command line>", what,
                         f"comma-separated finite numbers of magnitude at most {MAGNITUDE_LIMIT:g}",
                         repr(text))
    return np.array(vals)


def cmd_analyze(args) -> int:
    from mobility.tolerances import RTOL
    from mobility.mechanism.analysis import analyze
    from mobility.mechanism.report import mobility_text

    rtol = RTOL if args.rtol is None else args.rtol
    if not (0 < rtol < 1):
        raise InputError("<command line>", "--rtol", "a tolerance between 0 and 1", repr(args.rtol))
    # Every file is read before anything is computed: a malformed file refuses the whole
    # run (nothing half-computed); a file that does not exist is reported and the others
    # are still analysed (exit 2 at the end).
    import os
    loaded = []
    for f in args.files:
        path = _model_path(f)
        if not os.path.lexists(path):  # never raises (a 300-character name is "missing")
            loaded.append((f, InputError(str(f), "", "an existing mechanism file or a catalog name",
                                         "no such file")))
        else:
            loaded.append((f, _load(path, args)))
    out: list = []  # JSON objects (--json) or texts
    failed = False
    for f, m in loaded:
        if isinstance(m, InputError):
            failed = True
            print(f"mobility: error: {m}", file=sys.stderr)
            out.append({"file": str(f), "error": str(m)} if args.json else None)
            continue
        r = analyze(m, exact=args.exact, rtol=rtol, finite=args.finite, progress=True)
        out.append(r.to_dict(detail=args.detail) if args.json else mobility_text(r, m.file, detail=args.detail))
    if args.json:
        _emit_json(out, len(out) > 1)
    else:
        print("\n\n".join(t for t in out if t is not None))
    return EXIT_REFUSED if failed else EXIT_OK


def _model_path(f: str):
    """A file as given, or a catalog file by name (``mobility analyze bennett``) when no
    such file exists and the name has no folder or suffix."""
    from pathlib import Path

    from mobility.check import catalog_path
    import os
    if not isinstance(f, str):
        return f
    p = Path(f)
    if not os.path.lexists(f) and p.name == f and not p.suffix:
        try:
            return catalog_path(f)
        except KeyError:
            pass
    return f


def _catalog_names(args) -> None:
    """Every command's file arguments (``file``, ``files``, ``paths``) with catalog
    names resolved (:func:`_model_path`): ``mobility move bennett``, ``report``,
    ``grasp``, ``convert``, ``sweep``, ``check``, ``batch`` as ``analyze``. A
    single file that is neither a file nor a catalog name is refused saying so."""
    import os

    for attr in ("files", "paths"):
        if isinstance(getattr(args, attr, None), list):
            setattr(args, attr, [_model_path(f) for f in getattr(args, attr)])
    f = getattr(args, "file", None)
    if isinstance(f, str):
        args.file = _model_path(f)
        if args.file == f and not os.path.lexists(f) and os.path.basename(f) == f and "." not in f:
            raise InputError(f, "", "an existing file or a catalog name (mobility catalog lists them)",
                             "no such file or catalog entry")


def cmd_check(args) -> int:
    from mobility.check import catalog_files, check_model, collect_files

    files = list(catalog_files()) if args.catalog else []
    files += collect_files(args.paths)
    if not files:
        raise InputError("<command line>", "PATH", "a mechanism file or folder, or --catalog", "nothing")
    models = [_load(f, args) for f in files]
    results = [check_model(m, exact=args.exact) for m in models]
    if args.json:
        _emit_json([r.to_dict() for r in results], True)
    else:
        width = max(len(str(getattr(f, "name", f))) for f in files)
        for f, r in zip(files, results):
            shown = ", ".join(f"{k} {_short(r.found[k])}" for k in r.checked)
            name = getattr(f, "name", str(f))
            if not r.checked:
                print(f"--    {name:<{width}}  no expectations (no expect block: nothing checked)")
            elif r.ok:
                print(f"ok    {name:<{width}}  {shown}")
            else:
                bad = "; ".join(f"{k}: expected {_short(e)}, found {_short(v)}" for k, e, v in r.mismatches)
                print(f"FAIL  {name:<{width}}  {bad}")
        n_bad = sum(not r.ok for r in results)
        n_none = sum(not r.checked for r in results)
        print(f"{len(results)} files: {len(results) - n_bad - n_none} ok, {n_bad} failed"
              + (f", {n_none} with no expectations (not checked)" if n_none else ""))
    return EXIT_MISMATCH if any(not r.ok for r in results) else EXIT_OK


def _short(x) -> str:
    s = json.dumps(x, default=_json_default)
    return s if len(s) <= 60 else s[:57] + "..."


def cmd_grasp(args) -> int:
    from mobility.grasp import analyze_grasp
    from mobility.grasp.report import grasp_text

    model = _load(args.file, args)
    result = analyze_grasp(model, epsilon=args.epsilon)
    if args.json:
        _emit_json([result.to_dict(detail=args.detail)], False)
    else:
        print(grasp_text(result, detail=args.detail))
    return EXIT_OK


def cmd_velocity(args) -> int:
    from mobility.format import load_model
    from mobility.grasp import forward_velocity, grasp_matrices, inverse_velocity
    from mobility.grasp.report import velocity_text

    model = load_model(args.file)
    gm = grasp_matrices(model)
    with _flags(qdot="--qdot", twist="--twist"):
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
    from mobility.contacts_report import contacts_report, contacts_text, write_explicit
    from mobility.format import load_model

    writable_path(args.write, "--write", args.file)
    model = load_model(args.file)
    if args.write:
        with _flags(out="--write"):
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


def cmd_move(args) -> int:
    from mobility.mechanism.continuation import move, path_csv, path_text

    model = _load(args.file, args)
    rng = None
    if args.range is not None:
        rng = tuple(_floats(args.range, "--range"))
        if len(rng) != 2 or rng[0] >= rng[1] or args.drive is None:
            raise InputError("<command line>", "--range", "LO,HI with LO < HI, and --drive", args.range)
    if args.along < 1:
        raise InputError("<command line>", "--along", "a motion number ≥ 1", str(args.along))
    if args.html is not None:
        from mobility.viz import require
        require("plotly")
        writable_path(args.html, "--html", args.file)
    switch = None
    if args.switch is not None:
        try:
            switch = [int(v) for v in args.switch.split(",")]
        except ValueError:
            switch = None
        if not switch or min(switch) < 1:
            raise InputError("<command line>", "--switch", "branch point numbers ≥ 1, comma "
                             "separated", repr(args.switch))
    result = move(model, drive=args.drive, along=args.along, steps=args.steps, step=args.step,
                  joint_range=rng, switch=switch)
    if args.html is not None:
        from mobility.viz.html import path_html

        with open(args.html, "w", encoding="utf-8") as fh:
            fh.write(path_html(model, result, path_text(result)))
        print(f"wrote {args.html}", file=sys.stderr)
    if args.json:
        _emit_json([result.to_dict()], False)
    elif args.csv:
        sys.stdout.write(path_csv(result))
    else:
        print(path_text(result))
    return EXIT_OK


def cmd_catalog(args) -> int:
    from mobility.check import catalog_files
    from mobility.format import load_model

    for f in catalog_files():
        m = load_model(f)
        print(f"{f.stem:<40} {m.name}")
    return EXIT_OK


def cmd_report(args) -> int:
    import pathlib

    from mobility.viz import write_report

    model, document = _load_with_document(args.file, args)
    html_out = args.output
    if html_out is None and args.png is None and args.svg is None:
        html_out = pathlib.Path(args.file).with_suffix(".html").name
    for p, option in ((html_out, "-o"), (args.png, "--png"), (args.svg, "--svg")):
        writable_path(p, option, args.file)
    for p, kind in ((args.png, "png"), (args.svg, "svg")):
        if p is not None and not str(p).lower().endswith("." + kind):
            other = "svg" if kind == "png" else "png"
            raise InputError("<command line>", f"--{kind}", f"a file name ending in .{kind} (--{kind} "
                             f"writes {kind.upper()} data; --{other} writes {other.upper()})", repr(str(p)))
    for p in write_report(model, html_out, args.png, args.svg, document, epsilon=args.epsilon):
        print(f"wrote {p}")
    return EXIT_OK


COMMANDS = {"analyze": cmd_analyze, "analyse": cmd_analyze, "check": cmd_check, "grasp": cmd_grasp,
            "velocity": cmd_velocity, "contacts": cmd_contacts, "catalog": cmd_catalog,
            "move": cmd_move, "convert": cmd_convert, "report": cmd_report, "advise": cmd_advise}


def _join_vector_options(argv: list) -> list:
    """``--qdot -0.1,0.2`` would read -0.1,0.2 as an option: join such a value
    to its option (``--qdot=-0.1,0.2``) before argparse sees it."""
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if tok in ("--qdot", "--twist", "--range") and i + 1 < len(argv) and argv[i + 1].startswith("-"):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def cmd_batch(args) -> int:
    from mobility.parallel import batch, check_out, write_records

    check_out(args.out)
    writable_path(args.out, "--out")
    scheduler_address(args.scheduler)
    if args.workers is not None and args.workers < 1:
        raise InputError("<command line>", "--workers", "a number of processes >= 1", repr(args.workers))
    if args.file_time_limit is not None and not args.file_time_limit >= 0:
        raise InputError("<command line>", "--file-time-limit", "a number of seconds >= 0 (0: no limit)",
                         repr(args.file_time_limit))
    kw = {} if args.file_time_limit is None else {"file_time_limit": args.file_time_limit}
    records = batch(args.paths, args.batch_command, exact=args.exact, finite=args.finite, epsilon=args.epsilon,
                    workers=args.workers, scheduler=args.scheduler,
                    verbose=bool(getattr(args, "verbose", False)), **kw)
    for r in records:  # a file's warnings, as the single-file command prints them
        for w in r.get("warnings", ()):
            print(f"mobility: warning: {w}", file=sys.stderr)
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

    scheduler_address(args.scheduler)
    result = sweep(args.file, [parse_vary(v) for v in args.vary], along_motion=args.along_motion,
                   finite=args.finite, workers=args.workers, scheduler=args.scheduler)
    if args.json:
        _emit_json([result.to_dict()], False)
    else:
        print(sweep_text(result))
    return EXIT_OK


COMMANDS.update(batch=cmd_batch, sweep=cmd_sweep)


def main(argv=None) -> int:
    """Entry point of the ``mobility`` command.

    The last line of defence: an exception that is not a refusal of input is a
    bug, reported as one line (``internal error in <stage> on FILE: …; please
    report it``) with exit 3; ``--debug`` shows the traceback instead.
    """
    import mobility.documents as documents
    import mobility.validate as validate

    parser = _parser()
    args = parser.parse_args(_join_vector_options(sys.argv[1:] if argv is None else list(argv)))
    if not args.command:
        parser.print_help(sys.stderr)
        return EXIT_REFUSED
    debug = getattr(args, "debug", False)
    max_bytes = getattr(args, "max_bytes", None)
    if max_bytes is not None and not 1 <= max_bytes <= MAX_BYTES_OPTION:
        parser.error(f"--max-bytes: expected a number of bytes from 1 to {MAX_BYTES_OPTION}, "
                     f"found a number of {len(str(max_bytes))} digits" if max_bytes > 0 else
                     f"--max-bytes: expected a positive number of bytes, found {max_bytes}")
    # batch: each file has its own limit (--file-time-limit); the run, only one given explicitly
    time_limit = getattr(args, "time_limit", 0.0 if args.command == "batch" else TIME_LIMIT)
    if not time_limit >= 0:
        parser.error(f"--time-limit: expected a number of seconds >= 0, found {time_limit}")
    contact_tol = getattr(args, "contact_tol", None)
    if contact_tol is not None and not 0 < contact_tol <= 0.1:
        parser.error(f"--contact-tol: expected a tolerance relative to the scene size, above 0 and at "
                     f"most 0.1, found {contact_tol:g}")
    saved, saved_tol = documents.MAX_BYTES, validate.CONTACT_TOL
    if max_bytes is not None:
        documents.MAX_BYTES = max_bytes
    validate.CONTACT_TOL = contact_tol
    import mobility.importers.files as model_files
    saved_verbose, model_files.VERBOSE = model_files.VERBOSE, bool(getattr(args, "verbose", False))
    alarm = watchdog = None
    try:
        alarm = _start_alarm(time_limit)  # inside: a tiny limit may fire at once
        watchdog = _start_watchdog(time_limit, args) if argv is None else None  # the process only
        _catalog_names(args)
        with warnings_once():  # a warning said once per command, however often its cause is met
            if debug:  # numpy's floating-point warnings shown: they point at a cause to fix
                return COMMANDS[args.command](args)
            with np.errstate(all="ignore"):
                return COMMANDS[args.command](args)
    except InputError as exc:
        print(f"mobility: error: {exc}", file=sys.stderr)
        return EXIT_REFUSED
    except BrokenPipeError:
        return EXIT_OK
    except _TimeLimit:
        print(f"mobility: error: {_where(None, args)[1]}: stopped after {time_limit:g} s, the time "
              "limit (raise it with --time-limit SECONDS, 0 for none)", file=sys.stderr)
        return EXIT_REFUSED
    except MemoryError:
        print(f"mobility: error: {_where(None, args)[1]}: the model is too large for the memory "
              "available (MemoryError); see the model budget in docs/format.md", file=sys.stderr)
        return EXIT_REFUSED
    except Exception as exc:  # noqa: BLE001 - the net: a bug, never a traceback
        if debug:
            raise
        stage, file = _where(exc, args)
        message = " ".join(str(exc).split())
        message = message if len(message) <= 300 else message[:297] + "..."
        print(f"mobility: internal error in {stage} on {file}: {type(exc).__name__}: {message}; "
              "please report it (run with --debug for the traceback)", file=sys.stderr)
        return EXIT_INTERNAL
    finally:
        _stop_alarm(alarm)
        if watchdog is not None:
            watchdog.cancel()
        documents.MAX_BYTES, validate.CONTACT_TOL = saved, saved_tol
        model_files.VERBOSE = saved_verbose


def _start_watchdog(seconds: float, args):
    """A thread that ends the process 10 s after the time limit: SIGALRM waits
    for a long call into compiled code (a large SVD) to return, this does not."""
    import os
    import threading

    if not 0 < seconds <= _FOREVER:
        return None

    def stop():
        print(f"mobility: error: {_where(None, args)[1]}: stopped after {seconds:g} s, the time "
              "limit (raise it with --time-limit SECONDS, 0 for none)", file=sys.stderr, flush=True)
        os._exit(EXIT_REFUSED)

    timer = threading.Timer(seconds + 10.0, stop)
    timer.daemon = True
    timer.start()
    return timer


def _start_alarm(seconds: float):
    """Arm SIGALRM for the time limit (POSIX, main thread only); returns the
    previous handler to restore, or None when no alarm was armed."""
    import signal
    import threading

    if (not 0 < seconds <= _FOREVER or not hasattr(signal, "setitimer")
            or threading.current_thread() is not threading.main_thread()):
        return None
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    return (previous,)


def _stop_alarm(alarm) -> None:
    if alarm is None:
        return
    import signal

    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, alarm[0])


def _where(exc: BaseException, args) -> tuple[str, str]:
    """The stage (the innermost ``mobility`` function the exception passed
    through) and the file (a ``model`` being worked on there, else the
    command's file arguments)."""
    stage, file = args.command, None
    tb = exc.__traceback__ if exc is not None else None
    while tb is not None:
        frame = tb.tb_frame
        module = frame.f_globals.get("__name__", "")
        if module.startswith("mobility.") and module != "mobility.cli":
            stage = f"{module.removeprefix('mobility.')}.{frame.f_code.co_name}"
        m = frame.f_locals.get("model")
        if isinstance(getattr(m, "file", None), str):
            file = m.file
        tb = tb.tb_next
    if file is None:
        given = getattr(args, "file", None) or getattr(args, "files", None) or getattr(args, "paths", None)
        file = given if isinstance(given, str) else ", ".join(map(str, given or [])) or "(no file)"
    return stage, file


if __name__ == "__main__":
    raise SystemExit(main())
