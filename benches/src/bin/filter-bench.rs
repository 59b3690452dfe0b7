//! Chapter 15's filters at 3840×2160 (or `--size`): the GPU chain on the fragment path and on
//! the compute path (median GPU time of the stages' timestamps, readback excluded), ashlar's
//! CPU reference (f32, rows in parallel with rayon on every core), and, for blur, Sobel,
//! box and bilateral, the `imageproc` crate on the same cores (single-threaded as it ships, and
//! split into one strip a core with the filter's halo). Runs alternate GPU and CPU so both see
//! the same machine. Usage:
//!   cargo run -p benches --bin filter-bench -- [--size WxH] [--repeat N] [--filters a,b]
use renderer::compute::KernelRunner;
use renderer::imgproc::{cpu_chain, parse_chain, test_picture, FloatImage, FILTERS};
use renderer::techniques::ch15::{FilterJob, FilterPath};
use renderer::vk::{Context, ContextOptions};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The picture as 8-bit grey (l = 0.3 r + 0.59 g + 0.11 b) and 8-bit RGBA, for imageproc.
fn grey8(img: &FloatImage) -> image::GrayImage {
    let px = img
        .pixels
        .iter()
        .map(|p| renderer::imgproc::to_u8(renderer::imgproc::grey(*p)))
        .collect();
    image::GrayImage::from_raw(img.width, img.height, px).expect("grey picture")
}

/// `f` on `threads` horizontal strips of `img` run in parallel, each with `halo` rows more on
/// each side (what a tiled library call on every core costs; the strips are not stitched).
fn strips<P: image::Pixel + Send + Sync + 'static, Q>(
    img: &image::ImageBuffer<P, Vec<P::Subpixel>>,
    threads: u32,
    halo: u32,
    f: impl Fn(&image::ImageBuffer<P, Vec<P::Subpixel>>) -> Q + Sync,
) where
    P::Subpixel: Send + Sync + 'static,
{
    if threads <= 1 {
        drop(std::hint::black_box(f(img)));
        return;
    }
    let h = img.height();
    let step = h.div_ceil(threads);
    std::thread::scope(|s| {
        for t in 0..threads {
            let y0 = (t * step).saturating_sub(halo);
            let y1 = ((t + 1) * step + halo).min(h);
            let part = image::imageops::crop_imm(img, 0, y0, img.width(), y1 - y0).to_image();
            let f = &f;
            s.spawn(move || drop(std::hint::black_box(f(&part))));
        }
    });
}

