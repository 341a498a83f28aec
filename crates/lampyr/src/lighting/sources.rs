//! What emits and what shades: surface emitters (triangles with the exitance leaving their front
//! sides), point sources with intensity distributions, and every occluding triangle.

use glam::DMat3;

use crate::geometry::{Aabb, DVec3};
use crate::photometry::IntensityDistribution;
use crate::{Error, Mesh, Result, Scene};

/// A point source: E = I(ω) cos θ / d² (eq. 1 of the paper) where nothing blocks the segment.
#[derive(Clone, Debug)]
pub struct PointSource {
    pub name: String,
    /// Position, m.
    pub position: DVec3,
    /// Luminous intensity, cd, in the source's own photometric frame.
    pub distribution: IntensityDistribution,
    /// The rotation taking the photometric frame (γ = 0 along −z, C = 0 along +x) into the world;
    /// `None`: they coincide.
    pub orientation: Option<DMat3>,
}

/// A surface emitter: a mesh and the exitance M, lm/m² (W/m² in radiometric work), leaving the
/// front side of each of its triangles; M = π L for a Lambertian surface of luminance L.
pub struct SurfaceSource<'a> {
    pub mesh: &'a Mesh,
    /// Exitance per triangle (0 where it does not emit), lm/m².
    pub exitance: &'a [f64],
}

/// The indexed geometry of the source meshes, for projecting every vertex once per view.
pub(crate) struct SourceGeometry {
    pub vertices: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub normals: Vec<DVec3>,
    pub areas: Vec<f64>,
    pub centroids: Vec<DVec3>,
    /// Longest edge of each triangle, m.
    pub sizes: Vec<f64>,
    /// Exitance leaving the front side of each triangle, lm/m².
    pub exitance: Vec<f64>,
    /// Whether the triangle belongs to a closed surface (its back side is never seen from outside).
    pub closed: Vec<bool>,
    /// Triangles with exitance > 0.
    pub emitting: Vec<u32>,
    /// A sphere around every emitting triangle.
    pub centre: DVec3,
    pub radius: f64,
    /// The triangles across each edge (a → b, b → c, c → a; `u32::MAX`: none), within a mesh.
    pub neighbours: Vec<[u32; 3]>,
    /// Source triangles in Morton order of their centroids, cut into clusters of nearby triangles.
    pub order: Vec<u32>,
    pub clusters: Vec<Cluster>,
}

/// Consecutive triangles of [`SourceGeometry::order`] and a sphere around them.
pub(crate) struct Cluster {
    pub centre: DVec3,
    pub radius: f64,
    pub members: std::ops::Range<usize>,
}

/// Triangles per cluster.
const CLUSTER_SIZE: usize = 32;

/// Spreads the low 21 bits of `v` to every third bit.
fn spread_bits(v: u64) -> u64 {
    let mut x = v & 0x1f_ffff;
    x = (x | x << 32) & 0x1f00000000ffff;
    x = (x | x << 16) & 0x1f0000ff0000ff;
    x = (x | x << 8) & 0x100f00f00f00f00f;
    x = (x | x << 4) & 0x10c30c30c30c30c3;
    (x | x << 2) & 0x1249249249249249
}

impl SourceGeometry {
    /// Whether every source vertex lies in the plane of the first triangle, to 1e-12 of the
    /// sources' extent: then no source triangle can shade another from any point.
    pub fn is_flat(&self) -> bool {
        let Some(first) = self.triangles.first() else { return true };
        let [a, b, c] = first.map(|v| self.vertices[v as usize]);
        let normal = (b - a).cross(c - a).normalize_or_zero();
        if normal == DVec3::ZERO {
            return false;
        }
        let bounds = crate::geometry::Aabb::from_points(self.vertices.iter().copied());
        let tolerance = crate::geometry::length_tolerance(&bounds, 1e-12);
        self.vertices.iter().all(|v| normal.dot(*v - a).abs() <= tolerance)
    }

