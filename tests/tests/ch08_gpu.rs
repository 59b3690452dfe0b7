//! Chapter 8 on the GPU against the CPU: `depth-complexity` (8.1.2) per pixel against the
//! reference rasterizer's coverage count; `painter` (8.5.1-8.5.2): BSP order equals the
//! z-buffer, the painter's order cannot; `occlusion-query` (8.8): box sample counts against
//! the reference rasterizer, and culling that never changes the image; `hzb-culling` (8.4):
//! the instances the GPU keeps are those `raster::zpyramid` keeps; `portals` (8.6-8.7): rooms
//! culled through portals or by the PVS leave the image unchanged and contain every room a
//! brute-force ray fan sees.
use glam::Vec4;
use renderer::raster::clip::Vertex;
use renderer::raster::depth::DepthFormat;
use renderer::raster::reference::{CullMode, FrontFace, Rasterizer};
use renderer::techniques::ch08::{
    box_matrix, query_camera, query_object_mesh, query_object_model, query_occluders, world_box,
    QUERY_GRID,
};
use renderer::techniques::ch08::{
    complexity_camera, complexity_mesh, complexity_model, painter_camera, painter_model,
    painter_order, painter_scene, PainterKey, COMPLEXITY_OBJECTS,
};
use renderer::techniques::ch08::{
    hzb_camera, hzb_instances, hzb_occluders, hzb_selected_occluders,
};
use renderer::techniques::ch08::{portal_level, portal_wedge};
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render, rgba32f, rgba8};

/// The row of tori through the CPU reference rasterizer: the per-pixel number of fragments
/// (no depth test decides what is counted), back faces culled or not.
fn cpu_complexity(n: u32, t: f32, cull: CullMode) -> Vec<u32> {
    let mesh = complexity_mesh();
    let camera = complexity_camera();
    let vp = camera.projection_vulkan(1.0) * camera.view();
    let mut r = Rasterizer::new(n, n, DepthFormat::Float32).unwrap();
    r.cull = cull;
    r.front_face = FrontFace::CounterClockwise;
    for i in 0..COMPLEXITY_OBJECTS {
        let mvp = vp * complexity_model(i, t);
        let verts: Vec<Vertex<0>> = mesh
            .vertices
            .iter()
            .map(|v| Vertex::new(mvp * Vec4::new(v.pos[0], v.pos[1], v.pos[2], 1.0), []))
            .collect();
        let s = r.draw_indexed(&verts, &mesh.indices, |_| Vec4::ONE);
        assert_eq!(s.invalid, 0);
    }
    r.coverage().to_vec()
}

/// The GPU's count per pixel equals the CPU's coverage count except where a triangle edge
/// runs through a pixel centre (sub-pixel snapping): there by one, on few pixels.
#[test]
fn depth_complexity_equals_the_reference_rasterizers_count() {
    let ctx = context(AllocatorKind::Gpu);
    let (n, t) = (128u32, 0.5f32);
    for (cull, mode) in [("back", CullMode::Back), ("none", CullMode::None)] {
        let gpu = rgba32f(render(
            &ctx,
            "depth-complexity",
            &[("show", "count"), ("cull", cull)],
            n,
            FileFormat::Exr,
            t,
        ));
        let cpu = cpu_complexity(n, t, mode);
        let (mut off_by_one, mut total_gpu, mut total_cpu, mut deepest) = (0u32, 0u64, 0u64, 0u32);
        for (i, &c) in cpu.iter().enumerate() {
            let g = gpu.as_raw()[i * 4];
            assert_eq!(g.fract(), 0.0, "cull={cull} pixel {i}: count {g}");
            let g = g as u32;
            total_gpu += u64::from(g);
            total_cpu += u64::from(c);
            deepest = deepest.max(c);
            match g.abs_diff(c) {
                0 => {}
                1 => off_by_one += 1,
                d => panic!("cull={cull} pixel {i}: GPU {g}, CPU {c} (by {d})"),
            }
        }
        eprintln!(
            "cull={cull}: {total_gpu} fragments on the GPU, {total_cpu} on the CPU, {off_by_one} pixels off by one, deepest {deepest}"
        );
        assert!(
            deepest >= 6,
            "cull={cull}: the scene is too shallow ({deepest})"
        );
        assert!(
            off_by_one * 100 <= n * n,
            "cull={cull}: {off_by_one} pixels off by one"
        );
        let rel = (total_gpu as f64 - total_cpu as f64).abs() / total_cpu as f64;
        assert!(
            rel < 0.002,
            "cull={cull}: totals {total_gpu} vs {total_cpu}"
        );
    }
}

