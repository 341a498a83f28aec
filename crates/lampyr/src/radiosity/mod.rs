//! Radiosity with interreflection: every surface of a scene exchanges diffuse light with every other.
//!
//! Each patch p has a front and a back side, its elements e = 2p (front) and 2p + 1 (back). The
//! radiosity B_e (lm/m²) of an element is what it emits plus what it reflects of the light arriving
//! on its own side and transmits of the light arriving on the other:
//!
//!   B_e = E_e + ρ_e H_e + τ_e H_ē,   H_e = Σ_f (A_f / A_e) F_fe B_f,
//!
//! with H_e the irradiance (lx) of side e, ē the other side of the same patch and F_fe the form
//! factor from element f to element e (dimensionless). F_fe comes from a hemicube at f (the shooter's
//! view, [`crate::formfactor::Hemicube::sided_factors`]), so that the light leaving f is shared out
//! exactly: Σ_e F_fe plus the share that sees nothing (escapes through openings) is 1, and the energy
//! balance emitted = absorbed + escaped holds to rounding whatever the hemicube's resolution.
//!
//! Three kinds of surface ([`SurfaceKind`]):
//! - [`SurfaceKind::Opaque`]: a front side that reflects ρ; its back absorbs what reaches it.
//! - [`SurfaceKind::TwoSided`]: both sides reflect ρ and transmit τ to the other (a thin diffuser).
//! - [`SurfaceKind::Lamp`]: the shell of a closed emitter, as in [`crate::lighting::interception`]:
//!   its triangles are grouped into patches, each patch's form factors are the area-weighted mean of
//!   hemicubes at each of its triangles, and the light it intercepts leaves again with
//!   ρ′ = ρ + τ²/(1 − ρ) (the light that passes the wall is scattered in the cavity and comes out).
//!
//! The system is solved by shooting ([`Solver`]): progressive refinement (Cohen, Chen, Wallace &
//! Greenberg 1988), which shoots the element with the most unshot flux first, or Gauss–Seidel sweeps,
//! which shoot every element's unshot flux in turn. Both stop when the unshot flux falls below
//! `tolerance` times the emitted flux (the relative residual), or at a maximum with
//! [`Radiosity::converged`] false. Form factors are stored sparse in f32 when they fit in
//! `memory_limit` ([`plan`] says how much they take before anything is computed) or, for progressive
//! refinement, computed on demand from each shooter.

mod external;
mod plan;
pub mod room;
mod rows;
mod solve;
mod system;

use crate::device::Device;
use crate::mesh::Mesh;
use crate::{Error, Result};

pub use external::{point_source_light, ray_light, ExternalLight};
pub use plan::{byte_size, plan, Plan};
pub use rows::Rows;
pub use solve::{solve, solve_with, Radiosity, SurfaceEnergy};
pub use system::{build_system, SurfaceInfo, System};

/// How a surface takes part in the exchange.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SurfaceKind {
    /// Front side reflects; the back absorbs.
    #[default]
    Opaque,
    /// Both sides reflect and transmit.
    TwoSided,
    /// The shell of a closed emitter (a lamp's tube): front side only, effective reflectance ρ′.
    Lamp,
}

/// A surface of a radiosity scene.
#[derive(Clone, Debug)]
pub struct RadiositySurface {
    pub name: String,
    /// Its mesh; each face is one patch (subdivide it first, [`crate::patch::subdivide`]); the
    /// triangles of a [`SurfaceKind::Lamp`] are grouped into patches by [`SystemParams::lamp_cell`].
    pub mesh: Mesh,
    pub kind: SurfaceKind,
    /// Diffuse reflectance, 0 to 1.
    pub reflectance: f64,
    /// Diffuse transmittance, 0 to 1, with reflectance + transmittance ≤ 1.
    pub transmittance: f64,
    /// Exitance of its front side, lm/m² (0: it does not emit).
    pub exitance: f64,
}

/// How the system is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SystemParams {
    /// Hemicube resolution (pixels along the top face's edge) at the patches of ordinary surfaces.
    pub resolution: usize,
    /// Hemicube resolution at the triangles of lamps.
    pub lamp_resolution: usize,
    /// Edge of the grid cells that group a lamp's triangles into patches, m; `None`: cells of 1/600
    /// of the lamp's area, as [`crate::lighting::interception`] does.
    pub lamp_cell: Option<f64>,
}

impl Default for SystemParams {
    fn default() -> Self {
        SystemParams { resolution: 128, lamp_resolution: 128, lamp_cell: None }
    }
}

/// The solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// Sweeps shooting every element's unshot flux in order.
    #[default]
    GaussSeidel,
    /// Progressive refinement: the element with the most unshot flux shoots next.
    Progressive,
}

impl Storage {
    pub fn name(self) -> &'static str {
        match self {
            Storage::Auto => "auto",
            Storage::Stored => "stored",
            Storage::OnDemand => "on-demand",
        }
    }
}

impl Solver {
    pub fn name(self) -> &'static str {
        match self {
            Solver::GaussSeidel => "gauss-seidel",
            Solver::Progressive => "progressive",
        }
    }
}

impl std::str::FromStr for Solver {
    type Err = Error;
    fn from_str(s: &str) -> Result<Solver> {
        match s {
            "gauss-seidel" | "gauss_seidel" | "gs" => Ok(Solver::GaussSeidel),
            "progressive" | "shooting" => Ok(Solver::Progressive),
            _ => Err(Error::InvalidParameter(format!("unknown solver {s:?} (expected gauss-seidel or progressive)"))),
        }
    }
}

/// Where the form factors live during the solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Storage {
    /// Stored when they fit in the memory limit; otherwise computed on demand (progressive
    /// refinement) or refused (Gauss–Seidel).
    #[default]
    Auto,
    /// Stored, or refused when they do not fit.
    Stored,
    /// Computed from each shooter when it shoots (progressive refinement only).
    OnDemand,
}

/// How the system is solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveParams {
    pub solver: Solver,
    /// Stop when the unshot flux is at most this share of the emitted flux.
    pub tolerance: f64,
    /// Most sweeps (Gauss–Seidel) or shots (progressive refinement).
    pub max_iterations: usize,
    pub storage: Storage,
    /// Most bytes the stored form factors may take.
    pub memory_limit: u64,
    /// Where the stored form factors' hemicubes are rendered (those computed on demand always are
    /// on the CPU).
    pub device: Device,
}

impl Default for SolveParams {
    fn default() -> Self {
        SolveParams {
            solver: Solver::GaussSeidel,
            tolerance: 1e-4,
            max_iterations: 10_000,
            storage: Storage::Auto,
            memory_limit: 8 << 30,
            device: Device::Cpu,
        }
    }
}

#[cfg(test)]
mod tests;
