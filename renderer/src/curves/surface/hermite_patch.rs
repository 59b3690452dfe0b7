//! Bicubic Hermite patches (11.3.4): corner positions, tangents and twists through the Hermite
//! basis matrix.
use glam::DVec3;

use super::{Surface, SurfaceJet};

/// Hermite basis matrix (11.3.2): (M·(1, t, t², t³)ᵀ) = (h0, h1, h2, h3), the weights of
/// p(0), p(1), p'(0), p'(1).
pub const HERMITE_M: [[f64; 4]; 4] = [
    [1.0, 0.0, -3.0, 2.0],
    [0.0, 0.0, 3.0, -2.0],
    [0.0, 1.0, -2.0, 1.0],
    [0.0, 0.0, -1.0, 1.0],
];

/// Hermite basis and its first two derivatives at t, each (h0, h1, h2, h3).
fn hermite_basis(t: f64) -> [[f64; 4]; 3] {
    let rows = |pw: [f64; 4]| HERMITE_M.map(|r| r.iter().zip(pw).map(|(a, b)| a * b).sum());
    [
        rows([1.0, t, t * t, t * t * t]),
        rows([0.0, 1.0, 2.0 * t, 3.0 * t * t]),
        rows([0.0, 0.0, 2.0, 6.0 * t]),
    ]
}

/// A bicubic Hermite patch x(u, v) = h(u)ᵀ G h(v) per coordinate, h(t) = M·(1, t, t², t³)ᵀ.
#[derive(Clone, Debug, PartialEq)]
pub struct HermitePatch {
    /// G[a][b]: a indexes the u-basis (p at u = 0, p at u = 1, p_u at 0, p_u at 1), b the v-basis.
    g: [[DVec3; 4]; 4],
}

impl HermitePatch {
    /// From corner data, each indexed `[i][j]` = value at (u, v) = (i, j): positions, u-tangents
    /// p_u, v-tangents p_v and twists p_uv.
    pub fn new(
        corners: [[DVec3; 2]; 2],
        u_tangents: [[DVec3; 2]; 2],
        v_tangents: [[DVec3; 2]; 2],
        twists: [[DVec3; 2]; 2],
    ) -> HermitePatch {
        let mut g = [[DVec3::ZERO; 4]; 4];
        for i in 0..2 {
            for j in 0..2 {
                g[i][j] = corners[i][j];
                // ERRATUM (11.3.4): printed G_x has x'_u upper-right, x'_v lower-left; correct
                // (corners x(i, j) upper-left, rows = u-basis) is x'_v upper-right, x'_u lower-left.
                g[i][j + 2] = v_tangents[i][j];
                g[i + 2][j] = u_tangents[i][j];
                g[i + 2][j + 2] = twists[i][j];
            }
        }
        HermitePatch { g }
    }

    /// From the full 4×4 geometry of points, laid out as [`HermitePatch::geometry`] returns it.
    pub fn from_geometry(g: [[DVec3; 4]; 4]) -> HermitePatch {
        HermitePatch { g }
    }

    /// The per-coordinate matrix G_x (axis 0), G_y (1) or G_z (2): upper-left corners x(i, j),
    /// upper-right x'_v(i, j), lower-left x'_u(i, j), lower-right twists x''_uv(i, j).
    pub fn geometry(&self, axis: usize) -> [[f64; 4]; 4] {
        let axis = axis.min(2);
        self.g.map(|row| row.map(|p| p[axis]))
    }
}

impl Surface for HermitePatch {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        ((0.0, 1.0), (0.0, 1.0))
    }

    fn jet(&self, u: f64, v: f64) -> SurfaceJet {
        let hu = hermite_basis(u.clamp(0.0, 1.0));
        let hv = hermite_basis(v.clamp(0.0, 1.0));
        let form = |a: &[f64; 4], b: &[f64; 4]| {
            let mut s = DVec3::ZERO;
            for (row, ai) in self.g.iter().zip(a) {
                for (g, bj) in row.iter().zip(b) {
                    s += *g * (ai * bj);
                }
            }
            s
        };
        SurfaceJet {
            p: form(&hu[0], &hv[0]),
            pu: form(&hu[1], &hv[0]),
            pv: form(&hu[0], &hv[1]),
            puu: form(&hu[2], &hv[0]),
            puv: form(&hu[1], &hv[1]),
            pvv: form(&hu[0], &hv[2]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{close, pseudo_random_grid};
    use super::*;

    #[test]
    fn hermite_patch_interpolates_corners_tangents_and_twists() {
        let g = pseudo_random_grid(8, 2, 17);
        let pick = |k: usize| {
            [
                [g[2 * k][0], g[2 * k][1]],
                [g[2 * k + 1][0], g[2 * k + 1][1]],
            ]
        };
        let (c, tu, tv, tw) = (pick(0), pick(1), pick(2), pick(3));
        let h = HermitePatch::new(c, tu, tv, tw);
        for i in 0..2 {
            for j in 0..2 {
                let jet = h.jet(i as f64, j as f64);
                assert!(close(jet.p, c[i][j], 1e-14));
                assert!(close(jet.pu, tu[i][j], 1e-14));
                assert!(close(jet.pv, tv[i][j], 1e-14));
                assert!(close(jet.puv, tw[i][j], 1e-14));
            }
        }
        // Boundary v = 0 is the Hermite curve of (P(0,0), P(1,0), p_u(0,0), p_u(1,0)) (11.3.2).
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            let curve = c[0][0] * (1.0 - 3.0 * u * u + 2.0 * u * u * u)
                + c[1][0] * (u * u * (3.0 - 2.0 * u))
                + tu[0][0] * (u * (1.0 - u) * (1.0 - u))
                - tu[1][0] * (u * u * (1.0 - u));
            assert!(close(h.position(u, 0.0), curve, 1e-14));
        }
        // G_x layout and round trip through from_geometry.
        let gx = h.geometry(0);
        assert_eq!(gx[0][1], c[0][1].x);
        assert_eq!(gx[1][2], tv[1][0].x);
        assert_eq!(gx[2][1], tu[0][1].x);
        assert_eq!(gx[3][3], tw[1][1].x);
        let mut full = [[DVec3::ZERO; 4]; 4];
        for (a, row) in full.iter_mut().enumerate() {
            for (b, p) in row.iter_mut().enumerate() {
                *p = DVec3::new(
                    h.geometry(0)[a][b],
                    h.geometry(1)[a][b],
                    h.geometry(2)[a][b],
                );
            }
        }
        let h2 = HermitePatch::from_geometry(full);
        assert_eq!(h2.jet(0.3, 0.6), h.jet(0.3, 0.6));
    }
}
