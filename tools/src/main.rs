//! `ashlar`: list, inspect, capture and benchmark the techniques. This crate only parses
//! arguments and calls `renderer`.
use clap::Parser;
use renderer::capture::{self, Output};
use renderer::frames::Readout;
use renderer::technique::ParamKind;
use renderer::techniques::registry;
use renderer::vk::{vk, AllocatorKind, Context, ContextOptions};
use renderer::Error;
use serde_json::json;
use std::io::{IsTerminal, Write};
use std::process::ExitCode;
use tools::{Batch, Cli, Command, Failure, Shaders};

fn stdout_error(e: std::io::Error) -> Failure {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Failure::Quiet
    } else {
        Failure::Runtime(format!("cannot write to standard output: {e}"))
    }
}

/// `println!` that returns the write error (a closed pipe, a full disk) instead of panicking.
macro_rules! out {
    ($($t:tt)*) => {
        writeln!(std::io::stdout(), $($t)*).map_err(stdout_error)?
    };
}
/// `print!` likewise.
macro_rules! outp {
    ($($t:tt)*) => {
        write!(std::io::stdout(), $($t)*).map_err(stdout_error)?
    };
}

fn context_options(cli: &Cli) -> Result<ContextOptions, Failure> {
    let allocator: AllocatorKind = cli
        .allocator
        .parse()
        .map_err(|e: Error| Failure::Usage(e.to_string()))?;
    Ok(ContextOptions {
        validation: cli.validation,
        device: cli.device.clone(),
        allocator,
        shader_dir: cli.shader_dir.clone(),
        no_pipeline_cache_file: false,
        window: None,
    })
}

fn context(cli: &Cli) -> Result<Context, Failure> {
    Ok(Context::new(&context_options(cli)?)?)
}

fn kind_json(k: ParamKind) -> serde_json::Value {
    match k {
        ParamKind::Float { min, max } => json!({"type": "float", "min": min, "max": max}),
        ParamKind::Int { min, max } => json!({"type": "int", "min": min, "max": max}),
        ParamKind::Bool => json!({"type": "bool"}),
        ParamKind::Choice(c) => json!({"type": "choice", "choices": c}),
        ParamKind::Path => json!({"type": "path"}),
    }
}

fn params_json(params: &[renderer::technique::ParamSpec]) -> Vec<serde_json::Value> {
    params
        .iter()
        .map(|p| json!({"name": p.name, "default": p.default, "help": p.help, "kind": kind_json(p.kind)}))
        .collect()
}

/// One `--set` line a parameter (kernels and filters: their defaults are never empty).
fn print_params(params: &[renderer::technique::ParamSpec]) -> Result<(), Failure> {
    for p in params {
        out!(
            "    --set {}=<{}>  default {}  — {}",
            p.name,
            p.domain(),
            p.default,
            p.help
        );
    }
    Ok(())
}

fn list_kernels(as_json: bool) -> Result<(), Failure> {
    let kernels = renderer::techniques::kernels();
    if as_json {
        let v: Vec<_> = kernels
            .iter()
            .map(|k| {
                json!({
                    "name": k.name, "section": k.section, "description": k.description,
                    "params": params_json(k.params),
                    "features": k.features.iter().map(|f| f.name()).collect::<Vec<_>>(),
                })
            })
            .collect();
        out!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(());
    }
    out!("kernels (ashlar compute <kernel> [--set key=value]...):");
    for k in kernels {
        out!("{:<16} §{:<12} {}", k.name, k.section, k.description);
        print_params(k.params)?;
    }
    Ok(())
}

fn list_filters(as_json: bool) -> Result<(), Failure> {
    let filters = renderer::imgproc::FILTERS;
    if as_json {
        let v: Vec<_> = filters
            .iter()
            .map(|f| {
                json!({
                    "name": f.name, "section": f.section, "description": f.description,
                    "params": params_json(f.params),
                })
            })
            .collect();
        out!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(());
    }
    out!("filters (ashlar filter <name>[,<name>...] INPUT -o OUTPUT [--set key=value]...):");
    for f in filters {
        out!("{:<22} §{:<6} {}", f.name, f.section, f.description);
        print_params(f.params)?;
    }
    Ok(())
}

fn list(as_json: bool, kernels: bool, filters: bool) -> Result<(), Failure> {
    if kernels {
        return list_kernels(as_json);
    }
    if filters {
        return list_filters(as_json);
    }
    if as_json {
        let v: Vec<_> = registry()
            .iter()
            .map(|t| {
                json!({
                    "name": t.name, "section": t.section, "description": t.description,
                    "params": params_json(t.params),
                    "features": t.features.iter().map(|f| f.name()).collect::<Vec<_>>(),
                    "msaa": match t.msaa { renderer::technique::Msaa::Yes => json!(true), renderer::technique::Msaa::No(why) => json!(why) },
                })
            })
            .collect();
        out!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(());
    }
    for t in registry() {
        out!("{:<16} §{:<12} {}", t.name, t.section, t.description);
        if !t.features.is_empty() {
            let n: Vec<&str> = t.features.iter().map(|f| f.name()).collect();
            out!("    needs device features: {}", n.join(", "));
        }
        if let renderer::technique::Msaa::No(why) = t.msaa {
            out!("    --msaa does not apply: {why}");
        }
        for p in t.params {
            let d = if p.default.is_empty() {
                "(built-in)"
            } else {
                p.default
            };
            out!(
                "    --set {}=<{}>  default {}  — {}",
                p.name,
                p.domain(),
                d,
                p.help
            );
        }
    }
    out!("");
    list_kernels(false)?;
    out!("");
    list_filters(false)
}

