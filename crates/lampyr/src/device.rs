//! Where the sampled form factors are computed: on the CPU (the default) or on a graphics card.
//!
//! The GPU back end (cargo feature `gpu`, module [`crate::gpu`]) renders the same item buffers as
//! the CPU rasteriser, with the same pixel weights, for the hemicube and the cubic tetrahedron. Code
//! that takes a [`Device`] falls back to the CPU, with a note to its observer, where the build has
//! no GPU support or the machine no adapter.

use crate::{Error, Result};

/// The device that renders hemicubes and cubic tetrahedra.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Device {
    /// The CPU rasteriser, on every core.
    #[default]
    Cpu,
    /// A graphics card through wgpu (Vulkan, or OpenGL through EGL), when the build has the `gpu`
    /// feature and the machine an adapter; the first found, `WGPU_BACKEND` (`vulkan`, `gl`)
    /// choosing among back ends.
    Gpu,
}

impl Device {
    pub const ALL: [Device; 2] = [Device::Cpu, Device::Gpu];

    /// The name used on the command line, in scene files and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Device::Cpu => "cpu",
            Device::Gpu => "gpu",
        }
    }
}

impl std::fmt::Display for Device {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Device {
    type Err = Error;
    fn from_str(s: &str) -> Result<Device> {
        Device::ALL
            .into_iter()
            .find(|d| d.name() == s)
            .ok_or_else(|| Error::InvalidParameter(format!("unknown device {s:?} (expected one of: cpu, gpu)")))
    }
}

/// The error of a build without the `gpu` feature.
#[cfg(not(feature = "gpu"))]
pub(crate) fn no_gpu_support() -> Error {
    Error::Device("this build of lampyr has no GPU back end (build it with the cargo feature `gpu`)".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_ones_are_refused() {
        for d in Device::ALL {
            assert_eq!(d.name().parse::<Device>().unwrap(), d);
        }
        let e = "tpu".parse::<Device>().unwrap_err().to_string();
        assert!(e.contains("\"tpu\"") && e.contains("cpu, gpu"), "{e}");
    }
}
