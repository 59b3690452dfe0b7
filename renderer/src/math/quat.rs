//! Quaternions as the book defines them (4.11) and the interpolation of 12.2, on `glam::Quat`
//! storage (`x, y, z` = i, j, k parts, `w` = real part).
//!
//! The book's definitions differ from common usage in two places, kept explicit here:
//! `norm_book` is N(q) = qq* (the *squared* length), and a unit quaternion `[cos θ, v sin θ]`
//! rotates by **2θ** (`from_axis_half_angle`). `from_axis_angle` takes the rotation angle itself.
use glam::{Mat3, Quat, Vec3, Vec4};

/// Below this, angles and vector parts count as zero (documented default).
pub const EPS: f32 = 1e-6;

/// `w + ix + jy + kz`.
pub fn new(w: f32, x: f32, y: f32, z: f32) -> Quat {
    Quat::from_xyzw(x, y, z, w)
}

/// The product (4.80), component by component.
pub fn product(a: Quat, b: Quat) -> Quat {
    new(
        a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
        a.w * b.x + b.w * a.x + a.y * b.z - b.y * a.z,
        a.w * b.y + b.w * a.y + b.x * a.z - a.x * b.z,
        a.w * b.z + b.w * a.z + a.x * b.y - b.x * a.y,
    )
}

pub fn conjugate(q: Quat) -> Quat {
    new(q.w, -q.x, -q.y, -q.z)
}

/// The book's norm N(q) = qq* = w² + x² + y² + z² (a squared length).
pub fn norm_book(q: Quat) -> f32 {
    Vec4::from(q).length_squared()
}

/// The Euclidean length √N(q).
pub fn length(q: Quat) -> f32 {
    Vec4::from(q).length()
}

/// q⁻¹ = q*/N(q); `None` for q = 0 or a non-finite q.
pub fn inverse(q: Quat) -> Option<Quat> {
    let n = norm_book(q);
    (n > 0.0 && n.is_finite()).then(|| conjugate(q) * (1.0 / n))
}

/// The unit quaternion `[cos θ, v sin θ]` of the book; it rotates about `v` by 2θ.
// ERRATUM (4.11): printed as [sin θ, v cos θ]; the book's own q² = [cos 2θ, v sin 2θ] needs
// [cos θ, v sin θ].
pub fn from_axis_half_angle(v: Vec3, theta: f32) -> Option<Quat> {
    let v = v.try_normalize()?;
    let (s, c) = theta.sin_cos();
    Some(new(c, v.x * s, v.y * s, v.z * s))
}

/// The unit quaternion rotating by `angle` about `axis` (counter-clockwise, right-handed).
pub fn from_axis_angle(axis: Vec3, angle: f32) -> Option<Quat> {
    from_axis_half_angle(axis, angle * 0.5)
}

/// `Im(q·[0,p]·q⁻¹)`: `p` rotated by q (any non-zero q; q and −q, or any multiple, agree).
pub fn rotate(q: Quat, p: Vec3) -> Option<Vec3> {
    let r = product(product(q, new(0.0, p.x, p.y, p.z)), inverse(q)?);
    Some(Vec3::new(r.x, r.y, r.z))
}

/// The rotation matrix (4.97) of a unit quaternion (normalised first; `None` for q = 0).
pub fn to_mat3(q: Quat) -> Option<Mat3> {
    let l = length(q);
    if l == 0.0 || !l.is_finite() {
        return None;
    }
    let q = Vec4::from(q) / l;
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    Some(super::mat3_rows([
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]))
}

