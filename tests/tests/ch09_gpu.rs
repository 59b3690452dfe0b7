//! Chapter 9's texture examples on the GPU, each against a CPU evaluation of the same mapping:
//! `render-to-texture` (9.12).
use glam::{Mat4, Vec3, Vec4Swizzles};
use renderer::color::transfer::{srgb_decode, srgb_encode};
use renderer::techniques::ch09::{rtt_cube_camera, rtt_cube_model, RTT_GREY, RTT_SIZE};
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render, rgba8};

/// Where the ray through pixel centre (x, y) of a `size`² image enters the box [−1, 1]³ in
/// object space: the face's axis (0..3), its sign and the hit point.
fn cube_hit(inv_mvp: Mat4, x: u32, y: u32, size: u32) -> Option<(usize, f32, Vec3)> {
    let ndc = |v: u32| (v as f32 + 0.5) / size as f32 * 2.0 - 1.0;
    let unproject = |z: f32| {
        let p = inv_mvp * glam::Vec4::new(ndc(x), ndc(y), z, 1.0);
        p.xyz() / p.w
    };
    let (o, e) = (unproject(0.0), unproject(1.0));
    let d = e - o;
    let (mut t0, mut t1, mut axis, mut sign) = (f32::NEG_INFINITY, f32::INFINITY, 0, 0.0);
    for a in 0..3 {
        if d[a].abs() < 1e-12 {
            if o[a].abs() > 1.0 {
                return None;
            }
            continue;
        }
        let (mut ta, mut tb) = ((-1.0 - o[a]) / d[a], (1.0 - o[a]) / d[a]);
        let mut s = -1.0;
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
            s = 1.0;
        }
        if ta > t0 {
            (t0, axis, sign) = (ta, a, s);
        }
        t1 = t1.min(tb);
    }
    (t0 <= t1 && t0 >= 0.0).then(|| (axis, sign, o + t0 * d))
}

/// The texture coordinates `Mesh::cube` gives a point of a face (normal n, tangent t,
/// binormal n × t; (s, r) = 0..1 across the face).
fn face_uv(axis: usize, sign: f32, p: Vec3) -> (f32, f32) {
    let n = Vec3::from_array({
        let mut a = [0.0; 3];
        a[axis] = sign;
        a
    });
    let t = match (axis, sign > 0.0) {
        (0, true) => Vec3::Y,
        (0, false) => Vec3::NEG_Y,
        (1, true) => Vec3::NEG_X,
        (1, false) => Vec3::X,
        (2, true) => Vec3::X,
        _ => Vec3::NEG_X,
    };
    let b = n.cross(t);
    let unit = (p + 1.0) * 0.5 - (Vec3::splat(0.5) + 0.5 * n);
    (unit.dot(t) + 0.5, unit.dot(b) + 0.5)
}

/// Bilinear sampling of an sRGB texture at (u, v), clamped, filtered in linear space.
fn bilinear(tex: &image::RgbaImage, u: f32, v: f32) -> [f32; 3] {
    let (w, h) = (tex.width() as f32, tex.height() as f32);
    let (x, y) = (u * w - 0.5, v * h - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |i: f32, j: f32| {
        let p = tex.get_pixel(i.clamp(0.0, w - 1.0) as u32, j.clamp(0.0, h - 1.0) as u32);
        [0, 1, 2].map(|c| srgb_decode(p.0[c] as f32 / 255.0))
    };
    let (a, b, c, d) = (
        texel(x0, y0),
        texel(x0 + 1.0, y0),
        texel(x0, y0 + 1.0),
        texel(x0 + 1.0, y0 + 1.0),
    );
    [0, 1, 2].map(|k| {
        let top = a[k] + (b[k] - a[k]) * fx;
        let bottom = c[k] + (d[k] - c[k]) * fx;
        top + (bottom - top) * fy
    })
}

/// Every cube pixel is the target's texel where the ray through it meets the face, at that
/// face's texture coordinates; everything off the cube is the grey clear.
#[test]
fn the_cube_shows_the_target_at_each_faces_texture_coordinates() {
    let ctx = context(AllocatorKind::Gpu);
    let t = 0.5;
    // The target itself, texel for texel, and the cube, in the same frame time.
    let target = rgba8(render(
        &ctx,
        "render-to-texture",
        &[("show", "texture")],
        RTT_SIZE,
        FileFormat::Png,
        t,
    ));
    let size = 192u32;
    let cube = rgba8(render(
        &ctx,
        "render-to-texture",
        &[],
        size,
        FileFormat::Png,
        t,
    ));
    // The target holds the knot: something besides the black clear.
    let knot = target.pixels().filter(|p| p.0[..3] != [0, 0, 0]).count();
    assert!(knot > 2000, "the knot covers {knot} texels of the target");

    let camera = rtt_cube_camera();
    let inv = (camera.projection_vulkan(1.0) * camera.view() * rtt_cube_model(t)).inverse();
    let grey = (srgb_encode(RTT_GREY[0]) * 255.0).round() as i32;
    let (mut compared, mut close, mut sum, mut on_knot) = (0u32, 0u32, 0.0f64, 0u32);
    for y in 0..size {
        for x in 0..size {
            let px = cube.get_pixel(x, y).0;
            let Some((axis, sign, p)) = cube_hit(inv, x, y, size) else {
                // Off the cube (one pixel's margin for the silhouette): the clear.
                let near_cube = (-1i32..=1).any(|dy| {
                    (-1i32..=1).any(|dx| {
                        let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                        (0..size as i32).contains(&nx)
                            && (0..size as i32).contains(&ny)
                            && cube_hit(inv, nx as u32, ny as u32, size).is_some()
                    })
                });
                if !near_cube {
                    for c in 0..3 {
                        assert!(
                            (px[c] as i32 - grey).abs() <= 1,
                            "({x}, {y}) off the cube is {px:?}, not the grey clear"
                        );
                    }
                }
                continue;
            };
            let (u, v) = face_uv(axis, sign, p);
            // Skip the faces' edges, where the rasterizer and the ray may pick different faces.
            let m = 2.0 / RTT_SIZE as f32 + 0.02;
            if u < m || u > 1.0 - m || v < m || v > 1.0 - m {
                continue;
            }
            let want = bilinear(&target, u, v).map(|c| (srgb_encode(c) * 255.0).round() as i32);
            let err = (0..3)
                .map(|c| (px[c] as i32 - want[c]).abs())
                .max()
                .unwrap_or(0);
            compared += 1;
            sum += f64::from(err);
            if err <= 12 {
                close += 1;
            }
            if want.iter().any(|&c| c > 20) {
                on_knot += 1;
            }
        }
    }
    assert!(compared > 6_000, "only {compared} cube pixels compared");
    assert!(
        on_knot > 200,
        "only {on_knot} compared pixels show the knot"
    );
    let mean = sum / f64::from(compared);
    let frac = f64::from(close) / f64::from(compared);
    eprintln!(
        "{compared} pixels ({on_knot} on the knot): mean error {mean:.3}, {:.2}% within 12",
        frac * 100.0
    );
    // Sub-texel differences of the interpolated texture coordinates move the knot's sharp
    // edges: a few pixels differ, the mean stays small.
    assert!(
        mean < 2.0,
        "mean error {mean:.2} levels over {compared} pixels"
    );
    assert!(frac > 0.99, "{:.1}% within 12 levels", frac * 100.0);
}
