"""Hostile robot models for tests/test_fuzz_models.py: hypothesis strategies that
mutate real model files (URDF, MJCF, DH tables, YAML with ``robot:`` includes).

A :class:`Case` is a small folder tree, described as data so hypothesis can
shrink it: the files of the model's folder (``model/``), special files made
there (FIFOs, folders, symlinks to ``/dev/zero`` or to files outside the folder,
sparse files above the size caps), and the main file's name. Every case also
gets a sibling folder ``outside/`` whose files carry :data:`MARKER`: the
marker, and the outside folder's resolved path, must never appear in what
the CLI prints (``@OUTSIDE@`` in a file's text is replaced by that folder's
absolute path when the case is written).

Mutations: attribute type confusion, non-finite and huge numbers, missing and
duplicate names, dangling parent/child links, joint cycles, mimic chains/loops
and bad multipliers/offsets, mesh and include paths that leave the folder
(``../``, absolute, ``package://``, symlinks), special and oversized files,
deep nesting, DTD entity declarations (billion laughs, external entities),
non-UTF-8 and NUL bytes, MJCF ``<size>`` allocations, ``<replicate>`` counts,
NaN keyframes, DH rows and closures, ``robot:`` includes.

Shapes of a known bug on the main branch are produced only when
``FUZZ_KNOWN_BUGS=1`` (see :data:`KNOWN_BUGS`), so the property tests stay
green while the bug is open and are re-enabled by one variable.
"""
from __future__ import annotations

import copy
import os
import re
from dataclasses import dataclass
from pathlib import Path

import fuzzgen
import yaml
from hypothesis import strategies as st
from lxml import etree

HERE = Path(__file__).resolve().parent
DATA = HERE / "data" / "models"
SHARED = Path("/work/shared")
MARKER = "FUZZMARK_OUTSIDE_9c4e1"
OUTSIDE = "@OUTSIDE@"

#: Shapes of known bugs, left out of the generators unless FUZZ_KNOWN_BUGS=1
#: (none now: the six the model fuzz found are fixed, and their reproducers are
#: tests of tests/test_fuzz_models.py).
KNOWN_BUGS: set = set()
ENABLE_KNOWN = os.environ.get("FUZZ_KNOWN_BUGS", "") not in ("", "0")

#: Files of the outside folder (each carries the marker).
OUTSIDE_FILES = {
    "secret.stl": f"solid {MARKER}\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                  f"vertex 0 1 0\nendloop\nendfacet\nendsolid {MARKER}\n",
    "secret.obj": f"# {MARKER}\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "secret.urdf": f'<robot name="{MARKER}"><link name="{MARKER}_base"/><link name="{MARKER}_l1"/>'
                   f'<joint name="{MARKER}_j" type="revolute"><parent link="{MARKER}_base"/>'
                   f'<child link="{MARKER}_l1"/><axis xyz="0 0 1"/></joint></robot>\n',
    "secret.xml": f'<mujoco model="{MARKER}"><worldbody><body name="{MARKER}_b">'
                  f'<joint name="{MARKER}_j" type="hinge"/><geom size="0.1"/></body></worldbody></mujoco>\n',
    "secret.txt": f"{MARKER} {MARKER}\n",
}

#: Special files: (relative name in model/) -> what is made there.
#: fifo | dir | devzero (symlink to /dev/zero) | sparse:<bytes> | link:<outside file> | copy:<data file>
SPARSE_BIG = 5 * 2**20  # above the 4 MiB file cap
SPARSE_HUGE = 80 * 2**20  # above the 64 MiB mesh cap


@dataclass(frozen=True)
class Case:
    family: str  # urdf | mjcf | dh | robot
    base: str
    kind: str
    where: str
    main: str
    files: tuple  # ((name, bytes), ...) in model/
    specials: tuple = ()  # ((name, spec), ...)
    absolute: bool = False  # the input names an outside path absolutely
    subprocess_only: bool = False  # may block in process (special files)

    @property
    def digest_text(self) -> bytes:
        return repr((self.main, self.files, self.specials)).encode()


