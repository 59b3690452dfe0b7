//! Headless capture: any technique, any size, any time, to PNG or EXR, with no window system.
//! Read-back and file encoding run on worker threads while the GPU renders the next frame.
use crate::error::{Error, Result};
use crate::frames::{FrameImage, FrameLoop, Readout, SLOTS_IN_PLACE};
use crate::technique::{Params, TechniqueInfo};
use crate::techniques::{find, registry};
use crate::util::lock;
use crate::vk::{readback, Context, FileFormat};
use ash::vk;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Condvar, Mutex};
use std::time::Instant;

/// Where files go.
#[derive(Clone, Debug)]
pub enum Output {
    /// One file (a single technique); with several frames, `stem-0001.ext`, ...
    File(PathBuf),
    /// A directory: `name.ext`, or `name-0001.ext` for sequences.
    Dir(PathBuf),
}

#[derive(Clone, Debug)]
pub struct CaptureOptions {
    pub extent: vk::Extent2D,
    /// Time of the first frame, seconds.
    pub time: f32,
    pub frames: u32,
    pub fps: f32,
    pub sets: Vec<(String, String)>,
    pub format: FileFormat,
    pub output: Output,
    /// Write `index.html` (a contact sheet) into the output directory.
    pub contact_sheet: bool,
    /// Bench figures the contact sheet shows beside each technique (`capture --bench FILE`).
    pub bench: Vec<crate::compare::BaseEntry>,
    /// How frames reach the host (`Auto`: in place on unified memory, else a copy).
    pub readout: Readout,
    /// Also write each frame's depth buffer (0..1, replicated into RGB) as `*-depth.exr`.
    pub depth: bool,
    /// Samples per pixel of the output pass (`--msaa`; 1 = off).
    pub samples: u32,
}

impl Default for CaptureOptions {
    fn default() -> Self {
        Self {
            extent: vk::Extent2D {
                width: 512,
                height: 512,
            },
            time: 0.0,
            frames: 1,
            fps: 60.0,
            sets: Vec::new(),
            format: FileFormat::Png,
            output: Output::Dir(PathBuf::from("captures")),
            contact_sheet: false,
            bench: Vec::new(),
            readout: Readout::Auto,
            depth: false,
            samples: 1,
        }
    }
}

/// What was captured of one technique.
#[derive(Clone, Debug)]
pub struct CaptureRecord {
    pub name: &'static str,
    pub section: &'static str,
    pub description: &'static str,
    pub files: Vec<PathBuf>,
    pub extent: vk::Extent2D,
    /// Median GPU time of a frame's own passes, ms.
    pub gpu_ms: f64,
    /// Median GPU time of the copy to the host, ms.
    pub readback_ms: f64,
    /// Wall time of the whole capture (set-up excluded), ms.
    pub wall_ms: f64,
    pub frames: u32,
    /// How the frames reached the host (never `Auto`).
    pub readout: Readout,
    /// The technique's report, written to `NAME.txt` beside the images.
    pub report: Option<String>,
}

/// Resolves technique names (`all` for every technique).
pub fn resolve(names: &[String], all: bool) -> Result<Vec<&'static TechniqueInfo>> {
    if all {
        return Ok(registry().iter().collect());
    }
    if names.is_empty() {
        return Err(Error::Parameter(
            "name at least one technique, or --all".into(),
        ));
    }
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            // Both would render into the same files.
            return Err(Error::Parameter(format!("technique '{n}' is named twice")));
        }
    }
    names.iter().map(|n| find(n)).collect()
}

/// The `--set`s that apply to `info`. With one technique every key must be known to it; with
/// several, each key must be known to at least one of them and applies to those.
pub fn params_for(
    info: &TechniqueInfo,
    sets: &[(String, String)],
    techniques: &[&TechniqueInfo],
) -> Result<Params> {
    if techniques.len() > 1 {
        for (k, _) in sets {
            if !techniques
                .iter()
                .any(|t| t.params.iter().any(|p| p.name == k))
            {
                return Err(Error::Parameter(format!(
                    "no technique named here has a parameter '{k}'"
                )));
            }
        }
        let mine: Vec<(String, String)> = sets
            .iter()
            .filter(|(k, _)| info.params.iter().any(|p| p.name == k))
            .cloned()
            .collect();
        Params::new(info, &mine)
    } else {
        Params::new(info, sets)
    }
}

