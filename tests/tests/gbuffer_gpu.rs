//! Chapter 16's G-buffer family on the device, under the validation layer: each technique's
//! frame against an independent CPU computation of the book's equations over the analytic
//! corner scene (kit::gbuffer: axis-aligned boxes and a sphere), ray-cast in f64 here.
use glam::DVec3;
use renderer::effects::ssao;
use renderer::techniques::kit::gbuffer::{
    corner_camera, corner_knot_model, CORNER_BACK, CORNER_BOX, CORNER_FLOOR, CORNER_LEFT,
    CORNER_SPHERE,
};
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render, rgba32f};

/// The ray through the centre of pixel (x, y) of an n×n frame of the corner camera: world
/// origin, world direction whose eye-space z is −1 (so the hit's z_eye is −t).
fn pixel_ray(x: usize, y: usize, n: usize) -> (DVec3, DVec3) {
    let cam = corner_camera();
    let t = (f64::from(cam.fovy_degrees).to_radians() * 0.5).tan();
    let ndc = |i: usize| (i as f64 + 0.5) / n as f64 * 2.0 - 1.0;
    // Vulkan's window y runs down: eye y = -ndc.y * tan.
    let eye_dir = DVec3::new(ndc(x) * t, -ndc(y) * t, -1.0);
    let inv_view = cam.view().as_dmat4().inverse();
    (cam.eye.as_dvec3(), inv_view.transform_vector3(eye_dir))
}

fn slab(o: DVec3, d: DVec3, (lo, hi): (glam::Vec3, glam::Vec3)) -> Option<f64> {
    let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        let inv = 1.0 / d[k];
        let (a, b) = ((lo[k] - o[k]) * inv, (hi[k] - o[k]) * inv);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t0 <= t1).then_some(t0)
}

fn sphere_hit(o: DVec3, d: DVec3, c: DVec3, r: f64) -> bool {
    let oc = o - c;
    let (a, b, cc) = (d.dot(d), oc.dot(d), oc.dot(oc) - r * r);
    b * b - a * cc >= 0.0 && (-b + (b * b - a * cc).sqrt()) > 0.0
}

/// Per pixel of an n×n frame: the linear eye z of the nearest box (−zFar where the ray meets
/// nothing, as the cleared depth 1 linearises), and whether the ray may meet a curved object
/// (the tessellated sphere or the knot's bounding sphere), where the analytic depth is not
/// the rasterised one.
fn corner_depths(n: usize) -> (Vec<f64>, Vec<bool>) {
    let far = f64::from(corner_camera().far);
    let (knot_c, knot_r) = knot_bound();
    let (mut z, mut curved) = (vec![-far; n * n], vec![false; n * n]);
    for y in 0..n {
        for x in 0..n {
            let (o, d) = pixel_ray(x, y, n);
            let t = [CORNER_FLOOR, CORNER_BACK, CORNER_LEFT, CORNER_BOX]
                .into_iter()
                .filter_map(|b| slab(o, d, b))
                .fold(f64::INFINITY, f64::min);
            if t.is_finite() {
                z[y * n + x] = -t;
            }
            curved[y * n + x] = sphere_hit(
                o,
                d,
                CORNER_SPHERE.0.as_dvec3(),
                f64::from(CORNER_SPHERE.1) * 1.01,
            ) || sphere_hit(o, d, knot_c, knot_r);
        }
    }
    (z, curved)
}

