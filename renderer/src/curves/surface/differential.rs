//! The [`Surface`] trait and its differential geometry (11.2): exact partial derivatives, the
//! first and second fundamental forms, Gaussian and mean curvature, and surface area.
use glam::DVec3;

use crate::math::quadrature::gauss_legendre;

/// A point of a surface with its partial derivatives up to second order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceJet {
    pub p: DVec3,
    pub pu: DVec3,
    pub pv: DVec3,
    pub puu: DVec3,
    pub puv: DVec3,
    pub pvv: DVec3,
}

impl SurfaceJet {
    /// Unit normal normalize(p_u × p_v) (11.2); `None` where the surface is not regular, i.e.
    /// |p_u × p_v| is negligible against max(|p_u|, |p_v|)² (poles, collapsed patch edges).
    pub fn normal(&self) -> Option<DVec3> {
        let c = self.pu.cross(self.pv);
        let scale = self.pu.length_squared().max(self.pv.length_squared());
        if !(c.is_finite() && scale.is_finite()) || c.length() <= 1e-10 * scale {
            return None;
        }
        c.try_normalize()
    }

    /// First and second fundamental forms at this point; `None` where not regular.
    pub fn fundamental_forms(&self) -> Option<FundamentalForms> {
        let n = self.normal()?;
        let (e, f, g) = (
            self.pu.dot(self.pu),
            self.pu.dot(self.pv),
            self.pv.dot(self.pv),
        );
        // ERRATUM (11.2): printed "EF − G² > 0"; correct is EG − F² > 0 (regular point).
        if e * g - f * f <= 0.0 {
            return None;
        }
        Some(FundamentalForms {
            e,
            f,
            g,
            l: self.puu.dot(n),
            m: self.puv.dot(n),
            n: self.pvv.dot(n),
        })
    }
}

/// Coefficients of I = E du² + 2F du dv + G dv² and II = L du² + 2M du dv + N dv² (11.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FundamentalForms {
    pub e: f64,
    pub f: f64,
    pub g: f64,
    pub l: f64,
    pub m: f64,
    pub n: f64,
}

impl FundamentalForms {
    /// EG − F² (> 0 at a regular point); its square root is the area element.
    pub fn det_first(&self) -> f64 {
        self.e * self.g - self.f * self.f
    }

    /// Gaussian curvature K = k+·k− = (LN − M²)/(EG − F²).
    pub fn gaussian(&self) -> f64 {
        (self.l * self.n - self.m * self.m) / self.det_first()
    }

    /// The book's mean curvature H = k+ + k− (the SUM of the principal curvatures, not the
    /// half-sum), signed with respect to the normal p_u × p_v.
    pub fn mean_sum(&self) -> f64 {
        // ERRATUM (11.2): printed numerator NE − 2MF − LG; correct is EN − 2FM + GL.
        (self.e * self.n - 2.0 * self.f * self.m + self.g * self.l) / self.det_first()
    }

    /// Conventional mean curvature (k+ + k−)/2.
    pub fn mean(&self) -> f64 {
        0.5 * self.mean_sum()
    }

    /// Principal curvatures (k+, k−), k+ ≥ k−, the roots of k² − (k+ + k−)k + K = 0.
    pub fn principal(&self) -> (f64, f64) {
        let h = self.mean();
        let d = (h * h - self.gaussian()).max(0.0).sqrt();
        (h + d, h - d)
    }

    /// Normal curvature II/I in the parameter direction (du, dv).
    pub fn normal_curvature(&self, du: f64, dv: f64) -> f64 {
        let one = self.e * du * du + 2.0 * self.f * du * dv + self.g * dv * dv;
        let two = self.l * du * du + 2.0 * self.m * du * dv + self.n * dv * dv;
        two / one
    }
}

/// A parametric surface p(u, v) on a rectangle [u0, u1] × [v0, v1] with exact derivatives.
pub trait Surface {
    /// The parameter rectangle ((u0, u1), (v0, v1)).
    fn domain(&self) -> ((f64, f64), (f64, f64));
    /// Position and partial derivatives p_u, p_v, p_uu, p_uv, p_vv; (u, v) are clamped.
    fn jet(&self, u: f64, v: f64) -> SurfaceJet;

