"""Light from lamps through the Python API: the closed-form values of the Rust tests, point sources,
blockers, self-interception, intensity and photometric distance, and the command line's numbers."""

import json
import math

import numpy as np
import pytest

import lampyr
from conftest import SQUARE_LUX, SQUARE_POINTS, square_emitter


@pytest.mark.parametrize("cells", [1, 4])
@pytest.mark.parametrize("method", ["auto", "focused", "analytic"])
def test_a_square_emitter_gives_the_closed_form_values(cells, method):
    e = lampyr.illuminance(SQUARE_POINTS, [0.0, 0.0, 1.0], square_emitter(cells), flux_lm=1000.0, method=method)
    assert e.shape == (3,) and e.dtype == np.float64
    assert e == pytest.approx(SQUARE_LUX, rel=1e-3)


def test_sampling_methods_and_emission_by_exitance_and_luminance():
    square = square_emitter(2)
    up = np.tile([0.0, 0.0, 1.0], (3, 1))
    exact = lampyr.illuminance(SQUARE_POINTS, up, square, flux_lm=1000.0)
    assert lampyr.illuminance(SQUARE_POINTS, up, square, exitance=1000.0) == pytest.approx(exact, rel=1e-12)
    per_triangle = np.full(len(square), 1000.0)
    assert lampyr.illuminance(SQUARE_POINTS, up, square, exitance=per_triangle) == pytest.approx(exact, rel=1e-12)
    assert lampyr.illuminance(SQUARE_POINTS, up, square, luminance=1000.0 / math.pi) == pytest.approx(exact, rel=1e-12)
    for method in ["hemicube", "cubic-tetrahedron", "hemisphere"]:
        got = lampyr.illuminance(SQUARE_POINTS, up, square, flux_lm=1000.0, method=method, resolution=256)
        assert got == pytest.approx(exact, rel=1e-2), method
    # Seen from below its plane (the back), the square gives nothing.
    assert lampyr.illuminance([0.0, 0.0, 2.0], [0.0, 0.0, -1.0], square, flux_lm=1000.0)[0] == 0.0


def test_a_blocker_shades_one_point_only():
    square = square_emitter()
    shade = lampyr.rectangle(0.2, 0.2).transformed(translate_m=(0.0, 0.0, 0.5))
    free = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1000.0)
    shaded = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1000.0, blockers=[shade])
    exact = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1000.0, blockers=[shade], method="analytic")
    assert shaded[0] < 0.9 * free[0]
    assert shaded[2] == pytest.approx(free[2], rel=1e-6)
    assert shaded == pytest.approx(exact, rel=1e-3)
    tight = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1000.0, blockers=[shade], tolerance=1e-9)
    assert tight == pytest.approx(exact, rel=1e-9)


def test_the_focused_view_estimates_its_error_within_the_tolerance():
    square = square_emitter(4)
    shade = lampyr.rectangle(0.3, 0.2).transformed(translate_m=(0.1, 0.05, 0.5))
    kwargs = dict(flux_lm=1000.0, blockers=[shade])
    exact = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, method="analytic", **kwargs)
    for tolerance in [1e-2, 1e-3]:
        e, err = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, tolerance=tolerance, with_error=True, **kwargs)
        assert err.shape == e.shape and np.all(err >= 0)
        assert np.all(err <= tolerance * e * (1 + 1e-9))
        assert np.all(err + 1e-12 * e >= np.abs(e - exact) / 2)
    # The exact method reports no error; a sampling method none at all.
    e, err = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, method="analytic", with_error=True, **kwargs)
    assert np.all(err == 0)
    _, none = lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, method="hemicube", with_error=True, **kwargs)
    assert none is None
    for bad in [0.0, 0.6, -1e-3, float("nan")]:
        with pytest.raises(lampyr.ParameterError, match="tolerance"):
            lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, tolerance=bad, **kwargs)
    with pytest.raises(lampyr.ParameterError, match="tolerance"):
        lampyr.default_scene().with_analysis(tolerance=0.0)
    assert lampyr.default_scene().with_analysis(tolerance=3e-3).analysis["tolerance"] == 3e-3


