//! Occluders (8.1.4) in the plan of a level: each occluder is a wall segment whose shadow
//! from the eye hides what lies entirely inside it; occluder fusion lets several walls hide
//! what none hides alone (Fig. 8.7: A and B together hide C); and occluder selection picks the
//! few walls worth rendering into an occlusion buffer for a viewpoint.
//!
//! Fusion here is the angular form: seen from the eye, each occluder covers an interval of
//! directions up to its farthest point. An object is hidden iff the union of the intervals of
//! the occluders lying entirely nearer than the object's nearest point covers the object's
//! whole interval. That is conservative (nothing visible is culled): along every direction
//! of the object a wall is crossed before any point of the object can be. Selection ranks
//! occluders by the angle they subtend from the eye (the solid-angle heuristic of games).
use super::cross;
use glam::Vec2;

/// The interval of directions `[lo, hi]` (radians about the eye, relative to `reference`)
/// that a set of points spans, if it spans less than half a turn.
fn interval(eye: Vec2, reference: Vec2, points: &[Vec2]) -> Option<(f32, f32)> {
    let mut lo = f32::INFINITY;
    let mut hi = f32::NEG_INFINITY;
    for &p in points {
        let v = p - eye;
        if v.length_squared() < 1e-12 {
            return None;
        }
        let a = cross(reference, v).atan2(reference.dot(v));
        lo = lo.min(a);
        hi = hi.max(a);
    }
    (hi - lo < std::f32::consts::PI).then_some((lo, hi))
}

/// The angle a wall subtends from the eye (0 when the eye is on its line).
pub fn subtended(eye: Vec2, wall: (Vec2, Vec2)) -> f32 {
    let (a, b) = (wall.0 - eye, wall.1 - eye);
    cross(a, b).atan2(a.dot(b)).abs()
}

/// The `k` walls subtending the largest angles from `eye`, largest first (ties by index).
pub fn select(eye: Vec2, walls: &[(Vec2, Vec2)], k: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..walls.len()).collect();
    let angle: Vec<f32> = walls.iter().map(|&w| subtended(eye, w)).collect();
    order.sort_by(|&a, &b| angle[b].total_cmp(&angle[a]).then(a.cmp(&b)));
    order.truncate(k);
    order
}

/// Whether the object given by its outline `points` (e.g. the corners of its bounding box)
/// is hidden from `eye` by the walls fused.
pub fn hidden(eye: Vec2, walls: &[(Vec2, Vec2)], points: &[Vec2]) -> bool {
    let Some(centre) = points
        .iter()
        .copied()
        .reduce(|a, b| a + b)
        .map(|s| s / points.len() as f32)
    else {
        return false;
    };
    let reference = (centre - eye).normalize_or_zero();
    let Some((lo, hi)) = interval(eye, reference, points) else {
        return false;
    };
    // A convex outline's nearest point may be on an edge; the nearest of its corners and of
    // the eye's projections onto its edges.
    let near = nearest_distance(eye, points);
    let mut covers: Vec<(f32, f32)> = walls
        .iter()
        .filter(|w| w.0.distance(eye).max(w.1.distance(eye)) < near)
        .filter_map(|w| interval(eye, reference, &[w.0, w.1]))
        .collect();
    covers.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Sweep: is [lo, hi] inside the union?
    let mut reached = lo;
    for (a, b) in covers {
        if a > reached {
            break;
        }
        reached = reached.max(b);
        if reached >= hi {
            return true;
        }
    }
    false
}

/// The distance from `eye` to the nearest point of the closed polygon `points`.
fn nearest_distance(eye: Vec2, points: &[Vec2]) -> f32 {
    let n = points.len();
    (0..n)
        .map(|k| {
            let (a, b) = (points[k], points[(k + 1) % n]);
            let e = b - a;
            let t = if e.length_squared() > 0.0 {
                ((eye - a).dot(e) / e.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a + e * t).distance(eye)
        })
        .fold(f32::INFINITY, f32::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(c: Vec2, h: f32) -> Vec<Vec2> {
        vec![
            c + Vec2::new(-h, -h),
            c + Vec2::new(h, -h),
            c + Vec2::new(h, h),
            c + Vec2::new(-h, h),
        ]
    }

    #[test]
    fn two_walls_fused_hide_what_neither_hides_alone() {
        // Fig. 8.7: walls A and B side by side in front of the eye, meeting at x = 0; object C
        // behind the meeting point, wider than the overlap of either shadow.
        let eye = Vec2::ZERO;
        let a = (Vec2::new(-3.0, 5.0), Vec2::new(0.0, 5.0));
        let b = (Vec2::new(0.0, 5.0), Vec2::new(3.0, 5.0));
        let c = square(Vec2::new(0.0, 10.0), 1.0);
        assert!(!hidden(eye, &[a], &c));
        assert!(!hidden(eye, &[b], &c));
        assert!(hidden(eye, &[a, b], &c));
        // A gap between the walls lets C be seen.
        let b_gap = (Vec2::new(0.3, 5.0), Vec2::new(3.0, 5.0));
        assert!(!hidden(eye, &[a, b_gap], &c));
        // An object in front of the walls is never hidden by them.
        assert!(!hidden(eye, &[a, b], &square(Vec2::new(0.0, 3.0), 0.5)));
        // A wall reaching behind the object's nearest point does not count.
        let deep = (Vec2::new(-3.0, 5.0), Vec2::new(0.0, 12.0));
        assert!(!hidden(eye, &[deep, b], &c));
    }

    #[test]
    fn selection_prefers_near_and_wide_walls() {
        let eye = Vec2::ZERO;
        let walls = [
            (Vec2::new(-1.0, 20.0), Vec2::new(1.0, 20.0)), // far, narrow
            (Vec2::new(-2.0, 4.0), Vec2::new(2.0, 4.0)),   // near, wide
            (Vec2::new(4.0, -1.0), Vec2::new(4.0, 1.0)),   // near, narrower
            (Vec2::new(1.0, 1.0), Vec2::new(2.0, 2.0)),    // edge-on: 0
        ];
        assert_eq!(select(eye, &walls, 2), vec![1, 2]);
        assert_eq!(select(eye, &walls, 10).len(), 4);
        assert!(subtended(eye, walls[3]) < 1e-6);
        // The near wide wall subtends 2·atan(2/4).
        assert!((subtended(eye, walls[1]) - 2.0 * (0.5f32).atan()).abs() < 1e-6);
    }
}
