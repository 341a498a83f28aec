"""IES TM-25 ray files: lampyr's reader and writer against an independent one written here from the
standard's field list (struct, no lampyr), the rays of a lamp against its escaped flux, and bad files."""

import struct

import numpy as np
import pytest

import lampyr

DESCRIPTION = [f"field {k}: γ µm ×" for k in range(9)]


def independent_write(path, rays, flags, *, lum=float("nan"), rad=float("nan"), tables=(), items=(), text=""):
    """A TM-25 file laid out from the standard's sections, 4.7.1 to 4.8 (little-endian)."""
    out = bytearray()
    out += b"TM25" + struct.pack("<ii", 2013, 0)  # 4.7.1.1-3
    out += struct.pack("<ffQ", lum, rad, len(rays))  # 4.7.1.4-6
    out += b"2026-12-22T00:00:00Z".ljust(28, b"\0")  # 4.7.1.7
    out += struct.pack("<ii", 0, 3 if tables else 0)  # 4.7.1.8-9
    out += struct.pack("<fff", float("nan"), 380.0, 780.0)  # 4.7.1.10-12
    out += struct.pack("<iii", len(tables), len(items), 4 * len(text))  # 4.7.1.13-15
    out += bytes(168)  # 4.7.1.16
    assert len(out) == 256
    out += struct.pack("<8i", 1, 1, *flags)  # 4.7.2
    for s in DESCRIPTION:  # 4.7.3
        out += s.encode("utf-32-le").ljust(4000, b"\0")
    start = len(out)
    for table in tables:  # 4.7.4
        out += struct.pack("<i", len(table)) + b"".join(struct.pack("<ff", *p) for p in table)
    out += bytes(-(len(out) - start) % 32)
    for name in items:  # 4.7.5
        out += name.encode("utf-32-le").ljust(512, b"\0")
    out += text.encode("utf-32-le")  # 4.7.6
    out += np.asarray(rays, dtype="<f4").tobytes()  # 4.8
    path.write_bytes(bytes(out))


def independent_read(path):
    """(header fields, rays as an (n, items) float32 array) of a photometric file without tables."""
    b = path.read_bytes()
    assert b[:4] == b"TM25"
    version, method, lum, rad, n = struct.unpack_from("<iiffQ", b, 4)
    flags = struct.unpack_from("<8i", b, 256)
    names = [b[288 + 4000 * k : 288 + 4000 * (k + 1)].decode("utf-32-le").rstrip("\0") for k in range(9)]
    items = 6 + sum(flags[2:5]) + 6 * flags[5] + 2 * flags[6] + flags[7]
    rays = np.frombuffer(b, dtype="<f4", offset=36288).reshape(n, items)
    return dict(version=version, method=method, lum=lum, rad=rad, flags=flags, names=names), rays


def test_a_file_from_an_independent_writer_reads(tmp_path):
    rays = np.array([[1, 2, 3, 0, 0, -1, 0.5, 0.25, 9], [-4, 5, 6, 0.6, 0, 0.8, 0.125, 0.5, 8]], dtype=np.float32)
    path = tmp_path / "other.TM25RAY"
    table = [(400.0, 10.0), (500.0, 100.0), (600.0, 40.0)]
    independent_write(path, rays, [1, 0, 1, 0, 0, 0], lum=0.75, rad=0.375, tables=[table], items=["phase"], text="ab")
    f = lampyr.read_rayfile(path)
    assert len(f) == 2 and f.items == ["x", "y", "z", "kx", "ky", "kz", "radiant_flux", "luminous_flux", "phase"]
    assert np.array_equal(f.data, rays) and f.data.dtype == np.float32
    assert np.array_equal(f.positions_mm, rays[:, :3]) and np.allclose(f.positions_m, rays[:, :3] / 1000.0)
    # The luminous flux is the one a photometric program uses.
    assert f.photometric and np.array_equal(f.flux, rays[:, 7]) and f.total_flux() == 0.75
    h = f.header
    assert (h["version"], h["rays"], h["spectral_data"], h["luminous_flux_lm"], h["radiant_flux_w"]) == (2013, 2, 3, 0.75, 0.375)
    assert h["description"]["name_of_the_light_source"] == DESCRIPTION[0]
    assert h["description"]["data_reference_to_the_light_source_geometry"] == DESCRIPTION[8]
    assert h["spectral_tables"] == [[list(p) for p in table]] and h["additional_items"] == ["phase"]
    assert h["additional_text"] == "ab" and h["single_wavelength_nm"] is None
    # Written back, the same bytes.
    f.write(tmp_path / "again.TM25RAY")
    assert (tmp_path / "again.TM25RAY").read_bytes() == path.read_bytes()


