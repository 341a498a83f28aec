//! The one specification of a parametric lamp: its kind, a preset and the options that replace
//! the preset's parameters, lengths in millimetres. A scene file's `generator`, the options of
//! `lampyr lamp` and the keywords of the Python package all convert to a [`LampSpec`], which alone
//! decides which options apply to which kind and how they make a [`Lamp`].

use serde::{Deserialize, Serialize};

use super::{
    t_number_diameter, Base, GlobeLamp, Lamp, LimbLayout, Resolution, SpiralCfl, StraightTube, UTubeCfl, Winding,
};
use super::{GLOBE_OBJECT, TUBE_OBJECT};
use crate::{Error, Result};

/// The kinds of parametric lamp.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LampKind {
    /// A spiral compact fluorescent lamp (single or double helix).
    Spiral,
    /// A U-tube compact fluorescent lamp, 1U to 4U.
    UTube,
    /// A straight tube (T5, T8).
    Straight,
    /// A globe (a sphere, the convex control case).
    Globe,
}

impl LampKind {
    pub const ALL: [LampKind; 4] = [LampKind::Spiral, LampKind::UTube, LampKind::Straight, LampKind::Globe];

    /// The name used in scene files, on the command line and in Python.
    pub fn name(self) -> &'static str {
        match self {
            LampKind::Spiral => "spiral",
            LampKind::UTube => "u-tube",
            LampKind::Straight => "straight",
            LampKind::Globe => "globe",
        }
    }
}

impl std::fmt::Display for LampKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for LampKind {
    type Err = Error;
    /// A kind by its name; `u_tube` and capitals are taken too.
    fn from_str(s: &str) -> Result<LampKind> {
        let name = s.trim().to_ascii_lowercase().replace('_', "-");
        LampKind::ALL.into_iter().find(|k| k.name() == name).ok_or_else(|| {
            Error::InvalidParameter(format!(
                "unknown lamp kind {s:?} (expected {})",
                LampKind::ALL.map(LampKind::name).join(", ")
            ))
        })
    }
}

/// The options of a lamp, each replacing the preset's parameter when given (lengths in mm). The
/// keys are those of scene files and Python; the command line spells them `--tube-diameter-mm`.
/// Unknown keys are left to the front end to refuse (a scene file's generator also holds the
/// primitives' keys): [`LampOptions::keys`] lists the known ones.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LampOptions {
    /// A preset: spiral 15W, 20W, 23W (default 23W); u-tube 1U-11W, 2U-11W, 3U-15W (default),
    /// 3U-20W; straight T5-14W, T5-28W, T8-18W, T8-36W (default), T8-58W.
    pub preset: Option<String>,
    /// Outer diameter of the tube, mm (spiral, u-tube, straight).
    pub tube_diameter_mm: Option<f64>,
    /// Tube diameter as a T-number, in eighths of an inch (T5 = 15.875 mm, T8 = 25.4 mm).
    pub t_number: Option<f64>,
    /// Diameter of the helix of the tube's centre-line, mm (spiral).
    pub coil_diameter_mm: Option<f64>,
    /// Rise of a strand over one turn, mm (spiral).
    pub pitch_mm: Option<f64>,
    /// Turns of the rising strand (spiral).
    pub turns: Option<f64>,
    /// One strand or two interleaved ones (spiral).
    pub winding: Option<Winding>,
    /// Length of the straight legs above the base, mm (spiral).
    pub leg_length_mm: Option<f64>,
    /// Centre-line radius of the bends from the legs into the helix, mm (spiral).
    pub bend_radius_mm: Option<f64>,
    /// Number of straight limbs: 2, 4, 6 or 8 (u-tube: 1U to 4U).
    pub limbs: Option<usize>,
    /// Height of the limbs' straight part above the base, mm (u-tube).
    pub limb_length_mm: Option<f64>,
    /// Distance between neighbouring limbs' centre-lines, mm (u-tube).
    pub limb_spacing_mm: Option<f64>,
    /// Where the limbs stand: ring or rows (u-tube).
    pub layout: Option<LimbLayout>,
    /// Height of the bridges' centre-line above the base, mm (u-tube).
    pub bridge_height_mm: Option<f64>,
    /// Centre-line radius of the bends into the bridges, mm (u-tube).
    pub bridge_bend_radius_mm: Option<f64>,
    /// Length of the tube from cap to cap, mm (straight).
    pub length_mm: Option<f64>,
    /// Diameter of the globe, mm (globe).
    pub diameter_mm: Option<f64>,
    /// `false` leaves out the housing and screw cap; `true` gives a preset without one (the
    /// two-pin 1U-11W) the default base (spiral, u-tube, globe).
    pub base: Option<bool>,
    /// Diameter of the housing's top face, mm (fitted to the lamp when not given); gives a preset
    /// without a base the default one.
    pub base_diameter_mm: Option<f64>,
    /// Gap between the tube's ends and the housing, mm (default 1).
    pub base_gap_mm: Option<f64>,
    /// Quadrilaterals around the tube (for a globe, about the edges around its equator).
    pub segments_around: Option<usize>,
    /// About this many steps along the whole tube (for a globe, the icosahedron's subdivisions).
    pub segments_along: Option<usize>,
    /// Steps of about this length along the tube, mm.
    pub edge_length_mm: Option<f64>,
}

