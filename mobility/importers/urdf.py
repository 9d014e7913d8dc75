"""URDF (ROS robot description) → joint-coordinate tree.

The XML is read with lxml (no entities, no network, no DTD) from bytes read
within the file budget (:mod:`mobility.importers.files`), and the elements
kinematics needs are read here, each checked with its place in the URDF
(``joint 'j3' origin xyz (line 12)``): link and joint names (unique), parent
and child links that exist, numbers finite and within 1e100, axes of three
numbers, not zero. The elements and defaults are those of the URDF spec and
of yourdfpy's model (origin ``xyz``/``rpy`` as ``Rz(y) Ry(p) Rx(r)``, axis
default x, mimic multiplier 1 and offset 0); everything else (visuals,
inertials, materials, ``<gazebo>``, ``<transmission>``) is ignored. Joint types
[URDF spec, wiki.ros.org/urdf/XML/joint]:

| URDF | here |
|---|---|
| revolute, continuous | revolute about ``axis`` (default x) |
| prismatic | prismatic along ``axis`` |
| fixed | fixed |
| floating | none: the child is a free body |
| planar | planar (E), ``axis`` its normal |

``<mimic joint="J" multiplier="k" offset="c"/>`` on joint F means
``q_F = k q_J + c``: a coupling ``rate(F) = k rate(J)`` (:mod:`mobility.couplings`),
and F's value follows J's (``--q`` may not set F). The root link is the
ground (the floating base of a URDF is ground). Mesh paths of collision
geometry stay inside the URDF's folder (:func:`mobility.importers.files.resolve_inside`:
``package://pkg/rest`` is looked up there and in ``MOBILITY_PACKAGE_PATH``); every
``<collision>`` element of a link is a shape (several make the link's shape a
compound: :func:`mobility.importers.tree.body_shape`), and a mesh that
is absent or outside leaves out its element alone, one warning line a file
naming the first as written (``--verbose``: each). As ROS's parser does, a
``<mimic>`` on a fixed or floating joint, or naming a joint the model does not
have, is ignored (with a warning) and an XML
declaration of a version other than 1.x is read as 1.0; values outside a
joint's ``<limit>`` are warned. The limits (a revolute's or prismatic's, not a
continuous joint's; a missing ``lower`` or ``upper`` is 0, as the URDF
specification reads it) are the world joints'
``limits``, which ``close:`` stops at.
The work is linear in the size of the file, and a URDF above the model budget
(``mobility.validate.MAX_BODIES`` links, ``MAX_ITEMS`` joints) is refused before
anything is built.

Example
-------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "a.urdf").write_text('''<robot name="a"><link name="base"/><link name="l1"/>
... <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
... <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint></robot>''')
>>> t = urdf_tree(d / "a.urdf", {"j1": "pi/2"})
>>> t.ground, [(j.name, j.type, j.q) for j in t.joints]
('base', [('j1', 'revolute', (1.5707963267948966,))])
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from mobility.errors import InputError, warn
from mobility.geometry.poses import rotation_from_rpy
from mobility.importers.tree import Coupling, Tree, TreeJoint, transform
from mobility.importers.values import joint_values, limits_warning

__all__ = ["urdf_tree", "URDF_TYPES"]

URDF_TYPES = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
              "fixed": "fixed", "floating": "floating", "planar": "planar"}


class _Mimic:
    __slots__ = ("joint", "multiplier", "offset", "place")

    def __init__(self, joint, multiplier, offset, place):
        self.joint, self.multiplier, self.offset, self.place = joint, multiplier, offset, place


class _Joint:
    """A URDF <joint> as read (names checked, numbers parsed)."""

    def __init__(self, name: str, place: str):
        self.name, self.place = name, place
        self.type = self.parent = self.child = ""
        self.origin: np.ndarray = np.eye(4)
        self.axis: tuple = (1.0, 0.0, 0.0)
        self.mimic: _Mimic | None = None
        self.limit: tuple = (None, None)  # <limit lower upper> of a revolute or prismatic joint


def _at(el) -> str:
    return f" (line {el.sourceline})" if getattr(el, "sourceline", None) else ""


class _Reader:
    """The checks of one URDF, each naming its element."""

    def __init__(self, file: str):
        self.file = file

    def fail(self, place, expected, found):
        raise InputError(self.file, place, expected, found)

    def numbers(self, el, attr, n, place, default=None, positive=False):
        from mobility.literals import MAGNITUDE_LIMIT
        text = el.get(attr)
        where = f"{place} {attr}{_at(el)}"
        if text is None:
            if default is None:
                self.fail(where, f"the attribute {attr}", "nothing")
            return default
        toks = text.replace(",", " ").split()
        what = (f"{'one' if n == 1 else n} {'positive ' if positive else ''}number{'s' if n > 1 else ''} "
                f"of magnitude at most {MAGNITUDE_LIMIT:g}")
        shown = repr(text) if len(text) <= 80 else repr(text[:77]) + "..."
        if len(toks) != n:
            self.fail(where, what, shown)
        out = []
        for t in toks:
            try:
                x = float(t)
            except ValueError:
                self.fail(where, what, shown)
            if not math.isfinite(x) or abs(x) > MAGNITUDE_LIMIT or (positive and not x > 0):
                self.fail(where, what, shown)
            out.append(x)
        return out

    def origin(self, el, place) -> np.ndarray:
        o = el.find("origin")
        if o is None:
            return np.eye(4)
        xyz = self.numbers(o, "xyz", 3, f"{place} origin", default=[0.0, 0.0, 0.0])
        r, p, y = self.numbers(o, "rpy", 3, f"{place} origin", default=[0.0, 0.0, 0.0])
        return transform(rotation_from_rpy(r, p, y), xyz)  # Rz(y) Ry(p) Rx(r), as the URDF spec

    def name(self, el, what) -> str:
        n = el.get("name")
        if n is None or not n.strip():
            self.fail(f"<{what}>{_at(el)}", f"a {what} with a name attribute", "no name")
        return n


def _parse(data: bytes, file: str):
    """The <robot> element of the URDF's bytes."""
    from lxml import etree
    parser = etree.XMLParser(remove_comments=True, resolve_entities=False, no_network=True,
                             load_dtd=False, huge_tree=False)
    try:
        root = etree.fromstring(data, parser=parser)
    except etree.XMLSyntaxError as exc:
        raise InputError(file, f"line {exc.lineno}" if exc.lineno else "", "well-formed XML",
                         str(exc.msg)) from None
    except ValueError as exc:  # e.g. an encoding lxml refuses
        raise InputError(file, "", "well-formed XML", str(exc)) from None
    tag = root.tag if isinstance(root.tag, str) else repr(root.tag)
    if tag != "robot":
        raise InputError(file, f"<{tag}>", "a URDF <robot> root element", f"<{tag}>")
    return root


