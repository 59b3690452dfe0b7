//! CIE XYZ, linear Rec.709 and sRGB RGB, and chromaticity (§6.1, §6.2, §6.8).
//!
//! The matrices are the book's printed constants: (6.5) XYZ → Rec.709 RGB, (6.6) Rec.709 RGB
//! → XYZ and (6.26) XYZ → linear sRGB. (6.5) and (6.6) are inverses only to about 1.6·10⁻⁶ per
//! entry (6 printed decimals), so a round trip through both is exact to about 3·10⁻⁶, not to
//! f32 precision. The book gives no inverse of (6.26); [`SRGB_TO_XYZ`] is its exact inverse
//! (computed in rational arithmetic, rounded to f32).
//! All functions here follow the **Option** policy: `None` when the input or the result is not
//! finite (or at the singular points named on each function); no clamping.
use super::{finite3, mul_rows};
use glam::{Mat3, Vec2, Vec3};

/// (6.5): CIE XYZ → linear Rec.709 RGB, rows as printed.
pub const XYZ_TO_RGB709: [[f32; 3]; 3] = [
    [3.240479, -1.537_15, -0.498535],
    [-0.969256, 1.875992, 0.041556],
    [0.055648, -0.204043, 1.057311],
];

/// (6.6): linear Rec.709 RGB → CIE XYZ, rows as printed.
pub const RGB709_TO_XYZ: [[f32; 3]; 3] = [
    [0.412453, 0.357580, 0.180423],
    [0.212671, 0.715160, 0.072169],
    [0.019334, 0.119193, 0.950227],
];

/// (6.26): CIE XYZ → linear sRGB, rows as printed (4 decimals).
pub const XYZ_TO_SRGB: [[f32; 3]; 3] = [
    [3.2406, -1.5372, -0.4986],
    [-0.9689, 1.8758, 0.0415],
    [0.0557, -0.2040, 1.0570],
];

/// The exact inverse of (6.26), rounded to f32: linear sRGB → CIE XYZ.
pub const SRGB_TO_XYZ: [[f32; 3]; 3] = [
    [0.412_395_6, 0.357_583_43, 0.180_492_65],
    [0.212_586_22, 0.715_170_3, 0.072_200_5],
    [0.019297215, 0.119_183_87, 0.950_497_15],
];

/// The D65 reference white as (6.6) maps RGB (1, 1, 1): the row sums of the matrix.
pub const D65_WHITE: Vec3 = Vec3::new(0.950456, 1.0, 1.088754);

/// Default slack of [`in_gamut`]: covers the f32 rounding of a round trip through XYZ.
pub const GAMUT_TOLERANCE: f32 = 1e-5;

/// A row-major constant of this module as a glam matrix (`m * v` applies it).
pub fn matrix(rows: &[[f32; 3]; 3]) -> Mat3 {
    Mat3::from_cols_array_2d(rows).transpose()
}

/// Linear Rec.709 RGB → XYZ by (6.6). Any finite RGB is accepted (also outside [0, 1]³).
pub fn rgb_to_xyz(rgb: Vec3) -> Option<Vec3> {
    finite3(mul_rows(&RGB709_TO_XYZ, finite3(rgb)?))
}

/// XYZ → linear Rec.709 RGB by (6.5). Colours outside the Rec.709 gamut come back with
/// components outside [0, 1], unclamped: check with [`in_gamut`] or clamp as the use needs.
pub fn xyz_to_rgb(xyz: Vec3) -> Option<Vec3> {
    finite3(mul_rows(&XYZ_TO_RGB709, finite3(xyz)?))
}

/// XYZ → linear sRGB by (6.26); out-of-gamut results are unclamped, as in [`xyz_to_rgb`].
pub fn xyz_to_srgb_linear(xyz: Vec3) -> Option<Vec3> {
    finite3(mul_rows(&XYZ_TO_SRGB, finite3(xyz)?))
}

