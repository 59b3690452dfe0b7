//! The CPU reference of every stage, in f32 with the shaders' order of operations (rows in
//! parallel with rayon), and the book's constants.
use super::spec::{op, Filter, FilterPush, Stage, FILM_MAP};
use super::FloatImage;
use crate::error::Result;
use rayon::prelude::*;

/// The book's grey weights (ch. 15): l = 0.3 r + 0.59 g + 0.11 b.
pub const LUM: [f32; 3] = [0.3, 0.59, 0.11];
/// The sepia colour of 15.2.
pub const SEPIA: [f32; 3] = [1.0, 0.89, 0.54];

/// 3×3 kernels as the book prints them (top row first), applied by correlation.
pub mod kernels {
    pub const PREWITT_X: [[f32; 3]; 3] = [[-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0]];
    pub const PREWITT_Y: [[f32; 3]; 3] = [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [-1.0, -1.0, -1.0]];
    pub const SOBEL_X: [[f32; 3]; 3] = [[-1.0, 0.0, 1.0], [-2.0, 0.0, 2.0], [-1.0, 0.0, 1.0]];
    pub const SOBEL_Y: [[f32; 3]; 3] = [[1.0, 2.0, 1.0], [0.0, 0.0, 0.0], [-1.0, -2.0, -1.0]];
    pub const CENTRAL_X: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [-1.0, 0.0, 1.0], [0.0, 0.0, 0.0]];
    pub const CENTRAL_Y: [[f32; 3]; 3] = [[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, -1.0, 0.0]];
    pub const LAPLACIAN_4: [[f32; 3]; 3] = [[0.0, -1.0, 0.0], [-1.0, 4.0, -1.0], [0.0, -1.0, 0.0]];
    pub const LAPLACIAN_8: [[f32; 3]; 3] =
        [[-1.0, -1.0, -1.0], [-1.0, 8.0, -1.0], [-1.0, -1.0, -1.0]];
    pub const EMBOSS: [[f32; 3]; 3] = [[2.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    /// 15.19. ERRATUM: the book's shader samples (x−1, y+1) twice and never (x+1, y+1); the
    /// kernel (and ashlar's shader) has all nine taps.
    pub const SHARPEN: [[f32; 3]; 3] = [[-1.0, -1.0, -1.0], [-1.0, 9.0, -1.0], [-1.0, -1.0, -1.0]];
}

/// l = dot(rgb, LUM).
#[inline]
pub fn grey(c: [f32; 4]) -> f32 {
    c[0] * LUM[0] + c[1] * LUM[1] + c[2] * LUM[2]
}

/// The book's generator weights c_x / Σ for x = 0..=radius (15.6): c_x = exp(−x²/(2s²)),
/// Σ = c_0 + 2·Σ_{x≥1} c_x, so the 2·radius + 1 taps sum to 1.
pub fn gaussian_weights(radius: i32, sigma: f32) -> Vec<f32> {
    let c: Vec<f32> = (0..=radius)
        .map(|x| (-((x * x) as f32) / (2.0 * sigma * sigma)).exp())
        .collect();
    let sum = c[0] + 2.0 * c[1..].iter().sum::<f32>();
    c.iter().map(|v| v / sum).collect()
}

/// 15.3's rgbToHsv as the shader has it: (h/6, s, v), the hue **not** wrapped (reds just
/// below 0 stay negative), a channel within `eps` of the max counts as the max (the book's
/// test, with the filter's EPS), s = h = 0 when max ≤ 0.001. Unlike `color::rgb_to_hsv`
/// (degrees, wrapped, clamped input). A grey (delta = 0) gets h = 0 where the book divides 0
/// by 0; its saturation is 0 either way.
pub fn book_rgb_to_hsv(c: [f32; 3], eps: f32) -> [f32; 3] {
    let mn = c[0].min(c[1]).min(c[2]);
    let mx = c[0].max(c[1]).max(c[2]);
    let delta = mx - mn;
    if mx <= 0.001 {
        return [0.0, 0.0, mx];
    }
    let s = delta / mx;
    let h = if delta == 0.0 {
        0.0
    } else if (c[0] - mx).abs() < eps {
        (c[1] - c[2]) / delta
    } else if (c[1] - mx).abs() < eps {
        2.0 + (c[2] - c[0]) / delta
    } else {
        4.0 + (c[0] - c[1]) / delta
    };
    [h / 6.0, s, mx]
}

/// 15.3's hsvToRgb: grey below s = 0.001; sector i = ⌊6h⌋, 0..5, anything else (a negative
/// hue, or 6) the last sector's (v, p, q).
pub fn book_hsv_to_rgb(hsv: [f32; 3]) -> [f32; 3] {
    let [h, s, v] = hsv;
    if s < 0.001 {
        return [v, v, v];
    }
    let h = h * 6.0;
    let fi = h.floor();
    let f = h - fi;
    let p = v * (1.0 - s);
    let q = v * (1.0 - s * f);
    let t = v * (1.0 - s * (1.0 - f));
    match fi as i32 {
        0 => [v, t, p],
        1 => [q, v, p],
        2 => [p, v, t],
        3 => [p, q, v],
        4 => [t, p, v],
        _ => [v, p, q],
    }
}

/// 15.3's selective filter on one colour: saturation × c1 for hues within eps of 0, 1/6 or 1,
/// × c2 elsewhere (not clamped: the book's s·c1 may pass 1).
pub fn selective_saturation(c: [f32; 3], eps: f32, c1: f32, c2: f32) -> [f32; 3] {
    let mut hsv = book_rgb_to_hsv(c, eps);
    let h = hsv[0];
    if h.abs() < eps || (h - 1.0 / 6.0).abs() < eps || (h - 1.0).abs() < eps {
        hsv[1] *= c1;
    } else {
        hsv[1] *= c2;
    }
    book_hsv_to_rgb(hsv)
}

/// The scratch and blip maps of the old-film filter (15.7), `FILM_MAP`² each, values in
/// (0, 1]: vertical scratches (thin dark lines with a soft profile, each over part of the
/// height) and round dark blips, from a fixed seed, so every run and every path sees the same.
pub struct FilmMaps {
    pub scratch: Vec<f32>,
    pub blip: Vec<f32>,
}

impl FilmMaps {
    pub fn new() -> FilmMaps {
        let m = FILM_MAP as usize;
        let mut seed = 0x15_07_f1_1du64;
        let mut rnd = move || {
            // SplitMix64: deterministic across platforms.
            seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = seed;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut scratch = vec![1.0f32; m * m];
        for _ in 0..7 {
            let (cx, y0, len, depth) = (
                rnd() * m as f32,
                rnd(),
                0.3 + 0.7 * rnd(),
                0.5 + 0.4 * rnd(),
            );
            for y in 0..m {
                // Fraction of the way along the scratch, wrapping vertically.
                let along = ((y as f32 / m as f32) - y0).rem_euclid(1.0);
                if along > len {
                    continue;
                }
                for x in 0..m {
                    let d = x as f32 - cx;
                    let v = 1.0 - depth * (-(d * d) / 0.8).exp();
                    let s = &mut scratch[y * m + x];
                    *s = s.min(v);
                }
            }
        }
        let mut blip = vec![1.0f32; m * m];
        for _ in 0..5 {
            let (cx, cy, r) = (rnd() * m as f32, rnd() * m as f32, 1.5 + 3.0 * rnd());
            for y in 0..m {
                for x in 0..m {
                    // Distances on the torus: the map repeats.
                    let dx = (x as f32 - cx).abs().min(m as f32 - (x as f32 - cx).abs());
                    let dy = (y as f32 - cy).abs().min(m as f32 - (y as f32 - cy).abs());
                    let v = 1.0 - 0.85 * (-(dx * dx + dy * dy) / (r * r)).exp();
                    let b = &mut blip[y * m + x];
                    *b = b.min(v);
                }
            }
        }
        FilmMaps { scratch, blip }
    }

    /// The map texel for pixel (x, y) of a w×h picture plus a whole-texel offset: the pixel's
    /// normalised position in map texels, integer arithmetic (the shaders' own), wrapped.
    #[inline]
    pub fn texel(x: i32, y: i32, w: i32, h: i32, off: [f32; 2]) -> usize {
        let m = FILM_MAP;
        let tx = ((x * m) / w + off[0] as i32).rem_euclid(m);
        let ty = ((y * m) / h + off[1] as i32).rem_euclid(m);
        (ty * m + tx) as usize
    }
}

impl Default for FilmMaps {
    fn default() -> Self {
        FilmMaps::new()
    }
}

/// Correlation of the grey image with a 3×3 kernel at (x, y).
#[inline]
fn grey3(src: &FloatImage, x: i64, y: i64, k: &[[f32; 3]; 3]) -> f32 {
    let mut v = 0.0;
    for (r, row) in k.iter().enumerate() {
        for (c, w) in row.iter().enumerate() {
            if *w != 0.0 {
                v += w * grey(src.at(x + c as i64 - 1, y + r as i64 - 1));
            }
        }
    }
    v
}

fn with_alpha(v: f32, a: f32) -> [f32; 4] {
    [v, v, v, a]
}

/// One stage on the CPU: the same taps, weights and order as common/filter.glsl.
pub fn cpu_stage(stage: &Stage, src: &FloatImage, maps: &FilmMaps) -> Result<FloatImage> {
    let (w, h) = (src.width as usize, src.height as usize);
    let p = &stage.push;
    let mut out = vec![[0.0f32; 4]; w * h];
    let weights = match stage.op {
        op::GAUSS_1D | op::GAUSS_2D => gaussian_weights(p.m[0], p.a[0]),
        _ => Vec::new(),
    };
    out.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        for (x, o) in row.iter_mut().enumerate() {
            *o = pixel(stage.op, p, src, x as i64, y as i64, &weights, maps);
        }
    });
    FloatImage::from_pixels(src.width, src.height, out)
}

