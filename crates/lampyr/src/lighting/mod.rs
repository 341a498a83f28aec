//! Light from lamps onto receivers: illuminance with the lamp's self-occlusion, the lamp's
//! self-interception and escape efficiency, its far-field intensity distribution, and the distance
//! beyond which it acts as a point source.
//!
//! - [`sources`]: surface emitters (exitance per triangle), point sources, occluders.
//! - [`focused`]: point form factors to the visible parts of the emitters from one view aimed at
//!   them (exact for triangles in full view).
//! - [`mod@illuminance`]: E = Σ_t M_t F_t + Σ_s I_s cos θ / d², lx, at many points in parallel.
//! - [`interception`]: the share of emitted flux that lands on the lamp itself, and what escapes
//!   when the tube reflects and transmits.
//! - [`intensity`]: I(C, γ) = Σ_t L_t A_t,visible,projected(ω), cd.
//! - [`distance`]: near field against far field, the photometric distance.
//! - [`quantity`]: what a point measures: planar, vertical, cylindrical or semi-cylindrical
//!   illuminance.
//! - [`rays`]: rays that leave a lamp, for ray files (IES TM-25).
//! - [`ray_source`]: a ray file's rays as a source in a scene, followed to the receivers.
//!
//! Units: lengths m, areas m², exitance lm/m², luminance cd/m², intensity cd, illuminance lx,
//! flux lm (or W, W/m², W/sr and W/m² throughout for radiometric work).

pub mod distance;
pub mod emitter;
pub mod focused;
pub mod illuminance;
pub mod intensity;
pub mod interception;
pub mod quantity;
mod raster;
pub mod ray_source;
pub mod rays;
mod refine;
pub mod sources;
mod view;
mod visible;

pub use emitter::{Emission, Emitter, EmitterSpec, PerTriangle};
pub use focused::FocusedView;
pub use illuminance::{
    check_tolerance, illuminance, illuminance_with_errors, Illuminance, IlluminanceMethod, IlluminanceParams,
    DEFAULT_RESOLUTION, DEFAULT_TOLERANCE,
};
pub use quantity::{quantity_illuminance, Quantity};
pub use sources::{emitting_triangles, uniform_exitance, LightScene, PointSource, SurfaceSource};

/// Whether `v` is a number above 0 (false for NaN).
#[inline]
pub(crate) fn positive(v: f64) -> bool {
    v > 0.0
}
