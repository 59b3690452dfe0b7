//! Deferred shading (book sec. 16.13) on the CPU: the two-component normal encoding of the
//! optimised G-buffer (Fig. 16.34), depth buffer ↔ z_eye (16.27)–(16.31), position
//! reconstruction from a frustum ray (Fig. 16.33), the point lights of the demo scene, their
//! std430 GPU layout, the one shading model used by the full-screen and the light-volume
//! lighting paths, and the scale of a low-poly light volume that encloses a light's sphere.
//!
//! This file is the twin of `shaders-glsl/common/deferred.glsl`: `encode_normal` ↔
//! `encodeNormal`, `decode_normal` ↔ `decodeNormal`, `depth_from_z_eye` ↔ `depthFromZEye`,
//! `z_eye_from_depth` ↔ `zEyeFromDepth`, `position_from_ray` ↔ `positionFromRay`,
//! `shade_light` ↔ `shadeLight`, [`GpuLight`] ↔ `struct Light`, [`AMBIENT`] ↔
//! `DEFERRED_AMBIENT`; same parameter order and the same f32 operations in the same order, so
//! a GPU image of `DEFERRED_AMBIENT * albedo + sum(shadeLight)` agrees with [`shade`] to float
//! rounding (the G-buffer's storage precision aside).
//!
//! Conventions: everything is in eye space (right-handed, the camera looks down −z, so
//! z_eye < 0 in front of it); normals are unit; depth is Vulkan's window depth in 0..1 as
//! produced by [`crate::math::projection::vulkan::perspective`].
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec2, Vec3};

use crate::color::models::hsv_normalized_to_rgb;

/// Ambient weight of [`shade`]: the image is `AMBIENT * albedo` where no light reaches.
pub const AMBIENT: f32 = 0.05;
/// The book's gloss k_s of G-buffer C (Fig. 16.34).
pub const BOOK_KS: f32 = 0.7;
/// The book's specular power of G-buffers B and C (`specPower = 70.0`).
pub const BOOK_POWER: f32 = 70.0;
/// The most lights [`book_lights`] is tuned for (radius and intensity laws hold up to here).
pub const MAX_LIGHTS: usize = 1024;
/// Centre of the box [`book_lights`] scatters lights in.
pub const LIGHT_BOX_CENTRE: Vec3 = Vec3::ZERO;
/// Half-extent of that box: it covers the torus knot (radius ~1.6 about the origin) and the
/// ground plane at y = −1.3.
pub const LIGHT_BOX_HALF: Vec3 = Vec3::new(2.2, 1.4, 2.2);

// ---- normal encoding (Fig. 16.34) -------------------------------------------------------------

/// The book's two-component normal: (n_x, n_y) for n_z ≥ 0, (n_x + 3, n_y) for n_z < 0, which
/// moves x from [−1, 1] to [2, 4] so the sign of n_z survives.
pub fn encode_normal(n: Vec3) -> Vec2 {
    if n.z < 0.0 {
        return Vec2::new(n.x + 3.0, n.y);
    }
    Vec2::new(n.x, n.y)
}

/// Inverse of [`encode_normal`]: x > 1.5 means n_z < 0 (x − 3 is n_x); n_z = ±sqrt(1 − n_x² −
/// n_y²), the radicand clamped at 0 so storage rounding cannot give NaN. Near the equator the
/// decoded n_z carries an absolute error of about sqrt(radicand rounding) ≈ 3e-4 in f32 (the
/// square root amplifies it); n_x and n_y come back exactly (n_z ≥ 0) or to ulp(3) (n_z < 0).
pub fn decode_normal(e: Vec2) -> Vec3 {
    if e.x > 1.5 {
        let nx = e.x - 3.0;
        let nz = -(1.0 - nx * nx - e.y * e.y).max(0.0).sqrt();
        return Vec3::new(nx, e.y, nz);
    }
    Vec3::new(e.x, e.y, (1.0 - e.x * e.x - e.y * e.y).max(0.0).sqrt())
}

// ---- depth <-> z_eye (16.27)-(16.31) ----------------------------------------------------------

/// Window depth d of an eye-space depth `z_eye` (< 0 in front of the camera), the corrected
/// (16.30): d = (far + far·near/z_eye)/(far − near); 0 at z_eye = −near, 1 at z_eye = −far.
///
/// ERRATUM (16.30): the printed formula is garbled; the form used is (1 + d')/2 with d' of
/// (16.29), which simplifies to the expression above.
///
/// The book derives it for OpenGL (NDC z in −1..1, then window depth (1 + z)/2). The same
/// formula holds for Vulkan's 0..1 depth with the project's `vulkan::perspective`, whose third
/// row (0, 0, f/(n−f), nf/(n−f)) and w = −z_eye give z_clip/w_clip = (f + fn/z_eye)/(f − n)
/// directly (tested against the matrix below).
pub fn depth_from_z_eye(z_eye: f32, near: f32, far: f32) -> f32 {
    (far + far * near / z_eye) / (far - near)
}

