//! Barycentric coordinates of a point in a triangle (§3.15).
use std::ops::{Add, Mul};

use glam::Vec2;

use super::line::clean_eps;
use super::EPS;

/// `p = uA + vB + wC` with `u + v + w = 1`; the vertices are (1,0,0), (0,1,0), (0,0,1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Barycentric {
    pub u: f32,
    pub v: f32,
    pub w: f32,
}

impl Barycentric {
    /// The book's inside test, closed: `u ∈ [0, 1]`, `v ∈ [0, 1]`, `u + v ≤ 1`.
    pub fn is_inside(&self) -> bool {
        // ERRATUM (3.15): the text writes "y + v ≤ 1" for u + v ≤ 1.
        (0.0..=1.0).contains(&self.u) && (0.0..=1.0).contains(&self.v) && self.u + self.v <= 1.0
    }

    /// Inside with every coordinate allowed down to `−eps`.
    pub fn is_inside_eps(&self, eps: f32) -> bool {
        let eps = clean_eps(eps);
        self.u >= -eps && self.v >= -eps && self.w >= -eps
    }

    /// `f(p) = u·f(A) + v·f(B) + w·f(C)` (3.23), for any vertex attribute.
    pub fn interpolate<T>(&self, fa: T, fb: T, fc: T) -> T
    where
        T: Mul<f32, Output = T> + Add<Output = T>,
    {
        fa * self.u + fb * self.v + fc * self.w
    }
}

/// Barycentric coordinates of `p` in triangle ABC with tolerance [`EPS`].
pub fn barycentric(p: Vec2, a: Vec2, b: Vec2, c: Vec2) -> Option<Barycentric> {
    barycentric_eps(p, a, b, c, EPS)
}

/// Barycentric coordinates of `p` in triangle ABC (§3.15). With `a = A − C`, `b = B − C`,
/// `q = p − C` the book solves the 2×2 Gram system, `d = (a,a)(b,b) − (a,b)²`,
/// `u = ((q,a)(b,b) − (q,b)(a,b))/d`, `v = ((q,b)(a,a) − (q,a)(a,b))/d`. In 2D, Lagrange's
/// identity turns these into the ratios of signed sub-triangle areas used here,
/// `u = det(q, b)/det(a, b)`, `v = det(a, q)/det(a, b)`, which are equal but do not cancel
/// catastrophically on thin triangles. `None` for a degenerate triangle: the sine of its angle
/// at C is at most `eps` (this covers coincident vertices), or input is non-finite.
pub fn barycentric_eps(p: Vec2, a: Vec2, b: Vec2, c: Vec2, eps: f32) -> Option<Barycentric> {
    let eps = clean_eps(eps);
    let (ea, eb, q) = (a - c, b - c, p - c);
    let det = ea.perp_dot(eb); // d = det² by Lagrange's identity
    if !det.is_finite() || det.abs() <= eps * ea.length() * eb.length() {
        return None;
    }
    let u = q.perp_dot(eb) / det;
    // ERRATUM (3.15): the printed v has its sign flipped; v = ((q,b)(a,a) − (q,a)(a,b))/d.
    let v = ea.perp_dot(q) / det;
    let w = 1.0 - u - v;
    (u.is_finite() && v.is_finite() && w.is_finite()).then_some(Barycentric { u, v, w })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn fact18_barycentric_of_quarter_point() {
        let (a, b, c) = (v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0));
        let r = barycentric(v(0.25, 0.25), a, b, c).unwrap();
        assert_eq!((r.u, r.v, r.w), (0.5, 0.25, 0.25));
        assert!(r.is_inside());
        // The misprinted v = ((q,a)(a,b) − (q,b)(a,a))/d gives −0.25.
        let (ea, eb, q) = (a - c, b - c, v(0.25, 0.25) - c);
        let d = ea.dot(ea) * eb.dot(eb) - ea.dot(eb).powi(2);
        let misprint = (q.dot(ea) * ea.dot(eb) - q.dot(eb) * ea.dot(ea)) / d;
        assert_eq!(misprint, -0.25);
    }

    #[test]
    fn fact18_vertices_map_to_unit_coordinates() {
        let (a, b, c) = (v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0));
        let at = |p| barycentric(p, a, b, c).map(|r| (r.u, r.v, r.w));
        assert_eq!(at(a), Some((1.0, 0.0, 0.0)));
        assert_eq!(at(b), Some((0.0, 1.0, 0.0)));
        assert_eq!(at(c), Some((0.0, 0.0, 1.0)));
    }

    #[test]
    fn inside_test_and_interpolation() {
        let (a, b, c) = (v(1.0, 1.0), v(4.0, 2.0), v(2.0, 5.0));
        let out = barycentric(v(0.0, 0.0), a, b, c).unwrap();
        assert!(!out.is_inside() && !out.is_inside_eps(1e-3));
        // Midpoint of edge AB: w = 0, on the boundary, inside (closed).
        let mid = barycentric((a + b) * 0.5, a, b, c).unwrap();
        assert!(mid.w.abs() < 1e-6 && mid.is_inside_eps(1e-6));
        let r = barycentric(v(2.5, 2.5), a, b, c).unwrap();
        assert!(r.interpolate(a, b, c).distance(v(2.5, 2.5)) < 1e-5);
        // A linear function is reproduced exactly: f(x, y) = 2x − y + 3.
        let f = |p: Vec2| 2.0 * p.x - p.y + 3.0;
        assert!((r.interpolate(f(a), f(b), f(c)) - f(v(2.5, 2.5))).abs() < 1e-5);
    }

    #[test]
    fn degenerate_triangles_are_none() {
        let p = v(0.3, 0.3);
        assert_eq!(barycentric(p, v(0.0, 0.0), v(1.0, 1.0), v(2.0, 2.0)), None);
        assert_eq!(barycentric(p, v(1.0, 0.0), v(1.0, 0.0), v(0.0, 1.0)), None);
        assert_eq!(barycentric(p, v(0.0, 0.0), v(0.0, 0.0), v(0.0, 0.0)), None);
        assert_eq!(
            barycentric(p, v(f32::NAN, 0.0), v(1.0, 0.0), v(0.0, 1.0)),
            None
        );
    }
}
