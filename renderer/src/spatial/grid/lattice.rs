//! The cell lattice shared by both grids (10.2, 10.3): cell boundaries, cell lookup and ranges,
//! and the 3D-DDA ray walk (Amanatides–Woo) across the cells.
use glam::Vec3;

use super::super::aabb::{Aabb, Ray};

/// Relative widening of a radius query's cell range, covering rounding in `p ± r`.
const RADIUS_SLACK: f32 = 1e-5;

pub(super) type Ranges = [(u32, u32); 3];

pub(super) fn range_len(r: &Ranges) -> u64 {
    r.iter()
        .map(|&(lo, hi)| if hi >= lo { u64::from(hi - lo) + 1 } else { 0 })
        .product()
}

pub(super) fn for_cells(r: &Ranges, mut f: impl FnMut([u32; 3])) {
    // ERRATUM (10.2): the book's j and k loops increment i; each loop advances its own index.
    for k in r[2].0..=r[2].1 {
        for j in r[1].0..=r[1].1 {
            for i in r[0].0..=r[0].1 {
                f([i, j, k]);
            }
        }
    }
}

/// The cell geometry shared by both grids: boundaries, cell lookup and the ray walk.
#[derive(Clone, Debug)]
pub(super) struct Lattice {
    pub(super) bounds: Aabb,
    pub(super) n: [u32; 3],
    h: Vec3,
    inv_h: Vec3,
}

impl Lattice {
    pub(super) fn new(bounds: Aabb, n: [u32; 3]) -> Lattice {
        let e = bounds.extent();
        let mut l = Lattice {
            bounds,
            n: [1; 3],
            h: Vec3::ZERO,
            inv_h: Vec3::ZERO,
        };
        for a in 0..3 {
            if e[a] > 0.0 {
                l.n[a] = n[a].max(1);
                l.h[a] = e[a] / l.n[a] as f32;
                l.inv_h[a] = l.n[a] as f32 / e[a];
            }
        }
        l
    }

    pub(super) fn count(&self) -> usize {
        self.n.iter().map(|&x| x as usize).product()
    }

    pub(super) fn linear(&self, c: [u32; 3]) -> usize {
        c[0] as usize + self.n[0] as usize * (c[1] as usize + self.n[1] as usize * c[2] as usize)
    }

    /// Boundary `k` along axis `a` (0 → min, n → max); non-decreasing in `k`.
    fn bound(&self, a: usize, k: u32) -> f32 {
        if k >= self.n[a] {
            self.bounds.max[a]
        } else {
            (self.bounds.min[a] + k as f32 * self.h[a]).min(self.bounds.max[a])
        }
    }

    /// A first guess of the cell holding `x` (clamped; NaN → 0).
    fn guess(&self, a: usize, x: f32) -> u32 {
        let g = ((x - self.bounds.min[a]) * self.inv_h[a]).floor();
        (g as u32).min(self.n[a] - 1)
    }

    /// The cells `k` along axis `a` whose closed slab `[b_k, b_{k+1}]` meets `[x0, x1]`, clamped
    /// to the lattice (an interval beyond an edge gives the edge cell; NaN ends are open).
    fn range(&self, a: usize, x0: f32, x1: f32) -> (u32, u32) {
        let last = self.n[a] - 1;
        let mut lo = if x0.is_nan() { 0 } else { self.guess(a, x0) };
        while lo > 0 && self.bound(a, lo) >= x0 {
            lo -= 1;
        }
        while lo < last && self.bound(a, lo + 1) < x0 {
            lo += 1;
        }
        let mut hi = if x1.is_nan() { last } else { self.guess(a, x1) };
        while hi < last && self.bound(a, hi + 1) <= x1 {
            hi += 1;
        }
        while hi > 0 && self.bound(a, hi) > x1 {
            hi -= 1;
        }
        (lo, hi)
    }

    pub(super) fn ranges(&self, min: Vec3, max: Vec3) -> Ranges {
        std::array::from_fn(|a| self.range(a, min[a], max[a]))
    }

    /// The single cell owning coordinate `x` along axis `a`: the first one whose slab holds it
    /// (`range(x, x).0`). Whether cell `k` is it, without searching.
    fn owns(&self, a: usize, k: u32, x: f32) -> bool {
        (k == 0 || self.bound(a, k) < x) && (k == self.n[a] - 1 || x <= self.bound(a, k + 1))
    }

    pub(super) fn owns_point(&self, c: [u32; 3], p: Vec3) -> bool {
        (0..3).all(|a| self.owns(a, c[a], p[a]))
    }

    pub(super) fn point_cell(&self, p: Vec3) -> [u32; 3] {
        std::array::from_fn(|a| self.range(a, p[a], p[a]).0)
    }

