//! A scene for visibility: every triangle of every mesh, flattened, with a BVH over them.
//! Every triangle is opaque from both sides.

use crate::bvh::Bvh;
use crate::geometry::{triangle_area, triangle_cross, DVec3};
use crate::Mesh;

/// All triangles of a set of meshes, with per-triangle normals and areas and a BVH.
pub struct Scene {
    /// Corners of each triangle, m (counter-clockwise about the front normal).
    pub triangles: Vec<[DVec3; 3]>,
    /// Unit front normal of each triangle.
    pub normals: Vec<DVec3>,
    /// Area of each triangle, m².
    pub areas: Vec<f64>,
    /// For each triangle, the index of the mesh it came from.
    pub triangle_mesh: Vec<u32>,
    /// First triangle of each mesh (with one more entry, the total).
    pub mesh_start: Vec<u32>,
    pub bvh: Bvh,
}

impl Scene {
    /// Flattens `meshes` (in order) and builds the BVH.
    pub fn new(meshes: &[&Mesh]) -> Scene {
        let mut triangles = Vec::new();
        let mut triangle_mesh = Vec::new();
        let mut mesh_start = vec![0u32];
        for (m, mesh) in meshes.iter().enumerate() {
            triangles.extend(mesh.triangle_corners());
            triangle_mesh.resize(triangles.len(), m as u32);
            mesh_start.push(triangles.len() as u32);
        }
        let normals = triangles.iter().map(|&[a, b, c]| triangle_cross(a, b, c).normalize_or_zero()).collect();
        let areas = triangles.iter().map(|&[a, b, c]| triangle_area(a, b, c)).collect();
        let bvh = Bvh::build(&triangles);
        Scene { triangles, normals, areas, triangle_mesh, mesh_start, bvh }
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
    /// The range of triangle indices of mesh `m`.
    pub fn mesh_triangles(&self, m: usize) -> std::ops::Range<usize> {
        self.mesh_start[m] as usize..self.mesh_start[m + 1] as usize
    }

    /// The scene moved by `offset`, m, with its BVH built again (with the default options, as
    /// [`Scene::new`] builds it); normals and areas are kept (a translation changes neither).
    pub fn moved(&self, offset: DVec3) -> Scene {
        let triangles: Vec<[DVec3; 3]> = self.triangles.iter().map(|t| t.map(|p| p + offset)).collect();
        let bvh = Bvh::build(&triangles);
        Scene {
            triangles,
            normals: self.normals.clone(),
            areas: self.areas.clone(),
            triangle_mesh: self.triangle_mesh.clone(),
            mesh_start: self.mesh_start.clone(),
            bvh,
        }
    }
}
