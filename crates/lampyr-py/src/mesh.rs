//! `lampyr.Mesh`: a triangle mesh with numpy views of its vertices and triangles.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::arrays::to_array;
use crate::errors;
use lampyr::geometry::{DMat4, DVec3};
use lampyr::io::{load_mesh, LoadOptions};
use lampyr::mesh::NO_MATERIAL;
use lampyr::primitives::{self, Facing};
use lampyr::{Mesh, MeshBuilder, Unit};

/// A triangle mesh: vertices in metres, triangles counter-clockwise about their front normals,
/// with the objects and materials of the file it came from.
#[pyclass(name = "Mesh", module = "lampyr")]
#[derive(Clone)]
pub struct PyMesh {
    pub inner: Mesh,
}

fn unit(py: Python<'_>, name: &str) -> PyResult<Unit> {
    name.parse::<Unit>().map_err(|e| errors::to_py(py, e))
}

#[pymethods]
impl PyMesh {
    /// Makes a mesh from an (N, 3) array of vertices (m) and an (M, 3) integer array of triangles
    /// (vertex indices, counter-clockwise seen from the front).
    #[new]
    #[pyo3(signature = (vertices, triangles, name = "mesh"))]
    fn new(py: Python<'_>, vertices: &Bound<'_, PyAny>, triangles: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        let np = py.import("numpy")?;
        let v = np.call_method1("asarray", (vertices, "float64"))?;
        let t = np.call_method1("asarray", (triangles,))?;
        let v_shape: Vec<usize> = v.getattr("shape")?.extract()?;
        let t_shape: Vec<usize> = t.getattr("shape")?.extract()?;
        if v_shape.len() != 2 || v_shape[1] != 3 || t_shape.len() != 2 || t_shape[1] != 3 {
            return Err(errors::mesh(
                py,
                format!("{name}: vertices and triangles must be (N, 3) and (M, 3) arrays, got shapes {v_shape:?} and {t_shape:?}"),
            ));
        }
        let kind: String = t.getattr("dtype")?.getattr("kind")?.extract()?;
        if t_shape[0] > 0 && kind != "i" && kind != "u" {
            return Err(errors::mesh(
                py,
                format!("{name}: triangles must be integers (vertex indices), got dtype kind {kind:?}"),
            ));
        }
        let t = t.call_method1("astype", ("int64",))?;
        let v = v
            .cast_into::<PyArray2<f64>>()
            .map_err(|_| errors::mesh(py, format!("{name}: vertices must be numbers")))?;
        let t = t
            .cast_into::<PyArray2<i64>>()
            .map_err(|_| errors::mesh(py, format!("{name}: triangles must be integers")))?;
        let (v, t) = (v.readonly(), t.readonly());
        let (v, t) = (v.as_array(), t.as_array());
        let mut b = MeshBuilder::new(name);
        for (i, row) in v.rows().into_iter().enumerate() {
            let p = DVec3::new(row[0], row[1], row[2]);
            if !p.is_finite() {
                return Err(errors::mesh(py, format!("{name}: vertex {i} is not finite: {p}")));
            }
            b.add_vertex(p);
        }
        let count = v.nrows();
        for (f, row) in t.rows().into_iter().enumerate() {
            let mut idx = [0u32; 3];
            for k in 0..3 {
                let i = row[k];
                if i < 0 || i as usize >= count {
                    return Err(errors::mesh(py, format!("{name}: triangle {f} uses vertex {i} of {count}")));
                }
                idx[k] = i as u32;
            }
            b.add_polygon(&idx, NO_MATERIAL).map_err(|e| errors::mesh(py, format!("{name}: triangle {f}: {e}")))?;
        }
        Ok(PyMesh { inner: b.finish() })
    }

    /// Reads a mesh file (OBJ, STL, PLY, glTF/GLB, 3DS) in `unit` ("mm", "cm", "m" or "in").
    #[staticmethod]
    #[pyo3(signature = (path, unit = "m"))]
    fn load(py: Python<'_>, path: PathBuf, unit: &str) -> PyResult<Self> {
        let u = self::unit(py, unit)?;
        let mesh = errors::detached(py, move || load_mesh(&path, LoadOptions { unit: u }))?;
        Ok(PyMesh { inner: mesh })
    }