#[test]
fn ssao_matches_the_books_estimator_on_the_analytic_corner_scene() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 128;
    let gpu = rgba32f(render(
        &ctx,
        "ssao",
        &[("show", "ao"), ("blur", "0")],
        n as u32,
        FileFormat::Exr,
        0.0,
    ));
    let (z, curved) = corner_depths(n);
    let p = ssao::BOOK;
    let table = ssao::sample_table(8);
    let tile = ssao::rotate_tile(renderer::techniques::ch16::ROTATE_SEED);
    let clamp = |v: i64| v.clamp(0, n as i64 - 1) as usize;
    let (mut checked, mut off, mut worst) = (0usize, 0usize, 0.0f64);
    let mut crease = Vec::new();
    for y in 0..n {
        for x in 0..n {
            let zc = z[y * n + x];
            let plane = tile[(y & 3) * 4 + (x & 3)];
            // Skip pixels where the pixel or one of its samples may see a curved object.
            let mut touches_curved = curved[y * n + x];
            let cpu = ssao::ambient(
                (x as f64 + 0.5, y as f64 + 0.5),
                zc,
                plane,
                &table,
                &p,
                |sx, sy| {
                    let i = clamp(sy) * n + clamp(sx);
                    touches_curved |= curved[i];
                    z[i]
                },
            );
            if touches_curved {
                continue;
            }
            let g = f64::from(gpu.get_pixel(x as u32, y as u32)[0]);
            let e = (g - cpu).abs();
            checked += 1;
            worst = worst.max(e);
            // R16F holds the estimate to 2^-11; a sample whose floor() lands across a box
            // edge from the CPU's (a depth a few ulps off at the edge) changes one term.
            if e > 2e-3 {
                off += 1;
            }
            if cpu < 0.99 {
                crease.push((x, y, cpu, g));
            }
        }
    }
    eprintln!(
        "ssao: {checked} pixels checked, {off} off by > 2e-3, worst {worst:.2e}, {} crease pixels",
        crease.len()
    );
    assert!(checked > n * n / 2, "only {checked} pixels checked");
    assert!(
        off * 200 <= checked,
        "{off} of {checked} pixels differ from the CPU estimator by more than 2e-3 (worst {worst})"
    );
    // The creases (floor/walls/box) are occluded, and there the GPU agrees.
    assert!(crease.len() > 100, "{} crease pixels", crease.len());
    let agree = crease
        .iter()
        .filter(|(_, _, c, g)| (c - g).abs() <= 2e-3)
        .count();
    assert!(
        agree * 100 >= crease.len() * 99,
        "{agree} of {}",
        crease.len()
    );
    // The pixel on the box's front face (z = -0.7) just above the floor: the samples below
    // it land on the floor in front of it.
    let (x, y) = pixel_of(DVec3::new(-1.3, 0.02, -0.699), n);
    let cpu = crease
        .iter()
        .find(|c| (c.0, c.1) == (x, y))
        .unwrap_or_else(|| panic!("pixel ({x}, {y}) at the box's crease is not occluded"));
    assert!(cpu.2 < 0.98 && (cpu.2 - cpu.3).abs() <= 2e-3, "{cpu:?}");
}

/// The pixel of an n×n frame of the corner camera that sees world point `w`.
fn pixel_of(w: DVec3, n: usize) -> (usize, usize) {
    let cam = corner_camera();
    let m = (cam.projection_vulkan(1.0) * cam.view()).as_dmat4();
    let c = m * w.extend(1.0);
    let f = |v: f64| ((v / c.w * 0.5 + 0.5) * n as f64).floor() as usize;
    (f(c.x), f(c.y))
}

#[test]
fn ssao_blur_is_the_box_mean_of_the_raw_estimate() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 64u32;
    let frame = |blur: &str| {
        rgba32f(render(
            &ctx,
            "ssao",
            &[("show", "ao"), ("blur", blur)],
            n,
            FileFormat::Exr,
            0.0,
        ))
    };
    let (raw, blurred) = (frame("0"), frame("4"));
    let at = |x: i64, y: i64| {
        let c = |v: i64| v.clamp(0, i64::from(n) - 1) as u32;
        f64::from(raw.get_pixel(c(x), c(y))[0])
    };
    let mut worst = 0.0f64;
    for y in 0..i64::from(n) {
        for x in 0..i64::from(n) {
            let mean = (0..16)
                .map(|k| at(x + k % 4 - 2, y + k / 4 - 2))
                .sum::<f64>()
                / 16.0;
            let g = f64::from(blurred.get_pixel(x as u32, y as u32)[0]);
            worst = worst.max((g - mean).abs());
        }
    }
    // Both through R16F: the mean of 16 half floats, rounded once more.
    assert!(
        worst < 1e-3,
        "blurred AO differs from the 4x4 box mean by {worst}"
    );
}

