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

/// The 3D texture of 9.10 (the book loads one from a file): a `size`³ RGBA8 volume of
/// periodic 3D value-noise fBm (3 octaves, 4 lattice cells across the base octave), one
/// independent field per colour channel, alpha 255; slices follow each other in z. Periodic in
/// every axis, so `REPEAT` addressing tiles it without seams. Same arguments, same bytes.
pub fn noise_volume(size: u32, seed: u32) -> Vec<u8> {
    const CELLS: u32 = 4;
    let mut out = Vec::with_capacity((size as usize).pow(3) * 4);
    for z in 0..size {
        for y in 0..size {
            for x in 0..size {
                let p = [x, y, z].map(|c| (c as f32 + 0.5) / size as f32 * CELLS as f32);
                for channel in 0..3u32 {
                    let v = fbm3(
                        p,
                        CELLS,
                        seed.wrapping_add(channel.wrapping_mul(0x2545_F491)),
                    );
                    // Stretch the fBm's narrow spread (about 0.2..0.8) over the range.
                    let c = ((v - 0.5) * 1.8 + 0.5).clamp(0.0, 1.0);
                    out.push((c * 255.0).round() as u8);
                }
                out.push(255);
            }
        }
    }
    out
}

/// Periodic 3D value noise in [0, 1] (period `period` lattice cells on every axis).
fn value_noise3(p: [f32; 3], period: u32, seed: u32) -> f32 {
    let f = p.map(f32::floor);
    let i = f.map(|v| v as i64);
    let t = [0, 1, 2].map(|k| quintic(p[k] - f[k]));
    let per = i64::from(period);
    let v = |dx: i64, dy: i64, dz: i64| {
        let w = [i[0] + dx, i[1] + dy, i[2] + dz].map(|c| c.rem_euclid(per) as u32);
        let id = w[0].wrapping_mul(0x8DA6_B343)
            ^ w[1].wrapping_mul(0xD816_3841)
            ^ w[2].wrapping_mul(0xCB1A_B31F);
        unit(hash(id, seed))
    };
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let plane = |dz: i64| {
        lerp(
            lerp(v(0, 0, dz), v(1, 0, dz), t[0]),
            lerp(v(0, 1, dz), v(1, 1, dz), t[0]),
            t[1],
        )
    };
    lerp(plane(0), plane(1), t[2])
}

fn fbm3(p: [f32; 3], period: u32, seed: u32) -> f32 {
    let (mut sum, mut norm, mut amp, mut freq) = (0.0, 0.0, 1.0, 1u32);
    for o in 0..3u32 {
        let q = p.map(|c| c * freq as f32);
        sum += amp
            * value_noise3(
                q,
                period * freq,
                seed.wrapping_add(o.wrapping_mul(0x68E3_1DA4)),
            );
        norm += amp;
        amp *= 0.5;
        freq *= 2;
    }
    sum / norm
}

/// The direction through point (s, t) ∈ [0, 1]² of cube face `face` (Vulkan's order +X, −X,
/// +Y, −Y, +Z, −Z), by the cube-map table of the Vulkan specification (as OpenGL's): face +X
/// has s along −z and t along −y, and so on. Not normalized.
pub fn cube_face_direction(face: u32, s: f32, t: f32) -> [f32; 3] {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    match face {
        0 => [1.0, -tc, -sc],
        1 => [-1.0, -tc, sc],
        2 => [sc, 1.0, tc],
        3 => [sc, -1.0, -tc],
        4 => [sc, -tc, 1.0],
        _ => [-sc, -tc, -1.0],
    }
}

