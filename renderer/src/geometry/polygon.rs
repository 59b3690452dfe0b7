//! Triangle and polygon area (§3.5), the convexity test (§3.10) and point in polygon (§3.11).
//! A polygon is a slice of vertices, closed implicitly (the last joins the first).
use glam::Vec2;

use super::line::clean_eps;
use super::EPS;

/// Signed area of triangle abc, `½·det[[b − a], [c − a]]`: positive for counter-clockwise
/// order (y up). Non-finite input propagates.
pub fn triangle_signed_area(a: Vec2, b: Vec2, c: Vec2) -> f32 {
    0.5 * (b - a).perp_dot(c - a)
}

/// Area of triangle abc (§3.5, determinant form).
pub fn triangle_area(a: Vec2, b: Vec2, c: Vec2) -> f32 {
    triangle_signed_area(a, b, c).abs()
}

/// Area by Heron's formula `sqrt(p(p − l_a)(p − l_b)(p − l_c))`, kept for comparison: it needs
/// three square roots and loses precision on thin triangles, where rounding may make the
/// product negative; that reads as area 0.
pub fn triangle_area_heron(a: Vec2, b: Vec2, c: Vec2) -> f32 {
    let (la, lb, lc) = (b.distance(c), c.distance(a), a.distance(b));
    let p = 0.5 * (la + lb + lc);
    let prod = p * (p - la) * (p - lb) * (p - lc);
    if prod < 0.0 {
        0.0
    } else {
        prod.sqrt()
    }
}

/// Signed area of a simple polygon (§3.5, shoelace): `½ Σ det(p_i − a, p_{i+1} − a)` with the
/// reference point `a = p_0`, which keeps the products small. Positive for counter-clockwise
/// order; 0 for fewer than 3 vertices.
pub fn polygon_signed_area(poly: &[Vec2]) -> f32 {
    let Some((&a, rest)) = poly.split_first() else {
        return 0.0;
    };
    let twice: f32 = rest.windows(2).map(|w| (w[0] - a).perp_dot(w[1] - a)).sum();
    0.5 * twice
}

/// Area of a simple polygon.
pub fn polygon_area(poly: &[Vec2]) -> f32 {
    polygon_signed_area(poly).abs()
}

/// Convexity test (§3.10 `isPolyConvex`) with tolerance [`EPS`].
pub fn is_convex(poly: &[Vec2]) -> Option<bool> {
    is_convex_eps(poly, EPS)
}

/// A polygon is convex iff, for every edge line, all vertices lie in one closed half-plane.
/// Vertices within `eps` of an edge line are ignored, so collinear vertices are allowed (and
/// all-collinear vertices count as convex). Zero-length edges are skipped. O(n²), like the book.
/// `None` for fewer than 3 vertices or a non-finite one.
pub fn is_convex_eps(poly: &[Vec2], eps: f32) -> Option<bool> {
    let eps = clean_eps(eps);
    if poly.len() < 3 || !poly.iter().all(|p| p.is_finite()) {
        return None;
    }
    let prevs = poly.iter().cycle().skip(poly.len() - 1);
    for (&prev, &cur) in prevs.zip(poly) {
        let dir = cur - prev;
        let Some(n) = Vec2::new(dir.y, -dir.x).try_normalize() else {
            continue;
        };
        let (mut pos, mut neg) = (false, false);
        for &p in poly {
            let dp = n.dot(p - cur);
            pos |= dp > eps;
            neg |= dp < -eps;
        }
        if pos && neg {
            return Some(false);
        }
    }
    Some(true)
}

