//! Bezier patches (11.3.3) of any degree m × n, their boundary curves, and the bicubic matrix
//! form Uᵀ Mᵀ P M V.
use glam::DVec3;

use super::{check_grid, Surface, SurfaceError, SurfaceJet};
use crate::curves::basis::bernstein_all;

/// The four edges of a rectangular patch: u = 0, u = 1, v = 0, v = 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PatchEdge {
    U0,
    U1,
    V0,
    V1,
}

impl PatchEdge {
    /// All four edges.
    pub const ALL: [PatchEdge; 4] = [PatchEdge::U0, PatchEdge::U1, PatchEdge::V0, PatchEdge::V1];
}

/// A Bezier patch p(u, v) = Σ_i Σ_j B_i^m(u) B_j^n(v) P_ij on [0, 1]² of any degree m × n.
#[derive(Clone, Debug, PartialEq)]
pub struct BezierPatch {
    /// P_ij: row i (m + 1 rows) runs along u, column j (n + 1 columns) along v.
    control: Vec<Vec<DVec3>>,
}

/// Bernstein values of degree deg − drop at u, empty if drop > deg.
fn bern_lowered(deg: usize, drop: usize, u: f64) -> Vec<f64> {
    if drop > deg {
        Vec::new()
    } else {
        bernstein_all(deg - drop, u)
    }
}

impl BezierPatch {
    /// A patch from its control grid `control[i][j]` = P_ij (i along u, j along v).
    pub fn new(control: Vec<Vec<DVec3>>) -> Result<BezierPatch, SurfaceError> {
        check_grid(&control)?;
        Ok(BezierPatch { control })
    }

    /// A bicubic patch from a 4×4 grid (always valid if finite).
    pub fn bicubic(control: [[DVec3; 4]; 4]) -> Result<BezierPatch, SurfaceError> {
        BezierPatch::new(control.iter().map(|r| r.to_vec()).collect())
    }

    /// Degrees (m, n) in u and v.
    pub fn degree(&self) -> (usize, usize) {
        (self.control.len() - 1, self.control[0].len() - 1)
    }

    /// The control grid, rows along u.
    pub fn control_points(&self) -> &[Vec<DVec3>] {
        &self.control
    }

    /// The same surface with u and v swapped (P'_ji = P_ij); this reverses the normal.
    pub fn transposed(&self) -> BezierPatch {
        let (m, n) = self.degree();
        let control = (0..=n)
            .map(|j| (0..=m).map(|i| self.control[i][j]).collect())
            .collect();
        BezierPatch { control }
    }

    /// The 4×4 grid if the patch is bicubic.
    pub fn as_bicubic(&self) -> Option<[[DVec3; 4]; 4]> {
        if self.degree() != (3, 3) {
            return None;
        }
        let mut g = [[DVec3::ZERO; 4]; 4];
        for (i, row) in self.control.iter().enumerate() {
            g[i].copy_from_slice(row);
        }
        Some(g)
    }

    /// Control points of a boundary curve: the boundary of a Bezier patch is the Bezier curve of
    /// the boundary row/column, in increasing order of the free parameter.
    pub fn edge_controls(&self, edge: PatchEdge) -> Vec<DVec3> {
        let (m, n) = self.degree();
        match edge {
            PatchEdge::U0 => self.control[0].clone(),
            PatchEdge::U1 => self.control[m].clone(),
            PatchEdge::V0 => (0..=m).map(|i| self.control[i][0]).collect(),
            PatchEdge::V1 => (0..=m).map(|i| self.control[i][n]).collect(),
        }
    }
}

