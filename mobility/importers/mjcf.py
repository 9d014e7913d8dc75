"""MJCF (MuJoCo) → the world-coordinate document, through MuJoCo's own compiler.

``mujoco.MjSpec.from_file`` reads the file (includes, defaults,
``childclass``, frames behave as in MuJoCo); mesh, height-field and texture
assets are removed from the spec before compiling, so absent asset files
never stop a kinematic analysis (a warning says so). The configuration is
``qpos0``, or a keyframe (``--keyframe NAME``), with ``--q NAME=VALUE``
overriding hinge and slide joints (:mod:`mobility.importers.values`; a leader of
an equality ``joint`` moves its follower, :func:`_set_values`; values outside a
``range`` warned; a limited hinge's or slide's ``range`` is the world joint's
``limits``, which ``close:`` stops at). Colliding geoms become the bodies' shapes
(:func:`_geom_shapes`: primitives, planes as boxes, STL/OBJ meshes present in
the folder); the
joints' world anchors and axes and the bodies' poses follow MuJoCo's own
kinematic rules (:func:`mjcf_tree`; the tests check them against
``mj_kinematics``: ``xanchor``, ``xaxis``, ``xpos``, ``xmat``).

| MJCF | here |
|---|---|
| hinge | revolute at ``xanchor`` about ``xaxis`` |
| slide | prismatic along ``xaxis`` |
| ball | spherical at ``xanchor`` |
| free | none: a free body |
| a body with no joint | fixed to its parent |
| several joints in one body | a chain through virtual bodies ``body/joint`` |
| equality ``connect`` | spherical joint at the anchor (3 equations) |
| equality ``weld`` | fixed joint (6 equations) |
| equality ``joint`` | coupling ``rate(joint1) = P'(q2 − q2₀) rate(joint2)`` linearised at the configuration, or joint1 locked when joint2 is absent |

Equalities that are inactive (``active="false"``) are left out; ``tendon``
and flex equalities are refused. The model becomes a joint-coordinate tree
(:func:`mjcf_tree`, MuJoCo's own kinematic rules) with the equalities as loop
joints, so a loop that does not close at the configuration (a keyframe
recorded from a simulation, whose equalities are soft) is assembled, or
refused naming the equality and its residual, by
:func:`mobility.importers.tree.close_loops`.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mobility.errors import InputError, warn
from mobility.importers.tree import (Coupling, LoopJoint, Tree, TreeJoint, transform, translation,
                                     world_document)
from mobility.importers.values import joint_values, limits_warning

__all__ = ["mjcf_document", "compile_mjcf", "mjcf_tree"]

def compile_mjcf(path, keyframe=None, q=None, budget=None, data: bytes | None = None):
    """(model, data) compiled from an MJCF file, ``data.qpos`` its configuration
    (``qpos0``, the keyframe, then ``q``), with mesh/height-field/texture assets
    removed. No kinematics is run: :func:`mjcf_tree` places the bodies.
    ``data``: the file's bytes when already read within the size cap (an
    in-memory model written as XML, :func:`mobility.format.load_model`).
    :func:`_compile` gives the collision meshes' files besides."""
    model, mdata, _ = _compile(path, keyframe, q, budget, data)
    return model, mdata