fn pixel(
    op: u32,
    p: &FilterPush,
    src: &FloatImage,
    x: i64,
    y: i64,
    weights: &[f32],
    maps: &FilmMaps,
) -> [f32; 4] {
    use kernels::*;
    let c = src.at(x, y);
    match op {
        op::SEPIA => {
            let l = grey(c);
            [SEPIA[0] * l, SEPIA[1] * l, SEPIA[2] * l, c[3]]
        }
        op::SELECTIVE => {
            let r = selective_saturation([c[0], c[1], c[2]], p.a[0], p.a[1], p.a[2]);
            [r[0], r[1], r[2], c[3]]
        }
        op::EDGE => {
            let (kx, ky) = match p.m[0] {
                0 => (&CENTRAL_X, &CENTRAL_Y),
                1 => (&PREWITT_X, &PREWITT_Y),
                _ => (&SOBEL_X, &SOBEL_Y),
            };
            let gx = grey3(src, x, y, kx);
            let gy = grey3(src, x, y, ky);
            let v = match p.m[1] {
                1 => gx,
                2 => gy,
                3 => gx.abs(),
                4 => gy.abs(),
                _ => (gx * gx + gy * gy).sqrt(),
            };
            with_alpha(v, c[3])
        }
        op::LAPLACIAN => {
            let k = if p.m[0] == 8 {
                &LAPLACIAN_8
            } else {
                &LAPLACIAN_4
            };
            let v = grey3(src, x, y, k);
            let v = match p.m[1] {
                0 => v,
                2 => v + 0.5,
                _ => v.abs(),
            };
            with_alpha(v, c[3])
        }
        op::EMBOSS => {
            // The book's three non-zero taps of E (15.12), plus the 0.5 grey bias.
            let v = 2.0 * grey(src.at(x - 1, y - 1)) - grey(c) - grey(src.at(x + 1, y + 1));
            with_alpha(v + 0.5, c[3])
        }
        op::BOX => {
            let r = i64::from(p.m[0]);
            let mut s = [0.0f32; 4];
            for j in -r..=r {
                for i in -r..=r {
                    add(&mut s, src.at(x + i, y + j), 1.0);
                }
            }
            let n = ((2 * r + 1) * (2 * r + 1)) as f32;
            s.map(|v| v / n)
        }
        op::GAUSS_1D => {
            let (dx, dy) = (i64::from(p.dir[0]), i64::from(p.dir[1]));
            let mut s = [0.0f32; 4];
            add(&mut s, c, weights[0]);
            for (k, w) in weights.iter().enumerate().skip(1) {
                let k = k as i64;
                let pair = sum4(
                    src.at(x + k * dx, y + k * dy),
                    src.at(x - k * dx, y - k * dy),
                );
                add(&mut s, pair, *w);
            }
            s
        }
        op::GAUSS_2D => {
            let r = i64::from(p.m[0]);
            let mut s = [0.0f32; 4];
            for j in -r..=r {
                for i in -r..=r {
                    let wt =
                        weights[i.unsigned_abs() as usize] * weights[j.unsigned_abs() as usize];
                    add(&mut s, src.at(x + i, y + j), wt);
                }
            }
            s
        }
        op::OLD_FILM => {
            let clr = src.at(x + i64::from(p.m[0]), y + i64::from(p.m[1]));
            let (xi, yi, wi, hi) = (x as i32, y as i32, p.size[0], p.size[1]);
            let scratch = maps.scratch[FilmMaps::texel(xi, yi, wi, hi, [p.b[2], p.b[3]])];
            let blip = maps.blip[FilmMaps::texel(xi, yi, wi, hi, [p.b[0], p.b[1]])];
            with_alpha(grey(clr) * p.a[0] * scratch * blip, c[3])
        }
        op::SHARPEN => {
            let mut s = [0.0f32; 4];
            for (r, row) in SHARPEN.iter().enumerate() {
                for (k, w) in row.iter().enumerate() {
                    add(&mut s, src.at(x + k as i64 - 1, y + r as i64 - 1), *w);
                }
            }
            s
        }
        op::BILATERAL => {
            let r = i64::from(p.m[0]);
            let (mut s, mut ws) = ([0.0f32; 4], 0.0f32);
            for j in -r..=r {
                for i in -r..=r {
                    let ci = src.at(x + i, y + j);
                    let wt = bilateral_weight(p, (i * i + j * j) as f32, c, ci);
                    add(&mut s, ci, wt);
                    ws += wt;
                }
            }
            s.map(|v| v / ws)
        }
        op::BILATERAL_BOOK => {
            // The book's taps (0, i), i = 0..3, with its texture y pointing up: the rows above.
            let (mut s, mut ws) = ([0.0f32; 4], 0.0f32);
            for i in 0..4i64 {
                let ci = src.at(x, y - i);
                let wt = bilateral_weight(p, (i * i) as f32, c, ci);
                add(&mut s, ci, wt);
                ws += wt;
            }
            s.map(|v| v / ws)
        }
        _ => c,
    }
}

