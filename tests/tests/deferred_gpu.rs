//! Deferred shading (16.13) on the GPU, validation (with synchronization validation) on:
//! - the two Vulkan paths (subpasses of one render pass with input attachments, separate passes
//!   with a derived barrier) give the same image for every G-buffer layout and lighting mode;
//! - the lit result in a float target equals a CPU evaluation of the same lights
//!   (`renderer::lighting::deferred::shade`) at ground pixels, whose point, normal and material
//!   follow from a ray cast — so the G-buffer, the normal encoding, the position reconstruction
//!   (from depth by 16.31 in layout C) and the light loop are all checked against the book's
//!   equations rather than against the renderer itself;
//! - with the book's transparency trick (`transparency=on`) the two paths still agree, every
//!   variant stays clean under synchronization validation over several frames in flight, and
//!   the composite pass, the rows the G-buffer keeps and the transparent sphere's lit colour are
//!   checked numerically against CPU evaluations (see `transparency_composite_...`).
use glam::{Vec3, Vec4};
use renderer::frames::{FrameLoop, Readout};
use renderer::lighting::deferred::{book_lights, lights_to_gpu, shade, BOOK_KS};
use renderer::technique::Params;
use renderer::techniques::ch16::{
    deferred_camera, ground_albedo, GROUND_SPECULAR, GROUND_Y, LIGHT_SEED, TRANSPARENT_ALBEDO,
    TRANSPARENT_CENTER, TRANSPARENT_RADIUS, TRANSPARENT_SPECULAR,
};
use renderer::techniques::find;
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{assert_clean, context, render, rgba32f, rgba8};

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

#[test]
fn transparency_subpasses_and_passes_give_the_same_image() {
    let ctx = context(AllocatorKind::Gpu);
    for layout in ["a", "b", "c"] {
        for lighting in ["fullscreen", "volumes"] {
            let img = |path, transparency| {
                rgba8(render(
                    &ctx,
                    "deferred",
                    &[
                        ("layout", layout),
                        ("lighting", lighting),
                        ("path", path),
                        ("lights", "24"),
                        ("transparency", transparency),
                    ],
                    96,
                    FileFormat::Png,
                    0.5,
                ))
            };
            let (s, p) = (img("subpasses", "on"), img("passes", "on"));
            let worst = s
                .pixels()
                .zip(p.pixels())
                .flat_map(|(a, b)| (0..4).map(move |c| a[c].abs_diff(b[c])))
                .max()
                .unwrap_or(0);
            assert!(
                worst <= 1,
                "layout {layout}, {lighting}, transparency on: subpasses and passes differ by {worst}/255"
            );
            // The sphere is there: the image differs from the opaque one over a disc of pixels.
            let off = img("subpasses", "off");
            let changed = s
                .pixels()
                .zip(off.pixels())
                .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 2))
                .count();
            assert!(
                changed > 150,
                "layout {layout}, {lighting}: transparency changed only {changed} pixels"
            );
        }
    }
}

/// Every layout × lighting × path with the trick, over frames in flight (the lit image written,
/// read by the composite, then written again by the next frame), stays clean under validation
/// with synchronization validation; the debug `interlaced` mode too.
#[test]
fn transparency_is_validation_clean_for_every_variant() {
    let ctx = context(AllocatorKind::Gpu);
    let info = find("deferred").unwrap_or_else(|e| panic!("{e}"));
    let mut variants = Vec::new();
    for layout in ["a", "b", "c"] {
        for lighting in ["fullscreen", "volumes"] {
            for path in ["subpasses", "passes"] {
                variants.push((layout, lighting, path, "on"));
            }
        }
    }
    variants.push(("c", "fullscreen", "subpasses", "interlaced"));
    variants.push(("b", "volumes", "passes", "interlaced"));
    for (layout, lighting, path, transparency) in variants {
        let sets: Vec<(String, String)> = [
            ("layout", layout),
            ("lighting", lighting),
            ("path", path),
            ("lights", "16"),
            ("transparency", transparency),
        ]
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
        let params = Params::new(info, &sets).unwrap_or_else(|e| panic!("{e}"));
        // An odd height: the composite's top row and last row pair up correctly.
        let extent = vk::Extent2D {
            width: 64,
            height: 49,
        };
        let what = format!("layout {layout}, {lighting}, {path}, transparency {transparency}");
        let mut fl = FrameLoop::new(
            &ctx,
            info,
            &params,
            extent,
            FileFormat::Png.color_format(),
            Readout::Auto,
            false,
        )
        .unwrap_or_else(|e| panic!("{what}: {e}"));
        let mut n = 0;
        for i in 0..4 {
            n += fl
                .submit(i as f32 * 0.25)
                .unwrap_or_else(|e| panic!("{what}: {e}"))
                .iter()
                .count();
        }
        n += fl.finish().unwrap_or_else(|e| panic!("{what}: {e}")).len();
        assert_eq!(n, 4, "{what}: frames lost");
        drop(fl);
        let m = ctx.take_validation_messages();
        assert!(
            m.is_empty(),
            "{what}: {} validation message(s):\n{}",
            m.len(),
            m.join("\n")
        );
    }
    assert_clean(&ctx);
}