/// 8.1.1 on closed objects: a projector crosses as many back faces as front faces, so culling
/// back faces halves the count (up to silhouette pixels).
#[test]
fn culling_back_faces_halves_the_complexity_of_closed_objects() {
    let (n, t) = (128u32, 0.5f32);
    let front: u64 = cpu_complexity(n, t, CullMode::Back)
        .iter()
        .map(|&c| u64::from(c))
        .sum();
    let all: u64 = cpu_complexity(n, t, CullMode::None)
        .iter()
        .map(|&c| u64::from(c))
        .sum();
    let ratio = front as f64 / all as f64;
    assert!((ratio - 0.5).abs() < 0.01, "front/all = {ratio:.4}");
}

/// Pixels where two renders differ, leaving out those next to a colour edge of `reference`
/// (rasterization of the BSP's cut pieces may move an edge pixel).
fn differing(a: &image::RgbaImage, reference: &image::RgbaImage) -> (u32, u32) {
    let (w, h) = reference.dimensions();
    let (mut inner, mut edge) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            if a.get_pixel(x, y) == reference.get_pixel(x, y) {
                continue;
            }
            let c = reference.get_pixel(x, y);
            let near_edge = (-1i32..=1).any(|dy| {
                (-1i32..=1).any(|dx| {
                    let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                    nx >= 0
                        && ny >= 0
                        && (nx as u32) < w
                        && (ny as u32) < h
                        && reference.get_pixel(nx as u32, ny as u32) != c
                })
            });
            if near_edge {
                edge += 1;
            } else {
                inner += 1;
            }
        }
    }
    (inner, edge)
}

/// At several rotations: the BSP's back-to-front order, drawn without a depth buffer, gives
/// the z-buffer's image; the painter's order (either key) gets a crossing of the cycle wrong.
#[test]
fn bsp_order_equals_the_z_buffer_and_the_painter_fails_on_the_cycle() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 160u32;
    for t in [0.0f32, 0.5, 4.0, 9.0] {
        let shot =
            |sets: &[(&str, &str)]| rgba8(render(&ctx, "painter", sets, n, FileFormat::Png, t));
        let zbuffer = shot(&[("order", "zbuffer")]);
        let bsp = shot(&[("order", "bsp")]);
        let (inner, edge) = differing(&bsp, &zbuffer);
        assert_eq!(
            inner, 0,
            "t={t}: the BSP order differs from the z-buffer inside polygons"
        );
        assert!(edge < n * 2, "t={t}: {edge} edge pixels differ");
        for key in ["center", "min"] {
            let painter = shot(&[("order", "painter"), ("key", key)]);
            let (inner, _) = differing(&painter, &zbuffer);
            assert!(
                inner > 50,
                "t={t} key={key}: the painter's image is right ({inner} pixels differ)"
            );
        }
    }
}

