//! R-trees (10.8, after Guttman 1984): a balanced tree of boxes, built by inserting objects one
//! at a time.
//!
//! A tree of order `(m, M)` keeps these invariants (checked by [`RTree::check_invariants`]):
//! every leaf holds `m..=M` records `(object id, box)`, every internal node other than the
//! root `m..=M` children, an internal root at least 2, all leaves are at the same depth, and
//! every node's box contains everything below it. The root may be a leaf with `0..=M` records.
//!
//! - Insert: ChooseLeaf descends into the child whose box *volume* grows least (ties: the
//!   smaller volume); an overflowing node (M + 1 entries) is split by Guttman's quadratic split
//!   and the new node is added to the parent, up to the root, whose split adds a level.
//! - Remove: Guttman's CondenseTree: underfull nodes on the path are removed and their entries
//!   reinserted at their own level; a root left with one child is replaced by it.
//! - Zero volumes: points and flat boxes make every volume (and volume growth) zero, so these
//!   criteria alone would pick the first candidate. Every volume comparison therefore falls
//!   back, on exact ties, to surface area and then to margin (sum of extents), which still rank
//!   flat and collinear boxes sensibly.
//! - [`RTree::bulk_load`] packs a tree with Sort-Tile-Recursive (Leutenegger et al. 1997; not
//!   in the book) for a fair comparison with bulk-loaded libraries; it keeps the same
//!   invariants, so the tree stays fully dynamic.
//!
//! Nodes are a flat arena: node `n` owns slots `n·(M+1) .. n·(M+1)+count` of one entry array
//! (one spare slot holds the overflow entry until the split), and freed nodes are recycled.
use glam::Vec3;

use super::aabb::{Aabb, Ray};
use super::bvh::{measures, Stack};
use super::query::{better, DynamicIndex, SpatialIndex};

/// Default M, the most entries per node.
pub const DEFAULT_MAX_ENTRIES: usize = 16;
/// Default m = M/2, the fewest entries per non-root node.
pub const DEFAULT_MIN_ENTRIES: usize = DEFAULT_MAX_ENTRIES / 2;
/// Largest M accepted (bounds the on-stack buffer of the ray traversal).
pub const MAX_ORDER: usize = 64;

const STACK_SIZE: usize = 64;

/// A record (leaf: object id and box) or a child reference (internal: node index and the
/// box of that subtree).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Entry {
    bounds: Aabb,
    ptr: u32,
}

const DUMMY: Entry = Entry {
    bounds: Aabb::EMPTY,
    ptr: u32::MAX,
};

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Meta {
    count: u32,
    /// 0 for leaves; a node at level L has children at level L − 1.
    level: u32,
}

/// Growth of `group` when `b` is added: (volume, surface area), the second breaking exact
/// ties of the first.
fn enlargement(group: &Aabb, b: &Aabb) -> [f64; 2] {
    let (before, after) = (measures(group), measures(&group.merge(*b)));
    [after[0] - before[0], after[1] - before[1]]
}

fn lex_cmp(a: &[f64], b: &[f64]) -> std::cmp::Ordering {
    a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal)
}

/// ChooseLeaf's pick among child boxes: least volume growth, then least volume; exact ties
/// (zero volumes) by surface-area growth, then surface area; then the first.
pub(crate) fn choose_index<'a>(boxes: impl IntoIterator<Item = &'a Aabb>, b: &Aabb) -> usize {
    let mut best: Option<([f64; 4], usize)> = None;
    for (k, g) in boxes.into_iter().enumerate() {
        let (grow, m) = (enlargement(g, b), measures(g));
        let key = [grow[0], m[0], grow[1], m[1]];
        if best.map_or(true, |(bk, _)| lex_cmp(&key, &bk).is_lt()) {
            best = Some((key, k));
        }
    }
    best.map_or(0, |(_, k)| k)
}

/// Guttman's PickSeeds: the pair whose union wastes the most, `volume(a ∪ b) − volume(a) −
/// volume(b)` (exact ties by the same difference of surface areas, then of margins); the first
/// such pair. `None` for fewer than two boxes.
// ERRATUM (10.8): the prose says to minimise this waste; the book's pseudo-code and Guttman
// maximise it (the two boxes that least belong together seed the two groups).
pub(crate) fn pick_seeds(boxes: &[Aabb]) -> Option<(usize, usize)> {
    let mut best: Option<([f64; 3], usize, usize)> = None;
    for (i, a) in boxes.iter().enumerate() {
        let ma = measures(a);
        for (j, b) in boxes.iter().enumerate().skip(i + 1) {
            let (mb, mu) = (measures(b), measures(&a.merge(*b)));
            let waste: [f64; 3] = std::array::from_fn(|k| mu[k] - ma[k] - mb[k]);
            if best.map_or(true, |(w, ..)| lex_cmp(&waste, &w).is_gt()) {
                best = Some((waste, i, j));
            }
        }
    }
    best.map(|(_, i, j)| (i, j))
}