fn time_ms(f: impl FnOnce()) -> f64 {
    let t = Instant::now();
    f();
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let (w, h) = arg("--size")
        .and_then(|s| {
            let (a, b) = s.split_once('x')?;
            Some((a.parse().ok()?, b.parse().ok()?))
        })
        .unwrap_or((3840u32, 2160u32));
    let repeat: usize = arg("--repeat")
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
        .max(1);
    let names: Vec<String> = arg("--filters")
        .map(|s| s.split(',').map(str::to_string).collect())
        .unwrap_or_else(|| FILTERS.iter().map(|f| f.name.to_string()).collect());
    let ctx = Context::new(&ContextOptions::default()).expect("a Vulkan device");
    let threads = rayon::current_num_threads() as u32;
    let src = test_picture(w, h).expect("test picture");
    let grey = grey8(&src);
    let rgba8 = image::RgbaImage::from_raw(w, h, src.to_rgba8()).expect("rgba picture");
    let mp = f64::from(w) * f64::from(h) / 1e6;
    println!(
        "{w}x{h} ({mp:.1} MP) on {}; CPU: {threads} rayon threads; medians of {repeat} alternating runs; MP/s = megapixels a second",
        ctx.device_name()
    );
    println!(
        "{:<22} {:>10} {:>8} {:>10} {:>8} {:>10} {:>8}  {:<34} {:>10} {:>10} {:>8}",
        "filter",
        "frag ms",
        "MP/s",
        "comp ms",
        "MP/s",
        "cpu-ref ms",
        "MP/s",
        "imageproc peer",
        "1 thread",
        "strips",
        "best GPU/peer"
    );
    for name in &names {
        let chain = match parse_chain(name, &[]) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(2);
            }
        };
        let mut jobs: Vec<(FilterJob, KernelRunner)> = [FilterPath::Fragment, FilterPath::Compute]
            .into_iter()
            .map(|p| {
                let job = FilterJob::new(&ctx, name, &chain, &src, p, 0.0).expect("filter job");
                let runner = KernelRunner::new(&ctx, name).expect("runner");
                (job, runner)
            })
            .collect();
        // Warm-up: pipelines compiled, memory touched.
        for (job, runner) in jobs.iter_mut() {
            runner.run(job).expect("warm-up run");
        }
        // The imageproc peer: its name and the call on a number of strips (each with the
        // filter's halo).
        type Peer = Box<dyn Fn(u32)>;
        let peer: Option<(&str, Peer)> = match name.as_str() {
            "gaussian" => {
                let img = rgba8.clone();
                Some((
                    "gaussian_blur_f32 σ 3 (RGBA8)",
                    Box::new(move |t| {
                        strips(&img, t, 12, |i| {
                            imageproc::filter::gaussian_blur_f32(i, 3.0)
                        })
                    }),
                ))
            }
            "sobel" => {
                let g = grey.clone();
                Some((
                    "sobel_gradients (grey8 → u16)",
                    Box::new(move |t| strips(&g, t, 1, imageproc::gradients::sobel_gradients)),
                ))
            }
            "box" => {
                let g = grey.clone();
                Some((
                    "box_filter 1,1 (grey8)",
                    Box::new(move |t| strips(&g, t, 1, |i| imageproc::filter::box_filter(i, 1, 1))),
                ))
            }
            "bilateral" => {
                let g = grey.clone();
                Some((
                    "bilateral_filter 7, σc 25.5, σs 2 (grey8)",
                    Box::new(move |t| {
                        strips(&g, t, 3, |i| {
                            imageproc::filter::bilateral_filter(i, 7, 25.5, 2.0)
                        })
                    }),
                ))
            }
            _ => None,
        };
        let (mut frag, mut comp, mut cpu, mut p1, mut pn) =
            (vec![], vec![], vec![], vec![], vec![]);
        for _ in 0..repeat {
            for (k, (job, runner)) in jobs.iter_mut().enumerate() {
                let passes = runner.run(job).expect("run");
                let ms: f64 = passes
                    .iter()
                    .filter(|p| p.name != "readback")
                    .map(|p| p.gpu_ns / 1e6)
                    .sum();
                if k == 0 {
                    frag.push(ms)
                } else {
                    comp.push(ms)
                }
            }
            cpu.push(time_ms(|| {
                drop(std::hint::black_box(cpu_chain(&chain, &src, 0.0)))
            }));
            if let Some((_, p)) = &peer {
                p1.push(time_ms(|| p(1)));
                pn.push(time_ms(|| p(threads)));
            }
        }
        let (f, c, r) = (median(frag), median(comp), median(cpu));
        let rate = |ms: f64| mp / (ms / 1e3);
        let peer_cols = if let Some((peer_name, _)) = &peer {
            let (a, b) = (median(p1), median(pn));
            let best_peer = a.min(b);
            format!(
                "{peer_name:<34} {a:>10.1} {b:>10.1} {:>8.2}",
                best_peer / f.min(c)
            )
        } else {
            format!("{:<34} {:>10} {:>10} {:>8}", "-", "-", "-", "-")
        };
        println!(
            "{name:<22} {f:>10.1} {:>8.1} {c:>10.1} {:>8.1} {r:>10.1} {:>8.1}  {peer_cols}",
            rate(f),
            rate(c),
            rate(r)
        );
    }
}
