//! lampyr: how light leaves a lamp of any shape and lands on the surfaces around it.
//!
//! The engine: triangle meshes ([`mesh`]), their readers and writers ([`io`]), procedural meshes
//! ([`primitives`]) and parametric lamps ([`lamp`]); small geometric helpers ([`geometry`]), seedable
//! random numbers ([`rng`]) and sampling warps ([`sampling`]); patches ([`patch`]), visibility
//! ([`bvh`]) over a flattened scene ([`scene`]) and form factors ([`formfactor`]), checked against a
//! catalogue of closed forms ([`validation`]); light from lamps onto receivers, the lamps'
//! self-interception and far field ([`lighting`]); interreflection between all surfaces, rooms and
//! work planes ([`radiosity`]); lamps' intensity distributions and their IES and
//! EULUMDAT files ([`photometry`]); PNG pictures of results ([`render`]); one progress reporter for
//! long work ([`progress`]); and its errors ([`error`]). Scene files and whole studies stand above
//! it, in the crate `lampyr-study` (`docs/architecture.md`). It knows nothing of a terminal or of
//! Python.
//!
//! Units: lengths in metres, areas in m², form factors dimensionless, intensities in cd, fluxes in lm,
//! illuminances in lx.

// A library does not print: the command line and the Python package present what it returns.
#![cfg_attr(not(test), deny(clippy::print_stdout, clippy::print_stderr, clippy::dbg_macro))]

pub mod bvh;
pub mod device;
pub mod error;
pub mod formfactor;
pub mod geometry;
pub mod glare;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod io;
pub mod lamp;
pub mod lighting;
pub mod mesh;
pub mod patch;
pub mod photometry;
pub mod primitives;
pub mod progress;
pub mod radiosity;
pub mod render;
pub mod rng;
pub mod sampling;
pub mod scene;
pub mod validation;

pub use error::{Error, Result};
pub use geometry::Vec3;
pub use mesh::{Mesh, MeshBuilder, Unit};
pub use scene::Scene;
