//! U-tube compact fluorescent lamps, 1U to 4U: 2 to 8 straight vertical limbs, joined in pairs
//! by a U bend at the top, and pair to pair by a bridge near the base, so that the tube runs as one
//! discharge path from the first limb to the last, both of whose ends stand on the base.
//!
//! In a real lamp the bridge is a short cross tube joining two limbs a few millimetres above the
//! housing, and the limbs go on below it into the housing. Here the two limbs bend into the bridge
//! (quarter bends of [`UTubeCfl::bridge_bend_radius`]), so that the tube stays one smooth swept
//! tube; the short dead ends of those limbs below the bridge are left out.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::centre_line::{CentreLine, Chain};
use super::housing::Base;
use super::sweep::{tube_lamp_mesh, tube_lateral_area, tube_volume};
use super::{find_preset, mm, positive, Resolution};
use crate::geometry::DVec3;
use crate::{Error, Mesh, Result};

/// Where the limbs of a U-tube lamp stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase", try_from = "String")]
pub enum LimbLayout {
    /// Evenly on a circle about the axis, neighbours one spacing apart (2U: a square, 3U: a
    /// hexagon), as in most self-ballasted U-tube lamps.
    #[default]
    Ring,
    /// In two rows one spacing apart, the U tubes side by side across them (2U: a square, 4U: two
    /// rows of four).
    Rows,
}

impl LimbLayout {
    /// The name used in scene files, on the command line and in Python.
    pub fn name(self) -> &'static str {
        match self {
            LimbLayout::Ring => "ring",
            LimbLayout::Rows => "rows",
        }
    }
}

impl TryFrom<String> for LimbLayout {
    type Error = Error;
    fn try_from(s: String) -> Result<LimbLayout> {
        [LimbLayout::Ring, LimbLayout::Rows]
            .into_iter()
            .find(|w| w.name() == s)
            .ok_or_else(|| Error::InvalidParameter(format!("layout must be \"ring\" or \"rows\", got {s:?}")))
    }
}

/// A U-tube compact fluorescent lamp. Lengths in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct UTubeCfl {
    /// Outer diameter of the glass tube, m.
    pub tube_diameter: f64,
    /// Number of straight limbs: 2, 4, 6 or 8 (1U to 4U).
    pub limbs: usize,
    /// Height of the limbs' straight part above the base plane z = 0, m: where the top bends start.
    pub limb_length: f64,
    /// Distance between the centre-lines of neighbouring limbs, m: the top bends' diameter.
    pub limb_spacing: f64,
    pub layout: LimbLayout,
    /// Height of the bridges' centre-line above the base plane, m.
    pub bridge_height: f64,
    /// Centre-line radius of the bends from the limbs into the bridges, m (at most half the spacing).
    pub bridge_bend_radius: f64,
    /// The housing and screw cap below the tube; `None` for the tube alone.
    pub base: Option<Base>,
    pub resolution: Resolution,
    /// Rated electrical power of the preset, W (`None` for a custom lamp).
    pub nominal_power_w: Option<f64>,
    /// Rated luminous flux of the preset, lm (`None` for a custom lamp).
    pub nominal_flux_lm: Option<f64>,
}

/// A U-tube lamp with typical dimensions on a ring (`docs/lamps.md`).
#[allow(clippy::too_many_arguments)]
fn typical(
    power: f64,
    flux: f64,
    limbs: usize,
    tube: f64,
    spacing: f64,
    limb_length: f64,
    base: Option<Base>,
) -> UTubeCfl {
    UTubeCfl {
        tube_diameter: tube,
        limbs,
        limb_length,
        limb_spacing: spacing,
        layout: LimbLayout::Ring,
        bridge_height: tube,
        bridge_bend_radius: 0.5 * spacing,
        base,
        resolution: Resolution::default(),
        nominal_power_w: Some(power),
        nominal_flux_lm: Some(flux),
    }
}

impl Default for UTubeCfl {
    /// The 3U 15 W (900 lm class) lamp: [`UTubeCfl::preset`]`("3U-15W")`.
    fn default() -> Self {
        UTubeCfl::presets().into_iter().find(|(n, _)| *n == "3U-15W").map(|(_, p)| p).expect("the preset exists")
    }
}

