//! A software rendering of a mesh coloured by one value per triangle (a self-interception fraction,
//! an illuminance), seen from a chosen direction, for looking at results on their geometry.
//!
//! # Camera
//!
//! The view direction d points from the mesh towards the eye. The camera's axes are
//! right = normalise(−d × up) and up' = right × (−d), with `up` the world's up (z by default).
//! Orthographic: a point p maps to
//! (x, y) = ((p − c)·right, (p − c)·up'), c the box's centre. Perspective: the eye is at c + D d, with
//! D = ρ / sin(φ/2) for the box's half-diagonal ρ and the field of view φ, so the whole box is in
//! front of the eye, and (x, y) = ((p − c)·right, (p − c)·up') / w with w = D − (p − c)·d. The
//! picture is fitted to the projected vertices: centred, filling 94 % of the tighter side.
//!
//! # Raster
//!
//! Vertices are rounded to 1/16 of a pixel and triangles filled by exact integer edge functions at
//! pixel centres (Pineda 1988), so neighbours leave no cracks, with a z-buffer: the depth
//! key is (p − c)·d (orthographic) or 1/w (perspective), both affine in screen space, and the larger
//! key is nearer. A pixel centre on a shared edge goes to the first triangle drawn; ties in depth
//! likewise, so the picture does not depend on anything but the input. Both sides of every triangle
//! are drawn. With `supersample` s > 1 the raster is s × s times finer and each pixel is the mean of
//! its s² samples.
//!
//! # Colour
//!
//! A triangle's colour is the colour map's at its value (grey for NaN), or with `smooth` the colour
//! of the value interpolated across it from its corners (each corner the area-weighted mean of the
//! finite values of the triangles around it: Gouraud's interpolation of the values, not of the
//! colours), times a flat Lambert term
//! so that the shape reads: shade = A + (1 − A) |n·l| with A = [`AMBIENT`], n the triangle's unit
//! normal and l a light over the viewer's left shoulder, l = normalise(d + ½ up' − ⅓ right).
//!
//! Longer than most files (about 700 lines, 280 of them tests): one concern whose parts share
//! its private helpers; the tests beside them check each case the file handles.

use glam::DVec3;

use super::colormap::{colour, normalise};
use super::colour_bar::{value_range, ColourBar, BAR_WIDTH};
use super::font::CAP_HEIGHT;
use super::image::{HAlign, Image, Rgb, VAlign, BLACK, NAN_GREY, WHITE};
use super::map::check_size;
use crate::mesh::Mesh;
use crate::{Error, Result};

/// The part of a triangle's brightness that does not depend on its orientation (dimensionless).
pub const AMBIENT: f64 = 0.6;

/// Largest number of samples of a view's raster (8192², 448 MiB of colour and depth).
pub const MAX_RASTER_SAMPLES: usize = 1 << 26;

/// How the mesh is projected onto the picture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    Orthographic,
    /// A perspective view with this full field of view across the mesh's bounding sphere, degrees
    /// (more than 0, less than 180).
    Perspective {
        field_of_view_deg: f64,
    },
}

/// What a mesh view shows and how.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshViewOpts {
    /// Size of the picture, pixels.
    pub width: usize,
    pub height: usize,
    /// Written centred at the top; empty for none.
    pub title: String,
    /// The value's name and unit, written above the colour bar ("self-interception", "lx").
    pub value_label: String,
    /// Values at the ends of the colour bar; `None` for the smallest and largest finite value.
    pub range: Option<(f64, f64)>,
    /// From the mesh towards the eye (need not be unit).
    pub view_direction: DVec3,
    /// The world's up, drawn upwards (need not be unit; not parallel to the view direction, else
    /// +y, then +x, is taken).
    pub up: DVec3,
    pub projection: Projection,
    /// Samples per pixel along each axis (1 to 4); 2 smooths the edges.
    pub supersample: usize,
    /// Text size: capitals are 7 × `font_scale` pixels high (1 to 8).
    pub font_scale: usize,
    /// Whether values are interpolated across triangles from their corners (see the module's
    /// notes on colour) rather than drawn one flat colour a triangle.
    pub smooth: bool,
}

impl Default for MeshViewOpts {
    fn default() -> Self {
        MeshViewOpts {
            width: 800,
            height: 800,
            title: String::new(),
            value_label: "value".into(),
            range: None,
            view_direction: DVec3::new(1.0, -1.3, 0.8),
            up: DVec3::Z,
            projection: Projection::Orthographic,
            supersample: 2,
            font_scale: 2,
            smooth: false,
        }
    }
}

