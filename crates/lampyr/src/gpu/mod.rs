//! Hemicubes and cubic tetrahedra on a graphics card (cargo feature `gpu`), through wgpu.
//!
//! The paper rendered each hemicube with OpenGL. Here a batch of solids is drawn per submission:
//! every face of every solid of the batch is a viewport of one atlas, an item buffer of 32-bit
//! triangle ids (the top bit set where the back side is seen) with a 32-bit float depth buffer.
//! A compute pass then adds each covered pixel's weight to its solid's accumulator of the triangle
//! it sees, and only the touched accumulators are read back.
//!
//! Same answers as the CPU. The faces, their pixel grids and the pixel weights are the CPU
//! rasteriser's own ([`crate::formfactor::Hemicube`], [`crate::formfactor::CubicTetrahedron`]);
//! the pixel centres and the nearest-surface rule are the same; depth is the distance w along the
//! face's axis, written per pixel (the CPU compares 1/w). The weights are summed as 64-bit integers
//! in units of 2⁻⁶⁰, so that a sum is exact and does not depend on the order of the pixels (a run
//! repeats bit for bit on the same device and driver). A form factor differs from the CPU's only
//! where the rasteriser's snapping of corners to sub-pixel positions sends a pixel at an edge the
//! other way, or two surfaces lie within single-precision rounding in depth (the tolerance is
//! stated and tested in `tests.rs`).
//!
//! Coordinates are sent in single precision, relative to the centre of the scene's bounding box:
//! about 6e-8 of the scene's size. Geometry nearer the eye than a millionth of the scene's diagonal
//! is clipped (the CPU clips at 1e-9 of each triangle's extent), and a triangle whose plane passes
//! that near the eye is dropped as seen edge-on (the CPU finds it covers nothing, or culls it in the
//! tangent plane; drawn, rounding would smear it over the horizon's pixels).

mod projector;
#[cfg(test)]
mod tests;

pub use projector::{Projector, Solid};

use crate::{Error, Result};
use std::sync::{Arc, Mutex, OnceLock};

/// Whether an adapter renders on the CPU: wgpu says so ([`wgpu::DeviceType::Cpu`]), or it is
/// Mesa's llvmpipe (or lavapipe, its Vulkan driver) by name.
fn is_software_adapter(info: &wgpu::AdapterInfo) -> bool {
    let name = info.name.to_ascii_lowercase();
    info.device_type == wgpu::DeviceType::Cpu || name.contains("llvmpipe") || name.contains("lavapipe")
}

/// An opened graphics device and its queue.
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    /// The first error the device reported outside an error scope (out of memory, a lost
    /// device), returned by the next wait instead of wgpu's default, which panics.
    failure: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// Opens the first adapter wgpu finds, preferring a discrete card; the back ends are those of
    /// `WGPU_BACKEND` (for example `gl`, `vulkan`) or else all this build has (Vulkan, OpenGL
    /// through EGL). Needs compute shaders, storage buffers and indirect dispatch (OpenGL 4.3 or
    /// Vulkan).
    pub fn open() -> Result<Gpu> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        };
        let adapter = pollster::block_on(instance.request_adapter(&options))
            .map_err(|e| Error::Device(format!("no graphics adapter found ({e})")))?;
        let info = adapter.get_info();
        let needed = wgpu::DownlevelFlags::COMPUTE_SHADERS | wgpu::DownlevelFlags::INDIRECT_EXECUTION;
        let downlevel = adapter.get_downlevel_capabilities();
        if !downlevel.flags.contains(needed) {
            return Err(Error::Device(format!(
                "the graphics adapter {} ({:?}) lacks compute shaders or indirect dispatch",
                info.name, info.backend
            )));
        }
        let limits = adapter.limits();
        let descriptor =
            wgpu::DeviceDescriptor { label: Some("lampyr"), required_limits: limits.clone(), ..Default::default() };
        let (device, queue) = pollster::block_on(adapter.request_device(&descriptor))
            .map_err(|e| Error::Device(format!("the graphics adapter {} refused a device: {e}", info.name)))?;
        let failure = Arc::new(Mutex::new(None));
        let record = Arc::clone(&failure);
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let mut first = record.lock().unwrap_or_else(|p| p.into_inner());
            first.get_or_insert_with(|| e.to_string());
        }));
        Ok(Gpu { device, queue, info, limits, failure })
    }

    /// The device of this process, opened on first use and kept (a failure too is kept: the
    /// machine will not grow an adapter while it runs).
    pub fn shared() -> Result<&'static Gpu> {
        static GPU: OnceLock<std::result::Result<Gpu, String>> = OnceLock::new();
        match GPU.get_or_init(|| Gpu::open().map_err(|e| e.to_string())) {
            Ok(gpu) => Ok(gpu),
            Err(message) => Err(Error::Device(message.clone())),
        }
    }

    /// The adapter's name and back end, and "software" where it is a CPU rasteriser:
    /// `"llvmpipe (LLVM 15.0.6, 256 bits) (Gl, software)"`.
    pub fn description(&self) -> String {
        let kind = if self.is_software() { ", software" } else { "" };
        format!("{} ({:?}{kind})", self.info.name, self.info.backend)
    }

    /// Whether the adapter renders on the CPU (Mesa's llvmpipe, for one, which some drivers report
    /// as another device type).
    pub fn is_software(&self) -> bool {
        is_software_adapter(&self.info)
    }

    /// Waits for the device to finish its work, failing with the device's error.
    fn wait(&self) -> Result<()> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| Error::Device(format!("the graphics device failed: {e}")))?;
        match self.failure.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
            Some(e) => Err(Error::Device(format!("the graphics device failed: {e}"))),
            None => Ok(()),
        }
    }
}
