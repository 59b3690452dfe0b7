//! Chapter 14's programmable stages, each checked against a CPU evaluation of the same
//! equations: the pass-through geometry shader changes no pixel and counts one invocation and
//! one primitive a triangle; billboards and sun quads cover exactly the pixels their CPU-built
//! quads cover; the contour-fin rule finds the same points on every triangle as the CPU.
use glam::{Mat4, Vec3, Vec4};
use renderer::bench::{bench, BenchOptions};
use renderer::technique::Params;
use renderer::techniques::ch14::{
    billboard_quads, capture_fins, contour_points_of, fins_mv, mrt_light, sprite_mvp,
    sun_direction, sun_quads, FIN_EPS, MRT_BASE, MRT_KA_KD,
};
use renderer::techniques::find;
use renderer::techniques::kit::book_torus;
use renderer::vk::{vk, AllocatorKind, Context, FileFormat, PipelineStats};
use tests::{assert_clean, context, render, rgba32f, rgba8};

fn has_geometry(ctx: &Context) -> bool {
    if !ctx.features().geometry_shader {
        eprintln!("skipped: no geometry shaders on this device");
        return false;
    }
    true
}

/// The statistics of the one pass of one frame at t = 0.
fn stats(ctx: &Context, name: &str, sets: &[(&str, &str)]) -> Option<PipelineStats> {
    if !ctx.features().pipeline_statistics_query {
        eprintln!("skipped: no pipeline statistics on this device");
        return None;
    }
    let info = find(name).unwrap();
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let params = Params::new(info, &sets).unwrap();
    let opts = BenchOptions {
        extent: vk::Extent2D {
            width: 64,
            height: 64,
        },
        frames: 1,
        warmup: 0,
        ..BenchOptions::default()
    };
    let r = bench(ctx, info, &params, &opts).unwrap();
    assert_clean(ctx);
    assert_eq!(r.passes.len(), 1, "{name}: one pass");
    r.passes[0].stats
}

#[test]
fn the_pass_through_geometry_shader_changes_no_pixel() {
    let ctx = context(AllocatorKind::Gpu);
    if !has_geometry(&ctx) {
        return;
    }
    for t in [0.0, 0.8] {
        let with = rgba8(render(&ctx, "gs-passthrough", &[], 96, FileFormat::Png, t));
        let without = rgba8(render(
            &ctx,
            "gs-passthrough",
            &[("geometry", "false")],
            96,
            FileFormat::Png,
            t,
        ));
        assert!(with.as_raw() == without.as_raw(), "t {t}: images differ");
        assert!(with.pixels().any(|p| p.0[2] > 100), "t {t}: nothing drawn");
    }
}

#[test]
fn geometry_statistics_count_primitives_in_and_out() {
    let ctx = context(AllocatorKind::Gpu);
    if !has_geometry(&ctx) {
        return;
    }
    let triangles = (book_torus().indices.len() / 3) as u64;
    let Some(s) = stats(&ctx, "gs-passthrough", &[]) else {
        return;
    };
    assert_eq!(s.input_assembly_primitives, triangles);
    assert_eq!(s.geometry_shader_invocations, Some(triangles));
    assert_eq!(s.geometry_shader_primitives, Some(triangles));
    let s = stats(&ctx, "gs-passthrough", &[("geometry", "false")]).unwrap();
    assert_eq!(s.geometry_shader_invocations, Some(0));
    // Points in, two triangles out each.
    for name in ["billboards", "sun-quads"] {
        let s = stats(&ctx, name, &[]).unwrap();
        assert_eq!(s.input_assembly_primitives, 3, "{name}");
        assert_eq!(s.geometry_shader_invocations, Some(3), "{name}");
        assert_eq!(s.geometry_shader_primitives, Some(6), "{name}");
    }
    // Every triangle once, plus two for each triangle the CPU rule finds a fin on (at t = 0);
    // triangles whose f lies within rounding of ±EPS may go either way.
    let mesh = book_torus();
    let cpu = contour_points_of(&mesh, fins_mv(0.0), 0.25);
    let fins = cpu.iter().filter(|(r, _)| r.count >= 2).count() as u64;
    let unsure = cpu.iter().filter(|(_, f)| near_threshold(f)).count() as u64;
    let s = stats(&ctx, "contour-fins", &[]).unwrap();
    assert_eq!(s.geometry_shader_invocations, Some(triangles));
    let out = s.geometry_shader_primitives.unwrap();
    assert!(fins > 20, "only {fins} fins");
    assert!(
        out.abs_diff(triangles + 2 * fins) <= 2 * unsure,
        "{out} primitives out, the CPU rule gives {} (±{})",
        triangles + 2 * fins,
        2 * unsure
    );
}

