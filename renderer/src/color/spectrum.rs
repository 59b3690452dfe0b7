//! Spectra (chapter 6 introduction, §6.1): a spectral power distribution (SPD) `I(λ)` and its
//! CIE 1931 XYZ, `X = ∫ I x̄ dλ`, `Y = ∫ I ȳ dλ`, `Z = ∫ I z̄ dλ`, then the chromaticity
//! `x = X/(X+Y+Z)`, `y = Y/(X+Y+Z)` of [`super::xyz::xyz_to_xy`].
//!
//! Data: the CIE 1931 2° colour-matching functions and the CIE D65 and A tables at 1 nm from
//! 380 to 780 nm (CIE 15:2018 and its datasets), as the `colorimetry` crate ships them; A is
//! also given by its CIE defining formula ([`illuminant_a`], a Planckian radiator at 2848 K
//! with the old c₂ = 1.435·10⁻² m·K), which the tests check against the table.
//!
//! Conventions (as CIE 15 and colour-science libraries): integrals are sums at 1 nm over
//! 380–780 nm (an SPD sampled at another step is interpolated linearly first, and is 0 outside
//! its samples); [`spd_to_xyz`] is *relative* colorimetry, scaled so the light's own Y = 1 (a
//! white point, as [`super::xyz::D65_WHITE`]); multiply by 100 for the CIE 0–100 scale.
//! [`reflectance_to_xyz`] scales by the illuminant, so a perfect white reflector gets the
//! illuminant's white point. Illuminant tables are relative, 100 at 560 nm.
use super::super::error::{Error, Result};
use glam::{DVec2, DVec3};

/// The wavelengths the colour-matching functions cover, nm.
pub const LAMBDA_MIN: f64 = 380.0;
pub const LAMBDA_MAX: f64 = 780.0;
/// Most samples an SPD may have.
pub const MAX_SAMPLES: usize = 100_000;

/// A spectral power distribution sampled at `start_nm + i * step_nm`, linearly interpolated
/// between samples and 0 outside them.
#[derive(Clone, Debug, PartialEq)]
pub struct Spd {
    pub start_nm: f64,
    pub step_nm: f64,
    pub values: Vec<f64>,
}

impl Spd {
    /// An SPD from samples: finite, non-negative values, a positive step, at most
    /// [`MAX_SAMPLES`].
    pub fn new(start_nm: f64, step_nm: f64, values: Vec<f64>) -> Result<Spd> {
        let bad = |m: String| Err(Error::Parameter(format!("spectrum: {m}")));
        if !(start_nm.is_finite() && step_nm.is_finite() && step_nm > 0.0) {
            return bad(format!(
                "start {start_nm} nm, step {step_nm} nm: expected a finite start and a positive step"
            ));
        }
        if values.is_empty() || values.len() > MAX_SAMPLES {
            return bad(format!(
                "{} samples: expected 1..={MAX_SAMPLES}",
                values.len()
            ));
        }
        if let Some((i, v)) = values
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
        {
            return bad(format!("sample {i} is {v}: expected a finite power >= 0"));
        }
        Ok(Spd {
            start_nm,
            step_nm,
            values,
        })
    }

    /// `f(λ)` sampled every `step_nm` from `start_nm` to `end_nm` (inclusive).
    pub fn from_fn(
        start_nm: f64,
        end_nm: f64,
        step_nm: f64,
        f: impl Fn(f64) -> f64,
    ) -> Result<Spd> {
        let n = ((end_nm - start_nm) / step_nm).round();
        if !(n.is_finite() && n >= 0.0 && n < MAX_SAMPLES as f64) {
            return Err(Error::Parameter(format!(
                "spectrum: {start_nm}..{end_nm} nm by {step_nm}: not a range of at most {MAX_SAMPLES} samples"
            )));
        }
        let values = (0..=n as usize)
            .map(|i| f(start_nm + i as f64 * step_nm).max(0.0))
            .collect();
        Spd::new(start_nm, step_nm, values)
    }