/// The unit quaternion (with w ≥ 0) of a rotation matrix, by the largest-diagonal method so
/// no branch divides by a small number. `None` unless `m` is a rotation within `tol`.
pub fn from_mat3(m: &Mat3, tol: f32) -> Option<Quat> {
    if !super::d3::is_orthonormal(m, tol) || (m.determinant() - 1.0).abs() > tol {
        return None;
    }
    let e = |i: usize, j: usize| m.col(j)[i];
    let tr = e(0, 0) + e(1, 1) + e(2, 2);
    let q = if tr > 0.0 {
        let s = (tr + 1.0).sqrt() * 2.0;
        new(
            0.25 * s,
            (e(2, 1) - e(1, 2)) / s,
            (e(0, 2) - e(2, 0)) / s,
            (e(1, 0) - e(0, 1)) / s,
        )
    } else if e(0, 0) > e(1, 1) && e(0, 0) > e(2, 2) {
        let s = (1.0 + e(0, 0) - e(1, 1) - e(2, 2)).sqrt() * 2.0;
        new(
            (e(2, 1) - e(1, 2)) / s,
            0.25 * s,
            (e(0, 1) + e(1, 0)) / s,
            (e(0, 2) + e(2, 0)) / s,
        )
    } else if e(1, 1) > e(2, 2) {
        let s = (1.0 + e(1, 1) - e(0, 0) - e(2, 2)).sqrt() * 2.0;
        new(
            (e(0, 2) - e(2, 0)) / s,
            (e(0, 1) + e(1, 0)) / s,
            0.25 * s,
            (e(1, 2) + e(2, 1)) / s,
        )
    } else {
        let s = (1.0 + e(2, 2) - e(0, 0) - e(1, 1)).sqrt() * 2.0;
        new(
            (e(1, 0) - e(0, 1)) / s,
            (e(0, 2) + e(2, 0)) / s,
            (e(1, 2) + e(2, 1)) / s,
            0.25 * s,
        )
    };
    let q = Quat::from_vec4(Vec4::from(q).normalize());
    Some(if q.w < 0.0 { -q } else { q })
}

/// `e^q = e^w (cos‖v‖ + v̂ sin‖v‖)`; for v = 0 it is the real `e^w`.
pub fn exp(q: Quat) -> Quat {
    let v = Vec3::new(q.x, q.y, q.z);
    let a = v.length();
    let ew = q.w.exp();
    // sin(a)/a → 1 as a → 0.
    let k = if a < EPS { 1.0 } else { a.sin() / a };
    new(ew * a.cos(), ew * k * v.x, ew * k * v.y, ew * k * v.z)
}

/// `log q = ln‖q‖ + v̂·arccos(w/‖q‖)` with ‖q‖ the Euclidean length (the book's ‖q‖ here cannot
/// be N(q)). `None` for q = 0. For v = 0 and w < 0 the vector part is ambiguous (any axis by
/// π); this returns `None` then too.
pub fn log(q: Quat) -> Option<Quat> {
    let l = length(q);
    if l == 0.0 || !l.is_finite() {
        return None;
    }
    let v = Vec3::new(q.x, q.y, q.z);
    let a = v.length();
    let angle = (q.w / l).clamp(-1.0, 1.0).acos();
    if a < EPS * l {
        if q.w < 0.0 {
            return None;
        }
        return Some(new(l.ln(), 0.0, 0.0, 0.0));
    }
    let u = v / a * angle;
    Some(new(l.ln(), u.x, u.y, u.z))
}

/// `q^t = exp(t·log q)` (for unit q: `[cos tθ, v sin tθ]`).
// ERRATUM (4.11, eqs. 4.94–4.95): the powers are printed [sin nθ, v cos nθ].
pub fn pow(q: Quat, t: f32) -> Option<Quat> {
    let l = log(q)?;
    Some(exp(Quat::from_vec4(Vec4::from(l) * t)))
}

/// Spherical linear interpolation of unit quaternions along the shorter arc: `q2` is negated
/// when (q1, q2) < 0 (q and −q are the same rotation); nearly equal inputs (sin φ → 0) fall
/// back to a normalised linear interpolation, so no NaN. Inputs are normalised first; `None`
/// for a zero input.
pub fn slerp(q1: Quat, q2: Quat, t: f32) -> Option<Quat> {
    let a = Vec4::from(q1).try_normalize()?;
    let mut b = Vec4::from(q2).try_normalize()?;
    let mut c = a.dot(b);
    if c < 0.0 {
        b = -b;
        c = -c;
    }
    let r = if c > 1.0 - 1e-4 {
        a.lerp(b, t).normalize()
    } else {
        let phi = c.clamp(-1.0, 1.0).acos();
        let s = phi.sin();
        a * ((phi * (1.0 - t)).sin() / s) + b * ((phi * t).sin() / s)
    };
    Some(Quat::from_vec4(r))
}