fn near_threshold(f: &[f32; 3]) -> bool {
    f.iter()
        .any(|&x| (x.abs() - FIN_EPS).abs() < 2e-5 || x.abs() < 2e-5)
}

/// Which sprite covers each pixel centre (the nearest, by z/w), from clip-space triangles.
fn cpu_ids(quads: &[[Vec4; 6]], size: u32) -> Vec<i32> {
    let mut ids = vec![-1; (size * size) as usize];
    let mut depth = vec![f32::INFINITY; ids.len()];
    let to_screen = |c: Vec4| {
        let n = c / c.w;
        (
            (n.x + 1.0) * 0.5 * size as f32,
            (n.y + 1.0) * 0.5 * size as f32,
            n.z,
        )
    };
    for (id, q) in quads.iter().enumerate() {
        for tri in [[q[0], q[1], q[2]], [q[3], q[4], q[5]]] {
            let [a, b, c] = tri.map(to_screen);
            let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
            for y in 0..size {
                for x in 0..size {
                    let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                    let e = |p: (f32, f32, f32), q: (f32, f32, f32)| {
                        ((q.0 - p.0) * (py - p.1) - (q.1 - p.1) * (px - p.0)) / area
                    };
                    let (w0, w1, w2) = (e(b, c), e(c, a), e(a, b));
                    if w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0 {
                        // NDC depth is affine in screen space; outside 0..1 the quad is
                        // clipped by the near or far plane (a sun quad tilts in depth).
                        let z = w0 * a.2 + w1 * b.2 + w2 * c.2;
                        let i = (y * size + x) as usize;
                        if (0.0..=1.0).contains(&z) && z < depth[i] {
                            depth[i] = z;
                            ids[i] = id as i32;
                        }
                    }
                }
            }
        }
    }
    ids
}

/// The sprite a pixel shows: its dominant primary (sprite.frag: red, green, blue by id), or
/// none (the grey background).
fn gpu_id(p: &image::Rgba<u8>) -> i32 {
    let c = p.0;
    let (mut best, mut second) = (0usize, 1usize);
    if c[1] > c[0] {
        (best, second) = (1, 0);
    }
    if c[2] > c[best] {
        second = best;
        best = 2;
    } else if c[2] > c[second] {
        second = 2;
    }
    if i32::from(c[best]) - i32::from(c[second]) > 40 {
        best as i32
    } else {
        -1
    }
}

fn check_coverage(ctx: &Context, name: &str, quads: impl Fn(Mat4) -> Vec<[Vec4; 6]>) {
    let size = 128u32;
    for t in [0.0f32, 0.6, 2.1] {
        let img = rgba8(render(ctx, name, &[], size, FileFormat::Png, t));
        let cpu = cpu_ids(&quads(sprite_mvp(1.0, t)), size);
        let at = |x: i64, y: i64| {
            if x < 0 || y < 0 || x >= size as i64 || y >= size as i64 {
                None
            } else {
                Some(cpu[(y as u32 * size + x as u32) as usize])
            }
        };
        let mut covered = [0u32; 3];
        let mut wrong = Vec::new();
        for y in 0..size as i64 {
            for x in 0..size as i64 {
                let want = at(x, y).unwrap();
                if want >= 0 {
                    covered[want as usize] += 1;
                }
                // Pixels next to a CPU edge may go either way (rounding of the edge function).
                let edge = (-1..=1).any(|dy| (-1..=1).any(|dx| at(x + dx, y + dy) != Some(want)));
                let got = gpu_id(img.get_pixel(x as u32, y as u32));
                if !edge && got != want {
                    wrong.push((x, y, want, got));
                }
            }
        }
        // One sprite may hide behind another at some times; two always show.
        assert!(
            covered.iter().filter(|&&c| c > 20).count() >= 2,
            "{name} t {t}: sprites cover {covered:?} pixels"
        );
        assert!(
            wrong.is_empty(),
            "{name} t {t}: {} pixels differ from the CPU quads, e.g. {:?}",
            wrong.len(),
            &wrong[..wrong.len().min(5)]
        );
    }
}

