//! CIE lightness L* (6.14), CIE L*u*v* (6.23)–(6.24), CIE L*a*b* (6.25) and the colour
//! difference ΔE*ab (§6.5, §6.7), relative to a reference white (usually [`D65_WHITE`], the
//! white of the book's matrix (6.6)).
//!
//! The book's a*, b* use a plain cube root; these functions add the standard CIE linear toe
//! (f(t) = (κt + 16)/116 for t ≤ ε, with the book's ε = 0.008856 and κ = 903.3 of L*), which
//! makes L* = 116·f(Y/Yn) − 16 hold on both branches and keeps a*, b* finite and smooth near
//! black. All follow the **Option** policy: `None` for a non-finite input or result, a white
//! with a component that is not finite and positive, or a singular point named below.
//!
//! [`D65_WHITE`]: super::xyz::D65_WHITE
use super::finite3;
use glam::{Vec2, Vec3};

/// Threshold of Y/Yn between the linear and the cube-root branch of L* (6.14).
pub const LSTAR_EPSILON: f32 = 0.008856;
/// Slope of L*'s linear branch (6.14).
pub const LSTAR_KAPPA: f32 = 903.3;

/// L* (6.14) of the relative luminance Y/Yn: 116·(Y/Yn)^(1/3) − 16 above ε, κ·Y/Yn below.
/// Defined for any finite value (negative ones fall on the linear branch; above 1 is brighter
/// than the white); `None` for non-finite input.
pub fn lightness(y_rel: f32) -> Option<f32> {
    if !y_rel.is_finite() {
        return None;
    }
    Some(if y_rel > LSTAR_EPSILON {
        116.0 * y_rel.cbrt() - 16.0
    } else {
        LSTAR_KAPPA * y_rel
    })
}

/// Y/Yn of a lightness: ((L* + 16)/116)³ above κε ≈ 7.9996, L*/κ below. `None` for non-finite
/// input or result.
pub fn lightness_inverse(l: f32) -> Option<f32> {
    if !l.is_finite() {
        return None;
    }
    let y = if l > LSTAR_KAPPA * LSTAR_EPSILON {
        let f = (l + 16.0) / 116.0;
        f * f * f
    } else {
        l / LSTAR_KAPPA
    };
    y.is_finite().then_some(y)
}

/// The CIE f: cube root above ε, the linear toe below (see the module doc).
fn lab_f(t: f32) -> f32 {
    if t > LSTAR_EPSILON {
        t.cbrt()
    } else {
        (LSTAR_KAPPA * t + 16.0) / 116.0
    }
}

/// The inverse of [`lab_f`]; the branch is chosen on the L*-scale value 116u − 16, as in
/// [`lightness_inverse`].
fn lab_f_inverse(u: f32) -> f32 {
    let l = 116.0 * u - 16.0;
    if l > LSTAR_KAPPA * LSTAR_EPSILON {
        u * u * u
    } else {
        l / LSTAR_KAPPA
    }
}

/// A usable reference white: every component finite and positive.
fn valid_white(white: Vec3) -> Option<Vec3> {
    (white.is_finite() && white.cmpgt(Vec3::ZERO).all()).then_some(white)
}

/// XYZ → L*a*b* relative to `white` (XYZ of the reference white). Any finite XYZ is accepted.
pub fn xyz_to_lab(xyz: Vec3, white: Vec3) -> Option<Vec3> {
    let r = finite3(xyz)? / valid_white(white)?;
    let (fx, fy, fz) = (lab_f(r.x), lab_f(r.y), lab_f(r.z));
    finite3(Vec3::new(
        lightness(r.y)?,
        500.0 * (fx - fy),
        200.0 * (fy - fz),
    ))
}

/// L*a*b* → XYZ relative to `white`; the inverse of [`xyz_to_lab`] for any finite input.
pub fn lab_to_xyz(lab: Vec3, white: Vec3) -> Option<Vec3> {
    let lab = finite3(lab)?;
    let white = valid_white(white)?;
    let fy = (lab.x + 16.0) / 116.0;
    let r = Vec3::new(
        lab_f_inverse(fy + lab.y / 500.0),
        lightness_inverse(lab.x)?,
        lab_f_inverse(fy - lab.z / 200.0),
    );
    finite3(r * white)
}

