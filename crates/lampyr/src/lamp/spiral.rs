//! Spiral (helical) compact fluorescent lamps: a tube wound as a single or double helix above an
//! optional base.
//!
//! The centre-line is drawn on the coil's cylinder (radius R = coil diameter / 2), in its
//! development (s = R θ, z), where a helix is a straight line at the helix angle
//! α = atan(pitch / (π × coil diameter)). From the base up: a straight vertical leg, a bend into
//! the helix, the rising strand (`turns` turns); for a double helix then a U bend at the top that
//! lays the tube half a pitch below itself (radius pitch · cos α / 4, drawn on the cylinder), the
//! descending strand interleaved with the rising one (half a turn fewer), a bend and a leg back
//! down to the base, so that both ends stand on the base on opposite sides of the axis. A single
//! helix ends at the top, closed by its cap.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::DVec2;

use super::centre_line::{CentreLine, CylinderChain};
use super::housing::Base;
use super::sweep::{tube_lamp_mesh, tube_lateral_area, tube_volume};
use super::{find_preset, mm, non_negative, positive, Resolution};
use crate::geometry::DVec3;
use crate::{Error, Mesh, Result};

/// How many strands a spiral lamp's tube makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase", try_from = "String")]
pub enum Winding {
    /// One strand rising from the base, its upper end capped.
    Single,
    /// Two interleaved strands joined by a U bend at the top, both ends at the base (as in
    /// commercial spiral lamps).
    #[default]
    Double,
}

impl Winding {
    /// The name used in scene files, on the command line and in Python.
    pub fn name(self) -> &'static str {
        match self {
            Winding::Single => "single",
            Winding::Double => "double",
        }
    }
}

impl TryFrom<String> for Winding {
    type Error = Error;
    fn try_from(s: String) -> Result<Winding> {
        [Winding::Single, Winding::Double]
            .into_iter()
            .find(|w| w.name() == s)
            .ok_or_else(|| Error::InvalidParameter(format!("winding must be \"single\" or \"double\", got {s:?}")))
    }
}

/// A spiral compact fluorescent lamp. Lengths in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct SpiralCfl {
    /// Outer diameter of the glass tube, m.
    pub tube_diameter: f64,
    /// Diameter of the helix the tube's centre-line follows, m (the lamp's outer diameter less
    /// one tube diameter).
    pub coil_diameter: f64,
    /// Rise of a strand over one turn, m. In a double helix neighbouring rings are half a pitch apart.
    pub pitch: f64,
    /// Turns of the rising strand (the descending strand of a double helix makes half a turn
    /// fewer); a double helix shows about 2 × turns rings from the side.
    pub turns: f64,
    pub winding: Winding,
    /// Length of the straight vertical legs between the base plane z = 0 and the bends into the helix, m.
    pub leg_length: f64,
    /// Centre-line radius of the bends from the legs into the helix, m.
    pub bend_radius: f64,
    /// The housing and screw cap below the tube; `None` for the tube alone.
    pub base: Option<Base>,
    pub resolution: Resolution,
    /// Rated electrical power of the preset, W (`None` for a custom lamp).
    pub nominal_power_w: Option<f64>,
    /// Rated luminous flux of the preset, lm (`None` for a custom lamp).
    pub nominal_flux_lm: Option<f64>,
}

/// A double spiral with typical dimensions (`docs/lamps.md`).
fn typical(power: f64, flux: f64, tube: f64, coil: f64, pitch: f64, turns: f64) -> SpiralCfl {
    SpiralCfl {
        tube_diameter: tube,
        coil_diameter: coil,
        pitch,
        turns,
        winding: Winding::Double,
        leg_length: 0.004,
        bend_radius: tube,
        base: Some(Base::default()),
        resolution: Resolution::default(),
        nominal_power_w: Some(power),
        nominal_flux_lm: Some(flux),
    }
}

impl Default for SpiralCfl {
    /// The 23 W (1,500 lm class) spiral: [`SpiralCfl::preset`]`("23W")`.
    fn default() -> Self {
        SpiralCfl::presets().into_iter().find(|(n, _)| *n == "23W").map(|(_, p)| p).expect("the 23W preset exists")
    }
}

