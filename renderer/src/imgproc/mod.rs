//! Chapter 15, GPU image processing: the filters' CPU reference (f32, the conventions the
//! fragment passes and the compute twins in `techniques::ch15` follow exactly), the filters'
//! names and parameters (shared by the `filter-<name>` techniques and `ashlar filter`), and
//! the book's constants.
//!
//! Conventions (the same on the CPU, in the fragment pass and in the compute twin):
//! - Images are RGBA f32, row 0 at the top (file order; Vulkan's framebuffer origin). 8-bit
//!   files are read as `byte / 255` — the stored (sRGB-encoded) values, as the book's GL
//!   textures hold them — and written as `round(clamp(v, 0, 1) · 255)`; EXR values as they are.
//! - Borders: clamp to edge (a replicated border, OpenCV's `BORDER_REPLICATE`) for every tap.
//! - 3×3 kernels are written as the book prints them, top row first, and applied by
//!   **correlation** (no flip, like OpenCV's `filter2D`): `out(x, y) = Σ K[r][c]·l(x + c − 1,
//!   y + r − 1)`, y growing downward. So the book's Sobel `Sy = [1 2 1; 0 0 0; −1 −2 −1]` is
//!   "row above minus row below": OpenCV's `Sobel(dy = 1)` is `−sobel y` here, `Sobel(dx = 1)`
//!   is `sobel x`.
//! - Grey `l = 0.3 r + 0.59 g + 0.11 b` (the book's weights, not Rec. 601's 0.299/0.587/0.114).
//! - Alpha: the book's shaders leave alpha as a by-product (sepia writes `l` there, the
//!   Laplacian its signed value); here every filter that outputs a grey or a colour transform
//!   keeps the input's alpha, and the convolutions (blurs, sharpen, bilateral) filter all four
//!   channels as the book's vec4 taps do, so an opaque picture stays opaque.
mod filters;
mod spec;

pub use filters::*;
pub use spec::*;

use crate::error::{Error, Result};

/// Largest picture the filters accept on either side (the CLI tiles above the device's image
/// limit, up to this).
pub const MAX_SIDE: u32 = 65536;
/// Largest picture in pixels (1 GiB of RGBA f32 a copy).
pub const MAX_PIXELS: u64 = 1 << 26;

/// An RGBA f32 picture, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct FloatImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 4]>,
}

impl FloatImage {
    /// A `width`×`height` picture of `fill`; errors on a zero or too large size.
    pub fn new(width: u32, height: u32, fill: [f32; 4]) -> Result<FloatImage> {
        check_size(width, height)?;
        Ok(FloatImage {
            width,
            height,
            pixels: vec![fill; width as usize * height as usize],
        })
    }

