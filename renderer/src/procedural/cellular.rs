//! Worley's cellular texture (18.6): feature points scattered uniformly, one per cell of a
//! `cells`×`cells` grid over the unit square (jittered: uniform in its cell, from a seed),
//! distances measured on the torus so the texture tiles; F1 ≤ F2 ≤ F3 the three smallest
//! distances (18.7)–(18.8) under the Euclidean, Manhattan or (18.9) Minkowski metric
//! d_s = (|Δx|^s + |Δy|^s)^(1/s), s ≥ 1; and the book's combinations (18.10, Figs.
//! 18.16–18.19).
//!
//! The search visits rings of cells around the point's cell and stops when the next ring
//! cannot hold a nearer point (every d_s is at least the Chebyshev distance, and ring r + 1 is
//! at least r cells away), so it is exact, not the usual 3×3 approximation. The GLSL twin
//! (`shaders-glsl/common/cellular.glsl`) runs the same search; tests compare both with a
//! brute-force search over every point and its torus images.
use crate::util::SplitMix64;
use glam::Vec2;

/// The most cells per side (bounds the brute-force search and the GPU's point buffer).
pub const MAX_CELLS: u32 = 64;

/// A distance metric (18.9).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Metric {
    Euclidean,
    Manhattan,
    /// (18.9) with exponent s ≥ 1 (s = 1 is Manhattan, s = 2 Euclidean).
    Minkowski(f32),
}

impl Metric {
    pub fn distance(self, d: Vec2) -> f32 {
        let (x, y) = (d.x.abs(), d.y.abs());
        match self {
            Metric::Euclidean => (x * x + y * y).sqrt(),
            Metric::Manhattan => x + y,
            Metric::Minkowski(s) => {
                // Scaled by the larger term so large s neither overflows nor underflows.
                let m = x.max(y);
                if m == 0.0 {
                    0.0
                } else {
                    m * ((x / m).powf(s) + (y / m).powf(s)).powf(1.0 / s)
                }
            }
        }
    }
}

/// The feature points of a tileable cellular texture.
#[derive(Clone, Debug)]
pub struct Cellular {
    pub cells: u32,
    /// Point of cell (i, j) at index j·cells + i, in texture units [0, 1)².
    pub points: Vec<Vec2>,
}

impl Cellular {
    /// `cells` per side (1..=[`MAX_CELLS`], clamped), one point uniform in each cell.
    pub fn new(cells: u32, seed: u64) -> Cellular {
        let cells = cells.clamp(1, MAX_CELLS);
        let mut rng = SplitMix64::new(seed ^ 0x0057_4f52_4c45_5900);
        let mut points = Vec::with_capacity((cells * cells) as usize);
        for j in 0..cells {
            for i in 0..cells {
                let c = Vec2::new(i as f32 + rng.unit(), j as f32 + rng.unit());
                points.push(c / cells as f32);
            }
        }
        Cellular { cells, points }
    }

    /// (F1, F2, F3) at `p` (any real point: the texture repeats with period 1), by the ring
    /// search: exact for F1 always, for F2 and F3 from 5 cells per side (below that a ring
    /// can meet a second image of one point).
    pub fn f123(&self, p: Vec2, metric: Metric) -> [f32; 3] {
        let n = self.cells as i32;
        let q = (p - p.floor()) * n as f32; // cell units in [0, n)
        let (ci, cj) = (q.x.floor() as i32, q.y.floor() as i32);
        let mut best = [f32::INFINITY; 3];
        for r in 0..=n {
            for dj in -r..=r {
                for di in -r..=r {
                    if di.abs().max(dj.abs()) != r {
                        continue;
                    }
                    let (i, j) = (ci + di, cj + dj);
                    let wrapped = self.points[(j.rem_euclid(n) * n + i.rem_euclid(n)) as usize];
                    // The point's image in the cell (i, j) itself, in cell units.
                    let img = wrapped * n as f32
                        + Vec2::new((i - i.rem_euclid(n)) as f32, (j - j.rem_euclid(n)) as f32);
                    insert(&mut best, metric.distance(img - q) / n as f32);
                }
            }
            // Ring r + 1 is at least r cells away (Chebyshev ≤ every d_s).
            if best[2] <= r as f32 / n as f32 {
                break;
            }
        }
        best
    }

    /// The points as the GLSL twin reads them (std430): the cells per side, a pad word, then
    /// each point's x, y.
    pub fn buffer_words(&self) -> Vec<u32> {
        let mut w = vec![self.cells, 0];
        for p in &self.points {
            w.extend([p.x.to_bits(), p.y.to_bits()]);
        }
        w
    }

    /// (F1, F2, F3) by brute force: every point and its eight torus images.
    pub fn f123_brute(&self, p: Vec2, metric: Metric) -> [f32; 3] {
        let q = p - p.floor();
        let mut best = [f32::INFINITY; 3];
        for &f in &self.points {
            // The nearest image is among the 9 for metrics no smaller than Chebyshev within
            // half a period; taking the minimum over them is the torus distance.
            let mut d = f32::INFINITY;
            for oy in -1..=1 {
                for ox in -1..=1 {
                    d = d.min(metric.distance(f + Vec2::new(ox as f32, oy as f32) - q));
                }
            }
            insert(&mut best, d);
        }
        best
    }
}

fn insert(best: &mut [f32; 3], d: f32) {
    if d < best[0] {
        *best = [d, best[0], best[1]];
    } else if d < best[1] {
        best[2] = best[1];
        best[1] = d;
    } else if d < best[2] {
        best[2] = d;
    }
}