#[test]
fn billboards_cover_the_pixels_of_the_cpu_quads() {
    let ctx = context(AllocatorKind::Gpu);
    if !has_geometry(&ctx) {
        return;
    }
    check_coverage(&ctx, "billboards", billboard_quads);
    let sun = sun_direction(0.3, 0.8, 0.5).unwrap();
    check_coverage(&ctx, "sun-quads", |mvp| sun_quads(mvp, sun));
}

#[test]
fn contour_points_match_the_cpu_rule_on_every_triangle() {
    let ctx = context(AllocatorKind::Gpu);
    if !has_geometry(&ctx) || !ctx.features().vertex_pipeline_stores {
        eprintln!("skipped: needs geometry shaders and vertexPipelineStoresAndAtomics");
        return;
    }
    let mesh = book_torus();
    for (t, fin_size) in [(0.0f32, 0.25f32), (1.3, 0.6)] {
        let (gpu, cpu) = capture_fins(&ctx, &mesh, fins_mv(t), fin_size).unwrap();
        assert_clean(&ctx);
        assert_eq!(gpu.len(), cpu.len());
        let (mut fins, mut unsure, mut worst) = (0, 0, 0.0f32);
        for (i, (g, (c, f))) in gpu.iter().zip(&cpu).enumerate() {
            if near_threshold(f) {
                unsure += 1;
                continue;
            }
            assert_eq!(g.count, c.count, "t {t}: triangle {i} (f {f:?})");
            if c.count >= 2 {
                fins += 1;
                for k in 0..2 {
                    worst = worst
                        .max(g.points[k].distance(c.points[k]))
                        .max(g.fins[k].distance(c.fins[k]));
                }
            }
        }
        assert!(fins > 20, "t {t}: only {fins} triangles hold a contour");
        assert!(
            unsure * 100 < gpu.len(),
            "t {t}: {unsure} undecidable triangles"
        );
        assert!(worst <= 1e-4, "t {t}: worst difference {worst}");
        eprintln!("t {t}: {fins} fins, {unsure} near the tolerance, worst difference {worst:e}");
    }
}

#[test]
fn both_render_targets_hold_what_one_fragment_wrote() {
    let ctx = context(AllocatorKind::Gpu);
    let size = 128u32;
    let half = size / 2;
    let img = rgba32f(render(&ctx, "mrt", &[], size, FileFormat::Exr, 0.7));
    let light = mrt_light();
    let (mut covered, mut worst) = (0u32, 0.0f32);
    for y in 0..size {
        for x in 0..half {
            let c = img.get_pixel(x, y).0;
            let e = img.get_pixel(x + half, y).0;
            // The normal target is cleared to 0, which decodes to no unit vector.
            let n = Vec4::new(2.0 * e[0] - 1.0, 2.0 * e[1] - 1.0, 2.0 * e[2] - 1.0, 0.0);
            if e[3] == 0.0 {
                let bg = [0.05, 0.05, 0.07];
                for k in 0..3 {
                    assert!(
                        (c[k] - bg[k]).abs() < 2.0 / 255.0,
                        "({x}, {y}): colour {c:?} on no normal"
                    );
                }
                continue;
            }
            covered += 1;
            assert!(
                (n.length() - 1.0).abs() < 2e-3,
                "({x}, {y}): |n| = {}",
                n.length()
            );
            let d = n.truncate().dot(light).max(0.0);
            for k in 0..3 {
                let want = MRT_BASE[k] * (MRT_KA_KD[0] + MRT_KA_KD[1] * d);
                worst = worst.max((c[k] - want).abs());
            }
        }
    }
    assert!(
        covered > (half * size) / 16,
        "only {covered} pixels covered"
    );
    // RGBA8 colour: within a step of 1/255 plus the normal's half-float rounding.
    assert!(worst < 2.5 / 255.0, "colour and normal disagree by {worst}");
}

