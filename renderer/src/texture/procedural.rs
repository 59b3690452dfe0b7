//! A procedural stone-like (fieldstone) texture, so no copyrighted image is
//! needed (the book's examples use Fieldstone.dds).
//!
//! Worley (cellular) noise gives the stones: `F2 − F1` is small near cell
//! borders, which become mortar; the nearest cell's hash tints each stone.
//! Value-noise fBm warps the borders and adds surface grain. Every noise
//! lattice is periodic in whole cells, so the image tiles seamlessly.

use image::{Rgba, RgbaImage};

/// Stones across the shorter side of the image; independent of resolution.
const STONES_ACROSS: f32 = 5.0;
/// Mortar half-width and bevel width, in cell units of `F2 − F1`.
const MORTAR: f32 = 0.06;
const BEVEL: f32 = 0.35;

/// Renders a tileable fieldstone texture, sRGB-encoded, alpha 255. The same
/// arguments always give identical bytes.
pub fn fieldstone(width: u32, height: u32, seed: u32) -> RgbaImage {
    if width == 0 || height == 0 {
        return RgbaImage::new(width, height);
    }
    let short = width.min(height) as f32;
    // Whole cells per axis keep the cellular lattice periodic.
    let cells_x = ((width as f32 / short * STONES_ACROSS).round() as u32).max(2);
    let cells_y = ((height as f32 / short * STONES_ACROSS).round() as u32).max(2);
    let field = Field {
        seed,
        cells: (cells_x, cells_y),
    };

    // Pass 1: height and albedo per pixel.
    let (w, h) = (width as usize, height as usize);
    let mut heights = vec![0.0f32; w * h];
    let mut albedo = vec![[0.0f32; 3]; w * h];
    for y in 0..h {
        for x in 0..w {
            let p = (
                (x as f32 + 0.5) / width as f32 * cells_x as f32,
                (y as f32 + 0.5) / height as f32 * cells_y as f32,
            );
            let (hgt, col) = field.sample(p);
            heights[y * w + x] = hgt;
            albedo[y * w + x] = col;
        }
    }

    // Pass 2: emboss-style lighting from the wrapped height gradient, so the
    // stones look rounded and the edges still tile.
    let light = normalize([-0.5, -0.6, 0.62]);
    let relief = short / (cells_x.min(cells_y) as f32) * 0.06;
    let mut img = RgbaImage::new(width, height);
    for y in 0..h {
        for x in 0..w {
            let at = |dx: isize, dy: isize| {
                let xx = (x as isize + dx).rem_euclid(w as isize) as usize;
                let yy = (y as isize + dy).rem_euclid(h as isize) as usize;
                heights[yy * w + xx]
            };
            let gx = (at(1, 0) - at(-1, 0)) * 0.5 * relief;
            let gy = (at(0, 1) - at(0, -1)) * 0.5 * relief;
            let n = normalize([-gx, -gy, 1.0]);
            let lambert = (n[0] * light[0] + n[1] * light[1] + n[2] * light[2]).max(0.0);
            // Ambient keeps mortar readable; height darkens crevices further.
            let shade = 0.35 + 0.75 * lambert;
            let ao = 0.55 + 0.45 * heights[y * w + x].clamp(0.0, 1.0);
            let c = albedo[y * w + x];
            let px = [
                encode_srgb(c[0] * shade * ao),
                encode_srgb(c[1] * shade * ao),
                encode_srgb(c[2] * shade * ao),
                255,
            ];
            img.put_pixel(x as u32, y as u32, Rgba(px));
        }
    }
    img
}

struct Field {
    seed: u32,
    cells: (u32, u32),
}