#[test]
fn dof_blur_factor_is_the_books_formula_of_the_depth_read_back() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 96u32;
    let (focal, range) = (6.0, 2.0);
    let info = renderer::techniques::find("dof").unwrap();
    let params = renderer::technique::Params::new(
        info,
        &[
            ("show".into(), "coc".into()),
            ("focal".into(), focal.to_string()),
            ("range".into(), range.to_string()),
        ],
    )
    .unwrap();
    let mut fl = renderer::frames::FrameLoop::new(
        &ctx,
        info,
        &params,
        renderer::vk::vk::Extent2D {
            width: n,
            height: n,
        },
        FileFormat::Exr.color_format(),
        renderer::frames::Readout::Auto,
        true,
    )
    .unwrap();
    fl.submit(0.0).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    drop(fl);
    tests::assert_clean(&ctx);
    let Some(renderer::vk::Pixels::Depth { values, .. }) = r.depth else {
        panic!("no depth came back");
    };
    let img = rgba32f(r.image.unwrap().into_pixels().unwrap());
    let cam = corner_camera();
    let (near, far) = (f64::from(cam.near), f64::from(cam.far));
    let (mut worst, mut seen) = (0.0f64, [false; 3]);
    for y in 0..n {
        for x in 0..n {
            let d = f64::from(values[(y * n + x) as usize]);
            // The cleared depth (1) is the background: infinitely far.
            let z = (d < 1.0).then(|| renderer::effects::fog::eye_z(d, near, far));
            let cpu = renderer::effects::dof::blur_factor(focal, z, range);
            let g = f64::from(img.get_pixel(x, y)[0]);
            worst = worst.max((g - cpu).abs());
            // In front of the focal plane, near it, and behind it all occur.
            seen[if cpu > 0.6 {
                0
            } else if cpu > 0.4 {
                1
            } else {
                2
            }] = true;
        }
    }
    // z_eye passes through the RGBA16F G-buffer (2^-11 relative, /range) and the factor
    // through the RGBA16F scene image (2^-11): 3e-3 covers both at |z| <= 8.
    assert!(worst < 3e-3, "blur factor off the CPU formula by {worst}");
    assert_eq!(seen, [true; 3]);
}

/// Per channel of two float frames: the largest difference relative to max(1, b) (half floats
/// round relative to the value) and the mean absolute one.
fn frame_difference(a: &image::Rgba32FImage, b: &image::Rgba32FImage) -> (f64, f64) {
    let (mut worst, mut sum, mut k) = (0.0f64, 0.0f64, 0usize);
    for (p, q) in a.pixels().zip(b.pixels()) {
        for c in 0..3 {
            let e = f64::from((p[c] - q[c]).abs());
            worst = worst.max(e / f64::from(q[c].abs()).max(1.0));
            sum += e;
            k += 1;
        }
    }
    (worst, sum / k as f64)
}

#[test]
fn light_prepass_equals_deferred_for_one_light_and_approximates_it_for_many() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 96;
    let frame = |name: &str, sets: &[(&str, &str)]| {
        rgba32f(render(&ctx, name, sets, n, FileFormat::Exr, 0.4))
    };
    // One light, deferred's Blinn-Phong: the chromaticity (16.34) is the light's own colour,
    // so the image is deferred's up to the RGBA16F light buffer's rounding (2^-11 relative).
    // Deferred's layout C with light volumes rebuilds the point from the same half-float
    // z_eye (its full-screen pass reads the D32 depth instead, which moves a power-70
    // highlight by up to 4e-3).
    let lpp = frame(
        "light-prepass",
        &[("lights", "1"), ("specular", "deferred")],
    );
    let def = frame("deferred", &[("lights", "1"), ("lighting", "volumes")]);
    let (worst, _) = frame_difference(&lpp, &def);
    eprintln!("light-prepass vs deferred, 1 light: worst {worst:.2e}");
    assert!(
        worst < 1.5e-3,
        "one light: light pre-pass differs from deferred by {worst}"
    );
    // 64 coloured lights: the diffuse sum is still exact; the specular's averaged chromaticity
    // and the book's n.l factor move highlights a little.
    let lpp = frame("light-prepass", &[]);
    let def = frame("deferred", &[]);
    let (worst, mean) = frame_difference(&lpp, &def);
    eprintln!("light-prepass vs deferred, 64 lights: worst {worst:.4}, mean {mean:.5}");
    assert!(
        mean < 5e-3 && worst < 0.25,
        "64 lights: worst {worst}, mean {mean}"
    );
    // The specular term (16.33) is there to differ.
    let spec = frame("light-prepass", &[("show", "specular")]);
    assert!(spec.pixels().any(|p| p[0] > 0.05), "no specular highlights");
}