def _compile(path, keyframe=None, q=None, budget=None, data: bytes | None = None):
    """:func:`compile_mjcf` and the :class:`_Meshes` that were collision mesh geoms.

    The file and its includes pass :mod:`mobility.importers.mjcf_guard` first
    (sizes, containment, the model and memory budgets, finite numbers); MuJoCo
    then compiles exactly that text, in a child process for a large model so
    the time limit holds; its warnings never reach the terminal raw."""
    import mujoco

    import mobility.importers.mjcf_guard as guard
    from mobility.importers.files import Budget, read_regular
    budget = budget or Budget()
    path = Path(path)
    file = str(path)
    if data is None:
        data = read_regular(path, written=file, what="an MJCF file", file=file, max_bytes=budget.max_bytes)
    text, counts, memory_given = guard.precheck(file, data, path.parent, budget)
    try:
        xml = bytes(text.data).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(file, "", "UTF-8 text", f"byte {exc.start}: {exc.reason}") from None
    if counts.dofs > guard.CHILD_DOFS or counts.bodies > guard.CHILD_DOFS:
        result = _compile_in_child(xml, memory_given, file)
    else:
        result = _compile_text(xml, memory_given)
    if result[0] == "error":
        _, stage, message = result
        raise _mujoco_error(file, text, stage, message)
    _, model, warnings, removed, meshes = result
    _mujoco_warnings(file, text, warnings)
    if removed:
        warn(f"{file}: {removed} mesh/height-field/texture asset(s) and geom(s) left out of MuJoCo's "
             "compile (kinematics does not need them)"
             + (f", {meshes.fitted} of them primitive geoms fitted to a mesh (mesh=)" if meshes.fitted else "")
             + (f"; the {len(meshes.geoms)} collision mesh geom(s) are read as shapes where their files are"
                if meshes.geoms else ""))
    _check_finite(model, file)
    captured: list = []
    mujoco.set_mju_user_warning(captured.append)
    try:
        mdata = mujoco.MjData(model)
    except Exception as exc:  # an allocation MuJoCo refuses
        raise InputError(file, "", "a model MuJoCo can allocate", " ".join(str(exc).split())) from None
    finally:
        mujoco.set_mju_user_warning(None)
    if keyframe is not None:
        names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_KEY, i) for i in range(model.nkey)]
        listed = ", ".join(repr(n) for n in names if n) or "none"
        k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, str(keyframe)) if str(keyframe) else -1
        if k < 0:
            raise InputError(file, "--keyframe", "the name of a keyframe: " + listed, repr(keyframe))
        qk = np.asarray(model.key_qpos[k], dtype=float)
        from mobility.literals import MAGNITUDE_LIMIT
        if not (np.all(np.isfinite(qk)) and np.all(np.abs(qk) <= MAGNITUDE_LIMIT)):
            raise InputError(file, f"keyframe {keyframe!r} qpos",
                             f"finite numbers of magnitude at most {MAGNITUDE_LIMIT:g}",
                             np.array2string(qk, threshold=8)[:120])
        mdata.qpos[:] = qk
    else:
        mdata.qpos[:] = model.qpos0
    if q:
        moving = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
        settable = {}  # named hinges and slides: their qpos address
        for i in range(model.njnt):
            n = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, i)
            if n and int(model.jnt_type[i]) in moving:
                settable[n] = int(model.jnt_qposadr[i])
        _set_values(model, mdata, joint_values(q, settable, file, "a hinge or slide joint",
                                               _followers(model, q)), settable, file)
    _mujoco_warnings(file, text, captured)
    return model, mdata, meshes


def _followers(model, q) -> dict:
    """{joint1 name: why}: the joints an active equality ``joint`` sets, which
    ``--q`` may not set alone (their leader moves them; given together with
    their leader, both are taken as given, an off-tie configuration the
    assembly closes)."""
    import mujoco
    out = {}
    for e in range(model.neq):
        if model.eq_active0[e] and int(model.eq_type[e]) == int(mujoco.mjtEq.mjEQ_JOINT):
            n1 = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, int(model.eq_obj1id[e]))
            o2 = int(model.eq_obj2id[e])
            n2 = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, o2) if o2 >= 0 else None
            ename = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_EQUALITY, e) or f"#{e}"
            if n1 and not (n2 and n2 in q):
                out[n1] = (f"joint {n1!r} follows {n2!r} (equality joint {ename!r}: set {n2!r})" if n2 else
                           f"joint {n1!r} is held at its reference (equality joint {ename!r} without joint2)")
    return out


def _set_values(model, mdata, values: dict, settable: dict, file: str) -> None:
    """Put the checked ``--q`` values into ``qpos``; a leader of an equality
    ``joint`` moves its follower by the equality's polynomial [MuJoCo docs,
    XML reference, equality/joint: q1 − q1₀ = Σ_k polycoef_k (q2 − q2₀)^k],
    followed down chains of equalities; a value outside a limited joint's
    ``range`` is warned (analysed as given)."""
    import mujoco
    for name, v in values.items():
        mdata.qpos[settable[name]] = v
    moved = dict(values)
    eqs = [e for e in range(model.neq) if model.eq_active0[e]
           and int(model.eq_type[e]) == int(mujoco.mjtEq.mjEQ_JOINT) and int(model.eq_obj2id[e]) >= 0]
    changed = True
    for _ in range(len(eqs) + 1):  # chains: at most one pass an equality
        if not changed:
            break
        changed = False
        for e in eqs:
            j1, j2 = int(model.eq_obj1id[e]), int(model.eq_obj2id[e])
            n1 = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j1)
            n2 = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j2)
            if n2 not in moved or n1 in moved and n1 in values:
                continue
            a1, a2 = int(model.jnt_qposadr[j1]), int(model.jnt_qposadr[j2])
            x = float(mdata.qpos[a2] - model.qpos0[a2])
            v = float(model.qpos0[a1] + sum(float(c) * x ** k for k, c in enumerate(model.eq_data[e][:5])))
            if n1 not in moved or moved[n1] != v:
                mdata.qpos[a1] = v
                moved[n1] = v
                changed = True
    ranges = {}
    for name in moved:
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if j >= 0 and model.jnt_limited[j]:
            ranges[name] = tuple(float(x) for x in model.jnt_range[j])
    limits_warning(file, moved, ranges, what="the MJCF range")


