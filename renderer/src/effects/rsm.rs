//! Reflective shadow maps (16.16) in f64: the irradiance a shadow-map texel adds as a secondary
//! light (16.35), the flux a texel of a directional light's orthographic map reflects, and the
//! sampling pattern the gather uses — the references of the `rsm` technique's check.
//!
//! Space: world, y up. The directional light has irradiance `e` on a surface facing it; an
//! orthographic map texel covers the area `texel_area` across the beam whatever the surface's
//! slope, so it reflects the flux Φ_r = albedo·e·texel_area.
use glam::{DVec2, DVec3};

/// (16.35): E_p(p, n) = Φ_r·max((p − p_r)·n_r, 0)·max((p_r − p)·n, 0)/‖p − p_r‖⁴ — the book's
/// irradiance at p (normal n) from the texel at p_r (normal n_r, flux Φ_r), visibility ignored.
/// It is a diffuse emitter's Φ cosθ_r cosθ_p/d² without the emitter's 1/π; the technique
/// divides by π (I(θ) = Φ cosθ/π). Zero at p = p_r.
pub fn irradiance(p: DVec3, n: DVec3, p_r: DVec3, n_r: DVec3, flux: DVec3) -> DVec3 {
    let d = p - p_r;
    let d2 = d.length_squared();
    if d2 <= 0.0 {
        return DVec3::ZERO;
    }
    flux * (d.dot(n_r).max(0.0) * (-d).dot(n).max(0.0) / (d2 * d2))
}

/// [`irradiance`] with ‖p − p_r‖² clamped below at `min_d2` in the denominator (a texel is a
/// disc of that area, not a point), as the technique's gather computes it.
pub fn irradiance_clamped(
    p: DVec3,
    n: DVec3,
    p_r: DVec3,
    n_r: DVec3,
    flux: DVec3,
    min_d2: f64,
) -> DVec3 {
    let d = p - p_r;
    let d2 = d.length_squared().max(min_d2);
    if d2 <= 0.0 {
        return DVec3::ZERO;
    }
    flux * (d.dot(n_r).max(0.0) * (-d).dot(n).max(0.0) / (d2 * d2))
}

/// The flux a texel reflects: albedo·e·texel_area (per channel).
pub fn texel_flux(albedo: DVec3, e: f64, texel_area: f64) -> DVec3 {
    albedo * (e * texel_area)
}

/// The gather's sample pattern (Dachsbacher and Stamminger's polar pattern, which the book's
/// "group of samples" follows): `count` offsets in the unit disc at (ξ₁ sin 2πξ₂, ξ₁ cos 2πξ₂),
/// ξ from a 32-bit LCG seeded with `seed`, denser near the centre. Each comes with the weight
/// that makes the sum an unbiased estimate of the sum over every texel of the disc: the area
/// density of r = ξ₁ is 1/(2πr), so a sample stands for 2πξ₁/count of the unit disc (their
/// paper weights ξ₁², which over-weights the rim; not used). The technique multiplies by the
/// disc's area in texels, R² (R the radius in texels).
pub fn sample_pattern(count: usize, seed: u32) -> Vec<(DVec2, f64)> {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        f64::from(s >> 8) / f64::from(1u32 << 24)
    };
    (0..count)
        .map(|_| {
            let (x1, x2) = (next(), next());
            let a = 2.0 * std::f64::consts::PI * x2;
            let w = 2.0 * std::f64::consts::PI * x1 / count as f64;
            (DVec2::new(x1 * a.sin(), x1 * a.cos()), w)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn facing_texels_light_and_turned_away_ones_do_not() {
        let up = DVec3::Y;
        // A floor texel lighting a wall point 1 unit above and 1 unit to the side: both
        // cosines 1/sqrt(2) times d, over d^4 = 4.
        let e = irradiance(
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::NEG_X,
            DVec3::ZERO,
            up,
            DVec3::ONE,
        );
        assert!((e.x - 0.25).abs() < 1e-12, "{e}");
        // The receiver faces away, or the sender does: nothing.
        let away = irradiance(
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::X,
            DVec3::ZERO,
            up,
            DVec3::ONE,
        );
        assert_eq!(away, DVec3::ZERO);
        let below = irradiance(
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::NEG_X,
            DVec3::ZERO,
            up,
            DVec3::ONE,
        );
        assert_eq!(below, DVec3::ZERO);
        assert_eq!(
            irradiance(DVec3::ZERO, up, DVec3::ZERO, up, DVec3::ONE),
            DVec3::ZERO
        );
    }

    #[test]
    fn the_pattern_fills_the_disc_with_weights_that_integrate_it() {
        let n = 4000;
        let s = sample_pattern(n, 7);
        let pi = std::f64::consts::PI;
        assert!(s.iter().all(
            |(o, w)| o.length() <= 1.0 && (w - 2.0 * pi * o.length() / n as f64).abs() < 1e-12
        ));
        // A constant integrates to the disc's area, a linear ramp to 0 (symmetry), r^2 to pi/2.
        let sum = |f: &dyn Fn(DVec2) -> f64| s.iter().map(|(o, w)| f(*o) * w).sum::<f64>();
        assert!((sum(&|_| 1.0) - pi).abs() < 0.03 * pi);
        assert!(sum(&|o| o.x).abs() < 0.05);
        assert!((sum(&|o| o.length_squared()) - pi / 2.0).abs() < 0.05 * pi);
    }
}