def materialize(case: Case, root: Path) -> tuple[Path, list[str]]:
    """Write the case under ``root``: ``root/model`` (the case) and
    ``root/outside`` (marked files). Returns the main file and the strings
    that must never be printed."""
    model, outside = root / "model", root / "outside"
    model.mkdir(parents=True, exist_ok=True)
    outside.mkdir(exist_ok=True)
    for name, text in OUTSIDE_FILES.items():
        (outside / name).write_text(text)
    (outside / "pkg").mkdir(exist_ok=True)
    (outside / "pkg" / "secret.stl").write_text(OUTSIDE_FILES["secret.stl"])
    out_abs = str(outside.resolve())
    for name, data in case.files:
        p = model / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data.replace(OUTSIDE.encode(), out_abs.encode()))
    for name, spec in case.specials:
        p = model / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if p.exists() or p.is_symlink():
            continue
        if spec == "fifo":
            os.mkfifo(p)
        elif spec == "dir":
            p.mkdir()
        elif spec == "devzero":
            p.symlink_to("/dev/zero")
        elif spec.startswith("sparse:"):
            with open(p, "wb") as fh:
                fh.write(b"<robot name='big'>" if name.endswith((".urdf", ".xml")) else b"solid x\n")
                fh.truncate(int(spec.split(":")[1]))
        elif spec.startswith("link:"):
            p.symlink_to(outside / spec.split(":", 1)[1])
        elif spec == "linkdir":
            p.symlink_to(outside)
        elif spec.startswith("copy:"):
            p.write_bytes((DATA / spec.split(":", 1)[1]).read_bytes())
    forbidden = [MARKER]
    if not case.absolute:
        forbidden.append(out_abs)
    return model / case.main, forbidden


# -- seeds -------------------------------------------------------------------------

def _trim_urdf(path: Path, joints: int) -> bytes:
    """A published URDF cut to its first ``joints`` joints (and their links),
    without visuals, inertials, gazebo and transmission blocks."""
    root = etree.parse(str(path), etree.XMLParser(remove_comments=True)).getroot()
    for el in list(root):
        if el.tag in ("gazebo", "transmission", "material", "ros2_control") or not isinstance(el.tag, str):
            root.remove(el)
    for link in root.findall("link"):
        for sub in list(link):
            if sub.tag in ("visual", "inertial"):
                link.remove(sub)
    kept_joints = root.findall("joint")[:joints]
    names = set()
    for j in kept_joints:
        for tag in ("parent", "child"):
            e = j.find(tag)
            if e is not None:
                names.add(e.get("link"))
    for j in root.findall("joint"):
        if j not in kept_joints:
            root.remove(j)
    for link in root.findall("link"):
        if link.get("name") not in names:
            root.remove(link)
    for j in kept_joints:  # mimic of a cut joint
        m = j.find("mimic")
        if m is not None and m.get("joint") not in {k.get("name") for k in kept_joints}:
            j.remove(m)
    return etree.tostring(root)


def _urdf_seeds() -> dict[str, bytes]:
    out = {p.name: p.read_bytes() for p in sorted(DATA.glob("*.urdf"))}
    for p, n in ((SHARED / "hands" / "panda_gripper.urdf", 6),
                 (SHARED / "models" / "ur_description__ur5_robot.urdf", 8),
                 (SHARED / "hands" / "allegro_hand_right.urdf", 6),
                 (SHARED / "models" / "go2_description__go2.urdf", 5)):
        if p.is_file():
            out[p.stem[:20] + "_trim.urdf"] = _trim_urdf(p, n)
    return out


URDF_SEEDS = _urdf_seeds()
MJCF_SEEDS = {p.name: p.read_bytes() for p in sorted(DATA.glob("*.xml"))}
DH_SEEDS = {p.name: p.read_text() for p in sorted(DATA.glob("*.yaml"))
            if "chains:" in p.read_text()}
ROBOT_SEEDS = {p.name: p.read_text() for p in sorted(DATA.glob("*.yaml"))
               if re.search(r"^robot:", p.read_text(), re.MULTILINE)}


def _robot_deps(text: str) -> tuple:
    """The files a robot: seed needs copied next to it."""
    doc = yaml.safe_load(text)
    f = doc["robot"]["file"]
    out = [(f, "copy:" + f)]
    model = (DATA / f).read_text()
    for m in re.findall(r'filename="([^"]+)"', model):
        if not m.startswith("package://") and (DATA / m).is_file():
            out.append((m, "copy:" + m))
    for m in re.findall(r"mesh: *([\w/.]+\.stl)", text):
        out.append((m, "copy:" + m))
    return tuple(out)


# -- values ----------------------------------------------------------------------

