"""Intensity distributions as numpy arrays, and IES LM-63 and EULUMDAT files written and read back."""

import math

import numpy as np
import pytest

import lampyr


def downlight():
    """I = 1000 cd (1 + cos γ)(1 + ½ cos C) below the horizon, nothing above, every 15° in C."""
    c = np.arange(0.0, 360.0, 15.0)
    gamma = np.arange(0.0, 181.0, 5.0)
    cc, gg = np.meshgrid(c, gamma, indexing="ij")
    values = np.where(gg <= 90, 1000.0 * (1 + np.cos(np.radians(gg))) * (1 + 0.5 * np.cos(np.radians(cc))), 0.0)
    return lampyr.IntensityDistribution(c, gamma, values)


def test_a_distribution_holds_its_grid_and_interpolates():
    d = downlight()
    assert d.symmetry == "none" and d.values.shape == (24, 37)
    assert d.c_angles[1] == 15.0 and d.gamma_angles[-1] == 180.0
    assert d.intensity_at(0.0, 0.0) == pytest.approx(3000.0)
    assert d.intensity_at(180.0, 90.0) == pytest.approx(500.0) and d.intensity_at(180.0, 95.0) == 0.0
    # Bilinear between nodes: half-way between C 0° and 15° at γ 0°.
    assert d.intensity_at(7.5, 0.0) == pytest.approx(1000.0 * 2 * (1 + 0.25 * (1 + math.cos(math.radians(15)))))
    grid = d.intensity_at(np.array([[0.0], [15.0]]), np.array([0.0, 10.0]))
    assert grid.shape == (2, 2) and grid[1, 0] == pytest.approx(d.values[1, 0])
    dirs = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert d.intensity(dirs) == pytest.approx([3000.0, 1500.0, 0.0], abs=1e-9)
    # Linear from γ 90° to 95°, the intensity leaks a little upwards.
    assert d.downward_fraction == pytest.approx(d.zonal_flux(0.0, 90.0) / d.total_flux_lm)
    assert d.upward_fraction == pytest.approx(1.0 - d.downward_fraction) and 0.0 < d.upward_fraction < 0.05
    zones = d.zonal_fluxes(30.0)
    assert len(zones) == 6 and sum(z[2] for z in zones) == pytest.approx(d.total_flux_lm)


def test_the_flux_of_simple_distributions_is_exact():
    u = lampyr.IntensityDistribution.uniform(100.0)
    assert u.symmetry == "rotational" and u.total_flux_lm == pytest.approx(400.0 * math.pi, rel=1e-12)
    # I₀ cos γ on the lower hemisphere: Φ = π I₀ up to the interpolation of cos, O(h²).
    gamma = np.arange(0.0, 181.0, 1.0)
    cosine = lampyr.IntensityDistribution([0.0], gamma, [np.clip(np.cos(np.radians(gamma)), 0, None)], "rotational")
    assert cosine.total_flux_lm == pytest.approx(math.pi, rel=1e-4)
    assert u.to_cd_per_klm(2000.0).values[0, 0] == pytest.approx(50.0)
    assert u.to_cd_per_klm(2000.0).from_cd_per_klm(2000.0).values[0, 0] == pytest.approx(100.0)
    quadrant = lampyr.IntensityDistribution([0.0, 90.0], [0.0, 180.0], [[1.0, 1.0], [3.0, 3.0]], "quadrant")
    assert list(quadrant.full_c_angles) == [0.0, 90.0, 180.0, 270.0]
    assert quadrant.intensity_at(270.0, 30.0) == pytest.approx(3.0)
    assert quadrant.to_no_symmetry().values.shape == (4, 2)


def test_ies_files_round_trip(tmp_path):
    d = downlight()
    ies = lampyr.IesFile(d, keywords={"LUMCAT": "DL-1"}, luminaire="downlight")
    assert ies.keyword("TESTLAB") == "lampyr" and ies.keyword("lumcat") == "DL-1"
    ies.opening = (-0.1, -0.1, 0.0)
    ies.write(tmp_path / "d.ies")
    back = lampyr.IesFile.read(tmp_path / "d.ies")
    assert back.version == "LM-63-2019" and back.keyword("LUMINAIRE") == "downlight"
    assert back.is_absolute and back.lumens_per_lamp == -1.0
    assert back.opening == pytest.approx((-0.1, -0.1, 0.0))
    # The writer adds the 360° plane a distribution without symmetry lacks.
    assert back.distribution.values.shape == (25, 37)
    assert back.distribution.values[:24] == pytest.approx(d.values, rel=1e-6)
    assert back.distribution.total_flux_lm == pytest.approx(d.total_flux_lm, rel=1e-6)
    text = ies.to_string()
    assert text.startswith("IES:LM-63-2019\r\n") and "[LUMCAT] DL-1" in text
    assert lampyr.IesFile.parse(text.encode(), "x.ies").distribution.values[:24] == pytest.approx(d.values, rel=1e-6)
    assert lampyr.read_photometry(tmp_path / "d.ies").total_flux_lm == pytest.approx(d.total_flux_lm, rel=1e-6)