/// Guttman's quadratic split of `boxes` (M + 1 of them) into two groups of at least `min`:
/// seeds by [`pick_seeds`]; then, until a group must take all the rest to reach `min`,
/// PickNext takes the entry with the largest difference between its growths of the two groups
/// (volume, then surface area) and puts it in the group that grows less; ties go to the group
/// of smaller volume (then area), then to the one with fewer entries, then to the second
/// (as in the book). Returns the indices of each group.
pub(crate) fn quadratic_split(boxes: &[Aabb], min: usize) -> (Vec<usize>, Vec<usize>) {
    let Some((s1, s2)) = pick_seeds(boxes) else {
        return ((0..boxes.len()).collect(), Vec::new());
    };
    let (mut g1, mut g2) = (vec![s1], vec![s2]);
    let (mut b1, mut b2) = (boxes[s1], boxes[s2]);
    let mut left: Vec<usize> = (0..boxes.len()).filter(|&k| k != s1 && k != s2).collect();
    while !left.is_empty() {
        if g1.len() + left.len() <= min {
            g1.append(&mut left);
            break;
        }
        if g2.len() + left.len() <= min {
            g2.append(&mut left);
            break;
        }
        // (growth difference, position in `left`, growth of group 1, growth of group 2)
        type Pick = ([f64; 2], usize, [f64; 2], [f64; 2]);
        let mut pick: Option<Pick> = None;
        for (pos, &k) in left.iter().enumerate() {
            let (d1, d2) = (enlargement(&b1, &boxes[k]), enlargement(&b2, &boxes[k]));
            let diff = [(d1[0] - d2[0]).abs(), (d1[1] - d2[1]).abs()];
            if pick.map_or(true, |(pd, ..)| lex_cmp(&diff, &pd).is_gt()) {
                pick = Some((diff, pos, d1, d2));
            }
        }
        let Some((_, pos, d1, d2)) = pick else {
            break;
        };
        let k = left.remove(pos); // keeps the order, so ties go to the earliest entry
        let first = lex_cmp(&d1, &d2)
            .then_with(|| lex_cmp(&measures(&b1)[..2], &measures(&b2)[..2]))
            .then(g1.len().cmp(&g2.len()))
            .is_lt();
        if first {
            g1.push(k);
            b1 = b1.merge(boxes[k]);
        } else {
            g2.push(k);
            b2 = b2.merge(boxes[k]);
        }
    }
    (g1, g2)
}

/// An R-tree of order `(m, M)`; see the module doc.
#[derive(Clone, Debug)]
pub struct RTree {
    min: usize,
    max: usize,
    nodes: Vec<Meta>,
    slots: Vec<Entry>,
    free: Vec<u32>,
    root: u32,
    len: usize,
    name: &'static str,
}

impl Default for RTree {
    fn default() -> RTree {
        RTree::empty(DEFAULT_MIN_ENTRIES, DEFAULT_MAX_ENTRIES, "rtree")
    }
}

impl RTree {
    fn empty(min: usize, max: usize, name: &'static str) -> RTree {
        let mut t = RTree {
            min,
            max,
            nodes: Vec::new(),
            slots: Vec::new(),
            free: Vec::new(),
            root: 0,
            len: 0,
            name,
        };
        t.root = t.alloc(0);
        t
    }

    /// An empty tree of order (8, 16).
    pub fn new() -> RTree {
        RTree::default()
    }

    /// An empty tree of order `(min, max)`; `None` unless `2 ≤ max ≤ MAX_ORDER` and
    /// `1 ≤ min ≤ max/2` (the split needs room for two groups of `min`).
    pub fn with_order(min: usize, max: usize) -> Option<RTree> {
        ((2..=MAX_ORDER).contains(&max) && min >= 1 && min <= max / 2)
            .then(|| RTree::empty(min, max, "rtree"))
    }

    /// Inserts the objects one by one (the book's construction), order (8, 16). `None` when
    /// a box is not finite or inverted.
    pub fn from_items(items: &[(u32, Aabb)]) -> Option<RTree> {
        RTree::from_items_with_order(items, DEFAULT_MIN_ENTRIES, DEFAULT_MAX_ENTRIES)
    }

