//! Shared helpers of the GPU integration tests: a validated context, rendering one frame, and
//! the golden-image harness.
use renderer::frames::{render_once, Readout};
use renderer::technique::Params;
use renderer::techniques::find;
use renderer::vk::{vk, AllocatorKind, Context, ContextOptions, FileFormat, Pixels};
use std::path::PathBuf;

/// A context with the Khronos validation layer and synchronization validation on.
pub fn context(allocator: AllocatorKind) -> Context {
    Context::new(&ContextOptions {
        validation: true,
        allocator,
        no_pipeline_cache_file: true,
        ..Default::default()
    })
    .unwrap_or_else(|e| panic!("cannot create a validated Vulkan context: {e}"))
}

/// Renders one frame of `name` (readout chosen by the device) and fails the test on any
/// validation message.
pub fn render(
    ctx: &Context,
    name: &str,
    sets: &[(&str, &str)],
    size: u32,
    format: FileFormat,
    time: f32,
) -> Pixels {
    render_with(ctx, name, sets, size, format, time, Readout::Auto)
}

/// [`render`] with an explicit readout.
pub fn render_with(
    ctx: &Context,
    name: &str,
    sets: &[(&str, &str)],
    size: u32,
    format: FileFormat,
    time: f32,
    readout: Readout,
) -> Pixels {
    let info = find(name).unwrap_or_else(|e| panic!("{e}"));
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let params = Params::new(info, &sets).unwrap_or_else(|e| panic!("{e}"));
    let extent = vk::Extent2D {
        width: size,
        height: size,
    };
    let px = render_once(
        ctx,
        info,
        &params,
        extent,
        format.color_format(),
        time,
        readout,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_clean(ctx);
    px
}

/// Fails with the messages if the validation layer said anything.
pub fn assert_clean(ctx: &Context) {
    let m = ctx.take_validation_messages();
    assert!(
        m.is_empty(),
        "{} validation message(s):\n{}",
        m.len(),
        m.join("\n")
    );
}

pub fn rgba8(p: Pixels) -> image::RgbaImage {
    match p {
        Pixels::Rgba8(i) => i,
        other => panic!(
            "expected 8-bit pixels, got {:?}",
            std::mem::discriminant(&other)
        ),
    }
}

pub fn rgba32f(p: Pixels) -> image::Rgba32FImage {
    match p {
        Pixels::Rgba32F(i) => i,
        other => panic!(
            "expected float pixels, got {:?}",
            std::mem::discriminant(&other)
        ),
    }
}

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A pixel differs when any channel differs by more than this (of 255): covers rounding and
/// filtering differences between drivers and LLVM versions.
pub const GOLDEN_CHANNEL_TOLERANCE: u8 = 8;
/// A golden matches when at most this fraction of pixels differ (edge pixels may move by
/// sub-pixel snapping on another driver).
pub const GOLDEN_OUTLIER_FRACTION: f64 = 0.005;

/// Goldens held to fewer outliers: the teapot's lid gap (`curves::teapot`, welded by its seam
/// patches) reopened moves 96 pixels of `teapot` and `teapot-gpu` (0.15 %) and 69 of `ambient-cube` (0.11 %) at
/// 256×256, under the 0.5 % every golden allows; 0.05 % catches it.
pub const STRICT_GOLDENS: &[(&str, f64)] = &[
    ("teapot", 0.0005),
    ("teapot-gpu", 0.0005),
    ("ambient-cube", 0.0005),
];

/// The outlier fraction `name`'s golden may have.
pub fn outlier_limit(name: &str) -> f64 {
    STRICT_GOLDENS
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(GOLDEN_OUTLIER_FRACTION, |(_, f)| *f)
}

/// Compares `actual` with `tests/golden/<name>.png`. `ASHLAR_BLESS=1` rewrites the golden.
/// On a mismatch the actual and a difference image are written under `target/golden-failures/`.
pub fn assert_golden(name: &str, actual: &image::RgbaImage) {
    let golden_path = workspace().join("tests/golden").join(format!("{name}.png"));
    if std::env::var_os("ASHLAR_BLESS").is_some_and(|v| v == "1") {
        actual
            .save(&golden_path)
            .unwrap_or_else(|e| panic!("{}: {e}", golden_path.display()));
        return;
    }
    let golden = image::open(&golden_path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (render it with ASHLAR_BLESS=1, then look at it)",
                golden_path.display()
            )
        })
        .to_rgba8();
    assert_eq!(
        golden.dimensions(),
        actual.dimensions(),
        "{name}: golden size differs"
    );
    if let Err(e) = compare_within(&golden, actual, outlier_limit(name)) {
        let dir = workspace().join("target/golden-failures");
        let _ = std::fs::create_dir_all(&dir);
        let a = dir.join(format!("{name}.actual.png"));
        let d = dir.join(format!("{name}.diff.png"));
        let _ = actual.save(&a);
        let _ = e.diff.save(&d);
        panic!(
            "{name}: {}; actual: {}, difference: {}",
            e.message,
            a.display(),
            d.display()
        );
    }
}

