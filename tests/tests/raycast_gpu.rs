//! 8.2's CPU ray caster (`renderer::raster::raycast`) against the GPU's z-buffer: `torus` and
//! `knot-textured` rendered with their depth read back, and the same mesh, model matrix and
//! camera ray-cast through each spatial index. At every pixel both cover, the ray's window z
//! equals the z-buffer's within the depth precision; coverage differs only on silhouettes
//! (a differing pixel has a 4-neighbour on the other side of the outline). Validation on.
use renderer::raster::raycast::{raycast, Index, Scene};
use renderer::techniques::kit;
use renderer::vk::{AllocatorKind, Pixels};
use tests::{assert_clean, context, depth_loop};

fn check(name: &str, mesh: renderer::mesh::Mesh, camera: renderer::scene::Camera) {
    let n = 80u32;
    let time = 0.3f32;
    let ctx = context(AllocatorKind::Gpu);
    let mut fl = depth_loop(&ctx, name, n);
    fl.submit(time).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    drop(fl);
    assert_clean(&ctx);
    let Some(Pixels::Depth { values: gpu, .. }) = r.depth else {
        panic!("{name}: no depth came back");
    };
    let covered = |d: &[f32], x: i64, y: i64| {
        (0..n as i64).contains(&x)
            && (0..n as i64).contains(&y)
            && d[(y * n as i64 + x) as usize] < 1.0
    };
    for index in [Index::Bvh, Index::KdTree, Index::Grid] {
        let scene = Scene::new(&mesh, kit::model_at(time), index).unwrap();
        let img = raycast(&scene, &camera, n, n).unwrap();
        let (mut both, mut silhouette, mut worst) = (0usize, 0usize, 0.0f32);
        for y in 0..n as i64 {
            for x in 0..n as i64 {
                let i = (y * n as i64 + x) as usize;
                let (g, c) = (gpu[i] < 1.0, img.depth[i] < 1.0);
                if g && c {
                    both += 1;
                    worst = worst.max((gpu[i] - img.depth[i]).abs());
                } else if g != c {
                    // Only on the outline: some neighbour is on the other side in the GPU image.
                    let edge = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                        .iter()
                        .any(|(dx, dy)| covered(&gpu, x + dx, y + dy) != g);
                    assert!(
                        edge,
                        "{name} {index:?}: pixel ({x}, {y}) differs inside a region"
                    );
                    silhouette += 1;
                }
            }
        }
        assert!(both > 1000, "{name} {index:?}: only {both} pixels covered");
        assert!(
            silhouette * 50 < both,
            "{name} {index:?}: {silhouette} silhouette pixels differ"
        );
        assert!(worst < 1e-4, "{name} {index:?}: depth differs by {worst}");
        eprintln!(
            "{name} {index:?}: {both} pixels, worst depth {worst:e}, {silhouette} silhouette"
        );
    }
}

#[test]
fn ray_cast_depth_equals_the_torus_z_buffer() {
    check("torus", kit::book_torus(), kit::torus_camera());
}

#[test]
fn ray_cast_depth_equals_the_knot_z_buffer() {
    check("knot-textured", kit::book_knot(), kit::knot_camera());
}