/// The painter's order is by decreasing distance: farthest key first.
#[test]
fn the_painter_draws_the_farthest_first() {
    let polygons: Vec<_> = painter_scene().into_iter().map(|(p, _)| p).collect();
    let camera = painter_camera();
    let mv = camera.view() * painter_model(0.5);
    for key in [PainterKey::Center, PainterKey::Min] {
        let order = painter_order(&polygons, mv, key);
        let depth = |i: usize| {
            let z: Vec<f32> = polygons[i]
                .vertices
                .iter()
                .map(|&v| -mv.transform_point3(v).z)
                .collect();
            match key {
                PainterKey::Center => z.iter().sum::<f32>() / z.len() as f32,
                PainterKey::Min => z.iter().copied().fold(f32::INFINITY, f32::min),
            }
        };
        let d: Vec<f32> = order.iter().map(|&i| depth(i)).collect();
        assert!(d.windows(2).all(|w| w[0] >= w[1]), "{key:?}: {d:?}");
        // The floor, farthest below everything, comes first.
        assert_eq!(order[0], 3, "{key:?}");
    }
}

/// A frame loop over `name` with `sets` (PNG colour, no depth readback).
fn frame_loop(
    ctx: &renderer::vk::Context,
    name: &str,
    sets: &[(&str, &str)],
    n: u32,
) -> renderer::frames::FrameLoop {
    tests::frame_loop_with(ctx, name, sets, n, false)
}

/// Triangles of `mesh` under `mvp` as reference-rasterizer vertices.
fn clip_vertices(mesh: &renderer::mesh::Mesh, mvp: glam::Mat4) -> Vec<Vertex<0>> {
    mesh.vertices
        .iter()
        .map(|v| Vertex::new(mvp * Vec4::new(v.pos[0], v.pos[1], v.pos[2], 1.0), []))
        .collect()
}