/// The nearest box of the corner scene along the ray: (t, box index, its face normal), and
/// whether a curved object (sphere, knot) may be nearer.
fn corner_hit(o: DVec3, d: DVec3) -> Option<(f64, usize, DVec3, bool)> {
    let boxes = [CORNER_FLOOR, CORNER_BACK, CORNER_LEFT, CORNER_BOX];
    let mut best: Option<(f64, usize)> = None;
    for (i, b) in boxes.iter().enumerate() {
        if let Some(t) = slab(o, d, *b) {
            if best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, i));
            }
        }
    }
    let (t, i) = best?;
    let p = o + d * t;
    let (lo, hi) = (boxes[i].0.as_dvec3(), boxes[i].1.as_dvec3());
    // The face the point lies on: the coordinate nearest a bound.
    let mut normal = DVec3::ZERO;
    let mut gap = f64::INFINITY;
    for k in 0..3 {
        for (bound, sign) in [(lo[k], -1.0), (hi[k], 1.0)] {
            if (p[k] - bound).abs() < gap {
                gap = (p[k] - bound).abs();
                normal = DVec3::ZERO;
                normal[k] = sign;
            }
        }
    }
    let (knot_c, knot_r) = knot_bound();
    let curved = sphere_hit(
        o,
        d,
        CORNER_SPHERE.0.as_dvec3(),
        f64::from(CORNER_SPHERE.1) * 1.01,
    ) || sphere_hit(o, d, knot_c, knot_r);
    Some((t, i, normal, curved))
}

/// The knot's bounding sphere at time 0 (world), 1% larger.
fn knot_bound() -> (DVec3, f64) {
    static BOUND: std::sync::OnceLock<(DVec3, f64)> = std::sync::OnceLock::new();
    *BOUND.get_or_init(|| {
        let knot = renderer::mesh::Mesh::knot(1.0, 4.0, 160, 32);
        let (kc, kr) = knot.bounding_sphere();
        let c = corner_knot_model(0.0)
            .as_dmat4()
            .transform_point3(kc.as_dvec3());
        (c, f64::from(kr) * 0.22 * 1.01)
    })
}

