//! A luminous intensity distribution I(C, γ) in cd on a grid of C planes and γ angles.
//!
//! Its length (about 700 lines) is a third tests: the conventions, symmetries and interpolation
//! below are checked against each other in one place.
//!
//! # Convention: the CIE C-γ system (type C photometry)
//!
//! In the luminaire's photometric frame, the z axis points up; γ = 0° is straight down along −z (nadir),
//! γ = 90° is horizontal and γ = 180° straight up (zenith). The C planes are half-planes through the
//! z axis: C = 0° contains +x, C = 90° contains +y (counter-clockwise seen from above, as in IES
//! LM-63 type C and EULUMDAT). The unit direction of (C, γ) is
//!
//! d(C, γ) = (sin γ cos C, sin γ sin C, −cos γ)
//!
//! ([`direction`]; its inverse is [`angles`]). All angles of this module are in degrees.
//!
//! # Grid, symmetry and interpolation
//!
//! Intensities are given at the nodes of a grid of C planes (strictly increasing, over the range that
//! the [`Symmetry`] requires) and γ angles (strictly increasing within [0°, 180°], not necessarily
//! uniform). Between nodes I is bilinear in (C, γ); outside the γ range of the grid it is 0 (a file
//! measured over 0–90° says nothing is emitted upwards).
//!
//! # Flux
//!
//! Φ = ∮ I dω = ∫₀^{2π} ∫₀^π I(C, γ) sin γ dγ dC, evaluated exactly for the bilinear interpolant:
//! in C by the trapezoid rule (exact for I linear in C between planes), in γ by the product rule
//! ∫ (I_j φ_j + I_{j+1} φ_{j+1}) sin γ dγ over each interval [γ_j, γ_{j+1}] of width h, with the hat
//! functions φ worked out in closed form:
//!
//! ∫ φ_{j+1} sin γ dγ = (sin γ_{j+1} − sin γ_j)/h − cos γ_{j+1},
//! ∫ φ_j sin γ dγ = cos γ_j − (sin γ_{j+1} − sin γ_j)/h,
//!
//! so the rule is exact for any I piecewise-linear in γ times sin γ (a uniform I gives 4π I to rounding;
//! I₀ cos γ on the lower hemisphere gives π I₀ up to the interpolation error of cos, O(h²)).

use std::f64::consts::PI;

use crate::geometry::DVec3;
use crate::{Error, Result};

/// Tolerance on angles read from files or computed by folding, degrees.
pub(crate) const ANGLE_TOLERANCE: f64 = 1e-6;

/// Symmetry of a distribution about the vertical axis, and so the C planes that are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Symmetry {
    /// Rotationally symmetric about the vertical axis: one plane, C = 0°, stands for all.
    Rotational,
    /// Symmetric about both the C0–C180 and the C90–C270 planes: C from 0° to 90° is stored;
    /// I(C) = I(180° − C) = I(180° + C) = I(360° − C).
    Quadrant,
    /// Symmetric about the C0–C180 plane: C from 0° to 180° is stored; I(C) = I(360° − C).
    PlaneC0C180,
    /// Symmetric about the C90–C270 plane: C from 90° to 270° is stored; I(C) = I(180° − C).
    PlaneC90C270,
    /// No symmetry: C from 0° up to 360° (360° itself optional; below it, the last plane is
    /// interpolated towards C = 0° across the gap).
    None,
}

impl Symmetry {
    /// The first and last stored C planes this symmetry requires, degrees (for `None`, the last
    /// may be anywhere in [0°, 360°]).
    pub fn c_range(self) -> (f64, f64) {
        match self {
            Symmetry::Rotational => (0.0, 0.0),
            Symmetry::Quadrant => (0.0, 90.0),
            Symmetry::PlaneC0C180 => (0.0, 180.0),
            Symmetry::PlaneC90C270 => (90.0, 270.0),
            Symmetry::None => (0.0, 360.0),
        }
    }

    /// How many copies of the stored range make up the full circle (1 for `Rotational`, whose
    /// single plane is swept over 2π instead).
    fn copies(self) -> f64 {
        match self {
            Symmetry::Quadrant => 4.0,
            Symmetry::PlaneC0C180 | Symmetry::PlaneC90C270 => 2.0,
            Symmetry::Rotational | Symmetry::None => 1.0,
        }
    }