/// `cull=boxes precise=true`, one frame: each object's box query counts the samples of the
/// box (both faces) that pass the strict-less depth test against the walls: the reference
/// rasterizer's count of the same box over the same walls.
#[test]
fn box_queries_count_the_samples_the_reference_rasterizer_passes() {
    let ctx = context(AllocatorKind::Gpu);
    if !ctx.features().occlusion_query_precise {
        eprintln!("skipped: no occlusionQueryPrecise on this device");
        return;
    }
    let (n, t) = (128u32, 0.5f32);
    let mut fl = frame_loop(
        &ctx,
        "occlusion-query",
        &[("cull", "boxes"), ("precise", "true")],
        n,
    );
    fl.submit(t).unwrap();
    fl.finish().unwrap();
    let results = fl.results().unwrap();
    drop(fl);
    tests::assert_clean(&ctx);
    let samples: Vec<u64> = results["last_samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(samples.len(), QUERY_GRID * QUERY_GRID);

    let camera = query_camera();
    let vp = camera.projection_vulkan(1.0) * camera.view();
    let mut walls = Rasterizer::new(n, n, DepthFormat::Float32).unwrap();
    walls.cull = CullMode::Back;
    for (lo, hi) in query_occluders() {
        let m = renderer::mesh::Mesh::cube(lo, hi - lo);
        walls.draw_indexed(&clip_vertices(&m, vp), &m.indices, |_| Vec4::ONE);
    }
    let (lo, hi) = query_object_mesh().bounds();
    let local = renderer::spatial::Aabb::new(lo, hi);
    let unit = renderer::mesh::Mesh::cube(glam::Vec3::ZERO, glam::Vec3::ONE);
    let (mut hidden, mut worst) = (0, 0.0f64);
    for (i, &gpu) in samples.iter().enumerate() {
        let b = world_box(&local, query_object_model(i, t));
        let cpu = {
            let mut total = 0;
            for tri in unit.indices.chunks_exact(3) {
                let mut r = walls.clone();
                r.cull = CullMode::None;
                total += r
                    .draw_indexed(&clip_vertices(&unit, vp * box_matrix(&b)), tri, |_| {
                        Vec4::ONE
                    })
                    .depth_passed;
            }
            total
        };
        assert_eq!(
            gpu == 0,
            cpu == 0,
            "object {i}: GPU {gpu} samples, CPU {cpu}"
        );
        hidden += usize::from(cpu == 0);
        let rel = (gpu as f64 - cpu as f64).abs() / (cpu.max(1) as f64);
        assert!(
            rel <= 0.02 || gpu.abs_diff(cpu) <= 3,
            "object {i}: GPU {gpu}, CPU {cpu}"
        );
        worst = worst.max(rel);
    }
    eprintln!(
        "box queries: {hidden} of {} hidden on both, worst relative difference {worst:.4}",
        samples.len()
    );
    assert!(
        hidden >= 10,
        "only {hidden} boxes hidden: the walls hide too little"
    );
    assert!(
        hidden < samples.len() - 10,
        "{hidden} boxes hidden: too much"
    );
}

/// CHC-style culling, frames at a fixed time: once every slot has results, hidden objects
/// are skipped and the image is still exactly the one drawn without culling.
#[test]
fn chc_culls_objects_without_changing_the_image() {
    let ctx = context(AllocatorKind::Gpu);
    let (n, t) = (128u32, 0.5f32);
    let reference = rgba8(render(
        &ctx,
        "occlusion-query",
        &[("cull", "none")],
        n,
        FileFormat::Png,
        t,
    ));
    for cull in ["chc", "boxes"] {
        let mut fl = frame_loop(&ctx, "occlusion-query", &[("cull", cull)], n);
        let mut last = None;
        for _ in 0..10 {
            if let Some(r) = fl.submit(t).unwrap() {
                last = Some(r);
            }
        }
        let mut rest = fl.finish().unwrap();
        let last = rest.pop().or(last).unwrap();
        let results = fl.results().unwrap();
        drop(fl);
        tests::assert_clean(&ctx);
        let image = rgba8(last.image.unwrap().into_pixels().unwrap());
        assert!(
            image == reference,
            "cull={cull}: the culled image differs from drawing everything"
        );
        let frames = results["frames"].as_array().unwrap();
        let end = &frames[frames.len() - 1];
        let culled = end["culled"].as_u64().unwrap();
        eprintln!(
            "cull={cull}: last frame drew {} and culled {culled}",
            end["drawn"]
        );
        assert!(culled >= 10, "cull={cull}: only {culled} culled");
        assert_eq!(
            frames[0]["culled"].as_u64(),
            Some(0),
            "nothing is known before the first results"
        );
    }
}

/// The CPU side of the HZB test: the walls' depth from the reference rasterizer, its
/// `ZPyramid`, and per instance the box's screen rectangle and nearest depth tested at the
/// level where the rectangle spans at most 2×2 cells (what `test_to_level` answers there is
/// what a full descent to that level proves).
fn cpu_hzb_visible(n: u32, instances: u32, occluders: &[usize]) -> Vec<bool> {
    use renderer::raster::zpyramid::{Occlusion, ZPyramid};
    use renderer::raster::PixelRect;
    let camera = hzb_camera();
    let vp = camera.projection_vulkan(1.0) * camera.view();
    let mut walls = Rasterizer::new(n, n, DepthFormat::Float32).unwrap();
    walls.cull = CullMode::Back;
    for (i, (lo, hi)) in hzb_occluders().into_iter().enumerate() {
        if !occluders.contains(&i) {
            continue;
        }
        let m = renderer::mesh::Mesh::cube(lo, hi - lo);
        walls.draw_indexed(&clip_vertices(&m, vp), &m.indices, |_| Vec4::ONE);
    }
    let pyramid = ZPyramid::from_depth_buffer(walls.depth()).unwrap();
    hzb_instances(instances)
        .iter()
        .map(|s| {
            let (c, r) = (s.truncate(), s.w);
            let (lo, hi) = (c - glam::Vec3::splat(r), c + glam::Vec3::splat(r));
            let mut nlo = glam::Vec3::splat(1e30);
            let mut nhi = glam::Vec3::splat(-1e30);
            for k in 0..8 {
                let p = glam::Vec3::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                );
                let q = vp * p.extend(1.0);
                if q.w <= 0.0 {
                    return true;
                }
                let d = q.truncate() / q.w;
                nlo = nlo.min(d);
                nhi = nhi.max(d);
            }
            let f0 = (nlo.truncate() + 1.0) * 0.5 * n as f32;
            let f1 = (nhi.truncate() + 1.0) * 0.5 * n as f32;
            let rect = PixelRect::new(
                f0.x.floor().max(-1.0) as i32,
                f0.y.floor().max(-1.0) as i32,
                (f1.x.floor() as i32).saturating_add(1),
                (f1.y.floor() as i32).saturating_add(1),
            );
            // The finest level at which the clamped rectangle spans at most 2×2 cells.
            let (x0, y0) = (
                rect.x0.clamp(0, n as i32 - 1),
                rect.y0.clamp(0, n as i32 - 1),
            );
            let (x1, y1) = (
                (rect.x1 - 1).clamp(0, n as i32 - 1),
                (rect.y1 - 1).clamp(0, n as i32 - 1),
            );
            let mut level = 0;
            while level + 1 < pyramid.level_count()
                && ((x1 >> level) - (x0 >> level) > 1 || (y1 >> level) - (y0 >> level) > 1)
            {
                level += 1;
            }
            matches!(
                pyramid.test_to_level(rect, nlo.z, level),
                Occlusion::Visible { .. }
            )
        })
        .collect()
}

