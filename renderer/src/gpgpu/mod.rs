//! The CPU side of chapter 17 (GPGPU): the references the compute kernels are checked against,
//! the error bounds of fp32 arithmetic they are checked with, and the test inputs (random and
//! adversarial). No Vulkan here.
//!
//! Conventions: matrices are row-major, `c[y·n + x]` (the book's (17.1)); floating-point
//! errors are bounded with the unit roundoff u = 2⁻²⁴ and γ_k = k·u / (1 − k·u) (Higham,
//! *Accuracy and Stability of Numerical Algorithms*, §3.1): a sum of N terms in any order of
//! depth d differs from the exact sum by at most γ_d Σ|xᵢ|, and a dot product of length N by
//! at most γ_N Σ|aᵢ bᵢ|.
pub mod linalg;
pub mod sort;

use crate::error::{Error, Result};

/// The book's π in its first kernel (17.2), 3.1415926: the literal, rounded to f32 as the
/// kernel rounds it.
#[allow(clippy::approx_constant)]
pub const BOOK_PI: f32 = 3.141_592_6;

/// Unit roundoff of f32 (round to nearest).
pub const U32: f64 = 1.0 / 16_777_216.0;

/// γ_k = k·u / (1 − k·u) for f32, the bound factor of k rounded operations in sequence.
pub fn gamma(k: u64) -> f64 {
    let ku = k as f64 * U32;
    if ku >= 1.0 {
        f64::INFINITY
    } else {
        ku / (1.0 - ku)
    }
}

/// Rounds to binary16 as an rgba16f image store may: Vulkan leaves the rounding of
/// float-to-half conversions to the implementation (to nearest even, or toward zero, as
/// llvmpipe does), so checks of half-float results accept either.
pub fn half_round(x: f32, nearest: bool) -> f32 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = ((x.to_bits() >> 23) & 0xff) as i32 - 127;
    let step = 2f32.powi(e.max(-14) - 10);
    let q = x / step;
    (if nearest {
        q.round_ties_even()
    } else {
        q.trunc()
    }) * step
}

/// The input a kernel runs on: seeded random, or one of the adversarial orders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pattern {
    Random,
    /// Every element the same.
    Equal,
    /// Ascending.
    Sorted,
    /// Descending.
    Reverse,
}

/// The `--set input=` names of [`Pattern`].
pub const PATTERNS: &[&str] = &["random", "equal", "sorted", "reverse"];

impl Pattern {
    pub fn parse(s: &str) -> Result<Pattern> {
        Ok(match s {
            "random" => Pattern::Random,
            "equal" => Pattern::Equal,
            "sorted" => Pattern::Sorted,
            "reverse" => Pattern::Reverse,
            _ => {
                return Err(Error::Parameter(format!(
                    "unknown input '{s}': expected one of {}",
                    PATTERNS.join(", ")
                )))
            }
        })
    }
}

/// `n` values in [−1, 1]: uniform random (seeded), all 0.5, or evenly spaced ascending or
/// descending.
pub fn floats(n: usize, pattern: Pattern, seed: u64) -> Vec<f32> {
    let mut rng = crate::util::SplitMix64::new(seed);
    let ramp = |i: usize| -1.0 + 2.0 * i as f32 / n.max(2).saturating_sub(1) as f32;
    (0..n)
        .map(|i| match pattern {
            Pattern::Random => rng.range(-1.0, 1.0),
            Pattern::Equal => 0.5,
            Pattern::Sorted => ramp(i),
            Pattern::Reverse => ramp(n - 1 - i),
        })
        .collect()
}

/// `n` unsigned keys below `limit` (≥ 1): uniform random (seeded), all `limit / 2`, or
/// ascending/descending ramps over the range.
pub fn keys(n: usize, pattern: Pattern, limit: u64, seed: u64) -> Vec<u32> {
    let mut rng = crate::util::SplitMix64::new(seed);
    let limit = limit.clamp(1, 1 << 32);
    let ramp = |i: usize| ((i as u128 * limit as u128) / n.max(1) as u128) as u32;
    (0..n)
        .map(|i| match pattern {
            Pattern::Random => (rng.next_u64() % limit) as u32,
            Pattern::Equal => (limit / 2) as u32,
            Pattern::Sorted => ramp(i),
            Pattern::Reverse => ramp(n - 1 - i),
        })
        .collect()
}

/// The book's first kernel (17.2) on the CPU: sin(idx·3.1415926/1024) with the argument
/// rounded as the kernel rounds it in f32, the sine in f64.
pub fn sine_reference(idx: u32) -> f64 {
    let arg = (idx as f32 * BOOK_PI) / 1024.0;
    f64::from(arg).sin()
}

