//! The exact visible part of a triangle that an occlusion boundary crosses, in the image plane.
//!
//! Under a perspective projection, the projected solid angle of a surface is ∫ g(s, t) ds dt over its
//! image (g the pixel weight of [`super::raster`]). A triangle's visible part is its image minus the
//! images of the nearer triangles that overlap it: convex polygons subtracted from a convex polygon
//! leave convex pieces (at most three per subtraction), and the visible share is
//! Σ_k g(c_k) A_k / (g(c_T) A_T) over the pieces k (areas A, centroids c), exact for g constant over the
//! triangle and accurate to second order in its size otherwise.

use super::positive;

/// A point of the image plane.
pub(crate) type Point2 = [f64; 2];

/// A convex polygon of the image plane with at most [`MAX_CORNERS`] corners, counter-clockwise.
#[derive(Clone, Copy)]
pub(crate) struct Piece {
    corners: [Point2; MAX_CORNERS],
    len: usize,
}

/// Corners a piece may have: each cut adds at most one to a triangle's three; a piece that would
/// need more is dropped whole (see [`Clipper::overflowed`]).
const MAX_CORNERS: usize = 10;

impl Piece {
    /// The triangle, counter-clockwise (turned if given clockwise); `None` if degenerate.
    pub fn triangle(t: [Point2; 3]) -> Option<Piece> {
        let area2 = cross(t[0], t[1], t[2]);
        if !positive(area2.abs()) {
            return None;
        }
        let mut corners = [[0.0; 2]; MAX_CORNERS];
        corners[..3].copy_from_slice(&if area2 > 0.0 { t } else { [t[0], t[2], t[1]] });
        Some(Piece { corners, len: 3 })
    }

    /// A convex polygon (corners in order, either way round, at most [`MAX_CORNERS`]); `None` if
    /// degenerate.
    pub fn polygon(corners: &[Point2]) -> Option<Piece> {
        if corners.len() < 3 || corners.len() > MAX_CORNERS {
            return None;
        }
        let mut piece = Piece { corners: [[0.0; 2]; MAX_CORNERS], len: corners.len() };
        piece.corners[..corners.len()].copy_from_slice(corners);
        let area = piece.signed_area();
        if !positive(area.abs()) {
            return None;
        }
        if area < 0.0 {
            piece.corners[..corners.len()].reverse();
        }
        Some(piece)
    }

    /// The signed area, positive counter-clockwise.
    fn signed_area(&self) -> f64 {
        let p = self.points();
        let mut a = 0.0;
        for k in 1..p.len() - 1 {
            a += 0.5 * cross(p[0], p[k], p[k + 1]);
        }
        a
    }

    /// The corners, counter-clockwise.
    pub fn points(&self) -> &[Point2] {
        &self.corners[..self.len]
    }

    /// Area and centroid.
    #[cfg(test)]
    pub fn area_centroid(&self) -> (f64, Point2) {
        let p = self.points();
        let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for k in 1..p.len().saturating_sub(1) {
            let w = 0.5 * cross(p[0], p[k], p[k + 1]);
            a += w;
            cx += w * (p[0][0] + p[k][0] + p[k + 1][0]) / 3.0;
            cy += w * (p[0][1] + p[k][1] + p[k + 1][1]) / 3.0;
        }
        if a > 0.0 {
            (a, [cx / a, cy / a])
        } else {
            (0.0, p.first().copied().unwrap_or([0.0, 0.0]))
        }
    }