HOSTILE_NUMBERS = ["1", "a b c", "nan 0 0", "0 nan 0", "inf 0 0", "-inf 1 2", "1e400 0 0", "1e308 1e308 1e308",
                   "1e101 0 0", "0 0 0", "", " ", "1 2", "1 2 3 4", "0x10 0 0", "1,2,3", "1e-320 0 0",
                   "-0 -0 -0", "9" * 400 + " 0 0", "nan", "inf", "-1e308", "1e99999", "٣ 0 0", "1_0 0 0",
                   "+1 +2 +3", ".5 .5 .5"]
HOSTILE_NAMES = ["", " ", "a b", "x" * 5000, "<!--<script>", "</script>", "A<i>", "é", "base",
                 "\u202e", "${x}", "'", '"', "&amp;", "link]", "0"]
INSIDE_MESHES = [  # (filename, specials, subprocess_only)
    ("mesh.stl", (("mesh.stl", "copy:meshes/cube8cm.stl"),), False),
    ("meshes/cube.stl", (("meshes/cube.stl", "copy:meshes/cube8cm.stl"),), False),
    ("nope.stl", (), False),
    ("package://nopkg/nope.stl", (), False),
    ("file:///nonexistent_fuzz/x.stl", (), False),
    ("fifo.stl", (("fifo.stl", "fifo"),), True),
    ("dir.stl", (("dir.stl", "dir"),), False),
    ("zero.stl", (("zero.stl", "devzero"),), True),
    ("huge.stl", (("huge.stl", f"sparse:{SPARSE_HUGE}"),), True),
    ("empty.obj", (("empty.obj", "sparse:0"),), False),
]
OUTSIDE_MESHES = [  # known bug "urdf_mesh_outside"
    ("../outside/secret.stl", (), False),
    (f"{OUTSIDE}/secret.obj", (), False),
    ("package://outside/secret.stl", (), False),  # "outside" found as a child of an ancestor
    ("package://pkg/secret.stl", (("pkg", "linkdir"),), False),  # a package folder that is a symlink
    ("link.stl", (("link.stl", "link:secret.stl"),), False),
    ("ldir/secret.stl", (("ldir", "linkdir"),), False),
]


def _entity_prolog(draw, root_tag: str) -> tuple[str, str]:
    """(DTD prolog, an entity reference to use in the text)."""
    choice = draw(st.sampled_from(["laughs", "external", "parameter", "local"]))
    if choice == "laughs":
        lines = ['<!ENTITY l0 "lol">'] + [f'<!ENTITY l{i} "{f"&l{i - 1};" * 10}">' for i in range(1, 10)]
        return f"<!DOCTYPE {root_tag} [{''.join(lines)}]>\n", "&l9;"
    if choice == "external":
        return (f'<!DOCTYPE {root_tag} [<!ENTITY x SYSTEM "file://{OUTSIDE}/secret.txt">]>\n', "&x;")
    if choice == "parameter":
        return (f'<!DOCTYPE {root_tag} [<!ENTITY % p SYSTEM "file://{OUTSIDE}/secret.txt"> %p;]>\n', "")
    return f'<!DOCTYPE {root_tag} [<!ENTITY x "base">]>\n', "&x;"


def _confuse_attribute(draw, root) -> str:
    """Set one attribute of one element of the XML tree to a hostile number or
    name; returns where."""
    els = [e for e in root.iter() if isinstance(e.tag, str) and e.attrib]
    el = draw(st.sampled_from(els))
    attr = draw(st.sampled_from(sorted(el.attrib)))
    el.set(attr, draw(st.sampled_from(HOSTILE_NUMBERS + HOSTILE_NAMES[:4])))
    return f"<{el.tag} {attr}>"


def _delete_element(draw, root) -> str:
    """Remove one element (not the root) of the XML tree; returns where."""
    els = [e for e in root.iter() if isinstance(e.tag, str) and e is not root]
    el = draw(st.sampled_from(els))
    el.getparent().remove(el)
    return f"<{el.tag}>"


