//! 16.8: the Perez all-weather sky model, (16.12)–(16.19), and the sun's position by time of
//! day. θ is the angle of the view direction from the zenith, θ_S the sun's, γ the angle
//! between them; z is up.
use glam::DVec3;
use std::f64::consts::PI;

/// The five coefficients A..E of one Yxy channel in (16.12).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perez {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
}

/// (slope, intercept) per coefficient A..E of Y, x and y: the book's shader values, which
/// (16.16)–(16.18) print rounded to four decimals.
pub const COEFFICIENTS: [[(f64, f64); 5]; 3] = [
    [
        (0.17872, -1.46303),
        (-0.35540, 0.42749),
        (-0.02266, 5.32505),
        (0.12064, -2.57705),
        (-0.06696, 0.37027),
    ],
    [
        (-0.01925, -0.25922),
        (-0.06651, 0.00081),
        (-0.00041, 0.21247),
        (-0.06409, -0.89887),
        (-0.00325, 0.04517),
    ],
    [
        (-0.01669, -0.26078),
        (-0.09495, 0.00921),
        (-0.00792, 0.21023),
        (-0.04405, -1.65369),
        (-0.01092, 0.05291),
    ],
];

/// (16.14)'s matrices for x_z and y_z, rows multiplying T², T, 1, columns θ_S³, θ_S², θ_S, 1.
/// The book's shader has 0.00165 where the equation prints 0.00166; this is the equation's.
pub const ZENITH_X: [[f64; 4]; 3] = [
    [0.00166, -0.00375, 0.00209, 0.0],
    [-0.02903, 0.06377, -0.03202, 0.00394],
    [0.11693, -0.21196, 0.06052, 0.25886],
];
pub const ZENITH_Y: [[f64; 4]; 3] = [
    [0.00275, -0.0061, 0.00317, 0.0],
    [-0.04214, 0.0897, -0.04153, 0.00516],
    [0.15346, -0.26756, 0.0667, 0.26688],
];

/// (6.5) XYZ → linear RGB, the rows the book's sky shader uses (its third row prints 0.055684,
/// a transposition of ch. 6's 0.055648; this is ch. 6's).
pub const XYZ_TO_RGB: [[f64; 3]; 3] = [
    [3.240479, -1.53715, -0.49853],
    [-0.969256, 1.875991, 0.041556],
    [0.055648, -0.204043, 1.057311],
];

/// The divisor of the exposure (16.19), Y* = 1 − exp(−Y/25).
pub const EXPOSURE_DIVISOR: f64 = 25.0;
/// Added to cos θ by the book's shader (cos θ = max(v_z, 0) + 0.05): keeps e^{B/cos θ} finite at
/// and below the horizon.
pub const HORIZON_BIAS: f64 = 0.05;

/// Coefficients of Y, x and y at turbidity `t` (16.16)–(16.18).
pub fn coefficients(t: f64) -> [Perez; 3] {
    COEFFICIENTS.map(|k| {
        let c = |i: usize| k[i].0 * t + k[i].1;
        Perez {
            a: c(0),
            b: c(1),
            c: c(2),
            d: c(3),
            e: c(4),
        }
    })
}

/// (16.12): F(θ, γ) = (1 + A e^{B/cos θ})(1 + C e^{Dγ} + E cos²γ), from cos θ and cos γ.
pub fn perez(k: &Perez, cos_theta: f64, cos_gamma: f64) -> f64 {
    let gamma = cos_gamma.clamp(-1.0, 1.0).acos();
    (1.0 + k.a * (k.b / cos_theta).exp())
        * (1.0 + k.c * (k.d * gamma).exp() + k.e * cos_gamma * cos_gamma)
}

/// (16.14)–(16.15): the zenith's (Y_z, x_z, y_z) at turbidity `t`, sun zenith angle `theta_s`.
/// Y_z is in kcd/m².
pub fn zenith(t: f64, theta_s: f64) -> [f64; 3] {
    let chi = (4.0 / 9.0 - t / 120.0) * (PI - 2.0 * theta_s);
    let y = (4.0453 * t - 4.9710) * chi.tan() - 0.2155 * t + 2.4192;
    let th = [theta_s.powi(3), theta_s.powi(2), theta_s, 1.0];
    let tt = [t * t, t, 1.0];
    let poly = |m: &[[f64; 4]; 3]| -> f64 {
        (0..3)
            .map(|r| tt[r] * (0..4).map(|c| m[r][c] * th[c]).sum::<f64>())
            .sum()
    };
    [y, poly(&ZENITH_X), poly(&ZENITH_Y)]
}

