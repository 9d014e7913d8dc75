"""Hostile mesh paths in a mechanism file's ``shape: {mesh: PATH}``.

A mesh path, like every file a model names (docs/format.md, *Paths stay inside
the model's folder*), is relative to the file's folder and stays inside it: an
absolute path, a ``..`` that leaves the folder and a symbolic link pointing out
are refused with exit 2 and one line naming the file, the place and the path as
written, never where it leads, so the refusal is the same whether the target
exists or not. What is read is a regular file within the mesh limit, read
without blocking (a FIFO, and an OBJ's ``mtllib`` naming one, never block).
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import fuzzgen
from mobility.cli import main
from mobility.errors import InputError
from mobility.format import load_model, loads_model, world_document
from mobility.geometry import shapes

trimesh = pytest.importorskip("trimesh")

EXTENTS = (0.2, 0.3, 0.5)
ROOT = Path(__file__).resolve().parent.parent


def box_stl(path: Path, extents=EXTENTS) -> Path:
    """A box of the given side lengths, centred, written as a binary STL."""
    path.parent.mkdir(parents=True, exist_ok=True)
    trimesh.creation.box(extents=extents).export(str(path))
    return path


def mesh_model(folder: Path, mesh, name="m.yaml") -> Path:
    """A one-body file whose body has the shape ``{mesh: mesh}``."""
    doc = {"bodies": ["ground", {"name": "a", "shape": {"mesh": mesh}}],
           "joints": [{"type": "R", "bodies": ["ground", "a"], "point": [0, 0, 0], "axis": [0, 0, 1]}]}
    p = folder / name
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(yaml.safe_dump(doc, allow_unicode=True))
    return p


def refused(capsys, path, *args) -> str:
    """``analyze`` exits 2 with one line; returns what the line says was found."""
    assert main(["analyze", str(path), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("mobility: error: "), err
    assert "Traceback" not in err and "internal error" not in err
    return err


def found(line: str) -> str:
    return line.split(", found ", 1)[1]


@pytest.fixture
def scene(tmp_path):
    """``model/`` (the model's folder, with ``inside.stl``) and ``outside/``
    (a real mesh, ``secret.stl``, that must never be read or named)."""
    model, outside = tmp_path / "model", tmp_path / "outside"
    box_stl(model / "inside.stl")
    box_stl(outside / "secret.stl")
    return model, outside


# -- absolute paths ------------------------------------------------------------------

def test_an_absolute_path_is_refused_as_written_whether_it_exists_or_not(scene, capsys):
    model, outside = scene
    lines = {}
    for label, written in [("outside", str(outside / "secret.stl")), ("inside", str(model / "inside.stl")),
                           ("absent", str(outside / "nothing.stl"))]:
        f = mesh_model(model, written)
        line = refused(capsys, f)
        assert "m.yaml: bodies[1].shape.mesh: expected an STL or OBJ mesh file inside the model's folder" in line
        assert found(line) == f"{written!r} (an absolute path)"
        lines[label] = found(line).replace(written, "PATH")
    # the same words for a file that exists, one inside, and one that does not
    assert len(set(lines.values())) == 1, lines


@pytest.mark.parametrize("written", ["/etc/passwd.stl", f"/proc/{os.getpid()}/environ.stl", "file:///etc/x.stl",
                                     "~/x.stl", "C:\\x.stl", "\\\\server\\share\\x.obj"])
def test_absolute_forms_are_refused(scene, capsys, written):
    f = mesh_model(scene[0], written)
    assert found(refused(capsys, f)) == f"{written!r} (an absolute path)"


def test_an_absolute_path_exits_2_through_the_command_line(scene, tmp_path):
    model, outside = scene
    f = mesh_model(model, str(outside / "secret.stl"))
    r = subprocess.run([sys.executable, "-m", "mobility", "analyze", str(f)], capture_output=True, text=True,
                       cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert r.returncode == 2 and r.stdout == ""
    line, = r.stderr.strip().splitlines()
    assert found(line) == f"{str(outside / 'secret.stl')!r} (an absolute path)"


# -- '..' and symbolic links leaving the folder ---------------------------------------

@pytest.mark.parametrize("written", ["../outside/secret.stl", "../outside/nothing.stl", "sub/../../outside/secret.stl",
                                     "./../outside/secret.stl", "package://outside/secret.stl",
                                     "package://x/../../outside/secret.stl"])
def test_a_path_leaving_the_folder_is_refused_as_written(scene, capsys, written):
    model, outside = scene
    line = refused(capsys, mesh_model(model, written))
    assert found(line).startswith(f"{written!r} (")
    assert str(outside) not in found(line) and str(model) not in found(line)
    if not written.startswith("package://"):
        assert found(line) == f"{written!r} ('..' leaving the folder)"


def test_a_symbolic_link_pointing_out_is_refused_by_its_own_name(scene, capsys):
    model, outside = scene
    os.symlink(outside / "secret.stl", model / "link.stl")
    os.symlink(outside, model / "ldir")
    os.symlink("/dev/zero", model / "zero.stl")
    for written in ("link.stl", "ldir/secret.stl", "zero.stl"):
        line = refused(capsys, mesh_model(model, written))
        assert found(line) == f"{written!r} (a symbolic link leaving the folder)"
        assert "secret" not in found(line).replace(written, "") and "/dev/zero" not in line


def test_a_symbolic_link_inside_the_folder_is_followed(scene):
    model, _ = scene
    (model / "parts").mkdir()
    os.symlink(model / "inside.stl", model / "parts" / "alias.stl")
    shape = load_model(mesh_model(model, "parts/alias.stl")).bodies[1].shape
    assert np.allclose(shape.vertices.max(axis=0) - shape.vertices.min(axis=0), EXTENTS)


# -- what is read: a regular file within the mesh limit, without blocking -------------

def test_a_fifo_is_refused_without_blocking(scene, tmp_path):
    model, _ = scene
    os.mkfifo(model / "fifo.stl")
    f = mesh_model(model, "fifo.stl")
    r = subprocess.run([sys.executable, "-m", "mobility", "--time-limit", "0", "analyze", str(f)],
                       capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=60)
    assert r.returncode == 2, r.stderr
    line, = r.stderr.strip().splitlines()
    assert "bodies[1].shape.mesh: expected an STL or OBJ mesh file that is a regular file" in line
    assert found(line) == "'fifo.stl' (not a regular file (a device, FIFO or socket))"


def test_an_obj_material_library_is_never_opened(scene, tmp_path):
    """``mtllib`` names a FIFO (inside) or a file outside: the OBJ's triangles
    are read from its bytes alone, so nothing else is opened (a FIFO would block)."""
    model, outside = scene
    os.mkfifo(model / "m.mtl")
    os.mkfifo(outside / "o.mtl")
    tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"  # a tetrahedron
    (model / "a.obj").write_text("mtllib m.mtl\n" + tri)
    (model / "b.obj").write_text(f"mtllib {outside / 'o.mtl'}\n" + tri)
    for name in ("a.obj", "b.obj"):
        f = mesh_model(model, name, name=f"{name}.yaml")
        r = subprocess.run([sys.executable, "-m", "mobility", "--time-limit", "20", "analyze", str(f)],
                           capture_output=True, text=True, cwd=tmp_path,
                           env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=60)
        assert r.returncode == 0, r.stderr
    shape = load_model(model / "a.obj.yaml").bodies[1].shape
    assert shape.convex and len(shape.faces) == 4 and np.allclose(shape.vertices.max(axis=0), 1)


def test_folders_and_files_above_the_mesh_limit_are_refused_before_reading(scene, capsys):
    model, _ = scene
    (model / "dir.stl").mkdir()
    assert found(refused(capsys, mesh_model(model, "dir.stl"))) == "'dir.stl' (a folder)"
    big = model / "big.stl"
    with open(big, "wb") as fh:  # sparse: its size is known without reading it
        fh.write(b"solid x\n")
        fh.truncate(shapes.MESH_MAX_BYTES + 1)
    line = refused(capsys, mesh_model(model, {"path": "big.stl", "scale": 2}))
    assert f"bodies[1].shape.mesh.path: expected an STL or OBJ mesh file of at most {shapes.MESH_MAX_BYTES:,} bytes" in line
    assert found(line) == f"'big.stl' ({shapes.MESH_MAX_BYTES + 1:,} bytes)"


def test_unreadable_mesh_content_is_not_quoted(scene, capsys):
    model, _ = scene
    (model / "leak.obj").write_text("v MARK:x:0:0:MARK:/MARK:/bin/bash 0 0\nf 1 2 3\n")
    # the mesh is read when a contact is to be detected on it (MeshFile): one, without a point
    p = mesh_model(model, "leak.obj")
    doc = yaml.safe_load(p.read_text())
    doc["bodies"].append({"name": "ball", "shape": {"sphere": 1}})
    doc["contacts"] = [{"bodies": ["a", "ball"]}]
    p.write_text(yaml.safe_dump(doc))
    line = refused(capsys, p)
    assert "MARK" not in line and found(line) == "'leak.obj' (trimesh could not read it: ValueError)"


# -- accepted: inside, in a subfolder, on the search path ------------------------------

def test_a_mesh_in_a_subfolder_is_read(scene):
    model, _ = scene
    box_stl(model / "parts" / "deep" / "box.stl", extents=(1.0, 2.0, 4.0))
    for written in ("parts/deep/box.stl", "parts/../parts/deep/./box.stl", {"path": "parts/deep/box.stl", "scale": 0.5}):
        shape = load_model(mesh_model(model, written)).bodies[1].shape
        size = shape.vertices.max(axis=0) - shape.vertices.min(axis=0)
        s = written["scale"] if isinstance(written, dict) else 1.0
        assert np.allclose(size, np.array([1.0, 2.0, 4.0]) * s) and shape.convex and len(shape.faces) == 12


def test_package_paths_use_the_search_path_only_when_it_is_set(tmp_path, capsys, monkeypatch):
    model, share = tmp_path / "model", tmp_path / "share"
    box_stl(share / "pkg" / "meshes" / "c.stl")
    f = mesh_model(model, "package://pkg/meshes/c.stl")
    monkeypatch.delenv("MOBILITY_PACKAGE_PATH", raising=False)
    assert found(refused(capsys, f)) == "'package://pkg/meshes/c.stl' (not found; MOBILITY_PACKAGE_PATH is not set)"
    monkeypatch.setenv("MOBILITY_PACKAGE_PATH", str(share))
    shape = load_model(f).bodies[1].shape
    assert np.allclose(shape.vertices.max(axis=0) - shape.vertices.min(axis=0), EXTENTS)
    # the search path is a folder of packages, not a way out of them
    line = refused(capsys, mesh_model(model, "package://pkg/../../outside.stl"))
    assert "leaving the folder" in found(line)


# -- a model given as text: relative to the current folder, like includes --------------

def test_a_model_given_as_text_reads_meshes_from_the_current_folder(scene, tmp_path, monkeypatch):
    model, outside = scene
    text = mesh_model(tmp_path, "inside.stl", name="t.yaml").read_text()
    monkeypatch.chdir(model)
    shape = loads_model(text).bodies[1].shape
    assert np.allclose(shape.vertices.max(axis=0) - shape.vertices.min(axis=0), EXTENTS)
    # the same folder as a robot: include given in text
    (model / "r.urdf").write_text('<robot name="r"><link name="a"/><link name="b"/><joint name="j" '
                                  'type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>')
    assert [b.name for b in loads_model("robot: {file: r.urdf}\n").bodies] == ["a", "b"]
    for written, why in [("../outside/secret.stl", "('..' leaving the folder)"),
                         (str(outside / "secret.stl"), "(an absolute path)")]:
        with pytest.raises(InputError) as e:
            loads_model(mesh_model(tmp_path, written, name="t.yaml").read_text())
        assert str(e.value) == ("<string>: bodies[1].shape.mesh: expected an STL or OBJ mesh file inside the model's "
                                "folder (a relative path, no '..' leaving it; MOBILITY_PACKAGE_PATH for package:// "
                                f"folders outside it), found {written!r} {why}")
    # an explicit base folder replaces the current one
    monkeypatch.chdir(tmp_path)
    assert loads_model(text, base_dir=model).bodies[1].shape.convex


# -- meshes of an included URDF: relative paths in the generated document ------------

def test_an_included_urdfs_meshes_are_named_relative_to_the_yaml(tmp_path, capsys):
    box_stl(tmp_path / "robot" / "meshes" / "b.stl")
    (tmp_path / "robot" / "r.urdf").write_text(
        '<robot name="r"><link name="a"/><link name="b"><collision><geometry>'
        '<mesh filename="package://r/meshes/b.stl"/></geometry></collision></link><joint name="j" '
        'type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>')
    grasp = tmp_path / "grasp.yaml"
    grasp.write_text("robot: {file: robot/r.urdf}\n")
    doc = world_document(grasp)
    assert doc["bodies"][1]["shape"] == {"mesh": "robot/meshes/b.stl"}
    assert world_document(tmp_path / "robot" / "r.urdf")["bodies"][1]["shape"] == {"mesh": "meshes/b.stl"}
    for f in (grasp, tmp_path / "robot" / "r.urdf"):
        shape = load_model(f).bodies[1].shape
        assert np.allclose(shape.vertices.max(axis=0) - shape.vertices.min(axis=0), EXTENTS)
    # convert's output, next to its source, reads the same meshes
    out = tmp_path / "converted.yaml"
    assert main(["convert", str(grasp), "-o", str(out)]) == 0
    capsys.readouterr()
    assert str(tmp_path) not in out.read_text()
    assert load_model(out).bodies[1].shape == load_model(grasp).bodies[1].shape


def test_contacts_write_into_a_folder_without_the_meshes_is_refused(scene, tmp_path, capsys):
    model, _ = scene
    f = mesh_model(model, "inside.stl")
    (tmp_path / "elsewhere").mkdir()
    out = tmp_path / "elsewhere" / "x.yaml"
    assert main(["contacts", str(f), "--write", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--write" in err and "mesh 'inside.stl' outside" in err, err
    assert not out.exists()


# -- the fuzz suite's hostile mesh paths, each through the command line ---------------

@pytest.mark.parametrize("written", fuzzgen.MESH_PATHS, ids=lambda w: repr(w)[:40])
def test_every_fuzzed_mesh_path_is_refused_or_read_inside(tmp_path, capsys, written):
    model = tmp_path / "model"
    box_stl(model / "geo_cube.stl")
    box_stl(tmp_path / "geo_cube.stl")  # outside, next to the model's folder
    f = mesh_model(model, written)
    rc = main(["analyze", str(f)])
    out = capsys.readouterr()
    if written in ("./geo_cube.stl", "geo_cube.stl/", "package://nopkg/geo_cube.stl"):  # PATH inside the folder
        assert rc == 0, out.err
        return
    assert rc == 2, out.err
    line, = out.err.strip().splitlines()
    assert "bodies[1].shape.mesh" in line and str(tmp_path) not in found(line)