@st.composite
def _bytes_mutation(draw, data: bytes, nul=True) -> tuple[bytes, str]:
    choice = draw(st.sampled_from(["latin1", "nul", "truncate", "bom16", "control", "deep"] if nul else
                                  ["latin1", "truncate", "bom16", "control", "deep"]))
    pos = draw(st.integers(0, max(len(data) - 1, 0)))
    if choice == "latin1":
        return data[:pos] + b"\xe9\xff\xfe" + data[pos:], f"non-UTF-8 at {pos}"
    if choice == "nul":
        return data[:pos] + b"\x00" + data[pos:], f"NUL at {pos}"
    if choice == "truncate":
        return data[:pos], f"truncated at {pos}"
    if choice == "bom16":
        return "\ufeff".encode("utf-16-le") + data.decode("utf-8", "replace").encode("utf-16-le"), "UTF-16"
    if choice == "control":
        return data[:pos] + b"\x1b\x01" + data[pos:], f"control at {pos}"
    depth = draw(st.sampled_from([200, 5000, 100_000]))
    i = data.rfind(b"</")
    return data[:i] + b"<a>" * depth + b"</a>" * depth + data[i:], f"deep {depth}"


def _root(data: bytes):
    return etree.fromstring(data, etree.XMLParser(remove_comments=True, resolve_entities=False))


# -- URDF --------------------------------------------------------------------------

URDF_KINDS = ["confuse", "delete_attr", "delete_element", "dup_name", "dangling", "cycle", "mimic",
              "mesh", "names", "entity", "bytes", "special_main"]


@st.composite
def urdf_text(draw, kinds=URDF_KINDS) -> tuple[str, bytes, str, str, tuple, bool, bool]:
    """(base, bytes, kind, where, specials, absolute, subprocess_only)."""
    base = draw(st.sampled_from(sorted(URDF_SEEDS)))
    data = URDF_SEEDS[base]
    kind = draw(st.sampled_from(kinds))
    root = _root(data)
    joints, links = root.findall("joint"), root.findall("link")
    specials, absolute, sub = (), False, False
    where = ""
    if kind == "confuse":
        where = _confuse_attribute(draw, root)
    elif kind == "delete_attr":
        els = [e for e in root.iter() if isinstance(e.tag, str) and e.attrib]
        el = draw(st.sampled_from(els))
        attr = draw(st.sampled_from(sorted(el.attrib)))
        del el.attrib[attr]
        where = f"<{el.tag} {attr}>"
    elif kind == "delete_element":
        where = _delete_element(draw, root)
    elif kind == "dup_name":
        el = draw(st.sampled_from(joints + links))
        same = [e for e in (joints if el.tag == "joint" else links) if e is not el]
        if same and draw(st.booleans()):
            el.set("name", same[0].get("name"))
        else:
            root.append(copy.deepcopy(el))
        where = f"<{el.tag} {el.get('name')}>"
    elif kind == "dangling" and joints:
        j = draw(st.sampled_from(joints))
        tag = draw(st.sampled_from(["parent", "child"]))
        e = j.find(tag)
        if e is not None:
            e.set("link", draw(st.sampled_from(["nowhere", "", j.find("child" if tag == "parent" else "parent").get("link")
                                                if j.find("child" if tag == "parent" else "parent") is not None else "x"])))
        where = f"joint {j.get('name')} {tag}"
    elif kind == "cycle" and joints:
        # the first joint's parent becomes the last joint's child (a loop through the root)
        j0, j1 = joints[0], draw(st.sampled_from(joints))
        c = j1.find("child")
        new = copy.deepcopy(j0)
        new.set("name", "fuzz_cycle")
        if new.find("parent") is not None and c is not None:
            new.find("parent").set("link", c.get("link"))
            new.find("child").set("link", j0.find("parent").get("link"))
        root.append(new)
        where = "cycle"
    elif kind == "mimic" and joints:
        j = draw(st.sampled_from(joints))
        for m in j.findall("mimic"):
            j.remove(m)
        lead = draw(st.sampled_from([j.get("name"), "nowhere", "", draw(st.sampled_from(joints)).get("name")]))
        m = etree.SubElement(j, "mimic", joint=lead or "")
        if draw(st.booleans()):
            m.set("multiplier", draw(st.sampled_from(["nan", "inf", "1e400", "0", "-1", "a", "", "1e308"])))
        if draw(st.booleans()):
            m.set("offset", draw(st.sampled_from(["nan", "-inf", "1e400", "1e308", "x", "3"])))
        if draw(st.booleans()) and len(joints) > 1:  # a chain or a loop of mimics
            other = draw(st.sampled_from([k for k in joints if k is not j]))
            for mm in other.findall("mimic"):
                other.remove(mm)
            etree.SubElement(other, "mimic", joint=draw(st.sampled_from([j.get("name"), lead or "x"])))
        where = f"joint {j.get('name')} mimic {lead}"
    elif kind == "mesh" and links:
        pool = INSIDE_MESHES + (OUTSIDE_MESHES if ENABLE_KNOWN else [])
        filename, specials, sub = draw(st.sampled_from(pool))
        absolute = filename.startswith(OUTSIDE)
        link = draw(st.sampled_from(links))
        col = etree.Element("collision")
        geom = etree.SubElement(col, "geometry")
        mesh = etree.SubElement(geom, "mesh")
        if draw(st.integers(0, 9)) > 0:
            mesh.set("filename", filename)
        if draw(st.integers(0, 3)) == 0:
            mesh.set("scale", draw(st.sampled_from(["nan 1 1", "0 0 0", "1e308 1 1", "2 2 2"])))
        link.insert(0, col)
        where = f"link {link.get('name')} mesh {filename}"
    elif kind == "names":
        el = draw(st.sampled_from(joints + links))
        old, new = el.get("name"), draw(st.sampled_from(HOSTILE_NAMES))
        el.set("name", new)
        if el.tag == "link":
            for e in root.iter("parent", "child"):
                if e.get("link") == old:
                    e.set("link", new)
        where = f"<{el.tag}> name {new[:20]!r}"
    text = etree.tostring(root)
    if kind == "entity":
        prolog, ref = _entity_prolog(draw, "robot")
        text = prolog.encode() + text.replace(b'name="', ('name="' + ref).encode(), 1)
        where = prolog[:60]
    elif kind == "bytes":  # a NUL in a URDF: known bug urdf_nul
        text, where = draw(_bytes_mutation(text, nul=ENABLE_KNOWN))
    elif kind == "special_main":
        spec = draw(st.sampled_from(["fifo", "dir", "devzero", f"sparse:{SPARSE_BIG}"]))
        return base, b"", kind, spec, (("MAIN", spec),), False, True
    return base, text, kind, where, tuple(specials), absolute, sub