    pub fn from_items_with_order(items: &[(u32, Aabb)], min: usize, max: usize) -> Option<RTree> {
        let mut t = RTree::with_order(min, max)?;
        if !items.iter().all(|(_, b)| b.is_valid()) {
            return None;
        }
        for &(id, b) in items {
            t.try_insert(id, b);
        }
        Some(t)
    }

    /// Sort-Tile-Recursive packing, order (8, 16): sort by box centre x into ⌈P^(1/3)⌉ slabs
    /// (P: number of leaves), each slab by y into ⌈√⌉ runs, each run by z into leaves; then
    /// the same for the level above, up to the root. Node sizes are spread evenly so every
    /// node holds `m..=M` entries. `None` when a box is not finite or inverted.
    pub fn bulk_load(items: &[(u32, Aabb)]) -> Option<RTree> {
        RTree::bulk_load_with_order(items, DEFAULT_MIN_ENTRIES, DEFAULT_MAX_ENTRIES)
    }

    pub fn bulk_load_with_order(items: &[(u32, Aabb)], min: usize, max: usize) -> Option<RTree> {
        let mut t = RTree::with_order(min, max)?;
        t.name = "rtree-str";
        if !items.iter().all(|(_, b)| b.is_valid()) || items.len() >= u32::MAX as usize {
            return None;
        }
        let mut level_entries: Vec<Entry> = items
            .iter()
            .map(|&(ptr, bounds)| Entry { bounds, ptr })
            .collect();
        let mut level = 0;
        while level_entries.len() > max {
            let sizes = str_tile(&mut level_entries, max);
            let mut next = Vec::with_capacity(sizes.len());
            let mut rest = level_entries.as_slice();
            for size in sizes {
                let (group, tail) = rest.split_at(size.min(rest.len()));
                rest = tail;
                let n = t.alloc(level);
                for &e in group {
                    t.push_entry(n, e);
                }
                next.push(Entry {
                    bounds: t.node_bounds(n),
                    ptr: n,
                });
            }
            level_entries = next;
            level += 1;
        }
        let root = t.root;
        if let Some(meta) = t.nodes.get_mut(root as usize) {
            meta.level = level;
        }
        for e in level_entries {
            t.push_entry(root, e);
        }
        t.len = items.len();
        Some(t)
    }

    /// `(m, M)`.
    pub fn order(&self) -> (usize, usize) {
        (self.min, self.max)
    }

    /// Levels from the root to the leaves (1 when the root is a leaf).
    pub fn height(&self) -> usize {
        self.meta(self.root).level as usize + 1
    }

    /// Inserts an object; false (and nothing stored) when its box is not finite or inverted.
    pub fn try_insert(&mut self, id: u32, b: Aabb) -> bool {
        if !b.is_valid() {
            return false;
        }
        self.insert_at_level(Entry { bounds: b, ptr: id }, 0);
        self.len += 1;
        true
    }

    fn meta(&self, n: u32) -> Meta {
        self.nodes.get(n as usize).copied().unwrap_or_default()
    }

    fn stride(&self) -> usize {
        self.max + 1
    }

    fn entries(&self, n: u32) -> &[Entry] {
        let start = n as usize * self.stride();
        let count = self.meta(n).count as usize;
        self.slots.get(start..start + count).unwrap_or(&[])
    }

    fn entry_mut(&mut self, n: u32, k: usize) -> Option<&mut Entry> {
        if k >= self.meta(n).count as usize {
            return None;
        }
        let at = n as usize * self.stride() + k;
        self.slots.get_mut(at)
    }

    fn node_bounds(&self, n: u32) -> Aabb {
        self.entries(n)
            .iter()
            .fold(Aabb::EMPTY, |acc, e| acc.merge(e.bounds))
    }

    fn alloc(&mut self, level: u32) -> u32 {
        let meta = Meta { count: 0, level };
        if let Some(n) = self.free.pop() {
            if let Some(m) = self.nodes.get_mut(n as usize) {
                *m = meta;
                return n;
            }
        }
        let n = self.nodes.len() as u32;
        self.nodes.push(meta);
        self.slots
            .extend(std::iter::repeat(DUMMY).take(self.max + 1));
        n
    }

    fn release(&mut self, n: u32) {
        if let Some(m) = self.nodes.get_mut(n as usize) {
            *m = Meta::default();
            self.free.push(n);
        }
    }

    /// Appends an entry; a node has room for one entry over M (the overflow before a split).
    fn push_entry(&mut self, n: u32, e: Entry) {
        let count = self.meta(n).count as usize;
        if count >= self.stride() {
            return;
        }
        let at = n as usize * self.stride() + count;
        if let (Some(slot), Some(m)) = (self.slots.get_mut(at), self.nodes.get_mut(n as usize)) {
            *slot = e;
            m.count += 1;
        }
    }