#[test]
fn the_lighting_block_follows_std140_in_both_programs() {
    use renderer::techniques::ch14::UNIFORM_BLOCK_READERS;
    use renderer::vk::block_layout::{block_layout, std140_offsets};
    for f in UNIFORM_BLOCK_READERS {
        let spv = renderer::vk::shader::embedded(f).unwrap();
        let b = block_layout(&spv, 0, 0).unwrap();
        assert_eq!(b.name, "Lighting", "{f}");
        let names: Vec<&str> = b.members.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["diffColor", "specColor", "specPower"], "{f}");
        let types: Vec<_> = b.members.iter().map(|m| m.ty.clone()).collect();
        let offsets: Vec<u32> = b.members.iter().map(|m| m.offset).collect();
        assert_eq!(offsets, std140_offsets(&types), "{f}");
        assert_eq!(offsets, [0, 16, 32], "{f}");
    }
}

#[test]
fn one_buffer_colours_both_programs() {
    let ctx = context(AllocatorKind::Gpu);
    let size = 128u32;
    for (sets, dominant) in [
        (vec![("r", "0.9"), ("g", "0.15"), ("b", "0.1")], 0usize),
        (vec![("r", "0.1"), ("g", "0.2"), ("b", "0.9")], 2usize),
    ] {
        let img = rgba8(render(
            &ctx,
            "uniform-blocks",
            &sets,
            size,
            FileFormat::Png,
            0.4,
        ));
        for half in 0..2 {
            let (mut lit, mut right) = (0u32, 0u32);
            for y in 0..size {
                for x in half * size / 2..(half + 1) * size / 2 {
                    let c = img.get_pixel(x, y).0;
                    let grey = c[0].abs_diff(c[1]) < 8 && c[1].abs_diff(c[2]) < 8;
                    if grey {
                        continue; // background, or a white highlight
                    }
                    lit += 1;
                    let max = (0..3).max_by_key(|&k| c[k]).unwrap();
                    right += u32::from(max == dominant);
                }
            }
            assert!(lit > 200, "half {half}: only {lit} lit pixels");
            assert!(
                right * 100 >= lit * 95,
                "half {half}: {right} of {lit} pixels in diffColor's hue"
            );
        }
    }
}

fn has_tessellation(ctx: &Context) -> bool {
    if !ctx.features().tessellation_shader || !ctx.features().fill_mode_non_solid {
        eprintln!("skipped: no tessellation shaders or fillModeNonSolid on this device");
        return false;
    }
    true
}

#[test]
fn the_tessellator_generates_what_the_rules_count() {
    use renderer::raster::tessellator::{quads, triangles, Spacing};
    let ctx = context(AllocatorKind::Gpu);
    if !has_tessellation(&ctx) || !ctx.features().pipeline_statistics_query {
        return;
    }
    let max = ctx.limits().max_tessellation_generation_level;
    let table: [(f32, [f32; 3]); 9] = [
        (1.0, [1.0, 1.0, 1.0]),
        (1.0, [2.0, 1.0, 1.0]),
        (2.0, [2.0, 2.0, 2.0]),
        (3.0, [3.0, 3.0, 3.0]),
        (5.0, [4.0, 6.0, 8.0]),
        (2.5, [3.2, 1.7, 6.1]),
        (7.3, [7.3, 7.3, 7.3]),
        (16.0, [16.0, 9.0, 2.0]),
        (4.0, [0.0, 4.0, 4.0]),
    ];
    for (spacing, name) in Spacing::ALL.iter().zip(Spacing::NAMES) {
        for (inner, outer) in table {
            let (i, o0, o1, o2) = (
                inner.to_string(),
                outer[0].to_string(),
                outer[1].to_string(),
                outer[2].to_string(),
            );
            let s = stats(
                &ctx,
                "tess-triangle",
                &[
                    ("spacing", name),
                    ("inner", &i),
                    ("outer0", &o0),
                    ("outer1", &o1),
                    ("outer2", &o2),
                ],
            )
            .unwrap();
            let want = triangles(outer, inner, *spacing, max);
            let what = format!("{name} inner {inner} outer {outer:?}");
            assert_eq!(s.tessellation_control_patches, Some(1), "{what}");
            assert_eq!(
                s.tessellation_evaluation_invocations,
                Some(want.vertices),
                "{what}: TES invocations"
            );
            assert_eq!(s.clipping_invocations, want.triangles, "{what}: triangles");
        }
    }
    for (inner, outer) in [
        (1.0f32, 1.0f32),
        (2.0, 2.0),
        (3.0, 5.0),
        (8.0, 8.0),
        (1.0, 6.0),
    ] {
        let (i, o) = (inner.to_string(), outer.to_string());
        let s = stats(&ctx, "bezier-patch", &[("inner", &i), ("outer", &o)]).unwrap();
        let want = quads([outer; 4], [inner; 2], Spacing::Equal, max);
        assert_eq!(
            s.tessellation_evaluation_invocations,
            Some(want.vertices),
            "bezier inner {inner} outer {outer}"
        );
        assert_eq!(
            s.clipping_invocations, want.triangles,
            "bezier inner {inner} outer {outer}"
        );
    }
}