/// Hermite smoothstep, as GLSL's.
fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// (16.13) as the book's vertex shader evaluates it: Yxy of the sky along unit `view` with the
/// sun along unit `sun`, cos θ = max(v_z, 0) + 0.05, and Y faded to 0 by smoothstep(0, 0.1,
/// cos θ_S) as the sun sets.
pub fn sky_yxy(t: f64, view: DVec3, sun: DVec3) -> [f64; 3] {
    let cos_theta = view.z.max(0.0) + HORIZON_BIAS;
    let cos_theta_s = sun.z.clamp(-1.0, 1.0);
    let cos_gamma = sun.dot(view).clamp(-1.0, 1.0);
    let z = zenith(t, cos_theta_s.acos());
    let k = coefficients(t);
    let mut out = [0.0; 3];
    for i in 0..3 {
        out[i] = z[i] * perez(&k[i], cos_theta, cos_gamma) / perez(&k[i], 1.0, cos_theta_s);
    }
    out[0] *= smoothstep(0.0, 0.1, cos_theta_s);
    out
}

/// The book's fragment shader: (16.19) on Y, Yxy → XYZ (X = x·Y/y, Z = Y/y − X − Y), XYZ →
/// linear RGB, clamped to [0, 1].
pub fn yxy_to_rgb(yxy: [f64; 3]) -> DVec3 {
    let y = 1.0 - (-yxy[0] / EXPOSURE_DIVISOR).exp();
    let ratio = y / yxy[2];
    let xyz = [yxy[1] * ratio, y, ratio - yxy[1] * ratio - y];
    let row = |r: [f64; 3]| (r[0] * xyz[0] + r[1] * xyz[1] + r[2] * xyz[2]).clamp(0.0, 1.0);
    DVec3::new(row(XYZ_TO_RGB[0]), row(XYZ_TO_RGB[1]), row(XYZ_TO_RGB[2]))
}

/// Linear RGB of the sky along `view` (normalised here).
pub fn sky_rgb(t: f64, view: DVec3, sun: DVec3) -> DVec3 {
    yxy_to_rgb(sky_yxy(t, super::unit(view), super::unit(sun)))
}

