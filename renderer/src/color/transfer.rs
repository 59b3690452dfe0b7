//! Transfer functions (§6.5, §6.8): the power law (6.15), the Rec.709 OETF (6.16) and its
//! inverse (6.17), and the sRGB encode (6.27) / decode (6.28).
//!
//! All follow the **clamp** policy: the argument is clamped to [0, 1] (NaN → 0), so the result
//! is finite and in [0, 1]. Apply them to a colour with `Vec3::map`.
use super::clamp_nan;

/// Linear-segment limit of the Rec.709 OETF (linear side).
pub const REC709_LINEAR_LIMIT: f32 = 0.018;
/// Linear-segment limit of the Rec.709 inverse (encoded side), 4.5·0.018 as the book prints.
pub const REC709_ENCODED_LIMIT: f32 = 0.081;
/// Linear-segment limit of the sRGB encode (linear side).
pub const SRGB_LINEAR_LIMIT: f32 = 0.003_130_8;
/// Linear-segment limit of the sRGB decode (encoded side).
pub const SRGB_ENCODED_LIMIT: f32 = 0.040_45;

/// f(x) = x^γ (6.15) for x clamped to [0, 1]. `None` unless γ is finite and positive.
pub fn power_gamma(x: f32, gamma: f32) -> Option<f32> {
    if !(gamma.is_finite() && gamma > 0.0) {
        return None;
    }
    Some(clamp_nan(x, 0.0, 1.0).powf(gamma))
}

/// The inverse of [`power_gamma`]: x^(1/γ), x clamped to [0, 1]; `None` as there.
pub fn power_gamma_inverse(x: f32, gamma: f32) -> Option<f32> {
    if !(gamma.is_finite() && gamma > 0.0) {
        return None;
    }
    Some(clamp_nan(x, 0.0, 1.0).powf(1.0 / gamma))
}

/// Rec.709 OETF (6.16): 4.5E for E ≤ 0.018, else 1.099·E^0.45 − 0.099; E clamped to [0, 1].
pub fn rec709_oetf(e: f32) -> f32 {
    let e = clamp_nan(e, 0.0, 1.0);
    if e <= REC709_LINEAR_LIMIT {
        4.5 * e
    } else {
        1.099 * e.powf(0.45) - 0.099
    }
}

/// The monitor's inverse (6.17): E′/4.5 for E′ ≤ 0.081, else ((E′ + 0.099)/1.099)^(1/0.45);
/// E′ clamped to [0, 1].
///
/// The printed constants leave a gap: the power branch starts at 0.081248, not 0.081, so
/// `rec709_oetf_inverse(rec709_oetf(e)) == e` for every e, but E′ in (0.081, 0.081248) is never
/// produced by the OETF and does not round-trip the other way (it decodes to E ≈ 0.01794).
pub fn rec709_oetf_inverse(e: f32) -> f32 {
    let e = clamp_nan(e, 0.0, 1.0);
    if e <= REC709_ENCODED_LIMIT {
        e / 4.5
    } else {
        ((e + 0.099) / 1.099).powf(1.0 / 0.45)
    }
}