impl SpiralCfl {
    /// The presets by name: typical double spirals of the 15 W, 20 W and 23 W classes
    /// (≈ 900, 1,200 and 1,500 lm). Dimensions are typical values, not datasheet quotes:
    /// `docs/lamps.md` gives the reasoning and sources.
    pub fn presets() -> Vec<(&'static str, SpiralCfl)> {
        vec![
            ("15W", typical(15.0, 900.0, 0.009, 0.038, 0.023, 3.0)),
            ("20W", typical(20.0, 1200.0, 0.0095, 0.042, 0.024, 3.25)),
            ("23W", typical(23.0, 1500.0, 0.010, 0.045, 0.025, 3.5)),
        ]
    }

    /// The preset called `name` ("15W", "20W", "23W"; case, spaces and dashes ignored).
    pub fn preset(name: &str) -> Result<SpiralCfl> {
        find_preset("spiral", name, &SpiralCfl::presets())
    }

    /// Helix angle α = atan(pitch / (π × coil diameter)), rad: the strands' slope to the horizontal.
    pub fn helix_angle(&self) -> f64 {
        (self.pitch / (PI * self.coil_diameter)).atan()
    }

    /// Radius of the U bend at the top of a double helix, in the development: pitch · cos α / 4, m.
    pub fn top_bend_radius(&self) -> f64 {
        self.pitch * self.helix_angle().cos() / 4.0
    }

    /// The centre-line, from the end at θ = 0 (on +x) up the rising strand.
    pub(crate) fn centre_line(&self) -> CentreLine {
        let radius = 0.5 * self.coil_diameter;
        let alpha = self.helix_angle();
        let into_helix = FRAC_PI_2 - alpha;
        let rising = TAU * radius * self.turns / alpha.cos();
        let mut chain = CylinderChain::new(radius, DVec2::ZERO, FRAC_PI_2);
        chain.line(self.leg_length).arc(self.bend_radius, -into_helix).line(rising);
        if self.winding == Winding::Double {
            // The descending strand ends half a turn on from the rising strand's start, at the
            // height where that strand started, so that its bend and leg mirror the first ones.
            let descending = TAU * radius * (self.turns - 0.5) / alpha.cos() + 0.5 * self.pitch * alpha.sin();
            chain.arc(self.top_bend_radius(), -PI).line(descending).arc(self.bend_radius, into_helix);
            chain.line(self.leg_length);
        }
        chain.finish()
    }

    /// Length of the tube's centre-line, m (exact: the sum of its pieces' lengths).
    pub fn centre_line_length_m(&self) -> f64 {
        self.centre_line().length()
    }

    /// Lateral area of the tube, π × tube diameter × centre-line length, m² (exact for a tube
    /// around any centre-line whose curvature stays below 2 / tube diameter): the emitting area.
    pub fn tube_area_m2(&self) -> f64 {
        tube_lateral_area(self.tube_diameter, self.centre_line_length_m())
    }

    /// Volume of the tube, π (tube diameter / 2)² × centre-line length, m³.
    pub fn tube_volume_m3(&self) -> f64 {
        tube_volume(self.tube_diameter, self.centre_line_length_m())
    }

    /// Rated luminous flux of the preset, lm.
    pub fn nominal_flux_lm(&self) -> Option<f64> {
        self.nominal_flux_lm
    }

    /// Diameter of the tube's footprint on the base, m: the coil's outer diameter.
    pub fn footprint_diameter(&self) -> f64 {
        self.coil_diameter + self.tube_diameter
    }

    /// The smallest pitch (m) for which neighbouring rings keep clear of each other (their
    /// centre-lines at least one tube diameter apart) and, for a double helix, the top bend
    /// stays wider than the tube, with the other parameters as they are.
    pub fn min_pitch(&self) -> f64 {
        let clear = smallest(|p| self.with_pitch(p).rings_clear(), self.tube_diameter);
        match self.winding {
            Winding::Single => clear,
            Winding::Double => clear.max(smallest(|p| self.with_pitch(p).top_bend_ok(), self.tube_diameter)),
        }
    }

    fn with_pitch(&self, pitch: f64) -> SpiralCfl {
        SpiralCfl { pitch, base: None, ..self.clone() }
    }

    /// Least distance between the centre-lines of neighbouring rings, m.
    pub fn ring_clearance(&self) -> f64 {
        let offset = match self.winding {
            Winding::Single => self.pitch,
            Winding::Double => 0.5 * self.pitch,
        };
        ring_clearance(0.5 * self.coil_diameter, self.pitch, offset)
    }

