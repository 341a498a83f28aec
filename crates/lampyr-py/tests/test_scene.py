"""Scenes from TOML and the main job through Python: the closed form, the built-in default scene,
errors by file, line and key, and the command line's report number for number."""

import json
import os

import numpy as np
import pytest

import lampyr
from conftest import SQUARE_OBJ

SQUARE_SCENE = """
[[surface]]
name = "panel"
mesh = "square.obj"
emit = { flux_lm = 1000 }

[[receiver]]
name = "floor"
kind = "grid"
centre_m = [0.5, 0.5, 0]
size_m = [2, 2]
cells = [2, 2]

[analysis]
self_interception = false
photometric_distance = false
c_step_deg = 90
gamma_step_deg = 30
"""

SMALL_SCENE = """
[[surface]]
name = "lamp"
generator = { kind = "spiral", preset = "23W", segments_around = 8 }
transform = { rotate_deg = [180, 0, 0], translate_m = [0, 0, 1.05] }
emit = { flux_lm = 1500 }
reflectance = 0.05
transmittance = 0.4

[[surface.part]]
object = "base"
reflectance = 0.2
transmittance = 0

[[receiver]]
name = "floor"
kind = "grid"
centre_m = [0, 0, 0]
size_m = [2, 2]
cells = [4, 3]

[[receiver]]
name = "sphere"
kind = "sphere"
centre_m = [0, 0, 1.05]
radius_m = 2
subdivisions = 1

[[point_source]]
name = "spot"
position_m = [1, 0, 2]
intensity_cd = 50

[analysis]
c_step_deg = 90
gamma_step_deg = 30
resolution = 48
rays_per_patch = 128
"""


def test_a_scene_file_gives_the_closed_form_illuminance_of_a_square(tmp_path):
    (tmp_path / "square.obj").write_text(SQUARE_OBJ)
    scene = lampyr.parse_scene(SQUARE_SCENE, path=tmp_path / "scene.toml")
    assert scene.surface_names == ["panel"] and scene.receiver_names == ["floor"]
    points, normals, areas = scene.receiver_points("floor")
    assert points == pytest.approx(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])) and areas == pytest.approx([1.0] * 4)
    report = scene.run()
    floor = report.receiver("floor")
    # Cell centres (0, 0), (1, 0), (0, 1), (1, 1) under a 1,000 lm square 1 m up.
    assert floor.illuminance_lx == pytest.approx([239.456, 84.354, 84.354, 39.583], rel=1e-3)
    assert floor.grid_shape == (2, 2) and floor.grid_lx.shape == (2, 2)
    assert floor.grid_lx[1, 0] == floor.illuminance_lx[2]
    u, v = floor.grid_uv_m
    assert list(u) == [-0.5, 0.5] and list(v) == [-0.5, 0.5]
    assert floor.flux_lm == pytest.approx(4.0 * floor.mean_lx, rel=1e-12)
    assert floor.uniformity == pytest.approx(floor.min_lx / floor.mean_lx)
    assert floor.utilisation == pytest.approx(floor.flux_lm / 1000.0)
    lamp = report.lamp
    assert lamp.flux_lm == pytest.approx(1000.0) and lamp.self_interception is None
    assert lamp.escaped_flux_lm == pytest.approx(1000.0)
    # A flat emitter: I = (M/π) A cos γ below it, and ∮ I dω = Φ.
    assert report.intensity.intensity_at(0.0, 0.0) == pytest.approx(1000.0 / np.pi, rel=1e-9)
    assert report.intensity_flux_lm == pytest.approx(1000.0, rel=0.05)
    d = report.to_dict()
    assert d["receivers"][0]["illuminance_lx"]["max"] == floor.max_lx and report.photometric_distance is None
    assert floor.requirement is None and d["receivers"][0]["requirement"] is None
    # A requirement, checked: the maintained mean (MF × Ē) and U0, with their margins.
    text = SQUARE_SCENE.replace('cells = [2, 2]', 'cells = [2, 2]\nrequirement = { maintained_lx = 50, uniformity = 0.9 }')
    assert text != SQUARE_SCENE
    checked = lampyr.parse_scene(text, path=tmp_path / "scene.toml").run().receiver("floor")
    req = checked.requirement
    assert req["maintained_lx"]["achieved"] == pytest.approx(floor.mean_lx) and req["maintained_lx"]["pass"]
    assert req["maintained_lx"]["margin"] == pytest.approx(floor.mean_lx - 50)
    assert req["uniformity"]["achieved"] == pytest.approx(floor.uniformity) and not req["uniformity"]["pass"]
    assert req["pass"] is False