@st.composite
def urdf_cases(draw, kinds=URDF_KINDS) -> Case:
    base, text, kind, where, specials, absolute, sub = draw(urdf_text(kinds))
    if kind == "special_main":
        return Case("urdf", base, kind, where, "main.urdf", (), (("main.urdf", where),), False, True)
    return Case("urdf", base, kind, where, "main.urdf", (("main.urdf", text),), specials, absolute, sub)


# -- MJCF --------------------------------------------------------------------------

MJCF_KINDS = ["confuse", "delete_element", "dup_name", "size", "replicate", "keyframe", "include",
              "names", "entity", "bytes", "special_main", "assets"]
SIZE_ATTRS = ["memory", "nstack", "nuserdata", "nkey", "njmax", "nconmax", "nuser_body", "nuser_jnt",
              "nuser_geom"]
SIZE_VALUES = ["-1", "0", "1", "1000", "1001", "100000", "100001", "2147483647", "99999999999999999999",
               "1e9", "nan", "1M", "256M", "257M", "1G", "16E", "x", ""]
INCLUDES = [  # (file as written, specials, absolute, subprocess_only, known bug or None)
    ("part.xml", (), False, False, None),
    ("../outside/secret.xml", (), False, False, None),
    (f"{OUTSIDE}/secret.xml", (), True, False, None),
    ("link.xml", (("link.xml", "link:secret.xml"),), False, False, None),
    ("ldir/secret.xml", (("ldir", "linkdir"),), False, False, None),
    ("fifo.xml", (("fifo.xml", "fifo"),), False, True, None),
    ("dir.xml", (("dir.xml", "dir"),), False, False, None),
    ("zero.xml", (("zero.xml", "devzero"),), False, True, None),
    ("big.xml", (("big.xml", f"sparse:{SPARSE_BIG}"),), False, True, None),
    ("nope.xml", (), False, False, None),
    ("main.xml", (), False, False, None),  # includes itself
    ("", (), False, False, None),
]
PART = b"<mujoco><worldbody><body name='fuzz_part' pos='0 0 -1'><joint type='hinge'/>" \
       b"<geom size='0.1'/></body></worldbody></mujoco>\n"