/// Point in polygon by crossing parity (§3.11 `ptInPoly`), for any simple polygon, convex or
/// not. A horizontal ray toward +x; edge (i, j) counts when `y_i ≤ y < y_j` or `y_j ≤ y < y_i`
/// and the crossing lies right of the point. This half-open rule treats vertices on the ray as
/// slightly above it, so none counts twice and horizontal edges never count. On the boundary:
/// points on bottom and left edges are inside, on top and right edges outside (so squares
/// tiling the plane own each boundary point once). `false` for fewer than 3 vertices; a NaN
/// point is outside.
pub fn point_in_polygon(poly: &[Vec2], pt: Vec2) -> bool {
    let Some(&last) = poly.last() else {
        return false;
    };
    if poly.len() < 3 {
        return false;
    }
    let mut inside = false;
    let mut pj = last;
    for &pi in poly {
        let spans = (pi.y <= pt.y && pt.y < pj.y) || (pj.y <= pt.y && pt.y < pi.y);
        // y_i ≠ y_j whenever `spans` holds, so the division is safe.
        if spans && pt.x < (pj.x - pi.x) * (pt.y - pi.y) / (pj.y - pi.y) + pi.x {
            inside = !inside;
        }
        pj = pi;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    fn square4() -> [Vec2; 4] {
        [v(0.0, 0.0), v(4.0, 0.0), v(4.0, 4.0), v(0.0, 4.0)]
    }

    /// The book's `signedPolyArea`: ½ Σ x_i (y_{i+1} − y_{i−1}), cyclic.
    fn book_signed_poly_area(p: &[Vec2]) -> f32 {
        let n = p.len();
        0.5 * (0..n)
            .map(|i| p[i].x * (p[(i + 1) % n].y - p[(i + n - 1) % n].y))
            .sum::<f32>()
    }

    #[test]
    fn fact12_signed_polygon_area() {
        let sq = square4();
        assert_eq!(polygon_signed_area(&sq), 16.0);
        let mut rev = sq;
        rev.reverse();
        assert_eq!(polygon_signed_area(&rev), -16.0);
        let tri = [v(0.0, 0.0), v(4.0, 0.0), v(0.0, 3.0)];
        assert_eq!(polygon_signed_area(&tri), 6.0);
        let l_hex = [
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ];
        assert_eq!(polygon_signed_area(&l_hex), 3.0);
        for p in [&sq[..], &rev, &tri, &l_hex] {
            assert_eq!(polygon_signed_area(p), book_signed_poly_area(p));
        }
    }

    #[test]
    fn degenerate_polygons_have_zero_area() {
        assert_eq!(polygon_signed_area(&[]), 0.0);
        assert_eq!(polygon_signed_area(&[v(1.0, 1.0), v(2.0, 3.0)]), 0.0);
        assert_eq!(polygon_area(&[v(0.0, 0.0), v(1.0, 1.0), v(2.0, 2.0)]), 0.0);
    }

    #[test]
    fn triangle_area_determinant_matches_heron() {
        let (a, b, c) = (v(0.0, 0.0), v(4.0, 0.0), v(0.0, 3.0));
        assert_eq!(triangle_signed_area(a, b, c), 6.0);
        assert_eq!(triangle_signed_area(a, c, b), -6.0);
        assert!((triangle_area_heron(a, b, c) - 6.0).abs() < 1e-5);
        let (a, b, c) = (v(-1.3, 0.2), v(2.1, 1.7), v(0.4, -2.2));
        assert!((triangle_area_heron(a, b, c) - triangle_area(a, b, c)).abs() < 1e-4);
        // Collinear: determinant gives 0 exactly, Heron is clamped to 0 instead of NaN.
        let (a, b, c) = (v(0.0, 0.0), v(1.0, 1.0), v(2.0, 2.0));
        assert_eq!(triangle_area(a, b, c), 0.0);
        let h = triangle_area_heron(a, b, c);
        assert!((0.0..1e-3).contains(&h));
    }

    #[test]
    fn convexity_test() {
        assert_eq!(is_convex(&square4()), Some(true));
        let mut rev = square4();
        rev.reverse();
        assert_eq!(is_convex(&rev), Some(true));
        // Collinear vertex in the middle of an edge is allowed.
        let with_mid = [
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(4.0, 0.0),
            v(4.0, 4.0),
            v(0.0, 4.0),
        ];
        assert_eq!(is_convex(&with_mid), Some(true));
        let l_hex = [
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ];
        assert_eq!(is_convex(&l_hex), Some(false));
        // A self-intersecting bow-tie is not convex.
        let bow = [v(0.0, 0.0), v(2.0, 2.0), v(2.0, 0.0), v(0.0, 2.0)];
        assert_eq!(is_convex(&bow), Some(false));
        // Duplicate vertices (zero-length edges) are skipped.
        let dup = [v(0.0, 0.0), v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0)];
        assert_eq!(is_convex(&dup), Some(true));
        assert_eq!(is_convex(&[v(0.0, 0.0), v(1.0, 0.0)]), None);
        assert_eq!(
            is_convex(&[v(0.0, 0.0), v(1.0, 0.0), v(f32::NAN, 1.0)]),
            None
        );
    }

    #[test]
    fn fact11_point_in_polygon_interior_and_exterior() {
        let sq = square4();
        assert!(point_in_polygon(&sq, v(2.0, 2.0)));
        assert!(!point_in_polygon(&sq, v(5.0, 2.0)));
        assert!(!point_in_polygon(&sq, v(-1.0, 2.0)));
    }

    #[test]
    fn fact11_point_in_polygon_half_open_boundary() {
        let sq = square4();
        // Bottom and left edges inside, top and right outside.
        assert!(point_in_polygon(&sq, v(2.0, 0.0)));
        assert!(point_in_polygon(&sq, v(0.0, 2.0)));
        assert!(!point_in_polygon(&sq, v(2.0, 4.0)));
        assert!(!point_in_polygon(&sq, v(4.0, 2.0)));
        assert!(point_in_polygon(&sq, v(0.0, 0.0)));
        assert!(!point_in_polygon(&sq, v(4.0, 4.0)));
    }

    #[test]
    fn point_in_nonconvex_polygon_and_vertex_on_ray() {
        let l_hex = [
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ];
        assert!(point_in_polygon(&l_hex, v(0.5, 1.5)));
        assert!(point_in_polygon(&l_hex, v(1.5, 0.5)));
        assert!(!point_in_polygon(&l_hex, v(1.5, 1.5)));
        // The ray from (0.5, 1) passes through vertex (2, 1) and along the edge y = 1.
        assert!(point_in_polygon(&l_hex, v(0.5, 1.0)));
        // A diamond whose side vertices lie on the ray through its middle.
        let diamond = [v(0.0, -1.0), v(1.0, 0.0), v(0.0, 1.0), v(-1.0, 0.0)];
        assert!(point_in_polygon(&diamond, v(0.0, 0.0)));
        assert!(!point_in_polygon(&diamond, v(-2.0, 0.0)));
        assert!(!point_in_polygon(&diamond, v(f32::NAN, 0.0)));
        assert!(!point_in_polygon(&[v(0.0, 0.0), v(1.0, 1.0)], v(0.5, 0.5)));
    }
}