/// A parametric lamp as asked for: its kind and its options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LampSpec {
    pub kind: LampKind,
    pub options: LampOptions,
}

/// Millimetres to metres.
fn metres(mm: Option<f64>) -> Option<f64> {
    mm.map(|v| v * 1e-3)
}

/// Sets `target` to `value` when given.
fn set<T>(target: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *target = v;
    }
}

impl LampOptions {
    /// Each option's key, whether it is given, and the kinds it applies to.
    pub fn given(&self) -> [(&'static str, bool, &'static [LampKind]); 23] {
        use LampKind::*;
        const TUBES: &[LampKind] = &[Spiral, UTube, Straight];
        const BASED: &[LampKind] = &[Spiral, UTube, Globe];
        const ALL: &[LampKind] = &LampKind::ALL;
        [
            ("preset", self.preset.is_some(), TUBES),
            ("tube_diameter_mm", self.tube_diameter_mm.is_some(), TUBES),
            ("t_number", self.t_number.is_some(), TUBES),
            ("coil_diameter_mm", self.coil_diameter_mm.is_some(), &[Spiral]),
            ("pitch_mm", self.pitch_mm.is_some(), &[Spiral]),
            ("turns", self.turns.is_some(), &[Spiral]),
            ("winding", self.winding.is_some(), &[Spiral]),
            ("leg_length_mm", self.leg_length_mm.is_some(), &[Spiral]),
            ("bend_radius_mm", self.bend_radius_mm.is_some(), &[Spiral]),
            ("limbs", self.limbs.is_some(), &[UTube]),
            ("limb_length_mm", self.limb_length_mm.is_some(), &[UTube]),
            ("limb_spacing_mm", self.limb_spacing_mm.is_some(), &[UTube]),
            ("layout", self.layout.is_some(), &[UTube]),
            ("bridge_height_mm", self.bridge_height_mm.is_some(), &[UTube]),
            ("bridge_bend_radius_mm", self.bridge_bend_radius_mm.is_some(), &[UTube]),
            ("length_mm", self.length_mm.is_some(), &[Straight]),
            ("diameter_mm", self.diameter_mm.is_some(), &[Globe]),
            ("base", self.base.is_some(), BASED),
            ("base_diameter_mm", self.base_diameter_mm.is_some(), BASED),
            ("base_gap_mm", self.base_gap_mm.is_some(), BASED),
            ("segments_around", self.segments_around.is_some(), ALL),
            ("segments_along", self.segments_along.is_some(), ALL),
            ("edge_length_mm", self.edge_length_mm.is_some(), ALL),
        ]
    }

    /// Every option's key.
    pub fn keys() -> [&'static str; 23] {
        LampOptions::default().given().map(|(key, _, _)| key)
    }