/// A reduction's operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReduceOp {
    Sum,
    Min,
    Max,
}

/// The exact-enough reference: the sum in f64 (error ~n·2⁻⁵³, far below f32's), min and max
/// exactly. For an empty input: 0, +∞, −∞ (the identities).
pub fn reduce_reference(x: &[f32], op: ReduceOp) -> f64 {
    match op {
        ReduceOp::Sum => x.iter().map(|v| f64::from(*v)).sum(),
        ReduceOp::Min => x.iter().copied().fold(f32::INFINITY, f32::min).into(),
        ReduceOp::Max => x.iter().copied().fold(f32::NEG_INFINITY, f32::max).into(),
    }
}

/// Prefix sums of `x`, wrapping as u32 arithmetic does: exclusive (out[i] = Σ_{j<i} x[j]) or
/// inclusive (Σ_{j≤i}).
pub fn scan_reference(x: &[u32], inclusive: bool) -> Vec<u32> {
    let mut acc = 0u32;
    x.iter()
        .map(|v| {
            let before = acc;
            acc = acc.wrapping_add(*v);
            if inclusive {
                acc
            } else {
                before
            }
        })
        .collect()
}

/// The count of each key in `0..bins` (keys outside are not counted).
pub fn histogram_reference(keys: &[u32], bins: usize) -> Vec<u32> {
    let mut h = vec![0u32; bins];
    for k in keys {
        if let Some(c) = h.get_mut(*k as usize) {
            *c += 1;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_book_prints_buf_0_and_buf_1024() {
        // 17.2: buf[0] = 0 and buf[1024] = sin(3.1415926) ≈ 0 (5.4e-8 in f64 of the f32 arg).
        assert_eq!(sine_reference(0), 0.0);
        assert!(sine_reference(1024).abs() < 1e-6);
        assert!((sine_reference(512) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn gamma_grows_linearly_and_saturates() {
        assert!((gamma(1) / U32 - 1.0).abs() < 1e-6);
        assert!((gamma(1024) / (1024.0 * U32) - 1.0).abs() < 1e-4);
        assert_eq!(gamma(1 << 25), f64::INFINITY);
    }

    #[test]
    fn half_rounding_keeps_11_significant_bits() {
        // 1 + 2⁻¹¹ is halfway between two halves: to even gives 1, truncation gives 1.
        assert_eq!(half_round(1.0 + 2f32.powi(-11), true), 1.0);
        assert_eq!(
            half_round(1.0 + 3.0 * 2f32.powi(-11), true),
            1.0 + 2f32.powi(-9)
        );
        assert_eq!(
            half_round(1.0 + 3.0 * 2f32.powi(-11), false),
            1.0 + 2f32.powi(-10)
        );
        assert_eq!(half_round(-0.0, true), -0.0);
    }

    #[test]
    fn scans_wrap_and_include() {
        assert_eq!(scan_reference(&[1, 2, 3], false), vec![0, 1, 3]);
        assert_eq!(scan_reference(&[1, 2, 3], true), vec![1, 3, 6]);
        assert_eq!(scan_reference(&[u32::MAX, 2], true), vec![u32::MAX, 1]);
        assert!(scan_reference(&[], true).is_empty());
    }

    #[test]
    fn patterns_are_what_they_say() {
        let s = keys(100, Pattern::Sorted, 1000, 1);
        assert!(s.windows(2).all(|w| w[0] <= w[1]) && s[0] == 0 && s[99] < 1000);
        let r = keys(100, Pattern::Reverse, 1000, 1);
        assert!(r.windows(2).all(|w| w[0] >= w[1]));
        assert!(keys(50, Pattern::Equal, 8, 1).iter().all(|k| *k == 4));
        assert!(keys(1000, Pattern::Random, 7, 3).iter().all(|k| *k < 7));
        let f = floats(9, Pattern::Sorted, 1);
        assert_eq!((f[0], f[8]), (-1.0, 1.0));
        assert_eq!(floats(1, Pattern::Sorted, 1), vec![-1.0]);
        assert_eq!(histogram_reference(&[0, 1, 1, 9], 3), vec![1, 2, 0]);
        assert_eq!(reduce_reference(&[1.0, -2.0], ReduceOp::Min), -2.0);
        assert_eq!(reduce_reference(&[], ReduceOp::Max), f64::NEG_INFINITY);
    }
}
