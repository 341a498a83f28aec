//! The solvers: shooting by progressive refinement (Cohen, Chen, Wallace & Greenberg 1988) or by
//! Gauss–Seidel sweeps, to a relative residual, with the energy balance of every surface.

use std::time::Instant;

use super::external::ExternalLight;
use super::plan::{byte_size, gib, plan};
use super::rows::{self, Rows};
use super::{SolveParams, Solver, Storage, System};
use crate::device::Device;
use crate::progress::Progress;
use crate::{Error, Result};

/// Flux of one surface, lm.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceEnergy {
    pub name: String,
    pub area_m2: f64,
    pub emitted_lm: f64,
    /// Light arriving on its sides (both sides added).
    pub received_lm: f64,
    /// Light arriving straight from the emitters, before any reflection.
    pub received_direct_lm: f64,
    pub absorbed_lm: f64,
    /// Mean illuminance of its front side, lx, with interreflection and direct only.
    pub mean_illuminance_lx: f64,
    pub mean_direct_illuminance_lx: f64,
}

/// The solution.
#[derive(Clone, Debug)]
pub struct Radiosity {
    /// Radiosity (exitance) of each element, lm/m²; its luminance is B/π cd/m².
    pub radiosity: Vec<f64>,
    /// Irradiance of each element's side, lx.
    pub irradiance: Vec<f64>,
    /// Irradiance straight from the emitters, lx.
    pub direct_irradiance: Vec<f64>,
    pub surfaces: Vec<SurfaceEnergy>,
    /// Flux emitted by the surfaces and the point sources, lm.
    pub emitted_lm: f64,
    /// Of it, the point sources' (external light), lm.
    pub point_source_lm: f64,
    pub absorbed_lm: f64,
    /// Light that met nothing (left through openings).
    pub escaped_lm: f64,
    /// Light received but not yet shot when the solve stopped (counted in B, not yet passed on).
    pub unshot_lm: f64,
    /// Unshot over emitted flux.
    pub residual: f64,
    pub converged: bool,
    /// Sweeps (Gauss–Seidel) or shots (progressive refinement).
    pub iterations: usize,
    pub solver: Solver,
    /// Whether the form factors were stored (else computed on demand).
    pub stored: bool,
    /// Bytes the stored form factors took.
    pub form_factor_bytes: u64,
    pub hemicubes: usize,
    pub form_factor_seconds: f64,
    /// The device that rendered the stored form factors' hemicubes (the CPU where the GPU was asked
    /// for and there is none, and for form factors computed on demand).
    pub form_factor_device: Device,
    pub solve_seconds: f64,
}

impl Radiosity {
    /// A sentence for the user when the solve stopped short of its tolerance, else `None`.
    pub fn warning(&self, tolerance: f64) -> Option<String> {
        (!self.converged).then(|| {
            format!(
                "the radiosity solve stopped after {} {} with a residual of {:.3e}, above the tolerance {:.1e}: \
                 raise max_iterations or the tolerance",
                self.iterations,
                if self.solver == Solver::GaussSeidel { "sweeps" } else { "shots" },
                self.residual,
                tolerance
            )
        })
    }
}

/// Solves `system`; see [`solve_with`].
pub fn solve(system: &System, params: &SolveParams, progress: &dyn Progress) -> Result<Radiosity> {
    solve_with(system, params, None, progress)
}