    /// The lengths given in millimetres, by key.
    pub fn lengths_mm(&self) -> [(&'static str, Option<f64>); 13] {
        [
            ("tube_diameter_mm", self.tube_diameter_mm),
            ("coil_diameter_mm", self.coil_diameter_mm),
            ("pitch_mm", self.pitch_mm),
            ("leg_length_mm", self.leg_length_mm),
            ("bend_radius_mm", self.bend_radius_mm),
            ("limb_length_mm", self.limb_length_mm),
            ("limb_spacing_mm", self.limb_spacing_mm),
            ("bridge_height_mm", self.bridge_height_mm),
            ("bridge_bend_radius_mm", self.bridge_bend_radius_mm),
            ("length_mm", self.length_mm),
            ("diameter_mm", self.diameter_mm),
            ("base_diameter_mm", self.base_diameter_mm),
            ("edge_length_mm", self.edge_length_mm),
        ]
    }

    /// The first option given that does not apply to `kind`, with the kinds it applies to.
    pub fn misapplied(&self, kind: LampKind) -> Option<(&'static str, &'static [LampKind])> {
        self.given().into_iter().find(|(_, given, kinds)| *given && !kinds.contains(&kind)).map(|(k, _, ks)| (k, ks))
    }

    /// The first pair of options given that exclude each other, by key (`base` standing for
    /// `base = false`).
    pub fn conflicting(&self) -> Option<(&'static str, &'static str)> {
        let no_base = self.base == Some(false);
        [
            ("tube_diameter_mm", self.tube_diameter_mm.is_some(), "t_number", self.t_number.is_some()),
            ("segments_along", self.segments_along.is_some(), "edge_length_mm", self.edge_length_mm.is_some()),
            ("base", no_base, "base_diameter_mm", self.base_diameter_mm.is_some()),
            ("base", no_base, "base_gap_mm", self.base_gap_mm.is_some()),
        ]
        .into_iter()
        .find(|(_, a, _, b)| *a && *b)
        .map(|(first, _, second, _)| (first, second))
    }

    fn resolution(&self, resolution: Resolution) -> Resolution {
        resolution.with_options(self.segments_around, self.segments_along, metres(self.edge_length_mm))
    }

    /// The preset's base with the base options applied: `base = false` removes it; `base = true`
    /// or a base option gives a preset without one (a two-pin lamp) the default base.
    fn base(&self, base: Option<Base>) -> Option<Base> {
        if self.base == Some(false) {
            return None;
        }
        let asked = self.base == Some(true) || self.base_diameter_mm.is_some() || self.base_gap_mm.is_some();
        let mut base = match base {
            Some(base) => base,
            None if asked => Base::default(),
            None => return None,
        };
        if let Some(d) = metres(self.base_diameter_mm) {
            base.top_diameter = Some(d);
        }
        set(&mut base.gap, metres(self.base_gap_mm));
        Some(base)
    }
}

/// Names of kinds, joined for messages.
fn kind_names(kinds: &[LampKind]) -> String {
    kinds.iter().map(|k| k.name()).collect::<Vec<_>>().join(", ")
}

impl LampSpec {
    /// A spec of `kind` with no options: the kind's default lamp.
    pub fn of(kind: LampKind) -> LampSpec {
        LampSpec { kind, options: LampOptions::default() }
    }

    /// Refuses options that do not apply to the kind and options that exclude each other; the
    /// message names the option by its key (`pitch_mm does not apply to a globe lamp (only to
    /// spiral)`).
    pub fn check(&self) -> Result<()> {
        if let (LampKind::Globe, Some(p)) = (self.kind, &self.options.preset) {
            return Err(Error::InvalidParameter(format!(
                "the globe has no presets (got preset {p:?}); give diameter_mm"
            )));
        }
        if let Some((key, kinds)) = self.options.misapplied(self.kind) {
            return Err(Error::InvalidParameter(format!(
                "{key} does not apply to a {} lamp (only to {})",
                self.kind,
                kind_names(kinds)
            )));
        }
        if let Some((a, b)) = self.options.conflicting() {
            let a = if a == "base" { "base = false" } else { a };
            return Err(Error::InvalidParameter(format!("give {a} or {b}, not both")));
        }
        Ok(())
    }