#[test]
fn rsm_gather_is_the_sum_of_1635_over_the_same_texels_of_the_analytic_scene() {
    use renderer::effects::rsm;
    let ctx = context(AllocatorKind::Gpu);
    let (n, map, count) = (40usize, 64u32, 48usize);
    let radius = 0.15f32;
    let gpu = rgba32f(render(
        &ctx,
        "rsm",
        &[
            ("show", "irradiance"),
            ("map", &map.to_string()),
            ("samples", &count.to_string()),
            ("radius", &radius.to_string()),
        ],
        n as u32,
        FileFormat::Exr,
        0.0,
    ));
    let light = renderer::techniques::ch16::rsm_light().unwrap();
    let gather = renderer::techniques::ch16::RsmGather::new(&light, map, radius);
    let lvp = light.view_proj().as_dmat4();
    let inv_lvp = lvp.inverse();
    let to_light = light.to_light.as_dvec3();
    let e = f64::from(renderer::techniques::ch16::RSM_LIGHT_E);
    let area = f64::from(light.texel_area(map));
    let pattern = rsm::sample_pattern(count, renderer::techniques::ch16::PATTERN_SEED);
    let materials = renderer::techniques::kit::gbuffer::CORNER_MATERIALS;
    let eye = corner_camera().eye.as_dvec3();
    // The CPU gather at pixel (x, y): None where the pixel or one of its texels may see a
    // curved object (the analytic depth is not the rasterised one there) or sees nothing.
    let cpu_at = |x: usize, y: usize| -> Option<DVec3> {
        let (o, d) = pixel_ray(x, y, n);
        let (t, _, normal, curved) = corner_hit(o, d)?;
        if curved {
            return None;
        }
        let p = o + d * t;
        // The G-buffer's normal faces the eye.
        let nrm = if normal.dot(eye - p) < 0.0 {
            -normal
        } else {
            normal
        };
        let c = lvp * p.extend(1.0);
        let uv = (c.truncate() / c.w).truncate() * 0.5 + 0.5;
        let mut sum = DVec3::ZERO;
        for (offset, w) in &pattern {
            let s = (uv + *offset * f64::from(radius)) * f64::from(map);
            let (tx, ty) = (s.x.floor(), s.y.floor());
            if tx < 0.0 || ty < 0.0 || tx >= f64::from(map) || ty >= f64::from(map) {
                continue;
            }
            // The texel's ray from the light's near plane.
            let tuv = (glam::DVec2::new(tx, ty) + 0.5) / f64::from(map) * 2.0 - 1.0;
            let near = inv_lvp * glam::DVec4::new(tuv.x, tuv.y, 0.0, 1.0);
            let origin = near.truncate() / near.w;
            let Some((tr, box_index, nr, curved_r)) = corner_hit(origin, -to_light) else {
                continue;
            };
            if curved_r {
                return None;
            }
            let pr = origin - to_light * tr;
            let nr = if nr.dot(to_light) < 0.0 { -nr } else { nr };
            let albedo = materials[box_index]
                .albedo_at(pr.x as f32, pr.z as f32)
                .as_dvec3();
            let flux = rsm::texel_flux(albedo, e, area);
            sum += rsm::irradiance_clamped(p, nrm, pr, nr, flux, f64::from(gather.min_d2)) * *w;
        }
        Some(sum * f64::from(gather.disc_texels()))
    };
    let (mut checked, mut close, mut lit) = (0usize, 0usize, 0usize);
    let mut worst = 0.0f64;
    for y in 0..n {
        for x in 0..n {
            let Some(cpu) = cpu_at(x, y) else {
                continue;
            };
            let g = gpu.get_pixel(x as u32, y as u32);
            let g = DVec3::new(f64::from(g[0]), f64::from(g[1]), f64::from(g[2]));
            let err = (g - cpu).abs().max_element() / cpu.max_element().max(0.05);
            checked += 1;
            worst = worst.max(err);
            if err < 0.05 {
                close += 1;
            }
            if cpu.max_element() > 0.05 {
                lit += 1;
            }
        }
    }
    eprintln!("rsm: {checked} pixels checked, {close} within 5%, {lit} lit, worst {worst:.3}");
    assert!(checked > n * n / 3, "only {checked} pixels checked");
    assert!(
        lit > checked / 4,
        "only {lit} pixels receive indirect light"
    );
    assert!(
        close * 100 >= checked * 95,
        "{close} of {checked} pixels within 5%"
    );
}

#[test]
fn rsm_direct_light_is_lambert_outside_the_analytic_shadow_and_dark_inside() {
    let ctx = context(AllocatorKind::Gpu);
    let n = 64usize;
    let gpu = rgba32f(render(
        &ctx,
        "rsm",
        &[("show", "direct"), ("samples", "1")],
        n as u32,
        FileFormat::Exr,
        0.0,
    ));
    let light = renderer::techniques::ch16::rsm_light().unwrap();
    let l = light.to_light.as_dvec3();
    let e = f64::from(renderer::techniques::ch16::RSM_LIGHT_E);
    let floor = renderer::techniques::kit::gbuffer::CORNER_MATERIALS[0];
    let (sc, sr) = (CORNER_SPHERE.0.as_dvec3(), f64::from(CORNER_SPHERE.1));
    let (kc, kr) = knot_bound();
    let (mut inside, mut outside) = (0, 0);
    for y in 0..n {
        for x in 0..n {
            let (o, d) = pixel_ray(x, y, n);
            // The floor's top face only.
            let Some((t, 0, normal, false)) = corner_hit(o, d) else {
                continue;
            };
            if normal.y < 0.5 {
                continue;
            }
            let p = o + d * t;
            // Towards the light: the sphere well inside or well outside its silhouette, away
            // from the knot and the boxes (a PCF kernel straddles edges).
            let blocked = |r: f64| sphere_hit(p, l, sc, r);
            // Within 0.2 of the walls or the box the kernel reaches their texels: skipped.
            let (bl, bh) = (CORNER_BOX.0.as_dvec3(), CORNER_BOX.1.as_dvec3());
            let near_box =
                p.x > bl.x - 0.2 && p.x < bh.x + 0.2 && p.z > bl.z - 0.2 && p.z < bh.z + 0.2;
            // Nor at the edge of the box's shadow: the ray must clear the box grown by 0.2.
            let grown = ((bl - 0.2).as_vec3(), (bh + 0.2).as_vec3());
            let near_box = near_box || slab(p, l, grown).is_some();
            let clear = !blocked(sr * 1.2)
                && !near_box
                && p.x > -2.8
                && p.z > -2.8
                && !sphere_hit(p, l, kc, kr * 1.2)
                && corner_hit(p + l * 0.05, l).is_none();
            let g = f64::from(gpu.get_pixel(x as u32, y as u32)[0]);
            if blocked(sr * 0.8) {
                inside += 1;
                assert!(g < 1e-3, "pixel ({x}, {y}) in the sphere's shadow: {g}");
            } else if clear {
                outside += 1;
                let want = f64::from(floor.albedo_at(p.x as f32, p.z as f32).x) * e * l.y;
                // The albedo passes through the RGBA8 G-buffer.
                assert!(
                    (g - want).abs() < 3e-3,
                    "pixel ({x}, {y}) at {p} lit: {g} vs {want}"
                );
            }
        }
    }
    assert!(
        inside > 10 && outside > 200,
        "{inside} shadowed, {outside} lit pixels"
    );
}