    /// Removes entry `k` of node `n` (the last entry takes its place).
    fn remove_entry(&mut self, n: u32, k: usize) {
        let count = self.meta(n).count as usize;
        if k >= count {
            return;
        }
        let base = n as usize * self.stride();
        self.slots.swap(base + k, base + count - 1);
        if let Some(m) = self.nodes.get_mut(n as usize) {
            m.count -= 1;
        }
    }

    /// Adds `e` to a node at `level` (0: an object record; above: a subtree one level lower),
    /// choosing the path by [`choose_index`], then splits and adjusts boxes back up to the
    /// root (Guttman's Insert with AdjustTree).
    fn insert_at_level(&mut self, e: Entry, level: u32) {
        let mut path: Vec<(u32, usize)> = Vec::with_capacity(self.height());
        let mut n = self.root;
        while self.meta(n).level > level {
            let entries = self.entries(n);
            let k = choose_index(entries.iter().map(|c| &c.bounds), &e.bounds);
            let Some(child) = entries.get(k) else {
                break; // an internal node with no children cannot occur; stop here
            };
            path.push((n, k));
            n = child.ptr;
        }
        self.push_entry(n, e);
        let mut split = self.split_if_full(n);
        for &(parent, k) in path.iter().rev() {
            let bounds = match split {
                Some(_) => self.node_bounds(n),
                None => self
                    .entries(parent)
                    .get(k)
                    .map_or(e.bounds, |c| c.bounds.merge(e.bounds)),
            };
            if let Some(c) = self.entry_mut(parent, k) {
                c.bounds = bounds;
            }
            if let Some(sibling) = split {
                let bounds = self.node_bounds(sibling);
                self.push_entry(
                    parent,
                    Entry {
                        bounds,
                        ptr: sibling,
                    },
                );
                split = self.split_if_full(parent);
            }
            n = parent;
        }
        if let Some(sibling) = split {
            // The root split: a new root one level up holds the two halves.
            let old = self.root;
            let root = self.alloc(self.meta(old).level + 1);
            let (a, b) = (self.node_bounds(old), self.node_bounds(sibling));
            self.push_entry(
                root,
                Entry {
                    bounds: a,
                    ptr: old,
                },
            );
            self.push_entry(
                root,
                Entry {
                    bounds: b,
                    ptr: sibling,
                },
            );
            self.root = root;
        }
    }

    /// Splits node `n` when it holds M + 1 entries; returns the new sibling.
    fn split_if_full(&mut self, n: u32) -> Option<u32> {
        let meta = self.meta(n);
        if (meta.count as usize) <= self.max {
            return None;
        }
        let entries: Vec<Entry> = self.entries(n).to_vec();
        let boxes: Vec<Aabb> = entries.iter().map(|e| e.bounds).collect();
        let (g1, g2) = quadratic_split(&boxes, self.min);
        if let Some(m) = self.nodes.get_mut(n as usize) {
            m.count = 0;
        }
        let sibling = self.alloc(meta.level);
        for (group, node) in [(g1, n), (g2, sibling)] {
            for k in group {
                if let Some(&e) = entries.get(k) {
                    self.push_entry(node, e);
                }
            }
        }
        Some(sibling)
    }

    /// Guttman's FindLeaf: the leaf and slot holding `(id, b)`, and the path to it.
    fn find_leaf(
        &self,
        n: u32,
        id: u32,
        b: &Aabb,
        path: &mut Vec<(u32, usize)>,
    ) -> Option<(u32, usize)> {
        let entries = self.entries(n);
        if self.meta(n).level == 0 {
            let k = entries.iter().position(|e| e.ptr == id && e.bounds == *b)?;
            return Some((n, k));
        }
        for (k, e) in entries.iter().enumerate() {
            if e.bounds.contains(b) {
                path.push((n, k));
                if let Some(found) = self.find_leaf(e.ptr, id, b, path) {
                    return Some(found);
                }
                path.pop();
            }
        }
        None
    }

    /// Guttman's CondenseTree after removing an entry from `leaf`: underfull nodes on the path
    /// leave the tree and their entries are reinserted at their level; the other boxes on the
    /// path shrink to fit; a root with a single child is replaced by it.
    fn condense(&mut self, leaf: u32, path: &[(u32, usize)]) {
        let mut orphans: Vec<(Entry, u32)> = Vec::new();
        let mut n = leaf;
        for &(parent, k) in path.iter().rev() {
            if (self.meta(n).count as usize) < self.min {
                self.remove_entry(parent, k);
                let level = self.meta(n).level;
                orphans.extend(self.entries(n).iter().map(|&e| (e, level)));
                self.release(n);
            } else {
                let bounds = self.node_bounds(n);
                if let Some(c) = self.entry_mut(parent, k) {
                    c.bounds = bounds;
                }
            }
            n = parent;
        }
        for (e, level) in orphans {
            self.insert_at_level(e, level);
        }
        while self.meta(self.root).level > 0 && self.meta(self.root).count == 1 {
            let Some(child) = self.entries(self.root).first().map(|e| e.ptr) else {
                break;
            };
            self.release(self.root);
            self.root = child;
        }
    }