def test_point_sources_follow_the_inverse_square_and_cosine_laws():
    source = lampyr.PointSource([0.0, 0.0, 2.0], intensity_cd=100.0)
    assert source.flux_lm == pytest.approx(400.0 * math.pi, rel=1e-12)
    pts = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    e = lampyr.illuminance(pts, [0.0, 0.0, 1.0], point_sources=[source])
    # E = I cos θ / d²: 100/4 below it; at (2, 0, 0), d² = 8 and cos θ = 2/√8.
    assert e == pytest.approx([25.0, 100.0 * (2 / math.sqrt(8)) / 8], rel=1e-12)
    plate = lampyr.rectangle(0.2, 0.2).transformed(translate_m=(1.0, 0.0, 1.0))
    shaded = lampyr.illuminance(pts, [0.0, 0.0, 1.0], point_sources=[source], blockers=[plate])
    assert shaded[0] == pytest.approx(25.0, rel=1e-12) and shaded[1] == 0.0
    # Rescaled to a flux: I = Φ / 4π.
    assert lampyr.PointSource([0, 0, 2], flux_lm=1000.0).distribution.values[0, 0] == pytest.approx(1000 / (4 * math.pi))


def test_a_point_source_of_a_photometric_file_is_turned(tmp_path):
    # I = 100 (1 + cos γ) cd below the horizon, nothing above, in an IES file.
    gamma = np.arange(0.0, 181.0, 5.0)
    values = np.where(gamma <= 90, 100.0 * (1 + np.cos(np.radians(gamma))), 0.0)[None, :]
    down = lampyr.IntensityDistribution([0.0], gamma, values, symmetry="rotational")
    lampyr.IesFile(down).write(tmp_path / "down.ies")
    source = lampyr.PointSource([0.0, 0.0, 3.0], photometry=tmp_path / "down.ies")
    assert lampyr.illuminance([0.0, 0.0, 0.0], [0, 0, 1], point_sources=[source])[0] == pytest.approx(200.0 / 9.0)
    # Turned 90° about y the nadir points along −x: a wall at x = −3 facing +x gets 200/9 lx.
    turned = lampyr.PointSource([0.0, 0.0, 0.0], photometry=tmp_path / "down.ies", rotate_deg=[0, 90, 0])
    e = lampyr.illuminance([[-3.0, 0.0, 0.0], [0.0, 0.0, -3.0]], [[1, 0, 0], [0, 0, 1]], point_sources=[turned])
    assert e[0] == pytest.approx(200.0 / 9.0, rel=1e-9) and e[1] == pytest.approx(100.0 / 9.0, rel=1e-6)
    assert np.allclose(turned.rotation @ [0, 0, -1], [-1, 0, 0], atol=1e-12)


def test_a_globe_has_no_self_interception_and_an_even_intensity():
    globe = lampyr.globe_lamp(base=False, segments_around=40)
    si = lampyr.self_interception(globe, flux_lm=1000.0, rays_per_patch=64)
    assert abs(si.self_interception) < 1e-12
    assert si.escape_efficiency == pytest.approx(1.0, abs=1e-12)
    assert si.escaped_flux_lm == pytest.approx(1000.0, rel=1e-12)
    assert si.patch_self_interception.shape == (si.patches,) and si.patch_area_m2.sum() == pytest.approx(globe.area)
    d = lampyr.intensity_distribution(globe, flux_lm=1000.0, c_step=30.0, gamma_step=15.0, resolution=64)
    assert d.values.shape == (12, 13)
    assert d.values == pytest.approx(1000.0 / (4 * math.pi), rel=5e-3)
    assert d.total_flux_lm == pytest.approx(1000.0, rel=2e-3)


