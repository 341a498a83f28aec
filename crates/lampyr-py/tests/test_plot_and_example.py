"""The matplotlib plots (when matplotlib is installed) and the paper's experiment as a script."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import lampyr

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "paper_experiment.py"


@pytest.fixture
def plt():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def test_polar_curves_are_in_cd_per_klm_with_nadir_at_zero():
    import lampyr.plot

    # A uniform source: I = Φ/4π, that is 1000/4π cd/klm whatever Φ, on both sides of both planes.
    curves = lampyr.plot.polar_curves(lampyr.IntensityDistribution.uniform(100.0), gamma_step=5.0)
    assert [c[0] for c in curves] == ["C0–C180", "C90–C270"]
    for _, theta, values in curves:
        assert theta[0] == pytest.approx(-math.pi) and theta[-1] == pytest.approx(math.pi) and len(theta) == 73
        assert values == pytest.approx(1000.0 / (4 * math.pi))
    # A cosine lobe towards C0: the C0 side (θ > 0) is bright, the C180 side dark.
    gamma = np.arange(0.0, 181.0, 5.0)
    c = np.array([0.0, 90.0, 180.0, 270.0])
    lobe = np.outer(np.maximum(np.cos(np.radians(c)), 0), np.sin(np.radians(gamma)))
    _, theta, values = lampyr.plot.polar_curves(lampyr.IntensityDistribution(c, gamma, lobe), flux_lm=1000.0)[0]
    assert values[np.argmin(abs(theta - math.pi / 2))] == pytest.approx(1.0)
    assert values[np.argmin(abs(theta + math.pi / 2))] == 0.0


def test_the_plots_draw_what_they_are_given(plt, tmp_path):
    import lampyr.plot

    d = lampyr.intensity_distribution(lampyr.rectangle(1.0, 1.0).flipped(), flux_lm=1000.0, c_step=30, gamma_step=10)
    ax = lampyr.plot.polar_intensity(d)
    lines = ax.get_lines()
    assert len(lines) == 2
    _, _, want = lampyr.plot.polar_curves(d)[0]
    assert lines[0].get_ydata() == pytest.approx(want)
    # The map of a grid receiver is its (ny, nx) array.
    scene = lampyr.parse_scene(
        '[[surface]]\nname = "p"\ngenerator = { kind = "rectangle", width_m = 1, height_m = 1 }\n'
        'transform = { rotate_deg = [180, 0, 0], translate_m = [0, 0, 1] }\nemit = { flux_lm = 1000 }\n'
        '[[receiver]]\nname = "floor"\nkind = "grid"\ncentre_m = [0, 0, 0]\nsize_m = [2, 1]\ncells = [4, 2]\n'
        "[analysis]\nself_interception = false\nintensity = false\n"
    )
    floor = scene.run().receiver("floor")
    ax = lampyr.plot.illuminance_map(floor)
    assert np.asarray(ax.collections[0].get_array()).reshape(2, 4) == pytest.approx(floor.grid_lx)
    # A wall facing −x: its grid's v points down (v = normal × u, u = +y), so the picture turns it
    # half a turn: up is +z, and +y (the grid's u) lies to the left.
    wall = lampyr.parse_scene(
        '[[surface]]\nname = "p"\ngenerator = { kind = "rectangle", width_m = 1, height_m = 1 }\n'
        'transform = { rotate_deg = [0, -90, 0], translate_m = [-1, 0, 2] }\nemit = { flux_lm = 1000 }\n'
        '[[receiver]]\nname = "wall"\nkind = "grid"\ncentre_m = [0, 0, 1]\nnormal = [-1, 0, 0]\n'
        "size_m = [2, 2]\ncells = [4, 3]\n[analysis]\nself_interception = false\nintensity = false\n"
    ).run().receiver("wall")
    view = wall.grid_view
    assert view["lx"] == pytest.approx(wall.grid_lx[::-1, ::-1])
    assert (view["x_label"], view["y_label"], view["x_reversed"], view["y_reversed"]) == ("y (m)", "z (m)", True, False)
    assert list(view["x_m"]) == pytest.approx([0.75, 0.25, -0.25, -0.75])
    assert view["y_m"][0] < view["y_m"][-1] and view["seen_from"] == "seen from the front, looking along +x"
    ax = lampyr.plot.illuminance_map(wall)
    assert ax.get_xlim()[0] > ax.get_xlim()[1] and ax.get_xlabel() == "y (m)"
    assert ax.get_title() == "wall: direct light only, seen from the front, looking along +x"
    # Python's grid and a scene file's grid receiver take the same default frame.
    for normal in [(0.95, 0.31, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.3, -0.4, 0.866)]:
        frame = lampyr.parse_scene(
            '[[surface]]\nname = "p"\ngenerator = { kind = "rectangle", width_m = 1, height_m = 1 }\n'
            'transform = { translate_m = [0, 0, 3] }\nemit = { flux_lm = 1 }\n'
            f'[[receiver]]\nname = "g"\nkind = "grid"\ncentre_m = [0, 0, 0]\nnormal = {list(normal)}\n'
            "size_m = [1, 1]\ncells = [1, 1]\n[analysis]\nself_interception = false\nintensity = false\n"
        ).run().receiver("g").grid_frame
        mine = lampyr.grid(normal=normal)
        assert mine.u_axis == pytest.approx(frame["u_axis"], abs=1e-12), normal
        assert mine.v_axis == pytest.approx(frame["v_axis"], abs=1e-12), normal
    with pytest.raises(ValueError, match="lux must be"):
        lampyr.plot.illuminance_map([0.0, 1.0], [0.0], np.zeros((2, 2)))
    sphere = lampyr.geodesic_sphere(1.0, 2)
    ax = lampyr.plot.mesh_values(sphere, sphere.centroids[:, 2], label="z, m")
    assert len(ax.collections[0].get_facecolors()) == len(sphere)
    with pytest.raises(ValueError, match="one value per triangle"):
        lampyr.plot.mesh_values(sphere, [1.0, 2.0])
    globe = lampyr.globe_lamp(base=False, segments_around=10)
    far = lampyr.photometric_distance(globe, flux_lm=100.0, directions=[(0, 0), (0, 90)], samples=4, resolution=32)
    ax = lampyr.plot.distance_curves(far)
    assert len(ax.get_lines()) == 2 + (far.distance_m is not None)
    ax.figure.savefig(tmp_path / "far.png")
    assert (tmp_path / "far.png").read_bytes()[:4] == b"\x89PNG"


def test_the_paper_experiment_runs_and_finds_the_paper_hemicube_low(tmp_path):
    out = subprocess.run(
        [sys.executable, str(EXAMPLE), "--quick", "--json", str(tmp_path / "r.json"), "--plot", str(tmp_path / "r.png")],
        capture_output=True, text=True, cwd=tmp_path, timeout=120,
    )
    assert out.returncode == 0, out.stderr
    numbers = json.loads((tmp_path / "r.json").read_text())
    lamp, methods = numbers["lamp"], numbers["methods"]
    assert lamp["flux_lm"] == 1500.0 and 0.2 < lamp["self_interception"] < 0.8
    assert lamp["escape_efficiency"] == pytest.approx(1.0 - lamp["self_interception"], abs=1e-12)
    exact = methods["exact"]["energy_lm"]
    # The plane sees less than what escapes the lamp; counting pixels is biased low, weighting
    # them by their delta form factors is right to the hemicube's resolution.
    assert 0.0 < exact < lamp["escaped_flux_lm"]
    assert methods["pixel-count"]["relative_error"] < -0.1
    assert abs(methods["hemicube"]["relative_error"]) < 0.08
    assert len(methods["exact"]["illuminance_lx"]) == 25
    assert "pixel-count" in out.stdout and "efficiency" in out.stdout
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "no plot" in out.stderr
    else:
        assert (tmp_path / "r.png").read_bytes()[:4] == b"\x89PNG"


def test_the_plots_take_the_colour_map_of_the_pictures(plt):
    import lampyr.plot
    from lampyr._lampyr import colour_map_table

    table = np.asarray(colour_map_table())
    assert table.shape == (256, 3) and table.dtype == np.uint8
    cmap = lampyr.plot.colormap()
    assert cmap.name == "lampyr" and cmap.N == 256
    # The ends and the middle are the pictures' colours; lightness rises along the map.
    for t in (0.0, 0.5, 1.0):
        assert np.round(np.asarray(cmap(t)[:3]) * 255) == pytest.approx(table[round(t * 255)])
    assert table[0].sum() < table[128].sum() < table[255].sum()
    # The maps use it unless told otherwise.
    ax = lampyr.plot.illuminance_map(np.arange(3.0), np.arange(2.0), np.arange(6.0).reshape(2, 3))
    assert ax.collections[0].get_cmap().name == "lampyr"
    ax = lampyr.plot.illuminance_map(np.arange(3.0), np.arange(2.0), np.arange(6.0).reshape(2, 3), cmap="magma")
    assert ax.collections[0].get_cmap().name == "magma"
