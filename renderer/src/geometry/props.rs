//! Property tests of the 2D geometry against independent computations (in f64): angle-sum
//! winding numbers, convex hulls of brute-force intersection points, sampling along segments.
use std::f32::consts::TAU;

use glam::{DVec2, Vec2};
use proptest::prelude::*;

use super::*;

fn d(p: Vec2) -> DVec2 {
    p.as_dvec2()
}

/// Winding number of a closed polygon around `p` by summing the signed angles it subtends.
fn winding_number(poly: &[Vec2], p: Vec2) -> i32 {
    let n = poly.len();
    let total: f64 = (0..n)
        .map(|i| {
            let (a, b) = (d(poly[i]) - d(p), d(poly[(i + 1) % n]) - d(p));
            a.perp_dot(b).atan2(a.dot(b))
        })
        .sum();
    (total / std::f64::consts::TAU).round() as i32
}

fn dist_to_boundary(poly: &[Vec2], p: Vec2) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b, p) = (d(poly[i]), d(poly[(i + 1) % n]), d(p));
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            (a + ab * t).distance(p)
        })
        .fold(f64::INFINITY, f64::min)
}

fn shoelace(poly: &[DVec2]) -> f64 {
    let n = poly.len();
    0.5 * (0..n)
        .map(|i| poly[i].perp_dot(poly[(i + 1) % n]))
        .sum::<f64>()
}