def test_a_spiral_shadows_itself_and_a_reflecting_tube_lets_more_out():
    spiral = lampyr.spiral_lamp("23W", segments_around=8, base=False)
    black = lampyr.self_interception(spiral, flux_lm=1500.0, rays_per_patch=128)
    assert 0.2 < black.self_interception < 0.8
    assert black.geometric_escape_efficiency == pytest.approx(1.0 - black.self_interception, abs=1e-12)
    assert black.escape_efficiency == pytest.approx(black.geometric_escape_efficiency, abs=1e-12)
    assert black.iterations == 0 and black.emitted_flux_lm == pytest.approx(1500.0, rel=1e-9)
    si = black.triangle_self_interception
    assert si.shape == (len(spiral),) and np.all((si >= 0) & (si <= 1))
    assert np.array_equal(si, black.patch_self_interception[black.patch_of_triangle])
    # Flux-weighted: S = Σ Φ_p S_p / Φ with uniform exitance on the tube.
    tube = spiral.select_objects(["tube"])
    emitting = np.isin(spiral.triangle_objects, [spiral.objects.index("tube")])
    weights = spiral.triangle_areas * emitting
    per_patch = np.bincount(black.patch_of_triangle, weights=weights, minlength=black.patches)
    assert np.dot(per_patch, black.patch_self_interception) / tube.area == pytest.approx(black.self_interception)
    shiny = lampyr.self_interception(spiral, flux_lm=1500.0, reflectance=0.3, transmittance=0.5, rays_per_patch=128)
    assert shiny.self_interception == pytest.approx(black.self_interception, rel=1e-12)
    assert black.escape_efficiency < shiny.escape_efficiency < 1.0
    assert shiny.iterations > 0 and shiny.residual <= 1e-12
    # Energy balance: what does not escape is absorbed.
    assert shiny.absorbed_flux_lm == pytest.approx(1500.0 - shiny.escaped_flux_lm, rel=1e-12)


def test_the_far_field_carries_what_escapes_and_the_near_field_meets_it():
    spiral = lampyr.spiral_lamp("23W", segments_around=8, base=False)
    si = lampyr.self_interception(spiral, flux_lm=1500.0, rays_per_patch=512)
    d = lampyr.intensity_distribution(spiral, flux_lm=1500.0, c_step=30.0, gamma_step=10.0, resolution=64)
    assert d.total_flux_lm == pytest.approx(si.escaped_flux_lm, rel=0.02)
    far = lampyr.photometric_distance(spiral, flux_lm=1500.0, directions=[(0.0, 90.0)], samples=8, resolution=64)
    curve = far.curves[0]
    assert curve.distance_m.shape == curve.near_field_lx.shape == curve.far_field_lx.shape == (8,)
    assert curve.far_field_lx == pytest.approx(curve.intensity_cd / curve.distance_m**2, rel=1e-12)
    # Far away the lamp is a point source.
    assert curve.near_field_lx[-1] == pytest.approx(curve.far_field_lx[-1], rel=0.01)
    assert far.distance_m == curve.photometric_distance_m and far.distance_m is not None
    assert curve.distance_m[0] <= far.distance_m <= curve.distance_m[-1]


def test_bad_input_names_what_is_wrong():
    square = square_emitter()
    with pytest.raises(lampyr.ParameterError, match=r"needs flux_lm \(lm\), exitance \(lm/m²\) or luminance"):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square)
    with pytest.raises(lampyr.ParameterError, match="not several"):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1.0, luminance=1.0)
    with pytest.raises(lampyr.ParameterError, match=r"points must be an \(N, 3\) array, got shape \[3, 2\]"):
        lampyr.illuminance(np.zeros((3, 2)), [0, 0, 1], square, flux_lm=1.0)
    with pytest.raises(lampyr.ParameterError, match="same length, got 3 and 2"):
        lampyr.illuminance(SQUARE_POINTS, np.tile([0, 0, 1], (2, 1)), square, flux_lm=1.0)
    with pytest.raises(lampyr.ParameterError, match=r"normals\[1\] is zero"):
        lampyr.illuminance(SQUARE_POINTS, [[0, 0, 1], [0, 0, 0], [0, 0, 1]], square, flux_lm=1.0)
    with pytest.raises(lampyr.ParameterError, match=r"points\[0\] is not finite"):
        lampyr.illuminance([[np.nan, 0, 0]], [0, 0, 1], square, flux_lm=1.0)
    with pytest.raises(lampyr.ParameterError, match="unknown illuminance method \"pixel-count\""):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1.0, method="pixel-count")
    with pytest.raises(lampyr.ParameterError, match="resolution must be between 8 and 2048, got 4"):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1.0, resolution=4)
    with pytest.raises(lampyr.ParameterError, match="flux_lm: the flux must be positive"):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=-5.0)
    with pytest.raises(lampyr.ParameterError, match="exitance must hold 2 values"):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, exitance=[1.0, 2.0, 3.0])
    with pytest.raises(lampyr.ParameterError, match="no object \"glass\""):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], square, flux_lm=1.0, emit_objects=["glass"])
    with pytest.raises(lampyr.ParameterError, match="reflectance 0.7 and transmittance 0.6"):
        lampyr.self_interception(square, reflectance=0.7, transmittance=0.6, rays_per_patch=8)
    with pytest.raises(lampyr.ParameterError, match="the C step 7° must divide 360°"):
        lampyr.intensity_distribution(square, flux_lm=1.0, c_step=7.0)
    with pytest.raises(lampyr.ParameterError, match="give one of intensity_cd, distribution and photometry"):
        lampyr.PointSource([0, 0, 0], 1.0, distribution=lampyr.IntensityDistribution.uniform(1.0))
    with pytest.raises(lampyr.PhotometryError, match=r"lamp.txt: expected an .ies \(IES LM-63\), .ldt \(EULUMDAT\) or .TM25RAY \(IES TM-25\) file"):
        lampyr.PointSource([0, 0, 0], photometry="lamp.txt")
    with pytest.raises(TypeError):
        lampyr.illuminance(SQUARE_POINTS, [0, 0, 1], "square.obj", flux_lm=1.0)


