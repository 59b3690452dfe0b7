//! `environment` (13.16, 13.17) as a kernel: the compute precomputation `ibl` and
//! `sh-lighting` run before their first frame — the sky into a cube map, its mips, irradiance,
//! the SH projection and the GGX pre-filtered chain ([`crate::techniques::kit::environment`])
//! — run alone by `ashlar compute environment`, each pass timed, the SH coefficients checked
//! against the CPU projection of the same sky.
use crate::error::{Error, Result};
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
    let size = u32::try_from(setup.params.int("env-size"))
        .ok()
        .filter(|s| s.is_power_of_two())
        .ok_or_else(|| {
            Error::Parameter("environment: env-size must be a power of two in 32..=1024".into())
        })?;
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