    /// The parts with e(p) = a·p + c ≥ 0 and < 0 (Sutherland–Hodgman on both sides).
    fn split(&self, normal: Point2, offset: f64) -> Result<(Option<Piece>, Option<Piece>), Overflow> {
        let p = self.points();
        let e = |q: Point2| normal[0] * q[0] + normal[1] * q[1] + offset;
        let keep = |piece: Piece| (piece.len >= 3 && piece.signed_area() > 0.0).then_some(piece);
        // Wholly on one side (the common case): the piece as it is.
        let inside_corners = p.iter().filter(|&&q| e(q) >= 0.0).count();
        if inside_corners == p.len() {
            return Ok((keep(*self), None));
        }
        if inside_corners == 0 {
            return Ok((None, keep(*self)));
        }
        let mut inside = Piece { corners: [[0.0; 2]; MAX_CORNERS], len: 0 };
        let mut outside = inside;
        for k in 0..p.len() {
            let (a, b) = (p[k], p[(k + 1) % p.len()]);
            let (ea, eb) = (e(a), e(b));
            if ea >= 0.0 {
                inside.push(a);
            }
            if ea < 0.0 {
                outside.push(a);
            }
            if (ea >= 0.0) != (eb >= 0.0) {
                let s = ea / (ea - eb);
                let q = [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s];
                inside.push(q);
                outside.push(q);
            }
        }
        if inside.len > MAX_CORNERS || outside.len > MAX_CORNERS {
            return Err(Overflow);
        }
        Ok((keep(inside), keep(outside)))
    }

    fn push(&mut self, q: Point2) {
        if self.len < MAX_CORNERS {
            self.corners[self.len] = q;
        }
        self.len += 1;
    }

    /// Box [s_lo, s_hi, t_lo, t_hi].
    fn bounds(&self) -> [f64; 4] {
        let mut b = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
        for p in self.points() {
            b = [b[0].min(p[0]), b[1].max(p[0]), b[2].min(p[1]), b[3].max(p[1])];
        }
        b
    }
}

/// A piece would need more than [`MAX_CORNERS`] corners.
struct Overflow;

/// Twice the signed area of (a, b, c).
#[inline]
fn cross(a: Point2, b: Point2, c: Point2) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// The pieces of `pieces` outside the triangle `occluder`, into `out`; returns false if a piece
/// would have had more than [`MAX_CORNERS`] corners.
fn subtract(pieces: &[Piece], occluder: &Piece, out: &mut Vec<Piece>) -> bool {
    out.clear();
    let o = occluder.points();
    let ob = occluder.bounds();
    for piece in pieces {
        let pb = piece.bounds();
        if pb[0] > ob[1] || pb[1] < ob[0] || pb[2] > ob[3] || pb[3] < ob[2] {
            out.push(*piece);
            continue;
        }
        let mut rest = Some(*piece);
        for k in 0..o.len() {
            let Some(r) = rest else { break };
            let (a, b) = (o[k], o[(k + 1) % o.len()]);
            // Inside the counter-clockwise occluder: left of every edge.
            let normal = [a[1] - b[1], b[0] - a[0]];
            let offset = -(normal[0] * a[0] + normal[1] * a[1]);
            let Ok((inside, outside)) = r.split(normal, offset) else { return false };
            if let Some(outside) = outside {
                out.push(outside);
            }
            rest = inside;
        }
        // What is left inside every edge is hidden.
    }
    true
}

/// Buffers for [`visible_share`].
#[derive(Default)]
pub(crate) struct Clipper {
    pieces: Vec<Piece>,
    next: Vec<Piece>,
    overflowed: bool,
}

impl Clipper {
    /// Starts from the whole of `target`.
    pub fn begin(&mut self, target: &Piece) {
        self.overflowed = false;
        self.pieces.clear();
        self.pieces.push(*target);
    }

    /// Takes `occluder` away from what is left; returns whether anything is left.
    pub fn take_away(&mut self, occluder: &Piece) -> bool {
        self.overflowed |= !subtract(&self.pieces, occluder, &mut self.next);
        std::mem::swap(&mut self.pieces, &mut self.next);
        !self.pieces.is_empty()
    }

    /// Whether a piece needed more corners than a piece holds since [`Clipper::begin`] (the result
    /// is then not to be trusted).
    pub fn overflowed(&self) -> bool {
        self.overflowed
    }

    /// What is left.
    pub fn left(&self) -> &[Piece] {
        &self.pieces
    }