    /// Verifies the R-tree invariants of the module doc, plus bookkeeping (record count,
    /// every live node reachable exactly once).
    pub fn check_invariants(&self) -> Result<(), String> {
        let root = self.meta(self.root);
        if root.level > 0 && root.count < 2 {
            return Err(format!("internal root with {} children", root.count));
        }
        let mut seen = vec![false; self.nodes.len()];
        let (mut records, mut visited) = (0usize, 0usize);
        let mut todo = vec![(self.root, root.level)];
        while let Some((n, level)) = todo.pop() {
            match seen.get_mut(n as usize) {
                Some(s) if !*s => *s = true,
                _ => return Err(format!("node {n} reached twice or out of range")),
            }
            visited += 1;
            let meta = self.meta(n);
            if meta.level != level {
                return Err(format!("node {n} at level {} expected {level}", meta.level));
            }
            let count = meta.count as usize;
            if count > self.max {
                return Err(format!("node {n} holds {count} > M = {}", self.max));
            }
            if n != self.root && count < self.min {
                return Err(format!("node {n} holds {count} < m = {}", self.min));
            }
            if level == 0 {
                records += count;
                continue;
            }
            for e in self.entries(n) {
                let inner = self.node_bounds(e.ptr);
                if !e.bounds.contains(&inner) {
                    return Err(format!(
                        "box of node {} does not contain its entries",
                        e.ptr
                    ));
                }
                todo.push((e.ptr, level - 1));
            }
        }
        if records != self.len {
            return Err(format!("{records} records, len {}", self.len));
        }
        if visited + self.free.len() != self.nodes.len() {
            return Err(format!(
                "{visited} reachable + {} free != {} nodes",
                self.free.len(),
                self.nodes.len()
            ));
        }
        Ok(())
    }

    /// Calls `f` for every record passing `test`, descending into entries passing it.
    fn visit(&self, test: impl Fn(&Aabb) -> bool, mut f: impl FnMut(u32)) {
        let mut stack = Stack::<u32, STACK_SIZE>::new(0);
        stack.push(self.root);
        while let Some(n) = stack.pop() {
            let leaf = self.meta(n).level == 0;
            for e in self.entries(n) {
                if test(&e.bounds) {
                    if leaf {
                        f(e.ptr);
                    } else {
                        stack.push(e.ptr);
                    }
                }
            }
        }
    }
}

/// Number of groups and their sizes for packing `n` entries into nodes of at most `cap`:
/// ⌈n/cap⌉ groups, sizes differing by at most one (so each holds ≥ ⌊cap/2⌋ when there are
/// two or more).
fn group_size(n: usize, cap: usize, j: usize) -> usize {
    let groups = n.div_ceil(cap).max(1);
    n / groups + usize::from(j < n % groups)
}

/// Reorders `entries` for STR packing and returns the node sizes, in order.
fn str_tile(entries: &mut [Entry], cap: usize) -> Vec<usize> {
    let n = entries.len();
    let groups = n.div_ceil(cap).max(1);
    let sizes: Vec<usize> = (0..groups).map(|j| group_size(n, cap, j)).collect();
    tile(entries, &sizes, 0);
    sizes
}

/// Sorts along `axis` and cuts into slabs of whole groups, then recurses on the next axis.
fn tile(entries: &mut [Entry], sizes: &[usize], axis: usize) {
    let centre = |e: &Entry| e.bounds.min[axis] as f64 + e.bounds.max[axis] as f64;
    entries.sort_unstable_by(|a, b| centre(a).total_cmp(&centre(b)).then(a.ptr.cmp(&b.ptr)));
    if axis == 2 || sizes.len() <= 1 {
        return;
    }
    let slabs = (sizes.len() as f64)
        .powf(1.0 / (3 - axis) as f64)
        .ceil()
        .clamp(1.0, sizes.len() as f64) as usize;
    let mut rest = entries;
    let mut g = 0;
    for s in 0..slabs {
        let take = sizes.len() / slabs + usize::from(s < sizes.len() % slabs);
        let Some(slab_sizes) = sizes.get(g..g + take) else {
            return;
        };
        g += take;
        let count: usize = slab_sizes.iter().sum();
        let whole = std::mem::take(&mut rest);
        let (slab, tail) = whole.split_at_mut(count.min(whole.len()));
        rest = tail;
        tile(slab, slab_sizes, axis + 1);
    }
}

