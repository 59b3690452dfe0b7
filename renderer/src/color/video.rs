//! Video encodings of gamma-corrected R′G′B′ (§6.6): Y′uv (6.18)/(6.19) and Y′CbCr, BT.601
//! (6.20)/(6.21) and BT.709 (6.22, corrected).
//!
//! All follow the **clamp** policy: inputs are clamped per component to the domain stated on
//! each function (NaN → its lower bound) and inverse results are clamped to the R′G′B′ range,
//! since a Y′uv or Y′CbCr triple need not lie inside the RGB cube.
//!
//! Inverses are exact inverses of the forward equations, so round trips hold to f32
//! precision. The book's printed inverses, (6.19) and (6.21), are 3-decimal roundings that
//! invert only to about 2.3·10⁻⁴ (Y′uv) and 0.25 codes of 219 (Y′CbCr); they are kept as
//! [`yuv_to_rgb_book`] and [`ycbcr601_to_rgb_book`].
use super::{clamp_nan, mul_rows};
use glam::Vec3;

/// Largest |u| of R′G′B′ in [0, 1]: 0.492·(1 − 0.114).
pub const YUV_U_MAX: f32 = 0.492 * 0.886;
/// Largest |v| of R′G′B′ in [0, 1]: 0.877·(1 − 0.299).
pub const YUV_V_MAX: f32 = 0.877 * 0.701;

fn clamp3(v: Vec3, lo: Vec3, hi: Vec3) -> Vec3 {
    Vec3::new(
        clamp_nan(v.x, lo.x, hi.x),
        clamp_nan(v.y, lo.y, hi.y),
        clamp_nan(v.z, lo.z, hi.z),
    )
}

/// R′G′B′ → Y′uv (6.18): Y′ = 0.299R′ + 0.587G′ + 0.114B′, u = 0.492(B′ − Y′),
/// v = 0.877(R′ − Y′). R′G′B′ clamped to [0, 1]; u ∈ ±[`YUV_U_MAX`], v ∈ ±[`YUV_V_MAX`].
pub fn rgb_to_yuv(rgb: Vec3) -> Vec3 {
    let c = clamp3(rgb, Vec3::ZERO, Vec3::ONE);
    let y = 0.299 * c.x + 0.587 * c.y + 0.114 * c.z;
    Vec3::new(y, 0.492 * (c.z - y), 0.877 * (c.x - y))
}

fn clamp_yuv(yuv: Vec3) -> Vec3 {
    clamp3(
        yuv,
        Vec3::new(0.0, -YUV_U_MAX, -YUV_V_MAX),
        Vec3::new(1.0, YUV_U_MAX, YUV_V_MAX),
    )
}

/// Y′uv → R′G′B′, the exact inverse of (6.18): R′ = Y′ + v/0.877, B′ = Y′ + u/0.492,
/// G′ = (Y′ − 0.299R′ − 0.114B′)/0.587. Y′ clamped to [0, 1], u, v to their ranges; the
/// result is clamped to [0, 1].
pub fn yuv_to_rgb(yuv: Vec3) -> Vec3 {
    let c = clamp_yuv(yuv);
    let r = c.x + c.z / 0.877;
    let b = c.x + c.y / 0.492;
    let g = (c.x - 0.299 * r - 0.114 * b) / 0.587;
    clamp3(Vec3::new(r, g, b), Vec3::ZERO, Vec3::ONE)
}

/// The book's printed inverse (6.19): R′ = Y′ + 1.140v, G′ = Y′ − 0.395u − 0.581v,
/// B′ = Y′ + 2.032u; clamping as in [`yuv_to_rgb`]. Inverts (6.18) only to about 2.3·10⁻⁴.
pub fn yuv_to_rgb_book(yuv: Vec3) -> Vec3 {
    let c = clamp_yuv(yuv);
    let rgb = Vec3::new(
        c.x + 1.140 * c.z,
        c.x - 0.395 * c.y - 0.581 * c.z,
        c.x + 2.032 * c.y,
    );
    clamp3(rgb, Vec3::ZERO, Vec3::ONE)
}

/// Which Y′CbCr: standard and signal range.
///
/// - **Video** range is the book's form: 8-bit R′G′B′ in [16, 235] (inputs clamped there),
///   Y′ in [16, 235], Cb and Cr in [16, 240] centred on 128.
/// - **Full** range is the normalised analogue form: R′G′B′ in [0, 1], Y′ in [0, 1], Cb and
///   Cr in [−0.5, 0.5] with no offset (for 8-bit JPEG-style codes use 255·Y′ and
///   255·Cb + 128).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum YCbCr {
    /// (6.20) exactly as printed (3-decimal chroma rows, as fact 34's values assume).
    Bt601Video,
    /// Kr = 0.299, Kb = 0.114; Cb = (B′ − Y′)/(2(1 − Kb)), Cr = (R′ − Y′)/(2(1 − Kr)).
    Bt601Full,
    /// Kr = 0.2126, Kb = 0.0722 with the chroma scaled by 224/219 (the book's 6.22, corrected).
    Bt709Video,
    /// Kr = 0.2126, Kb = 0.0722, chroma as in `Bt601Full`.
    Bt709Full,
}