    /// Finds the triangle across each edge (the first other triangle sharing it).
    fn build_neighbours(&mut self) {
        let mut by_edge: rustc_hash::FxHashMap<(u32, u32), u32> = rustc_hash::FxHashMap::default();
        for (t, tri) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                by_edge.entry((a.min(b), a.max(b))).or_insert(t as u32);
            }
        }
        self.neighbours = self
            .triangles
            .iter()
            .enumerate()
            .map(|(t, tri)| {
                let mut across = [u32::MAX; 3];
                for (k, slot) in across.iter_mut().enumerate() {
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    // The first triangle on the edge is this one or the other: look both ways.
                    if let Some(&o) = by_edge.get(&(a.min(b), a.max(b))) {
                        if o as usize != t {
                            *slot = o;
                        }
                    }
                }
                across
            })
            .collect();
        // The first triangle of each edge has not found the second: a second pass from the others.
        for t in 0..self.triangles.len() {
            for k in 0..3 {
                let o = self.neighbours[t][k];
                if o == u32::MAX {
                    continue;
                }
                let tri = self.triangles[o as usize];
                let (a, b) = (self.triangles[t][k], self.triangles[t][(k + 1) % 3]);
                for j in 0..3 {
                    let (c, d) = (tri[j], tri[(j + 1) % 3]);
                    if (c, d) == (b, a) || (c, d) == (a, b) {
                        self.neighbours[o as usize][j] = t as u32;
                    }
                }
            }
        }
    }

    /// Orders the triangles along a Morton curve and cuts the order into clusters.
    fn build_clusters(&mut self) {
        let bounds = Aabb::from_points(self.centroids.iter().copied());
        let extent = (bounds.max - bounds.min).max_element().max(f64::MIN_POSITIVE);
        let scale = ((1u64 << 21) - 1) as f64 / extent;
        let code = |c: DVec3| {
            let q = (c - bounds.min) * scale;
            spread_bits(q.x as u64) | spread_bits(q.y as u64) << 1 | spread_bits(q.z as u64) << 2
        };
        let mut keyed: Vec<(u64, u32)> = self.centroids.iter().enumerate().map(|(t, &c)| (code(c), t as u32)).collect();
        keyed.sort_unstable();
        self.order = keyed.into_iter().map(|k| k.1).collect();
        self.clusters = (0..self.order.len())
            .step_by(CLUSTER_SIZE)
            .map(|start| {
                let members = start..(start + CLUSTER_SIZE).min(self.order.len());
                let corners = || {
                    self.order[members.clone()]
                        .iter()
                        .flat_map(|&t| self.triangles[t as usize])
                        .map(|v| self.vertices[v as usize])
                };
                let b = Aabb::from_points(corners());
                let centre = (b.min + b.max) * 0.5;
                let radius = corners().map(|v| (v - centre).length()).fold(0.0, f64::max) * (1.0 + 1e-9);
                Cluster { centre, radius, members }
            })
            .collect();
    }

    /// Recomputes the emitting triangles and the sphere around them.
    fn refresh(&mut self) {
        let g = self;
        g.emitting = (0..g.triangles.len() as u32).filter(|&t| g.exitance[t as usize] > 0.0).collect();
        let corners = || g.emitting.iter().flat_map(|&t| g.triangles[t as usize]).map(|v| g.vertices[v as usize]);
        let bounds = Aabb::from_points(corners());
        if g.emitting.is_empty() {
            (g.centre, g.radius) = (DVec3::ZERO, 0.0);
            return;
        }
        let centre = (bounds.min + bounds.max) * 0.5;
        let r2 = corners().map(|v| (v - centre).length_squared()).fold(0.0, f64::max);
        // A hair larger, so that rounding never puts an emitting corner outside.
        g.centre = centre;
        g.radius = r2.sqrt() * (1.0 + 1e-9) + 1e-12 * (1.0 + centre.abs().max_element());
    }
}

/// Emitters and occluders, ready for illuminance and intensity queries.
pub struct LightScene {
    /// Every occluding triangle: the source meshes' triangles first (in order), then the blockers'.
    pub scene: Scene,
    pub(crate) source: SourceGeometry,
    /// A BVH over the blockers' triangles alone (index k is scene triangle source_len + k).
    pub(crate) blockers: Option<crate::bvh::Bvh>,
    pub point_sources: Vec<PointSource>,
}

