//! lavapipe against ashlar's CPU reference rasterizer (`renderer::raster::reference`): the same
//! clip-space triangles, the same viewport, culling and strict depth test, compared pixel by
//! pixel for coverage and depth.
//!
//! Both sample at pixel centres with the top-left rule, but on differently snapped vertices
//! (lavapipe: 8 sub-pixel bits; the reference: 1/256 pixel, in `f64` from `f32` positions
//! rounded differently), so a pixel whose centre lies within a rounding distance of an edge may
//! come out either way. Such a pixel sits on the silhouette of the CPU coverage: it has a
//! 4-neighbour whose CPU coverage differs. Every coverage mismatch must be of that kind, and
//! there may be only a few of them.
use glam::Vec4;
use renderer::raster::{CullMode, DepthFormat, FrontFace, Rasterizer, Vertex};
use renderer::techniques::{ch09, kit, model_at};
use renderer::vk::{AllocatorKind, FileFormat, Pixels};
use tests::{assert_clean, context, depth_loop, render, rgba8};

/// |GPU depth − CPU depth| allowed everywhere both cover a pixel (float interpolation).
const DEPTH_TOLERANCE: f32 = 1e-5;
/// Plus this many pixels times the local depth slope: the two snap vertices to 1/256 pixel
/// independently, so a triangle's depth plane may shift by up to 1/256 px along each axis; the
/// factor 2 covers the tilt of thin (near-silhouette) triangles whose vertices moved unequally
/// and a slope estimated from neighbouring pixels. (Measured: at most 0.0035 px beyond the 1e-5.)
const SNAP_SHIFT: f32 = 2.0 / 256.0;
/// Coverage mismatches allowed, as a fraction of the pixels the CPU covers.
const COVERAGE_MISMATCH_FRACTION: f64 = 0.01;

/// How the GPU coverage differs from the CPU's: the mismatching pixels, each checked to lie on
/// the CPU coverage's silhouette.
struct CoverageDiff {
    covered: usize,
    mismatches: Vec<(u32, u32)>,
}

fn compare_coverage(cpu: &[bool], gpu: &[bool], n: u32) -> CoverageDiff {
    assert_eq!(cpu.len(), (n * n) as usize);
    assert_eq!(gpu.len(), cpu.len());
    let at = |x: i64, y: i64| -> Option<bool> {
        (x >= 0 && y >= 0 && x < n as i64 && y < n as i64).then(|| cpu[(y * n as i64 + x) as usize])
    };
    let mut mismatches = Vec::new();
    for y in 0..n {
        for x in 0..n {
            let i = (y * n + x) as usize;
            if cpu[i] == gpu[i] {
                continue;
            }
            let (xi, yi) = (x as i64, y as i64);
            // Outside the target counts as uncovered (the viewport edge is a silhouette too).
            let on_silhouette = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|&(dx, dy)| at(xi + dx, yi + dy).unwrap_or(false) != cpu[i]);
            assert!(
                on_silhouette,
                "pixel ({x},{y}): GPU {} CPU {} away from the CPU silhouette",
                gpu[i], cpu[i]
            );
            mismatches.push((x, y));
        }
    }
    CoverageDiff {
        covered: cpu.iter().filter(|&&c| c).count(),
        mismatches,
    }
}

/// |∂z/∂x| + |∂z/∂y| per pixel at (x, y), from the CPU depth of covered 4-neighbours (central
/// differences, one-sided at the coverage boundary, 0 for an isolated pixel).
fn depth_slope(depth: &renderer::raster::DepthBuffer, x: u32, y: u32) -> f32 {
    let at = |dx: i64, dy: i64| {
        let (x, y) = (x as i64 + dx, y as i64 + dy);
        if x < 0 || y < 0 {
            return None;
        }
        depth.depth(x as u32, y as u32).filter(|&z| z < 1.0)
    };
    let Some(c) = at(0, 0) else { return 0.0 };
    let axis = |a: Option<f32>, b: Option<f32>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() / 2.0,
        (Some(a), None) | (None, Some(a)) => (a - c).abs(),
        (None, None) => 0.0,
    };
    axis(at(1, 0), at(-1, 0)) + axis(at(0, 1), at(0, -1))
}