def _compile_text(xml: str, memory_given: bool):
    """("ok", model, warnings, removed, meshes) or ("error", stage, message): MuJoCo's
    parser and compiler on a checked text, its warnings collected."""
    import mujoco

    from mobility.importers.mjcf_guard import DEFAULT_MEMORY
    warnings: list = []
    mujoco.set_mju_user_warning(warnings.append)
    try:
        try:
            spec = mujoco.MjSpec.from_string(xml)
        except Exception as exc:
            return ("error", "read", str(exc) or type(exc).__name__)
        removed, meshes = _strip_assets(spec)
        if not memory_given:  # MuJoCo's own default grows with nv²; kinematics needs none
            spec.memory = DEFAULT_MEMORY
        import warnings as py_warnings
        try:
            with py_warnings.catch_warnings(record=True) as raised:  # the compiler's, as Python warnings
                py_warnings.simplefilter("always")
                model = spec.compile()
        except Exception as exc:
            return ("error", "compile", str(exc) or type(exc).__name__)
        warnings += [str(w.message) for w in raised]
        return ("ok", model, warnings, removed, meshes)
    finally:
        mujoco.set_mju_user_warning(None)


_CHILD = """
import os, pickle, resource, sys
sys.path.insert(0, {root!r})
xml, memory_given, cpu = pickle.loads(sys.stdin.buffer.read())
if cpu:
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
from mobility.importers.mjcf import _compile_text
out = pickle.dumps(_compile_text(xml, memory_given))
sys.stdout.buffer.write(out)
sys.stdout.flush()
os._exit(0)
"""