impl UTubeCfl {
    /// The presets by name: a two-pin 1U lamp (11 W, 900 lm, no screw base) and self-ballasted
    /// E27 lamps 2U 11 W (600 lm), 3U 15 W (900 lm) and 3U 20 W (1,200 lm). Dimensions are typical
    /// values, not datasheet quotes: `docs/lamps.md`.
    pub fn presets() -> Vec<(&'static str, UTubeCfl)> {
        let e27 = Some(Base::default());
        vec![
            ("1U-11W", typical(11.0, 900.0, 2, 0.012, 0.016, 0.185, None)),
            ("2U-11W", typical(11.0, 600.0, 4, 0.009, 0.0115, 0.070, e27)),
            ("3U-15W", typical(15.0, 900.0, 6, 0.009, 0.0115, 0.075, e27)),
            ("3U-20W", typical(20.0, 1200.0, 6, 0.010, 0.0125, 0.090, e27)),
        ]
    }

    /// The preset called `name` ("1U-11W", "2U-11W", "3U-15W", "3U-20W"; case, spaces and dashes ignored).
    pub fn preset(name: &str) -> Result<UTubeCfl> {
        find_preset("u-tube", name, &UTubeCfl::presets())
    }

    /// Where the limbs stand on the base plane, in the order the tube runs through them, m: limbs
    /// 2k and 2k + 1 are joined at the top, 2k + 1 and 2k + 2 by a bridge.
    pub fn limb_positions(&self) -> Vec<DVec3> {
        let (n, s) = (self.limbs, self.limb_spacing);
        match self.layout {
            LimbLayout::Ring => {
                let radius = s / (2.0 * (PI / n as f64).sin());
                (0..n)
                    .map(|k| {
                        let (sin, cos) = (PI / n as f64 - FRAC_PI_2 + TAU * k as f64 / n as f64).sin_cos();
                        DVec3::new(radius * cos, radius * sin, 0.0)
                    })
                    .collect()
            }
            LimbLayout::Rows => {
                let columns = n / 2;
                let mut out = Vec::with_capacity(n);
                for c in 0..columns {
                    let x = (c as f64 - 0.5 * (columns as f64 - 1.0)) * s;
                    let rows = if c % 2 == 0 { [-0.5, 0.5] } else { [0.5, -0.5] };
                    out.extend(rows.map(|y| DVec3::new(x, y * s, 0.0)));
                }
                out
            }
        }
    }

    /// The centre-line, from the foot of the first limb.
    pub(crate) fn centre_line(&self) -> CentreLine {
        let q = self.limb_positions();
        let (n, s, length) = (self.limbs, self.limb_spacing, self.limb_length);
        let (rho, bridge_foot) = (self.bridge_bend_radius, self.bridge_height + self.bridge_bend_radius);
        let mut chain = Chain::new(q[0], DVec3::Z);
        for k in (0..n).step_by(2) {
            // Up limb k, over the top to limb k + 1, down it.
            chain.line(length - if k == 0 { 0.0 } else { bridge_foot });
            chain.arc(0.5 * s, PI, (q[k + 1] - q[k]) / s);
            if k + 2 == n {
                chain.line(length);
            } else {
                // Down to the bridge, across to limb k + 2, up into it.
                chain.line(length - bridge_foot);
                chain.arc(rho, FRAC_PI_2, (q[k + 2] - q[k + 1]) / s).line(s - 2.0 * rho).arc(rho, FRAC_PI_2, DVec3::Z);
            }
        }
        chain.finish()
    }

    /// Length of the tube's centre-line, m: n L − (n − 2)(h + ρ) + (n/2) π s/2 + (n/2 − 1)(π ρ + s − 2ρ)
    /// for n limbs of length L, spacing s, bridges at height h with bends of radius ρ.
    pub fn centre_line_length_m(&self) -> f64 {
        self.centre_line().length()
    }

    /// Lateral area of the tube, π × tube diameter × centre-line length, m²: the emitting area.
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

    /// Diameter of the circle about the axis that holds every limb's cross-section, m.
    pub fn footprint_diameter(&self) -> f64 {
        let reach = self.limb_positions().iter().map(|p| p.length()).fold(0.0, f64::max);
        2.0 * reach + self.tube_diameter
    }

