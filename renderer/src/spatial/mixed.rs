//! Mixed structures (10.9): a coarse uniform grid (10.2) whose cells each hold a small BVH
//! (10.7) of the objects overlapping the cell.
//!
//! - The grid spans the box of all objects with about N / `objects_per_cell` cells, shaped
//!   like that box (axes thinner than 1/1000 of the widest get a single cell), at most
//!   [`MAX_CELLS_PER_AXIS`] per axis. The outer cells extend to infinity, so every point of
//!   space has a cell.
//! - An object overlapping more than `big_object_cells` cells would be copied into all of them
//!   (the grid's "teapot in a stadium" failure); such objects go to one top-level BVH instead,
//!   which every query also asks.
//! - Box and radius queries visit the cells the query box overlaps. An object found in several
//!   of them is reported only from the first: the cell whose index on each axis is the larger
//!   of the object's and the query's first cell index. Both indices come from the same
//!   monotone cell function, so that cell is always visited and holds the object: no duplicate
//!   and no per-query set.
//! - Rays walk the cells front to back with an exact 3D DDA whose crossing parameters are the
//!   same `(boundary − origin)·(1/dir)` products [`Aabb::ray_interval`] computes, so no cell
//!   the ray touches is skipped, corners and rays lying on cell faces included. The walk stops
//!   when the next cell's entry exceeds the best hit (or the grid's exit). An object spanning
//!   several cells may be tested once per cell along the ray.
use glam::Vec3;

use super::aabb::{Aabb, Ray};
use super::bvh::{extents64, Bvh, Node, View, DEFAULT_LEAF_SIZE};
use super::query::SpatialIndex;

/// Target objects per grid cell: coarse cells, each a BVH of a few levels.
pub const DEFAULT_OBJECTS_PER_CELL: usize = 64;
/// Objects overlapping more cells than this go to the top-level BVH (8 = an object of about
/// one cell's size straddling a corner stays in the grid).
pub const DEFAULT_BIG_OBJECT_CELLS: usize = 8;
pub const MAX_CELLS_PER_AXIS: usize = 128;
/// An axis thinner than this fraction of the widest one gets a single cell.
pub const FLAT_AXIS_RATIO: f64 = 1e-3;
/// Relative widening of a radius query's cell range, covering the rounding of `p ± r`.
const RADIUS_SLACK: f32 = 1e-5;
const EMPTY_CELL: u32 = u32::MAX;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MixedParams {
    /// Target objects per cell (0 counts as 1).
    pub objects_per_cell: usize,
    /// Objects overlapping more cells than this go to the top-level BVH.
    pub big_object_cells: usize,
    /// Leaf size of the BVHs (SAH-built).
    pub leaf_size: usize,
}

impl Default for MixedParams {
    fn default() -> MixedParams {
        MixedParams {
            objects_per_cell: DEFAULT_OBJECTS_PER_CELL,
            big_object_cells: DEFAULT_BIG_OBJECT_CELLS,
            leaf_size: DEFAULT_LEAF_SIZE,
        }
    }
}

/// A uniform grid of per-cell BVHs plus a BVH of big objects; see the module doc.
#[derive(Clone, Debug)]
pub struct Mixed {
    dims: [usize; 3],
    /// Interior cell boundaries per axis (`dims[a] − 1` of them, non-decreasing): cell `i`
    /// spans `[cuts[i − 1], cuts[i]]`, with −∞ and +∞ at the ends.
    cuts: [Vec<f32>; 3],
    /// Root node of each cell's BVH (x fastest), or `EMPTY_CELL`.
    cells: Vec<u32>,
    nodes: Vec<Node>,
    items: Vec<(u32, Aabb)>,
    /// Box of the objects kept in the grid (empty when none).
    grid_bounds: Aabb,
    big: Bvh,
    len: usize,
}