    fn rings_clear(&self) -> bool {
        self.ring_clearance() >= self.tube_diameter
    }

    /// Whether the top bend's curvature, at most sqrt(1/ρ² + 1/R²) (geodesic and normal parts),
    /// stays below 2 / tube diameter.
    fn top_bend_ok(&self) -> bool {
        let curvature = (self.top_bend_radius().powi(-2) + (0.5 * self.coil_diameter).powi(-2)).sqrt();
        curvature * 0.5 * self.tube_diameter < 1.0
    }

    /// The smallest radius (exclusive) of the bends into the helix, m: their curvature, at most
    /// sqrt(1/ρ² + cos⁴α / R²), must stay below 2 / tube diameter.
    pub fn min_bend_radius(&self) -> f64 {
        let r = 0.5 * self.tube_diameter;
        let normal = self.helix_angle().cos().powi(2) / (0.5 * self.coil_diameter);
        1.0 / (r.powi(-2) - normal * normal).sqrt()
    }

    /// The largest radius of the bends into the helix, m: a bend reaches round the axis by
    /// bend_radius · (1 − sin α) (in the development), which must stay within half a turn for a
    /// double helix (or the two bends would run under each other) and a whole turn for a single one.
    pub fn max_bend_radius(&self) -> f64 {
        let reach = match self.winding {
            Winding::Single => TAU,
            Winding::Double => PI,
        } * 0.5
            * self.coil_diameter;
        reach / (1.0 - self.helix_angle().sin())
    }

    /// Checks the parameters; the message names the parameter at fault and its limit.
    pub fn validate(&self) -> Result<()> {
        positive("spiral tube_diameter", self.tube_diameter)?;
        positive("spiral coil_diameter", self.coil_diameter)?;
        positive("spiral pitch", self.pitch)?;
        non_negative("spiral leg_length", self.leg_length)?;
        positive("spiral bend_radius", self.bend_radius)?;
        if !(self.turns.is_finite() && self.turns >= 1.0) {
            return Err(Error::InvalidParameter(format!("spiral turns must be at least 1, got {}", self.turns)));
        }
        let (d, coil) = (self.tube_diameter, self.coil_diameter);
        if coil <= d {
            return Err(Error::InvalidParameter(format!(
                "spiral coil_diameter {} must exceed the tube_diameter {} (the tube would cross the axis)",
                mm(coil),
                mm(d)
            )));
        }
        let winding = match self.winding {
            Winding::Single => "single",
            Winding::Double => "double",
        };
        let for_what = format!("a {winding} helix of tube diameter {} on a {} coil", mm(d), mm(coil));
        if !self.rings_clear() {
            return Err(Error::InvalidParameter(format!(
                "spiral pitch {} is below its limit {} for {for_what}: neighbouring rings would touch",
                mm(self.pitch),
                mm(self.min_pitch())
            )));
        }
        if self.winding == Winding::Double && !self.top_bend_ok() {
            return Err(Error::InvalidParameter(format!(
                "spiral pitch {} is below its limit {} for {for_what}: the U bend at the top (radius \
                 pitch · cos α / 4 = {}) would be tighter than the tube",
                mm(self.pitch),
                mm(self.min_pitch()),
                mm(self.top_bend_radius())
            )));
        }
        if self.bend_radius <= self.min_bend_radius() {
            return Err(Error::InvalidParameter(format!(
                "spiral bend_radius {} must exceed {} for {for_what} (the bend into the helix would fold the tube)",
                mm(self.bend_radius),
                mm(self.min_bend_radius())
            )));
        }
        if self.bend_radius > self.max_bend_radius() {
            return Err(Error::InvalidParameter(format!(
                "spiral bend_radius {} must be at most {} for {for_what} (the bend into the helix would \
                 reach round the axis under the other end's)",
                mm(self.bend_radius),
                mm(self.max_bend_radius())
            )));
        }
        self.resolution.validate()?;
        if let Some(base) = &self.base {
            base.validate(self.footprint_diameter())?;
        }
        Ok(())
    }

    /// The lamp's mesh: the tube (objects "tube" and "tube-ends", materials "phosphor" and
    /// "end-cap"), then the base ("base", "housing") if any; closed, facing outward, m.
    pub fn mesh(&self) -> Result<Mesh> {
        self.validate()?;
        // The first vertex of each ring faces away from the axis at the start.
        let base = self.base.as_ref().map(|b| (b, self.footprint_diameter()));
        tube_lamp_mesh("spiral-cfl", &self.centre_line(), self.tube_diameter, &self.resolution, Some(DVec3::X), base)
    }
}