#[test]
fn splatting_adds_each_lights_1635_within_its_splat_and_picks_lights_on_the_surfaces() {
    use renderer::effects::rsm;
    let ctx = context(AllocatorKind::Gpu);
    let n = 48usize;
    let (eps, map) = (0.01f64, 256u32);
    let info = renderer::techniques::find("splatting").unwrap();
    let params = renderer::technique::Params::new(
        info,
        &[
            ("show".into(), "irradiance".into()),
            ("epsilon".into(), eps.to_string()),
        ],
    )
    .unwrap();
    let mut fl = renderer::frames::FrameLoop::new(
        &ctx,
        info,
        &params,
        renderer::vk::vk::Extent2D {
            width: n as u32,
            height: n as u32,
        },
        FileFormat::Exr.color_format(),
        renderer::frames::Readout::Auto,
        false,
    )
    .unwrap();
    fl.submit(0.0).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    let results = fl.results().unwrap();
    drop(fl);
    tests::assert_clean(&ctx);
    let gpu = rgba32f(r.image.unwrap().into_pixels().unwrap());
    let v3 = |j: &serde_json::Value| {
        DVec3::new(
            j[0].as_f64().unwrap(),
            j[1].as_f64().unwrap(),
            j[2].as_f64().unwrap(),
        )
    };
    let lights: Vec<(DVec3, f64, DVec3, DVec3)> = results["lights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| {
            (
                v3(&l["position"]),
                l["radius"].as_f64().unwrap(),
                v3(&l["normal"]),
                v3(&l["flux"]),
            )
        })
        .collect();
    assert_eq!(lights.len(), 64);
    let min_d2 = results["min_d2"].as_f64().unwrap();

    // Each light is its stratum's centre texel, ray-cast from the light onto the analytic
    // scene, with the stratum's flux.
    let light = renderer::techniques::ch16::rsm_light().unwrap();
    let inv_lvp = light.view_proj().as_dmat4().inverse();
    let to_light = light.to_light.as_dvec3();
    let stratum = map / 8;
    let texel_flux = f64::from(renderer::techniques::ch16::RSM_LIGHT_E)
        * f64::from(light.texel_area(map))
        * f64::from(stratum * stratum);
    let materials = renderer::techniques::kit::gbuffer::CORNER_MATERIALS;
    let mut on_boxes = 0;
    for (i, (pos, radius, normal, flux)) in lights.iter().enumerate() {
        let (sx, sy) = ((i % 8) as u32, (i / 8) as u32);
        let t = glam::DVec2::new(
            f64::from(sx * stratum + stratum / 2),
            f64::from(sy * stratum + stratum / 2),
        );
        let tuv = (t + 0.5) / f64::from(map) * 2.0 - 1.0;
        let near = inv_lvp * glam::DVec4::new(tuv.x, tuv.y, 0.0, 1.0);
        let origin = near.truncate() / near.w;
        let Some((tr, b, nr, false)) = corner_hit(origin, -to_light) else {
            continue;
        };
        let pr = origin - to_light * tr;
        let nr = if nr.dot(to_light) < 0.0 { -nr } else { nr };
        let want = materials[b].albedo_at(pr.x as f32, pr.z as f32).as_dvec3() * texel_flux;
        assert!(
            (*pos - pr).length() < 0.01,
            "light {i} at {pos}, texel's ray hits {pr}"
        );
        assert!(
            (*normal - nr).length() < 1e-2,
            "light {i} normal {normal} vs {nr}"
        );
        assert!(
            (*flux - want).abs().max_element() < 0.01 * want.max_element(),
            "light {i} flux {flux} vs {want}"
        );
        // Its radius: where max(flux)/(pi d^2) = epsilon.
        let r = (flux.max_element() / std::f64::consts::PI / eps).sqrt();
        assert!(
            (radius - r).abs() < 1e-3 * r,
            "light {i} radius {radius} vs {r}"
        );
        on_boxes += 1;
    }
    // The map's outer strata see nothing, some see the sphere or the knot.
    assert!(on_boxes > 16, "only {on_boxes} lights checked");

    // At each analytic pixel: every light within its sphere is in, every light outside its
    // splat's rectangle is out, and the lights between contribute under epsilon*pi each.
    let eye = corner_camera().eye.as_dvec3();
    let (mut checked, mut close) = (0usize, 0usize);
    for y in 0..n {
        for x in 0..n {
            let (o, d) = pixel_ray(x, y, n);
            let Some((t, _, normal, false)) = corner_hit(o, d) else {
                continue;
            };
            let p = o + d * t;
            let nrm = if normal.dot(eye - p) < 0.0 {
                -normal
            } else {
                normal
            };
            let (mut inside, mut all) = (DVec3::ZERO, DVec3::ZERO);
            for (pos, radius, nl, flux) in &lights {
                if *radius <= 0.0 {
                    continue;
                }
                let e = rsm::irradiance_clamped(p, nrm, *pos, *nl, *flux, min_d2);
                all += e;
                if (p - *pos).length() <= *radius {
                    inside += e;
                } else {
                    assert!(e.max_element() <= eps * std::f64::consts::PI * 1.001);
                }
            }
            let g = gpu.get_pixel(x as u32, y as u32);
            let g = DVec3::new(f64::from(g[0]), f64::from(g[1]), f64::from(g[2]));
            let tol = 0.03 * all.max_element() + 2e-3;
            checked += 1;
            if (0..3).all(|k| g[k] >= inside[k] - tol && g[k] <= all[k] + tol) {
                close += 1;
            }
        }
    }
    eprintln!("splatting: {on_boxes} lights checked, {close} of {checked} pixels in bounds");
    assert!(checked > n * n / 3, "only {checked} pixels checked");
    assert!(
        close * 100 >= checked * 97,
        "{close} of {checked} pixels in bounds"
    );
}