/// Renders `mesh` with triangle t in the false colour of `triangle_values[t]` (grey for NaN), a
/// colour bar labelled `opts.value_label`, on white, fitted to the mesh's projected extent.
///
/// An empty mesh gives the background, the title and the bar. Errors ([`Error::InvalidParameter`]):
/// a number of values other than the number of triangles, a triangle naming a vertex the mesh lacks,
/// a bounding box that is not finite, a view direction or up that is zero or not finite, a field of
/// view outside (0°, 180°), a raster of more than [`MAX_RASTER_SAMPLES`] samples, or bad options.
pub fn mesh_view(mesh: &Mesh, triangle_values: &[f64], opts: &MeshViewOpts) -> Result<Image> {
    let fail = |message: String| Err(Error::InvalidParameter(format!("mesh view: {message}")));
    check_size(opts.width, opts.height, opts.font_scale, "mesh view")?;
    if triangle_values.len() != mesh.triangles.len() {
        return fail(format!("{} values for {} triangles", triangle_values.len(), mesh.triangles.len()));
    }
    let vertex_count = mesh.vertices.len();
    if let Some((t, tri)) =
        mesh.triangles.iter().enumerate().find(|(_, tri)| tri.iter().any(|&v| v as usize >= vertex_count))
    {
        return fail(format!("triangle {t} uses vertex {} of {vertex_count}", tri.iter().max().unwrap_or(&0)));
    }
    if !(1..=4).contains(&opts.supersample) {
        return fail(format!("supersampling {} (must be from 1 to 4)", opts.supersample));
    }
    let camera = Camera::new(mesh, opts)?;
    let (low, high) = value_range(triangle_values, opts.range, "mesh view")?;

    let layout = Layout::new(opts, low, high, &opts.value_label)?;
    let mut image = Image::new(opts.width, opts.height, WHITE);
    if !mesh.is_empty() {
        let s = opts.supersample;
        let (w, h) = (layout.area_w * s, layout.area_h * s);
        if w * h > MAX_RASTER_SAMPLES {
            return fail(format!(
                "{} × {} pixels at {s} × {s} samples is more than {MAX_RASTER_SAMPLES} samples",
                layout.area_w, layout.area_h
            ));
        }
        let mut raster = Raster::new(w, h);
        // Project every vertex once; fit the picture to the vertices that triangles use.
        let projected: Vec<(f64, f64, f64)> = mesh.vertices.iter().map(|&p| camera.project(p)).collect();
        let mut used = vec![false; projected.len()];
        mesh.triangles.iter().flatten().for_each(|&v| used[v as usize] = true);
        let fit = Fit::new(projected.iter().zip(&used).filter(|(_, &u)| u).map(|(p, _)| (p.0, p.1)), w, h);
        let corners = opts.smooth.then(|| corner_values(mesh, triangle_values));
        raster.draw_mesh(mesh, triangle_values, corners.as_deref(), (low, high), camera.light, &projected, &fit);
        raster.resolve_into(&mut image, layout.area_x, layout.area_y, s);
    } else {
        let (x, y) = ((layout.area_x + layout.area_w / 2) as i64, (layout.area_y + layout.area_h / 2) as i64);
        image.draw_text_aligned(x, y, "empty mesh", BLACK, opts.font_scale, (HAlign::Centre, VAlign::Middle));
    }
    let scale = opts.font_scale as i64;
    if !opts.title.is_empty() {
        let x = opts.width as i64 / 2;
        image.draw_text_aligned(x, 8 * scale, &opts.title, BLACK, opts.font_scale + 1, (HAlign::Centre, VAlign::Top));
    }
    layout.bar(low, high, &opts.value_label, opts.font_scale).draw(&mut image);
    Ok(image)
}

/// Each vertex's value: the area-weighted mean of the finite values of the triangles around it (NaN
/// where none is finite): [`Mesh::vertex_means`] of the finite values over that of their indicator.
fn corner_values(mesh: &Mesh, triangle_values: &[f64]) -> Vec<f64> {
    let finite: Vec<f64> = triangle_values.iter().map(|v| if v.is_finite() { *v } else { 0.0 }).collect();
    let counted: Vec<f64> = triangle_values.iter().map(|v| f64::from(u8::from(v.is_finite()))).collect();
    let (sums, shares) = (mesh.vertex_means(&finite), mesh.vertex_means(&counted));
    sums.iter().zip(&shares).map(|(s, w)| if *w > 0.0 { s / w } else { f64::NAN }).collect()
}

/// How a triangle's pixels are coloured.
#[derive(Clone, Copy, Debug)]
enum Paint {
    Flat(Rgb),
    /// The values at the three corners, interpolated, on the range, times the shade.
    Smooth {
        values: [f64; 3],
        range: (f64, f64),
        shade: f64,
    },
}

/// The colour of a triangle of `value` on the range, shaded by its unit normal.
pub(crate) fn triangle_colour(value: f64, range: (f64, f64), normal: DVec3, light: DVec3) -> Rgb {
    let base = if value.is_nan() { NAN_GREY } else { colour(normalise(value, range.0, range.1)) };
    let lambert = if normal.is_finite() { normal.dot(light).abs() } else { 1.0 };
    shade(base, AMBIENT + (1.0 - AMBIENT) * lambert)
}

/// `colour` with each sRGB channel multiplied by `factor` in [0, 1], rounded.
pub(crate) fn shade(colour: Rgb, factor: f64) -> Rgb {
    colour.map(|c| (c as f64 * factor.clamp(0.0, 1.0)).round() as u8)
}

/// The camera's frame and projection.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Camera {
    centre: DVec3,
    right: DVec3,
    up: DVec3,
    /// Unit view direction, towards the eye.
    back: DVec3,
    /// Distance from the centre to the eye (perspective), m.
    eye_distance: Option<f64>,
    /// Unit direction towards the light.
    pub light: DVec3,
}