/// The environment of 9.10's cube-map examples (the book loads a .dds), z up, linear RGB: a
/// sky from a pale horizon to a blue zenith with a sun towards (1, 0.5, 0.6), and below the
/// horizon a checkered ground plane z = −1 of unit squares fading into haze with distance, so
/// a reflection shows which way it looks.
pub fn environment(dir: [f32; 3]) -> [f32; 3] {
    let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2])
        .sqrt()
        .max(1e-20);
    let d = dir.map(|c| c / len);
    let horizon = [0.75, 0.8, 0.85];
    let mix = |a: [f32; 3], b: [f32; 3], t: f32| [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t);
    if d[2] >= 0.0 {
        let sky = mix(horizon, [0.1, 0.25, 0.7], d[2].sqrt());
        let sun = normalize([1.0, 0.5, 0.6]);
        let c = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
        let glow = smoothstep(0.990, 0.998, c);
        mix(sky, [1.0, 0.95, 0.8], glow)
    } else {
        let k = -1.0 / d[2];
        let (x, y) = (d[0] * k, d[1] * k);
        let dark = (x.floor() as i64 + y.floor() as i64).rem_euclid(2) == 0;
        let ground = if dark {
            [0.25, 0.15, 0.08]
        } else {
            [0.6, 0.5, 0.35]
        };
        mix(ground, horizon, (1.0 - (-0.08 * k).exp()).clamp(0.0, 1.0))
    }
}

/// The six `size`×`size` faces of [`environment`] as sRGB RGBA8, each texel the environment in
/// the direction of its centre, faces in Vulkan's layer order (for a `CUBE_COMPATIBLE` image).
pub fn environment_cube(size: u32) -> Vec<u8> {
    let mut out = Vec::with_capacity((size * size * 6 * 4) as usize);
    for face in 0..6 {
        for y in 0..size {
            for x in 0..size {
                let (s, t) = (
                    (x as f32 + 0.5) / size as f32,
                    (y as f32 + 0.5) / size as f32,
                );
                let c = environment(cube_face_direction(face, s, t));
                out.extend(c.map(encode_srgb));
                out.push(255);
            }
        }
    }
    out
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
    fn cube_faces_point_along_their_axes() {
        // Each face's centre is its axis.
        let axes = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        for (f, a) in axes.iter().enumerate() {
            assert_eq!(cube_face_direction(f as u32, 0.5, 0.5), *a);
        }
        // +X at (s, t) = (1, 1): sc = tc = 1, so (1, −1, −1).
        assert_eq!(cube_face_direction(0, 1.0, 1.0), [1.0, -1.0, -1.0]);
        // The environment: sky above, ground below, the sun brightest towards the sun.
        let up = environment([0.0, 0.0, 1.0]);
        assert!(up[2] > up[0]);
        let sun = environment([1.0, 0.5, 0.6]);
        assert!(sun.iter().all(|&c| c > 0.79));
        let down = environment([0.0, 0.0, -1.0]);
        assert!(down[2] < 0.4);
    }

    #[test]
    fn the_noise_volume_tiles_and_varies() {
        let n = 16u32;
        let v = noise_volume(n, 3);
        assert_eq!(v.len(), (n * n * n * 4) as usize);
        assert_eq!(v, noise_volume(n, 3));
        let at =
            |x: u32, y: u32, z: u32, c: usize| v[(((z * n + y) * n + x) * 4) as usize + c] as i32;
        // Wrapping from the last texel to the first is a step like any other.
        let step = |a: (u32, u32, u32), b: (u32, u32, u32)| {
            (0..3)
                .map(|c| (at(a.0, a.1, a.2, c) - at(b.0, b.1, b.2, c)).abs())
                .max()
                .unwrap()
        };
        let (mut inner, mut wrap) = (0, 0);
        for y in 0..n {
            for z in 0..n {
                inner = inner.max(step((n - 2, y, z), (n - 3, y, z)));
                wrap = wrap.max(step((n - 1, y, z), (0, y, z)));
            }
        }
        assert!(wrap <= inner + 24, "seam {wrap} vs inner steps {inner}");
        // The three channels are different fields, and each spans a good part of the range.
        assert!((0..(n * n * n) as usize).any(|i| v[i * 4] != v[i * 4 + 1]));
        for c in 0..3 {
            let (lo, hi) = (0..(n * n * n) as usize)
                .map(|i| v[i * 4 + c])
                .fold((255, 0), |(l, h), x| (l.min(x), h.max(x)));
            assert!(hi - lo > 120, "channel {c} spans {lo}..{hi}");
        }
    }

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