    /// p(u, v).
    fn position(&self, u: f64, v: f64) -> DVec3 {
        self.jet(u, v).p
    }
    /// ∂p/∂u.
    fn p_u(&self, u: f64, v: f64) -> DVec3 {
        self.jet(u, v).pu
    }
    /// ∂p/∂v.
    fn p_v(&self, u: f64, v: f64) -> DVec3 {
        self.jet(u, v).pv
    }
    /// ∂²p/∂u².
    fn p_uu(&self, u: f64, v: f64) -> DVec3 {
        self.jet(u, v).puu
    }
    /// ∂²p/∂u∂v.
    fn p_uv(&self, u: f64, v: f64) -> DVec3 {
        self.jet(u, v).puv
    }
    /// ∂²p/∂v².
    fn p_vv(&self, u: f64, v: f64) -> DVec3 {
        self.jet(u, v).pvv
    }
    /// Unit normal normalize(p_u × p_v); `None` at non-regular points.
    fn normal(&self, u: f64, v: f64) -> Option<DVec3> {
        self.jet(u, v).normal()
    }
}

pub(super) fn clamp_uv(s: &dyn Surface, u: f64, v: f64) -> (f64, f64) {
    let ((u0, u1), (v0, v1)) = s.domain();
    (u.clamp(u0, u1), v.clamp(v0, v1))
}

/// Fundamental forms of `s` at (u, v); `None` at non-regular points.
pub fn fundamental_forms(s: &dyn Surface, u: f64, v: f64) -> Option<FundamentalForms> {
    s.jet(u, v).fundamental_forms()
}

/// Gaussian curvature (LN − M²)/(EG − F²) of `s` at (u, v).
pub fn gaussian_curvature(s: &dyn Surface, u: f64, v: f64) -> Option<f64> {
    fundamental_forms(s, u, v).map(|f| f.gaussian())
}

/// The book's mean curvature H = k+ + k− (sum) of `s` at (u, v).
pub fn mean_curvature_sum(s: &dyn Surface, u: f64, v: f64) -> Option<f64> {
    fundamental_forms(s, u, v).map(|f| f.mean_sum())
}

/// Conventional mean curvature (k+ + k−)/2 of `s` at (u, v).
pub fn mean_curvature(s: &dyn Surface, u: f64, v: f64) -> Option<f64> {
    fundamental_forms(s, u, v).map(|f| f.mean())
}