/// (u′, v′) of (6.23); `None` where X + 15Y + 3Z = 0.
fn uv_prime(xyz: Vec3) -> Option<Vec2> {
    let d = xyz.x + 15.0 * xyz.y + 3.0 * xyz.z;
    if d == 0.0 {
        return None;
    }
    let uv = Vec2::new(4.0 * xyz.x, 9.0 * xyz.y) / d;
    uv.is_finite().then_some(uv)
}

/// XYZ → L*u*v* (6.23)–(6.24) relative to `white`. Where L* = 0 (Y = 0) the result is
/// (0, 0, 0) whatever u′, v′ are (the factor L* is 0). `None` where X + 15Y + 3Z = 0 with
/// Y ≠ 0 (only possible for non-physical XYZ with negative components).
pub fn xyz_to_luv(xyz: Vec3, white: Vec3) -> Option<Vec3> {
    let xyz = finite3(xyz)?;
    let white = valid_white(white)?;
    let l = lightness(xyz.y / white.y)?;
    if l == 0.0 {
        return Some(Vec3::ZERO);
    }
    let uv = 13.0 * l * (uv_prime(xyz)? - uv_prime(white)?);
    finite3(Vec3::new(l, uv.x, uv.y))
}

/// L*u*v* → XYZ relative to `white`, the inverse of [`xyz_to_luv`]. L* = 0 gives black when
/// u* = v* = 0 and `None` otherwise (no XYZ maps there); `None` where v′ = 0 (no finite XYZ).
pub fn luv_to_xyz(luv: Vec3, white: Vec3) -> Option<Vec3> {
    let luv = finite3(luv)?;
    let white = valid_white(white)?;
    if luv.x == 0.0 {
        return (luv.y == 0.0 && luv.z == 0.0).then_some(Vec3::ZERO);
    }
    let uv = Vec2::new(luv.y, luv.z) / (13.0 * luv.x) + uv_prime(white)?;
    if uv.y == 0.0 {
        return None;
    }
    let y = white.y * lightness_inverse(luv.x)?;
    let k = y / (4.0 * uv.y);
    finite3(Vec3::new(
        9.0 * uv.x * k,
        y,
        (12.0 - 3.0 * uv.x - 20.0 * uv.y) * k,
    ))
}

/// ΔE*ab (CIE 1976): the Euclidean distance of two L*a*b* colours; `None` if not finite.
pub fn delta_e_ab(lab1: Vec3, lab2: Vec3) -> Option<f32> {
    let d = finite3(lab1)?.distance(finite3(lab2)?);
    d.is_finite().then_some(d)
}

#[cfg(test)]
mod tests {
    use super::super::check::{assert_close, close, grid};
    use super::super::xyz::{rgb_to_xyz, D65_WHITE};
    use super::*;
    use proptest::prelude::*;

    #[track_caller]
    fn near(a: f32, b: f32, tol: f32) {
        assert!((a - b).abs() <= tol, "{a} vs {b}");
    }

    #[test]
    fn fact33_lightness_values() {
        near(lightness(1.0).unwrap(), 100.0, 1e-5);
        near(lightness(0.18).unwrap(), 49.4961, 1e-4);
        near(lightness(0.0).unwrap(), 0.0, 0.0);
        // 0.008856 from both branches.
        let t = LSTAR_EPSILON;
        near(lightness(t).unwrap(), 7.9996, 1e-4);
        near(116.0 * t.cbrt() - 16.0, 7.9996, 1e-3);
        near(lightness(t.next_up()).unwrap(), lightness(t).unwrap(), 1e-3);
    }