#[test]
fn tessellated_points_lie_on_the_cpu_bezier_patch() {
    use renderer::curves::surface::{BezierPatch, Surface};
    use renderer::raster::tessellator::{quads, Spacing};
    use renderer::techniques::ch14::{capture_bezier, BEZIER_CONTROL};
    let ctx = context(AllocatorKind::Gpu);
    if !has_tessellation(&ctx) || !ctx.features().vertex_pipeline_stores {
        return;
    }
    let grid: [[glam::DVec3; 4]; 4] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let p = BEZIER_CONTROL[i + 4 * j];
            glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
        })
    });
    let patch = BezierPatch::bicubic(grid).unwrap();
    let max = ctx.limits().max_tessellation_generation_level;
    for (outer, inner) in [
        ([8.0f32; 4], [8.0f32; 2]),
        ([3.0, 5.0, 2.0, 7.0], [4.0, 6.0]),
    ] {
        let (count, points) = capture_bezier(&ctx, outer, inner).unwrap();
        assert_clean(&ctx);
        let want = quads(outer, inner, Spacing::Equal, max);
        assert_eq!(
            u64::from(count),
            want.vertices,
            "{outer:?} {inner:?}: invocations"
        );
        let mut uvs: Vec<(u32, u32)> = points
            .iter()
            .map(|p| (p.uv[0].to_bits(), p.uv[1].to_bits()))
            .collect();
        uvs.sort_unstable();
        uvs.dedup();
        assert_eq!(uvs.len(), points.len(), "every point once");
        let mut worst = 0.0f64;
        for p in &points {
            let cpu = patch.position(p.uv[0] as f64, p.uv[1] as f64);
            worst = worst.max((cpu - p.position.as_dvec3()).length());
        }
        assert!(worst <= 1e-4, "{outer:?} {inner:?}: worst {worst}");
        eprintln!(
            "{outer:?} {inner:?}: {} points, worst {worst:e}",
            points.len()
        );
    }
}

#[test]
fn gpu_and_cpu_tessellated_teapots_match() {
    let ctx = context(AllocatorKind::Gpu);
    if !has_tessellation(&ctx) {
        return;
    }
    for (level, t) in [("6", 0.0f32), ("12", 1.7)] {
        let cpu = rgba8(render(
            &ctx,
            "teapot",
            &[("level", level)],
            128,
            FileFormat::Png,
            t,
        ));
        let gpu = rgba8(render(
            &ctx,
            "teapot-gpu",
            &[("level", level)],
            128,
            FileFormat::Png,
            t,
        ));
        let (mut outliers, mut worst) = (0usize, 0u8);
        for (a, b) in cpu.pixels().zip(gpu.pixels()) {
            let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
            worst = worst.max(d);
            outliers += usize::from(d > tests::GOLDEN_CHANNEL_TOLERANCE);
        }
        let fraction = outliers as f64 / (128.0 * 128.0);
        assert!(
            fraction <= tests::GOLDEN_OUTLIER_FRACTION,
            "level {level}: {outliers} pixels differ (worst {worst})"
        );
        assert!(
            gpu.pixels().any(|p| p[0] > 120),
            "level {level}: nothing drawn"
        );
        eprintln!("level {level}: {outliers} pixels beyond the golden tolerance, worst {worst}");
    }
}