/// Renders the torus at `time` with depth read back; returns (depth values, colour covered).
fn gpu_torus(n: u32, times: &[f32]) -> Vec<(f32, Vec<f32>, Vec<bool>)> {
    let ctx = context(AllocatorKind::Gpu);
    let mut fl = depth_loop(&ctx, "torus", n);
    let mut results = Vec::new();
    for &t in times {
        results.extend(fl.submit(t).unwrap());
    }
    results.extend(fl.finish().unwrap());
    drop(fl);
    assert_clean(&ctx);
    assert_eq!(results.len(), times.len());
    results
        .into_iter()
        .map(|r| {
            let Some(Pixels::Depth { values, .. }) = r.depth else {
                panic!("no depth came back at time {}", r.time);
            };
            let color = rgba8(r.image.unwrap().into_pixels().unwrap());
            let lit = color
                .pixels()
                .map(|p| p.0[..3].iter().any(|&c| c > 0))
                .collect();
            (r.time, values, lit)
        })
        .collect()
}

/// The torus technique's triangles through the CPU reference: clip = P·V·M·v, back faces
/// culled with counter-clockwise front faces (GraphicsPipelineDesc's default front face and
/// mesh_scene's CullModeFlags::BACK), strict less depth test into a float depth buffer.
fn cpu_torus(n: u32, time: f32) -> Rasterizer {
    let mesh = kit::book_torus();
    let cam = kit::torus_camera();
    let mvp = cam.projection_vulkan(1.0) * cam.view() * model_at(time);
    let verts: Vec<Vertex<0>> = mesh
        .vertices
        .iter()
        .map(|v| Vertex::new(mvp * Vec4::new(v.pos[0], v.pos[1], v.pos[2], 1.0), []))
        .collect();
    let mut r = Rasterizer::new(n, n, DepthFormat::Float32).unwrap();
    r.cull = CullMode::Back;
    r.front_face = FrontFace::CounterClockwise;
    let s = r.draw_indexed(&verts, &mesh.indices, |_| Vec4::ONE);
    assert_eq!(s.invalid, 0);
    assert!(s.culled > 0, "back faces must be culled");
    r
}