    #[test]
    fn lightness_round_trips() {
        for i in 0..=2000 {
            let y = i as f32 / 1000.0 - 0.5; // −0.5 ..= 1.5
            let back = lightness_inverse(lightness(y).unwrap()).unwrap();
            near(back, y, 1e-6_f32.max(y.abs() * 1e-5));
            let l = i as f32 / 20.0; // 0 ..= 100
            near(
                lightness(lightness_inverse(l).unwrap()).unwrap(),
                l,
                1e-5 * l.max(1.0),
            );
        }
        assert_eq!(lightness(f32::NAN), None);
        assert_eq!(lightness_inverse(f32::INFINITY), None);
        assert_eq!(lightness_inverse(f32::MAX), None);
    }

    #[test]
    fn white_and_black_in_lab_and_luv() {
        assert_close(
            xyz_to_lab(D65_WHITE, D65_WHITE).unwrap(),
            Vec3::new(100.0, 0.0, 0.0),
            0.0,
            1e-5,
        );
        assert_close(
            xyz_to_luv(D65_WHITE, D65_WHITE).unwrap(),
            Vec3::new(100.0, 0.0, 0.0),
            0.0,
            1e-4,
        );
        assert_eq!(xyz_to_lab(Vec3::ZERO, D65_WHITE), Some(Vec3::ZERO));
        assert_eq!(xyz_to_luv(Vec3::ZERO, D65_WHITE), Some(Vec3::ZERO));
        assert_eq!(lab_to_xyz(Vec3::ZERO, D65_WHITE), Some(Vec3::ZERO));
        assert_eq!(luv_to_xyz(Vec3::ZERO, D65_WHITE), Some(Vec3::ZERO));
        // Grays of the white's chromaticity have a* = b* = u* = v* = 0.
        let g = xyz_to_lab(D65_WHITE * 0.2, D65_WHITE).unwrap();
        assert!(g.y.abs() < 1e-4 && g.z.abs() < 1e-4, "{g}");
        let g = xyz_to_luv(D65_WHITE * 0.2, D65_WHITE).unwrap();
        assert!(g.y.abs() < 1e-4 && g.z.abs() < 1e-4, "{g}");
    }

    /// Lab of sRGB red relative to D65, from the CIE definition in f64 (independent of the
    /// f32 code): X/Xn etc. of (6.6)'s first column.
    #[test]
    fn lab_of_red_matches_an_f64_evaluation() {
        let f = |t: f64| {
            if t > 0.008856 {
                t.cbrt()
            } else {
                (903.3 * t + 16.0) / 116.0
            }
        };
        let (x, y, z) = (0.412453 / 0.950456, 0.212671, 0.019334 / 1.088754);
        let want = Vec3::new(
            (116.0 * f(y) - 16.0) as f32,
            (500.0 * (f(x) - f(y))) as f32,
            (200.0 * (f(y) - f(z))) as f32,
        );
        let got = xyz_to_lab(rgb_to_xyz(Vec3::X).unwrap(), D65_WHITE).unwrap();
        assert_close(got, want, 1e-5, 1e-5);
        // The well-known value, to the precision the matrices allow.
        assert_close(got, Vec3::new(53.24, 80.09, 67.20), 0.0, 0.01);
    }

    #[test]
    fn toe_is_continuous_and_used_for_dark_colours() {
        let t = LSTAR_EPSILON;
        near(lab_f(t.next_up()), lab_f(t), 1e-6);
        // Below ε the book's cube root would differ from the toe.
        let x = 0.001f32;
        assert!((lab_f(x) - x.cbrt()).abs() > 0.01);
        near(lab_f(x), (903.3 * 0.001 + 16.0) / 116.0, 1e-7);
    }

    #[test]
    fn delta_e_is_euclidean() {
        let a = Vec3::new(50.0, 10.0, -20.0);
        let b = Vec3::new(53.0, 14.0, -20.0);
        assert_eq!(delta_e_ab(a, b), Some(5.0));
        assert_eq!(delta_e_ab(a, a), Some(0.0));
        assert_eq!(delta_e_ab(a, Vec3::new(f32::NAN, 0.0, 0.0)), None);
    }

