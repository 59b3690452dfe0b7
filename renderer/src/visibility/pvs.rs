//! Potentially visible sets through portals (8.7), by the anti-penumbra algorithm in the plan:
//! for a cell r1 and each of its portals p1 into r2, r2 is in PVS(r1); for each further portal
//! p2 of r2 into r3, the anti-penumbra of (p1, p2) is the region beyond p2 that a line through
//! both portals can reach. Its bounding lines each pass through an endpoint of one portal and
//! an endpoint of the other with the two portals on opposite sides (separating lines); the
//! region is the intersection of their half-planes that contain p2, beyond p2's line. If p2
//! lies in it at all (it is clipped to it first), r3 is in the PVS, and every portal p3 of r3
//! clipped to the region continues the chain with (p1, clipped p3), as the book does; that
//! drops p2's own constraint, so the set can only grow: conservative.
use super::portals::Level;
use super::{clip_segment, cross};
use glam::Vec2;

const EPS: f32 = 1e-5;

/// The signed side of `x` from the line through `a` and `b`.
fn side(a: Vec2, b: Vec2, x: Vec2) -> f32 {
    cross(b - a, x - a)
}

/// The half-planes (as line pairs with the sign to keep) bounding the anti-penumbra of the
/// source segment `s` through the segment `t`: the separating lines, kept on `t`'s side, and
/// `t`'s own line, kept on the side away from `s`.
fn anti_penumbra(s: (Vec2, Vec2), t: (Vec2, Vec2)) -> Vec<(Vec2, Vec2, f32)> {
    let mut planes = Vec::new();
    for &u in &[s.0, s.1] {
        for &v in &[t.0, t.1] {
            if u.distance(v) < EPS {
                continue;
            }
            // The other endpoints of each portal must lie on opposite sides (or on the line).
            let s_other = if u == s.0 { s.1 } else { s.0 };
            let t_other = if v == t.0 { t.1 } else { t.0 };
            let (ss, ts) = (side(u, v, s_other), side(u, v, t_other));
            if ss * ts < 0.0 {
                planes.push((u, v, ts.signum()));
            }
        }
    }
    // Beyond t: the side of t's line that does not hold s's midpoint.
    let mid = (s.0 + s.1) * 0.5;
    let sm = side(t.0, t.1, mid);
    if sm.abs() > EPS {
        planes.push((t.0, t.1, -sm.signum()));
    }
    planes
}

/// The part of `[a, b]` inside every half-plane of `planes`.
fn clip_to(a: Vec2, b: Vec2, planes: &[(Vec2, Vec2, f32)]) -> Option<(Vec2, Vec2)> {
    let mut seg = (a, b);
    for &(u, v, sign) in planes {
        seg = clip_segment(seg.0, seg.1, |x| sign * side(u, v, x))?;
    }
    (seg.0.distance(seg.1) >= EPS).then_some(seg)
}

/// PVS(cell) for every cell of the level: ascending cell indices, the cell itself included.
pub fn pvs(level: &Level) -> Vec<Vec<usize>> {
    (0..level.cells().len()).map(|c| pvs_of(level, c)).collect()
}

/// PVS of one cell.
pub fn pvs_of(level: &Level, r1: usize) -> Vec<usize> {
    let n = level.cells().len();
    let mut inside = vec![false; n];
    if r1 >= n {
        return Vec::new();
    }
    inside[r1] = true;
    let portals = level.portals();
    for &p1 in level.portals_of(r1) {
        let Some(r2) = level.across(p1, r1) else {
            continue;
        };
        inside[r2] = true;
        let src = (portals[p1].a, portals[p1].b);
        // Chains: (cell entered, portal entered by, its clipped segment, portals used).
        let mut stack = vec![(r2, p1, src, vec![p1])];
        while let Some((cell, via, seg, used)) = stack.pop() {
            for &p2 in level.portals_of(cell) {
                if p2 == via || used.contains(&p2) {
                    continue;
                }
                let Some(r3) = level.across(p2, cell) else {
                    continue;
                };
                let q = portals[p2];
                let clipped = if via == p1 {
                    // From p1 into the convex r2: any portal off p1's line is reachable, whole.
                    let s = |x: Vec2| side(src.0, src.1, x);
                    let mid = level.cells()[cell].iter().copied().sum::<Vec2>()
                        / level.cells()[cell].len() as f32;
                    let inward = s(mid).signum();
                    (s(q.a) * inward > EPS || s(q.b) * inward > EPS).then_some((q.a, q.b))
                } else {
                    clip_to(q.a, q.b, &anti_penumbra(src, seg))
                };
                let Some(clipped) = clipped else {
                    continue;
                };
                inside[r3] = true;
                let mut chain = used.clone();
                chain.push(p2);
                stack.push((r3, p2, clipped, chain));
            }
        }
    }
    (0..n).filter(|&c| inside[c]).collect()
}

