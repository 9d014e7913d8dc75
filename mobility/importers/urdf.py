"""URDF (ROS robot description) → joint-coordinate tree, parsed by yourdfpy.

yourdfpy is used for parsing only (``build_scene_graph=False``,
``load_meshes=False``): no ROS, no meshes needed for kinematics. Joint types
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
ground (the floating base of a URDF is ground). ``package://`` and relative
mesh paths of collision geometry are resolved against the file's folder and
its ancestors; a mesh that is absent is left out with a warning.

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

from pathlib import Path

import numpy as np

from mobility.errors import InputError
from mobility.importers.tree import Coupling, Tree, TreeJoint

__all__ = ["urdf_tree", "URDF_TYPES"]

URDF_TYPES = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
              "fixed": "fixed", "floating": "floating", "planar": "planar"}


def _parse(path: Path):
    import yourdfpy
    from lxml import etree
    file = str(path)
    try:
        tree = etree.parse(str(path), parser=etree.XMLParser(remove_comments=True))
    except OSError as exc:
        raise InputError(file, "", "a readable URDF file", str(exc)) from None
    except etree.XMLSyntaxError as exc:
        raise InputError(file, f"line {exc.lineno}" if exc.lineno else "", "well-formed XML",
                         str(exc.msg)) from None
    root = tree.getroot()
    tag = str(root.tag)  # a parsed document's tags are str (the stubs also allow bytes)
    if tag != "robot":
        raise InputError(file, f"<{tag}>", "a URDF <robot> root element", f"<{tag}>")
    for el in root.iter("joint"):
        if el.getparent() is not root:
            continue  # <joint> inside <transmission> is a reference, not a joint
        name = el.get("name")
        t = el.get("type")
        if t not in URDF_TYPES:
            raise InputError(file, f"joint {name!r} type", "one of " + ", ".join(URDF_TYPES), repr(t))
        for tag in ("parent", "child"):
            sub = el.find(tag)
            if sub is None or not sub.get("link"):
                raise InputError(file, f"joint {name!r} {tag}", f"a <{tag} link=...> element", "nothing")
    try:
        robot = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False,
                                   build_collision_scene_graph=False, load_collision_meshes=False)
    except Exception as exc:  # yourdfpy raises plain exceptions on bad values
        raise InputError(file, "", "a URDF yourdfpy can parse", f"{type(exc).__name__}: {exc}") from None
    return robot.robot


def _number(value, file, place):
    from mobility.literals import NumberError, parse_number
    try:
        return parse_number(value).value
    except NumberError as exc:
        raise InputError(file, place, "a finite number", str(exc)) from None


def _mesh_path(filename: str, base: Path):
    """Resolve ``package://pkg/rest`` (search the file's folder and its
    ancestors for ``pkg``) or a relative path; None when absent."""
    if filename.startswith("package://"):
        pkg, _, rest = filename[len("package://"):].partition("/")
        for anc in [base, *base.parents]:
            for cand in (anc / pkg / rest, anc / rest):
                if cand.is_file():
                    return cand.resolve()
        return None
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    p = Path(filename)
    p = p if p.is_absolute() else base / p
    return p.resolve() if p.is_file() else None


def _shape(link, base: Path, file: str):
    """(shape mapping, pose on the link) of a link's first collision geometry."""
    for col in link.collisions or ():
        g = col.geometry
        origin = col.origin if col.origin is not None else np.eye(4)
        if g is None:
            continue
        if g.box is not None:
            return {"box": [float(x) for x in g.box.size]}, origin
        if g.sphere is not None:
            return {"sphere": float(g.sphere.radius)}, origin
        if g.cylinder is not None:
            return {"cylinder": {"radius": float(g.cylinder.radius), "length": float(g.cylinder.length)}}, origin
        if g.mesh is not None:
            p = _mesh_path(g.mesh.filename, base)
            if p is None:
                from mobility.importers import warn
                warn(f"{file}: link {link.name!r} collision mesh {g.mesh.filename!r} not found; "
                     "left out (kinematics does not need it)")
                continue
            if g.mesh.scale is not None and not np.allclose(np.asarray(g.mesh.scale, dtype=float), 1.0):
                from mobility.importers import warn
                warn(f"{file}: link {link.name!r} mesh scale {list(g.mesh.scale)} ignored")
            return {"mesh": str(p)}, origin
    return None


