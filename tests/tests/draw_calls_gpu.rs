//! `draw-calls` (9.2): the four ways of giving each draw its object draw the same picture,
//! every object lands where the grid puts it in its own colour, and the pipeline statistics
//! count 12 triangles an object, whatever the mode.
use renderer::bench::{bench, BenchOptions};
use renderer::color::srgb_encode;
use renderer::technique::Params;
use renderer::techniques::ch09::draw_calls_layout;
use renderer::techniques::find;
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{assert_clean, context, render, rgba8};

const MODES: [&str; 4] = ["push-constants", "dynamic-offsets", "instanced", "indirect"];

#[test]
fn every_mode_draws_every_object_in_its_place_and_colour() {
    let ctx = context(AllocatorKind::Gpu);
    let (n, size) = (150u32, 128u32);
    let draws = n.to_string();
    let mut first: Option<image::RgbaImage> = None;
    for mode in MODES {
        let img = rgba8(render(
            &ctx,
            "draw-calls",
            &[("draws", &draws), ("mode", mode), ("shade", "id")],
            size,
            FileFormat::Png,
            0.0,
        ));
        // Each object's centre pixel has its colour, sRGB-encoded (the output is an sRGB image).
        for (i, o) in draw_calls_layout(n, size, size).iter().enumerate() {
            let px = ((o.place[0] + 1.0) * 0.5 * size as f32) as u32;
            let py = ((1.0 - o.place[1]) * 0.5 * size as f32) as u32;
            let got = img.get_pixel(px.min(size - 1), py.min(size - 1)).0;
            for c in 0..3 {
                let want = (srgb_encode(o.color[c]) * 255.0).round();
                assert!(
                    (f32::from(got[c]) - want).abs() <= 2.0,
                    "{mode}: object {i} at ({px}, {py}) is {got:?}, expected {:?}",
                    o.color
                );
            }
        }
        match &first {
            None => first = Some(img),
            Some(f) => assert!(
                f.as_raw() == img.as_raw(),
                "{mode} differs from push-constants"
            ),
        }
    }
}

#[test]
fn statistics_count_twelve_triangles_an_object_in_every_mode() {
    let ctx = context(AllocatorKind::Gpu);
    if !ctx.features().pipeline_statistics_query {
        eprintln!("skipped: no pipeline statistics on this device");
        return;
    }
    let info = find("draw-calls").unwrap();
    let n = 300u64;
    for mode in MODES {
        let params = Params::new(
            info,
            &[
                ("draws".into(), n.to_string()),
                ("mode".into(), mode.into()),
            ],
        )
        .unwrap();
        let opts = BenchOptions {
            extent: vk::Extent2D {
                width: 64,
                height: 64,
            },
            frames: 2,
            warmup: 0,
            ..BenchOptions::default()
        };
        let r = bench(&ctx, info, &params, &opts).unwrap();
        assert_clean(&ctx);
        assert_eq!(r.draws, Some(n), "{mode}");
        assert!(r.record_us_per_draw().is_some_and(|us| us > 0.0));
        let s = r.passes[0].stats.expect("statistics");
        assert_eq!(s.input_assembly_primitives, 12 * n, "{mode}");
        assert_eq!(s.input_assembly_vertices, 36 * n, "{mode}");
    }
}
