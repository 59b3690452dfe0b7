//! The symmetric 3×3 eigen-solver (cyclic Jacobi, in f64) that orients an OBB (10.1.4) along
//! its points' principal axes.
use glam::{DVec3, Mat3, Vec3};

/// Default relative tolerance of [`sym_eigen`]: iterate until the off-diagonal Frobenius norm is
/// at most `JACOBI_TOL` times the matrix's Frobenius norm (computed in f64).
pub const JACOBI_TOL: f64 = 1e-12;
/// Default sweep limit of [`sym_eigen`]; cyclic Jacobi on 3×3 converges quadratically, in a
/// handful of sweeps.
pub const JACOBI_MAX_SWEEPS: u32 = 32;

/// Eigen-decomposition of a symmetric 3×3 matrix: `M·vectors[i] = values[i]·vectors[i]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymEigen {
    /// Eigenvalues, largest first.
    pub values: Vec3,
    /// Unit eigenvectors, orthonormal and right-handed (`v0 × v1 = v2`). Within a repeated
    /// eigenvalue's eigenspace the basis is arbitrary but still orthonormal.
    pub vectors: [Vec3; 3],
    /// False if the sweep limit was reached first (the result is then less accurate, but
    /// `vectors` is still orthonormal).
    pub converged: bool,
}

/// [`sym_eigen_with`] with [`JACOBI_TOL`] and [`JACOBI_MAX_SWEEPS`].
pub fn sym_eigen(m: Mat3) -> Option<SymEigen> {
    sym_eigen_with(m, JACOBI_TOL, JACOBI_MAX_SWEEPS)
}

/// Cyclic Jacobi eigen-decomposition of the symmetric part `(M + Mᵀ)/2`, in f64. `None` for a
/// non-finite matrix or a result that does not fit f32.
pub fn sym_eigen_with(m: Mat3, tol: f64, max_sweeps: u32) -> Option<SymEigen> {
    if !m.is_finite() {
        return None;
    }
    let c = m.to_cols_array_2d();
    let a: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (f64::from(c[j][i]) + f64::from(c[i][j])) * 0.5)
    });
    let e = jacobi(a, tol, max_sweeps)?;
    let out = SymEigen {
        values: e.values.as_vec3(),
        vectors: e.vectors.map(|v| v.as_vec3()),
        converged: e.converged,
    };
    out.values.is_finite().then_some(out)
}

pub(super) struct Eigen64 {
    values: DVec3,
    pub(super) vectors: [DVec3; 3],
    converged: bool,
}

