//! Photometry: luminous intensity distributions of luminaires, their flux, the IES LM-63 and
//! EULUMDAT files that carry them, and the illuminance a point source gives.
//!
//! - [`distribution`]: I(C, γ) in cd on a grid of C planes and γ angles (CIE C-γ system, γ = 0 at
//!   nadir), bilinear interpolation under the five symmetries, exact flux quadrature, zonal fluxes.
//! - [`ies`]: IES LM-63-2019 writer; reader of LM-63-2019, -2002, -1995 and -1991 files.
//! - [`eulumdat`]: EULUMDAT (.ldt) writer and reader.
//! - [`point_source`]: E = I cos θ / d² from a point source with a distribution.
//! - [`file`](mod@file): a luminaire's distribution from a file of any of these formats.
//! - [`tm25`]: IES TM-25 ray files, read and written, and the far field of their rays.
//! - [`computed`]: the IES and EULUMDAT files of a lamp lampyr computed, alike from every command.
//!
//! Units: intensities in cd (EULUMDAT's cd/klm converted with the lamp flux), fluxes in lm, angles in
//! degrees, lengths in metres (EULUMDAT's millimetres and IES feet converted where said), illuminance in lx.
//! Readers never panic: every error names the file and the line.

pub mod computed;
pub mod distribution;
pub mod eulumdat;
pub mod file;
pub mod ies;
pub mod point_source;
mod text;
pub mod tm25;

pub use distribution::{angles, direction, IntensityDistribution, Symmetry, ZonalFlux};
pub use eulumdat::{LampSet, LdtFile};
pub use file::{read_luminaire, PhotometryFormat};
pub use ies::{IesFile, IesVersion, LuminousOpening};
pub use point_source::illuminance_from_point_source;
pub use tm25::RaySet;