/// Torus coverage and depth from lavapipe equal the CPU reference's, up to silhouette pixels.
#[test]
fn torus_coverage_and_depth_match_reference_rasterizer() {
    let n = 96u32;
    let times = [0.3f32, 1.9];
    for (time, gpu_depth, lit) in gpu_torus(n, &times) {
        let r = cpu_torus(n, time);
        let cpu_cov: Vec<bool> = r.coverage().iter().map(|&c| c > 0).collect();
        let gpu_cov: Vec<bool> = gpu_depth.iter().map(|&z| z < 1.0).collect();
        for (i, (&z, &l)) in gpu_depth.iter().zip(&lit).enumerate() {
            assert!((0.0..=1.0).contains(&z), "pixel {i}: depth {z}");
            assert_eq!(z < 1.0, l, "pixel {i}: depth {z} but colour drawn = {l}");
        }
        let diff = compare_coverage(&cpu_cov, &gpu_cov, n);
        assert!(diff.covered > 1000, "torus covers only {}", diff.covered);

        // Depth where both cover: equal within DEPTH_TOLERANCE plus what the different vertex
        // snapping explains (the depth plane moved by up to SNAP_SHIFT pixels along x and y).
        let depth = r.depth();
        let (mut compared, mut over_flat, mut worst, mut worst_shift) =
            (0usize, 0usize, 0.0f32, 0.0f32);
        for y in 0..n {
            for x in 0..n {
                let i = (y * n + x) as usize;
                if !(cpu_cov[i] && gpu_cov[i]) {
                    continue;
                }
                let c = depth.depth(x, y).unwrap();
                let d = (gpu_depth[i] - c).abs();
                let g = depth_slope(depth, x, y);
                let tolerance = DEPTH_TOLERANCE + SNAP_SHIFT * g;
                assert!(
                    d <= tolerance,
                    "t={time} pixel ({x},{y}): GPU depth {} CPU {c} (|dz| {d:e}, slope {g:e}/px, tolerance {tolerance:e})",
                    gpu_depth[i]
                );
                compared += 1;
                worst = worst.max(d);
                if d > DEPTH_TOLERANCE {
                    over_flat += 1;
                    worst_shift = worst_shift.max((d - DEPTH_TOLERANCE) / g);
                }
            }
        }
        eprintln!(
            "torus t={time} {n}x{n}: CPU covers {}, GPU covers {}, coverage mismatches {} {:?}; depth compared at {compared} pixels, worst |dz| {worst:e}, {over_flat} pixels over {DEPTH_TOLERANCE:e} (each within the snapping allowance; largest equivalent shift {worst_shift:.5} px)",
            diff.covered,
            gpu_cov.iter().filter(|&&c| c).count(),
            diff.mismatches.len(),
            diff.mismatches,
        );
        assert!(
            diff.mismatches.len() as f64 <= COVERAGE_MISMATCH_FRACTION * diff.covered as f64,
            "{} of {} pixels differ in coverage",
            diff.mismatches.len(),
            diff.covered
        );
        assert!(compared > 1000);
    }
}

/// The `triangle` and `interpolation` techniques' triangle (ch09 data, NDC with w = 1, y negated
/// by their vertex shaders) covers the same pixels on lavapipe as in the CPU reference.
#[test]
fn flat_triangles_cover_the_reference_pixels() {
    let n = 64u32;
    let ctx = context(AllocatorKind::Gpu);
    let cases: [(&str, [[f32; 2]; 3]); 2] = [
        ("triangle", ch09::TRIANGLE.map(|v| [v[0], v[1]])),
        ("interpolation", ch09::RGB_TRIANGLE.map(|v| [v[0], v[1]])),
    ];
    for (name, tri) in cases {
        let img = rgba8(render(&ctx, name, &[], n, FileFormat::Png, 0.0));
        let gpu: Vec<bool> = img
            .pixels()
            .map(|p| p.0[..3].iter().any(|&c| c > 0))
            .collect();
        // What the vertex shaders output: gl_Position = (x, −y, z, 1). Culling is off.
        let clip = tri.map(|p| Vertex::new(Vec4::new(p[0], -p[1], 0.0, 1.0), []));
        let mut r = Rasterizer::new(n, n, DepthFormat::Float32).unwrap();
        r.draw(&[clip], |_| Vec4::ONE);
        let cpu: Vec<bool> = r.coverage().iter().map(|&c| c > 0).collect();
        // Exact-edge centres: the slanted edges are 2x ± y = const in framebuffer units with
        // an even constant; a centre (x + ½, y + ½) gives an odd multiple of ½, so none lies on
        // them, and the bottom edge y = n has no centres.
        let diff = compare_coverage(&cpu, &gpu, n);
        eprintln!(
            "{name} {n}x{n}: CPU covers {}, GPU covers {}, coverage mismatches {} {:?}",
            diff.covered,
            gpu.iter().filter(|&&c| c).count(),
            diff.mismatches.len(),
            diff.mismatches
        );
        assert!(diff.covered > 1500, "{name} covers only {}", diff.covered);
        assert!(
            diff.mismatches.is_empty(),
            "{name}: {} pixels differ: {:?}",
            diff.mismatches.len(),
            diff.mismatches
        );
    }
    assert_clean(&ctx);
}
