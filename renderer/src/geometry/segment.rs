//! Segment–segment intersection (§3.7) and the closest point of a segment to a point (§3.9).
use glam::Vec2;

use super::line::clean_eps;
use super::EPS;

/// How two segments meet (§3.7 `findSegIntersection`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SegmentIntersection {
    Disjoint,
    /// A single common point (a crossing, a touch, or collinear segments sharing one end).
    Point(Vec2),
    /// Collinear segments sharing a piece, from its lower to its upper end along the axis the
    /// pair runs along most (x when `|Δx|` sums at least to `|Δy|`).
    Overlap(Vec2, Vec2),
    /// A segment is shorter than the tolerance, or a coordinate is non-finite: the book's
    /// "incorrect data".
    Degenerate,
}

/// Intersection of segments `a1b1` and `a2b2` with tolerance [`EPS`].
pub fn intersect_segments(a1: Vec2, b1: Vec2, a2: Vec2, b2: Vec2) -> SegmentIntersection {
    intersect_segments_eps(a1, b1, a2, b2, EPS)
}

/// Intersection of segments `a1b1` and `a2b2`. `eps` is a distance: endpoints within `eps` of
/// the other segment's line make the pair collinear, and crossings up to `eps` beyond an end
/// still count. The result does not depend on the order of the two segments (bit for bit).
pub fn intersect_segments_eps(
    a1: Vec2,
    b1: Vec2,
    a2: Vec2,
    b2: Vec2,
    eps: f32,
) -> SegmentIntersection {
    let eps = clean_eps(eps);
    if ![a1, b1, a2, b2].iter().all(|p| p.is_finite()) {
        return SegmentIntersection::Degenerate;
    }
    let (d1, d2) = (b1 - a1, b2 - a2);
    let (len1, len2) = (d1.length(), d2.length());
    if !(len1 > eps && len2 > eps && len1.is_finite() && len2.is_finite()) {
        return SegmentIntersection::Degenerate;
    }
    // Collinear when every endpoint lies on the other segment's line (both determinants ≈ 0).
    let collinear = d1.perp_dot(a2 - a1).abs() <= eps * len1
        && d1.perp_dot(b2 - a1).abs() <= eps * len1
        && d2.perp_dot(a1 - a2).abs() <= eps * len2
        && d2.perp_dot(b1 - a2).abs() <= eps * len2;
    if collinear {
        return collinear_overlap(a1, b1, a2, b2, eps);
    }
    // a1 + t·d1 = a2 + u·d2, solved by Cramer's rule (the carrier lines' intersection).
    let e = a2 - a1;
    let denom = d1.perp_dot(d2);
    let t = e.perp_dot(d2) / denom;
    let u = e.perp_dot(d1) / denom;
    if !(t.is_finite() && u.is_finite()) {
        return SegmentIntersection::Disjoint; // parallel, distinct lines
    }
    let (tol1, tol2) = (eps / len1, eps / len2);
    if t >= -tol1 && t <= 1.0 + tol1 && u >= -tol2 && u <= 1.0 + tol2 {
        // The mean of the two evaluations keeps the result symmetric in argument order.
        SegmentIntersection::Point(((a1 + d1 * t) + (a2 + d2 * u)) * 0.5)
    } else {
        SegmentIntersection::Disjoint
    }
}

/// Overlap of two collinear segments, projected on the axis they run along most.
fn collinear_overlap(a1: Vec2, b1: Vec2, a2: Vec2, b2: Vec2, eps: f32) -> SegmentIntersection {
    let (d1, d2) = (b1 - a1, b2 - a2);
    let use_x = d1.x.abs() + d2.x.abs() >= d1.y.abs() + d2.y.abs();
    let key = |p: Vec2| if use_x { p.x } else { p.y };
    // The book forgets that each interval must be ordered before comparing.
    let order = |a: Vec2, b: Vec2| if key(a) <= key(b) { (a, b) } else { (b, a) };
    let ((lo1, hi1), (lo2, hi2)) = (order(a1, b1), order(a2, b2));
    let pick = |p: Vec2, q: Vec2, p_wins: bool, q_wins: bool| {
        if p_wins {
            p
        } else if q_wins {
            q
        } else {
            (p + q) * 0.5
        }
    };
    // lo = max of the lower ends, hi = min of the upper ends.
    let lo = pick(lo1, lo2, key(lo1) > key(lo2), key(lo2) > key(lo1));
    let hi = pick(hi1, hi2, key(hi1) < key(hi2), key(hi2) < key(hi1));
    // ERRATUM (3.7): overlap iff max(a1, a2) ≤ min(b1, b2); the code tests min(a1, a2) ≤ min(b1, b2).
    if key(lo) > key(hi) + eps {
        SegmentIntersection::Disjoint
    } else if lo.distance(hi) <= eps || key(lo) >= key(hi) {
        SegmentIntersection::Point((lo + hi) * 0.5)
    } else {
        SegmentIntersection::Overlap(lo, hi)
    }
}

/// The point of a segment closest to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentClosest {
    /// `a + t(b − a)`.
    pub point: Vec2,
    /// Segment parameter in `[0, 1]`.
    pub t: f32,
    /// Squared distance from the query point.
    pub dist_sq: f32,
}

