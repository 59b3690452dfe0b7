//! Regular grid (10.2) and nested grid (10.3).
//!
//! A [`Grid`] splits the items' bounding box into n1×n2×n3 equal cells, each listing every
//! object whose closed box meets the cell; a [`NestedGrid`] gives crowded cells grids of their
//! own. Both answer the [`SpatialIndex`] queries exactly as brute force does, bit for bit:
//! - cell boundaries come from one function, `b_k = min(min + k·h, max)`; objects are listed by,
//!   and rays walk across, exactly these values, so rounding cannot lose an object;
//! - an object listed in several cells is reported once with no per-query state: only from the
//!   cell that owns a canonical point of it (box query: the query's min corner clamped into the
//!   object; radius query: the object's point nearest to the centre);
//! - the ray walk (3D-DDA, Amanatides–Woo) also visits the cells it only touches where it
//!   crosses two or three boundaries at once, and stops once the next cell is entered after the
//!   best hit so far.
use glam::Vec3;

use super::aabb::{Aabb, Ray};
use super::query::{DynamicIndex, Hits, SpatialIndex};

/// Most cells in one grid (or one level of a nested grid); larger requests are halved along
/// their longest axis until they fit.
pub const MAX_CELLS: u64 = 1 << 24;
/// Most cells along one axis.
pub const MAX_AXIS_CELLS: u32 = 1 << 16;
/// Objects per cell aimed at by [`GridResolution::default`]: about N cells in all, i.e. about
/// ∛N per axis for a cube, scaled by the box's aspect.
pub const DEFAULT_PER_CELL: f32 = 1.0;
/// Relative widening of a radius query's cell range, covering rounding in `p ± r`.
const RADIUS_SLACK: f32 = 1e-5;
const NONE: u32 = u32::MAX;

/// How many cells a grid gets. An axis along which the box has no extent always gets one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GridResolution {
    /// Exactly these counts per axis (at least 1 each).
    Cells([u32; 3]),
    /// Cells of about this side length (`ceil(extent / size)` per axis).
    CellSize(f32),
    /// About this many objects per cell on average: `N / per_cell` cells, split among the axes
    /// in proportion to the box's extents (flat axes get one cell).
    PerCell(f32),
}

impl Default for GridResolution {
    fn default() -> Self {
        GridResolution::PerCell(DEFAULT_PER_CELL)
    }
}

impl GridResolution {
    /// Cell counts for `n_items` objects in `bounds`. A non-positive or non-finite size or
    /// density falls back to the default.
    pub fn cells(self, bounds: &Aabb, n_items: usize) -> [u32; 3] {
        let e = bounds.extent();
        let e = [f64::from(e.x), f64::from(e.y), f64::from(e.z)];
        let raw = match self {
            GridResolution::Cells(c) => c.map(f64::from),
            GridResolution::CellSize(s) if s.is_finite() && s > 0.0 => {
                e.map(|x| (x / f64::from(s)).ceil())
            }
            GridResolution::PerCell(l) if l.is_finite() && l > 0.0 => {
                cells_for_count(e, n_items as f64 / f64::from(l))
            }
            _ => cells_for_count(e, n_items as f64 / f64::from(DEFAULT_PER_CELL)),
        };
        let mut n = [1u32; 3];
        for ((n, &r), &e) in n.iter_mut().zip(&raw).zip(&e) {
            if e > 0.0 && r >= 1.0 {
                *n = r.min(f64::from(MAX_AXIS_CELLS)) as u32;
            }
        }
        while n.iter().map(|&x| u64::from(x)).product::<u64>() > MAX_CELLS {
            let a = (0..3).max_by_key(|&a| n[a]).unwrap_or(0);
            n[a] = (n[a] / 2).max(1);
        }
        n
    }
}

/// Per-axis counts giving about `target` cells of equal sides over the non-flat axes.
fn cells_for_count(e: [f64; 3], target: f64) -> [f64; 3] {
    let target = target.max(1.0);
    let mut active = e.map(|x| x > 0.0);
    loop {
        let d = active.iter().filter(|&&x| x).count();
        if d == 0 {
            return [1.0; 3];
        }
        let vol: f64 = (0..3).filter(|&a| active[a]).map(|a| e[a]).product();
        let side = (vol / target).powf(1.0 / d as f64);
        let mut changed = false;
        for a in 0..3 {
            // An axis thinner than one cell gets exactly one; share the cells among the rest.
            if active[a] && e[a] / side < 1.0 {
                active[a] = false;
                changed = true;
            }
        }
        if !changed {
            return std::array::from_fn(|a| {
                if active[a] {
                    (e[a] / side).round().max(1.0)
                } else {
                    1.0
                }
            });
        }
    }
}

