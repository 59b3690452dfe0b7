//! Chapter 16's special effects on the device, under the validation layer: the shader
//! functions of every technique against their f64 twins (`effects-check`), and each technique's
//! frame against the CPU model where the book gives an equation.
use glam::{DVec3, Vec4};
use renderer::compute::{run, ComputeOptions, KernelRun};
use renderer::effects::sky;
use renderer::techniques::find_kernel;
use renderer::vk::{AllocatorKind, Context, FileFormat};
use tests::{assert_clean, context, render, rgba32f};

const ONCE: ComputeOptions = ComputeOptions {
    repeat: 1,
    warmup: 0,
    peer: false,
};

fn kernel(ctx: &Context, name: &str, sets: &[(&str, String)]) -> KernelRun {
    let info = find_kernel(name).unwrap();
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    let r = run(ctx, info, &sets, &ONCE).unwrap_or_else(|e| panic!("{name} {sets:?}: {e}"));
    assert_clean(ctx);
    assert!(
        r.check.passed,
        "{name} {sets:?}: {} = {:e} > {:e} ({})",
        r.check.what, r.check.error, r.check.bound, r.check.detail
    );
    r
}

#[test]
fn every_effect_shader_function_matches_its_cpu_twin() {
    let ctx = context(AllocatorKind::Gpu);
    for f in renderer::techniques::ch16::CHECK_FUNCTIONS {
        let r = kernel(
            &ctx,
            "effects-check",
            &[("function", f.to_string()), ("cases", "2048".into())],
        );
        assert_eq!(r.results["function"], f);
    }
}

/// The world direction through pixel (x, y) of an n×n frame of `perez-sky`.
fn pixel_dir(m: glam::Mat4, x: u32, y: u32, n: u32) -> DVec3 {
    let ndc = |i: u32| (i as f32 + 0.5) / n as f32 * 2.0 - 1.0;
    let d = m * Vec4::new(ndc(x), ndc(y), 1.0, 1.0);
    (d.truncate() / d.w).normalize().as_dvec3()
}

#[test]
fn perez_sky_frame_is_the_cpu_model_at_each_pixel() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 64;
    for (hour, turbidity) in [(17.5, 3.0), (9.0, 6.0)] {
        let img = rgba32f(render(
            &ctx,
            "perez-sky",
            &[
                ("hour", &hour.to_string()),
                ("turbidity", &turbidity.to_string()),
            ],
            n,
            FileFormat::Exr,
            0.0,
        ));
        let sun = sky::sun_direction(hour, 45.0, 172.0);
        let m = renderer::techniques::ch16::perez_sky_view(sun.as_vec3(), 1.0);
        let (mut worst, mut sky_pixels) = (0.0f64, 0);
        for y in 0..n {
            for x in 0..n {
                let dir = pixel_dir(m, x, y, n);
                // Away from the horizon, where the frame switches to the ground.
                if dir.z < 0.02 {
                    continue;
                }
                sky_pixels += 1;
                let want = sky::sky_rgb(turbidity, dir, sun);
                let p = img.get_pixel(x, y);
                let got = DVec3::new(p[0].into(), p[1].into(), p[2].into());
                worst = worst.max((got - want).abs().max_element());
            }
        }
        assert!(sky_pixels > n * n / 3, "{sky_pixels} sky pixels");
        // A 128² cube of half floats sampled bilinearly: within 1% of full scale.
        assert!(worst < 0.01, "hour {hour}: worst |GPU - CPU| = {worst}");
    }
    // After sunset smoothstep(0, 0.1, cos θ_S) = 0: the sky is black.
    let night = rgba32f(render(
        &ctx,
        "perez-sky",
        &[("hour", "22")],
        16,
        FileFormat::Exr,
        0.0,
    ));
    assert!(night
        .pixels()
        .all(|p| p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.0));
}

#[test]
fn cone_map_on_the_gpu_is_the_cpu_cone_map() {
    let ctx = context(AllocatorKind::Gpu);
    for (size, cells) in [(64, 3), (17, 2), (2, 1)] {
        kernel(
            &ctx,
            "cone-map",
            &[("size", size.to_string()), ("cells", cells.to_string())],
        );
    }
}

