//! Cells and portals (8.6): a level split into convex cells joined by portal segments, and the
//! book's `renderScene(frustum, room)`: every cell reached is visible; each front-facing portal
//! of it is clipped by the current frustum, and a non-empty piece narrows the frustum to the
//! wedge from the eye through that piece, in which the cell beyond is visited. Cost depends on
//! the visible cells only.
//!
//! The book's open points, decided here: a cell reached by two portal chains is visited once
//! per chain (each visit with its own wedge; the set of cells is the union), and a chain never
//! passes a portal twice, which bounds the recursion by the number of portals. The book's
//! pseudo-code loops over `portals` but tests `poly` (a typo); this tests the portal.
use super::{clip_segment, cross};
use glam::Vec2;

/// Shortest portal a level may have, in level units.
const EPS: f32 = 1e-5;
/// Radians each narrowed wedge is opened by before it clips the next portal, so rounding
/// never loses a portal seen exactly through the corner of another (conservative).
const WIDEN: f32 = 1e-4;

/// A portal: the segment `[a, b]` on the common edge of `cells[0]` and `cells[1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Portal {
    pub a: Vec2,
    pub b: Vec2,
    pub cells: [usize; 2],
}

/// Why a level is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LevelError {
    #[error("cell {0} is not a convex counter-clockwise polygon of 3 or more vertices")]
    NotConvex(usize),
    #[error("portal {0} joins cell {1}, which does not exist")]
    NoSuchCell(usize, usize),
    #[error("portal {0} joins a cell to itself or has no length")]
    Degenerate(usize),
    #[error("portal {0} does not lie on an edge of cell {1}")]
    OffEdge(usize, usize),
}

/// Convex cells (counter-clockwise polygons) and the portals between them.
#[derive(Clone, Debug)]
pub struct Level {
    cells: Vec<Vec<Vec2>>,
    portals: Vec<Portal>,
    /// Portals of each cell.
    by_cell: Vec<Vec<usize>>,
}

/// A view wedge in the plan: the eye and the directions of its right and left edges (the
/// wedge is swept counter-clockwise from `right` to `left`, less than half a turn).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wedge {
    pub eye: Vec2,
    pub right: Vec2,
    pub left: Vec2,
}

impl Wedge {
    /// Looking along `dir` with half-angle `half_fov` (radians, below π/2).
    pub fn new(eye: Vec2, dir: Vec2, half_fov: f32) -> Wedge {
        let d = dir.normalize_or_zero();
        let (s, c) = half_fov.sin_cos();
        Wedge {
            eye,
            right: Vec2::new(d.x * c + d.y * s, -d.x * s + d.y * c),
            left: Vec2::new(d.x * c - d.y * s, d.x * s + d.y * c),
        }
    }

    /// Whether `p` lies inside (edges included).
    pub fn contains(&self, p: Vec2) -> bool {
        let v = p - self.eye;
        cross(self.right, v) >= 0.0 && cross(v, self.left) >= 0.0
    }

    /// The wedge opened by `angle` radians on each side (conservative clipping: a portal seen
    /// exactly edge-on through another is kept, not lost to rounding).
    pub fn widened(&self, angle: f32) -> Wedge {
        let rot = |v: Vec2, a: f32| {
            let (s, c) = a.sin_cos();
            Vec2::new(v.x * c - v.y * s, v.x * s + v.y * c)
        };
        Wedge {
            eye: self.eye,
            right: rot(self.right, -angle),
            left: rot(self.left, angle),
        }
    }

    /// The part of segment `[a, b]` inside the wedge.
    pub fn clip(&self, a: Vec2, b: Vec2) -> Option<(Vec2, Vec2)> {
        let (eye, r, l) = (self.eye, self.right, self.left);
        let (a, b) = clip_segment(a, b, |p| cross(r, p - eye))?;
        clip_segment(a, b, |p| cross(p - eye, l))
    }
}

/// What a portal traversal found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PortalVisibility {
    /// The cells seen, ascending, each once.
    pub cells: Vec<usize>,
    /// Every visit in traversal order: the cell and the wedge it was seen through (front to
    /// back along each chain).
    pub visits: Vec<(usize, Wedge)>,
    /// Portals clipped against a wedge.
    pub portals_tested: usize,
}