/// Cells per axis for `n` objects in `bounds`.
fn grid_dims(bounds: &Aabb, n: usize, per_cell: usize) -> [usize; 3] {
    let ext = extents64(bounds);
    let widest = ext.iter().fold(0.0f64, |a, &b| a.max(b));
    let active: Vec<usize> = (0..3)
        .filter(|&a| ext[a] > 0.0 && ext[a] >= widest * FLAT_AXIS_RATIO)
        .collect();
    let target = (n / per_cell.max(1)).max(1) as f64;
    if active.is_empty() || target <= 1.0 {
        return [1; 3];
    }
    let product: f64 = active.iter().map(|&a| ext[a]).product();
    let h = (product / target).powf(1.0 / active.len() as f64);
    std::array::from_fn(|a| {
        if active.contains(&a) && h > 0.0 {
            ((ext[a] / h).round() as usize).clamp(1, MAX_CELLS_PER_AXIS)
        } else {
            1
        }
    })
}

/// The binary-search bound of a monotone predicate on `lo..hi`: the first index where it is
/// false (true before, false after).
fn partition_point(lo: usize, hi: usize, pred: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (lo, hi);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if pred(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

/// One axis of the ray walk. Cells are numbered by "position" in the order the ray meets
/// them; `lo..=hi` are the positions of the current event.
#[derive(Clone, Copy, Debug)]
struct Axis {
    /// The ray crosses this axis's boundaries (a nonzero direction with finite inverse).
    step: bool,
    forward: bool,
    n: usize,
    cur: usize,
    lo: usize,
    hi: usize,
    /// Position excluded from this event's cells (the cell the walk was already in).
    was: Option<usize>,
}

impl Axis {
    fn cell(&self, k: usize) -> usize {
        if self.forward {
            k
        } else {
            self.n - 1 - k
        }
    }
}

impl Mixed {
    /// Default parameters. `None` when a box is not finite or inverted.
    pub fn new(items: &[(u32, Aabb)]) -> Option<Mixed> {
        Mixed::with_params(items, MixedParams::default())
    }

    pub fn with_params(items: &[(u32, Aabb)], p: MixedParams) -> Option<Mixed> {
        if !items.iter().all(|(_, b)| b.is_valid()) || items.len() >= u32::MAX as usize / 2 {
            return None;
        }
        let all = items.iter().fold(Aabb::EMPTY, |acc, it| acc.merge(it.1));
        let dims = grid_dims(&all, items.len(), p.objects_per_cell);
        let cuts: [Vec<f32>; 3] = std::array::from_fn(|a| {
            let (lo, ext) = (all.min[a] as f64, extents64(&all)[a]);
            (1..dims[a])
                .map(|i| (lo + ext * i as f64 / dims[a] as f64) as f32)
                .collect()
        });
        let mut m = Mixed {
            dims,
            cuts,
            cells: vec![EMPTY_CELL; dims[0] * dims[1] * dims[2]],
            nodes: Vec::new(),
            items: Vec::new(),
            grid_bounds: Aabb::EMPTY,
            big: Bvh::top_down_sah(&[], p.leaf_size)?,
            len: items.len(),
        };

        // Sort the grid objects into cells (counting sort); big ones aside.
        let mut big = Vec::new();
        type Placed = ((u32, Aabb), [usize; 3], [usize; 3]); // object, first and last cell
        let mut placed: Vec<Placed> = Vec::new();
        let mut counts = vec![0usize; m.cells.len() + 1];
        for &(id, b) in items {
            let (lo, hi) = (m.cell_of(b.min), m.cell_of(b.max));
            let spanned: usize = (0..3).map(|a| hi[a] - lo[a] + 1).product();
            if spanned > p.big_object_cells {
                big.push((id, b));
                continue;
            }
            m.for_cells(lo, hi, |c| counts[c + 1] += 1);
            m.grid_bounds = m.grid_bounds.merge(b);
            placed.push(((id, b), lo, hi));
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let mut cursor = counts.clone();
        let mut refs = vec![(0u32, Aabb::EMPTY); counts.last().copied().unwrap_or(0)];
        for &(item, lo, hi) in &placed {
            m.for_cells(lo, hi, |c| {
                if let Some(slot) = refs.get_mut(cursor[c]) {
                    *slot = item;
                }
                cursor[c] += 1;
            });
        }
        for c in 0..m.cells.len() {
            let Some(slice) = refs.get(counts[c]..counts[c + 1]).filter(|s| !s.is_empty()) else {
                continue;
            };
            let (nodes, cell_items, root) = Bvh::top_down_sah(slice, p.leaf_size)?.into_parts();
            let (node_base, item_base) = (m.nodes.len() as u32, m.items.len() as u32);
            m.cells[c] = root + node_base;
            m.nodes
                .extend(nodes.into_iter().map(|n| n.offset(node_base, item_base)));
            m.items.extend(cell_items);
        }
        m.big = Bvh::top_down_sah(&big, p.leaf_size)?;
        Some(m)
    }

    /// Cells per axis.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Objects kept in the top-level BVH rather than the grid.
    pub fn big_objects(&self) -> usize {
        self.big.len()
    }

    /// Object references stored in the cells (objects counted once per cell they overlap).
    pub fn cell_references(&self) -> usize {
        self.items.len()
    }

    /// The cell containing `p` on each axis: the number of boundaries `≤ p` (NaN → 0).
    fn cell_of(&self, p: Vec3) -> [usize; 3] {
        std::array::from_fn(|a| self.cuts[a].partition_point(|&c| c <= p[a]))
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    fn for_cells(&self, lo: [usize; 3], hi: [usize; 3], mut f: impl FnMut(usize)) {
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    f(self.index([x, y, z]));
                }
            }
        }
    }

    fn view(&self) -> View<'_> {
        View {
            nodes: &self.nodes,
            items: &self.items,
        }
    }

    /// True iff `cell` is the one that reports object `b` for a query whose first cell is
    /// `first`: on each axis, `max(first, cell of b.min)`.
    fn reports(&self, b: &Aabb, cell: [usize; 3], first: [usize; 3]) -> bool {
        (0..3).all(|a| {
            cell[a] == first[a]
                || cell[a]
                    .checked_sub(1)
                    .and_then(|k| self.cuts[a].get(k))
                    .is_some_and(|&c| b.min[a] >= c)
        })
    }

    /// Grid part of the box-like queries: the cells `lo..=hi`, with `test` monotone.
    fn visit_range(
        &self,
        lo: [usize; 3],
        hi: [usize; 3],
        test: impl Fn(&Aabb) -> bool,
        out: &mut Vec<u32>,
    ) {
        let single = lo == hi;
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    let cell = [x, y, z];
                    let Some(&root) = self.cells.get(self.index(cell)) else {
                        continue;
                    };
                    if root == EMPTY_CELL {
                        continue;
                    }
                    self.view().visit(root, &test, |(id, b)| {
                        if single || self.reports(b, cell, lo) {
                            out.push(*id);
                        }
                    });
                }
            }
        }
    }

    /// The ray parameter at which the walk along axis `a` enters position `k` (0 → −∞,
    /// n → +∞): boundary `k` forwards, boundary `n − k` backwards.
    fn crossing(&self, a: usize, ax: &Axis, ray: &Ray, k: usize) -> f32 {
        let j = if ax.forward {
            k
        } else {
            ax.n.saturating_sub(k)
        };
        let boundary = match j {
            0 => f32::NEG_INFINITY,
            j if j >= ax.n => f32::INFINITY,
            j => self.cuts[a].get(j - 1).copied().unwrap_or(f32::INFINITY),
        };
        (boundary - ray.origin[a]) * ray.inv_dir[a]
    }

    /// Grid part of the ray query: the DDA walk of the module doc.
    fn walk(
        &self,
        ray: &Ray,
        t_max: f32,
        best: &mut Option<(u32, f32)>,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) {
        let limit = |best: Option<(u32, f32)>| best.map_or(t_max, |(_, t)| t);
        let Some((t0, t1)) = self.grid_bounds.ray_interval(ray, limit(*best)) else {
            return;
        };
        let mut axes: [Axis; 3] = std::array::from_fn(|a| {
            let n = self.dims[a];
            let (o, d, inv) = (ray.origin[a], ray.dir[a], ray.inv_dir[a]);
            let fixed = |lo, hi| Axis {
                step: false,
                forward: true,
                n,
                cur: 0,
                lo,
                hi,
                was: None,
            };
            if d == 0.0 {
                // The ray stays in the slab of cell c(o); an object it can touch has
                // min ≤ o ≤ max, so its cells c(min)..=c(max) include c(o) (one cell suffices
                // even when o lies on a boundary).
                let c = self.cuts[a].partition_point(|&c| c <= o);
                fixed(c, c)
            } else if !inv.is_finite() {
                fixed(0, n - 1) // no reliable crossings: take the whole axis
            } else {
                Axis {
                    step: true,
                    forward: d > 0.0,
                    n,
                    cur: 0,
                    lo: 0,
                    hi: 0,
                    was: None,
                }
            }
        });
        // The first event: cells whose slab interval holds t0.
        for (a, slot) in axes.iter_mut().enumerate() {
            let ax = *slot;
            if ax.step {
                let first = partition_point(0, ax.n, |k| self.crossing(a, &ax, ray, k + 1) < t0);
                let last = partition_point(0, ax.n, |k| self.crossing(a, &ax, ray, k) <= t0);
                let last = last.saturating_sub(1).max(first);
                *slot = Axis {
                    lo: first,
                    hi: last,
                    cur: last,
                    ..ax
                };
            }
        }
        self.visit_event(&axes, ray, t_max, best, exact);
        loop {
            // The next crossing on any stepping axis.
            let mut next: Option<f32> = None;
            for (a, ax) in axes.iter().enumerate() {
                if ax.step && ax.cur + 1 < ax.n {
                    let t = self.crossing(a, ax, ray, ax.cur + 1);
                    next = Some(next.map_or(t, |n: f32| n.min(t)));
                }
            }
            let Some(t) = next else {
                break;
            };
            if t > limit(*best) || t > t1 {
                break;
            }
            for (a, slot) in axes.iter_mut().enumerate() {
                let ax = *slot;
                if !ax.step {
                    continue;
                }
                let crosses = ax.cur + 1 < ax.n && self.crossing(a, &ax, ray, ax.cur + 1) == t;
                *slot = if crosses {
                    // Every position entered at t (several when boundaries coincide in t).
                    let mut last = ax.cur + 1;
                    while last + 1 < ax.n && self.crossing(a, &ax, ray, last + 1) <= t {
                        last += 1;
                    }
                    Axis {
                        lo: ax.cur,
                        hi: last,
                        was: Some(ax.cur),
                        ..ax
                    }
                } else {
                    Axis {
                        lo: ax.cur,
                        hi: ax.cur,
                        was: None,
                        ..ax
                    }
                };
            }
            self.visit_event(&axes, ray, t_max, best, exact);
            for ax in axes.iter_mut() {
                if ax.step {
                    ax.cur = ax.hi;
                }
            }
        }
    }

    /// Runs the cell BVHs of every cell of the event: the product of the axes' position
    /// ranges, less the cell the walk was already in.
    fn visit_event(
        &self,
        axes: &[Axis; 3],
        ray: &Ray,
        t_max: f32,
        best: &mut Option<(u32, f32)>,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) {
        let [ax, ay, az] = axes;
        let any_was = axes.iter().any(|a| a.was.is_some());
        for kz in az.lo..=az.hi {
            for ky in ay.lo..=ay.hi {
                for kx in ax.lo..=ax.hi {
                    let old = [(ax, kx), (ay, ky), (az, kz)]
                        .iter()
                        .all(|(a, k)| a.was.map_or(true, |w| w == *k));
                    if old && any_was {
                        continue;
                    }
                    let c = self.index([ax.cell(kx), ay.cell(ky), az.cell(kz)]);
                    if let Some(&root) = self.cells.get(c).filter(|&&r| r != EMPTY_CELL) {
                        *best = self.view().first_hit(root, ray, t_max, *best, exact);
                    }
                }
            }
        }
    }
}