def urdf_tree(path, q: dict | None = None, ground: str | None = None,
              floating_base: bool = False) -> Tree:
    """The joint-coordinate tree of a URDF at joint values ``q`` (default 0).

    The root link is the ground (named ``ground`` if given), unless
    ``floating_base``: then the ground is a new body ``world`` and the root
    link a free body (6 freedoms more)."""
    path = Path(path)
    base = path.resolve().parent
    file = str(path)
    robot = _parse(path)
    q = dict(q or {})
    children = {j.child for j in robot.joints}
    roots = [ln.name for ln in robot.links if ln.name not in children]
    if len(roots) != 1:
        raise InputError(file, "links", "one root link (a tree)", f"roots {roots}")
    if floating_base:
        tree = Tree(file=file, ground=ground or "world", name=robot.name or path.stem)
        if tree.ground in {ln.name for ln in robot.links}:
            raise InputError(file, "robot.ground", "a ground name that is not a link of the URDF", repr(tree.ground))
        tree.add_joint(TreeJoint("floating_base", "floating", tree.ground, roots[0], np.eye(4)))
    else:
        tree = Tree(file=file, ground=ground or roots[0], name=robot.name or path.stem)
    by_name = {j.name: j for j in robot.joints}
    for name in q:
        if name not in by_name or URDF_TYPES[by_name[name].type] not in ("revolute", "prismatic"):
            movable = [j.name for j in robot.joints if URDF_TYPES[j.type] in ("revolute", "prismatic")]
            raise InputError(file if name not in by_name else file, f"q.{name}",
                             "the name of a revolute, continuous or prismatic joint: " + ", ".join(movable)[:300],
                             repr(name))
        if by_name[name].mimic is not None:
            raise InputError(file, f"q.{name}", "a joint without <mimic> (its value follows its leader)",
                             f"joint {name!r} mimics {by_name[name].mimic.joint!r}")
    values = {n: _number(v, file, f"q.{n}") for n, v in q.items()}
    # mimic: validate, then resolve values in dependency order
    mimics = {}
    for j in robot.joints:
        if j.mimic is None:
            continue
        lead = j.mimic.joint
        if lead not in by_name:
            raise InputError(file, f"joint {j.name!r} mimic", "the name of a joint of the model", repr(lead))
        for n, jj in ((j.name, j), (lead, by_name[lead])):
            if URDF_TYPES[jj.type] not in ("revolute", "prismatic"):
                raise InputError(file, f"joint {j.name!r} mimic",
                                 "a revolute, continuous or prismatic joint mimicking another",
                                 f"joint {n!r} of type {jj.type}")
        mimics[j.name] = j.mimic
    for start in mimics:
        seen, n = [start], mimics[start].joint
        while n in mimics:
            if n in seen:
                raise InputError(file, f"joint {start!r} mimic", "mimic joints without a cycle",
                                 " → ".join(seen + [n]))
            seen.append(n)
            n = mimics[n].joint

    def value(n):
        if n in mimics:
            m = mimics[n]
            k = 1.0 if m.multiplier is None else float(m.multiplier)
            c = 0.0 if m.offset is None else float(m.offset)
            return k * value(m.joint) + c
        return values.get(n, 0.0)

    for j in robot.joints:
        t = URDF_TYPES[j.type]
        origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)
        axis = (1.0, 0.0, 0.0) if j.axis is None else tuple(float(x) for x in j.axis)
        if t in ("revolute", "prismatic", "planar") and np.linalg.norm(axis) < 1e-12:
            raise InputError(file, f"joint {j.name!r} axis", "a nonzero axis", repr(list(axis)))
        qv = (value(j.name),) if t in ("revolute", "prismatic") else ()
        tree.add_joint(TreeJoint(j.name, t, j.parent, j.child, origin, axis, qv, place=f"joint {j.name!r}"))
    for ln in robot.links:
        tree.add_body(ln.name)  # (ground is not added)
        s = _shape(ln, base, file)
        if s is not None:
            tree.shapes[ln.name] = s
    for n, m in mimics.items():
        k = 1.0 if m.multiplier is None else float(m.multiplier)
        tree.couplings.append(Coupling(f"{n} mimics {m.joint}", n, m.joint, k, f"joint {n!r} mimic"))
    return tree
