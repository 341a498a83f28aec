"""The closed-form values of the Rust tests, through the Python API."""

import math

import numpy as np
import pytest

import lampyr


def square(z, up, size=1.0):
    h = size / 2
    v = np.array([[-h, -h, z], [h, -h, z], [h, h, z], [-h, h, z]], dtype=float)
    t = np.array([[0, 1, 2], [0, 2, 3]]) if up else np.array([[0, 2, 1], [0, 3, 2]])
    return lampyr.Mesh(v, t, name="square")


def test_parallel_squares_analytic_is_exact():
    f = lampyr.view_factor(square(0, True), square(1, False))
    assert f == pytest.approx(0.1998248957, rel=1e-8)


@pytest.mark.parametrize("method", ["hemicube", "cubic-tetrahedron", "hemisphere"])
def test_sampling_methods_within_half_a_percent(method):
    f = lampyr.view_factor(square(0, True), square(1, False), method=method)
    assert f == pytest.approx(0.1998249, rel=5e-3)


def test_pixel_count_is_biased_low_here():
    f = lampyr.view_factor(square(0, True), square(1, False), method="pixel-count")
    assert f < 0.9 * 0.1998249


def test_blocker_reduces_and_covering_blocker_removes():
    a, b = square(0, True), square(1, False)
    small = square(0.5, True, size=0.5)
    big = square(0.5, True, size=4.0)
    f0 = lampyr.view_factor(a, b)
    f1 = lampyr.view_factor(a, b, blockers=[small])
    f2 = lampyr.view_factor(a, b, blockers=[big])
    assert 0 < f1 < f0
    assert f2 == pytest.approx(0.0, abs=1e-12)


def equal_area_disk(r, z, n=256):
    step = 2 * math.pi / n
    rc = r * math.sqrt(step / math.sin(step))
    ang = -np.arange(n) * step  # clockwise from above: faces -z
    ring = np.stack([rc * np.cos(ang), rc * np.sin(ang), np.full(n, z)], axis=1)
    v = np.vstack([[0.0, 0.0, z], ring])
    t = np.array([[0, 1 + k, 1 + (k + 1) % n] for k in range(n)])
    return lampyr.Mesh(v, t, name="disk")


def test_point_form_factors_to_a_coaxial_disk():
    d = equal_area_disk(1.0, 1.0)
    heights = np.array([0.0, -0.5, -1.0])
    pts = np.stack([np.zeros(3), np.zeros(3), heights], axis=1)
    nrm = np.tile([0.0, 0.0, 1.0], (3, 1))
    f = lampyr.point_form_factors(pts, nrm, d)
    h = 1.0 - heights
    assert f == pytest.approx(1.0 / (h**2 + 1.0), rel=1e-6)
    fh = lampyr.point_form_factors(pts, nrm, d, method="hemicube")
    assert fh == pytest.approx(f, rel=5e-3)


def test_closed_box_matrix_rows_and_reciprocity():
    box = lampyr.box_mesh((1.0, 1.0, 1.0), (2, 2, 2), inward=True)
    f, areas = lampyr.view_factor_matrix([box])
    assert f.shape == (24, 24) and areas.shape == (24,)
    assert np.allclose(f.sum(axis=1), 1.0, atol=1e-9)
    a_f = areas[:, None] * f
    assert np.allclose(a_f, a_f.T, atol=1e-13)


def test_validate_catalogue_through_python():
    rows = lampyr.validate(["analytic"])
    assert len(rows) >= 10
    for r in rows:
        assert abs(r["relative_error"]) < 1e-6, r


def test_the_sparse_matrix_reads_back_in_scipy(cli, tmp_path):
    # Matrix Market as an independent reader (scipy.io.mmread) takes it: the dense matrix's
    # entries above the threshold, and none of the others.
    mmread = pytest.importorskip("scipy.io").mmread
    box = lampyr.box_mesh((1.0, 2.0, 1.5), (2, 3, 2), inward=True)
    box.save(tmp_path / "box.obj")
    cli("view-factor-matrix", tmp_path / "box.obj", "-o", tmp_path / "f.csv")
    cli("view-factor-matrix", tmp_path / "box.obj", "--threshold", "0.02", "-o", tmp_path / "f.mtx")
    dense = np.loadtxt(tmp_path / "f.csv", delimiter=",", skiprows=1, usecols=None, dtype=str)[:, 3:].astype(float)
    sparse = mmread(tmp_path / "f.mtx").toarray()
    assert sparse.shape == dense.shape and dense.shape[0] > 20
    assert np.array_equal(sparse, np.where(dense > 0.02, dense, 0.0))
    rows = np.loadtxt(tmp_path / "f_rows.csv", delimiter=",", skiprows=1, dtype=str)
    dropped = rows[:, 5].astype(float)
    assert np.allclose(sparse.sum(axis=1) + dropped, 1.0, atol=1e-9)


