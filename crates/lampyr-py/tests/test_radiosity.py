"""Interreflection through the Python API: a small room from `lampyr room --print-scene`, solved
in Python and by the command line on the same scene file."""

import json

import numpy as np
import pytest

import lampyr

SMALL = ["--size", "2", "2", "2", "--segments-around", "4", "--resolution", "32", "--patch-size", "0.5"]


@pytest.fixture
def room_scene(cli, tmp_path):
    path = tmp_path / "room.toml"
    path.write_text(cli("room", "--print-scene", *SMALL))
    return path


def test_a_room_balances_and_its_walls_light_the_work_plane(room_scene):
    report = lampyr.run(room_scene)
    energy = report.energy
    emitted = energy["emitted_lm"]
    assert emitted == pytest.approx(1500.0, rel=1e-9)
    assert abs(energy["balance_relative_error"]) < 1e-6
    assert emitted == pytest.approx(energy["absorbed_lm"] + energy["escaped_lm"] + energy["unshot_lm"], rel=1e-9)
    assert energy["escaped_lm"] < 1e-5 * emitted  # a closed room
    assert report.radiosity["converged"] and report.radiosity["residual"] <= 1e-4
    wp = report.receiver("work-plane")
    direct = wp.direct_lx
    assert direct.shape == wp.illuminance_lx.shape
    assert np.all(wp.illuminance_lx > direct)
    assert wp.mean_lx > 1.2 * wp.direct_mean_lx
    names, b, area = report.patch_radiosity()
    assert len(names) == b.shape[0] == area.shape[0]
    walls = np.array([n == "walls" for n in names])
    # Each opaque surface's radiosity is ρ times its illuminance: the walls' mean B over their
    # mean illuminance is their reflectance.
    wall_energy = next(s for s in energy["surfaces"] if s["name"] == "walls")
    assert np.sum(b[walls] * area[walls]) == pytest.approx(0.5 * wall_energy["received_lm"], rel=1e-9)


def test_python_and_the_command_line_give_the_same_room(cli, room_scene, tmp_path):
    cli("run", room_scene, "--out", tmp_path / "cli")
    from_cli = json.loads((tmp_path / "cli" / "report.json").read_text())
    report = lampyr.run(room_scene).to_dict()
    assert report["energy"] == from_cli["energy"]
    for a, b in zip(report["receivers"], from_cli["receivers"]):
        assert a == b
    ra, rb = dict(report["radiosity"]), dict(from_cli["radiosity"])
    for key in ("form_factor_s", "solve_s"):
        ra.pop(key), rb.pop(key)
    assert ra == rb


def test_a_room_without_radiosity_has_no_energy(tmp_path, cli):
    text = cli("room", "--print-scene", *SMALL)
    text = text[: text.index("[radiosity]")]
    report = lampyr.parse_scene(text, tmp_path / "plain.toml").run()
    assert report.energy is None and report.radiosity is None and report.patch_radiosity() is None
    assert report.receiver("work-plane").direct_lx is None


def test_the_maintained_illuminance_is_the_maintenance_factor_times_the_new(room_scene):
    report = lampyr.load_scene(room_scene).with_analysis(maintenance_factor=0.8).run()
    wp = report.to_dict()["receivers"][0]
    assert wp["maintained"]["maintenance_factor"] == 0.8
    assert wp["maintained"]["illuminance_lx"]["mean"] == pytest.approx(0.8 * wp["illuminance_lx"]["mean"], rel=1e-12)
    with pytest.raises(lampyr.ParameterError, match="maintenance_factor"):
        lampyr.load_scene(room_scene).with_analysis(maintenance_factor=1.5)