/// The book's combinations of F1 and F2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Combination {
    F1,
    F2,
    /// F2 − F1.
    F2MinusF1,
    /// (18.10) broken tiles: clamp(scale·(F2 − F1 − bias), 0, 1).
    BrokenTiles {
        scale: f32,
        bias: f32,
    },
    /// Fig. 18.16: (1 − F1²)^5.
    Blobs,
    /// Fig. 18.17: scale·(F2 − F1).
    Ridges {
        scale: f32,
    },
    /// Fig. 18.18: F1 + F2 − F1·F2.
    Screen,
    /// Fig. 18.19: 2·F1·F2.
    Product,
}

impl Combination {
    pub fn eval(self, f: [f32; 3]) -> f32 {
        let (f1, f2) = (f[0], f[1]);
        match self {
            Combination::F1 => f1,
            Combination::F2 => f2,
            Combination::F2MinusF1 => f2 - f1,
            Combination::BrokenTiles { scale, bias } => (scale * (f2 - f1 - bias)).clamp(0.0, 1.0),
            Combination::Blobs => (1.0 - f1 * f1).powi(5),
            Combination::Ridges { scale } => scale * (f2 - f1),
            Combination::Screen => f1 + f2 - f1 * f2,
            Combination::Product => 2.0 * f1 * f2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const METRICS: [Metric; 5] = [
        Metric::Euclidean,
        Metric::Manhattan,
        Metric::Minkowski(1.0),
        Metric::Minkowski(3.0),
        Metric::Minkowski(12.0),
    ];

    #[test]
    fn the_ring_search_equals_brute_force_for_every_metric() {
        for (cells, seed) in [(1u32, 1u64), (2, 2), (3, 6), (5, 3), (16, 4)] {
            let c = Cellular::new(cells, seed);
            let mut r = SplitMix64::new(seed + 10);
            for _ in 0..400 {
                let p = Vec2::new(r.range(-2.0, 3.0), r.range(-2.0, 3.0));
                for m in METRICS {
                    let a = c.f123(p, m);
                    let b = c.f123_brute(p, m);
                    if cells >= 5 {
                        for k in 0..3 {
                            assert!((a[k] - b[k]).abs() < 1e-5, "{cells} {m:?} {p}: {a:?} {b:?}");
                        }
                    } else {
                        // Below 5 cells a ring can hold a second image of one point, so only
                        // F1 is the torus's.
                        assert!((a[0] - b[0]).abs() < 1e-5, "{cells} {m:?} {p}: {a:?} {b:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn f1_f2_f3_are_ordered_and_f1_vanishes_at_the_points() {
        let c = Cellular::new(8, 9);
        let mut r = SplitMix64::new(1);
        for _ in 0..2000 {
            let p = Vec2::new(r.unit(), r.unit());
            let f = c.f123(p, Metric::Euclidean);
            assert!(0.0 <= f[0] && f[0] <= f[1] && f[1] <= f[2], "{f:?}");
        }
        for &p in &c.points {
            assert_eq!(c.f123(p, Metric::Euclidean)[0], 0.0);
        }
    }

    #[test]
    fn the_texture_tiles_and_the_metrics_order() {
        let c = Cellular::new(6, 5);
        let mut r = SplitMix64::new(2);
        for _ in 0..500 {
            let p = Vec2::new(r.unit(), r.unit());
            let a = c.f123(p, Metric::Euclidean);
            for shift in [Vec2::X, Vec2::Y, Vec2::new(-3.0, 2.0)] {
                let b = c.f123(p + shift, Metric::Euclidean);
                for k in 0..3 {
                    assert!((a[k] - b[k]).abs() < 1e-5);
                }
            }
            let d = Vec2::new(r.range(-1.0, 1.0), r.range(-1.0, 1.0));
            let e = Metric::Euclidean.distance(d);
            assert!((Metric::Minkowski(2.0).distance(d) - e).abs() < 1e-5);
            assert!(
                (Metric::Minkowski(1.0).distance(d) - Metric::Manhattan.distance(d)).abs() < 1e-5
            );
            let mut prev = f32::INFINITY;
            for s in [1.0, 1.5, 2.0, 3.0, 8.0, 40.0] {
                let v = Metric::Minkowski(s).distance(d);
                assert!(v <= prev + 1e-6, "d_s non-increasing in s");
                prev = v;
            }
            let f = c.f123(p, Metric::Euclidean);
            let t = Combination::BrokenTiles {
                scale: 10.0,
                bias: 0.02,
            }
            .eval(f);
            assert!((0.0..=1.0).contains(&t));
        }
    }

    #[test]
    fn the_combinations_are_the_books_formulas() {
        let f = [0.2, 0.5, 0.7];
        assert!((Combination::Blobs.eval(f) - 0.96f32.powi(5)).abs() < 1e-6);
        assert!((Combination::Screen.eval(f) - 0.6).abs() < 1e-6);
        assert!((Combination::Product.eval(f) - 0.2).abs() < 1e-6);
        assert!((Combination::Ridges { scale: 2.0 }.eval(f) - 0.6).abs() < 1e-6);
        assert_eq!(
            Combination::BrokenTiles {
                scale: 100.0,
                bias: 0.0
            }
            .eval(f),
            1.0
        );
        assert_eq!(
            Combination::BrokenTiles {
                scale: 1.0,
                bias: 0.5
            }
            .eval(f),
            0.0
        );
    }
}