/// `ashlar filter`: each (input, output) in turn, the first error stopping the run (the files
/// written before it are complete); a progress bar for a directory.
fn filter(cli: &Cli, plan: &tools::FilterPlan) -> Result<(), Failure> {
    let ctx = context(cli)?;
    let mut progress = Progress::new();
    let total = plan.jobs.len() as u64;
    let limit = ctx.limits().max_image_dimension2_d;
    for (i, (input, output)) in plan.jobs.iter().enumerate() {
        if let Some(e) = renderer::capture::stop_error("filter") {
            return Err(e.into());
        }
        let name = input
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if total > 1 {
            progress.show(i as u64, total, &name);
        }
        let img = renderer::imgproc::load(input)?;
        let t = std::time::Instant::now();
        let done = renderer::techniques::ch15::filter_picture(
            &ctx,
            &plan.chain,
            &img,
            plan.path,
            0.0,
            limit,
        )?;
        ctx.check_validation_if_enabled()?;
        let ms = t.elapsed().as_secs_f64() * 1e3;
        renderer::imgproc::save(&done, output)?;
        if total == 1 || !std::io::stderr().is_terminal() {
            out!(
                "{} → {}  {}x{}  {} filter(s), {} path  {ms:.0} ms",
                input.display(),
                output.display(),
                done.width,
                done.height,
                plan.chain.len(),
                plan.path.name()
            );
        }
    }
    if total > 1 {
        progress.show(total, total, "");
    }
    Ok(())
}

fn compute(cli: &Cli, plan: &tools::ComputePlan) -> Result<(), Failure> {
    let ctx = context(cli)?;
    let r = renderer::compute::run(&ctx, plan.kernel, &plan.sets, &plan.opts)?;
    ctx.check_validation_if_enabled()?;
    match &plan.json {
        Some(Some(path)) => {
            write_json(path, &r.json())?;
            outp!("{}", r.text());
        }
        Some(None) => out!(
            "{}",
            serde_json::to_string_pretty(&r.json()).unwrap_or_default()
        ),
        None => outp!("{}", r.text()),
    }
    if !r.check.passed {
        return Err(Failure::Runtime(format!(
            "kernel '{}': the check against the CPU failed: {} = {:e} > {:e} ({})",
            r.kernel, r.check.what, r.check.error, r.check.bound, r.check.detail
        )));
    }
    Ok(())
}

fn info(cli: &Cli, as_json: bool) -> Result<(), Failure> {
    let (loader, devices) = renderer::vk::enumerate_devices(cli.device.as_deref())?;
    if as_json {
        let v = json!({
            "loader": loader,
            "devices": devices.iter().map(|d| json!({
                "index": d.index, "name": d.name, "type": d.device_type, "api": d.api_version,
                "driver": d.driver_name, "driver_info": d.driver_info, "vendor_id": d.vendor_id, "device_id": d.device_id,
                "selected": d.selected,
                "features": d.features.list_all().iter().map(|(n, on)| (n.to_string(), json!(on))).collect::<serde_json::Map<_, _>>(),
                "limits": d.limits.iter().map(|(n, v)| (n.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
            })).collect::<Vec<_>>(),
        });
        out!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(());
    }
    out!("Vulkan loader {loader}");
    for d in &devices {
        out!(
            "{} [{}] {} ({}, Vulkan {}, {} {})",
            if d.selected { "*" } else { " " },
            d.index,
            d.name,
            d.device_type,
            d.api_version,
            d.driver_name,
            d.driver_info
        );
        let f: Vec<String> = d
            .features
            .list()
            .iter()
            .map(|(n, on)| format!("{n}{}", if *on { "" } else { " (no)" }))
            .collect();
        out!("    features: {}", f.join(", "));
        let unavailable: Vec<String> = registry()
            .iter()
            .filter_map(|t| {
                let m = t.missing_from(&d.features);
                (!m.is_empty()).then(|| {
                    let n: Vec<&str> = m.iter().map(|f| f.name()).collect();
                    format!("{} (needs {})", t.name, n.join(", "))
                })
            })
            .collect();
        if !unavailable.is_empty() {
            out!("    techniques unavailable: {}", unavailable.join("; "));
        }
        for (n, v) in &d.limits {
            out!("    {n}: {v}");
        }
    }
    Ok(())
}

/// A progress bar with ETA on stderr, only when it is a terminal (indicatif); one bar per
/// technique for bench, one for the whole capture.
struct Progress {
    on: bool,
    bar: Option<indicatif::ProgressBar>,
    label: String,
}

impl Progress {
    fn new() -> Self {
        Progress {
            on: std::io::stderr().is_terminal(),
            bar: None,
            label: String::new(),
        }
    }

    fn show(&mut self, done: u64, total: u64, label: &str) {
        if !self.on {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let b = indicatif::ProgressBar::new(total);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "[{bar:30}] {pos}/{len} {msg:<16} {per_sec} ETA {eta}",
            ) {
                b.set_style(style.progress_chars("#>-"));
            }
            b
        });
        bar.set_length(total);
        // No allocation per frame: the label changes once per technique.
        if self.label != label {
            self.label = label.to_string();
            bar.set_message(self.label.clone());
        }
        bar.set_position(done);
        if done >= total {
            bar.finish_and_clear();
            self.bar = None;
            self.label.clear();
        }
    }
}