    /// Writes the mesh (OBJ, PLY, STL or 3DS by extension), through a temporary file.
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        errors::detached(py, || lampyr::io::write::save_mesh(&path, &self.inner))
    }

    /// Vertex positions, m: an (N, 3) float64 array (a copy).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat: Vec<f64> = self.inner.vertices.iter().flat_map(|v| v.to_array()).collect();
        PyArray1::from_vec(py, flat).reshape([self.inner.vertices.len(), 3]).expect("N×3")
    }

    /// Triangles: an (M, 3) uint32 array of vertex indices (a copy).
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u32>> {
        let flat: Vec<u32> = self.inner.triangles.iter().flatten().copied().collect();
        PyArray1::from_vec(py, flat).reshape([self.inner.triangles.len(), 3]).expect("M×3")
    }

    /// Centroid of each triangle, m: an (M, 3) array.
    #[getter]
    fn centroids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let c: Vec<DVec3> = (0..self.inner.len())
            .map(|t| {
                let [a, b, c] = self.inner.triangle(t);
                (a + b + c) / 3.0
            })
            .collect();
        to_array(py, &c)
    }

    /// Unit front normal of each triangle: an (M, 3) array.
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n: Vec<DVec3> = (0..self.inner.len())
            .map(|t| {
                let [a, b, c] = self.inner.triangle(t);
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        to_array(py, &n)
    }

    /// Area of each triangle, m²: an (M,) array.
    #[getter]
    fn triangle_areas<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let areas: Vec<f64> = (0..self.inner.len())
            .map(|t| {
                let [a, b, c] = self.inner.triangle(t);
                lampyr::geometry::triangle_area(a, b, c)
            })
            .collect();
        PyArray1::from_vec(py, areas)
    }

    /// For each triangle, the index of its object in `objects`.
    #[getter]
    fn triangle_objects<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        PyArray1::from_vec(py, self.inner.triangle_object.clone())
    }

    /// Names of the objects (parts) of the mesh.
    #[getter]
    fn objects(&self) -> Vec<String> {
        self.inner.objects.iter().map(|o| o.name.clone()).collect()
    }

    /// Names of the materials.
    #[getter]
    fn materials(&self) -> Vec<String> {
        self.inner.materials.iter().map(|m| m.name.clone()).collect()
    }

    /// What the reader noticed but could go on with.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings.clone()
    }

    /// Name of the mesh.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Total front area, m².
    #[getter]
    fn area(&self) -> f64 {
        self.inner.area()
    }

    /// Bounding box, m: ((xmin, ymin, zmin), (xmax, ymax, zmax)).
    #[getter]
    fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        let b = self.inner.bounds();
        (b.min.to_array(), b.max.to_array())
    }

    /// The mesh of the objects named in `names` (for example the emitting tube of a lamp file).
    fn select_objects(&self, py: Python<'_>, names: Vec<String>) -> PyResult<Self> {
        let wanted: Vec<u32> = names
            .iter()
            .map(|n| {
                self.inner.objects.iter().position(|o| &o.name == n).map(|i| i as u32).ok_or_else(|| {
                    errors::parameter(
                        py,
                        format!("{}: no object named {n:?} (objects: {:?})", self.inner.name, self.objects()),
                    )
                })
            })
            .collect::<PyResult<_>>()?;
        Ok(PyMesh { inner: self.inner.select(|t| wanted.contains(&self.inner.triangle_object[t])) })
    }

    /// Reverses every triangle: the front becomes the back.
    fn flipped(&self) -> Self {
        let mut m = self.inner.clone();
        m.flip();
        PyMesh { inner: m }
    }

    /// A copy moved by (dx, dy, dz) metres.
    fn translated(&self, offset: [f64; 3]) -> Self {
        let mut m = self.inner.clone();
        m.transform(DMat4::from_translation(DVec3::from(offset)));
        PyMesh { inner: m }
    }

    /// A copy placed as a scene file's `transform` places a surface: scaled by `scale`, turned by
    /// `rotate_deg` (degrees about x, then y, then z), then moved by `translate_m` (m).
    #[pyo3(signature = (*, scale = 1.0, rotate_deg = [0.0, 0.0, 0.0], translate_m = [0.0, 0.0, 0.0]))]
    fn transformed(&self, py: Python<'_>, scale: f64, rotate_deg: [f64; 3], translate_m: [f64; 3]) -> PyResult<Self> {
        if !(scale.is_finite() && scale > 0.0) || rotate_deg.iter().chain(&translate_m).any(|v| !v.is_finite()) {
            return Err(errors::parameter(
                py,
                format!("transformed: scale must be positive and finite, angles and offsets finite, got {scale}, {rotate_deg:?}, {translate_m:?}"),
            ));
        }
        let m = DMat4::from_translation(DVec3::from(translate_m))
            * DMat4::from_mat3(crate::lighting::rotation(rotate_deg))
            * DMat4::from_scale(DVec3::splat(scale));
        let mut mesh = self.inner.clone();
        mesh.transform(m);
        Ok(PyMesh { inner: mesh })
    }

    /// One mesh of this and `others` (objects and materials kept), named after this one.
    fn merged(&self, others: Vec<PyRef<'_, PyMesh>>) -> Self {
        let mut mesh = self.inner.clone();
        for o in &others {
            mesh.append(&o.inner);
        }
        mesh.name = self.inner.name.clone();
        PyMesh { inner: mesh }
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        format!("Mesh({:?}, {} triangles, {:.6} m²)", self.inner.name, self.inner.len(), self.inner.area())
    }
}

