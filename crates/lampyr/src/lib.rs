//! lampyr: how light leaves a lamp of any shape and lands on the surfaces around it.
//!
//! The engine: triangle meshes in and out ([`io`]), patches ([`patch`]), visibility ([`bvh`]),
//! form factors ([`formfactor`]); procedural meshes ([`primitives`]) and parametric lamps ([`lamp`]);
//! lamps' intensity distributions and their IES and EULUMDAT files ([`photometry`]); scene files
//! ([`scene_file`]). It knows nothing of a terminal or of Python.
//!
//! Units: lengths in metres, areas in m², form factors dimensionless, intensities in cd, fluxes in lm.

pub mod bvh;
pub mod error;
pub mod formfactor;
pub mod geometry;
pub mod io;
pub mod lamp;
pub mod lighting;
pub mod mesh;
pub mod patch;
pub mod photometry;
pub mod primitives;
pub mod rng;
pub mod sampling;
pub mod scene;
pub mod scene_file;
pub mod study;
pub mod validation;

pub use error::{Error, Result};
pub use geometry::Vec3;
pub use mesh::{Mesh, MeshBuilder, Unit};
pub use scene::Scene;