@st.composite
def mjcf_cases(draw, kinds=MJCF_KINDS) -> Case:
    base = draw(st.sampled_from(sorted(MJCF_SEEDS)))
    root = _root(MJCF_SEEDS[base])
    kind = draw(st.sampled_from(kinds))
    files = [("part.xml", PART)]
    specials, absolute, sub, where = [], False, False, ""
    bodies = root.findall(".//body")
    world = root.find("worldbody")
    if kind == "confuse":
        where = _confuse_attribute(draw, root)
    elif kind == "delete_element":
        where = _delete_element(draw, root)
    elif kind == "dup_name" and bodies:
        el = draw(st.sampled_from(bodies + root.findall(".//joint")))
        same = [e for e in root.iter(el.tag) if e is not el and e.get("name")]
        if same:
            el.set("name", same[0].get("name"))
        else:
            el.getparent().append(copy.deepcopy(el))
        where = f"<{el.tag}> name"
    elif kind == "size":
        size = root.find("size")
        if size is None:
            size = etree.Element("size")
            root.insert(0, size)
        for _ in range(draw(st.integers(1, 3))):
            a = draw(st.sampled_from(SIZE_ATTRS))
            size.set(a, draw(st.sampled_from(SIZE_VALUES)))
        if draw(st.booleans()):
            custom = etree.SubElement(root, "custom")
            etree.SubElement(custom, "numeric", name="n", size=draw(st.sampled_from(SIZE_VALUES)))
        where = " ".join(f"{k}={v}" for k, v in size.attrib.items())
    elif kind == "replicate" and bodies:
        b = draw(st.sampled_from(bodies))
        count = draw(st.sampled_from(["0", "-1", "2", "100", "10000", "100000", "1e9", "nan", "x"]))
        rep = etree.Element("replicate", count=count, offset=draw(st.sampled_from(["0 0 1", "nan 0 0", "1"])))
        parent = b.getparent()
        parent.replace(b, rep)
        rep.append(b)
        if draw(st.booleans()):  # nested
            rep2 = etree.Element("replicate", count=count, euler="0 0 1")
            parent.replace(rep, rep2)
            rep2.append(rep)
        for k, e in enumerate(root.iter("key")):  # keyframes would have the wrong size
            e.getparent().remove(e)
        where = f"replicate {count}"
    elif kind == "keyframe":
        kf = root.find("keyframe")
        if kf is None:
            kf = etree.SubElement(root, "keyframe")
        n = draw(st.integers(0, 6))
        vals = draw(st.lists(st.sampled_from(["nan", "0", "inf", "-inf", "1e101", "1e400", "x", "0.3"]),
                             min_size=n, max_size=n))
        kf.append(etree.Element("key", name=draw(st.sampled_from(["k", "", "open"])), qpos=" ".join(vals),
                                time=draw(st.sampled_from(["0", "nan", "-1"]))))
        if draw(st.booleans()):
            kf.append(etree.Element("key", name="many", qvel=" ".join(["1"] * 50)))
        where = f"key qpos={' '.join(vals)}"
    elif kind == "include":
        written, sp, absolute, sub, _ = draw(st.sampled_from(INCLUDES))
        specials += sp
        inc = etree.Element("include", file=written)
        (world if world is not None and draw(st.booleans()) else root).append(inc)
        where = f"include {written}"
    elif kind == "assets":
        asset = root.find("asset")
        if asset is None:
            asset = etree.SubElement(root, "asset")
        f = draw(st.sampled_from(["../outside/secret.stl", f"{OUTSIDE}/secret.stl", "fifo.stl", "zero.stl",
                                  "nope.stl"]))
        absolute = f.startswith(OUTSIDE)
        tag = draw(st.sampled_from(["mesh", "hfield", "texture", "skin", "model"]))
        etree.SubElement(asset, tag, name="fuzz_asset", file=f)
        if f == "fifo.stl":
            specials.append(("fifo.stl", "fifo"))
            sub = True
        if f == "zero.stl":
            specials.append(("zero.stl", "devzero"))
            sub = True
        if draw(st.booleans()):
            comp = root.find("compiler")
            if comp is None:
                comp = etree.Element("compiler")
                root.insert(0, comp)
            comp.set(draw(st.sampled_from(["meshdir", "assetdir", "texturedir"])),
                     draw(st.sampled_from(["../outside", OUTSIDE, "/", "/dev"])))
        where = f"<{tag} file={f}>"
    elif kind == "names" and bodies:
        el = draw(st.sampled_from(bodies + root.findall(".//joint")))
        el.set("name", draw(st.sampled_from(HOSTILE_NAMES)))
        where = f"<{el.tag}> name"
    text = etree.tostring(root)
    if kind == "entity":
        prolog, ref = _entity_prolog(draw, "mujoco")
        text = prolog.encode() + text.replace(b'model="', ('model="' + ref).encode(), 1)
        where = prolog[:60]
    elif kind == "bytes":
        text, where = draw(_bytes_mutation(text))
    elif kind == "special_main":
        spec = draw(st.sampled_from(["fifo", "dir", "devzero", f"sparse:{SPARSE_BIG}"]))
        return Case("mjcf", base, kind, spec, "main.xml", (), (("main.xml", spec),), False, True)
    files.append(("main.xml", text))
    return Case("mjcf", base, kind, where, "main.xml", tuple(files), tuple(specials), absolute, sub)


