//! Checks independent of the goldens: the GPU's pictures against CPU evaluations of the book's
//! geometry (pixel centres tested against the same triangles, barycentric interpolation, a CPU
//! z-buffer).
use glam::{Vec2, Vec3, Vec4};
use renderer::techniques::{ch09, kit, model_at};
use renderer::vk::{AllocatorKind, FileFormat, Pixels};
use tests::{assert_clean, context, depth_loop, render, rgba32f, rgba8};

/// Signed doubled area of (a, b, p): the edge function.
fn edge(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
}

fn inside(t: [Vec2; 3], p: Vec2) -> Option<[f32; 3]> {
    let area = edge(t[0], t[1], t[2]);
    if area == 0.0 {
        return None;
    }
    let w = [
        edge(t[1], t[2], p) / area,
        edge(t[2], t[0], p) / area,
        edge(t[0], t[1], p) / area,
    ];
    w.iter().all(|&x| x > 0.0).then_some(w)
}

/// Pixel centre of (i, j) in the book's OpenGL NDC (y up) for an n×n target.
fn centre_gl(i: u32, j: u32, n: u32) -> Vec2 {
    let h = n as f32 / 2.0;
    Vec2::new((i as f32 + 0.5) / h - 1.0, 1.0 - (j as f32 + 0.5) / h)
}

#[test]
fn triangle_coverage_equals_its_area() {
    let n = 256;
    let img = rgba8(render(
        &context(AllocatorKind::Gpu),
        "triangle",
        &[],
        n,
        FileFormat::Png,
        0.0,
    ));
    let tri = ch09::TRIANGLE.map(|v| Vec2::new(v[0], v[1]));
    let mut gpu = 0;
    let mut mismatches = 0;
    for (i, j, p) in img.enumerate_pixels() {
        let covered = p.0 == [255, 0, 0, 255];
        assert!(
            covered || p.0 == [0, 0, 0, 255],
            "pixel ({i},{j}) is neither red nor black: {:?}",
            p.0
        );
        gpu += covered as u32;
        // No pixel centre lies exactly on this triangle's edges, so the test is unambiguous.
        mismatches += (covered != inside(tri, centre_gl(i, j, n)).is_some()) as u32;
    }
    // Analytic area: half of the NDC square.
    let analytic = (n * n) as f64 / 2.0;
    assert_eq!(
        mismatches, 0,
        "GPU coverage differs from the CPU at {mismatches} pixel centres"
    );
    assert!(
        (gpu as f64 - analytic).abs() / analytic < 0.01,
        "covered {gpu}, analytic {analytic}"
    );
}

#[test]
fn colors_are_barycentric_interpolations() {
    let n = 128;
    let img = rgba32f(render(
        &context(AllocatorKind::Gpu),
        "interpolation",
        &[],
        n,
        FileFormat::Exr,
        0.0,
    ));
    let tri = ch09::RGB_TRIANGLE.map(|v| Vec2::new(v[0], v[1]));
    let colors = ch09::RGB_TRIANGLE.map(|v| Vec3::new(v[3], v[4], v[5]));
    let mut checked = 0;
    let mut worst = 0.0f32;
    for (i, j, p) in img.enumerate_pixels() {
        if let Some(w) = inside(tri, centre_gl(i, j, n)) {
            let expect = colors[0] * w[0] + colors[1] * w[1] + colors[2] * w[2];
            let got = Vec3::new(p[0], p[1], p[2]);
            worst = worst.max((got - expect).abs().max_element());
            checked += 1;
        }
    }
    assert!(checked > 7000, "only {checked} pixels inside");
    // Float target, linear values: only interpolation arithmetic separates GPU and CPU.
    assert!(worst < 1e-3, "worst channel error {worst}");
}