/// Area ∫∫ sqrt(EG − F²) du dv over the whole domain (11.2): `cells_u × cells_v` sub-rectangles
/// (at least 1 each), each integrated with an `order`-point Gauss–Legendre rule per direction.
pub fn surface_area(s: &dyn Surface, cells_u: usize, cells_v: usize, order: usize) -> f64 {
    let ((u0, u1), (v0, v1)) = s.domain();
    let (cu, cv) = (cells_u.max(1), cells_v.max(1));
    let rule = gauss_legendre(order);
    let (hu, hv) = ((u1 - u0) / cu as f64, (v1 - v0) / cv as f64);
    let mut area = 0.0;
    for a in 0..cu {
        for b in 0..cv {
            let (ua, vb) = (u0 + hu * a as f64, v0 + hv * b as f64);
            for &(xu, wu) in &rule {
                for &(xv, wv) in &rule {
                    let j = s.jet(ua + hu * 0.5 * (xu + 1.0), vb + hv * 0.5 * (xv + 1.0));
                    // |p_u × p_v| = sqrt(EG − F²), and it stays 0 (not NaN) at poles.
                    area += wu * wv * j.pu.cross(j.pv).length();
                }
            }
        }
    }
    area * hu * hv * 0.25
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_derivatives, nurbs_sphere, pseudo_random_grid, sphere};
    use super::super::{
        BezierPatch, FnProfile, HermitePatch, NurbsSurface, ProfileJet, Revolution,
    };
    use super::*;
    use crate::curves::basis::Knots;
    use std::f64::consts::{PI, TAU};

    /// Torus about z; the tube profile runs clockwise in the (r, z) plane so normals point out.
    fn torus(big: f64, small: f64) -> Revolution<FnProfile<impl Fn(f64) -> ProfileJet>> {
        let f = move |u: f64| {
            let (s, c) = u.sin_cos();
            ProfileJet {
                phi: big + small * c,
                psi: -small * s,
                dphi: -small * s,
                dpsi: -small * c,
                ddphi: -small * c,
                ddpsi: small * s,
            }
        };
        Revolution::full(FnProfile {
            domain: (0.0, TAU),
            f,
        })
        .unwrap()
    }

    #[test]
    fn fact14_sphere_gaussian_curvature_and_area() {
        // Testable fact 14: K = 1/R² everywhere; ∫∫ sqrt(EG − F²) = 4πR².
        for r in [0.5, 1.0, 3.0] {
            let s = sphere(r);
            for a in 1..10 {
                for b in 0..10 {
                    let (u, v) = (PI * a as f64 / 10.0, TAU * b as f64 / 10.0);
                    let f = fundamental_forms(&s, u, v).unwrap();
                    assert!((f.gaussian() - 1.0 / (r * r)).abs() < 1e-12 / (r * r));
                    // Outward normal: both principal curvatures −1/R; the book's H is the sum.
                    assert!((f.mean_sum() + 2.0 / r).abs() < 1e-12 / r);
                    assert!((f.mean() + 1.0 / r).abs() < 1e-12 / r);
                    let (kp, km) = f.principal();
                    assert!((kp + 1.0 / r).abs() < 1e-6 && (km + 1.0 / r).abs() < 1e-6);
                }
            }
            let area = surface_area(&s, 4, 4, 8);
            assert!(
                (area - 4.0 * PI * r * r).abs() < 1e-10 * r * r,
                "area {area}"
            );
        }
        // The NURBS sphere has the same curvature and area (different parameterisation).
        let s = nurbs_sphere(2.0);
        for (u, v) in [(0.2, 0.1), (0.4, 0.33), (0.7, 0.8), (0.9, 0.55)] {
            assert!((gaussian_curvature(&s, u, v).unwrap() - 0.25).abs() < 1e-10);
        }
        let area = surface_area(&s, 8, 16, 8);
        assert!((area - 16.0 * PI).abs() < 1e-6, "nurbs area {area}");
    }

    #[test]
    fn mean_curvature_of_cylinder_and_torus() {
        // Cylinder radius 2 (profile φ = 2, ψ = −u, so p_u × p_v points outward):
        // k = (−1/2, 0), K = 0, book H (sum) = −1/2.
        let f = |u: f64| ProfileJet {
            phi: 2.0,
            psi: -u,
            dpsi: -1.0,
            ..Default::default()
        };
        let cyl = Revolution::full(FnProfile {
            domain: (0.0, 1.0),
            f,
        })
        .unwrap();
        let ff = fundamental_forms(&cyl, 0.4, 1.0).unwrap();
        assert!(ff.gaussian().abs() < 1e-14);
        assert!((ff.mean_sum() + 0.5).abs() < 1e-14 && (ff.mean() + 0.25).abs() < 1e-14);
        // Normal curvatures along the principal directions (F = M = 0 here).
        assert!((ff.normal_curvature(1.0, 0.0)).abs() < 1e-14);
        assert!((ff.normal_curvature(0.0, 1.0) + 0.5).abs() < 1e-14);
        // Torus (R, r): K = cos u / (r (R + r cos u)) (closed form).
        let (big, small) = (3.0, 1.0);
        let t = torus(big, small);
        for k in 0..12 {
            let u = TAU * (k as f64 + 0.5) / 12.0;
            let want = u.cos() / (small * (big + small * u.cos()));
            assert!((gaussian_curvature(&t, u, 0.3).unwrap() - want).abs() < 1e-12);
            // k1 = −1/r (tube), k2 = −cos u/(R + r cos u) for the outward normal.
            let h = -1.0 / small - u.cos() / (big + small * u.cos());
            assert!((mean_curvature_sum(&t, u, 0.3).unwrap() - h).abs() < 1e-12);
            assert!((mean_curvature(&t, u, 0.3).unwrap() - 0.5 * h).abs() < 1e-12);
        }
        // Torus area 4π²Rr.
        let area = surface_area(&t, 4, 4, 8);
        assert!((area - 4.0 * PI * PI * big * small).abs() < 1e-9);
    }

    #[test]
    fn mean_curvature_with_f_and_m_nonzero() {
        // The graph z = x² + xy + 2y² parameterised by the shear x = u + v, y = v, so F, M ≠ 0:
        // p(u, v) = (u + v, v, u² + 3uv + 4v²), an exact biquadratic Bezier patch. At the origin
        // the tangent plane is z = 0, so H_sum = tr Hess = 2 + 4 and K = det Hess = 8 − 1.
        let grid: Vec<Vec<DVec3>> = (0..3)
            .map(|i| {
                (0..3)
                    .map(|j| DVec3::new((i + j) as f64 / 2.0, j as f64 / 2.0, blossom_z(i, j)))
                    .collect()
            })
            .collect();
        let s = BezierPatch::new(grid).unwrap();
        for (u, v) in [(0.3, 0.6), (0.9, 0.1)] {
            let (x, y) = (u + v, v);
            let want = DVec3::new(x, y, x * x + x * y + 2.0 * y * y);
            assert!((s.position(u, v) - want).length() < 1e-12);
        }
        let f = fundamental_forms(&s, 0.0, 0.0).unwrap();
        assert!(f.f.abs() > 0.5 && f.m.abs() > 0.5);
        assert!((f.mean_sum() - 6.0).abs() < 1e-12, "H {}", f.mean_sum());
        assert!((f.mean() - 3.0).abs() < 1e-12);
        assert!((f.gaussian() - 7.0).abs() < 1e-12);
        // The printed numerator NE − 2MF − LG would give a different value here.
        let printed = (f.n * f.e - 2.0 * f.m * f.f - f.l * f.g) / f.det_first();
        assert!((printed - 6.0).abs() > 1.0);
    }

    /// Blossom control z for the quadratic z(u,v) = (u+v)² + (u+v)v + 2v² over [0,1]²,
    /// i, j ∈ {0,1,2}: the tensor Bezier coefficients of a biquadratic polynomial.
    fn blossom_z(i: usize, j: usize) -> f64 {
        // z = u² + 3uv + 4v² (expanded). Bezier coefficients of u^a v^b in degree (2,2):
        // u² → (0, 0, 1)_i, u → (0, 1/2, 1)_i, 1 → (1,1,1).
        let u2 = [0.0, 0.0, 1.0][i];
        let u1 = [0.0, 0.5, 1.0][i];
        let v2 = [0.0, 0.0, 1.0][j];
        let v1 = [0.0, 0.5, 1.0][j];
        u2 + 3.0 * u1 * v1 + 4.0 * v2
    }

    #[test]
    fn exact_derivatives_match_finite_differences() {
        for (m, n) in [(3, 3), (2, 5), (4, 2), (1, 1)] {
            check_derivatives(
                &BezierPatch::new(pseudo_random_grid(m + 1, n + 1, 5)).unwrap(),
                1e-6,
            );
        }
        let g = pseudo_random_grid(4, 4, 11);
        let h = HermitePatch::new(
            [[g[0][0], g[0][1]], [g[1][0], g[1][1]]],
            [[g[0][2], g[0][3]], [g[1][2], g[1][3]]],
            [[g[2][0], g[2][1]], [g[3][0], g[3][1]]],
            [[g[2][2], g[2][3]], [g[3][2], g[3][3]]],
        );
        check_derivatives(&h, 1e-6);
        check_derivatives(&nurbs_sphere(1.5), 1e-6);
        check_derivatives(&sphere(2.0), 1e-6);
        check_derivatives(&torus(3.0, 1.0), 1e-6);
        // A random NURBS surface with interior knots and uneven weights (degrees 3 × 2).
        let grid = pseudo_random_grid(6, 5, 21);
        let weights = (0..6)
            .map(|i| {
                (0..5)
                    .map(|j| 0.5 + ((i * 7 + j * 3) % 5) as f64 * 0.4)
                    .collect()
            })
            .collect();
        let ku = Knots::new(vec![0., 0., 0., 0., 0.3, 0.7, 1., 1., 1., 1.], 3, 6).unwrap();
        let kv = Knots::new(vec![0., 0., 0., 0.4, 0.4, 1., 1., 1.], 2, 5).unwrap();
        check_derivatives(&NurbsSurface::new(grid, weights, ku, kv).unwrap(), 1e-6);
        // Unclamped uniform knots: the domain is [p, n + 1].
        let ku = Knots::uniform(3, 6).unwrap();
        let kv = Knots::uniform(1, 5).unwrap();
        let ones = vec![vec![1.0; 5]; 6];
        check_derivatives(
            &NurbsSurface::new(pseudo_random_grid(6, 5, 8), ones, ku, kv).unwrap(),
            1e-6,
        );
    }

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        for n in 1..=10 {
            let rule = gauss_legendre(n);
            assert_eq!(rule.len(), n);
            for d in 0..2 * n {
                let got: f64 = rule.iter().map(|(x, w)| w * x.powi(d as i32)).sum();
                let want = if d % 2 == 1 {
                    0.0
                } else {
                    2.0 / (d as f64 + 1.0)
                };
                assert!((got - want).abs() < 1e-13, "n={n} d={d}: {got} vs {want}");
            }
        }
    }
}