def test_python_and_the_command_line_report_the_same_numbers(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.toml").write_text(SMALL_SCENE)
    cli("run", "scene.toml", "--out", "cli", cwd=tmp_path)
    report = lampyr.run("scene.toml", out="py")
    assert report.files == sorted(os.listdir("py"), key=report.files.index)
    assert "report.html" in report.files and "report.html" in os.listdir("cli")
    ours, theirs = report.to_dict(), json.loads((tmp_path / "cli" / "report.json").read_text())
    ours.pop("timings_s"), theirs.pop("timings_s")
    assert ours == theirs
    for name in ["lamp.ies", "lamp.ldt", "illuminance_floor.csv", "illuminance_sphere.csv"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    # The numbers are attributes too.
    lamp = report.lamp
    assert lamp.flux_lm == theirs["lamp"]["flux_lm"]
    assert lamp.self_interception == theirs["lamp"]["self_interception"]
    assert lamp.escape_efficiency == theirs["lamp"]["escape_efficiency"] > lamp.geometric_escape_efficiency
    assert lamp.interception.patches == theirs["lamp"]["patches"]
    for r, t in zip(report.receivers, theirs["receivers"]):
        assert (r.name, r.flux_lm, r.uniformity) == (t["name"], t["flux_lm"], t["uniformity"])
        assert [r.min_lx, r.mean_lx, r.max_lx] == [t["illuminance_lx"][k] for k in ("min", "mean", "max")]
    sphere = report.receiver("sphere")
    assert sphere.kind == "sphere" and sphere.grid_lx is None and len(sphere.mesh) == len(sphere.illuminance_lx)
    assert report.point_source_flux_lm == pytest.approx(200 * np.pi)
    assert report.photometric_distance.curves[0].distance_m.shape == (24,)


def test_the_default_scene_is_the_built_in_toml():
    scene = lampyr.default_scene()
    assert scene.source is None and scene.surface_names == ["lamp"] and scene.receiver_names == ["work-plane"]
    assert scene.analysis["c_step_deg"] == 15.0 and scene.analysis["illuminance_method"] == "auto"
    points, normals, areas = scene.receiver_points("work-plane")
    assert points.shape == (625, 3) and areas.sum() == pytest.approx(4.0)
    same = lampyr.parse_scene(lampyr.DEFAULT_SCENE_TOML)
    assert same.receiver_points("work-plane")[0] == pytest.approx(points, abs=1e-12)
    lamp, again = scene.surface_mesh("lamp"), same.surface_mesh("lamp")
    assert len(lamp) == len(again) > 10_000 and lamp.vertices == pytest.approx(again.vertices, abs=1e-9)
    emitting = scene.surface_emitting("lamp")
    assert emitting.sum() == len(lamp.select_objects(["tube"]))
    quick = scene.with_analysis(resolution=16, rays_per_patch=8, photometric_distance=False)
    assert quick.analysis["resolution"] == 16 and scene.analysis["resolution"] == 384
    assert quick.with_output(png=False).output["png"] is False
    assert scene.output["html"] is True and quick.with_output(html=False).output["html"] is False


def test_scene_errors_name_the_file_line_and_key(tmp_path):
    bad = SQUARE_SCENE.replace("flux_lm = 1000", "flux_lm = -3")
    with pytest.raises(lampyr.SceneError, match=r"scene\.toml:5: surface\[0\]\.emit\.flux_lm: must be positive") as e:
        lampyr.parse_scene(bad, path=tmp_path / "scene.toml")
    assert isinstance(e.value, ValueError)
    with pytest.raises(lampyr.SceneError, match=r"surface\[0\]\.mesh"):
        lampyr.parse_scene(SQUARE_SCENE, path=tmp_path / "scene.toml")  # no square.obj there
    with pytest.raises(lampyr.SceneError, match=r":2: .*colour"):
        lampyr.parse_scene("[[surface]]\ncolour = 1\n")
    with pytest.raises(lampyr.FileError, match="absent.toml"):
        lampyr.load_scene(tmp_path / "absent.toml")
    with pytest.raises(lampyr.ParameterError, match="c_step_deg must divide 360"):
        lampyr.default_scene().with_analysis(c_step_deg=7)
    with pytest.raises(lampyr.ParameterError, match="unknown illuminance_method \"radiosity\""):
        lampyr.default_scene().with_analysis(illuminance_method="radiosity")
    with pytest.raises(lampyr.ParameterError, match="no receiver named \"wall\""):
        lampyr.default_scene().receiver_points("wall")
    with pytest.raises(lampyr.ParameterError, match="scene must be a Scene"):
        lampyr.run(42)
