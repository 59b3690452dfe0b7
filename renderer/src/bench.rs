//! GPU benchmark: each technique is rendered `warmup + frames` times with frames in flight and
//! no readback; per pass the GPU time from timestamps (median, p95) and pipeline statistics,
//! the CPU recording time, whole-frame wall time and frames/s. The timed frames are always at
//! t = i/60 s ([`frame_times`]).
use crate::error::{Error, Result};
use crate::frames::{FrameLoop, FrameResult, Readout};
use crate::technique::{Params, TechniqueInfo};
use crate::vk::{Context, FileFormat, PassTiming, PipelineStats};
use ash::vk;
use std::time::Instant;

/// Most frames (timed or warm-up) one bench renders.
pub const MAX_FRAMES: u32 = 1_000_000;
/// Longest `--duration` of one bench, seconds.
pub const MAX_DURATION_S: f64 = 3600.0;

#[derive(Clone, Debug)]
pub struct BenchOptions {
    pub extent: vk::Extent2D,
    pub frames: u32,
    pub warmup: u32,
    /// Samples per pixel of the output pass (`--msaa`; 1 = off).
    pub samples: u32,
    /// Soak: sample the process's resident set size every this many timed frames (0: off).
    pub soak_every: u32,
    /// Run timed frames until this many seconds have passed (at least one frame, at most
    /// [`MAX_FRAMES`]) instead of `frames` of them, as vkmark runs each scene for 10 s.
    pub duration: Option<f64>,
}

impl Default for BenchOptions {
    fn default() -> Self {
        Self {
            extent: vk::Extent2D {
                width: 1920,
                height: 1080,
            },
            frames: 60,
            warmup: 5,
            samples: 1,
            soak_every: 0,
            duration: None,
        }
    }
}

/// Median, 95th percentile and minimum.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    pub median: f64,
    pub p95: f64,
    pub min: f64,
}