    /// The power at `lambda` nm: linear between samples, 0 outside them.
    pub fn at(&self, lambda: f64) -> f64 {
        let t = (lambda - self.start_nm) / self.step_nm;
        let last = (self.values.len() - 1) as f64;
        if !(t >= -1e-9 && t <= last + 1e-9) {
            return 0.0;
        }
        let t = t.clamp(0.0, last);
        let i = (t.floor() as usize).min(self.values.len() - 1);
        let f = t - i as f64;
        match self.values.get(i + 1) {
            Some(next) if f > 0.0 => self.values[i] * (1.0 - f) + next * f,
            _ => self.values[i],
        }
    }
}

/// The 401 wavelengths of the tables, 380..=780 nm.
fn nm() -> impl Iterator<Item = usize> {
    LAMBDA_MIN as usize..=LAMBDA_MAX as usize
}

/// `(x̄, ȳ, z̄)` of the CIE 1931 2° observer at `lambda` nm (the 1 nm table, linear between
/// its samples, 0 outside 380–780 nm).
pub fn cmf_1931(lambda: f64) -> DVec3 {
    use colorimetry::observer::Observer;
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return DVec3::ZERO;
    }
    let at = |l: usize| {
        Observer::Cie1931
            .xyz_at_wavelength(l)
            .map(|x| DVec3::from_array(x.to_array()))
            .unwrap_or(DVec3::ZERO)
    };
    let lo = lambda.floor();
    let f = lambda - lo;
    let a = at(lo as usize);
    if f == 0.0 {
        a
    } else {
        a.lerp(at(lo as usize + 1), f)
    }
}

fn table(s: &colorimetry::spectrum::Spectrum) -> Spd {
    let v = s.as_array();
    // Relative, 100 at 560 nm (index 180 of 380..=780).
    let k = 100.0 / v[180];
    Spd {
        start_nm: LAMBDA_MIN,
        step_nm: 1.0,
        values: v.iter().map(|x| x * k).collect(),
    }
}

/// CIE standard illuminant D65 (average daylight, 6504 K), the CIE table at 1 nm.
pub fn illuminant_d65() -> Spd {
    table(
        colorimetry::illuminant::CieIlluminant::D65
            .illuminant()
            .as_ref(),
    )
}

/// CIE standard illuminant A (incandescent tungsten) by its defining formula (CIE 15):
/// `S(λ) = 100 (560/λ)^5 (e^(c₂/(2848·560 nm)) − 1) / (e^(c₂/(2848 λ)) − 1)`, c₂ = 1.435·10⁷
/// nm·K, at 1 nm from 380 to 780 nm.
pub fn illuminant_a() -> Spd {
    const C2: f64 = 1.435e7;
    const T: f64 = 2848.0;
    let values = nm()
        .map(|l| {
            let l = l as f64;
            100.0 * (560.0 / l).powi(5) * ((C2 / (T * 560.0)).exp_m1() / (C2 / (T * l)).exp_m1())
        })
        .collect();
    Spd {
        start_nm: LAMBDA_MIN,
        step_nm: 1.0,
        values,
    }
}

/// The CIE table of illuminant A (for the check of [`illuminant_a`]).
pub fn illuminant_a_table() -> Spd {
    table(
        colorimetry::illuminant::CieIlluminant::A
            .illuminant()
            .as_ref(),
    )
}

/// The equal-energy spectrum E: a flat SPD (chromaticity 1/3, 1/3 by §6.1).
pub fn equal_energy() -> Spd {
    Spd {
        start_nm: LAMBDA_MIN,
        step_nm: 1.0,
        values: vec![100.0; nm().count()],
    }
}

/// A Planckian (black-body) radiator at `kelvin`, relative (100 at 560 nm), c₂ = 1.4388·10⁷
/// nm·K (CODATA); `None` unless 100 K ≤ T ≤ 10⁶ K.
pub fn planckian(kelvin: f64) -> Option<Spd> {
    const C2: f64 = 1.4388e7;
    if !(100.0..=1e6).contains(&kelvin) {
        return None;
    }
    let b = |l: f64| l.powi(-5) / (C2 / (kelvin * l)).exp_m1();
    let k = 100.0 / b(560.0);
    Spd::from_fn(LAMBDA_MIN, LAMBDA_MAX, 1.0, |l| k * b(l)).ok()
}