# -- DH tables ---------------------------------------------------------------------

DH_KINDS = ["confuse", "extreme", "delete", "dangling", "convention", "many_rows", "deep", "text"]


@st.composite
def dh_cases(draw, kinds=DH_KINDS) -> Case:
    base = draw(st.sampled_from(sorted(DH_SEEDS)))
    doc = yaml.safe_load(DH_SEEDS[base])
    kind = draw(st.sampled_from(kinds))
    every = [p for p in fuzzgen.places(doc) if p and p[0] in ("chains", "closures", "hold")]
    path: tuple = ()
    if kind == "confuse":
        path = draw(st.sampled_from(every))
        doc = fuzzgen.put(doc, path, copy.deepcopy(draw(st.sampled_from(fuzzgen.CONFUSED))))
    elif kind == "extreme":
        leaf = [p for p in every if isinstance(fuzzgen.get(doc, p), (int, float, str))] or every
        path = draw(st.sampled_from(leaf))
        doc = fuzzgen.put(doc, path, draw(st.sampled_from(fuzzgen.EXTREME + ["1e101", "nan", "2*atan(1e400)"])))
    elif kind == "delete":
        path = draw(st.sampled_from(every))
        del fuzzgen.get(doc, path[:-1])[path[-1]]
    elif kind == "dangling":
        chains = doc["chains"]
        c = draw(st.sampled_from(range(len(chains))))
        choice = draw(st.sampled_from(["parent_nowhere", "parent_self", "closure", "hold", "dup_chain",
                                       "dup_link"]))
        if choice == "parent_nowhere":
            chains[c]["parent"] = "nowhere_link1"
        elif choice == "parent_self":
            chains[c]["parent"] = f"{chains[c]['name']}_link1"
        elif choice == "closure":
            doc.setdefault("closures", [{"name": "x", "type": "R", "bodies": ["ground", chains[0]["name"]]}])
            doc["closures"][0]["bodies"] = [draw(st.sampled_from(["nowhere", chains[c]["name"], "ground"])),
                                            chains[c]["name"]]
        elif choice == "hold":
            doc["hold"] = [draw(st.sampled_from(["nowhere", "ground", chains[c]["name"]]))] * 2
        elif choice == "dup_chain":
            chains.append(copy.deepcopy(chains[c]))
        else:
            rows = chains[c]["rows"]
            for r in rows:
                r["link"] = "same"
        path = ("chains", c, choice)
    elif kind == "convention":
        c = draw(st.sampled_from(range(len(doc["chains"]))))
        doc["chains"][c]["convention"] = draw(st.sampled_from(["Standard", "craig", "", None, 1, ["modified"]]))
        path = ("chains", c, "convention")
    elif kind == "many_rows":
        n = draw(st.sampled_from([200, 2000, 10001, 25000]))
        doc["chains"][0]["rows"] = [{"type": "R", "a": 0.1, "alpha": 0, "d": 0}] * n
        doc.pop("closures", None)
        doc.pop("hold", None)
        path = ("chains", 0, "rows", n)
    text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)
    if kind == "deep":
        text = text.replace("rows:", "rows: " + "[" * 500 + "]" * 500 + "\n  rows_:", 1)
        path = ("deep",)
    elif kind == "text":
        text, path = draw(fuzzgen._text_mutation(text))
    return Case("dh", base, kind, fuzzgen._where(path) if isinstance(path, tuple) else str(path), "main.yaml",
                (("main.yaml", text.encode("utf-8", "surrogatepass")),))


# -- robot: includes ---------------------------------------------------------------