/// Linear sRGB → XYZ by [`SRGB_TO_XYZ`], the inverse of (6.26).
pub fn srgb_linear_to_xyz(rgb: Vec3) -> Option<Vec3> {
    finite3(mul_rows(&SRGB_TO_XYZ, finite3(rgb)?))
}

/// True when every component lies in [−tolerance, 1 + tolerance] (false for NaN).
pub fn in_gamut(rgb: Vec3, tolerance: f32) -> bool {
    rgb.cmpge(Vec3::splat(-tolerance)).all() && rgb.cmple(Vec3::splat(1.0 + tolerance)).all()
}

/// Chromaticity (x, y) = (X, Y)/(X + Y + Z). `None` when X + Y + Z = 0 (black: undefined) or
/// the result is not finite.
pub fn xyz_to_xy(xyz: Vec3) -> Option<Vec2> {
    xyz_to_xyy(xyz).map(|v| v.truncate())
}

/// XYZ → xyY: chromaticity plus luminance Y. `None` as in [`xyz_to_xy`].
pub fn xyz_to_xyy(xyz: Vec3) -> Option<Vec3> {
    let xyz = finite3(xyz)?;
    let sum = xyz.x + xyz.y + xyz.z;
    if sum == 0.0 {
        return None;
    }
    finite3(Vec3::new(xyz.x / sum, xyz.y / sum, xyz.y))
}

/// xyY → XYZ: X = (Y/y)·x, Z = (Y/y)(1 − x − y). `None` when y = 0 (no finite XYZ) or the
/// input or result is not finite.
pub fn xyy_to_xyz(xyy: Vec3) -> Option<Vec3> {
    let v = finite3(xyy)?;
    if v.y == 0.0 {
        return None;
    }
    let k = v.z / v.y;
    finite3(Vec3::new(k * v.x, v.z, k * (1.0 - v.x - v.y)))
}

#[cfg(test)]
mod tests {
    use super::super::check::{assert_close, grid};
    use super::*;

    #[test]
    fn fact29_matrices_are_inverse_to_five_decimals() {
        for (a, b) in [
            (matrix(&XYZ_TO_RGB709), matrix(&RGB709_TO_XYZ)),
            (matrix(&RGB709_TO_XYZ), matrix(&XYZ_TO_RGB709)),
        ] {
            let p = a * b;
            for (i, c) in p.to_cols_array().iter().enumerate() {
                let id = if i % 4 == 0 { 1.0 } else { 0.0 };
                assert!((c - id).abs() < 5e-6, "entry {i}: {c}");
            }
        }
    }

    #[test]
    fn srgb_inverse_is_exact() {
        let p = matrix(&XYZ_TO_SRGB) * matrix(&SRGB_TO_XYZ);
        assert!(p.abs_diff_eq(Mat3::IDENTITY, 1e-6), "{p}");
    }

    #[test]
    fn fact29_white_is_d65() {
        let w = rgb_to_xyz(Vec3::ONE).unwrap();
        assert_close(w, Vec3::new(0.950456, 1.0, 1.088754), 0.0, 1e-6);
        assert_close(w, D65_WHITE, 0.0, 1e-6);
        let xy = xyz_to_xy(w).unwrap();
        assert!(
            (xy.x - 0.3127).abs() < 5e-5 && (xy.y - 0.3290).abs() < 5e-5,
            "{xy}"
        );
    }

    #[test]
    fn fact29_red_and_equal_energy_chromaticities() {
        let red = xyz_to_xy(rgb_to_xyz(Vec3::X).unwrap()).unwrap();
        assert!(
            (red - Vec2::new(0.64, 0.33)).abs().max_element() < 5e-5,
            "{red}"
        );
        let ee = xyz_to_xy(Vec3::splat(0.7)).unwrap();
        assert!(
            (ee - Vec2::splat(1.0 / 3.0)).abs().max_element() < 1e-7,
            "{ee}"
        );
    }

