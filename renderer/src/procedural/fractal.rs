//! The Mandelbrot (18.1) and Julia (18.2) iterations as the book's shaders run them:
//! z ← (x² − y² + c.x, 2xy + c.y) up to `max_iter` times, and the first 0-based iteration i
//! after whose update |z|² ≥ bound² is the escape index (colour = palette(i/max_iter));
//! points that never escape are black. Plus the usual smooth (continuous) colouring
//! ν = i + 1 − log₂(ln|z|), which the GPU techniques offer beside the book's banded one.
//!
//! Generic over f32 and f64 so a test can show where single precision loses a deep zoom: the
//! same code is the CPU reference for `precision=float` and `precision=double`.
use std::ops::{Add, Mul, Sub};

/// The book's iteration count and bound.
pub const BOOK_ITERATIONS: u32 = 100;
pub const BOOK_BOUND: f64 = 2.0;

/// f32 or f64.
pub trait Real:
    Copy + PartialOrd + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self>
{
    fn of(v: f64) -> Self;
    fn to_f64(self) -> f64;
}
impl Real for f32 {
    fn of(v: f64) -> Self {
        v as f32
    }
    fn to_f64(self) -> f64 {
        self as f64
    }
}
impl Real for f64 {
    fn of(v: f64) -> Self {
        v
    }
    fn to_f64(self) -> f64 {
        self
    }
}

/// The outcome of one orbit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Escape {
    /// The 0-based iteration after whose update |z| reached the bound; None: bounded.
    pub index: Option<u32>,
    /// |z|² at escape (or at the last iteration).
    pub modulus2: f64,
}

impl Escape {
    /// The smooth colouring value ν = i + 1 − log₂(ln|z|) (None inside); continuous across
    /// the bands for bound ≥ 2.
    pub fn smooth(&self) -> Option<f64> {
        self.index.map(|i| {
            let ln_z = 0.5 * self.modulus2.max(1.0 + 1e-12).ln();
            i as f64 + 1.0 - ln_z.max(1e-300).log2()
        })
    }
}

/// Iterates z ← z² + c from `z`.
pub fn orbit<T: Real>(mut zx: T, mut zy: T, cx: T, cy: T, max_iter: u32, bound: f64) -> Escape {
    let b2 = T::of(bound * bound);
    let two = T::of(2.0);
    let mut m2 = zx * zx + zy * zy;
    for i in 0..max_iter {
        let x = zx * zx - zy * zy + cx;
        zy = two * zx * zy + cy;
        zx = x;
        m2 = zx * zx + zy * zy;
        if m2 >= b2 {
            return Escape {
                index: Some(i),
                modulus2: m2.to_f64(),
            };
        }
    }
    Escape {
        index: None,
        modulus2: m2.to_f64(),
    }
}

/// (18.1): z₀ = 0.
pub fn mandelbrot<T: Real>(cx: T, cy: T, max_iter: u32, bound: f64) -> Escape {
    orbit(T::of(0.0), T::of(0.0), cx, cy, max_iter, bound)
}

/// (18.2): z₀ = the point, c fixed.
pub fn julia<T: Real>(zx: T, zy: T, c: (T, T), max_iter: u32, bound: f64) -> Escape {
    orbit(zx, zy, c.0, c.1, max_iter, bound)
}

/// The view of the plane a frame shows: `centre` and the height `span` of the window in the
/// plane (the width follows the aspect). Pixel centres as the fragment shaders see them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneView {
    pub centre: (f64, f64),
    pub span: f64,
}

/// `v` as a float pair hi + lo (hi = v rounded to f32, lo = the rest rounded): how a double
/// reaches a shader through a float uniform block; hi + lo keeps about 48 bits.
pub fn split(v: f64) -> (f32, f32) {
    let hi = v as f32;
    (hi, (v - hi as f64) as f32)
}

impl PlaneView {
    /// The plane units per pixel of an image `h` pixels high.
    pub fn scale(&self, h: u32) -> f64 {
        self.span / h as f64
    }

    /// The point under pixel (x, y) as the float shader computes it: from the high float
    /// parts of the centre and scale, in f32, no fused multiply-add.
    pub fn point_f32(&self, x: u32, y: u32, w: u32, h: u32) -> (f32, f32) {
        let s = split(self.scale(h)).0;
        let (cx, cy) = (split(self.centre.0).0, split(self.centre.1).0);
        let ox = (x as f32 + 0.5) - 0.5 * w as f32;
        let oy = (y as f32 + 0.5) - 0.5 * h as f32;
        (cx + ox * s, cy - oy * s)
    }