fn run(cli: &Cli) -> Result<(), Failure> {
    // Every argument is checked before any device work.
    tools::check(cli)?;
    let Some(command) = &cli.command else {
        return version(cli);
    };
    match command {
        Command::List {
            json,
            kernels,
            filters,
        } => list(*json, *kernels, *filters),
        Command::Filter(args) => filter(cli, &tools::filter_plan(args)?),
        Command::Compute(args) => compute(cli, &tools::compute_plan(args)?),
        Command::Info { json } => info(cli, *json),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            let mut out = Vec::new();
            clap_complete::generate(*shell, &mut tools::Cli::command(), "ashlar", &mut out);
            std::io::stdout().write_all(&out).map_err(stdout_error)
        }
        Command::Capture(args) => {
            let (techniques, opts) = tools::capture_plan(args, cli.msaa)?;
            let ctx = context(cli)?;
            let mut progress = Progress::new();
            let records = capture::capture(&ctx, &techniques, &opts, &mut |d, t, l| {
                progress.show(d, t, l)
            })?;
            for r in &records {
                let first = r
                    .files
                    .first()
                    .map(|f| f.display().to_string())
                    .unwrap_or_default();
                let readback = match r.readout {
                    Readout::Copy => format!(" (+{:.2} ms copy)", r.readback_ms),
                    _ if r.readback_ms > 0.0 => {
                        format!(" (read in place, +{:.2} ms depth copy)", r.readback_ms)
                    }
                    _ => " (read in place)".into(),
                };
                out!(
                    "{:<16} §{:<12} {}x{}  {} frame(s)  GPU {:.2} ms/frame{readback}  {:.0} ms ({:.1} frames/s)  {}{}",
                    r.name,
                    r.section,
                    r.extent.width,
                    r.extent.height,
                    r.frames,
                    r.gpu_ms,
                    r.wall_ms,
                    r.frames as f64 * 1e3 / r.wall_ms.max(1e-9),
                    first,
                    if r.files.len() > 1 { " ..." } else { "" }
                );
            }
            if opts.contact_sheet {
                if let Output::Dir(d) = &opts.output {
                    out!("contact sheet: {}", d.join("index.html").display());
                }
            }
            ctx.check_validation_if_enabled()?;
            Ok(())
        }
        Command::Shaders { what } => shaders(cli, what),
        Command::Explain { name, size, sets } => {
            let (info, extent, params) = tools::explain_plan(name, size, sets)?;
            let ctx = context(cli)?;
            let mut fl = renderer::frames::FrameLoop::new_msaa(
                &ctx,
                info,
                &params,
                extent,
                vk::Format::R8G8B8A8_SRGB,
                Readout::Off,
                false,
                cli.msaa,
            )?;
            let (seams, passes) = fl.explain(2)?;
            drop(fl);
            ctx.check_validation_if_enabled()?;
            out!("{} ({}): {}", info.name, info.section, info.description);
            out!("passes of one frame: {}", passes.join(", "));
            let hand: Vec<&str> = passes
                .iter()
                .filter(|p| !seams.iter().any(|s| &s.pass == *p))
                .map(String::as_str)
                .collect();
            if !hand.is_empty() {
                out!(
                    "declared nothing to the tracker (barriers written in the technique): {}",
                    hand.join(", ")
                );
            }
            outp!("{}", renderer::vk::passes::explain(&seams));
            Ok(())
        }
        Command::FirstFrame(a) => {
            let (info, extent, params) = tools::explain_plan(&a.name, &a.size, &a.sets)?;
            let mut opts = context_options(cli)?;
            opts.no_pipeline_cache_file = a.no_cache_file;
            let f = renderer::bench::first_frame(&opts, info, &params, extent, cli.msaa)?;
            out!("{}", tools::cold::first_frame_line(&f));
            Ok(())
        }
        Command::Batch { what } => batch(cli, what),
        Command::View(args) => {
            let plan = tools::view_plan(args, cli.msaa)?;
            tools::view::view(plan, context_options(cli)?)
        }
        Command::Bench(args) if args.present => bench_present(cli, args),
        Command::Bench(args) if args.cold => {
            let plan = tools::bench_plan(args, cli.msaa)?;
            bench_cold(cli, args, &plan)
        }
        Command::Bench(args) => {
            let plan = tools::bench_plan(args, cli.msaa)?;
            let opts = &plan.opts;
            let extent = opts.extent;
            let ctx = context(cli)?;
            let suite = !plan.labels.is_empty();
            let rule = "=======================================================";
            if suite {
                out!(
                    "{rule}\n    ashlar {} --suite {}",
                    env!("CARGO_PKG_VERSION"),
                    args.suite.as_deref().unwrap_or("")
                );
                out!(
                    "{rule}\n    Device Name:    {}\n    Driver:         {}",
                    ctx.device_name(),
                    ctx.driver().1
                );
                out!(
                    "    Size:           {}x{}, {} s a scene, {} run(s)",
                    extent.width,
                    extent.height,
                    opts.duration.unwrap_or(0.0),
                    plan.repeat
                );
                out!(
                    "    Offscreen: ashlar renders to images and does not present; vkmark presents"
                );
                out!("    every frame to a swapchain. FPS = frames / seconds, truncated as vkmark's.\n{rule}");
            } else {
                out!(
                    "device: {}  allocator: {:?}  size: {}x{}  frames: {}  msaa: {}  runs: {}",
                    ctx.device_name(),
                    ctx.allocator_kind(),
                    extent.width,
                    extent.height,
                    opts.duration
                        .map_or(args.frames.to_string(), |d| format!("{d} s")),
                    cli.msaa,
                    plan.repeat
                );
            }
            // runs[i]: every run of technique i; the set alternates run by run.
            let mut runs: Vec<Vec<renderer::bench::BenchReport>> =
                vec![Vec::new(); plan.techniques.len()];
            for run in 1..=plan.repeat {
                if plan.repeat > 1 {
                    out!("run {run} of {}", plan.repeat);
                }
                if !suite {
                    out!(
                        "{:<16} {:<12} {:>10} {:>10} {:>10} {:>10} {:>8}",
                        "technique",
                        "pass",
                        "gpu med",
                        "gpu p95",
                        "cpu rec",
                        "frame",
                        "fps"
                    );
                }
                for (i, (t, p)) in plan.techniques.iter().zip(&plan.params).enumerate() {
                    let mut progress = Progress::new();
                    let label = plan.labels.get(i).copied();
                    let mut r =
                        renderer::bench::bench_with_progress(&ctx, t, p, opts, &mut |d, n| {
                            progress.show(d, n, label.unwrap_or(t.name))
                        })?;
                    match label {
                        Some(label) => {
                            // Named by the peer's label, so --json and --compare tell the
                            // entries of one scene apart.
                            r.name = label;
                            let fps = r.fps.max(0.0) as u64;
                            let ms = if fps == 0 {
                                f64::INFINITY
                            } else {
                                1000.0 / fps as f64
                            };
                            out!("{label}: FPS: {fps} FrameTime: {ms:.3} ms");
                        }
                        None => bench_rows(&r)?,
                    }
                    runs[i].push(r);
                }
            }
            ctx.check_validation_if_enabled()?;
            if suite {
                let fps: Vec<f64> = runs
                    .iter()
                    .map(|rs| median_of(rs.iter().map(|r| r.fps)))
                    .collect();
                let score = renderer::techniques::vkmark::score(&fps);
                if plan.repeat > 1 {
                    out!("{rule}\nmedians of {} runs:", plan.repeat);
                    for (rs, f) in runs.iter().zip(&fps) {
                        if let Some(r) = rs.last() {
                            out!("{}: FPS: {}", r.name, *f as u64);
                        }
                    }
                }
                out!("{rule}\n                                   ashlar vkmark Score: {score}\n{rule}");
                // glmark2 prints its score the same way: the mean of the scenes' FPS.
                out!(
                    "glmark2-style score: {score} (mean FPS of {} scenes)",
                    fps.len()
                );
            }
            if let Some(path) = &args.json {
                write_json(path, &bench_json(&ctx, args, cli.msaa, &runs))?;
            }
            if let Some(path) = &args.csv {
                renderer::files::write_bytes_atomic(path, bench_csv(&runs).as_bytes())?;
            }
            if let Some(path) = &args.plot {
                let title = format!(
                    "ashlar bench: {}, {}x{}, {} run(s)",
                    ctx.device_name(),
                    extent.width,
                    extent.height,
                    plan.repeat
                );
                let svg = tools::plot::bench_svg(&plot_rows(&runs), &title)
                    .map_err(|e| Failure::Runtime(format!("--plot: {e}")))?;
                renderer::files::write_bytes_atomic(path, svg.as_bytes())?;
            }
            if args.soak {
                let last: Vec<_> = runs.iter().filter_map(|r| r.last().cloned()).collect();
                soak_report(&last, args.frames, args.soak_limit)?;
            }
            if let Some(base) = &plan.base {
                return compare_report(base, &runs, plan.threshold_pct);
            }
            Ok(())
        }
    }
}