/// Eye-space depth of window depth `d`, (16.31): z_eye = far·near/(d·(far − near) − far).
/// Valid for Vulkan's 0..1 depth with `vulkan::perspective` (see [`depth_from_z_eye`]).
/// Conditioning: a depth error δd gives a relative z error of about δd·|z_eye|/near, so the
/// reconstruction from an f32 (D32) depth is good to ~1e-5 only while far/near ≲ 100.
pub fn z_eye_from_depth(d: f32, near: f32, far: f32) -> f32 {
    far * near / (d * (far - near) - far)
}

/// Eye-space point on the frustum ray `ray` (any eye-space point of that pixel's ray with
/// ray.z ≠ 0, e.g. the interpolated position on the z = −1 plane of Fig. 16.33) at depth
/// `z_eye`: ray·(z_eye/ray.z).
pub fn position_from_ray(ray: Vec3, z_eye: f32) -> Vec3 {
    ray * (z_eye / ray.z)
}

// ---- lights -----------------------------------------------------------------------------------

/// A point light of the deferred demo, in world space; it reaches exactly `radius` (the light
/// volume's sphere) with the windowed falloff of [`shade_light`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// World-space position.
    pub position: Vec3,
    /// Radius of influence: the contribution is exactly 0 at and beyond it.
    pub radius: f32,
    /// Linear RGB colour times intensity (may exceed 1).
    pub color: Vec3,
}

/// One light as the shaders read it (`struct Light` of `common/deferred.glsl`): two vec4, 32
/// bytes, the same layout and stride under std430 and std140 (no padding anywhere).
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuLight {
    /// offset 0: xyz = EYE-space position, w = radius.
    pub position_radius: [f32; 4],
    /// offset 16: rgb = colour, w unused (0).
    pub color: [f32; 4],
}

impl GpuLight {
    /// A light at eye-space `position_eye`.
    pub fn new(position_eye: Vec3, radius: f32, color: Vec3) -> GpuLight {
        GpuLight {
            position_radius: [position_eye.x, position_eye.y, position_eye.z, radius],
            color: [color.x, color.y, color.z, 0.0],
        }
    }

    /// Eye-space position.
    pub fn position(&self) -> Vec3 {
        let [x, y, z, _] = self.position_radius;
        Vec3::new(x, y, z)
    }

    /// Radius of influence.
    pub fn radius(&self) -> f32 {
        self.position_radius[3]
    }

    /// Colour.
    pub fn color(&self) -> Vec3 {
        let [r, g, b, _] = self.color;
        Vec3::new(r, g, b)
    }
}

impl PointLight {
    /// The GPU record for the camera `view` (world → eye): eye-space position in xyz, radius
    /// in w. `view` must be rigid (as `look_at` is), so the radius is unchanged.
    pub fn to_gpu(&self, view: Mat4) -> GpuLight {
        GpuLight::new(
            view.transform_point3(self.position),
            self.radius,
            self.color,
        )
    }
}

/// Every light of `lights` as [`PointLight::to_gpu`] for `view`.
pub fn lights_to_gpu(lights: &[PointLight], view: Mat4) -> Vec<GpuLight> {
    lights.iter().map(|l| l.to_gpu(view)).collect()
}

