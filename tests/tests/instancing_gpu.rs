//! `instancing` (9.11): one instanced draw and 100 single-instance draws give the same pixels
//! and the same work (pipeline statistics), and every instance stands where the book's grid
//! formula, evaluated on the CPU, puts it.
use glam::Vec3;
use renderer::bench::{bench, BenchOptions};
use renderer::technique::Params;
use renderer::techniques::ch09::{instance_offset, instancing_camera, instancing_model, INSTANCES};
use renderer::techniques::find;
use renderer::techniques::kit::book_torus;
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{assert_clean, context, render, rgba8};

#[test]
fn both_modes_draw_every_instance_where_the_grid_puts_it() {
    let ctx = context(AllocatorKind::Gpu);
    let size = 256u32;
    let t = 0.7f32;
    let one = rgba8(render(&ctx, "instancing", &[], size, FileFormat::Png, t));
    let many = rgba8(render(
        &ctx,
        "instancing",
        &[("mode", "per-draw")],
        size,
        FileFormat::Png,
        t,
    ));
    assert!(one.as_raw() == many.as_raw(), "the two modes differ");
    let camera = instancing_camera();
    let mvp = camera.projection_vulkan(1.0) * camera.view() * instancing_model(t);
    // The top of each torus's tube, (1.5, 0, 0.5) in the mesh, faces the camera above.
    for id in 0..INSTANCES {
        let c = mvp * instance_offset(id, Vec3::new(1.5, 0.0, 0.5)).extend(1.0);
        let n = c / c.w;
        let (x, y) = (
            ((n.x + 1.0) * 0.5 * size as f32) as i64,
            ((n.y + 1.0) * 0.5 * size as f32) as i64,
        );
        let lit = (-1..=1).any(|dy| {
            (-1..=1).any(|dx| {
                let (px, py) = ((x + dx).clamp(0, 255) as u32, (y + dy).clamp(0, 255) as u32);
                one.get_pixel(px, py).0[..3].iter().any(|&v| v > 40)
            })
        });
        assert!(lit, "instance {id}: nothing drawn at ({x}, {y})");
    }
}

#[test]
fn both_modes_do_the_same_work() {
    let ctx = context(AllocatorKind::Gpu);
    if !ctx.features().pipeline_statistics_query {
        eprintln!("skipped: no pipeline statistics on this device");
        return;
    }
    let info = find("instancing").unwrap();
    let triangles = (book_torus().indices.len() / 3) as u64;
    for mode in ["instanced", "per-draw"] {
        let params = Params::new(info, &[("mode".into(), mode.into())]).unwrap();
        let opts = BenchOptions {
            extent: vk::Extent2D {
                width: 64,
                height: 64,
            },
            frames: 1,
            warmup: 0,
            ..BenchOptions::default()
        };
        let r = bench(&ctx, info, &params, &opts).unwrap();
        assert_clean(&ctx);
        let s = r.passes[0].stats.unwrap();
        assert_eq!(
            s.input_assembly_primitives,
            u64::from(INSTANCES) * triangles,
            "{mode}"
        );
        assert_eq!(r.draws, Some(u64::from(INSTANCES)), "{mode}");
    }
}