    /// The box [s_lo, s_hi, t_lo, t_hi] around what is left.
    pub fn left_bounds(&self) -> [f64; 4] {
        let mut b = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
        for p in self.pieces.iter().flat_map(|p| p.points()) {
            b = [b[0].min(p[0]), b[1].max(p[0]), b[2].min(p[1]), b[3].max(p[1])];
        }
        b
    }

    /// The pieces of `target` left when `occluders` are subtracted.
    #[cfg(test)]
    #[allow(dead_code)]
    pub fn visible_pieces(&mut self, target: &Piece, occluders: &[Piece]) -> &[Piece] {
        self.pieces.clear();
        self.pieces.push(*target);
        for o in occluders {
            self.take_away(o);
            if self.pieces.is_empty() {
                break;
            }
        }
        &self.pieces
    }

    /// The visible share of `target` with `occluders` (image-plane triangles, nearer) subtracted,
    /// weighted by `weight` at each piece's centroid.
    #[cfg(test)]
    pub fn visible_share(&mut self, target: &Piece, occluders: &[Piece], weight: impl Fn(Point2) -> f64) -> f64 {
        let (area, centroid) = target.area_centroid();
        let whole = area * weight(centroid);
        if !positive(whole) {
            return 0.0;
        }
        self.pieces.clear();
        self.pieces.push(*target);
        for o in occluders {
            assert!(subtract(&self.pieces, o, &mut self.next));
            std::mem::swap(&mut self.pieces, &mut self.next);
            if self.pieces.is_empty() {
                return 0.0;
            }
        }
        let seen: f64 = self
            .pieces
            .iter()
            .map(|p| {
                let (a, c) = p.area_centroid();
                a * weight(c)
            })
            .sum();
        (seen / whole).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subtracting_overlapping_triangles_leaves_the_exact_area() {
        // The unit right triangle, minus the triangle over x ≥ 0.5 (area 1/8 of it), minus a
        // triangle covering all of y ≥ 0.5 (area 1/8): 1/2 − 1/8 − 1/8 + their overlap 0.
        let target = Piece::triangle([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
        let right = Piece::triangle([[0.5, -1.0], [3.0, -1.0], [0.5, 3.0]]).unwrap();
        let top = Piece::triangle([[-1.0, 0.5], [3.0, 0.5], [-1.0, 5.0]]).unwrap();
        let mut c = Clipper::default();
        let share = c.visible_share(&target, &[right, top], |_| 1.0);
        assert!((share - 0.5).abs() < 1e-12, "{share}");
        // Clockwise input is turned; a covering occluder hides all; no occluder hides nothing.
        let cw = Piece::triangle([[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]).unwrap();
        assert!((cw.area_centroid().0 - 0.5).abs() < 1e-15);
        let big = Piece::triangle([[-5.0, -5.0], [10.0, -5.0], [-5.0, 10.0]]).unwrap();
        assert_eq!(c.visible_share(&target, &[big], |_| 1.0), 0.0);
        assert_eq!(c.visible_share(&target, &[], |_| 1.0), 1.0);
        // Overlapping occluders are not counted twice: two equal halves.
        let half = Piece::triangle([[0.5, -1.0], [3.0, -1.0], [0.5, 3.0]]).unwrap();
        let share = c.visible_share(&target, &[half, half], |_| 1.0);
        assert!((share - 0.75).abs() < 1e-12, "{share}");
    }

    #[test]
    fn weights_follow_the_pieces() {
        // Weight 1 + x: the left half of the square [0,1]² cut by x = 0.5 is lighter.
        let target = Piece::triangle([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]).unwrap();
        let left = Piece::triangle([[-1.0, -1.0], [0.5, -1.0], [0.5, 5.0]]).unwrap();
        let mut c = Clipper::default();
        let share = c.visible_share(&target, &[left], |p| 1.0 + p[0]);
        // Visible: the part x > 0.5 of the triangle below the diagonal, area 3/8, centroid x = 7/9.
        let want = (3.0 / 8.0) * (1.0 + 7.0 / 9.0) / (0.5 * (1.0 + 2.0 / 3.0));
        assert!((share - want).abs() < 1e-12, "{share} against {want}");
    }
}