/// The GPU's verdicts equal the CPU pyramid's on the same walls, and culling leaves the image
/// as drawing every instance does.
#[test]
fn hzb_keeps_what_the_cpu_pyramid_keeps() {
    let ctx = context(AllocatorKind::Gpu);
    let (n, count) = (128u32, 4096u32);
    let sets_count = count.to_string();
    let run = |cull: &str, draw: &str| {
        let mut fl = frame_loop(
            &ctx,
            "hzb-culling",
            &[
                ("instances", sets_count.as_str()),
                ("cull", cull),
                ("draw", draw),
            ],
            n,
        );
        fl.submit(0.0).unwrap();
        let r = fl.finish().unwrap().pop().unwrap();
        let results = fl.results().unwrap();
        drop(fl);
        tests::assert_clean(&ctx);
        (rgba8(r.image.unwrap().into_pixels().unwrap()), results)
    };
    let (culled_image, culled) = run("true", "count");
    let (all_image, all) = run("false", "count");
    assert_eq!(all["drawn"].as_u64(), Some(u64::from(count)));
    assert!(culled_image == all_image, "culling changed the image");
    // The fallback path (one command per instance, instanceCount 0 or 1) draws the same.
    let (multi_image, multi) = run("true", "multi");
    assert!(
        multi_image == culled_image,
        "draw=multi differs from draw=count"
    );
    assert_eq!(multi["visible"], culled["visible"]);
    let gpu: Vec<bool> = culled["visible"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64() == Some(1))
        .collect();
    if let Some(c) = culled["draw_count"].as_u64() {
        assert_eq!(
            c as usize,
            gpu.iter().filter(|&&v| v).count(),
            "indirect count"
        );
    }
    let cpu = cpu_hzb_visible(n, count, &hzb_selected_occluders(0));
    let differ: Vec<usize> = (0..gpu.len()).filter(|&i| gpu[i] != cpu[i]).collect();
    let kept = cpu.iter().filter(|&&v| v).count();
    eprintln!(
        "hzb: GPU keeps {}, CPU keeps {kept} of {count}; {} differ",
        gpu.iter().filter(|&&v| v).count(),
        differ.len()
    );
    assert!(
        differ.is_empty(),
        "instances judged differently: {differ:?}"
    );
    assert!(
        kept * 3 < count as usize,
        "only {} culled",
        count as usize - kept
    );
}