/// exp(−k1·d² − k2·|c_i.rgb − c_0.rgb|²) (15.20).
#[inline]
fn bilateral_weight(p: &FilterPush, d2: f32, c0: [f32; 4], ci: [f32; 4]) -> f32 {
    let (dr, dg, db) = (ci[0] - c0[0], ci[1] - c0[1], ci[2] - c0[2]);
    (-p.a[0] * d2 - p.a[1] * (dr * dr + dg * dg + db * db)).exp()
}

#[inline]
fn add(s: &mut [f32; 4], c: [f32; 4], w: f32) {
    for k in 0..4 {
        s[k] += w * c[k];
    }
}

#[inline]
fn sum4(a: [f32; 4], b: [f32; 4]) -> [f32; 4] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
}

/// A chain of filters on the CPU (the reference `ashlar filter` and the tests compare with);
/// `time` as for [`Filter::stages`].
pub fn cpu_chain(filters: &[Filter], src: &FloatImage, time: f32) -> Result<FloatImage> {
    let maps = FilmMaps::new();
    let mut img = src.clone();
    for f in filters {
        for s in f.stages(src.width, src.height, time) {
            img = cpu_stage(&s, &img, &maps)?;
        }
    }
    Ok(img)
}

#[cfg(test)]
mod tests {
    use super::super::{parse_chain, test_picture, EdgeKernel, Filter, FloatImage, BINOMIAL_SIGMA};
    use super::*;