/// Least distance (m) from a point of a helix of `radius` and `pitch` (m) to the ring above it:
/// the same helix raised by `offset` (m; the pitch for a single helix, half of it for a double
/// one), within half a turn either side: min over |u| ≤ π of
/// sqrt(2R²(1 − cos u) + (offset + pitch · u / 2π)²). The ring below is as far, by symmetry.
fn ring_clearance(radius: f64, pitch: f64, offset: f64) -> f64 {
    let rise = pitch / TAU;
    let squared = |u: f64| 2.0 * radius * radius * (1.0 - u.cos()) + (offset + rise * u).powi(2);
    // A coarse scan, then golden-section search in the best cell.
    let n = 4096;
    let h = TAU / n as f64;
    let best = (0..=n).map(|i| h * i as f64 - PI).min_by(|a, b| squared(*a).total_cmp(&squared(*b))).unwrap_or(0.0);
    let (mut a, mut b) = (best - h, best + h);
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (c, d) = (b - golden * (b - a), a + golden * (b - a));
        if squared(c) < squared(d) {
            b = d;
        } else {
            a = c;
        }
    }
    squared(0.5 * (a + b)).sqrt().min(squared(best).sqrt())
}

/// The smallest value (m) at which `ok` holds, `ok` being false near zero and true from some
/// value on; `hint` is a first guess of the scale. Bisection to 1e-12 relative.
fn smallest(ok: impl Fn(f64) -> bool, hint: f64) -> f64 {
    let mut high = hint;
    for _ in 0..200 {
        if ok(high) {
            break;
        }
        high *= 2.0;
    }
    let mut low = 0.0;
    while high - low > 1e-12 * high {
        let mid = 0.5 * (low + high);
        if ok(mid) {
            high = mid;
        } else {
            low = mid;
        }
    }
    high
}

#[cfg(test)]
mod tests {
    use super::super::check::{closed_surface, find_self_intersection, object_area, signed_volume};
    use super::*;

    fn coarse(mut lamp: SpiralCfl, around: usize) -> SpiralCfl {
        lamp.resolution = Resolution::around(around);
        lamp
    }

