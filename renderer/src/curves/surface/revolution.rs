//! Surfaces of revolution (11.6): a planar profile (φ(u), ψ(u)), given by a closure or any 2-D
//! curve, revolved about z, with the closed-form normal.
use glam::{DVec2, DVec3};

use super::differential::clamp_uv;
use super::{Surface, SurfaceError, SurfaceJet};
use crate::curves::Curve;

/// A planar profile x = φ(u), y = ψ(u) with its first and second derivatives at one u.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProfileJet {
    pub phi: f64,
    pub psi: f64,
    pub dphi: f64,
    pub dpsi: f64,
    pub ddphi: f64,
    pub ddpsi: f64,
}

/// A planar profile curve (φ(u), ψ(u)) to revolve about z.
pub trait Profile {
    /// Parameter interval [a, b].
    fn domain(&self) -> (f64, f64);
    /// φ, ψ and their first two derivatives at u.
    fn jet(&self, u: f64) -> ProfileJet;
}

/// A profile given by a closure returning the full [`ProfileJet`].
pub struct FnProfile<F: Fn(f64) -> ProfileJet> {
    pub domain: (f64, f64),
    pub f: F,
}

impl<F: Fn(f64) -> ProfileJet> Profile for FnProfile<F> {
    fn domain(&self) -> (f64, f64) {
        self.domain
    }
    fn jet(&self, u: f64) -> ProfileJet {
        (self.f)(u)
    }
}

/// Any 2-D [`Curve`] as a profile: x = φ, y = ψ, derivatives from `Curve::derivative`.
pub struct CurveProfile<C: Curve<DVec2>>(pub C);

impl<C: Curve<DVec2>> Profile for CurveProfile<C> {
    fn domain(&self) -> (f64, f64) {
        self.0.domain()
    }
    fn jet(&self, u: f64) -> ProfileJet {
        let (p, d1, d2) = (
            self.0.eval(u),
            self.0.derivative(u, 1),
            self.0.derivative(u, 2),
        );
        ProfileJet {
            phi: p.x,
            psi: p.y,
            dphi: d1.x,
            dpsi: d1.y,
            ddphi: d2.x,
            ddpsi: d2.y,
        }
    }
}

/// Surface of revolution x = φ(u) cos v, y = φ(u) sin v, z = ψ(u) (11.6).
pub struct Revolution<P: Profile> {
    profile: P,
    v_range: (f64, f64),
}

impl<P: Profile> Revolution<P> {
    /// Revolves `profile` over angles v ∈ [v0, v1] (radians).
    pub fn new(profile: P, v_range: (f64, f64)) -> Result<Revolution<P>, SurfaceError> {
        let (v0, v1) = v_range;
        if !(v0.is_finite() && v1.is_finite() && v1 > v0) {
            return Err(SurfaceError::BadRange(v0, v1));
        }
        let (a, b) = profile.domain();
        if !(a.is_finite() && b.is_finite() && b > a) {
            return Err(SurfaceError::BadRange(a, b));
        }
        Ok(Revolution { profile, v_range })
    }

    /// A full turn v ∈ [0, 2π].
    pub fn full(profile: P) -> Result<Revolution<P>, SurfaceError> {
        Revolution::new(profile, (0.0, std::f64::consts::TAU))
    }

    /// The profile.
    pub fn profile(&self) -> &P {
        &self.profile
    }

    /// The closed-form unit normal sign(φ)/sqrt(φ'² + ψ'²)·(−ψ' cos v, −ψ' sin v, φ'), equal to
    /// normalize(p_u × p_v); `None` on the axis (φ = 0) or where the profile is not regular.
    pub fn closed_form_normal(&self, u: f64, v: f64) -> Option<DVec3> {
        let (a, b) = self.profile.domain();
        let j = self.profile.jet(u.clamp(a, b));
        let v = v.clamp(self.v_range.0, self.v_range.1);
        let len = j.dphi.hypot(j.dpsi);
        if j.phi == 0.0 || len == 0.0 || !len.is_finite() {
            return None;
        }
        let (s, c) = v.sin_cos();
        // ERRATUM (11.6): printed (ψ' cos v, ψ' sin v, φ'); correct is (−ψ' cos v, −ψ' sin v, φ').
        Some(DVec3::new(-j.dpsi * c, -j.dpsi * s, j.dphi) * (j.phi.signum() / len))
    }
}

