//! A luminaire's UGR table (CIE 190:2010): UGR in each of the 19 standard rooms, for the five
//! standard sets of reflectances, seen crosswise and endwise, the luminaires every
//! `spacing_to_height` × H (0.25 as CIE 190 prescribes for catalogues; 1.0 for its worked
//! example).
//!
//! In each room the observer sits at the middle of a wall, eye H = 2 m below the luminaires,
//! looking along the room; every luminaire of the array that CIE 117's position index counts
//! enters the sum with its luminance and solid angle from its photometry and luminous area
//! ([`GlareLuminaire`]); the background is the walls' indirect luminance
//! ([`StandardRoom::background_luminance`]). The luminaire's own flux is used: the table is the
//! "corrected" one, for the lamps the file names.

use rayon::prelude::*;

use super::luminous::LuminousShape;
use super::position::ViewFrame;
use super::standard_room::{Reflectances, StandardRoom, Viewing, STANDARD_REFLECTANCES, STANDARD_ROOMS};
use super::ugr::{unified_glare_rating, GlareLuminaire};
use crate::geometry::DVec3;
use crate::photometry::IntensityDistribution;
use crate::{Error, Result};

/// The spacing-to-height ratio of catalogue tables (CIE 190).
pub const STANDARD_SPACING_TO_HEIGHT: f64 = 0.25;

/// The least spacing-to-height ratio a table is computed at: 1/16, up to 192 × 128 luminaires
/// in the largest room.
pub const MIN_SPACING_TO_HEIGHT: f64 = 0.0625;

/// A UGR table.
#[derive(Clone, Debug, PartialEq)]
pub struct UgrTable {
    /// The luminaires' spacing over H.
    pub spacing_to_height: f64,
    /// One row per standard room ([`STANDARD_ROOMS`]): five columns crosswise then five endwise,
    /// each for the reflectances of [`STANDARD_REFLECTANCES`]; `None` where no luminaire is seen.
    pub rows: Vec<[Option<f64>; 10]>,
}

/// The UGR table of a luminaire of intensity `distribution` (cd) and luminous area `shape`.
pub fn ugr_table(
    distribution: &IntensityDistribution,
    shape: LuminousShape,
    spacing_to_height: f64,
) -> Result<UgrTable> {
    let down = distribution.zonal_flux(0.0, 90.0);
    if down.is_nan() || down <= 0.0 {
        return Err(Error::InvalidParameter(
            "the luminaire sends no light downwards: it has no UGR table (CIE 190 is for luminaires \
             that light the room below them)"
                .into(),
        ));
    }
    if spacing_to_height.is_nan() || spacing_to_height < MIN_SPACING_TO_HEIGHT {
        return Err(Error::InvalidParameter(format!(
            "spacing-to-height ratio {spacing_to_height:?} must be at least {MIN_SPACING_TO_HEIGHT} (CIE 190 uses 0.25)"
        )));
    }
    let view = ViewFrame::new(DVec3::Y).expect("a horizontal line of sight");
    let rooms = STANDARD_ROOMS
        .iter()
        .map(|&size| {
            StandardRoom::new(size, spacing_to_height).ok_or_else(|| {
                Error::InvalidParameter(format!(
                    "spacing-to-height ratio {spacing_to_height:?} must divide every standard room ({} × {} H among \
                     them) into whole cells (0.25, 0.5 or 1, say)",
                    size.across, size.along
                ))
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let rows = rooms.par_iter().map(|room| {
        let eye = room.eye();
        let mut row = [None; 10];
        for (v, viewing) in [Viewing::Crosswise, Viewing::Endwise].into_iter().enumerate() {
            let orientation = viewing.orientation();
            let terms: Vec<_> = room
                .luminaires()
                .filter_map(|position| {
                    GlareLuminaire { position, distribution, orientation: Some(orientation), shape }.term(eye, &view)
                })
                .collect();
            let first = room.first_landing(distribution, orientation);
            for (r, rho) in STANDARD_REFLECTANCES.into_iter().enumerate() {
                let background = room.background_luminance(&first, rho);
                row[5 * v + r] = unified_glare_rating(background, terms.iter().copied());
            }
        }
        row
    });
    Ok(UgrTable { spacing_to_height, rows: rows.collect() })
}

impl UgrTable {
    /// The column headings: "crosswise 70/50/20" … "endwise 30/30/20" (reflectances as
    /// ceiling/walls/floor in per cent).
    pub fn column_names() -> Vec<String> {
        let mut names = Vec::with_capacity(10);
        for viewing in ["crosswise", "endwise"] {
            for r in STANDARD_REFLECTANCES {
                names.push(format!("{viewing} {}", reflectance_label(r)));
            }
        }
        names
    }

    /// The table as CSV: a heading line, then one line a room (its X and Y in H, then the ten
    /// ratings to 0.01; empty where no luminaire is seen).
    pub fn to_csv(&self) -> String {
        let mut out = format!("x_over_h,y_over_h,{}\n", Self::column_names().join(","));
        for (size, row) in STANDARD_ROOMS.iter().zip(&self.rows) {
            out.push_str(&format!("{},{}", size.across, size.along));
            for v in row {
                match v {
                    Some(v) => out.push_str(&format!(",{v:.2}")),
                    None => out.push(','),
                }
            }
            out.push('\n');
        }
        out
    }
}

/// "70/50/20": ceiling, walls and floor reflectances in per cent.
pub fn reflectance_label(r: Reflectances) -> String {
    let pct = |x: f64| (100.0 * x).round() as i64;
    format!("{}/{}/{}", pct(r.ceiling), pct(r.walls), pct(r.floor))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glare::LuminousShape;

    #[test]
    fn a_table_has_its_rooms_and_columns_and_refuses_what_it_cannot_rate() {
        let d = IntensityDistribution::from_fn(crate::photometry::Symmetry::Rotational, 90.0, 5.0, |_, g| {
            if g < 90.0 {
                1000.0 * g.to_radians().cos()
            } else {
                0.0
            }
        })
        .unwrap();
        let shape = LuminousShape::Rectangle { length: 0.6, width: 0.6, sides: [0.0; 4] };
        let t = ugr_table(&d, shape, 1.0).unwrap();
        assert_eq!(t.rows.len(), 19);
        // A rotationally symmetric luminaire with a square opening rates the same both ways.
        for row in &t.rows {
            for k in 0..5 {
                assert!((row[k].unwrap() - row[5 + k].unwrap()).abs() < 1e-9, "{row:?}");
            }
            // Darker walls and ceiling: a darker background, more glare.
            assert!(row[1] > row[0] && row[4] > row[3], "{row:?}");
        }
        let csv = t.to_csv();
        let lines: Vec<_> = csv.lines().collect();
        assert_eq!(lines.len(), 20);
        assert_eq!(lines[0].split(',').nth(2), Some("crosswise 70/50/20"));
        assert_eq!(lines[0].split(',').nth(11), Some("endwise 30/30/20"));
        assert!(lines[19].starts_with("12,8,"), "{}", lines[19]);
        let e = ugr_table(&d, shape, 0.4).unwrap_err().to_string();
        assert!(e.contains("spacing-to-height ratio 0.4"), "{e}");
        let up = d.scaled(0.0);
        assert!(ugr_table(&up, shape, 0.25).unwrap_err().to_string().contains("no light downwards"));
    }
}
