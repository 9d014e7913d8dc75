"""Results as text for a person (the JSON is each result's ``to_dict()``).

Each function takes a :class:`~mobility.mechanism.analysis.MobilityResult` (what
:func:`~mobility.mechanism.analysis.analyze` returns) and only formats it; this module
imports nothing of the analysis, so that ``str(result)`` (the analysis asking for its
report) is the one direction between them.
"""
from __future__ import annotations

import numpy as np

__all__ = ["mobility_text", "verdict", "NAMES_LISTED"]


def _sig(x: float) -> str:
    return f"{x:.3g}"


def _dof(m: int) -> str:
    return "rigid" if m <= 0 else f"moves with {m} degree{'s' if m != 1 else ''} of freedom"


def verdict(r) -> str:
    """One sentence on count against rank (and the second-order test); when
    the rank is in doubt, both readings (a verdict hedges); when a clear-cut
    floating-point rank is kept against the exact rank of the numbers as written
    (``--exact``), a pointer to the note that says so."""
    said = _verdict(r)
    if r.exact is not None and r.exact.get("note"):
        m = r.exact["mobility"]
        other = "rigid" if m <= 0 else f"a mechanism of {m} degree{'s' if m != 1 else ''} of freedom"
        said += f" (floating point, clear-cut; the numbers as written are exactly {other}: see the note)"
    return said


def _verdict(r) -> str:
    h = r.readings
    if h is not None:
        near = f"the {h['near']} linkage" if h.get("near") else "the special geometry"
        if "float_mobility" in h:
            return (f"{_dof(h['as_written'])} if these decimals are exact (exact rank {r.rank}); the "
                    f"floating-point rank says {_dof(h['float_mobility'])}, not clear-cut")
        if h.get("special") is not None:
            return (f"NOT clear-cut: {_dof(h['as_written'])} if these decimals are exact; "
                    f"{_dof(h['special'])} if the geometry is {near} they approximate (smallest kept "
                    f"σ {h['sigma']:.2g} is within what rounding the written digits can produce)")
        if h.get("tighter") is not None:
            like = f", as {near} the decimals approximate would" if h.get("near") else ""
            return (f"NOT clear-cut: {_dof(h['as_written'])} at this tolerance{like}; "
                    f"{_dof(h['tighter'])} if the dropped singular values above round-off are real")
    if r.finite is not None:
        said = _finite_verdict(r)
        if said is not None:
            return said
    so = (r.second_order or {}).get("mobility")
    if so is not None and so < r.mobility:
        if so == 0:
            return (f"rigid: it moves instantaneously ({r.mobility} to first order, {r.dependent} dependent "
                    "equation" + ("s" if r.dependent != 1 else "") + "), but no motion extends to second "
                    "order (a shaky structure)")
        return (f"instantaneously {r.mobility} degrees of freedom at this singular pose, but only {so} "
                + ("extends" if so == 1 else "extend") + " to second order (whether it moves, and on "
                "how many branches, is for --finite to say)")
    dof = f"{r.mobility} degree{'s' if r.mobility != 1 else ''} of freedom"
    eff = ""
    if r.idle:
        eff = f" ({r.idle} idle, so {r.effective_mobility} effective)"
    if r.dependent == 0:
        if r.mobility == 0:
            return "rigid: the count is right, every constraint equation is independent"
        return f"moves with {dof}{eff}, as the count says: every constraint equation is independent"
    if r.mobility == max(r.count, 0) and r.count >= 0:
        return (f"{r.dependent} dependent constraint equation{'s' if r.dependent != 1 else ''}, "
                f"yet it moves with {dof}{eff}")
    if r.mobility == 0:
        return (f"rigid, with {r.dependent} dependent constraint equation{'s' if r.dependent != 1 else ''}"
                " (over-constrained structure)")
    return (f"the count says {r.count} but it moves with {dof}{eff}: "
            + (f"{r.dependent} constraint equations repeat the others" if r.dependent != 1
               else "1 constraint equation repeats the others"))


