//! Screen-space ambient occlusion (16.9): the book's estimator in f64, the reference the `ssao`
//! technique's check compares against.
//!
//! For a pixel at linear eye depth z (16.20) each of N samples — a table vector reflected about
//! the pixel's random "plane" vector — is offset `radius`·s.xy/|z| pixels on screen; the depth
//! z_s found there contributes 1/(1 + occl²) with dist = max(z_s − z, 0)/distScale and
//! occl = 15·max(dist·(2 − dist), 0) (the range check: samples more than 2·distScale in front
//! contribute as unoccluded); the result is clamp(Σ/N + bias, 0, 1)·attScale. The book divides
//! the offset by z (< 0 in eye space); the table is symmetric (s and −s are both in it, and the
//! reflection is linear), so dividing by |z| visits the same samples and keeps the pairing of
//! sample and offset sign of the GPU code obvious.
use glam::DVec3;

/// The book's constants: zFar, zNear, attScale, radius (pixels), distScale, bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SsaoParams {
    pub z_near: f64,
    pub z_far: f64,
    pub att_scale: f64,
    pub radius: f64,
    pub dist_scale: f64,
    pub bias: f64,
}

pub const BOOK: SsaoParams = SsaoParams {
    z_near: 0.1,
    z_far: 100.0,
    att_scale: 1.0,
    radius: 40.0,
    dist_scale: 0.25,
    bias: 0.45,
};

/// The occlusion's steepness: occl = 15·max(dist·(2 − dist), 0).
pub const OCCLUSION_GAIN: f64 = 15.0;

/// The sample table: the book's 8 cube corners (±0.5, ±0.5, ±0.5); with 16 samples, the same
/// corners at half the distance as well (the book allows 8–16 samples and gives only 8).
pub fn sample_table(count: usize) -> Vec<DVec3> {
    let mut t = Vec::with_capacity(count);
    for scale in [0.5, 0.25] {
        for i in 0..8 {
            let c = |bit: usize| if i & bit != 0 { scale } else { -scale };
            t.push(DVec3::new(c(1), c(2), c(4)));
        }
    }
    t.truncate(count);
    t
}

/// The 4×4 tile of random unit "plane" vectors (the book's rotateMap, which it samples at
/// gl_FragCoord.xy/4): index (y & 3)·4 + (x & 3). Deterministic: a 32-bit LCG from `seed`,
/// uniform on the sphere by z = 2u − 1, φ = 2πv.
pub fn rotate_tile(seed: u32) -> [DVec3; 16] {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        f64::from(s >> 8) / f64::from(1u32 << 24)
    };
    let mut out = [DVec3::ZERO; 16];
    for v in &mut out {
        let z = 2.0 * next() - 1.0;
        let phi = 2.0 * std::f64::consts::PI * next();
        let r = (1.0 - z * z).max(0.0).sqrt();
        *v = DVec3::new(r * phi.cos(), r * phi.sin(), z);
    }
    out
}

/// GLSL's reflect(i, n) = i − 2·(n·i)·n for a unit `n`.
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// One sample's term 1/(1 + occl²) for the sample's linear depth `zs` and the pixel's `z`
/// (both eye z, < 0; a sample nearer the eye has the larger z).
pub fn sample_term(zs: f64, z: f64, p: &SsaoParams) -> f64 {
    let dist = (zs - z).max(0.0) / p.dist_scale;
    let occl = OCCLUSION_GAIN * (dist * (2.0 - dist)).max(0.0);
    1.0 / (1.0 + occl * occl)
}

/// The estimate at the pixel whose window position (pixel centre) is `frag`, given its linear
/// depth `z`, the plane vector `plane` and `z_at(x, y)`: the linear depth of pixel (x, y) (the
/// GPU clamps x, y to the image). Sample pixel = floor(frag + radius·s.xy/|z|).
pub fn ambient(
    frag: (f64, f64),
    z: f64,
    plane: DVec3,
    table: &[DVec3],
    p: &SsaoParams,
    mut z_at: impl FnMut(i64, i64) -> f64,
) -> f64 {
    if table.is_empty() {
        return p.att_scale;
    }
    let mut att = 0.0;
    for &t in table {
        let s = reflect(t, plane);
        let x = (frag.0 + p.radius * s.x / z.abs()).floor() as i64;
        let y = (frag.1 + p.radius * s.y / z.abs()).floor() as i64;
        att += sample_term(z_at(x, y), z, p);
    }
    (att / table.len() as f64 + p.bias).clamp(0.0, 1.0) * p.att_scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_the_cube_corners_and_symmetric() {
        let t = sample_table(8);
        assert_eq!(t.len(), 8);
        for s in &t {
            assert!(s.abs().abs_diff_eq(DVec3::splat(0.5), 0.0));
            assert!(t.contains(&-*s), "{s} without its opposite");
        }
        let t16 = sample_table(16);
        assert_eq!(&t16[..8], &t[..]);
        assert!(t16[8..].iter().all(|s| s.abs() == DVec3::splat(0.25)));
    }

    #[test]
    fn plane_vectors_are_unit_and_reflection_keeps_length() {
        for v in rotate_tile(9) {
            assert!((v.length() - 1.0).abs() < 1e-12);
            let s = reflect(DVec3::new(0.5, -0.5, 0.5), v);
            assert!((s.length() - 0.75f64.sqrt()).abs() < 1e-12);
        }
        assert_ne!(rotate_tile(1), rotate_tile(2));
    }

    #[test]
    fn an_open_plane_is_unoccluded_and_a_pit_is_dark() {
        let p = BOOK;
        let t = sample_table(8);
        let plane = DVec3::new(0.0, 0.0, 1.0);
        // Every sample at the pixel's own depth: att = N, result clamp(1 + 0.45) = 1.
        assert_eq!(ambient((10.5, 10.5), -5.0, plane, &t, &p, |_, _| -5.0), 1.0);
        // Behind (farther) never occludes.
        assert_eq!(ambient((10.5, 10.5), -5.0, plane, &t, &p, |_, _| -9.0), 1.0);
        // Every sample distScale in front: dist = 1, occl = 15, term 1/226; result ~ bias.
        let a = ambient((10.5, 10.5), -5.0, plane, &t, &p, |_, _| -4.75);
        assert!((a - (1.0 / 226.0 + 0.45)).abs() < 1e-12, "{a}");
        // Beyond the range check (dist >= 2): unoccluded again.
        assert_eq!(sample_term(-4.0, -5.0, &p), 1.0);
    }
}
