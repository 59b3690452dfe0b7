//! 16.2: layered fog. The fog fills the slab below a horizontal plane; the slab's top polygon is
//! drawn over the scene, and each of its fragments A (the ray's entry into the fog) finds the
//! scene point B behind it in a copy of the depth buffer. (16.1): ‖A − B‖ = ‖A‖·(1 − B_z/A_z),
//! eye space, where B lies on the ray through A: B = A·B_z/A_z.
use glam::DVec3;

/// The book's linear depth (16.20): the (negative) eye-space z of window depth `d` in [0, 1]
/// for a perspective projection with planes `near`, `far` (the same for Vulkan's 0..1 depth).
pub fn eye_z(d: f64, near: f64, far: f64) -> f64 {
    far * near / (d * (far - near) - far)
}

/// (16.1): the length of the ray segment between the fog polygon's fragment `a` (eye space)
/// and the scene point at eye depth `b_z` on the same ray. Book erratum: (16.1) drops the
/// absolute value of ‖A·(1 − B_z/A_z)‖; B lies beyond A, so 1 − B_z/A_z < 0 and the distance
/// is ‖A‖·(B_z/A_z − 1).
pub fn fog_distance(a: DVec3, b_z: f64) -> f64 {
    a.length() * (1.0 - b_z / a.z).abs()
}

/// The fog laws: the book's code, alpha = distance·density (its alpha is unclamped; a UNORM
/// target clamps it to 1 before blending, as here), and the exponential law its text names,
/// alpha = 1 − exp(−density·distance).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    Linear,
    Exp,
}

pub fn alpha(law: Law, distance: f64, density: f64) -> f64 {
    match law {
        Law::Linear => (distance * density).clamp(0.0, 1.0),
        Law::Exp => 1.0 - (-density * distance.max(0.0)).exp(),
    }
}

/// The reference: the length of the segment from `origin` along unit `dir` up to parameter
/// `t_hit` (the scene) that lies inside the slab `bottom ≤ p_z ≤ top` (world, z up), by
/// clipping the segment against both planes.
pub fn ray_slab_length(origin: DVec3, dir: DVec3, t_hit: f64, bottom: f64, top: f64) -> f64 {
    let (mut t0, mut t1) = (0.0f64, t_hit);
    if dir.z.abs() < 1e-15 {
        if origin.z < bottom || origin.z > top {
            return 0.0;
        }
    } else {
        let (a, b) = ((bottom - origin.z) / dir.z, (top - origin.z) / dir.z);
        t0 = t0.max(a.min(b));
        t1 = t1.min(a.max(b));
    }
    (t1 - t0).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eye_z_inverts_the_projection() {
        let (n, f) = (0.1, 100.0);
        assert!((eye_z(0.0, n, f) + n).abs() < 1e-12);
        assert!((eye_z(1.0, n, f) + f).abs() < 1e-9);
        // Vulkan's perspective depth of eye z: d = f(z + n)/((f − n)·z)·(−1)... check by value.
        for z in [-0.5, -3.0, -42.0] {
            let d = (f / (n - f) * z + n * f / (n - f)) / -z;
            assert!((eye_z(d, n, f) - z).abs() < 1e-9 * z.abs());
        }
    }

    #[test]
    fn distance_16_1_is_the_ray_slab_segment() {
        // Eye at the origin of eye space, looking down −z; the fog's top plane and the scene
        // in world space z up: take world = eye space rotated, compare with clipping.
        let eye = DVec3::new(0.0, 0.0, 5.0);
        let top = 1.0;
        for (dx, dy) in [(0.3, 0.1), (-0.5, 0.7), (0.05, -0.2)] {
            let dir = DVec3::new(dx, dy, -1.0).normalize();
            // Scene: the ground z = −1.
            let t_hit = (-1.0 - eye.z) / dir.z;
            let want = ray_slab_length(eye, dir, t_hit, -10.0, top);
            // A: where the ray enters the fog; eye-space "z" along the view axis (−z world
            // here is the view axis only for the centre ray, so use a view along −z: eye
            // space = world − eye with the camera looking straight down).
            let t_a = (top - eye.z) / dir.z;
            let a = dir * t_a;
            let b = dir * t_hit;
            let got = fog_distance(a, b.z);
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn laws_grow_with_distance_and_saturate() {
        assert_eq!(alpha(Law::Linear, 0.0, 0.2), 0.0);
        assert!((alpha(Law::Linear, 2.0, 0.2) - 0.4).abs() < 1e-12);
        assert_eq!(alpha(Law::Linear, 20.0, 0.2), 1.0);
        assert!((alpha(Law::Exp, 1.0, 0.5) - (1.0 - (-0.5f64).exp())).abs() < 1e-15);
        assert!(alpha(Law::Exp, 1e3, 0.5) > 0.999_999);
    }

    #[test]
    fn slab_clipping_handles_rays_from_inside_and_parallel() {
        let o = DVec3::new(0.0, 0.0, 0.5);
        assert!((ray_slab_length(o, DVec3::X, 3.0, 0.0, 1.0) - 3.0).abs() < 1e-12);
        assert_eq!(
            ray_slab_length(DVec3::new(0.0, 0.0, 2.0), DVec3::X, 3.0, 0.0, 1.0),
            0.0
        );
        let up = DVec3::Z;
        assert!((ray_slab_length(o, up, 10.0, 0.0, 1.0) - 0.5).abs() < 1e-12);
    }
}