/// The time of frame `f` (0-based) of a capture.
pub fn frame_time(opts: &CaptureOptions, f: u32) -> f32 {
    opts.time + f as f32 / opts.fps
}

fn frame_path(opts: &CaptureOptions, name: &str, frame: u32) -> PathBuf {
    let ext = opts.format.extension();
    let seq = opts.frames > 1;
    match &opts.output {
        Output::File(p) if !seq => p.clone(),
        Output::File(p) => {
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| name.into());
            let e = p
                .extension()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| ext.into());
            p.with_file_name(format!("{stem}-{frame:04}.{e}"))
        }
        Output::Dir(d) if !seq => d.join(format!("{name}.{ext}")),
        Output::Dir(d) => d.join(format!("{name}-{frame:04}.{ext}")),
    }
}

/// Encoder threads yield the CPU to the renderer: on a CPU rasterizer (lavapipe) they share
/// cores with it, and an encoder preempting one raster thread stalls the whole frame.
fn background_priority() {
    #[cfg(target_os = "linux")]
    {
        let param = libc::sched_param { sched_priority: 0 };
        // SAFETY: plain syscall on the calling thread (pid 0); failure leaves the priority.
        unsafe { libc::sched_setscheduler(0, libc::SCHED_IDLE, &param) };
    }
}

/// One encoder per core, and no more than the in-place loop lets the host hold frames.
/// Measured on lavapipe with 2 cores (torus-lit, 1080p): two encoders kept the cores 98-99 %
/// busy during the capture and finished 4-5 % sooner than four (94-95 % busy), and 12-20 %
/// sooner than one.
fn encoder_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(2)
        .clamp(1, SLOTS_IN_PLACE - 2)
}

/// Set (to the signal's number) by a SIGINT/SIGTERM handler: a capture stops submitting,
/// finishes and writes the frames in flight, and returns `Error::Interrupted`.
pub static STOP: std::sync::atomic::AtomicI32 = std::sync::atomic::AtomicI32::new(0);

/// `Error::Interrupted` ("interrupted: WHAT stopped") once [`STOP`] is set, else nothing.
pub fn stop_error(what: &str) -> Option<Error> {
    let signal = STOP.load(Ordering::SeqCst);
    (signal != 0).then(|| Error::Interrupted {
        signal,
        message: format!("interrupted: {what} stopped"),
    })
}

