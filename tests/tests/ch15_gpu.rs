//! Chapter 15 on the device, validation on: every filter's fragment pass and compute twin
//! against the CPU reference (renderer::imgproc) within 1e-4 in float and 1/255 in 8-bit, on a
//! picture whose size is no multiple of the 16×16 workgroups; chains; the techniques' output.
use renderer::compute::KernelRunner;
use renderer::imgproc::{cpu_chain, parse_chain, test_picture, Filter, FloatImage, FILTERS};
use renderer::techniques::ch15::{filter_picture, run_chain, FilterJob, FilterPath};
use renderer::vk::{AllocatorKind, Context, FileFormat};
use tests::{assert_clean, context, render, rgba8};

/// Worst |a − b| / max(1, |b|) over every channel, and the worst 8-bit difference.
fn compare(a: &FloatImage, b: &FloatImage) -> (f32, u8) {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let mut worst = 0.0f32;
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        for k in 0..4 {
            worst = worst.max((p[k] - q[k]).abs() / q[k].abs().max(1.0));
        }
    }
    let bytes = a
        .to_rgba8()
        .iter()
        .zip(b.to_rgba8())
        .map(|(x, y)| x.abs_diff(y))
        .max()
        .unwrap_or(0);
    (worst, bytes)
}

fn check(ctx: &Context, chain: &[Filter], src: &FloatImage, time: f32, what: &str) {
    let cpu = cpu_chain(chain, src, time).unwrap();
    for path in [FilterPath::Fragment, FilterPath::Compute] {
        let (gpu, passes) =
            run_chain(ctx, chain, src, path, time).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_clean(ctx);
        let (worst, bytes) = compare(&gpu, &cpu);
        assert!(
            worst <= 1e-4 && bytes <= 1,
            "{what} on the {path:?} path: {worst:e} relative, {bytes}/255 in 8-bit"
        );
        // One pass a stage, then the readback.
        let stages: usize = chain.iter().map(|f| f.stages(1, 1, 0.0).len()).sum();
        assert_eq!(passes.len(), stages + 1, "{what}: {passes:?}");
    }
}

#[test]
fn every_filter_on_both_paths_matches_the_cpu_reference() {
    let ctx = context(AllocatorKind::Gpu);
    let src = test_picture(61, 47).unwrap();
    for info in FILTERS {
        let chain = parse_chain(info.name, &[]).unwrap();
        check(&ctx, &chain, &src, 0.0, info.name);
    }
}

#[test]
fn filter_parameters_reach_the_shaders() {
    let ctx = context(AllocatorKind::Gpu);
    let src = test_picture(37, 29).unwrap();
    let s = |k: &str, v: &str| (k.to_string(), v.to_string());
    let cases: Vec<(&str, Vec<(String, String)>)> = vec![
        ("sobel", vec![s("output", "x")]),
        ("prewitt", vec![s("output", "abs-y")]),
        ("central-diff", vec![s("output", "y")]),
        ("laplacian", vec![s("output", "signed")]),
        ("laplacian8", vec![s("output", "bias")]),
        ("box", vec![s("radius", "3")]),
        (
            "gaussian",
            vec![s("radius", "4"), s("sigma", "1.5"), s("passes", "2d")],
        ),
        ("gaussian", vec![s("radius", "20"), s("sigma", "6")]),
        (
            "selective-saturation",
            vec![s("eps", "0.1"), s("c1", "2"), s("c2", "0")],
        ),
        (
            "bilateral",
            vec![s("radius", "1"), s("k1", "1"), s("k2", "5")],
        ),
        ("bilateral-book", vec![s("k1", "0.5"), s("k2", "200")]),
        // Shudder, flicker and map offsets all non-zero.
        ("old-film", vec![s("time", "1.2345")]),
    ];
    for (name, sets) in &cases {
        let chain = parse_chain(name, sets).unwrap();
        check(&ctx, &chain, &src, 0.0, &format!("{name} {sets:?}"));
    }
    // A technique's frame time is added to old film's own.
    let chain = parse_chain("old-film", &[]).unwrap();
    check(&ctx, &chain, &src, 7.5, "old-film at frame time 7.5");
}

