//! Colour models of chapter 6 (§6.1–6.8): CIE XYZ and chromaticity, linear Rec.709 and sRGB
//! RGB, CMY/CMYK, HSV and HSL, transfer functions (power gamma, Rec.709, sRGB), the video
//! encodings Y′uv and Y′CbCr, and the perceptual spaces L*u*v* and L*a*b* with ΔE*ab; and
//! from the chapter's introduction, spectra: an SPD to XYZ by the CIE 1931 colour-matching
//! functions, illuminants D65 and A ([`spectrum`]).
//!
//! Every conversion has its inverse and a documented domain, and no function panics or returns
//! a NaN for any input. Two policies, stated on each function:
//! - **clamp**: models with a bounded domain (CMY/CMYK, HSV, HSL, transfer functions, Y′uv,
//!   Y′CbCr) clamp each input component into that domain first; NaN counts as the lower bound.
//!   They return plain values.
//! - **Option**: unbounded linear and perceptual spaces (XYZ, xyY, L*, L*a*b*, L*u*v*, ΔE)
//!   return `None` when an input or the result is not finite, or at a singular point (such as
//!   the chromaticity of black). Out-of-gamut results (negative RGB from an XYZ outside the
//!   Rec.709 triangle) are returned unclamped; test them with [`xyz::in_gamut`].
//!
//! Channel-wise functions (transfer curves, L*) take an `f32`; apply them to a colour with
//! `Vec3::map`, e.g. `rgb.map(srgb_encode)`. The GLSL twins live in
//! `shaders-glsl/common/color.glsl` (checked against these functions by `tests/color_gpu.rs`).
//! `vk::readback` keeps its own `srgb_encode`/`srgb_decode` for PNG output; they implement the
//! same curves as [`transfer::srgb_encode`]/[`transfer::srgb_decode`].
pub mod models;
pub mod perceptual;
pub mod spectrum;
pub mod transfer;
pub mod video;
pub mod xyz;

pub use models::{
    cmy_to_cmyk, cmy_to_rgb, cmyk_to_cmy, cmyk_to_rgb, hsl_degrees_to_rgb, hsl_to_rgb,
    hsv_degrees_to_rgb, hsv_normalized_to_rgb, hsv_to_rgb, rgb_to_cmy, rgb_to_cmyk, rgb_to_hsl,
    rgb_to_hsv, Hsl, Hsv,
};
pub use perceptual::{
    delta_e_ab, lab_to_xyz, lightness, lightness_inverse, luv_to_xyz, xyz_to_lab, xyz_to_luv,
};
pub use transfer::{
    power_gamma, power_gamma_inverse, rec709_oetf, rec709_oetf_inverse, srgb_decode, srgb_encode,
};
pub use video::{
    rgb_to_ycbcr, rgb_to_yuv, ycbcr601_to_rgb_book, ycbcr_to_rgb, yuv_to_rgb, yuv_to_rgb_book,
    YCbCr,
};
pub use xyz::{
    in_gamut, rgb_to_xyz, srgb_linear_to_xyz, xyy_to_xyz, xyz_to_rgb, xyz_to_srgb_linear,
    xyz_to_xy, xyz_to_xyy, D65_WHITE,
};

use glam::{Vec3, Vec4};

/// Clamps into [lo, hi] with NaN → lo (`f32::clamp` would keep the NaN).
#[inline]
pub(crate) fn clamp_nan(x: f32, lo: f32, hi: f32) -> f32 {
    if x.is_nan() {
        lo
    } else {
        x.max(lo).min(hi)
    }
}

/// [0, 1] per component, NaN → 0.
#[inline]
pub(crate) fn saturate3(v: Vec3) -> Vec3 {
    Vec3::new(
        clamp_nan(v.x, 0.0, 1.0),
        clamp_nan(v.y, 0.0, 1.0),
        clamp_nan(v.z, 0.0, 1.0),
    )
}

/// [0, 1] per component, NaN → 0.
#[inline]
pub(crate) fn saturate4(v: Vec4) -> Vec4 {
    saturate3(v.truncate()).extend(clamp_nan(v.w, 0.0, 1.0))
}

/// A row-major 3×3 matrix (as the book prints them) times a column vector.
#[inline]
pub(crate) fn mul_rows(m: &[[f32; 3]; 3], v: Vec3) -> Vec3 {
    Vec3::new(
        Vec3::from_array(m[0]).dot(v),
        Vec3::from_array(m[1]).dot(v),
        Vec3::from_array(m[2]).dot(v),
    )
}

/// `Some(v)` when every component is finite.
#[inline]
pub(crate) fn finite3(v: Vec3) -> Option<Vec3> {
    v.is_finite().then_some(v)
}

/// Shared helpers of the module's tests.
#[cfg(test)]
pub(crate) mod check {
    use glam::Vec3;

    /// Component-wise |a − b| ≤ rel·|b| + abs.
    pub fn close(a: Vec3, b: Vec3, rel: f32, abs: f32) -> bool {
        (a - b).abs().cmple(b.abs() * rel + Vec3::splat(abs)).all()
    }

    #[track_caller]
    pub fn assert_close(a: Vec3, b: Vec3, rel: f32, abs: f32) {
        assert!(close(a, b, rel, abs), "{a} vs {b} (rel {rel}, abs {abs})");
    }

    /// The n³ grid of [0, 1]³ (n ≥ 2).
    pub fn grid(n: u32) -> impl Iterator<Item = Vec3> {
        let s = (n - 1) as f32;
        (0..n * n * n).map(move |i| {
            Vec3::new(
                (i % n) as f32 / s,
                (i / n % n) as f32 / s,
                (i / (n * n)) as f32 / s,
            )
        })
    }
}