def _shapes(r: _Reader, link_el, lname: str, base: Path, doc_dir: Path, missing: list) -> list:
    """[(shape mapping, pose on the link)] of every collision element of a link,
    in file order (a mesh path relative to ``doc_dir``, the world document's
    folder). A mesh that is absent or outside the model's folder leaves out
    that element alone: ``missing`` receives (link, mesh as written, why, the
    element's index), summed up by :func:`_missing_warning`."""
    from mobility.importers.files import MissingFile, OutsideModel, check_regular, document_path, resolve_inside
    out = []
    for k, col in enumerate(link_el.findall("collision")):
        place = f"link {lname!r} collision"
        geo = col.find("geometry")
        kids = [] if geo is None else [e for e in geo if isinstance(e.tag, str)]
        if not kids:
            r.fail(f"{place}{_at(col)}", "a <geometry> with a box, sphere, cylinder or mesh", "none")
        g = kids[0]
        origin = r.origin(col, place)
        if g.tag == "box":
            out.append(({"box": r.numbers(g, "size", 3, f"{place} box", positive=True)}, origin))
            continue
        if g.tag == "sphere":
            out.append(({"sphere": r.numbers(g, "radius", 1, f"{place} sphere", positive=True)[0]}, origin))
            continue
        if g.tag == "cylinder":
            rad = r.numbers(g, "radius", 1, f"{place} cylinder", positive=True)[0]
            length = r.numbers(g, "length", 1, f"{place} cylinder", positive=True)[0]
            out.append(({"cylinder": {"radius": rad, "length": length}}, origin))
            continue
        if g.tag != "mesh":
            r.fail(f"{place} geometry{_at(g)}", "a box, sphere, cylinder or mesh", f"<{g.tag}>")
        filename = g.get("filename")
        mplace = f"{place} mesh filename{_at(g)}"
        if filename is None or not filename.strip():
            r.fail(mplace, "the mesh file's name", "nothing")
        scale = None
        if g.get("scale") is not None:
            toks = g.get("scale").replace(",", " ").split()
            scale = r.numbers(g, "scale", 1 if len(toks) == 1 else 3, f"{place} mesh")  # (mirrors: -1)
        try:
            p = resolve_inside(filename, model_dir=base, what="a mesh file", file=r.file, place=mplace)
            # a regular file before anything opens it; its size and triangles are
            # checked by the mesh reader (geometry.shapes.MESH_MAX_BYTES, MESH_MAX_TRIANGLES)
            check_regular(p, written=filename, what="a mesh file", file=r.file, place=mplace)
        except (MissingFile, OutsideModel) as exc:
            missing.append((lname, filename, "not found" if isinstance(exc, MissingFile)
                            else "outside the model's folder", k))
            continue
        if scale is not None and not np.allclose(scale, 1.0):
            warn(f"{r.file}: link {lname!r} mesh scale {list(scale)} ignored")
        out.append(({"mesh": document_path(p, filename, doc_dir)}, origin))
    return out