    /// The point under pixel (x, y) as the double shader computes it: centre and scale
    /// rebuilt from their float pairs, then in f64.
    pub fn point_f64(&self, x: u32, y: u32, w: u32, h: u32) -> (f64, f64) {
        let pair = |v: f64| {
            let (hi, lo) = split(v);
            hi as f64 + lo as f64
        };
        let s = pair(self.scale(h));
        let (cx, cy) = (pair(self.centre.0), pair(self.centre.1));
        let ox = (x as f64 + 0.5) - 0.5 * w as f64;
        let oy = (y as f64 + 0.5) - 0.5 * h as f64;
        (cx + ox * s, cy - oy * s)
    }

    /// The point under pixel (x, y) of a w×h image (row 0 at the top, imaginary axis up).
    pub fn point(&self, x: u32, y: u32, w: u32, h: u32) -> (f64, f64) {
        let s = self.span / h as f64;
        (
            self.centre.0 + (x as f64 + 0.5 - 0.5 * w as f64) * s,
            self.centre.1 - (y as f64 + 0.5 - 0.5 * h as f64) * s,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(c: (f64, f64)) -> Option<u32> {
        mandelbrot(c.0, c.1, BOOK_ITERATIONS, BOOK_BOUND).index
    }

    #[test]
    fn the_books_mandelbrot_facts() {
        for c in [(0.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.25, 0.0)] {
            assert_eq!(m(c), None, "{c:?} is bounded");
        }
        assert_eq!(m((1.0, 0.0)), Some(1), "orbit 1, 2");
        assert_eq!(m((2.0, 0.0)), Some(0));
        assert_eq!(m((-2.0, 0.0)), Some(0), "the ≥ test lets −2 escape at once");
        // f32 agrees on these exactly representable orbits.
        assert_eq!(mandelbrot(1.0f32, 0.0, 100, 2.0).index, Some(1));
        assert_eq!(mandelbrot(0.0f32, 1.0, 100, 2.0).index, None);
    }

    #[test]
    fn the_books_julia_facts_for_c_zero() {
        let mut r = crate::util::SplitMix64::new(1);
        for _ in 0..1000 {
            let (x, y) = (r.range(-1.5, 1.5) as f64, r.range(-1.5, 1.5) as f64);
            let e = julia(x, y, (0.0, 0.0), BOOK_ITERATIONS, BOOK_BOUND).index;
            let m2 = x * x + y * y;
            if m2 < 1.0 {
                assert_eq!(e, None, "({x}, {y})");
            } else if m2 >= 2.0 {
                assert_eq!(e, Some(0), "({x}, {y})");
            }
        }
    }

    #[test]
    fn smooth_colouring_is_continuous_across_a_band() {
        // Along a line outside the set (x > 0.48), where the banded index steps by 1, ν
        // changes by far less than a band.
        let mut prev: Option<f64> = None;
        let mut bands = std::collections::HashSet::new();
        for k in 0..4000 {
            let c = (0.5 + 1.0 * k as f64 / 4000.0, 0.1);
            let e = mandelbrot(c.0, c.1, 1000, 1000.0);
            if let (Some(p), Some(v)) = (prev, e.smooth()) {
                assert!((v - p).abs() < 0.05, "jump at {c:?}: {p} → {v}");
            }
            prev = e.smooth();
            bands.insert(e.index);
        }
        assert!(bands.len() >= 4, "the line crosses bands: {bands:?}");
    }

    #[test]
    fn single_precision_loses_a_deep_zoom_that_double_resolves() {
        let view = PlaneView {
            centre: (-0.743_643_887_037_151, 0.131_825_904_205_33),
            span: 2e-9,
        };
        let (w, h) = (64, 64);
        let mut differ = 0;
        let mut distinct32 = std::collections::HashSet::new();
        let mut counts64 = std::collections::HashSet::new();
        for y in 0..h {
            for x in 0..w {
                let (cx, cy) = view.point(x, y, w, h);
                let a = mandelbrot(cx as f32, cy as f32, 2000, 2.0).index;
                let b = mandelbrot(cx, cy, 2000, 2.0).index;
                counts64.insert(b);
                differ += (a != b) as u32;
                distinct32.insert((cx as f32).to_bits() as u64 * 7 + (cy as f32).to_bits() as u64);
            }
        }
        // f32 spacing near 0.74 is 6e-8: the whole 2e-9 window is a handful of f32 points.
        assert!(distinct32.len() < 16, "{}", distinct32.len());
        assert!(
            counts64.len() > 100,
            "double resolves the zoom: {} counts",
            counts64.len()
        );
        assert!(differ > (w * h) / 2, "{differ} of {} pixels differ", w * h);
    }
}