    /// The stored C (degrees) whose intensities equal those at `c` (any angle, degrees).
    pub fn fold(self, c: f64) -> f64 {
        let c = c.rem_euclid(360.0);
        match self {
            Symmetry::Rotational => 0.0,
            Symmetry::Quadrant => {
                let half = if c > 180.0 { 360.0 - c } else { c };
                if half > 90.0 {
                    180.0 - half
                } else {
                    half
                }
            }
            Symmetry::PlaneC0C180 => {
                if c > 180.0 {
                    360.0 - c
                } else {
                    c
                }
            }
            Symmetry::PlaneC90C270 => {
                if c < 90.0 {
                    180.0 - c
                } else if c > 270.0 {
                    540.0 - c
                } else {
                    c
                }
            }
            Symmetry::None => c,
        }
    }
}

/// The unit direction of (C, γ) in the photometric frame: (sin γ cos C, sin γ sin C, −cos γ);
/// γ = 0° is nadir (−z), C = 0° lies along +x and C = 90° along +y. Angles in degrees.
pub fn direction(c: f64, gamma: f64) -> DVec3 {
    let (sin_c, cos_c) = c.to_radians().sin_cos();
    let (sin_g, cos_g) = gamma.to_radians().sin_cos();
    DVec3::new(sin_g * cos_c, sin_g * sin_c, -cos_g)
}

/// The angles (C, γ) in degrees of a direction in the photometric frame (need not be unit):
/// C in [0°, 360°), γ in [0°, 180°]. On the vertical axis (and for the zero vector) C is 0°.
pub fn angles(direction: DVec3) -> (f64, f64) {
    let d = direction.normalize_or_zero();
    if d == DVec3::ZERO {
        return (0.0, 0.0);
    }
    let gamma = (-d.z).clamp(-1.0, 1.0).acos().to_degrees();
    let c = if d.x == 0.0 && d.y == 0.0 { 0.0 } else { d.y.atan2(d.x).to_degrees().rem_euclid(360.0) };
    // rem_euclid can round a tiny negative angle up to exactly 360.
    (if c >= 360.0 { 0.0 } else { c }, gamma)
}

/// The luminous flux through one γ zone of a distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZonalFlux {
    /// Lower bound of the zone, degrees from nadir.
    pub gamma_from: f64,
    /// Upper bound of the zone, degrees from nadir.
    pub gamma_to: f64,
    /// Flux Φ = ∫_C ∫_{γ_from}^{γ_to} I sin γ dγ dC through the zone, lm (lm per klm of lamp flux
    /// for a distribution in cd/klm).
    pub flux: f64,
}

/// A luminous intensity distribution I(C, γ) on a grid: cd (or cd/klm where said), C planes and
/// γ angles in degrees. See the [module documentation](self) for the conventions.
#[derive(Clone, Debug, PartialEq)]
pub struct IntensityDistribution {
    symmetry: Symmetry,
    c_angles: Vec<f64>,
    gamma_angles: Vec<f64>,
    /// Plane-major: the intensity at (c_angles[i], gamma_angles[j]) is `values[i * n_gamma + j]`.
    values: Vec<f64>,
}

fn strictly_increasing(angles: &[f64]) -> bool {
    angles.windows(2).all(|w| w[1] > w[0])
}