#[test]
fn ambient_cubes_project_their_faces_as_the_cpu_does_and_are_looked_up_trilinearly() {
    use renderer::lighting::env::{texel_dir, texel_solid_angle, AmbientCube, CubeFace};
    let ctx = context(AllocatorKind::Gpu);
    let (n, size) = (48usize, 8usize);
    let info = renderer::techniques::find("ambient-cubes").unwrap();
    let params = renderer::technique::Params::new(
        info,
        &[
            ("show".into(), "ambient".into()),
            ("grid".into(), "2".into()),
            ("size".into(), size.to_string()),
            ("verify".into(), "on".into()),
        ],
    )
    .unwrap();
    let mut fl = renderer::frames::FrameLoop::new(
        &ctx,
        info,
        &params,
        renderer::vk::vk::Extent2D {
            width: n as u32,
            height: n as u32,
        },
        FileFormat::Exr.color_format(),
        renderer::frames::Readout::Auto,
        false,
    )
    .unwrap();
    fl.submit(0.0).unwrap();
    let r = fl.finish().unwrap().pop().unwrap();
    let results = fl.results().unwrap();
    drop(fl);
    tests::assert_clean(&ctx);
    let gpu = rgba32f(r.image.unwrap().into_pixels().unwrap());
    let radiance: Vec<f64> = results["radiance"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let faces: Vec<DVec3> = results["faces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            DVec3::new(
                f[0].as_f64().unwrap(),
                f[1].as_f64().unwrap(),
                f[2].as_f64().unwrap(),
            )
        })
        .collect();
    let centres = renderer::techniques::ch16::cube_centres(2);
    assert_eq!(faces.len(), centres.len() * 6);
    let texel = |layer: usize, i: usize, j: usize| {
        let k = ((layer * size + j) * size + i) * 4;
        DVec3::new(radiance[k], radiance[k + 1], radiance[k + 2])
    };
    let sky = DVec3::from(renderer::techniques::ch16::CUBES_SKY.map(f64::from));
    let (mut sky_texels, mut sky_wrong) = (0, 0);
    for (c, centre) in centres.iter().enumerate() {
        // The CPU projection of the GPU's own faces: (1/pi) sum L max(d.axis, 0) dOmega.
        for k in CubeFace::ALL {
            let mut sum = DVec3::ZERO;
            for f in CubeFace::ALL {
                for j in 0..size {
                    for i in 0..size {
                        let d = texel_dir(f, i, j, size).unwrap();
                        let w = d.dot(k.axis()).max(0.0) * texel_solid_angle(i, j, size).unwrap();
                        sum += texel(c * 6 + f.index(), i, j) * w;
                    }
                }
            }
            let cpu = sum / std::f64::consts::PI;
            let g = faces[c * 6 + k.index()];
            assert!(
                (g - cpu).abs().max_element() < 1e-4 * cpu.max_element().max(1.0),
                "cube {c} face {k:?}: GPU {g} vs CPU {cpu}"
            );
        }
        // Each face texel sees along texel_dir: the sky where that ray meets nothing.
        for f in CubeFace::ALL {
            for j in 0..size {
                for i in 0..size {
                    let d = texel_dir(f, i, j, size).unwrap();
                    if corner_hit(centre.as_dvec3(), d).is_none() {
                        sky_texels += 1;
                        if (texel(c * 6 + f.index(), i, j) - sky).abs().max_element() > 1e-6 {
                            sky_wrong += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(
        sky_texels > 20 && sky_wrong * 50 <= sky_texels,
        "{sky_wrong} of {sky_texels} sky texels"
    );
    // The cube nearest the red wall sees it on its -X face.
    let red = faces[CubeFace::NegX.index()];
    assert!(red.x > 1.3 * red.y, "-X face of cube 0: {red}");

    // The lookup: trilinear among the 8 cubes of the 2x2x2 grid, each AmbientCube::eval(n).
    let lo = renderer::techniques::ch16::CUBES_GRID.0.as_dvec3();
    let hi = renderer::techniques::ch16::CUBES_GRID.1.as_dvec3();
    let eye = corner_camera().eye.as_dvec3();
    let (mut checked, mut worst) = (0, 0.0f64);
    for y in 0..n {
        for x in 0..n {
            let (o, d) = pixel_ray(x, y, n);
            let Some((t, _, normal, false)) = corner_hit(o, d) else {
                continue;
            };
            let p = o + d * t;
            let nrm = if normal.dot(eye - p) < 0.0 {
                -normal
            } else {
                normal
            };
            let f = ((p - lo) / (hi - lo)).clamp(DVec3::ZERO, DVec3::ONE);
            let mut cpu = DVec3::ZERO;
            for (c, _) in centres.iter().enumerate() {
                let (cx, cy, cz) = (c % 2, (c / 2) % 2, c / 4);
                let w = |b: usize, t: f64| if b == 1 { t } else { 1.0 - t };
                let weight = w(cx, f.x) * w(cy, f.y) * w(cz, f.z);
                let mut colors = [glam::Vec3::ZERO; 6];
                for k in 0..6 {
                    colors[k] = faces[c * 6 + k].as_vec3();
                }
                cpu += (AmbientCube { colors }.eval(nrm.as_vec3())).as_dvec3() * weight;
            }
            let g = gpu.get_pixel(x as u32, y as u32);
            let g = DVec3::new(f64::from(g[0]), f64::from(g[1]), f64::from(g[2]));
            worst = worst.max((g - cpu).abs().max_element());
            checked += 1;
        }
    }
    eprintln!("ambient-cubes: {sky_texels} sky texels ({sky_wrong} off), lookup at {checked} pixels, worst {worst:.2e}");
    assert!(checked > n * n / 3);
    // The point comes from the RGBA16F G-buffer's z_eye: trilinear weights move by ~1e-3.
    assert!(
        worst < 2e-3,
        "lookup off the CPU trilinear blend by {worst}"
    );
}