impl SpatialIndex for RTree {
    fn name(&self) -> &'static str {
        self.name
    }
    fn len(&self) -> usize {
        self.len
    }
    fn query_box(&self, b: &Aabb, out: &mut Vec<u32>) {
        self.visit(|o| o.overlaps(b), |id| out.push(id));
    }
    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        let r2 = r * r;
        self.visit(|o| o.distance_sq(p) <= r2, |id| out.push(id));
    }
    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut best = None;
        let limit = |best: Option<(u32, f32)>| best.map_or(t_max, |(_, t)| t);
        let mut stack = Stack::<(u32, f32), STACK_SIZE>::new((0, 0.0));
        stack.push((self.root, f32::NEG_INFINITY));
        let mut hits = [(0u32, 0.0f32); MAX_ORDER + 1];
        while let Some((n, t_entry)) = stack.pop() {
            if t_entry > limit(best) {
                continue;
            }
            let entries = self.entries(n);
            if self.meta(n).level == 0 {
                for e in entries {
                    if e.bounds.ray_interval(ray, limit(best)).is_some() {
                        if let Some(t) = exact(e.ptr).filter(|&t| t <= t_max) {
                            best = better(best, (e.ptr, t));
                        }
                    }
                }
                continue;
            }
            // Children the ray enters, pushed farthest first so the nearest pops next.
            let mut count = 0;
            for e in entries {
                if let Some((t, _)) = e.bounds.ray_interval(ray, limit(best)) {
                    match hits.get_mut(count) {
                        Some(slot) => {
                            *slot = (e.ptr, t);
                            count += 1;
                        }
                        None => stack.push((e.ptr, t)),
                    }
                }
            }
            let sorted = &mut hits[..count];
            sorted.sort_unstable_by(|a, b| b.1.total_cmp(&a.1));
            for &h in sorted.iter() {
                stack.push(h);
            }
        }
        best
    }
}

impl DynamicIndex for RTree {
    /// Boxes that are not finite or inverted are not stored (see [`RTree::try_insert`]).
    fn insert(&mut self, id: u32, b: Aabb) {
        self.try_insert(id, b);
    }