/// The point where the ray through the centre of pixel (x, y) of a `size`² image first meets
/// the transparent sphere, unless the ray passes within 8% of its radius of the silhouette
/// (where the tessellated sphere and the true one may disagree on coverage).
fn transparent_point(x: u32, y: u32, size: u32) -> Option<Vec3> {
    let cam = deferred_camera();
    let inv = (cam.projection_vulkan(1.0) * cam.view()).inverse();
    let ndc = |v: u32| (v as f32 + 0.5) / size as f32 * 2.0 - 1.0;
    let far = inv * Vec4::new(ndc(x), ndc(y), 1.0, 1.0);
    let dir = (far.truncate() / far.w - cam.eye).normalize();
    let oc = cam.eye - TRANSPARENT_CENTER;
    let b = oc.dot(dir);
    let miss = oc.length_squared() - b * b;
    let r = TRANSPARENT_RADIUS * 0.92;
    if miss > r * r {
        return None;
    }
    let r = TRANSPARENT_RADIUS;
    let t = -b - (b * b - (oc.length_squared() - r * r)).sqrt();
    Some(cam.eye + dir * t)
}

/// The composite checked against the book's formula evaluated on the CPU, from three renders in
/// a float target (RGBA32F G-buffer, EXR output, alpha 0.4 so that mix(c, c2, a) and
/// mix(c2, c, a) differ):
/// - `off`: the opaque scene alone, lit;
/// - `interlaced`: the trick's lit image before the composite, alpha included;
/// - `on`: the composite's output.
///
/// It asserts that (1) the lit image's alpha is 0.4 on a disc of odd rows only and 1 elsewhere,
/// and wherever it is 1 the lit colour equals the opaque render (the transparent draw leaves
/// even rows' opaque G-buffer intact); (2) at every pixel, the output equals the CPU composite:
/// mix(opaque(x, y), transparent(x, y - 1), alpha) below a transparent pixel, mix(opaque(x,
/// y - 1), transparent(x, y), alpha) on one, opaque(x, y) elsewhere, with the opaque colours
/// from `off` and the transparent ones from `interlaced` — a wrong neighbour (y + 1), swapped
/// mix arguments, a wrong alpha or a missing branch all fail it; (3) on odd rows, the
/// transparent lit colour equals the CPU shading of the analytic sphere (point and normal from
/// a ray cast, its material from TRANSPARENT_*) by the same lights, which checks that the alpha
/// packed into each layout (layout C's k_s channel included) leaves the material intact.
#[test]
fn transparency_composite_equals_the_cpu_evaluation_of_the_books_formula() {
    let ctx = context(AllocatorKind::Gpu);
    let size = 128u32;
    let lights = 48usize;
    let alpha = 0.4f32;
    let cam = deferred_camera();
    let view = cam.view();
    let gpu_lights = lights_to_gpu(&book_lights(lights, LIGHT_SEED), view);
    for (layout, lighting) in [
        ("c", "fullscreen"),
        ("c", "volumes"),
        ("b", "fullscreen"),
        ("a", "volumes"),
    ] {
        let what = format!("layout {layout}, {lighting}");
        let img = |transparency| {
            rgba32f(render(
                &ctx,
                "deferred",
                &[
                    ("layout", layout),
                    ("lighting", lighting),
                    ("gbuffer", "32f"),
                    ("lights", &lights.to_string()),
                    ("transparency", transparency),
                    ("alpha", &alpha.to_string()),
                ],
                size,
                FileFormat::Exr,
                0.0,
            ))
        };
        let (off, lit, on) = (img("off"), img("interlaced"), img("on"));
        let rgb = |p: &image::Rgba<f32>| Vec3::new(p[0], p[1], p[2]);
        let transparent = |x: u32, y: u32| lit.get_pixel(x, y)[3] < 1.0;

        // (1) Which rows hold what.
        let mut covered = 0;
        let mut worst_rows = 0.0f32;
        for (x, y, l) in lit.enumerate_pixels() {
            if l[3] < 1.0 {
                assert!(
                    y % 2 == 1 && (l[3] - alpha).abs() < 1e-6,
                    "{what}: lit alpha {} at ({x}, {y})",
                    l[3]
                );
                covered += 1;
            } else {
                assert_eq!(l[3], 1.0, "{what}: lit alpha at ({x}, {y})");
                worst_rows =
                    worst_rows.max((rgb(l) - rgb(off.get_pixel(x, y))).abs().max_element());
            }
        }
        assert!(covered > 300, "{what}: only {covered} transparent pixels");
        assert!(
            worst_rows <= 1e-6,
            "{what}: the opaque rows differ from the opaque render by {worst_rows}"
        );

        // (2) The composite against the book's formula.
        let mut worst = (0.0f32, 0, 0);
        let mut blended = 0;
        for (x, y, o) in on.enumerate_pixels() {
            let above = y.saturating_sub(1);
            let expected = if y > 0 && transparent(x, above) {
                blended += 1;
                rgb(off.get_pixel(x, y)) * (1.0 - alpha) + rgb(lit.get_pixel(x, above)) * alpha
            } else if transparent(x, y) {
                blended += 1;
                rgb(off.get_pixel(x, above)) * (1.0 - alpha) + rgb(lit.get_pixel(x, y)) * alpha
            } else {
                rgb(off.get_pixel(x, y))
            };
            let e = (rgb(o) - expected).abs().max_element();
            if e > worst.0 {
                worst = (e, x, y);
            }
            assert_eq!(o[3], 1.0, "{what}: output alpha at ({x}, {y})");
        }
        eprintln!(
            "{what}: worst |composite - CPU| {:.2e} at ({}, {}) over {blended} blended pixels",
            worst.0, worst.1, worst.2
        );
        assert!(
            blended >= 2 * covered - size as usize,
            "{what}: {blended} blended"
        );
        assert!(
            worst.0 <= 1e-5,
            "{what}: the composite differs from the CPU formula by {} at ({}, {})",
            worst.0,
            worst.1,
            worst.2
        );

        // (3) The transparent surface's lit colour against the CPU shading of the sphere.
        let (ks, power) = match layout {
            "a" => (BOOK_KS, 40.0),
            "b" => (BOOK_KS, TRANSPARENT_SPECULAR.1),
            _ => TRANSPARENT_SPECULAR,
        };
        let mut worst = (0.0f32, 0, 0);
        let mut checked = 0;
        for y in (1..size).step_by(2) {
            for x in 0..size {
                let Some(p) = transparent_point(x, y, size) else {
                    continue;
                };
                if !transparent(x, y) {
                    // The knot in front of the sphere.
                    continue;
                }
                let n = view
                    .transform_vector3((p - TRANSPARENT_CENTER) / TRANSPARENT_RADIUS)
                    .normalize();
                let c = shade(
                    view.transform_point3(p),
                    n,
                    TRANSPARENT_ALBEDO,
                    ks,
                    power,
                    &gpu_lights,
                );
                let e = (rgb(lit.get_pixel(x, y)) - c).abs().max_element();
                if e > worst.0 {
                    worst = (e, x, y);
                }
                checked += 1;
            }
        }
        eprintln!(
            "{what}: worst |transparent lit - CPU sphere| {:.2e} at ({}, {}) over {checked} pixels",
            worst.0, worst.1, worst.2
        );
        assert!(
            checked > 200,
            "{what}: only {checked} sphere pixels checked"
        );
        assert!(
            worst.0 <= TESSELLATION_TOLERANCE,
            "{what}: the transparent sphere's lit colour differs from the CPU shading by {} at ({}, {})",
            worst.0,
            worst.1,
            worst.2
        );
    }
}

/// The renderer draws a 128×64 tessellated sphere, the CPU shades the true one: facet positions
/// and interpolated normals differ from it a little (2.9e-3 measured on lavapipe; 1.0e-2 with
/// 64×32, 6.4e-4 with 256×128: the quadratic fall of a tessellation error).
const TESSELLATION_TOLERANCE: f32 = 5e-3;