/// The inner control point of squad at `q` between neighbours `prev` and `next` (12.2):
/// `s = q·exp(−(log(q⁻¹·next) + log(q⁻¹·prev))/4)`, each neighbour taken on q's hemisphere.
pub fn squad_control(prev: Quat, q: Quat, next: Quat) -> Option<Quat> {
    let q = Quat::from_vec4(Vec4::from(q).try_normalize()?);
    let near = |p: Quat| {
        if Vec4::from(p).dot(Vec4::from(q)) < 0.0 {
            -p
        } else {
            p
        }
    };
    let qi = inverse(q)?;
    let a = log(product(qi, near(next)))?;
    let b = log(product(qi, near(prev)))?;
    let e = exp(Quat::from_vec4((Vec4::from(a) + Vec4::from(b)) * -0.25));
    Some(product(q, e))
}

/// squad(q1, q2, s1, s2; t) = slerp(slerp(q1, q2, t), slerp(s1, s2, t), 2t(1 − t)): a smooth
/// (C¹ with the control points above) spline through the keys q1, q2.
pub fn squad(q1: Quat, q2: Quat, s1: Quat, s2: Quat, t: f32) -> Option<Quat> {
    let a = slerp(q1, q2, t)?;
    let b = slerp(s1, s2, t)?;
    slerp(a, b, 2.0 * t * (1.0 - t))
}

