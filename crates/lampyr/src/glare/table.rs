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
use super::standard_room::{StandardRoom, Viewing, STANDARD_REFLECTANCES, STANDARD_ROOMS};
use super::ugr::{unified_glare_rating, GlareLuminaire};
use crate::geometry::DVec3;
use crate::photometry::IntensityDistribution;
use crate::{Error, Result};

/// The spacing-to-height ratio of catalogue tables (CIE 190).
pub const STANDARD_SPACING_TO_HEIGHT: f64 = 0.25;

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
    let view = ViewFrame::new(DVec3::Y).expect("a horizontal line of sight");
    let rooms = STANDARD_ROOMS
        .iter()
        .map(|&size| {
            StandardRoom::new(size, spacing_to_height).ok_or_else(|| {
                Error::InvalidParameter(format!(
                    "spacing-to-height ratio {spacing_to_height} must divide every standard room ({} × {} H among \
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