    fn sum(k: &[[f32; 3]; 3]) -> f32 {
        k.iter().flatten().sum()
    }

    fn run(f: Filter, img: &FloatImage) -> FloatImage {
        cpu_chain(&[f], img, 0.0).unwrap()
    }

    fn ramp(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> FloatImage {
        let px = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let v = f(x, y);
                [v, v, v, 1.0]
            })
            .collect();
        FloatImage::from_pixels(w, h, px).unwrap()
    }

    #[test]
    fn the_generators_weights_for_k7_s3_are_the_books_table() {
        let w = gaussian_weights(7, 3.0);
        let table = [
            0.134598, 0.127325, 0.107778, 0.081638, 0.055335, 0.033562, 0.018216, 0.008847,
        ];
        for (a, b) in w.iter().zip(table) {
            assert!((a - b).abs() < 5e-7, "{a} vs {b}");
        }
        let total = w[0] + 2.0 * w[1..].iter().sum::<f32>();
        assert!((total - 1.0).abs() < 1e-6);
    }

    #[test]
    fn radius_1_at_the_binomial_sigma_is_the_books_3x3_gaussian() {
        // (15.14): (1/16)[1 2 1; 2 4 2; 1 2 1] = outer product of (1 2 1)/4.
        let w = gaussian_weights(1, BINOMIAL_SIGMA);
        assert!(
            (w[0] - 0.5).abs() < 1e-6 && (w[1] - 0.25).abs() < 1e-6,
            "{w:?}"
        );
        let img = test_picture(23, 17).unwrap();
        let g = run(
            Filter::Gaussian {
                radius: 1,
                sigma: BINOMIAL_SIGMA,
                separable: false,
            },
            &img,
        );
        let k = [[1.0, 2.0, 1.0], [2.0, 4.0, 2.0], [1.0, 2.0, 1.0]];
        for y in 0..17i64 {
            for x in 0..23i64 {
                let mut want = 0.0;
                for (r, row) in k.iter().enumerate() {
                    for (c, kv) in row.iter().enumerate() {
                        want += kv / 16.0 * img.at(x + c as i64 - 1, y + r as i64 - 1)[1];
                    }
                }
                assert!((g.at(x, y)[1] - want).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn separable_gaussian_equals_the_direct_2d_kernel() {
        let img = test_picture(40, 30).unwrap();
        for (radius, sigma) in [(7, 3.0), (3, 1.2), (12, 5.0)] {
            let a = run(
                Filter::Gaussian {
                    radius,
                    sigma,
                    separable: true,
                },
                &img,
            );
            let b = run(
                Filter::Gaussian {
                    radius,
                    sigma,
                    separable: false,
                },
                &img,
            );
            let worst = a
                .pixels
                .iter()
                .zip(&b.pixels)
                .flat_map(|(p, q)| (0..4).map(move |k| (p[k] - q[k]).abs()))
                .fold(0.0f32, f32::max);
            assert!(worst < 1e-5, "radius {radius}: {worst}");
        }
    }

    #[test]
    fn each_kernel_sums_as_the_book_states() {
        use kernels::*;
        // Derivatives and Laplacians sum to 0 (a flat image gives 0), sharpen to 1 (15.19:
        // it keeps flat regions), emboss to 0 before its 0.5 bias.
        for k in [
            PREWITT_X,
            PREWITT_Y,
            SOBEL_X,
            SOBEL_Y,
            CENTRAL_X,
            CENTRAL_Y,
            LAPLACIAN_4,
            LAPLACIAN_8,
            EMBOSS,
        ] {
            assert_eq!(sum(&k), 0.0);
        }
        assert_eq!(sum(&SHARPEN), 1.0);
        let flat = FloatImage::new(9, 7, [0.4, 0.4, 0.4, 1.0]).unwrap();
        for f in [
            Filter::Box { radius: 1 },
            Filter::Box { radius: 3 },
            Filter::Sharpen,
            Filter::Gaussian {
                radius: 7,
                sigma: 3.0,
                separable: true,
            },
            Filter::Bilateral {
                radius: 3,
                k1: 0.125,
                k2: 50.0,
            },
        ] {
            for p in run(f, &flat).pixels {
                assert!(
                    (p[0] - 0.4).abs() < 1e-6 && (p[3] - 1.0).abs() < 1e-6,
                    "{f:?}"
                );
            }
        }
        let e = run(Filter::Emboss, &flat);
        assert!(e.pixels.iter().all(|p| (p[0] - 0.5).abs() < 1e-6));
    }

    #[test]
    fn sharpen_reads_all_nine_taps_the_books_erratum_fixed() {
        // One bright pixel at (x+1, y+1) of the probe: the fixed kernel sees it (−1), the
        // book's shader (tap (x−1, y+1) twice, never (x+1, y+1)) would not.
        let mut img = FloatImage::new(5, 5, [0.0, 0.0, 0.0, 1.0]).unwrap();
        img.pixels[3 * 5 + 3] = [1.0, 1.0, 1.0, 1.0];
        let s = run(Filter::Sharpen, &img);
        assert_eq!(s.at(2, 2)[0], -1.0);
        // And every neighbour position contributes −1 exactly once.
        for (dx, dy) in [
            (-1, -1),
            (0, -1),
            (1, -1),
            (-1, 0),
            (1, 0),
            (-1, 1),
            (0, 1),
            (1, 1),
        ] {
            assert_eq!(s.at(3 - dx, 3 - dy)[0], -1.0, "({dx}, {dy})");
        }
        assert_eq!(s.at(3, 3)[0], 9.0);
    }

    #[test]
    fn sobel_follows_the_books_orientation_and_converts_to_opencv() {
        // Brightness growing to the right and downward: gx > 0; the book's Sy (row above minus
        // row below) < 0, so OpenCV's Sobel(dy = 1) = −gy.
        let img = ramp(8, 8, |x, y| 0.05 * x as f32 + 0.02 * y as f32);
        let gx = run(
            Filter::Edge {
                kernel: EdgeKernel::Sobel,
                output: 1,
            },
            &img,
        );
        let gy = run(
            Filter::Edge {
                kernel: EdgeKernel::Sobel,
                output: 2,
            },
            &img,
        );
        // Interior: Sobel x of a ramp with slope a is 8a (1 + 2 + 1, times 2 pixels apart).
        assert!((gx.at(4, 4)[0] - 8.0 * 0.05).abs() < 1e-5);
        assert!((gy.at(4, 4)[0] + 8.0 * 0.02).abs() < 1e-5);
        let mag = run(
            Filter::Edge {
                kernel: EdgeKernel::Sobel,
                output: 0,
            },
            &img,
        );
        assert!((mag.at(4, 4)[0] - (0.4f32.powi(2) + 0.16f32.powi(2)).sqrt()).abs() < 1e-5);
        // Central differences: a slope of a gives 2a; Prewitt 6a.
        for (k, m) in [(EdgeKernel::Central, 2.0), (EdgeKernel::Prewitt, 6.0)] {
            let g = run(
                Filter::Edge {
                    kernel: k,
                    output: 1,
                },
                &img,
            );
            assert!((g.at(4, 4)[0] - m * 0.05).abs() < 1e-5, "{k:?}");
        }
    }

    #[test]
    fn laplacian_outputs_and_the_clamped_border() {
        // A parabola l = c x²: L1 = −(l(x−1) + l(x+1) − 2l) = −2c.
        let img = ramp(9, 5, |x, _| 0.01 * (x * x) as f32);
        let lap = |output| {
            run(
                Filter::Laplacian {
                    eight: false,
                    output,
                },
                &img,
            )
        };
        assert!((lap(0).at(4, 2)[0] + 0.02).abs() < 1e-5);
        assert!((lap(1).at(4, 2)[0] - 0.02).abs() < 1e-5);
        assert!((lap(2).at(4, 2)[0] - 0.48).abs() < 1e-5);
        // Clamp to edge: at x = 0 the left tap is the pixel itself.
        let want = -(0.01 - 0.0);
        assert!((lap(0).at(0, 2)[0] - want).abs() < 1e-6);
        // L2 of the same: three columns, so −6c.
        let l8 = run(
            Filter::Laplacian {
                eight: true,
                output: 0,
            },
            &img,
        );
        assert!((l8.at(4, 2)[0] + 0.06).abs() < 1e-5);
    }

    #[test]
    fn sepia_and_emboss_use_the_books_constants() {
        let img = FloatImage::from_pixels(1, 1, vec![[0.2, 0.5, 0.9, 0.7]]).unwrap();
        let l = 0.3 * 0.2 + 0.59 * 0.5 + 0.11 * 0.9;
        let s = run(Filter::Sepia, &img).pixels[0];
        assert!((s[0] - l).abs() < 1e-6 && (s[1] - 0.89 * l).abs() < 1e-6);
        assert!((s[2] - 0.54 * l).abs() < 1e-6 && s[3] == 0.7);
        let img = ramp(5, 5, |x, y| 0.1 * x as f32 + 0.03 * y as f32);
        let e = run(Filter::Emboss, &img);
        // 2l(x−1, y−1) − l − l(x+1, y+1) + 0.5 = 2(l − 0.13) − l − (l + 0.13) + 0.5.
        assert!((e.at(2, 2)[0] - (0.5 - 0.39)).abs() < 1e-5);
    }

    #[test]
    fn the_books_hsv_matches_the_colour_module_and_keeps_reds_negative() {
        use crate::color::{hsv_normalized_to_rgb, rgb_to_hsv};
        use glam::Vec3;
        for c in [
            [0.8, 0.3, 0.1],
            [0.2, 0.7, 0.4],
            [0.1, 0.2, 0.9],
            [0.6, 0.6, 0.2],
        ] {
            let [h, s, v] = book_rgb_to_hsv(c, 1e-6);
            let r = rgb_to_hsv(Vec3::from(c));
            assert!(
                (h.rem_euclid(1.0) * 360.0 - r.h.unwrap()).abs() < 1e-3,
                "{c:?}"
            );
            assert!((s - r.s).abs() < 1e-6 && (v - r.v).abs() < 1e-6);
            let back = book_hsv_to_rgb([h, s, v]);
            let want = hsv_normalized_to_rgb(h, s, v);
            for k in 0..3 {
                assert!((back[k] - want[k]).abs() < 1e-5 && (back[k] - c[k]).abs() < 1e-5);
            }
        }
        // A red with b > g: hue just below 0, not wrapped; still within the red window.
        let [h, ..] = book_rgb_to_hsv([0.9, 0.1, 0.15], 0.05);
        assert!(h < 0.0 && h > -0.05);
        let out = selective_saturation([0.9, 0.1, 0.15], 0.05, 1.2, 0.2);
        assert!(out[0] - out[1] > 0.8 - 1e-3, "boosted: {out:?}");
        // A green is desaturated by c2: s = 0.2·s.
        let g = selective_saturation([0.2, 0.8, 0.2], 0.05, 1.2, 0.2);
        let [_, s, v] = book_rgb_to_hsv(g, 1e-6);
        assert!(
            (s - 0.2 * 0.75).abs() < 1e-5 && (v - 0.8).abs() < 1e-6,
            "{g:?}"
        );
    }

    #[test]
    fn the_book_bilateral_reads_the_rows_above_and_edges_survive() {
        // A step: rows 0..4 dark, 4.. bright; the one-sided filter at row 4 sees rows 1..4.
        let img = ramp(3, 8, |_, y| if y < 4 { 0.1 } else { 0.9 });
        let b = run(Filter::BilateralBook { k1: 0.0, k2: 0.0 }, &img);
        // k = 0: a plain mean of rows 4, 3, 2, 1.
        assert!((b.at(1, 4)[0] - (0.9 + 3.0 * 0.1) / 4.0).abs() < 1e-6);
        assert!((b.at(1, 7)[0] - 0.9).abs() < 1e-6);
        // A strong colour term keeps the step.
        let b = run(
            Filter::Bilateral {
                radius: 3,
                k1: 0.125,
                k2: 500.0,
            },
            &img,
        );
        assert!((b.at(1, 4)[0] - 0.9).abs() < 1e-3 && (b.at(1, 3)[0] - 0.1).abs() < 1e-3);
    }

    #[test]
    fn chains_parse_scoped_and_shared_parameters() {
        let s = |k: &str, v: &str| (k.to_string(), v.to_string());
        let c = parse_chain(
            "gaussian,box",
            &[s("radius", "2"), s("gaussian.sigma", "1.5")],
        )
        .unwrap();
        assert_eq!(
            c,
            vec![
                Filter::Gaussian {
                    radius: 2,
                    sigma: 1.5,
                    separable: true
                },
                Filter::Box { radius: 2 }
            ]
        );
        for (chain, sets) in [
            ("sobel,nope", vec![]),
            ("sobel,,box", vec![]),
            ("sobel", vec![s("radius", "2")]),
            ("box", vec![s("radius", "999")]),
            ("box", vec![s("sobel.output", "x")]),
        ] {
            let e = parse_chain(chain, &sets).unwrap_err().to_string();
            assert!(!e.is_empty());
        }
    }

    #[test]
    fn film_maps_and_the_test_picture_are_deterministic() {
        let (a, b) = (FilmMaps::new(), FilmMaps::new());
        assert_eq!(a.scratch, b.scratch);
        assert!(a
            .scratch
            .iter()
            .chain(&a.blip)
            .all(|v| *v > 0.0 && *v <= 1.0));
        assert!(a.scratch.iter().any(|v| *v < 0.6) && a.blip.iter().any(|v| *v < 0.3));
        assert_eq!(test_picture(31, 17).unwrap(), test_picture(31, 17).unwrap());
        // Old film at t = 0: no shudder, brightness 0.7..1, a grey picture.
        let img = test_picture(16, 16).unwrap();
        let f = cpu_chain(&[Filter::OldFilm { time: 0.0 }], &img, 0.0).unwrap();
        assert!(f.pixels.iter().all(|p| p[0] == p[1] && p[1] == p[2]));
    }
}

#[cfg(test)]
mod aliasing {
    use super::super::{alias_frequency, zone_plate};

    #[test]
    fn sin_pi_x_sampled_at_three_halves_is_sin_minus_pi_x_over_3() {
        let a = alias_frequency(0.5, 1.5);
        assert!((a + 1.0 / 6.0).abs() < 1e-12, "{a}");
        for i in 0..40 {
            let x = 1.5 * f64::from(i);
            let s = (std::f64::consts::PI * x).sin();
            let r = (2.0 * std::f64::consts::PI * a * x).sin();
            assert!((s - r).abs() < 1e-9, "sample {i}: {s} vs {r}");
            assert!((r - (-std::f64::consts::PI * x / 3.0).sin()).abs() < 1e-9);
        }
        // Below the Nyquist step 1/(2·0.5) = 1 the frequency survives; at or above it, not.
        assert_eq!(alias_frequency(0.5, 0.25), 0.5);
        assert_eq!(alias_frequency(0.5, 0.999), 0.5);
        assert!(alias_frequency(0.5, 1.2).abs() < 0.5);
    }

    #[test]
    fn the_zone_plate_reaches_the_texture_nyquist_limit() {
        let n = 64;
        let z = zone_plate(n);
        assert_eq!(z.len(), (n * n * 4) as usize);
        // Centre bright; along the middle row the period shrinks towards the edge: sign changes
        // of (v − 128) are rarer near the centre than near the edge.
        let row: Vec<i32> = (0..n)
            .map(|x| i32::from(z[((n / 2 * n + x) * 4) as usize]) - 128)
            .collect();
        let flips = |r: &[i32]| r.windows(2).filter(|w| (w[0] > 0) != (w[1] > 0)).count();
        let (inner, outer) = (flips(&row[24..40]), flips(&row[0..16]));
        assert!(z[((n / 2 * n + n / 2) * 4) as usize] > 240);
        assert!(outer > 2 * inner.max(1), "inner {inner}, outer {outer}");
    }
}