/// The book's Euler quaternion `q_head·q_pitch·q_roll` with `q_head = [cos h, (0, sin h, 0)]`,
/// `q_pitch = [cos p, (sin p, 0, 0)]`, `q_roll = [cos r, (0, 0, −sin r)]` — no half angles, so
/// it rotates by 2h, 2p, 2r.
pub fn euler_book(h: f32, p: f32, r: f32) -> Quat {
    let qh = new(h.cos(), 0.0, h.sin(), 0.0);
    let qp = new(p.cos(), p.sin(), 0.0, 0.0);
    let qr = new(r.cos(), 0.0, 0.0, -r.sin());
    product(product(qh, qp), qr)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: Quat, b: Quat, tol: f32) -> bool {
        (Vec4::from(a) - Vec4::from(b)).abs().max_element() < tol
    }
    const I: Quat = Quat::from_xyzw(1.0, 0.0, 0.0, 0.0);
    const J: Quat = Quat::from_xyzw(0.0, 1.0, 0.0, 0.0);
    const K: Quat = Quat::from_xyzw(0.0, 0.0, 1.0, 0.0);

    /// (4.97) is of a unit quaternion: to_mat3 normalises, so any multiple of q (2q, -q, q/3)
    /// is the same rotation, and a hand-computed matrix (90 degrees about z) comes out of 2q.
    #[test]
    fn to_mat3_of_a_non_unit_quaternion_is_its_rotation() {
        let q = from_axis_angle(Vec3::new(1.0, -2.0, 0.5), 1.1).unwrap();
        let m = to_mat3(q).unwrap();
        for k in [2.0f32, -1.0, 1.0 / 3.0, 250.0] {
            let mk = to_mat3(q * k).unwrap();
            assert!(m.abs_diff_eq(mk, 1e-6), "{k}: {mk} vs {m}");
        }
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let z90 = to_mat3(new(2.0 * h, 0.0, 0.0, 2.0 * h)).unwrap();
        let want = Mat3::from_cols(
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
        );
        assert!(z90.abs_diff_eq(want, 1e-6), "{z90}");
        assert_eq!(to_mat3(new(0.0, 0.0, 0.0, 0.0)), None);
    }

    /// from_mat3 returns the representative with w >= 0 on every branch of the
    /// largest-diagonal method (trace > 0, then x, y or z largest), whichever sign went in.
    #[test]
    fn from_mat3_gives_w_non_negative_on_every_branch() {
        let axes = [
            Vec3::new(0.3, 0.2, 0.1),
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::new(1.0, 0.1, -0.2),
            Vec3::new(-0.1, 1.0, 0.3),
            Vec3::new(0.2, -0.3, 1.0),
        ];
        for axis in axes {
            // Angles past pi make w < 0 for the input quaternion; 3.0 rad puts the trace < 0.
            for angle in [0.4f32, 3.0, 3.3, 5.5, -3.0, -0.4] {
                let q = from_axis_angle(axis, angle).unwrap();
                for input in [q, -q] {
                    let m = to_mat3(input).unwrap();
                    let got = from_mat3(&m, 1e-4).unwrap();
                    assert!(got.w >= 0.0, "{axis} {angle}: {got}");
                    let want = if q.w < 0.0 { -q } else { q };
                    assert!(close(got, want, 1e-5), "{axis} {angle}: {got} vs {want}");
                }
            }
        }
    }

    #[test]
    fn units_products_and_norms() {
        assert_eq!(product(I, J), K);
        assert_eq!(product(J, I), -K);
        assert_eq!(product(J, K), I);
        assert_eq!(product(K, I), J);
        assert_eq!(product(I, I), new(-1.0, 0.0, 0.0, 0.0));
        assert_eq!(norm_book(new(1.0, 1.0, 1.0, 1.0)), 4.0);
        let (q1, q2) = (new(1.0, 2.0, 3.0, 4.0), new(0.5, -1.0, 2.0, 0.25));
        let n = norm_book(product(q1, q2));
        assert!((n - 159.375).abs() < 1e-3);
        assert!((n - norm_book(q1) * norm_book(q2)).abs() < 1e-3);
        assert!(close(
            product(q1, inverse(q1).unwrap()),
            Quat::IDENTITY,
            1e-6
        ));
        assert!(
            close(product(q1, q2), q1 * q2, 1e-5),
            "the book's product is Hamilton's"
        );
        assert!(close(
            conjugate(product(q1, q2)),
            product(conjugate(q2), conjugate(q1)),
            1e-5
        ));
        assert!(inverse(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)).is_none());
    }

    #[test]
    fn rotation_by_twice_theta_and_the_matrix() {
        let q = new(45f32.to_radians().cos(), 0.0, 0.0, 45f32.to_radians().sin());
        assert!((rotate(q, Vec3::X).unwrap() - Vec3::Y).length() < 1e-6);
        assert!((rotate(-q, Vec3::X).unwrap() - Vec3::Y).length() < 1e-6);
        let q2 = from_axis_half_angle(Vec3::Z, 45f32.to_radians()).unwrap();
        assert!(close(q, q2, 1e-7));
        assert!(close(
            q2,
            from_axis_angle(Vec3::Z, 90f32.to_radians()).unwrap(),
            1e-7
        ));
        // q² = [cos 2θ, v sin 2θ].
        let t = 0.3f32;
        let q = from_axis_half_angle(Vec3::X, t).unwrap();
        assert!(close(
            product(q, q),
            new((2.0 * t).cos(), (2.0 * t).sin(), 0.0, 0.0),
            1e-6
        ));
        assert!(close(
            pow(q, 3.0).unwrap(),
            new((3.0 * t).cos(), (3.0 * t).sin(), 0.0, 0.0),
            1e-5
        ));
    }

    #[test]
    fn slerp_facts_and_edge_cases() {
        let q2 = new(45f32.to_radians().cos(), 0.0, 0.0, 45f32.to_radians().sin());
        let m = slerp(Quat::IDENTITY, q2, 0.5).unwrap();
        assert!(close(m, new(0.92388, 0.0, 0.0, 0.382683), 1e-5));
        assert!((length(m) - 1.0).abs() < 1e-6);
        assert!(close(
            slerp(Quat::IDENTITY, q2, 0.0).unwrap(),
            Quat::IDENTITY,
            1e-6
        ));
        assert!(close(slerp(Quat::IDENTITY, q2, 1.0).unwrap(), q2, 1e-6));
        // Equal inputs: no NaN.
        let s = slerp(q2, q2, 0.3).unwrap();
        assert!(s.is_finite() && close(s, q2, 1e-6));
        // −q2 is the same rotation: slerp takes the short way to it.
        let s = slerp(Quat::IDENTITY, -q2, 0.5).unwrap();
        assert!(close(s, m, 1e-5));
        assert!(slerp(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0), q2, 0.5).is_none());
    }

    #[test]
    fn exp_log_and_the_book_euler_quaternion() {
        let q = from_axis_half_angle(Vec3::new(1.0, 2.0, -1.0), 0.8).unwrap() * 2.0;
        assert!(close(exp(log(q).unwrap()), q, 1e-5));
        assert_eq!(
            exp(new(0.5, 0.0, 0.0, 0.0)),
            new(0.5f32.exp(), 0.0, 0.0, 0.0)
        );
        assert!(log(new(-1.0, 0.0, 0.0, 0.0)).is_none());
        assert!(log(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)).is_none());
        // Each factor rotates by twice its angle: q_head(h) is a rotation by 2h about y.
        let qh = euler_book(0.3, 0.0, 0.0);
        let m = to_mat3(qh).unwrap();
        assert!(m.abs_diff_eq(Mat3::from_rotation_y(0.6), 1e-6));
        let qr = euler_book(0.0, 0.0, 0.25);
        assert!(to_mat3(qr)
            .unwrap()
            .abs_diff_eq(Mat3::from_rotation_z(-0.5), 1e-6));
    }

    #[test]
    fn squad_passes_through_its_keys_and_stays_unit() {
        let keys: Vec<Quat> = [
            (Vec3::X, 0.0f32),
            (Vec3::Y, 0.6),
            (Vec3::Z, 1.4),
            (Vec3::ONE, 2.0),
        ]
        .iter()
        .map(|&(a, t)| from_axis_angle(a, t).unwrap())
        .collect();
        let s1 = squad_control(keys[0], keys[1], keys[2]).unwrap();
        let s2 = squad_control(keys[1], keys[2], keys[3]).unwrap();
        assert!(close(
            squad(keys[1], keys[2], s1, s2, 0.0).unwrap(),
            keys[1],
            1e-5
        ));
        assert!(close(
            squad(keys[1], keys[2], s1, s2, 1.0).unwrap(),
            keys[2],
            1e-5
        ));
        for i in 0..=10 {
            let q = squad(keys[1], keys[2], s1, s2, i as f32 / 10.0).unwrap();
            assert!((length(q) - 1.0).abs() < 1e-5);
        }
        // Collinear keys on one great circle: the control points are the keys themselves.
        let c = |t: f32| from_axis_angle(Vec3::Z, t).unwrap();
        assert!(close(
            squad_control(c(0.0), c(0.5), c(1.0)).unwrap(),
            c(0.5),
            1e-5
        ));
    }

    fn unit_quat() -> impl Strategy<Value = Quat> {
        (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
            .prop_filter_map("zero", |(x, y, z, w)| {
                Vec4::new(x, y, z, w).try_normalize().map(Quat::from_vec4)
            })
            .prop_filter("tiny", |q| Vec4::from(*q).length() > 0.5)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]
        #[test]
        fn matrix_round_trip_and_sandwich(q in unit_quat(), p in (-5.0f32..5.0, -5.0f32..5.0, -5.0f32..5.0)) {
            let p = Vec3::new(p.0, p.1, p.2);
            let m = to_mat3(q).unwrap();
            prop_assert!(((m * p) - rotate(q, p).unwrap()).length() < 1e-4);
            prop_assert!(((m * p) - (q * p)).length() < 1e-4, "glam agrees");
            let back = from_mat3(&m, 1e-4).unwrap();
            // q and −q are the same rotation.
            prop_assert!(close(back, q, 1e-4) || close(back, -q, 1e-4), "{back:?} vs {q:?}");
        }

        #[test]
        fn slerp_is_unit_and_hits_its_ends(a in unit_quat(), b in unit_quat(), t in 0.0f32..1.0) {
            let s = slerp(a, b, t).unwrap();
            prop_assert!((length(s) - 1.0).abs() < 1e-5);
            let e0 = slerp(a, b, 0.0).unwrap();
            let e1 = slerp(a, b, 1.0).unwrap();
            prop_assert!(close(e0, a, 1e-5));
            prop_assert!(close(e1, b, 1e-4) || close(e1, -b, 1e-4));
            // Constant angular speed: the angle to `a` grows linearly in t.
            let ang = |x: Quat, y: Quat| Vec4::from(x).dot(Vec4::from(y)).abs().min(1.0).acos();
            let total = ang(a, b);
            prop_assert!((ang(a, s) - t * total).abs() < 2e-3);
        }
    }
}
