//! A screen-space triangle rasteriser that keeps, per pixel, the nearest item, and per source
//! triangle the number of pixel centres it covers: the visible fraction of a triangle is the share
//! of its covered pixels that it wins.
//!
//! Triangles arrive as screen points (s, t) with a depth that is affine in (s, t) and larger for
//! nearer surfaces (1/z under a perspective projection, minus the distance along the view
//! direction under a parallel one). Coverage is decided at pixel centres by edge functions
//! e = A s + (B t + C) with A = t₀ − t₁, B = s₁ − s₀, C = s₀ t₁ − s₁ t₀, whose coefficients are
//! exact negatives for the two triangles of a shared edge; a centre exactly on an edge goes to one
//! side by the top-left rule (A > 0, or A = 0 and B > 0), so that no pixel of a mesh without gaps
//! is counted twice or lost.
//!
//! Each covered pixel centre also carries a weight: 1 under a parallel projection (each pixel is the
//! same projected area), and under a perspective one the projected solid angle of the pixel,
//! proportional to g = (h · (s, t, 1)) / (1 + s² + t²)² with h the receiver's normal in the view's
//! frame (cos θ dω for the direction (s, t, 1)); pixels where g < 0 lie below the receiver's tangent
//! plane and are dropped.

/// Item of a pixel nothing covers.
pub(crate) const EMPTY: u32 = u32::MAX;

/// A screen vertex: position and depth (larger is nearer).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ScreenPoint {
    pub s: f64,
    pub t: f64,
    pub depth: f64,
}

/// A grid of `columns` × `rows` square pixels of edge `pixel`, lower-left corner (s_min, t_min).
pub(crate) struct Raster {
    pub columns: usize,
    pub rows: usize,
    pub s_min: f64,
    pub t_min: f64,
    pub pixel: f64,
    /// Perspective weight plane h (`None`: parallel projection, weight 1).
    pub weight_plane: Option<[f64; 3]>,
    pub depth: Vec<f64>,
    pub items: Vec<u32>,
    inverse_pixel: f64,
    /// With `Some`, every drawn item is listed in the tiles (squares of [`TILE`] pixels) its screen
    /// box meets, to find what may overlap a triangle later.
    pub tiles: Option<Vec<Vec<u32>>>,
}

/// Pixels along a tile's edge.
pub(crate) const TILE: usize = 4;

/// A triangle narrower than this many pixels both ways counts its pixels.
const SMALL: f64 = 6.0;

impl Raster {
    pub fn new(columns: usize, rows: usize) -> Raster {
        Raster {
            columns,
            rows,
            s_min: -1.0,
            t_min: -1.0,
            pixel: 2.0 / columns.max(1) as f64,
            weight_plane: None,
            depth: vec![f64::NEG_INFINITY; columns * rows],
            items: vec![EMPTY; columns * rows],
            inverse_pixel: columns.max(1) as f64 / 2.0,
            tiles: None,
        }
    }

    /// Empties the buffers and places the window.
    pub fn reset(&mut self, s_min: f64, t_min: f64, pixel: f64, weight_plane: Option<[f64; 3]>) {
        self.s_min = s_min;
        self.t_min = t_min;
        self.pixel = pixel;
        self.inverse_pixel = 1.0 / pixel;
        self.weight_plane = weight_plane;
        self.depth.fill(f64::NEG_INFINITY);
        self.items.fill(EMPTY);
        if let Some(tiles) = &mut self.tiles {
            tiles.iter_mut().for_each(Vec::clear);
        }
    }

    /// Starts listing drawn items by tile.
    pub fn keep_tiles(&mut self) {
        if self.tiles.is_none() {
            self.tiles = Some(vec![Vec::new(); self.columns.div_ceil(TILE) * self.rows.div_ceil(TILE)]);
        }
    }

    /// Tile columns and rows whose squares meet the box [s_lo, s_hi] × [t_lo, t_hi].
    pub fn tile_window(&self, s_lo: f64, s_hi: f64, t_lo: f64, t_hi: f64) -> Option<(usize, usize, usize, usize)> {
        let (tc, tr) = (self.columns.div_ceil(TILE), self.rows.div_ceil(TILE));
        let scale = self.inverse_pixel / TILE as f64;
        let range = |lo: f64, hi: f64, count: usize| {
            let (a, b) = (lo * scale, hi * scale);
            if a.is_nan() || b.is_nan() || b < 0.0 || a >= count as f64 {
                return None;
            }
            Some((a.max(0.0) as usize, (b.min(count as f64 - 1.0)) as usize))
        };
        let (i0, i1) = range(s_lo - self.s_min, s_hi - self.s_min, tc)?;
        let (j0, j1) = range(t_lo - self.t_min, t_hi - self.t_min, tr)?;
        Some((i0, i1, j0, j1))
    }