#[test]
fn every_parallax_method_renders_validation_clean() {
    let ctx = context(AllocatorKind::Gpu);
    let mut frames = Vec::new();
    for m in renderer::techniques::ch16::PARALLAX_METHODS {
        let img = tests::rgba8(render(
            &ctx,
            "parallax",
            &[("method", m)],
            64,
            FileFormat::Png,
            0.5,
        ));
        frames.push(img);
    }
    // The methods differ: each one's frame is its own.
    for i in 0..frames.len() {
        for j in i + 1..frames.len() {
            assert_ne!(frames[i], frames[j], "methods {i} and {j} render the same");
        }
    }
}

/// `layered-fog show=distance`: where the fog polygon is drawn, R holds (16.1)'s distance. The
/// CPU finds the same segment independently: the pixel's ray, the scene point at the depth
/// read back, and the ray clipped against the slab z <= height.
#[test]
fn fog_distance_is_the_ray_slab_segment_at_every_pixel() {
    use renderer::effects::fog::{eye_z, ray_slab_length};
    let ctx = context(AllocatorKind::Gpu);
    let n = 96u32;
    let height = 0.8f64;
    let info = renderer::techniques::find("layered-fog").unwrap();
    let params = renderer::technique::Params::new(
        info,
        &[
            ("show".into(), "distance".into()),
            ("height".into(), height.to_string()),
        ],
    )
    .unwrap();
    let mut fl = renderer::frames::FrameLoop::new(
        &ctx,
        info,
        &params,
        renderer::vk::vk::Extent2D {
            width: n,
            height: n,
        },
        FileFormat::Exr.color_format(),
        renderer::frames::Readout::Auto,
        true,
    )
    .unwrap();
    fl.submit(0.5).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    drop(fl);
    assert_clean(&ctx);
    let Some(renderer::vk::Pixels::Depth { values, .. }) = r.depth else {
        panic!("no depth came back");
    };
    let img = rgba32f(r.image.unwrap().into_pixels().unwrap());
    let cam = renderer::techniques::ch16::fog_camera();
    let view = cam.view().as_dmat4();
    let inv = (cam.projection_vulkan(1.0) * cam.view())
        .inverse()
        .as_dmat4();
    let eye = cam.eye.as_dvec3();
    let (mut fogged, mut worst) = (0usize, 0.0f64);
    for y in 0..n {
        for x in 0..n {
            let p = img.get_pixel(x, y);
            // The fog pass writes B_z < 0 in blue; the scene's colours are >= 0.
            if p[2] >= 0.0 {
                continue;
            }
            fogged += 1;
            let ndc = |i: u32| (f64::from(i) + 0.5) / f64::from(n) * 2.0 - 1.0;
            let far = inv * glam::DVec4::new(ndc(x), ndc(y), 1.0, 1.0);
            let dir = ((far.truncate() / far.w) - eye).normalize();
            let bz = eye_z(f64::from(values[(y * n + x) as usize]), 0.1, 100.0);
            // The ray's eye-space z per unit length: t_B = B_z / (view · dir).z.
            let dz = (view * dir.extend(0.0)).z;
            let want = ray_slab_length(eye, dir, bz / dz, -1e9, height);
            let got = f64::from(p[0]);
            worst = worst.max((got - want).abs() / want.max(1.0));
        }
    }
    assert!(fogged > (n * n / 3) as usize, "{fogged} fogged pixels");
    // Float depth of a D32 buffer through (16.20) and the GPU's interpolated A: 1e-3 relative.
    assert!(worst < 1e-3, "worst relative error {worst}");
}