impl Field {
    /// Height (0 mortar .. ~1 stone top) and linear albedo at `p` (cell units).
    fn sample(&self, p: (f32, f32)) -> (f32, [f32; 3]) {
        let (cx, cy) = self.cells;
        let s = self.seed;
        // Low-frequency warp makes borders wavy instead of straight Voronoi lines.
        let wf = 2;
        let wp = (p.0 * wf as f32, p.1 * wf as f32);
        let warp = (
            fbm(wp, (cx * wf, cy * wf), s ^ 0x1111, 3) - 0.5,
            fbm(wp, (cx * wf, cy * wf), s ^ 0x2222, 3) - 0.5,
        );
        let q = (p.0 + 0.45 * warp.0, p.1 + 0.45 * warp.1);
        let (f1, f2, id) = worley(q, self.cells, s);

        // Per-stone tint: mix grey and brown, vary brightness.
        let h1 = unit(hash(id, s ^ 0xA5A5));
        let h2 = unit(hash(id, s ^ 0x5A5A));
        let grey = [0.30, 0.29, 0.27];
        let brown = [0.36, 0.26, 0.17];
        let bright = 0.7 + 0.6 * h2;
        let mut stone = [0.0; 3];
        for k in 0..3 {
            stone[k] = (grey[k] + (brown[k] - grey[k]) * h1) * bright;
        }

        // Grain: fine fBm plus speckles.
        let gp = (p.0 * 8.0, p.1 * 8.0);
        let grain = fbm(gp, (cx * 8, cy * 8), s ^ 0x3333, 4) - 0.5;
        let sp = (p.0 * 40.0, p.1 * 40.0);
        let speck = value_noise(sp, (cx * 40, cy * 40), s ^ 0x4444) - 0.5;

        // Mortar width wobbles a little along the joints.
        let mortar = MORTAR * (0.7 + 0.6 * fbm(wp, (cx * wf, cy * wf), s ^ 0x6666, 2));
        let edge = f2 - f1;
        let t = ((edge - mortar) / BEVEL).clamp(0.0, 1.0);
        // Rounded profile: steep near the joint, flat on top.
        let bevel = 1.0 - (1.0 - t) * (1.0 - t);
        let is_stone = smoothstep(0.0, 0.03, edge - mortar);

        let hgt = is_stone * (0.25 + 0.75 * bevel) + 0.25 * grain + 0.05 * speck;
        let mortar_col = [0.07, 0.065, 0.06];
        let mut col = [0.0; 3];
        for k in 0..3 {
            let st = stone[k] * (1.0 + 0.8 * grain + 0.35 * speck);
            let mo = mortar_col[k] * (1.0 + 0.6 * grain);
            col[k] = (mo + (st - mo) * is_stone).max(0.0);
        }
        (hgt, col)
    }
}

/// Periodic Worley noise: distances to nearest and second-nearest feature
/// points, and the (wrapped) id of the nearest cell.
fn worley(p: (f32, f32), cells: (u32, u32), seed: u32) -> (f32, f32, u32) {
    let (ix, iy) = (p.0.floor() as i64, p.1.floor() as i64);
    let (mut f1, mut f2, mut id) = (f32::MAX, f32::MAX, 0);
    // 5×5 so the second-nearest point is never missed with strong jitter.
    for dy in -2..=2 {
        for dx in -2..=2 {
            let (gx, gy) = (ix + dx, iy + dy);
            let cell = cell_id(gx, gy, cells);
            let h = hash(cell, seed);
            let jx = 0.1 + 0.8 * unit(h);
            let jy = 0.1 + 0.8 * unit(hash(h, seed ^ 0x9E37));
            let (ddx, ddy) = (gx as f32 + jx - p.0, gy as f32 + jy - p.1);
            let d = (ddx * ddx + ddy * ddy).sqrt();
            if d < f1 {
                (f2, f1, id) = (f1, d, cell);
            } else if d < f2 {
                f2 = d;
            }
        }
    }
    (f1, f2, id)
}

/// Lattice point id, wrapped to the period so the pattern tiles.
fn cell_id(x: i64, y: i64, period: (u32, u32)) -> u32 {
    let wx = x.rem_euclid(period.0 as i64) as u32;
    let wy = y.rem_euclid(period.1 as i64) as u32;
    wx.wrapping_mul(0x8DA6_B343) ^ wy.wrapping_mul(0xD816_3841)
}