type Ranges = [(u32, u32); 3];

fn range_len(r: &Ranges) -> u64 {
    r.iter()
        .map(|&(lo, hi)| if hi >= lo { u64::from(hi - lo) + 1 } else { 0 })
        .product()
}

fn for_cells(r: &Ranges, mut f: impl FnMut([u32; 3])) {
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
struct Lattice {
    bounds: Aabb,
    n: [u32; 3],
    h: Vec3,
    inv_h: Vec3,
}

impl Lattice {
    fn new(bounds: Aabb, n: [u32; 3]) -> Lattice {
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

    fn count(&self) -> usize {
        self.n.iter().map(|&x| x as usize).product()
    }

    fn linear(&self, c: [u32; 3]) -> usize {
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

    fn ranges(&self, min: Vec3, max: Vec3) -> Ranges {
        std::array::from_fn(|a| self.range(a, min[a], max[a]))
    }

    /// The single cell owning coordinate `x` along axis `a`: the first one whose slab holds it
    /// (`range(x, x).0`). Whether cell `k` is it, without searching.
    fn owns(&self, a: usize, k: u32, x: f32) -> bool {
        (k == 0 || self.bound(a, k) < x) && (k == self.n[a] - 1 || x <= self.bound(a, k + 1))
    }

    fn owns_point(&self, c: [u32; 3], p: Vec3) -> bool {
        (0..3).all(|a| self.owns(a, c[a], p[a]))
    }

    fn point_cell(&self, p: Vec3) -> [u32; 3] {
        std::array::from_fn(|a| self.range(a, p[a], p[a]).0)
    }

    fn cell_box(&self, c: [u32; 3]) -> Aabb {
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
    fn walk(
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
fn radius_ranges(lat: &Lattice, p: Vec3, r: f32) -> Ranges {
    let r = r.abs();
    let m = (Vec3::splat(r) + p.abs()) * RADIUS_SLACK;
    lat.ranges(p - r - m, p + r + m)
}

/// A regular grid (10.2): CSR cell lists of object slots, plus per-cell chains for objects
/// inserted later and an overflow list (scanned by every query) for inserted boxes that are not
/// finite or not inside the grid's box. Rebuilds itself (amortised O(1) per update) when the
/// overflow, the removed objects or the growth since the last build get large.
#[derive(Clone, Debug)]
pub struct Grid {
    lat: Lattice,
    resolution: GridResolution,
    items: Vec<(u32, Aabb)>,
    live: Vec<bool>,
    start: Vec<u32>,
    refs: Vec<u32>,
    /// First chain entry per cell for inserted objects; empty until the first insert.
    head: Vec<u32>,
    /// (slot, next) chain entries.
    chain: Vec<(u32, u32)>,
    overflow: Vec<u32>,
    n_live: usize,
    n_dead: usize,
    n_built: usize,
    n_overflow_finite: usize,
}

impl Grid {
    /// The grid over the items' bounding box with the default resolution (about one object per
    /// cell). `None` if a box is not finite or has `min > max`.
    pub fn new(items: &[(u32, Aabb)]) -> Option<Grid> {
        Grid::build(items, GridResolution::default())
    }

    /// `None` if a box is not finite or has `min > max`, or if the cell lists would exceed
    /// 2³² entries.
    pub fn build(items: &[(u32, Aabb)], resolution: GridResolution) -> Option<Grid> {
        if !items.iter().all(|(_, b)| b.is_valid()) {
            return None;
        }
        let bounds = Aabb::of_items(items);
        let lat = Lattice::new(bounds, resolution.cells(&bounds, items.len()));
        let ranges: Vec<Ranges> = items
            .iter()
            .map(|(_, b)| lat.ranges(b.min, b.max))
            .collect();
        let total: u64 = ranges.iter().map(range_len).sum();
        if total >= u64::from(u32::MAX) {
            return None;
        }
        let count = lat.count();
        let mut start = vec![0u32; count + 1];
        for r in &ranges {
            for_cells(r, |c| start[lat.linear(c) + 1] += 1);
        }
        for i in 0..count {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut refs = vec![0u32; total as usize];
        for (slot, r) in ranges.iter().enumerate() {
            for_cells(r, |c| {
                let f = &mut fill[lat.linear(c)];
                refs[*f as usize] = slot as u32;
                *f += 1;
            });
        }
        Some(Grid {
            lat,
            resolution,
            items: items.to_vec(),
            live: vec![true; items.len()],
            start,
            refs,
            head: Vec::new(),
            chain: Vec::new(),
            overflow: Vec::new(),
            n_live: items.len(),
            n_dead: 0,
            n_built: items.len(),
            n_overflow_finite: 0,
        })
    }

    /// Cells per axis.
    pub fn cells(&self) -> [u32; 3] {
        self.lat.n
    }

    /// The grid's box (objects inserted outside it go to the overflow list).
    pub fn bounds(&self) -> Aabb {
        self.lat.bounds
    }

    /// The closed box of cell `c`, `None` outside the grid.
    pub fn cell_box(&self, c: [u32; 3]) -> Option<Aabb> {
        (0..3)
            .all(|a| c[a] < self.lat.n[a])
            .then(|| self.lat.cell_box(c))
    }

    /// The ids listed in cell `c` (empty outside the grid).
    pub fn cell_ids(&self, c: [u32; 3]) -> Vec<u32> {
        let mut ids = Vec::new();
        if (0..3).all(|a| c[a] < self.lat.n[a]) {
            self.for_each_slot(self.lat.linear(c), |s| ids.push(self.items[s as usize].0));
        }
        ids
    }

    /// Ids in the overflow list.
    pub fn overflow_ids(&self) -> Vec<u32> {
        self.overflow
            .iter()
            .map(|&s| self.items[s as usize].0)
            .collect()
    }

    fn for_each_slot(&self, cell: usize, mut f: impl FnMut(u32)) {
        let (s, e) = (self.start[cell] as usize, self.start[cell + 1] as usize);
        for &slot in &self.refs[s..e] {
            if self.live[slot as usize] {
                f(slot);
            }
        }
        if let Some(&h) = self.head.get(cell) {
            let mut e = h;
            while let Some(&(slot, next)) = self.chain.get(e as usize) {
                if self.live[slot as usize] {
                    f(slot);
                }
                e = next;
            }
        }
    }

    fn overflow_items(&self) -> impl Iterator<Item = (u32, (u32, Aabb))> + '_ {
        self.overflow.iter().map(|&s| (s, self.items[s as usize]))
    }

    fn find(&self, id: u32, b: &Aabb) -> Option<u32> {
        if b.is_valid() && self.lat.bounds.contains(b) {
            let cell = self.lat.linear(self.lat.point_cell(b.min));
            let mut found = None;
            self.for_each_slot(cell, |s| {
                if found.is_none() && self.items[s as usize] == (id, *b) {
                    found = Some(s);
                }
            });
            if found.is_some() {
                return found;
            }
        }
        if let Some(&s) = self
            .overflow
            .iter()
            .find(|&&s| self.items[s as usize].0 == id)
        {
            return Some(s);
        }
        (0..self.items.len())
            .find(|&s| self.live[s] && self.items[s].0 == id)
            .map(|s| s as u32)
    }

    fn maybe_rebuild(&mut self) {
        let grown = self.n_live > 2 * self.n_built + 16;
        let dead = self.n_dead > self.n_live + 16;
        let outside = self.n_overflow_finite > 8 && self.n_overflow_finite * 4 > self.n_live;
        if !(grown || dead || outside) {
            return;
        }
        type Items = Vec<(u32, Aabb)>;
        let (good, bad): (Items, Items) = (0..self.items.len())
            .filter(|&s| self.live[s])
            .map(|s| self.items[s])
            .partition(|(_, b)| b.is_valid());
        if let Some(mut g) = Grid::build(&good, self.resolution) {
            for it in bad {
                g.overflow.push(g.items.len() as u32);
                g.items.push(it);
                g.live.push(true);
                g.n_live += 1;
            }
            g.n_built = g.n_live;
            *self = g;
        }
    }
}

impl SpatialIndex for Grid {
    fn name(&self) -> &'static str {
        "grid"
    }

    fn len(&self) -> usize {
        self.n_live
    }

    fn query_box(&self, q: &Aabb, out: &mut Vec<u32>) {
        out.extend(
            self.overflow_items()
                .filter(|(_, (_, b))| b.overlaps(q))
                .map(|(_, (id, _))| id),
        );
        if !q.overlaps(&self.lat.bounds) {
            return;
        }
        for_cells(&self.lat.ranges(q.min, q.max), |c| {
            self.for_each_slot(self.lat.linear(c), |s| {
                let (id, b) = self.items[s as usize];
                if b.overlaps(q) && self.lat.owns_point(c, q.min.max(b.min).min(b.max)) {
                    out.push(id);
                }
            });
        });
    }

    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        let r2 = r * r;
        out.extend(
            self.overflow_items()
                .filter(|(_, (_, b))| b.distance_sq(p) <= r2)
                .map(|(_, (id, _))| id),
        );
        let near = self.lat.bounds.distance_sq(p) <= r2;
        if !near {
            return;
        }
        for_cells(&radius_ranges(&self.lat, p, r), |c| {
            self.for_each_slot(self.lat.linear(c), |s| {
                let (id, b) = self.items[s as usize];
                if b.distance_sq(p) <= r2 && self.lat.owns_point(c, p.max(b.min).min(b.max)) {
                    out.push(id);
                }
            });
        });
    }

    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut hits = Hits::new(t_max, exact);
        for (s, it) in self.overflow_items() {
            hits.test(s, ray, it);
        }
        if let Some((t0, t1)) = self.lat.bounds.ray_interval(ray, hits.limit()) {
            self.lat.walk(ray, t0, t1, &mut |cell, _, _| {
                self.for_each_slot(cell, |s| hits.test(s, ray, self.items[s as usize]));
                hits.limit()
            });
        }
        hits.best
    }
}

impl DynamicIndex for Grid {
    /// Boxes inside the grid's box are listed in the cells they meet; others (outside, not
    /// finite or inverted) go to the overflow list, with brute force's semantics.
    fn insert(&mut self, id: u32, b: Aabb) {
        let slot = self.items.len() as u32;
        self.items.push((id, b));
        self.live.push(true);
        self.n_live += 1;
        if b.is_valid() && self.lat.bounds.contains(&b) {
            if self.head.is_empty() {
                self.head = vec![NONE; self.lat.count()];
            }
            for_cells(&self.lat.ranges(b.min, b.max), |c| {
                let h = &mut self.head[self.lat.linear(c)];
                self.chain.push((slot, *h));
                *h = (self.chain.len() - 1) as u32;
            });
        } else {
            self.overflow.push(slot);
            if b.is_valid() {
                self.n_overflow_finite += 1;
            }
        }
        self.maybe_rebuild();
    }

    /// Finds the object by id (first where `b` lists it), like [`BruteForce`] ignoring a `b` that
    /// does not match.
    ///
    /// [`BruteForce`]: super::query::BruteForce
    fn remove(&mut self, id: u32, b: &Aabb) -> bool {
        let Some(slot) = self.find(id, b) else {
            return false;
        };
        self.live[slot as usize] = false;
        self.n_live -= 1;
        self.n_dead += 1;
        if let Some(k) = self.overflow.iter().position(|&s| s == slot) {
            self.overflow.swap_remove(k);
            if self.items[slot as usize].1.is_valid() {
                self.n_overflow_finite = self.n_overflow_finite.saturating_sub(1);
            }
        }
        self.maybe_rebuild();
        true
    }
}

/// Parameters of a [`NestedGrid`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NestedGridParams {
    /// Resolution of the top grid; default `PerCell(4.0)` (coarse).
    pub top: GridResolution,
    /// Resolution of each sub-grid, from its own objects and box; default `PerCell(2.0)`.
    pub sub: GridResolution,
    /// A cell holding more than this many objects gets a sub-grid; default 16.
    pub threshold: usize,
    /// Levels, the top one included (1 = a plain grid); default 3, at most
    /// [`MAX_NESTED_DEPTH`].
    pub max_depth: u32,
}

/// Most levels of a [`NestedGrid`].
pub const MAX_NESTED_DEPTH: u32 = 8;

impl Default for NestedGridParams {
    fn default() -> Self {
        NestedGridParams {
            top: GridResolution::PerCell(4.0),
            sub: GridResolution::PerCell(2.0),
            threshold: 16,
            max_depth: 3,
        }
    }
}

#[derive(Clone, Debug)]
struct Level {
    lat: Lattice,
    /// This level's cells are `cells[base..base + lat.count()]`.
    base: usize,
}

#[derive(Clone, Copy, Debug)]
struct NCell {
    /// The sub-grid's level, or `NONE` for a leaf listing `refs[start..start + len]`.
    child: u32,
    start: u32,
    len: u32,
}

/// A nested grid (10.3): a coarse grid whose crowded cells (more than `threshold` objects) get
/// their own sub-grid, recursively up to `max_depth` levels. A sub-grid spans the part of its
/// cell its objects occupy (their boxes clipped to the cell), so a dense cluster in a large cell
/// ("teapot in a stadium") is resolved at the next level. A cell keeps its list instead when
/// every object covers that whole part, or when the sub-grid would leave some sub-cell with all
/// of them (it would separate nothing: boxes meeting along a face, say).
#[derive(Clone, Debug)]
pub struct NestedGrid {
    levels: Vec<Level>,
    cells: Vec<NCell>,
    refs: Vec<u32>,
    items: Vec<(u32, Aabb)>,
}

impl NestedGrid {
    /// With the default parameters; `None` as for [`NestedGrid::build`].
    pub fn new(items: &[(u32, Aabb)]) -> Option<NestedGrid> {
        NestedGrid::build(items, NestedGridParams::default())
    }

    /// `None` if a box is not finite or has `min > max`, or if the cell lists would exceed
    /// 2³² entries.
    pub fn build(items: &[(u32, Aabb)], params: NestedGridParams) -> Option<NestedGrid> {
        if !items.iter().all(|(_, b)| b.is_valid()) {
            return None;
        }
        let params = NestedGridParams {
            max_depth: params.max_depth.clamp(1, MAX_NESTED_DEPTH),
            ..params
        };
        let mut g = NestedGrid {
            levels: Vec::new(),
            cells: Vec::new(),
            refs: Vec::new(),
            items: items.to_vec(),
        };
        let slots: Vec<u32> = (0..items.len() as u32).collect();
        g.build_level(Aabb::of_items(items), &slots, 1, &params)?;
        Some(g)
    }

    fn build_level(
        &mut self,
        bounds: Aabb,
        slots: &[u32],
        depth: u32,
        p: &NestedGridParams,
    ) -> Option<u32> {
        let res = if depth == 1 { p.top } else { p.sub };
        let lat = Lattice::new(bounds, res.cells(&bounds, slots.len()));
        let count = lat.count();
        // Bucket the slots by cell (a temporary CSR).
        let ranges: Vec<Ranges> = slots
            .iter()
            .map(|&s| {
                let b = self.items[s as usize].1;
                lat.ranges(b.min, b.max)
            })
            .collect();
        let total: u64 = ranges.iter().map(range_len).sum();
        if total + self.refs.len() as u64 >= u64::from(u32::MAX) {
            return None;
        }
        let mut start = vec![0usize; count + 1];
        for r in &ranges {
            for_cells(r, |c| start[lat.linear(c) + 1] += 1);
        }
        // A sub-grid must leave every cell with fewer objects than its parent cell had:
        // otherwise it separates nothing (boxes meeting along a face, say) and only multiplies.
        if depth > 1 && start.iter().any(|&n| n >= slots.len()) {
            return None;
        }
        let base = self.cells.len();
        let li = self.levels.len() as u32;
        self.cells.resize(
            base + count,
            NCell {
                child: NONE,
                start: 0,
                len: 0,
            },
        );
        for i in 0..count {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut bucket = vec![0u32; total as usize];
        for (&s, r) in slots.iter().zip(&ranges) {
            for_cells(r, |c| {
                let f = &mut fill[lat.linear(c)];
                bucket[*f] = s;
                *f += 1;
            });
        }
        self.levels.push(Level { lat, base });
        let lat = &self.levels[li as usize].lat.clone();
        for_cells(
            &[(0, lat.n[0] - 1), (0, lat.n[1] - 1), (0, lat.n[2] - 1)],
            |c| {
                let cell = lat.linear(c);
                let list = &bucket[start[cell]..start[cell + 1]];
                if list.len() > p.threshold && depth < p.max_depth {
                    let cb = lat.cell_box(c);
                    let clip = list.iter().fold(Aabb::EMPTY, |acc, &s| {
                        acc.merge(self.items[s as usize].1.intersection(cb))
                    });
                    let separable = list
                        .iter()
                        .any(|&s| !self.items[s as usize].1.contains(&clip));
                    let sub_cells = Lattice::new(clip, p.sub.cells(&clip, list.len())).count();
                    if separable && sub_cells > 1 {
                        if let Some(child) = self.build_level(clip, list, depth + 1, p) {
                            self.cells[base + cell].child = child;
                            return;
                        }
                    }
                }
                self.cells[base + cell] = NCell {
                    child: NONE,
                    start: self.refs.len() as u32,
                    len: list.len() as u32,
                };
                self.refs.extend_from_slice(list);
            },
        );
        Some(li)
    }

    /// Levels in use (1 = no cell was subdivided).
    pub fn depth(&self) -> u32 {
        fn rec(g: &NestedGrid, li: usize) -> u32 {
            let lv = &g.levels[li];
            1 + g.cells[lv.base..lv.base + lv.lat.count()]
                .iter()
                .filter(|c| c.child != NONE)
                .map(|c| rec(g, c.child as usize))
                .max()
                .unwrap_or(0)
        }
        rec(self, 0)
    }

    /// Number of grids (the top one and every sub-grid).
    pub fn grid_count(&self) -> usize {
        self.levels.len()
    }

    /// The leaf cell (index into `cells`) owning point `x`.
    fn leaf_of(&self, x: Vec3) -> usize {
        let mut li = 0usize;
        loop {
            let lv = &self.levels[li];
            let ci = lv.base + lv.lat.linear(lv.lat.point_cell(x));
            match self.cells[ci].child {
                NONE => return ci,
                child => li = child as usize,
            }
        }
    }

    fn leaf_slots(&self, cell: &NCell) -> &[u32] {
        &self.refs[cell.start as usize..(cell.start + cell.len) as usize]
    }

    fn box_level(&self, li: usize, q: &Aabb, out: &mut Vec<u32>) {
        let lv = &self.levels[li];
        for_cells(&lv.lat.ranges(q.min, q.max), |c| {
            let ci = lv.base + lv.lat.linear(c);
            let cell = &self.cells[ci];
            if cell.child != NONE {
                if self.levels[cell.child as usize].lat.bounds.overlaps(q) {
                    self.box_level(cell.child as usize, q, out);
                }
                return;
            }
            for &s in self.leaf_slots(cell) {
                let (id, b) = self.items[s as usize];
                if b.overlaps(q) && self.leaf_of(q.min.max(b.min).min(b.max)) == ci {
                    out.push(id);
                }
            }
        });
    }

    fn radius_level(&self, li: usize, p: Vec3, r: f32, out: &mut Vec<u32>) {
        let lv = &self.levels[li];
        let r2 = r * r;
        for_cells(&radius_ranges(&lv.lat, p, r), |c| {
            let ci = lv.base + lv.lat.linear(c);
            let cell = &self.cells[ci];
            if cell.child != NONE {
                if self.levels[cell.child as usize].lat.bounds.distance_sq(p) <= r2 {
                    self.radius_level(cell.child as usize, p, r, out);
                }
                return;
            }
            for &s in self.leaf_slots(cell) {
                let (id, b) = self.items[s as usize];
                if b.distance_sq(p) <= r2 && self.leaf_of(p.max(b.min).min(b.max)) == ci {
                    out.push(id);
                }
            }
        });
    }

    fn ray_level(&self, li: usize, ray: &Ray, t0: f32, t1: f32, hits: &mut Hits) {
        let lv = &self.levels[li];
        lv.lat.walk(ray, t0, t1, &mut |cell, tc0, tc1| {
            let cell = &self.cells[lv.base + cell];
            if cell.child != NONE {
                let sub = &self.levels[cell.child as usize].lat.bounds;
                if let Some((a, b)) = sub.ray_interval(ray, hits.limit()) {
                    let (s0, s1) = (a.max(tc0), b.min(tc1));
                    if s0 <= s1 {
                        self.ray_level(cell.child as usize, ray, s0, s1, hits);
                    }
                }
            } else {
                for &s in self.leaf_slots(cell) {
                    hits.test(s, ray, self.items[s as usize]);
                }
            }
            hits.limit()
        });
    }
}

impl SpatialIndex for NestedGrid {
    fn name(&self) -> &'static str {
        "nested-grid"
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    fn query_box(&self, q: &Aabb, out: &mut Vec<u32>) {
        if self.levels[0].lat.bounds.overlaps(q) {
            self.box_level(0, q, out);
        }
    }

    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        if self.levels[0].lat.bounds.distance_sq(p) <= r * r {
            self.radius_level(0, p, r, out);
        }
    }

    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut hits = Hits::new(t_max, exact);
        if let Some((t0, t1)) = self.levels[0].lat.bounds.ray_interval(ray, t_max) {
            self.ray_level(0, ray, t0, t1, &mut hits);
        }
        hits.best
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{
        self, assert_matches_brute_force, assert_queries_find_something, b, degenerate_scenes,
        identical_boxes, items, lattice_4096, lattice_4096_queries, meeting_boxes, queries,
        teapot_among_blocks, teapot_queries, INVERTED,
    };
    use super::super::query::BruteForce;
    use super::*;
    use proptest::prelude::*;

    fn grids(items: &[(u32, Aabb)]) -> Vec<Grid> {
        [
            GridResolution::default(),
            GridResolution::Cells([1, 1, 1]),
            GridResolution::Cells([7, 3, 5]),
            GridResolution::CellSize(4.0),
            GridResolution::PerCell(0.25),
        ]
        .into_iter()
        .map(|r| Grid::build(items, r).unwrap())
        .collect()
    }

    fn nested(items: &[(u32, Aabb)]) -> Vec<NestedGrid> {
        let deep = NestedGridParams {
            top: GridResolution::Cells([2, 2, 2]),
            sub: GridResolution::Cells([3, 2, 2]),
            threshold: 2,
            max_depth: 4,
        };
        vec![
            NestedGrid::new(items).unwrap(),
            NestedGrid::build(items, deep).unwrap(),
        ]
    }

    #[test]
    fn object_is_listed_in_every_cell_it_overlaps_along_all_three_axes() {
        // ERRATUM (10.2): the book's j and k loops increment i; each axis advances its own index.
        let items = [
            (0, b([0.0; 3], [10.0, 6.0, 4.0])), // fixes the grid box
            (1, b([1.0, 1.0, 1.0], [6.0, 4.5, 3.5])),
        ];
        let g = Grid::build(&items, GridResolution::Cells([5, 3, 2])).unwrap();
        assert_eq!(g.cells(), [5, 3, 2]);
        for k in 0..2 {
            for j in 0..3 {
                for i in 0..5 {
                    let cell = g.cell_box([i, j, k]).unwrap();
                    let listed = g.cell_ids([i, j, k]).contains(&1);
                    assert_eq!(listed, cell.overlaps(&items[1].1), "cell {i} {j} {k}");
                }
            }
        }
        // Cells (0..=3, 0..=2, 0..=1): 4·3·2 of them, with j and k above 0.
        assert!(g.cell_ids([3, 2, 1]).contains(&1));
    }

    #[test]
    fn cell_index_is_clamped_to_the_last_cell() {
        let items = [
            (0, b([0.0; 3], [1.0; 3])),
            (1, b([1.0; 3], [1.0; 3])), // on the max corner
            (2, b([0.0; 3], [0.0; 3])), // on the min corner
        ];
        let g = Grid::build(&items, GridResolution::Cells([4, 4, 4])).unwrap();
        assert_eq!(g.cell_ids([3, 3, 3]), vec![0, 1]);
        assert_eq!(g.cell_ids([0, 0, 0]), vec![0, 2]);
        assert!(g.cell_box([4, 0, 0]).is_none());
        assert!(g.cell_ids([4, 0, 0]).is_empty());
        // The last cell ends exactly at the grid's max.
        assert_eq!(g.cell_box([3, 3, 3]).unwrap().max, Vec3::ONE);
    }

    #[test]
    fn default_resolution_is_about_one_object_per_cell_scaled_by_aspect() {
        let cube = b([0.0; 3], [1.0; 3]);
        assert_eq!(GridResolution::default().cells(&cube, 1000), [10, 10, 10]);
        let slab = b([0.0; 3], [4.0, 2.0, 1.0]);
        assert_eq!(GridResolution::default().cells(&slab, 512), [16, 8, 4]);
        // Flat in z: the cells go to x and y.
        let flat = b([0.0; 3], [10.0, 10.0, 0.0]);
        assert_eq!(GridResolution::default().cells(&flat, 100), [10, 10, 1]);
        // Very thin in z: one cell there, the rest shared by x and y.
        let thin = b([0.0; 3], [10.0, 10.0, 0.01]);
        assert_eq!(GridResolution::default().cells(&thin, 100), [10, 10, 1]);
        assert_eq!(GridResolution::PerCell(8.0).cells(&cube, 1000), [5, 5, 5]);
        assert_eq!(GridResolution::CellSize(0.3).cells(&slab, 0), [14, 7, 4]);
        assert_eq!(GridResolution::default().cells(&cube, 0), [1, 1, 1]);
        let huge = GridResolution::Cells([u32::MAX; 3]).cells(&cube, 1);
        assert!(huge.iter().map(|&n| n as u64).product::<u64>() <= MAX_CELLS);
        assert_eq!(
            GridResolution::CellSize(f32::NAN).cells(&cube, 1000),
            [10, 10, 10]
        );
    }

    #[test]
    fn builders_reject_non_finite_or_inverted_boxes() {
        let nan = b([0.0; 3], [f32::NAN, 1.0, 1.0]);
        let inf = b([0.0; 3], [f32::INFINITY, 1.0, 1.0]);
        for bad in [nan, inf, INVERTED] {
            let items = [(0, b([0.0; 3], [1.0; 3])), (1, bad)];
            assert!(Grid::new(&items).is_none());
            assert!(NestedGrid::new(&items).is_none());
        }
    }

    #[test]
    fn boxes_meeting_at_a_point_or_face_do_not_blow_up() {
        let q = teapot_queries();
        let deep = NestedGridParams {
            threshold: 1,
            max_depth: MAX_NESTED_DEPTH,
            ..Default::default()
        };
        for items in meeting_boxes() {
            let g = NestedGrid::build(&items, deep).unwrap();
            assert!(g.grid_count() <= 8, "{} grids", g.grid_count());
            assert_matches_brute_force(&g, &items, &q);
        }
    }

    #[test]
    fn degenerate_scenes_answer_like_brute_force() {
        let q = teapot_queries();
        for items in degenerate_scenes() {
            for g in grids(&items) {
                assert_matches_brute_force(&g, &items, &q);
            }
            for g in nested(&items) {
                assert_matches_brute_force(&g, &items, &q);
            }
        }
    }

    #[test]
    fn nested_grid_subdivides_crowded_cells_only() {
        let items = teapot_among_blocks();
        let g = NestedGrid::new(&items).unwrap();
        assert!(g.depth() >= 2, "the cluster's cell gets a sub-grid");
        let plain = NestedGrid::build(
            &items,
            NestedGridParams {
                max_depth: 1,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!((plain.depth(), plain.grid_count()), (1, 1));
        let same = identical_boxes(100);
        assert_eq!(NestedGrid::new(&same).unwrap().depth(), 1, "inseparable");
    }

    #[test]
    fn teapot_in_a_stadium_answers_like_brute_force() {
        let items = teapot_among_blocks();
        let q = teapot_queries();
        assert_queries_find_something(&items, &q);
        for g in grids(&items) {
            assert_matches_brute_force(&g, &items, &q);
        }
        for g in nested(&items) {
            assert_matches_brute_force(&g, &items, &q);
        }
    }

    #[test]
    fn scene_of_4096_objects_answers_like_brute_force() {
        let items = lattice_4096();
        let q = lattice_4096_queries();
        let g = Grid::new(&items).unwrap();
        let cells = g.cells().iter().product::<u32>();
        assert!((2048..=8192).contains(&cells), "{cells} cells");
        assert_matches_brute_force(&g, &items, &q);
        assert_matches_brute_force(&NestedGrid::new(&items).unwrap(), &items, &q);
    }

    #[test]
    fn inserted_boxes_outside_the_grid_overflow_and_are_found() {
        let items = [(0, b([0.0; 3], [1.0; 3]))];
        let mut g = Grid::new(&items).unwrap();
        g.insert(1, b([5.0; 3], [6.0; 3]));
        g.insert(2, b([0.5; 3], [0.6; 3]));
        g.insert(
            3,
            Aabb {
                min: Vec3::NAN,
                max: Vec3::ONE,
            },
        );
        assert_eq!(g.overflow_ids(), vec![1, 3]);
        assert_eq!(g.len(), 4);
        let mut out = Vec::new();
        g.query_box(&b([0.0; 3], [10.0; 3]), &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![0, 1, 2]);
        assert!(g.remove(1, &b([5.0; 3], [6.0; 3])));
        assert!(!g.remove(1, &b([5.0; 3], [6.0; 3])));
        assert!(g.remove(2, &b([0.5; 3], [0.6; 3])));
        assert!(!g.remove(9, &b([0.5; 3], [0.6; 3])));
        assert_eq!(g.len(), 2);
        assert_eq!(g.overflow_ids(), vec![3]);
    }

    #[derive(Clone, Debug)]
    enum Op {
        Insert(Aabb),
        Remove(usize),
        RemoveMissing,
    }

    fn op() -> impl Strategy<Value = Op> {
        prop_oneof![
            4 => check::aabb().prop_map(Op::Insert),
            // Far outside the initial grid: overflow, then rebuilds.
            1 => check::aabb().prop_map(|b| Op::Insert(Aabb {
                min: b.min * 4.0,
                max: b.max * 4.0
            })),
            1 => Just(Op::Insert(Aabb { min: Vec3::NAN, max: Vec3::ONE })),
            3 => any::<usize>().prop_map(Op::Remove),
            1 => Just(Op::RemoveMissing),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn grid_matches_brute_force(items in items(200), q in queries()) {
            for g in grids(&items) {
                assert_matches_brute_force(&g, &items, &q);
            }
        }

        #[test]
        fn nested_grid_matches_brute_force(items in items(200), q in queries()) {
            for g in nested(&items) {
                assert_matches_brute_force(&g, &items, &q);
            }
        }

        #[test]
        fn grid_inserts_and_removes_match_brute_force(
            start in items(60),
            ops in prop::collection::vec(op(), 0..120),
            q in queries(),
        ) {
            let mut g = Grid::new(&start).unwrap();
            let mut brute = BruteForce::new(&start);
            let mut next = start.len() as u32;
            for (k, op) in ops.into_iter().enumerate() {
                match op {
                    Op::Insert(b) => {
                        g.insert(next, b);
                        brute.insert(next, b);
                        next += 1;
                    }
                    Op::Remove(i) if !brute.items.is_empty() => {
                        let (id, b) = brute.items[i % brute.items.len()];
                        prop_assert!(g.remove(id, &b));
                        prop_assert!(brute.remove(id, &b));
                    }
                    Op::Remove(_) | Op::RemoveMissing => {
                        prop_assert!(!g.remove(next + 7, &Aabb::from_point(Vec3::ZERO)));
                    }
                }
                if k % 40 == 39 {
                    assert_matches_brute_force(&g, &brute.items, &q);
                }
            }
            assert_matches_brute_force(&g, &brute.items, &q);
        }
    }
}