def test_lampyr_files_read_with_the_independent_reader(tmp_path):
    rng = np.random.default_rng(1)
    positions = rng.normal(size=(50, 3)) * 0.01
    directions = rng.normal(size=(50, 3))
    flux = rng.uniform(0.1, 1.0, size=50)
    path = tmp_path / "lamp.tm25ray"
    written = lampyr.write_rayfile(path, positions, directions, flux, name="test lamp", description={"camera": "none"})
    header, rays = independent_read(path)
    assert header["version"] == 2013 and header["method"] == 0 and header["flags"] == (1, 1, 0, 0, 1, 0, 0, 0)
    assert np.isnan(header["rad"]) and header["lum"] == pytest.approx(flux.sum(), rel=1e-6)
    assert header["names"][0] == "test lamp" and header["names"][5] == "none"
    assert np.allclose(rays[:, :3], positions * 1000.0, rtol=1e-6)
    unit = directions / np.linalg.norm(directions, axis=1)[:, None]
    assert np.allclose(rays[:, 3:6], unit, atol=1e-7) and np.allclose(rays[:, 6], flux, rtol=1e-7)
    back = lampyr.read_rayfile(path)
    assert np.array_equal(back.data, written.data) and np.array_equal(back.data, rays)
    with pytest.raises(lampyr.ParameterError, match='unknown field "colour"'):
        lampyr.write_rayfile(path, positions, directions, flux, description={"colour": "red"})
    with pytest.raises(lampyr.ParameterError, match="flux_lm must hold 50 values"):
        lampyr.write_rayfile(path, positions, directions, flux[:3])


def test_a_lamps_rays_carry_its_escaped_flux_and_its_far_field(tmp_path, cli):
    lamp = lampyr.spiral_lamp(segments_around=10)
    found = lampyr.self_interception(lamp, flux_lm=1000.0, reflectance=0.3, transmittance=0.2, rays_per_patch=1024, seed=3)
    f = lampyr.lamp_rays(lamp, rays=100_000, flux_lm=1000.0, reflectance=0.3, transmittance=0.2, rays_per_patch=1024, seed=3)
    assert len(f) == 100_000 and f.photometric and np.all(f.flux == f.flux[0])
    # The rays' total against the interception's estimate: both sample the same escaped flux;
    # their standard errors are below 0.5 % each here.
    assert f.total_flux() == pytest.approx(found.escaped_flux_lm, rel=0.015)
    assert f.header["luminous_flux_lm"] == pytest.approx(f.total_flux(), rel=1e-6)
    assert "reflectance 0.3 and transmittance 0.2" in f.header["description"]["measurement_equipment_or_simulation_software"]
    # The far field of the rays, and a point source made from the file, hold the same flux.
    d, errors = f.far_field(10.0, 10.0)
    assert errors.shape == (36, 19) and d.values.shape == (36, 19)
    assert d.total_flux_lm == pytest.approx(f.total_flux(), rel=0.02)
    path = tmp_path / "lamp.TM25RAY"
    f.write(path)
    source = lampyr.PointSource([0, 0, 2], photometry=path)
    assert source.distribution.total_flux_lm == pytest.approx(f.total_flux(), rel=0.02)
    assert lampyr.read_photometry(path).total_flux_lm == pytest.approx(source.distribution.total_flux_lm)
    # The command line gives the same rays for the same lamp and seed.
    mesh_file = tmp_path / "lamp.ply"
    lamp.save(mesh_file)
    from_file = lampyr.Mesh.load(mesh_file)
    same = lampyr.lamp_rays(from_file, rays=2000, flux_lm=1000.0, reflectance=0.3, seed=4)
    out = tmp_path / "cli.TM25RAY"
    text = cli("rayfile", mesh_file, "--flux", 1000, "--reflectance", 0.3, "--rays", 2000, "--seed", 4, "-o", out)
    assert "2000 rays" in text and "% escape" in text
    assert np.array_equal(lampyr.read_rayfile(out).data, same.data)


def test_bad_files_name_the_byte_and_the_field(tmp_path):
    path = tmp_path / "bad.TM25RAY"
    rays = np.array([[0, 0, 0, 0, 0, -1, 1.0]], dtype=np.float32)
    independent_write(path, rays, [0, 0, 1, 0, 0, 0])
    good = path.read_bytes()
    assert len(lampyr.read_rayfile(path)) == 1
    cases = [
        (good[:36000], r"bad.TM25RAY:byte 0: 4.7 header: the file has 36000 bytes, fewer than the 36288"),
        (good[:-4], r"byte 20: 4.7.1.6 number of rays: 1 rays of 28 bytes .* the ray data is cut short"),
        (good[:20] + struct.pack("<Q", 3) + good[28:], r"3 rays of 28 bytes .* cut short"),
        (good + bytes(8), "there are bytes after the last ray"),
        (b"TM26" + good[4:], r'4.7.1.1 file type: expected "TM25", found "TM26"'),
        (good[:60] + struct.pack("<i", 7) + good[64:], "byte 60: 4.7.1.9 spectral data identifier: must be 0 to 4, got 7"),
        (good[:36288] + struct.pack("<7f", 0, 0, 0, 0, 0, 0, 1), "byte 36288: 4.8 ray 0: the direction is the zero vector"),
    ]
    for data, message in cases:
        path.write_bytes(data)
        with pytest.raises(lampyr.PhotometryError, match=message):
            lampyr.read_rayfile(path)
    with pytest.raises(lampyr.FileError):
        lampyr.read_rayfile(tmp_path / "missing.TM25RAY")
