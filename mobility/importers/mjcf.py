"""MJCF (MuJoCo) → the world-coordinate document, through MuJoCo's own compiler.

``mujoco.MjSpec.from_file`` reads the file (includes, defaults,
``childclass``, frames behave as in MuJoCo); mesh, height-field and texture
assets are removed from the spec before compiling, so absent asset files
never stop a kinematic analysis (a warning says so). The configuration is
``qpos0``, or a keyframe (``--keyframe NAME``), with ``--q NAME=VALUE``
overriding hinge and slide joints; ``mj_kinematics`` then gives every joint's
world anchor and axis (``xanchor``, ``xaxis``) and every body's pose.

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
and flex equalities are refused. A loop that does not close at the
configuration is refused naming the equality and MuJoCo's own violation
(``efc_pos``) — the one place (:func:`_check_closure`) where an assembly
would go.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from mobility.errors import InputError

__all__ = ["mjcf_document", "compile_mjcf", "mujoco_mobility"]

#: An equality closes when MuJoCo's violation is at most this times the
#: characteristic length (positions) or this in radians.
CLOSURE_TOL = 1e-6


def compile_mjcf(path, keyframe=None, q=None):
    """(model, data) compiled from an MJCF file at its configuration, with
    mesh/height-field/texture assets removed; ``mj_kinematics`` done."""
    import mujoco
    file = str(path)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as exc:
        raise InputError(file, "", "an MJCF file MuJoCo can read", str(exc).strip().splitlines()[0]
                         if str(exc).strip() else type(exc).__name__) from None
    removed = _strip_assets(spec)
    try:
        model = spec.compile()
    except Exception as exc:
        raise InputError(file, "", "an MJCF model MuJoCo can compile",
                         str(exc).strip().replace("\n", " ")) from None
    if removed:
        from mobility.importers import warn
        warn(f"{file}: {removed} mesh/height-field/texture asset(s) and their geoms left out "
             "(kinematics does not need them)")
    data = mujoco.MjData(model)
    if keyframe is not None:
        k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, str(keyframe))
        if k < 0:
            names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_KEY, i) for i in range(model.nkey)]
            raise InputError(file, "--keyframe", "the name of a keyframe: " + (", ".join(map(str, names)) or "none"),
                             repr(keyframe))
        data.qpos[:] = model.key_qpos[k]
    else:
        data.qpos[:] = model.qpos0
    for name, v in (q or {}).items():
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if j < 0 or int(model.jnt_type[j]) not in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)):
            names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(model.njnt)
                     if int(model.jnt_type[i]) in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))]
            raise InputError(file, f"q.{name}", "the name of a hinge or slide joint: " + ", ".join(map(str, names))[:300],
                             repr(name))
        from mobility.literals import NumberError, parse_number
        try:
            data.qpos[model.jnt_qposadr[j]] = parse_number(v).value
        except NumberError as exc:
            raise InputError(file, f"q.{name}", "a finite number", str(exc)) from None
    mujoco.mj_kinematics(model, data)
    return model, data


def _strip_assets(spec) -> int:
    import mujoco
    n = 0
    for g in list(spec.geoms):
        if g.type in (mujoco.mjtGeom.mjGEOM_MESH, mujoco.mjtGeom.mjGEOM_HFIELD, mujoco.mjtGeom.mjGEOM_SDF):
            spec.delete(g)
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
    return n


def _name(model, objtype, i, fallback):
    import mujoco
    n = mujoco.mj_id2name(model, objtype, i)
    return n if n else fallback


def _check_closure(model, data, file, L, names):
    """MuJoCo's own violation of each active equality (``efc_pos`` of its rows)
    must be within CLOSURE_TOL; else InputError naming it. The single place
    where an assembly (projection onto the closure manifold) belongs."""
    import mujoco
    m2 = model.__copy__() if hasattr(model, "__copy__") else model
    m2.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT) | int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    d2 = mujoco.MjData(m2)
    d2.qpos[:] = data.qpos
    mujoco.mj_forward(m2, d2)
    for r in range(d2.nefc):
        if int(d2.efc_type[r]) != int(mujoco.mjtConstraint.mjCNSTR_EQUALITY):
            continue
        e = int(d2.efc_id[r])
        viol = abs(float(d2.efc_pos[r]))
        scale = L if int(model.eq_type[e]) != int(mujoco.mjtEq.mjEQ_JOINT) else 1.0
        if viol > CLOSURE_TOL * max(scale, 1e-12) * 10:
            raise InputError(file, f"equality {names[e]!r}",
                             f"a closure that holds at the configuration (MuJoCo's violation within "
                             f"{CLOSURE_TOL:g}·L)", f"a violation of {viol:.3g}")


def mjcf_document(path, q=None, keyframe=None) -> dict:
    """The world-coordinate document of an MJCF file (module docstring)."""
    import mujoco
    path = Path(path)
    file = str(path)
    model, data = compile_mjcf(path, keyframe, q)
    J = mujoco.mjtJoint
    ground = _name(model, mujoco.mjtObj.mjOBJ_BODY, 0, "world")
    bname = [_name(model, mujoco.mjtObj.mjOBJ_BODY, b, f"body{b}") for b in range(model.nbody)]
    jname = [_name(model, mujoco.mjtObj.mjOBJ_JOINT, j, f"{bname[model.jnt_bodyid[j]]}_joint{j}")
             for j in range(model.njnt)]
    eqname = [_name(model, mujoco.mjtObj.mjOBJ_EQUALITY, e, f"equality{e}") for e in range(model.neq)]
    pts = np.vstack([data.xpos, data.xanchor]) if model.njnt else data.xpos
    L = float(np.max(np.linalg.norm(pts - pts.mean(axis=0), axis=1))) or 1.0
    _check_closure(model, data, file, L, eqname)

    def vec(v):
        return [0.0 if abs(x) < 1e-14 else float(x) for x in v]

    bodies, joints = [], []
    for b in range(1, model.nbody):
        parent = bname[model.body_parentid[b]] if model.body_parentid[b] != 0 else ground
        adr, num = model.body_jntadr[b], model.body_jntnum[b]
        if num == 0:
            bodies.append(bname[b])
            joints.append({"name": f"{bname[b]}_weld", "type": "fixed", "bodies": [parent, bname[b]],
                           "point": vec(data.xpos[b])})
            continue
        prev = parent
        for k in range(num):
            j = adr + k
            body = bname[b] if k == num - 1 else f"{bname[b]}/{jname[j]}"
            bodies.append(body)
            t = int(model.jnt_type[j])
            if t == int(J.mjJNT_FREE):
                prev = body
                continue
            entry = {"name": jname[j], "bodies": [prev, body], "point": vec(data.xanchor[j])}
            if t == int(J.mjJNT_HINGE):
                entry.update(type="revolute", axis=vec(data.xaxis[j]))
            elif t == int(J.mjJNT_SLIDE):
                entry.update(type="prismatic", axis=vec(data.xaxis[j]))
            else:
                entry.update(type="spherical")
            joints.append(entry)
            prev = body
    couplings = []
    E = mujoco.mjtEq
    for e in range(model.neq):
        if not model.eq_active0[e]:
            continue
        t = int(model.eq_type[e])
        o1, o2 = int(model.eq_obj1id[e]), int(model.eq_obj2id[e])
        if t in (int(E.mjEQ_CONNECT), int(E.mjEQ_WELD)):
            site = int(model.eq_objtype[e]) == int(mujoco.mjtObj.mjOBJ_SITE)
            if site:
                b1, b2 = int(model.site_bodyid[o1]), int(model.site_bodyid[o2])
                p = data.site_xpos[o1]
            else:
                b1, b2 = o1, o2
                p = data.xpos[b1] + data.xmat[b1].reshape(3, 3) @ model.eq_data[e][:3] \
                    if t == int(E.mjEQ_CONNECT) else data.xpos[b1]
            n1 = bname[b1] if b1 else ground
            n2 = bname[b2] if b2 else ground
            if n1 == n2:
                raise InputError(file, f"equality {eqname[e]!r}", "two different bodies", repr(n1))
            joints.append({"name": eqname[e], "type": "spherical" if t == int(E.mjEQ_CONNECT) else "fixed",
                           "bodies": [n1, n2], "point": vec(p)})
        elif t == int(E.mjEQ_JOINT):
            poly = model.eq_data[e][:5]
            if o2 < 0:
                for entry in joints:
                    if entry["name"] == jname[o1]:
                        entry["locked"] = True
                continue
            x = data.qpos[model.jnt_qposadr[o2]] - model.qpos0[model.jnt_qposadr[o2]]
            ratio = poly[1] + 2 * poly[2] * x + 3 * poly[3] * x ** 2 + 4 * poly[4] * x ** 3
            couplings.append({"name": eqname[e], "joints": [jname[o1], jname[o2]], "ratio": float(ratio)})
        else:
            kind = {int(E.mjEQ_TENDON): "tendon", int(E.mjEQ_DISTANCE): "distance"}.get(t, "flex")
            raise InputError(file, f"equality {eqname[e]!r}",
                             "an equality connect, weld or joint (tendon and flex equalities are not read)",
                             kind)
    doc = {"name": path.stem,
           "ground": ground, "bodies": [ground] + bodies, "joints": joints}
    if couplings:
        doc["couplings"] = couplings
    return doc


def mujoco_mobility(path, keyframe=None) -> tuple[int, int]:
    """(nv, rank of MuJoCo's equality-constraint Jacobian ``efc_J``) at the
    configuration, contacts and limits disabled: MuJoCo's own count, an oracle
    independent of this package (mobility = nv − rank)."""
    import mujoco
    model, data = compile_mjcf(path, keyframe)
    model.opt.disableflags |= (int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
                               | int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
                               | int(mujoco.mjtDisableBit.mjDSBL_FRICTIONLOSS))
    model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    qpos = data.qpos.copy()
    mujoco.mj_resetData(model, data)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    Jm = np.asarray(data.efc_J).reshape(data.nefc, model.nv)
    if data.nefc == 0:
        return model.nv, 0
    s = np.linalg.svd(Jm, compute_uv=False)
    return model.nv, int(np.sum(s > 1e-9 * s[0]))