/// Periodic value noise in [0, 1].
fn value_noise(p: (f32, f32), period: (u32, u32), seed: u32) -> f32 {
    let (fx, fy) = (p.0.floor(), p.1.floor());
    let (ix, iy) = (fx as i64, fy as i64);
    let v = |dx: i64, dy: i64| unit(hash(cell_id(ix + dx, iy + dy, period), seed));
    let (tx, ty) = (quintic(p.0 - fx), quintic(p.1 - fy));
    let a = v(0, 0) + (v(1, 0) - v(0, 0)) * tx;
    let b = v(0, 1) + (v(1, 1) - v(0, 1)) * tx;
    a + (b - a) * ty
}

/// Fractal sum of periodic value noise, roughly in [0, 1].
fn fbm(p: (f32, f32), period: (u32, u32), seed: u32, octaves: u32) -> f32 {
    let (mut sum, mut norm, mut amp, mut freq) = (0.0, 0.0, 1.0, 1u32);
    for o in 0..octaves {
        let q = (p.0 * freq as f32, p.1 * freq as f32);
        let per = (period.0 * freq, period.1 * freq);
        sum += amp * value_noise(q, per, seed.wrapping_add(o.wrapping_mul(0x68E3_1DA4)));
        norm += amp;
        amp *= 0.5;
        freq *= 2;
    }
    sum / norm
}

/// Integer avalanche hash (lowbias32 style); deterministic on every platform.
fn hash(x: u32, seed: u32) -> u32 {
    let mut h = x ^ seed.wrapping_mul(0x9E37_79B9);
    h ^= h >> 16;
    h = h.wrapping_mul(0x7FEB_352D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846C_A68B);
    h ^= h >> 16;
    h
}

/// Hash to [0, 1) using the top 24 bits (exact in f32).
fn unit(h: u32) -> f32 {
    (h >> 8) as f32 / (1u32 << 24) as f32
}

fn quintic(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / len, v[1] / len, v[2] / len]
}

/// The point sprite of 9.13 (the book loads Fire.bmp): a round glow, brightest at the centre,
/// zero from the inscribed circle outwards. Red is (1 − d)^1.5 of the distance d from the
/// centre (1 at the circle), green its square and blue half its fourth power (a fire's
/// colours); linear values, for a UNORM texture whose red channel the shader uses as alpha.
pub fn fire_sprite(size: u32) -> RgbaImage {
    let mut img = RgbaImage::new(size, size);
    let half = size as f32 * 0.5;
    for (x, y, p) in img.enumerate_pixels_mut() {
        let (dx, dy) = (
            (x as f32 + 0.5 - half) / half,
            (y as f32 + 0.5 - half) / half,
        );
        let r = (1.0 - (dx * dx + dy * dy).sqrt()).max(0.0).powf(1.5);
        let q = |v: f32| (v * 255.0).round() as u8;
        *p = Rgba([q(r), q(r * r), q(0.5 * r.powi(4)), 255]);
    }
    img
}