impl LightScene {
    /// A scene of surface emitters `sources` (which also shade, themselves included), opaque
    /// `blockers` and `point_sources`.
    pub fn new(sources: &[SurfaceSource<'_>], blockers: &[&Mesh], point_sources: Vec<PointSource>) -> Result<Self> {
        let mut g = SourceGeometry {
            vertices: Vec::new(),
            triangles: Vec::new(),
            normals: Vec::new(),
            areas: Vec::new(),
            centroids: Vec::new(),
            sizes: Vec::new(),
            exitance: Vec::new(),
            closed: Vec::new(),
            emitting: Vec::new(),
            centre: DVec3::ZERO,
            radius: 0.0,
            order: Vec::new(),
            clusters: Vec::new(),
            neighbours: Vec::new(),
        };
        for source in sources {
            let mesh = source.mesh;
            if source.exitance.len() != mesh.len() {
                return Err(Error::InvalidParameter(format!(
                    "emitter {}: {} exitance values for {} triangles",
                    mesh.name,
                    source.exitance.len(),
                    mesh.len()
                )));
            }
            if let Some((t, m)) = source.exitance.iter().enumerate().find(|(_, m)| !m.is_finite() || **m < 0.0) {
                return Err(Error::InvalidParameter(format!(
                    "emitter {}: triangle {t} has exitance {m}; it must be finite and not negative",
                    mesh.name
                )));
            }
            let closed = crate::lamp::check::closed_surface(mesh).is_ok();
            let first = g.vertices.len() as u32;
            g.vertices.extend(&mesh.vertices);
            for (t, tri) in mesh.triangles.iter().enumerate() {
                let [a, b, c] = mesh.triangle(t);
                let cross = (b - a).cross(c - a);
                g.triangles.push([tri[0] + first, tri[1] + first, tri[2] + first]);
                g.normals.push(cross.normalize_or_zero());
                g.areas.push(0.5 * cross.length());
                g.centroids.push((a + b + c) / 3.0);
                g.sizes.push((b - a).length().max((c - b).length()).max((a - c).length()));
                g.exitance.push(source.exitance[t]);
                g.closed.push(closed);
            }
        }
        g.refresh();
        g.build_clusters();
        g.build_neighbours();
        let meshes: Vec<&Mesh> = sources.iter().map(|s| s.mesh).chain(blockers.iter().copied()).collect();
        let scene = Scene::new(&meshes);
        let first = g.triangles.len();
        let blockers = (scene.len() > first).then(|| crate::bvh::Bvh::build(&scene.triangles[first..]));
        Ok(LightScene { scene, source: g, blockers, point_sources })
    }

    /// Number of source triangles (the first triangles of [`LightScene::scene`]).
    pub fn source_len(&self) -> usize {
        self.source.triangles.len()
    }

    /// Total flux leaving the front sides of the emitting triangles, Σ M_t A_t, lm.
    pub fn emitted_flux(&self) -> f64 {
        self.source.emitting.iter().map(|&t| self.source.exitance[t as usize] * self.source.areas[t as usize]).sum()
    }

    /// Sphere around every emitting triangle: centre and radius, m.
    pub fn emitter_bounds(&self) -> (DVec3, f64) {
        (self.source.centre, self.source.radius)
    }

    /// Replaces the exitance of the source triangles (after a radiosity solve), lm/m².
    pub fn set_exitance(&mut self, exitance: &[f64]) -> Result<()> {
        if exitance.len() != self.source.exitance.len() {
            return Err(Error::InvalidParameter(format!(
                "{} exitance values for {} source triangles",
                exitance.len(),
                self.source.exitance.len()
            )));
        }
        if let Some((t, m)) = exitance.iter().enumerate().find(|(_, m)| !m.is_finite() || **m < 0.0) {
            return Err(Error::InvalidParameter(format!("source triangle {t} has exitance {m}")));
        }
        self.source.exitance.copy_from_slice(exitance);
        self.source.refresh();
        Ok(())
    }

    /// Exitance of each source triangle, lm/m².
    pub fn exitance(&self) -> &[f64] {
        &self.source.exitance
    }
}

/// Which triangles of `mesh` emit: those of the objects named in `objects`, or, when none are
/// named, those of the lamp models' emitting objects ([`crate::lamp::TUBE_OBJECT`],
/// [`crate::lamp::GLOBE_OBJECT`]) where the mesh has them, and otherwise every triangle.
pub fn emitting_triangles(mesh: &Mesh, objects: &[String]) -> Result<Vec<bool>> {
    let wanted: Vec<String> = if objects.is_empty() {
        let lamp_objects: Vec<String> = [crate::lamp::TUBE_OBJECT, crate::lamp::GLOBE_OBJECT]
            .iter()
            .filter(|name| mesh.objects.iter().any(|o| o.name == **name))
            .map(|s| s.to_string())
            .collect();
        if lamp_objects.is_empty() {
            return Ok(vec![true; mesh.len()]);
        }
        lamp_objects
    } else {
        for name in objects {
            if !mesh.objects.iter().any(|o| &o.name == name) {
                let known: Vec<&str> = mesh.objects.iter().map(|o| o.name.as_str()).collect();
                return Err(Error::InvalidParameter(format!(
                    "{}: no object {name:?} (objects: {})",
                    mesh.name,
                    if known.is_empty() { "none".to_string() } else { known.join(", ") }
                )));
            }
        }
        objects.to_vec()
    };
    let chosen: Vec<bool> = mesh.objects.iter().map(|o| wanted.contains(&o.name)).collect();
    Ok(mesh.triangle_object.iter().map(|&o| chosen.get(o as usize).copied().unwrap_or(false)).collect())
}

/// The exitance of each triangle when the `emitting` ones share `flux` (lm) evenly by area:
/// M = Φ / A_emitting on them, 0 elsewhere, lm/m².
pub fn uniform_exitance(mesh: &Mesh, emitting: &[bool], flux: f64) -> Result<Vec<f64>> {
    if !(flux.is_finite() && flux > 0.0) {
        return Err(Error::InvalidParameter(format!("the flux must be positive and finite, got {flux}")));
    }
    let area: f64 = (0..mesh.len())
        .filter(|&t| emitting[t])
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            crate::geometry::triangle_area(a, b, c)
        })
        .sum();
    if area <= 0.0 {
        return Err(Error::InvalidParameter(format!("{}: the emitting triangles have no area", mesh.name)));
    }
    Ok(emitting.iter().map(|&e| if e { flux / area } else { 0.0 }).collect())
}