/// Forward rows (on R′G′B′) and inverse rows (on Y′, Cb − offset, Cr − offset).
struct Coeffs {
    fwd: [[f32; 3]; 3],
    inv: [[f32; 3]; 3],
}

/// The rows of a Y′CbCr defined by luma weights Kr, Kb and chroma scale s: Cb = s(B′ −
/// Y′)/(1 − Kb), Cr = s(R′ − Y′)/(1 − Kr), and their exact inverse.
macro_rules! derived {
    ($kr:expr, $kb:expr, $s:expr) => {{
        const KR: f32 = $kr;
        const KB: f32 = $kb;
        const KG: f32 = 1.0 - KR - KB;
        const SB: f32 = $s / (1.0 - KB);
        const SR: f32 = $s / (1.0 - KR);
        Coeffs {
            fwd: [
                [KR, KG, KB],
                [-KR * SB, -KG * SB, $s],
                [$s, -KG * SR, -KB * SR],
            ],
            inv: [
                [1.0, 0.0, 1.0 / SR],
                [1.0, -KB / (KG * SB), -KR / (KG * SR)],
                [1.0, 1.0 / SB, 0.0],
            ],
        }
    }};
}

/// Chroma scale of the video range: Cb, Cr span 224 codes where Y′ spans 219.
const VIDEO_CHROMA: f32 = 0.5 * 224.0 / 219.0;

/// (6.20) as printed; the inverse is its exact inverse (rational arithmetic, rounded to f32).
const BT601_VIDEO: Coeffs = Coeffs {
    fwd: [
        [0.299, 0.587, 0.114],
        [-0.172, -0.339, 0.511],
        [0.511, -0.428, -0.083],
    ],
    inv: [
        [1.0, -0.000_287_630, 1.371_723_2],
        [1.0, -0.336_531, -0.698_401_8],
        [1.0, 1.733_594, -0.001_608_297],
    ],
};
const BT601_FULL: Coeffs = derived!(0.299, 0.114, 0.5);
// ERRATUM (6.6.2, eq. 6.22): the printed 709 luma weight 0.007 is a misprint of 0.0722 (the
// printed weights sum to 0.935); all rows are derived from Kr = 0.2126, Kb = 0.0722.
const BT709_VIDEO: Coeffs = derived!(0.2126, 0.0722, VIDEO_CHROMA);
const BT709_FULL: Coeffs = derived!(0.2126, 0.0722, 0.5);

/// Ranges of one signal range: R′G′B′, Y′, Cb/Cr and the chroma offset.
struct Range {
    rgb: (f32, f32),
    y: (f32, f32),
    c: (f32, f32),
    offset: f32,
}

const VIDEO: Range = Range {
    rgb: (16.0, 235.0),
    y: (16.0, 235.0),
    c: (16.0, 240.0),
    offset: 128.0,
};
const FULL: Range = Range {
    rgb: (0.0, 1.0),
    y: (0.0, 1.0),
    c: (-0.5, 0.5),
    offset: 0.0,
};

impl YCbCr {
    fn parts(self) -> (&'static Coeffs, &'static Range) {
        match self {
            YCbCr::Bt601Video => (&BT601_VIDEO, &VIDEO),
            YCbCr::Bt601Full => (&BT601_FULL, &FULL),
            YCbCr::Bt709Video => (&BT709_VIDEO, &VIDEO),
            YCbCr::Bt709Full => (&BT709_FULL, &FULL),
        }
    }
}

fn clamp_ycc(ycc: Vec3, r: &Range) -> Vec3 {
    clamp3(
        ycc,
        Vec3::new(r.y.0, r.c.0, r.c.0),
        Vec3::new(r.y.1, r.c.1, r.c.1),
    )
}

/// R′G′B′ → Y′CbCr; R′G′B′ clamped to the range of `kind` (see [`YCbCr`]).
pub fn rgb_to_ycbcr(rgb: Vec3, kind: YCbCr) -> Vec3 {
    let (c, r) = kind.parts();
    let rgb = clamp3(rgb, Vec3::splat(r.rgb.0), Vec3::splat(r.rgb.1));
    mul_rows(&c.fwd, rgb) + Vec3::new(0.0, r.offset, r.offset)
}

