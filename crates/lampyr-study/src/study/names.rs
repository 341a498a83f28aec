//! The names of a study's files, in one place: the fixed ones, and those made from a receiver's
//! name, with the check that no two receivers map to the same file.

use lampyr::{Error, Result};

/// Every number of the study (written last).
pub const REPORT: &str = "report.json";
/// Every surface of the interreflection with its luminance and illuminance per vertex.
pub const ROOM_PLY: &str = "room.ply";
/// The same as binary glTF with vertex colours.
pub const ROOM_GLB: &str = "room.glb";
/// The cut-away view of the room.
pub const ROOM_PNG: &str = "room.png";
/// The polar intensity diagram.
pub const POLAR_PNG: &str = "intensity_polar.png";
/// The same as SVG.
pub const POLAR_SVG: &str = "intensity_polar.svg";
/// The near field against the far field over distance, per direction.
pub const DISTANCE_PNG: &str = "photometric_distance.png";
/// The same as SVG.
pub const DISTANCE_SVG: &str = "photometric_distance.svg";
/// The page that gathers the study for a reader ([`crate::study::html`]).
pub const REPORT_HTML: &str = "report.html";
/// The same page printed to PDF.
pub const REPORT_PDF: &str = "report.pdf";
/// The stem of the lamp's files when it is not one surface's name.
pub const LAMP: &str = "lamp";

/// The files of the lamp, named after its emitting surface (`panel.ies` for a surface "panel"),
/// or `lamp.*` when several surfaces emit or the name is one the study's other files take.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LampFiles {
    /// The intensity distribution as IES LM-63-2019.
    pub ies: String,
    /// The intensity distribution as EULUMDAT.
    pub ldt: String,
    /// The lamp's triangles with their self-interception and exitance per vertex.
    pub ply: String,
    /// The view of the lamp coloured by self-interception.
    pub self_interception_png: String,
    /// The lamp as binary glTF, coloured by self-interception, for the report's 3D view.
    pub glb: String,
}

/// The names of the files of a lamp made of the emitting `surfaces`.
pub fn lamp_files(surfaces: &[String]) -> LampFiles {
    let stem = match surfaces {
        [one] if !one.is_empty() => {
            let stem = file_stem(one);
            // room.ply and room.png are the interreflection's; illuminance_* (irradiance_*) the
            // receivers'. Compared in lower case, for file systems that ignore case.
            let lower = stem.to_ascii_lowercase();
            let taken = ["illuminance_", "irradiance_"].iter().any(|q| lower.starts_with(q));
            let fixed = ["room", "intensity_polar", "photometric_distance", "report"];
            if taken || fixed.contains(&lower.as_str()) {
                LAMP.to_string()
            } else {
                stem
            }
        }
        _ => LAMP.to_string(),
    };
    LampFiles {
        ies: format!("{stem}.ies"),
        ldt: format!("{stem}.ldt"),
        ply: format!("{stem}.ply"),
        self_interception_png: format!("{stem}_self_interception.png"),
        glb: format!("{stem}.glb"),
    }
}

/// A receiver's name as a file-name part: letters, digits, '-' and '_' kept, the rest '_'.
pub fn file_stem(name: &str) -> String {
    let s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
    if s.is_empty() {
        "receiver".into()
    } else {
        s
    }
}

/// The stem of a receiver's files (`illuminance_work-plane`): the quantity's name, then the
/// receiver's [`file_stem`]; the extension (`.csv`, `.ply`, `.png`) follows.
pub fn receiver_stem(quantity: &str, receiver: &str) -> String {
    format!("{quantity}_{}", file_stem(receiver))
}

/// Refuses receivers whose names map to the same files (`"a b"` and `"a_b"` both give
/// `…_a_b.csv`), naming both, before any work is done.
pub fn check_receiver_names<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<()> {
    let mut seen: Vec<(String, &str)> = Vec::new();
    for name in names {
        let stem = file_stem(name);
        if let Some((_, first)) = seen.iter().find(|(s, _)| *s == stem) {
            return Err(Error::InvalidParameter(format!(
                "receivers {first:?} and {name:?} would write the same files (…_{stem}.csv): give them names \
                 that differ in their letters, digits, '-' or '_'"
            )));
        }
        seen.push((stem, name));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stems_keep_letters_digits_and_dashes() {
        assert_eq!(file_stem("work plane/2"), "work_plane_2");
        assert_eq!(file_stem("wall-1_a"), "wall-1_a");
        assert_eq!(file_stem(""), "receiver");
        assert_eq!(receiver_stem("illuminance", "desk 1"), "illuminance_desk_1");
    }

    #[test]
    fn the_lamp_files_take_the_emitting_surface_s_name_unless_another_file_has_it() {
        let files = |names: &[&str]| lamp_files(&names.iter().map(|n| n.to_string()).collect::<Vec<_>>());
        assert_eq!(files(&["panel"]).ies, "panel.ies");
        assert_eq!(files(&["flat panel"]).self_interception_png, "flat_panel_self_interception.png");
        assert_eq!(files(&["lamp"]).ldt, "lamp.ldt");
        assert_eq!(files(&["a", "b"]).ply, "lamp.ply");
        for taken in ["room", "Room", "illuminance_floor", "Irradiance_floor", "intensity_polar", ""] {
            assert_eq!(files(&[taken]).ply, "lamp.ply");
        }
    }

    #[test]
    fn names_that_map_to_one_file_are_refused_naming_both() {
        assert!(check_receiver_names(["floor", "wall", "a_b"]).is_ok());
        let e = check_receiver_names(["floor", "a b", "a_b"]).unwrap_err().to_string();
        assert!(e.contains("receivers \"a b\" and \"a_b\" would write the same files (…_a_b.csv)"), "{e}");
    }
}
