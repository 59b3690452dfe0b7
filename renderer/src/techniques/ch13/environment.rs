//! `environment` (13.16, 13.17) as a kernel: the compute precomputation `ibl` and
//! `sh-lighting` run before their first frame — the sky into a cube map, its mips, irradiance,
//! the SH projection and the GGX pre-filtered chain ([`crate::techniques::kit::environment`])
//! — run alone by `ashlar compute environment`, each pass timed, the SH coefficients checked
//! against the CPU projection of the same sky.
use crate::error::Result;
use crate::kernel::{Kernel, KernelInfo, KernelSetup};
use crate::technique::{ParamKind, ParamSpec};
use crate::techniques::kit::environment::Environment;

const PARAMS: &[ParamSpec] = &[
    super::ENV_SIZE,
    ParamSpec {
        name: "bands",
        kind: ParamKind::Int { min: 1, max: 5 },
        default: "3",
        help: "spherical-harmonic bands projected",
    },
];

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    // Environment::new checks the size (a power of two) and the bands.
    let size = setup.params.int("env-size") as u32;
    let bands = setup.params.int("bands") as u32;
    Ok(Box::new(Environment::new(setup.ctx, size, bands)?))
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "environment",
    section: "13.16",
    description: "the IBL/SH precomputation alone: sky cube map, mips, irradiance, SH projection, GGX prefilter",
    params: PARAMS,
    features: &[],
    create,
};