def _finite_verdict(r) -> str | None:
    """The verdict when the finite mobility was bracketed (``analyze --finite``):
    it follows the bracket, never saying "moves" beyond what it established.
    None where the instantaneous verdict already says it (a regular point)."""
    f = r.finite
    k = f["mobility"]
    inst = r.mobility
    if r.dependent == 0 and k == inst:
        return None
    deps = f"{r.dependent} dependent equation" + ("s" if r.dependent != 1 else "")
    if k is None:
        return (f"moves instantaneously ({_dof(inst).removeprefix('moves with ')}, {deps}); finite "
                f"motion not established: between {f['lower']} and {f['upper']} degrees of freedom")
    order = f.get("order")
    at = f" (decided at order {order})" if order and order > 1 else ""
    if k == 0:
        if inst == 0:
            return None
        return (f"rigid: it moves instantaneously ({inst} to first order, {deps}), but no finite motion "
                f"exists{at}" + (" (a shaky structure)" if f.get("shaky") else ""))
    eff = ""
    idle = min(r.idle, k)
    if idle and k == idle:
        return (f"rigid but for {idle} idle freedom{'s' if idle != 1 else ''} (a body spinning in place): "
                f"no effective motion, though {inst} instantaneously{at}")
    if idle:
        eff = f" ({idle} idle, so {k - idle} effective)"
    crossing = f.get("branch_count", 0) >= 2
    if k < inst:
        tail = (f": {f['branch_count']} branches of motion cross here" if crossing else
                (": a shaky pose" if f.get("shaky") else ""))
        return (f"moves with {k} degree{'s' if k != 1 else ''} of freedom{eff}{at}, though "
                f"{inst} instantaneously" + tail)
    if crossing:
        return (f"moves with {_dof(k).removeprefix('moves with ')}{eff}; {f['branch_count']} branches "
                "of motion cross here")
    return None


def _gap_words(r) -> str:
    """The rank's evidence in the rank line: the smallest singular-value gap of the
    blocks that drop a value, or why there is none (nothing dropped; or the dropped
    values exact zeros, a gap as clear-cut as it can be)."""
    dropping = [b for b in r.blocks if b.rows and b.dropped]
    finite = [b.gap for b in dropping if np.isfinite(b.gap)]
    if finite:
        gap = min(finite)
        # a block ranked from the bounds of its factorisation gives a lower bound on its gap
        at_least = any(b.evidence == "bounds" and b.gap == gap for b in dropping)
        return f"singular-value gap {'≥ ' if at_least else ''}{gap:.2g}"
    if dropping:
        n = sum(min(b.rows, b.columns) - b.rank for b in dropping)
        return (f"{'the dropped singular value is' if n == 1 else f'all {n} dropped singular values are'} "
                "exactly 0: an unbounded gap")
    if any(b.rows > b.rank for b in r.blocks):
        return "no dropped singular value: full rank on the freedoms"
    return "no dropped singular value"


def _exact_words(r) -> str:
    """The line under the rank for ``--exact``: the exact rank of the numbers as
    written, and which rank the report follows."""
    e = r.exact
    over = e.get("field", "QQ")
    what = "exact rational rank" if over == "QQ" else f"exact rank over {over} (the algebraic numbers of the file)"
    if e["agrees"]:
        return f"{what} {e['rank']}: agrees"
    said = []
    if e["rank"] != r.rank:
        said.append(f"the numbers as written are exactly a different mechanism (see the note); the clear-cut "
                    f"floating-point rank {r.rank} is kept")
    if e["float_rank"] != r.rank:
        said.append(f"DISAGREES with floating point ({e['float_rank']}, not clear-cut): the exact rank decides")
    return f"{what} {e['rank']}: " + "; ".join(said)


#: The joints and contacts a text report names in one list ("carried alike by …") unless
#: ``detail``; it says how many more there are.
NAMES_LISTED = 8


def _first_few(names, detail: bool = False) -> str:
    """``names`` joined, the first :data:`NAMES_LISTED` only unless ``detail``, and how many more.

    >>> _first_few([f"J{i}" for i in range(11)])
    'J0, J1, J2, J3, J4, J5, J6, J7 and 3 more (all listed with --detail)'
    """
    if detail or len(names) <= NAMES_LISTED:
        return ", ".join(names)
    return f"{', '.join(names[:NAMES_LISTED])} and {len(names) - NAMES_LISTED} more (all listed with --detail)"