/// Linear [0,1] to 8-bit sRGB.
fn encode_srgb(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fire_sprite_fades_from_the_centre_to_nothing_at_the_circle() {
        let img = fire_sprite(32);
        // The four centre texels are 0.5/16 from the centre: (1 − 0.044)^1.5.
        let centre = ((1.0f32 - (2.0f32).sqrt() * 0.5 / 16.0).powf(1.5) * 255.0).round() as u8;
        assert_eq!(img.get_pixel(15, 16).0[0], centre);
        // Nothing at or outside the inscribed circle.
        for (x, y, p) in img.enumerate_pixels() {
            let d = ((x as f32 - 15.5).powi(2) + (y as f32 - 15.5).powi(2)).sqrt() / 16.0;
            if d >= 1.0 {
                assert_eq!(p.0[0], 0, "({x}, {y})");
            }
        }
        // Falls off along a radius.
        let row: Vec<u8> = (16..32).map(|x| img.get_pixel(x, 16).0[0]).collect();
        assert!(row.windows(2).all(|w| w[0] >= w[1]), "{row:?}");
    }

    fn luma(img: &RgbaImage, x: u32, y: u32) -> f32 {
        let p = img.get_pixel(x, y).0;
        0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
    }

    fn column_diff(img: &RgbaImage, a: u32, b: u32) -> f32 {
        let h = img.height();
        (0..h)
            .map(|y| (luma(img, a, y) - luma(img, b, y)).abs())
            .sum::<f32>()
            / h as f32
    }

    fn row_diff(img: &RgbaImage, a: u32, b: u32) -> f32 {
        let w = img.width();
        (0..w)
            .map(|x| (luma(img, x, a) - luma(img, x, b)).abs())
            .sum::<f32>()
            / w as f32
    }

    #[test]
    fn deterministic() {
        let a = fieldstone(96, 64, 7);
        assert_eq!(a.as_raw(), fieldstone(96, 64, 7).as_raw());
        assert_ne!(a.as_raw(), fieldstone(96, 64, 8).as_raw());
        assert_eq!(a.dimensions(), (96, 64));
        assert!(a.pixels().all(|p| p.0[3] == 255));
    }

    /// Adjacent-line differences for lines 1..n, plus the wrap-around pair.
    fn line_stats(n: u32, diff: impl Fn(u32, u32) -> f32) -> (f32, f32, f32) {
        let inner: Vec<f32> = (1..n).map(|i| diff(i - 1, i)).collect();
        let mean = inner.iter().sum::<f32>() / inner.len() as f32;
        let max = inner.iter().copied().fold(0.0, f32::max);
        (diff(n - 1, 0), mean, max)
    }

    #[test]
    fn tileable() {
        for (w, h, seed) in [(128, 128, 3), (96, 160, 4), (256, 64, 5)] {
            let img = fieldstone(w, h, seed);
            let (edge_x, mean_x, max_x) = line_stats(w, |a, b| column_diff(&img, a, b));
            let (edge_y, mean_y, max_y) = line_stats(h, |a, b| row_diff(&img, a, b));
            // A seam would stand out above every interior step.
            assert!(
                edge_x <= max_x && edge_x < 3.0 * mean_x,
                "{edge_x} vs {mean_x}"
            );
            assert!(
                edge_y <= max_y && edge_y < 3.0 * mean_y,
                "{edge_y} vs {mean_y}"
            );
            // Sanity: unrelated columns/rows differ far more.
            assert!(column_diff(&img, 0, w / 2) > 1.4 * mean_x);
            assert!(row_diff(&img, 0, h / 2) > 1.4 * mean_y);
        }
    }

    #[test]
    fn has_stones_and_mortar() {
        let img = fieldstone(128, 128, 1);
        let l: Vec<f32> = img
            .enumerate_pixels()
            .map(|(x, y, _)| luma(&img, x, y))
            .collect();
        let n = l.len() as f32;
        let mean = l.iter().sum::<f32>() / n;
        let sd = (l.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / n).sqrt();
        assert!(sd > 15.0, "std dev {sd}");
        let dark = l.iter().filter(|&&v| v < 50.0).count() as f32 / n;
        let light = l.iter().filter(|&&v| v > 100.0).count() as f32 / n;
        assert!(dark > 0.03, "mortar fraction {dark}");
        assert!(light > 0.3, "stone fraction {light}");
    }

    #[test]
    fn tiny_and_empty_sizes() {
        assert_eq!(fieldstone(0, 5, 1).dimensions(), (0, 5));
        assert_eq!(fieldstone(1, 1, 1).dimensions(), (1, 1));
        assert_eq!(fieldstone(3, 200, 9).dimensions(), (3, 200));
    }
}