    /// Removes one record with this id and exactly this box.
    fn remove(&mut self, id: u32, b: &Aabb) -> bool {
        let mut path = Vec::new();
        let Some((leaf, k)) = self.find_leaf(self.root, id, b, &mut path) else {
            return false;
        };
        self.remove_entry(leaf, k);
        self.condense(leaf, &path);
        self.len -= 1;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{
        assert_matches_brute_force, b, items, probes, queries, random_scene, sanity, sorted,
        teapot_in_stadium, INVERTED,
    };
    use super::super::query::BruteForce;
    use super::*;
    use proptest::prelude::*;

    fn order() -> impl Strategy<Value = (usize, usize)> {
        prop_oneof![
            Just((1, 2)),
            Just((1, 3)),
            Just((2, 4)),
            Just((2, 5)),
            Just((3, 6)),
            Just((4, 8)),
            Just((8, 16)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Testable fact 37: invariants after every insert, and queries equal brute force.
        #[test]
        fn invariants_hold_after_random_inserts(
            items in items(200), q in queries(), (m, big_m) in order()
        ) {
            let mut t = RTree::with_order(m, big_m).unwrap();
            for &(id, b) in &items {
                prop_assert!(t.try_insert(id, b));
                t.check_invariants().map_err(TestCaseError::fail)?;
            }
            let brute = BruteForce::new(&items);
            for b in &q.boxes {
                let (mut got, mut want) = (Vec::new(), Vec::new());
                t.query_box(b, &mut got);
                brute.query_box(b, &mut want);
                prop_assert_eq!(sorted(got), sorted(want));
            }
            assert_matches_brute_force(&t, &items, &q);
        }

        /// Fact 37 with removes interleaved (Guttman's CondenseTree).
        #[test]
        fn invariants_hold_with_interleaved_removes(
            items in items(200),
            ops in prop::collection::vec((any::<bool>(), any::<usize>()), 0..300),
            q in queries(),
            (m, big_m) in order(),
        ) {
            let mut t = RTree::with_order(m, big_m).unwrap();
            let mut brute = BruteForce::default();
            let mut next = 0;
            for (insert, pick) in ops {
                if insert || brute.items.is_empty() {
                    let Some(&(id, b)) = items.get(next) else { continue };
                    next += 1;
                    t.insert(id, b);
                    brute.insert(id, b);
                } else {
                    let (id, b) = brute.items[pick % brute.items.len()];
                    prop_assert!(t.remove(id, &b));
                    prop_assert!(brute.remove(id, &b));
                    prop_assert!(!t.remove(id, &b), "removed twice");
                }
                t.check_invariants().map_err(TestCaseError::fail)?;
            }
            let present = brute.items.clone();
            assert_matches_brute_force(&t, &present, &q);
        }

        #[test]
        fn inserted_one_by_one_matches_brute_force(items in items(200), q in queries()) {
            let t = RTree::from_items(&items).unwrap();
            t.check_invariants().map_err(TestCaseError::fail)?;
            assert_matches_brute_force(&t, &items, &q);
        }

        #[test]
        fn bulk_loaded_matches_brute_force(items in items(200), q in queries(), (m, big_m) in order()) {
            let t = RTree::bulk_load_with_order(&items, m, big_m).unwrap();
            t.check_invariants().map_err(TestCaseError::fail)?;
            assert_matches_brute_force(&t, &items, &q);
        }
    }

    /// The hand-made overflow: M = 4, five boxes.
    fn overflow() -> Vec<Aabb> {
        vec![
            b([0.0; 3], [1.0; 3]),                 // A
            b([0.5; 3], [1.5; 3]),                 // B overlaps A
            b([10.0, 0.0, 0.0], [11.0, 1.0, 1.0]), // C
            b([0.0, 10.0, 0.0], [1.0, 11.0, 1.0]), // D
            b([9.0; 3], [10.0; 3]),                // E
        ]
    }

    #[test]
    fn split_seeds_are_the_max_waste_pair() {
        let boxes = overflow();
        let waste = |i: usize, j: usize| {
            boxes[i].merge(boxes[j]).volume() - boxes[i].volume() - boxes[j].volume()
        };
        let pairs: Vec<(usize, usize)> = (0..5)
            .flat_map(|i| (i + 1..5).map(move |j| (i, j)))
            .collect();
        let max = pairs
            .iter()
            .copied()
            .max_by(|&(a, b), &(c, d)| waste(a, b).total_cmp(&waste(c, d)))
            .unwrap();
        let min = pairs
            .iter()
            .copied()
            .min_by(|&(a, b), &(c, d)| waste(a, b).total_cmp(&waste(c, d)))
            .unwrap();
        assert_eq!(max, (0, 4)); // A and E: 1000 − 2
        assert_eq!(min, (0, 1)); // what the book's prose (minimise) would pick
        assert_eq!(pick_seeds(&boxes), Some(max));

        // PickNext: B (growth difference 854) joins A, then C (tied with D, first) joins A;
        // D is forced into E's group so that it reaches m = 2.
        let (g1, g2) = quadratic_split(&boxes, 2);
        assert_eq!(g1, vec![0, 1, 2]);
        assert_eq!(g2, vec![4, 3]);

        // The same split through inserts: the root splits into the two groups.
        let mut t = RTree::with_order(2, 4).unwrap();
        for (i, &x) in boxes.iter().enumerate() {
            t.insert(i as u32, x);
        }
        t.check_invariants().unwrap();
        assert_eq!(t.height(), 2);
        let leaf_of = |id: u32| {
            let mut found = Vec::new();
            for e in t.entries(t.root) {
                if t.entries(e.ptr).iter().any(|r| r.ptr == id) {
                    found.push(e.ptr);
                }
            }
            found
        };
        assert_ne!(leaf_of(0), leaf_of(4));
        assert_eq!(leaf_of(0), leaf_of(1));
        assert_eq!(leaf_of(4), leaf_of(3));
    }

    #[test]
    fn choose_leaf_takes_least_volume_growth() {
        let kids = [b([0.0; 3], [1.0; 3]), b([5.0; 3], [9.0; 3])];
        // Reaching (2,2,2) grows the small box by 8 − 1 = 7, the big one by 343 − 64 = 279.
        assert_eq!(choose_index(&kids, &b([2.0; 3], [2.0; 3])), 0);
        // Inside the big box: no growth there.
        assert_eq!(choose_index(&kids, &b([6.0; 3], [7.0; 3])), 1);
        // Equal growth (zero, contained in both): the smaller volume.
        let nested = [b([0.0; 3], [10.0; 3]), b([1.0; 3], [3.0; 3])];
        assert_eq!(choose_index(&nested, &b([2.0; 3], [2.5; 3])), 1);
        // Flat boxes (z = 0): all volumes zero, so surface-area growth decides.
        let flat = [
            b([0.0; 3], [1.0, 1.0, 0.0]),
            b([10.0, 0.0, 0.0], [20.0, 10.0, 0.0]),
        ];
        assert_eq!(choose_index(&flat, &b([2.0, 0.0, 0.0], [2.0, 0.0, 0.0])), 0);
        // (9.5, 5): area growth 93 for the small box, 10 for the big one.
        assert_eq!(choose_index(&flat, &b([9.5, 5.0, 0.0], [9.5, 5.0, 0.0])), 1);
    }

    #[test]
    fn root_split_grows_height_and_removal_shrinks_it() {
        let mut t = RTree::with_order(2, 4).unwrap();
        let items = random_scene(300, 5);
        for (k, &(id, x)) in items.iter().enumerate() {
            t.insert(id, x);
            t.check_invariants().unwrap();
            if k < 4 {
                assert_eq!(t.height(), 1);
            } else if k == 4 {
                assert_eq!(t.height(), 2);
            }
        }
        assert!(t.height() >= 4);
        // Remove in a scrambled order, down to nothing.
        for k in 0..items.len() {
            let (id, x) = items[(k * 7) % items.len()];
            assert!(t.remove(id, &x));
            t.check_invariants().unwrap();
        }
        assert_eq!((t.len(), t.height()), (0, 1));
        let mut out = Vec::new();
        t.query_box(&b([-1e9; 3], [1e9; 3]), &mut out);
        assert!(out.is_empty());
        assert!(!t.remove(0, &items[0].1));
    }

    #[test]
    fn degenerate_inputs() {
        assert!(RTree::with_order(0, 4).is_none());
        assert!(RTree::with_order(3, 4).is_none());
        assert!(RTree::with_order(1, 1).is_none());
        assert!(RTree::with_order(8, MAX_ORDER + 1).is_none());
        let bad = [(0, b([0.0; 3], [f32::NAN, 1.0, 1.0]))];
        assert!(RTree::from_items(&bad).is_none());
        assert!(RTree::bulk_load(&bad).is_none());
        let inverted = [(0, INVERTED)];
        assert!(RTree::from_items(&inverted).is_none());
        let mut t = RTree::new();
        assert!(!t.try_insert(1, b([0.0; 3], [f32::INFINITY, 1.0, 1.0])));
        assert_eq!(t.len(), 0);
        let ray = Ray::new(Vec3::ZERO, Vec3::X).unwrap();
        assert_eq!(t.first_hit(&ray, f32::INFINITY, &mut |_| Some(0.0)), None);
        // Identical boxes and points: every waste and growth is zero; splits must still keep
        // both groups at m or more.
        let same: Vec<(u32, Aabb)> = (0..600).map(|i| (i, b([1.0; 3], [2.0; 3]))).collect();
        let points: Vec<(u32, Aabb)> = (0..600)
            .map(|i| {
                (
                    i,
                    Aabb::from_point(Vec3::new((i % 13) as f32, (i % 5) as f32, 0.0)),
                )
            })
            .collect();
        for scene in [&same, &points] {
            for t in [
                RTree::from_items(scene).unwrap(),
                RTree::bulk_load(scene).unwrap(),
            ] {
                t.check_invariants().unwrap();
                let mut out = Vec::new();
                t.query_box(&b([-1e9; 3], [1e9; 3]), &mut out);
                assert_eq!(out.len(), scene.len());
            }
        }
        let mut t = RTree::from_items(&same).unwrap();
        for &(id, x) in &same {
            assert!(t.remove(id, &x));
        }
        t.check_invariants().unwrap();
        assert!(t.is_empty());
    }

    #[test]
    fn teapot_in_a_stadium() {
        let items = teapot_in_stadium();
        let probes = probes(&items, 40);
        for t in [
            RTree::from_items(&items).unwrap(),
            RTree::bulk_load(&items).unwrap(),
        ] {
            t.check_invariants().unwrap();
            sanity(&t, &items, &probes);
        }
    }

    #[test]
    fn scene_of_4096_objects() {
        let items = random_scene(4096, 3);
        let probes = probes(&items, 60);
        for t in [
            RTree::from_items(&items).unwrap(),
            RTree::bulk_load(&items).unwrap(),
        ] {
            t.check_invariants().unwrap();
            sanity(&t, &items, &probes);
            // log_16(4096) = 3 levels when full, at most log_8 + 1 = 5 at half fill.
            assert!(
                (3..=5).contains(&t.height()),
                "{}: {}",
                t.name(),
                t.height()
            );
        }
        assert_eq!(RTree::bulk_load(&items).unwrap().height(), 3);
    }
}