#[test]
fn curved_triangles_lie_on_the_cpu_pn_and_phong_patches() {
    use glam::DVec3;
    use renderer::curves::pn::{phong, phong_normal, PnTriangle};
    use renderer::raster::tessellator::{triangles, Spacing};
    use renderer::techniques::ch14::{capture_curved, curved_mesh, Curved, CURVED_SHAPES};
    let ctx = context(AllocatorKind::Gpu);
    if !has_tessellation(&ctx) || !ctx.features().vertex_pipeline_stores {
        return;
    }
    let max = ctx.limits().max_tessellation_generation_level;
    for kind in [Curved::Pn, Curved::Phong] {
        for shape in CURVED_SHAPES {
            for (level, alpha) in [(5u32, 1.0f32), (8, 0.6)] {
                let mesh = curved_mesh(shape).unwrap();
                let (count, points) = capture_curved(&ctx, kind, &mesh, level, alpha).unwrap();
                assert_clean(&ctx);
                let patches = (mesh.indices.len() / 3) as u64;
                let per = triangles([level as f32; 3], level as f32, Spacing::Equal, max);
                assert_eq!(
                    u64::from(count),
                    patches * per.vertices,
                    "{kind:?} {shape} {level}"
                );
                let (mut worst_p, mut worst_n) = (0.0f64, 0.0f64);
                for q in &points {
                    let t = q.triangle as usize;
                    let corner = |k: usize| &mesh.vertices[mesh.indices[3 * t + k] as usize];
                    let p: [DVec3; 3] =
                        std::array::from_fn(|k| Vec3::from(corner(k).pos).as_dvec3());
                    let n: [DVec3; 3] =
                        std::array::from_fn(|k| Vec3::from(corner(k).normal).as_dvec3());
                    let [u, v, w] = q.uvw.map(f64::from);
                    let (cp, cn) = match kind {
                        Curved::Pn => {
                            let pn = PnTriangle::new(p, n);
                            (pn.position(u, v, w), pn.normal_bernstein(u, v, w))
                        }
                        Curved::Phong => (
                            phong(p, n, f64::from(alpha), (u, v, w)),
                            phong_normal(n, (u, v, w)),
                        ),
                    };
                    worst_p = worst_p.max((cp - q.position.as_dvec3()).length());
                    worst_n = worst_n.max((cn - q.normal.as_dvec3()).length());
                }
                let what = format!("{kind:?} {shape} level {level} alpha {alpha}");
                assert!(
                    worst_p <= 1e-4 && worst_n <= 1e-4,
                    "{what}: {worst_p} {worst_n}"
                );
                eprintln!(
                    "{what}: {} points, worst {worst_p:e} (position), {worst_n:e} (normal)",
                    points.len()
                );
            }
        }
    }
}

#[test]
fn particles_match_the_cpu_integrator_step_for_step() {
    use renderer::techniques::ch14::{simulate_cpu, simulate_gpu, ParticleKind, PARTICLES};
    let ctx = context(AllocatorKind::Gpu);
    let kinds = if ctx.features().transform_feedback {
        vec![ParticleKind::TransformFeedback, ParticleKind::Compute]
    } else {
        eprintln!("no VK_EXT_transform_feedback: only the compute twin");
        vec![ParticleKind::Compute]
    };
    // A small box, so that walls, corners and damping all happen within 100 steps; corners
    // are hit, so the book's rule and the corrected one part.
    let book = simulate_cpu(PARTICLES, 100, Vec3::splat(0.05), false);
    let fixed = simulate_cpu(PARTICLES, 100, Vec3::splat(0.05), true);
    let parted = book.1.iter().zip(&fixed.1).filter(|(a, b)| a != b).count();
    assert!(
        parted > 10,
        "only {parted} particles differ between the rules"
    );
    for (boxsize, corner_fix) in [(0.05f32, false), (0.05, true)] {
        let (cpu_p, cpu_v) = simulate_cpu(PARTICLES, 100, Vec3::splat(boxsize), corner_fix);
        let (mut bounced, mut moved) = (0, 0);
        for v in &cpu_v {
            bounced += usize::from(v.length() < 0.1 * 3f32.sqrt() * 0.95);
        }
        for p in &cpu_p {
            moved += usize::from(p.length() > 0.0);
        }
        assert!(
            bounced > 100 && moved == PARTICLES as usize,
            "{bounced} damped, {moved} moved"
        );
        for kind in &kinds {
            let (p, v, query) = simulate_gpu(&ctx, *kind, 100, boxsize, corner_fix).unwrap();
            assert_clean(&ctx);
            let worst = p
                .iter()
                .zip(&cpu_p)
                .chain(v.iter().zip(&cpu_v))
                .map(|(a, b)| a.distance(*b))
                .fold(0.0f32, f32::max);
            assert!(
                worst <= 1e-4,
                "{kind:?} box {boxsize} fix {corner_fix}: worst {worst}"
            );
            if let Some([written, needed]) = query {
                assert_eq!(written, u64::from(PARTICLES), "primitives written");
                assert_eq!(needed, u64::from(PARTICLES), "primitives needed");
            }
            eprintln!(
                "{kind:?} box {boxsize} corner-fix {corner_fix}: worst {worst:e}, query {query:?}"
            );
        }
    }
}

