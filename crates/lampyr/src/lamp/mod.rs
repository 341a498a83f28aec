//! Parametric lamps: compact fluorescent lamps (a spiral and U-tubes), straight tubes (T5, T8) and
//! a globe, as closed meshes facing outward, in metres.
//!
//! - [`SpiralCfl`]: a tube wound as a single or double helix (two interleaved strands joined at
//!   the top by a U bend, both ends at the base), as in spiral ("twist", "tornado") lamps.
//! - [`UTubeCfl`]: 1U to 4U lamps, 2 to 8 straight limbs joined pairwise by U bends at the top
//!   and by bridges near the base.
//! - [`StraightTube`]: a straight tube (T5, T8; [`t_number_diameter`]).
//! - [`GlobeLamp`]: a geodesic sphere, the convex control case.
//! - [`Base`]: the opaque ballast housing with its E27 screw cap, below the tube.
//!
//! Every tube is a circle swept along a smooth centre-line (lines, circular arcs and curves drawn
//! on a cylinder, such as helices) with rotation-minimising frames, so it does not twist; its ends
//! are closed by flat caps. Each part is a closed surface (every edge shared by two triangles that
//! run along it in opposite directions) and faces outward; the parts neither touch nor cross.
//!
//! Lamps stand on the plane z = 0 with their axis along +z: the tube's capped ends lie in z = 0
//! and the housing's top face is [`Base::gap`] below it. A straight tube lies along x, centred on
//! the origin.
//!
//! Objects and materials (so that the emitter can be chosen by name):
//!
//! | object            | material          | what                                               |
//! |-------------------|-------------------|----------------------------------------------------|
//! | [`TUBE_OBJECT`]   | [`PHOSPHOR`]      | the glass tube's lateral surface: the emitter      |
//! | [`TUBE_ENDS_OBJECT`] | [`END_CAP`]    | the flat caps closing the tube's ends              |
//! | [`GLOBE_OBJECT`]  | [`PHOSPHOR`]      | the globe's envelope: the emitter                  |
//! | [`BASE_OBJECT`]   | [`HOUSING`]       | the housing and screw cap, opaque and dark         |
//!
//! Materials carry no colour: reflectances belong to the analysis, not to the shape.
//!
//! Sizes of the presets and their sources: `docs/lamps.md`.

mod centre_line;
pub mod check;
mod globe;
mod housing;
mod spec;
mod spiral;
mod straight;
mod sweep;
mod u_tube;

pub use globe::GlobeLamp;
pub use housing::Base;
pub use spec::{LampKind, LampOptions, LampSpec};
pub use spiral::{SpiralCfl, Winding};
pub use straight::{t_number_diameter, StraightTube};
pub use u_tube::{LimbLayout, UTubeCfl};

use crate::{Error, Mesh, Result};

/// Object of the tube's lateral surface (the emitter).
pub const TUBE_OBJECT: &str = "tube";
/// Object of the flat caps that close the tube's ends.
pub const TUBE_ENDS_OBJECT: &str = "tube-ends";
/// Object of the globe's envelope (the emitter).
pub const GLOBE_OBJECT: &str = "globe";
/// Object of the housing and screw cap.
pub const BASE_OBJECT: &str = "base";
/// Material of the emitting surface.
pub const PHOSPHOR: &str = "phosphor";
/// Material of the tube's end caps (in a real lamp hidden in the housing or the lamp-holder).
pub const END_CAP: &str = "end-cap";
/// Material of the housing and screw cap.
pub const HOUSING: &str = "housing";

/// Most quadrilaterals around a tube.
pub const MAX_SEGMENTS_AROUND: usize = 1024;
/// Most cells (quadrilaterals) one tube may have: a guard against resolutions that would not fit
/// in memory.
pub const MAX_CELLS: usize = 20_000_000;

/// How finely a tube is cut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution {
    /// Quadrilaterals around the tube (at least 3): the cross-section is the regular polygon of
    /// this many sides inscribed in the tube's circle.
    pub segments_around: usize,
    /// How the centre-line is cut.
    pub along: Along,
}

impl Default for Resolution {
    /// 24 around, cells about as long as they are wide.
    fn default() -> Self {
        Resolution { segments_around: 24, along: Along::Square }
    }
}