def test_a_radiosity_solve_that_does_not_converge_is_a_solver_error():
    spiral = lampyr.spiral_lamp("23W", segments_around=6, base=False)
    with pytest.raises(lampyr.SolverError, match="did not reach") as e:
        lampyr.self_interception(spiral, reflectance=0.5, rays_per_patch=16, max_iterations=2)
    assert isinstance(e.value, RuntimeError) and isinstance(e.value, lampyr.LampyrError)


def points_file(path, pts, nrm):
    """Writes points and normals as `lampyr illuminance --points` reads them, digits exact."""
    lines = [" ".join(repr(float(v)) for v in (*p, *n)) for p, n in zip(pts, nrm)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_python_and_the_command_line_give_identical_illuminance(cli, tmp_path):
    cli("lamp", "spiral", "--preset", "23W", "--segments-around", "8", "-o", tmp_path / "spiral.ply")
    lamp = lampyr.Mesh.load(tmp_path / "spiral.ply")
    # Points round the lamp, facing it.
    angles = np.linspace(0.0, 2 * math.pi, 7, endpoint=False)
    pts = np.stack([0.3 * np.cos(angles), 0.3 * np.sin(angles), np.full(7, 0.06)], axis=1)
    nrm = -pts * [1, 1, 0]
    points = points_file(tmp_path / "points.txt", pts, nrm)
    for extra, kwargs in [([], {}), (["--method", "hemicube", "--resolution", "64"], {"method": "hemicube", "resolution": 64})]:
        out = cli("illuminance", tmp_path / "spiral.ply", "--flux", "1500", "--points", points, "--json", *extra)
        got = lampyr.illuminance(pts, nrm, lamp, flux_lm=1500.0, **kwargs)
        assert got.min() > 0 and list(got) == json.loads(out)["illuminance_lx"], extra


def test_python_and_the_command_line_agree_on_a_reflecting_emitter(cli, tmp_path):
    # An open box lit inside (a cup): part of its light falls back on it and is reflected.
    cup = lampyr.box_mesh((0.2, 0.2, 0.2), (2, 2, 2), inward=True)
    keep = cup.centroids[:, 2] < 0.099
    cup = lampyr.Mesh(cup.vertices, cup.triangles[keep], name="cup")
    cup.save(tmp_path / "cup.obj")
    cup = lampyr.Mesh.load(tmp_path / "cup.obj")
    pts = np.array([[0.0, 0.0, 0.5], [0.3, 0.1, 0.4]])
    nrm = np.array([[0.0, 0.0, -1.0], [-0.3, -0.1, -0.3]])
    points = points_file(tmp_path / "points.txt", pts, nrm)
    black = lampyr.illuminance(pts, nrm, cup, flux_lm=100.0)
    out = cli("illuminance", tmp_path / "cup.obj", "--flux", "100", "--points", points, "--json",
              "--reflectance", "0.6", "--transmittance", "0.1")
    got = lampyr.illuminance(pts, nrm, cup, flux_lm=100.0, reflectance=0.6, transmittance=0.1)
    assert list(got) == json.loads(out)["illuminance_lx"]
    assert np.all(got > 1.2 * black)
    # The solved exitance passed back in gives the same light without solving again.
    solved = lampyr.self_interception(cup, flux_lm=100.0, reflectance=0.6, transmittance=0.1)
    assert lampyr.illuminance(pts, nrm, cup, exitance=solved.exitance) == pytest.approx(got, rel=1e-12)