def _kept_words(shapes: list) -> str:
    """What a link keeps, in words: "2 boxes and a sphere", "no collision shape"."""
    if not shapes:
        return "no collision shape"
    kinds: dict = {}
    for shape, _ in shapes:
        kind = next(iter(shape))
        kinds[kind] = kinds.get(kind, 0) + 1
    plural = {"box": "boxes", "mesh": "meshes"}
    return " and ".join(f"a {k}" if n == 1 else f"{n} {plural.get(k, k + 's')}" for k, n in kinds.items())


def _missing_warning(file: str, missing: list, kept: dict) -> None:
    """One warning line for the collision meshes a URDF names but the reader
    could not use (absent, or outside the model's folder), saying how many
    links keep other collision shapes; the list, one line each with what
    the link keeps, under ``--verbose`` (:data:`mobility.importers.files.VERBOSE`)."""
    if not missing:
        return
    import mobility.importers.files as files
    links = dict.fromkeys(m[0] for m in missing)
    keep = sum(1 for n in links if kept.get(n))
    n, lname, written, reason = len(missing), missing[0][0], missing[0][1], missing[0][2]
    more = ""
    if n > 1:
        more = f" and {n - 1} more {' or '.join(sorted({m[2] for m in missing[1:]}))}"
    warn(f"{file}: {n} collision mesh{'es' if n != 1 else ''} left out (kinematics does not need them): "
         f"{written!r} {reason} (link {lname!r}){more}; of the {len(links)} link{'s' if len(links) != 1 else ''}, "
         f"{keep} keep{'s' if keep == 1 else ''} other collision shapes, {len(links) - keep} "
         f"{'has' if len(links) - keep == 1 else 'have'} none"
         + (" (--verbose lists them)" if n > 1 and not files.VERBOSE else ""))
    if files.VERBOSE:
        for lname, filename, reason, k in missing:
            warn(f"{file}: link {lname!r} collision {k + 1} mesh {filename!r} {reason}; left out, "
                 f"the link keeps {_kept_words(kept.get(lname, []))}")


_DECLARATION = re.compile(rb"^(\xef\xbb\xbf)?(\s*<\?xml\s+version\s*=\s*)([\"'])([^\"'\n]{0,20})\3")


def _declaration(data: bytes) -> bytes:
    """The URDF's bytes with an XML declaration whose version is not 1.x (a
    published ``<?xml version="0.0"?>``) read as 1.0: ROS's URDF parser
    (TinyXML2) does not check it; lxml refuses any version but 1.x. Only
    the declaration at the very start is touched, its length kept."""
    m = _DECLARATION.match(data)
    if m is None or re.fullmatch(rb"1\.[0-9]+", m.group(4)):
        return data
    return data[:m.start(4)] + b"1.0" + data[m.end(4):]