impl Surface for BezierPatch {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        ((0.0, 1.0), (0.0, 1.0))
    }

    fn jet(&self, u: f64, v: f64) -> SurfaceJet {
        let (u, v) = (u.clamp(0.0, 1.0), v.clamp(0.0, 1.0));
        let (m, n) = self.degree();
        let p = &self.control;
        let bu: [Vec<f64>; 3] = [0, 1, 2].map(|d| bern_lowered(m, d, u));
        let bv: [Vec<f64>; 3] = [0, 1, 2].map(|d| bern_lowered(n, d, v));
        let mut j = SurfaceJet {
            p: DVec3::ZERO,
            pu: DVec3::ZERO,
            pv: DVec3::ZERO,
            puu: DVec3::ZERO,
            puv: DVec3::ZERO,
            pvv: DVec3::ZERO,
        };
        // Forward differences of the grid, weighted by lowered-degree Bernstein polynomials.
        for (a, &wu) in bu[0].iter().enumerate() {
            for (b, &wv) in bv[0].iter().enumerate() {
                j.p += p[a][b] * (wu * wv);
            }
            for (b, &wv) in bv[1].iter().enumerate() {
                j.pv += (p[a][b + 1] - p[a][b]) * (wu * wv);
            }
            for (b, &wv) in bv[2].iter().enumerate() {
                j.pvv += (p[a][b + 2] - p[a][b + 1] * 2.0 + p[a][b]) * (wu * wv);
            }
        }
        for (a, &wu) in bu[1].iter().enumerate() {
            for (b, &wv) in bv[0].iter().enumerate() {
                j.pu += (p[a + 1][b] - p[a][b]) * (wu * wv);
            }
            for (b, &wv) in bv[1].iter().enumerate() {
                let d = p[a + 1][b + 1] - p[a + 1][b] - p[a][b + 1] + p[a][b];
                j.puv += d * (wu * wv);
            }
        }
        for (a, &wu) in bu[2].iter().enumerate() {
            for (b, &wv) in bv[0].iter().enumerate() {
                j.puu += (p[a + 2][b] - p[a + 1][b] * 2.0 + p[a][b]) * (wu * wv);
            }
        }
        let (mf, nf) = (m as f64, n as f64);
        j.pu *= mf;
        j.pv *= nf;
        j.puu *= mf * (mf - 1.0);
        j.puv *= mf * nf;
        j.pvv *= nf * (nf - 1.0);
        j
    }
}