/// Solves `system` with the light of `external` sources added. `progress` sees the stages "form factors" (rows) and "solve" (iterations) and
/// can cancel.
///
/// Errors: a tolerance that is not positive, stored form factors above the memory limit (with
/// [`Storage::Stored`], or Gauss–Seidel), on-demand storage with Gauss–Seidel, a scene that emits
/// nothing, [`Error::Cancelled`].
pub fn solve_with(
    system: &System,
    params: &SolveParams,
    external: Option<&ExternalLight>,
    progress: &dyn Progress,
) -> Result<Radiosity> {
    if !(params.tolerance.is_finite() && params.tolerance > 0.0) {
        return Err(Error::InvalidParameter(format!(
            "radiosity: tolerance must be positive, got {}",
            params.tolerance
        )));
    }
    if params.max_iterations == 0 {
        return Err(Error::InvalidParameter("radiosity: max_iterations must be at least 1".into()));
    }
    if let Some(x) = external {
        if x.irradiance.len() != system.element_count() || !(x.flux.is_finite() && x.flux >= 0.0) {
            return Err(Error::InvalidParameter(format!(
                "radiosity: {} external irradiances for {} elements, flux {}",
                x.irradiance.len(),
                system.element_count(),
                x.flux
            )));
        }
    }
    let external_flux = external.map_or(0.0, |x| x.flux);
    let emitted = system.emitted_flux() + external_flux;
    if emitted <= 0.0 {
        return Err(Error::InvalidParameter("radiosity: nothing emits light".into()));
    }
    let stored = match (params.storage, params.solver) {
        (Storage::OnDemand, Solver::GaussSeidel) => {
            return Err(Error::Solver(
                "Gauss–Seidel needs stored form factors; use the progressive solver to compute them on demand".into(),
            ))
        }
        (Storage::OnDemand, Solver::Progressive) => false,
        (storage, solver) => {
            let plan = plan(system);
            let fits = plan.bytes <= params.memory_limit;
            progress.note(&format!(
                "radiosity: {} patches, {} hemicubes; the stored form factors will take about {} \
                 ({} rows of {:.0} entries; limit {}){}",
                system.patch_count(),
                plan.hemicubes,
                byte_size(plan.bytes),
                plan.rows,
                plan.mean_entries,
                byte_size(params.memory_limit),
                if fits || solver == Solver::GaussSeidel || storage == Storage::Stored {
                    ""
                } else {
                    ": above it, so they are computed on demand"
                }
            ));
            if !fits && (storage == Storage::Stored || solver == Solver::GaussSeidel) {
                return Err(Error::Solver(format!(
                    "the stored form factors need about {:.2} GiB ({} rows of {:.0} entries), above the limit of {:.2} GiB: \
                     raise the memory limit, make the patches larger, or use the progressive solver, which computes \
                     them on demand",
                    gib(plan.bytes),
                    plan.rows,
                    plan.mean_entries,
                    gib(params.memory_limit)
                )));
            }
            fits
        }
    };

    let t0 = Instant::now();
    let rows = if stored { Some(Rows::compute(system, params.device, progress)?) } else { None };
    let form_factor_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut state = State::new(system);
    if let Some(x) = external {
        state.receive_external(system, x);
    }
    let mut source = RowSource {
        system,
        stored: rows.as_ref(),
        renderer: rows::Renderer::default(),
        buffer: Vec::new(),
        hemicubes: 0,
    };

    // Light straight from the emitters.
    for e in 0..system.element_count() {
        if system.exitance[e] > 0.0 && system.active[e] {
            let flux = system.exitance[e] * system.element_area(e);
            for &(f, factor) in source.row(e) {
                state.direct[f as usize] += flux * factor as f64 / system.element_area(f as usize);
            }
        }
    }

    let mut iterations = 0;
    let mut converged = state.unshot_flux() <= params.tolerance * emitted;
    match params.solver {
        Solver::GaussSeidel => {
            progress.stage("solve", 0);
            while !converged && iterations < params.max_iterations {
                if progress.cancelled() {
                    return Err(Error::Cancelled);
                }
                for e in 0..system.element_count() {
                    if state.unshot[e] > 0.0 && system.active[e] {
                        state.shoot(system, e, source.row(e));
                    }
                }
                iterations += 1;
                progress.advance(1);
                converged = state.unshot_flux() <= params.tolerance * emitted;
            }
        }
        Solver::Progressive => {
            progress.stage("solve", 0);
            let areas: Vec<f64> = (0..system.element_count()).map(|e| system.element_area(e)).collect();
            while !converged && iterations < params.max_iterations {
                if iterations % 64 == 0 && progress.cancelled() {
                    return Err(Error::Cancelled);
                }
                let (e, _) = state
                    .unshot
                    .iter()
                    .zip(&areas)
                    .enumerate()
                    .map(|(e, (u, a))| (e, u * a))
                    .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
                state.shoot(system, e, source.row(e));
                iterations += 1;
                if iterations % 64 == 0 {
                    progress.advance(64);
                    converged = state.unshot_flux() <= params.tolerance * emitted;
                }
            }
            converged = state.unshot_flux() <= params.tolerance * emitted;
        }
    }
    let solve_seconds = t1.elapsed().as_secs_f64();
    let unshot = state.unshot_flux();

    // Per surface.
    let mut surfaces = Vec::new();
    let mut absorbed_total = 0.0;
    for s in &system.surfaces {
        let mut energy = SurfaceEnergy {
            name: s.name.clone(),
            area_m2: s.area,
            emitted_lm: 0.0,
            received_lm: 0.0,
            received_direct_lm: 0.0,
            absorbed_lm: 0.0,
            mean_illuminance_lx: 0.0,
            mean_direct_illuminance_lx: 0.0,
        };
        let mut front = (0.0, 0.0);
        for p in s.patches.clone() {
            for e in [2 * p as usize, 2 * p as usize + 1] {
                let a = system.element_area(e);
                energy.emitted_lm += system.exitance[e] * a;
                energy.received_lm += state.received[e];
                energy.received_direct_lm += state.direct[e] * a;
                energy.absorbed_lm += state.absorbed[e];
            }
            let a = system.patch_area[p as usize];
            front.0 += state.received[2 * p as usize];
            front.1 += state.direct[2 * p as usize] * a;
        }
        if s.area > 0.0 {
            energy.mean_illuminance_lx = front.0 / s.area;
            energy.mean_direct_illuminance_lx = front.1 / s.area;
        }
        absorbed_total += energy.absorbed_lm;
        surfaces.push(energy);
    }
    let irradiance = (0..system.element_count()).map(|e| state.received[e] / system.element_area(e)).collect();
    let hemicubes = match &rows {
        Some(r) => r.hemicubes,
        None => source.hemicubes,
    };
    Ok(Radiosity {
        radiosity: state.radiosity,
        irradiance,
        direct_irradiance: state.direct,
        surfaces,
        emitted_lm: emitted,
        point_source_lm: external_flux,
        absorbed_lm: absorbed_total,
        escaped_lm: state.escaped,
        unshot_lm: unshot,
        residual: unshot / emitted,
        converged,
        iterations,
        solver: params.solver,
        stored,
        form_factor_bytes: rows.as_ref().map_or(0, |r| r.bytes()),
        hemicubes,
        form_factor_seconds,
        form_factor_device: rows.as_ref().map_or(Device::Cpu, |r| r.device),
        solve_seconds,
    })
}

