//! Curve subdivision (11.7.1): corner cutting (Chaikin; the book's "Doo–Sabin") and the cubic
//! B-spline rule (the book's "Catmull–Clark") on open and closed polylines.
use super::SubdivisionError;
use crate::curves::Point;

/// The two curve refinement rules of 11.7.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurveScheme {
    /// Corner cutting (book: "Doo–Sabin"; Chaikin): every edge P_i P_{i+1} yields
    /// ¾P_i + ¼P_{i+1} and ¼P_i + ¾P_{i+1}. Converges to the uniform quadratic B-spline.
    CornerCutting,
    /// Cubic B-spline rule (book: "Catmull–Clark"): even points (P_{i−1} + 6P_i + P_{i+1})/8,
    /// odd points (P_i + P_{i+1})/2. Converges to the uniform cubic B-spline.
    CubicBSpline,
}

/// One refinement step of a polyline.
///
/// Closed polylines (at least 3 points) wrap around and give 2N points with either scheme.
/// Open polylines (at least 2 points) keep both endpoints fixed: corner cutting gives
/// `P0, (cut pairs of every edge), P_last` (2N points); the cubic B-spline rule keeps
/// P0 and P_last as the first and last even points, applies the (1, 6, 1)/8 mask to the
/// interior ones and inserts edge midpoints (2N − 1 points) — the boundary-curve rule of
/// Catmull–Clark surfaces at a corner, so the limit curve interpolates the endpoints.
pub fn subdivide_curve<P: Point>(
    points: &[P],
    closed: bool,
    scheme: CurveScheme,
) -> Result<Vec<P>, SubdivisionError> {
    let n = points.len();
    let needed = if closed { 3 } else { 2 };
    if n < needed {
        return Err(SubdivisionError::TooFewPoints { needed, got: n });
    }
    let at = |i: usize| points[i % n];
    let mut out = Vec::with_capacity(2 * n);
    match (scheme, closed) {
        (CurveScheme::CornerCutting, true) => {
            for i in 0..n {
                let (a, b) = (at(i), at(i + 1));
                out.push(a * 0.75 + b * 0.25);
                out.push(a * 0.25 + b * 0.75);
            }
        }
        (CurveScheme::CornerCutting, false) => {
            out.push(points[0]);
            for w in points.windows(2) {
                out.push(w[0] * 0.75 + w[1] * 0.25);
                out.push(w[0] * 0.25 + w[1] * 0.75);
            }
            out.push(points[n - 1]);
        }
        (CurveScheme::CubicBSpline, true) => {
            for i in 0..n {
                let (prev, p, next) = (at(i + n - 1), at(i), at(i + 1));
                out.push((prev + p * 6.0 + next) * 0.125);
                out.push((p + next) * 0.5);
            }
        }
        (CurveScheme::CubicBSpline, false) => {
            out.push(points[0]);
            for i in 1..n {
                out.push((points[i - 1] + points[i]) * 0.5);
                if i + 1 < n {
                    out.push((points[i - 1] + points[i] * 6.0 + points[i + 1]) * 0.125);
                }
            }
            out.push(points[n - 1]);
        }
    }
    Ok(out)
}

/// `steps` refinement steps of [`subdivide_curve`] (0 steps returns a copy after validation).
pub fn subdivide_curve_n<P: Point>(
    points: &[P],
    closed: bool,
    scheme: CurveScheme,
    steps: u32,
) -> Result<Vec<P>, SubdivisionError> {
    // Validate even for zero steps so the error does not depend on `steps`.
    let needed = if closed { 3 } else { 2 };
    if points.len() < needed {
        return Err(SubdivisionError::TooFewPoints {
            needed,
            got: points.len(),
        });
    }
    let mut pts = points.to_vec();
    for _ in 0..steps {
        if pts.len() > (u32::MAX / 2) as usize {
            return Err(SubdivisionError::TooLarge(format!(
                "{} points after {steps} steps",
                pts.len()
            )));
        }
        pts = subdivide_curve(&pts, closed, scheme)?;
    }
    Ok(pts)
}

#[cfg(test)]
mod tests {
    use super::super::testing::{close, EPS};
    use super::*;
    use glam::{DVec2, DVec3};
    use proptest::prelude::*;