impl Level {
    pub fn new(cells: Vec<Vec<Vec2>>, portals: Vec<Portal>) -> Result<Level, LevelError> {
        for (i, c) in cells.iter().enumerate() {
            let n = c.len();
            let convex = n >= 3
                && (0..n)
                    .all(|k| cross(c[(k + 1) % n] - c[k], c[(k + 2) % n] - c[(k + 1) % n]) > 0.0);
            if !convex {
                return Err(LevelError::NotConvex(i));
            }
        }
        let mut by_cell = vec![Vec::new(); cells.len()];
        for (i, p) in portals.iter().enumerate() {
            for &c in &p.cells {
                if c >= cells.len() {
                    return Err(LevelError::NoSuchCell(i, c));
                }
            }
            if p.cells[0] == p.cells[1] || p.a.distance(p.b) < EPS {
                return Err(LevelError::Degenerate(i));
            }
            for &c in &p.cells {
                let poly = &cells[c];
                let on_edge = (0..poly.len()).any(|k| {
                    let (e0, e1) = (poly[k], poly[(k + 1) % poly.len()]);
                    let e = e1 - e0;
                    let len = e.length();
                    let off = |q: Vec2| (cross(e, q - e0) / len).abs() < 1e-3;
                    let within = |q: Vec2| {
                        let t = (q - e0).dot(e) / (len * len);
                        (-1e-4..=1.0 + 1e-4).contains(&t)
                    };
                    off(p.a) && off(p.b) && within(p.a) && within(p.b)
                });
                if !on_edge {
                    return Err(LevelError::OffEdge(i, c));
                }
                by_cell[c].push(i);
            }
        }
        Ok(Level {
            cells,
            portals,
            by_cell,
        })
    }

    pub fn cells(&self) -> &[Vec<Vec2>] {
        &self.cells
    }

    pub fn portals(&self) -> &[Portal] {
        &self.portals
    }

    /// The portals of cell `c`.
    pub fn portals_of(&self, c: usize) -> &[usize] {
        self.by_cell.get(c).map_or(&[], Vec::as_slice)
    }

    /// The cell containing `p` (boundary included; the first one if on a shared edge).
    pub fn locate(&self, p: Vec2) -> Option<usize> {
        self.cells
            .iter()
            .position(|c| (0..c.len()).all(|k| cross(c[(k + 1) % c.len()] - c[k], p - c[k]) >= 0.0))
    }

    /// The other cell of portal `p` seen from cell `c`.
    pub fn across(&self, p: usize, c: usize) -> Option<usize> {
        let q = self.portals.get(p)?;
        match q.cells {
            [x, y] if x == c => Some(y),
            [x, y] if y == c => Some(x),
            _ => None,
        }
    }

    /// Whether the eye can look through portal `p` out of cell `c`: it is strictly on `c`'s
    /// side of the portal's line (the cell is convex, so its interior is on one side).
    fn front_facing(&self, p: usize, c: usize, eye: Vec2) -> bool {
        let (Some(q), Some(poly)) = (self.portals.get(p), self.cells.get(c)) else {
            return false;
        };
        let centroid = poly.iter().copied().sum::<Vec2>() / poly.len() as f32;
        let side = |x: Vec2| cross(q.b - q.a, x - q.a);
        side(eye) * side(centroid) > 0.0
    }

    /// The cells visible from `wedge.eye` (which must lie in a cell) through portals.
    pub fn visible(&self, wedge: Wedge) -> PortalVisibility {
        let mut out = PortalVisibility::default();
        let Some(start) = self.locate(wedge.eye) else {
            return out;
        };
        let mut seen = vec![false; self.cells.len()];
        let mut used = vec![false; self.portals.len()];
        // Explicit stack: (cell, wedge, portal entered by, depth of the chain).
        let mut stack = vec![(start, wedge, usize::MAX)];
        // A chain's portals are marked while it is on the stack; unmarked when it unwinds.
        let mut chain: Vec<usize> = Vec::new();
        let mut depth_of: Vec<usize> = vec![0];
        while let Some((cell, w, via)) = stack.pop() {
            let depth = depth_of.pop().unwrap_or(0);
            while chain.len() > depth {
                if let Some(p) = chain.pop() {
                    used[p] = false;
                }
            }
            if via != usize::MAX {
                used[via] = true;
                chain.push(via);
            }
            seen[cell] = true;
            out.visits.push((cell, w));
            for &p in self.portals_of(cell) {
                if used[p] || !self.front_facing(p, cell, w.eye) {
                    continue;
                }
                let Some(next) = self.across(p, cell) else {
                    continue;
                };
                out.portals_tested += 1;
                let q = self.portals[p];
                let Some((a, b)) = w.widened(WIDEN).clip(q.a, q.b) else {
                    continue;
                };
                // The narrowed wedge: from the eye through the clipped piece, ordered so that
                // it sweeps counter-clockwise from right to left.
                let (da, db) = (a - w.eye, b - w.eye);
                let (right, left) = if cross(da, db) >= 0.0 {
                    (da, db)
                } else {
                    (db, da)
                };
                stack.push((
                    next,
                    Wedge {
                        eye: w.eye,
                        right,
                        left,
                    },
                    p,
                ));
                depth_of.push(chain.len());
            }
        }
        out.cells = (0..self.cells.len()).filter(|&c| seen[c]).collect();
        out
    }

