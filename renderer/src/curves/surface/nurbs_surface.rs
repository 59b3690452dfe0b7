//! NURBS surfaces (11.5.2): rational tensor B-splines with exact first and second derivatives
//! from the basis-function derivatives (Piegl–Tiller A2.3).
use glam::{DVec3, DVec4};

use super::{check_grid, Surface, SurfaceError, SurfaceJet};
use crate::curves::basis::Knots;

/// Non-zero basis functions of `knots` at u and their first two derivatives (Piegl–Tiller
/// A2.3); returns (span, [values, d/du, d²/du²]) for functions span − p ..= span.
fn basis_with_derivatives(knots: &Knots, u: f64) -> (usize, [Vec<f64>; 3]) {
    let p = knots.degree();
    let (a, b) = knots.domain();
    let u = u.clamp(a, b);
    let s = knots.span(u);
    let k = knots.as_slice();
    // ndu[r][j] (r ≤ j): N_(s−j+r, j); ndu[j][r] (r < j): knot differences.
    let mut ndu = vec![vec![0.0; p + 1]; p + 1];
    let mut left = vec![0.0; p + 1];
    let mut right = vec![0.0; p + 1];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = u - k[s + 1 - j];
        right[j] = k[s + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            // Positive: the span [u_s, u_(s+1)) is non-empty.
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    let mut ders = [vec![0.0; p + 1], vec![0.0; p + 1], vec![0.0; p + 1]];
    for (j, d) in ders[0].iter_mut().enumerate() {
        *d = ndu[j][p];
    }
    let nd = p.min(2);
    let mut a = [vec![0.0; p + 1], vec![0.0; p + 1]];
    for r in 0..=p {
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0][0] = 1.0;
        for kk in 1..=nd {
            let mut d = 0.0;
            let rk = r as isize - kk as isize;
            let pk = p - kk;
            if r >= kk {
                a[s2][0] = a[s1][0] / ndu[pk + 1][r - kk];
                d = a[s2][0] * ndu[r - kk][pk];
            }
            let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2 = if r as isize - 1 <= pk as isize {
                kk - 1
            } else {
                p - r
            };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                d += a[s2][j] * ndu[idx][pk];
            }
            if r <= pk {
                a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
                d += a[s2][kk] * ndu[r][pk];
            }
            ders[kk][r] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut f = p as f64;
    for (kk, row) in ders.iter_mut().enumerate().skip(1).take(nd) {
        for d in row.iter_mut() {
            *d *= f;
        }
        f *= (p - kk) as f64;
    }
    (s, ders)
}

/// A NURBS surface Σ Σ w_ij P_ij N_i(u) N_j(v) / Σ Σ w_ij N_i(u) N_j(v) (11.5.2).
#[derive(Clone, Debug, PartialEq)]
pub struct NurbsSurface {
    control: Vec<Vec<DVec3>>,
    weights: Vec<Vec<f64>>,
    knots_u: Knots,
    knots_v: Knots,
}

impl NurbsSurface {
    /// Checks the grid is rectangular and finite, weights have its shape and are > 0, and the
    /// knot vectors serve its row and column counts.
    pub fn new(
        control: Vec<Vec<DVec3>>,
        weights: Vec<Vec<f64>>,
        knots_u: Knots,
        knots_v: Knots,
    ) -> Result<NurbsSurface, SurfaceError> {
        let (rows, cols) = check_grid(&control)?;
        let wcols = weights.first().map_or(0, Vec::len);
        if weights.len() != rows || weights.iter().any(|r| r.len() != cols) {
            return Err(SurfaceError::WeightShape {
                rows: weights.len(),
                cols: wcols,
                expected_rows: rows,
                expected_cols: cols,
            });
        }
        for (i, row) in weights.iter().enumerate() {
            if let Some(j) = row.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
                return Err(SurfaceError::BadWeight { i, j, w: row[j] });
            }
        }
        if knots_u.points() != rows {
            return Err(SurfaceError::KnotPoints {
                dir: 'u',
                knots: knots_u.points(),
                points: rows,
            });
        }
        if knots_v.points() != cols {
            return Err(SurfaceError::KnotPoints {
                dir: 'v',
                knots: knots_v.points(),
                points: cols,
            });
        }
        Ok(NurbsSurface {
            control,
            weights,
            knots_u,
            knots_v,
        })
    }

    /// The control grid, rows along u.
    pub fn control_points(&self) -> &[Vec<DVec3>] {
        &self.control
    }

    /// The weight grid.
    pub fn weights(&self) -> &[Vec<f64>] {
        &self.weights
    }

    /// Knots in u and v.
    pub fn knots(&self) -> (&Knots, &Knots) {
        (&self.knots_u, &self.knots_v)
    }

    /// The tensor B-spline of the homogeneous points (w·P, w) at (u, v); dividing by w gives p.
    pub fn homogeneous(&self, u: f64, v: f64) -> DVec4 {
        let (su, nu) = self.knots_u.basis(u);
        let (sv, nv) = self.knots_v.basis(v);
        let (pu, pv) = (self.knots_u.degree(), self.knots_v.degree());
        let mut h = DVec4::ZERO;
        for (a, bu) in nu.iter().enumerate() {
            for (b, bv) in nv.iter().enumerate() {
                let (i, j) = (su - pu + a, sv - pv + b);
                let w = self.weights[i][j];
                h += (self.control[i][j] * w).extend(w) * (bu * bv);
            }
        }
        h
    }
}