/// `hdr show=scene`: the output is the RGBA16F scene as is; the compute reduction's log
/// average (its results) is the CPU's over the same pixels, and on the first frame the adapted
/// luminance is that average and the exposure key / average.
#[test]
fn hdr_luminance_reduction_is_the_cpu_log_average() {
    use renderer::effects::tonemap::log_average;
    let ctx = context(AllocatorKind::Gpu);
    for n in [64u32, 77] {
        let info = renderer::techniques::find("hdr").unwrap();
        let params =
            renderer::technique::Params::new(info, &[("show".into(), "scene".into())]).unwrap();
        let mut fl = renderer::frames::FrameLoop::new(
            &ctx,
            info,
            &params,
            renderer::vk::vk::Extent2D {
                width: n,
                height: n,
            },
            FileFormat::Exr.color_format(),
            renderer::frames::Readout::Auto,
            false,
        )
        .unwrap();
        fl.submit(0.5).unwrap();
        let r = fl.finish().unwrap().pop().unwrap();
        let results = fl.results().unwrap();
        drop(fl);
        assert_clean(&ctx);
        let img = rgba32f(r.image.unwrap().into_pixels().unwrap());
        let want = log_average(
            img.pixels()
                .map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into())),
        );
        let max = img
            .pixels()
            .map(|p| p[0].max(p[1]).max(p[2]))
            .fold(0.0f32, f32::max);
        assert!(max > 10.0, "the scene is not HDR: max {max}");
        let got = results["log_average"].as_f64().unwrap();
        assert!(
            (got - want).abs() < 1e-4 * want,
            "{n}: GPU {got} vs CPU {want}"
        );
        assert_eq!(results["adapted"].as_f64(), Some(got));
        let exposure = results["exposure"].as_f64().unwrap();
        assert!((exposure - 0.18 / got).abs() < 1e-5 * exposure);
        assert_eq!(results["pixels"].as_f64(), Some(f64::from(n * n)));
    }
}

/// Eye adaptation across frames: after frames at t = 0 and 0.5 the adapted luminance is
/// L0 + (L1 − L0)(1 − e^{−τ·0.5}), with L0, L1 the averages of those frames alone.
#[test]
fn hdr_adaptation_follows_the_exponential_law_across_frames() {
    use renderer::effects::tonemap::adapt;
    let ctx = context(AllocatorKind::Gpu);
    let run = |times: &[f32]| {
        let info = renderer::techniques::find("hdr").unwrap();
        let params = renderer::technique::Params::new(info, &[("tau".into(), "3".into())]).unwrap();
        let mut fl = renderer::frames::FrameLoop::new(
            &ctx,
            info,
            &params,
            renderer::vk::vk::Extent2D {
                width: 32,
                height: 32,
            },
            FileFormat::Png.color_format(),
            renderer::frames::Readout::Auto,
            false,
        )
        .unwrap();
        for &t in times {
            fl.submit(t).unwrap();
        }
        fl.finish().unwrap();
        let r = fl.results().unwrap();
        drop(fl);
        assert_clean(&ctx);
        (
            r["log_average"].as_f64().unwrap(),
            r["adapted"].as_f64().unwrap(),
        )
    };
    let (l0, _) = run(&[0.0]);
    let (l1, _) = run(&[2.0]);
    let (avg, adapted) = run(&[0.0, 2.0]);
    assert!((avg - l1).abs() < 1e-6 * l1);
    assert!(
        (l1 - l0).abs() > 1e-4 * l0,
        "the scene's average must change: {l0} {l1}"
    );
    let want = adapt(l0, l1, 2.0, 3.0);
    assert!((adapted - want).abs() < 1e-5 * want, "{adapted} vs {want}");
}

/// The book's two billboard variants build the same quads: four vertices a sprite and a point
/// grown by the geometry shader give the same picture, hard or soft; soft differs from hard.
#[test]
fn particle_billboards_by_vertices_and_by_geometry_shader_agree() {
    let ctx = context(AllocatorKind::Gpu);
    if !ctx.features().geometry_shader {
        eprintln!("skipped: no geometryShader");
        return;
    }
    let frame = |billboard: &str, soft: &str| {
        tests::rgba8(render(
            &ctx,
            "soft-particles",
            &[("billboard", billboard), ("soft", soft)],
            96,
            FileFormat::Png,
            1.3,
        ))
    };
    let mut hard_soft = Vec::new();
    for soft in ["false", "true"] {
        let (a, b) = (frame("quad", soft), frame("gs", soft));
        let worst = a
            .pixels()
            .zip(b.pixels())
            .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0))
            .max()
            .unwrap_or(0);
        assert!(worst <= 2, "soft={soft}: quad and gs differ by {worst}/255");
        hard_soft.push(a);
    }
    let changed = hard_soft[0]
        .pixels()
        .zip(hard_soft[1].pixels())
        .filter(|(p, q)| p != q)
        .count();
    assert!(changed > 200, "soft particles change only {changed} pixels");
}