/// Each shooter's row: the stored one, or one rendered on demand.
struct RowSource<'a> {
    system: &'a System,
    stored: Option<&'a Rows>,
    renderer: rows::Renderer,
    buffer: Vec<(u32, f32)>,
    /// Hemicubes rendered on demand.
    hemicubes: usize,
}

impl RowSource<'_> {
    fn row(&mut self, e: usize) -> &[(u32, f32)] {
        match self.stored {
            Some(rows) => rows.row(e),
            None => {
                self.buffer = self.renderer.row(self.system, e);
                let p = e / 2;
                self.hemicubes += (self.system.sample_start[p + 1] - self.system.sample_start[p]) as usize;
                &self.buffer
            }
        }
    }
}

/// The shooting state, per element.
struct State {
    area: Vec<f64>,
    radiosity: Vec<f64>,
    unshot: Vec<f64>,
    /// Flux received, lm.
    received: Vec<f64>,
    /// Irradiance straight from the emitters, lx.
    direct: Vec<f64>,
    /// Flux absorbed, lm.
    absorbed: Vec<f64>,
    escaped: f64,
}

impl State {
    fn new(system: &System) -> State {
        let n = system.element_count();
        let unshot = (0..n).map(|e| if system.active[e] { system.exitance[e] } else { 0.0 }).collect();
        State {
            area: (0..n).map(|e| system.element_area(e)).collect(),
            radiosity: system.exitance.clone(),
            unshot,
            received: vec![0.0; n],
            direct: vec![0.0; n],
            absorbed: vec![0.0; n],
            escaped: 0.0,
        }
    }

    /// Light from outside the system arrives: each element absorbs, reflects and transmits it as
    /// if shot; what reaches no element escapes.
    fn receive_external(&mut self, system: &System, x: &ExternalLight) {
        let mut landed = 0.0;
        for (f, &h) in x.irradiance.iter().enumerate() {
            if h <= 0.0 {
                continue;
            }
            let a = self.area[f];
            let phi = h * a;
            landed += phi;
            self.received[f] += phi;
            self.direct[f] += h;
            let reflected = system.reflectance[f] * phi;
            let transmitted = system.transmittance[f] * phi;
            self.absorbed[f] += phi - reflected - transmitted;
            if reflected > 0.0 {
                self.radiosity[f] += reflected / a;
                self.unshot[f] += reflected / a;
            }
            if transmitted > 0.0 {
                self.radiosity[f ^ 1] += transmitted / a;
                self.unshot[f ^ 1] += transmitted / a;
            }
        }
        self.escaped += x.flux - landed;
    }

    /// Flux received but not yet passed on, lm.
    fn unshot_flux(&self) -> f64 {
        self.unshot.iter().zip(&self.area).map(|(u, a)| u * a).sum()
    }

    /// Element `e` shoots its unshot flux along `row`: each receiver absorbs, reflects (to its own
    /// unshot) and transmits (to its other side's); what the row misses escapes.
    fn shoot(&mut self, system: &System, e: usize, row: &[(u32, f32)]) {
        let flux = self.unshot[e] * self.area[e];
        self.unshot[e] = 0.0;
        let mut sent = 0.0;
        for &(f, factor) in row {
            let f = f as usize;
            let phi = flux * factor as f64;
            sent += phi;
            self.received[f] += phi;
            let reflected = system.reflectance[f] * phi;
            let transmitted = system.transmittance[f] * phi;
            self.absorbed[f] += phi - reflected - transmitted;
            let a = self.area[f];
            if reflected > 0.0 {
                self.radiosity[f] += reflected / a;
                self.unshot[f] += reflected / a;
            }
            if transmitted > 0.0 {
                self.radiosity[f ^ 1] += transmitted / a;
                self.unshot[f ^ 1] += transmitted / a;
            }
        }
        self.escaped += flux - sent;
    }
}
