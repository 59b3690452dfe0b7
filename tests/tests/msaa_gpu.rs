//! `--msaa`: every technique whose output pass allows it renders multisampled, validation
//! (with synchronization validation) clean over frames in flight, and the resolve really
//! averages the samples: the triangle of 9.4 at 4 samples has, at every pixel, red equal to the
//! fraction of the standard 4x sample positions inside the triangle (a CPU coverage count).
use glam::Vec2;
use renderer::technique::Msaa;
use renderer::techniques::{ch09, registry};
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render_msaa, rgba32f};

/// Vulkan's standard sample positions for 4 samples, in pixel units.
const STANDARD_4X: [(f32, f32); 4] = [
    (0.375, 0.125),
    (0.875, 0.375),
    (0.125, 0.625),
    (0.625, 0.875),
];

fn edge(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
}

#[test]
fn every_technique_that_allows_it_renders_multisampled() {
    let ctx = context(AllocatorKind::Gpu);
    let mut done = 0;
    for t in registry() {
        if let Err(e) = t.check_device(&ctx) {
            eprintln!("skipped: {e}");
            continue;
        }
        if let Msaa::No(why) = t.msaa {
            eprintln!("{}: single-sampled: {why}", t.name);
        }
        // Three frames: the multisampled target is shared by the slots in flight.
        render_msaa(&ctx, t.name, 48, FileFormat::Png, 4, 3);
        done += 1;
    }
    assert!(done >= 15, "only {done} techniques ran");
}

#[test]
fn the_resolve_averages_the_covered_samples() {
    let ctx = context(AllocatorKind::Gpu);
    if ctx.limits().standard_sample_locations == 0 {
        eprintln!("skipped: the device has no standard sample locations");
        return;
    }
    let n = 64u32;
    let img = rgba32f(render_msaa(&ctx, "triangle", n, FileFormat::Exr, 4, 1));
    // The triangle in framebuffer pixels: its shader negates the book's y (GL up, Vulkan down).
    let h = n as f32 / 2.0;
    let tri = ch09::TRIANGLE.map(|v| Vec2::new((v[0] + 1.0) * h, (1.0 - v[1]) * h));
    let area = edge(tri[0], tri[1], tri[2]);
    let (mut partial, mut checked) = (0, 0);
    for (x, y, p) in img.enumerate_pixels() {
        let mut covered = 0;
        let mut ambiguous = false;
        for (sx, sy) in STANDARD_4X {
            let s = Vec2::new(x as f32 + sx, y as f32 + sy);
            let w = [
                edge(tri[1], tri[2], s) / area,
                edge(tri[2], tri[0], s) / area,
                edge(tri[0], tri[1], s) / area,
            ];
            ambiguous |= w.iter().any(|v| v.abs() < 1e-4);
            covered += w.iter().all(|&v| v > 0.0) as u32;
        }
        if ambiguous {
            continue;
        }
        checked += 1;
        let expected = covered as f32 / 4.0;
        assert!(
            (p[0] - expected).abs() < 1e-5 && p[1] == 0.0,
            "pixel ({x},{y}): red {} but {covered} of 4 samples are inside",
            p[0]
        );
        partial += (covered % 4 != 0) as u32;
    }
    assert!(checked > 4000, "{checked}");
    // The edges are antialiased: many pixels are partly covered (none would be at 1 sample).
    assert!(partial > 100, "only {partial} partly covered pixels");
}