def test_the_sparse_matrix_to_a_tolerance_keeps_to_it_and_reads_back_as_npz(cli, tmp_path):
    # A closed box cut into cells: each loose tolerance's entries within it of the exact ones;
    # the command line's .npz (scipy.sparse.load_npz) the same matrix as the Python call's.
    sparse = pytest.importorskip("scipy.sparse")
    box = lampyr.box_mesh((1.0, 2.0, 1.5), (4, 6, 5), inward=True)
    exact, areas = lampyr.view_factor_matrix([box], tolerance=1e-12)
    for tolerance in (1e-3, 1e-6):
        m = lampyr.sparse_view_factor_matrix([box], tolerance=tolerance)
        f = m.matrix.toarray()
        nonzero = exact > 0
        assert np.array_equal(f > 0, nonzero)
        assert np.max(np.abs(f[nonzero] - exact[nonzero]) / exact[nonzero]) <= tolerance
        assert np.all(np.abs(m.row_sums - 1.0) <= m.estimated_error + 1e-12)
        assert np.all(m.estimated_error <= tolerance)
        assert np.allclose(m.sky_view_factor, 0.0, atol=1e-3)
    box.save(tmp_path / "box.obj")
    cli("view-factor-matrix", tmp_path / "box.obj", "--tolerance", "1e-6", "--threshold", "1e-3",
        "--emissivity", "0.8", "-o", tmp_path / "f.npz")
    loaded = sparse.load_npz(tmp_path / "f.npz")
    mine = lampyr.sparse_view_factor_matrix([box], tolerance=1e-6, threshold=1e-3)
    assert (loaded != mine.matrix).nnz == 0
    arrays = np.load(tmp_path / "f.npz")
    assert np.array_equal(arrays["areas"], mine.areas)
    assert np.array_equal(arrays["dropped"], mine.dropped)
    assert np.all(arrays["emissivity"] == 0.8)
    assert list(arrays["labels"][:1]) == ["box:box"] or arrays["labels"][0].startswith("box:")
    assert np.allclose(mine.dropped + np.asarray(mine.matrix.sum(axis=1)).ravel(), mine.row_sums, atol=1e-14)


def test_matrix_options_out_of_range_are_refused():
    box = lampyr.box_mesh((1.0, 1.0, 1.0), (1, 1, 1), inward=True)
    for tolerance in (0.0, 1.0):
        with pytest.raises(lampyr.ParameterError, match="tolerance"):
            lampyr.view_factor_matrix([box], tolerance=tolerance)
    with pytest.raises(lampyr.ParameterError, match="threshold"):
        lampyr.sparse_view_factor_matrix([box], threshold=1.5)


def test_the_npz_feeds_a_grey_body_exchange_that_balances(cli, tmp_path):
    # docs/matrices.md's net radiation method on a closed box with a hot floor: the net powers sum
    # to 0 (closed and reciprocal), the hot floor loses what the rest gains, and black surfaces
    # give the floor σ A (T₁⁴ − T₀⁴) exactly (it sees only the rest, at T₀).
    sp = pytest.importorskip("scipy.sparse")
    sla = pytest.importorskip("scipy.sparse.linalg")
    box = lampyr.box_mesh((2.0, 1.0, 1.0), (4, 2, 2), inward=True)
    box.save(tmp_path / "box.obj")
    sigma = 5.670374419e-8
    for eps_value in ("1", "0.6"):
        cli("view-factor-matrix", tmp_path / "box.obj", "--emissivity", eps_value, "-o", tmp_path / "f.npz")
        f = sp.load_npz(tmp_path / "f.npz")
        a = np.load(tmp_path / "f.npz")
        eps, area = a["emissivity"], a["areas"]
        assert np.all(eps == float(eps_value))
        # The patches facing up (on the floor, z = −0.5): the box is centred on the origin.
        t = np.full(f.shape[0], 300.0)
        floor = a["labels"] == "box:z-"
        t[floor] = 400.0
        j = sla.spsolve((sp.identity(f.shape[0]) - sp.diags(1 - eps) @ f).tocsc(), eps * sigma * t**4)
        q = area * (j - f @ j)
        assert abs(q.sum()) < 1e-9 * np.abs(q).max()
        assert q[floor].sum() > 0 and np.all(q[~floor] < 0)
        if eps_value == "1":
            expected = sigma * area[floor].sum() * (400.0**4 - 300.0**4)
            assert abs(q[floor].sum() - expected) < 1e-9 * expected


def test_a_tolerance_for_a_sampling_method_is_refused():
    box = lampyr.box_mesh((1.0, 1.0, 1.0), (1, 1, 1), inward=True)
    with pytest.raises(lampyr.ParameterError, match="analytic method's error"):
        lampyr.view_factor_matrix([box], method="hemisphere", tolerance=1e-6)
