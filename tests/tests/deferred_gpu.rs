//! Deferred shading (16.13) on the GPU, validation (with synchronization validation) on:
//! - the two Vulkan paths (subpasses of one render pass with input attachments, separate passes
//!   with a derived barrier) give the same image for every G-buffer layout and lighting mode;
//! - the lit result in a float target equals a CPU evaluation of the same lights
//!   (`renderer::lighting::deferred::shade`) at ground pixels, whose point, normal and material
//!   follow from a ray cast — so the G-buffer, the normal encoding, the position reconstruction
//!   (from depth by 16.31 in layout C) and the light loop are all checked against the book's
//!   equations rather than against the renderer itself.
use glam::{Vec3, Vec4};
use renderer::lighting::deferred::{book_lights, lights_to_gpu, shade, BOOK_KS};
use renderer::techniques::ch16::{
    deferred_camera, ground_albedo, GROUND_SPECULAR, GROUND_Y, LIGHT_SEED,
};
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render, rgba32f, rgba8};

#[test]
fn subpasses_and_passes_give_the_same_image() {
    let ctx = context(AllocatorKind::Gpu);
    for layout in ["a", "b", "c"] {
        for lighting in ["fullscreen", "volumes"] {
            let img = |path| {
                rgba8(render(
                    &ctx,
                    "deferred",
                    &[
                        ("layout", layout),
                        ("lighting", lighting),
                        ("path", path),
                        ("lights", "24"),
                    ],
                    96,
                    FileFormat::Png,
                    0.5,
                ))
            };
            let (s, p) = (img("subpasses"), img("passes"));
            let worst = s
                .pixels()
                .zip(p.pixels())
                .flat_map(|(a, b)| (0..4).map(move |c| a[c].abs_diff(b[c])))
                .max()
                .unwrap_or(0);
            assert!(
                worst <= 1,
                "layout {layout}, {lighting}: subpasses and passes differ by {worst}/255"
            );
            // Not a blank frame: the lights reach the scene.
            let lit = s.pixels().filter(|q| q[0] > 40 || q[1] > 40).count();
            assert!(
                lit > 200,
                "layout {layout}, {lighting}: only {lit} lit pixels"
            );
        }
    }
}

/// The ground point seen through pixel (x, y) of a `size`² image, unless the knot (inside a
/// sphere of radius 2.1 about the origin) may hide it or it lies near a checker edge.
fn ground_point(x: u32, y: u32, size: u32) -> Option<Vec3> {
    let cam = deferred_camera();
    let proj = cam.projection_vulkan(1.0);
    let inv = (proj * cam.view()).inverse();
    let ndc = |v: f32| (v + 0.5) / size as f32 * 2.0 - 1.0;
    let far = inv * Vec4::new(ndc(x as f32), ndc(y as f32), 1.0, 1.0);
    let dir = (far.truncate() / far.w - cam.eye).normalize();
    if dir.y >= -1e-3 {
        return None;
    }
    let t = (GROUND_Y - cam.eye.y) / dir.y;
    let p = cam.eye + dir * t;
    // Closest approach of the ray segment to the knot's centre.
    let s = (-cam.eye).dot(dir).clamp(0.0, t);
    if (cam.eye + dir * s).length() < 2.1 || p.x.abs() > 5.5 || p.z.abs() > 5.5 {
        return None;
    }
    let edge = |v: f32| (v - v.round()).abs() < 0.05;
    (!edge(p.x) && !edge(p.z)).then_some(p)
}

#[test]
fn lit_ground_equals_the_cpu_evaluation_of_the_same_lights() {
    let ctx = context(AllocatorKind::Gpu);
    let size = 128u32;
    let lights = 48usize;
    let cam = deferred_camera();
    let view = cam.view();
    let gpu_lights = lights_to_gpu(&book_lights(lights, LIGHT_SEED), view);
    let n_eye = view.transform_vector3(Vec3::Y).normalize();
    for (layout, lighting) in [("c", "fullscreen"), ("b", "fullscreen"), ("c", "volumes")] {
        // Layout B has no k_s channel (Fig. 16.32): the lighting pass uses the book's 0.7.
        let (ks, power) = match layout {
            "b" => (BOOK_KS, GROUND_SPECULAR.1),
            _ => GROUND_SPECULAR,
        };
        let img = rgba32f(render(
            &ctx,
            "deferred",
            &[
                ("layout", layout),
                ("lighting", lighting),
                ("gbuffer", "32f"),
                ("lights", &lights.to_string()),
            ],
            size,
            FileFormat::Exr,
            0.0,
        ));
        let mut checked = 0;
        let mut worst = (0.0f32, 0, 0);
        for y in 0..size {
            for x in 0..size {
                let Some(p) = ground_point(x, y, size) else {
                    continue;
                };
                let p_eye = view.transform_point3(p);
                let c = shade(
                    p_eye,
                    n_eye,
                    ground_albedo(p.x, p.z),
                    ks,
                    power,
                    &gpu_lights,
                );
                let g = img.get_pixel(x, y);
                let e = (Vec3::new(g[0], g[1], g[2]) - c).abs().max_element();
                if e > worst.0 {
                    worst = (e, x, y);
                }
                checked += 1;
            }
        }
        eprintln!(
            "layout {layout}, {lighting}: worst |GPU - CPU| {:.2e} over {checked} pixels",
            worst.0
        );
        assert!(
            checked > 2000,
            "layout {layout}: only {checked} ground pixels checked"
        );
        assert!(
            worst.0 <= 1e-3,
            "layout {layout}, {lighting}: GPU and CPU differ by {} at ({}, {}) over {checked} pixels",
            worst.0,
            worst.1,
            worst.2
        );
    }
}