/// `Σ I(λ) (x̄, ȳ, z̄)(λ) Δλ` at 1 nm over 380–780 nm: the unnormalised tristimulus values.
pub fn integrate(spd: &Spd) -> DVec3 {
    nm().map(|l| spd.at(l as f64) * cmf_1931(l as f64)).sum()
}

/// The XYZ of a light, scaled so its own Y = 1 (its white point); `None` for a light with no
/// luminance (Y = 0: all its power outside the visible range, or none).
pub fn spd_to_xyz(spd: &Spd) -> Option<DVec3> {
    let xyz = integrate(spd);
    (xyz.y > 0.0).then(|| xyz / xyz.y)
}

/// The XYZ of a surface of spectral reflectance `reflectance` (0..1) under `illuminant`,
/// scaled so a perfect white reflector has the illuminant's Y = 1: `k Σ R S (x̄,ȳ,z̄)` with
/// `k = 1 / Σ S ȳ`. `None` for an illuminant without luminance.
pub fn reflectance_to_xyz(reflectance: &Spd, illuminant: &Spd) -> Option<DVec3> {
    let white = integrate(illuminant);
    if white.y <= 0.0 {
        return None;
    }
    let xyz: DVec3 = nm()
        .map(|l| {
            let l = l as f64;
            reflectance.at(l) * illuminant.at(l) * cmf_1931(l)
        })
        .sum();
    Some(xyz / white.y)
}

/// The chromaticity `(x, y)` of the spectral locus at `lambda` nm (a monochromatic light):
/// `(x̄, ȳ) / (x̄ + ȳ + z̄)`. `None` outside 380–780 nm.
pub fn spectral_locus(lambda: f64) -> Option<DVec2> {
    let c = cmf_1931(lambda);
    let s = c.x + c.y + c.z;
    (s > 0.0).then(|| DVec2::new(c.x, c.y) / s)
}