    /// The lamp: the preset (or the kind's default: spiral 23W, u-tube 3U-15W, straight T8-36W,
    /// a 60 mm globe) with each option given replacing its parameter. Checked as by
    /// [`LampSpec::check`]; the lamp's own checks ([`Lamp::validate`]) come when its mesh is made.
    pub fn lamp(&self) -> Result<Lamp> {
        self.check()?;
        let o = &self.options;
        let preset = o.preset.as_deref();
        let tube_diameter = metres(o.tube_diameter_mm).or(o.t_number.map(t_number_diameter));
        Ok(match self.kind {
            LampKind::Spiral => {
                let mut l = preset.map(SpiralCfl::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, tube_diameter);
                set(&mut l.coil_diameter, metres(o.coil_diameter_mm));
                set(&mut l.pitch, metres(o.pitch_mm));
                set(&mut l.turns, o.turns);
                set(&mut l.winding, o.winding);
                set(&mut l.leg_length, metres(o.leg_length_mm));
                set(&mut l.bend_radius, metres(o.bend_radius_mm));
                l.base = o.base(l.base);
                l.resolution = o.resolution(l.resolution);
                Lamp::Spiral(l)
            }
            LampKind::UTube => {
                let mut l = preset.map(UTubeCfl::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, tube_diameter);
                set(&mut l.limbs, o.limbs);
                set(&mut l.limb_length, metres(o.limb_length_mm));
                set(&mut l.limb_spacing, metres(o.limb_spacing_mm));
                set(&mut l.layout, o.layout);
                set(&mut l.bridge_height, metres(o.bridge_height_mm));
                set(&mut l.bridge_bend_radius, metres(o.bridge_bend_radius_mm));
                l.base = o.base(l.base);
                l.resolution = o.resolution(l.resolution);
                Lamp::UTube(l)
            }
            LampKind::Straight => {
                let mut l = preset.map(StraightTube::preset).transpose()?.unwrap_or_default();
                set(&mut l.tube_diameter, tube_diameter);
                set(&mut l.length, metres(o.length_mm));
                l.resolution = o.resolution(l.resolution);
                Lamp::Straight(l)
            }
            LampKind::Globe => {
                let mut l = GlobeLamp::default();
                set(&mut l.diameter, metres(o.diameter_mm));
                l.base = o.base(l.base);
                l.resolution = o.resolution(l.resolution);
                Lamp::Globe(l)
            }
        })
    }
}

impl Lamp {
    /// The object of the lamp's mesh that emits: the globe's envelope or the tube's lateral
    /// surface.
    pub fn emitting_object(&self) -> &'static str {
        match self {
            Lamp::Globe(_) => GLOBE_OBJECT,
            _ => TUBE_OBJECT,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(kind: LampKind, options: LampOptions) -> LampSpec {
        LampSpec { kind, options }
    }

    #[test]
    fn options_replace_the_presets_parameters_in_metres() {
        let options = LampOptions {
            preset: Some("15W".into()),
            pitch_mm: Some(12.0),
            winding: Some(Winding::Single),
            base: Some(false),
            ..Default::default()
        };
        let Lamp::Spiral(l) = spec(LampKind::Spiral, options).lamp().unwrap() else { panic!("a spiral") };
        let preset = SpiralCfl::preset("15W").unwrap();
        assert_eq!(l.pitch, 0.012);
        assert_eq!(l.winding, Winding::Single);
        assert_eq!(l.base, None);
        assert_eq!(l.coil_diameter, preset.coil_diameter);
        assert_eq!(spec(LampKind::Spiral, LampOptions::default()).lamp().unwrap(), Lamp::Spiral(SpiralCfl::default()));
    }

    #[test]
    fn a_two_pin_preset_gets_a_base_only_when_asked() {
        let bare = spec(LampKind::UTube, LampOptions { preset: Some("1U-11W".into()), ..Default::default() });
        let Lamp::UTube(l) = bare.lamp().unwrap() else { panic!("a u-tube") };
        assert_eq!(l.base, None);
        let mut asked = bare.clone();
        asked.options.base_gap_mm = Some(2.0);
        let Lamp::UTube(l) = asked.lamp().unwrap() else { panic!("a u-tube") };
        assert_eq!(l.base.map(|b| b.gap), Some(0.002));
    }

    #[test]
    fn options_that_do_not_apply_or_conflict_are_named() {
        let e = spec(LampKind::Globe, LampOptions { pitch_mm: Some(20.0), ..Default::default() }).lamp().unwrap_err();
        assert_eq!(e.to_string(), "pitch_mm does not apply to a globe lamp (only to spiral)");
        let e = spec(LampKind::Straight, LampOptions { base: Some(true), ..Default::default() }).check().unwrap_err();
        assert!(
            e.to_string().contains("base does not apply to a straight lamp (only to spiral, u-tube, globe)"),
            "{e}"
        );
        let both = LampOptions { tube_diameter_mm: Some(16.0), t_number: Some(5.0), ..Default::default() };
        let e = spec(LampKind::Straight, both).check().unwrap_err();
        assert!(e.to_string().contains("give tube_diameter_mm or t_number, not both"), "{e}");
    }

    #[test]
    fn kinds_read_by_name_and_options_from_serde_refuse_unknown_keys() {
        assert_eq!("u_tube".parse::<LampKind>().unwrap(), LampKind::UTube);
        assert_eq!(" Globe".parse::<LampKind>().unwrap(), LampKind::Globe);
        let e = "candle".parse::<LampKind>().unwrap_err().to_string();
        assert!(e.contains("unknown lamp kind \"candle\" (expected spiral, u-tube, straight, globe)"), "{e}");
        let o: LampOptions =
            serde_json::from_str(r#"{"pitch_mm": 14, "winding": "single", "layout": "rows"}"#).unwrap();
        assert_eq!((o.pitch_mm, o.winding, o.layout), (Some(14.0), Some(Winding::Single), Some(LimbLayout::Rows)));
        let e = serde_json::from_str::<LampOptions>(r#"{"winding": "triple"}"#).unwrap_err().to_string();
        assert!(e.contains("winding must be \"single\" or \"double\", got \"triple\""), "{e}");
        assert!(LampOptions::keys().contains(&"bridge_bend_radius_mm") && !LampOptions::keys().contains(&"pitch"));
    }
}