    /// Brute force: `rays` rays fanned across the wedge, each followed from cell to cell
    /// through the portal its exit point lies on until it hits a wall. Every cell a ray enters
    /// is visible, so this is a subset of the true visible set (rays may miss slivers).
    pub fn visible_by_rays(&self, wedge: Wedge, rays: usize) -> Vec<usize> {
        let mut seen = vec![false; self.cells.len()];
        let Some(start) = self.locate(wedge.eye) else {
            return Vec::new();
        };
        let total = cross(wedge.right, wedge.left).atan2(wedge.right.dot(wedge.left));
        for k in 0..rays.max(1) {
            let t = (k as f32 + 0.5) / rays.max(1) as f32 * total;
            let (s, c) = t.sin_cos();
            let r = wedge.right.normalize_or_zero();
            let dir = Vec2::new(r.x * c - r.y * s, r.x * s + r.y * c);
            self.follow_ray(start, wedge.eye, dir, &mut seen);
        }
        (0..self.cells.len()).filter(|&c| seen[c]).collect()
    }

    /// Follows one ray from `origin` in `cell`, marking the cells it enters.
    pub fn follow_ray(&self, mut cell: usize, origin: Vec2, dir: Vec2, seen: &mut [bool]) {
        let mut from = usize::MAX;
        for _ in 0..=self.portals.len() {
            if let Some(s) = seen.get_mut(cell) {
                *s = true;
            }
            let poly = &self.cells[cell];
            // The exit: the farthest intersection of the ray with the convex cell's edges.
            let mut exit: Option<(f32, Vec2)> = None;
            for k in 0..poly.len() {
                let (e0, e1) = (poly[k], poly[(k + 1) % poly.len()]);
                let e = e1 - e0;
                let den = cross(dir, e);
                if den.abs() < 1e-12 {
                    continue;
                }
                let t = cross(e0 - origin, e) / den;
                let u = cross(e0 - origin, dir) / den;
                if t > 0.0 && (0.0..=1.0).contains(&u) && exit.map_or(true, |(best, _)| t > best) {
                    exit = Some((t, origin + dir * t));
                }
            }
            let Some((_, x)) = exit else {
                return;
            };
            // Through a portal of this cell (not the one just entered by) at the exit point?
            let through = self.portals_of(cell).iter().copied().find(|&p| {
                let q = self.portals[p];
                let e = q.b - q.a;
                let t = (x - q.a).dot(e) / e.length_squared();
                p != from && (0.0..=1.0).contains(&t) && (q.a + e * t).distance(x) < 1e-3
            });
            match through.and_then(|p| self.across(p, cell).map(|n| (p, n))) {
                Some((p, next)) => {
                    from = p;
                    cell = next;
                }
                None => return,
            }
        }
    }
}

