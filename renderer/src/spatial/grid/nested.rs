//! The nested grid (10.3): a coarse grid whose crowded cells get sub-grids of their own, up to a
//! depth limit.
use glam::Vec3;

use super::super::aabb::{Aabb, Ray};
use super::super::query::{Hits, SpatialIndex};
use super::lattice::{for_cells, radius_ranges, range_len, Lattice, Ranges};
use super::resolution::GridResolution;
use super::NONE;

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
    use super::super::super::check::{
        assert_matches_brute_force, identical_boxes, items, meeting_boxes, queries,
        teapot_among_blocks, teapot_queries,
    };
    use super::super::testing::nested;
    use super::*;
    use proptest::prelude::*;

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

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn nested_grid_matches_brute_force(items in items(200), q in queries()) {
            for g in nested(&items) {
                assert_matches_brute_force(&g, &items, &q);
            }
        }

    }
}
