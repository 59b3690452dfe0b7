//! The vkmark scenes (`bench --suite vkmark`): the work vkmark's scenes do, counted by the
//! pipeline statistics (3 vertices a triangle, non-indexed, as vkmark draws), and the clear
//! scene's colour against vkmark's hue formula.
use renderer::bench::{bench, BenchOptions};
use renderer::color::srgb_encode;
use renderer::technique::Params;
use renderer::techniques::find;
use renderer::techniques::vkmark::VKMARK_SUITE;
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{assert_clean, context, render, rgba8};

#[test]
fn every_entry_draws_vkmarks_vertex_count() {
    let ctx = context(AllocatorKind::Gpu);
    if !ctx.features().pipeline_statistics_query {
        eprintln!("skipped: no pipeline statistics on this device");
        return;
    }
    // (entry technique, vertices vkmark submits a frame): horse 7172 and cat 14348 triangles,
    // the 12-triangle cubes, the 2-triangle quad (desktop: background and 4 windows).
    let expected = |t: &str| match t {
        "vkmark-vertex" => 21516,
        "vkmark-shading" => 43044,
        "vkmark-texture" | "vkmark-cube" => 36,
        "vkmark-effect2d" => 6,
        "vkmark-desktop" => 30,
        _ => 0,
    };
    let opts = BenchOptions {
        extent: vk::Extent2D {
            width: 64,
            height: 48,
        },
        frames: 1,
        warmup: 0,
        ..BenchOptions::default()
    };
    for e in VKMARK_SUITE
        .iter()
        .filter(|e| !e.label.contains("anisotropy=16"))
    {
        let info = find(e.technique).unwrap();
        let sets: Vec<(String, String)> = e
            .sets
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        let params = Params::new(info, &sets).unwrap();
        let r = bench(&ctx, info, &params, &opts).unwrap();
        assert_clean(&ctx);
        let vertices: u64 = r
            .passes
            .iter()
            .filter_map(|p| p.stats)
            .map(|s| s.input_assembly_vertices)
            .sum();
        assert_eq!(vertices, expected(e.technique), "{}", e.label);
    }
}

#[test]
fn the_clear_scene_is_vkmarks_hue_at_every_pixel() {
    let ctx = context(AllocatorKind::Gpu);
    for t in [0.0f32, 1.25, 3.1] {
        let img = rgba8(render(&ctx, "vkmark-clear", &[], 32, FileFormat::Png, t));
        // vkmark: h = 6 (t mod 5) / 5, x = 1 - |h mod 2 - 1|, (r, g, b) by the sextant.
        let h = 6.0 * (t % 5.0) / 5.0;
        let x = 1.0 - ((h % 2.0) - 1.0).abs();
        let rgb = match h as u32 {
            0 => [1.0, x, 0.0],
            1 => [x, 1.0, 0.0],
            2 => [0.0, 1.0, x],
            3 => [0.0, x, 1.0],
            4 => [x, 0.0, 1.0],
            _ => [1.0, 0.0, x],
        };
        let want: Vec<u8> = rgb
            .iter()
            .map(|&c: &f32| (srgb_encode(c) * 255.0).round() as u8)
            .collect();
        for p in img.pixels() {
            for c in 0..3 {
                assert!(
                    (i32::from(p.0[c]) - i32::from(want[c])).abs() <= 1,
                    "t {t}: {:?} vs {want:?}",
                    p.0
                );
            }
        }
    }
}
