//! Lines `(p, n) + d = 0` and what lies on which side of them (§3.1–3.4), the intersection of
//! two lines (§3.6) and the closest point on a line (§3.8).
use glam::Vec2;

use super::EPS;

/// Where a shape lies relative to a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Entirely in the positive half-plane `(p, n) + d > 0` (closed for circles and boxes).
    Positive,
    /// Entirely in the negative half-plane.
    Negative,
    /// Crossed by the line (`IN_BOTH`).
    Both,
    /// A point on the line, within the tolerance.
    On,
}

/// A line `(p, n) + d = 0`, stored with a unit normal so that [`Line2::signed_distance`] is a
/// true distance and tolerances are lengths. Scaling `(n, d)` by a positive factor gives the
/// same line and half-planes; by a negative one it swaps the half-planes ([`Line2::flipped`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line2 {
    n: Vec2,
    d: f32,
}

impl Line2 {
    /// The line `(p, n) + d = 0`, normalised (`n/|n|`, `d/|n|`). `None` when `n` is zero or
    /// anything is non-finite.
    pub fn new(n: Vec2, d: f32) -> Option<Line2> {
        let len = n.length();
        if !(len > 0.0 && len.is_finite() && d.is_finite()) {
            return None;
        }
        let line = Line2 {
            n: n / len,
            d: d / len,
        };
        (line.n.is_finite() && line.d.is_finite()).then_some(line)
    }

    /// The line through `a` and `b` (§3.1): `n = (−l_y, l_x)` with `l = b − a`, so points to the
    /// left of `a → b` are positive. `None` for coincident (or non-finite) points.
    pub fn through(a: Vec2, b: Vec2) -> Option<Line2> {
        let l = b - a;
        let n = Vec2::new(-l.y, l.x);
        Line2::new(n, -a.dot(n))
    }

    /// The line through `p` with normal `n`.
    pub fn from_point_normal(p: Vec2, n: Vec2) -> Option<Line2> {
        Line2::new(n, -p.dot(n))
    }

    /// The unit normal; it points into the positive half-plane.
    pub fn normal(&self) -> Vec2 {
        self.n
    }

    /// `d`: the signed distance of the origin from the line.
    pub fn offset(&self) -> f32 {
        self.d
    }

    /// Unit direction `(n_y, −n_x)`; for [`Line2::through`]`(a, b)` it is the direction of
    /// `b − a`.
    pub fn direction(&self) -> Vec2 {
        Vec2::new(self.n.y, -self.n.x)
    }

    /// The same line with the half-planes swapped (`(n, d)` multiplied by −1).
    pub fn flipped(&self) -> Line2 {
        Line2 {
            n: -self.n,
            d: -self.d,
        }
    }

    /// `f(p) = (p, n) + d`: positive on the positive side, and the distance to the line.
    pub fn signed_distance(&self, p: Vec2) -> f32 {
        self.n.dot(p) + self.d
    }

    /// Side of a point (§3.2), `On` within [`EPS`].
    pub fn classify_point(&self, p: Vec2) -> Side {
        self.classify_point_eps(p, EPS)
    }

    /// Side of a point: `On` when `|f(p)| ≤ eps`. A non-finite point is `Both` (it cannot be
    /// placed on either side).
    pub fn classify_point_eps(&self, p: Vec2, eps: f32) -> Side {
        let eps = clean_eps(eps);
        let f = self.signed_distance(p);
        if f.is_nan() {
            Side::Both
        } else if f > eps {
            Side::Positive
        } else if f < -eps {
            Side::Negative
        } else {
            Side::On
        }
    }

    /// Side of the circle with center `c` and radius `r` (§3.3 `classifyCircle`): `f(c) ≥ r` →
    /// positive, `f(c) ≤ −r` → negative, otherwise both, so a tangent circle belongs to the side
    /// it touches from. A negative radius counts as 0; non-finite input gives the conservative
    /// `Both`.
    pub fn classify_circle(&self, c: Vec2, r: f32) -> Side {
        let sd = self.signed_distance(c);
        if !(sd.is_finite() && r.is_finite()) {
            return Side::Both;
        }
        let r = r.max(0.0);
        if sd >= r {
            Side::Positive
        } else if sd <= -r {
            Side::Negative
        } else {
            Side::Both
        }
    }

    /// Side of a box (§3.4 `classifyBox`), testing only the corner nearest along `n` and its
    /// opposite. Closed tests: `f(p_n) ≥ 0` → positive (the text's `≥`, not the code's `>`) and
    /// `f(p_{−n}) ≤ 0` → negative, so a touching box is on its side, like a tangent circle.
    /// Non-finite boxes give the conservative `Both`.
    pub fn classify_box(&self, b: &Aabb2) -> Side {
        let (lo, hi) = b.corners();
        // The book's p_{−n} is (min + max) − p_n, the diagonally opposite corner; it is chosen
        // directly here so no rounding creeps in.
        let (near_x, far_x) = if self.n.x >= 0.0 {
            (lo.x, hi.x)
        } else {
            (hi.x, lo.x)
        };
        let (near_y, far_y) = if self.n.y >= 0.0 {
            (lo.y, hi.y)
        } else {
            (hi.y, lo.y)
        };
        if self.signed_distance(Vec2::new(near_x, near_y)) >= 0.0 {
            Side::Positive
        } else if self.signed_distance(Vec2::new(far_x, far_y)) <= 0.0 {
            Side::Negative
        } else {
            Side::Both
        }
    }