impl SpatialIndex for Mixed {
    fn name(&self) -> &'static str {
        "mixed-grid-bvh"
    }
    fn len(&self) -> usize {
        self.len
    }
    fn query_box(&self, b: &Aabb, out: &mut Vec<u32>) {
        self.big.query_box(b, out);
        if self.items.is_empty() || b.min.is_nan() || b.max.is_nan() {
            return; // a NaN bound overlaps nothing
        }
        // An inverted query box still overlaps boxes that span its gap: take both orders.
        let lo = self.cell_of(b.min.min(b.max));
        let hi = self.cell_of(b.min.max(b.max));
        self.visit_range(lo, hi, |o| o.overlaps(b), out);
    }
    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        self.big.query_radius(p, r, out);
        if self.items.is_empty() {
            return;
        }
        let r2 = r * r;
        let (lo, hi) = if p.is_finite() && r.is_finite() {
            let ra = Vec3::splat(r.abs());
            let slack = (p.abs() + ra) * RADIUS_SLACK + Vec3::splat(f32::MIN_POSITIVE);
            (self.cell_of(p - ra - slack), self.cell_of(p + ra + slack))
        } else {
            ([0; 3], self.dims.map(|n| n - 1))
        };
        self.visit_range(lo, hi, |o| o.distance_sq(p) <= r2, out);
    }
    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        if t_max.is_nan() {
            return None; // no t is ≤ NaN
        }
        let mut best = self
            .big
            .view()
            .first_hit(self.big.root(), ray, t_max, None, exact);
        self.walk(ray, t_max, &mut best, exact);
        best
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{
        assert_matches_brute_force, items, probes, queries, random_scene, sanity,
        teapot_in_stadium, Queries, INVERTED,
    };
    use super::super::query::box_hit;
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn mixed_matches_brute_force(items in items(200), q in queries()) {
            let m = Mixed::new(&items).unwrap();
            assert_matches_brute_force(&m, &items, &q);
        }

        /// Small cells, so that objects span many of them and rays cross many.
        #[test]
        fn fine_grid_matches_brute_force(
            items in items(200),
            q in queries(),
            per_cell in 0usize..6,
            big in prop_oneof![Just(0usize), Just(1), Just(8), Just(usize::MAX)],
            leaf in 1usize..5,
        ) {
            let p = MixedParams { objects_per_cell: per_cell, big_object_cells: big, leaf_size: leaf };
            let m = Mixed::with_params(&items, p).unwrap();
            assert_matches_brute_force(&m, &items, &q);
        }
    }

    /// 510 boxes on an even lattice and two corner points spanning [0, 16]³, so that the grid
    /// is 8³ cells with boundaries exactly at 2, 4, …, 14 (where many boxes start and end).
    fn lattice() -> Vec<(u32, Aabb)> {
        let mut v: Vec<(u32, Aabb)> = (0..510u32)
            .map(|i| {
                let p = Vec3::new((i % 8) as f32, (i / 8 % 8) as f32, (i / 64) as f32) * 2.0;
                let size = [0.0, 1.0, 2.0, 0.5][(i % 4) as usize];
                (i, Aabb::new(p, p + Vec3::splat(size)))
            })
            .collect();
        v.push((510, Aabb::from_point(Vec3::ZERO)));
        v.push((511, Aabb::from_point(Vec3::splat(16.0))));
        v
    }

    #[test]
    fn rays_along_cell_faces_and_through_corners() {
        let items = lattice();
        let p = MixedParams {
            objects_per_cell: 1,
            ..MixedParams::default()
        };
        let m = Mixed::with_params(&items, p).unwrap();
        assert_eq!(m.dims(), [8, 8, 8]);
        assert_eq!(m.cuts[0], vec![2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]);
        let mut rays = Vec::new();
        for o in [
            Vec3::new(4.0, 4.0, -1.0),
            Vec3::new(-2.0, 6.0, 6.0),
            Vec3::new(2.0, 2.0, 2.0),
            Vec3::new(16.0, 16.0, 16.0),
            Vec3::new(8.0, 0.0, 3.0),
            Vec3::new(20.0, 4.0, 8.0),
        ] {
            for x in -1..=1 {
                for y in -1..=1 {
                    for z in -1..=1 {
                        if let Some(r) = Ray::new(o, Vec3::new(x as f32, y as f32, z as f32)) {
                            rays.push(r);
                        }
                    }
                }
            }
            rays.extend(Ray::new(o, Vec3::new(2.0, 1.0, 0.0)));
            rays.extend(Ray::new(o, Vec3::new(-0.5, 1.0, 2.0)));
        }
        let q = Queries {
            boxes: vec![
                Aabb::new(Vec3::splat(4.0), Vec3::splat(4.0)),
                Aabb::new(Vec3::new(2.0, 0.0, 0.0), Vec3::new(10.0, 16.0, 2.0)),
                Aabb::new(Vec3::splat(-100.0), Vec3::splat(100.0)),
                Aabb {
                    min: Vec3::splat(9.0),
                    max: Vec3::splat(7.0),
                }, // inverted
            ],
            points: vec![(Vec3::splat(4.0), 0.0), (Vec3::new(6.0, 2.0, 9.0), 2.0)],
            rays,
        };
        assert_matches_brute_force(&m, &items, &q);
    }

    #[test]
    fn corner_cells_touched_only_through_rounding_are_visited() {
        // A 4³ grid over [0, 16]³ (cuts at 4, 8, 12), filler points on the z = 0 floor, and a
        // box in cell (1, 0, 2) whose top y = 4⁻ is one ulp below the cut. A ray along x = y
        // from far away crosses the corner (4, 4) from cell (0, 0) to (1, 1); in exact
        // arithmetic it misses the box, but (4⁻ + 1000)·1 rounds to 1004, so the slab test
        // (and brute force) report a touch at t = 1004 in cell (1, 0) alone.
        let below = f32::from_bits(4.0f32.to_bits() - 1);
        let mut items: Vec<(u32, Aabb)> = (0..61u32)
            .map(|i| (i, Aabb::from_point(Vec3::new(i as f32 * 0.25, 0.0, 0.0))))
            .collect();
        items.push((61, Aabb::from_point(Vec3::splat(16.0))));
        items.push((62, Aabb::from_point(Vec3::new(0.0, 16.0, 0.0))));
        items.push((
            63,
            Aabb::new(Vec3::new(4.0, 3.0, 9.0), Vec3::new(4.5, below, 11.0)),
        ));
        let p = MixedParams {
            objects_per_cell: 1,
            ..MixedParams::default()
        };
        let m = Mixed::with_params(&items, p).unwrap();
        assert_eq!(m.dims(), [4, 4, 4]);
        assert_eq!(m.cuts[1], vec![4.0, 8.0, 12.0]);
        let ray = Ray::new(Vec3::new(-1000.0, -1000.0, 10.0), Vec3::new(1.0, 1.0, 0.0)).unwrap();
        let q = Queries {
            boxes: vec![],
            points: vec![],
            rays: vec![ray],
        };
        assert_eq!(box_hit(&ray, &items[63].1, f32::INFINITY), Some(1004.0));
        assert_matches_brute_force(&m, &items, &q);
    }

    #[test]
    fn ray_walk_stops_at_the_first_hit() {
        // 1024 unit cubes in a row along x: a 16 × 1 × 1 grid of 64-cube cells.
        let items: Vec<(u32, Aabb)> = (0..1024u32)
            .map(|i| {
                let c = Vec3::new(2.0 * i as f32, 0.0, 0.0);
                (i, Aabb::new(c - Vec3::splat(0.5), c + Vec3::splat(0.5)))
            })
            .collect();
        let m = Mixed::new(&items).unwrap();
        assert_eq!(m.dims(), [16, 1, 1]);
        for (o, d, first, t) in [
            (Vec3::new(-10.0, 0.1, 0.1), Vec3::X, 0, 9.5),
            (Vec3::new(3000.0, 0.1, 0.1), -Vec3::X, 1023, 953.5),
        ] {
            let ray = Ray::new(o, d).unwrap();
            let mut calls = 0;
            let hit = m.first_hit(&ray, f32::INFINITY, &mut |id| {
                calls += 1;
                box_hit(&ray, &items[id as usize].1, f32::INFINITY)
            });
            assert_eq!(hit, Some((first, t)));
            assert!(calls <= DEFAULT_LEAF_SIZE, "{calls} exact tests");
        }
    }

    #[test]
    fn teapot_in_a_stadium() {
        let items = teapot_in_stadium();
        let m = Mixed::new(&items).unwrap();
        // The floor and the two walls span far more than 8 cells: top-level BVH, not copies.
        assert_eq!(m.big_objects(), 3, "dims {:?}", m.dims());
        assert!(m.cell_references() <= DEFAULT_BIG_OBJECT_CELLS * items.len());
        sanity(&m, &items, &probes(&items, 40));
    }

    #[test]
    fn scene_of_4096_objects() {
        let items = random_scene(4096, 3);
        let m = Mixed::new(&items).unwrap();
        // 4096 / 64 = 64 cells in a cube-shaped scene.
        assert_eq!(m.dims(), [4, 4, 4]);
        sanity(&m, &items, &probes(&items, 60));
    }

    #[test]
    fn degenerate_inputs() {
        let all = Aabb::new(Vec3::splat(-1e9), Vec3::splat(1e9));
        let ray = Ray::new(Vec3::new(0.0, 1.0, 1.0), Vec3::X).unwrap();
        let empty = Mixed::new(&[]).unwrap();
        let mut out = Vec::new();
        empty.query_box(&all, &mut out);
        empty.query_radius(Vec3::ZERO, 1e9, &mut out);
        assert!(out.is_empty() && empty.is_empty());
        assert_eq!(
            empty.first_hit(&ray, f32::INFINITY, &mut |_| Some(0.0)),
            None
        );
        let same: Vec<(u32, Aabb)> = (0..300)
            .map(|i| (i, Aabb::new(Vec3::splat(0.5), Vec3::splat(1.5))))
            .collect();
        let flat: Vec<(u32, Aabb)> = (0..300)
            .map(|i| {
                (
                    i,
                    Aabb::from_point(Vec3::new((i % 17) as f32, (i / 17) as f32, 0.0)),
                )
            })
            .collect();
        for scene in [&same, &flat] {
            let p = MixedParams {
                objects_per_cell: 1,
                ..MixedParams::default()
            };
            let m = Mixed::with_params(scene, p).unwrap();
            m.query_box(&all, &mut out);
            assert_eq!(out.len(), scene.len());
            out.clear();
            sanity(&m, scene, &probes(scene, 10));
        }
        let hit = Mixed::new(&same)
            .unwrap()
            .first_hit(&ray, f32::INFINITY, &mut |id| {
                box_hit(&ray, &same[id as usize].1, f32::INFINITY)
            });
        assert_eq!(hit, Some((0, 0.5)));
        let nan = [(0, Aabb::new(Vec3::ZERO, Vec3::new(f32::NAN, 1.0, 1.0)))];
        assert!(Mixed::new(&nan).is_none());
        let inverted = [(0, INVERTED)];
        assert!(Mixed::new(&inverted).is_none());
    }
}