/// `ashlar shaders list|reflect|translate`.
fn shaders(cli: &Cli, what: &Shaders) -> Result<(), Failure> {
    use renderer::vk::study;
    match what {
        Shaders::Reflect { file } => {
            let spv = study::open(file, cli.shader_dir.as_deref())?;
            outp!("{}", study::describe(&study::reflect_module(&spv)?));
            Ok(())
        }
        Shaders::Translate { file, to } => {
            let to: study::Language = to.parse()?;
            let spv = study::open(file, cli.shader_dir.as_deref())?;
            outp!("{}", study::translate(&spv, to)?);
            Ok(())
        }
        Shaders::List { json: as_json } => {
            let ctx = context(cli)?;
            let extent = vk::Extent2D {
                width: 16,
                height: 16,
            };
            let mut rows = Vec::new();
            for info in registry() {
                let _ = ctx.take_loaded_shaders();
                let params = renderer::technique::Params::new(info, &[])?;
                // Creating the technique loads exactly the shaders its pipelines use.
                let made = renderer::frames::FrameLoop::new(
                    &ctx,
                    info,
                    &params,
                    extent,
                    vk::Format::R8G8B8A8_SRGB,
                    Readout::Off,
                    false,
                );
                let files: Vec<(String, &str)> = ctx
                    .take_loaded_shaders()
                    .into_iter()
                    .map(|f| {
                        let stage = renderer::vk::glsl::stage_of(std::path::Path::new(&f))
                            .map(|k| study::stage_name(renderer::vk::shader::stage_flags(k)))
                            .unwrap_or("other");
                        (f, stage)
                    })
                    .collect();
                rows.push((info, files, made.err().map(|e| e.to_string())));
            }
            ctx.check_validation_if_enabled()?;
            if *as_json {
                let v: Vec<serde_json::Value> = rows
                    .iter()
                    .map(|(info, files, err)| {
                        json!({
                            "name": info.name, "section": info.section,
                            "shaders": files.iter().map(|(f, s)| json!({"file": f, "stage": s})).collect::<Vec<_>>(),
                            "error": err,
                        })
                    })
                    .collect();
                outp!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
                return Ok(());
            }
            for (info, files, err) in &rows {
                out!("{} ({})", info.name, info.section);
                for (f, stage) in files {
                    out!("  {stage:<24} shaders-glsl/{f}");
                }
                if let Some(e) = err {
                    out!("  (not created on this device: {e})");
                }
            }
            Ok(())
        }
    }
}