/// Brute force: from a `grid × grid` lattice of points inside each (convex) cell, `rays` rays
/// in all directions, followed through portals; every cell a ray enters is potentially
/// visible. A subset of the true PVS.
pub fn pvs_by_rays(level: &Level, cell: usize, grid: usize, rays: usize) -> Vec<usize> {
    let n = level.cells().len();
    let mut seen = vec![false; n];
    let Some(poly) = level.cells().get(cell) else {
        return Vec::new();
    };
    let (lo, hi) = poly.iter().fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(l, h), &p| (l.min(p), h.max(p)),
    );
    for i in 0..grid {
        for j in 0..grid {
            let f = Vec2::new(
                (i as f32 + 0.5) / grid as f32,
                (j as f32 + 0.5) / grid as f32,
            );
            let p = lo + (hi - lo) * f;
            if level.locate(p) != Some(cell) {
                continue;
            }
            for k in 0..rays {
                let a = (k as f32 + 0.5) / rays as f32 * std::f32::consts::TAU;
                level.follow_ray(cell, p, Vec2::new(a.cos(), a.sin()), &mut seen);
            }
        }
    }
    (0..n).filter(|&c| seen[c]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::visibility::portals::{grid_level, Portal};

    /// Four unit cells in a row; doors alternately at the bottom and the top of each wall.
    fn zigzag() -> Level {
        let cell = |i: f32| {
            vec![
                Vec2::new(i, 0.0),
                Vec2::new(i + 1.0, 0.0),
                Vec2::new(i + 1.0, 1.0),
                Vec2::new(i, 1.0),
            ]
        };
        let door = |x: f32, low: bool, c: usize| {
            let (y0, y1) = if low { (0.0, 0.2) } else { (0.8, 1.0) };
            Portal {
                a: Vec2::new(x, y0),
                b: Vec2::new(x, y1),
                cells: [c, c + 1],
            }
        };
        Level::new(
            vec![cell(0.0), cell(1.0), cell(2.0), cell(3.0)],
            vec![door(1.0, true, 0), door(2.0, false, 1), door(3.0, true, 2)],
        )
        .unwrap()
    }

    #[test]
    fn the_zigzag_hides_the_third_cell_from_the_first() {
        // Lines through the x = 1 door (y 0..0.2) and the x = 2 door (y 0.8..1) climb at least
        // 0.6 a unit: at x = 3 they are above 1.4, past the wall; the x = 3 door is at the
        // bottom. So PVS(0) = {0, 1, 2}, and by symmetry PVS(3) = {1, 2, 3}.
        let l = zigzag();
        let all = pvs(&l);
        assert_eq!(all[0], vec![0, 1, 2]);
        assert_eq!(all[3], vec![1, 2, 3]);
        assert_eq!(all[1], vec![0, 1, 2, 3]);
        for (c, set) in all.iter().enumerate() {
            let rays = pvs_by_rays(&l, c, 24, 720);
            assert!(
                rays.iter().all(|r| set.contains(r)),
                "cell {c}: {rays:?} vs {set:?}"
            );
            assert_eq!(&rays, set, "cell {c}");
        }
    }

    #[test]
    fn a_grid_of_rooms_pvs_contains_every_ray_seen_cell() {
        // A 4×4 grid, doors everywhere but a few walls.
        let l = grid_level(4, 4, 10.0, 2.0, |a, b| (a * 7 + b * 3) % 5 != 0).unwrap();
        let all = pvs(&l);
        for (c, set) in all.iter().enumerate() {
            let rays = pvs_by_rays(&l, c, 10, 360);
            assert!(
                rays.iter().all(|r| set.contains(r)),
                "cell {c}: {rays:?} not in {set:?}"
            );
            assert!(set.contains(&c));
        }
        // Conservative but not everything: some cell does not see every other.
        assert!(all.iter().any(|s| s.len() < 16));
    }
}
