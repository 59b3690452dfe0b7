//! The `ashlar` command line as a library: its arguments (clap), the checks every argument
//! gets before any device work, and the fuzz harnesses (`fuzz/` drives them with libFuzzer;
//! `tests/fuzz_corpora.rs` replays their corpora on stable Rust).
pub mod cold;
pub mod fuzz;
pub mod plot;
pub mod view;

use clap::{Parser, Subcommand};
use renderer::bench::BenchOptions;
use renderer::capture::{self, CaptureOptions, Output};
use renderer::frames::Readout;
use renderer::technique::{parse_set, Params, TechniqueInfo};
use renderer::vk::{vk, AllocatorKind, FileFormat};
use renderer::Error;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "ashlar",
    about = "Explicit Vulkan renderer of Boreskov & Shikin's Computer Graphics: headless capture and GPU benchmarks",
    // Our own --version: the git describe, and with -v the Vulkan driver (which needs a device).
    disable_version_flag = true,
    subcommand_required = false,
    arg_required_else_help = true
)]
pub struct Cli {
    /// Print the version (crate version and the git describe of the build); with -v also the
    /// Vulkan device and driver it would use.
    #[arg(short = 'V', long)]
    pub version: bool,
    /// With --version: the Vulkan device, driver and API version too.
    #[arg(short = 'v', long, requires = "version")]
    pub verbose: bool,
    /// Device index or name substring (else ASHLAR_DEVICE, else discrete > integrated > virtual > CPU).
    #[arg(long, global = true)]
    pub device: Option<String>,
    /// Memory allocator: gpu (gpu-allocator) or vma (vk-mem).
    #[arg(long, global = true, default_value = "gpu")]
    pub allocator: String,
    /// Compile shaders from this directory of GLSL sources instead of the built-in SPIR-V.
    #[arg(long, global = true)]
    pub shader_dir: Option<PathBuf>,
    /// Enable the Khronos validation layer (with synchronization validation); any message fails.
    #[arg(long, global = true)]
    pub validation: bool,
    /// Samples per pixel of each technique's output pass: 1, 2, 4 or 8 (multisampled color and
    /// depth resolved in the render pass; `ashlar list` names the techniques it does not apply to).
    #[arg(
        long,
        global = true,
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub msaa: u32,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// `ashlar --version`'s first line: the crate version and the `git describe` of the build.
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (git ",
    env!("ASHLAR_GIT_DESCRIBE"),
    ")"
);

#[derive(Subcommand)]
pub enum Command {
    /// The techniques, their book sections, descriptions and parameters, then the kernels of
    /// `ashlar compute`.
    List {
        #[arg(long)]
        json: bool,
        /// Only the kernels (with --json: an array of kernels instead of techniques).
        #[arg(long)]
        kernels: bool,
        /// Only the filters of `ashlar filter` (with --json: an array of filters).
        #[arg(long, conflicts_with = "kernels")]
        filters: bool,
    },
    /// Vulkan devices, the chosen one, its driver, features and limits.
    Info {
        #[arg(long)]
        json: bool,
    },
    /// Render techniques headless to PNG/EXR.
    Capture(CaptureArgs),
    /// The passes of a technique and the barriers the tracker derived at each seam (stages,
    /// access masks, layouts), for the first frame and the steady state after it.
    Explain {
        name: String,
        #[arg(long, default_value = "256x256")]
        size: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Shader study: each technique's shaders, a shader's interface as its pipeline sees it,
    /// and the shader translated by naga.
    Shaders {
        #[command(subcommand)]
        what: Shaders,
    },
    /// GPU benchmark: per-pass GPU time (median, p95), CPU recording time, frame time, frames/s.
    Bench(BenchArgs),
    /// Sweeps from a TOML manifest, sharded for Kubernetes Indexed Jobs, Slurm arrays or local
    /// processes: `plan` prints the expanded jobs, `run` one shard of them, `merge` checks and
    /// combines what the shards wrote.
    Batch {
        #[command(subcommand)]
        what: Batch,
    },
    /// A technique live in a window, through a swapchain: drag to turn it (9.8), wheel to zoom,
    /// keys for time and parameters (`h` lists them). Needs a display (X11 or Wayland; Xvfb).
    View(ViewArgs),
    /// Run a compute kernel outside the image path (chapter 17's GPGPU, the environment
    /// precomputation): per-pass GPU time, GFLOP/s or GB/s, its CPU peer timed in the same
    /// run, and the check of its results against the CPU; exit 1 if the check fails.
    Compute(ComputeArgs),
    /// Chapter 15's filters on your own pictures, on the GPU: `ashlar filter sobel in.png -o
    /// out.png`, a chain `gaussian,sobel`, or every picture of a directory into another.
    Filter(FilterArgs),
    /// A shell completion script on standard output: `ashlar completions bash >
    /// ~/.local/share/bash-completion/completions/ashlar` (README, "Install").
    Completions {
        /// bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
    /// One start timed, printed as a JSON line (what `bench --cold` runs).
    #[command(hide = true)]
    FirstFrame(FirstFrameArgs),
}

#[derive(clap::Args)]
pub struct ComputeArgs {
    /// The kernel (`ashlar list --kernels`).
    pub kernel: String,
    /// key=value kernel parameter (repeatable), e.g. n=2048, variant=tiled.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Timed runs (the figures are their medians).
    #[arg(long, default_value_t = 5, allow_negative_numbers = true)]
    pub repeat: i64,
    /// Untimed runs first.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub warmup: i64,
    /// Do not time the kernel's CPU peer.
    #[arg(long)]
    pub no_peer: bool,
    /// The report as JSON: on standard output, or written to FILE.
    #[arg(long, num_args = 0..=1, value_name = "FILE")]
    pub json: Option<Option<PathBuf>>,
}

#[derive(clap::Args)]
pub struct FilterArgs {
    /// A filter or a chain `name[,name...]` (see `ashlar list --filters`).
    pub chain: String,
    /// A picture (PNG, JPEG, EXR; 8/16-bit, grey, RGB, RGBA) or a directory of them.
    pub input: PathBuf,
    /// The output picture (.png: 8-bit RGBA, .exr: float RGBA), or a directory for a directory
    /// input.
    #[arg(short = 'o')]
    pub output: PathBuf,
    /// key=value filter parameter (repeatable); `name.key=value` for one filter of a chain.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// fragment (full-screen passes) or compute (the compute twins).
    #[arg(long, default_value = "fragment")]
    pub path: String,
    /// For a directory: png or exr (default png).
    #[arg(long)]
    pub format: Option<String>,
}

/// Most pictures one `ashlar filter` run takes from a directory.
pub const MAX_FILTER_FILES: usize = 100_000;

/// `filter`'s arguments, checked: the chain, every (input, output) pair.
pub struct FilterPlan {
    pub chain: Vec<renderer::imgproc::Filter>,
    pub path: renderer::techniques::ch15::FilterPath,
    pub jobs: Vec<(PathBuf, PathBuf)>,
}

fn picture_extension(p: &std::path::Path) -> Option<String> {
    let e = p.extension()?.to_str()?.to_ascii_lowercase();
    matches!(e.as_str(), "png" | "jpg" | "jpeg" | "exr").then_some(e)
}

/// Checks `filter`'s chain, parameters, path and files before any device work.
pub fn filter_plan(a: &FilterArgs) -> Result<FilterPlan, Failure> {
    let chain = renderer::imgproc::parse_chain(&a.chain, &sets(&a.sets)?)?;
    let path = renderer::techniques::ch15::FilterPath::parse(&a.path)?;
    let format = match a.format.as_deref() {
        None | Some("png") => "png",
        Some("exr") => "exr",
        Some(f) => return Err(Failure::Usage(format!("--format {f}: expected png or exr"))),
    };
    let mut jobs = Vec::new();
    if a.input.is_dir() {
        if !a.output.is_dir() {
            return Err(Failure::Usage(format!(
                "-o {}: a directory input needs an existing output directory",
                a.output.display()
            )));
        }
        let entries = std::fs::read_dir(&a.input)
            .map_err(|e| Failure::Usage(format!("{}: {e}", a.input.display())))?;
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && picture_extension(p).is_some())
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(Failure::Usage(format!(
                "{}: no PNG, JPEG or EXR pictures in it",
                a.input.display()
            )));
        }
        if files.len() > MAX_FILTER_FILES {
            return Err(Failure::Usage(format!(
                "{}: {} pictures; at most {MAX_FILTER_FILES} a run",
                a.input.display(),
                files.len()
            )));
        }
        for f in files {
            let stem = f.file_stem().unwrap_or_default().to_os_string();
            let out = a.output.join(stem).with_extension(format);
            jobs.push((f, out));
        }
    } else {
        if !a.input.is_file() {
            return Err(Failure::Usage(format!(
                "{}: no such picture or directory",
                a.input.display()
            )));
        }
        if a.format.is_some() {
            return Err(Failure::Usage(
                "--format is for a directory input; a file's output format is its extension".into(),
            ));
        }
        match a
            .output
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
        {
            Some(e) if e == "png" || e == "exr" => {}
            _ => {
                return Err(Failure::Usage(format!(
                    "-o {}: the output must end in .png or .exr",
                    a.output.display()
                )))
            }
        }
        check_output_dir("-o", &a.output)?;
        jobs.push((a.input.clone(), a.output.clone()));
    }
    // Never write over an input (a directory filtered into itself).
    let canon = |p: &std::path::Path| std::fs::canonicalize(p).ok();
    for (i, o) in &jobs {
        if o.exists() && canon(i) == canon(o) {
            return Err(Failure::Usage(format!(
                "{}: the output would overwrite its input",
                o.display()
            )));
        }
    }
    Ok(FilterPlan { chain, path, jobs })
}

/// `compute`'s arguments, checked.
pub struct ComputePlan {
    pub kernel: &'static renderer::kernel::KernelInfo,
    pub sets: Vec<(String, String)>,
    pub opts: renderer::compute::ComputeOptions,
    /// `Some(None)`: JSON on stdout; `Some(Some(path))`: to a file.
    pub json: Option<Option<PathBuf>>,
}

/// `path`'s folder exists (checked before a run, not after it).
fn check_output_dir(flag: &str, path: &std::path::Path) -> Result<(), Failure> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => Err(Failure::Usage(format!(
            "{flag} {}: {} is not a directory",
            path.display(),
            dir.display()
        ))),
        _ => Ok(()),
    }
}