/// Cyclic Jacobi rotations (Numerical Recipes' formulation) on a symmetric matrix; the
/// accumulated rotation is orthogonal whatever the input, so degenerate (rank-deficient,
/// repeated-eigenvalue) matrices still yield an orthonormal basis.
pub(super) fn jacobi(mut a: [[f64; 3]; 3], tol: f64, max_sweeps: u32) -> Option<Eigen64> {
    if !a.iter().flatten().all(|x| x.is_finite()) {
        return None;
    }
    let norm2: f64 = a.iter().flatten().map(|x| x * x).sum();
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut converged = false;
    let mut sweeps = 0;
    loop {
        let off2 = 2.0 * (a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2]);
        if off2 <= tol * tol * norm2 {
            converged = true;
            break;
        }
        if sweeps >= max_sweeps {
            break;
        }
        sweeps += 1;
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a[p][q];
            if apq == 0.0 {
                continue;
            }
            let r = 3 - p - q;
            let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
            // t = tan of the rotation angle, the smaller root of t² + 2θt − 1 = 0; for huge θ
            // (θ² would overflow) t ≈ 1/(2θ).
            let t = if theta.abs() > 1e150 {
                0.5 / theta
            } else {
                theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            a[p][p] -= t * apq;
            a[q][q] += t * apq;
            a[p][q] = 0.0;
            a[q][p] = 0.0;
            let (arp, arq) = (a[r][p], a[r][q]);
            a[r][p] = c * arp - s * arq;
            a[p][r] = a[r][p];
            a[r][q] = s * arp + c * arq;
            a[q][r] = a[r][q];
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    // Column k of v is the eigenvector of a[k][k]; sort by eigenvalue, largest first.
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let col = |k: usize| DVec3::new(v[0][k], v[1][k], v[2][k]);
    let [i0, i1, i2] = order;
    // Re-orthonormalise (rounding only) and make the basis right-handed.
    let e0 = col(i0).try_normalize()?;
    let e1 = (col(i1) - e0 * e0.dot(col(i1))).try_normalize()?;
    let e2 = e0.cross(e1);
    Some(Eigen64 {
        values: DVec3::new(a[i0][i0], a[i1][i1], a[i2][i2]),
        vectors: [e0, e1, e2],
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::super::testing::{assert_orthonormal_right_handed, config, rotation, vec3};
    use super::*;
    use glam::Quat;
    use proptest::prelude::*;

    fn check_eigen(m: Mat3, e: &SymEigen) {
        assert!(e.converged);
        assert_orthonormal_right_handed(&e.vectors);
        let scale = 1.0 + m.to_cols_array().iter().fold(0.0f32, |a, x| a.max(x.abs()));
        for (v, l) in e.vectors.iter().zip(e.values.to_array()) {
            assert!((m * *v - *v * l).length() < 1e-5 * scale, "{m:?} {e:?}");
        }
        assert!(e.values.x >= e.values.y && e.values.y >= e.values.z);
        // Invariants: trace, sum of principal 2×2 minors, determinant.
        let [l0, l1, l2] = e.values.to_array().map(f64::from);
        let a: [[f64; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| f64::from(m.col(j)[i])));
        let trace = a[0][0] + a[1][1] + a[2][2];
        let minors = a[0][0] * a[1][1] - a[0][1] * a[1][0] + a[0][0] * a[2][2] - a[0][2] * a[2][0]
            + a[1][1] * a[2][2]
            - a[1][2] * a[2][1];
        let det = f64::from(m.determinant());
        let s = f64::from(scale);
        assert!((l0 + l1 + l2 - trace).abs() < 1e-5 * s);
        assert!((l0 * l1 + l0 * l2 + l1 * l2 - minors).abs() < 1e-5 * s * s);
        assert!((l0 * l1 * l2 - det).abs() < 1e-5 * s * s * s);
    }

    fn sym(q: Quat, d: Vec3) -> Mat3 {
        let r = Mat3::from_quat(q);
        r * Mat3::from_diagonal(d) * r.transpose()
    }

    #[test]
    fn jacobi_diagonal_and_degenerate_matrices() {
        let e = sym_eigen(Mat3::from_diagonal(Vec3::new(1.0, 3.0, 2.0))).unwrap();
        assert_eq!(e.values, Vec3::new(3.0, 2.0, 1.0));
        assert_eq!(e.vectors.map(Vec3::abs), [Vec3::Y, Vec3::Z, Vec3::X]);
        check_eigen(Mat3::from_diagonal(Vec3::new(1.0, 3.0, 2.0)), &e);
        for m in [
            Mat3::ZERO,
            Mat3::IDENTITY * 7.0,
            Mat3::from_diagonal(Vec3::new(0.0, 0.0, -2.0)),
        ] {
            check_eigen(m, &sym_eigen(m).unwrap());
        }
        // Rank one (collinear points' covariance): u uᵀ.
        let u = Vec3::new(1.0, 2.0, -2.0) / 3.0;
        let m = Mat3::from_cols(u * u.x, u * u.y, u * u.z);
        let e = sym_eigen(m).unwrap();
        check_eigen(m, &e);
        assert!((e.values - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-6);
        assert!(e.vectors[0].dot(u).abs() > 1.0 - 1e-6);
        // Only the symmetric part counts; non-finite input is refused.
        let skew = Mat3::from_cols(
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::ZERO,
        );
        assert_eq!(sym_eigen(skew).unwrap().values, Vec3::ZERO);
        assert_eq!(
            sym_eigen(Mat3::from_diagonal(Vec3::new(1.0, f32::NAN, 0.0))),
            None
        );
        assert_eq!(sym_eigen(Mat3::IDENTITY * f32::INFINITY), None);
        // A sweep limit of zero reports non-convergence but still an orthonormal basis.
        let m = sym(Quat::from_rotation_x(0.3), Vec3::new(1.0, 2.0, 3.0));
        let e = sym_eigen_with(m, JACOBI_TOL, 0).unwrap();
        assert!(!e.converged);
        assert_orthonormal_right_handed(&e.vectors);
    }

    #[test]
    fn jacobi_repeated_eigenvalues() {
        let q = Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.7);
        let m = sym(q, Vec3::new(2.0, 2.0, 5.0));
        let e = sym_eigen(m).unwrap();
        check_eigen(m, &e);
        assert!((e.values - Vec3::new(5.0, 2.0, 2.0)).length() < 1e-5);
        let axis = Mat3::from_quat(q).z_axis;
        assert!(e.vectors[0].dot(axis).abs() > 1.0 - 1e-5);
        assert!(e.vectors[1].dot(axis).abs() < 1e-4 && e.vectors[2].dot(axis).abs() < 1e-4);
        let m = sym(q, Vec3::splat(-3.0));
        check_eigen(m, &sym_eigen(m).unwrap());
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn jacobi_solves_random_symmetric_matrices(v in prop::collection::vec(-10.0f32..10.0, 6)) {
            let m = Mat3::from_cols(
                Vec3::new(v[0], v[1], v[2]),
                Vec3::new(v[1], v[3], v[4]),
                Vec3::new(v[2], v[4], v[5]),
            );
            check_eigen(m, &sym_eigen(m).unwrap());
        }

        #[test]
        fn jacobi_recovers_constructed_spectra(q in rotation(), d in vec3(10.0)) {
            let m = sym(q, d);
            let e = sym_eigen(m).unwrap();
            check_eigen(m, &e);
            let mut want = d.to_array();
            want.sort_by(|a, b| b.total_cmp(a));
            prop_assert!((e.values - Vec3::from(want)).length() < 1e-4);
        }
    }
}