def mobility_text(r, file: str | None = None, detail: bool = False) -> str:
    """The report of ``mobility analyze``: the tally, the rank, the verdict,
    the dependent constraints with their reasons, and the motions. A pattern of
    dependency repeated in several places is given once with the places, and a
    motion names the bodies it carries rigidly by count, unless ``detail``."""
    out = []
    title = r.name + (f"  ({file})" if file and file != r.name else "")
    out.append(title)
    out.append(f"  {r.space}; {r.bodies} bodies ({r.moving_bodies} moving), {r.joints} joints, "
               f"{r.contacts} contacts")
    out.append("")
    out.append("  Count (Grübler–Kutzbach)")
    width = max([len(label) for label, _ in r.tally] + [24])
    for label, v in r.tally:
        out.append(f"    {label:<{width}}  {v:+d}")
    out.append(f"    {'count':<{width}}  {r.count:+d}")
    out.append("")
    clear = "clear-cut" if r.clear else (
        "NOT clear-cut: check the geometry's precision" + ("" if r.exact is not None else ", or decide with --exact"))
    out.append(f"  Rank of the constraint Jacobian   {r.rank} of {r.constraints} equations "
               f"({_gap_words(r)}; {clear})")
    if r.exact is not None:
        out.append(f"    {_exact_words(r)}")
    out.append(f"  Dependent equations               {r.dependent}")
    out.append(f"  Mobility (instantaneous)          {r.mobility}"
               + (f"   of which idle {r.idle}, effective {r.effective_mobility}" if r.idle else ""))
    so = r.second_order or {}
    if so.get("mobility") is not None and so["mobility"] != r.mobility:
        out.append(f"  Second-order mobility             {so['mobility']}   ({'; '.join(so['reasons'])})")
    elif r.dependent and so.get("assessed") and r.mobility > 0:
        out.append(f"  Second-order mobility             {so['mobility']}   (every instantaneous motion "
                   "extends to second order)")
    elif not so.get("assessed", True):
        out.append(f"  Second-order mobility             not assessed ({'; '.join(so['reasons'])})")
    if r.finite is not None:  # analyze --finite (mobility.mechanism.finite)
        k = r.finite["mobility"]
        out.append(f"  Finite mobility {'?' if k is None else k}   ({r.finite['summary']})")
    out.append(f"  Verdict: {verdict(r)}.")
    if r.contacts:
        out.append("  Contacts are kept here as bilateral (each can pull as well as push), as a count "
                   "treats them; for contacts that can only push, and for form and force closure, "
                   "run `mobility grasp` on this file.")
    if r.floating:
        out.append("  Floating (not connected to ground): "
                   + "; ".join(", ".join(c) for c in r.floating))
    loops = sum(1 for b in r.blocks if b.loops > 0)
    if loops > 1:
        out.append(f"  Loops analysed as {loops} independent blocks")
    for b in r.blocks:
        if not b.clear:
            out.append(f"    block at {b.root} with {', '.join(b.bodies)}: smallest kept σ "
                       f"{_sig(b.smallest_kept)}, largest dropped σ {_sig(b.largest_dropped)}")
    if r.dependencies:
        out.append("")
        out.append("  Dependent constraints (later joints and contacts in file order are named, by the "
                   "equations carrying most of the self-stress; each repeats the ones listed)")
        groups = [(dep, [dep]) for dep in r.dependencies] if detail else r.patterns()
        for k, (dep, members) in enumerate(groups, 1):
            out.append(f"    {k}. {dep.row.source}: {dep.row.component}")
            if len(members) > 1:
                where = ", ".join(m.row.source for m in members[:8])
                more = f", … {members[-1].row.source}" if len(members) > 8 else ""
                out.append(f"       the same in each of {len(members)} places ({where}{more}; "
                           "all listed with --detail); for the first:")
            rep = ", ".join(f"{row.source} {row.component}" for row, _ in dep.repeats[:6])
            more = f" … ({len(dep.repeats)} in all)" if len(dep.repeats) > 6 else ""
            if rep:
                out.append(f"       repeats {rep}{more}")
            for srcs, _, words in dep.carried:
                by = f"alike by {_first_few(srcs, detail)}" if len(srcs) > 1 else f"by {srcs[0]}"
                out.append(f"       carried {by}: {words}")
            if k > 1 and dep.causes == groups[k - 2][0].causes:
                out.append("       why: as above")
            else:
                for c in dep.causes:
                    out.append(f"       why: {c.text}")
    if r.motions:
        out.append("")
        out.append("  Motions (a basis of the instantaneous motions)")
        listed, left_out = r.listed_motions(detail)
        for k, m in enumerate(listed, 1):
            label = {"idle": "idle", "effective": "motion", "floating": "floating"}[m.kind]
            out.append(f"    {k}. {label}:")
            for b in (m.twists if detail else m.own()):
                out.append(f"       {b}: {m.words[b]}")
            if not detail:
                for c, n in m.carried_counts():
                    out.append(f"       and {n} bod{'y' if n == 1 else 'ies'} hanging from {c} "
                               "move rigidly with it")
        if left_out:
            out.append(f"    … and {left_out} more motion{'s' if left_out != 1 else ''} "
                       "(all listed with --detail)")
    for n in r.notes:
        out.append(f"  note: {n}")
    return "\n".join(out)