def test_eulumdat_files_round_trip_in_cd_per_klm(tmp_path):
    d = downlight()
    ldt = lampyr.LdtFile(d, lamp_flux_lm=12_000.0, lamp_type="LED", luminaire_name="downlight")
    assert ldt.intensities.values == pytest.approx(d.values * 1000.0 / 12_000.0)
    assert ldt.light_output_ratio == pytest.approx(100.0 * d.total_flux_lm / 12_000.0)
    assert ldt.downward_flux_fraction == pytest.approx(100.0 * d.downward_fraction)
    ldt.write(tmp_path / "d.ldt")
    back = lampyr.LdtFile.read(tmp_path / "d.ldt")
    assert back.luminaire_name == "downlight" and back.lamp_sets[0]["total_flux_lm"] == 12_000.0
    assert back.luminous_intensity().values == pytest.approx(d.values, rel=1e-6)
    assert lampyr.read_photometry(tmp_path / "d.ldt").values == pytest.approx(d.values, rel=1e-6)
    assert back.to_string().endswith("\r\n")


def test_malformed_files_name_the_line(tmp_path):
    text = lampyr.IesFile(downlight()).to_string().replace("TILT=NONE", "TILT=NONE\r\n1 -1 1 x")
    with pytest.raises(lampyr.PhotometryError, match=r"bad\.ies:\d+") as e:
        lampyr.IesFile.parse(text, "bad.ies")
    assert isinstance(e.value, ValueError)
    with pytest.raises(lampyr.PhotometryError, match=r"short\.ldt"):
        lampyr.LdtFile.parse("company\r\n1\r\n", "short.ldt")
    with pytest.raises(lampyr.FileError):
        lampyr.IesFile.read(tmp_path / "absent.ies")
    with pytest.raises(lampyr.ParameterError, match="must end in .ies or .ldt"):
        lampyr.write_photometry(tmp_path / "d.txt", downlight())
    with pytest.raises(lampyr.ParameterError, match=r"values must be \(len\(c_angles\), len\(gamma_angles\)\)"):
        lampyr.IntensityDistribution([0.0], [0.0, 90.0], [[1.0, 2.0, 3.0]])
    with pytest.raises(lampyr.ParameterError, match="γ angles must increase strictly"):
        lampyr.IntensityDistribution([0.0], [90.0, 0.0], [[1.0, 2.0]], "rotational")
    with pytest.raises(lampyr.ParameterError, match="unknown symmetry"):
        lampyr.IntensityDistribution([0.0], [0.0], [[1.0]], "spherical")


def test_python_writes_the_files_the_command_line_writes(cli, tmp_path):
    cli("lamp", "globe", "--no-base", "--segments-around", "20", "-o", tmp_path / "globe.obj")
    cli("photometry", tmp_path / "globe.obj", "--flux", "1000", "--c-step", "30", "--gamma-step", "15", "-o", tmp_path / "cli.ies")
    cli("photometry", tmp_path / "globe.obj", "--flux", "1000", "--c-step", "30", "--gamma-step", "15", "-o", tmp_path / "cli.ldt")
    globe = lampyr.Mesh.load(tmp_path / "globe.obj")
    d = lampyr.intensity_distribution(globe, flux_lm=1000.0, c_step=30.0, gamma_step=15.0)
    lampyr.write_photometry(tmp_path / "py.ies", d, flux_lm=1000.0, name=globe.name, emitter=globe)
    lampyr.write_photometry(tmp_path / "py.ldt", d, flux_lm=1000.0, name=globe.name, emitter=globe)
    assert (tmp_path / "py.ies").read_bytes() == (tmp_path / "cli.ies").read_bytes()
    assert (tmp_path / "py.ldt").read_bytes() == (tmp_path / "cli.ldt").read_bytes()
    # A convex globe: I = Φ / 4π everywhere.
    assert lampyr.read_photometry(tmp_path / "cli.ies").values == pytest.approx(1000.0 / (4 * math.pi), rel=1e-2)