impl<P: Profile> Surface for Revolution<P> {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        (self.profile.domain(), self.v_range)
    }

    fn jet(&self, u: f64, v: f64) -> SurfaceJet {
        let (u, v) = clamp_uv(self, u, v);
        let j = self.profile.jet(u);
        let (s, c) = v.sin_cos();
        SurfaceJet {
            p: DVec3::new(j.phi * c, j.phi * s, j.psi),
            pu: DVec3::new(j.dphi * c, j.dphi * s, j.dpsi),
            pv: DVec3::new(-j.phi * s, j.phi * c, 0.0),
            puu: DVec3::new(j.ddphi * c, j.ddphi * s, j.ddpsi),
            puv: DVec3::new(-j.dphi * s, j.dphi * c, 0.0),
            pvv: DVec3::new(-j.phi * c, -j.phi * s, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::surface_area;
    use super::super::testing::{check_derivatives, close, sphere};
    use super::*;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn fact15_revolution_normal_unit_and_orthogonal() {
        // Testable fact 15, on a profile with φ changing sign and all derivatives non-trivial.
        let f = |u: f64| ProfileJet {
            phi: u.sin() + 0.3 * u,
            psi: u * u - 0.5 * u.cos(),
            dphi: u.cos() + 0.3,
            dpsi: 2.0 * u + 0.5 * u.sin(),
            ddphi: -u.sin(),
            ddpsi: 2.0 + 0.5 * u.cos(),
        };
        let s = Revolution::new(
            FnProfile {
                domain: (-2.0, 2.0),
                f,
            },
            (0.0, TAU),
        )
        .unwrap();
        for a in 0..=20 {
            for b in 0..=8 {
                let (u, v) = (-2.0 + 0.2 * a as f64 + 0.01, TAU * b as f64 / 8.0);
                let n = s.closed_form_normal(u, v).unwrap();
                let j = s.jet(u, v);
                assert!((n.length() - 1.0).abs() < 1e-14);
                assert!(n.dot(j.pu).abs() < 1e-12 * j.pu.length());
                assert!(n.dot(j.pv).abs() < 1e-12 * j.pv.length().max(1.0));
                // Corrected formula equals normalize(p_u × p_v); the printed one does not.
                assert!(close(n, s.normal(u, v).unwrap(), 1e-12));
                let pr = f(u);
                let printed = DVec3::new(pr.dpsi * v.cos(), pr.dpsi * v.sin(), pr.dphi)
                    * (pr.phi.signum() / pr.dphi.hypot(pr.dpsi));
                if pr.dpsi.abs() > 1e-3 {
                    assert!(!close(printed, n, 1e-6));
                }
            }
        }
        // On the axis the normal is undefined.
        let sph = sphere(1.0);
        assert!(sph.closed_form_normal(0.0, 0.3).is_none());
        assert!(sph.normal(0.0, 0.3).is_none());
    }

    #[test]
    fn revolution_from_a_curve_profile() {
        // A 2-D line curve φ = 1 + u, ψ = 2u revolved: a cone frustum; derivatives via Curve.
        struct Line;
        impl Curve<DVec2> for Line {
            fn domain(&self) -> (f64, f64) {
                (0.0, 1.0)
            }
            fn eval(&self, u: f64) -> DVec2 {
                DVec2::new(1.0 + u, 2.0 * u)
            }
            fn derivative(&self, u: f64, order: usize) -> DVec2 {
                match order {
                    0 => self.eval(u),
                    1 => DVec2::new(1.0, 2.0),
                    _ => DVec2::ZERO,
                }
            }
        }
        let s = Revolution::full(CurveProfile(Line)).unwrap();
        check_derivatives(&s, 1e-7);
        // Frustum lateral area π (r1 + r2) · slant = π·3·√5.
        let area = surface_area(&s, 1, 4, 8);
        assert!((area - PI * 3.0 * 5f64.sqrt()).abs() < 1e-9);
        assert!(Revolution::new(CurveProfile(Line), (1.0, 1.0)).is_err());
    }
}