/// Checks `compute`'s kernel, parameters, run counts and JSON path before any device work.
pub fn compute_plan(a: &ComputeArgs) -> Result<ComputePlan, Failure> {
    let kernel = renderer::techniques::find_kernel(&a.kernel)?;
    let sets = sets(&a.sets)?;
    kernel.params(&sets)?;
    let max = i64::from(renderer::compute::MAX_RUNS);
    if !(1..=max).contains(&a.repeat) || !(0..=max).contains(&a.warmup) {
        return Err(Failure::Usage(format!(
            "--repeat {} --warmup {}: expected 1 to {max} timed runs and 0 to {max} warm-up runs",
            a.repeat, a.warmup
        )));
    }
    if let Some(Some(path)) = &a.json {
        check_output_dir("--json", path)?;
    }
    Ok(ComputePlan {
        kernel,
        sets,
        opts: renderer::compute::ComputeOptions {
            repeat: a.repeat as u32,
            warmup: a.warmup as u32,
            peer: !a.no_peer,
        },
        json: a.json.clone(),
    })
}

#[derive(clap::Args)]
pub struct CaptureArgs {
    pub names: Vec<String>,
    #[arg(long)]
    pub all: bool,
    /// WIDTHxHEIGHT
    #[arg(long, default_value = "512x512")]
    pub size: String,
    /// Seconds; drives animation.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub time: f32,
    /// Number of frames (a numbered sequence when > 1).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub frames: u32,
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub fps: f32,
    /// key=value technique parameter (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// png (8-bit sRGB) or exr (linear float); default: what `-o`'s extension says, else png.
    #[arg(long)]
    pub format: Option<String>,
    /// Output file (one technique).
    #[arg(short = 'o', conflicts_with = "out")]
    pub output: Option<PathBuf>,
    /// Output directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// How frames reach the host: in-place (the host reads linear output images where the
    /// GPU wrote them; unified memory only), copy (a copy into a buffer), auto.
    #[arg(long, default_value = "auto")]
    pub readout: String,
    /// Also write each frame's depth buffer (0..1, in R, G and B) as NAME-depth.exr.
    #[arg(long)]
    pub depth: bool,
    /// A `bench --json` file: the contact sheet (`--all`) shows each technique's figures from it.
    #[arg(long, value_name = "BENCH.json")]
    pub bench: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct BenchArgs {
    pub names: Vec<String>,
    #[arg(long)]
    pub all: bool,
    /// WIDTHxHEIGHT (default 1920x1080; 800x600 with --suite vkmark, as vkmark).
    #[arg(long)]
    pub size: Option<String>,
    #[arg(long, default_value_t = 60, allow_negative_numbers = true)]
    pub frames: u32,
    #[arg(long, default_value_t = 5, allow_negative_numbers = true)]
    pub warmup: u32,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Also write the results as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Soak: sample the resident set size through the timed frames (six times) and report
    /// each technique's growth; fails if one grows more than --soak-limit.
    #[arg(long)]
    pub soak: bool,
    /// Soak: the most a technique's resident set may grow, in percent of its size at frame 0
    /// (after the warm-up).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "PERCENT",
        allow_negative_numbers = true
    )]
    pub soak_limit: f64,
    /// Run the whole set this many times, alternating techniques (medians over runs; MAD as
    /// the noise). `--compare` needs at least 3. Default 1; with `--cold`, 3 pairs of starts.
    #[arg(long, allow_negative_numbers = true)]
    pub repeat: Option<u32>,
    /// Also write the results as CSV to this file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Compare against an earlier `--json` file: runs its techniques and prints a
    /// faster/slower/unchanged table; exits 1 if one is slower.
    #[arg(long, value_name = "BASE.json")]
    pub compare: Option<PathBuf>,
    /// Smallest change that counts, in percent of the base's median ("5%" or "5"); it must
    /// also exceed the runs' noise.
    #[arg(long, default_value = "5%")]
    pub threshold: String,
    /// First-frame time (device, pipelines and set-up, first frame) of a cold start, every
    /// cache empty, against a warm one, each start a fresh process; prints the warm/cold ratio.
    #[arg(long, conflicts_with_all = ["soak", "compare", "csv", "plot"])]
    pub cold: bool,
    /// Also draw the results as an SVG bar chart: per technique its GPU frame time stacked
    /// from its passes, with a whisker to the p95 (medians over runs).
    #[arg(long, value_name = "OUT.svg")]
    pub plot: Option<PathBuf>,
    /// Run a peer's benchmark list instead of techniques: `vkmark` (vkmark's default scenes,
    /// each for --duration seconds, default 10 as vkmark; per-scene FPS and vkmark's score).
    #[arg(long, value_name = "NAME", conflicts_with_all = ["names", "all", "cold", "soak"])]
    pub suite: Option<String>,
    /// Run each technique's timed frames for this many seconds instead of --frames.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Render through a window's swapchain (needs a display; Xvfb headless): each frame
    /// acquired, rendered and presented, so frames/s compare with a windowed peer's (vkmark);
    /// the same techniques are also run offscreen, alternating, and both figures printed.
    #[arg(long, conflicts_with_all = ["cold", "soak", "compare"])]
    pub present: bool,
    /// With --present: fifo, mailbox (vkmark's default) or immediate.
    #[arg(long, default_value = "mailbox", requires = "present")]
    pub present_mode: String,
    /// --suite: leave out the entries whose label contains this text (repeatable), e.g.
    /// "anisotropy=16", which lavapipe renders at well under one frame a second.
    #[arg(long, value_name = "TEXT", requires = "suite")]
    pub skip: Vec<String>,
}

