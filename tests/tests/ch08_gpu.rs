//! Chapter 8 on the GPU against the CPU: `depth-complexity` (8.1.2) per pixel against the
//! reference rasterizer's coverage count; `painter` (8.5.1-8.5.2): BSP order equals the
//! z-buffer, the painter's order cannot.
use glam::Vec4;
use renderer::raster::clip::Vertex;
use renderer::raster::depth::DepthFormat;
use renderer::raster::reference::{CullMode, FrontFace, Rasterizer};
use renderer::techniques::ch08::{
    complexity_camera, complexity_mesh, complexity_model, painter_camera, painter_model,
    painter_order, painter_scene, PainterKey, COMPLEXITY_OBJECTS,
};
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