impl Surface for NurbsSurface {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        (self.knots_u.domain(), self.knots_v.domain())
    }

    fn jet(&self, u: f64, v: f64) -> SurfaceJet {
        let (su, du) = basis_with_derivatives(&self.knots_u, u);
        let (sv, dv) = basis_with_derivatives(&self.knots_v, v);
        let (pu, pv) = (self.knots_u.degree(), self.knots_v.degree());
        // Homogeneous numerator A (xyz) and weight W (w), with their derivatives [0, u, v, uu, uv, vv].
        let mut h = [DVec4::ZERO; 6];
        #[allow(clippy::needless_range_loop)] // a, b index six basis arrays and the grids
        for a in 0..=pu {
            for b in 0..=pv {
                let (i, j) = (su - pu + a, sv - pv + b);
                let w = self.weights[i][j];
                let hp = (self.control[i][j] * w).extend(w);
                h[0] += hp * (du[0][a] * dv[0][b]);
                h[1] += hp * (du[1][a] * dv[0][b]);
                h[2] += hp * (du[0][a] * dv[1][b]);
                h[3] += hp * (du[2][a] * dv[0][b]);
                h[4] += hp * (du[1][a] * dv[1][b]);
                h[5] += hp * (du[0][a] * dv[2][b]);
            }
        }
        let (a, w) = (h.map(|x| x.truncate()), h.map(|x| x.w));
        // Quotient rule for S = A/W, differentiating A = W·S.
        let p = a[0] / w[0];
        let su_ = (a[1] - p * w[1]) / w[0];
        let sv_ = (a[2] - p * w[2]) / w[0];
        let suu = (a[3] - su_ * (2.0 * w[1]) - p * w[3]) / w[0];
        let suv = (a[4] - su_ * w[2] - sv_ * w[1] - p * w[4]) / w[0];
        let svv = (a[5] - sv_ * (2.0 * w[2]) - p * w[5]) / w[0];
        SurfaceJet {
            p,
            pu: su_,
            pv: sv_,
            puu: suu,
            puv: suv,
            pvv: svv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{close, nurbs_revolution, nurbs_sphere, pseudo_random_grid};
    use super::*;
    use crate::curves::basis::KnotError;
    use glam::DVec2;

    #[test]
    fn nurbs_revolutions_lie_exactly_on_the_analytic_surface() {
        // Sphere R = 2 from the 9-point circle × 5-point semicircle.
        let s = nurbs_sphere(2.0);
        // Cylinder r = 1.5, z ∈ [−1, 2]: the circle × a degree-1 line profile.
        let line = [DVec2::new(1.5, -1.0), DVec2::new(1.5, 2.0)];
        let c = nurbs_revolution(&line, &[1.0, 1.0], Knots::clamped(1, 2).unwrap());
        for a in 0..=40 {
            for b in 0..=40 {
                let (u, v) = (a as f64 / 40.0, b as f64 / 40.0);
                let p = s.position(u, v);
                assert!((p.length() - 2.0).abs() < 1e-12, "sphere {p}");
                let h = s.homogeneous(u, v);
                assert!(close(h.truncate() / h.w, p, 1e-14));
                let q = c.position(u, v);
                assert!((q.truncate().length() - 1.5).abs() < 1e-12, "cylinder {q}");
                assert!((q.z - (-1.0 + 3.0 * u)).abs() < 1e-12);
                // The sphere's normal is radial (outward with this ordering) away from the poles.
                if (0.02..=0.98).contains(&u) {
                    let n = s.normal(u, v).unwrap();
                    assert!(close(n, p / 2.0, 1e-9), "normal {n} at {p}");
                }
            }
        }
        // Equal weights reproduce the plain tensor B-spline (fact 9, surface form).
        let grid = pseudo_random_grid(4, 4, 2);
        let ku = Knots::clamped(2, 4).unwrap();
        let one =
            NurbsSurface::new(grid.clone(), vec![vec![1.0; 4]; 4], ku.clone(), ku.clone()).unwrap();
        let three =
            NurbsSurface::new(grid.clone(), vec![vec![3.0; 4]; 4], ku.clone(), ku.clone()).unwrap();
        for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.77, 0.31)] {
            let (bu, bv) = (ku.basis_all(u), ku.basis_all(v));
            let mut plain = DVec3::ZERO;
            for i in 0..4 {
                for j in 0..4 {
                    plain += grid[i][j] * (bu[i] * bv[j]);
                }
            }
            assert!(close(one.position(u, v), plain, 1e-13));
            assert!(close(three.position(u, v), plain, 1e-13));
        }
    }

    #[test]
    fn basis_derivatives_match_knots_basis() {
        let k = Knots::new(vec![0., 0., 0., 0., 0.5, 1., 1., 2., 3., 3., 3., 3.], 3, 8).unwrap();
        for s in 0..=60 {
            let u = 3.0 * s as f64 / 60.0;
            let (span, d) = basis_with_derivatives(&k, u);
            let (span2, vals) = k.basis(u);
            assert_eq!(span, span2);
            for (a, b) in d[0].iter().zip(&vals) {
                assert!((a - b).abs() < 1e-14);
            }
            // Derivatives of a partition of unity sum to 0.
            assert!(
                d[1].iter().sum::<f64>().abs() < 1e-12 && d[2].iter().sum::<f64>().abs() < 1e-10
            );
        }
    }

    #[test]
    fn nurbs_constructor_errors() {
        let g = pseudo_random_grid(3, 3, 4);
        let k = Knots::clamped(2, 3).unwrap();
        let w = vec![vec![1.0; 3]; 3];
        assert!(matches!(
            NurbsSurface::new(g.clone(), vec![vec![1.0; 3]; 2], k.clone(), k.clone()),
            Err(SurfaceError::WeightShape { .. })
        ));
        let mut bad = w.clone();
        bad[1][2] = 0.0;
        assert_eq!(
            NurbsSurface::new(g.clone(), bad, k.clone(), k.clone()),
            Err(SurfaceError::BadWeight { i: 1, j: 2, w: 0.0 })
        );
        let k4 = Knots::clamped(2, 4).unwrap();
        assert!(matches!(
            NurbsSurface::new(g.clone(), w.clone(), k4, k.clone()),
            Err(SurfaceError::KnotPoints {
                dir: 'u',
                knots: 4,
                points: 3
            })
        ));
        assert!(NurbsSurface::new(g, w, k.clone(), k).is_ok());
        let e: SurfaceError = KnotError::EmptyDomain.into();
        assert!(matches!(e, SurfaceError::Knots(_)));
    }
}