#[test]
fn a_chain_runs_again_and_again() {
    // The benchmark's case: the result read back, then every stage rewritten, on both paths
    // (the fragment path's render pass must find its targets sampled-readable again).
    let ctx = context(AllocatorKind::Gpu);
    let src = test_picture(40, 24).unwrap();
    let filters = parse_chain("gaussian,sobel", &[]).unwrap();
    let cpu = cpu_chain(&filters, &src, 0.0).unwrap();
    for path in [FilterPath::Fragment, FilterPath::Compute] {
        let mut job = FilterJob::new(&ctx, "again", &filters, &src, path, 0.0).unwrap();
        let mut runner = KernelRunner::new(&ctx, "again").unwrap();
        for _ in 0..3 {
            runner.run(&mut job).unwrap();
            let (worst, _) = compare(&job.result().unwrap(), &cpu);
            assert!(worst <= 1e-4, "{path:?}: {worst:e}");
        }
        assert_clean(&ctx);
    }
}

#[test]
fn chains_run_on_the_gpu_without_round_trips() {
    let ctx = context(AllocatorKind::Gpu);
    let src = test_picture(50, 33).unwrap();
    for chain in [
        "gaussian,sobel",
        "sepia,sharpen,emboss",
        "bilateral,box,laplacian",
    ] {
        let filters = parse_chain(chain, &[]).unwrap();
        check(&ctx, &filters, &src, 0.0, chain);
    }
    // One pixel: every tap clamps to it.
    let one = FloatImage::from_pixels(1, 1, vec![[0.3, 0.6, 0.9, 1.0]]).unwrap();
    check(
        &ctx,
        &parse_chain("gaussian,sobel,sharpen", &[]).unwrap(),
        &one,
        0.0,
        "1x1",
    );
}

#[test]
fn filter_techniques_show_the_cpu_result_in_the_output() {
    let ctx = context(AllocatorKind::Gpu);
    let size = 64;
    let src = test_picture(size, size).unwrap();
    for (name, path) in [
        ("sobel", "fragment"),
        ("gaussian", "compute"),
        ("sepia", "compute"),
    ] {
        let want = cpu_chain(&parse_chain(name, &[]).unwrap(), &src, 0.0)
            .unwrap()
            .to_rgba8();
        let got = rgba8(render(
            &ctx,
            &format!("filter-{name}"),
            &[("path", path)],
            size,
            FileFormat::Png,
            0.0,
        ));
        // The sRGB output stores the filter's value through decode-then-encode: ±1.
        let worst = got
            .as_raw()
            .iter()
            .zip(&want)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap_or(0);
        assert!(worst <= 1, "filter-{name} ({path}): {worst}/255");
    }
}

#[test]
fn pictures_larger_than_a_tile_are_filtered_in_tiles_exactly() {
    let ctx = context(AllocatorKind::Gpu);
    let src = test_picture(83, 57).unwrap();
    // Reach 7 + 1 = 8: 32-pixel tiles have 16-pixel cores, so 6 × 4 tiles with halos.
    for (chain, tile) in [("gaussian,sobel", 32), ("bilateral,sharpen", 20)] {
        let filters = parse_chain(chain, &[]).unwrap();
        let cpu = cpu_chain(&filters, &src, 0.0).unwrap();
        for path in [FilterPath::Fragment, FilterPath::Compute] {
            let gpu = filter_picture(&ctx, &filters, &src, path, 0.0, tile).unwrap();
            assert_clean(&ctx);
            let (worst, bytes) = compare(&gpu, &cpu);
            assert!(
                worst <= 1e-4 && bytes <= 1,
                "{chain} in {tile}-pixel tiles ({path:?}): {worst:e}"
            );
        }
    }
    // Old film moves the whole picture: refused, not tiled wrongly.
    let e = filter_picture(
        &ctx,
        &parse_chain("old-film", &[]).unwrap(),
        &src,
        FilterPath::Fragment,
        0.0,
        32,
    )
    .unwrap_err();
    assert!(e.to_string().contains("cannot be tiled"), "{e}");
}

#[test]
fn aliasing_shows_moire_without_mipmaps_and_none_with_them() {
    let ctx = context(AllocatorKind::Gpu);
    let img = rgba8(render(&ctx, "aliasing", &[], 256, FileFormat::Png, 0.0));
    assert_clean(&ctx);
    // The bottom panels: nearest keeps the zone plate's full contrast as moiré, the mip chain
    // averages the rings the panel cannot resolve to grey.
    let stats = |x0: u32, x1: u32| {
        let v: Vec<f64> = (140..256)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .map(|(x, y)| f64::from(img.get_pixel(x, y)[1]))
            .collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    };
    let (nearest, mipmapped) = (stats(4, 124), stats(132, 252));
    assert!(nearest > 60.0, "nearest: σ = {nearest}");
    assert!(
        nearest > 3.0 * mipmapped,
        "nearest σ {nearest} vs mip-mapped σ {mipmapped}"
    );
}