/// Cubic Bezier basis matrix M (11.3.1): (M·(1, u, u², u³)ᵀ)_i = B_i³(u).
// ERRATUM (11.3.1): printed row 0 is (1, −3, 3, 1); correct is (1, −3, 3, −1) for (1 − u)³.
pub const BEZIER_M: [[f64; 4]; 4] = [
    [1.0, -3.0, 3.0, -1.0],
    [0.0, 3.0, -6.0, 3.0],
    [0.0, 0.0, 3.0, -3.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// M·(1, t, t², t³)ᵀ for a 4×4 basis matrix M.
fn basis_times_powers(m: &[[f64; 4]; 4], t: f64) -> [f64; 4] {
    let pw = [1.0, t, t * t, t * t * t];
    m.map(|row| row.iter().zip(pw).map(|(a, b)| a * b).sum())
}

/// The bicubic matrix form p(u, v) = Uᵀ Mᵀ P M V (11.3.3), U = (1, u, u², u³)ᵀ, V likewise,
/// P the 4×4 grid of control points (rows along u).
pub fn bicubic_bezier_matrix_form(p: &[[DVec3; 4]; 4], u: f64, v: f64) -> DVec3 {
    let mu = basis_times_powers(&BEZIER_M, u); // = (Uᵀ Mᵀ)ᵀ
    let mv = basis_times_powers(&BEZIER_M, v);
    let mut s = DVec3::ZERO;
    for i in 0..4 {
        for j in 0..4 {
            s += p[i][j] * (mu[i] * mv[j]);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::super::surface_area;
    use super::super::testing::{close, pseudo_random_grid};
    use super::*;
    use crate::curves::basis::{bernstein, binomial};
    use proptest::prelude::*;

    #[test]
    fn bezier_corner_facts_11_3_3() {
        for (m, n) in [(3, 3), (2, 4), (1, 3), (4, 1)] {
            let g = pseudo_random_grid(m + 1, n + 1, (m * 10 + n) as u64);
            let s = BezierPatch::new(g.clone()).unwrap();
            let (mf, nf) = (m as f64, n as f64);
            let j = s.jet(0.0, 0.0);
            assert!(close(j.p, g[0][0], 1e-14));
            assert!(close(j.pu, (g[1][0] - g[0][0]) * mf, 1e-13));
            assert!(close(j.pv, (g[0][1] - g[0][0]) * nf, 1e-13));
            let twist = ((g[1][1] - g[1][0]) - (g[0][1] - g[0][0])) * (mf * nf);
            assert!(close(j.puv, twist, 1e-13));
            // The other corners interpolate too.
            assert!(close(s.position(1.0, 0.0), g[m][0], 1e-14));
            assert!(close(s.position(0.0, 1.0), g[0][n], 1e-14));
            assert!(close(s.position(1.0, 1.0), g[m][n], 1e-14));
            assert!(close(s.p_u(1.0, 1.0), (g[m][n] - g[m - 1][n]) * mf, 1e-13));
        }
    }

    #[test]
    fn bezier_boundaries_are_bezier_curves_of_boundary_rows() {
        let (m, n) = (3, 4);
        let g = pseudo_random_grid(m + 1, n + 1, 7);
        let s = BezierPatch::new(g.clone()).unwrap();
        let curve = |pts: &[DVec3], t: f64| {
            let d = pts.len() - 1;
            pts.iter()
                .enumerate()
                .fold(DVec3::ZERO, |acc, (i, p)| acc + *p * bernstein(d, i, t))
        };
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let row0: Vec<DVec3> = g[0].clone();
            let rowm: Vec<DVec3> = g[m].clone();
            let col0: Vec<DVec3> = g.iter().map(|r| r[0]).collect();
            let coln: Vec<DVec3> = g.iter().map(|r| r[n]).collect();
            assert!(close(s.position(0.0, t), curve(&row0, t), 1e-13));
            assert!(close(s.position(1.0, t), curve(&rowm, t), 1e-13));
            assert!(close(s.position(t, 0.0), curve(&col0, t), 1e-13));
            assert!(close(s.position(t, 1.0), curve(&coln, t), 1e-13));
            assert_eq!(s.edge_controls(PatchEdge::U0), row0);
            assert_eq!(s.edge_controls(PatchEdge::U1), rowm);
            assert_eq!(s.edge_controls(PatchEdge::V0), col0);
            assert_eq!(s.edge_controls(PatchEdge::V1), coln);
        }
        // Transposing swaps the parameters and reverses the normal.
        let t = s.transposed();
        assert_eq!(t.degree(), (n, m));
        assert!(close(t.position(0.3, 0.8), s.position(0.8, 0.3), 1e-14));
        assert!(close(
            t.normal(0.3, 0.8).unwrap(),
            -s.normal(0.8, 0.3).unwrap(),
            1e-12
        ));
    }

    #[test]
    fn bicubic_matrix_form_equals_general_evaluation() {
        // Testable fact 3's corrected M, lifted to patches.
        let g = pseudo_random_grid(4, 4, 99);
        let s = BezierPatch::new(g).unwrap();
        let p = s.as_bicubic().unwrap();
        for a in 0..=8 {
            for b in 0..=8 {
                let (u, v) = (a as f64 / 8.0, b as f64 / 8.0);
                assert!(close(
                    bicubic_bezier_matrix_form(&p, u, v),
                    s.position(u, v),
                    1e-13
                ));
            }
        }
        // Row 0 of M gives (1 − u)³ (the printed +1 would not).
        for u in [0.2, 0.5, 0.9] {
            let mu = basis_times_powers(&BEZIER_M, u);
            for (i, b) in mu.iter().enumerate() {
                assert!(
                    (b - binomial(3, i) * u.powi(i as i32) * (1.0 - u).powi(3 - i as i32)).abs()
                        < 1e-14
                );
            }
        }
        assert!(BezierPatch::new(pseudo_random_grid(3, 4, 1))
            .unwrap()
            .as_bicubic()
            .is_none());
    }

    #[test]
    fn planar_net_gives_planar_patch() {
        // Control points on the plane n·x = 2 with n = (1, 2, −1)/√6, in an irregular grid.
        let n = DVec3::new(1.0, 2.0, -1.0).normalize();
        let (e1, e2) = (
            n.any_orthonormal_vector(),
            n.cross(n.any_orthonormal_vector()),
        );
        let g: Vec<Vec<DVec3>> = pseudo_random_grid(4, 5, 3)
            .into_iter()
            .map(|r| {
                r.into_iter()
                    .map(|q| n * 2.0 + e1 * q.x + e2 * (q.y + q.z))
                    .collect()
            })
            .collect();
        let s = BezierPatch::new(g).unwrap();
        for a in 0..=10 {
            for b in 0..=10 {
                let (u, v) = (a as f64 / 10.0, b as f64 / 10.0);
                let j = s.jet(u, v);
                assert!((j.p.dot(n) - 2.0).abs() < 1e-12);
                for d in [j.pu, j.pv, j.puu, j.puv, j.pvv] {
                    assert!(d.dot(n).abs() < 1e-11);
                }
                if let Some(nn) = j.normal() {
                    assert!(nn.cross(n).length() < 1e-9);
                }
                // Planar: both curvatures vanish.
                if let Some(f) = j.fundamental_forms() {
                    assert!(f.gaussian().abs() < 1e-9 && f.mean_sum().abs() < 1e-9);
                }
            }
        }
        // A bilinear patch over a parallelogram has area |a × b|.
        let (o, a, b) = (
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(0.5, 0.0, 3.0),
        );
        let bl = BezierPatch::new(vec![vec![o, o + b], vec![o + a, o + a + b]]).unwrap();
        assert!((surface_area(&bl, 1, 1, 2) - a.cross(b).length()).abs() < 1e-13);
    }

    #[test]
    fn bezier_constructor_errors() {
        assert_eq!(BezierPatch::new(vec![]), Err(SurfaceError::EmptyGrid));
        assert_eq!(BezierPatch::new(vec![vec![]]), Err(SurfaceError::EmptyGrid));
        let ragged = vec![vec![DVec3::ZERO; 3], vec![DVec3::ZERO; 2]];
        assert_eq!(
            BezierPatch::new(ragged),
            Err(SurfaceError::RaggedGrid {
                row: 1,
                len: 2,
                expected: 3
            })
        );
        let nan = vec![vec![DVec3::ZERO, DVec3::new(f64::NAN, 0.0, 0.0)]];
        assert_eq!(
            BezierPatch::new(nan),
            Err(SurfaceError::NotFinite { i: 0, j: 1 })
        );
        // A single point (degree 0 × 0) is a valid, constant patch.
        let c = BezierPatch::new(vec![vec![DVec3::ONE]]).unwrap();
        assert_eq!(c.jet(0.3, 0.7).pu, DVec3::ZERO);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn bezier_patch_stays_in_convex_hull_box(seed in 0u64..1000, u in 0.0f64..=1.0, v in 0.0f64..=1.0) {
            // Convex hull property: the point lies inside the control points' bounding box, and
            // reversing the rows gives p(1 − u, v).
            let g = pseudo_random_grid(4, 3, seed);
            let s = BezierPatch::new(g.clone()).unwrap();
            let p = s.position(u, v);
            let lo = g.iter().flatten().fold(DVec3::splat(f64::INFINITY), |a, q| a.min(*q));
            let hi = g.iter().flatten().fold(DVec3::splat(f64::NEG_INFINITY), |a, q| a.max(*q));
            prop_assert!(p.cmpge(lo - 1e-12).all() && p.cmple(hi + 1e-12).all());
            let rev = BezierPatch::new(g.into_iter().rev().collect()).unwrap();
            prop_assert!(close(rev.position(1.0 - u, v), p, 1e-13));
        }
    }
}