    #[test]
    fn presets_and_default() {
        let names: Vec<&str> = SpiralCfl::presets().iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["15W", "20W", "23W"]);
        assert_eq!(SpiralCfl::default(), SpiralCfl::preset("23w").unwrap());
        let default = SpiralCfl::default();
        assert_eq!((default.nominal_power_w, default.nominal_flux_lm()), (Some(23.0), Some(1500.0)));
        assert_eq!(SpiralCfl::preset("15 W").unwrap().nominal_flux_lm(), Some(900.0));
        assert!(SpiralCfl::preset("100W").unwrap_err().to_string().contains("15W, 20W, 23W"));
        for (name, lamp) in SpiralCfl::presets() {
            lamp.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            // 9–12 mm tubes on 35–50 mm coils, 6–8 rings, 20–30 W per metre of tube.
            assert!((0.009..=0.012).contains(&lamp.tube_diameter), "{name}");
            assert!((0.035..=0.050).contains(&lamp.coil_diameter), "{name}");
            assert!((6.0..=8.0).contains(&(2.0 * lamp.turns)), "{name}");
            let watts_per_metre = lamp.nominal_power_w.unwrap() / lamp.centre_line_length_m();
            assert!((20.0..=30.0).contains(&watts_per_metre), "{name}: {watts_per_metre} W/m");
        }
    }

    #[test]
    fn the_double_helix_comes_back_to_the_base_opposite_its_start() {
        let lamp = SpiralCfl::default();
        let line = lamp.centre_line();
        let (gap, angle) = line.join_errors();
        assert!(gap < 1e-15 && angle < 1e-12, "{gap} {angle}");
        let radius = 0.5 * lamp.coil_diameter;
        let (start, start_tangent) = line.start();
        let (end, end_tangent) = line.end();
        assert!((start - DVec3::new(radius, 0.0, 0.0)).length() < 1e-15);
        assert!((end - DVec3::new(-radius, 0.0, 0.0)).length() < 1e-12, "{end}");
        assert!((start_tangent - DVec3::Z).length() < 1e-15);
        assert!((end_tangent + DVec3::Z).length() < 1e-12);
        // The length, piece by piece: two legs, two bends into the helix, the strands, the top bend.
        let alpha = lamp.helix_angle();
        let into = lamp.bend_radius * (FRAC_PI_2 - alpha);
        let rising = TAU * radius * lamp.turns / alpha.cos();
        let descending = TAU * radius * (lamp.turns - 0.5) / alpha.cos() + 0.5 * lamp.pitch * alpha.sin();
        let expected = 2.0 * (lamp.leg_length + into) + rising + descending + PI * lamp.top_bend_radius();
        assert!((lamp.centre_line_length_m() - expected).abs() < 1e-14);
        // The strands are half a pitch apart: at the start's angle, the ring above is P/2 higher.
        let z1 = lamp.leg_length + lamp.bend_radius * alpha.cos();
        let stations = line.stations(1e-4);
        let above = stations
            .iter()
            .filter(|s| s.point.z > z1 + 0.25 * lamp.pitch && s.point.z < z1 + 0.75 * lamp.pitch)
            .min_by(|a, b| (a.point.y.atan2(a.point.x)).abs().total_cmp(&(b.point.y.atan2(b.point.x)).abs()))
            .unwrap();
        let rise_at_start = 0.5 * lamp.pitch - lamp.pitch / TAU * (lamp.bend_radius * (1.0 - alpha.sin()) / radius);
        assert!((above.point.z - z1 - rise_at_start).abs() < 2e-5, "{}", above.point.z - z1);
    }

    #[test]
    fn the_mesh_is_closed_outward_named_and_holds_the_tube_volume() {
        let lamp = coarse(SpiralCfl::default(), 16);
        let m = lamp.mesh().unwrap();
        m.check().unwrap();
        closed_surface(&m).unwrap();
        let objects: Vec<&str> = m.objects.iter().map(|o| o.name.as_str()).collect();
        assert_eq!(objects, ["tube", "tube-ends", "base"]);
        let materials: Vec<&str> = m.materials.iter().map(|o| o.name.as_str()).collect();
        assert_eq!(materials, ["phosphor", "end-cap", "housing"]);
        // Every tube triangle is phosphor, every cap triangle end-cap, every base one housing.
        assert!((0..m.len()).all(|t| m.triangle_object[t] == m.triangle_material[t]));
        // The tube alone: its volume is the swept 16-gon's, A₁₆ × L.
        let tube = m.select(|t| m.triangle_object[t] < 2);
        closed_surface(&tube).unwrap();
        let r = 0.5 * lamp.tube_diameter;
        let section = 8.0 * r * r * (TAU / 16.0).sin();
        let expected = section * lamp.centre_line_length_m();
        let volume = signed_volume(&tube);
        assert!((volume - expected).abs() / expected < 2e-3, "{volume} vs {expected}");
        assert!(signed_volume(&m) > volume);
        // Standing on z = 0, coil within its diameter.
        let bounds = tube.bounds();
        assert!(bounds.min.z.abs() < 1e-12, "{}", bounds.min.z);
        assert!(bounds.max.x <= 0.5 * lamp.footprint_diameter() + 1e-12);
    }

    #[test]
    fn the_tube_area_converges_to_the_swept_area() {
        let lamp = SpiralCfl { base: None, ..SpiralCfl::default() };
        let exact = lamp.tube_area_m2();
        let mut last = f64::INFINITY;
        for around in [6, 12, 24, 48] {
            let m = coarse(lamp.clone(), around).mesh().unwrap();
            let area = object_area(&m, "tube").unwrap();
            let error = (exact - area) / exact;
            assert!(error > 0.0 && error < last, "{around}: {error}");
            // The inscribed polygon's perimeter deficit, (π/n)²/6, dominates.
            let polygon = (PI / around as f64).powi(2) / 6.0;
            assert!((error - polygon).abs() < 0.3 * polygon + 1e-4, "{around}: {error} vs {polygon}");
            last = error;
        }
        assert!(last < 1e-3);
    }

    #[test]
    fn no_part_of_the_tube_crosses_another() {
        let mut lamps: Vec<SpiralCfl> = SpiralCfl::presets().into_iter().map(|(_, l)| l).collect();
        lamps.push(SpiralCfl { winding: Winding::Single, ..SpiralCfl::default() });
        // Just above the limits: tight pitch and tight bends.
        for winding in [Winding::Double, Winding::Single] {
            let tight = SpiralCfl { winding, ..SpiralCfl::default() };
            let tight = SpiralCfl { pitch: 1.02 * tight.min_pitch(), ..tight };
            lamps.push(SpiralCfl { bend_radius: 1.05 * tight.min_bend_radius(), ..tight.clone() });
            // Wide bends that reach nearly round to the other leg.
            lamps.push(SpiralCfl { bend_radius: 0.98 * tight.max_bend_radius(), ..tight });
        }
        for lamp in lamps {
            let lamp = coarse(lamp, 12);
            lamp.validate().unwrap();
            let m = lamp.mesh().unwrap();
            assert_eq!(find_self_intersection(&m), None, "{lamp:?}");
        }
    }

    #[test]
    fn sections_of_the_centre_line_far_apart_along_it_are_a_tube_diameter_apart() {
        for lamp in [SpiralCfl::default(), SpiralCfl { winding: Winding::Single, ..SpiralCfl::default() }] {
            let lamp = SpiralCfl { pitch: 1.01 * lamp.min_pitch(), ..lamp };
            let stations = lamp.centre_line().stations(5e-4);
            // Beyond half a turn of the widest bend, sections are neighbours no more.
            let apart = PI * lamp.bend_radius.max(lamp.top_bend_radius());
            let mut least = f64::INFINITY;
            for (i, a) in stations.iter().enumerate() {
                for b in &stations[i + 1..] {
                    if b.sigma - a.sigma > apart {
                        least = least.min((a.point - b.point).length());
                    }
                }
            }
            // No closer than a tube diameter, and as close as the rings are to each other.
            assert!(least >= lamp.tube_diameter * (1.0 - 1e-3), "{:?}: {least}", lamp.winding);
            assert!((least - lamp.ring_clearance()).abs() < 1e-3 * least, "{:?}: {least}", lamp.winding);
        }
    }

    #[test]
    fn limits_of_pitch_and_bend() {
        let double = SpiralCfl::default();
        let single = SpiralCfl { winding: Winding::Single, ..SpiralCfl::default() };
        let d = double.tube_diameter;
        // Chords are shorter than arcs: the limit is at least the tube diameter (two for a double
        // helix), and close to it for this gentle helix angle.
        assert!(single.min_pitch() >= d && single.min_pitch() < 1.01 * d, "{}", single.min_pitch());
        assert!(double.min_pitch() >= 2.0 * d && double.min_pitch() < 2.1 * d, "{}", double.min_pitch());
        let at = SpiralCfl { pitch: single.min_pitch(), ..single.clone() };
        assert!((at.ring_clearance() - d).abs() < 1e-9 * d);
        // The bend limit is a little above the tube radius (the coil's curvature adds).
        assert!(double.min_bend_radius() > 0.5 * d && double.min_bend_radius() < 0.52 * d);
    }

    #[test]
    fn invalid_parameters_are_refused_with_their_limits() {
        let lamp = SpiralCfl::default();
        let err = SpiralCfl { pitch: 0.015, ..lamp.clone() }.validate().unwrap_err().to_string();
        let limit = mm(lamp.min_pitch());
        assert!(err.contains("spiral pitch 15 mm is below its limit") && err.contains(&limit), "{err}");
        let err = SpiralCfl { pitch: 0.009, winding: Winding::Single, ..lamp.clone() }.validate().unwrap_err();
        assert!(err.to_string().contains("single helix"), "{err}");
        let err = SpiralCfl { coil_diameter: 0.009, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("coil_diameter 9 mm must exceed the tube_diameter 10 mm"), "{err}");
        let err = SpiralCfl { bend_radius: 0.004, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("bend_radius 4 mm must exceed 5."), "{err}");
        let err = SpiralCfl { bend_radius: 0.1, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("bend_radius 100 mm must be at most 8"), "{err}");
        let err = SpiralCfl { turns: 0.5, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("turns must be at least 1"), "{err}");
        let err = SpiralCfl { tube_diameter: f64::NAN, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("tube_diameter"), "{err}");
        let err = SpiralCfl { leg_length: -0.001, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("leg_length"), "{err}");
        assert!(matches!(SpiralCfl { pitch: 0.0, ..lamp }.mesh(), Err(Error::InvalidParameter(_))));
    }
}
