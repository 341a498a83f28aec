"""The parametric lamps through Python: presets, options, objects, and the command line's meshes."""

import json
import math

import numpy as np
import pytest

import lampyr


@pytest.mark.parametrize(
    "kind, emitter",
    [("spiral", "tube"), ("u-tube", "tube"), ("straight", "tube"), ("globe", "globe")],
)
def test_every_kind_meshes_with_its_emitter(kind, emitter):
    lamp = lampyr.Lamp(kind, segments_around=12)
    mesh = lamp.mesh()
    assert lamp.kind == kind and lamp.emitter_object == emitter
    assert emitter in mesh.objects
    # The discretised emitter is a little smaller than the exact shape (inscribed polygons).
    area = lampyr.object_area(mesh, emitter)
    assert 0.9 * lamp.emitter_area_m2 < area <= lamp.emitter_area_m2
    normals, centroids = mesh.normals, mesh.centroids
    assert normals.shape == centroids.shape == (len(mesh), 3)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    # Closed and outward: the divergence theorem gives a positive volume.
    volume = np.sum(mesh.triangle_areas * np.einsum("ij,ij->i", normals, centroids)) / 3.0
    assert volume > 0


def test_presets_and_their_defaults():
    assert lampyr.Lamp.presets("spiral") == ["15W", "20W", "23W"]
    assert "T8-36W" in lampyr.Lamp.presets("straight") and lampyr.Lamp.presets("globe") == []
    spiral = lampyr.Lamp("spiral")
    assert spiral.nominal_flux_lm == 1500.0 and spiral.parameters["coil_diameter_mm"] == pytest.approx(45.0)
    t8 = lampyr.Lamp("straight", "t8 36w")
    assert t8.parameters["tube_diameter_mm"] == pytest.approx(25.4) and t8.parameters["length_mm"] == pytest.approx(1200.0)
    assert t8.emitter_area_m2 == pytest.approx(math.pi * 0.0254 * 1.2)
    globe = lampyr.Lamp("globe", diameter_mm=80.0, base=False)
    assert globe.emitter_area_m2 == pytest.approx(math.pi * 0.08**2) and globe.parameters["base"] is None
    # A two-pin preset has no base unless asked for one.
    assert "base" not in lampyr.u_tube_lamp("1U-11W", segments_around=8).objects
    assert "base" in lampyr.u_tube_lamp("1U-11W", segments_around=8, base=True).objects
    single = lampyr.Lamp("spiral", "15W", winding="single", tube_diameter_mm=8.0)
    assert single.parameters["winding"] == "single" and single.parameters["tube_diameter_mm"] == 8.0
    rows = lampyr.Lamp("u-tube", limbs=4, layout="rows", segments_along=40)
    assert rows.parameters["layout"] == "rows" and rows.parameters["segments_along"] == 40


def test_options_are_checked_as_the_command_line_checks_them():
    with pytest.raises(lampyr.ParameterError, match="coil_diameter_mm does not apply to a globe lamp"):
        lampyr.Lamp("globe", coil_diameter_mm=40.0)
    with pytest.raises(lampyr.ParameterError, match="base does not apply to a straight lamp"):
        lampyr.Lamp("straight", base=False)
    with pytest.raises(lampyr.ParameterError, match=r"unknown spiral preset \"99W\" \(known: 15W, 20W, 23W\)"):
        lampyr.Lamp("spiral", "99W")
    with pytest.raises(lampyr.ParameterError, match="the globe has no presets"):
        lampyr.Lamp("globe", "60mm")
    with pytest.raises(lampyr.ParameterError, match="unknown lamp kind \"candle\""):
        lampyr.Lamp("candle")
    with pytest.raises(lampyr.ParameterError, match="winding must be"):
        lampyr.Lamp("spiral", winding="triple")
    with pytest.raises(lampyr.ParameterError, match="segments_around must be between 3 and 1024"):
        lampyr.Lamp("spiral", segments_around=2)
    with pytest.raises(lampyr.ParameterError, match="not both"):
        lampyr.Lamp("spiral", tube_diameter_mm=10.0, t_number=4.0)
    with pytest.raises(TypeError):
        lampyr.Lamp("spiral", colour="white")


@pytest.mark.parametrize(
    "args, kind, options",
    [
        (["spiral", "--preset", "20W", "--segments-around", "10", "--no-base"], "spiral", {"preset": "20W", "segments_around": 10, "base": False}),
        (["u-tube", "--limbs", "4", "--layout", "rows", "--t-number", "3"], "u-tube", {"limbs": 4, "layout": "rows", "t_number": 3.0}),
        (["straight", "--preset", "T5-14W", "--edge-length-mm", "20"], "straight", {"preset": "T5-14W", "edge_length_mm": 20.0}),
        (["globe", "--diameter-mm", "70", "--base-gap-mm", "2"], "globe", {"diameter_mm": 70.0, "base_gap_mm": 2.0}),
    ],
)
def test_python_and_the_command_line_make_the_same_lamp(cli, tmp_path, args, kind, options):
    summary = json.loads(cli("lamp", *args, "-o", tmp_path / "lamp.obj", "--json"))
    preset = options.pop("preset", None)
    lamp = lampyr.Lamp(kind, preset, **options)
    mesh = lamp.mesh()
    assert len(mesh) == summary["triangles"] and len(mesh.vertices) == summary["vertices"]
    assert lamp.emitter_area_m2 == summary["emitter_area_exact_m2"]
    assert lampyr.object_area(mesh, lamp.emitter_object) == pytest.approx(summary["emitter_area_m2"], rel=1e-12)
    assert mesh.objects == summary["objects"] and mesh.materials == summary["materials"]
    written = lampyr.Mesh.load(tmp_path / "lamp.obj")
    assert written.vertices == pytest.approx(mesh.vertices, abs=1e-9)
    assert np.array_equal(written.triangles, mesh.triangles)