def _compile_in_child(xml: str, memory_given: bool, file: str):
    """:func:`_compile_text` in a child process (in a temporary folder): the parent
    waits in Python, so the time limit (SIGALRM) stops it; the child gets the
    remaining time as its CPU limit, and is killed when the parent stops waiting."""
    import pickle
    import signal
    import subprocess
    import sys
    import tempfile

    remaining = signal.getitimer(signal.ITIMER_REAL)[0] if hasattr(signal, "getitimer") else 0.0
    cpu = int(np.ceil(remaining)) + 1 if remaining > 0 else 0
    root = str(Path(__file__).resolve().parents[2])
    with tempfile.TemporaryDirectory(prefix="mobility-mjcf-") as tmp:
        proc = subprocess.Popen([sys.executable, "-c", _CHILD.format(root=root)], cwd=tmp,
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        try:
            out, err = proc.communicate(pickle.dumps((xml, memory_given, cpu)))
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    if proc.returncode != 0 or not out:
        why = (f"signal {-proc.returncode}" if proc.returncode < 0 else f"exit {proc.returncode}")
        last = err.decode("utf-8", "replace").strip().splitlines()[-1:] if err else []
        raise InputError(file, "", "a model MuJoCo's compiler finishes within the time and memory available",
                         f"the compiler stopped ({why}{': ' + last[0][:200] if last else ''})")
    return pickle.loads(out)


_LINE = re.compile(r"[Ll]ine(?: number=| )(\d+)")
_ELEMENT = re.compile(r"Element '([^']*)'")
_ENAME = re.compile(r"Element name '([^']*)'")


def _mujoco_error(file: str, text, stage: str, message: str) -> InputError:
    """One line from MuJoCo's message: the user's file and line (through the
    spliced text's map), the element, MuJoCo's reason."""
    lines = [ln.strip() for ln in message.strip().splitlines() if ln.strip()]
    reason = lines[0] if lines else message
    for prefix in ("XML Error: ", "Error: "):
        if reason.startswith(prefix):
            reason = reason[len(prefix):]
    if reason.startswith("XML parse error") and len(lines) > 1:
        reason = lines[1]
    where, shown = "", file
    m = _LINE.search(message)
    if m:
        shown, line = text.place(int(m.group(1)))
        where = f"line {line}"
    el = _ELEMENT.search(message)
    name = _ENAME.search(message)
    if el:
        where += f", <{el.group(1)}>"
    elif name and name.group(1):
        where += f", element {name.group(1)!r}"
    expected = "an MJCF file MuJoCo can read" if stage == "read" else "an MJCF model MuJoCo can compile"
    return InputError(shown or file, where.strip(", "), expected, " ".join(reason.split())[:300])


def _mujoco_warnings(file: str, text, warnings) -> None:
    """MuJoCo's C-level warnings: a NaN is refused, others become one warning line each."""
    for w in warnings:
        w = " ".join(str(w).split())
        if "nan" in w.lower():
            raise InputError(file, "", "finite numbers (MuJoCo found a NaN)", w[:200])
        warn(f"{file}: MuJoCo: {w[:300]}")


def _check_finite(model, file: str) -> None:
    """Every number that places the kinematics is finite and within 1e100 after
    compiling (defaults and frames included); refused naming the element."""
    import mujoco

    from mobility.literals import MAGNITUDE_LIMIT
    O = mujoco.mjtObj
    checks = ((model.body_pos, O.mjOBJ_BODY, "body", "pos"), (model.body_quat, O.mjOBJ_BODY, "body", "quat"),
              (model.jnt_pos, O.mjOBJ_JOINT, "joint", "pos"), (model.jnt_axis, O.mjOBJ_JOINT, "joint", "axis"),
              (model.site_pos, O.mjOBJ_SITE, "site", "pos"), (model.site_quat, O.mjOBJ_SITE, "site", "quat"),
              (model.eq_data, O.mjOBJ_EQUALITY, "equality", "data"))
    for arr, obj, kind, what in checks:
        a = np.asarray(arr, dtype=float)
        if a.size == 0:
            continue
        bad = ~np.all(np.isfinite(a) & (np.abs(np.where(np.isfinite(a), a, 0.0)) <= MAGNITUDE_LIMIT), axis=1)
        if np.any(bad):
            i = int(np.argmax(bad))
            name = mujoco.mj_id2name(model, obj, i) or f"#{i}"
            raise InputError(file, f"{kind} {name!r} {what}",
                             f"finite numbers of magnitude at most {MAGNITUDE_LIMIT:g}",
                             np.array2string(a[i], threshold=10))
    q0 = np.asarray(model.qpos0, dtype=float)
    if q0.size and not np.all(np.isfinite(q0) & (np.abs(np.nan_to_num(q0)) <= MAGNITUDE_LIMIT)):
        raise InputError(file, "qpos0", f"finite numbers of magnitude at most {MAGNITUDE_LIMIT:g}",
                         np.array2string(q0, threshold=10))


@dataclass
class _Meshes:
    """What :func:`_strip_assets` kept of the collision mesh geoms: ``geoms``
    ``{geom name in the compiled model: (mesh file as written, scale)}``
    (file ``None``: a mesh given by its vertices), ``meshdir`` the compiler's,
    ``fitted`` the primitive geoms left out because their size is fitted to a
    mesh (``type="capsule" mesh="…"``)."""
    geoms: dict = field(default_factory=dict)
    meshdir: str = ""
    fitted: int = 0


MESH_MARK = "mobility-mesh-"  # the name given to an unnamed collision mesh geom kept as a marker


def _strip_assets(spec) -> tuple[int, _Meshes]:
    """Remove mesh, height-field, SDF and texture assets (and the geoms that
    need them) from the spec, so absent files never stop the compile. A
    collision mesh geom (``contype`` or ``conaffinity`` nonzero) stays, as a
    point-sized sphere at the pose written: MuJoCo then places it through
    frames, defaults and ``childclass`` as the mesh's own frame, and
    :func:`_geom_shapes` reads the mesh file there. A primitive geom with
    ``mesh=`` (MuJoCo fits its size to the mesh) is left out: its size is the
    mesh's."""
    import mujoco
    G = mujoco.mjtGeom
    info = _Meshes(meshdir=str(spec.meshdir or ""))
    assets = {m.name: (m.file or None, tuple(float(x) for x in m.scale)) for m in spec.meshes}
    n = 0
    for k, g in enumerate(list(spec.geoms)):
        if g.type == G.mjGEOM_MESH and (g.contype or g.conaffinity) and g.meshname in assets:
            if not g.name:
                g.name = f"{MESH_MARK}{k}"
            info.geoms[g.name] = assets[g.meshname]
            g.type = G.mjGEOM_SPHERE
            g.size[0] = 1e-9
            g.meshname = ""
        elif g.type in (G.mjGEOM_MESH, G.mjGEOM_HFIELD, G.mjGEOM_SDF):
            spec.delete(g)
            n += 1
        elif g.meshname:  # a primitive fitted to a mesh: its size is the mesh's
            spec.delete(g)
            info.fitted += 1
            n += 1
    for coll in (spec.meshes, spec.hfields, spec.skins, spec.textures):
        for a in list(coll):
            spec.delete(a)
            n += 1
    if n:  # bodies left without geoms still compile (masses do not enter kinematics)
        spec.compiler.boundmass = max(spec.compiler.boundmass, 1e-6)
        spec.compiler.boundinertia = max(spec.compiler.boundinertia, 1e-9)
        for m in list(spec.materials):
            for i in range(len(m.textures)):
                m.textures[i] = ""
    return n, info


def _geom_shapes(model, meshes: _Meshes, offset: dict, bname: list, model_dir, doc_dir, file: str) -> dict:
    """{body: [(shape mapping, 4 x 4 pose on the tree body)]} of the collision
    geoms (``contype`` or ``conaffinity`` nonzero) [MuJoCo docs, XML reference,
    geom ``size``: half-sizes for box, radius and half-length for capsule and
    cylinder]: sphere, capsule, cylinder and box as they are (a capsule's
    length between its end-sphere centres, axis z); a plane as a box whose top
    face is the plane (its half-sizes, or the model's extent when 0: an
    infinite plane), as thick as it is wide; an ellipsoid with three equal
    radii as a sphere; a mesh geom whose STL or OBJ file is in the model's
    folder as that mesh (its file's frame at the geom's pose, a uniform scale).
    Other ellipsoids, meshes absent or of other formats or scaled unevenly are
    left out, one warning line saying how many of each."""
    import mujoco

    from mobility.geometry.shapes import MESH_SUFFIXES
    from mobility.importers.files import MissingFile, OutsideModel, document_path, resolve_inside
    G = mujoco.mjtGeom
    out: dict = {}
    skipped: dict = {}
    extent = float(getattr(model.stat, "extent", 1.0)) or 1.0
    for g in range(model.ngeom):
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        t, size = int(model.geom_type[g]), [float(x) for x in model.geom_size[g]]
        b = int(model.geom_bodyid[g])
        local = offset[bname[b]] @ _pose(model.geom_pos[g], model.geom_quat[g])
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
        shape: dict
        if name in meshes.geoms:
            written, scale = meshes.geoms[name]
            if written is None or Path(written).suffix.lower() not in MESH_SUFFIXES:
                skipped["meshes not in STL or OBJ"] = skipped.get("meshes not in STL or OBJ", 0) + 1
                continue
            if not np.allclose(scale, scale[0]) or scale[0] <= 0:
                skipped["meshes scaled unevenly or mirrored"] = skipped.get("meshes scaled unevenly or mirrored", 0) + 1
                continue
            rel = str(Path(meshes.meshdir) / written) if meshes.meshdir else written
            try:
                p = resolve_inside(rel, model_dir=model_dir, what="a mesh file", file=file,
                                   place=f"geom {name!r} mesh")
            except (MissingFile, OutsideModel):
                skipped["meshes absent"] = skipped.get("meshes absent", 0) + 1
                continue
            path = document_path(p, rel, doc_dir)
            shape = {"mesh": path if scale[0] == 1.0 else {"path": path, "scale": scale[0]}}
        elif t == int(G.mjGEOM_SPHERE):
            shape = {"sphere": size[0]}
        elif t == int(G.mjGEOM_CAPSULE):
            shape = {"capsule": {"radius": size[0], "length": 2 * size[1]}}
        elif t == int(G.mjGEOM_CYLINDER):
            shape = {"cylinder": {"radius": size[0], "length": 2 * size[1]}}
        elif t == int(G.mjGEOM_BOX):
            shape = {"box": [2 * x for x in size]}
        elif t == int(G.mjGEOM_ELLIPSOID) and np.allclose(size, size[0]):
            shape = {"sphere": size[0]}
        elif t == int(G.mjGEOM_PLANE):
            sx, sy = (x if x > 0 else extent for x in size[:2])
            depth = 2 * max(sx, sy)
            shape = {"box": [2 * sx, 2 * sy, depth]}
            local = local @ translation((0.0, 0.0, -depth / 2))
        else:
            kind = "ellipsoids of unequal radii (no such shape)" if t == int(G.mjGEOM_ELLIPSOID) else "other geoms"
            skipped[kind] = skipped.get(kind, 0) + 1
            continue
        out.setdefault(bname[b], []).append((shape, local))
    if skipped:
        warn(f"{file}: collision geoms left out of contact detection: "
             + ", ".join(f"{n} {k}" for k, n in skipped.items()))
    return out


def _name(model, objtype, i, fallback):
    import mujoco
    n = mujoco.mj_id2name(model, objtype, i)
    return n if n else fallback


def _pose(pos, quat) -> np.ndarray:
    """4 x 4 transform from MuJoCo's (pos, quat w x y z)."""
    from mobility.geometry.poses import rotation_from_quat
    return transform(rotation_from_quat(*[float(x) for x in quat]), np.asarray(pos, dtype=float))


def mjcf_tree(model, qpos, file: str, meshes: "_Meshes | None" = None, doc_dir=None) -> Tree:
    """The joint-coordinate tree of a compiled MuJoCo model at ``qpos``.

    MuJoCo's kinematics [MuJoCo docs, "Computation"; ``mj_kinematics``]: a
    body's frame is its parent's times ``(body_pos, body_quat)``, then each of
    its joints in order turns (hinge, by q − qpos0) or slides the frame about
    its anchor ``jnt_pos`` along ``jnt_axis``; a ball turns it by its
    quaternion; a free joint places it in the world. A tree body's frame here
    sits at its last joint's anchor: ``offset`` holds MuJoCo's body frame in it.
    The collision geoms become the bodies' shapes (:func:`_geom_shapes`;
    ``meshes``: the collision mesh geoms :func:`_strip_assets` kept, their
    paths written relative to ``doc_dir``, default the file's folder).
    """
    import mujoco
    J, E = mujoco.mjtJoint, mujoco.mjtEq
    ground = _name(model, mujoco.mjtObj.mjOBJ_BODY, 0, "world")
    bname = [ground] + [_name(model, mujoco.mjtObj.mjOBJ_BODY, b, f"body{b}") for b in range(1, model.nbody)]
    jname = [_name(model, mujoco.mjtObj.mjOBJ_JOINT, j, f"{bname[model.jnt_bodyid[j]]}_joint{j}")
             for j in range(model.njnt)]
    tree = Tree(file=file, ground=ground, name=Path(file).stem)
    offset = {ground: np.eye(4)}
    for b in range(1, model.nbody):
        parent = bname[model.body_parentid[b]]
        pending = offset[parent] @ _pose(model.body_pos[b], model.body_quat[b])
        adr, num = int(model.body_jntadr[b]), int(model.body_jntnum[b])
        if num == 0:
            tree.add_joint(TreeJoint(f"{bname[b]}_weld", "fixed", parent, bname[b], pending,
                                     place=f"body {bname[b]!r}"))
            offset[bname[b]] = np.eye(4)
            continue
        prev = parent
        for k in range(num):
            j = adr + k
            child = bname[b] if k == num - 1 else f"{bname[b]}/{jname[j]}"
            t, qa = int(model.jnt_type[j]), int(model.jnt_qposadr[j])
            place = f"joint {jname[j]!r}"
            if t == int(J.mjJNT_FREE):
                tree.add_joint(TreeJoint(jname[j], "floating", prev, child,
                                         _pose(qpos[qa:qa + 3], qpos[qa + 3:qa + 7]), place=place))
                after = np.eye(4)
            else:
                anchor = translation(model.jnt_pos[j])
                origin = pending @ anchor
                if t == int(J.mjJNT_BALL):
                    tree.add_joint(TreeJoint(jname[j], "spherical", prev, child, origin, None,
                                             tuple(float(v) for v in qpos[qa:qa + 4]), place=place))
                else:
                    kind = "revolute" if t == int(J.mjJNT_HINGE) else "prismatic"
                    # a limited joint's range (compiled: radians, metres), in the tree's coordinate q − qpos0
                    lim = (tuple(float(x - model.qpos0[qa]) for x in model.jnt_range[j])
                           if model.jnt_limited[j] else None)
                    tree.add_joint(TreeJoint(jname[j], kind, prev, child, origin,
                                             tuple(float(x) for x in model.jnt_axis[j]),
                                             (float(qpos[qa] - model.qpos0[qa]),), place=place, limits=lim))
                after = translation(-np.asarray(model.jnt_pos[j], dtype=float))
            pending = after
            prev = child
        offset[bname[b]] = pending
    model_dir = Path(file).resolve().parent
    tree.shapes.update(_geom_shapes(model, meshes or _Meshes(), offset, bname, model_dir,
                                    model_dir if doc_dir is None else Path(doc_dir), file))
    # equalities: loop joints and couplings
    for e in range(model.neq):
        if not model.eq_active0[e]:
            continue
        name = _name(model, mujoco.mjtObj.mjOBJ_EQUALITY, e, f"equality{e}")
        place = f"equality {name!r}"
        t = int(model.eq_type[e])
        o1, o2 = int(model.eq_obj1id[e]), int(model.eq_obj2id[e])
        data = np.asarray(model.eq_data[e], dtype=float)
        if t in (int(E.mjEQ_CONNECT), int(E.mjEQ_WELD)):
            if int(model.eq_objtype[e]) == int(mujoco.mjtObj.mjOBJ_SITE):
                b1, b2 = int(model.site_bodyid[o1]), int(model.site_bodyid[o2])
                fa = offset[bname[b1]] @ _pose(model.site_pos[o1], model.site_quat[o1])
                fb = offset[bname[b2]] @ _pose(model.site_pos[o2], model.site_quat[o2])
            elif t == int(E.mjEQ_CONNECT):  # anchor1 on body1, anchor2 on body2
                b1, b2 = o1, o2
                fa = offset[bname[b1]] @ translation(data[0:3])
                fb = offset[bname[b2]] @ translation(data[3:6])
            else:  # weld: body2's pose in body1's frame is relpose = data[3:10]
                b1, b2 = o1, o2
                fa = offset[bname[b1]] @ _pose(data[3:6], data[6:10])
                fb = offset[bname[b2]]
            if b1 == b2:
                raise InputError(file, place, "two different bodies", repr(bname[b1]))
            tree.loops.append(LoopJoint(name, "spherical" if t == int(E.mjEQ_CONNECT) else "fixed",
                                        bname[b1], bname[b2], fa, fb, None, place))
        elif t == int(E.mjEQ_JOINT):
            poly = data[:5]
            j1 = next(jj for jj in tree.joints if jj.name == jname[o1])
            if o2 < 0:  # q1 held at qpos0 + a0
                j1.locked = True
                continue
            a = int(model.jnt_qposadr[o2])
            x = float(qpos[a] - model.qpos0[a])
            ratio = poly[1] + 2 * poly[2] * x + 3 * poly[3] * x ** 2 + 4 * poly[4] * x ** 3
            tree.couplings.append(Coupling(name, jname[o1], jname[o2], float(ratio), place))
        else:
            kind = {int(E.mjEQ_TENDON): "tendon", int(E.mjEQ_DISTANCE): "distance"}.get(t, "flex")
            raise InputError(file, place,
                             "an equality connect, weld or joint (tendon and flex equalities are not read)", kind)
    return tree


def mjcf_document(path, q=None, keyframe=None, budget=None, data: bytes | None = None, doc_dir=None) -> dict:
    """The world-coordinate document of an MJCF file (module docstring): its
    tree at the configuration, loops checked by :func:`tree.close_loops`;
    ``data`` as in :func:`compile_mjcf`; mesh paths relative to ``doc_dir``
    (default the file's folder)."""
    path = Path(path)
    model, mdata, meshes = _compile(path, keyframe, q, budget=budget, data=data)
    return world_document(mjcf_tree(model, mdata.qpos, str(path), meshes, doc_dir))