    /// The items listed in tile (i, j).
    pub fn tile(&self, i: usize, j: usize) -> &[u32] {
        match &self.tiles {
            Some(tiles) => &tiles[j * self.columns.div_ceil(TILE) + i],
            None => &[],
        }
    }

    /// Centre of column `i`.
    #[inline]
    pub fn s_centre(&self, i: usize) -> f64 {
        self.s_min + (i as f64 + 0.5) * self.pixel
    }
    /// Centre of row `j`.
    #[inline]
    pub fn t_centre(&self, j: usize) -> f64 {
        self.t_min + (j as f64 + 0.5) * self.pixel
    }

    /// The pixel whose square holds (s, t), if inside the window.
    pub fn pixel_at(&self, s: f64, t: f64) -> Option<usize> {
        let i = ((s - self.s_min) / self.pixel).floor();
        let j = ((t - self.t_min) / self.pixel).floor();
        if i >= 0.0 && j >= 0.0 && (i as usize) < self.columns && (j as usize) < self.rows {
            Some(j as usize * self.columns + i as usize)
        } else {
            None
        }
    }

    /// Weight of the pixel centre (s, t): 1, or g under a perspective projection.
    #[inline]
    pub fn weight(&self, s: f64, t: f64) -> f64 {
        match self.weight_plane {
            None => 1.0,
            Some(h) => {
                let q = 1.0 + s * s + t * t;
                (h[0] * s + h[1] * t + h[2]) / (q * q)
            }
        }
    }

    /// Weight of pixel `p`.
    #[inline]
    pub fn pixel_weight(&self, p: usize) -> f64 {
        let (i, j) = (p % self.columns, p / self.columns);
        self.weight(self.s_centre(i), self.t_centre(j))
    }

    /// Pixel columns i0..=i1 and rows j0..=j1 whose centres lie in the box [s_lo, s_hi] × [t_lo, t_hi]
    /// grown by `margin` pixels, clamped to the window.
    pub fn pixel_window(
        &self,
        s_lo: f64,
        s_hi: f64,
        t_lo: f64,
        t_hi: f64,
        margin: usize,
    ) -> Option<(usize, usize, usize, usize)> {
        let inv = self.inverse_pixel;
        let m = margin as f64;
        let (i0, i1) =
            index_range((s_lo - self.s_min) * inv - 0.5 - m, (s_hi - self.s_min) * inv - 0.5 + m, self.columns)?;
        let (j0, j1) =
            index_range((t_lo - self.t_min) * inv - 0.5 - m, (t_hi - self.t_min) * inv - 0.5 + m, self.rows)?;
        Some((i0, i1, j0, j1))
    }

    /// Whether a sphere (camera-space centre `q`, radius `r`, perspective) is hidden: every pixel
    /// centre of its conservative screen box already holds a surface nearer than its nearest point.
    /// A box holding no pixel centre is not hidden.
    pub fn sphere_hidden(&self, q: glam::DVec3, r: f64) -> bool {
        let (z0, z1) = (q.z - r, q.z + r);
        if z0 <= 0.0 {
            return false;
        }
        let (s_lo, s_hi) = (((q.x - r) / z0).min((q.x - r) / z1), ((q.x + r) / z0).max((q.x + r) / z1));
        let (t_lo, t_hi) = (((q.y - r) / z0).min((q.y - r) / z1), ((q.y + r) / z0).max((q.y + r) / z1));
        let inv = 1.0 / self.pixel;
        let Some((i0, i1)) =
            index_range((s_lo - self.s_min) * inv - 0.5, (s_hi - self.s_min) * inv - 0.5, self.columns)
        else {
            return false;
        };
        let Some((j0, j1)) = index_range((t_lo - self.t_min) * inv - 0.5, (t_hi - self.t_min) * inv - 0.5, self.rows)
        else {
            return false;
        };
        let nearest = 1.0 / z0;
        for j in j0..=j1 {
            let row = &self.depth[j * self.columns + i0..=j * self.columns + i1];
            if row.iter().any(|&d| d.is_nan() || d <= nearest) {
                return false;
            }
        }
        true
    }