/// Y′CbCr → R′G′B′, the exact inverse of [`rgb_to_ycbcr`]. Y′, Cb, Cr clamped to their
/// ranges and the result to the R′G′B′ range of `kind`.
pub fn ycbcr_to_rgb(ycc: Vec3, kind: YCbCr) -> Vec3 {
    let (c, r) = kind.parts();
    let v = clamp_ycc(ycc, r) - Vec3::new(0.0, r.offset, r.offset);
    let rgb = mul_rows(&c.inv, v);
    clamp3(rgb, Vec3::splat(r.rgb.0), Vec3::splat(r.rgb.1))
}

/// The book's printed BT.601 inverse (6.21) in video range: R′ = Y′ + 1.371(Cr − 128),
/// G′ = Y′ − 0.698(Cr − 128) − 0.336(Cb − 128), B′ = Y′ + 1.732(Cb − 128); clamping as in
/// [`ycbcr_to_rgb`]. Inverts (6.20) only to about 0.25 codes (0.1 % of the range).
pub fn ycbcr601_to_rgb_book(ycc: Vec3) -> Vec3 {
    let v = clamp_ycc(ycc, &VIDEO);
    let (y, cb, cr) = (v.x, v.y - 128.0, v.z - 128.0);
    let rgb = Vec3::new(y + 1.371 * cr, y - 0.698 * cr - 0.336 * cb, y + 1.732 * cb);
    clamp3(rgb, Vec3::splat(VIDEO.rgb.0), Vec3::splat(VIDEO.rgb.1))
}

#[cfg(test)]
mod tests {
    use super::super::check::{assert_close, grid};
    use super::*;

    const ALL: [YCbCr; 4] = [
        YCbCr::Bt601Video,
        YCbCr::Bt601Full,
        YCbCr::Bt709Video,
        YCbCr::Bt709Full,
    ];

    /// R′G′B′ of the unit-cube point `g` in the range of `kind`.
    fn rgb_in(kind: YCbCr, g: Vec3) -> Vec3 {
        let r = kind.parts().1;
        Vec3::splat(r.rgb.0) + g * (r.rgb.1 - r.rgb.0)
    }

    #[test]
    fn fact34_yuv_values() {
        assert_close(rgb_to_yuv(Vec3::ONE), Vec3::X, 0.0, 1e-6);
        let red = rgb_to_yuv(Vec3::X);
        assert_close(red, Vec3::new(0.299, -0.147108, 0.614777), 0.0, 1e-6);
        // The book's inverse recovers red within 2e-4, the exact one to f32 precision.
        assert_close(yuv_to_rgb_book(red), Vec3::X, 0.0, 2e-4);
        assert_close(yuv_to_rgb(red), Vec3::X, 0.0, 1e-6);
    }

    #[test]
    fn fact34_ycbcr601_values() {
        let k = YCbCr::Bt601Video;
        assert_close(
            rgb_to_ycbcr(Vec3::splat(235.0), k),
            Vec3::new(235.0, 128.0, 128.0),
            0.0,
            1e-4,
        );
        assert_close(
            rgb_to_ycbcr(Vec3::splat(16.0), k),
            Vec3::new(16.0, 128.0, 128.0),
            0.0,
            1e-4,
        );
        assert_close(
            rgb_to_ycbcr(Vec3::new(235.0, 16.0, 16.0), k),
            Vec3::new(81.481, 90.332, 239.909),
            0.0,
            1e-4,
        );
    }

    #[test]
    fn fact34_chroma_rows_sum_to_zero_so_grays_are_neutral() {
        for kind in ALL {
            let (c, r) = kind.parts();
            assert!(
                (c.fwd[0].iter().sum::<f32>() - 1.0).abs() < 1e-6,
                "{kind:?}"
            );
            assert!(c.fwd[1].iter().sum::<f32>().abs() < 1e-6, "{kind:?}");
            assert!(c.fwd[2].iter().sum::<f32>().abs() < 1e-6, "{kind:?}");
            for i in 0..=10 {
                let g = r.rgb.0 + (r.rgb.1 - r.rgb.0) * i as f32 / 10.0;
                let ycc = rgb_to_ycbcr(Vec3::splat(g), kind);
                let want = Vec3::new(g, r.offset, r.offset);
                assert_close(ycc, want, 1e-6, 1e-5);
            }
        }
    }

    #[test]
    fn bt709_rows_match_the_books_chroma_rows_with_the_corrected_luma() {
        let f = BT709_VIDEO.fwd;
        // The printed 0.213, 0.715 are roundings of 0.2126, 0.7152; 0.007 is not one of
        // 0.0722. The printed chroma rows agree with the derived ones to their last digit
        // (−0.464 is −0.46452 truncated).
        let printed = [
            [0.213, 0.715, 0.007],
            [-0.117, -0.394, 0.511],
            [0.511, -0.464, -0.047],
        ];
        for (i, row) in printed.iter().enumerate() {
            for (j, p) in row.iter().enumerate() {
                let ok = (f[i][j] - p).abs() < 1e-3;
                assert_eq!(ok, (i, j) != (0, 2), "[{i}][{j}]: {} vs {p}", f[i][j]);
            }
        }
        assert!((f[0][2] - 0.0722).abs() < 1e-7);
    }