/// `(x, y)` of an XYZ in f64 (`None` for black).
pub fn chromaticity(xyz: DVec3) -> Option<DVec2> {
    let s = xyz.x + xyz.y + xyz.z;
    (s.is_finite() && s > 0.0).then(|| DVec2::new(xyz.x, xyz.y) / s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::xyz::D65_WHITE;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// The D65 SPD integrates to the white point the colour module uses (6.2: RGB (1,1,1) of
    /// the Rec.709 matrices = XYZ (0.950456, 1, 1.088754)) within the tables' precision.
    #[test]
    fn d65_integrates_to_the_colour_modules_white_point() {
        let w = spd_to_xyz(&illuminant_d65()).unwrap();
        let want = D65_WHITE.as_dvec3();
        eprintln!("D65 SPD -> XYZ {w} (colour module {want})");
        assert!((w - want).abs().max_element() < 2e-4, "{w} vs {want}");
        let xy = chromaticity(w).unwrap();
        // The D65 chromaticity of (6.5)/(6.6): (0.3127, 0.3290).
        assert!(
            close(xy.x, 0.3127, 1e-4) && close(xy.y, 0.3290, 1e-4),
            "{xy}"
        );
    }

    /// A 580 nm line (1 nm wide, any power) lands on the spectral locus: its chromaticity is
    /// the locus point there, the CIE's (0.51249, 0.48659), and on the boundary of the
    /// polygon of locus points.
    #[test]
    fn a_monochromatic_580_nm_light_lies_on_the_spectral_locus() {
        for power in [1.0, 37.5] {
            let line = Spd::new(579.0, 1.0, vec![0.0, power, 0.0]).unwrap();
            let xy = chromaticity(integrate(&line)).unwrap();
            eprintln!("580 nm line: xy {xy}");
            assert!(
                close(xy.x, 0.51249, 5e-5) && close(xy.y, 0.48659, 5e-5),
                "{xy}"
            );
            // Distance to the locus polyline (5 nm points): near zero.
            let pts: Vec<DVec2> = (0..=80)
                .filter_map(|i| spectral_locus(380.0 + 5.0 * f64::from(i)))
                .collect();
            let d = pts
                .windows(2)
                .map(|s| {
                    let (a, b) = (s[0], s[1]);
                    let t = ((xy - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                    (a + (b - a) * t - xy).length()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(d < 1e-4, "{d}");
        }
        // A mixture with another wavelength moves inside, off the locus.
        let mix = Spd::new(500.0, 80.0, vec![1.0, 1.0]).unwrap();
        let inside = chromaticity(integrate(&mix)).unwrap();
        assert!(inside.distance(spectral_locus(580.0).unwrap()) > 0.05);
    }

    /// §6.1: a flat spectrum has x = y = 1/3 (to the table's precision).
    #[test]
    fn equal_energy_is_one_third() {
        let xy = chromaticity(integrate(&equal_energy())).unwrap();
        assert!(
            close(xy.x, 1.0 / 3.0, 2e-4) && close(xy.y, 1.0 / 3.0, 2e-4),
            "{xy}"
        );
    }

    /// A by its defining formula matches the CIE table, and its chromaticity is the CIE's
    /// (0.44757, 0.40745).
    #[test]
    fn illuminant_a_formula_matches_the_table() {
        let (f, t) = (illuminant_a(), illuminant_a_table());
        for l in [380.0, 450.0, 560.0, 650.0, 780.0] {
            assert!(
                (f.at(l) - t.at(l)).abs() <= 1e-3 * t.at(l),
                "{l}: {} vs {}",
                f.at(l),
                t.at(l)
            );
        }
        assert!(close(f.at(560.0), 100.0, 1e-9));
        let xy = chromaticity(integrate(&f)).unwrap();
        eprintln!("illuminant A by formula: xy {xy}");
        assert!(
            close(xy.x, 0.44757, 1e-4) && close(xy.y, 0.40745, 1e-4),
            "{xy}"
        );
        // The Planckian locus at A's temperature on the CODATA c2 (2856 K) is the same light.
        let p = chromaticity(integrate(&planckian(2856.0).unwrap())).unwrap();
        assert!(p.distance(xy) < 2e-4, "{p} vs {xy}");
    }

    /// A perfect white reflector under D65 is D65's white; a 50 % grey is half of it; the
    /// 5 nm sampling of an SPD gives the same XYZ as 1 nm within the interpolation error.
    #[test]
    fn reflectance_and_sampling() {
        let d65 = illuminant_d65();
        let white = Spd::new(380.0, 400.0, vec![1.0, 1.0]).unwrap();
        let grey = Spd::new(380.0, 400.0, vec![0.5, 0.5]).unwrap();
        let w = reflectance_to_xyz(&white, &d65).unwrap();
        assert!((w - spd_to_xyz(&d65).unwrap()).abs().max_element() < 1e-12);
        let g = reflectance_to_xyz(&grey, &d65).unwrap();
        assert!((g - w * 0.5).abs().max_element() < 1e-12);
        let d65_5nm = Spd::new(
            380.0,
            5.0,
            (0..=80)
                .map(|i| d65.at(380.0 + 5.0 * f64::from(i)))
                .collect(),
        )
        .unwrap();
        let a = spd_to_xyz(&d65_5nm).unwrap();
        assert!((a - w).abs().max_element() < 2e-3, "{a} vs {w}");
    }

    #[test]
    fn bad_spectra_are_refused_and_lights_outside_the_range_have_no_colour() {
        for (start, step, v) in [
            (380.0, 0.0, vec![1.0]),
            (380.0, 5.0, vec![]),
            (380.0, 5.0, vec![1.0, -1.0]),
            (380.0, 5.0, vec![f64::NAN]),
            (f64::INFINITY, 5.0, vec![1.0]),
        ] {
            let e = Spd::new(start, step, v).unwrap_err().to_string();
            assert!(e.starts_with("spectrum:") || e.contains("spectrum:"), "{e}");
        }
        let infrared = Spd::new(900.0, 10.0, vec![5.0, 5.0]).unwrap();
        assert_eq!(spd_to_xyz(&infrared), None);
        assert_eq!(spectral_locus(300.0), None);
        assert_eq!(planckian(10.0), None);
    }
}