/// Closest point of segment `ab` to `p` (§3.9 `squaredPointToSegDistance`): the foot of the
/// perpendicular when it falls inside, else the nearer end. A zero-length segment gives `t = 0`
/// (the point `a`); `None` only for non-finite input or overflow.
pub fn closest_point_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Option<SegmentClosest> {
    if !(p.is_finite() && a.is_finite() && b.is_finite()) {
        return None;
    }
    let ab = b - a;
    let len_sq = ab.length_squared();
    // ERRATUM (3.9): the printed snippet is garbled; t = clamp((p − a, b − a)/|b − a|², 0, 1).
    let t = if len_sq > 0.0 {
        ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let point = if t >= 1.0 { b } else { a + ab * t };
    let dist_sq = point.distance_squared(p);
    (t.is_finite() && point.is_finite() && dist_sq.is_finite()).then_some(SegmentClosest {
        point,
        t,
        dist_sq,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn fact15_crossing_segments_meet_at_1_1() {
        let r = intersect_segments(v(0.0, 0.0), v(2.0, 2.0), v(0.0, 2.0), v(2.0, 0.0));
        assert_eq!(r, SegmentIntersection::Point(v(1.0, 1.0)));
    }

    #[test]
    fn fact15_collinear_overlap_uses_max_of_lower_ends() {
        // max(0, 1) = 1 ≤ min(2, 3) = 2: overlap [1, 2].
        let r = intersect_segments(v(0.0, 0.0), v(2.0, 0.0), v(1.0, 0.0), v(3.0, 0.0));
        assert_eq!(r, SegmentIntersection::Overlap(v(1.0, 0.0), v(2.0, 0.0)));
        // The misprinted min(a1, a2) ≤ min(b1, b2) would accept this pair; max(0, 2) > min(1, 3).
        let r = intersect_segments(v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0), v(3.0, 0.0));
        assert_eq!(r, SegmentIntersection::Disjoint);
    }

    #[test]
    fn collinear_intervals_are_ordered_first() {
        // Reversed endpoints (b before a) must not break the overlap test.
        let r = intersect_segments(v(2.0, 0.0), v(0.0, 0.0), v(3.0, 0.0), v(1.0, 0.0));
        assert_eq!(r, SegmentIntersection::Overlap(v(1.0, 0.0), v(2.0, 0.0)));
        // Vertical collinear pair projects on y.
        let r = intersect_segments(v(1.0, 3.0), v(1.0, 0.0), v(1.0, 2.0), v(1.0, 5.0));
        assert_eq!(r, SegmentIntersection::Overlap(v(1.0, 2.0), v(1.0, 3.0)));
        // Touching ends give a point.
        let r = intersect_segments(v(0.0, 0.0), v(1.0, 1.0), v(1.0, 1.0), v(2.0, 2.0));
        assert_eq!(r, SegmentIntersection::Point(v(1.0, 1.0)));
    }

    #[test]
    fn parallel_and_far_segments_are_disjoint() {
        let r = intersect_segments(v(0.0, 0.0), v(2.0, 0.0), v(0.0, 1.0), v(2.0, 1.0));
        assert_eq!(r, SegmentIntersection::Disjoint);
        let r = intersect_segments(v(0.0, 0.0), v(1.0, 1.0), v(3.0, 0.0), v(2.0, 1.0));
        assert_eq!(r, SegmentIntersection::Disjoint);
        // T-junction: the end of one lies on the other.
        let r = intersect_segments(v(0.0, 0.0), v(2.0, 0.0), v(1.0, 0.0), v(1.0, 3.0));
        assert_eq!(r, SegmentIntersection::Point(v(1.0, 0.0)));
    }

    #[test]
    fn zero_length_or_nan_segments_are_degenerate() {
        let r = intersect_segments(v(1.0, 1.0), v(1.0, 1.0), v(0.0, 0.0), v(2.0, 2.0));
        assert_eq!(r, SegmentIntersection::Degenerate);
        let r = intersect_segments(v(0.0, 0.0), v(2.0, 2.0), v(1.0, 1.0), v(1.0, 1.0));
        assert_eq!(r, SegmentIntersection::Degenerate);
        let r = intersect_segments(v(f32::NAN, 0.0), v(2.0, 2.0), v(0.0, 1.0), v(1.0, 0.0));
        assert_eq!(r, SegmentIntersection::Degenerate);
    }

    #[test]
    fn fact16_point_to_segment_distance() {
        let r = closest_point_on_segment(v(3.0, 1.0), v(0.0, 0.0), v(2.0, 0.0)).unwrap();
        assert_eq!((r.t, r.point), (1.0, v(2.0, 0.0)));
        assert!((r.dist_sq.sqrt() - 2f32.sqrt()).abs() < 1e-6);
        let r = closest_point_on_segment(v(1.0, 1.0), v(0.0, 0.0), v(2.0, 0.0)).unwrap();
        assert_eq!((r.t, r.point, r.dist_sq), (0.5, v(1.0, 0.0), 1.0));
        // Before the start the nearest point is a.
        let r = closest_point_on_segment(v(-2.0, 1.0), v(0.0, 0.0), v(2.0, 0.0)).unwrap();
        assert_eq!((r.t, r.dist_sq), (0.0, 5.0));
    }

    #[test]
    fn point_to_zero_length_segment_is_distance_to_the_point() {
        let r = closest_point_on_segment(v(3.0, 4.0), v(0.0, 0.0), v(0.0, 0.0)).unwrap();
        assert_eq!((r.t, r.point, r.dist_sq), (0.0, Vec2::ZERO, 25.0));
        assert!(closest_point_on_segment(v(f32::NAN, 0.0), v(0.0, 0.0), v(1.0, 0.0)).is_none());
    }
}