/// A grid of `nx × ny` square cells of side `size` (cell `i + nx·j` at `[i, i+1]×[j, j+1]`
/// times `size`), with a door of width `door` centred in the shared wall of every pair of
/// neighbours for which `open(cell, neighbour)` holds.
pub fn grid_level(
    nx: usize,
    ny: usize,
    size: f32,
    door: f32,
    open: impl Fn(usize, usize) -> bool,
) -> Result<Level, LevelError> {
    let mut cells = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (i as f32 * size, j as f32 * size);
            cells.push(vec![
                Vec2::new(x, y),
                Vec2::new(x + size, y),
                Vec2::new(x + size, y + size),
                Vec2::new(x, y + size),
            ]);
        }
    }
    let mut portals = Vec::new();
    let half = 0.5 * door.min(size);
    for j in 0..ny {
        for i in 0..nx {
            let c = i + nx * j;
            if i + 1 < nx && open(c, c + 1) {
                let (x, ym) = ((i + 1) as f32 * size, (j as f32 + 0.5) * size);
                portals.push(Portal {
                    a: Vec2::new(x, ym - half),
                    b: Vec2::new(x, ym + half),
                    cells: [c, c + 1],
                });
            }
            if j + 1 < ny && open(c, c + nx) {
                let (xm, y) = ((i as f32 + 0.5) * size, (j + 1) as f32 * size);
                portals.push(Portal {
                    a: Vec2::new(xm - half, y),
                    b: Vec2::new(xm + half, y),
                    cells: [c, c + nx],
                });
            }
        }
    }
    Level::new(cells, portals)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corridor() -> Level {
        // Three unit cells in a row; doors at the bottom of x = 1 and the top of x = 2.
        let cell = |i: f32| {
            vec![
                Vec2::new(i, 0.0),
                Vec2::new(i + 1.0, 0.0),
                Vec2::new(i + 1.0, 1.0),
                Vec2::new(i, 1.0),
            ]
        };
        Level::new(
            vec![cell(0.0), cell(1.0), cell(2.0)],
            vec![
                Portal {
                    a: Vec2::new(1.0, 0.0),
                    b: Vec2::new(1.0, 0.2),
                    cells: [0, 1],
                },
                Portal {
                    a: Vec2::new(2.0, 0.8),
                    b: Vec2::new(2.0, 1.0),
                    cells: [1, 2],
                },
            ],
        )
        .unwrap()
    }

    #[test]
    fn a_wedge_clips_segments_to_its_edges() {
        let w = Wedge::new(Vec2::ZERO, Vec2::X, std::f32::consts::FRAC_PI_4);
        assert!(w.contains(Vec2::new(1.0, 0.5)) && !w.contains(Vec2::new(1.0, 1.5)));
        let (a, b) = w.clip(Vec2::new(2.0, -5.0), Vec2::new(2.0, 5.0)).unwrap();
        assert!((a - Vec2::new(2.0, -2.0)).length() < 1e-5, "{a}");
        assert!((b - Vec2::new(2.0, 2.0)).length() < 1e-5, "{b}");
        assert!(w.clip(Vec2::new(-1.0, 0.0), Vec2::new(-1.0, 1.0)).is_none());
    }

    #[test]
    fn the_door_in_line_is_seen_and_the_offset_one_is_not() {
        let l = corridor();
        // Low in cell 0 looking along the corridor: cell 1 through the low door; the high door
        // of x = 2 is out of the narrowed wedge.
        let eye = Vec2::new(0.5, 0.1);
        let v = l.visible(Wedge::new(eye, Vec2::X, 0.6));
        assert_eq!(v.cells, vec![0, 1]);
        // Looking up through the low door from its corner: a steep wedge can reach the high one.
        let eye = Vec2::new(0.95, 0.02);
        let v = l.visible(Wedge::new(eye, Vec2::new(1.0, 0.6), 0.5));
        let rays = l.visible_by_rays(Wedge::new(eye, Vec2::new(1.0, 0.6), 0.5), 20_000);
        assert!(
            rays.iter().all(|c| v.cells.contains(c)),
            "{rays:?} vs {:?}",
            v.cells
        );
        assert_eq!(v.cells, vec![0, 1, 2]);
        assert_eq!(rays, vec![0, 1, 2]);
    }

    #[test]
    fn levels_are_checked() {
        let tri = vec![Vec2::ZERO, Vec2::new(0.0, 1.0), Vec2::new(1.0, 0.0)];
        assert_eq!(
            Level::new(vec![tri], vec![]).unwrap_err(),
            LevelError::NotConvex(0)
        );
        let sq = vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let p = Portal {
            a: Vec2::new(0.5, 0.5),
            b: Vec2::new(0.6, 0.5),
            cells: [0, 1],
        };
        assert!(matches!(
            Level::new(vec![sq.clone(), sq.clone()], vec![p]),
            Err(LevelError::OffEdge(0, 0))
        ));
        let p = Portal { cells: [0, 5], ..p };
        assert_eq!(
            Level::new(vec![sq], vec![p]).unwrap_err(),
            LevelError::NoSuchCell(0, 5)
        );
    }
}