/// A frame to write: its pixels, its file, its frame number (1-based), its technique.
type Job = (FrameImage, PathBuf, u32, &'static str);

/// The first write error of a capture: where and what (later frames are not written).
struct WriteFailure {
    technique: &'static str,
    frame: u32,
    path: PathBuf,
    error: Error,
}

/// Frames sent to the encoders and not yet written.
#[derive(Default)]
struct Outstanding {
    count: Mutex<usize>,
    zero: Condvar,
}

impl Outstanding {
    fn add(&self) {
        *lock(&self.count) += 1;
    }
    fn done(&self) {
        let mut c = lock(&self.count);
        *c = c.saturating_sub(1);
        if *c == 0 {
            self.zero.notify_all();
        }
    }
    fn wait_zero(&self) {
        let mut c = lock(&self.count);
        while *c > 0 {
            c = self.zero.wait(c).unwrap_or_else(|e| e.into_inner());
        }
    }
}

fn encoder_loop(
    rx: &Mutex<mpsc::Receiver<Job>>,
    errors: &Mutex<Vec<WriteFailure>>,
    skipped: &Mutex<Vec<(&'static str, u32)>>,
    failed: &AtomicBool,
    outstanding: &Outstanding,
) {
    loop {
        let job = lock(rx).recv();
        let Ok((image, path, frame, technique)) = job else {
            break;
        };
        // After the first write error nothing more is written (no holes in a sequence).
        if failed.load(Ordering::SeqCst) {
            // Another encoder may have failed on a later frame: this one, earlier, is then
            // the first not written.
            lock(skipped).push((technique, frame));
            drop(image);
            outstanding.done();
            continue;
        }
        let t0 = Instant::now();
        let r = encode(image, &path);
        log::debug!(
            "encoded {} in {:.2} ms",
            path.display(),
            t0.elapsed().as_secs_f64() * 1e3
        );
        if let Err(error) = r {
            failed.store(true, Ordering::SeqCst);
            lock(errors).push(WriteFailure {
                technique,
                frame,
                path,
                error,
            });
        }
        outstanding.done();
    }
}

/// Writes one frame; in-place 8-bit frames are encoded straight from the output image.
fn encode(image: FrameImage, path: &Path) -> Result<()> {
    match image {
        FrameImage::Pixels(p) => readback::save(&p, path),
        FrameImage::InPlace(h) => {
            let e = h.extent();
            let (texels, pitch) = h.texels()?;
            let png = FileFormat::from_path(path) == Some(FileFormat::Png);
            let rgba8 = matches!(
                h.format(),
                vk::Format::R8G8B8A8_SRGB | vk::Format::R8G8B8A8_UNORM
            );
            if png && rgba8 && pitch == e.width as usize * 4 {
                let len = pitch * e.height as usize;
                readback::save_png_rgba8(&texels[..len], e.width, e.height, path)
            } else {
                readback::save(&h.to_pixels()?, path)
            }
        }
    }
}

/// The report beside the images: `dir/stem.png` → `dir/stem.txt`, and for a sequence
/// `dir/stem-0001.png` → `dir/stem.txt`.
fn report_path(first_image: &Path, sequence: bool) -> PathBuf {
    let stem = first_image
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = match stem.rsplit_once('-') {
        Some((base, n)) if sequence && n.len() == 4 && n.bytes().all(|b| b.is_ascii_digit()) => {
            base.to_string()
        }
        _ => stem,
    };
    first_image.with_file_name(format!("{stem}.txt"))
}

/// `dir/name.png` → `dir/name-depth.exr`.
fn depth_path(color: &Path) -> PathBuf {
    let stem = color
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    color.with_file_name(format!("{stem}-depth.exr"))
}

/// The checks of [`capture`]'s options that need no device: frames, times, `-o` with several
/// techniques and every technique's parameters.
pub fn check_options(techniques: &[&'static TechniqueInfo], opts: &CaptureOptions) -> Result<()> {
    if opts.frames == 0 {
        return Err(Error::Parameter("--frames must be at least 1".into()));
    }
    if !(opts.fps.is_finite() && opts.fps > 0.0) {
        return Err(Error::Parameter(format!(
            "--fps must be positive, got {}",
            opts.fps
        )));
    }
    if !opts.time.is_finite() {
        return Err(Error::Parameter("--time must be a finite number".into()));
    }
    // Every frame's time must be a number (a tiny --fps made t = inf).
    let last = frame_time(opts, opts.frames - 1);
    if !last.is_finite() || last.abs() > 1e9 {
        return Err(Error::Parameter(format!(
            "--fps {} with --frames {} puts the last frame at t = {last}: too far",
            opts.fps, opts.frames
        )));
    }
    if let Output::File(_) = opts.output {
        if techniques.len() > 1 {
            return Err(Error::Parameter(
                "-o names one file; use --out DIR for several techniques".into(),
            ));
        }
    }
    for t in techniques {
        params_for(t, &opts.sets, techniques)?;
    }
    Ok(())
}

/// Captures each technique; `progress(done, total, label)` is called after every frame.
pub fn capture(
    ctx: &Context,
    techniques: &[&'static TechniqueInfo],
    opts: &CaptureOptions,
    progress: &mut dyn FnMut(u64, u64, &str),
) -> Result<Vec<CaptureRecord>> {
    check_options(techniques, opts)?;
    // Validate every parameter before rendering anything.
    let params: Vec<Params> = techniques
        .iter()
        .map(|t| params_for(t, &opts.sets, techniques))
        .collect::<Result<_>>()?;
    let dir = match &opts.output {
        Output::Dir(d) => d.clone(),
        Output::File(p) => p.parent().map(Path::to_path_buf).unwrap_or_default(),
    };
    if !dir.as_os_str().is_empty() {
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    }
    let total = techniques.len() as u64 * opts.frames as u64;
    let mut done = 0u64;
    let errors: Mutex<Vec<WriteFailure>> = Mutex::new(Vec::new());
    let skipped: Mutex<Vec<(&'static str, u32)>> = Mutex::new(Vec::new());
    let failed = AtomicBool::new(false);
    let outstanding = Outstanding::default();
    let workers = encoder_threads();
    let mut records = Vec::new();
    // Bounded: rendering may run at most a few frames ahead of encoding.
    let (tx, rx) = mpsc::sync_channel::<Job>(workers * 2);
    let rx = Mutex::new(rx);
    let result = std::thread::scope(|scope| -> Result<()> {
        for i in 0..workers {
            let rx = &rx;
            let errors = &errors;
            let skipped = &skipped;
            let failed = &failed;
            let outstanding = &outstanding;
            std::thread::Builder::new()
                .name(format!("ashlar-encode{i}"))
                .spawn_scoped(scope, move || {
                    background_priority();
                    encoder_loop(rx, errors, skipped, failed, outstanding)
                })
                .map_err(|e| Error::Pipeline(format!("cannot start an encoder thread: {e}")))?;
        }
        let result = (|| {
            for (info, params) in techniques.iter().zip(&params) {
                let mut fl = FrameLoop::new_msaa(
                    ctx,
                    info,
                    params,
                    opts.extent,
                    opts.format.color_format(),
                    opts.readout,
                    opts.depth,
                    opts.samples,
                )?;
                if let (true, crate::technique::Msaa::No(why)) = (opts.samples > 1, info.msaa) {
                    log::warn!(
                        "{}: --msaa {} does not apply: {why}",
                        info.name,
                        opts.samples
                    );
                }
                if opts.depth && !fl.has_depth() && techniques.len() == 1 {
                    return Err(Error::Parameter(format!(
                        "'{}' has no depth buffer to write (--depth)",
                        info.name
                    )));
                }
                let readout = fl.readout();
                let start = Instant::now();
                let mut gpu = Vec::new();
                let mut readback = Vec::new();
                let mut files = Vec::new();
                let mut handle = |r: crate::frames::FrameResult| -> Result<()> {
                    // The first write error stops the run (reported below).
                    if failed.load(Ordering::SeqCst) {
                        return Err(Error::Pipeline("stopped after a write error".into()));
                    }
                    // Render time: the technique's passes, not the copy to the host.
                    gpu.push(
                        r.passes
                            .iter()
                            .filter(|p| p.name != "readback")
                            .map(|p| p.gpu_ns)
                            .sum::<f64>()
                            / 1e6,
                    );
                    readback.push(
                        r.passes
                            .iter()
                            .filter(|p| p.name == "readback")
                            .map(|p| p.gpu_ns)
                            .sum::<f64>()
                            / 1e6,
                    );
                    let path = frame_path(opts, info.name, r.index as u32 + 1);
                    log::debug!(
                        "frame {} harvested at {:.2} ms",
                        r.index,
                        start.elapsed().as_secs_f64() * 1e3
                    );
                    files.push(path.clone());
                    if let Some(depth) = r.depth {
                        let p = depth_path(&path);
                        files.push(p.clone());
                        outstanding.add();
                        tx.send((FrameImage::Pixels(depth), p, r.index as u32 + 1, info.name))
                            .map_err(|_| Error::Pipeline("encoder threads stopped".into()))?;
                    }
                    if let Some(image) = r.image {
                        outstanding.add();
                        tx.send((image, path, r.index as u32 + 1, info.name))
                            .map_err(|_| Error::Pipeline("encoder threads stopped".into()))?;
                    }
                    done += 1;
                    progress(done, total, info.name);
                    Ok(())
                };
                let mut submitted = 0;
                for f in 0..opts.frames {
                    if STOP.load(Ordering::SeqCst) != 0 {
                        break;
                    }
                    let t = frame_time(opts, f);
                    submitted += 1;
                    if let Some(r) = fl.submit(t)? {
                        handle(r)?;
                    }
                }
                for r in fl.finish()? {
                    handle(r)?;
                }
                let signal = STOP.load(Ordering::SeqCst);
                if signal != 0 {
                    // Every submitted frame is written (or being written) whole.
                    outstanding.wait_zero();
                    let dir = files
                        .first()
                        .and_then(|p| p.parent())
                        .map(|p| p.display().to_string())
                        .unwrap_or_else(|| ".".into());
                    return Err(Error::Interrupted {
                        signal,
                        message: format!(
                            "interrupted: wrote frames 1-{submitted} of {} of '{}' to {dir}",
                            opts.frames, info.name
                        ),
                    });
                }
                let report = fl.report();
                let results = fl.results();
                drop(fl);
                if let (Some(text), Some(first)) = (&report, files.first()) {
                    let path = report_path(first, opts.frames > 1);
                    crate::files::write_bytes_atomic(&path, text.as_bytes())?;
                    files.push(path);
                }
                // A kernel's results, as data: NAME.json beside NAME.txt.
                if let (Some(value), Some(first)) = (&results, files.first()) {
                    let path = report_path(first, opts.frames > 1).with_extension("json");
                    let doc = serde_json::json!({
                        "technique": info.name,
                        "section": info.section,
                        "results": value,
                    });
                    let text = serde_json::to_string_pretty(&doc).map_err(|e| {
                        Error::Parameter(format!("{}: results are not JSON: {e}", info.name))
                    })?;
                    crate::files::write_bytes_atomic(&path, text.as_bytes())?;
                    files.push(path);
                }
                // The wall time includes writing this technique's files.
                outstanding.wait_zero();
                gpu.sort_by(f64::total_cmp);
                readback.sort_by(f64::total_cmp);
                records.push(CaptureRecord {
                    name: info.name,
                    section: info.section,
                    description: info.description,
                    files,
                    extent: opts.extent,
                    gpu_ms: gpu.get(gpu.len() / 2).copied().unwrap_or(0.0),
                    readback_ms: readback.get(readback.len() / 2).copied().unwrap_or(0.0),
                    wall_ms: start.elapsed().as_secs_f64() * 1e3,
                    frames: opts.frames,
                    readout,
                    report,
                });
                if let Err(Error::Validation {
                    count, messages, ..
                }) = ctx.check_validation_if_enabled()
                {
                    // Frames the validation layer objected to are not a capture: none of this
                    // technique's files stay (the techniques before it were clean).
                    let removed = records.pop().map(|r| r.files).unwrap_or_default();
                    for f in &removed {
                        let _ = std::fs::remove_file(f);
                    }
                    return Err(Error::Validation {
                        count,
                        note: format!(
                            " in '{}'; its {} file(s) were removed",
                            info.name,
                            removed.len()
                        ),
                        messages,
                    });
                }
            }
            Ok(())
        })();
        drop(tx);
        result
    });
    outstanding.wait_zero();
    let mut failures: Vec<WriteFailure> = lock(&errors).drain(..).collect();
    if !failures.is_empty() {
        failures.sort_by_key(|f| f.frame);
        let first = failures.remove(0);
        // The first frame not written: the failed one, or an earlier one an encoder skipped
        // because another had failed on a later frame meanwhile.
        let cut = lock(&skipped)
            .iter()
            .filter(|(t, _)| *t == first.technique)
            .map(|(_, f)| *f)
            .chain([first.frame])
            .min()
            .unwrap_or(first.frame);
        // Frames from there on that another encoder finished are removed: what is left is
        // frames 1..k-1, whole, with no hole.
        for f in cut..=opts.frames {
            let p = frame_path(opts, first.technique, f);
            if p != first.path {
                let _ = std::fs::remove_file(depth_path(&p));
                let _ = std::fs::remove_file(&p);
            }
        }
        let written = cut - 1;
        // The cause without its own copy of the path.
        let cause = match &first.error {
            Error::Io { source, .. } => source.to_string(),
            Error::Image { message, .. } => message.clone(),
            e => e.to_string(),
        };
        return Err(Error::Io {
            path: first.path.clone(),
            source: std::io::Error::other(format!(
                "{cause}; frames 1-{written} of {} were written{}",
                opts.frames,
                if written == 0 {
                    " (none)".to_string()
                } else {
                    String::new()
                }
            )),
        });
    }
    result?;
    if opts.contact_sheet {
        write_contact_sheet(&dir, &records, ctx, &opts.bench)?;
    }
    ctx.save_pipeline_cache();
    Ok(records)
}

/// One technique's bench figures for the contact sheet.
fn bench_figures(b: &crate::compare::BaseEntry) -> String {
    let ms = |v: Option<f64>| v.map_or("?".to_string(), |v| format!("{v:.3} ms"));
    let mut s = format!(
        "<span class=\"b\"><br>bench {}×{}: GPU {} (p95 {}) · CPU record {} · {} frames/s",
        b.width,
        b.height,
        ms(b.gpu_median_ms),
        ms(b.gpu_p95_ms),
        ms(b.cpu_record_ms),
        b.fps.map_or("?".to_string(), |f| format!("{f:.1}"))
    );
    if !b.passes.is_empty() {
        let passes: Vec<String> = b
            .passes
            .iter()
            .map(|(n, v)| format!("{} {v:.3} ms", html_escape(n)))
            .collect();
        s += &format!("<br>passes: {}", passes.join(", "));
    }
    s + "</span>"
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `index.html`: every capture with its name, book section, size and render time.
/// With `bench` (a bench JSON's entries), each technique's figures from it too.
pub fn write_contact_sheet(
    dir: &Path,
    records: &[CaptureRecord],
    ctx: &Context,
    bench: &[crate::compare::BaseEntry],
) -> Result<()> {
    let mut html = String::from(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>ashlar gallery</title>\n<style>\
body{font-family:sans-serif;background:#222;color:#eee}figure{display:inline-block;margin:8px;vertical-align:top;width:272px}\
img{width:256px;height:auto;border:1px solid #555;background:#000}figcaption{font-size:13px}.s{color:#9cf}.d{color:#aaa}.b{font-size:12px;color:#fc9}\
</style></head><body>\n",
    );
    html.push_str(&format!(
        "<h1>ashlar gallery</h1>\n<p>{} technique(s) on {}</p>\n",
        records.len(),
        html_escape(&ctx.device_name())
    ));
    for r in records {
        let file = r
            .files
            .first()
            .and_then(|f| f.strip_prefix(dir).ok().or(f.file_name().map(Path::new)))
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_default();
        let img = if file.ends_with(".png") {
            format!(
                "<img src=\"{}\" alt=\"{}\">",
                html_escape(&file),
                html_escape(r.name)
            )
        } else {
            format!(
                "<a href=\"{}\">{}</a>",
                html_escape(&file),
                html_escape(&file)
            )
        };
        html.push_str(&format!(
            "<figure>{img}<figcaption><b>{}</b> <span class=\"s\">§{}</span><br>{}×{} · GPU {:.2} ms/frame · {} frame(s) in {:.0} ms<br><span class=\"d\">{}</span>{}</figcaption></figure>\n",
            html_escape(r.name),
            html_escape(r.section),
            r.extent.width,
            r.extent.height,
            r.gpu_ms,
            r.frames,
            r.wall_ms,
            html_escape(r.description),
            bench
                .iter()
                .find(|b| b.name == r.name)
                .map(bench_figures)
                .unwrap_or_default()
        ));
        if let Some(text) = &r.report {
            html.push_str(&format!("<pre>{}</pre>\n", html_escape(text)));
        }
    }
    html.push_str("</body></html>\n");
    let path = dir.join("index.html");
    crate::files::write_bytes_atomic(&path, html.as_bytes())
}
