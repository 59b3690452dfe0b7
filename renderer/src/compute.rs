//! The kernel driver (`ashlar compute`): runs a [`Kernel`] outside the image path — one
//! submission a run, waited for, each pass timed by its timestamps — checks its results
//! against the CPU, and reports the median time per pass, GFLOP/s or GB/s, and the CPU peer's
//! time measured in the same run (alternating with the GPU runs, so both see the same noise).
use crate::error::{Error, Result};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::Frame;
use crate::vk::{vk, Context, GpuTimer, Image, ImageDesc, PassTiming, Tracker};

/// How many runs, and whether to time the CPU peer.
#[derive(Clone, Copy, Debug)]
pub struct ComputeOptions {
    /// Timed runs (medians over them).
    pub repeat: u32,
    /// Untimed runs first (pipeline and cache warm-up).
    pub warmup: u32,
    /// Time the kernel's CPU peer after each timed run.
    pub peer: bool,
}

impl Default for ComputeOptions {
    fn default() -> Self {
        ComputeOptions {
            repeat: 5,
            warmup: 1,
            peer: true,
        }
    }
}

/// Most runs of one kernel.
pub const MAX_RUNS: u32 = 1000;

/// One pass over the timed runs.
#[derive(Clone, Debug, PartialEq)]
pub struct PassSummary {
    pub name: String,
    pub median_ms: f64,
    pub min_ms: f64,
    /// Whether its time counts for the rates.
    pub timed: bool,
    /// Compute-shader invocations, where pipeline statistics are available.
    pub invocations: Option<u64>,
}

/// The CPU peer over the timed runs.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerSummary {
    pub name: String,
    pub runs_ms: Vec<f64>,
    pub median_ms: f64,
}

/// What `ashlar compute` reports.
#[derive(Clone, Debug, PartialEq)]
pub struct KernelRun {
    pub kernel: &'static str,
    pub section: &'static str,
    pub device: String,
    /// Every parameter the run used, defaults included.
    pub params: Vec<(String, String)>,
    pub passes: Vec<PassSummary>,
    /// The timed passes' GPU ms of each timed run.
    pub runs_ms: Vec<f64>,
    pub median_ms: f64,
    pub work: Work,
    /// Of the last run.
    pub check: Check,
    pub results: serde_json::Value,
    pub peer: Option<PeerSummary>,
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => 0.0,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

/// `amount` per `ms` milliseconds, in units of 1e9 a second.
fn giga_rate(amount: f64, ms: f64) -> Option<f64> {
    (amount > 0.0 && ms > 0.0).then(|| amount / (ms * 1e6))
}

impl KernelRun {
    pub fn gflops(&self) -> Option<f64> {
        giga_rate(self.work.flops, self.median_ms)
    }
    pub fn gbps(&self) -> Option<f64> {
        giga_rate(self.work.bytes, self.median_ms)
    }
    /// GPU throughput over the peer's (> 1: the kernel is faster).
    pub fn peer_ratio(&self) -> Option<f64> {
        let p = self.peer.as_ref()?;
        (self.median_ms > 0.0).then(|| p.median_ms / self.median_ms)
    }

    pub fn json(&self) -> serde_json::Value {
        let peer = self.peer.as_ref().map(|p| {
            serde_json::json!({
                "name": p.name, "runs_ms": p.runs_ms, "median_ms": p.median_ms,
                "gflops": giga_rate(self.work.flops, p.median_ms),
                "gbps": giga_rate(self.work.bytes, p.median_ms),
                "gpu_over_peer_throughput": self.peer_ratio(),
            })
        });
        serde_json::json!({
            "kernel": self.kernel,
            "section": self.section,
            "device": self.device,
            "params": self.params.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
            "passes": self.passes.iter().map(|p| serde_json::json!({
                "name": p.name, "median_ms": p.median_ms, "min_ms": p.min_ms,
                "timed": p.timed, "invocations": p.invocations,
            })).collect::<Vec<_>>(),
            "runs_ms": self.runs_ms,
            "median_ms": self.median_ms,
            "flops": self.work.flops,
            "bytes": self.work.bytes,
            "gflops": self.gflops(),
            "gbps": self.gbps(),
            "check": self.check.json(),
            "results": self.results,
            "peer": peer,
        })
    }