/// How a centre-line is cut into steps. Each piece of it (a straight run, a bend, a helix) is cut
/// into equal steps of about the target length, at least one, and enough that no step turns the
/// tube by more than 30°; the joins between pieces always fall on a ring of vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Along {
    /// Steps as long as the cells are wide: 2π r / segments_around, m.
    Square,
    /// About this many steps along the whole centre-line (more where bends need them).
    Segments(usize),
    /// Steps of about this length, m.
    EdgeLength(f64),
}

impl Resolution {
    /// A resolution with `segments_around` and square cells.
    pub fn around(segments_around: usize) -> Resolution {
        Resolution { segments_around, along: Along::Square }
    }

    /// This resolution with the options given replacing its parts: quadrilaterals around, then
    /// steps along the centre-line or their length (m), the last given winning.
    pub fn with_options(
        mut self,
        segments_around: Option<usize>,
        segments_along: Option<usize>,
        edge_length: Option<f64>,
    ) -> Resolution {
        if let Some(n) = segments_around {
            self.segments_around = n;
        }
        if let Some(n) = segments_along {
            self.along = Along::Segments(n);
        }
        if let Some(h) = edge_length {
            self.along = Along::EdgeLength(h);
        }
        self
    }

    pub(crate) fn validate(&self) -> Result<()> {
        if !(3..=MAX_SEGMENTS_AROUND).contains(&self.segments_around) {
            return Err(Error::InvalidParameter(format!(
                "segments_around must be between 3 and {MAX_SEGMENTS_AROUND}, got {}",
                self.segments_around
            )));
        }
        match self.along {
            Along::Square => Ok(()),
            Along::Segments(n) if n >= 1 => Ok(()),
            Along::Segments(n) => Err(Error::InvalidParameter(format!("segments_along must be at least 1, got {n}"))),
            Along::EdgeLength(h) => positive("edge_length", h),
        }
    }

    /// Target step along a centre-line of `length` for a tube of `radius` (m), m.
    pub(crate) fn step(&self, radius: f64, length: f64) -> f64 {
        match self.along {
            Along::Square => std::f64::consts::TAU * radius / self.segments_around as f64,
            Along::Segments(n) => length / n as f64,
            Along::EdgeLength(h) => h,
        }
    }
}

/// Any of the lamp models, for code that handles them alike (the command line).
#[derive(Clone, Debug, PartialEq)]
pub enum Lamp {
    Spiral(SpiralCfl),
    UTube(UTubeCfl),
    Straight(StraightTube),
    Globe(GlobeLamp),
}

impl Lamp {
    /// The lamp's closed, outward mesh, m.
    pub fn mesh(&self) -> Result<Mesh> {
        match self {
            Lamp::Spiral(l) => l.mesh(),
            Lamp::UTube(l) => l.mesh(),
            Lamp::Straight(l) => l.mesh(),
            Lamp::Globe(l) => l.mesh(),
        }
    }
    /// Checks the parameters; the message names the parameter at fault and its limit.
    pub fn validate(&self) -> Result<()> {
        match self {
            Lamp::Spiral(l) => l.validate(),
            Lamp::UTube(l) => l.validate(),
            Lamp::Straight(l) => l.validate(),
            Lamp::Globe(l) => l.validate(),
        }
    }
    /// Area of the emitting surface of the exact (not discretised) shape, m²: 2π r L for a tube of
    /// radius r around a centre-line of length L, 4π R² for a globe.
    pub fn emitter_area_m2(&self) -> f64 {
        match self {
            Lamp::Spiral(l) => l.tube_area_m2(),
            Lamp::UTube(l) => l.tube_area_m2(),
            Lamp::Straight(l) => l.tube_area_m2(),
            Lamp::Globe(l) => l.area_m2(),
        }
    }
    /// Rated luminous flux of the preset the lamp came from, lm (`None` for custom lamps).
    pub fn nominal_flux_lm(&self) -> Option<f64> {
        match self {
            Lamp::Spiral(l) => l.nominal_flux_lm(),
            Lamp::UTube(l) => l.nominal_flux_lm(),
            Lamp::Straight(l) => l.nominal_flux_lm(),
            Lamp::Globe(l) => l.nominal_flux_lm(),
        }
    }
    /// Rated input power of the preset, W (None for a custom lamp).
    pub fn nominal_power_w(&self) -> Option<f64> {
        match self {
            Lamp::Spiral(l) => l.nominal_power_w,
            Lamp::UTube(l) => l.nominal_power_w,
            Lamp::Straight(l) => l.nominal_power_w,
            Lamp::Globe(l) => l.nominal_power_w,
        }
    }
    /// The kind's name: "spiral", "u-tube", "straight" or "globe".
    pub fn kind(&self) -> &'static str {
        match self {
            Lamp::Spiral(_) => "spiral",
            Lamp::UTube(_) => "u-tube",
            Lamp::Straight(_) => "straight",
            Lamp::Globe(_) => "globe",
        }
    }
}