#[test]
fn torus_silhouette_matches_a_cpu_projection_of_its_vertices() {
    let n = 128u32;
    let time = 0.7;
    let img = rgba8(render(
        &context(AllocatorKind::Gpu),
        "torus",
        &[],
        n,
        FileFormat::Png,
        time,
    ));
    let mesh = kit::book_torus();
    let cam = kit::torus_camera();
    let mvp = cam.projection_vulkan(1.0) * cam.view() * model_at(time);
    let screen: Vec<Vec2> = mesh
        .vertices
        .iter()
        .map(|v| {
            let c = mvp * Vec4::new(v.pos[0], v.pos[1], v.pos[2], 1.0);
            // Vulkan NDC is already y-down: framebuffer = (ndc + 1) / 2 · size.
            Vec2::new(
                (c.x / c.w + 1.0) * 0.5 * n as f32,
                (c.y / c.w + 1.0) * 0.5 * n as f32,
            )
        })
        .collect();
    let mut cpu = vec![false; (n * n) as usize];
    for t in mesh.indices.chunks_exact(3) {
        let tri = [
            screen[t[0] as usize],
            screen[t[1] as usize],
            screen[t[2] as usize],
        ];
        let lo = tri
            .iter()
            .fold(Vec2::splat(f32::MAX), |a, &b| a.min(b))
            .max(Vec2::ZERO);
        let hi = tri
            .iter()
            .fold(Vec2::splat(f32::MIN), |a, &b| a.max(b))
            .min(Vec2::splat(n as f32 - 1.0));
        for y in lo.y as u32..=hi.y as u32 {
            for x in lo.x as u32..=hi.x as u32 {
                let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                if inside(tri, p).is_some() || inside([tri[0], tri[2], tri[1]], p).is_some() {
                    cpu[(y * n + x) as usize] = true;
                }
            }
        }
    }
    let at = |x: i64, y: i64| {
        x >= 0 && y >= 0 && x < n as i64 && y < n as i64 && cpu[(y * n as i64 + x) as usize]
    };
    let (mut covered, mut mismatches) = (0, 0);
    for (x, y, p) in img.enumerate_pixels() {
        let gpu = p.0 != [0, 0, 0, 255];
        let c = cpu[(y * n + x) as usize];
        covered += c as u32;
        if gpu != c {
            mismatches += 1;
            // A disagreement may only sit on the silhouette: a pixel whose neighbourhood the
            // CPU sees both in and out (sub-pixel snapping of vertices moves edges slightly).
            let (x, y) = (x as i64, y as i64);
            let ring: Vec<bool> = (-1..=1)
                .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                .map(|(dx, dy)| at(x + dx, y + dy))
                .collect();
            assert!(
                ring.iter().any(|&v| v) && ring.iter().any(|&v| !v),
                "pixel ({x},{y}) differs away from the silhouette"
            );
        }
    }
    assert!(covered > 2000, "torus covers only {covered} pixels");
    assert!(
        mismatches as f64 <= 0.01 * covered as f64,
        "{mismatches} of {covered} silhouette pixels differ"
    );
}

/// The depth read back (and written to EXR) equals a CPU z-buffer of the same triangles:
/// Vulkan's window z is z_clip / w_clip, affine across each triangle in screen space.
#[test]
fn torus_depth_matches_a_cpu_z_buffer() {
    let n = 64u32;
    let time = 0.3;
    let ctx = context(AllocatorKind::Gpu);
    let mut fl = depth_loop(&ctx, "torus", n);
    fl.submit(time).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    drop(fl);
    assert_clean(&ctx);
    let Some(Pixels::Depth { values, .. }) = r.depth.clone() else {
        panic!("no depth came back: {:?}", r.depth.is_some());
    };
    let color = rgba8(r.image.unwrap().into_pixels().unwrap());

    let mesh = kit::book_torus();
    let cam = kit::torus_camera();
    let mvp = cam.projection_vulkan(1.0) * cam.view() * model_at(time);
    let win: Vec<Vec3> = mesh
        .vertices
        .iter()
        .map(|v| {
            let c = mvp * Vec4::new(v.pos[0], v.pos[1], v.pos[2], 1.0);
            Vec3::new(
                (c.x / c.w + 1.0) * 0.5 * n as f32,
                (c.y / c.w + 1.0) * 0.5 * n as f32,
                c.z / c.w,
            )
        })
        .collect();
    let mut zbuf = vec![1.0f32; (n * n) as usize];
    for t in mesh.indices.chunks_exact(3) {
        let v = [win[t[0] as usize], win[t[1] as usize], win[t[2] as usize]];
        let tri = v.map(|p| Vec2::new(p.x, p.y));
        for y in 0..n {
            for x in 0..n {
                let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                // Either winding: the depth buffer keeps the nearest surface anyway.
                let w = inside(tri, p)
                    .or_else(|| inside([tri[0], tri[2], tri[1]], p).map(|w| [w[0], w[2], w[1]]));
                if let Some(w) = w {
                    let z = v[0].z * w[0] + v[1].z * w[1] + v[2].z * w[2];
                    let i = (y * n + x) as usize;
                    zbuf[i] = zbuf[i].min(z);
                }
            }
        }
    }
    let (mut covered, mut edge_mismatch, mut worst) = (0, 0, 0.0f32);
    for (i, (&gpu, &cpu)) in values.iter().zip(&zbuf).enumerate() {
        let lit = color.as_raw()[i * 4..i * 4 + 3].iter().any(|&c| c > 0);
        // Background: the clear value exactly, and nothing drawn in color.
        if gpu == 1.0 {
            assert!(!lit, "pixel {i}: depth 1 (cleared) but color drawn");
        } else {
            assert!(gpu > 0.0 && gpu < 1.0, "pixel {i}: depth {gpu}");
            covered += 1;
        }
        if (gpu == 1.0) != (cpu == 1.0) {
            edge_mismatch += 1; // pixel centres exactly on a silhouette edge
        } else if gpu < 1.0 {
            worst = worst.max((gpu - cpu).abs());
        }
    }
    assert!(covered > 500, "only {covered} pixels covered");
    assert!(edge_mismatch <= 4, "{edge_mismatch} coverage mismatches");
    assert!(worst < 1e-4, "worst depth difference {worst}");

    // The EXR writer keeps the values (replicated into R, G, B).
    let path = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("torus-depth.exr");
    renderer::vk::readback::save(r.depth.as_ref().unwrap(), &path).unwrap();
    let exr = image::open(&path).unwrap().to_rgb32f();
    assert_eq!(exr.dimensions(), (n, n));
    for (p, &z) in exr.pixels().zip(&values) {
        assert!(p.0 == [z, z, z], "EXR {:?} vs depth {z}", p.0);
    }
}
