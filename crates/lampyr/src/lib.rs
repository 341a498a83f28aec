//! lampyr: how light leaves a lamp of any shape and lands on the surfaces around it.
//!
//! The engine: triangle meshes in ([`io`]), patches ([`patch`]), visibility ([`bvh`]),
//! and their IES and EULUMDAT files ([`photometry`]). It knows nothing of a terminal or of Python.
//! form factors ([`formfactor`]); procedural meshes ([`primitives`]) and parametric lamps ([`lamp`]). It knows nothing of a terminal or of Python.
//! form factors ([`formfactor`]); procedural meshes ([`primitives`]); lamps' intensity distributions
//!
//! Units: lengths in metres, areas in m², form factors dimensionless, intensities in cd, fluxes in lm.

pub mod bvh;
pub mod error;
pub mod formfactor;
pub mod geometry;
pub mod io;
pub mod lamp;
pub mod mesh;
pub mod patch;
pub mod photometry;
pub mod primitives;
pub mod render;
pub mod rng;
pub mod sampling;
pub mod scene;
pub mod validation;

pub use error::{Error, Result};
pub use geometry::Vec3;
pub use mesh::{Mesh, MeshBuilder, Unit};
pub use scene::Scene;