    /// From row-major pixels (`pixels.len() == width · height`).
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<[f32; 4]>) -> Result<FloatImage> {
        check_size(width, height)?;
        if pixels.len() != width as usize * height as usize {
            return Err(Error::Size(format!(
                "{} pixels for a {width}x{height} picture",
                pixels.len()
            )));
        }
        Ok(FloatImage {
            width,
            height,
            pixels,
        })
    }

    /// From the `image` crate's float RGBA.
    pub fn from_rgba32f(img: image::Rgba32FImage) -> Result<FloatImage> {
        let (w, h) = img.dimensions();
        let px = img
            .into_raw()
            .chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect();
        FloatImage::from_pixels(w, h, px)
    }

    /// As the `image` crate's float RGBA.
    pub fn to_rgba32f(&self) -> Result<image::Rgba32FImage> {
        let flat: Vec<f32> = self.pixels.iter().flatten().copied().collect();
        image::Rgba32FImage::from_raw(self.width, self.height, flat).ok_or_else(|| {
            Error::Size(format!(
                "{}x{}: inconsistent picture",
                self.width, self.height
            ))
        })
    }

    /// 8-bit RGBA: `round(clamp(v, 0, 1) · 255)` (NaN as 0).
    pub fn to_rgba8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|p| p.map(to_u8))
            .collect::<Vec<u8>>()
    }

    /// The pixel at (x, y) with the border clamped to the edge.
    #[inline]
    pub fn at(&self, x: i64, y: i64) -> [f32; 4] {
        let x = x.clamp(0, i64::from(self.width) - 1) as usize;
        let y = y.clamp(0, i64::from(self.height) - 1) as usize;
        self.pixels[y * self.width as usize + x]
    }

    /// The sub-picture `[x0, x0 + w) × [y0, y0 + h)` (clamped to the edge outside).
    pub fn crop(&self, x0: i64, y0: i64, w: u32, h: u32) -> Result<FloatImage> {
        let mut px = Vec::with_capacity(w as usize * h as usize);
        for y in 0..i64::from(h) {
            for x in 0..i64::from(w) {
                px.push(self.at(x0 + x, y0 + y));
            }
        }
        FloatImage::from_pixels(w, h, px)
    }

    /// Copies `src` into this picture at (x0, y0) (the part that fits).
    pub fn paste(&mut self, src: &FloatImage, x0: u32, y0: u32) {
        for y in 0..src.height.min(self.height.saturating_sub(y0)) {
            for x in 0..src.width.min(self.width.saturating_sub(x0)) {
                self.pixels[((y0 + y) * self.width + x0 + x) as usize] =
                    src.pixels[(y * src.width + x) as usize];
            }
        }
    }
}

/// `round(clamp(v, 0, 1) · 255)`, NaN as 0.
#[inline]
pub fn to_u8(v: f32) -> u8 {
    if v.is_nan() {
        return 0;
    }
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Errors on a zero-sized or too large picture.
pub fn check_size(width: u32, height: u32) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::Size(format!(
            "{width}x{height}: a picture has at least one pixel"
        )));
    }
    if width > MAX_SIDE || height > MAX_SIDE || u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(Error::Size(format!(
            "{width}x{height}: larger than ashlar filters ({MAX_SIDE} a side, {MAX_PIXELS} pixels)"
        )));
    }
    Ok(())
}

/// The built-in test picture (generated, no third-party photo), `width`×`height`: a sky
/// gradient, a red disc and a yellow square (the hues 15.3 keeps), green and blue shapes, a
/// checker and thin lines (edges at every angle for 15.4), and a band of deterministic noise
/// over a smooth ramp (what 15.9 removes). Opaque.
pub fn test_picture(width: u32, height: u32) -> Result<FloatImage> {
    check_size(width, height)?;
    let (w, h) = (width as f32, height as f32);
    let mut px = Vec::with_capacity(width as usize * height as usize);
    for y in 0..height {
        for x in 0..width {
            let (u, v) = ((x as f32 + 0.5) / w, (y as f32 + 0.5) / h);
            // Sky: light blue at the top to a pale horizon.
            let mut c = [0.45 + 0.4 * v, 0.6 + 0.3 * v, 0.9 - 0.1 * v];
            // Ground.
            if v > 0.62 {
                c = [0.32, 0.42 + 0.2 * (v - 0.62), 0.18];
            }
            // Red disc.
            let (dx, dy) = (u - 0.3, v - 0.35);
            if dx * dx + dy * dy < 0.17 * 0.17 {
                c = [0.85, 0.12, 0.1];
            }
            // Yellow square.
            if (0.56..0.8).contains(&u) && (0.18..0.42).contains(&v) {
                c = [0.95, 0.85, 0.15];
            }
            // Blue triangle.
            if v > 0.66 && v < 0.95 && (u - 0.75).abs() < (v - 0.66) * 0.6 {
                c = [0.15, 0.25, 0.8];
            }
            // Checker.
            if (0.06..0.3).contains(&u) && (0.68..0.92).contains(&v) {
                let k = ((u * 40.0) as i32 + (v * 40.0) as i32) % 2;
                c = if k == 0 { [0.95; 3] } else { [0.05; 3] };
            }
            // Thin diagonal lines.
            let line = ((u + v) * 24.0).fract();
            if (0.36..0.52).contains(&u) && v > 0.66 && line < 0.12 {
                c = [0.1, 0.1, 0.1];
            }
            // A noisy band over a grey ramp (hash noise, ±0.08).
            if (0.5..0.58).contains(&v) {
                let n = hash2(x, y) * 0.16 - 0.08;
                let g = 0.2 + 0.6 * u;
                c = [g + n, g + n, g + n];
            }
            px.push([c[0], c[1], c[2], 1.0]);
        }
    }
    FloatImage::from_pixels(width, height, px)
}