/// The PCG hash of Jarzynski & Olano ("Hash Functions for GPU Rendering", JCGT 2020): one
/// LCG step followed by PCG's RXS-M-XS output permutation, u32 → u32, a bijection.
fn pcg_hash(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// Uniform in [0, 1): the top 24 bits of `h` (exact in f32).
fn unit_float(h: u32) -> f32 {
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Radius of each of `count` demo lights: LIGHT_RADIUS_64 for 64 lights, shrinking as cbrt(count) so the
/// light volumes overlap modestly at any count (their total volume stays ~constant):
/// clamp(LIGHT_RADIUS_64/cbrt(count/64), 0.3, 2.5).
/// Radius and intensity of each light when there are 64 (tuned by eye so the default image,
/// 64 lights on the knot and ground, neither saturates nor leaves dark gaps).
pub const LIGHT_RADIUS_64: f32 = 1.6;
pub const LIGHT_INTENSITY_64: f32 = 0.55;

pub fn book_light_radius(count: usize) -> f32 {
    (LIGHT_RADIUS_64 / (count as f32 / 64.0).cbrt()).clamp(0.3, 2.5)
}

/// Intensity of each of `count` demo lights: LIGHT_INTENSITY_64 for 64 lights, falling as sqrt(count) so the
/// summed image does not saturate as the count grows: clamp(LIGHT_INTENSITY_64/sqrt(count/64), 0.05, 1.5).
pub fn book_light_intensity(count: usize) -> f32 {
    (LIGHT_INTENSITY_64 / (count as f32 / 64.0).sqrt()).clamp(0.05, 1.5)
}

/// `count` deterministic point lights for the deferred demo (tuned for count ≤
/// [`MAX_LIGHTS`]); the same (`count`, `seed`) always gives the same lights, and light i does
/// not depend on `count` except through radius and intensity.
///
/// Random numbers: u_k(i) = top 24 bits of pcg(pcg(seed) ^ pcg(8i + k)) / 2^24 with the PCG
/// hash of Jarzynski & Olano 2020 (`pcg_hash`), k = 0..4. Position = centre + (2u − 1)·half of
/// the box [`LIGHT_BOX_CENTRE`] ± [`LIGHT_BOX_HALF`] (k = 0, 1, 2); colour = HSV(hue u_3,
/// saturation 0.5 + 0.5·u_4, value 1)·[`book_light_intensity`]; radius
/// [`book_light_radius`].
pub fn book_lights(count: usize, seed: u32) -> Vec<PointLight> {
    let radius = book_light_radius(count);
    let intensity = book_light_intensity(count);
    let key = pcg_hash(seed);
    (0..count)
        .map(|i| {
            let u = |k: u32| unit_float(pcg_hash(key ^ pcg_hash((i as u32) * 8 + k)));
            let t = Vec3::new(u(0), u(1), u(2));
            let position = LIGHT_BOX_CENTRE + (t * 2.0 - Vec3::ONE) * LIGHT_BOX_HALF;
            let color = hsv_normalized_to_rgb(u(3), 0.5 + 0.5 * u(4), 1.0) * intensity;
            PointLight {
                position,
                radius,
                color,
            }
        })
        .collect()
}

// ---- shading ----------------------------------------------------------------------------------

/// `s` normalised, or 0 for a (near-)zero vector (the guard of `models::halfway`).
fn safe_normalize(s: Vec3) -> Vec3 {
    let d = s.dot(s);
    if d > 1e-12 {
        s * (1.0 / d.sqrt())
    } else {
        Vec3::ZERO
    }
}

/// One light's contribution at eye-space point `p` with unit normal `n` (no ambient):
/// color·att·(max(n·l, 0)·albedo + ks·spec), l = normalize(light − p), d = |light − p|,
/// att = clamp(1 − (d/r)², 0, 1)², v = normalize(−p), h = normalize(l + v),
/// spec = max(n·h, 0)^power where n·l > 0, else 0.
///
/// The falloff is windowed: exactly 0 at the light volume's sphere (d = r), so a full-screen
/// pass over all lights and light volumes (which skip the pixels outside a light's sphere)
/// give the same image.
///
/// Not the book's diffuse max(0.2, l·n): that per-light floor is an ambient term that only
/// makes sense with one light. Summed over 64 lights it would add 64·0.2 of ambient and wash
/// the image out, and since light volumes skip pixels outside a light it would make them
/// differ from a full-screen pass. The ambient is added once instead ([`AMBIENT`] in
/// [`shade`]).
///
/// Degenerate inputs give 0 or a finite value, never NaN: r ≤ 0 or the light exactly at `p`
/// contribute 0; p at the eye (v = 0) uses h = l.
pub fn shade_light(p: Vec3, n: Vec3, albedo: Vec3, ks: f32, power: f32, light: &GpuLight) -> Vec3 {
    let to_light = light.position() - p;
    let r = light.radius();
    let d = to_light.length();
    if r <= 0.0 || d <= 0.0 {
        return Vec3::ZERO;
    }
    let x = d / r;
    let w = (1.0 - x * x).clamp(0.0, 1.0);
    let att = w * w;
    let l = to_light * (1.0 / d);
    let nl = n.dot(l);
    if att <= 0.0 || nl <= 0.0 {
        return Vec3::ZERO;
    }
    let v = safe_normalize(-p);
    let h = safe_normalize(l + v);
    let nh = n.dot(h).max(0.0);
    let spec = if nh > 0.0 { nh.powf(power) } else { 0.0 };
    light.color() * att * (albedo * nl + Vec3::splat(ks * spec))
}

/// The deferred shading model at eye-space point `p_eye` with unit normal `n_eye`:
/// [`AMBIENT`]·albedo + Σ [`shade_light`] over `lights_eye` (eye-space lights). The GPU's
/// `DEFERRED_AMBIENT * albedo + sum of shadeLight` is the same sum.
pub fn shade(
    p_eye: Vec3,
    n_eye: Vec3,
    albedo: Vec3,
    ks: f32,
    power: f32,
    lights_eye: &[GpuLight],
) -> Vec3 {
    let mut c = albedo * AMBIENT;
    for light in lights_eye {
        c += shade_light(p_eye, n_eye, albedo, ks, power, light);
    }
    c
}

// ---- light volumes ----------------------------------------------------------------------------

/// The radius to build (or scale) a light-volume `Mesh::sphere(_, slices, stacks)` with so
/// that the low-poly polyhedron circumscribes the true sphere of `radius`: every point of
/// that sphere lies inside it, so rasterising the volume covers every pixel the light can
/// reach. `slices` and `stacks` are clamped as `Mesh::sphere` clamps them (≥ 3, ≥ 2).
///
/// Derivation: the UV sphere's vertices lie on the unit sphere and it is convex, so the
/// largest ball inside it has the radius of its nearest face plane. A band between polar
/// angles θ_i and θ_i + Δθ (Δθ = π/stacks, the pole caps included) is cut by the mid-meridian
/// plane in the line through (c·sin θ_i, cos θ_i) and (c·sin θ_{i+1}, cos θ_{i+1}) (radial,
/// axial), c = cos(π/slices) being the distance of a slice edge's midpoint from the axis. That
/// line's distance from the centre is c·cos(Δθ/2)/sqrt(1 − (1 − c²)·cos²m), m the band's
/// middle polar angle; it is smallest for the band nearest the equator: m = π/2 for odd
/// `stacks` (inradius c·cos(π/(2·stacks)) exactly), m = π/2 − Δθ/2 for even. The result is
/// radius/inradius with a 1e-4 relative margin for the f32 rounding of the mesh's vertices.
pub fn light_sphere_scale(radius: f32, slices: u32, stacks: u32) -> f32 {
    let (slices, stacks) = (slices.max(3), stacks.max(2));
    let pi = std::f64::consts::PI;
    let c = (pi / f64::from(slices)).cos();
    let dt = pi / f64::from(stacks);
    let cos_m = if stacks % 2 == 1 {
        0.0
    } else {
        (0.5 * dt).sin()
    };
    let inradius = c * (0.5 * dt).cos() / (1.0 - (1.0 - c * c) * cos_m * cos_m).sqrt();
    (f64::from(radius) / inradius * (1.0 + 1e-4)) as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::projection::{look_at, vulkan};
    use crate::mesh::Mesh;
    use glam::{DVec3, Vec4};

    /// ~`count` deterministic unit vectors: a Fibonacci spiral over the sphere plus rings just
    /// above, on and just below the equator, rounded to f32.
    fn unit_vectors(count: usize) -> Vec<Vec3> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let mut v: Vec<Vec3> = (0..count)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
                let r = (1.0 - z * z).sqrt();
                let phi = golden * i as f64;
                DVec3::new(r * phi.cos(), r * phi.sin(), z).as_vec3()
            })
            .collect();
        for z in [
            -0.2, -1e-2, -1e-3, -1e-5, -1e-7, 0.0, 1e-7, 1e-5, 1e-3, 1e-2, 0.2,
        ] {
            for k in 0..16 {
                let phi = std::f64::consts::TAU * f64::from(k) / 16.0 + 0.1;
                let r = (1.0f64 - z * z).sqrt();
                v.push(DVec3::new(r * phi.cos(), r * phi.sin(), z).as_vec3());
            }
        }
        v.extend([
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::NEG_X,
            Vec3::NEG_Y,
            Vec3::NEG_Z,
        ]);
        v
    }

    #[test]
    fn normal_round_trip_both_hemispheres_and_equator() {
        let vs = unit_vectors(1000);
        assert!(vs.len() >= 1000);
        for n in vs {
            let d = decode_normal(encode_normal(n));
            assert!(d.is_finite(), "{n} -> {d}");
            // x, y: exact for n_z >= 0, to ulp(3) = 2.4e-7 for n_z < 0.
            assert!((d.x - n.x).abs() <= 2.5e-7 && d.y == n.y, "{n} -> {d}");
            // The hemisphere is kept (n_z = 0 may decode to a tiny positive n_z).
            assert!(d.z * n.z >= 0.0, "{n} -> {d}");
            if n.z.abs() >= 0.05 {
                assert!((d - n).length() <= 1e-5, "{n} -> {d}");
            } else {
                // Near the equator n_z = sqrt(1 - x^2 - y^2) amplifies the f32 residual of
                // |n| = 1: bound n_z^2 instead (the radicand is off by a few ulps of 1).
                assert!((d.z * d.z - n.z * n.z).abs() <= 5e-7, "{n} -> {d}");
                assert!((d.z - n.z).abs() <= 1e-3, "{n} -> {d}");
            }
        }
    }

    #[test]
    fn encoded_x_range_marks_the_hemisphere() {
        for n in unit_vectors(1000) {
            let e = encode_normal(n);
            if n.z >= 0.0 {
                assert!((-1.0..=1.0).contains(&e.x), "{n} -> {e}");
            } else {
                assert!((2.0..=4.0).contains(&e.x), "{n} -> {e}");
            }
            assert!((-1.0..=1.0).contains(&e.y));
        }
    }

    #[test]
    fn depth_formulas_match_the_vulkan_perspective_and_invert() {
        for (near, far) in [(0.1f32, 10.0f32), (0.5, 20.0), (1.0, 50.0), (0.05, 5.0)] {
            let proj = vulkan::perspective(1.0, 1.5, near, far).unwrap();
            assert_eq!(depth_from_z_eye(-near, near, far), 0.0);
            assert!((depth_from_z_eye(-far, near, far) - 1.0).abs() <= 1e-6);
            let (z0, z1) = (-near * 1.01, -far * 0.99);
            for k in 0..=200 {
                // Geometric spacing: as many samples near the camera as far from it.
                let z = z0 * (z1 / z0).powf(k as f32 / 200.0);
                let clip = proj * Vec4::new(0.0, 0.0, z, 1.0);
                let d_matrix = clip.z / clip.w;
                let d = depth_from_z_eye(z, near, far);
                assert!(
                    (d - d_matrix).abs() <= 1e-5 * d_matrix.abs(),
                    "near {near} far {far} z {z}: {d} vs matrix {d_matrix}"
                );
                for dd in [d, d_matrix] {
                    let back = z_eye_from_depth(dd, near, far);
                    assert!(
                        (back - z).abs() <= 1e-5 * z.abs(),
                        "near {near} far {far} z {z}: d {dd} -> {back}"
                    );
                }
            }
        }
    }

    #[test]
    fn position_from_ray_recovers_the_point() {
        let p = Vec3::new(0.7, -0.4, -3.5);
        for ray in [p / -p.z, p / p.z.abs() * 2.0, p * 0.3] {
            let q = position_from_ray(ray, p.z);
            assert!((q - p).length() <= 1e-6 * p.length(), "{ray}: {q}");
        }
    }

    #[test]
    fn gpu_light_layout_is_std430_and_to_gpu_is_eye_space() {
        assert_eq!(std::mem::size_of::<GpuLight>(), 32);
        assert_eq!(std::mem::align_of::<GpuLight>(), 16);
        assert_eq!(std::mem::offset_of!(GpuLight, position_radius), 0);
        assert_eq!(std::mem::offset_of!(GpuLight, color), 16);
        let view = look_at(Vec3::new(3.0, 2.0, 4.0), Vec3::ZERO, Vec3::Y).unwrap();
        let l = PointLight {
            position: Vec3::new(1.0, -0.5, 0.25),
            radius: 1.75,
            color: Vec3::new(0.9, 0.2, 0.4),
        };
        let g = l.to_gpu(view);
        let eye = (view * l.position.extend(1.0)).truncate();
        assert!((g.position() - eye).length() <= 1e-6);
        assert_eq!(g.radius(), 1.75);
        assert_eq!(g.color(), l.color);
        assert_eq!(g.color[3], 0.0);
        // The eye is at distance |eye - position| from the light, as in world space.
        let dist = (Vec3::new(3.0, 2.0, 4.0) - l.position).length();
        assert!((g.position().length() - dist).abs() <= 1e-5);
        assert_eq!(lights_to_gpu(&[l, l], view), vec![g, g]);
        let bytes: &[u8] = bytemuck::cast_slice(std::slice::from_ref(&g));
        assert_eq!(bytes.len(), 32);
    }

    /// f64 re-evaluation of one light, written independently from the formula.
    fn direct(p: DVec3, n: DVec3, albedo: DVec3, ks: f64, power: f64, l: &GpuLight) -> DVec3 {
        let lp = l.position().as_dvec3();
        let r = f64::from(l.radius());
        let dist = (lp - p).length();
        let att = (1.0 - (dist / r).powi(2)).clamp(0.0, 1.0).powi(2);
        let ldir = (lp - p) / dist;
        let v = -p / p.length();
        let h = (ldir + v).normalize();
        let nl = n.dot(ldir);
        let spec = if nl > 0.0 {
            n.dot(h).max(0.0).powf(power)
        } else {
            0.0
        };
        l.color().as_dvec3() * att * (albedo * nl.max(0.0) + DVec3::splat(ks * spec))
    }

    #[test]
    fn shade_one_light_matches_hand_computed_values() {
        let p = Vec3::new(0.0, 0.0, -2.0);
        // Light 1 unit in front of the point, facing the camera: l = v = h = n, d/r = 1/2,
        // att = (1 - 1/4)^2 = 0.5625; result = 0.05 albedo + color 0.5625 (albedo + 0.7).
        let albedo = Vec3::new(0.5, 0.25, 1.0);
        let light = GpuLight::new(Vec3::new(0.0, 0.0, -1.0), 2.0, Vec3::new(1.0, 2.0, 0.5));
        let c = shade(p, Vec3::Z, albedo, BOOK_KS, BOOK_POWER, &[light]);
        let want = Vec3::new(0.7, 1.08125, 0.528125);
        assert!((c - want).abs().max_element() <= 1e-6, "{c} vs {want}");

        // Light at 45 degrees: d = sqrt 2, att = (1 - 1/2)^2 = 1/4, n.l = cos 45, and h is
        // 22.5 degrees off n: 0.05 + 0.25 (cos 45 + 0.7 cos^70 22.5) = 0.2274626...
        let light = GpuLight::new(Vec3::new(1.0, 0.0, -1.0), 2.0, Vec3::ONE);
        let c = shade(p, Vec3::Z, Vec3::ONE, BOOK_KS, BOOK_POWER, &[light]);
        let d2r = std::f64::consts::PI / 180.0;
        let want = 0.05 + 0.25 * ((45.0 * d2r).cos() + 0.7 * (22.5 * d2r).cos().powf(70.0));
        assert!((want - 0.227_462_6).abs() < 1e-6);
        for ch in c.to_array() {
            assert!((f64::from(ch) - want).abs() <= 1e-6, "{c} vs {want}");
        }

        // Light just behind the surface: n.l < 0 kills the highlight although n.h > 0.
        let light = GpuLight::new(Vec3::new(1.0, 0.0, -2.1), 2.0, Vec3::ONE);
        assert_eq!(
            shade_light(p, Vec3::Z, Vec3::ONE, 0.7, 70.0, &light),
            Vec3::ZERO
        );

        // Against the f64 evaluation for scattered points, normals and lights.
        let view = look_at(Vec3::new(0.0, 1.0, 6.0), Vec3::ZERO, Vec3::Y).unwrap();
        let lights = lights_to_gpu(&book_lights(16, 3), view);
        let ns = unit_vectors(64);
        for (i, light) in lights.iter().enumerate() {
            for (j, n) in ns.iter().enumerate() {
                let p = light.position() + Vec3::new(0.3, -0.2, 0.1) * (j % 5) as f32 * 0.4;
                let albedo = Vec3::new(0.8, 0.5, 0.2 + 0.01 * i as f32);
                let got = shade_light(p, *n, albedo, 0.7, 40.0, light);
                let want = direct(
                    p.as_dvec3(),
                    n.as_dvec3(),
                    albedo.as_dvec3(),
                    0.7,
                    40.0,
                    light,
                );
                assert!(
                    (got.as_dvec3() - want).abs().max_element()
                        <= 1e-5 * want.max_element().max(1.0),
                    "light {i} n {n}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn attenuation_is_zero_at_and_beyond_the_radius() {
        let p = Vec3::new(0.0, 0.0, -2.0);
        // Light at the eye, exactly r = 2 away: 1 - (d/r)^2 = 0.
        let at = GpuLight::new(Vec3::ZERO, 2.0, Vec3::splat(5.0));
        assert_eq!(
            shade_light(p, Vec3::Z, Vec3::ONE, 0.7, 70.0, &at),
            Vec3::ZERO
        );
        for k in [1.0001f32, 1.01, 1.5, 5.0, 100.0] {
            let l = GpuLight::new(
                p + Vec3::new(0.3, 0.4, 0.866).normalize() * 2.0 * k,
                2.0,
                Vec3::ONE,
            );
            assert_eq!(
                shade_light(p, Vec3::Z, Vec3::ONE, 0.7, 70.0, &l),
                Vec3::ZERO,
                "k {k}"
            );
        }
        // Just inside it is positive and continuous: ~ (2 eps)^2.
        let l = GpuLight::new(p + Vec3::Z * 1.98, 2.0, Vec3::ONE);
        let c = shade_light(p, Vec3::Z, Vec3::ONE, 0.7, 70.0, &l);
        assert!(c.min_element() > 0.0 && c.max_element() < 1e-3, "{c}");
        // Only the ambient where no light reaches.
        let albedo = Vec3::new(0.2, 0.4, 0.6);
        assert_eq!(
            shade(p, Vec3::Z, albedo, 0.7, 70.0, &[at]),
            albedo * AMBIENT
        );
    }

    #[test]
    fn shade_light_degenerate_inputs_are_finite() {
        let n = Vec3::Z;
        let cases = [
            (
                Vec3::ZERO,
                GpuLight::new(Vec3::new(0.0, 0.0, 1.0), 2.0, Vec3::ONE),
            ),
            (
                Vec3::new(0.0, 0.0, -1.0),
                GpuLight::new(Vec3::new(0.0, 0.0, -1.0), 2.0, Vec3::ONE),
            ),
            (
                Vec3::new(0.0, 0.0, -1.0),
                GpuLight::new(Vec3::new(0.0, 0.0, 0.0), 0.0, Vec3::ONE),
            ),
            (
                Vec3::new(0.0, 0.0, -1.0),
                GpuLight::new(Vec3::new(0.0, 0.0, 0.0), -1.0, Vec3::ONE),
            ),
        ];
        for (p, l) in cases {
            let c = shade_light(p, n, Vec3::ONE, 0.7, 70.0, &l);
            assert!(c.is_finite(), "{p} {l:?}: {c}");
        }
        // p at the eye: v = 0, h = l.
        let (p, l) = cases[0];
        let c = shade_light(p, n, Vec3::ONE, 0.7, 70.0, &l);
        assert!(
            (c - Vec3::splat(0.5625 * 1.7)).abs().max_element() <= 1e-6,
            "{c}"
        );
    }

    #[test]
    fn shade_is_linear_in_the_light_set() {
        let view = look_at(Vec3::new(4.0, 2.5, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
        let a = lights_to_gpu(&book_lights(40, 11), view);
        let b = lights_to_gpu(&book_lights(24, 12), view);
        let ab: Vec<GpuLight> = a.iter().chain(b.iter()).copied().collect();
        let albedo = Vec3::new(0.7, 0.6, 0.3);
        let amb = albedo * AMBIENT;
        let mut lit = 0;
        for (j, n) in unit_vectors(200).into_iter().enumerate() {
            let world = Vec3::new(
                ((j * 37) % 41) as f32 / 41.0 * 3.2 - 1.6,
                ((j * 17) % 23) as f32 / 23.0 * 2.6 - 1.3,
                ((j * 29) % 31) as f32 / 31.0 * 3.2 - 1.6,
            );
            let p = view.transform_point3(world);
            let sa = shade(p, n, albedo, BOOK_KS, BOOK_POWER, &a) - amb;
            let sb = shade(p, n, albedo, BOOK_KS, BOOK_POWER, &b) - amb;
            let sab = shade(p, n, albedo, BOOK_KS, BOOK_POWER, &ab) - amb;
            let scale = sab.max_element().max(1.0);
            assert!(
                (sab - (sa + sb)).abs().max_element() <= 1e-5 * scale,
                "{j}: {sab} vs {sa} + {sb}"
            );
            lit += usize::from(sab.max_element() > 0.0);
        }
        assert!(lit > 50, "only {lit} points lit");
    }

    #[test]
    fn book_lights_deterministic_counted_inside_the_box() {
        for count in [0usize, 1, 7, 64, 256, MAX_LIGHTS] {
            let l = book_lights(count, 42);
            assert_eq!(l.len(), count);
            assert_eq!(l, book_lights(count, 42));
            for light in &l {
                let off = (light.position - LIGHT_BOX_CENTRE).abs();
                assert!(off.cmple(LIGHT_BOX_HALF).all(), "{}", light.position);
                assert_eq!(light.radius, book_light_radius(count));
                let c = light.color / book_light_intensity(count);
                // HSV with v = 1 and s >= 0.5: max channel 1, min channel <= 0.5.
                assert!((c.max_element() - 1.0).abs() <= 1e-6, "{c}");
                assert!(
                    c.min_element() >= -1e-6 && c.min_element() <= 0.5 + 1e-6,
                    "{c}"
                );
            }
        }
        assert_ne!(book_lights(16, 1), book_lights(16, 2));
        // Light i does not depend on the count (position and hue).
        let (a, b) = (book_lights(64, 5), book_lights(1024, 5));
        assert!(a.iter().zip(&b).all(|(x, y)| x.position == y.position));
        // Spread: all eight octants of the box are used.
        let mut octants = [0; 8];
        for l in &b {
            let p = l.position;
            octants[usize::from(p.x > 0.0)
                + 2 * usize::from(p.y > 0.0)
                + 4 * usize::from(p.z > 0.0)] += 1;
        }
        assert!(octants.iter().all(|&k| k > 80), "{octants:?}");
    }

    #[test]
    fn book_light_radius_and_intensity_laws() {
        assert!((book_light_radius(64) - LIGHT_RADIUS_64).abs() <= 1e-6);
        assert!((book_light_intensity(64) - LIGHT_INTENSITY_64).abs() <= 1e-6);
        // Radius falls as cbrt(count) (constant total light volume), intensity as sqrt(count).
        assert!((book_light_radius(512) - LIGHT_RADIUS_64 / 2.0).abs() <= 1e-6);
        assert!((book_light_intensity(256) - LIGHT_INTENSITY_64 / 2.0).abs() <= 1e-6);
        assert_eq!(book_light_radius(1), 2.5);
        assert_eq!(book_light_intensity(1), 1.5);
        assert_eq!(book_light_radius(1_000_000), 0.3);
        assert_eq!(book_light_intensity(1_000_000), 0.05);
        for c in 1..MAX_LIGHTS {
            assert!(book_light_radius(c + 1) <= book_light_radius(c));
            assert!(book_light_intensity(c + 1) <= book_light_intensity(c));
        }
    }

    /// (unit outward normal, offset) of every triangle plane of `mesh`, in f64.
    fn face_planes(mesh: &Mesh) -> Vec<(DVec3, f64)> {
        let pos = |i: u32| Vec3::from_array(mesh.vertices[i as usize].pos).as_dvec3();
        mesh.indices
            .chunks(3)
            .map(|t| {
                let (a, b, c) = (pos(t[0]), pos(t[1]), pos(t[2]));
                let n = (b - a).cross(c - a).normalize();
                (n, n.dot(a))
            })
            .collect()
    }

    #[test]
    fn light_sphere_scale_circumscribes_the_true_sphere() {
        let r = 1.7f32;
        let probe = unit_vectors(2000);
        for (slices, stacks) in [
            (3, 2),
            (4, 3),
            (8, 4),
            (12, 6),
            (12, 7),
            (16, 8),
            (16, 9),
            (24, 12),
            (32, 16),
            (1, 1),
        ] {
            let s = light_sphere_scale(r, slices, stacks);
            let mesh = Mesh::sphere(s, slices, stacks);
            let planes = face_planes(&mesh);
            let mut min_dist = f64::INFINITY;
            for &(n, off) in &planes {
                // Counter-clockwise outside: the normal points away from the centre.
                assert!(off > 0.0, "{slices}x{stacks}: inward face");
                // Convex: every vertex on the inner side of every face plane.
                for v in &mesh.vertices {
                    let p = Vec3::from_array(v.pos).as_dvec3();
                    assert!(
                        n.dot(p) <= off + 1e-5 * f64::from(s),
                        "{slices}x{stacks}: not convex"
                    );
                }
                min_dist = min_dist.min(off);
            }
            // The true sphere is inside: every face plane is at least r from the centre...
            assert!(
                min_dist >= f64::from(r),
                "{slices}x{stacks}: inradius {min_dist} < {r}"
            );
            // ...and every probe point of it is inside every face plane.
            for d in &probe {
                let q = d.as_dvec3() * f64::from(r);
                assert!(planes.iter().all(|&(n, off)| n.dot(q) <= off));
            }
            // Tight: the derived inradius is exact (up to the 1e-4 margin).
            assert!(
                min_dist <= f64::from(r) * (1.0 + 2e-4),
                "{slices}x{stacks}: inradius {min_dist} is loose for {r}"
            );
        }
        // The simple bound r/cos(pi/slices)/cos(pi/(2 stacks)) is exact for odd stacks.
        let simple = r / (std::f32::consts::PI / 16.0).cos() / (std::f32::consts::PI / 18.0).cos();
        assert!((light_sphere_scale(r, 16, 9) / simple - 1.0 - 1e-4).abs() <= 1e-6);
    }
}
