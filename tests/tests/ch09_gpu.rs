//! Chapter 9's texture examples on the GPU, each against a CPU evaluation of the same mapping:
//! `texture-3d` and `cube-map` (9.10), `render-to-texture` (9.12), `point-sprites` (9.13).
use glam::{Mat4, Vec3, Vec4Swizzles};
use renderer::color::transfer::{srgb_decode, srgb_encode};
use renderer::techniques::ch09::{
    cube_map_camera, rtt_cube_camera, rtt_cube_model, skybox_matrix, sprite_camera, sprite_model,
    sprite_order, sprite_points, CUBE_FACE, MIRROR_SPHERE, RTT_GREY, RTT_SIZE, SPRITE_SIZE,
    SPRITE_TEXTURE, VOLUME_SEED, VOLUME_SIZE,
};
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

/// The sprites' order: a permutation, farthest eye-space depth first.
#[test]
fn sorted_sprites_go_back_to_front() {
    let points = sprite_points();
    assert_eq!(points.len(), 1000);
    assert!(points.iter().all(|p| p.abs().max_element() <= 5.0));
    let camera = sprite_camera();
    for t in [0.0, 0.5, 3.0] {
        let mv = camera.view() * sprite_model(t);
        let order = sprite_order(&points, mv);
        let mut seen = vec![false; points.len()];
        for &i in &order {
            assert!(!std::mem::replace(&mut seen[i as usize], true), "{i} twice");
        }
        let z: Vec<f32> = order
            .iter()
            .map(|&i| mv.transform_point3(points[i as usize]).z)
            .collect();
        assert!(
            z.windows(2).all(|w| w[0] <= w[1]),
            "not back to front at t={t}"
        );
        // Everything is in front of the eye: the farthest first is the most negative z.
        assert!(z[0] < z[z.len() - 1] && z[z.len() - 1] < 0.0);
    }
}

/// The CPU's composite of the sprites in `order`: per pixel, each sprite that covers it adds
/// its alpha a (the texture's red at gl_PointCoord, bilinear) as a·a + (1 − a)·dst, in linear
/// space (the GPU's 8-bit storage between blends and its filtering weights stay within half a
/// level on average); `None` where a sprite's edge passes too close to the pixel centre to call.
fn composite(order: &[u32], t: f32, size: u32) -> Vec<Option<f32>> {
    let points = sprite_points();
    let camera = sprite_camera();
    let mvp = camera.projection_vulkan(1.0) * camera.view() * sprite_model(t);
    let tex = renderer::texture::procedural::fire_sprite(SPRITE_TEXTURE);
    let half = SPRITE_SIZE * 0.5;
    let mut out: Vec<Option<f32>> = vec![Some(0.0); (size * size) as usize];
    for &i in order {
        let c = mvp * points[i as usize].extend(1.0);
        if c.w <= 0.0 || c.z < 0.0 || c.z > c.w {
            continue;
        }
        let (cx, cy) = (
            (c.x / c.w + 1.0) * 0.5 * size as f32,
            (c.y / c.w + 1.0) * 0.5 * size as f32,
        );
        let (x0, x1) = (
            (cx - half - 1.0).max(0.0) as u32,
            ((cx + half + 1.0) as u32).min(size),
        );
        let (y0, y1) = (
            (cy - half - 1.0).max(0.0) as u32,
            ((cy + half + 1.0) as u32).min(size),
        );
        for y in y0..y1 {
            for x in x0..x1 {
                let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
                let edge = (dx.abs() - half).abs().min((dy.abs() - half).abs());
                let px = &mut out[(y * size + x) as usize];
                if edge < 0.05 {
                    *px = None;
                    continue;
                }
                if dx.abs() > half || dy.abs() > half {
                    continue;
                }
                let (s, r) = (0.5 + dx / SPRITE_SIZE, 0.5 + dy / SPRITE_SIZE);
                let a = bilinear_unorm_red(&tex, s, r);
                if let Some(d) = px {
                    *d = a * a + (1.0 - a) * *d;
                }
            }
        }
    }
    out
}

