//! The regular grid (10.2): CSR cell lists over the items' box, inserts into per-cell chains and
//! an overflow list, and amortised rebuilds.
use glam::Vec3;

use super::super::aabb::{Aabb, Ray};
use super::super::query::{DynamicIndex, Hits, SpatialIndex};
use super::lattice::{for_cells, radius_ranges, range_len, Lattice, Ranges};
use super::resolution::GridResolution;
use super::NONE;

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
    /// [`BruteForce`]: super::super::query::BruteForce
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

#[cfg(test)]
mod tests {
    use super::super::super::check::{self, assert_matches_brute_force, b, items, queries};
    use super::super::super::query::BruteForce;
    use super::super::testing::grids;
    use super::*;
    use proptest::prelude::*;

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