ROBOT_KINDS = ["file", "q", "keyframe", "options", "mutated_model", "bodies"]
ROBOT_FILES = [  # (file as written, specials, absolute, subprocess_only, known bug or None)
    ("nope.urdf", (), False, False, None),
    ("dir.urdf", (("dir.urdf", "dir"),), False, False, None),
    ("zero.urdf", (("zero.urdf", "devzero"),), False, True, None),
    ("zero.xml", (("zero.xml", "devzero"),), False, True, None),
    ("big.urdf", (("big.urdf", f"sparse:{SPARSE_BIG}"),), False, True, "urdf_nul"),
    ("big.xml", (("big.xml", f"sparse:{SPARSE_BIG}"),), False, True, None),
    ("fifo.xml", (("fifo.xml", "fifo"),), False, True, None),
    ("robot.yaml", (), False, False, None),
    ("", (), False, False, None),
    ("../outside/secret.xml", (), False, False, None),
    (f"{OUTSIDE}/secret.xml", (), True, False, None),
    ("fifo.urdf", (("fifo.urdf", "fifo"),), False, True, "robot_fifo"),
    ("../outside/secret.urdf", (), False, False, "robot_outside"),
    (f"{OUTSIDE}/secret.urdf", (), True, False, "robot_outside"),
    ("link.urdf", (("link.urdf", "link:secret.urdf"),), False, False, "robot_outside"),
    ("link.xml", (("link.xml", "link:secret.xml"),), False, False, "robot_outside"),
    ("ldir/secret.urdf", (("ldir", "linkdir"),), False, False, "robot_outside"),
]


@st.composite
def robot_cases(draw, kinds=ROBOT_KINDS) -> Case:
    base = draw(st.sampled_from(sorted(ROBOT_SEEDS)))
    text = ROBOT_SEEDS[base]
    doc = yaml.safe_load(text)
    deps = _robot_deps(text)
    kind = draw(st.sampled_from(kinds))
    files, specials = [], list(deps)
    absolute, sub, where = False, False, ""
    robot = doc["robot"]
    if kind == "file":
        pool = [r for r in ROBOT_FILES if r[4] is None or ENABLE_KNOWN]
        written, sp, absolute, sub, _ = draw(st.sampled_from(pool))
        robot["file"] = written
        specials += sp
        where = f"robot.file {written}"
    elif kind == "q":
        robot["q"] = draw(st.sampled_from([{"nowhere": 0}, {"left": "nan"}, {"left": "1e400"}, {"right": 0.1},
                                           {"left": [1]}, {"left": None}, {"left": "10**400"}, {"": 0}]
                                          + ([[1, 2], "x"] if ENABLE_KNOWN else [])))  # robot_option_types
        where = f"robot.q {robot['q']!r}"[:80]
    elif kind == "keyframe":
        robot["keyframe"] = draw(st.sampled_from(["", "nowhere", 3, None, ["a"], "open"]))
        where = f"robot.keyframe {robot['keyframe']!r}"
    elif kind == "options":
        k = draw(st.sampled_from(["floating_base", "ground", "unknown", "file"]))
        values = [True, "yes", 1, None, "palm", "world", ""]
        if k != "ground" or ENABLE_KNOWN:  # known bug robot_option_types
            values += [[1], {"a": 1}]
        robot[k] = draw(st.sampled_from(values))
        where = f"robot.{k}"
    elif kind == "bodies":
        doc["bodies"] = draw(st.sampled_from([[{"name": "palm"}], "x", [None], [{"name": "b",
                                              "shape": {"mesh": "nope.stl"}}], [[1]]]))
        where = "bodies"
    if kind == "mutated_model":
        inner = draw(st.one_of(urdf_cases(kinds=[k for k in URDF_KINDS if k != "special_main"]),
                               mjcf_cases(kinds=[k for k in MJCF_KINDS if k != "special_main"])))
        name = "inner" + Path(inner.main).suffix
        robot["file"] = name
        for n, data in inner.files:
            files.append((name if n == inner.main else n, data))
        specials += list(inner.specials)
        absolute, sub = inner.absolute, inner.subprocess_only
        where = f"{inner.family} {inner.kind} {inner.where}"
    body = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)
    files.append(("main.yaml", body.encode()))
    return Case("robot", base, kind, where, "main.yaml", tuple(files), tuple(specials), absolute, sub)


def model_cases():
    return st.one_of(urdf_cases(), mjcf_cases(), dh_cases(), robot_cases())


#: Commands each case runs (FILE and OUT replaced).
COMMANDS = [["analyze", "FILE"], ["convert", "FILE", "--to", "yaml"], ["check", "FILE"]]
REPORT = ["report", "FILE", "-o", "OUT"]