#[derive(clap::Args)]
pub struct ViewArgs {
    /// Techniques to view (`n` / `N` switch between them); none with --all: every technique.
    pub names: Vec<String>,
    #[arg(long)]
    pub all: bool,
    /// The window's size, WIDTHxHEIGHT.
    #[arg(long, default_value = "512x512")]
    pub size: String,
    /// fifo (vsync, always offered), mailbox or immediate.
    #[arg(long, default_value = "fifo")]
    pub present_mode: String,
    /// key=value technique parameter (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Seconds at the first frame.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub time: f32,
    /// Scripted run: render this many frames of each technique at t = --time + i/60 (as
    /// `capture --frames` does), then pause (or stop, with --exit).
    #[arg(long, allow_negative_numbers = true)]
    pub frames: Option<u32>,
    /// With --frames: close the window and exit after the last technique's frames.
    #[arg(long, requires = "frames")]
    pub exit: bool,
    /// With --frames: write each technique's last frame, read back from its swapchain image,
    /// as PNG: to this file (one technique) or into this directory as NAME.png (several).
    #[arg(long, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// Directory the `s` key's screenshots go to (NAME-view-0001.png, ...); default: here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Scripted resize, FRAME:WIDTHxHEIGHT: ask the window system for this size after that
    /// many frames (for tests of swapchain recreation).
    #[arg(long, hide = true, requires = "frames")]
    pub resize: Option<String>,
}