    /// Checks the parameters; the message names the parameter at fault and its limit.
    pub fn validate(&self) -> Result<()> {
        positive("u-tube tube_diameter", self.tube_diameter)?;
        positive("u-tube limb_length", self.limb_length)?;
        positive("u-tube limb_spacing", self.limb_spacing)?;
        if !matches!(self.limbs, 2 | 4 | 6 | 8) {
            return Err(Error::InvalidParameter(format!(
                "u-tube limbs must be 2, 4, 6 or 8 (1U to 4U), got {}",
                self.limbs
            )));
        }
        let (d, s) = (self.tube_diameter, self.limb_spacing);
        if s <= d {
            return Err(Error::InvalidParameter(format!(
                "u-tube limb_spacing {} must exceed the tube_diameter {} (neighbouring limbs would touch, \
                 and the top bends' radius is half the spacing)",
                mm(s),
                mm(d)
            )));
        }
        if self.limbs > 2 {
            let (h, rho) = (self.bridge_height, self.bridge_bend_radius);
            positive("u-tube bridge_height", h)?;
            positive("u-tube bridge_bend_radius", rho)?;
            if rho <= 0.5 * d || rho > 0.5 * s {
                return Err(Error::InvalidParameter(format!(
                    "u-tube bridge_bend_radius {} must exceed half the tube_diameter ({}) and be at most half \
                     the limb_spacing ({})",
                    mm(rho),
                    mm(0.5 * d),
                    mm(0.5 * s)
                )));
            }
            if h < 0.5 * d {
                return Err(Error::InvalidParameter(format!(
                    "u-tube bridge_height {} must be at least half the tube_diameter ({}): the bridges would \
                     dip below the base plane",
                    mm(h),
                    mm(0.5 * d)
                )));
            }
            if self.limb_length <= h + rho {
                return Err(Error::InvalidParameter(format!(
                    "u-tube limb_length {} must exceed bridge_height + bridge_bend_radius ({})",
                    mm(self.limb_length),
                    mm(h + rho)
                )));
            }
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
        // The first vertex of each ring faces the next limb at the start.
        let q = self.limb_positions();
        let base = self.base.as_ref().map(|b| (b, self.footprint_diameter()));
        tube_lamp_mesh("u-tube-cfl", &self.centre_line(), self.tube_diameter, &self.resolution, Some(q[1] - q[0]), base)
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{closed_surface, find_self_intersection, object_area, signed_volume};
    use super::super::Along;
    use super::*;

    fn every_shape() -> Vec<UTubeCfl> {
        let mut out = Vec::new();
        for layout in [LimbLayout::Ring, LimbLayout::Rows] {
            for limbs in [2, 4, 6, 8] {
                // Coarse around, fine along: bends cut finely enough that their volume is the tube's.
                let resolution = Resolution { segments_around: 10, along: Along::EdgeLength(0.0005) };
                out.push(UTubeCfl { limbs, layout, resolution, ..UTubeCfl::default() });
            }
        }
        out
    }

    #[test]
    fn presets_and_default() {
        let names: Vec<&str> = UTubeCfl::presets().iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["1U-11W", "2U-11W", "3U-15W", "3U-20W"]);
        assert_eq!(UTubeCfl::default(), UTubeCfl::preset("3u 15w").unwrap());
        assert_eq!(UTubeCfl::preset("2U-11W").unwrap().nominal_flux_lm(), Some(600.0));
        assert!(UTubeCfl::preset("1U-11W").unwrap().base.is_none(), "a two-pin lamp has no screw base");
        for (name, lamp) in UTubeCfl::presets() {
            lamp.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(&name[..2], format!("{}U", lamp.limbs / 2));
        }
    }

    #[test]
    fn limbs_stand_one_spacing_apart_in_running_order() {
        for lamp in every_shape() {
            let q = lamp.limb_positions();
            assert_eq!(q.len(), lamp.limbs);
            for w in q.windows(2) {
                assert!(((w[1] - w[0]).length() - lamp.limb_spacing).abs() < 1e-15, "{:?}", lamp.layout);
            }
            // Limbs not next to each other in the running order are no closer than the spacing.
            for i in 0..q.len() {
                for j in i + 2..q.len() {
                    assert!((q[i] - q[j]).length() >= lamp.limb_spacing - 1e-15);
                }
            }
        }
    }

    #[test]
    fn the_centre_line_runs_from_the_first_limb_to_the_last_with_the_closed_form_length() {
        for lamp in every_shape() {
            let line = lamp.centre_line();
            let (gap, angle) = line.join_errors();
            assert!(gap < 1e-15 && angle < 1e-12, "{gap} {angle}");
            let q = lamp.limb_positions();
            let (start, end) = (line.start(), line.end());
            assert_eq!(start, (q[0], DVec3::Z));
            assert!((end.0 - q[lamp.limbs - 1]).length() < 1e-15 && (end.1 + DVec3::Z).length() < 1e-15);
            let n = lamp.limbs as f64;
            let (l, s, h, rho) = (lamp.limb_length, lamp.limb_spacing, lamp.bridge_height, lamp.bridge_bend_radius);
            let expected =
                n * l - (n - 2.0) * (h + rho) + n / 2.0 * PI * s / 2.0 + (n / 2.0 - 1.0) * (PI * rho + s - 2.0 * rho);
            assert!((lamp.centre_line_length_m() - expected).abs() < 1e-15, "{} limbs", lamp.limbs);
        }
    }

    #[test]
    fn every_shape_is_closed_outward_named_and_uncrossed() {
        let mut shapes = every_shape();
        // Tight: limbs nearly touching, bridge bends nearly as tight as the tube.
        let tight =
            UTubeCfl { limb_spacing: 1.02 * 0.009, bridge_bend_radius: 0.5 * 1.02 * 0.009, ..every_shape()[2].clone() };
        shapes.push(UTubeCfl { bridge_height: 0.0045, ..tight.clone() });
        shapes.push(UTubeCfl { limb_spacing: 0.02, bridge_bend_radius: 0.0047, ..tight });
        for lamp in shapes {
            let m = lamp.mesh().unwrap();
            m.check().unwrap();
            closed_surface(&m).unwrap();
            let objects: Vec<&str> = m.objects.iter().map(|o| o.name.as_str()).collect();
            assert_eq!(objects, ["tube", "tube-ends", "base"]);
            assert_eq!(find_self_intersection(&m), None, "{} limbs {:?}", lamp.limbs, lamp.layout);
            let tube = m.select(|t| m.triangle_object[t] < 2);
            let r = 0.5 * lamp.tube_diameter;
            let section = 5.0 * r * r * (TAU / 10.0).sin();
            let expected = section * lamp.centre_line_length_m();
            let volume = signed_volume(&tube);
            assert!((volume - expected).abs() / expected < 2e-3, "{} limbs: {volume} vs {expected}", lamp.limbs);
            assert!(tube.bounds().min.z >= -1e-15);
        }
    }

    #[test]
    fn the_tube_area_converges_to_the_swept_area() {
        let lamp = UTubeCfl { base: None, ..UTubeCfl::default() };
        let exact = lamp.tube_area_m2();
        let mut last = f64::INFINITY;
        for around in [6, 12, 24, 48] {
            let m = UTubeCfl { resolution: Resolution::around(around), ..lamp.clone() }.mesh().unwrap();
            let error = (exact - object_area(&m, "tube").unwrap()) / exact;
            let polygon = (PI / around as f64).powi(2) / 6.0;
            assert!(error > 0.0 && error < last && (error - polygon).abs() < 0.3 * polygon, "{around}: {error}");
            last = error;
        }
    }

    #[test]
    fn invalid_parameters_are_refused_with_their_limits() {
        let lamp = UTubeCfl::default();
        let err = UTubeCfl { limbs: 5, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("limbs must be 2, 4, 6 or 8"), "{err}");
        let err = UTubeCfl { limb_spacing: 0.009, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("limb_spacing 9 mm must exceed the tube_diameter 9 mm"), "{err}");
        let err = UTubeCfl { bridge_bend_radius: 0.004, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("bridge_bend_radius 4 mm must exceed half the tube_diameter (4.5 mm)"), "{err}");
        let err = UTubeCfl { bridge_bend_radius: 0.006, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("at most half the limb_spacing (5.75 mm)"), "{err}");
        let err = UTubeCfl { bridge_height: 0.004, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("bridge_height 4 mm must be at least half the tube_diameter (4.5 mm)"), "{err}");
        let err = UTubeCfl { limb_length: 0.01, ..lamp.clone() }.validate().unwrap_err().to_string();
        assert!(err.contains("limb_length 10 mm must exceed bridge_height + bridge_bend_radius (14.75 mm)"), "{err}");
        // A 1U lamp has no bridge: its bridge parameters do not matter.
        UTubeCfl { limbs: 2, bridge_height: -1.0, limb_length: 0.01, ..lamp }.validate().unwrap();
    }
}