    /// Whether a triangle spanning `width` × `height` screen units is worth weighing pixel by pixel
    /// (else its pixels are counted: over a few pixels the weight hardly changes, and the visible
    /// share is a ratio).
    #[inline]
    pub fn worth_weighing(&self, width: f64, height: f64) -> bool {
        self.weight_plane.is_some() && width.max(height) * self.inverse_pixel >= SMALL
    }

    /// Scan-converts a triangle; returns the summed weight of the pixel centres it covers (with
    /// `weigh`; else their number) before the depth test. Pixels below the tangent plane are
    /// skipped; each covered pixel whose stored depth is smaller takes `item` and the depth.
    pub fn draw(&mut self, v: &[ScreenPoint; 3], item: u32, weigh: bool) -> f64 {
        // Pixel bounds of the screen box.
        let s_lo = v[0].s.min(v[1].s).min(v[2].s);
        let s_hi = v[0].s.max(v[1].s).max(v[2].s);
        let t_lo = v[0].t.min(v[1].t).min(v[2].t);
        let t_hi = v[0].t.max(v[1].t).max(v[2].t);
        let window = self.tiles.as_ref().and_then(|_| self.tile_window(s_lo, s_hi, t_lo, t_hi));
        if let (Some((i0, i1, j0, j1)), Some(tiles)) = (window, self.tiles.as_mut()) {
            {
                let columns = self.columns.div_ceil(TILE);
                for j in j0..=j1 {
                    for i in i0..=i1 {
                        tiles[j * columns + i].push(item);
                    }
                }
            }
        }
        // Padded by a hair: the exact edge tests decide.
        let (inv, pad) = (self.inverse_pixel, 1e-7);
        let s_range = ((s_lo - self.s_min) * inv - 0.5 - pad, (s_hi - self.s_min) * inv - 0.5 + pad);
        let t_range = ((t_lo - self.t_min) * inv - 0.5 - pad, (t_hi - self.t_min) * inv - 0.5 + pad);
        let Some((i0, i1)) = index_range(s_range.0, s_range.1, self.columns) else { return 0.0 };
        let Some((j0, j1)) = index_range(t_range.0, t_range.1, self.rows) else { return 0.0 };

        // Orientation: counter-clockwise on screen (a flip negates every coefficient exactly).
        let edge = |a: &ScreenPoint, b: &ScreenPoint| [a.t - b.t, b.s - a.s, a.s * b.t - b.s * a.t];
        let mut e = [edge(&v[1], &v[2]), edge(&v[2], &v[0]), edge(&v[0], &v[1])];
        let area2 = (v[1].s - v[0].s) * (v[2].t - v[0].t) - (v[2].s - v[0].s) * (v[1].t - v[0].t);
        if area2 == 0.0 || !area2.is_finite() {
            return 0.0;
        }
        if area2 < 0.0 {
            for k in &mut e {
                *k = [-k[0], -k[1], -k[2]];
            }
        }
        let top_left = |k: &[f64; 3]| k[0] > 0.0 || (k[0] == 0.0 && k[1] > 0.0);
        let tl = [top_left(&e[0]), top_left(&e[1]), top_left(&e[2])];

        // Depth plane d = ds s + dt t + d0 through the three vertices.
        let (ds, dt) = {
            let (a, b, c) = (&v[0], &v[1], &v[2]);
            let (e1s, e1t, e1d) = (b.s - a.s, b.t - a.t, b.depth - a.depth);
            let (e2s, e2t, e2d) = (c.s - a.s, c.t - a.t, c.depth - a.depth);
            ((e1d * e2t - e2d * e1t) / area2, (e2d * e1s - e1d * e2s) / area2)
        };
        let d0 = v[0].depth - ds * v[0].s - dt * v[0].t;

        let h = self.weight_plane.filter(|_| weigh);
        let tl = tl.map(u8::from);
        let mut covered = 0.0;
        for j in j0..=j1 {
            let t = self.t_centre(j);
            let row = [e[0][1] * t + e[0][2], e[1][1] * t + e[1][2], e[2][1] * t + e[2][2]];
            let depth_row = dt * t + d0;
            let base = j * self.columns;
            let t2 = 1.0 + t * t;
            for i in i0..=i1 {
                let s = self.s_centre(i);
                let e0 = e[0][0] * s + row[0];
                let e1 = e[1][0] * s + row[1];
                let e2 = e[2][0] * s + row[2];
                let inside = (u8::from(e0 > 0.0) | (u8::from(e0 == 0.0) & tl[0]))
                    & (u8::from(e1 > 0.0) | (u8::from(e1 == 0.0) & tl[1]))
                    & (u8::from(e2 > 0.0) | (u8::from(e2 == 0.0) & tl[2]));
                if inside == 0 {
                    continue;
                }
                let w = match h {
                    None => 1.0,
                    Some(h) => {
                        let q = t2 + s * s;
                        let w = (h[0] * s + h[1] * t + h[2]) / (q * q);
                        if w < 0.0 {
                            continue;
                        }
                        w
                    }
                };
                if let Some(plane) = self.weight_plane {
                    // Below the tangent plane (small triangles test the sign alone).
                    if h.is_none() && plane[0] * s + plane[1] * t + plane[2] < 0.0 {
                        continue;
                    }
                }
                covered += w;
                let d = ds * s + depth_row;
                let p = base + i;
                let nearer = d > self.depth[p];
                self.depth[p] = if nearer { d } else { self.depth[p] };
                self.items[p] = if nearer { item } else { self.items[p] };
            }
        }
        covered
    }
}

