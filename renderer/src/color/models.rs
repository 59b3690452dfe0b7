//! CMY, CMYK (§6.3), HSV (§6.4.1) and HSL (§6.4.2).
//!
//! All of these follow the **clamp** policy: RGB, CMY(K), S, V and L are clamped to [0, 1]
//! (NaN → 0) before converting, so results are always finite and in range. Hue is in
//! **degrees**, returned in [0, 360); on input any finite hue is wrapped into [0, 360).
//! A hue does not exist for grays (max = min, black and white included): the `h` field is then
//! `None` and S = 0. Converting back, an undefined (or non-finite) hue gives the gray.
use super::{clamp_nan, saturate3, saturate4};
use glam::{Vec3, Vec4};

/// CMY = 1 − RGB (§6.3); RGB clamped to [0, 1].
pub fn rgb_to_cmy(rgb: Vec3) -> Vec3 {
    Vec3::ONE - saturate3(rgb)
}

/// RGB = 1 − CMY; CMY clamped to [0, 1].
pub fn cmy_to_rgb(cmy: Vec3) -> Vec3 {
    Vec3::ONE - saturate3(cmy)
}

/// CMY → CMYK as the book defines it: k = min(c, m, y), then (c − k, m − k, y − k, k).
/// This is *not* the common variant that divides the remaining inks by 1 − k. CMY clamped to
/// [0, 1]; the result is (c, m, y, k) in a `Vec4`, at least one of c, m, y being 0.
pub fn cmy_to_cmyk(cmy: Vec3) -> Vec4 {
    let c = saturate3(cmy);
    let k = c.min_element();
    (c - Vec3::splat(k)).extend(k)
}

/// CMYK → CMY: (c + k, m + k, y + k), the inverse of [`cmy_to_cmyk`]. Inputs clamped to
/// [0, 1]; sums above 1 (never produced by `cmy_to_cmyk`) are clamped to 1.
pub fn cmyk_to_cmy(cmyk: Vec4) -> Vec3 {
    let c = saturate4(cmyk);
    (c.truncate() + Vec3::splat(c.w)).min(Vec3::ONE)
}

/// RGB → CMYK via [`rgb_to_cmy`] and [`cmy_to_cmyk`].
pub fn rgb_to_cmyk(rgb: Vec3) -> Vec4 {
    cmy_to_cmyk(rgb_to_cmy(rgb))
}

/// CMYK → RGB via [`cmyk_to_cmy`] and [`cmy_to_rgb`].
pub fn cmyk_to_rgb(cmyk: Vec4) -> Vec3 {
    cmy_to_rgb(cmyk_to_cmy(cmyk))
}

/// A colour in HSV. `h` is the hue in degrees [0, 360), `None` where undefined (grays).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hsv {
    pub h: Option<f32>,
    pub s: f32,
    pub v: f32,
}

impl Hsv {
    /// (h, s, v) with an undefined hue written as 0 (the convention of the GLSL twin).
    pub fn to_vec3(self) -> Vec3 {
        Vec3::new(self.h.unwrap_or(0.0), self.s, self.v)
    }
}

/// A colour in HSL. `h` is the hue in degrees [0, 360), `None` where undefined (grays).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hsl {
    pub h: Option<f32>,
    pub s: f32,
    pub l: f32,
}

impl Hsl {
    /// (h, s, l) with an undefined hue written as 0 (the convention of the GLSL twin).
    pub fn to_vec3(self) -> Vec3 {
        Vec3::new(self.h.unwrap_or(0.0), self.s, self.l)
    }
}