    #[test]
    fn chromaticity_singularities_are_none() {
        assert_eq!(xyz_to_xy(Vec3::ZERO), None);
        assert_eq!(xyz_to_xyy(Vec3::new(1.0, -0.5, -0.5)), None);
        assert_eq!(xyy_to_xyz(Vec3::new(0.3, 0.0, 1.0)), None);
        assert_eq!(xyz_to_xy(Vec3::new(f32::NAN, 1.0, 1.0)), None);
        assert_eq!(xyy_to_xyz(Vec3::new(0.3, 0.3, f32::INFINITY)), None);
        // Overflowing results are None too.
        assert_eq!(xyy_to_xyz(Vec3::new(0.3, 1e-30, 1e30)), None);
        assert_eq!(rgb_to_xyz(Vec3::splat(f32::MAX)), None);
    }

    #[test]
    fn non_finite_input_is_none() {
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let v = Vec3::new(0.5, bad, 0.5);
            assert_eq!(rgb_to_xyz(v), None);
            assert_eq!(xyz_to_rgb(v), None);
            assert_eq!(xyz_to_srgb_linear(v), None);
            assert_eq!(srgb_linear_to_xyz(v), None);
        }
    }

    /// The book's pair inverts only to ~1.6e-6 per entry, so the round trip holds to 3e-6
    /// absolute (f32 adds ~3e-7), not 1e-6.
    #[test]
    fn rgb_xyz_round_trips_over_a_grid() {
        for rgb in grid(17) {
            let xyz = rgb_to_xyz(rgb).unwrap();
            assert_close(xyz_to_rgb(xyz).unwrap(), rgb, 0.0, 3e-6);
            assert!(in_gamut(xyz_to_rgb(xyz).unwrap(), GAMUT_TOLERANCE));
            // The same points read as XYZ.
            let back = rgb_to_xyz(xyz_to_rgb(rgb).unwrap()).unwrap();
            assert_close(back, rgb, 0.0, 4e-6);
        }
    }

    #[test]
    fn srgb_xyz_round_trips_over_a_grid() {
        for rgb in grid(17) {
            let xyz = srgb_linear_to_xyz(rgb).unwrap();
            assert_close(xyz_to_srgb_linear(xyz).unwrap(), rgb, 1e-6, 1e-6);
            let back = srgb_linear_to_xyz(xyz_to_srgb_linear(rgb).unwrap()).unwrap();
            assert_close(back, rgb, 1e-6, 1e-6);
        }
    }

    #[test]
    fn xyy_round_trips_over_a_grid() {
        for v in grid(17) {
            // XYZ → xyY → XYZ (black has no chromaticity; Y = 0 gives y = 0, which loses X, Z).
            match xyz_to_xyy(v) {
                None => assert_eq!(v, Vec3::ZERO),
                Some(xyy) if v.y == 0.0 => assert_eq!(xyy_to_xyz(xyy), None),
                Some(xyy) => assert_close(xyy_to_xyz(xyy).unwrap(), v, 1e-6, 1e-6),
            }
            // xyY → XYZ → xyY for y > 0 and Y > 0 (Y = 0 collapses to black).
            if v.y > 0.0 && v.z > 0.0 {
                let xyz = xyy_to_xyz(v).unwrap();
                assert_close(xyz_to_xyy(xyz).unwrap(), v, 1e-5, 1e-6);
            }
        }
    }

    #[test]
    fn out_of_gamut_xyz_is_reported_not_clamped() {
        // A spectral-locus-like green outside the Rec.709 triangle.
        let xyz = xyy_to_xyz(Vec3::new(0.1, 0.8, 0.5)).unwrap();
        let rgb = xyz_to_rgb(xyz).unwrap();
        assert!(
            rgb.min_element() < 0.0 && !in_gamut(rgb, GAMUT_TOLERANCE),
            "{rgb}"
        );
        assert!(!in_gamut(Vec3::new(f32::NAN, 0.5, 0.5), 1.0));
    }
}