    #[test]
    fn inverse_rows_are_exact_inverses() {
        for kind in ALL {
            let c = kind.parts().0;
            let m = super::super::xyz::matrix(&c.inv) * super::super::xyz::matrix(&c.fwd);
            assert!(m.abs_diff_eq(glam::Mat3::IDENTITY, 1e-6), "{kind:?}: {m}");
        }
    }

    #[test]
    fn books_601_inverse_is_close_to_exact() {
        for g in grid(9) {
            let rgb = rgb_in(YCbCr::Bt601Video, g);
            let ycc = rgb_to_ycbcr(rgb, YCbCr::Bt601Video);
            assert_close(ycbcr601_to_rgb_book(ycc), rgb, 0.0, 0.25);
        }
    }

    /// R′G′B′ grid → Y′CbCr → R′G′B′. Video range works in 8-bit units (~235), so the bound
    /// is 1e-6 of full scale (255): 2.6e-4 absolute; full range 1e-6 absolute.
    #[test]
    fn round_trips_over_a_grid() {
        for g in grid(17) {
            assert_close(yuv_to_rgb(rgb_to_yuv(g)), g, 0.0, 1e-6);
            for kind in ALL {
                let tol = kind.parts().1.rgb.1 * 1e-6 + 1e-7;
                let rgb = rgb_in(kind, g);
                assert_close(ycbcr_to_rgb(rgb_to_ycbcr(rgb, kind), kind), rgb, 0.0, tol);
            }
        }
    }

    /// Y′CbCr / Y′uv grid → R′G′B′ → back, for the points inside the RGB cube.
    #[test]
    fn inverse_round_trips_inside_the_gamut() {
        for g in grid(17) {
            let yuv = Vec3::new(
                g.x,
                (2.0 * g.y - 1.0) * YUV_U_MAX,
                (2.0 * g.z - 1.0) * YUV_V_MAX,
            );
            let rgb = yuv_to_rgb(yuv);
            if rgb.cmpgt(Vec3::ZERO).all() && rgb.cmplt(Vec3::ONE).all() {
                assert_close(rgb_to_yuv(rgb), yuv, 0.0, 1e-6);
            }
            for kind in ALL {
                let r = kind.parts().1;
                let ycc = Vec3::new(
                    r.y.0 + g.x * (r.y.1 - r.y.0),
                    r.c.0 + g.y * (r.c.1 - r.c.0),
                    r.c.0 + g.z * (r.c.1 - r.c.0),
                );
                let rgb = ycbcr_to_rgb(ycc, kind);
                let inside =
                    rgb.cmpgt(Vec3::splat(r.rgb.0)).all() && rgb.cmplt(Vec3::splat(r.rgb.1)).all();
                if inside {
                    let tol = r.rgb.1 * 1e-6 + 1e-7;
                    assert_close(rgb_to_ycbcr(rgb, kind), ycc, 0.0, tol);
                }
            }
        }
    }

    #[test]
    fn out_of_range_input_is_clamped() {
        assert_eq!(
            rgb_to_yuv(Vec3::new(f32::NAN, 2.0, -1.0)),
            rgb_to_yuv(Vec3::Y)
        );
        assert_eq!(yuv_to_rgb(Vec3::new(f32::NAN, 0.0, 0.0)), Vec3::ZERO);
        let out = yuv_to_rgb(Vec3::splat(f32::INFINITY));
        assert!(
            out.cmpge(Vec3::ZERO).all() && out.cmple(Vec3::ONE).all(),
            "{out}"
        );
        for kind in ALL {
            let r = kind.parts().1;
            let lo = rgb_to_ycbcr(Vec3::splat(r.rgb.0), kind);
            assert_eq!(rgb_to_ycbcr(Vec3::splat(f32::NAN), kind), lo);
            assert_eq!(rgb_to_ycbcr(Vec3::splat(-1e9), kind), lo);
            let out = ycbcr_to_rgb(Vec3::new(1e9, -1e9, f32::NAN), kind);
            assert!(out.cmpge(Vec3::splat(r.rgb.0)).all() && out.cmple(Vec3::splat(r.rgb.1)).all());
            assert!(out.is_finite());
        }
        let out = ycbcr601_to_rgb_book(Vec3::splat(f32::NAN));
        assert_eq!(out, ycbcr601_to_rgb_book(Vec3::splat(16.0)));
    }
}