#[test]
fn gpu_teapot_points_lie_on_the_cpu_teapot_patches() {
    use renderer::curves::surface::Surface;
    use renderer::curves::teapot::teapot_patches_welded;
    use renderer::techniques::ch14::capture_teapot;
    let ctx = context(AllocatorKind::Gpu);
    if !has_tessellation(&ctx) || !ctx.features().vertex_pipeline_stores {
        return;
    }
    let patches = teapot_patches_welded().unwrap();
    for level in [4u32, 9] {
        let (count, points) = capture_teapot(&ctx, level).unwrap();
        assert_clean(&ctx);
        let per = u64::from(level + 1).pow(2);
        assert_eq!(
            u64::from(count),
            patches.len() as u64 * per,
            "level {level}: invocations"
        );
        let (mut worst_p, mut worst_n, mut normals) = (0.0f64, 0.0f64, 0usize);
        for q in &points {
            let patch = &patches[q.patch as usize];
            let (u, v) = (f64::from(q.uv[0]), f64::from(q.uv[1]));
            worst_p = worst_p.max((patch.position(u, v) - q.position.as_dvec3()).length());
            // Where the patch has a normal (not on its collapsed edges) the shader's is it.
            if let Some(n) = patch.jet(u, v).normal() {
                if patch.jet(u, v).pu.cross(patch.jet(u, v).pv).length() > 1e-3 {
                    worst_n = worst_n.max((n - q.normal.as_dvec3()).length());
                    normals += 1;
                }
            }
        }
        assert!(
            normals * 10 > points.len() * 9,
            "level {level}: {normals} normals compared"
        );
        assert!(worst_p <= 1e-4, "level {level}: position off by {worst_p}");
        assert!(worst_n <= 1e-4, "level {level}: normal off by {worst_n}");
        eprintln!("teapot level {level}: {} points, worst {worst_p:e} (position), {worst_n:e} (normal, {normals} compared)", points.len());
    }
}

#[test]
fn adaptive_teapot_levels_follow_the_projected_edges() {
    use renderer::raster::tessellator::{quads, Spacing};
    use renderer::techniques::ch14::{adaptive_levels, teapot_control_points, teapot_gpu_mvp};
    let ctx = context(AllocatorKind::Gpu);
    if !has_tessellation(&ctx) || !ctx.features().pipeline_statistics_query {
        return;
    }
    let max = ctx.limits().max_tessellation_generation_level;
    let points = teapot_control_points().unwrap();
    // stats() renders one 64x64 frame at t = 0.
    let mvp = teapot_gpu_mvp(1.0, 0.0);
    for target in [2.0f32, 4.0, 9.0] {
        // Bounds: a level within rounding of an integer may round either way.
        let (mut low, mut high) = (0u64, 0u64);
        for patch in points.chunks_exact(16) {
            let outer = adaptive_levels(patch, mvp, [64.0, 64.0], target);
            let count = |nudge: f32| {
                // Clamped levels (1 and 64) are exact; the others may sit on an integer.
                let o = outer.map(|l| if l > 1.0 && l < 64.0 { l + nudge } else { l });
                let inner = [o[1].max(o[3]), o[0].max(o[2])];
                quads(o, inner, Spacing::Equal, max).vertices
            };
            low += count(-1e-3);
            high += count(1e-3);
        }
        let t = target.to_string();
        let s = stats(
            &ctx,
            "teapot-gpu",
            &[("adaptive", "true"), ("target-px", &t)],
        )
        .unwrap();
        let got = s.tessellation_evaluation_invocations.unwrap();
        assert!(
            (low..=high).contains(&got),
            "target {target} px: {got} TES invocations, the projected edges give {low}..={high}"
        );
        eprintln!("adaptive, {target} px a segment: {got} points (CPU {low}..={high})");
    }
}
