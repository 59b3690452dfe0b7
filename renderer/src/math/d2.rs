//! 2D transforms (ch. 2): scale, reflections, rotation (both senses), shears, rotation as three
//! shears, reflection about a line, and 3×3 homogeneous forms with translation.
use super::{mat2_rows, EPS};
use glam::{Mat2, Mat3, Vec2};

/// Non-uniform scale `diag(λ, μ)`.
pub fn scale(lambda: f32, mu: f32) -> Mat2 {
    Mat2::from_diagonal(Vec2::new(lambda, mu))
}

/// Reflection about the x axis, `R_x = diag(1, −1)`.
pub fn reflect_x_axis() -> Mat2 {
    scale(1.0, -1.0)
}

/// Reflection about the y axis, `R_y = diag(−1, 1)`.
pub fn reflect_y_axis() -> Mat2 {
    scale(-1.0, 1.0)
}

/// The book's rotation (2.3.3), **clockwise** by φ: `[[cos φ, sin φ], [−sin φ, cos φ]]`.
pub fn rotate_cw(phi: f32) -> Mat2 {
    let (s, c) = phi.sin_cos();
    mat2_rows([[c, s], [-s, c]])
}

/// Counter-clockwise rotation by φ (glam's and the usual mathematical sense).
pub fn rotate_ccw(phi: f32) -> Mat2 {
    Mat2::from_angle(phi)
}

/// Shear along x: `x' = x + λy`.
pub fn shear_x(lambda: f32) -> Mat2 {
    mat2_rows([[1.0, lambda], [0.0, 1.0]])
}

/// Shear along y: `y' = y + λx`.
pub fn shear_y(lambda: f32) -> Mat2 {
    mat2_rows([[1.0, 0.0], [lambda, 1.0]])
}

/// The shear factors (λ, μ, ν) with `rotate_cw(φ) = shear_x(λ)·shear_y(μ)·shear_x(ν)`:
/// μ = −sin φ, λ = ν = tan(φ/2). `None` where sin φ = 0 (φ = kπ: no such factorisation needed
/// for 0, and none exists for π).
// ERRATUM (2.3.4): the book's last line reads "λ = μ = tan φ/2"; it is λ = ν.
pub fn rotation_as_shears(phi: f32) -> Option<(f32, f32, f32)> {
    let s = phi.sin();
    if s.abs() < EPS {
        return None;
    }
    let t = (1.0 - phi.cos()) / s;
    Some((t, -s, t))
}

/// Reflection about the line through the origin with normal `n`: the book's composite
/// `R_−φ·R_x·R_φ`, which is `I − 2nnᵀ`. `None` for a zero normal.
pub fn reflect_line_through_origin(n: Vec2) -> Option<Mat2> {
    let n = n.try_normalize()?;
    Some(mat2_rows([
        [n.y * n.y - n.x * n.x, -2.0 * n.x * n.y],
        [-2.0 * n.x * n.y, n.x * n.x - n.y * n.y],
    ]))
}

/// A linear map as a 3×3 homogeneous matrix.
pub fn homogeneous(m: Mat2) -> Mat3 {
    Mat3::from_mat2(m)
}

/// Translation by `t` (2.4).
// ERRATUM (2.4): the book prints T_A with zeros on the diagonal.
pub fn translate(t: Vec2) -> Mat3 {
    Mat3::from_translation(t)
}

/// Rotation about point `a`, clockwise (the book's sense): `T_a·R_φ·T_−a`; it fixes `a`.
pub fn rotate_cw_about(a: Vec2, phi: f32) -> Mat3 {
    translate(a) * homogeneous(rotate_cw(phi)) * translate(-a)
}