/// The unit direction to the sun (x east, y north, z up) at local solar time `hour` (0..24) on
/// day `day` of the year at `latitude` degrees: declination δ = −23.44°·cos(2π(day + 10)/365),
/// hour angle h = 15°·(hour − 12), then the horizon coordinates (−cos δ sin h,
/// cos φ sin δ − sin φ cos δ cos h, sin φ sin δ + cos φ cos δ cos h).
pub fn sun_direction(hour: f64, latitude: f64, day: f64) -> DVec3 {
    let delta = (-23.44f64).to_radians() * (2.0 * PI * (day + 10.0) / 365.0).cos();
    let h = (15.0 * (hour - 12.0)).to_radians();
    let phi = latitude.to_radians();
    DVec3::new(
        -delta.cos() * h.sin(),
        phi.cos() * delta.sin() - phi.sin() * delta.cos() * h.cos(),
        phi.sin() * delta.sin() + phi.cos() * delta.cos() * h.cos(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_match_the_printed_tables_to_four_decimals() {
        // (16.16)-(16.18) as printed, slope and intercept of A..E for Y, x, y.
        let printed = [
            [
                0.1787, -1.4630, -0.3554, 0.4275, -0.0227, 5.3251, 0.1206, -2.5771, -0.0670, 0.3703,
            ],
            [
                -0.0193, -0.2592, -0.0665, 0.0008, -0.0004, 0.2125, -0.0641, -0.8989, -0.0033,
                0.0452,
            ],
            [
                -0.0167, -0.2608, -0.0950, 0.0092, -0.0079, 0.2102, -0.0441, -1.6537, -0.0109,
                0.0529,
            ],
        ];
        for (ch, row) in COEFFICIENTS.iter().zip(printed) {
            for (i, (slope, intercept)) in ch.iter().enumerate() {
                assert!(
                    (slope - row[2 * i]).abs() < 0.6e-4,
                    "{slope} vs {}",
                    row[2 * i]
                );
                assert!((intercept - row[2 * i + 1]).abs() < 0.6e-4);
            }
        }
    }

    #[test]
    fn perez_ratio_is_one_at_the_zenith_and_the_sky_there_is_the_zenith_colour() {
        // F(θ, γ)/F(0, θ_S) = 1 at the zenith (θ = 0, γ = θ_S) but for the book's +0.05 on
        // cos θ; without it the ratio is exactly 1.
        let t = 3.0;
        let sun = DVec3::new(0.0, 0.6, 0.8);
        let k = coefficients(t);
        for c in &k {
            let r = perez(c, 1.0, sun.z) / perez(c, 1.0, sun.z);
            assert!((r - 1.0).abs() < 1e-15);
        }
        // With the sun up (smoothstep = 1) Y at the zenith is Y_z·F(cos θ = 1.05)/F(1).
        let z = zenith(t, sun.z.acos());
        let yxy = sky_yxy(t, DVec3::Z, sun);
        let f = |c: &Perez, ct: f64| 1.0 + c.a * (c.b / ct).exp();
        for i in 0..3 {
            let want = z[i] * f(&k[i], 1.05) / f(&k[i], 1.0);
            assert!((yxy[i] - want).abs() < 1e-12 * want.abs().max(1.0));
        }
    }

    #[test]
    fn zenith_luminance_and_chromaticity_match_preetham_at_known_points() {
        // Independent evaluation of (16.14)-(16.15) at T = 2, θ_S = 0: χ = (4/9 − 1/60)·π.
        let chi = (4.0 / 9.0 - 2.0 / 120.0) * PI;
        let y = (4.0453 * 2.0 - 4.9710) * chi.tan() - 0.2155 * 2.0 + 2.4192;
        let z = zenith(2.0, 0.0);
        assert!((z[0] - y).abs() < 1e-12);
        // θ_S = 0 leaves the last column: x_z = 4·0 + 2·0.00394 + 0.25886.
        assert!((z[1] - (2.0 * 0.00394 + 0.25886)).abs() < 1e-12);
        assert!((z[2] - (2.0 * 0.00516 + 0.26688)).abs() < 1e-12);
        // Clear-sky zenith chromaticity is near white (x, y ≈ 0.27..0.3).
        assert!((0.25..0.32).contains(&z[1]) && (0.25..0.32).contains(&z[2]));
    }

    #[test]
    fn sky_is_brighter_towards_the_sun_and_dark_after_sunset() {
        let t = 3.0;
        let sun = sun_direction(16.0, 45.0, 172.0);
        assert!(sun.z > 0.2, "{sun}");
        let toward = DVec3::new(sun.x, sun.y, 0.3).normalize();
        let away = DVec3::new(-sun.x, -sun.y, 0.3).normalize();
        assert!(sky_yxy(t, toward, sun)[0] > sky_yxy(t, away, sun)[0]);
        // Below the horizon smoothstep(0, 0.1, cos θ_S) = 0: Y = 0, black.
        let night = sun_direction(0.0, 45.0, 172.0);
        assert!(night.z < 0.0);
        assert_eq!(sky_yxy(t, DVec3::Z, night)[0], 0.0);
        assert_eq!(sky_rgb(t, DVec3::Z, night), DVec3::ZERO);
        // A clear day sky is blue at the zenith: b > r.
        let c = sky_rgb(t, DVec3::Z, sun);
        assert!(c.z > c.x, "{c}");
    }

    #[test]
    fn sun_position_at_noon_and_equinox() {
        // Equinox (δ ≈ 0, day 80): noon elevation 90° − φ, due south; 6 h: on the horizon, east.
        let day = 365.0 / 4.0 - 10.0;
        let noon = sun_direction(12.0, 40.0, day);
        assert!((noon.z.asin().to_degrees() - 50.0).abs() < 1e-9, "{noon}");
        assert!(noon.x.abs() < 1e-12 && noon.y < 0.0);
        let dawn = sun_direction(6.0, 40.0, day);
        assert!(
            dawn.z.abs() < 1e-12 && (dawn.x - 1.0).abs() < 1e-12,
            "{dawn}"
        );
        for h in [0.0, 5.0, 9.5, 13.0, 20.0] {
            assert!((sun_direction(h, 52.0, 10.0).length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn yxy_conversion_keeps_the_luminance() {
        // (16.19) then XYZ: the XYZ → RGB rows invert back to Y through (6.6)'s middle row.
        let rgb = yxy_to_rgb([10.0, 0.3, 0.32]);
        let y = 0.212671 * rgb.x + 0.715160 * rgb.y + 0.072169 * rgb.z;
        assert!((y - (1.0 - (-10.0f64 / 25.0).exp())).abs() < 2e-4, "{y}");
    }
}
