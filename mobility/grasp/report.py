"""Grasp results as text for a person in a terminal: the matrices with their
row and column labels, the classes with their meaning, the velocity answers.

The JSON is each result's ``to_dict()``; these functions only format.

- :func:`grasp_text` — ``mobility grasp FILE``: a :class:`~mobility.grasp.GraspResult`;
- :func:`velocity_text` — ``mobility velocity FILE``: a
  :class:`~mobility.grasp.velocity.VelocityResult`;
- :func:`matrices_text`, :func:`classes_text`, :func:`matrix_text` — the parts.
"""
from __future__ import annotations

import numpy as np

from mobility.grasp.classes import CLASSES, MEANING, SUBSPACE, GraspClasses
from mobility.grasp.matrices import GraspMatrices

__all__ = ["grasp_text", "velocity_text", "matrices_text", "classes_text", "matrix_text",
           "number"]


def number(x: float, digits: int = 4) -> str:
    """A number for a table: ``0`` for |x| < 1e-12 relative noise, else up to
    ``digits`` significant digits."""
    x = float(x)
    if abs(x) < 1e-12:
        return "0"
    s = f"{x:.{digits}g}"
    return "0" if s in ("-0", "0") else s


def matrix_text(M, rows, cols, title: str = "", indent: str = "  ", digits: int = 4) -> str:
    """A labelled matrix, columns right-aligned.

    >>> print(matrix_text([[1, -0.5], [0, 2]], ["a", "b"], ["x", "y"]))
         x    y
      a  1 -0.5
      b  0    2
    """
    M = np.asarray(M, dtype=float).reshape(len(rows), len(cols))
    cells = [[number(x, digits) for x in row] for row in M]
    widths = [max([len(c)] + [len(r[k]) for r in cells]) for k, c in enumerate(cols)]
    lw = max([len(r) for r in rows] + [1])
    out = [f"{indent}{title}"] if title else []
    if not cols:
        out.append(f"{indent}{'':<{lw}}  (no columns)")
        return "\n".join(out)
    out.append(f"{indent}{'':<{lw}}  " + " ".join(f"{c:>{w}}" for c, w in zip(cols, widths)))
    for lab, r in zip(rows, cells):
        out.append(f"{indent}{lab:<{lw}}  " + " ".join(f"{x:>{w}}" for x, w in zip(r, widths)))
    return "\n".join(out)


def _vec(v) -> str:
    return "(" + ", ".join(number(x) for x in v) + ")"


def _header(gm: GraspMatrices) -> list:
    out = [f"{gm.name}: grasp of {gm.object!r} ({gm.space}; {gm.n_c} contact"
           f"{'s' if gm.n_c != 1 else ''}, {gm.n_q} joint freedom{'s' if gm.n_q != 1 else ''})"]
    out.append(f"  object twist [v; w] at its origin {_vec(gm.origin)}, world axes; "
               "contact frames [n t o], n into the object")
    for name, model, hand, p in zip(gm.contacts, gm.models, gm.hands, gm.points):
        path = gm.paths[name]
        via = ("on " + hand + " (no joint moves it)") if not path else (
            f"on {hand}, moved by " + ", ".join(j + ("" if s > 0 else " (crossed child to parent)")
                                                for j, s in path))
        out.append(f"  {name}: {model.replace('_', ' ')} at {_vec(p)}, {via}")
    return out


def matrices_text(gm: GraspMatrices) -> str:
    """G̃ᵀ, J̃, G and J with their labels (twists: v = linear, w = angular;
    contact components n, t, o and rotations/moments wn, wt, wo)."""
    parts = [
        matrix_text(gm.G_tilde_T, gm.contact_labels, gm.twist_labels,
                    "G~^T: object twist -> object contact-point twists in the contact frames "
                    "(notes p. 7; the JSON's G_tilde is its transpose)"),
        matrix_text(gm.J_tilde, gm.contact_labels, gm.joint_labels,
                    "J~: joint rates -> hand contact-point twists in the contact frames (notes p. 9)"),
        matrix_text(gm.G, gm.wrench_labels, gm.component_labels,
                    "G = G~ H^T: transmitted contact force components -> object wrench at its origin"),
        matrix_text(gm.J, gm.component_labels, gm.joint_labels,
                    "J = H J~: joint rates -> transmitted contact twist components"),
    ]
    if gm.n_q:
        parts.append("  joint freedoms: " + "; ".join(gm.freedom_names))
    return "\n\n".join(parts)


def classes_text(classes: GraspClasses) -> str:
    """The four classes, yes or no, what each means and what it means here."""
    out = ["  Classes (Prattichizzo & Trinkle)"]
    for name in CLASSES:
        c = getattr(classes, name)
        sub = SUBSPACE[name]
        if c.present:
            out.append(f"    {name:<14} yes  {sub} has dimension {c.dimension}: {MEANING[name]}")
            for w in c.words:
                out.append(f"      - {w}")
        else:
            out.append(f"    {name:<14} no   {sub} = 0")
    if not classes.clear:
        out.append("    (a rank decision was NOT clear-cut: check the geometry's precision)")
    return "\n".join(out)


