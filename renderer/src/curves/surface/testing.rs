//! Surfaces and checks shared by the surface tests.
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_1_SQRT_2, PI};

use super::{FnProfile, NurbsSurface, ProfileJet, Revolution, Surface};
use crate::curves::basis::Knots;

pub(super) fn sphere(r: f64) -> Revolution<FnProfile<impl Fn(f64) -> ProfileJet>> {
    // u from the north pole (0) to the south pole (π): p_u × p_v points outward.
    let f = move |u: f64| {
        let (s, c) = u.sin_cos();
        ProfileJet {
            phi: r * s,
            psi: r * c,
            dphi: r * c,
            dpsi: -r * s,
            ddphi: -r * s,
            ddpsi: -r * c,
        }
    };
    Revolution::full(FnProfile {
        domain: (0.0, PI),
        f,
    })
    .unwrap()
}

pub(super) fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol * (1.0 + a.length().max(b.length()))
}

pub(super) fn pseudo_random_grid(rows: usize, cols: usize, seed: u64) -> Vec<Vec<DVec3>> {
    let mut x = seed;
    let mut next = move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((x >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..rows)
        .map(|i| {
            (0..cols)
                .map(|j| DVec3::new(i as f64 + 0.3 * next(), j as f64 + 0.3 * next(), next()))
                .collect()
        })
        .collect()
}

/// Central differences of the jet's lower orders against its higher ones.
pub(super) fn check_derivatives(s: &dyn Surface, tol: f64) {
    let ((u0, u1), (v0, v1)) = s.domain();
    let h = 1e-5 * (u1 - u0).max(v1 - v0);
    for a in 1..6 {
        for b in 1..6 {
            let u = u0 + (u1 - u0) * (a as f64 / 6.0 + 0.013);
            let v = v0 + (v1 - v0) * (b as f64 / 6.0 + 0.007);
            let j = s.jet(u, v);
            let (ju, jd) = (s.jet(u + h, v), s.jet(u - h, v));
            let (jr, jl) = (s.jet(u, v + h), s.jet(u, v - h));
            let d = 2.0 * h;
            assert!(close(j.pu, (ju.p - jd.p) / d, tol), "p_u at ({u},{v})");
            assert!(close(j.pv, (jr.p - jl.p) / d, tol), "p_v at ({u},{v})");
            assert!(close(j.puu, (ju.pu - jd.pu) / d, tol), "p_uu at ({u},{v})");
            assert!(close(j.puv, (jr.pu - jl.pu) / d, tol), "p_uv at ({u},{v})");
            assert!(close(j.puv, (ju.pv - jd.pv) / d, tol), "p_vu at ({u},{v})");
            assert!(close(j.pvv, (jr.pv - jl.pv) / d, tol), "p_vv at ({u},{v})");
            // The trait's single-derivative accessors agree with the jet.
            assert_eq!(s.position(u, v), j.p);
            assert_eq!((s.p_u(u, v), s.p_v(u, v)), (j.pu, j.pv));
            assert_eq!(
                (s.p_uu(u, v), s.p_uv(u, v), s.p_vv(u, v)),
                (j.puu, j.puv, j.pvv)
            );
        }
    }
}

/// Clamped degree-2 NURBS circle: 9 points, radius 1 in the xy plane.
pub(super) fn circle9() -> (Vec<DVec2>, Vec<f64>, Knots) {
    let pts = [
        (1., 0.),
        (1., 1.),
        (0., 1.),
        (-1., 1.),
        (-1., 0.),
        (-1., -1.),
        (0., -1.),
        (1., -1.),
        (1., 0.),
    ];
    let w = (0..9)
        .map(|i| if i % 2 == 0 { 1.0 } else { FRAC_1_SQRT_2 })
        .collect();
    let k = vec![0., 0., 0., 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1., 1., 1.];
    (
        pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect(),
        w,
        Knots::new(k, 2, 9).unwrap(),
    )
}

pub(super) fn nurbs_revolution(profile: &[DVec2], pw: &[f64], pk: Knots) -> NurbsSurface {
    let (circle, cw, ck) = circle9();
    let control = profile
        .iter()
        .map(|q| {
            circle
                .iter()
                .map(|c| DVec3::new(q.x * c.x, q.x * c.y, q.y))
                .collect()
        })
        .collect();
    let weights = pw
        .iter()
        .map(|a| cw.iter().map(|b| a * b).collect())
        .collect();
    NurbsSurface::new(control, weights, pk, ck).unwrap()
}

pub(super) fn nurbs_sphere(r: f64) -> NurbsSurface {
    // North to south, so that p_u × p_v points outward.
    let prof = [(0., r), (r, r), (r, 0.), (r, -r), (0., -r)].map(|(x, z)| DVec2::new(x, z));
    let pw = [1.0, FRAC_1_SQRT_2, 1.0, FRAC_1_SQRT_2, 1.0];
    let k = Knots::new(vec![0., 0., 0., 0.5, 0.5, 1., 1., 1.], 2, 5).unwrap();
    nurbs_revolution(&prof, &pw, k)
}