    /// The human-readable report, one line per pass.
    pub fn text(&self) -> String {
        let mut s = format!(
            "{} (§{}) on {}: {}\n",
            self.kernel,
            self.section,
            self.device,
            self.params
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        s.push_str(&format!(
            "  {:<24} {:>11} {:>11} {:>14}\n",
            "pass", "median ms", "min ms", "invocations"
        ));
        for p in &self.passes {
            s.push_str(&format!(
                "  {:<24} {:>11.3} {:>11.3} {:>14}{}\n",
                p.name,
                p.median_ms,
                p.min_ms,
                p.invocations.map(|i| i.to_string()).unwrap_or_default(),
                if p.timed { "" } else { "  (not in the rates)" }
            ));
        }
        let rates = |ms: f64| {
            let mut r = vec![String::new()];
            if let Some(g) = giga_rate(self.work.flops, ms) {
                r.push(format!("{g:.3} GFLOP/s"));
            }
            if let Some(g) = giga_rate(self.work.bytes, ms) {
                r.push(format!("{g:.3} GB/s"));
            }
            r.join("; ")
        };
        s.push_str(&format!(
            "  GPU: {:.3} ms, median of {} runs{}\n",
            self.median_ms,
            self.runs_ms.len(),
            rates(self.median_ms)
        ));
        if let Some(p) = &self.peer {
            s.push_str(&format!(
                "  CPU peer {}: {:.3} ms, median of {} runs{}; GPU/CPU throughput {:.2}\n",
                p.name,
                p.median_ms,
                p.runs_ms.len(),
                rates(p.median_ms),
                self.peer_ratio().unwrap_or(0.0)
            ));
        }
        let c = &self.check;
        s.push_str(&format!(
            "  check: {} = {:.3e} {} {:.3e}: {} ({})\n",
            c.what,
            c.error,
            if c.passed { "≤" } else { ">" },
            c.bound,
            if c.passed { "passed" } else { "FAILED" },
            c.detail
        ));
        if !self.results.is_null() {
            s.push_str(&format!("  results: {}\n", self.results));
        }
        s
    }
}

/// What runs a kernel's submissions: its pass timer, the tracker that carries its resources'
/// states from run to run, and the output image the frame machinery wants (a kernel writes
/// none).
pub struct KernelRunner {
    ctx: Context,
    name: String,
    timer: GpuTimer,
    tracker: Tracker,
    no_output: Image,
    runs: u64,
}

impl KernelRunner {
    pub fn new(ctx: &Context, name: &str) -> Result<KernelRunner> {
        let no_output = Image::new(
            ctx,
            ImageDesc::new_2d(
                1,
                1,
                vk::Format::R8G8B8A8_UNORM,
                vk::ImageUsageFlags::SAMPLED,
            ),
            &format!("{name}.no-output"),
        )?;
        Ok(KernelRunner {
            ctx: ctx.clone(),
            name: name.to_string(),
            timer: GpuTimer::new(ctx, name)?,
            tracker: Tracker::new(),
            no_output,
            runs: 0,
        })
    }