    /// The point of the line closest to `q` (§3.8): `−d·n + (q, l)·l` with `l` the unit
    /// direction, which equals `q − f(q)·n`.
    pub fn closest_point(&self, q: Vec2) -> Vec2 {
        q - self.n * self.signed_distance(q)
    }
}

/// An axis-aligned box `x_min ≤ x ≤ x_max`, `y_min ≤ y ≤ y_max` (§3.4), closed on every side.
/// The two corners may be given in any order: every function here uses the box they span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb2 {
    pub min: Vec2,
    pub max: Vec2,
}

impl Aabb2 {
    /// The box spanned by two corners, in any order.
    pub fn new(a: Vec2, b: Vec2) -> Aabb2 {
        Aabb2 {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// `(min, max)` with each axis ordered.
    pub(crate) fn corners(&self) -> (Vec2, Vec2) {
        (self.min.min(self.max), self.min.max(self.max))
    }
}

/// How two lines meet (§3.6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LineIntersection {
    Point(Vec2),
    /// Parallel and distinct.
    Parallel,
    /// The same line (`doLinesCoincide`).
    Coincident,
}

/// Intersection of two lines (§3.6) with tolerance [`EPS`].
pub fn intersect_lines(l1: &Line2, l2: &Line2) -> LineIntersection {
    intersect_lines_eps(l1, l2, EPS)
}

/// Intersection of two lines by Cramer's rule, `Δ = det[[n1x, n1y], [n2x, n2y]]`. With unit
/// normals `Δ` is the sine of the angle between them: `|Δ| ≤ eps` counts as parallel, and the
/// lines coincide when (`doLinesCoincide`) `|d1 − d2| < eps` for `(n1, n2) > 0`, else
/// `|d1 + d2| < eps`.
pub fn intersect_lines_eps(l1: &Line2, l2: &Line2, eps: f32) -> LineIntersection {
    let eps = clean_eps(eps);
    let (n1, d1, n2, d2) = (l1.n, l1.d, l2.n, l2.d);
    let delta = n1.x * n2.y - n1.y * n2.x;
    if delta.abs() > eps {
        let x0 = (-d1 * n2.y + d2 * n1.y) / delta;
        let y0 = (-n1.x * d2 + d1 * n2.x) / delta;
        let p = Vec2::new(x0, y0);
        if p.is_finite() {
            return LineIntersection::Point(p);
        }
    }
    let coincide = if n1.dot(n2) > 0.0 {
        (d1 - d2).abs() < eps
    } else {
        (d1 + d2).abs() < eps
    };
    if coincide {
        LineIntersection::Coincident
    } else {
        LineIntersection::Parallel
    }
}

/// A negative or NaN tolerance is treated as 0.
pub(crate) fn clean_eps(eps: f32) -> f32 {
    if eps > 0.0 {
        eps
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(nx: f32, ny: f32, d: f32) -> Line2 {
        Line2::new(Vec2::new(nx, ny), d).unwrap()
    }

    #[test]
    fn through_points_puts_left_side_positive() {
        let l = Line2::through(Vec2::ZERO, Vec2::new(2.0, 0.0)).unwrap();
        assert_eq!(l.normal(), Vec2::new(0.0, 1.0));
        assert_eq!(l.direction(), Vec2::new(1.0, 0.0));
        assert_eq!(l.classify_point(Vec2::new(1.0, 3.0)), Side::Positive);
        assert_eq!(l.classify_point(Vec2::new(1.0, -3.0)), Side::Negative);
        assert_eq!(l.classify_point(Vec2::new(5.0, 0.0)), Side::On);
        assert_eq!(
            l.flipped().classify_point(Vec2::new(1.0, 3.0)),
            Side::Negative
        );
    }

    #[test]
    fn degenerate_lines_are_none() {
        assert!(Line2::through(Vec2::ONE, Vec2::ONE).is_none());
        assert!(Line2::new(Vec2::ZERO, 1.0).is_none());
        assert!(Line2::new(Vec2::new(f32::NAN, 1.0), 1.0).is_none());
        assert!(Line2::new(Vec2::X, f32::INFINITY).is_none());
    }

    #[test]
    fn new_normalises_normal_and_offset() {
        // 3x + 4y − 10 = 0 is the line at distance 2 from the origin.
        let l = line(3.0, 4.0, -10.0);
        assert!((l.normal() - Vec2::new(0.6, 0.8)).length() < 1e-6);
        assert!((l.offset() + 2.0).abs() < 1e-6);
        assert!((l.signed_distance(Vec2::ZERO) + 2.0).abs() < 1e-6);
    }

    #[test]
    fn fact17_classify_circle() {
        let l = line(0.0, 1.0, 0.0);
        assert_eq!(l.classify_circle(Vec2::new(0.0, 2.0), 1.0), Side::Positive);
        assert_eq!(l.classify_circle(Vec2::new(0.0, 1.0), 1.0), Side::Positive);
        assert_eq!(l.classify_circle(Vec2::new(0.0, 0.5), 1.0), Side::Both);
        assert_eq!(l.classify_circle(Vec2::new(0.0, -3.0), 1.0), Side::Negative);
        // Tangent from below is negative (sd ≤ −r).
        assert_eq!(l.classify_circle(Vec2::new(0.0, -1.0), 1.0), Side::Negative);
        assert_eq!(l.classify_circle(Vec2::new(0.0, f32::NAN), 1.0), Side::Both);
    }

    #[test]
    fn fact17_classify_box() {
        let l = line(1.0, 0.0, -1.0);
        let b =
            |x0: f32, y0: f32, x1: f32, y1: f32| Aabb2::new(Vec2::new(x0, y0), Vec2::new(x1, y1));
        assert_eq!(l.classify_box(&b(2.0, 0.0, 3.0, 1.0)), Side::Positive);
        assert_eq!(l.classify_box(&b(-1.0, 0.0, 0.5, 1.0)), Side::Negative);
        assert_eq!(l.classify_box(&b(0.0, 0.0, 2.0, 1.0)), Side::Both);
        // Corners in any order give the same box.
        let swapped = Aabb2 {
            min: Vec2::new(3.0, 1.0),
            max: Vec2::new(2.0, 0.0),
        };
        assert_eq!(l.classify_box(&swapped), Side::Positive);
    }

    #[test]
    fn classify_box_touching_is_closed_like_tangent_circle() {
        let l = line(1.0, 0.0, -1.0);
        let touch_pos = Aabb2::new(Vec2::new(1.0, 0.0), Vec2::new(2.0, 1.0));
        let touch_neg = Aabb2::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
        assert_eq!(l.classify_box(&touch_pos), Side::Positive);
        assert_eq!(l.classify_box(&touch_neg), Side::Negative);
        assert_eq!(
            l.classify_circle(Vec2::new(2.0, 0.0), 1.0),
            l.classify_box(&touch_pos)
        );
    }

    #[test]
    fn classify_box_agrees_with_all_four_corners() {
        // Brute force: a box is positive iff all corners are ≥ 0, negative iff all ≤ 0.
        let lines = [
            line(1.0, 2.0, -0.5),
            line(-1.0, 0.3, 0.2),
            line(0.0, -1.0, 0.7),
            line(-0.4, -0.9, -0.1),
        ];
        let boxes = [
            Aabb2::new(Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0)),
            Aabb2::new(Vec2::new(2.0, 2.0), Vec2::new(3.0, 4.0)),
            Aabb2::new(Vec2::new(-3.0, -2.0), Vec2::new(-2.0, -1.5)),
            Aabb2::new(Vec2::new(0.1, -0.2), Vec2::new(0.3, 0.9)),
        ];
        for l in &lines {
            for b in &boxes {
                let f = [
                    Vec2::new(b.min.x, b.min.y),
                    Vec2::new(b.max.x, b.min.y),
                    Vec2::new(b.min.x, b.max.y),
                    Vec2::new(b.max.x, b.max.y),
                ]
                .map(|p| l.signed_distance(p));
                let expect = if f.iter().all(|&v| v >= 0.0) {
                    Side::Positive
                } else if f.iter().all(|&v| v <= 0.0) {
                    Side::Negative
                } else {
                    Side::Both
                };
                assert_eq!(l.classify_box(b), expect, "{l:?} {b:?}");
            }
        }
    }

    #[test]
    fn fact15_line_intersection() {
        let l1 = line(1.0, 0.0, -1.0);
        let l2 = line(0.0, 1.0, -2.0);
        assert_eq!(
            intersect_lines(&l1, &l2),
            LineIntersection::Point(Vec2::new(1.0, 2.0))
        );
        // Δ = det[[1, 0], [0, 1]] = 1; parallel lines give Δ = 0.
        let l3 = line(1.0, 0.0, -5.0);
        assert_eq!(intersect_lines(&l1, &l3), LineIntersection::Parallel);
    }

    #[test]
    fn lines_coincide_for_equal_or_opposite_normals() {
        let l1 = line(1.0, 1.0, -2.0);
        let same = line(2.0, 2.0, -4.0);
        let opposite = line(-1.0, -1.0, 2.0);
        assert_eq!(intersect_lines(&l1, &same), LineIntersection::Coincident);
        assert_eq!(
            intersect_lines(&l1, &opposite),
            LineIntersection::Coincident
        );
        assert_eq!(
            intersect_lines(&l1, &line(-1.0, -1.0, -2.0)),
            LineIntersection::Parallel
        );
    }

    #[test]
    fn fact16_closest_point_on_line() {
        let l = line(0.0, 1.0, -1.0);
        assert_eq!(l.closest_point(Vec2::new(3.0, 5.0)), Vec2::new(3.0, 1.0));
    }
}