/// Andrew's monotone chain, counter-clockwise.
fn convex_hull(mut pts: Vec<DVec2>) -> Vec<DVec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup_by(|a, b| a.distance(*b) < 1e-12);
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<DVec2> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                if (b - a).perp_dot(p - a) <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Inward signed distances of `p` from every edge of a convex polygon (positive inside).
fn inside_margin(poly: &[Vec2], p: Vec2) -> f64 {
    let n = poly.len();
    let s = shoelace(&poly.iter().map(|&q| d(q)).collect::<Vec<_>>()).signum();
    (0..n)
        .map(|i| {
            let (a, b) = (d(poly[i]), d(poly[(i + 1) % n]));
            s * (b - a).perp_dot(d(p) - a) / (b - a).length()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Area of the intersection of two convex polygons, from scratch: the hull of the vertices of
/// each inside the other and of all edge–edge crossings.
fn convex_intersection_area(p: &[Vec2], c: &[Vec2]) -> f64 {
    let mut pts: Vec<DVec2> = Vec::new();
    pts.extend(
        p.iter()
            .filter(|&&q| inside_margin(c, q) >= -1e-9)
            .map(|&q| d(q)),
    );
    pts.extend(
        c.iter()
            .filter(|&&q| inside_margin(p, q) >= -1e-9)
            .map(|&q| d(q)),
    );
    for i in 0..p.len() {
        let (a1, b1) = (d(p[i]), d(p[(i + 1) % p.len()]));
        for j in 0..c.len() {
            let (a2, b2) = (d(c[j]), d(c[(j + 1) % c.len()]));
            let (r, s) = (b1 - a1, b2 - a2);
            let den = r.perp_dot(s);
            if den.abs() < 1e-12 {
                continue;
            }
            let t = (a2 - a1).perp_dot(s) / den;
            let u = (a2 - a1).perp_dot(r) / den;
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
                pts.push(a1 + r * t);
            }
        }
    }
    shoelace(&convex_hull(pts)).abs()
}

fn pt(range: f32) -> impl Strategy<Value = Vec2> {
    (-range..range, -range..range).prop_map(|(x, y)| Vec2::new(x, y))
}

/// Counter-clockwise convex polygon: points on a circle at sorted, separated angles, optionally
/// reversed to clockwise.
fn convex_polygon() -> impl Strategy<Value = Vec<Vec2>> {
    (
        pt(5.0),
        0.5f32..5.0,
        prop::collection::vec(0.0f32..TAU, 3..10),
        any::<bool>(),
    )
        .prop_map(|(c, r, mut angles, cw)| {
            angles.sort_by(f32::total_cmp);
            angles.dedup_by(|a, b| *a - *b < 0.05);
            let mut poly: Vec<Vec2> = angles
                .iter()
                .map(|a| c + r * Vec2::new(a.cos(), a.sin()))
                .collect();
            if cw {
                poly.reverse();
            }
            poly
        })
        .prop_filter("needs an area", |p| p.len() >= 3 && polygon_area(p) > 0.05)
}

/// Simple star-shaped polygon around its center: jittered, strictly increasing angles; odd
/// spokes are short, so the polygon has deep notches.
fn star_polygon() -> impl Strategy<Value = (Vec2, Vec<Vec2>)> {
    (
        pt(3.0),
        prop::collection::vec((0.0f32..0.8, 0.9f32..3.0), 6..16),
    )
        .prop_map(|(c, spokes)| {
            let k = spokes.len() as f32;
            let poly = spokes
                .iter()
                .enumerate()
                .map(|(i, &(jitter, r))| {
                    let a = (i as f32 + jitter) * TAU / k;
                    let r = if i % 2 == 1 { 0.35 * r } else { r };
                    c + r * Vec2::new(a.cos(), a.sin())
                })
                .collect();
            (c, poly)
        })
}

fn line_strategy() -> impl Strategy<Value = Line2> {
    (0.0f32..TAU, -4.0f32..4.0)
        .prop_map(|(a, off)| Line2::new(Vec2::new(a.cos(), a.sin()), off).unwrap())
}

proptest! {
    // No regression files: this module writes nothing outside its own directory.
    #![proptest_config(ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::with_cases(64)
    })]

    #[test]
    fn sh_half_plane_containing_polygon_returns_it_unchanged(
        poly in convex_polygon(), a in 0.0f32..TAU, margin in 0.0f32..2.0,
    ) {
        let n = Vec2::new(a.cos(), a.sin());
        let min = poly.iter().map(|p| n.dot(*p)).fold(f32::INFINITY, f32::min);
        let line = Line2::new(n, margin - min).unwrap();
        let out = clip_polygon_by_line(&poly, &line);
        prop_assert_eq!(&out, &poly);
        prop_assert_eq!(polygon_area(&out), polygon_area(&poly));
    }

    #[test]
    fn sh_square_by_axis_line_has_analytic_area(
        s in 0.5f32..10.0, frac in 0.05f32..0.95, vertical in any::<bool>(), keep_high in any::<bool>(),
    ) {
        let sq = [Vec2::ZERO, Vec2::new(s, 0.0), Vec2::new(s, s), Vec2::new(0.0, s)];
        let c = frac * s;
        let axis = if vertical { Vec2::X } else { Vec2::Y };
        let line = Line2::new(axis, -c).unwrap();
        let line = if keep_high { line } else { line.flipped() };
        let expect = if keep_high { s * (s - c) } else { s * c };
        let out = clip_polygon_by_line(&sq, &line);
        prop_assert!((polygon_area(&out) - expect).abs() <= 1e-5 * s * s);
    }

    #[test]
    fn sh_convex_clip_lies_inside_and_matches_independent_area(
        poly in convex_polygon(), clip in convex_polygon(),
    ) {
        let out = clip_polygon_by_convex(&poly, &clip);
        for &p in &out {
            prop_assert!(inside_margin(&clip, p) >= -1e-4, "{p:?} outside the clip polygon");
        }
        let expect = convex_intersection_area(&poly, &clip);
        let tol = 1e-4 * expect.max(1.0);
        prop_assert!((polygon_area(&out) as f64 - expect).abs() <= tol,
            "area {} vs independent {}", polygon_area(&out), expect);
        // Convex input gives at most one piece, of the same area.
        let pieces = clip_polygon_by_convex_split(&poly, &clip);
        prop_assert!(pieces.len() <= 1);
        let split_area: f64 = pieces.iter().map(|p| polygon_area(p) as f64).sum();
        prop_assert!((split_area - expect).abs() <= tol);
    }

    #[test]
    fn convex_cut_by_line_is_area_additive(poly in convex_polygon(), line in line_strategy()) {
        let pos = clip_polygon_by_line(&poly, &line);
        let neg = clip_polygon_by_line(&poly, &line.flipped());
        let total = polygon_area(&poly);
        prop_assert!((polygon_area(&pos) + polygon_area(&neg) - total).abs() <= 1e-4 * total.max(1.0));
        for &p in &pos {
            prop_assert!(line.signed_distance(p) >= -1e-5);
        }
    }

    #[test]
    fn cyrus_beck_result_is_inside_on_segment_and_complete(
        poly in convex_polygon(), a in pt(8.0), b in pt(8.0),
    ) {
        let r = clip_segment_convex(a, b, &poly);
        if let Some(r) = r {
            prop_assert!(0.0 <= r.t_enter && r.t_enter <= r.t_exit && r.t_exit <= 1.0);
            for (p, t) in [(r.a, r.t_enter), (r.b, r.t_exit)] {
                prop_assert!(inside_margin(&poly, p) >= -1e-4);
                prop_assert!(p.distance(a + (b - a) * t) <= 1e-4);
                let on = closest_point_on_segment(p, a, b).unwrap();
                prop_assert!(on.dist_sq <= 1e-8);
            }
        }
        // Brute force along the segment: clearly inside samples are kept, clearly outside not.
        let len = a.distance(b).max(1e-6);
        for k in 0..=64 {
            let t = k as f32 / 64.0;
            let m = inside_margin(&poly, a + (b - a) * t);
            let kept = r.is_some_and(|r| t >= r.t_enter - 1e-4 / len && t <= r.t_exit + 1e-4 / len);
            if m > 1e-3 {
                prop_assert!(kept, "t = {t} is inside but not kept: {r:?}");
            } else if m < -1e-3 {
                let strictly = r.is_some_and(|r| t > r.t_enter + 1e-4 / len && t < r.t_exit - 1e-4 / len);
                prop_assert!(!strictly, "t = {t} is outside but kept: {r:?}");
            }
        }
    }

    #[test]
    fn liang_barsky_agrees_with_cyrus_beck_on_boxes(
        lo in pt(5.0), size in (0.1f32..5.0, 0.1f32..5.0), a in pt(8.0), b in pt(8.0), cw in any::<bool>(),
    ) {
        let hi = lo + Vec2::new(size.0, size.1);
        let mut poly = vec![lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)];
        if cw {
            poly.reverse();
        }
        let lb = clip_segment_box(a, b, &Aabb2::new(hi, lo));
        let cb = clip_segment_convex(a, b, &poly);
        match (lb, cb) {
            (Some(x), Some(y)) => {
                prop_assert!((x.t_enter - y.t_enter).abs() <= 1e-5 && (x.t_exit - y.t_exit).abs() <= 1e-5);
                prop_assert!(x.a.distance(y.a) <= 1e-4 && x.b.distance(y.b) <= 1e-4);
            }
            (None, None) => {}
            // Only a grazing touch may fall on different sides of the rounding.
            (Some(x), None) | (None, Some(x)) => prop_assert!(x.t_exit - x.t_enter <= 1e-4),
        }
    }

    #[test]
    fn point_in_polygon_agrees_with_winding_number(
        (_, poly) in star_polygon(), samples in prop::collection::vec(pt(7.0), 64),
    ) {
        for p in samples {
            if dist_to_boundary(&poly, p) < 1e-3 {
                continue;
            }
            prop_assert_eq!(point_in_polygon(&poly, p), winding_number(&poly, p) != 0, "{:?}", p);
        }
    }

    #[test]
    fn barycentric_reproduces_point_and_sums_to_one(
        a in pt(5.0), b in pt(5.0), c in pt(5.0), p in pt(8.0),
    ) {
        prop_assume!(triangle_area(a, b, c) > 0.1);
        let r = barycentric(p, a, b, c).unwrap();
        prop_assert!((r.u + r.v + r.w - 1.0).abs() <= 1e-5);
        let scale = a.abs().max(b.abs()).max(c.abs()).max(p.abs()).max_element().max(1.0);
        prop_assert!(r.interpolate(a, b, c).distance(p) <= 1e-4 * scale);
        // The book's Gram-system solution (v with the corrected sign), in f64.
        let (ea, eb, q) = (d(a) - d(c), d(b) - d(c), d(p) - d(c));
        let det = ea.dot(ea) * eb.dot(eb) - ea.dot(eb).powi(2);
        let u = (q.dot(ea) * eb.dot(eb) - q.dot(eb) * ea.dot(eb)) / det;
        let v = (q.dot(eb) * ea.dot(ea) - q.dot(ea) * ea.dot(eb)) / det;
        let close = |x: f32, y: f64| (x as f64 - y).abs() <= 1e-4 * y.abs().max(1.0);
        prop_assert!(close(r.u, u) && close(r.v, v), "({}, {}) vs ({u}, {v})", r.u, r.v);
        // Inside test agrees with the sub-triangle area signs.
        let s = triangle_signed_area(a, b, c).signum();
        let margins = [
            triangle_signed_area(p, b, c) * s,
            triangle_signed_area(a, p, c) * s,
            triangle_signed_area(a, b, p) * s,
        ];
        if margins.iter().all(|&m| m > 1e-3) {
            prop_assert!(r.is_inside());
        } else if margins.iter().any(|&m| m < -1e-3) {
            prop_assert!(!r.is_inside());
        }
    }

    #[test]
    fn segment_intersection_is_symmetric_and_on_both_segments(
        a1 in pt(5.0), b1 in pt(5.0), a2 in pt(5.0), b2 in pt(5.0),
    ) {
        let r = intersect_segments(a1, b1, a2, b2);
        prop_assert_eq!(r, intersect_segments(a2, b2, a1, b1));
        // Independent test: proper crossing iff the orientations differ on both segments.
        let o = |p: Vec2, q: Vec2, s: Vec2| (d(q) - d(p)).perp_dot(d(s) - d(p));
        let (o1, o2) = (o(a1, b1, a2), o(a1, b1, b2));
        let (o3, o4) = (o(a2, b2, a1), o(a2, b2, b1));
        let generic = [o1, o2, o3, o4].iter().all(|x| x.abs() > 1e-3);
        if generic {
            let crosses = o1 * o2 < 0.0 && o3 * o4 < 0.0;
            prop_assert_eq!(matches!(r, SegmentIntersection::Point(_)), crosses, "{:?}", r);
        }
        if let SegmentIntersection::Point(p) = r {
            for (a, b) in [(a1, b1), (a2, b2)] {
                prop_assert!(closest_point_on_segment(p, a, b).unwrap().dist_sq <= 1e-6);
            }
        }
    }

    #[test]
    fn collinear_segment_overlap_is_symmetric_and_matches_intervals(
        ox in -5i32..5, oy in -5i32..5, dir in (-3i32..=3, -3i32..=3), ts in [-32i32..32, -32i32..32, -32i32..32, -32i32..32],
    ) {
        // Exactly representable points on one line, so collinearity is exact.
        prop_assume!(dir != (0, 0));
        let (origin, dir) = (Vec2::new(ox as f32, oy as f32), Vec2::new(dir.0 as f32, dir.1 as f32));
        let ts = ts.map(|t| t as f32 / 8.0);
        let [a1, b1, a2, b2] = ts.map(|t| origin + dir * t);
        let r = intersect_segments(a1, b1, a2, b2);
        prop_assert_eq!(r, intersect_segments(a2, b2, a1, b1));
        let (lo1, hi1) = (ts[0].min(ts[1]), ts[0].max(ts[1]));
        let (lo2, hi2) = (ts[2].min(ts[3]), ts[2].max(ts[3]));
        if lo1 == hi1 || lo2 == hi2 {
            prop_assert_eq!(r, SegmentIntersection::Degenerate);
            return Ok(());
        }
        let (lo, hi) = (lo1.max(lo2), hi1.min(hi2));
        let at = |t: f32| origin + dir * t;
        let expect = match lo.partial_cmp(&hi) {
            Some(std::cmp::Ordering::Less) => SegmentIntersection::Overlap(at(lo), at(hi)),
            Some(std::cmp::Ordering::Equal) => SegmentIntersection::Point(at(lo)),
            _ => SegmentIntersection::Disjoint,
        };
        // Overlap ends come ordered along the dominant axis.
        let expect = match expect {
            SegmentIntersection::Overlap(p, q) => {
                let use_x = dir.x.abs() >= dir.y.abs();
                let key = |v: Vec2| if use_x { v.x } else { v.y };
                if key(p) <= key(q) { SegmentIntersection::Overlap(p, q) } else { SegmentIntersection::Overlap(q, p) }
            }
            other => other,
        };
        prop_assert_eq!(r, expect);
    }
}

