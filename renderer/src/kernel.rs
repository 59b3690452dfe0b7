//! The contract of a kernel: GPU compute work whose output is numbers, not an image
//! (chapter 17's GPGPU, the environment precomputation of chapter 13). A kernel records its
//! dispatches as declared passes into a [`Frame`] — the same labels, timestamps, statistics,
//! crash markers and derived barriers as a technique's passes — then reads its results back and
//! checks them against an independent CPU computation.
//!
//! Two drivers run kernels: `compute::run` (`ashlar compute`: one submission a run, no image)
//! and the frame loop, where a kernel technique records the kernel inside its frame.
use crate::error::Result;
use crate::technique::{check_features, Frame, ParamSpec, Params};
use crate::vk::{Context, Feature, PassTiming};

/// What a kernel gets when it is created.
pub struct KernelSetup<'a> {
    pub ctx: &'a Context,
    pub params: &'a Params,
}

/// What one run computes and moves, for the rates: floating-point operations (GFLOP/s) and
/// the bytes a run must read and write at least (GB/s, the "effective bandwidth").
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Work {
    pub flops: f64,
    pub bytes: f64,
}

/// A kernel's results against an independent CPU computation: the worst error and the bound
/// it must stay within (0 for exact integer results).
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// What was compared, e.g. "max |c − c_cpu| / (2γ_N (|A||B|))".
    pub what: String,
    pub error: f64,
    pub bound: f64,
    pub passed: bool,
    /// One line on the inputs and where the worst error was.
    pub detail: String,
}

impl Check {
    /// A check that passes when `error <= bound`.
    pub fn within(what: impl Into<String>, error: f64, bound: f64, detail: String) -> Check {
        Check {
            what: what.into(),
            error,
            bound,
            passed: error <= bound && error.is_finite(),
            detail,
        }
    }

    /// An exact comparison: `mismatches` elements differ.
    pub fn exact(what: impl Into<String>, mismatches: usize, detail: String) -> Check {
        Check {
            what: what.into(),
            error: mismatches as f64,
            bound: 0.0,
            passed: mismatches == 0,
            detail,
        }
    }

    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "what": self.what, "error": self.error, "bound": self.bound,
            "passed": self.passed, "detail": self.detail,
        })
    }
}

/// A CPU implementation timed side by side with the kernel (the peer a user would pick
/// instead: `matrixmultiply` for SGEMM).
#[derive(Clone, Debug, PartialEq)]
pub struct PeerRun {
    pub name: String,
    pub seconds: f64,
}

/// A kernel instance: buffers and pipelines made once, a run recorded per submission.
pub trait Kernel {
    /// Records one run into `frame.cmd` as declared passes. Runs repeat: a run leaves its
    /// inputs as it found them (or restores them in a pass of its own, see [`Kernel::timed`]).
    fn record(&mut self, frame: &mut Frame) -> Result<()>;

    /// Whether `pass`'s GPU time counts for the rates: by convention not the copies around
    /// the work — passes named `readback…` (the kit's `HostCopy`) or `….reset` (restoring
    /// an input between runs).
    fn timed(&self, pass: &str) -> bool {
        !pass.starts_with("readback") && !pass.ends_with(".reset")
    }

    fn work(&self) -> Work;

    /// After a run completed: reads the results back and compares them with the CPU.
    fn check(&mut self) -> Result<Check>;

    /// The numbers worth printing (a few outputs, the reduction's value), as JSON.
    fn results(&self) -> serde_json::Value {
        serde_json::Value::Null
    }

    /// Runs the CPU peer once, if the kernel has one, and times it.
    fn peer(&mut self) -> Result<Option<PeerRun>> {
        Ok(None)
    }

    /// Hands the kernel the pass timings of the run that completed (the environment keeps
    /// them for its report).
    fn completed(&mut self, passes: &[PassTiming]) -> Result<()> {
        let _ = passes;
        Ok(())
    }
}

/// A registered kernel.
#[derive(Clone, Copy)]
pub struct KernelInfo {
    /// Stable kebab-case name (`ashlar compute <name>`).
    pub name: &'static str,
    /// Book section, e.g. "17.4".
    pub section: &'static str,
    pub description: &'static str,
    pub params: &'static [ParamSpec],
    pub features: &'static [Feature],
    pub create: fn(&KernelSetup) -> Result<Box<dyn Kernel>>,
}

impl KernelInfo {
    pub fn params(&self, sets: &[(String, String)]) -> Result<Params> {
        Params::for_specs(self.name, "kernel", self.params, sets)
    }

    /// `Err` naming the missing features when the device cannot run this kernel.
    pub fn check_device(&self, ctx: &Context) -> Result<()> {
        let have = ctx.features();
        let missing: Vec<Feature> = self
            .features
            .iter()
            .copied()
            .filter(|f| !have.has(*f))
            .collect();
        check_features("kernel", self.name, &missing, ctx)
    }
}