/// Reflection about the line `(p,n) + d = 0` (any n ≠ 0): `p' = p − 2((p,n̂) + d̂)n̂`.
/// `None` for a zero normal.
// ERRATUM (2.4, eq. 2.94): the printed translation column ((n_x²−n_y²)d/n_x, 2n_x n_y d/n_x)
// does not fix the line's points; the correct column is (−2d n_x, −2d n_y) for unit n.
pub fn reflect_line(n: Vec2, d: f32) -> Option<Mat3> {
    let len = n.length();
    if len < EPS || !len.is_finite() || !d.is_finite() {
        return None;
    }
    let (n, d) = (n / len, d / len);
    let r = reflect_line_through_origin(n)?;
    Some(translate(-2.0 * d * n) * homogeneous(r))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close2(a: Mat2, b: Mat2, tol: f32) -> bool {
        (a - b).to_cols_array().iter().all(|x| x.abs() < tol)
    }

    #[test]
    fn rotation_is_clockwise_in_the_book_and_counter_clockwise_in_glam() {
        let r = rotate_cw(90f32.to_radians());
        assert!((r * Vec2::X - Vec2::new(0.0, -1.0)).length() < 1e-6);
        assert!((r * Vec2::Y - Vec2::X).length() < 1e-6);
        assert!((rotate_ccw(90f32.to_radians()) * Vec2::X - Vec2::Y).length() < 1e-6);
        for phi in [0.3f32, -1.2, 2.9] {
            let r = rotate_cw(phi);
            assert!((r.determinant() - 1.0).abs() < 1e-6);
            assert!(close2(r.inverse(), r.transpose(), 1e-6));
            assert!(close2(r.transpose(), rotate_cw(-phi), 1e-6));
            assert!(close2(rotate_cw(phi), rotate_ccw(-phi), 1e-6));
        }
    }

    #[test]
    fn three_shears_make_a_rotation() {
        let (l, m, n) = rotation_as_shears(0.7).unwrap();
        let r = shear_x(l) * shear_y(m) * shear_x(n);
        assert!(close2(
            r,
            mat2_rows([[0.7648, 0.6442], [-0.6442, 0.7648]]),
            1e-4
        ));
        for phi in [0.1f32, 1.0, 2.0, -2.5, 3.0] {
            let (l, m, n) = rotation_as_shears(phi).unwrap();
            assert_eq!(l, n);
            assert!(close2(
                shear_x(l) * shear_y(m) * shear_x(n),
                rotate_cw(phi),
                1e-5
            ));
        }
        assert!(rotation_as_shears(0.0).is_none());
        assert!(rotation_as_shears(std::f32::consts::PI).is_none());
        assert!(close2(shear_x(0.4).inverse(), shear_x(-0.4), 1e-6));
    }

    #[test]
    fn reflection_about_a_line_through_the_origin() {
        let n = Vec2::new(0.6, 0.8);
        let r = reflect_line_through_origin(n).unwrap();
        assert!(close2(r, mat2_rows([[0.28, -0.96], [-0.96, -0.28]]), 1e-6));
        let outer = Mat2::from_cols(n * n.x, n * n.y);
        assert!(close2(r, Mat2::IDENTITY - outer * 2.0, 1e-6));
        assert!((r.determinant() + 1.0).abs() < 1e-6);
        assert!(close2(r * r, Mat2::IDENTITY, 1e-6));
        // The book's composite R_−φ R_x R_φ with cos φ = n_y, sin φ = −n_x (clockwise matrices).
        let phi = (-n.x).atan2(n.y);
        let composite = rotate_cw(-phi) * reflect_x_axis() * rotate_cw(phi);
        assert!(close2(composite, r, 1e-6));
        assert!(reflect_line_through_origin(Vec2::ZERO).is_none());
    }

    #[test]
    fn reflection_about_a_general_line_fixes_the_line() {
        let (n, d) = (Vec2::new(0.6, 0.8), -2.0);
        let m = reflect_line(n, d).unwrap();
        let p = m.transform_point2(Vec2::new(3.0, 1.0));
        assert!((p - Vec2::new(2.28, 0.04)).length() < 1e-5, "{p}");
        for t in [-3.0f32, 0.0, 5.0] {
            // Points on the line: p0 = −d·n plus any multiple of the direction.
            let q = -d * n + t * Vec2::new(-n.y, n.x);
            assert!((m.transform_point2(q) - q).length() < 1e-5);
        }
        // A non-unit normal describes the same line.
        let m2 = reflect_line(n * 5.0, d * 5.0).unwrap();
        assert!((m2.transform_point2(Vec2::new(3.0, 1.0)) - p).length() < 1e-5);
        assert!(reflect_line(Vec2::ZERO, 1.0).is_none());
        assert!(reflect_line(Vec2::X, f32::NAN).is_none());
    }

    #[test]
    fn rotation_about_a_point_fixes_it() {
        let a = Vec2::new(1.0, 1.0);
        let m = rotate_cw_about(a, 90f32.to_radians());
        assert!((m.transform_point2(a) - a).length() < 1e-6);
        assert!((m.transform_point2(Vec2::new(2.0, 1.0)) - Vec2::new(1.0, 0.0)).length() < 1e-6);
        // Homogeneous affine matrices are closed under product: last row stays (0, 0, 1).
        let p = m * translate(Vec2::new(3.0, -2.0)) * homogeneous(scale(2.0, 0.5));
        assert_eq!(p.row(2), glam::Vec3::Z);
    }

    #[test]
    fn scale_and_axis_reflections() {
        let s = scale(2.0, 4.0);
        assert!(close2(s.inverse(), scale(0.5, 0.25), 1e-7));
        assert!(s.determinant() > 0.0);
        assert_eq!(reflect_x_axis() * Vec2::new(1.0, 2.0), Vec2::new(1.0, -2.0));
        assert_eq!(reflect_y_axis() * Vec2::new(1.0, 2.0), Vec2::new(-1.0, 2.0));
        // det(αA) = α² det A for 2×2 (ERRATUM 2.1: the book prints α det A).
        let a = mat2_rows([[1.0, 2.0], [3.0, 5.0]]);
        assert!(((a * 3.0).determinant() - 9.0 * a.determinant()).abs() < 1e-5);
    }
}