    fn regular_polygon(n: usize, r: f64, c: DVec2) -> Vec<DVec2> {
        (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                c + DVec2::new(t.cos(), t.sin()) * r
            })
            .collect()
    }

    fn on_segment(p: DVec2, a: DVec2, b: DVec2) -> bool {
        let (d, q) = (b - a, p - a);
        let t = q.dot(d) / d.length_squared();
        (-EPS..=1.0 + EPS).contains(&t) && (q - d * t).length() < 1e-9
    }

    // Fact 12: corner cutting maps N → 2N, keeps a regular polygon's centroid, new points on edges.
    #[test]
    fn fact12_corner_cutting_closed() {
        for n in [3, 4, 7, 12] {
            let c = DVec2::new(1.5, -2.0);
            let poly = regular_polygon(n, 2.0, c);
            let out = subdivide_curve(&poly, true, CurveScheme::CornerCutting).unwrap();
            assert_eq!(out.len(), 2 * n);
            let centroid = out.iter().copied().sum::<DVec2>() / out.len() as f64;
            assert!((centroid - c).length() < 1e-12);
            for (k, p) in out.iter().enumerate() {
                let i = k / 2;
                assert!(on_segment(*p, poly[i], poly[(i + 1) % n]), "{n} {k}");
            }
            // Closed form: the two cuts of edge i are at 1/4 and 3/4.
            assert!((out[0] - (poly[0] * 0.75 + poly[1] * 0.25)).length() < EPS);
            assert!((out[1] - (poly[0] * 0.25 + poly[1] * 0.75)).length() < EPS);
        }
    }

    // Fact 12: points on a line stay on it under both schemes (weights sum to 1), open and closed.
    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn fact12_collinear_stays_collinear(
            ts in prop::collection::vec(-10.0f64..10.0, 3..12),
            closed in any::<bool>(),
            bspline in any::<bool>(),
        ) {
            let (o, d) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(0.3, -0.5, 0.8).normalize());
            let pts: Vec<DVec3> = ts.iter().map(|&t| o + d * t).collect();
            let scheme = if bspline { CurveScheme::CubicBSpline } else { CurveScheme::CornerCutting };
            let out = subdivide_curve_n(&pts, closed, scheme, 3).unwrap();
            for p in out {
                let q = p - o;
                prop_assert!((q - d * q.dot(d)).length() < 1e-9);
            }
        }
    }

    #[test]
    fn fact12_bspline_weights_and_even_rule() {
        // Book: the even rule is the average of two corner-cutting points.
        let p: Vec<f64> = vec![0.0, 1.0, 5.0, 2.0, -3.0];
        let cc = subdivide_curve(&p, true, CurveScheme::CornerCutting).unwrap();
        let bs = subdivide_curve(&p, true, CurveScheme::CubicBSpline).unwrap();
        let n = p.len();
        for i in 0..n {
            let even = 0.5 * (cc[(2 * i + 2 * n - 1) % (2 * n)] + cc[2 * i]);
            assert!((bs[2 * i] - even).abs() < EPS);
            assert!((bs[2 * i + 1] - 0.5 * (p[i] + p[(i + 1) % n])).abs() < EPS);
        }
        assert!(((1.0 + 6.0 + 1.0) / 8.0_f64 - 1.0).abs() < EPS);
    }

    // Fact 7 used as an independent check: the cubic B-spline rule leaves the curve unchanged, so
    // the B-spline limit point (P_{i−1} + 4P_i + P_{i+1})/6 of an old vertex is the same after a step.
    #[test]
    fn bspline_scheme_keeps_limit_points() {
        let poly = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.5),
            DVec2::new(3.0, 2.0),
            DVec2::new(1.0, 3.5),
            DVec2::new(-1.0, 1.0),
        ];
        let limit = |p: &[DVec2], i: usize| {
            let n = p.len();
            (p[(i + n - 1) % n] + p[i] * 4.0 + p[(i + 1) % n]) / 6.0
        };
        let fine = subdivide_curve_n(&poly, true, CurveScheme::CubicBSpline, 2).unwrap();
        for i in 0..poly.len() {
            assert!((limit(&poly, i) - limit(&fine, 4 * i)).length() < 1e-12);
        }
    }

    // Chaikin: the original edge midpoints are on the quadratic B-spline and stay mid-edge points.
    #[test]
    fn corner_cutting_keeps_edge_midpoints() {
        let poly = regular_polygon(5, 1.0, DVec2::ZERO);
        let out = subdivide_curve(&poly, true, CurveScheme::CornerCutting).unwrap();
        for i in 0..5 {
            let m = (poly[i] + poly[(i + 1) % 5]) * 0.5;
            assert!(((out[2 * i] + out[2 * i + 1]) * 0.5 - m).length() < EPS);
        }
    }

    #[test]
    fn open_polylines_keep_endpoints() {
        let p = vec![
            DVec3::ZERO,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(2.0, 0.0, 1.0),
        ];
        let cc = subdivide_curve(&p, false, CurveScheme::CornerCutting).unwrap();
        assert_eq!(cc.len(), 6);
        let bs = subdivide_curve(&p, false, CurveScheme::CubicBSpline).unwrap();
        assert_eq!(bs.len(), 5);
        for out in [&cc, &bs] {
            assert_eq!(out[0], p[0]);
            assert_eq!(*out.last().unwrap(), p[2]);
        }
        assert!(close(bs[1], (p[0] + p[1]) * 0.5, EPS));
        assert!(close(bs[2], (p[0] + p[1] * 6.0 + p[2]) / 8.0, EPS));
        let two = subdivide_curve_n(&p[..2], false, CurveScheme::CubicBSpline, 3).unwrap();
        assert_eq!(two.len(), 9);
        assert_eq!(
            subdivide_curve_n(&p, true, CurveScheme::CornerCutting, 4)
                .unwrap()
                .len(),
            48
        );
    }

    #[test]
    fn curve_errors() {
        let e = subdivide_curve(&[1.0, 2.0], true, CurveScheme::CornerCutting).unwrap_err();
        assert_eq!(e, SubdivisionError::TooFewPoints { needed: 3, got: 2 });
        assert!(subdivide_curve::<f64>(&[1.0], false, CurveScheme::CubicBSpline).is_err());
        assert!(subdivide_curve_n::<f64>(&[], false, CurveScheme::CubicBSpline, 0).is_err());
    }
}
