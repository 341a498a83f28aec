"""Meshes as numpy arrays, files, and errors as exception classes."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import lampyr

DATA = Path(__file__).resolve().parents[2] / "lampyr" / "tests" / "data" / "assimp"


def test_arrays_round_trip_and_units(tmp_path):
    p = tmp_path / "two.obj"
    p.write_text("o first\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\no second\nv 0 0 1\nv 2 0 1\nv 0 2 1\nf 5 6 7\n")
    m = lampyr.Mesh.load(p)
    assert len(m) == 3 and m.area == pytest.approx(3.0)
    assert m.objects == ["first", "second"]
    assert m.vertices.shape == (7, 3) and m.vertices.dtype == np.float64
    assert m.triangles.shape == (3, 3) and m.triangles.dtype == np.uint32
    assert list(m.triangle_objects) == [0, 0, 1]
    mm = lampyr.Mesh.load(p, unit="mm")
    assert mm.area == pytest.approx(3e-6)
    assert m.select_objects(["second"]).area == pytest.approx(2.0)
    out = tmp_path / "copy.ply"
    m.save(out)
    again = lampyr.Mesh.load(out)
    assert again.area == pytest.approx(3.0, rel=1e-6)


def test_real_files_load():
    m = lampyr.Mesh.load(DATA / "3ds" / "test1.3ds")
    assert len(m) > 0 and len(m.objects) == 9


def test_mesh_errors_are_value_errors_and_name_the_line(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(lampyr.MeshError, match=r"bad\.obj:4") as e:
        lampyr.Mesh.load(bad)
    assert isinstance(e.value, ValueError) and isinstance(e.value, lampyr.LampyrError)


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        lampyr.Mesh.load(tmp_path / "absent.stl")


def test_bad_parameters_and_arrays():
    sq = lampyr.rectangle(1.0, 1.0)
    with pytest.raises(lampyr.ParameterError, match="unknown form-factor method"):
        lampyr.view_factor(sq, sq, method="radiance")
    with pytest.raises(ValueError):
        lampyr.Mesh(np.zeros((3, 3)), np.array([[0, 1, 5]]))
    with pytest.raises(lampyr.MeshError, match="not finite"):
        lampyr.Mesh(np.array([[0, 0, 0], [1, 0, 0], [np.nan, 1, 0]]), np.array([[0, 1, 2]]))
    with pytest.raises(lampyr.ParameterError):
        lampyr.rectangle(-1.0, 1.0)


@pytest.mark.skipif(not os.environ.get("LAMPYR_CLI"), reason="set LAMPYR_CLI to the lampyr binary")
def test_python_and_command_line_give_identical_numbers(tmp_path):
    a = tmp_path / "a.obj"
    b = tmp_path / "b.obj"
    a.write_text("v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\nf 1 2 3 4\n")
    b.write_text("v -0.3 -0.5 1\nv 0.7 -0.5 1.2\nv 0.7 0.5 1.2\nv -0.3 0.5 1\nf 4 3 2 1\n")
    for method in ["analytic", "hemicube", "hemisphere"]:
        out = subprocess.run(
            [os.environ["LAMPYR_CLI"], "view-factor", str(a), str(b), "--method", method, "--json"],
            check=True,
            capture_output=True,
            text=True,
        )
        cli = json.loads(out.stdout)["view_factor"]
        py = lampyr.view_factor(lampyr.Mesh.load(a), lampyr.Mesh.load(b), method=method)
        assert py == cli, method


def test_meshes_take_array_likes_and_are_placed_as_scene_files_place_them():
    m = lampyr.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], name="tri")
    assert m.area == pytest.approx(0.5) and m.normals == pytest.approx(np.array([[0.0, 0.0, 1.0]]))
    again = lampyr.Mesh(m.vertices, m.triangles)  # uint32 triangles
    assert np.array_equal(again.triangles, m.triangles)
    # Scale 2, 90° about z, then up 1 m: (1, 0, 0) → (0, 2, 1).
    moved = m.transformed(scale=2.0, rotate_deg=(0.0, 0.0, 90.0), translate_m=(0.0, 0.0, 1.0))
    assert moved.vertices[1] == pytest.approx([0.0, 2.0, 1.0]) and moved.area == pytest.approx(2.0)
    both = m.merged([moved])
    assert len(both) == 2 and both.area == pytest.approx(2.5) and both.name == "tri"
    assert both.centroids[0] == pytest.approx([1 / 3, 1 / 3, 0.0])
    assert both.triangle_areas == pytest.approx([0.5, 2.0])
    with pytest.raises(lampyr.MeshError, match="triangles must be integers"):
        lampyr.Mesh(m.vertices, [[0.0, 1.5, 2.0]])
    with pytest.raises(lampyr.MeshError, match=r"must be \(N, 3\) and \(M, 3\) arrays, got shapes \[3, 3\] and \[3\]"):
        lampyr.Mesh(m.vertices, [0, 1, 2])
    with pytest.raises(lampyr.ParameterError, match="scale must be positive"):
        m.transformed(scale=0.0)


def test_every_error_kind_has_its_class():
    kinds = {
        lampyr.MeshError: ValueError,
        lampyr.ParameterError: ValueError,
        lampyr.PhotometryError: ValueError,
        lampyr.SceneError: ValueError,
        lampyr.FileError: OSError,
        lampyr.SolverError: RuntimeError,
        lampyr.InternalError: RuntimeError,
    }
    for cls, builtin in kinds.items():
        assert issubclass(cls, lampyr.LampyrError) and issubclass(cls, builtin), cls
    assert len({*kinds}) == 7


def test_the_stubs_list_what_the_native_module_has():
    import ast

    stub = Path(lampyr.__file__).with_name("_lampyr.pyi")
    tree = ast.parse(stub.read_text())
    stubbed = {n.name: n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    native = {n for n in dir(lampyr._lampyr) if not n.startswith("_")} - {"DEFAULT_SCENE_TOML"}
    assert native == set(stubbed), (native ^ set(stubbed))
    for name, node in stubbed.items():
        if isinstance(node, ast.ClassDef):
            members = {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
            members |= {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
            public = {m for m in dir(getattr(lampyr, name)) if not m.startswith("_")}
            assert members - {"__init__", "__len__"} == public, (name, members ^ public)
    assert (stub.parent / "py.typed").exists()
