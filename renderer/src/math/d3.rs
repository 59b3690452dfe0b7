//! 3D transforms (ch. 4): scale, reflections, rotations about the axes (the book's clockwise
//! matrices and glam's counter-clockwise ones), shears, reflection about a plane, rotation
//! about an arbitrary axis, the Euler transform with angle extraction, rigid-body inverse, the
//! normal matrix, parallel and canonical perspective projections, and changes of frame.
use super::{mat3_rows, mat4_rows, EPS};
use glam::{Mat3, Mat4, Vec3, Vec4};

/// `diag(λ, μ, ν)`.
pub fn scale(s: Vec3) -> Mat3 {
    Mat3::from_diagonal(s)
}

/// Reflections about the coordinate planes: `R_xy = diag(1,1,−1)` etc.
pub fn reflect_xy() -> Mat3 {
    scale(Vec3::new(1.0, 1.0, -1.0))
}
pub fn reflect_yz() -> Mat3 {
    scale(Vec3::new(-1.0, 1.0, 1.0))
}
pub fn reflect_xz() -> Mat3 {
    scale(Vec3::new(1.0, -1.0, 1.0))
}

/// The book's `R_x(φ)` (4.2, clockwise): rows (1,0,0), (0,c,s), (0,−s,c).
pub fn rotate_x_cw(phi: f32) -> Mat3 {
    let (s, c) = phi.sin_cos();
    mat3_rows([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
}
/// The book's `R_y(φ)`: rows (c,0,−s), (0,1,0), (s,0,c).
pub fn rotate_y_cw(phi: f32) -> Mat3 {
    let (s, c) = phi.sin_cos();
    mat3_rows([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
}
/// The book's `R_z(φ)`: rows (c,s,0), (−s,c,0), (0,0,1).
pub fn rotate_z_cw(phi: f32) -> Mat3 {
    let (s, c) = phi.sin_cos();
    mat3_rows([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
}
/// Counter-clockwise (right-handed) rotations: glam's `Mat3::from_rotation_*`.
pub fn rotate_x_ccw(phi: f32) -> Mat3 {
    Mat3::from_rotation_x(phi)
}
pub fn rotate_y_ccw(phi: f32) -> Mat3 {
    Mat3::from_rotation_y(phi)
}
pub fn rotate_z_ccw(phi: f32) -> Mat3 {
    Mat3::from_rotation_z(phi)
}

/// The shear `H_ij(λ)`: coordinate `i` gains `λ·(coordinate j)` (`i ≠ j`, 0 = x, 1 = y, 2 = z);
/// e.g. `shear(0, 2, λ)` is the book's `H_xz(λ)`, `x' = x + λz`. `None` for i = j or i, j > 2.
pub fn shear(i: usize, j: usize, lambda: f32) -> Option<Mat3> {
    if i == j || i > 2 || j > 2 {
        return None;
    }
    let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    r[i][j] = lambda;
    Some(mat3_rows(r))
}

/// Reflection about the plane `(p,n) = 0` through the origin: `I − 2n̂n̂ᵀ`. `None` for n = 0.
pub fn reflect_plane(n: Vec3) -> Option<Mat3> {
    let n = n.try_normalize()?;
    Some(Mat3::IDENTITY - outer(n, n) * 2.0)
}

/// The same reflection built the book's way (4.3): rotate n into the xz plane about x, onto the
/// x axis about y, reflect with `R_yz`, rotate back. `None` where the recipe breaks down
/// (n = 0, or n along x so that √(n_y² + n_z²) = 0).
// ERRATUM (4.3): the printed composite R_x(φ)R_y(ψ)R_yz R_y(−ψ)R_x(−φ) is in the wrong order
// for column vectors; it is R_x(−φ)R_y(−ψ)·R_yz·R_y(ψ)R_x(φ).
pub fn reflect_plane_by_rotations(n: Vec3) -> Option<Mat3> {
    let n = n.try_normalize()?;
    let r = (n.y * n.y + n.z * n.z).sqrt();
    if r < EPS {
        return None;
    }
    // cos φ = n_z/r, sin φ = −n_y/r; sin ψ = −r, cos ψ = n_x (clockwise matrices).
    let phi = (-n.y / r).atan2(n.z / r);
    let psi = (-r).atan2(n.x);
    Some(rotate_x_cw(-phi) * rotate_y_cw(-psi) * reflect_yz() * rotate_y_cw(psi) * rotate_x_cw(phi))
}

/// Rotation by φ about the unit axis `l`, **counter-clockwise** (right-handed) looking from the
/// tip of `l` — the book's closed form (4.38), Rodrigues' matrix: about z by 90° it sends x to
/// y. `None` for a zero axis.
// ERRATUM (4.4): the book's compact form I + sin φ·S + (1 − cos φ)·S² with its S is (4.38)
// for −φ (the clockwise sense of its axis matrices); see `rotate_axis_cw`.
pub fn rotate_axis_ccw(l: Vec3, phi: f32) -> Option<Mat3> {
    let l = l.try_normalize()?;
    let (s, c) = phi.sin_cos();
    let k = 1.0 - c;
    Some(mat3_rows([
        [
            c + k * l.x * l.x,
            k * l.x * l.y - l.z * s,
            k * l.x * l.z + l.y * s,
        ],
        [
            k * l.x * l.y + l.z * s,
            c + k * l.y * l.y,
            k * l.y * l.z - l.x * s,
        ],
        [
            k * l.x * l.z - l.y * s,
            k * l.y * l.z + l.x * s,
            c + k * l.z * l.z,
        ],
    ]))
}

/// The book's compact form `I + sin φ·S + (1 − cos φ)·S²`, `S = [[0, l_z, −l_y], [−l_z, 0, l_x],
/// [l_y, −l_x, 0]]`: rotation by φ about `l`, **clockwise** (the sense of `rotate_*_cw`).
pub fn rotate_axis_cw(l: Vec3, phi: f32) -> Option<Mat3> {
    let l = l.try_normalize()?;
    let s = mat3_rows([[0.0, l.z, -l.y], [-l.z, 0.0, l.x], [l.y, -l.x, 0.0]]);
    Some(Mat3::IDENTITY + s * phi.sin() + s * s * (1.0 - phi.cos()))
}

/// The book's Euler transform (4.5) for head h (about y), pitch p (about x) and roll r (about
/// −z): `E(h,p,r) = R_z(−r)·R_x(p)·R_y(h)` with the clockwise axis matrices.
pub fn euler(h: f32, p: f32, r: f32) -> Mat3 {
    rotate_z_cw(-r) * rotate_x_cw(p) * rotate_y_cw(h)
}

/// The closed form of [`euler`] (4.42), entry by entry.
pub fn euler_closed_form(h: f32, p: f32, r: f32) -> Mat3 {
    let (sh, ch) = h.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sr, cr) = r.sin_cos();
    mat3_rows([
        [cr * ch - sr * sp * sh, -sr * cp, -sh * cr - sr * sp * ch],
        [sr * ch + cr * sp * sh, cr * cp, -sr * sh + cr * sp * ch],
        [cp * sh, -sp, cp * ch],
    ])
}

/// Euler angles recovered from `E`, or the reason they are not unique.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EulerAngles {
    /// (h, p, r) with p in [−π/2, π/2].
    Unique { h: f32, p: f32, r: f32 },
    /// cos p = 0 (gimbal lock): only r + h (p = π/2) or r − h (p = −π/2) is determined; the
    /// returned angles take h = 0.
    GimbalLock { h: f32, p: f32, r: f32 },
}

/// Extracts (h, p, r) from an Euler matrix: `p = −asin(e32)`, `r = atan2(−e12, e22)`,
/// `h = atan2(e31, e33)`; in gimbal lock, h = 0 and r comes from the first column.
// ERRATUM (4.5): the book extracts p from e22; it is e32 = −sin p. Also the gimbal-lock matrix's
// (2,3) entry is +cos(r+h), printed as −cos(r+h).
pub fn euler_angles(e: &Mat3, tol: f32) -> EulerAngles {
    // glam: col(j)[i] = e_(i+1)(j+1).
    let at = |i: usize, j: usize| e.col(j - 1)[i - 1];
    let sp = (-at(3, 2)).clamp(-1.0, 1.0);
    let p = sp.asin();
    if (1.0 - sp.abs()) > tol {
        EulerAngles::Unique {
            h: at(3, 1).atan2(at(3, 3)),
            p,
            r: (-at(1, 2)).atan2(at(2, 2)),
        }
    } else {
        // With h = 0: e11 = cos r, e21 = sin r.
        EulerAngles::GimbalLock {
            h: 0.0,
            p,
            r: at(2, 1).atan2(at(1, 1)),
        }
    }
}

/// Inverse of a rigid-body transform (rotation and translation only): `[Rᵀ, −Rᵀt]`, without a
/// general matrix inverse. `None` if the upper 3×3 is not orthonormal within `EPS·10`.
pub fn rigid_inverse(m: &Mat4) -> Option<Mat4> {
    let r = Mat3::from_mat4(*m);
    if !is_orthonormal(&r, EPS * 10.0) || m.row(3) != Vec4::W {
        return None;
    }
    let rt = r.transpose();
    let t = m.w_axis.truncate();
    Some(Mat4::from_cols(
        rt.x_axis.extend(0.0),
        rt.y_axis.extend(0.0),
        rt.z_axis.extend(0.0),
        (-(rt * t)).extend(1.0),
    ))
}

/// The matrix normals transform with under `m` (4.8): `(Mᵀ)⁻¹` of the upper 3×3 (renormalise
/// the results). `None` when the 3×3 is singular.
pub fn normal_matrix(m: &Mat4) -> Option<Mat3> {
    let a = Mat3::from_mat4(*m);
    if a.determinant().abs() < EPS * EPS || !a.determinant().is_finite() {
        return None;
    }
    Some(a.transpose().inverse())
}

/// Parallel projection onto the plane `(p,n) + d = 0` along direction `l` (4.9.1):
/// `p' = p − ((p,n) + d)/(l,n)·l`. `None` when `l` is parallel to the plane.
pub fn parallel_projection(n: Vec3, d: f32, l: Vec3) -> Option<Mat4> {
    let ln = l.dot(n);
    if ln.abs() < EPS || !ln.is_finite() || !d.is_finite() {
        return None;
    }
    let a = Mat3::IDENTITY - outer(l, n) * (1.0 / ln);
    Some(Mat4::from_cols(
        a.x_axis.extend(0.0),
        a.y_axis.extend(0.0),
        a.z_axis.extend(0.0),
        (-l * (d / ln)).extend(1.0),
    ))
}

/// The canonical parallel projection along z onto the xy plane: `diag(1, 1, 0, 1)`.
pub fn canonical_parallel() -> Mat4 {
    Mat4::from_diagonal(Vec4::new(1.0, 1.0, 0.0, 1.0))
}

/// The canonical perspective with centre (0,0,1) onto the xy plane (4.9.2):
/// `(x, y, z, 1) ↦ (x, y, z, 1 − z)`, i.e. `x' = x/(1−z)` etc. Points at z = 1 get w = 0.
pub fn canonical_perspective() -> Mat4 {
    mat4_rows([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, -1.0, 1.0],
    ])
}

/// The change to the frame with origin `p0` and right-handed orthonormal axes `e` (4.10):
/// `p' = R(p − p0)` where R's rows are the axes. `None` unless the axes are orthonormal and
/// right-handed (within `EPS·10`).
pub fn to_frame(p0: Vec3, e: [Vec3; 3]) -> Option<Mat4> {
    let r = Mat3::from_cols(e[0], e[1], e[2]).transpose();
    if !is_orthonormal(&r, EPS * 10.0) || r.determinant() < 0.0 {
        return None;
    }
    Some(Mat4::from_mat3(r) * Mat4::from_translation(-p0))
}

/// `a·bᵀ`.
pub fn outer(a: Vec3, b: Vec3) -> Mat3 {
    Mat3::from_cols(a * b.x, a * b.y, a * b.z)
}

pub fn is_orthonormal(m: &Mat3, tol: f32) -> bool {
    let p = *m * m.transpose();
    (p - Mat3::IDENTITY)
        .to_cols_array()
        .iter()
        .all(|x| x.abs() <= tol)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Mat3, b: &Mat3, tol: f32) -> bool {
        (*a - *b).to_cols_array().iter().all(|x| x.abs() < tol)
    }

    #[test]
    fn axis_rotations_are_clockwise_and_orthogonal() {
        let q = 90f32.to_radians();
        assert!((rotate_z_cw(q) * Vec3::X - -Vec3::Y).length() < 1e-6);
        assert!((rotate_z_ccw(q) * Vec3::X - Vec3::Y).length() < 1e-6);
        assert!((rotate_x_cw(q) * Vec3::Y - -Vec3::Z).length() < 1e-6);
        assert!((rotate_y_cw(q) * Vec3::Z - -Vec3::X).length() < 1e-6);
        for phi in [0.4f32, -2.0] {
            for (cw, ccw) in [
                (rotate_x_cw(phi), rotate_x_ccw(-phi)),
                (rotate_y_cw(phi), rotate_y_ccw(-phi)),
                (rotate_z_cw(phi), rotate_z_ccw(-phi)),
            ] {
                assert!(close(&cw, &ccw, 1e-6));
                assert!(close(&cw.inverse(), &cw.transpose(), 1e-6));
            }
        }
    }

    #[test]
    fn shears_and_reflections() {
        let h = shear(0, 2, 0.5).unwrap();
        assert_eq!(h * Vec3::new(1.0, 2.0, 4.0), Vec3::new(3.0, 2.0, 4.0));
        assert!(close(&h.inverse(), &shear(0, 2, -0.5).unwrap(), 1e-6));
        assert!(shear(1, 1, 1.0).is_none() && shear(3, 0, 1.0).is_none());
        for r in [reflect_xy(), reflect_yz(), reflect_xz()] {
            assert_eq!(r.determinant(), -1.0);
            assert_eq!(r * r, Mat3::IDENTITY);
        }
    }

    #[test]
    fn reflection_about_a_plane_equals_the_composite_of_rotations() {
        let n = Vec3::new(2.0, 3.0, 6.0) / 7.0;
        let want = mat3_rows([
            [0.8367, -0.2449, -0.4898],
            [-0.2449, 0.6327, -0.7347],
            [-0.4898, -0.7347, -0.4694],
        ]);
        assert!(close(&reflect_plane(n).unwrap(), &want, 1e-4));
        assert!(close(&reflect_plane_by_rotations(n).unwrap(), &want, 1e-4));
        // The two steps of 4.3: n → (n_x, 0, r) → (1, 0, 0).
        let r = (n.y * n.y + n.z * n.z).sqrt();
        let phi = (-n.y / r).atan2(n.z / r);
        let n1 = rotate_x_cw(phi) * n;
        assert!((n1 - Vec3::new(n.x, 0.0, r)).length() < 1e-6);
        let n2 = rotate_y_cw((-r).atan2(n.x)) * n1;
        assert!((n2 - Vec3::X).length() < 1e-6, "{n2}");
        assert!(reflect_plane_by_rotations(Vec3::X).is_none());
        assert!(reflect_plane(Vec3::ZERO).is_none());
    }

    #[test]
    fn rodrigues_is_counter_clockwise_and_the_compact_form_clockwise() {
        let q = 90f32.to_radians();
        let r = rotate_axis_ccw(Vec3::Z, q).unwrap();
        assert!((r * Vec3::X - Vec3::Y).length() < 1e-6);
        let r = rotate_axis_ccw(Vec3::ONE, 120f32.to_radians()).unwrap();
        assert!((r * Vec3::X - Vec3::Y).length() < 1e-6);
        assert!(is_orthonormal(&r, 1e-6) && (r.determinant() - 1.0).abs() < 1e-6);
        for (l, phi) in [(Vec3::new(1.0, -2.0, 0.5), 0.8f32), (Vec3::Y, -2.2)] {
            let ccw = rotate_axis_ccw(l, phi).unwrap();
            let glam = Mat3::from_axis_angle(l.normalize(), phi);
            assert!(close(&ccw, &glam, 1e-5));
            assert!(close(
                &rotate_axis_cw(l, phi).unwrap(),
                &ccw.transpose(),
                1e-5
            ));
        }
        assert!(close(
            &rotate_axis_cw(Vec3::Z, 0.6).unwrap(),
            &rotate_z_cw(0.6),
            1e-6
        ));
        assert!(rotate_axis_ccw(Vec3::ZERO, 1.0).is_none());
    }

    #[test]
    fn euler_closed_form_extraction_and_gimbal_lock() {
        for (h, p, r) in [(0.3f32, -0.4f32, 1.1f32), (-2.0, 1.2, 0.2), (0.0, 0.0, 0.0)] {
            let e = euler(h, p, r);
            assert!(close(&e, &euler_closed_form(h, p, r), 1e-6));
            assert!(close(&(e * e.transpose()), &Mat3::IDENTITY, 1e-6));
            match euler_angles(&e, 1e-6) {
                EulerAngles::Unique {
                    h: h2,
                    p: p2,
                    r: r2,
                } => {
                    assert!((h - h2).abs() < 1e-4 && (p - p2).abs() < 1e-4 && (r - r2).abs() < 1e-4)
                }
                g => panic!("unexpected {g:?}"),
            }
        }
        let half = std::f32::consts::FRAC_PI_2;
        let a = euler(0.2, half, 0.4);
        assert!(close(&a, &euler(0.5, half, 0.1), 1e-6));
        // ERRATUM: entry (2,3) is +cos(r + h).
        assert!((a.col(2)[1] - 0.6f32.cos()).abs() < 1e-6);
        match euler_angles(&a, 1e-5) {
            EulerAngles::GimbalLock { h, p, r } => {
                assert_eq!(h, 0.0);
                assert!((p - half).abs() < 2e-3);
                assert!(close(&euler(h, half, r), &a, 1e-5));
            }
            u => panic!("expected gimbal lock, got {u:?}"),
        }
    }

    #[test]
    fn rigid_inverse_normal_matrix_and_frames() {
        let m = Mat4::from_mat3(rotate_axis_ccw(Vec3::new(1.0, 2.0, 3.0), 0.7).unwrap())
            * Mat4::from_translation(Vec3::new(4.0, -1.0, 2.0));
        let inv = rigid_inverse(&m).unwrap();
        let id = inv * m;
        assert!(id.abs_diff_eq(Mat4::IDENTITY, 1e-5));
        assert!(rigid_inverse(&Mat4::from_scale(Vec3::splat(2.0))).is_none());
        // Fact 25: M = diag(2,1,1), plane x + y = 0.
        let n = normal_matrix(&Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0))).unwrap()
            * Vec3::new(1.0, 1.0, 0.0);
        assert!((n - Vec3::new(0.5, 1.0, 0.0)).length() < 1e-6);
        assert!(n.dot(Vec3::new(2.0, -1.0, 0.0)).abs() < 1e-6);
        assert!(normal_matrix(&Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))).is_none());
        let f = to_frame(Vec3::new(1.0, 2.0, 3.0), [Vec3::Y, Vec3::Z, Vec3::X]).unwrap();
        assert!(
            (f.transform_point3(Vec3::new(1.0, 3.0, 3.0)) - Vec3::X).length() < 1e-6,
            "the origin's +y is the frame's first axis"
        );
        assert!(to_frame(Vec3::ZERO, [Vec3::Y, Vec3::X, Vec3::Z]).is_none());
    }

    #[test]
    fn projections() {
        // Fact 24.
        let c = canonical_perspective() * Vec4::new(2.0, 4.0, -1.0, 1.0);
        assert_eq!(c.w, 2.0);
        assert_eq!(c.truncate() / c.w, Vec3::new(1.0, 2.0, -0.5));
        assert_eq!(
            (canonical_perspective() * Vec4::new(1.0, 1.0, 1.0, 1.0)).w,
            0.0
        );
        assert_eq!(
            canonical_parallel().transform_point3(Vec3::new(1.0, 2.0, 3.0)),
            Vec3::new(1.0, 2.0, 0.0)
        );
        // Onto the plane z = 2 along (1, 0, 1): lands on the plane, moved along l.
        let (n, d, l) = (Vec3::Z, -2.0, Vec3::new(1.0, 0.0, 1.0));
        let m = parallel_projection(n, d, l).unwrap();
        let p = Vec3::new(0.0, 5.0, 7.0);
        let q = m.transform_point3(p);
        assert!((q.dot(n) + d).abs() < 1e-6);
        assert!((q - p).cross(l).length() < 1e-6);
        assert_eq!(q, Vec3::new(-5.0, 5.0, 2.0));
        assert!(parallel_projection(Vec3::Z, 0.0, Vec3::X).is_none());
    }
}