/// Hue in degrees [0, 360) of a clamped RGB with max `max` and chroma `d`; `None` for d = 0.
/// Ties pick the first maximum in the order r, g, b, as the book's code does.
fn hue(c: Vec3, max: f32, d: f32) -> Option<f32> {
    if d <= 0.0 {
        return None;
    }
    // ERRATUM (6.4.1): the book's code lacks the /d in the blue branch.
    let h = if max == c.x {
        60.0 * ((c.y - c.z) / d)
    } else if max == c.y {
        60.0 * ((c.z - c.x) / d + 2.0)
    } else {
        60.0 * ((c.x - c.y) / d + 4.0)
    };
    // The book's code has no wrap: magenta (1, 0, 1) would give −60°.
    let h = if h < 0.0 { h + 360.0 } else { h };
    // −tiny + 360 rounds to 360 in f32, which is the same hue as 0.
    Some(if h >= 360.0 { 0.0 } else { h })
}

/// RGB → HSV (§6.4.1): V = max, S = (max − min)/max (0 for black), H from the hexcone
/// sector, in degrees [0, 360). RGB clamped to [0, 1]; `h` is `None` for grays.
pub fn rgb_to_hsv(rgb: Vec3) -> Hsv {
    let c = saturate3(rgb);
    let max = c.max_element();
    let d = max - c.min_element();
    Hsv {
        h: hue(c, max, d),
        s: if d > 0.0 { d / max } else { 0.0 },
        v: max,
    }
}

/// The hexcone in sector coordinates: `h6` = hue/60° in [0, 6], `s`, `v` in [0, 1].
fn hexcone(h6: f32, s: f32, v: f32) -> Vec3 {
    let i = h6.floor();
    let f = h6 - i;
    let p = v * (1.0 - s);
    let q = v * (1.0 - s * f);
    let t = v * (1.0 - s * (1.0 - f));
    match i as u32 {
        1 => Vec3::new(q, v, p),
        2 => Vec3::new(p, v, t),
        3 => Vec3::new(p, q, v),
        4 => Vec3::new(t, p, v),
        5 => Vec3::new(v, p, q),
        // 0, and 6 (a wrapped hue rounded up to 360°, f = 0), which is the same colour.
        _ => Vec3::new(v, t, p),
    }
}

/// HSV → RGB with the hue in **degrees**: any finite hue is wrapped into [0, 360); a
/// non-finite hue is treated as undefined (the gray (v, v, v)). S, V clamped to [0, 1].
pub fn hsv_degrees_to_rgb(h: f32, s: f32, v: f32) -> Vec3 {
    let (s, v) = (clamp_nan(s, 0.0, 1.0), clamp_nan(v, 0.0, 1.0));
    if !h.is_finite() {
        return Vec3::splat(v);
    }
    hexcone(h.rem_euclid(360.0) / 60.0, s, v)
}

/// HSV → RGB for an [`Hsv`] (hue in degrees); an undefined hue gives the gray (v, v, v).
pub fn hsv_to_rgb(hsv: Hsv) -> Vec3 {
    hsv_degrees_to_rgb(hsv.h.unwrap_or(f32::NAN), hsv.s, hsv.v)
}

/// The book's `hsvToRgb`: hue **normalised to turns** [0, 1) (any finite value is wrapped;
/// non-finite gives the gray), S, V clamped to [0, 1]. Without the book's `S < 0.001` cut:
/// S = 0 gives the gray exactly.
pub fn hsv_normalized_to_rgb(h: f32, s: f32, v: f32) -> Vec3 {
    let (s, v) = (clamp_nan(s, 0.0, 1.0), clamp_nan(v, 0.0, 1.0));
    if !h.is_finite() {
        return Vec3::splat(v);
    }
    hexcone(h.rem_euclid(1.0) * 6.0, s, v)
}

/// RGB → HSL (§6.4.2): L = (max + min)/2, S = (max − min)/(1 − |2L − 1|), H as in HSV.
/// Grays (white and black included, where the book's code divides 0 by 0) give S = 0 and an
/// undefined hue. RGB clamped to [0, 1].
pub fn rgb_to_hsl(rgb: Vec3) -> Hsl {
    let c = saturate3(rgb);
    let max = c.max_element();
    let min = c.min_element();
    let d = max - min;
    // 1 − |2L − 1| written as min(max + min, 2 − max − min): the same value without the
    // cancellation that loses precision for dark colours. It is ≥ d > 0 for any non-gray.
    let s = if d > 0.0 {
        d / (max + min).min(2.0 - max - min)
    } else {
        0.0
    };
    Hsl {
        h: hue(c, max, d),
        s,
        l: 0.5 * (max + min),
    }
}