/// `view`'s arguments, checked (before any window or device).
pub struct ViewPlan {
    pub techniques: Vec<&'static TechniqueInfo>,
    pub params: Vec<Params>,
    pub size: vk::Extent2D,
    pub mode: renderer::vk::PresentMode,
    pub time: f32,
    pub frames: Option<u32>,
    pub exit: bool,
    pub screenshot: Option<PathBuf>,
    pub out: PathBuf,
    pub resize: Option<(u32, vk::Extent2D)>,
    pub samples: u32,
}

/// Most `--frames` of `view` per technique.
pub const MAX_VIEW_FRAMES: u32 = 1_000_000;

pub fn view_plan(a: &ViewArgs, samples: u32) -> Result<ViewPlan, Failure> {
    if a.names.is_empty() && !a.all {
        return Err(Failure::Usage(
            "view: name a technique (ashlar list) or pass --all".into(),
        ));
    }
    let techniques = capture::resolve(&a.names, a.all)?;
    let sets = sets(&a.sets)?;
    let params = techniques
        .iter()
        .map(|t| capture::params_for(t, &sets, &techniques))
        .collect::<Result<Vec<_>, Error>>()?;
    let size = parse_size(&a.size)?;
    let mode: renderer::vk::PresentMode = a.present_mode.parse()?;
    if !a.time.is_finite() {
        return Err(Failure::Usage(format!("--time {}: not a number", a.time)));
    }
    if let Some(n) = a.frames {
        if n == 0 || n > MAX_VIEW_FRAMES {
            return Err(Failure::Usage(format!(
                "--frames {n}: expected 1..={MAX_VIEW_FRAMES}"
            )));
        }
    }
    if let Some(p) = &a.screenshot {
        if techniques.len() == 1 {
            check_output_dir("--screenshot", p)?;
            if FileFormat::from_path(p) != Some(FileFormat::Png) {
                return Err(Failure::Usage(format!(
                    "--screenshot {}: expected a .png file",
                    p.display()
                )));
            }
        } else if p.exists() && !p.is_dir() {
            return Err(Failure::Usage(format!(
                "--screenshot {}: with several techniques, a directory (NAME.png in it)",
                p.display()
            )));
        }
    }
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("."));
    if !out.is_dir() {
        return Err(Failure::Usage(format!(
            "--out {}: not a directory",
            out.display()
        )));
    }
    let resize = match &a.resize {
        None => None,
        Some(r) => {
            let bad = || Failure::Usage(format!("--resize {r}: expected FRAME:WIDTHxHEIGHT"));
            let (f, s) = r.split_once(':').ok_or_else(bad)?;
            let f: u32 = f.parse().map_err(|_| bad())?;
            Some((f, parse_size(s)?))
        }
    };
    Ok(ViewPlan {
        techniques,
        params,
        size,
        mode,
        time: a.time,
        frames: a.frames,
        exit: a.exit,
        screenshot: a.screenshot.clone(),
        out,
        resize,
        samples,
    })
}