/// The rooms each culling mode drew in a one-frame render at `t`, and the image.
fn portal_frame(
    ctx: &renderer::vk::Context,
    cull: &str,
    n: u32,
    t: f32,
) -> (image::RgbaImage, Vec<usize>) {
    let mut fl = frame_loop(ctx, "portals", &[("cull", cull)], n);
    fl.submit(t).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    let results = fl.results().unwrap();
    drop(fl);
    tests::assert_clean(ctx);
    let cells = results["frames"][0]["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap() as usize)
        .collect();
    (rgba8(r.image.unwrap().into_pixels().unwrap()), cells)
}

/// At several view directions: the rooms drawn through portals contain every room a dense
/// ray fan reaches, lie inside the eye room's PVS, and the image equals drawing all rooms.
#[test]
fn portal_culling_draws_what_is_seen_and_nothing_changes() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 96u32;
    let level = portal_level().unwrap();
    let mut fewest = usize::MAX;
    for t in [0.0f32, 2.0, 4.5, 7.0, 11.0, 15.0] {
        let (all_image, all) = portal_frame(&ctx, "none", n, t);
        assert_eq!(all.len(), level.cells().len());
        let (portal_image, portal) = portal_frame(&ctx, "portals", n, t);
        let (pvs_image, pvs) = portal_frame(&ctx, "pvs", n, t);
        assert!(
            portal_image == all_image,
            "t={t}: portal culling changed the image"
        );
        assert!(
            pvs_image == all_image,
            "t={t}: PVS culling changed the image"
        );
        let rays = level.visible_by_rays(portal_wedge(t, 1.0), 20_000);
        assert!(
            rays.iter().all(|c| portal.contains(c)),
            "t={t}: rays see {rays:?}, portals {portal:?}"
        );
        assert!(
            portal.iter().all(|c| pvs.contains(c)),
            "t={t}: portals {portal:?} outside the PVS {pvs:?}"
        );
        fewest = fewest.min(portal.len());
    }
    assert!(
        fewest < level.cells().len() / 2,
        "portals never culled much ({fewest} rooms)"
    );
}

/// 8.1.4 selection: from the eye, wall 0 subtends the largest angle (about 45.5°, then wall 1
/// 43.8°, wall 2 33.5°), so `occluders=1` renders it and the ground into the pyramid; the
/// GPU then keeps exactly what the CPU pyramid of those keeps, a superset of what all walls
/// keep, and the image is unchanged.
#[test]
fn hzb_with_selected_occluders_culls_conservatively() {
    assert_eq!(hzb_selected_occluders(1), vec![0, 3]);
    assert_eq!(hzb_selected_occluders(2), vec![0, 1, 3]);
    assert_eq!(hzb_selected_occluders(0), vec![0, 1, 2, 3]);
    let ctx = context(AllocatorKind::Gpu);
    let (n, count) = (128u32, 4096u32);
    let run = |sets: &[(&str, &str)]| {
        let mut fl = frame_loop(&ctx, "hzb-culling", sets, n);
        fl.submit(0.0).unwrap();
        let r = fl.finish().unwrap().pop().unwrap();
        let results = fl.results().unwrap();
        drop(fl);
        tests::assert_clean(&ctx);
        let visible: Vec<bool> = results["visible"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64() == Some(1))
            .collect();
        (rgba8(r.image.unwrap().into_pixels().unwrap()), visible)
    };
    let (one_image, one) = run(&[("occluders", "1")]);
    let (all_image, _) = run(&[("cull", "false")]);
    assert!(
        one_image == all_image,
        "culling against one wall changed the image"
    );
    assert_eq!(one, cpu_hzb_visible(n, count, &[0, 3]));
    let every = cpu_hzb_visible(n, count, &hzb_selected_occluders(0));
    assert!(
        every.iter().zip(&one).all(|(&e, &o)| !e || o),
        "fewer occluders culled more"
    );
    let (k1, k_all) = (
        one.iter().filter(|&&v| v).count(),
        every.iter().filter(|&&v| v).count(),
    );
    eprintln!("hzb occluders=1 keeps {k1}, all walls keep {k_all}");
    assert!(k1 > k_all, "the other walls hid nothing more");
}