/// One channel of the book's `hslToRgb` for the shifted normalised hue `t`.
fn hsl_channel(v1: f32, v2: f32, t: f32) -> f32 {
    // ERRATUM (6.4.2): the book does not wrap t into [0, 1] (red would get B = −2).
    let t = if t < 0.0 {
        t + 1.0
    } else if t > 1.0 {
        t - 1.0
    } else {
        t
    };
    if 6.0 * t < 1.0 {
        v1 + (v2 - v1) * 6.0 * t
    } else if 2.0 * t < 1.0 {
        v2
    } else if 3.0 * t < 2.0 {
        v1 + (v2 - v1) * (2.0 / 3.0 - t) * 6.0
    } else {
        v1
    }
}

/// HSL → RGB with the hue in **degrees** (wrapped; non-finite gives the gray (l, l, l)),
/// S, L clamped to [0, 1]. The book's method with the t wrap restored.
pub fn hsl_degrees_to_rgb(h: f32, s: f32, l: f32) -> Vec3 {
    let (s, l) = (clamp_nan(s, 0.0, 1.0), clamp_nan(l, 0.0, 1.0));
    if !h.is_finite() {
        return Vec3::splat(l);
    }
    let v2 = if l <= 0.5 {
        l * (1.0 + s)
    } else {
        l + s - l * s
    };
    let v1 = 2.0 * l - v2;
    let h = h.rem_euclid(360.0) / 360.0;
    Vec3::new(
        hsl_channel(v1, v2, h + 1.0 / 3.0),
        hsl_channel(v1, v2, h),
        hsl_channel(v1, v2, h - 1.0 / 3.0),
    )
}

/// HSL → RGB for an [`Hsl`]; an undefined hue gives the gray (l, l, l).
pub fn hsl_to_rgb(hsl: Hsl) -> Vec3 {
    hsl_degrees_to_rgb(hsl.h.unwrap_or(f32::NAN), hsl.s, hsl.l)
}

#[cfg(test)]
mod tests {
    use super::super::check::{assert_close, grid};
    use super::*;
    use proptest::prelude::*;

    fn hsv(h: f32, s: f32, v: f32) -> Hsv {
        Hsv { h: Some(h), s, v }
    }