/// `first-frame`, which `bench --cold` runs in a fresh process for every start.
#[derive(clap::Args)]
pub struct FirstFrameArgs {
    pub name: String,
    #[arg(long, default_value = "1920x1080")]
    pub size: String,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Read and write no pipeline-cache file (a cold start).
    #[arg(long)]
    pub no_cache_file: bool,
}

#[derive(Subcommand)]
pub enum Batch {
    /// The expanded job list: stable ids, sizes, frames, cost and the shard each lands on.
    Plan {
        manifest: PathBuf,
        #[arg(long, default_value_t = 1)]
        shards: u32,
        #[arg(long)]
        json: bool,
    },
    /// Runs one shard (all jobs without one): `--shard i/n` (0-based), else the scheduler's
    /// JOB_COMPLETION_INDEX (with `--shards n`) or SLURM_ARRAY_TASK_ID/COUNT. Finished jobs are
    /// skipped, so a preempted shard resumes.
    Run {
        manifest: PathBuf,
        #[arg(long)]
        out: PathBuf,
        #[arg(long, value_name = "INDEX/COUNT")]
        shard: Option<String>,
        #[arg(long)]
        shards: Option<u32>,
    },
    /// Checks that every job of the plan in DIR finished exactly once with intact files and
    /// writes DIR/batch.json and DIR/bench.json; exit 1 naming what is missing.
    Merge { dir: PathBuf },
}

