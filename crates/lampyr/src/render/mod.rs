//! Pictures of results as PNG files: false-colour illuminance maps with iso-lines, luminaire polar
//! intensity diagrams, and false-colour views of meshes.
//!
//! - [`image`]: an 8-bit sRGB raster, its drawing primitives (rectangles, anti-aliased and dashed
//!   lines, bitmap text) and its atomic PNG writer.
//! - [`font`]: the 5 × 9 bitmap font of printable ASCII and a few symbols.
//! - [`colormap`]: the perceptual false-colour map (lightness rising linearly, viridis-like).
//! - [`ticks`]: nice tick values (1, 2, 2.5, 5 × 10^k) and their labels.
//! - [`contour`]: iso-lines by marching squares, and their levels.
//! - [`map`]: [`illuminance_map`], a field over a plane with axes in metres, a colour bar and iso-lines.
//! - [`polar`]: [`polar_intensity_plot`], the C-plane polar diagram in cd/klm.
//! - [`chart`]: [`line_chart`] and [`heat_map`], a result against the parameters it depends on.
//! - [`mesh_view`](mod@mesh_view): [`mesh_view()`], a z-buffered software rendering of a mesh
//!   coloured by a value per triangle.
//!
//! Every picture is deterministic: the same input gives the same pixels. Bad input is an
//! [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming the picture; writing a file
//! that fails is an [`Error::Io`](crate::Error::Io) naming the path.

pub mod chart;
pub mod colormap;
mod colour_bar;
pub mod contour;
pub mod font;
pub mod image;
pub mod map;
pub mod mesh_view;
pub mod polar;
pub mod ticks;

pub use chart::{heat_map, line_chart, ChartOpts, Series};
pub use colormap::colour;
pub use image::{Image, LineStyle, Rgb};
pub use map::{illuminance_map, Interpolation, MapOpts};
pub use mesh_view::{mesh_view, MeshViewOpts, Projection};
pub use polar::{polar_curves_from, polar_intensity_plot, PolarCurve, PolarOpts};
pub use ticks::nice_ticks;
