//! Chapter 12 on the GPU: the vertex shader's morph-target blend equals the CPU blend (12.3), its
//! linear-blend skinning equals the CPU skinning
//! (12.4), and the path-following camera (12.5) sees exactly what a CPU ray cast of the same
//! scene from the same camera frame hits. Validation on.
use glam::{Vec3, Vec4};
use renderer::techniques::ch12::{
    gpu_morphed_positions, gpu_skinned_positions, path_scene, CameraRig, PathAim,
};
use renderer::vk::{AllocatorKind, Pixels};
use tests::{assert_clean, context, depth_loop};

#[test]
fn gpu_skinned_positions_equal_cpu_skinning() {
    let ctx = context(AllocatorKind::Gpu);
    let (bind, _) = gpu_skinned_positions(&ctx, 6, 0.0).unwrap();
    for time in [0.0f32, 0.7, 1.9, 3.3] {
        let (gpu, cpu) = gpu_skinned_positions(&ctx, 6, time).unwrap();
        assert_clean(&ctx);
        assert_eq!(gpu.len(), cpu.len());
        let worst = gpu
            .iter()
            .zip(&cpu)
            .map(|(g, c)| (*g - *c).abs().max_element())
            .fold(0.0f32, f32::max);
        assert!(worst < 1e-5, "t = {time}: GPU and CPU differ by {worst}");
        if time > 0.0 {
            // The pose really moves the mesh, so the comparison is not of the bind pose.
            let moved = gpu
                .iter()
                .zip(&bind)
                .map(|(g, b)| g.distance(*b))
                .fold(0.0f32, f32::max);
            assert!(moved > 0.1, "t = {time}: the tube moved only {moved}");
        }
    }
}

/// 12.3: the vertex shader's blend of the four key shapes (separate vertex streams, weights
/// pushed) equals the CPU blend within 1e-5, for linear and Catmull-Rom key interpolation, at
/// times between keys where two (linear) or four (cubic) shapes have weight.
#[test]
fn gpu_morphed_positions_equal_the_cpu_blend() {
    let ctx = context(AllocatorKind::Gpu);
    let (sphere, _, _) = gpu_morphed_positions(&ctx, false, 0.0).unwrap();
    for cubic in [false, true] {
        for time in [0.0f32, 0.4, 1.5, 2.75, 3.9, 6.3] {
            let (gpu, cpu, w) = gpu_morphed_positions(&ctx, cubic, time).unwrap();
            assert_clean(&ctx);
            assert_eq!(gpu.len(), cpu.len());
            let worst = gpu
                .iter()
                .zip(&cpu)
                .map(|(g, c)| (*g - *c).abs().max_element())
                .fold(0.0f32, f32::max);
            assert!(
                worst <= 1e-5,
                "cubic {cubic}, t = {time} (weights {w:?}): GPU and CPU differ by {worst}"
            );
            let active = w.iter().filter(|x| x.abs() > 1e-6).count();
            if time.fract() != 0.0 {
                assert!(active >= if cubic { 3 } else { 2 }, "{w:?}");
            }
            if w[0] < 0.5 {
                // Mostly other shapes than the sphere: the blend really moved the vertices.
                let moved = gpu
                    .iter()
                    .zip(&sphere)
                    .map(|(g, b)| g.distance(*b))
                    .fold(0.0f32, f32::max);
                assert!(moved > 0.05, "t = {time}: moved only {moved}");
            }
        }
    }
}

/// Möller–Trumbore: distance along `d` to the nearest triangle of the scene.
fn ray_cast(o: Vec3, d: Vec3, pos: &[Vec3], idx: &[u32]) -> Option<f32> {
    let mut best: Option<f32> = None;
    for t in idx.chunks_exact(3) {
        let (a, b, c) = (pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-9 {
            continue;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 {
            continue;
        }
        let dist = e2.dot(q) / det;
        if dist > 0.0 && !matches!(best, Some(b) if b <= dist) {
            best = Some(dist);
        }
    }
    best
}

#[test]
fn path_camera_sees_what_a_cpu_ray_cast_hits() {
    let n = 48u32;
    let ctx = context(AllocatorKind::Gpu);
    let mesh = path_scene();
    let pos: Vec<Vec3> = mesh.vertices.iter().map(|v| Vec3::from(v.pos)).collect();
    let rig = CameraRig::new(20.0, PathAim::Center).unwrap();
    for time in [0.0f32, 7.0, 13.5] {
        let mut fl = depth_loop(&ctx, "path-camera", n);
        fl.submit(time).unwrap();
        let r = fl.finish().unwrap().pop().unwrap();
        drop(fl);
        assert_clean(&ctx);
        let Some(Pixels::Depth { values, .. }) = r.depth else {
            panic!("no depth came back");
        };
        let cam = rig.camera_at(time).unwrap();
        let view_proj = cam.projection_vulkan(1.0) * cam.view();
        let inv = view_proj.inverse();
        // A pixel centre within a hair of an edge may see the neighbouring surface.
        let (mut hits, mut mismatched, mut off) = (0, 0, 0);
        for y in 0..n {
            for x in 0..n {
                // The pixel centre's ray (Vulkan NDC: y down, depth 0 at the near plane).
                let ndc_x = (x as f32 + 0.5) / n as f32 * 2.0 - 1.0;
                let ndc_y = (y as f32 + 0.5) / n as f32 * 2.0 - 1.0;
                let near = inv * Vec4::new(ndc_x, ndc_y, 0.0, 1.0);
                let far = inv * Vec4::new(ndc_x, ndc_y, 1.0, 1.0);
                let (a, b) = (near.truncate() / near.w, far.truncate() / far.w);
                let dir = (b - a).normalize();
                let gpu = values[(y * n + x) as usize];
                let cpu = ray_cast(a, dir, &pos, &mesh.indices).map(|t| {
                    let c = view_proj * (a + dir * t).extend(1.0);
                    c.z / c.w
                });
                match cpu {
                    Some(z) if z <= 1.0 && gpu < 1.0 => {
                        hits += 1;
                        if (z - gpu).abs() > 2e-5 {
                            off += 1;
                        }
                    }
                    None if gpu == 1.0 => {}
                    Some(z) if z > 1.0 && gpu == 1.0 => {}
                    _ => mismatched += 1, // ray through a silhouette edge
                }
            }
        }
        assert!(
            hits > (n * n) as usize / 3,
            "t = {time}: only {hits} pixels hit"
        );
        assert!(
            mismatched <= 6,
            "t = {time}: {mismatched} pixels disagree on coverage"
        );
        assert!(
            off <= 6,
            "t = {time}: {off} pixels' depth differs by more than 2e-5"
        );
    }
}