impl Summary {
    pub fn of(values: &[f64]) -> Summary {
        if values.is_empty() {
            return Summary::default();
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        Summary {
            median: at(0.5),
            p95: at(0.95),
            min: v[0],
        }
    }
}

#[derive(Clone, Debug)]
pub struct PassReport {
    pub name: String,
    pub gpu_ms: Summary,
    pub stats: Option<PipelineStats>,
}

#[derive(Clone, Debug)]
pub struct BenchReport {
    pub name: &'static str,
    pub section: &'static str,
    pub extent: vk::Extent2D,
    pub frames: u32,
    pub passes: Vec<PassReport>,
    pub gpu_ms: Summary,
    pub cpu_record_ms: Summary,
    pub wall_ms_per_frame: f64,
    pub fps: f64,
    /// The technique's set-up work (`Technique::prepare`), run once before the frames: GPU
    /// time of each of its passes.
    pub setup: Vec<PassTiming>,
    /// Samples per pixel the output pass used (1 where `--msaa` does not apply).
    pub samples: u32,
    /// Soak only: (timed frames completed, resident set size in bytes), from frame 0 (after
    /// the warm-up) to the last frame.
    pub rss: Vec<(u32, u64)>,
    /// The objects a frame draws, for a technique that measures draw calls
    /// ([`crate::technique::Technique::draws_per_frame`]).
    pub draws: Option<u64>,
}

impl BenchReport {
    /// Median CPU recording time per draw, µs, where the technique counts its draws.
    pub fn record_us_per_draw(&self) -> Option<f64> {
        let n = self.draws.filter(|&n| n > 0)?;
        Some(self.cpu_record_ms.median * 1e3 / n as f64)
    }
}

impl BenchReport {
    /// Soak only: growth of the resident set from frame 0 (after the warm-up) to the last
    /// sample, in percent of frame 0's, and in bytes per 1000 frames.
    pub fn rss_growth(&self) -> Option<(f64, f64)> {
        let (&(f0, r0), &(f1, r1)) = (self.rss.first()?, self.rss.last()?);
        if f1 <= f0 || r0 == 0 {
            return None;
        }
        let grown = r1 as f64 - r0 as f64;
        Some((
            grown / r0 as f64 * 100.0,
            grown / f64::from(f1 - f0) * 1000.0,
        ))
    }
}
/// The median of `v` (the upper one of an even count; 0 when empty): the summaries over runs.
pub fn median_of(v: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = v.collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// A summary over runs: the median of their medians and p95s, the least minimum.
pub fn over_runs(s: impl Iterator<Item = Summary> + Clone) -> serde_json::Value {
    serde_json::json!({
        "median": median_of(s.clone().map(|x| x.median)),
        "p95": median_of(s.clone().map(|x| x.p95)),
        "min": s.map(|x| x.min).fold(f64::INFINITY, f64::min),
    })
}

/// One technique's entry of the bench JSON (schema `ashlar-bench` version 1, README "Bench
/// results") from its runs, or `None` without runs. `ashlar bench --json` and the batch
/// sweeps' bench jobs both write it.
pub fn result_json(rs: &[BenchReport]) -> Option<serde_json::Value> {
    use serde_json::json;
    let r = rs.last()?;
    Some(json!({
        "name": r.name, "section": r.section, "width": r.extent.width, "height": r.extent.height,
        "frames": r.frames, "samples": r.samples,
        "gpu_ms": over_runs(rs.iter().map(|x| x.gpu_ms)),
        "cpu_record_ms": over_runs(rs.iter().map(|x| x.cpu_record_ms)),
        "wall_ms_per_frame": median_of(rs.iter().map(|x| x.wall_ms_per_frame)),
        "fps": median_of(rs.iter().map(|x| x.fps)),
        "draws": r.draws,
        "cpu_record_us_per_draw": r.draws.map(|_| median_of(rs.iter().filter_map(|x| x.record_us_per_draw()))),
        "runs": rs.iter().map(|x| json!({
            "gpu_ms": x.gpu_ms.median, "cpu_record_ms": x.cpu_record_ms.median,
            "wall_ms_per_frame": x.wall_ms_per_frame,
        })).collect::<Vec<_>>(),
        "setup": r.setup.iter().map(|p| json!({"name": p.name, "gpu_ms": p.gpu_ns / 1e6})).collect::<Vec<_>>(),
        "passes": r.passes.iter().enumerate().map(|(i, p)| json!({
            "name": p.name,
            "gpu_ms": over_runs(rs.iter().filter_map(|x| x.passes.get(i)).map(|q| q.gpu_ms)),
            "stats": p.stats.map(|s| json!({
                "input_assembly_vertices": s.input_assembly_vertices, "input_assembly_primitives": s.input_assembly_primitives,
                "vertex_shader_invocations": s.vertex_shader_invocations, "clipping_invocations": s.clipping_invocations,
                "clipping_primitives": s.clipping_primitives, "fragment_shader_invocations": s.fragment_shader_invocations,
                "compute_shader_invocations": s.compute_shader_invocations,
                "geometry_shader_invocations": s.geometry_shader_invocations,
                "geometry_shader_primitives": s.geometry_shader_primitives,
                "tessellation_control_patches": s.tessellation_control_patches,
                "tessellation_evaluation_invocations": s.tessellation_evaluation_invocations,
            })),
        })).collect::<Vec<_>>(),
        "rss": r.rss.iter().map(|&(frame, bytes)| json!({"frame": frame, "bytes": bytes})).collect::<Vec<_>>(),
    }))
}

/// The times bench renders: the warm-up frames, then the timed frames. The timed frames are
/// t = i/60 s whatever `--warmup` is, because an animated technique costs more or less at
/// different times and the measured workload must not depend on the warm-up. They are the
/// sequence `capture --frames N` renders at its defaults, so the two can be compared frame for
/// frame. Warm-up frames repeat the first timed frames' times.
pub fn frame_times(opts: &BenchOptions) -> (Vec<f32>, Vec<f32>) {
    let t = |i: u32| i as f32 / 60.0;
    let timed: Vec<f32> = (0..opts.frames).map(t).collect();
    let warmup = (0..opts.warmup)
        .map(|i| t(i % opts.frames.max(1)))
        .collect();
    (warmup, timed)
}

/// The checks of [`bench`]'s options that need no device.
pub fn check_options(opts: &BenchOptions) -> Result<()> {
    if opts.frames == 0 {
        return Err(Error::Parameter("--frames must be at least 1".into()));
    }
    // Bounds: every input has one (a typo must not mean a day-long run).
    if opts.frames > MAX_FRAMES || opts.warmup > MAX_FRAMES {
        return Err(Error::Parameter(format!(
            "--frames and --warmup must be at most {MAX_FRAMES}"
        )));
    }
    if let Some(d) = opts.duration {
        if !(d.is_finite() && d > 0.0 && d <= MAX_DURATION_S) {
            return Err(Error::Parameter(format!(
                "--duration {d}: expected seconds, more than 0 and at most {MAX_DURATION_S}"
            )));
        }
    }
    Ok(())
}

pub fn bench(
    ctx: &Context,
    info: &TechniqueInfo,
    params: &Params,
    opts: &BenchOptions,
) -> Result<BenchReport> {
    bench_with_progress(ctx, info, params, opts, &mut |_, _| {})
}

/// [`bench`], calling `progress(done, total)` after each warm-up and timed frame is submitted
/// (a progress bar; it should be cheap, as it runs between timed frames).
pub fn bench_with_progress(
    ctx: &Context,
    info: &TechniqueInfo,
    params: &Params,
    opts: &BenchOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<BenchReport> {
    check_options(opts)?;
    let mut fl = FrameLoop::new_msaa(
        ctx,
        info,
        params,
        opts.extent,
        FileFormat::Png.color_format(),
        Readout::Off,
        false,
        opts.samples,
    )?;
    let samples = fl.samples();
    let draws = fl.draws_per_frame();
    let setup = fl.setup_passes().to_vec();
    let report = run(&mut fl, info, opts, progress, samples, draws, setup);
    drop(fl);
    ctx.save_pipeline_cache();
    report
}

/// [`bench_with_progress`] through a window's swapchain (`bench --present`): the same frames
/// at the same times, each acquired, rendered into the swapchain image and presented, so the
/// frames/s are what a windowed application (vkmark) shows, present mode and compositor
/// included. The presenter is switched to `info` first.
pub fn bench_presenting(
    presenter: &mut crate::present::Presenter,
    info: &'static TechniqueInfo,
    params: &Params,
    opts: &BenchOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<BenchReport> {
    check_options(opts)?;
    presenter.set_technique(info, params.clone())?;
    // Results of the previous technique's frames are not this one's.
    presenter.finish()?;
    let ctx = presenter.context().clone();
    let (samples, draws, setup) = (
        presenter.samples(),
        presenter.draws_per_frame(),
        presenter.setup_passes(),
    );
    let mut opts = opts.clone();
    opts.extent = presenter.swapchain().extent();
    let report = run(presenter, info, &opts, progress, samples, draws, setup);
    ctx.save_pipeline_cache();
    report
}

/// Where a bench's frames go: an offscreen frame loop or a window's swapchain.
trait Target {
    /// Submits the frame at `t`; the frames that finished meanwhile.
    fn submit(&mut self, t: f32) -> Result<Vec<FrameResult>>;
    fn finish(&mut self) -> Result<Vec<FrameResult>>;
}

impl Target for FrameLoop {
    fn submit(&mut self, t: f32) -> Result<Vec<FrameResult>> {
        Ok(FrameLoop::submit(self, t)?.into_iter().collect())
    }
    fn finish(&mut self) -> Result<Vec<FrameResult>> {
        FrameLoop::finish(self)
    }
}

impl Target for crate::present::Presenter {
    fn submit(&mut self, t: f32) -> Result<Vec<FrameResult>> {
        Ok(self.frame(t, false)?.finished)
    }
    fn finish(&mut self) -> Result<Vec<FrameResult>> {
        crate::present::Presenter::finish(self)
    }
}

#[allow(clippy::too_many_arguments)]
fn run(
    fl: &mut dyn Target,
    info: &TechniqueInfo,
    opts: &BenchOptions,
    progress: &mut dyn FnMut(u64, u64),
    samples: u32,
    draws: Option<u64>,
    setup: Vec<PassTiming>,
) -> Result<BenchReport> {
    let (warmup, timed) = frame_times(opts);
    let what = format!("bench of '{}'", info.name);
    let stopped = || crate::capture::stop_error(&what);
    let total = (warmup.len() + timed.len()) as u64;
    for (done, &t) in (1u64..).zip(&warmup) {
        if let Some(e) = stopped() {
            return Err(e);
        }
        fl.submit(t)?;
        progress(done, total);
    }
    fl.finish()?;
    // Per frame only the numbers the summaries need (8 bytes a pass): a soak of a million
    // frames must not be measuring the bench's own bookkeeping.
    let mut acc = Accumulator::default();
    let mut rss = Vec::new();
    let sample = |rss: &mut Vec<(u32, u64)>, frame: u32| {
        if let Some(b) = crate::util::rss_bytes() {
            rss.push((frame, b));
        }
    };
    if opts.soak_every > 0 {
        sample(&mut rss, 0);
    }
    let start = Instant::now();
    let mut frames = 0u32;
    for i in 1u32.. {
        let t = match opts.duration {
            // Timed by the clock: frames go on at t = i/60 until the time is up.
            Some(d) => {
                if i > MAX_FRAMES || (i > 1 && start.elapsed().as_secs_f64() >= d) {
                    break;
                }
                (i - 1) as f32 / 60.0
            }
            None => match timed.get(i as usize - 1) {
                Some(&t) => t,
                None => break,
            },
        };
        if let Some(e) = stopped() {
            fl.finish()?;
            return Err(e);
        }
        for r in fl.submit(t)? {
            acc.add(r);
        }
        frames = i;
        match opts.duration {
            Some(d) => {
                let done = (start.elapsed().as_secs_f64() / d * 1000.0).min(1000.0) as u64;
                progress(done, 1000);
            }
            None => progress(warmup.len() as u64 + u64::from(i), total),
        }
        if opts.soak_every > 0 && (i % opts.soak_every == 0 || i == opts.frames) {
            sample(&mut rss, i);
        }
    }
    for r in fl.finish()? {
        acc.add(r);
    }
    let wall = start.elapsed().as_secs_f64();
    let passes = acc
        .names
        .iter()
        .zip(&acc.pass_ms)
        .zip(&acc.stats)
        .map(|((name, ms), stats)| PassReport {
            name: name.clone(),
            gpu_ms: Summary::of(ms),
            stats: *stats,
        })
        .collect();
    Ok(BenchReport {
        name: info.name,
        section: info.section,
        extent: opts.extent,
        frames,
        passes,
        gpu_ms: Summary::of(&acc.frame_ms),
        cpu_record_ms: Summary::of(&acc.record_ms),
        wall_ms_per_frame: wall * 1e3 / f64::from(frames.max(1)),
        fps: f64::from(frames) / wall,
        setup,
        samples,
        rss,
        draws,
    })
}

/// One cold or warm start: a new [`Context`] (instance, device, pipeline cache read), the
/// technique's frame loop (its pipelines, resources and set-up passes) and its first frame
/// submitted and waited for, each timed on the host.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FirstFrame {
    pub context_ms: f64,
    pub build_ms: f64,
    pub frame_ms: f64,
}

impl FirstFrame {
    /// From creating the context to the first frame's pixels.
    pub fn total_ms(&self) -> f64 {
        self.context_ms + self.build_ms + self.frame_ms
    }
}

/// Times one start of `info` in this process, from [`Context::new`] to its first frame (t = 0)
/// complete. Which caches are warm is the caller's choice: `ashlar bench --cold` runs this in
/// fresh processes, with the driver's disk cache off and no pipeline-cache file for a cold
/// start, and both kept from an earlier run for a warm one.
pub fn first_frame(
    ctx_opts: &crate::vk::ContextOptions,
    info: &TechniqueInfo,
    params: &Params,
    extent: vk::Extent2D,
    samples: u32,
) -> Result<FirstFrame> {
    let t0 = Instant::now();
    let ctx = Context::new(ctx_opts)?;
    let t1 = Instant::now();
    let mut fl = FrameLoop::new_msaa(
        &ctx,
        info,
        params,
        extent,
        FileFormat::Png.color_format(),
        Readout::Off,
        false,
        samples,
    )?;
    let t2 = Instant::now();
    fl.submit(0.0)?;
    fl.finish()?;
    let t3 = Instant::now();
    drop(fl);
    ctx.check_validation_if_enabled()?;
    // What a warm start reads next time (a no-op where the options keep it in memory).
    ctx.save_pipeline_cache();
    let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
    Ok(FirstFrame {
        context_ms: ms(t0, t1),
        build_ms: ms(t1, t2),
        frame_ms: ms(t2, t3),
    })
}

/// The timed frames' numbers, one entry a frame: pass names and statistics are kept once.
#[derive(Default)]
struct Accumulator {
    /// The first frame's pass names; a later frame's passes are matched by position.
    names: Vec<String>,
    pass_ms: Vec<Vec<f64>>,
    /// The last frame's pipeline statistics of each pass.
    stats: Vec<Option<PipelineStats>>,
    frame_ms: Vec<f64>,
    record_ms: Vec<f64>,
}

impl Accumulator {
    fn add(&mut self, r: FrameResult) {
        if self.frame_ms.is_empty() {
            self.names = r.passes.iter().map(|p| p.name.clone()).collect();
            self.pass_ms = vec![Vec::new(); self.names.len()];
            self.stats = vec![None; self.names.len()];
        }
        for ((ms, stats), p) in self.pass_ms.iter_mut().zip(&mut self.stats).zip(&r.passes) {
            ms.push(p.gpu_ns / 1e6);
            *stats = p.stats;
        }
        self.frame_ms
            .push(r.passes.iter().map(|p| p.gpu_ns).sum::<f64>() / 1e6);
        self.record_ms.push(r.record_ns as f64 / 1e6);
    }
}

#[cfg(test)]
mod tests {
    use super::{frame_times, BenchOptions, Summary};
    #[test]
    fn percentiles() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        let s = Summary::of(&v);
        assert!(
            (s.median - 50.0).abs() <= 1.0 && (s.p95 - 95.0).abs() <= 1.0,
            "{s:?}"
        );
        assert_eq!(Summary::of(&[]), Summary::default());
    }

    #[test]
    fn timed_frames_are_the_capture_sequence_whatever_the_warmup() {
        use crate::capture::{frame_time, CaptureOptions};
        for frames in [1, 7, 60] {
            let capture = CaptureOptions {
                frames,
                ..CaptureOptions::default()
            };
            let expected: Vec<f32> = (0..frames).map(|f| frame_time(&capture, f)).collect();
            for warmup in [0, 1, 5, 100] {
                let opts = BenchOptions {
                    frames,
                    warmup,
                    ..BenchOptions::default()
                };
                let (w, timed) = frame_times(&opts);
                assert_eq!(timed, expected, "frames {frames}, warm-up {warmup}");
                assert_eq!(w.len(), warmup as usize);
                assert!(w.iter().all(|t| expected.contains(t)));
            }
        }
    }
}