impl IntensityDistribution {
    /// A distribution from its grid: `values[i * gamma_angles.len() + j]` is the intensity (cd) at
    /// C = `c_angles[i]`, γ = `gamma_angles[j]` (degrees). The C planes must be strictly increasing over
    /// the range of [`Symmetry::c_range`] (first and last exactly there, within 10⁻⁶°; `None` starts at
    /// 0° and ends at or below 360°); the γ angles strictly increasing within [0°, 180°]; the values
    /// finite and non-negative.
    pub fn new(symmetry: Symmetry, c_angles: Vec<f64>, gamma_angles: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        let bad = |m: String| Err(Error::InvalidParameter(format!("intensity distribution: {m}")));
        if gamma_angles.is_empty() || c_angles.is_empty() {
            return bad("needs at least one C plane and one γ angle".into());
        }
        if let Some(g) = gamma_angles.iter().find(|g| !(-ANGLE_TOLERANCE..=180.0 + ANGLE_TOLERANCE).contains(*g)) {
            return bad(format!("γ angle {g}° is outside [0°, 180°]"));
        }
        if !strictly_increasing(&gamma_angles) {
            return bad("γ angles must increase strictly".into());
        }
        if let Some(c) = c_angles.iter().find(|c| !c.is_finite()) {
            return bad(format!("C angle {c} is not a finite number"));
        }
        if !strictly_increasing(&c_angles) {
            return bad("C angles must increase strictly".into());
        }
        let (first, last) = symmetry.c_range();
        let (c0, cn) = (c_angles[0], c_angles[c_angles.len() - 1]);
        let near = |a: f64, b: f64| (a - b).abs() <= ANGLE_TOLERANCE;
        let fits = match symmetry {
            Symmetry::Rotational => c_angles.len() == 1 && near(c0, 0.0),
            Symmetry::None => near(c0, 0.0) && cn <= 360.0 + ANGLE_TOLERANCE,
            _ => near(c0, first) && near(cn, last),
        };
        if !fits {
            return bad(match symmetry {
                Symmetry::Rotational => {
                    format!("a rotational distribution has the single plane C = 0°, not {c_angles:?}")
                }
                Symmetry::None => format!("C planes must run from 0° to at most 360°, not {c0}° to {cn}°"),
                _ => format!("{symmetry:?} symmetry stores C from {first}° to {last}°, not {c0}° to {cn}°"),
            });
        }
        let expected = c_angles.len().checked_mul(gamma_angles.len());
        if expected != Some(values.len()) {
            return bad(format!(
                "{} C planes × {} γ angles need {} values, not {}",
                c_angles.len(),
                gamma_angles.len(),
                c_angles.len().saturating_mul(gamma_angles.len()),
                values.len()
            ));
        }
        if let Some((k, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite() || **v < 0.0) {
            let (i, j) = (k / gamma_angles.len(), k % gamma_angles.len());
            return bad(format!(
                "intensity {v} at C {}°, γ {}° is not a finite non-negative number",
                c_angles[i], gamma_angles[j]
            ));
        }
        let gamma_angles = gamma_angles.into_iter().map(|g| g.clamp(0.0, 180.0)).collect();
        Ok(IntensityDistribution { symmetry, c_angles, gamma_angles, values })
    }

    /// A distribution sampled from `intensity(c, γ)` (cd; degrees) on uniform steps: C over the range
    /// of the symmetry (`None`: 0° to 360° − `c_step`; `Rotational`: C = 0° alone, `c_step` unused),
    /// γ from 0° to 180°. Each step must divide its range into at most 10⁵ whole intervals.
    pub fn from_fn(
        symmetry: Symmetry,
        c_step: f64,
        gamma_step: f64,
        intensity: impl Fn(f64, f64) -> f64,
    ) -> Result<Self> {
        let steps = |range: f64, step: f64, what: &str| -> Result<usize> {
            let n = range / step;
            if step.is_nan() || step <= 0.0 || !n.is_finite() || (n - n.round()).abs() > 1e-9 || n.round() > 1e5 {
                return Err(Error::InvalidParameter(format!(
                    "intensity distribution: the {what} step {step}° does not divide {range}°"
                )));
            }
            Ok(n.round() as usize)
        };
        let ng = steps(180.0, gamma_step, "γ")?;
        let gamma_angles: Vec<f64> = (0..=ng).map(|j| 180.0 * j as f64 / ng as f64).collect();
        let (first, last) = symmetry.c_range();
        let c_angles: Vec<f64> = match symmetry {
            Symmetry::Rotational => vec![0.0],
            Symmetry::None => {
                let nc = steps(360.0, c_step, "C")?;
                (0..nc).map(|i| 360.0 * i as f64 / nc as f64).collect()
            }
            _ => {
                let nc = steps(last - first, c_step, "C")?;
                (0..=nc).map(|i| first + (last - first) * i as f64 / nc as f64).collect()
            }
        };
        let values =
            c_angles.iter().flat_map(|&c| gamma_angles.iter().map(move |&g| (c, g))).map(|(c, g)| intensity(c, g));
        let values = values.collect();
        Self::new(symmetry, c_angles, gamma_angles, values)
    }

    /// The same intensity `candela` (cd) in every direction: one plane, γ = 0° and 180°.
    pub fn uniform(candela: f64) -> Result<Self> {
        Self::new(Symmetry::Rotational, vec![0.0], vec![0.0, 180.0], vec![candela, candela])
    }

    /// The symmetry, which says which C planes are stored.
    pub fn symmetry(&self) -> Symmetry {
        self.symmetry
    }
    /// The stored C planes, degrees, increasing.
    pub fn c_angles(&self) -> &[f64] {
        &self.c_angles
    }
    /// The γ angles, degrees from nadir, increasing.
    pub fn gamma_angles(&self) -> &[f64] {
        &self.gamma_angles
    }
    /// All intensities, cd, plane-major (`values()[i * gamma_angles().len() + j]`).
    pub fn values(&self) -> &[f64] {
        &self.values
    }
    /// The intensities of stored plane `i` at every γ angle, cd.
    pub fn plane(&self, i: usize) -> &[f64] {
        let n = self.gamma_angles.len();
        &self.values[i * n..(i + 1) * n]
    }
    /// The largest intensity on the grid, cd.
    pub fn max_intensity(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }

    /// Every intensity multiplied by `factor` (a candela multiplier, a ballast factor, a flux scale).
    pub fn scaled(&self, factor: f64) -> Self {
        let mut out = self.clone();
        out.values.iter_mut().for_each(|v| *v *= factor);
        out
    }

    /// This distribution (cd) in cd/klm of `lamp_flux` (lm): I × 1000 / Φ_lamp, as EULUMDAT stores it.
    pub fn to_cd_per_klm(&self, lamp_flux: f64) -> Result<Self> {
        if !(lamp_flux > 0.0 && lamp_flux.is_finite()) {
            return Err(Error::InvalidParameter(format!("lamp flux {lamp_flux} lm must be positive")));
        }
        Ok(self.scaled(1000.0 / lamp_flux))
    }

    /// This distribution, read as cd/klm, in cd for lamps of flux `lamp_flux` (lm): I × Φ_lamp / 1000.
    pub fn from_cd_per_klm(&self, lamp_flux: f64) -> Result<Self> {
        if !(lamp_flux > 0.0 && lamp_flux.is_finite()) {
            return Err(Error::InvalidParameter(format!("lamp flux {lamp_flux} lm must be positive")));
        }
        Ok(self.scaled(lamp_flux / 1000.0))
    }

    /// Luminous intensity at (C, γ) in degrees (any C; γ in [0°, 180°]), cd: bilinear between grid
    /// nodes after folding C by the symmetry; 0 outside the γ range of the grid.
    pub fn intensity_at(&self, c: f64, gamma: f64) -> f64 {
        let gamma = gamma.clamp(0.0, 180.0);
        let (g_first, g_last) = (self.gamma_angles[0], self.gamma_angles[self.gamma_angles.len() - 1]);
        if gamma < g_first - ANGLE_TOLERANCE || gamma > g_last + ANGLE_TOLERANCE {
            return 0.0;
        }
        let (j, t) = locate(&self.gamma_angles, gamma);
        let in_plane = |i: usize| {
            let p = self.plane(i);
            if t == 0.0 {
                p[j]
            } else {
                p[j] * (1.0 - t) + p[j + 1] * t
            }
        };
        if self.c_angles.len() == 1 {
            return in_plane(0);
        }
        let c = self.symmetry.fold(c);
        let last = self.c_angles.len() - 1;
        if self.symmetry == Symmetry::None && c > self.c_angles[last] {
            // Across the gap from the last plane to C = 360° (= the first plane).
            let s = (c - self.c_angles[last]) / (360.0 - self.c_angles[last]);
            return in_plane(last) * (1.0 - s) + in_plane(0) * s;
        }
        let (i, s) = locate(&self.c_angles, c);
        if s == 0.0 {
            in_plane(i)
        } else {
            in_plane(i) * (1.0 - s) + in_plane(i + 1) * s
        }
    }

    /// Luminous intensity towards `direction` (photometric frame, need not be unit), cd.
    pub fn intensity(&self, direction: DVec3) -> f64 {
        let (c, gamma) = angles(direction);
        self.intensity_at(c, gamma)
    }

    /// Trapezoid weights in C of the stored planes, radians, summing to 2π over the full circle.
    fn c_weights(&self) -> Vec<f64> {
        let n = self.c_angles.len();
        if n == 1 {
            return vec![2.0 * PI];
        }
        let mut w = vec![0.0; n];
        for i in 0..n - 1 {
            let half = 0.5 * (self.c_angles[i + 1] - self.c_angles[i]).to_radians();
            w[i] += half;
            w[i + 1] += half;
        }
        if self.symmetry == Symmetry::None {
            let gap = 0.5 * (360.0 - self.c_angles[n - 1]).to_radians();
            w[n - 1] += gap;
            w[0] += gap;
        }
        let copies = self.symmetry.copies();
        w.iter_mut().for_each(|x| *x *= copies);
        w
    }

    /// Weights w_j with ∫_{from}^{to} I(γ) sin γ dγ = Σ_j w_j I_j for I linear between the γ nodes
    /// (and 0 outside them); bounds in degrees, weights in radians.
    fn gamma_weights(&self, from: f64, to: f64) -> Vec<f64> {
        let g = &self.gamma_angles;
        let mut w = vec![0.0; g.len()];
        let (from, to) = (from.to_radians(), to.to_radians());
        for j in 0..g.len().saturating_sub(1) {
            let (g0, g1) = (g[j].to_radians(), g[j + 1].to_radians());
            let (a, b) = (from.max(g0), to.min(g1));
            if b <= a {
                continue;
            }
            let h = g1 - g0;
            // ∫_a^b (γ − g0)/h sin γ dγ = [sin γ − (γ − g0) cos γ]_a^b / h.
            let antiderivative = |x: f64| x.sin() - (x - g0) * x.cos();
            let upper = (antiderivative(b) - antiderivative(a)) / h;
            let lower = (a.cos() - b.cos()) - upper;
            w[j] += lower;
            w[j + 1] += upper;
        }
        w
    }

    /// Flux through the zone γ ∈ [`gamma_from`, `gamma_to`] (degrees) over all C,
    /// Φ = ∫₀^{2π} ∫ I sin γ dγ dC, lm; exact for the bilinear interpolant (see the module notes).
    pub fn zonal_flux(&self, gamma_from: f64, gamma_to: f64) -> f64 {
        let wc = self.c_weights();
        let wg = self.gamma_weights(gamma_from, gamma_to);
        let n = self.gamma_angles.len();
        wc.iter()
            .enumerate()
            .map(|(i, &c_weight)| {
                c_weight * self.values[i * n..(i + 1) * n].iter().zip(&wg).map(|(v, w)| v * w).sum::<f64>()
            })
            .sum()
    }

    /// Total luminous flux Φ = ∮ I dω, lm.
    pub fn total_flux(&self) -> f64 {
        self.zonal_flux(0.0, 180.0)
    }

    /// Fluxes of consecutive zones of `zone_width` degrees from nadir (0–w, w–2w, ... up to 180°;
    /// the last zone is narrower when `zone_width` does not divide 180°), lm.
    pub fn zonal_fluxes(&self, zone_width: f64) -> Result<Vec<ZonalFlux>> {
        if !(zone_width > 0.0 && zone_width <= 180.0) {
            return Err(Error::InvalidParameter(format!("zone width {zone_width}° must be in (0°, 180°]")));
        }
        let zones = (180.0 / zone_width - 1e-9).ceil() as usize;
        Ok((0..zones)
            .map(|k| {
                let gamma_from = k as f64 * zone_width;
                let gamma_to = ((k + 1) as f64 * zone_width).min(180.0);
                ZonalFlux { gamma_from, gamma_to, flux: self.zonal_flux(gamma_from, gamma_to) }
            })
            .collect())
    }

    /// Fraction of the flux emitted downwards (γ < 90°), Φ(0°–90°)/Φ (0 for a dark distribution).
    pub fn downward_fraction(&self) -> f64 {
        let total = self.total_flux();
        if total > 0.0 {
            self.zonal_flux(0.0, 90.0) / total
        } else {
            0.0
        }
    }

    /// Fraction of the flux emitted upwards (γ > 90°), Φ(90°–180°)/Φ (0 for a dark distribution).
    pub fn upward_fraction(&self) -> f64 {
        let total = self.total_flux();
        if total > 0.0 {
            self.zonal_flux(90.0, 180.0) / total
        } else {
            0.0
        }
    }

    /// All C planes of the full circle, [0°, 360°), that the stored planes stand for under the
    /// symmetry (a stored plane and its mirror images, and 0° always), increasing; a rotational
    /// distribution gives [0°].
    pub fn full_c_angles(&self) -> Vec<f64> {
        let mut all: Vec<f64> = Vec::with_capacity(4 * self.c_angles.len());
        for &c in &self.c_angles {
            let images: &[f64] = match self.symmetry {
                Symmetry::Rotational | Symmetry::None => &[c],
                Symmetry::Quadrant => &[c, 180.0 - c, 180.0 + c, 360.0 - c],
                Symmetry::PlaneC0C180 => &[c, 360.0 - c],
                Symmetry::PlaneC90C270 => &[c, 180.0 - c],
            };
            all.extend(images.iter().map(|a| a.rem_euclid(360.0)).filter(|a| *a < 360.0 - ANGLE_TOLERANCE));
        }
        all.sort_by(f64::total_cmp);
        all.dedup_by(|a, b| (*a - *b).abs() <= ANGLE_TOLERANCE);
        // A C90–C270 grid without the C180 plane has no image at 0°; the interpolant is linear there.
        if all.first().is_some_and(|&c| c > ANGLE_TOLERANCE) {
            all.insert(0, 0.0);
        }
        all
    }

    /// The same distribution with no symmetry: planes at [`full_c_angles`](Self::full_c_angles), from
    /// 0° to below 360°, each holding the intensities of the stored plane it mirrors.
    pub fn to_no_symmetry(&self) -> Self {
        if self.symmetry == Symmetry::None {
            return self.clone();
        }
        let c_angles = self.full_c_angles();
        let values = c_angles
            .iter()
            .flat_map(|&c| self.gamma_angles.iter().map(move |&g| (c, g)))
            .map(|(c, g)| self.intensity_at(c, g))
            .collect();
        IntensityDistribution { symmetry: Symmetry::None, c_angles, gamma_angles: self.gamma_angles.clone(), values }
    }
}

/// The interval of sorted `nodes` (at least one) holding `x`, clamped to the ends: (i, t) with
/// x = nodes[i] + t (nodes[i + 1] − nodes[i]), t in [0, 1]; (0, 0) for a single node.
fn locate(nodes: &[f64], x: f64) -> (usize, f64) {
    let n = nodes.len();
    if n < 2 || x <= nodes[0] {
        return (0, 0.0);
    }
    if x >= nodes[n - 1] {
        return (n - 2, 1.0);
    }
    let i = nodes.partition_point(|&a| a <= x) - 1;
    (i, (x - nodes[i]) / (nodes[i + 1] - nodes[i]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Pcg32;

    const ALL: [Symmetry; 5] =
        [Symmetry::Rotational, Symmetry::Quadrant, Symmetry::PlaneC0C180, Symmetry::PlaneC90C270, Symmetry::None];

    #[test]
    fn directions_follow_the_c_gamma_convention_and_invert() {
        assert!((direction(0.0, 0.0) - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-15);
        assert!((direction(0.0, 90.0) - DVec3::X).length() < 1e-15);
        assert!((direction(90.0, 90.0) - DVec3::Y).length() < 1e-15);
        assert!((direction(270.0, 90.0) + DVec3::Y).length() < 1e-15);
        assert!((direction(123.0, 180.0) - DVec3::Z).length() < 1e-15);
        assert_eq!(angles(DVec3::new(0.0, 0.0, -2.0)), (0.0, 0.0));
        assert_eq!(angles(DVec3::Z), (0.0, 180.0));
        for c in [0.0, 10.0, 89.5, 180.0, 271.25, 359.0] {
            for g in [1.0, 45.0, 90.0, 135.0, 179.0] {
                let (c2, g2) = angles(3.0 * direction(c, g));
                assert!((c2 - c).abs() < 1e-9 && (g2 - g).abs() < 1e-9, "({c}, {g}) -> ({c2}, {g2})");
            }
        }
    }

    #[test]
    fn folding_maps_every_c_onto_the_stored_range_with_the_right_mirror() {
        for k in 0..720 {
            let c = k as f64 * 0.5;
            let q = Symmetry::Quadrant.fold(c);
            assert!((0.0..=90.0).contains(&q));
            assert!((Symmetry::Quadrant.fold(180.0 - c) - q).abs() < 1e-12);
            assert!((Symmetry::Quadrant.fold(360.0 - c) - q).abs() < 1e-12);
            let h = Symmetry::PlaneC0C180.fold(c);
            assert!((0.0..=180.0).contains(&h) && (Symmetry::PlaneC0C180.fold(360.0 - c) - h).abs() < 1e-12);
            let v = Symmetry::PlaneC90C270.fold(c);
            assert!((90.0..=270.0).contains(&v) && (Symmetry::PlaneC90C270.fold(180.0 - c) - v).abs() < 1e-12);
        }
        assert_eq!(Symmetry::PlaneC90C270.fold(0.0), 180.0);
        assert_eq!(Symmetry::PlaneC90C270.fold(300.0), 240.0);
        assert_eq!(Symmetry::Quadrant.fold(200.0), 20.0);
    }

    #[test]
    fn uniform_intensity_gives_four_pi_for_every_symmetry() {
        for sym in ALL {
            let d = IntensityDistribution::from_fn(sym, 7.5, 2.5, |_, _| 100.0).unwrap();
            assert!((d.total_flux() - 400.0 * PI).abs() < 1e-9, "{sym:?}: {}", d.total_flux());
            assert!((d.downward_fraction() - 0.5).abs() < 1e-12 && (d.upward_fraction() - 0.5).abs() < 1e-12);
        }
        let u = IntensityDistribution::uniform(3.0).unwrap();
        assert!((u.total_flux() - 12.0 * PI).abs() < 1e-12);
        assert_eq!(u.intensity(DVec3::new(0.3, -2.0, 0.1)), 3.0);
    }

    #[test]
    fn rule_is_exact_for_intensity_linear_in_gamma_on_a_nonuniform_grid() {
        // I = a + b γ (γ in radians): ∫₀^π (a + bγ) sin γ dγ = 2a + bπ, so Φ = 2π (2a + bπ).
        let (a, b) = (40.0, 25.0);
        let gammas = vec![0.0, 3.0, 10.0, 22.5, 40.0, 41.0, 90.0, 120.0, 175.0, 180.0];
        let values: Vec<f64> = gammas.iter().map(|g: &f64| a + b * g.to_radians()).collect();
        let d = IntensityDistribution::new(Symmetry::Rotational, vec![0.0], gammas, values).unwrap();
        let exact = 2.0 * PI * (2.0 * a + b * PI);
        assert!((d.total_flux() - exact).abs() < 1e-10 * exact, "{} vs {exact}", d.total_flux());
        // A zone whose bounds fall between nodes: ∫ (a + bγ) sin γ = [−a cos γ + b (sin γ − γ cos γ)].
        let primitive = |g: f64| -a * g.cos() + b * (g.sin() - g * g.cos());
        let (lo, hi) = (5.0f64.to_radians(), 100.0f64.to_radians());
        let zone = 2.0 * PI * (primitive(hi) - primitive(lo));
        assert!((d.zonal_flux(5.0, 100.0) - zone).abs() < 1e-10 * zone);
    }

    #[test]
    fn cosine_lower_hemisphere_gives_pi_i0_with_second_order_convergence() {
        let i0 = 1000.0;
        let cosine = |_: f64, g: f64| if g <= 90.0 { i0 * g.to_radians().cos().max(0.0) } else { 0.0 };
        let error = |step: f64| {
            let d = IntensityDistribution::from_fn(Symmetry::Quadrant, 15.0, step, cosine).unwrap();
            (d.total_flux() - PI * i0) / (PI * i0)
        };
        let (e5, e2_5, e1_25) = (error(5.0), error(2.5), error(1.25));
        // The chords of the concave cos lie below it: the error is −h²/12 to leading order.
        let h = 5.0f64.to_radians();
        assert!((e5 + h * h / 12.0).abs() < 0.05 * h * h / 12.0, "{e5}");
        assert!((e5 / e2_5 - 4.0).abs() < 0.05 && (e2_5 / e1_25 - 4.0).abs() < 0.05, "{e5} {e2_5} {e1_25}");
        assert!(error(0.5).abs() < 2e-5);
        let d = IntensityDistribution::from_fn(Symmetry::None, 30.0, 1.0, cosine).unwrap();
        // cos 90° rounds to 6e-17: the only upward light is that rounding.
        assert!(d.upward_fraction() < 1e-15);
        assert!((d.downward_fraction() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn quadrature_matches_fine_integration_of_the_interpolant_for_each_symmetry() {
        let mut rng = Pcg32::from_key(7);
        for sym in ALL {
            let (first, last) = sym.c_range();
            let mut c_angles = match sym {
                Symmetry::Rotational => vec![0.0],
                Symmetry::None => vec![0.0, 20.0, 75.0, 150.0, 200.0, 300.0],
                _ => vec![first, first + 0.3 * (last - first), first + 0.5 * (last - first), last],
            };
            c_angles.dedup();
            let gammas = vec![0.0, 15.0, 40.0, 90.0, 100.0, 150.0];
            let values: Vec<f64> = (0..c_angles.len() * gammas.len()).map(|_| 10.0 * rng.next_f64()).collect();
            let d = IntensityDistribution::new(sym, c_angles, gammas, values).unwrap();
            // Midpoint rule on a 1440 × 720 grid of the interpolant (I = 0 above γ = 150°).
            let (nc, ng) = (1440, 720);
            let (dc, dg) = (2.0 * PI / nc as f64, PI / ng as f64);
            let mut fine = 0.0;
            for i in 0..nc {
                for j in 0..ng {
                    let (c, g) = ((i as f64 + 0.5) * dc, (j as f64 + 0.5) * dg);
                    fine += d.intensity_at(c.to_degrees(), g.to_degrees()) * g.sin() * dc * dg;
                }
            }
            let exact = d.total_flux();
            assert!((fine - exact).abs() < 2e-3 * exact, "{sym:?}: {fine} vs {exact}");
            let zones: f64 = d.zonal_fluxes(10.0).unwrap().iter().map(|z| z.flux).sum();
            assert!((zones - exact).abs() < 1e-12 * exact);
        }
    }

    #[test]
    fn interpolation_is_bilinear_and_respects_each_symmetry() {
        let f = |c: f64, g: f64| 1.0 + c + 0.01 * g * g;
        let q = IntensityDistribution::from_fn(Symmetry::Quadrant, 10.0, 10.0, f).unwrap();
        assert_eq!(q.intensity_at(30.0, 40.0), f(30.0, 40.0));
        // Midway between nodes: the average of the four corners.
        let mid = (f(30.0, 40.0) + f(40.0, 40.0) + f(30.0, 50.0) + f(40.0, 50.0)) / 4.0;
        assert!((q.intensity_at(35.0, 45.0) - mid).abs() < 1e-12);
        for c in [35.0, 145.0, 215.0, 325.0] {
            assert!((q.intensity_at(c, 45.0) - mid).abs() < 1e-12, "C = {c}");
        }
        let v = IntensityDistribution::from_fn(Symmetry::PlaneC90C270, 15.0, 15.0, f).unwrap();
        assert!((v.intensity_at(30.0, 60.0) - f(150.0, 60.0)).abs() < 1e-12);
        assert!((v.intensity_at(330.0, 60.0) - f(210.0, 60.0)).abs() < 1e-12);
        // No symmetry, last plane below 360°: linear across the gap to C = 0°.
        let n = IntensityDistribution::from_fn(Symmetry::None, 90.0, 90.0, f).unwrap();
        assert!((n.intensity_at(315.0, 90.0) - 0.5 * (f(270.0, 90.0) + f(0.0, 90.0))).abs() < 1e-12);
        // A grid over 0–90° emits nothing upwards.
        let down =
            IntensityDistribution::new(Symmetry::Rotational, vec![0.0], vec![0.0, 90.0], vec![5.0, 5.0]).unwrap();
        assert_eq!(down.intensity_at(0.0, 90.0), 5.0);
        assert_eq!(down.intensity(DVec3::Z), 0.0);
        assert!((down.total_flux() - 10.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn unfolding_keeps_every_intensity() {
        let f = |c: f64, g: f64| 2.0 + (c * 0.1).sin() + g * 0.01;
        for sym in ALL {
            let d = IntensityDistribution::from_fn(sym, 15.0, 5.0, f).unwrap();
            let full = d.to_no_symmetry();
            assert_eq!(full.symmetry(), Symmetry::None);
            let expected_planes = match sym {
                Symmetry::Rotational => 1,
                _ => 24,
            };
            assert_eq!(full.c_angles().len(), expected_planes, "{sym:?}");
            assert!((full.total_flux() - d.total_flux()).abs() < 1e-9 * d.total_flux());
            for c in [0.0, 12.0, 100.0, 181.0, 275.0, 359.0] {
                assert!((full.intensity_at(c, 33.0) - d.intensity_at(c, 33.0)).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn cd_per_klm_conversion_inverts() {
        let d = IntensityDistribution::from_fn(Symmetry::PlaneC0C180, 30.0, 30.0, |c, g| 100.0 + c + g).unwrap();
        let rel = d.to_cd_per_klm(2500.0).unwrap();
        assert!((rel.intensity_at(30.0, 60.0) - 190.0 * 1000.0 / 2500.0).abs() < 1e-12);
        let back = rel.from_cd_per_klm(2500.0).unwrap();
        assert!(back.values().iter().zip(d.values()).all(|(a, b)| (a - b).abs() < 1e-12));
        assert!(d.to_cd_per_klm(0.0).is_err() && d.from_cd_per_klm(f64::NAN).is_err());
    }

    #[test]
    fn rejects_malformed_grids_with_a_reason() {
        let msg = |r: Result<IntensityDistribution>| r.unwrap_err().to_string();
        let g = vec![0.0, 90.0];
        assert!(msg(IntensityDistribution::new(Symmetry::Quadrant, vec![0.0, 45.0], g.clone(), vec![1.0; 4]))
            .contains("from 0° to 90°"));
        assert!(msg(IntensityDistribution::new(Symmetry::None, vec![0.0, 0.0], g.clone(), vec![1.0; 4]))
            .contains("increase strictly"));
        assert!(msg(IntensityDistribution::new(Symmetry::Rotational, vec![0.0], vec![0.0, 200.0], vec![1.0; 2]))
            .contains("outside"));
        assert!(msg(IntensityDistribution::new(Symmetry::Rotational, vec![0.0], g.clone(), vec![1.0; 3]))
            .contains("need 2 values, not 3"));
        assert!(msg(IntensityDistribution::new(Symmetry::Rotational, vec![0.0], g.clone(), vec![1.0, f64::NAN]))
            .contains("NaN at C 0°, γ 90°"));
        assert!(msg(IntensityDistribution::new(Symmetry::Rotational, vec![0.0], g, vec![1.0, -2.0])).contains("-2"));
        assert!(msg(IntensityDistribution::from_fn(Symmetry::None, 7.0, 5.0, |_, _| 1.0)).contains("does not divide"));
    }
}