/// Why two images do not match, and where (magenta: the pixels off by more than the tolerance).
pub struct Mismatch {
    pub message: String,
    pub diff: image::RgbaImage,
}

/// `actual` against `expected` with the golden tolerance: at most [`GOLDEN_OUTLIER_FRACTION`]
/// of the pixels may differ by more than [`GOLDEN_CHANNEL_TOLERANCE`] in a channel.
pub fn compare(expected: &image::RgbaImage, actual: &image::RgbaImage) -> Result<(), Mismatch> {
    compare_within(expected, actual, GOLDEN_OUTLIER_FRACTION)
}

/// [`compare`] with another outlier fraction.
pub fn compare_within(
    expected: &image::RgbaImage,
    actual: &image::RgbaImage,
    limit: f64,
) -> Result<(), Mismatch> {
    if expected.dimensions() != actual.dimensions() {
        return Err(Mismatch {
            message: format!(
                "sizes differ: expected {:?}, got {:?}",
                expected.dimensions(),
                actual.dimensions()
            ),
            diff: image::RgbaImage::new(1, 1),
        });
    }
    let mut diff = image::RgbaImage::new(actual.width(), actual.height());
    let mut outliers = 0usize;
    let mut worst = 0u8;
    for (x, y, a) in actual.enumerate_pixels() {
        let g = expected.get_pixel(x, y);
        let d = (0..4).map(|c| a[c].abs_diff(g[c])).max().unwrap_or(0);
        worst = worst.max(d);
        if d > GOLDEN_CHANNEL_TOLERANCE {
            outliers += 1;
            diff.put_pixel(x, y, image::Rgba([255, 0, 255, 255]));
        } else {
            let l = (a[0] as u16 + a[1] as u16 + a[2] as u16) / 12;
            diff.put_pixel(x, y, image::Rgba([l as u8, l as u8, l as u8, 255]));
        }
    }
    let fraction = outliers as f64 / (actual.width() * actual.height()) as f64;
    if fraction > limit {
        return Err(Mismatch {
            message: format!(
                "{outliers} pixels ({:.3}%) differ by more than {GOLDEN_CHANNEL_TOLERANCE}/255 (limit {:.3}%, worst {worst})",
                fraction * 100.0,
                limit * 100.0,
            ),
            diff,
        });
    }
    Ok(())
}

/// A frame loop over `name` at `n`×`n` (PNG colour format) that also reads depth back.
pub fn depth_loop(ctx: &Context, name: &str, n: u32) -> renderer::frames::FrameLoop {
    let info = find(name).unwrap_or_else(|e| panic!("{e}"));
    let params = Params::new(info, &[]).unwrap_or_else(|e| panic!("{e}"));
    let extent = vk::Extent2D {
        width: n,
        height: n,
    };
    let fl = renderer::frames::FrameLoop::new(
        ctx,
        info,
        &params,
        extent,
        FileFormat::Png.color_format(),
        Readout::Auto,
        true,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(fl.has_depth(), "{name} has no depth buffer");
    fl
}

/// Renders `frames` frames of `name` (t = i/60) with `samples` per pixel (`--msaa`) and returns
/// the last one; fails on any validation message.
pub fn render_msaa(
    ctx: &Context,
    name: &str,
    size: u32,
    format: FileFormat,
    samples: u32,
    frames: u32,
) -> Pixels {
    let info = find(name).unwrap_or_else(|e| panic!("{e}"));
    let params = Params::new(info, &[]).unwrap_or_else(|e| panic!("{e}"));
    let extent = vk::Extent2D {
        width: size,
        height: size,
    };
    let mut fl = renderer::frames::FrameLoop::new_msaa(
        ctx,
        info,
        &params,
        extent,
        format.color_format(),
        Readout::Auto,
        false,
        samples,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut last = None;
    for i in 0..frames {
        if let Some(r) = fl
            .submit(i as f32 / 60.0)
            .unwrap_or_else(|e| panic!("{name}: {e}"))
        {
            last = Some(r);
        }
    }
    let last = fl
        .finish()
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .pop()
        .or(last)
        .and_then(|r| r.image)
        .unwrap_or_else(|| panic!("{name}: no frame came back"));
    let px = last.into_pixels().unwrap_or_else(|e| panic!("{name}: {e}"));
    drop(fl);
    assert_clean(ctx);
    px
}

/// A frame loop over `name` with `sets` at `n`×`n` (PNG colour format), reading depth back
/// when `depth` is set.
pub fn frame_loop_with(
    ctx: &Context,
    name: &str,
    sets: &[(&str, &str)],
    n: u32,
    depth: bool,
) -> renderer::frames::FrameLoop {
    let info = find(name).unwrap_or_else(|e| panic!("{e}"));
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let params = Params::new(info, &sets).unwrap_or_else(|e| panic!("{e}"));
    renderer::frames::FrameLoop::new(
        ctx,
        info,
        &params,
        vk::Extent2D {
            width: n,
            height: n,
        },
        FileFormat::Png.color_format(),
        Readout::Auto,
        depth,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"))
}