def grasp_text(result) -> str:
    """The report of ``mobility grasp``: header, matrices, classes (and any
    closure results the result carries, through their own ``to_dict``)."""
    gm = result.matrices
    parts = ["\n".join(_header(gm)), matrices_text(gm), classes_text(result.classes)]
    if getattr(result, "security", None) is not None:
        parts.append(security_text(result.security, gm))
    return "\n\n".join(parts)


def _verdict(closed: bool) -> str:
    return "yes" if closed else "NO"


def _failing_internal(gm: GraspMatrices) -> str:
    """The one internal force of a grasp, named, with the friction it needs at
    each contact (tangential over normal component: it lies in a cone of
    coefficient μ only if μ exceeds that ratio)."""
    from mobility.grasp.classes import grasp_classes
    g = grasp_classes(gm).graspable
    if g.basis.shape[1] != 1:
        return ""
    lam = g.basis[:, 0]
    labels = [x.split(".") for x in gm.component_labels]
    normal = {c: lam[k] for k, (c, comp) in enumerate(labels) if comp == "n"}
    if sum(normal.values()) < 0:
        lam = -lam
        normal = {c: -v for c, v in normal.items()}
    need, pulls = {}, []
    for c, n in normal.items():
        t = float(np.sqrt(sum(lam[k] ** 2 for k, (cc, comp) in enumerate(labels)
                              if cc == c and comp in ("t", "o"))))
        if n <= 0:
            pulls.append(c)
        else:
            need[c] = t / n
    words = g.words[0].split(" (")[0]
    out = f"; the only internal force ({words})"
    if pulls:
        return out + f" pulls at {', '.join(pulls)}"
    worst = max(need.values()) if need else 0.0
    at = [c for c, v in need.items() if abs(v - worst) <= 1e-9 * max(1.0, worst)]
    return out + (f" needs a friction coefficient above {number(worst)} at {', '.join(at)} "
                  f"(its force leans {number(np.degrees(np.arctan(worst)))}° from the normal there)")


def security_text(s, gm: GraspMatrices | None = None) -> str:
    """Closure verdicts with margins, the failing condition and the escape
    motion in plain words, then quality (see :mod:`mobility.grasp.security`).

    ``gm`` (the same grasp's matrices) lets the frictional verdict name the
    motions no contact force resists in world units, through the named
    contact points ("rotation about the line through c1 and c2"); without it
    the numeric solver's own sentence is shown.
    """
    def plural(k: int, word: str) -> str:
        return f"{k} {word}" + ("" if k == 1 else "s")

    def names(items) -> str:
        items = list(items)
        return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]

    out = ["Grasp security (Prattichizzo & Trinkle, Handbook of Robotics §28.4)",
           "  (the Handbook's \"frictional form closure\" is what Nguyen and Lynch & Park call force "
           "closure, for fixtures; its \"force closure\" adds that the hand can control the internal "
           "forces)"]
    f = s.form
    margin = (f"margin d* = {number(f.margin)}" if f.closed or f.margin <= 0 else
              f"margin d* = {number(f.margin)} (positive, but not enough: the rank fails)")
    out.append(f"  form closure (frictionless, first order): {_verdict(f.closed)}   "
               f"{margin}, rank(G_n) = {f.rank} of {f.dim}, "
               f"closed in {f.closed_dim} of {f.dim} freedoms")
    if not f.closed:
        why = []
        if f.rank < f.dim:
            why.append(f"the contact normals span only {f.rank} of the {f.dim} wrench directions, so "
                       f"{plural(f.dim - f.rank, 'independent motion')} of the object "
                       f"{'keeps' if f.dim - f.rank == 1 else 'keep'} every contact")
        if f.margin <= 0:
            need = (f" (frictionless contacts need at least {f.dim + 1}; there "
                    f"{'is' if f.n_contacts == 1 else 'are'} {f.n_contacts})"
                    if f.n_contacts <= f.dim else "")
            why.append("no balance of normal forces has every contact pressing (d* = 0), so the "
                       "object can move off some contacts without pressing into any" + need)
        out.append("    fails: " + "; and ".join(why))
        if s.escape:
            e = s.escape
            how = ("which keeps every contact" if e["keeps_contacts"] else
                   f"which opens {names(e['breaks'])} and presses into none" if e["breaks"] else
                   "which presses into no contact")
            label = ("escape" if not e["keeps_contacts"] or f.free_dim <= 1 else
                     f"escape (one of {f.free_dim} independent free motions)")
            out.append(f"    {label}: {e['description']}, {how}")

    free_words = None
    if gm is not None and s.frictional.free_twists:
        from mobility.grasp.security import world_twist
        from mobility.words import describe_twist

        pts = {c: p for c, p in zip(gm.contacts, gm.points)}
        free_words = [describe_twist(world_twist(gm, v), point_names=pts)
                      for v in s.frictional.free_twists]
    for label, r, cones in (
            ("frictional form closure (exact cones)", s.frictional, "friction cones"),
            (f"frictional form closure ({s.frictional_linear.edges}-edge cones)", s.frictional_linear,
             f"{s.frictional_linear.edges}-edge friction cones")):
        rm = (f"margin {number(r.margin)}" if r.closed or r.margin <= 0 else
              f"margin {number(r.margin)} (positive, but not enough: the rank fails)")
        out.append(f"  {label}: {_verdict(r.closed)}   {rm}, rank(G) = {r.rank} of {r.dim}")
        if r.closed:
            continue
        why = []
        if r.rank < r.dim:
            k = r.dim - r.rank
            if free_words is not None:
                what = (free_words[0] if k == 1 else
                        f"{k} independent motions: " + "; ".join(free_words))
                why.append(f"the contact forces span only {r.rank} of the {r.dim} wrench directions, "
                           f"so no contact force resists {what}")
            else:
                why.append(r.failing.split("; no internal force")[0])
        if r.margin <= 0:
            if s.force.internal_dim == 0:
                why.append("the contacts admit no internal force (no squeeze), so some load pulls the "
                           "object off a contact")
            else:
                why.append(f"no internal force lies strictly inside the {cones} (margin 0): every "
                           "squeeze makes some contact slip or pull away"
                           + (_failing_internal(gm) if gm is not None and s.force.internal_dim == 1 else ""))
        out.append("    fails: " + "; and ".join(why))
    fc = s.force
    out.append(f"  force closure: {_verdict(fc.closed)}   internal forces {fc.internal_dim}, "
               f"uncontrollable {fc.uncontrollable_dim}")
    if not fc.closed:
        why = []
        if not s.frictional.closed:
            why.append("not frictionally form closed (above)")
        if fc.uncontrollable_dim:
            k = fc.uncontrollable_dim
            no_joints = gm is not None and gm.n_q == 0
            why.append(f"{plural(k, 'internal force')} {'loads' if k == 1 else 'load'} no joint, so the "
                       f"hand cannot squeeze or release {'it' if k == 1 else 'them'}"
                       + (" (the hand has no joint freedom)" if no_joints else ""))
        out.append("    fails: " + "; and ".join(why))
    e = s.epsilon_l1
    out.append(f"  quality: epsilon L1 = {number(e.epsilon)}"
               + (f", epsilon Linf = {number(s.epsilon_linf.epsilon)}" if s.epsilon_linf is not None else "")
               + f", sigma_min(G) = {number(s.sigma_min)}, GWS volume (L1) = {number(e.volume)}"
               + f"  (torque scale {number(e.torque_scale)})")
    for n in s.notes:
        out.append(f"  note: {n}")
    return "\n".join(out)


