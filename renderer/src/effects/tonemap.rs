//! 16.11: HDR. The book's luminance weights and bright pass, its three tone-mapping operators
//! (x/(x + 1), 1 − e^{−kx}, and (16.25), the Hejl–Burgess-Dawson filmic curve with the display
//! gamma built in), Narkowicz's ACES fit, and the log-average luminance that drives exposure
//! adaptation (Reinhard et al. 2002: key / exp(mean(ln(δ + L)))).
use glam::DVec3;

/// The book's luminance weights (0.27, 0.67, 0.06).
pub const LUMINANCE: [f64; 3] = [0.27, 0.67, 0.06];
/// δ of the log average: keeps black pixels finite.
pub const LOG_DELTA: f64 = 1e-4;

pub fn luminance(c: DVec3) -> f64 {
    LUMINANCE[0] * c.x + LUMINANCE[1] * c.y + LUMINANCE[2] * c.z
}

/// The bright pass: black below `threshold` luminance, the colour itself above.
pub fn bright_pass(c: DVec3, threshold: f64) -> DVec3 {
    if luminance(c) < threshold {
        DVec3::ZERO
    } else {
        c
    }
}

/// The tone-mapping operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Operator {
    /// y = x/(x + 1) per component (Reinhard's simple operator).
    Reinhard,
    /// y = 1 − exp(−k·x).
    Exp,
    /// (16.25): x′ = max(x − 0.004, 0), y = (6.2x′² + 0.5x′)/(6.2x′² + 1.7x′ + 0.06). Its output
    /// is already gamma-encoded for the display.
    Filmic,
    /// Narkowicz 2015's fit of the ACES RRT+ODT: y = x(2.51x + 0.03)/(x(2.43x + 0.59) + 0.14),
    /// clamped to [0, 1]; linear output.
    Aces,
}

impl Operator {
    pub const NAMES: [&'static str; 4] = ["reinhard", "exp", "filmic", "aces"];

    pub fn from_name(s: &str) -> Option<Operator> {
        Some(match s {
            "reinhard" => Operator::Reinhard,
            "exp" => Operator::Exp,
            "filmic" => Operator::Filmic,
            "aces" => Operator::Aces,
            _ => return None,
        })
    }

    /// The shader's id (constant_id of ch16/hdr-tonemap.frag).
    pub fn id(self) -> u32 {
        self as u32
    }

    /// Whether the output is display-encoded already (then it is decoded before an sRGB
    /// target encodes it again).
    pub fn gamma_encoded(self) -> bool {
        self == Operator::Filmic
    }
}

/// One component through `op` (k of the exponential operator).
pub fn tonemap(op: Operator, x: f64, k: f64) -> f64 {
    let x = x.max(0.0);
    match op {
        Operator::Reinhard => x / (x + 1.0),
        Operator::Exp => 1.0 - (-k * x).exp(),
        Operator::Filmic => {
            let x = (x - 0.004).max(0.0);
            (6.2 * x * x + 0.5 * x) / (6.2 * x * x + 1.7 * x + 0.06)
        }
        Operator::Aces => (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0),
    }
}

/// The log-average luminance exp(Σ ln(δ + L_i)/N) of linear RGB pixels.
pub fn log_average(pixels: impl IntoIterator<Item = DVec3>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for c in pixels {
        sum += (LOG_DELTA + luminance(c).max(0.0)).ln();
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).exp()
    }
}

/// Exposure adaptation over `dt` seconds towards `target` with rate `tau` (1/s):
/// L ← L + (target − L)(1 − e^{−τ·dt}).
pub fn adapt(current: f64, target: f64, dt: f64, tau: f64) -> f64 {
    current + (target - current) * (1.0 - (-tau * dt).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn luminance_weights_sum_to_one_and_bright_pass_thresholds() {
        assert!((LUMINANCE.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(luminance(DVec3::ONE), 1.0);
        // The book's example: (1, 1, 10) is very bright blue, luminance 1.54.
        let c = DVec3::new(1.0, 1.0, 10.0);
        assert!((luminance(c) - 1.54).abs() < 1e-12);
        assert_eq!(bright_pass(c, 1.5), c);
        assert_eq!(bright_pass(c, 1.6), DVec3::ZERO);
    }

    #[test]
    fn operators_map_zero_to_black_and_are_monotone() {
        for op in [
            Operator::Reinhard,
            Operator::Exp,
            Operator::Filmic,
            Operator::Aces,
        ] {
            assert!(tonemap(op, 0.0, 1.0).abs() < 1e-12, "{op:?}");
            let mut prev = -1.0;
            for i in 0..200 {
                let y = tonemap(op, f64::from(i) * 0.1, 1.0);
                assert!(y >= prev && y <= 1.0 + 1e-12, "{op:?} at {i}");
                prev = y;
            }
            assert_eq!(
                Operator::from_name(Operator::NAMES[op.id() as usize]),
                Some(op)
            );
        }
        assert!((tonemap(Operator::Reinhard, 1.0, 1.0) - 0.5).abs() < 1e-15);
        // (16.25) saturates towards 6.2/6.2 = 1 and at x = 1 gives ≈ 0.8 (display-encoded).
        let f = tonemap(Operator::Filmic, 1.0, 1.0);
        let x: f64 = 0.996;
        assert!((f - (6.2 * x * x + 0.5 * x) / (6.2 * x * x + 1.7 * x + 0.06)).abs() < 1e-15);
        assert!(tonemap(Operator::Filmic, 1000.0, 1.0) > 0.999);
        // ACES fit at 1: (2.54)/(3.16) = 0.8038.
        assert!((tonemap(Operator::Aces, 1.0, 1.0) - 2.54 / 3.16).abs() < 1e-12);
    }

    #[test]
    fn log_average_of_a_uniform_image_is_its_luminance() {
        let px = vec![DVec3::splat(0.5); 100];
        assert!((log_average(px) - (0.5 + LOG_DELTA)).abs() < 1e-12);
        // The log average of 1 and 100 is their geometric mean, 10 (δ aside).
        let two = [DVec3::ONE, DVec3::splat(100.0)];
        assert!((log_average(two) - 10.0).abs() < 1e-3);
    }

    #[test]
    fn adaptation_approaches_the_target_exponentially() {
        assert_eq!(adapt(1.0, 3.0, 0.0, 2.0), 1.0);
        let a = adapt(1.0, 3.0, 0.5, 2.0);
        assert!((a - (3.0 - 2.0 * (-1.0f64).exp())).abs() < 1e-12);
        assert!((adapt(1.0, 3.0, 100.0, 2.0) - 3.0).abs() < 1e-12);
    }
}