/// `bench --cold`: per technique, a priming start and `plan.repeat` cold/warm pairs of
/// `first-frame` processes (tools::cold), their medians and the warm/cold ratio.
fn bench_cold(cli: &Cli, args: &tools::BenchArgs, plan: &tools::BenchPlan) -> Result<(), Failure> {
    use tools::cold::{measure, Start, CACHES_NOTE};
    let exe = std::env::current_exe()
        .map_err(|e| Failure::Runtime(format!("cannot find the ashlar executable: {e}")))?;
    let (_, devices) = renderer::vk::enumerate_devices(cli.device.as_deref())?;
    let dev = devices.iter().find(|d| d.selected);
    let extent = plan.opts.extent;
    let size = format!("{}x{}", extent.width, extent.height);
    out!(
        "device: {}  driver: {}  size: {size}  msaa: {}  starts: 1 priming + {} cold/warm pairs",
        dev.map_or("?", |d| d.name.as_str()),
        dev.map_or("?", |d| d.driver_name.as_str()),
        cli.msaa,
        plan.repeat
    );
    out!("caches: {CACHES_NOTE}");
    out!(
        "{:<16} {:<5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12}",
        "technique",
        "start",
        "device",
        "build",
        "frame",
        "total",
        "warm/cold",
        "w/c no dev"
    );
    let mut global: Vec<std::ffi::OsString> =
        vec!["--allocator".into(), cli.allocator.clone().into()];
    global.extend(["--msaa".into(), cli.msaa.to_string().into()]);
    if let Some(d) = &cli.device {
        global.extend(["--device".into(), d.into()]);
    }
    if let Some(d) = &cli.shader_dir {
        global.extend(["--shader-dir".into(), d.clone().into_os_string()]);
    }
    if cli.validation {
        global.push("--validation".into());
    }
    let sets = tools::sets(&args.sets)?;
    let mut results = Vec::new();
    for t in &plan.techniques {
        let mut a = global.clone();
        a.extend([t.name.into(), "--size".into(), size.clone().into()]);
        for (k, v) in &sets {
            if plan.techniques.len() == 1 || t.params.iter().any(|p| p.name == k) {
                a.extend(["--set".into(), format!("{k}={v}").into()]);
            }
        }
        let mut progress = Progress::new();
        let r = measure(&exe, t.name, &a, plan.repeat, &mut |d, n| {
            progress.show(d, n, t.name)
        })?;
        for kind in [Start::Cold, Start::Warm] {
            let m = r.median(kind);
            let ratio = match kind {
                Start::Warm => format!("{:>9.2}x {:>11.2}x", r.ratio(), r.ratio_after_device()),
                Start::Cold => String::new(),
            };
            out!(
                "{:<16} {:<5} {:>8.1}ms {:>8.1}ms {:>8.1}ms {:>8.1}ms {ratio}",
                t.name,
                if kind == Start::Cold { "cold" } else { "warm" },
                m.context_ms,
                m.build_ms,
                m.frame_ms,
                m.total_ms()
            );
        }
        results.push(r);
    }
    if results.len() > 1 {
        out!(
            "median over {} techniques: warm/cold {:.2}x, without the device's creation {:.2}x",
            results.len(),
            median_of(results.iter().map(|r| r.ratio())),
            median_of(results.iter().map(|r| r.ratio_after_device()))
        );
    }
    out!("device: instance and device creation (the loader and driver libraries; no cache applies); build: pipelines, resources and set-up passes; frame: the first frame, where lavapipe compiles its shaders' machine code");
    if let Some(path) = &args.json {
        let part = |f: renderer::bench::FirstFrame| json!({"context_ms": f.context_ms, "build_ms": f.build_ms, "frame_ms": f.frame_ms, "total_ms": f.total_ms()});
        let doc = json!({
            "schema": "ashlar-first-frame", "version": 1,
            "ashlar": env!("CARGO_PKG_VERSION"), "git": env!("ASHLAR_GIT_DESCRIBE"),
            "device": dev.map(|d| d.name.clone()), "driver": dev.map(|d| d.driver_name.clone()),
            "driver_info": dev.map(|d| d.driver_info.clone()),
            "width": extent.width, "height": extent.height, "msaa": cli.msaa, "pairs": plan.repeat,
            "caches": CACHES_NOTE,
            "results": results.iter().map(|r| json!({
                "name": r.name,
                "cold": part(r.median(Start::Cold)), "warm": part(r.median(Start::Warm)),
                "ratio": r.ratio(), "ratio_after_device": r.ratio_after_device(),
                "cold_runs": r.cold.iter().map(|f| f.total_ms()).collect::<Vec<_>>(),
                "warm_runs": r.warm.iter().map(|f| f.total_ms()).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        });
        write_json(path, &doc)?;
    }
    Ok(())
}

/// One run's rows of the bench table.
fn bench_rows(r: &renderer::bench::BenchReport) -> Result<(), Failure> {
    for pass in &r.setup {
        out!(
            "{:<16} {:<12} {:>8.3}ms  (set-up, once)",
            r.name,
            pass.name,
            pass.gpu_ns / 1e6
        );
    }
    for pass in &r.passes {
        out!(
            "{:<16} {:<12} {:>8.3}ms {:>8.3}ms",
            r.name,
            pass.name,
            pass.gpu_ms.median,
            pass.gpu_ms.p95
        );
    }
    out!(
        "{:<16} {:<12} {:>8.3}ms {:>8.3}ms {:>8.3}ms {:>8.3}ms {:>8.1}",
        r.name,
        "(frame)",
        r.gpu_ms.median,
        r.gpu_ms.p95,
        r.cpu_record_ms.median,
        r.wall_ms_per_frame,
        r.fps
    );
    if let (Some(us), Some(n)) = (r.record_us_per_draw(), r.draws) {
        out!(
            "{:<16} {:<12} {:>8.3}µs CPU record per draw ({n} draws a frame)",
            r.name,
            "(per draw)",
            us
        );
    }
    Ok(())
}

use renderer::bench::{median_of, over_runs};

/// `ashlar batch plan|run|merge`.
fn batch(cli: &Cli, what: &Batch) -> Result<(), Failure> {
    match what {
        Batch::Plan {
            manifest,
            shards,
            json,
        } => {
            let plan = renderer::batch::plan_file(manifest, *shards)?;
            if *json {
                out!(
                    "{}",
                    serde_json::to_string_pretty(&plan.json()).unwrap_or_default()
                );
            } else {
                outp!("{}", plan.table());
            }
            Ok(())
        }
        Batch::Run {
            manifest,
            out,
            shard,
            shards,
        } => {
            let (index, count) =
                renderer::batch::shard_from(shard.as_deref(), *shards, |k| std::env::var(k).ok())?;
            let plan = renderer::batch::plan_file(manifest, count)?;
            let ctx = context(cli)?;
            let mine = plan.jobs.iter().filter(|j| j.shard == index).count();
            out!(
                "shard {index} of {count}: {mine} of {} jobs on {}",
                plan.jobs.len(),
                ctx.device_name()
            );
            let r = renderer::batch::run(&ctx, &plan, index, out, &mut |line| {
                let _ = writeln!(std::io::stdout(), "  {line}");
            })?;
            out!(
                "shard {index}: ran {}, skipped {} (done before)",
                r.ran.len(),
                r.skipped.len()
            );
            Ok(())
        }
        Batch::Merge { dir } => match renderer::batch::merge(dir)? {
            Ok(n) => {
                out!(
                    "{n} jobs complete: {}, {} and {}",
                    dir.join("batch.json").display(),
                    dir.join("bench.json").display(),
                    dir.join("index.html").display()
                );
                Ok(())
            }
            Err(missing) => Err(Failure::Runtime(missing)),
        },
    }
}

/// Writes `doc` as pretty JSON through the atomic writer.
fn write_json(path: &std::path::Path, doc: &serde_json::Value) -> Result<(), Failure> {
    renderer::files::write_bytes_atomic(
        path,
        serde_json::to_string_pretty(doc)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    Ok(())
}

/// `bench --present`: offscreen and presented frames/s side by side, runs alternating.
fn bench_present(cli: &tools::Cli, args: &tools::BenchArgs) -> Result<(), Failure> {
    let plan = tools::bench_plan(args, cli.msaa)?;
    let mode: renderer::vk::PresentMode = args.present_mode.parse()?;
    // The display is checked before any device work.
    tools::view::check_display()?;
    let offscreen = context(cli)?;
    let e = plan.opts.extent;
    out!(
        "device: {}  size: {}x{}  frames: {}  runs: {}  present mode: {}",
        offscreen.device_name(),
        e.width,
        e.height,
        plan.opts
            .duration
            .map_or(plan.opts.frames.to_string(), |d| format!("{d} s")),
        plan.repeat,
        mode.name()
    );
    let r = tools::view::bench_present(
        &plan.techniques,
        &plan.params,
        &plan.opts,
        plan.repeat,
        mode,
        context_options(cli)?,
        &offscreen,
    )?;
    let names: Vec<String> = if plan.labels.is_empty() {
        plan.techniques.iter().map(|t| t.name.to_string()).collect()
    } else {
        plan.labels.iter().map(|l| l.to_string()).collect()
    };
    let n = names.len();
    out!(
        "{:<34} {:>12} {:>12} {:>9} {:>12} {:>12}",
        "technique",
        "offscreen/s",
        "presented/s",
        "ratio",
        "GPU ms off",
        "GPU ms pres"
    );
    let mut rows = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let pick = |v: &[renderer::bench::BenchReport]| -> Vec<renderer::bench::BenchReport> {
            v.iter().skip(i).step_by(n).cloned().collect()
        };
        let (off, pres) = (pick(&r.offscreen), pick(&r.presented));
        let fps_off = median_of(off.iter().map(|x| x.fps));
        let fps_pres = median_of(pres.iter().map(|x| x.fps));
        let gpu_off = median_of(off.iter().map(|x| x.gpu_ms.median));
        let gpu_pres = median_of(pres.iter().map(|x| x.gpu_ms.median));
        out!(
            "{:<34} {:>12.1} {:>12.1} {:>9.3} {:>12.3} {:>12.3}",
            name,
            fps_off,
            fps_pres,
            fps_pres / fps_off,
            gpu_off,
            gpu_pres
        );
        rows.push(json!({
            "name": name, "offscreen_fps": fps_off, "presented_fps": fps_pres,
            "presented_over_offscreen": fps_pres / fps_off,
            "offscreen_gpu_ms": gpu_off, "presented_gpu_ms": gpu_pres,
            "offscreen_runs_fps": off.iter().map(|x| x.fps).collect::<Vec<_>>(),
            "presented_runs_fps": pres.iter().map(|x| x.fps).collect::<Vec<_>>(),
            "presented_width": pres.first().map(|x| x.extent.width),
            "presented_height": pres.first().map(|x| x.extent.height),
        }));
    }
    if let Some(path) = &args.json {
        let doc = json!({
            "schema": "ashlar-bench-present", "version": 1,
            "device": offscreen.device_name(), "present_mode": mode.name(),
            "width": e.width, "height": e.height, "frames": plan.opts.frames, "runs": plan.repeat,
            "results": rows,
        });
        write_json(path, &doc)?;
    }
    Ok(())
}

/// The bench JSON, schema `ashlar-bench` version 1 (README, "Bench results").
fn bench_json(
    ctx: &Context,
    args: &tools::BenchArgs,
    msaa: u32,
    runs: &[Vec<renderer::bench::BenchReport>],
) -> serde_json::Value {
    let (driver, driver_info) = ctx.driver();
    let results: Vec<serde_json::Value> = runs
        .iter()
        .filter_map(|rs| renderer::bench::result_json(rs))
        .collect();
    json!({
        "schema": renderer::compare::SCHEMA, "version": renderer::compare::SCHEMA_VERSION,
        "ashlar": env!("CARGO_PKG_VERSION"), "git": env!("ASHLAR_GIT_DESCRIBE"),
        "device": ctx.device_name(), "driver": driver, "driver_info": driver_info,
        "allocator": format!("{:?}", ctx.allocator_kind()),
        "width": runs.first().and_then(|r| r.last()).map(|r| r.extent.width),
        "height": runs.first().and_then(|r| r.last()).map(|r| r.extent.height),
        "frames": args.frames, "warmup": args.warmup, "repeat": runs.first().map_or(0, Vec::len), "msaa": msaa,
        "results": results,
    })
}

/// `--plot`'s bars: medians over runs of each technique's frame, p95 and passes.
fn plot_rows(runs: &[Vec<renderer::bench::BenchReport>]) -> Vec<tools::plot::PlotRow> {
    runs.iter()
        .filter_map(|rs| {
            let r = rs.last()?;
            Some(tools::plot::PlotRow {
                name: r.name.to_string(),
                median: median_of(rs.iter().map(|x| x.gpu_ms.median)),
                p95: median_of(rs.iter().map(|x| x.gpu_ms.p95)),
                passes: r
                    .passes
                    .iter()
                    .enumerate()
                    .map(|(i, p)| {
                        let ms = rs
                            .iter()
                            .filter_map(|x| x.passes.get(i))
                            .map(|q| q.gpu_ms.median);
                        (p.name.clone(), median_of(ms))
                    })
                    .collect(),
            })
        })
        .collect()
}

/// One row a pass and a `(frame)` row a technique; times are medians over runs.
fn bench_csv(runs: &[Vec<renderer::bench::BenchReport>]) -> String {
    let mut s = String::from(
        "technique,pass,gpu_median_ms,gpu_p95_ms,gpu_min_ms,cpu_record_median_ms,wall_ms_per_frame,fps,runs\n",
    );
    for rs in runs {
        let Some(r) = rs.last() else { continue };
        let row = |pass: &str, g: serde_json::Value, cpu: String, wall: String, fps: String| {
            format!(
                "{},{pass},{},{},{},{cpu},{wall},{fps},{}\n",
                r.name,
                g["median"],
                g["p95"],
                g["min"],
                rs.len()
            )
        };
        for (i, p) in r.passes.iter().enumerate() {
            let g = over_runs(rs.iter().filter_map(|x| x.passes.get(i)).map(|q| q.gpu_ms));
            s += &row(&p.name, g, String::new(), String::new(), String::new());
        }
        s += &row(
            "(frame)",
            over_runs(rs.iter().map(|x| x.gpu_ms)),
            median_of(rs.iter().map(|x| x.cpu_record_ms.median)).to_string(),
            median_of(rs.iter().map(|x| x.wall_ms_per_frame)).to_string(),
            median_of(rs.iter().map(|x| x.fps)).to_string(),
        );
    }
    s
}

/// The `--compare` table: each base technique's median GPU frame time then and now, the change
/// and the noise; an error (exit 1) naming every technique that got slower.
fn compare_report(
    base: &[renderer::compare::BaseEntry],
    runs: &[Vec<renderer::bench::BenchReport>],
    threshold: f64,
) -> Result<(), Failure> {
    use renderer::compare::{compare, Change};
    out!(
        "compare (GPU frame time, median of runs; threshold {threshold}% and 3 scaled MADs of noise)"
    );
    out!(
        "{:<16} {:>10} {:>10} {:>9} {:>9}  verdict",
        "technique",
        "base",
        "now",
        "change",
        "noise"
    );
    let mut slower = Vec::new();
    for rs in runs {
        let Some((name, size)) = rs.last().map(|r| (r.name, r.extent)) else {
            continue;
        };
        let now: Vec<f64> = rs.iter().map(|r| r.gpu_ms.median).collect();
        // A base with several entries of a technique (a batch sweep's bench.json): the one at
        // this size, else the first.
        let same = |b: &&renderer::compare::BaseEntry| b.name == name;
        let sized = |b: &&renderer::compare::BaseEntry| {
            same(b) && b.width == u64::from(size.width) && b.height == u64::from(size.height)
        };
        let Some(b) = base.iter().find(sized).or_else(|| base.iter().find(same)) else {
            out!("{name:<16} (not in the base)");
            continue;
        };
        let v = compare(&b.runs_gpu_ms, &now, threshold);
        let verdict = match v.change {
            Change::Faster => "faster",
            Change::Slower => "SLOWER",
            Change::Unchanged => "unchanged",
            Change::TooFewRuns => "no verdict (needs --repeat 3 on both sides)",
        };
        out!(
            "{:<16} {:>8.3}ms {:>8.3}ms {:>+8.1}% {:>7.3}ms  {verdict}",
            name,
            v.base_ms,
            v.current_ms,
            v.delta_pct,
            v.noise_ms
        );
        if v.change == Change::Slower {
            slower.push(format!("{name} {:+.1}%", v.delta_pct));
        }
    }
    if slower.is_empty() {
        Ok(())
    } else {
        Err(Failure::Runtime(format!(
            "slower than the base: {}",
            slower.join(", ")
        )))
    }
}

/// The soak table: each technique's resident set at timed frame 0 (after the warm-up), half-way
/// and at the end, and its growth; an error naming every technique that grew past `limit` %.
fn soak_report(
    soaked: &[renderer::bench::BenchReport],
    frames: u32,
    limit: f64,
) -> Result<(), Failure> {
    let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
    out!(
        "soak: resident set (MiB) at timed frame 0, {}, {}; growth after the warm-up (limit {limit}%)",
        frames / 2,
        frames
    );
    out!(
        "{:<16} {:>9} {:>9} {:>9} {:>9} {:>16}",
        "technique",
        "0",
        frames / 2,
        frames,
        "growth",
        "per 1000 frames"
    );
    let mut over = Vec::new();
    for r in soaked {
        let (name, rss) = (r.name, &r.rss);
        let (Some(first), Some(last), Some((pct, per_1000))) =
            (rss.first(), rss.last(), r.rss_growth())
        else {
            out!("{name:<16} (no resident-set figures on this system)");
            continue;
        };
        let mid = rss
            .iter()
            .min_by_key(|(f, _)| f.abs_diff(frames / 2))
            .unwrap_or(first);
        out!(
            "{:<16} {:>9.1} {:>9.1} {:>9.1} {:>+8.2}% {:>+12.1} KiB",
            name,
            mib(first.1),
            mib(mid.1),
            mib(last.1),
            pct,
            per_1000 / 1024.0
        );
        if pct > limit {
            over.push(format!("{name} {pct:+.2}%"));
        }
    }
    if over.is_empty() {
        Ok(())
    } else {
        Err(Failure::Runtime(format!(
            "soak: resident set grew more than {limit}% over {frames} frames: {}",
            over.join(", ")
        )))
    }
}

/// lavapipe runs one raster thread per core by default. With encoder threads sharing those
/// cores, a preempted raster thread holds up the whole frame; one thread more than there are
/// cores lets the others take over its tiles (capture ran at 0.74x of bench speed with the
/// default, 0.82x with this; bench itself is unchanged). Other drivers ignore the variable,
/// and a value the user set is kept.
fn default_lavapipe_threads() {
    if std::env::var_os("LP_NUM_THREADS").is_none() {
        let n = std::thread::available_parallelism().map_or(1, |n| n.get());
        // Still single-threaded here: nothing else reads the environment concurrently.
        std::env::set_var("LP_NUM_THREADS", (n + 1).to_string());
    }
}

/// SIGINT/SIGTERM: ask the capture to stop (async-signal-safe: one atomic store). A second
/// signal gets the default action, so a stuck run can still be killed.
extern "C" fn on_signal(sig: libc::c_int) {
    renderer::capture::STOP.store(sig, std::sync::atomic::Ordering::SeqCst);
    // SAFETY: restoring the default disposition is async-signal-safe.
    unsafe {
        libc::signal(sig, libc::SIG_DFL);
    }
}

fn install_signal_handlers() {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: on_signal only stores to an atomic and calls signal(2).
        unsafe {
            libc::signal(
                sig,
                on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t,
            );
        }
    }
}

/// `ashlar --version [-v]`.
fn version(cli: &Cli) -> Result<(), Failure> {
    out!("ashlar {}", tools::VERSION);
    if cli.verbose {
        let ctx = context(cli)?;
        let (driver, info) = ctx.driver();
        let api = ctx.properties().api_version;
        out!("device: {}", ctx.device_name());
        out!("driver: {driver} ({info})");
        out!(
            "vulkan: {}.{}.{}",
            vk::api_version_major(api),
            vk::api_version_minor(api),
            vk::api_version_patch(api)
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    install_signal_handlers();
    default_lavapipe_threads();
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn,naga=error"))
        .init();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
        Err(Failure::Runtime(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
        // The reader of stdout went away: nothing more to say to anyone.
        Err(Failure::Quiet) => ExitCode::SUCCESS,
        Err(Failure::Signal(sig, m)) => {
            eprintln!("{m}");
            ExitCode::from((128 + sig).clamp(0, 255) as u8)
        }
    }
}