/// The integers k in [0, count) with `first` ≤ k ≤ `last`.
#[inline]
fn index_range(first: f64, last: f64, count: usize) -> Option<(usize, usize)> {
    let top = count as f64 - 1.0;
    if first.is_nan() || last.is_nan() || last < 0.0 || first > top {
        return None;
    }
    let (first, last) = (first.max(0.0), last.min(top));
    // Both are non-negative here: truncation is floor, and ceil is one more unless exact.
    let lo = first as usize + usize::from((first as usize as f64) < first);
    let hi = last as usize;
    (lo <= hi).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: f64, t: f64) -> ScreenPoint {
        ScreenPoint { s, t, depth: 1.0 }
    }

    #[test]
    fn a_square_of_two_triangles_covers_each_pixel_once() {
        // The square [-0.6, 0.6]² cut along a diagonal, on a 64² grid over [-1, 1]².
        let mut r = Raster::new(64, 64);
        r.reset(-1.0, -1.0, 2.0 / 64.0, None);
        let a = r.draw(&[p(-0.6, -0.6), p(0.6, -0.6), p(0.6, 0.6)], 0, false);
        let b = r.draw(&[p(-0.6, -0.6), p(0.6, 0.6), p(-0.6, 0.6)], 1, false);
        // Pixel centres inside [-0.6, 0.6]: 0.6 / (1/32) = 19.2 → 38 columns.
        assert_eq!(a + b, 38.0 * 38.0);
        let owned = r.items.iter().filter(|&&i| i != EMPTY).count() as f64;
        assert_eq!(owned, a + b);
    }

    #[test]
    fn the_nearer_triangle_wins_and_the_half_plane_cuts() {
        let mut r = Raster::new(32, 32);
        r.reset(-1.0, -1.0, 2.0 / 32.0, None);
        let far = [ScreenPoint { s: -1.0, t: -1.0, depth: 1.0 }, p(3.0, -1.0), p(-1.0, 3.0)];
        let near = [
            ScreenPoint { s: -1.0, t: -1.0, depth: 2.0 },
            ScreenPoint { s: 3.0, t: -1.0, depth: 2.0 },
            ScreenPoint { s: -1.0, t: 3.0, depth: 2.0 },
        ];
        assert_eq!(r.draw(&far, 0, false), 32.0 * 32.0);
        assert_eq!(r.draw(&near, 1, false), 32.0 * 32.0);
        assert!(r.items.iter().all(|&i| i == 1));
        // Only s ≥ 0 counts, with the perspective weight.
        r.reset(-1.0, -1.0, 2.0 / 32.0, Some([1.0, 0.0, 0.0]));
        let mut want = 0.0;
        for j in 0..32 {
            for i in 16..32 {
                want += r.weight(r.s_centre(i), r.t_centre(j));
            }
        }
        assert!((r.draw(&far, 0, true) - want).abs() < 1e-12 * want);
        assert_eq!(r.items.iter().filter(|&&i| i == 0).count(), 16 * 32);
    }
}