impl Camera {
    fn new(mesh: &Mesh, opts: &MeshViewOpts) -> Result<Camera> {
        let fail = |message: String| Err(Error::InvalidParameter(format!("mesh view: {message}")));
        let d = opts.view_direction;
        if !(d.is_finite() && d.length() > 0.0) {
            return fail(format!("view direction {d} must be finite and not zero"));
        }
        if !(opts.up.is_finite() && opts.up.length() > 0.0) {
            return fail(format!("up direction {} must be finite and not zero", opts.up));
        }
        let back = d.normalize();
        // The first of up, +y, +x that is not along the view.
        let right = [opts.up.normalize(), DVec3::Y, DVec3::X]
            .iter()
            .map(|&u| (-back).cross(u))
            .find(|r| r.length() > 1e-9)
            .unwrap_or(DVec3::X)
            .normalize();
        let up = right.cross(-back);
        let bounds =
            if mesh.is_empty() { crate::geometry::Aabb { min: DVec3::ZERO, max: DVec3::ZERO } } else { mesh.bounds() };
        if !(bounds.min.is_finite() && bounds.max.is_finite()) {
            return fail(format!("the mesh's bounds {} to {} are not finite", bounds.min, bounds.max));
        }
        let centre = bounds.center();
        let eye_distance = match opts.projection {
            Projection::Orthographic => None,
            Projection::Perspective { field_of_view_deg: fov } => {
                if !(fov > 0.0 && fov < 180.0) {
                    return fail(format!("field of view {fov}° must lie between 0° and 180°"));
                }
                let radius = (0.5 * (bounds.max - bounds.min).length()).max(1e-9);
                Some(radius / (0.5 * fov).to_radians().sin())
            }
        };
        let light = (back + 0.5 * up - right / 3.0).normalize();
        Ok(Camera { centre, right, up, back, eye_distance, light })
    }

    /// Camera-plane coordinates (x, y) and depth key (larger is nearer) of `p`.
    #[inline]
    fn project(&self, p: DVec3) -> (f64, f64, f64) {
        let r = p - self.centre;
        let (x, y, depth) = (r.dot(self.right), r.dot(self.up), r.dot(self.back));
        match self.eye_distance {
            None => (x, y, depth),
            Some(distance) => {
                let w = distance - depth;
                if w > 0.0 {
                    (x / w, y / w, 1.0 / w)
                } else {
                    (f64::NAN, f64::NAN, f64::NAN)
                }
            }
        }
    }
}

/// Camera plane to raster pixels: X = origin_x + scale (x − mid_x), Y = origin_y − scale (y − mid_y).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fit {
    scale: f64,
    mid: (f64, f64),
    origin: (f64, f64),
}

impl Fit {
    /// The map to a `width` × `height` raster that centres the camera-plane `points` and fills
    /// 94 % of the raster's tighter side with them.
    fn new(points: impl Iterator<Item = (f64, f64)>, width: usize, height: usize) -> Fit {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for (x, y) in points.filter(|p| p.0.is_finite() && p.1.is_finite()) {
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
        let fill = 0.94;
        let sx = if x1 > x0 { fill * width as f64 / (x1 - x0) } else { f64::INFINITY };
        let sy = if y1 > y0 { fill * height as f64 / (y1 - y0) } else { f64::INFINITY };
        let scale = if sx.min(sy).is_finite() { sx.min(sy) } else { 1.0 };
        let mid = if x0 <= x1 { (0.5 * (x0 + x1), 0.5 * (y0 + y1)) } else { (0.0, 0.0) };
        Fit { scale, mid, origin: (0.5 * width as f64, 0.5 * height as f64) }
    }

    /// Raster position of camera-plane point (x, y) in fixed point ([`SUBPIXELS`] per pixel) with
    /// its depth key; `None` where it is not finite or lies more than 2²⁰ pixels out.
    #[inline]
    fn raster_position(&self, (x, y, key): (f64, f64, f64)) -> Option<ScreenVertex> {
        let px = (self.origin.0 + self.scale * (x - self.mid.0)) * SUBPIXELS as f64;
        let py = (self.origin.1 - self.scale * (y - self.mid.1)) * SUBPIXELS as f64;
        let limit = (1u32 << 20) as f64 * SUBPIXELS as f64;
        (px.abs() < limit && py.abs() < limit && key.is_finite()).then(|| ScreenVertex {
            x: px.round() as i64,
            y: py.round() as i64,
            key: key as f32,
        })
    }
}

/// Steps of a pixel that raster positions are rounded to.
const SUBPIXELS: i64 = 16;

/// A vertex on the raster: fixed-point position ([`SUBPIXELS`] per pixel) and depth key.
#[derive(Clone, Copy, Debug)]
struct ScreenVertex {
    x: i64,
    y: i64,
    key: f32,
}

/// A colour buffer and a z-buffer.
struct Raster {
    width: usize,
    height: usize,
    colour: Vec<Rgb>,
    depth: Vec<f32>,
}

impl Raster {
    fn new(width: usize, height: usize) -> Raster {
        Raster { width, height, colour: vec![WHITE; width * height], depth: vec![f32::NEG_INFINITY; width * height] }
    }