#[derive(Subcommand)]
pub enum Shaders {
    /// Every technique's shader files and stages, as its pipelines load them (default parameters).
    List {
        #[arg(long)]
        json: bool,
    },
    /// Descriptor sets, push constants, specialization constants, inputs and outputs of one
    /// shader: a name under shaders-glsl/ (ch13/lighting.frag), a GLSL file or a .spv file.
    Reflect { file: String },
    /// The shader in another language, by naga (which names what it cannot translate).
    Translate {
        file: String,
        /// wgsl, hlsl, msl or glsl
        #[arg(long)]
        to: String,
    },
}

/// Errors the user caused (exit 2) versus errors while running (exit 1); `Quiet`: stdout was
/// closed by its reader (`ashlar list | head -1`), which ends the run silently.
pub enum Failure {
    Usage(String),
    Runtime(String),
    Quiet,
    /// Stopped by a signal: the message, and exit 128 + signal.
    Signal(i32, String),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        match e {
            Error::Interrupted { signal, message } => Failure::Signal(signal, message),
            Error::UnknownTechnique { .. }
            | Error::Parameter(_)
            | Error::Size(_)
            | Error::DeviceNotFound { .. } => Failure::Usage(e.to_string()),
            other => Failure::Runtime(other.to_string()),
        }
    }
}

/// The file format from `--format` and `-o`'s extension, which must agree.
pub fn file_format(
    format: Option<&str>,
    output: Option<&std::path::Path>,
) -> Result<FileFormat, Failure> {
    let parse = |f: &str| match f.to_ascii_lowercase().as_str() {
        "png" => Some(FileFormat::Png),
        "exr" => Some(FileFormat::Exr),
        _ => None,
    };
    let given = match format {
        Some(f) => Some(
            parse(f)
                .ok_or_else(|| Failure::Usage(format!("unknown format '{f}'; valid: png, exr")))?,
        ),
        None => None,
    };
    let ext = output
        .and_then(|o| o.extension())
        .map(|e| e.to_string_lossy());
    let from_ext = match &ext {
        Some(e) => Some(parse(e).ok_or_else(|| {
            Failure::Usage(format!(
                "-o {}: the extension must be .png or .exr",
                output.map(|o| o.display().to_string()).unwrap_or_default()
            ))
        })?),
        None => None,
    };
    match (given, from_ext) {
        (Some(g), Some(e)) if g != e => Err(Failure::Usage(format!(
            "-o {} names a .{} file, but --format is {}",
            output.map(|o| o.display().to_string()).unwrap_or_default(),
            ext.unwrap_or_default(),
            format.unwrap_or_default()
        ))),
        (Some(g), _) => Ok(g),
        (None, Some(e)) => Ok(e),
        (None, None) => Ok(FileFormat::Png),
    }
}

