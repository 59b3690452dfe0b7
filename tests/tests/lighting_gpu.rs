//! Chapter 13 on the GPU against its Rust twins: every lighting model of common/lighting.glsl,
//! rendered on analytic spheres into a float target, equals `renderer::lighting::models` at
//! every covered pixel; the compute-shader SH projection of the sky cube map equals the CPU
//! projection of the same texels. Validation on.
use glam::{DVec3, Vec3};
use renderer::frames::{render_once, Readout};
use renderer::lighting::env::{cubemap_from_fn, sky};
use renderer::lighting::models::{shade_model, Model};
use renderer::lighting::sh::project_cubemap;
use renderer::technique::Params;
use renderer::techniques::ch13::{brdf_grid_cell, brdf_grid_light, brdf_grid_pixel};
use renderer::techniques::find;
use renderer::techniques::kit::environment::Environment;
use renderer::vk::{vk, AllocatorKind, FileFormat, Pixels};
use tests::{assert_clean, context};

/// Relative tolerance of GPU against CPU. Both evaluate the same f32 expressions; what differs
/// is the device's pow/exp/sqrt/division (llvmpipe's vectorized approximations of a few ulp)
/// and contraction into fused multiply-adds, a few 1e-6 relative, amplified by high exponents
/// (p up to 256 turns a 1e-6 error of n·h into 2.6e-4). Values below 1% of the row's peak are
/// compared relative to that 1% (the terminator, where relative error is meaningless).
const TOLERANCE: f32 = 1e-3;

#[test]
fn every_model_on_the_gpu_equals_its_rust_twin() {
    let ctx = context(AllocatorKind::Gpu);
    let columns = 5u32;
    let rows = Model::ALL.len() as u32;
    let extent = vk::Extent2D {
        width: columns * 48,
        height: rows * 40,
    };
    let info = find("brdf-grid").unwrap();
    let params = Params::new(info, &[("columns".into(), columns.to_string())]).unwrap();
    let px = render_once(
        &ctx,
        info,
        &params,
        extent,
        FileFormat::Exr.color_format(),
        0.0,
        Readout::Auto,
    )
    .unwrap();
    assert_clean(&ctx);
    let Pixels::Rgba32F(img) = px else {
        panic!("expected float pixels");
    };
    let cells: Vec<_> = Model::ALL
        .iter()
        .flat_map(|&m| (0..columns).map(move |c| brdf_grid_cell(m, c, columns).unwrap()))
        .collect();
    let l = brdf_grid_light();
    // The CPU image and each row's peak.
    let mut cpu = vec![None; (extent.width * extent.height) as usize];
    let mut peak = vec![0.0f32; rows as usize];
    for y in 0..extent.height {
        for x in 0..extent.width {
            if let Some((cell, [n, v, t, b])) = brdf_grid_pixel(x, y, extent, columns, rows) {
                let c = shade_model(&cells[cell], n, v, l, t, b);
                let row = cell / columns as usize;
                peak[row] = peak[row].max(c.max_element());
                cpu[(y * extent.width + x) as usize] = Some((row, c));
            }
        }
    }
    let mut worst = vec![(0.0f32, 0u32, 0u32); rows as usize];
    let mut covered = vec![0usize; rows as usize];
    for (x, y, p) in img.enumerate_pixels() {
        let gpu = Vec3::new(p[0], p[1], p[2]);
        match cpu[(y * extent.width + x) as usize] {
            None => assert_eq!(p[3], 0.0, "({x},{y}) drawn outside every sphere"),
            Some((row, c)) => {
                assert_eq!(p[3], 1.0, "({x},{y}) not drawn");
                assert!(gpu.is_finite(), "({x},{y}): {gpu}");
                covered[row] += 1;
                let floor = 0.01 * peak[row];
                let e = ((gpu - c).abs() / c.abs().max(Vec3::splat(floor.max(1e-6)))).max_element();
                if e > worst[row].0 {
                    worst[row] = (e, x, y);
                }
            }
        }
    }
    let mut failures = Vec::new();
    for (i, m) in Model::ALL.iter().enumerate() {
        assert!(
            covered[i] > 2000,
            "{}: only {} pixels",
            m.name(),
            covered[i]
        );
        assert!(peak[i] > 0.0, "{}: black everywhere", m.name());
        let (e, x, y) = worst[i];
        eprintln!("{:<24} worst relative error {e:.2e}", m.name());
        if e > TOLERANCE {
            failures.push(format!("{} relative error {e:.2e} at ({x},{y})", m.name()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("; "));
}

#[test]
fn gpu_sh_projection_equals_the_cpu_projection_of_the_same_sky() {
    let ctx = context(AllocatorKind::Gpu);
    let size = 64u32;
    let env = Environment::compute(&ctx, size, 3).unwrap();
    assert_clean(&ctx);
    assert_eq!(env.sh.len(), 9);
    // The sky as the GPU stored it: f32 evaluation, rounded to half floats either way.
    let project = |nearest: bool| -> (Vec<DVec3>, Vec<DVec3>) {
        let texels: Vec<DVec3> = cubemap_from_fn(size as usize, |d| {
            let s = sky(d.as_vec3());
            let h = |v: f32| renderer::gpgpu::half_round(v, nearest) as f64;
            DVec3::new(h(s.x), h(s.y), h(s.z))
        })
        .unwrap();
        let coeffs = project_cubemap(&texels, size as usize, 3).unwrap();
        (texels, coeffs)
    };
    let differences = |cpu: &[DVec3]| -> Vec<f64> {
        env.sh
            .iter()
            .zip(cpu)
            .map(|(g, c)| (g.as_dvec3() - *c).abs().max_element())
            .collect()
    };
    let (texels, cpu) = project(false);
    let (_, cpu_nearest) = project(true);
    let scale = cpu
        .iter()
        .map(|c| c.abs().max_element())
        .fold(0.0, f64::max);
    assert!(scale > 0.1, "the sky projects to nothing: {scale}");
    let limit = 1e-4 * scale;
    let fits = |d: &[f64]| d.iter().all(|&d| d <= limit);
    let (toward_zero, nearest) = (differences(&cpu), differences(&cpu_nearest));
    assert!(
        fits(&toward_zero) || fits(&nearest),
        "GPU {:?} vs CPU {cpu:?}: differences {toward_zero:?} (toward zero) / {nearest:?} \
         (nearest), limit {limit:.3e}",
        env.sh
    );
    // The band-0 coefficient is the mean radiance times sqrt(4 pi): a sanity check of scale.
    let mean: DVec3 = texels.iter().copied().sum::<DVec3>() / texels.len() as f64;
    assert!(cpu[0].x > 0.5 * mean.x * (4.0 * std::f64::consts::PI).sqrt());
}