fn bilinear_unorm_red(tex: &image::RgbaImage, u: f32, v: f32) -> f32 {
    let (w, h) = (tex.width() as f32, tex.height() as f32);
    let (x, y) = (u * w - 0.5, v * h - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let r = |i: f32, j: f32| {
        tex.get_pixel(i.clamp(0.0, w - 1.0) as u32, j.clamp(0.0, h - 1.0) as u32)
            .0[0] as f32
            / 255.0
    };
    let top = r(x0, y0) + (r(x0 + 1.0, y0) - r(x0, y0)) * fx;
    let bottom = r(x0, y0 + 1.0) + (r(x0 + 1.0, y0 + 1.0) - r(x0, y0 + 1.0)) * fx;
    top + (bottom - top) * fy
}

/// Both orders composite on the GPU as the book's blending does on the CPU, and the orders
/// differ visibly: unsorted is buffer order, sorted is back to front.
#[test]
fn sprites_blend_in_the_order_drawn() {
    let ctx = context(AllocatorKind::Gpu);
    let (size, t) = (160u32, 0.5f32);
    let points = sprite_points();
    let camera = sprite_camera();
    let mv = camera.view() * sprite_model(t);
    let unsorted: Vec<u32> = (0..points.len() as u32).collect();
    let sorted = sprite_order(&points, mv);
    let cpu = [composite(&unsorted, t, size), composite(&sorted, t, size)];
    let mut order_matters = 0;
    for (k, sort) in ["false", "true"].iter().enumerate() {
        let gpu = rgba8(render(
            &ctx,
            "point-sprites",
            &[("sort", sort)],
            size,
            FileFormat::Png,
            t,
        ));
        let (mut compared, mut close, mut sum) = (0u32, 0u32, 0.0f64);
        // A margin of half a sprite: sprites whose centres are off screen are clipped.
        for y in 8..size - 8 {
            for x in 8..size - 8 {
                let i = (y * size + x) as usize;
                let (Some(a), Some(b)) = (cpu[k][i], cpu[1 - k][i]) else {
                    continue;
                };
                let want = (srgb_encode(a) * 255.0).round() as i32;
                let other = (srgb_encode(b) * 255.0).round() as i32;
                let got = gpu.get_pixel(x, y).0[0] as i32;
                let err = (got - want).abs();
                compared += 1;
                sum += f64::from(err);
                close += u32::from(err <= 3);
                if (want - other).abs() > 12 && err <= 3 {
                    order_matters += 1;
                }
            }
        }
        let mean = sum / f64::from(compared);
        let frac = f64::from(close) / f64::from(compared);
        eprintln!(
            "sort={sort}: {compared} pixels, mean error {mean:.3}, {:.2}% within 3",
            frac * 100.0
        );
        assert!(
            compared > 10_000,
            "sort={sort}: only {compared} pixels compared"
        );
        assert!(mean < 0.75, "sort={sort}: mean error {mean:.2} levels");
        assert!(
            frac > 0.99,
            "sort={sort}: {:.1}% within 3 levels",
            frac * 100.0
        );
    }
    // Pixels where the two orders differ by more than 12 levels, each matched by its own order.
    eprintln!("{order_matters} pixels tell the orders apart");
    assert!(
        order_matters > 2000,
        "only {order_matters} pixels tell the orders apart"
    );
}

/// A frame of `name` with `sets`, colour and depth read back.
fn colour_and_depth(
    ctx: &renderer::vk::Context,
    name: &str,
    sets: &[(&str, &str)],
    n: u32,
    t: f32,
) -> (image::RgbaImage, Vec<f32>) {
    let mut fl = tests::frame_loop_with(ctx, name, sets, n, true);
    fl.submit(t).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    drop(fl);
    tests::assert_clean(ctx);
    let Some(renderer::vk::Pixels::Depth { values, .. }) = r.depth.clone() else {
        panic!("{name}: no depth came back");
    };
    (rgba8(r.image.unwrap().into_pixels().unwrap()), values)
}

/// Trilinear sampling of an RGBA8 UNORM volume (slices in z) with REPEAT addressing.
fn trilinear(v: &[u8], n: u32, p: Vec3) -> [f32; 3] {
    let c = [p.x, p.y, p.z].map(|u| u * n as f32 - 0.5);
    let f = c.map(f32::floor);
    let w = [0, 1, 2].map(|k| c[k] - f[k]);
    let texel = |d: [i64; 3], ch: usize| {
        let i = [0, 1, 2].map(|k| (f[k] as i64 + d[k]).rem_euclid(i64::from(n)) as usize);
        v[((i[2] * n as usize + i[1]) * n as usize + i[0]) * 4 + ch] as f32 / 255.0
    };
    [0, 1, 2].map(|ch| {
        let mut sum = 0.0;
        for dz in 0..2 {
            for dy in 0..2 {
                for dx in 0..2 {
                    let weight = [dx, dy, dz]
                        .iter()
                        .zip(w)
                        .map(|(&d, w)| if d == 1 { w } else { 1.0 - w })
                        .product::<f32>();
                    sum += weight * texel([dx, dy, dz], ch);
                }
            }
        }
        sum
    })
}

/// Each covered pixel shows the volume at its object-space position × scale: the position is
/// recovered from the pixel's depth through the inverse model-view-projection.
#[test]
fn the_knot_samples_the_volume_at_its_object_space_position() {
    let ctx = context(AllocatorKind::Gpu);
    let (n, t, scale) = (128u32, 0.5f32, 0.2f32);
    let (colour, depth) = colour_and_depth(
        &ctx,
        "texture-3d",
        &[("lit", "false"), ("scale", "0.2")],
        n,
        t,
    );
    let camera = renderer::techniques::kit::knot_camera();
    let inv =
        (camera.projection_vulkan(1.0) * camera.view() * renderer::techniques::kit::model_at(t))
            .inverse();
    let volume = renderer::texture::procedural::noise_volume(VOLUME_SIZE, VOLUME_SEED);
    let (mut compared, mut sum, mut worst, mut over3) = (0u32, 0.0f64, 0i32, 0u32);
    for y in 1..n - 1 {
        for x in 1..n - 1 {
            let d = depth[(y * n + x) as usize];
            // Inside the surface: every neighbour covered at a nearby depth.
            let smooth = (-1i32..=1).all(|dy| {
                (-1i32..=1).all(|dx| {
                    let e = depth[((y as i32 + dy) as u32 * n + (x as i32 + dx) as u32) as usize];
                    e < 1.0 && (e - d).abs() < 1e-2
                })
            });
            if !smooth {
                continue;
            }
            let ndc = glam::Vec4::new(
                (x as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                (y as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                d,
                1.0,
            );
            let o = inv * ndc;
            let p = o.xyz() / o.w;
            let want = trilinear(&volume, VOLUME_SIZE, p * scale)
                .map(|c| (srgb_encode(c) * 255.0).round() as i32);
            let got = colour.get_pixel(x, y).0;
            let err = (0..3)
                .map(|c| (got[c] as i32 - want[c]).abs())
                .max()
                .unwrap();
            compared += 1;
            sum += f64::from(err);
            worst = worst.max(err);
            over3 += u32::from(err > 3);
        }
    }
    let mean = sum / f64::from(compared.max(1));
    eprintln!(
        "texture-3d: {compared} pixels, mean error {mean:.3}, {over3} over 3 levels, worst {worst}"
    );
    assert!(compared > 2000, "only {compared} pixels compared");
    assert!(mean < 1.0, "mean error {mean:.2} levels");
    // The depth buffer's precision moves the recovered position a little where the noise is
    // steep: a few pixels, never far.
    assert!(
        over3 * 100 <= compared,
        "{over3} of {compared} pixels over 3 levels"
    );
    assert!(worst <= 16, "worst error {worst} levels");
}

/// The cube-map lookup of the Vulkan specification, written out independently of the
/// renderer: the major axis picks the face, (sc/|ma| + 1)/2 and (tc/|ma| + 1)/2 the point, the
/// face bilinear in linear space. `None` within 1.5 texels of a face's edge, where the
/// driver filters across the seam.
fn cube_lookup(faces: &[u8], n: u32, d: Vec3) -> Option<[i32; 3]> {
    let a = d.abs();
    let (face, sc, tc, ma) = if a.x >= a.y && a.x >= a.z {
        if d.x > 0.0 {
            (0, -d.z, -d.y, a.x)
        } else {
            (1, d.z, -d.y, a.x)
        }
    } else if a.y >= a.z {
        if d.y > 0.0 {
            (2, d.x, d.z, a.y)
        } else {
            (3, d.x, -d.z, a.y)
        }
    } else if d.z > 0.0 {
        (4, d.x, -d.y, a.z)
    } else {
        (5, -d.x, -d.y, a.z)
    };
    let (s, t) = ((sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5);
    let m = 1.5 / n as f32;
    if s < m || s > 1.0 - m || t < m || t > 1.0 - m {
        return None;
    }
    let face_bytes = &faces[(face * n * n * 4) as usize..((face + 1) * n * n * 4) as usize];
    let img = image::RgbaImage::from_raw(n, n, face_bytes.to_vec())?;
    Some(bilinear(&img, s, t).map(|c| (srgb_encode(c) * 255.0).round() as i32))
}

/// Inside the cube: every pixel is the cube map in the direction of its ray from the centre.
#[test]
fn the_inside_of_the_cube_is_the_map_along_each_ray() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 128u32;
    let img = rgba8(render(
        &ctx,
        "cube-map",
        &[("show", "inside")],
        n,
        FileFormat::Png,
        0.5,
    ));
    let faces = renderer::texture::procedural::environment_cube(CUBE_FACE);
    let inv = skybox_matrix(&cube_map_camera(), 1.0).inverse();
    let (mut compared, mut worst, mut sum) = (0u32, 0i32, 0.0f64);
    for y in 0..n {
        for x in 0..n {
            let ndc = glam::Vec4::new(
                (x as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                (y as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                0.5,
                1.0,
            );
            let p = inv * ndc;
            let Some(want) = cube_lookup(&faces, CUBE_FACE, p.xyz() / p.w) else {
                continue;
            };
            let got = img.get_pixel(x, y).0;
            let err = (0..3)
                .map(|c| (got[c] as i32 - want[c]).abs())
                .max()
                .unwrap();
            compared += 1;
            sum += f64::from(err);
            worst = worst.max(err);
        }
    }
    let mean = sum / f64::from(compared);
    eprintln!("cube-map inside: {compared} pixels, mean {mean:.3}, worst {worst}");
    assert!(compared > n * n * 9 / 10, "only {compared} pixels compared");
    assert!(mean < 0.3, "mean error {mean:.2} levels");
    assert!(worst <= 3, "worst error {worst} levels");
}

/// The mirror sphere: each pixel is the cube map along the eye ray reflected about the
/// sphere's analytic normal, where the ray meets the analytic sphere (the mesh's normals and
/// silhouette are a tessellation of it: compared away from the rim, statistically).
#[test]
fn the_sphere_reflects_the_map_about_its_normal() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 128u32;
    let img = rgba8(render(
        &ctx,
        "cube-map",
        &[("object", "sphere")],
        n,
        FileFormat::Png,
        0.5,
    ));
    let faces = renderer::texture::procedural::environment_cube(CUBE_FACE);
    let camera = cube_map_camera();
    let inv = (camera.projection_vulkan(1.0) * camera.view()).inverse();
    let r = MIRROR_SPHERE.0;
    let (mut compared, mut close, mut sum) = (0u32, 0u32, 0.0f64);
    for y in 0..n {
        for x in 0..n {
            let at = |z: f32| {
                let p = inv
                    * glam::Vec4::new(
                        (x as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                        (y as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                        z,
                        1.0,
                    );
                p.xyz() / p.w
            };
            let (o, d) = (camera.eye, (at(1.0) - at(0.0)).normalize());
            // |o + t d| = r, nearest root.
            let b = o.dot(d);
            let disc = b * b - (o.length_squared() - r * r);
            if disc <= 0.0 {
                continue;
            }
            let hit = o + (-b - disc.sqrt()) * d;
            let normal = hit / r;
            if normal.dot(-d) < 0.3 {
                continue;
            }
            let reflected = d - 2.0 * d.dot(normal) * normal;
            let Some(want) = cube_lookup(&faces, CUBE_FACE, reflected) else {
                continue;
            };
            let got = img.get_pixel(x, y).0;
            let err = (0..3)
                .map(|c| (got[c] as i32 - want[c]).abs())
                .max()
                .unwrap();
            compared += 1;
            sum += f64::from(err);
            close += u32::from(err <= 8);
        }
    }
    let mean = sum / f64::from(compared);
    let frac = f64::from(close) / f64::from(compared);
    eprintln!(
        "cube-map sphere: {compared} pixels, mean {mean:.3}, {:.2}% within 8",
        frac * 100.0
    );
    assert!(compared > 2000, "only {compared} pixels compared");
    assert!(mean < 1.0, "mean error {mean:.2} levels");
    assert!(frac > 0.985, "{:.1}% within 8 levels", frac * 100.0);
}
