//! 16.1: planar reflection. The mirror plane n·p = d reflects a point as
//! p′ = p − 2(n·p − d)n; as a matrix R = [I − 2nnᵀ | 2dn]. The reflected camera renders the
//! scene with view·R (R = R⁻¹): what the eye sees in the mirror.
use glam::{DMat4, DVec3, DVec4};

/// The reflection in the plane n·p = d (`n` normalised here).
pub fn reflection(n: DVec3, d: f64) -> DMat4 {
    let n = super::unit(n);
    DMat4::from_cols(
        DVec4::new(
            1.0 - 2.0 * n.x * n.x,
            -2.0 * n.x * n.y,
            -2.0 * n.x * n.z,
            0.0,
        ),
        DVec4::new(
            -2.0 * n.y * n.x,
            1.0 - 2.0 * n.y * n.y,
            -2.0 * n.y * n.z,
            0.0,
        ),
        DVec4::new(
            -2.0 * n.z * n.x,
            -2.0 * n.z * n.y,
            1.0 - 2.0 * n.z * n.z,
            0.0,
        ),
        (2.0 * d * n).extend(1.0),
    )
}

/// The reflection of one point, directly: p − 2(n·p − d)n.
pub fn reflect_point(p: DVec3, n: DVec3, d: f64) -> DVec3 {
    let n = super::unit(n);
    p - 2.0 * (n.dot(p) - d) * n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_matrix_reflects_points_and_is_an_involution() {
        let mut s = 5u64;
        let mut r = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..100 {
            let n = DVec3::new(r(), r(), r());
            let d = r();
            let m = reflection(n, d);
            for _ in 0..10 {
                let p = DVec3::new(r(), r(), r());
                let want = reflect_point(p, n, d);
                assert!((m.transform_point3(p) - want).length() < 1e-12);
                // The mirror point is halfway, on the plane, along the normal.
                let mid = 0.5 * (p + want);
                assert!((n.normalize().dot(mid) - d).abs() < 1e-12);
            }
            assert!((m * m).abs_diff_eq(DMat4::IDENTITY, 1e-12));
            assert!(
                (m.determinant() + 1.0).abs() < 1e-12,
                "a reflection flips orientation"
            );
        }
        // The floor z = 0: (x, y, z) -> (x, y, -z).
        let f = reflection(DVec3::Z, 0.0);
        assert_eq!(
            f.transform_point3(DVec3::new(1.0, 2.0, 3.0)),
            DVec3::new(1.0, 2.0, -3.0)
        );
    }
}