    pub(super) fn cell_box(&self, c: [u32; 3]) -> Aabb {
        Aabb {
            min: Vec3::new(
                self.bound(0, c[0]),
                self.bound(1, c[1]),
                self.bound(2, c[2]),
            ),
            max: Vec3::new(
                self.bound(0, c[0] + 1),
                self.bound(1, c[1] + 1),
                self.bound(2, c[2] + 1),
            ),
        }
    }

    /// 3D-DDA over `[t_in, t_out]` (a sub-interval of the ray's interval in `bounds`): calls
    /// `visit(cell, t_enter, t_leave)` in ray order for every cell whose closed box the ray
    /// touches then, and which returns the current limit (best hit); stops once the next cell
    /// would be entered after `min(limit, t_out)`. Returns the last limit. The first cell is
    /// always visited.
    pub(super) fn walk(
        &self,
        ray: &Ray,
        t_in: f32,
        t_out: f32,
        visit: &mut dyn FnMut(usize, f32, f32) -> f32,
    ) -> f32 {
        let mut c = [0u32; 3];
        let mut t_next = [f32::INFINITY; 3];
        let mut up = [false; 3];
        let mut moving = [false; 3];
        let tb = |a: usize, k: u32| (self.bound(a, k) - ray.origin[a]) * ray.inv_dir[a];
        for a in 0..3 {
            let last = self.n[a] - 1;
            let d = ray.dir[a];
            if d == 0.0 {
                // Parallel to this axis's slabs: any cell whose slab holds the origin's coordinate.
                let o = ray.origin[a];
                let mut k = self.guess(a, o);
                while k > 0 && self.bound(a, k) > o {
                    k -= 1;
                }
                while k < last && self.bound(a, k + 1) < o {
                    k += 1;
                }
                c[a] = k;
                continue;
            }
            // The first cell, in travel order, whose slab's parameter interval holds t_in
            // (computed with the same expression as `Aabb::ray_interval`).
            let mut k = self.guess(a, ray.at(t_in)[a]);
            if d > 0.0 {
                while k > 0 && tb(a, k) >= t_in {
                    k -= 1;
                }
                while k < last && tb(a, k + 1) < t_in {
                    k += 1;
                }
                t_next[a] = tb(a, k + 1);
                up[a] = true;
            } else {
                while k < last && tb(a, k + 1) >= t_in {
                    k += 1;
                }
                while k > 0 && tb(a, k) < t_in {
                    k -= 1;
                }
                t_next[a] = tb(a, k);
            }
            c[a] = k;
            moving[a] = true;
        }
        let step = |c: [u32; 3], mask: u32| -> Option<[u32; 3]> {
            let mut c = c;
            for a in 0..3 {
                if mask >> a & 1 == 1 {
                    if up[a] {
                        if c[a] + 1 >= self.n[a] {
                            return None;
                        }
                        c[a] += 1;
                    } else {
                        c[a] = c[a].checked_sub(1)?;
                    }
                }
            }
            Some(c)
        };
        let mut t = t_in;
        loop {
            let t_min = t_next[0].min(t_next[1]).min(t_next[2]);
            let mut limit = visit(self.linear(c), t, t_min.min(t_out).max(t));
            let go_on = t_min <= t_out.min(limit);
            if !go_on {
                return limit;
            }
            let mask = (0..3)
                .filter(|&a| moving[a] && t_next[a] == t_min)
                .fold(0u32, |m, a| m | 1 << a);
            if mask == 0 {
                return limit;
            }
            // Crossing several boundaries at once: the cells touched only at this edge/corner.
            let mut sub = (mask - 1) & mask;
            while sub != 0 {
                if let Some(cc) = step(c, sub) {
                    if t_min <= limit {
                        limit = visit(self.linear(cc), t_min, t_min);
                    }
                }
                sub = (sub - 1) & mask;
            }
            let go_on = t_min <= limit;
            if !go_on {
                return limit;
            }
            match step(c, mask) {
                Some(cc) => c = cc,
                None => return limit,
            }
            for a in 0..3 {
                if mask >> a & 1 == 1 {
                    t_next[a] = if up[a] { tb(a, c[a] + 1) } else { tb(a, c[a]) };
                }
            }
            t = t_min;
        }
    }
}

/// The cell range a radius query visits, widened for rounding in `p ± r`.
pub(super) fn radius_ranges(lat: &Lattice, p: Vec3, r: f32) -> Ranges {
    let r = r.abs();
    let m = (Vec3::splat(r) + p.abs()) * RADIUS_SLACK;
    lat.ranges(p - r - m, p + r + m)
}