    /// Fills every triangle in order, from the vertices' camera-plane projections.
    #[allow(clippy::too_many_arguments)]
    fn draw_mesh(
        &mut self,
        mesh: &Mesh,
        values: &[f64],
        corners: Option<&[f64]>,
        range: (f64, f64),
        light: DVec3,
        projected: &[(f64, f64, f64)],
        fit: &Fit,
    ) {
        let screen: Vec<Option<ScreenVertex>> = projected.iter().map(|&p| fit.raster_position(p)).collect();
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let [a, b, c] = tri.map(|v| v as usize);
            let (Some(sa), Some(sb), Some(sc)) = (screen[a], screen[b], screen[c]) else {
                continue;
            };
            let (pa, pb, pc) = (mesh.vertices[a], mesh.vertices[b], mesh.vertices[c]);
            let normal = (pb - pa).cross(pc - pa).normalize_or_zero();
            let paint = match corners {
                Some(at) if values[t].is_finite() => {
                    let lambert = if normal.is_finite() { normal.dot(light).abs() } else { 1.0 };
                    // A corner that no finite triangle touches cannot occur here: this one is finite.
                    Paint::Smooth { values: [at[a], at[b], at[c]], range, shade: AMBIENT + (1.0 - AMBIENT) * lambert }
                }
                _ => Paint::Flat(triangle_colour(values[t], range, normal, light)),
            };
            self.fill_triangle([sa, sb, sc], paint);
        }
    }

    /// Fills the pixels whose centres lie in the triangle or on its edges, where it is nearer than
    /// what is there. Edge functions are exact in integers, so triangles sharing an edge leave no gap.
    #[inline]
    fn fill_triangle(&mut self, [p0, mut p1, mut p2]: [ScreenVertex; 3], mut paint: Paint) {
        let edge = |a: ScreenVertex, b: ScreenVertex, x: i64, y: i64| (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
        let mut area = edge(p0, p1, p2.x, p2.y);
        if area == 0 {
            return;
        }
        if area < 0 {
            std::mem::swap(&mut p1, &mut p2);
            if let Paint::Smooth { values, .. } = &mut paint {
                values.swap(1, 2);
            }
            area = -area;
        }
        // Pixels whose centres (x + ½, y + ½) can lie in the triangle, clipped to the raster: the
        // centre of pixel x is at SUBPIXELS x + SUBPIXELS/2.
        let half = SUBPIXELS / 2;
        let first = |min: i64| (min - half + SUBPIXELS - 1).div_euclid(SUBPIXELS).max(0);
        let last = |max: i64, size: usize| (max - half).div_euclid(SUBPIXELS).min(size as i64 - 1);
        let x_first = first(p0.x.min(p1.x).min(p2.x));
        let y_first = first(p0.y.min(p1.y).min(p2.y));
        let x_last = last(p0.x.max(p1.x).max(p2.x), self.width);
        let y_last = last(p0.y.max(p1.y).max(p2.y), self.height);
        if x_first > x_last || y_first > y_last {
            return;
        }
        // Edge functions at the first pixel centre, and their steps from pixel to pixel.
        let (cx, cy) = (x_first * SUBPIXELS + half, y_first * SUBPIXELS + half);
        let mut w_row = [edge(p1, p2, cx, cy), edge(p2, p0, cx, cy), edge(p0, p1, cx, cy)];
        let step_x = [(p1.y - p2.y) * SUBPIXELS, (p2.y - p0.y) * SUBPIXELS, (p0.y - p1.y) * SUBPIXELS];
        let step_y = [(p2.x - p1.x) * SUBPIXELS, (p0.x - p2.x) * SUBPIXELS, (p1.x - p0.x) * SUBPIXELS];
        // Depth = Σ w_i z_i / area, the barycentric interpolation of the depth keys.
        let inverse_area = 1.0 / area as f64;
        let z = [p0.key as f64 * inverse_area, p1.key as f64 * inverse_area, p2.key as f64 * inverse_area];
        for y in y_first as usize..=y_last as usize {
            let mut w = w_row;
            let row = y * self.width;
            for x in x_first as usize..=x_last as usize {
                if (w[0] | w[1] | w[2]) >= 0 {
                    let depth = (w[0] as f64 * z[0] + w[1] as f64 * z[1] + w[2] as f64 * z[2]) as f32;
                    let k = row + x;
                    if depth > self.depth[k] {
                        self.depth[k] = depth;
                        self.colour[k] = match paint {
                            Paint::Flat(rgb) => rgb,
                            Paint::Smooth { values: v, range, shade: factor } => {
                                let value =
                                    (w[0] as f64 * v[0] + w[1] as f64 * v[1] + w[2] as f64 * v[2]) * inverse_area;
                                shade(colour(normalise(value, range.0, range.1)), factor)
                            }
                        };
                    }
                }
                for e in 0..3 {
                    w[e] += step_x[e];
                }
            }
            for e in 0..3 {
                w_row[e] += step_y[e];
            }
        }
    }

    /// Copies the raster into `image` at (x, y), each pixel the mean of its `s` × `s` samples.
    fn resolve_into(&self, image: &mut Image, x: usize, y: usize, s: usize) {
        let (w, h) = (self.width / s, self.height / s);
        for py in 0..h {
            for px in 0..w {
                let mut sum = [0u32; 3];
                for sy in 0..s {
                    let row = (py * s + sy) * self.width;
                    for sx in 0..s {
                        let c = self.colour[row + px * s + sx];
                        for k in 0..3 {
                            sum[k] += c[k] as u32;
                        }
                    }
                }
                let n = (s * s) as u32;
                let mean = sum.map(|v| ((v + n / 2) / n) as u8);
                image.set((x + px) as i64, (y + py) as i64, mean);
            }
        }
    }
}

/// Where the drawing and the colour bar lie in the picture, pixels.
#[derive(Clone, Copy, Debug)]
struct Layout {
    area_x: usize,
    area_y: usize,
    area_w: usize,
    area_h: usize,
    bar_x: i64,
    bar_y: i64,
    bar_h: i64,
}

impl Layout {
    fn new(opts: &MeshViewOpts, low: f64, high: f64, label: &str) -> Result<Layout> {
        let s = opts.font_scale as i64;
        let title = if opts.title.is_empty() { 0 } else { CAP_HEIGHT as i64 * (s + 1) + 8 * s };
        let top = 8 * s + title + CAP_HEIGHT as i64 * s + 6 * s;
        let bottom = 10 * s;
        let bar_h = opts.height as i64 - top - bottom;
        let probe = ColourBar {
            x: 0,
            y: 0,
            width: (BAR_WIDTH * opts.font_scale) as i64,
            height: bar_h.max(1),
            low,
            high,
            label,
            marks: &[],
            font_scale: opts.font_scale,
        };
        let label_overhang = (super::font::text_width(label, opts.font_scale) as i64 - probe.width).max(0) / 2;
        let right = probe.total_width().max(probe.width + label_overhang) + 8 * s;
        let bar_x = opts.width as i64 - right;
        let area_x = 8 * s;
        let area_w = bar_x - 12 * s - area_x - label_overhang;
        if area_w < 16 || bar_h < 16 {
            return Err(Error::InvalidParameter(format!(
                "mesh view: a picture of {} × {} pixels leaves no room for the drawing",
                opts.width, opts.height
            )));
        }
        Ok(Layout {
            area_x: area_x as usize,
            area_y: top as usize,
            area_w: area_w as usize,
            area_h: bar_h as usize,
            bar_x,
            bar_y: top,
            bar_h,
        })
    }