pub fn parse_size(s: &str) -> Result<vk::Extent2D, Failure> {
    let bad = || {
        Failure::Usage(format!(
            "bad size '{s}': expected WIDTHxHEIGHT, e.g. 256x256"
        ))
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if w == 0 || h == 0 {
        return Err(Failure::Usage(format!(
            "bad size '{s}': width and height must be at least 1"
        )));
    }
    Ok(vk::Extent2D {
        width: w,
        height: h,
    })
}

pub fn sets(raw: &[String]) -> Result<Vec<(String, String)>, Failure> {
    raw.iter()
        .map(|s| parse_set(s).map_err(Failure::from))
        .collect()
}

/// `capture`'s arguments as the techniques and options it renders, every one checked.
pub fn capture_plan(
    a: &CaptureArgs,
    samples: u32,
) -> Result<(Vec<&'static TechniqueInfo>, CaptureOptions), Failure> {
    let CaptureArgs {
        names,
        all,
        size,
        time,
        frames,
        fps,
        sets: raw_sets,
        format,
        output,
        out,
        readout,
        depth,
        bench,
    } = a;
    let (all, time, frames, fps, depth) = (*all, *time, *frames, *fps, *depth);
    let techniques = capture::resolve(names, all)?;
    let readout = match readout.as_str() {
        "auto" => Readout::Auto,
        "copy" => Readout::Copy,
        "in-place" => Readout::InPlace,
        r => {
            return Err(Failure::Usage(format!(
                "unknown readout '{r}'; valid: auto, copy, in-place"
            )))
        }
    };
    if bench.is_some() && !all {
        return Err(Failure::Usage(
            "--bench shows bench figures on the contact sheet, which only --all writes".into(),
        ));
    }
    let format = file_format(format.as_deref(), output.as_deref())?;
    let output = match (output, out) {
        (Some(o), _) => Output::File(o.clone()),
        (None, Some(d)) => Output::Dir(d.clone()),
        (None, None) => Output::Dir(PathBuf::from("captures")),
    };
    let opts = CaptureOptions {
        extent: parse_size(size)?,
        time,
        frames,
        fps,
        sets: sets(raw_sets)?,
        format,
        output,
        contact_sheet: all,
        bench: match bench {
            Some(p) => renderer::compare::read_bench_file(p, "--bench")?,
            None => Vec::new(),
        },
        readout,
        depth,
        samples,
    };
    capture::check_options(&techniques, &opts)?;
    Ok((techniques, opts))
}

/// `bench`'s arguments as the techniques, their parameters and the bench options, every one
/// checked (`--json`'s directory too: before the bench runs, not after it).
pub fn bench_plan(a: &BenchArgs, samples: u32) -> Result<BenchPlan, Failure> {
    let BenchArgs {
        names,
        all,
        size,
        frames,
        warmup,
        sets: raw_sets,
        json,
        soak,
        soak_limit,
        repeat,
        csv,
        compare,
        threshold,
        cold,
        plot,
        suite,
        duration,
        skip,
        present,
        present_mode,
    } = a;
    if *present {
        present_mode.parse::<renderer::vk::PresentMode>()?;
        if csv.is_some() || plot.is_some() {
            return Err(Failure::Usage(
                "--present writes its table and --json; --csv and --plot are offscreen only".into(),
            ));
        }
    }
    let (all, frames, warmup, soak, soak_limit) = (*all, *frames, *warmup, *soak, *soak_limit);
    let repeat = &repeat.unwrap_or(if *cold { 3 } else { 1 });
    if !(1..=MAX_REPEAT).contains(repeat) {
        return Err(Failure::Usage(format!(
            "--repeat {repeat}: expected 1 to {MAX_REPEAT}"
        )));
    }
    let threshold_pct: f64 = threshold
        .trim()
        .trim_end_matches('%')
        .trim()
        .parse()
        .ok()
        .filter(|t: &f64| t.is_finite() && *t >= 0.0)
        .ok_or_else(|| {
            Failure::Usage(format!(
                "--threshold {threshold}: expected a percentage >= 0, e.g. 5%"
            ))
        })?;
    let base = match compare {
        Some(path) => Some(renderer::compare::read_base(path)?),
        None => None,
    };
    // With --compare and no names, the base's techniques.
    let kept: Vec<renderer::techniques::vkmark::SuiteEntry>;
    let entries = match suite {
        Some(name) => {
            kept = renderer::techniques::vkmark::suite(name)?
                .iter()
                .filter(|e| !skip.iter().any(|s| e.label.contains(s.as_str())))
                .copied()
                .collect();
            if kept.is_empty() {
                return Err(Failure::Usage(format!(
                    "--skip left nothing of suite '{name}' to run"
                )));
            }
            Some(&kept[..])
        }
        None => None,
    };
    let base_names: Vec<String> = match (&base, names.is_empty() && !all, entries) {
        (_, _, Some(es)) => es.iter().map(|e| e.technique.to_string()).collect(),
        (Some(b), true, None) => b.iter().map(|e| e.name.clone()).collect(),
        _ => names.clone(),
    };
    let techniques = match entries {
        // A suite runs a technique once an entry (vkmark's vertex scene twice).
        Some(es) => es
            .iter()
            .map(|e| renderer::techniques::find(e.technique))
            .collect::<Result<Vec<_>, Error>>()?,
        None => capture::resolve(&base_names, all)?,
    };
    if !(soak_limit.is_finite() && soak_limit >= 0.0) {
        return Err(Failure::Usage(format!(
            "--soak-limit {soak_limit}: expected a percentage >= 0"
        )));
    }
    let default_size = if entries.is_some() {
        "800x600"
    } else {
        "1920x1080"
    };
    let extent = parse_size(size.as_deref().unwrap_or(default_size))?;
    let sets = sets(raw_sets)?;
    for (flag, path) in [("--json", json), ("--csv", csv), ("--plot", plot)] {
        if let Some(p) = path {
            check_output_dir(flag, p)?;
        }
    }
    let params = match entries {
        // The entry's options, then the user's --set where the scene has that parameter.
        Some(es) => es
            .iter()
            .zip(&techniques)
            .map(|(e, t)| {
                let mut all: Vec<(String, String)> = e
                    .sets
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect();
                all.extend(
                    sets.iter()
                        .filter(|(k, _)| t.params.iter().any(|p| p.name == k))
                        .cloned(),
                );
                Params::new(t, &all)
            })
            .collect::<Result<Vec<_>, Error>>()?,
        None => techniques
            .iter()
            .map(|t| capture::params_for(t, &sets, &techniques))
            .collect::<Result<Vec<_>, Error>>()?,
    };
    let opts = BenchOptions {
        extent,
        frames,
        warmup,
        samples,
        soak_every: if soak { (frames / 6).max(1) } else { 0 },
        duration: duration.or(entries.map(|_| 10.0)),
    };
    renderer::bench::check_options(&opts)?;
    Ok(BenchPlan {
        techniques,
        params,
        opts,
        repeat: *repeat,
        base,
        threshold_pct,
        labels: entries
            .map(|es| es.iter().map(|e| e.label).collect())
            .unwrap_or_default(),
    })
}

/// Most `--repeat`.
pub const MAX_REPEAT: u32 = 100;

/// What `bench` runs, checked.
pub struct BenchPlan {
    pub techniques: Vec<&'static TechniqueInfo>,
    pub params: Vec<Params>,
    pub opts: BenchOptions,
    pub repeat: u32,
    /// `--compare`'s base, read and checked.
    pub base: Option<Vec<renderer::compare::BaseEntry>>,
    pub threshold_pct: f64,
    /// `--suite`: each entry's label as the peer prints it (the results are named by it).
    pub labels: Vec<&'static str>,
}

/// `explain`'s technique, size and parameters, checked.
pub fn explain_plan(
    name: &str,
    size: &str,
    raw_sets: &[String],
) -> Result<(&'static TechniqueInfo, vk::Extent2D, Params), Failure> {
    let info = renderer::techniques::find(name)?;
    let extent = parse_size(size)?;
    let params = Params::new(info, &sets(raw_sets)?)?;
    Ok((info, extent, params))
}

/// Every check of the arguments that needs no device (what a run would refuse before it
/// starts): the global options, then the command's own.
pub fn check(cli: &Cli) -> Result<(), Failure> {
    cli.allocator
        .parse::<AllocatorKind>()
        .map_err(|e: Error| Failure::Usage(e.to_string()))?;
    renderer::frames::check_samples(cli.msaa)?;
    // --shader-dir is checked by Context::new, first thing.
    let Some(command) = &cli.command else {
        return if cli.version {
            Ok(())
        } else {
            Err(Failure::Usage(
                "no command (ashlar --help lists them)".into(),
            ))
        };
    };
    match command {
        Command::List { .. } | Command::Info { .. } | Command::Completions { .. } => Ok(()),
        Command::Shaders { what } => match what {
            Shaders::Translate { to, .. } => to
                .parse::<renderer::vk::study::Language>()
                .map(drop)
                .map_err(Failure::from),
            Shaders::List { .. } | Shaders::Reflect { .. } => Ok(()),
        },
        Command::Capture(args) => capture_plan(args, cli.msaa).map(drop),
        Command::Explain { name, size, sets } => explain_plan(name, size, sets).map(drop),
        Command::Bench(args) => bench_plan(args, cli.msaa).map(drop),
        Command::View(args) => view_plan(args, cli.msaa).map(drop),
        Command::Batch { what } => match what {
            Batch::Plan {
                manifest, shards, ..
            } => renderer::batch::plan_file(manifest, *shards)
                .map(drop)
                .map_err(Failure::from),
            Batch::Run {
                manifest,
                shard,
                shards,
                ..
            } => {
                renderer::batch::shard_from(shard.as_deref(), *shards, |k| std::env::var(k).ok())?;
                renderer::batch::plan_file(manifest, shards.unwrap_or(1))
                    .map(drop)
                    .map_err(Failure::from)
            }
            Batch::Merge { .. } => Ok(()),
        },
        Command::Compute(args) => compute_plan(args).map(drop),
        Command::Filter(args) => filter_plan(args).map(drop),
        Command::FirstFrame(a) => explain_plan(&a.name, &a.size, &a.sets).map(drop),
    }
}