def _terms(vec, labels) -> str:
    return ", ".join(f"{lab} = {number(x)}" for lab, x in zip(labels, vec)) or "(none)"


def velocity_text(r) -> str:
    """The report of ``mobility velocity``: the given rates, the answer, whether
    it keeps the contacts, whether it is unique, and the family of answers."""
    if r.direction == "forward":
        out = ["Forward velocity kinematics: joint rates -> object twist, contacts kept (G^T v = J qdot)",
               f"  given qdot: {_terms(r.given, r.given_labels)}",
               f"  object twist [v; w] at its origin: {_terms(r.answer, r.answer_labels)}",
               f"    = {r.words}"]
    else:
        out = ["Inverse velocity kinematics: object twist -> joint rates, contacts kept (J qdot = G^T v)",
               f"  given twist [v; w] at the object's origin: {_terms(r.given, r.given_labels)}",
               f"  joint rates: {_terms(r.answer, r.answer_labels)}"]
    if r.exists:
        out.append(f"  exists: yes, every contact is kept (residual {r.residual:.2g})")
    else:
        what = "the joint rates move the contacts in a way no object twist follows" if (
            r.direction == "forward") else "the hand cannot move its contact points with the object this way"
        out.append(f"  exists: NO, {what}; the answer above is the least-squares best, "
                   f"residual |G^T v - J qdot| = {r.residual:.4g}")
        big = np.abs(r.mismatch).max() if r.mismatch.size else 0.0
        broken = [f"{lab} {number(x)}" for lab, x in zip(r.component_labels, r.mismatch)
                  if abs(x) > 1e-9 * max(big, 1e-300)]
        out.append("    contact mismatch (object minus hand): " + ", ".join(broken))
    if r.unique:
        out.append("  unique: yes")
    else:
        what = "object twists that keep every contact with the hand still (N(G^T))" if (
            r.direction == "forward") else "joint motions that move no contact (N(J))"
        out.append(f"  unique: NO, every answer is the one above plus any combination of "
                   f"{r.nullspace.shape[1]} {what}:")
        for k in range(r.nullspace.shape[1]):
            out.append(f"    {_vec(r.nullspace[:, k])}  {r.nullspace_words[k]}")
    if not r.clear:
        out.append("  (a rank decision was NOT clear-cut: check the geometry's precision)")
    return "\n".join(out)