    fn bar<'a>(&self, low: f64, high: f64, label: &'a str, font_scale: usize) -> ColourBar<'a> {
        ColourBar {
            x: self.bar_x,
            y: self.bar_y,
            width: (BAR_WIDTH * font_scale) as i64,
            height: self.bar_h,
            low,
            high,
            label,
            marks: &[],
            font_scale,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::DMat4;
    use crate::primitives::{geodesic_sphere, rectangle};
    use crate::render::image::read_png;

    /// A view straight down (+z towards the eye, +y up the picture).
    fn from_above() -> MeshViewOpts {
        MeshViewOpts { view_direction: DVec3::Z, up: DVec3::Y, ..MeshViewOpts::default() }
    }

    /// The mesh moved by `offset`.
    fn moved(mut mesh: Mesh, offset: DVec3) -> Mesh {
        mesh.transform(DMat4::from_translation(offset));
        mesh
    }

    /// Number of pixels of `image` that are exactly `colour`.
    fn count(image: &Image, colour: Rgb) -> usize {
        image.pixels.iter().filter(|&&p| p == colour).count()
    }

    #[test]
    fn rectangle_seen_from_above_fills_its_region_with_its_shade() {
        // A 2 m × 1 m rectangle of one value on a bar from 0 to 1: the map's colour at 0.25, lit at
        // |n·l| for n = +z.
        let mesh = rectangle(2.0, 1.0, 4, 2).unwrap();
        let values = vec![0.25; mesh.len()];
        let opts = MeshViewOpts { range: Some((0.0, 1.0)), ..from_above() };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("view.png");
        mesh_view(&mesh, &values, &opts).unwrap().save_png(&path).unwrap();
        let image = read_png(&path);
        assert_eq!((image.width, image.height), (800, 800));
        let camera = Camera::new(&mesh, &opts).unwrap();
        let expected = triangle_colour(0.25, (0.0, 1.0), DVec3::Z, camera.light);
        assert_eq!(expected, shade(colour(0.25), AMBIENT + (1.0 - AMBIENT) * camera.light.z));
        // The rectangle spans 94 % of the drawing's width, centred (the tighter side for 2:1).
        let layout = Layout::new(&opts, 0.0, 1.0, "value").unwrap();
        let half_w = 0.94 * layout.area_w as f64 / 2.0;
        let half_h = half_w / 2.0;
        let (cx, cy) =
            (layout.area_x as f64 + layout.area_w as f64 / 2.0, layout.area_y as f64 + layout.area_h as f64 / 2.0);
        let mut inside = 0;
        for y in layout.area_y..layout.area_y + layout.area_h {
            for x in layout.area_x..layout.area_x + layout.area_w {
                let (dx, dy) = ((x as f64 + 0.5 - cx).abs(), (y as f64 + 0.5 - cy).abs());
                let p = image.get(x, y).unwrap();
                if dx < half_w - 1.0 && dy < half_h - 1.0 {
                    assert_eq!(p, expected, "inside at ({x}, {y})");
                    inside += 1;
                } else if dx > half_w + 1.0 || dy > half_h + 1.0 {
                    assert_eq!(p, WHITE, "outside at ({x}, {y})");
                }
            }
        }
        assert!(inside as f64 > 0.95 * 4.0 * half_w * half_h, "{inside}");
        // The colour bar's ends are the colour map's ends.
        let bar = layout.bar(0.0, 1.0, "value", 2);
        let x = (bar.x + bar.width / 2) as usize;
        assert_eq!(image.get(x, bar.y as usize), Some(colour(1.0)));
        assert_eq!(image.get(x, (bar.y + bar.height - 1) as usize), Some(colour(0.0)));
    }

    #[test]
    fn smooth_values_run_across_the_mesh_from_corner_means() {
        // A value that rises with x by cell: flat, one colour a cell column; smooth, a gradient
        // whose colours lie between the ends and change little from pixel to pixel.
        let mesh = rectangle(2.0, 1.0, 4, 2).unwrap();
        let values: Vec<f64> = (0..mesh.len())
            .map(|t| {
                let [a, b, c] = mesh.triangle(t);
                ((a.x + b.x + c.x) / 3.0 + 1.0) / 2.0
            })
            .collect();
        let flat_opts = MeshViewOpts { range: Some((0.0, 1.0)), supersample: 1, ..from_above() };
        let smooth_opts = MeshViewOpts { smooth: true, ..flat_opts.clone() };
        let flat = mesh_view(&mesh, &values, &flat_opts).unwrap();
        let smooth = mesh_view(&mesh, &values, &smooth_opts).unwrap();
        let layout = Layout::new(&flat_opts, 0.0, 1.0, "value").unwrap();
        let y = layout.area_y + layout.area_h / 2;
        let row = |image: &Image| -> Vec<Rgb> {
            (layout.area_x..layout.area_x + layout.area_w)
                .map(|x| image.get(x, y).unwrap())
                .filter(|&p| p != WHITE)
                .collect()
        };
        let distinct = |pixels: &[Rgb]| pixels.iter().collect::<std::collections::BTreeSet<_>>().len();
        let (flat_row, smooth_row) = (row(&flat), row(&smooth));
        assert!(distinct(&flat_row) <= 8, "flat: {}", distinct(&flat_row));
        assert!(distinct(&smooth_row) > 40, "smooth: {}", distinct(&smooth_row));
        let step = |pixels: &[Rgb]| {
            pixels
                .windows(2)
                .map(|w| (0..3).map(|k| (w[0][k] as i32 - w[1][k] as i32).abs()).max().unwrap())
                .max()
                .unwrap()
        };
        assert!(step(&smooth_row) < step(&flat_row) / 3, "{} against {}", step(&smooth_row), step(&flat_row));
        // A NaN triangle stays grey, and its neighbours' corners ignore it.
        let mut with_nan = values.clone();
        with_nan[0] = f64::NAN;
        let corners = corner_values(&mesh, &with_nan);
        assert!(corners.iter().all(|c| c.is_finite()) && corners.iter().all(|&c| (0.0..=1.0).contains(&c)));
        let image = mesh_view(&mesh, &with_nan, &smooth_opts).unwrap();
        let greys = (layout.area_y..layout.area_y + layout.area_h)
            .flat_map(|y| (layout.area_x..layout.area_x + layout.area_w).map(move |x| (x, y)))
            .filter(|&(x, y)| image.get(x, y).is_some_and(|p| p[0] == p[1] && p[1] == p[2] && p != WHITE))
            .count();
        assert!(greys > 1000, "{greys} grey pixels of the NaN triangle");
    }

    #[test]
    fn halves_of_different_value_take_their_own_colours_on_their_own_sides() {
        // 4 × 2 cells, 16 triangles; triangles of the cells with x < 0 get 0, the others 1.
        let mesh = rectangle(2.0, 1.0, 4, 2).unwrap();
        let values: Vec<f64> = (0..mesh.len())
            .map(|t| if mesh.triangle(t)[0].x.max(mesh.triangle(t)[1].x) <= 0.0 { 0.0 } else { 1.0 })
            .collect();
        let opts = MeshViewOpts { supersample: 1, ..from_above() };
        let image = mesh_view(&mesh, &values, &opts).unwrap();
        let camera = Camera::new(&mesh, &opts).unwrap();
        let layout = Layout::new(&opts, 0.0, 1.0, "value").unwrap();
        let (cx, cy) = (layout.area_x + layout.area_w / 2, layout.area_y + layout.area_h / 2);
        let quarter = layout.area_w / 4;
        assert_eq!(image.get(cx - quarter, cy), Some(triangle_colour(0.0, (0.0, 1.0), DVec3::Z, camera.light)));
        assert_eq!(image.get(cx + quarter, cy), Some(triangle_colour(1.0, (0.0, 1.0), DVec3::Z, camera.light)));
    }

    #[test]
    fn nearer_surface_hides_the_farther_whatever_the_order() {
        let low = rectangle(1.0, 1.0, 1, 1).unwrap();
        let high = moved(rectangle(1.0, 1.0, 1, 1).unwrap(), DVec3::new(0.0, 0.0, 1.0));
        for high_first in [true, false] {
            let mut mesh = if high_first { high.clone() } else { low.clone() };
            mesh.append(if high_first { &low } else { &high });
            let values: Vec<f64> =
                (0..mesh.len()).map(|t| if mesh.triangle(t)[0].z > 0.5 { 1.0 } else { 0.0 }).collect();
            for (view, visible) in [(DVec3::Z, 1.0), (-DVec3::Z, 0.0)] {
                let opts =
                    MeshViewOpts { view_direction: view, up: DVec3::Y, supersample: 1, ..MeshViewOpts::default() };
                let image = mesh_view(&mesh, &values, &opts).unwrap();
                let layout = Layout::new(&opts, 0.0, 1.0, "value").unwrap();
                let camera = Camera::new(&mesh, &opts).unwrap();
                let centre = image.get(layout.area_x + layout.area_w / 2, layout.area_y + layout.area_h / 2).unwrap();
                let expected = triangle_colour(visible, (0.0, 1.0), DVec3::Z, camera.light);
                assert_eq!(centre, expected, "high first {high_first}, view {view}");
            }
        }
    }

    #[test]
    fn perspective_shows_the_nearer_of_two_equal_squares_larger() {
        let far = moved(rectangle(1.0, 1.0, 1, 1).unwrap(), DVec3::new(-1.0, 0.0, 0.0));
        let mut mesh = moved(rectangle(1.0, 1.0, 1, 1).unwrap(), DVec3::new(1.0, 0.0, 2.0));
        mesh.append(&far);
        let values: Vec<f64> = (0..mesh.len()).map(|t| if mesh.triangle(t)[0].z > 1.0 { 1.0 } else { 0.0 }).collect();
        let sizes = |projection| {
            let opts = MeshViewOpts { projection, supersample: 1, ..from_above() };
            let image = mesh_view(&mesh, &values, &opts).unwrap();
            let light = Camera::new(&mesh, &opts).unwrap().light;
            let near = count(&image, triangle_colour(1.0, (0.0, 1.0), DVec3::Z, light));
            let far = count(&image, triangle_colour(0.0, (0.0, 1.0), DVec3::Z, light));
            (near as f64, far as f64)
        };
        let (near, far) = sizes(Projection::Orthographic);
        assert!((near / far - 1.0).abs() < 0.02, "{near} vs {far}");
        let (near, far) = sizes(Projection::Perspective { field_of_view_deg: 40.0 });
        // The eye is D = ρ / sin 20° above the box's centre (z = 1): heights D − 1 and D + 1 over the
        // squares, so their areas go as ((D + 1) / (D − 1))².
        let rho = 0.5 * DVec3::new(3.0, 1.0, 2.0).length();
        let d = rho / 20f64.to_radians().sin();
        let ratio = ((d + 1.0) / (d - 1.0)).powi(2);
        assert!((near / far / ratio - 1.0).abs() < 0.03, "{near} / {far} vs {ratio}");
    }

    #[test]
    fn sphere_is_brightest_towards_the_light() {
        // One value all over: only the Lambert term varies, from A at the rim to 1 facing the light.
        let mesh = geodesic_sphere(1.0, 24).unwrap();
        let opts = MeshViewOpts { supersample: 1, ..MeshViewOpts::default() };
        let image = mesh_view(&mesh, &vec![1.0; mesh.len()], &opts).unwrap();
        let layout = Layout::new(&opts, 0.9, 1.1, "value").unwrap();
        let camera = Camera::new(&mesh, &opts).unwrap();
        let lit = colour(0.5);
        let mut brightest = (0u32, 0usize, 0usize);
        for y in layout.area_y..layout.area_y + layout.area_h {
            for x in layout.area_x..layout.area_x + layout.area_w {
                let p = image.get(x, y).unwrap();
                if p != WHITE && p[1] as u32 > brightest.0 {
                    brightest = (p[1] as u32, x, y);
                }
            }
        }
        assert!(brightest.0 as f64 >= 0.98 * lit[1] as f64, "{brightest:?} vs {lit:?}");
        // The light's direction in the picture: right·l to the right, up'·l upwards.
        let (lx, ly) = (camera.light.dot(camera.right), camera.light.dot(camera.up));
        let (cx, cy) =
            (layout.area_x as f64 + layout.area_w as f64 / 2.0, layout.area_y as f64 + layout.area_h as f64 / 2.0);
        let (bx, by) = (brightest.1 as f64 - cx, cy - brightest.2 as f64);
        assert!(bx * lx > 0.0 && by * ly > 0.0, "brightest at ({bx}, {by}), light ({lx}, {ly})");
    }

    #[test]
    fn nan_triangles_are_grey_and_an_empty_mesh_is_a_picture() {
        let mesh = rectangle(1.0, 1.0, 2, 2).unwrap();
        let opts = from_above();
        let image = mesh_view(&mesh, &vec![f64::NAN; mesh.len()], &opts).unwrap();
        let light = Camera::new(&mesh, &opts).unwrap().light;
        let grey = shade(NAN_GREY, AMBIENT + (1.0 - AMBIENT) * light.z);
        let layout = Layout::new(&opts, 0.0, 1.0, "value").unwrap();
        assert_eq!(image.get(layout.area_x + layout.area_w / 2, layout.area_y + layout.area_h / 2), Some(grey));
        let empty = mesh_view(&Mesh::default(), &[], &MeshViewOpts::default()).unwrap();
        assert_eq!((empty.width, empty.height), (800, 800));
        assert_eq!(empty.get(20, 100), Some(WHITE));
    }

    #[test]
    fn degenerate_triangles_draw_nothing_and_a_flat_mesh_seen_edge_on_draws_no_area() {
        let mut mesh = rectangle(1.0, 1.0, 1, 1).unwrap();
        // Seen along y, the rectangle in z = 0 is a line.
        let opts = MeshViewOpts { view_direction: -DVec3::Y, supersample: 1, ..MeshViewOpts::default() };
        let image = mesh_view(&mesh, &vec![0.0; mesh.len()], &opts).unwrap();
        let layout = Layout::new(&opts, -1.0, 1.0, "value").unwrap();
        let area: usize = (layout.area_y..layout.area_y + layout.area_h)
            .map(|y| (layout.area_x..layout.area_x + layout.area_w).filter(|&x| image.get(x, y) != Some(WHITE)).count())
            .sum();
        assert!(area <= layout.area_w, "{area}");
        // A triangle with three equal corners.
        mesh.vertices.push(DVec3::ZERO);
        let v = mesh.vertices.len() as u32 - 1;
        mesh.triangles = vec![[v, v, v]];
        assert!(mesh_view(&mesh, &[1.0], &MeshViewOpts::default()).is_ok());
    }

    #[test]
    fn bad_input_is_an_invalid_parameter_naming_the_view() {
        let mesh = rectangle(1.0, 1.0, 1, 1).unwrap();
        let values = vec![0.0; mesh.len()];
        let mut out_of_range = mesh.clone();
        out_of_range.triangles[0][2] = 99;
        let mut infinite = mesh.clone();
        infinite.vertices[0].x = f64::INFINITY;
        let opts = MeshViewOpts::default();
        let cases: Vec<(&Mesh, &[f64], MeshViewOpts)> = vec![
            (&mesh, &values[1..], opts.clone()),
            (&out_of_range, &values, opts.clone()),
            (&infinite, &values, opts.clone()),
            (&mesh, &values, MeshViewOpts { view_direction: DVec3::ZERO, ..opts.clone() }),
            (&mesh, &values, MeshViewOpts { view_direction: DVec3::NAN, ..opts.clone() }),
            (&mesh, &values, MeshViewOpts { up: DVec3::ZERO, ..opts.clone() }),
            (
                &mesh,
                &values,
                MeshViewOpts { projection: Projection::Perspective { field_of_view_deg: 180.0 }, ..opts.clone() },
            ),
            (&mesh, &values, MeshViewOpts { supersample: 0, ..opts.clone() }),
            (&mesh, &values, MeshViewOpts { width: 40, height: 40, ..opts.clone() }),
            (&mesh, &values, MeshViewOpts { range: Some((1.0, 1.0)), ..opts.clone() }),
            (&mesh, &values, MeshViewOpts { width: 9000, height: 9000, supersample: 4, ..opts.clone() }),
        ];
        for (k, (mesh, values, opts)) in cases.into_iter().enumerate() {
            let error = mesh_view(mesh, values, &opts).unwrap_err();
            assert!(matches!(&error, Error::InvalidParameter(m) if m.starts_with("mesh view: ")), "case {k}: {error}");
        }
        // Up along the view: another up is taken.
        let along = MeshViewOpts { view_direction: DVec3::Z, up: DVec3::Z, ..opts };
        assert!(mesh_view(&mesh, &values, &along).is_ok());
    }

    #[test]
    fn random_odd_meshes_give_a_picture_or_an_invalid_parameter() {
        let mut rng = crate::rng::Pcg32::new(0x5EED, 11);
        let odd = [0.0, 1e300, -1e-300, 1e15, f64::INFINITY, f64::NAN];
        for _ in 0..200 {
            let vertex_count = 1 + (rng.next_u32() as usize) % 8;
            let mut coordinate = || {
                let k = rng.next_u32() as usize;
                if k % 8 == 0 {
                    odd[(k / 8) % odd.len()]
                } else {
                    (k % 100) as f64 / 10.0
                }
            };
            let vertices: Vec<DVec3> =
                (0..vertex_count).map(|_| DVec3::new(coordinate(), coordinate(), coordinate())).collect();
            let mut pick = |n: usize| (rng.next_u32() as usize) % n;
            let triangles: Vec<[u32; 3]> =
                (0..pick(10)).map(|_| [0; 3].map(|_| pick(vertices.len() + 1) as u32)).collect();
            let values: Vec<f64> =
                triangles.iter().map(|_| if pick(4) == 0 { odd[pick(odd.len())] } else { 1.0 }).collect();
            let mesh = Mesh { vertices, triangles, ..Mesh::default() };
            let projection = if pick(2) == 0 {
                Projection::Orthographic
            } else {
                Projection::Perspective { field_of_view_deg: 10.0 + pick(150) as f64 }
            };
            let view_direction = DVec3::new(pick(3) as f64 - 1.0, pick(3) as f64 - 1.0, pick(3) as f64 - 1.0);
            let opts = MeshViewOpts {
                width: 120,
                height: 100,
                projection,
                view_direction,
                font_scale: 1,
                ..MeshViewOpts::default()
            };
            match mesh_view(&mesh, &values, &opts) {
                Ok(image) => assert_eq!(image.pixels.len(), 120 * 100),
                Err(Error::InvalidParameter(m)) => assert!(m.starts_with("mesh view: "), "{m}"),
                Err(e) => panic!("{e}"),
            }
        }
    }

    #[test]
    fn same_input_gives_the_same_pixels() {
        let mesh = geodesic_sphere(0.5, 6).unwrap();
        let values: Vec<f64> = (0..mesh.len()).map(|t| (t % 7) as f64).collect();
        let opts =
            MeshViewOpts { projection: Projection::Perspective { field_of_view_deg: 30.0 }, ..MeshViewOpts::default() };
        assert_eq!(mesh_view(&mesh, &values, &opts).unwrap(), mesh_view(&mesh, &values, &opts).unwrap());
    }
}