/// `value` in millimetres for messages: "9.5 mm".
pub(crate) fn mm(value: f64) -> String {
    let millimetres = value * 1e3;
    let text = format!("{millimetres:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    format!("{text} mm")
}

/// Checks that a length (m) is positive and finite.
pub(crate) fn positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!("{name} must be positive and finite, got {value} m")))
    }
}

/// Checks that a length (m) is finite and not negative.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!("{name} must be zero or positive and finite, got {value} m")))
    }
}

/// Looks a preset up by name (case-insensitive, ignoring spaces, '-' and '_'), naming the known
/// ones when it is missing.
pub(crate) fn find_preset<T: Clone>(kind: &str, name: &str, presets: &[(&str, T)]) -> Result<T> {
    let key = |s: &str| s.chars().filter(|c| !matches!(c, ' ' | '-' | '_')).collect::<String>().to_ascii_lowercase();
    let wanted = key(name);
    presets.iter().find(|(n, _)| key(n) == wanted).map(|(_, p)| p.clone()).ok_or_else(|| {
        let known: Vec<&str> = presets.iter().map(|(n, _)| *n).collect();
        Error::InvalidParameter(format!("unknown {kind} preset {name:?} (known: {})", known.join(", ")))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn millimetres_print_without_trailing_zeros() {
        assert_eq!(mm(0.0095), "9.5 mm");
        assert_eq!(mm(0.045), "45 mm");
        assert_eq!(mm(0.0012346), "1.235 mm");
    }

    #[test]
    fn resolution_is_validated() {
        assert!(Resolution::default().validate().is_ok());
        let err = Resolution::around(2).validate().unwrap_err().to_string();
        assert!(err.contains("segments_around") && err.contains('3'), "{err}");
        let err = Resolution { along: Along::EdgeLength(-1.0), ..Default::default() }.validate().unwrap_err();
        assert!(err.to_string().contains("edge_length"), "{err}");
        assert!(Resolution { along: Along::Segments(0), ..Default::default() }.validate().is_err());
    }

    #[test]
    fn square_cells_are_as_long_as_wide() {
        let r = Resolution::around(12);
        assert!((r.step(0.005, 1.0) - std::f64::consts::TAU * 0.005 / 12.0).abs() < 1e-15);
    }

    #[test]
    fn presets_are_found_loosely_and_unknown_ones_listed() {
        let presets = [("23W", 1), ("T5-28W", 2)];
        assert_eq!(find_preset("x", "23w", &presets).unwrap(), 1);
        assert_eq!(find_preset("x", "t5 28w", &presets).unwrap(), 2);
        let err = find_preset("spiral", "99W", &presets).unwrap_err().to_string();
        assert!(err.contains("99W") && err.contains("23W, T5-28W"), "{err}");
    }

    #[test]
    fn every_kind_meshes_through_the_enum() {
        for lamp in [
            Lamp::Spiral(SpiralCfl { resolution: Resolution::around(8), ..Default::default() }),
            Lamp::UTube(UTubeCfl { resolution: Resolution::around(8), ..Default::default() }),
            Lamp::Straight(StraightTube { resolution: Resolution::around(8), ..Default::default() }),
            Lamp::Globe(GlobeLamp { resolution: Resolution::around(8), ..Default::default() }),
        ] {
            lamp.validate().unwrap();
            let mesh = lamp.mesh().unwrap();
            mesh.check().unwrap();
            check::closed_surface(&mesh).unwrap();
            assert!(check::signed_volume(&mesh) > 0.0, "{}", lamp.kind());
            assert!(lamp.emitter_area_m2() > 0.0);
        }
    }
}