    #[test]
    fn singular_and_invalid_inputs_are_none() {
        let bad_whites = [Vec3::ZERO, Vec3::new(1.0, -1.0, 1.0), Vec3::splat(f32::NAN)];
        for w in bad_whites {
            assert_eq!(xyz_to_lab(Vec3::ONE, w), None);
            assert_eq!(lab_to_xyz(Vec3::ONE, w), None);
            assert_eq!(xyz_to_luv(Vec3::ONE, w), None);
            assert_eq!(luv_to_xyz(Vec3::ONE, w), None);
        }
        let nan = Vec3::new(1.0, f32::NAN, 1.0);
        assert_eq!(xyz_to_lab(nan, D65_WHITE), None);
        assert_eq!(lab_to_xyz(nan, D65_WHITE), None);
        assert_eq!(xyz_to_luv(nan, D65_WHITE), None);
        assert_eq!(luv_to_xyz(nan, D65_WHITE), None);
        // X + 15Y + 3Z = 0 with Y ≠ 0.
        assert_eq!(xyz_to_luv(Vec3::new(-15.0, 1.0, 0.0), D65_WHITE), None);
        // L* = 0 with chroma has no preimage; v′ = 0 has no finite XYZ.
        assert_eq!(luv_to_xyz(Vec3::new(0.0, 1.0, 0.0), D65_WHITE), None);
        let vn = uv_prime(D65_WHITE).unwrap().y;
        assert_eq!(
            luv_to_xyz(Vec3::new(50.0, 0.0, -13.0 * 50.0 * vn), D65_WHITE),
            None
        );
        assert_eq!(lab_to_xyz(Vec3::new(1e30, 0.0, 0.0), D65_WHITE), None);
    }

    /// RGB grid → XYZ → Lab/Luv → XYZ. f32 cube roots and the cancellation in X, Z near 0
    /// limit this to 1e-5 relative plus 1e-6 absolute (not 1e-6 relative).
    #[test]
    fn round_trips_over_an_rgb_grid() {
        for rgb in grid(17) {
            let xyz = rgb_to_xyz(rgb).unwrap();
            let lab = xyz_to_lab(xyz, D65_WHITE).unwrap();
            assert_close(lab_to_xyz(lab, D65_WHITE).unwrap(), xyz, 1e-5, 1e-6);
            let luv = xyz_to_luv(xyz, D65_WHITE).unwrap();
            assert_close(luv_to_xyz(luv, D65_WHITE).unwrap(), xyz, 1e-5, 1e-6);
        }
    }

    /// A grid of L*a*b* / L*u*v* → XYZ → back (L* 0..100, a*, b*, u*, v* ±100). The values
    /// are O(100), so the bound is relative to that scale: 1e-6·100 for Lab, 2e-6·100 for Luv
    /// (its 13L* factor and the division by v′ amplify f32 rounding; measured 3e-5 and 1.5e-4).
    #[test]
    fn round_trips_over_a_lab_grid() {
        for g in grid(17) {
            let p = Vec3::new(100.0 * g.x, 200.0 * g.y - 100.0, 200.0 * g.z - 100.0);
            let back = xyz_to_lab(lab_to_xyz(p, D65_WHITE).unwrap(), D65_WHITE).unwrap();
            assert_close(back, p, 1e-5, 1e-4);
            if p.x > 0.0 {
                let xyz = luv_to_xyz(p, D65_WHITE);
                // Some (L*, u*, v*) lie beyond v′ = 0; those have no XYZ.
                if let Some(xyz) = xyz {
                    let back = xyz_to_luv(xyz, D65_WHITE).unwrap();
                    assert_close(back, p, 1e-5, 2e-4);
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn lab_round_trip_for_any_xyz(x in -0.2f32..1.5, y in -0.2f32..1.5, z in -0.2f32..1.5) {
            let xyz = Vec3::new(x, y, z);
            let lab = xyz_to_lab(xyz, D65_WHITE).unwrap();
            prop_assert!(close(lab_to_xyz(lab, D65_WHITE).unwrap(), xyz, 1e-5, 1e-6));
        }
    }
}
