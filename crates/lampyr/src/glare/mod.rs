//! Discomfort glare: the unified glare rating (UGR) of CIE 117:1995 for observers, and a
//! luminaire's UGR table in CIE 190:2010's standard rooms.
//!
//! - [`position`]: the Guth position index (CIE 117 Table 4.1; below the line of sight, Iwata and
//!   Osterhaus's use of the Luckiesh–Guth formula).
//! - [`luminous`]: a luminaire's luminous area and the area it shows towards an eye.
//! - [`ugr`]: UGR = 8 log₁₀[(0.25 / L_b) Σ L² ω / p²] and each luminaire's term.
//! - [`standard_room`]: CIE 190's rooms, arrays and background luminance.
//! - [`table`]: the UGR table of a luminaire.
//! - [`observer`]: each luminaire's term for an observer in a scene, lamp meshes included.
//! - [`background`]: the background luminance in a box room by CIE 190's flux transfer.
//! - [`mod@file`]: a luminaire's photometry and luminous area from its IES or EULUMDAT file.
//!
//! Units: luminance cd/m², solid angle sr, intensity cd, lengths m.

pub mod background;
pub mod file;
pub mod luminous;
pub mod observer;
pub mod position;
pub mod standard_room;
pub mod table;
pub mod ugr;

pub use background::{room_background_luminance, RoomLuminaire};
pub use file::{read_glare_luminaire, read_luminaire_with_area, GlareFile, NO_LUMINOUS_AREA};
pub use luminous::LuminousShape;
pub use observer::{lamp_terms, point_source_terms, Observer};
pub use position::ViewFrame;
pub use standard_room::{
    FirstLanding, Reflectances, RoomSize, StandardRoom, Viewing, STANDARD_REFLECTANCES, STANDARD_ROOMS,
};
pub use table::{reflectance_label, ugr_table, UgrTable, STANDARD_SPACING_TO_HEIGHT};
pub use ugr::{unified_glare_rating, GlareLuminaire, GlareTerm};