    #[track_caller]
    fn assert_hsv(got: Hsv, want: Hsv) {
        match (got.h, want.h) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-4, "{got:?} vs {want:?}"),
            (None, None) => {}
            _ => panic!("{got:?} vs {want:?}"),
        }
        assert!((got.s - want.s).abs() < 1e-6 && (got.v - want.v).abs() < 1e-6);
    }

    /// Distance of two hues on the circle, degrees.
    fn hue_gap(a: f32, b: f32) -> f32 {
        let d = (a - b).rem_euclid(360.0);
        d.min(360.0 - d)
    }

    #[test]
    fn fact30_primaries_and_secondaries() {
        assert_hsv(rgb_to_hsv(Vec3::X), hsv(0.0, 1.0, 1.0));
        assert_hsv(rgb_to_hsv(Vec3::new(1.0, 1.0, 0.0)), hsv(60.0, 1.0, 1.0));
        assert_hsv(rgb_to_hsv(Vec3::Y), hsv(120.0, 1.0, 1.0));
        assert_hsv(rgb_to_hsv(Vec3::new(0.0, 1.0, 1.0)), hsv(180.0, 1.0, 1.0));
        assert_hsv(rgb_to_hsv(Vec3::Z), hsv(240.0, 1.0, 1.0));
    }

    #[test]
    fn fact30_blue_branch_divides_by_d() {
        // (0.2, 0.4, 0.6): max is b; without the /d the hue would be 60·(−0.2) + 240 = 228.
        assert_hsv(
            rgb_to_hsv(Vec3::new(0.2, 0.4, 0.6)),
            hsv(210.0, 2.0 / 3.0, 0.6),
        );
        assert_hsv(rgb_to_hsv(Vec3::new(1.0, 0.5, 0.0)), hsv(30.0, 1.0, 1.0));
    }

    #[test]
    fn fact30_magenta_wraps_to_300() {
        assert_hsv(rgb_to_hsv(Vec3::new(1.0, 0.0, 1.0)), hsv(300.0, 1.0, 1.0));
    }

    #[test]
    fn fact30_gray_black_white_have_no_hue() {
        for g in [0.0, 0.5, 1.0] {
            let c = rgb_to_hsv(Vec3::splat(g));
            assert_eq!(
                c,
                Hsv {
                    h: None,
                    s: 0.0,
                    v: g
                }
            );
            assert_eq!(c.to_vec3(), Vec3::new(0.0, 0.0, g));
            assert_eq!(hsv_to_rgb(c), Vec3::splat(g));
        }
    }

    #[test]
    fn fact30_normalised_hue_to_rgb() {
        assert_close(
            hsv_normalized_to_rgb(0.0, 0.5, 0.8),
            Vec3::new(0.8, 0.4, 0.4),
            0.0,
            1e-6,
        );
        assert_close(
            hsv_normalized_to_rgb(210.0 / 360.0, 1.0, 1.0),
            Vec3::new(0.0, 0.5, 1.0),
            0.0,
            1e-6,
        );
        assert_close(
            hsv_degrees_to_rgb(210.0, 1.0, 1.0),
            Vec3::new(0.0, 0.5, 1.0),
            0.0,
            1e-6,
        );
    }

    #[test]
    fn hsv_edge_cases() {
        // Hue wrapping on input: −60° and 660° are magenta (300°).
        let m = Vec3::new(1.0, 0.0, 1.0);
        assert_close(hsv_degrees_to_rgb(-60.0, 1.0, 1.0), m, 0.0, 1e-6);
        assert_close(hsv_degrees_to_rgb(660.0, 1.0, 1.0), m, 0.0, 1e-5);
        assert_close(hsv_degrees_to_rgb(360.0, 1.0, 1.0), Vec3::X, 0.0, 0.0);
        // Just below 0 wraps to (rounded) 360 and must still be red.
        assert_close(hsv_degrees_to_rgb(-1e-6, 1.0, 1.0), Vec3::X, 0.0, 1e-6);
        // Undefined hue, non-finite hue, NaN and out-of-range S/V.
        let gray = Vec3::splat(0.3);
        assert_eq!(
            hsv_to_rgb(Hsv {
                h: None,
                s: 0.7,
                v: 0.3
            }),
            gray
        );
        assert_eq!(hsv_degrees_to_rgb(f32::NAN, 0.7, 0.3), gray);
        assert_eq!(hsv_degrees_to_rgb(f32::INFINITY, 0.7, 0.3), gray);
        assert_eq!(hsv_degrees_to_rgb(120.0, f32::NAN, 0.3), gray);
        assert_eq!(hsv_degrees_to_rgb(120.0, 1.0, 2.0), Vec3::Y);
        assert_eq!(hsv_degrees_to_rgb(120.0, 1.0, f32::NAN), Vec3::ZERO);
        assert_eq!(hsv_normalized_to_rgb(f32::NAN, 1.0, 0.5), Vec3::splat(0.5));
        // RGB inputs are clamped (NaN → 0).
        assert_hsv(
            rgb_to_hsv(Vec3::new(2.0, -1.0, f32::NAN)),
            hsv(0.0, 1.0, 1.0),
        );
        assert_eq!(rgb_to_hsv(Vec3::splat(f32::NAN)).h, None);
        // A hue just below 0 after wrapping is returned as 0, never 360.
        let h = rgb_to_hsv(Vec3::new(1.0, 0.5, 0.500_000_06)).h.unwrap();
        assert!((0.0..360.0).contains(&h), "{h}");
    }

    #[test]
    fn fact31_hsl_values() {
        let c = rgb_to_hsl(Vec3::new(0.2, 0.4, 0.6));
        assert!((c.h.unwrap() - 210.0).abs() < 1e-4 && (c.s - 0.5).abs() < 1e-6);
        assert!((c.l - 0.4).abs() < 1e-6);
        let c = rgb_to_hsl(Vec3::new(0.5, 0.25, 0.25));
        assert!(c.h.unwrap().abs() < 1e-4 && (c.s - 1.0 / 3.0).abs() < 1e-6);
        assert!((c.l - 0.375).abs() < 1e-6);
        assert_close(
            hsl_degrees_to_rgb(210.0, 0.5, 0.4),
            Vec3::new(0.2, 0.4, 0.6),
            0.0,
            1e-6,
        );
    }

    #[test]
    fn fact31_red_needs_the_t_wrap() {
        // Without the wrap the blue channel's t = −1/3 gives B = −2.
        assert_close(hsl_degrees_to_rgb(0.0, 1.0, 0.5), Vec3::X, 0.0, 1e-6);
    }

    #[test]
    fn hsl_edge_cases() {
        for g in [0.0, 0.5, 1.0] {
            let c = rgb_to_hsl(Vec3::splat(g));
            assert_eq!(
                c,
                Hsl {
                    h: None,
                    s: 0.0,
                    l: g
                }
            );
            assert_eq!(c.to_vec3(), Vec3::new(0.0, 0.0, g));
            assert_eq!(hsl_to_rgb(c), Vec3::splat(g));
        }
        // Fully saturated colours near white and black: S = 1, no 0/0.
        let c = rgb_to_hsl(Vec3::new(1.0, 1.0, 0.999));
        assert!((c.s - 1.0).abs() < 1e-6, "{c:?}");
        let c = rgb_to_hsl(Vec3::new(1e-6, 0.0, 0.0));
        assert!((c.s - 1.0).abs() < 1e-6 && c.h == Some(0.0), "{c:?}");
        assert_eq!(hsl_degrees_to_rgb(f32::NAN, 1.0, 0.25), Vec3::splat(0.25));
        assert_close(hsl_degrees_to_rgb(-240.0, 1.0, 0.5), Vec3::Y, 0.0, 1e-6);
        assert_eq!(hsl_degrees_to_rgb(0.0, 1.0, f32::NAN), Vec3::ZERO);
        assert_eq!(hsl_degrees_to_rgb(0.0, 5.0, 1.0), Vec3::ONE);
    }

    #[test]
    fn fact32_cmy_and_cmyk() {
        let rgb = Vec3::new(0.2, 0.4, 0.6);
        let cmy = rgb_to_cmy(rgb);
        assert_close(cmy, Vec3::new(0.8, 0.6, 0.4), 0.0, 1e-6);
        let k = cmy_to_cmyk(cmy);
        assert!(
            (k - Vec4::new(0.4, 0.2, 0.0, 0.4)).abs().max_element() < 1e-6,
            "{k}"
        );
        assert_close(cmy_to_rgb(cmy), rgb, 0.0, 1e-6);
        assert_close(cmyk_to_rgb(rgb_to_cmyk(rgb)), rgb, 0.0, 1e-6);
    }

    #[test]
    fn cmyk_edge_cases() {
        assert_eq!(rgb_to_cmyk(Vec3::ZERO), Vec4::new(0.0, 0.0, 0.0, 1.0));
        assert_eq!(rgb_to_cmyk(Vec3::ONE), Vec4::ZERO);
        assert_eq!(
            rgb_to_cmyk(Vec3::splat(0.25)),
            Vec4::new(0.0, 0.0, 0.0, 0.75)
        );
        assert_eq!(
            rgb_to_cmy(Vec3::new(f32::NAN, 2.0, -1.0)),
            Vec3::new(1.0, 0.0, 1.0)
        );
        // Inks beyond full coverage clamp to 1; NaN ink is none.
        assert_eq!(
            cmyk_to_cmy(Vec4::new(0.9, f32::NAN, 0.2, 0.5)),
            Vec3::new(1.0, 0.5, 0.7)
        );
    }

    #[test]
    fn rgb_round_trips_over_a_grid() {
        for rgb in grid(17) {
            assert_close(hsv_to_rgb(rgb_to_hsv(rgb)), rgb, 0.0, 1e-6);
            assert_close(hsl_to_rgb(rgb_to_hsl(rgb)), rgb, 0.0, 1e-6);
            assert_close(cmy_to_rgb(rgb_to_cmy(rgb)), rgb, 0.0, 0.0);
            assert_close(cmyk_to_rgb(rgb_to_cmyk(rgb)), rgb, 0.0, 1e-6);
            let hsv = rgb_to_hsv(rgb).to_vec3();
            assert_close(
                hsv_normalized_to_rgb(hsv.x / 360.0, hsv.y, hsv.z),
                rgb,
                0.0,
                1e-6,
            );
        }
    }

    /// HSV/HSL → RGB → HSV/HSL over a grid of hues, saturations and values where the hue is
    /// defined (S > 0 and V > 0; for HSL 0 < L < 1).
    #[test]
    fn hue_space_round_trips_over_a_grid() {
        for g in grid(17) {
            let (h, s, x) = (g.x * 359.0, g.y, g.z);
            if s > 0.0 && x > 0.0 {
                let c = rgb_to_hsv(hsv_degrees_to_rgb(h, s, x));
                assert!(hue_gap(c.h.unwrap(), h) < 1e-3, "{h} {s} {x}: {c:?}");
                assert!((c.s - s).abs() < 1e-6 && (c.v - x).abs() < 1e-6, "{c:?}");
            }
            if s > 0.0 && x > 0.0 && x < 1.0 {
                let c = rgb_to_hsl(hsl_degrees_to_rgb(h, s, x));
                assert!(hue_gap(c.h.unwrap(), h) < 1e-3, "{h} {s} {x}: {c:?}");
                assert!((c.s - s).abs() < 1e-5 && (c.l - x).abs() < 1e-6, "{c:?}");
            }
            // CMY → CMYK → CMY.
            assert_close(cmyk_to_cmy(cmy_to_cmyk(g)), g, 0.0, 1e-6);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn outputs_stay_in_range(r in -1.0f32..2.0, g in -1.0f32..2.0, b in -1.0f32..2.0,
                                 h in -1000.0f32..1000.0) {
            let rgb = Vec3::new(r, g, b);
            for c in [rgb_to_hsv(rgb).h, rgb_to_hsl(rgb).h].into_iter().flatten() {
                prop_assert!((0.0..360.0).contains(&c));
            }
            for out in [hsv_degrees_to_rgb(h, g, b), hsl_degrees_to_rgb(h, g, b),
                        hsv_normalized_to_rgb(h, g, b), cmyk_to_rgb(rgb.extend(r))] {
                prop_assert!(out.cmpge(Vec3::ZERO).all() && out.cmple(Vec3::ONE).all(), "{}", out);
            }
        }

        /// Clamped inputs round-trip to the clamped colour.
        #[test]
        fn round_trip_of_clamped_input(r in -1.0f32..2.0, g in -1.0f32..2.0, b in -1.0f32..2.0) {
            let rgb = Vec3::new(r, g, b);
            let c = rgb.clamp(Vec3::ZERO, Vec3::ONE);
            prop_assert!(super::super::check::close(hsv_to_rgb(rgb_to_hsv(rgb)), c, 0.0, 1e-6));
            prop_assert!(super::super::check::close(hsl_to_rgb(rgb_to_hsl(rgb)), c, 0.0, 1e-6));
        }
    }
}
