//! Matrix multiply C = A·B (17.4, (17.1): c_ij = Σ_k a_ik b_kj), row-major N×N: the CPU
//! SGEMM the kernels are checked and timed against (the `matrixmultiply` crate, threaded as
//! `MATMUL_NUM_THREADS` says, by default one thread a core), the error bound of fp32
//! accumulation, and the book's host test inputs.
use super::gamma;

/// C = A·B on the CPU in f32 by `matrixmultiply::sgemm` (row-major, N×N).
pub fn sgemm(n: usize, a: &[f32], b: &[f32], c: &mut [f32]) {
    assert!(a.len() >= n * n && b.len() >= n * n && c.len() >= n * n);
    let s = n as isize;
    // SAFETY: the three slices hold n·n elements (checked above); row stride n, column
    // stride 1; beta = 0, so c's previous contents are not read.
    unsafe {
        matrixmultiply::sgemm(
            n,
            n,
            n,
            1.0,
            a.as_ptr(),
            s,
            1,
            b.as_ptr(),
            s,
            1,
            0.0,
            c.as_mut_ptr(),
            s,
            1,
        )
    }
}

/// The threads `matrixmultiply` uses (`MATMUL_NUM_THREADS`, else the cores), for reports.
pub fn sgemm_threads() -> usize {
    std::env::var("MATMUL_NUM_THREADS")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|n| *n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// (|A|·|B|)_ij, the scale of element ij's rounding error (computed in f32: it only scales
/// a bound).
pub fn abs_product(n: usize, a: &[f32], b: &[f32]) -> Vec<f32> {
    let aa: Vec<f32> = a.iter().map(|v| v.abs()).collect();
    let bb: Vec<f32> = b.iter().map(|v| v.abs()).collect();
    let mut c = vec![0.0; n * n];
    sgemm(n, &aa, &bb, &mut c);
    c
}

/// The worst relative difference of two fp32 products of the same A·B, each within
/// γ_N (|A||B|)_ij of the exact one (any summation order): max_ij |c − d| / (|A||B|)_ij,
/// with where it was; elements whose scale is 0 must agree exactly (else the result is ∞).
pub fn worst_relative(n: usize, c: &[f32], d: &[f32], scale: &[f32]) -> (f64, usize) {
    let mut worst = (0.0f64, 0usize);
    for i in 0..n * n {
        let diff = (f64::from(c[i]) - f64::from(d[i])).abs();
        let r = if scale[i] > 0.0 {
            diff / f64::from(scale[i])
        } else if diff == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        if r.is_nan() || r > worst.0 {
            worst = (r, i);
        }
    }
    worst
}

/// The bound for [`worst_relative`]: 2 γ_N (both products may err, in opposite directions),
/// plus γ_{N+1} for the rounding of the f32 scale itself.
pub fn sgemm_bound(n: usize) -> f64 {
    2.0 * gamma(n as u64) * (1.0 + gamma(n as u64 + 1))
}

/// The book's host test (17.4): with k = i + j·N (i the column, j the row), a[k] = 2 where
/// i = j, else 0 (A = 2I), and b[k] = i + j; then c[k] = 2(i + j).
pub fn book_inputs(n: usize) -> (Vec<f32>, Vec<f32>) {
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            let k = i + j * n;
            if i == j {
                a[k] = 2.0;
            }
            b[k] = (i + j) as f32;
        }
    }
    (a, b)
}

/// The book's expected c[k] = 2(i + j).
pub fn book_expected(n: usize, k: usize) -> f32 {
    2.0 * ((k % n) + (k / n)) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive_f64(n: usize, a: &[f32], b: &[f32]) -> Vec<f64> {
        let mut c = vec![0.0; n * n];
        for y in 0..n {
            for x in 0..n {
                c[y * n + x] = (0..n)
                    .map(|k| f64::from(a[y * n + k]) * f64::from(b[k * n + x]))
                    .sum();
            }
        }
        c
    }

    #[test]
    fn sgemm_is_within_gamma_n_of_the_exact_product() {
        let n = 48;
        let a = crate::gpgpu::floats(n * n, crate::gpgpu::Pattern::Random, 1);
        let b = crate::gpgpu::floats(n * n, crate::gpgpu::Pattern::Random, 2);
        let mut c = vec![0.0; n * n];
        sgemm(n, &a, &b, &mut c);
        let exact = naive_f64(n, &a, &b);
        let scale = abs_product(n, &a, &b);
        for i in 0..n * n {
            let err = (f64::from(c[i]) - exact[i]).abs();
            assert!(
                err <= gamma(n as u64) * f64::from(scale[i]) * 1.001,
                "{i}: {err}"
            );
        }
        // A transposed operand is far outside the bound: the check can fail.
        let bt: Vec<f32> = (0..n * n).map(|k| b[(k % n) * n + k / n]).collect();
        let mut d = vec![0.0; n * n];
        sgemm(n, &a, &bt, &mut d);
        assert!(worst_relative(n, &c, &d, &scale).0 > 1e3 * sgemm_bound(n));
    }

    #[test]
    fn the_books_inputs_give_twice_b() {
        let n = 32;
        let (a, b) = book_inputs(n);
        let mut c = vec![0.0; n * n];
        sgemm(n, &a, &b, &mut c);
        for (k, v) in c.iter().enumerate() {
            assert_eq!(*v, book_expected(n, k));
        }
    }
}