    /// Records one run of `kernel` into a one-shot command buffer, submits it, waits, and
    /// hands the pass timings to [`Kernel::completed`]; returns them.
    pub fn run(&mut self, kernel: &mut dyn Kernel) -> Result<Vec<PassTiming>> {
        let ctx = self.ctx.clone();
        let (timer, tracker, no_output) = (&mut self.timer, &mut self.tracker, &self.no_output);
        let recorded = ctx.one_shot(&format!("{} run {}", self.name, self.runs), |cmd| {
            timer.reset(cmd);
            let no_interaction = crate::technique::Interaction::default();
            let mut frame = Frame {
                ctx: &ctx,
                cmd,
                slot: 0,
                time: 0.0,
                extent: vk::Extent2D {
                    width: 1,
                    height: 1,
                },
                output: no_output,
                timer: &mut *timer,
                tracker: &mut *tracker,
                interaction: &no_interaction,
            };
            kernel.record(&mut frame)?;
            timer.resolve(cmd);
            Ok(())
        });
        self.runs += 1;
        if let Err(e) = recorded {
            return Err(match e {
                Error::DeviceLost { .. } => Error::DeviceLost {
                    pass: format!("{} of kernel '{}'", self.timer.running_pass(), self.name),
                },
                e => e,
            });
        }
        self.tracker.next_frame();
        let passes = self.timer.results()?;
        kernel.completed(&passes)?;
        Ok(passes)
    }
}

/// Runs `info` with `sets`: `opts.warmup` untimed runs, then `opts.repeat` timed ones (each
/// followed by one run of the CPU peer when `opts.peer`), then the check of the last run.
pub fn run(
    ctx: &Context,
    info: &KernelInfo,
    sets: &[(String, String)],
    opts: &ComputeOptions,
) -> Result<KernelRun> {
    if opts.repeat == 0 || opts.repeat > MAX_RUNS || opts.warmup > MAX_RUNS {
        return Err(Error::Parameter(format!(
            "--repeat must be 1..={MAX_RUNS} and --warmup 0..={MAX_RUNS}, got {} and {}",
            opts.repeat, opts.warmup
        )));
    }
    info.check_device(ctx)?;
    let params = info.params(sets)?;
    let mut kernel = (info.create)(&KernelSetup {
        ctx,
        params: &params,
    })?;
    let mut runner = KernelRunner::new(ctx, info.name)?;
    let mut timed_runs: Vec<Vec<PassTiming>> = Vec::new();
    let mut peer_name = None;
    let mut peer_ms = Vec::new();
    for i in 0..opts.warmup + opts.repeat {
        if let Some(e) = crate::capture::stop_error(&format!("kernel '{}'", info.name)) {
            return Err(e);
        }
        let passes = runner.run(kernel.as_mut())?;
        if i >= opts.warmup {
            timed_runs.push(passes);
            if opts.peer {
                if let Some(p) = kernel.peer()? {
                    peer_ms.push(p.seconds * 1e3);
                    peer_name = Some(p.name);
                }
            }
        }
    }
    let check = kernel.check()?;
    let first = timed_runs.first().cloned().unwrap_or_default();
    let passes = first
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let ms: Vec<f64> = timed_runs
                .iter()
                .filter_map(|r| r.get(j).map(|q| q.gpu_ns / 1e6))
                .collect();
            PassSummary {
                name: p.name.clone(),
                median_ms: median(&ms),
                min_ms: ms.iter().copied().fold(f64::INFINITY, f64::min),
                timed: kernel.timed(&p.name),
                invocations: p.stats.map(|s| s.compute_shader_invocations),
            }
        })
        .collect::<Vec<_>>();
    let runs_ms: Vec<f64> = timed_runs
        .iter()
        .map(|r| {
            r.iter()
                .filter(|p| kernel.timed(&p.name))
                .map(|p| p.gpu_ns / 1e6)
                .sum()
        })
        .collect();
    Ok(KernelRun {
        kernel: info.name,
        section: info.section,
        device: ctx.device_name(),
        params: params.pairs(),
        passes,
        median_ms: median(&runs_ms),
        runs_ms,
        work: kernel.work(),
        check,
        results: kernel.results(),
        peer: peer_name.map(|name| PeerSummary {
            name,
            median_ms: median(&peer_ms),
            runs_ms: peer_ms,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_and_rates() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        // 2 GFLOP in 1 ms = 2000 GFLOP/s.
        assert_eq!(giga_rate(2e9, 1.0), Some(2000.0));
        assert_eq!(giga_rate(0.0, 1.0), None);
    }
}