def urdf_tree(path, q: dict | None = None, ground: str | None = None,
              floating_base: bool = False, data: bytes | None = None, budget=None,
              doc_dir=None) -> Tree:
    """The joint-coordinate tree of a URDF at joint values ``q`` (default 0).

    The root link is the ground (named ``ground`` if given), unless
    ``floating_base``: then the ground is a new body ``world`` and the root
    link a free body (6 freedoms more). ``data``: the file's bytes when
    already read (else read here); ``budget``: a
    :class:`~mobility.importers.files.Budget` (default its defaults);
    ``doc_dir``: the folder mesh paths are written relative to (default the
    URDF's; a ``robot:`` include gives the YAML's)."""
    from mobility.importers.files import Budget
    fmt = budget or Budget()
    path = Path(path)
    base = path.resolve().parent
    file = str(path)
    if data is None:
        from mobility.importers.files import read_regular
        data = read_regular(path, what="a URDF file", file=file, max_bytes=fmt.max_bytes)
    root = _parse(_declaration(data), file)
    r = _Reader(file)
    link_els = root.findall("link")
    joint_els = root.findall("joint")  # direct children only (<transmission> joints are references)
    if len(link_els) > fmt.max_bodies or len(joint_els) > fmt.max_items:
        what, count, limit = (("links", len(link_els), fmt.max_bodies) if len(link_els) > fmt.max_bodies
                              else ("joints", len(joint_els), fmt.max_items))
        r.fail("<robot>", f"at most {limit:,} {what} (the model budget of docs/format.md)", f"{count:,}")
    links: dict = {}
    for el in link_els:
        n = r.name(el, "link")
        if n in links:
            r.fail(f"link {n!r}{_at(el)}", "a link name not used before",
                   f"{n!r}, also at line {links[n].sourceline}")
        links[n] = el
    joints: dict[str, _Joint] = {}
    children: dict[str, str] = {}
    idle_mimics: list[str] = []  # fixed or floating joints with a <mimic>: ignored
    for el in joint_els:
        name = r.name(el, "joint")
        place = f"joint {name!r}"
        if name in joints:
            r.fail(f"{place}{_at(el)}", "a joint name not used before", f"{name!r}, also at {joints[name].place}")
        j = _Joint(name, f"{place}{_at(el)}")
        t = el.get("type")
        if t not in URDF_TYPES:
            r.fail(f"{place} type", "one of " + ", ".join(URDF_TYPES), repr(t))
        j.type = t
        for tag in ("parent", "child"):
            sub = el.find(tag)
            if sub is None or not sub.get("link"):
                r.fail(f"{place} {tag}", f"a <{tag} link=...> element", "nothing")
            if sub.get("link") not in links:
                r.fail(f"{place} {tag}{_at(sub)}", "the name of a <link> of the robot", repr(sub.get("link")))
            setattr(j, tag, sub.get("link"))
        if j.child in children:
            r.fail(f"{place} child", "one parent joint per link (a tree)",
                   f"{j.child!r}, also the child of {children[j.child]!r}")
        children[j.child] = name
        j.origin = r.origin(el, place)
        ax = el.find("axis")
        j.axis = (1.0, 0.0, 0.0) if ax is None else tuple(r.numbers(ax, "xyz", 3, f"{place} axis",
                                                                    default=[1.0, 0.0, 0.0]))
        if URDF_TYPES[t] in ("revolute", "prismatic", "planar") and not any(j.axis):
            r.fail(f"{place} axis xyz{_at(ax)}", "a nonzero axis", repr(list(j.axis)))
        lim = el.find("limit")
        if lim is not None and t in ("revolute", "prismatic"):  # continuous: no bounds
            # a missing lower or upper is 0, as the URDF specification and ROS's parser (urdfdom) read it
            lo = r.numbers(lim, "lower", 1, f"{place} limit", default=[0.0])[0]
            hi = r.numbers(lim, "upper", 1, f"{place} limit", default=[0.0])[0]
            if lo > hi:
                r.fail(f"{place} limit{_at(lim)}", "lower <= upper", f"lower {lo:g} > upper {hi:g}")
            j.limit = (lo, hi)
        m = el.find("mimic")
        j.mimic = None
        if m is not None:
            lead = m.get("joint")
            if not lead:
                r.fail(f"{place} mimic{_at(m)}", "the attribute joint (the leader's name)", "nothing")
            k = r.numbers(m, "multiplier", 1, f"{place} mimic", default=[1.0])[0]
            c = r.numbers(m, "offset", 1, f"{place} mimic", default=[0.0])[0]
            if URDF_TYPES[t] in ("fixed", "floating"):  # it couples nothing: no value to follow
                idle_mimics.append(name)
            else:
                j.mimic = _Mimic(lead, k, c, f"{place} mimic")
        joints[name] = j
    if idle_mimics:
        shown = ", ".join(repr(n) for n in idle_mimics[:6]) + (" …" if len(idle_mimics) > 6 else "")
        warn(f"{file}: <mimic> on {len(idle_mimics)} fixed or floating joint{'s' if len(idle_mimics) > 1 else ''} "
             f"ignored (a joint without a value couples nothing): {shown}")
    # a <mimic> naming no joint of the model has no leader to follow: ROS's parser keeps it
    # unchecked (and MoveIt drops it); the joint moves on its own, with a warning
    lost = [(n, jj.mimic.joint) for n, jj in joints.items() if jj.mimic is not None and jj.mimic.joint not in joints]
    if lost:
        for n, _ in lost:
            joints[n].mimic = None
        shown = ", ".join(f"{n!r} mimics {lead!r}" for n, lead in lost[:4]) + (" …" if len(lost) > 4 else "")
        warn(f"{file}: <mimic> naming a joint not in the model ignored on {len(lost)} joint"
             f"{'s' if len(lost) > 1 else ''} (each moves on its own): {shown}")
    roots = [n for n in links if n not in children]
    if len(roots) != 1:
        r.fail("links", "one root link (a tree)", f"roots {roots[:20]}" + (" …" if len(roots) > 20 else ""))
    movable = ("revolute", "prismatic")
    values = joint_values(q, [n for n, jj in joints.items() if URDF_TYPES[jj.type] in movable], file,
                          "a revolute, continuous or prismatic joint",
                          {n: f"joint {n!r} mimics {jj.mimic.joint!r} (<mimic>: its value follows its leader's)"
                           for n, jj in joints.items() if jj.mimic is not None})
    # mimic: validate, then resolve values in dependency order (iteratively: chains of any length)
    mimics: dict[str, _Mimic] = {}
    for j in joints.values():
        if j.mimic is None:
            continue
        lead = j.mimic.joint
        for n, jj in ((j.name, j), (lead, joints[lead])):
            if URDF_TYPES[jj.type] not in movable:
                r.fail(f"joint {j.name!r} mimic", "a revolute, continuous or prismatic joint mimicking another",
                       f"joint {n!r} of type {jj.type}")
        mimics[j.name] = j.mimic
    resolved: dict[str, float] = {}
    from mobility.literals import MAGNITUDE_LIMIT
    for start in mimics:
        path_: list[str] = []
        on_path: set[str] = set()
        cur: str = start
        while cur in mimics and cur not in resolved:
            if cur in on_path:
                cyc = path_[path_.index(cur):] + [cur]
                r.fail(f"joint {start!r} mimic", "mimic joints without a cycle",
                       " → ".join(cyc[:10]) + (" → …" if len(cyc) > 10 else ""))
            on_path.add(cur)
            path_.append(cur)
            cur = mimics[cur].joint
        v = resolved[cur] if cur in resolved else values.get(cur, 0.0)
        for f in reversed(path_):
            m = mimics[f]
            v = m.multiplier * v + m.offset
            if not math.isfinite(v) or abs(v) > MAGNITUDE_LIMIT:
                r.fail(m.place, f"a joint value (multiplier × the leader's + offset) of magnitude at most "
                       f"{MAGNITUDE_LIMIT:g}", f"{v:g}")
            resolved[f] = v
    vals = {**values, **resolved}
    limits_warning(file, vals, {n: joints[n].limit for n in vals}, what="the URDF <limit>")
    if floating_base:
        tree = Tree(file=file, ground=ground or "world", name=root.get("name") or path.stem)
        if tree.ground in links:
            r.fail("robot.ground", "a ground name that is not a link of the URDF", repr(tree.ground))
        tree.add_joint(TreeJoint("floating_base", "floating", tree.ground, roots[0], np.eye(4)))
    else:
        tree = Tree(file=file, ground=ground or roots[0], name=root.get("name") or path.stem)
    for j in joints.values():
        t = URDF_TYPES[j.type]
        qv = (resolved.get(j.name, values.get(j.name, 0.0)),) if t in movable else ()
        tree.add_joint(TreeJoint(j.name, t, j.parent, j.child, j.origin, j.axis, qv, place=f"joint {j.name!r}",
                                 limits=j.limit if j.limit != (None, None) else None))
    missing: list = []
    for lname, el in links.items():
        tree.add_body(lname)  # (ground is not added)
        s = _shapes(r, el, lname, base, base if doc_dir is None else Path(doc_dir), missing)
        if s:
            tree.shapes[lname] = s
    _missing_warning(file, missing, tree.shapes)
    for fname, m in mimics.items():
        tree.couplings.append(Coupling(f"{fname} mimics {m.joint}", fname, m.joint, m.multiplier,
                                       f"joint {fname!r} mimic"))
    return tree