/// A deterministic value in [0, 1) for a pixel.
fn hash2(x: u32, y: u32) -> f32 {
    let mut h = x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ 0x1505;
    h ^= h >> 13;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 16;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Reads a picture file (PNG, JPEG, EXR; 8- or 16-bit, grey, grey + alpha, RGB or RGBA) as RGBA
/// f32: 8-bit as byte / 255, 16-bit as value / 65535, float as is, grey to r = g = b, no alpha
/// as 1. Bounded before decoding: the header's size against [`MAX_SIDE`]/[`MAX_PIXELS`], and
/// the decoder's allocations.
pub fn load(path: &std::path::Path) -> Result<FloatImage> {
    let bad = |why: String| Error::Parameter(format!("{}: {why}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
    let img =
        crate::texture::decode_dynamic(std::io::BufReader::new(file), MAX_SIDE).map_err(bad)?;
    check_size(img.width(), img.height()).map_err(|e| bad(e.to_string()))?;
    FloatImage::from_rgba32f(img.into_rgba32f())
}

/// Writes `img` atomically: `.exr` as float RGBA, anything else as 8-bit RGBA PNG
/// ([`FloatImage::to_rgba8`]).
pub fn save(img: &FloatImage, path: &std::path::Path) -> Result<()> {
    let pixels = if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"))
    {
        crate::vk::Pixels::Rgba32F(img.to_rgba32f()?)
    } else {
        image::RgbaImage::from_raw(img.width, img.height, img.to_rgba8())
            .map(crate::vk::Pixels::Rgba8)
            .ok_or_else(|| Error::Size(format!("{}: inconsistent picture", path.display())))?
    };
    crate::vk::readback::save(&pixels, path)
}

/// 15.1: the frequency (cycles per unit) that samples of a sine of frequency `f` taken `dx`
/// apart are indistinguishable from, in (−fs/2, fs/2] with fs = 1/dx: `f` itself when
/// `dx < 1/(2f)` (Nyquist), else its alias f − fs·round(f/fs). The book's sin(πx) (f = ½)
/// sampled at Δx = 3/2 gives −1/6: the samples lie on sin(−πx/3).
pub fn alias_frequency(f: f64, dx: f64) -> f64 {
    let fs = 1.0 / dx;
    let a = f - fs * (f / fs).round();
    // round() sends the exact half to the far side; (−fs/2, fs/2] keeps +fs/2.
    if a <= -fs / 2.0 {
        a + fs
    } else {
        a
    }
}

/// A zone plate, `n`×`n` RGBA8: 0.5 + 0.5·cos(π r²/n) with r from the centre in texels, so the
/// local frequency r/n grows to the texture's own Nyquist limit (½ cycle a texel) at its edge
/// midpoints: the classic picture for minification aliasing (15.1).
pub fn zone_plate(n: u32) -> Vec<u8> {
    let c = n as f64 / 2.0;
    let mut px = Vec::with_capacity((n * n * 4) as usize);
    for y in 0..n {
        for x in 0..n {
            let (dx, dy) = (x as f64 + 0.5 - c, y as f64 + 0.5 - c);
            let v = 0.5 + 0.5 * (std::f64::consts::PI * (dx * dx + dy * dy) / n as f64).cos();
            let b = (v * 255.0).round() as u8;
            px.extend([b, b, b, 255]);
        }
    }
    px
}