proptest! {
    // The splitting has the most cases to cover; a line across the spikes cuts off 0–4 pieces.
    #![proptest_config(ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::with_cases(256)
    })]

    #[test]
    fn nonconvex_split_pieces_partition_the_clipped_region(
        (center, poly) in star_polygon(), a in 0.0f32..TAU, off in 0.0f32..2.6,
        samples in prop::collection::vec(pt(7.0), 32),
    ) {
        let n = Vec2::new(a.cos(), a.sin());
        // Positive side away from the center, at distance `off` from it.
        let line = Line2::new(n, -off - n.dot(center)).unwrap();
        let total = polygon_area(&poly);
        let tol = 1e-4 * total.max(1.0);
        let bridged = clip_polygon_by_line(&poly, &line);
        let pos = split_bridged(&bridged, &line);
        let neg = clip_polygon_by_line_split(&poly, &line.flipped());
        let area = |ps: &[Vec<Vec2>]| ps.iter().map(|p| polygon_area(p)).sum::<f32>();
        // Area is additive, and the bridges of the joined list cancel.
        prop_assert!((area(&pos) + area(&neg) - total).abs() <= tol);
        prop_assert!((area(&pos) - polygon_area(&bridged)).abs() <= tol);
        let orient = polygon_signed_area(&poly).signum();
        for piece in &pos {
            prop_assert!(polygon_signed_area(piece) * orient > 0.0, "piece lost the orientation");
            for &p in piece {
                prop_assert!(line.signed_distance(p) >= -1e-4);
            }
        }
        // A point away from the boundaries is in exactly one piece iff it is in poly ∩ H; the
        // vertices of each piece are probed too, nudged toward the piece's inside.
        let probes = samples.iter().copied().chain(pos.iter().flat_map(|piece| {
            let c = piece.iter().copied().sum::<Vec2>() / piece.len() as f32;
            piece.iter().map(move |&p| p + (c - p) * 0.01)
        }));
        for p in probes {
            let f = line.signed_distance(p);
            if dist_to_boundary(&poly, p) < 1e-3 || f.abs() < 1e-3 {
                continue;
            }
            let expect = usize::from(winding_number(&poly, p) != 0 && f > 0.0);
            let count = pos.iter().filter(|piece| winding_number(piece, p) != 0).count();
            prop_assert_eq!(count, expect, "point {:?}", p);
        }
    }
}