/// sRGB encode (6.27), linear → encoded: 12.92x for x ≤ 0.0031308, else
/// 1.055·x^(1/2.4) − 0.055; x clamped to [0, 1].
pub fn srgb_encode(x: f32) -> f32 {
    let x = clamp_nan(x, 0.0, 1.0);
    if x <= SRGB_LINEAR_LIMIT {
        12.92 * x
    } else {
        // ERRATUM (6.8, eq. 6.27): the book omits the − 0.055 (its c_s(1) would be 1.055).
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// sRGB decode (6.28), encoded → linear: x/12.92 for x ≤ 0.04045, else
/// ((x + 0.055)/1.055)^2.4; x clamped to [0, 1].
pub fn srgb_decode(x: f32) -> f32 {
    let x = clamp_nan(x, 0.0, 1.0);
    if x <= SRGB_ENCODED_LIMIT {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn near(a: f32, b: f32, tol: f32) {
        assert!((a - b).abs() <= tol, "{a} vs {b}");
    }

    /// The n + 1 points i/n of [0, 1].
    fn line(n: u32) -> impl Iterator<Item = f32> {
        (0..=n).map(move |i| i as f32 / n as f32)
    }

    #[test]
    fn fact33_rec709_values() {
        near(rec709_oetf(0.018), 0.081, 1e-7);
        near(rec709_oetf(1.0), 1.0, 1e-6);
        near(rec709_oetf(0.18), 0.409008, 1e-6);
        near(rec709_oetf_inverse(0.081), 0.018, 1e-8);
        near(rec709_oetf_inverse(1.0), 1.0, 1e-6);
        near(rec709_oetf_inverse(0.409008), 0.18, 1e-6);
    }

    #[test]
    fn fact33_srgb_values() {
        near(srgb_encode(0.5), 0.735357, 1e-6);
        near(srgb_encode(1.0), 1.0, 1e-6);
        near(srgb_encode(0.003_130_8), 0.04045, 1e-7);
        near(srgb_decode(0.5), 0.214041, 1e-6);
        near(srgb_decode(0.040_45), 0.003_130_8, 1e-8);
        // The printed encode (no − 0.055) would overshoot at 1.
        near(1.055 * 1.0f32.powf(1.0 / 2.4), 1.055, 0.0);
    }

    #[test]
    fn srgb_is_continuous_at_the_threshold() {
        // Both branches evaluated at the threshold agree to f32 precision …
        let t = SRGB_LINEAR_LIMIT;
        near(12.92 * t, 1.055 * t.powf(1.0 / 2.4) - 0.055, 1e-7);
        let u = SRGB_ENCODED_LIMIT;
        near(u / 12.92, ((u + 0.055) / 1.055).powf(2.4), 3e-9);
        // … and the functions jump by at most ~3e-8 across it (the standard's constants leave
        // the power branch 2.9e-8 below the line there, so strict monotonicity fails by that).
        let (below, above) = (t.next_down(), t.next_up());
        assert!(srgb_encode(below) <= srgb_encode(t));
        near(srgb_encode(above), srgb_encode(t), 5e-8);
        near(srgb_encode(above), srgb_encode(below), 1e-7);
        near(srgb_decode(u.next_up()), srgb_decode(u.next_down()), 3e-9);
    }

    #[test]
    fn rec709_gap_at_the_threshold() {
        // The power branch starts at 0.081248, so E′ just above 0.081 decodes below 0.018.
        near(1.099 * 0.018f32.powf(0.45) - 0.099, 0.081248, 1e-6);
        assert!(rec709_oetf_inverse(0.0811) < REC709_LINEAR_LIMIT);
    }

    #[test]
    fn round_trips_over_a_grid() {
        for x in line(4096) {
            near(srgb_decode(srgb_encode(x)), x, 1e-6_f32.max(x * 1e-5));
            near(srgb_encode(srgb_decode(x)), x, 1e-6);
            near(
                rec709_oetf_inverse(rec709_oetf(x)),
                x,
                1e-6_f32.max(x * 1e-5),
            );
            // The encoded side round-trips outside the (0.081, 0.081248) gap.
            if !(0.081..0.08125).contains(&x) {
                near(rec709_oetf(rec709_oetf_inverse(x)), x, 1e-6);
            }
            for g in [0.45, 1.0, 2.2, 2.4] {
                let y = power_gamma(x, g).unwrap();
                near(
                    power_gamma_inverse(y, g).unwrap(),
                    x,
                    1e-6_f32.max(x * 1e-5),
                );
            }
        }
        // Thresholds themselves and their neighbours.
        for x in [SRGB_LINEAR_LIMIT, REC709_LINEAR_LIMIT] {
            for y in [x.next_down(), x, x.next_up()] {
                near(srgb_decode(srgb_encode(y)), y, y * 1e-5);
                near(rec709_oetf_inverse(rec709_oetf(y)), y, y * 1e-5);
            }
        }
    }

    #[test]
    fn out_of_range_input_is_clamped() {
        for f in [
            srgb_encode,
            srgb_decode,
            rec709_oetf,
            rec709_oetf_inverse,
            |x| power_gamma(x, 2.2).unwrap_or(-1.0),
            |x| power_gamma_inverse(x, 2.2).unwrap_or(-1.0),
        ] {
            assert_eq!(f(f32::NAN), 0.0);
            assert_eq!(f(-3.0), 0.0);
            assert_eq!(f(f32::NEG_INFINITY), 0.0);
            near(f(7.0), 1.0, 1e-6);
            near(f(f32::INFINITY), 1.0, 1e-6);
        }
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert_eq!(power_gamma(0.5, bad), None);
            assert_eq!(power_gamma_inverse(0.5, bad), None);
        }
    }
}
