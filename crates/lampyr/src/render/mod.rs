//! Pictures of results as PNG and SVG files: false-colour illuminance maps with iso-lines, luminaire
//! polar intensity diagrams, charts, and false-colour views of meshes.
//!
//! - [`image`]: an 8-bit sRGB raster, its drawing primitives (rectangles, anti-aliased and dashed
//!   lines, anti-aliased text) and its atomic PNG writer.
//! - [`font`]: DejaVu Sans, embedded, laid out and rasterised with anti-aliasing.
//! - [`canvas`]: the drawing operations every plot makes, carried out on an [`Image`] or an [`Svg`].
//! - [`svg`]: vector pictures, text as text.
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

pub mod canvas;
pub mod chart;
pub mod colormap;
mod colour_bar;
pub mod contour;
pub mod font;
#[cfg(test)]
mod golden;
pub mod image;
pub mod map;
pub mod mesh_view;
pub mod polar;
pub mod svg;
pub mod ticks;

pub use canvas::Canvas;
pub use chart::{heat_map, heat_map_svg, line_chart, line_chart_svg, ChartOpts, Series};
pub use colormap::colour;
pub use image::{Image, LineStyle, Rgb};
pub use map::{illuminance_map, illuminance_map_svg, Interpolation, MapOpts};
pub use mesh_view::{mesh_view, MeshViewOpts, Projection};
pub use polar::{polar_curves_from, polar_intensity_plot, polar_intensity_svg, PolarCurve, PolarOpts};
pub use svg::Svg;
pub use ticks::nice_ticks;