fn facing(inward: bool) -> Facing {
    if inward {
        Facing::Inward
    } else {
        Facing::Outward
    }
}

/// A width × height rectangle in the plane z = 0, centred on the origin, facing +z, with nx × ny cells.
#[pyfunction]
#[pyo3(signature = (width, height, nx = 1, ny = 1))]
fn rectangle(py: Python<'_>, width: f64, height: f64, nx: usize, ny: usize) -> PyResult<PyMesh> {
    errors::detached(py, move || primitives::rectangle(width, height, nx, ny)).map(|inner| PyMesh { inner })
}

/// A disk of `radius` in the plane z = 0, centred on the origin, facing +z.
#[pyfunction]
#[pyo3(signature = (radius, rings = 8, segments = 64))]
fn disk(py: Python<'_>, radius: f64, rings: usize, segments: usize) -> PyResult<PyMesh> {
    errors::detached(py, move || primitives::disk(radius, rings, segments)).map(|inner| PyMesh { inner })
}

/// A geodesic sphere of `radius` centred on the origin, 20 · subdivisions² triangles, outward.
#[pyfunction]
#[pyo3(signature = (radius, subdivisions = 8))]
fn geodesic_sphere(py: Python<'_>, radius: f64, subdivisions: usize) -> PyResult<PyMesh> {
    errors::detached(py, move || primitives::geodesic_sphere(radius, subdivisions)).map(|inner| PyMesh { inner })
}

/// A cylinder of `radius` and `length` along z, outward, optionally capped.
#[pyfunction]
#[pyo3(signature = (radius, length, segments = 64, rings = 8, capped = true))]
fn cylinder(py: Python<'_>, radius: f64, length: f64, segments: usize, rings: usize, capped: bool) -> PyResult<PyMesh> {
    errors::detached(py, move || primitives::cylinder(radius, length, segments, rings, capped))
        .map(|inner| PyMesh { inner })
}

/// A closed box of `size` (m along x, y, z) centred on the origin with `cells` cells along each
/// axis, facing outward (a solid) or inward (an enclosure).
#[pyfunction]
#[pyo3(signature = (size, cells = [1, 1, 1], inward = false))]
fn box_mesh(py: Python<'_>, size: [f64; 3], cells: [usize; 3], inward: bool) -> PyResult<PyMesh> {
    let f = facing(inward);
    errors::detached(py, move || primitives::box_mesh(DVec3::from(size), cells, f)).map(|inner| PyMesh { inner })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMesh>()?;
    m.add_function(wrap_pyfunction!(rectangle, m)?)?;
    m.add_function(wrap_pyfunction!(disk, m)?)?;
    m.add_function(wrap_pyfunction!(geodesic_sphere, m)?)?;
    m.add_function(wrap_pyfunction!(cylinder, m)?)?;
    m.add_function(wrap_pyfunction!(box_mesh, m)?)?;
    Ok(())
}
