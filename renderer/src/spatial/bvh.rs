//! Bounding volume hierarchies (10.7): a tree of boxes whose leaves hold small runs of objects.
//!
//! One flat layout serves three builders:
//! - [`Bvh::top_down`], the book's heuristic: along each axis sort the objects by box centre,
//!   cut the sorted list in half, and keep the axis whose two halves have the smallest summed
//!   bounding-box *volume* (the book's "size");
//! - [`Bvh::top_down_sah`], the surface-area heuristic with binned sweeps (not in the book; the
//!   usual ray-tracing builder, for comparison);
//! - [`Bvh::bottom_up`], the book's bottom-up grouping: objects sorted along a Morton curve are
//!   cut into leaves, and runs of 2–3 neighbouring nodes are bounded and grouped again, level by
//!   level, up to the root.
//!
//! Nodes live in one `Vec` and refer to their children (contiguous) and to their items
//! (contiguous in the reordered item array) by `u32` index. Queries walk the tree with a small
//! fixed stack; rays visit the nearer child first and skip nodes entered beyond the best hit.
use glam::Vec3;

use super::aabb::{Aabb, Ray};
use super::query::{better, SpatialIndex};

/// Default maximum number of objects per leaf.
pub const DEFAULT_LEAF_SIZE: usize = 4;
/// Most children an internal node has (2 for the top-down builders, 2–3 bottom-up).
pub const MAX_CHILDREN: usize = 3;
/// Bins per axis of the SAH builder.
pub const SAH_BINS: usize = 16;
/// SAH cost of visiting a node (box test and stack work), relative to [`SAH_INTERSECTION_COST`].
/// Both are 1: the "objects" of these indices are boxes, as cheap to test as a node.
pub const SAH_TRAVERSAL_COST: f64 = 1.0;
/// SAH cost of testing one object.
pub const SAH_INTERSECTION_COST: f64 = 1.0;
/// Beyond this depth the SAH builder switches to median splits, so that adversarial inputs
/// (e.g. exponentially spaced objects) cannot make the tree O(N) deep.
pub const SAH_MAX_DEPTH: usize = 48;

const LEAF_BIT: u32 = 1 << 31;
/// Entries the traversal stacks hold before spilling to the heap (never, for trees of depth
/// below ~60).
const STACK_SIZE: usize = 64;
/// Sentinel root of an empty tree.
const NO_ROOT: u32 = u32::MAX;

/// A node: its box, and either a run of items (leaf) or a run of child nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Node {
    pub(crate) bounds: Aabb,
    /// Leaf: index of its first item; internal: index of its first child.
    pub(crate) first: u32,
    /// Bit 31: leaf; bits 0..31: number of items or children.
    meta: u32,
}

impl Node {
    const PLACEHOLDER: Node = Node {
        bounds: Aabb::EMPTY,
        first: 0,
        meta: LEAF_BIT,
    };

    fn leaf(bounds: Aabb, first: usize, count: usize) -> Node {
        Node {
            bounds,
            first: first as u32,
            meta: LEAF_BIT | count as u32,
        }
    }

    fn internal(bounds: Aabb, first: usize, count: usize) -> Node {
        Node {
            bounds,
            first: first as u32,
            meta: count as u32,
        }
    }

    pub(crate) fn is_leaf(&self) -> bool {
        self.meta & LEAF_BIT != 0
    }

    pub(crate) fn count(&self) -> usize {
        (self.meta & !LEAF_BIT) as usize
    }

    /// The item range (leaf) or child range (internal).
    pub(crate) fn range(&self) -> std::ops::Range<usize> {
        let first = self.first as usize;
        first..first + self.count()
    }

    /// The same node with its indices shifted (for concatenating trees).
    pub(crate) fn offset(self, node_base: u32, item_base: u32) -> Node {
        let base = if self.is_leaf() { item_base } else { node_base };
        Node {
            first: self.first + base,
            ..self
        }
    }
}

/// A LIFO stack that lives on the call stack and spills to the heap only past `N` entries.
pub(crate) struct Stack<T: Copy, const N: usize> {
    buf: [T; N],
    len: usize,
    spill: Vec<T>,
}

impl<T: Copy, const N: usize> Stack<T, N> {
    pub(crate) fn new(fill: T) -> Self {
        Stack {
            buf: [fill; N],
            len: 0,
            spill: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, v: T) {
        // Once spilling, newer entries stay in `spill` so that pops remain LIFO.
        match self.buf.get_mut(self.len) {
            Some(slot) if self.spill.is_empty() => {
                *slot = v;
                self.len += 1;
            }
            _ => self.spill.push(v),
        }
    }

    pub(crate) fn pop(&mut self) -> Option<T> {
        if let Some(v) = self.spill.pop() {
            return Some(v);
        }
        self.len = self.len.checked_sub(1)?;
        self.buf.get(self.len).copied()
    }
}

/// Borrowed node and item arrays: the traversal code, shared with [`super::mixed`], which keeps
/// many small trees in one pair of arrays.
#[derive(Clone, Copy)]
pub(crate) struct View<'a> {
    pub(crate) nodes: &'a [Node],
    pub(crate) items: &'a [(u32, Aabb)],
}

impl View<'_> {
    /// Calls `f` for every item below `root` whose box passes `test`, descending only into
    /// nodes whose box passes it. `test` must be monotone (true for a box if true for a box it
    /// contains), as overlap and distance tests are.
    pub(crate) fn visit(
        &self,
        root: u32,
        test: impl Fn(&Aabb) -> bool,
        mut f: impl FnMut(&(u32, Aabb)),
    ) {
        match self.nodes.get(root as usize) {
            Some(r) if test(&r.bounds) => {}
            _ => return,
        }
        let mut stack = Stack::<u32, STACK_SIZE>::new(0);
        stack.push(root);
        while let Some(n) = stack.pop() {
            let Some(node) = self.nodes.get(n as usize) else {
                continue;
            };
            if node.is_leaf() {
                for it in self.items.get(node.range()).unwrap_or(&[]) {
                    if test(&it.1) {
                        f(it);
                    }
                }
            } else {
                let children = self.nodes.get(node.range()).unwrap_or(&[]);
                for (k, c) in children.iter().enumerate() {
                    if test(&c.bounds) {
                        stack.push(node.first + k as u32);
                    }
                }
            }
        }
    }

    /// The first hit below `root`, improving on `best` (see
    /// [`SpatialIndex::first_hit`]): front to back, skipping every node the ray enters beyond
    /// the best hit so far.
    pub(crate) fn first_hit(
        &self,
        root: u32,
        ray: &Ray,
        t_max: f32,
        mut best: Option<(u32, f32)>,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let limit = |best: Option<(u32, f32)>| best.map_or(t_max, |(_, t)| t);
        let Some(r) = self.nodes.get(root as usize) else {
            return best;
        };
        let Some((t0, _)) = r.bounds.ray_interval(ray, limit(best)) else {
            return best;
        };
        let mut stack = Stack::<(u32, f32), STACK_SIZE>::new((0, 0.0));
        stack.push((root, t0));
        while let Some((n, t_entry)) = stack.pop() {
            if t_entry > limit(best) {
                continue;
            }
            let Some(node) = self.nodes.get(n as usize) else {
                continue;
            };
            if node.is_leaf() {
                for &(id, b) in self.items.get(node.range()).unwrap_or(&[]) {
                    if b.ray_interval(ray, limit(best)).is_some() {
                        if let Some(t) = exact(id).filter(|&t| t <= t_max) {
                            best = better(best, (id, t));
                        }
                    }
                }
                continue;
            }
            // Push the children the ray enters, farthest first, so the nearest pops next.
            let mut hits = [(0u32, 0.0f32); MAX_CHILDREN];
            let mut count = 0;
            let children = self.nodes.get(node.range()).unwrap_or(&[]);
            for (k, c) in children.iter().enumerate() {
                let Some((t, _)) = c.bounds.ray_interval(ray, limit(best)) else {
                    continue;
                };
                let child = (node.first + k as u32, t);
                match hits.get_mut(count) {
                    Some(slot) => {
                        *slot = child;
                        count += 1;
                    }
                    None => stack.push(child), // more children than expected: unordered
                }
            }
            let hits = &mut hits[..count];
            hits.sort_unstable_by(|a, b| b.1.total_cmp(&a.1));
            for &h in hits.iter() {
                stack.push(h);
            }
        }
        best
    }
}

/// An object during the build: id, box and box centre (in f64, so that no sum overflows).
#[derive(Clone, Copy, Debug)]
struct Work {
    id: u32,
    b: Aabb,
    c: [f64; 3],
}

/// Copies the input, or `None` when a box is not finite or has `min > max` on some axis (such
/// boxes would break the containment the traversal relies on), or when the count exceeds the
/// `u32` indices.
fn prepare(items: &[(u32, Aabb)]) -> Option<Vec<Work>> {
    if items.len() >= (LEAF_BIT - 1) as usize {
        return None;
    }
    items
        .iter()
        .map(|&(id, b)| {
            b.is_valid().then(|| Work {
                id,
                b,
                c: std::array::from_fn(|a| (b.min[a] as f64 + b.max[a] as f64) * 0.5),
            })
        })
        .collect()
}

fn union(work: &[Work]) -> Aabb {
    work.iter().fold(Aabb::EMPTY, |acc, w| acc.merge(w.b))
}

/// Per-axis extents in f64 (0 for an empty box), so that volumes of huge boxes do not overflow.
pub(crate) fn extents64(b: &Aabb) -> [f64; 3] {
    if b.is_empty() {
        return [0.0; 3];
    }
    std::array::from_fn(|a| b.max[a] as f64 - b.min[a] as f64)
}

/// Volume, surface area and margin (sum of the extents) of a box, in f64.
pub(crate) fn measures(b: &Aabb) -> [f64; 3] {
    let [x, y, z] = extents64(b);
    [x * y * z, 2.0 * (x * y + y * z + z * x), x + y + z]
}

fn lex_less(a: &[f64], b: &[f64]) -> bool {
    a.partial_cmp(b) == Some(std::cmp::Ordering::Less)
}

fn cmp_axis(axis: usize) -> impl Fn(&Work, &Work) -> std::cmp::Ordering {
    move |a, b| a.c[axis].total_cmp(&b.c[axis]).then(a.id.cmp(&b.id))
}

/// Builds a binary tree top-down; `split` reorders a node's objects and returns where to cut
/// them, or `None` for a leaf. Iterative, so deep trees cannot overflow the call stack.
fn build_top_down(
    work: &mut [Work],
    mut split: impl FnMut(&mut [Work], &Aabb, usize) -> Option<usize>,
) -> Vec<Node> {
    let mut nodes = Vec::new();
    if work.is_empty() {
        return nodes;
    }
    nodes.push(Node::PLACEHOLDER);
    let mut todo = vec![(0usize, 0usize, work.len(), 0usize)];
    while let Some((ni, start, end, depth)) = todo.pop() {
        let Some(slice) = work.get_mut(start..end) else {
            continue;
        };
        let bounds = union(slice);
        let len = slice.len();
        let node = match split(slice, &bounds, depth).filter(|&m| m > 0 && m < len) {
            None => Node::leaf(bounds, start, len),
            Some(mid) => {
                let left = nodes.len();
                nodes.push(Node::PLACEHOLDER);
                nodes.push(Node::PLACEHOLDER);
                todo.push((left + 1, start + mid, end, depth + 1));
                todo.push((left, start, start + mid, depth + 1));
                Node::internal(bounds, left, 2)
            }
        };
        if let Some(slot) = nodes.get_mut(ni) {
            *slot = node;
        }
    }
    nodes
}

/// The book's split: median cut along the axis with the least summed child volume.
///
/// Volume is the book's "size". Flat or point-like boxes give equal (often zero) volume sums
/// on several axes; ties go to the smaller summed surface area, then to the smaller summed
/// margin (sum of extents, which still separates collinear points), then to the lower axis.
fn book_split(work: &mut [Work], leaf_size: usize) -> Option<usize> {
    if work.len() <= leaf_size {
        return None;
    }
    let mid = work.len() / 2;
    let mut best: Option<([f64; 3], usize)> = None;
    for axis in 0..3 {
        work.select_nth_unstable_by(mid, cmp_axis(axis));
        let (l, r) = work.split_at(mid);
        let (ml, mr) = (measures(&union(l)), measures(&union(r)));
        let cost: [f64; 3] = std::array::from_fn(|k| ml[k] + mr[k]);
        if best.map_or(true, |(c, _)| lex_less(&cost, &c)) {
            best = Some((cost, axis));
        }
    }
    let axis = best.map_or(0, |(_, a)| a);
    if axis != 2 {
        work.select_nth_unstable_by(mid, cmp_axis(axis));
    }
    Some(mid)
}

/// Bounds of the box centres: (min, max) per axis.
fn centre_bounds(work: &[Work]) -> ([f64; 3], [f64; 3]) {
    work.iter().fold(
        ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
        |(lo, hi), w| {
            (
                std::array::from_fn(|a| lo[a].min(w.c[a])),
                std::array::from_fn(|a| hi[a].max(w.c[a])),
            )
        },
    )
}

/// Median cut along the axis of largest centre spread.
fn median_split(work: &mut [Work]) -> usize {
    let (lo, hi) = centre_bounds(work);
    let ext: [f64; 3] = std::array::from_fn(|a| hi[a] - lo[a]);
    let axis = if ext[0] >= ext[1] && ext[0] >= ext[2] {
        0
    } else if ext[1] >= ext[2] {
        1
    } else {
        2
    };
    let mid = work.len() / 2;
    work.select_nth_unstable_by(mid, cmp_axis(axis));
    mid
}

/// Binned SAH split. Cost of a split = `C_t + C_i·(A_l·N_l + A_r·N_r)/A` (A: surface areas).
/// A node with more than `leaf_size` objects is always split; a smaller one becomes a leaf
/// unless splitting is cheaper than testing all its `N` objects (`C_i·N`). Equal costs (common
/// with zero-area boxes) go to the more balanced split. When all centres coincide the objects
/// are cut in half in their current order.
fn sah_split(work: &mut [Work], bounds: &Aabb, depth: usize, leaf_size: usize) -> Option<usize> {
    let n = work.len();
    if n <= 1 {
        return None;
    }
    if depth >= SAH_MAX_DEPTH {
        return (n > leaf_size).then(|| median_split(work));
    }
    let (lo, hi) = centre_bounds(work);
    let bin_of = |axis: usize, c: f64| -> usize {
        let ext = hi[axis] - lo[axis];
        let k = ((c - lo[axis]) / ext * SAH_BINS as f64) as usize;
        k.min(SAH_BINS - 1)
    };
    // (cost, imbalance, axis, first bin of the right side)
    let mut best: Option<(f64, usize, usize, usize)> = None;
    for axis in 0..3 {
        if hi[axis] - lo[axis] <= 0.0 {
            continue;
        }
        let mut bins = [(Aabb::EMPTY, 0usize); SAH_BINS];
        for w in work.iter() {
            if let Some(bin) = bins.get_mut(bin_of(axis, w.c[axis])) {
                bin.0 = bin.0.merge(w.b);
                bin.1 += 1;
            }
        }
        // right[s]: area and count of bins s.. (for s in 1..BINS).
        let mut right = [(0.0f64, 0usize); SAH_BINS];
        let mut acc = (Aabb::EMPTY, 0usize);
        for s in (1..SAH_BINS).rev() {
            acc = (acc.0.merge(bins[s].0), acc.1 + bins[s].1);
            right[s] = (measures(&acc.0)[1], acc.1);
        }
        let mut left = (Aabb::EMPTY, 0usize);
        for s in 1..SAH_BINS {
            left = (left.0.merge(bins[s - 1].0), left.1 + bins[s - 1].1);
            let (ar, nr) = right[s];
            let nl = left.1;
            if nl == 0 || nr == 0 {
                continue;
            }
            let cost = measures(&left.0)[1] * nl as f64 + ar * nr as f64;
            let cand = (cost, nl.abs_diff(nr), axis, s);
            if best.map_or(true, |b| (cand.0, cand.1) < (b.0, b.1)) {
                best = Some(cand);
            }
        }
    }
    let area = measures(bounds)[1];
    if n <= leaf_size {
        let (cost, ..) = best?;
        let split_cost = SAH_TRAVERSAL_COST + SAH_INTERSECTION_COST * cost / area;
        if area <= 0.0 || SAH_INTERSECTION_COST * n as f64 <= split_cost {
            return None;
        }
    }
    let Some((_, _, axis, s)) = best else {
        return Some(n / 2); // all centres coincide
    };
    // Partition: objects in bins < s first.
    let mut mid = 0;
    for k in 0..n {
        if bin_of(axis, work[k].c[axis]) < s {
            work.swap(mid, k);
            mid += 1;
        }
    }
    Some(mid)
}

/// Spreads the low 10 bits of `v` to every third bit.
fn spread_bits(v: u32) -> u32 {
    let mut x = v & 0x3ff;
    x = (x | (x << 16)) & 0x030000ff;
    x = (x | (x << 8)) & 0x0300f00f;
    x = (x | (x << 4)) & 0x030c30c3;
    x = (x | (x << 2)) & 0x09249249;
    x
}

/// A bounding volume hierarchy over `(id, box)` objects. Built once; see the module doc.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    items: Vec<(u32, Aabb)>,
    root: u32,
    name: &'static str,
}

impl Bvh {
    fn finish(nodes: Vec<Node>, work: &[Work], root: u32, name: &'static str) -> Bvh {
        let root = if nodes.is_empty() { NO_ROOT } else { root };
        Bvh {
            nodes,
            items: work.iter().map(|w| (w.id, w.b)).collect(),
            root,
            name,
        }
    }

    /// The book's top-down builder: median cut along the axis of least summed child volume,
    /// ties by summed surface area, then margin, then the lower axis. `leaf_size` is the most objects per leaf (0 counts as
    /// 1). `None` when a box is not finite or inverted.
    pub fn top_down(items: &[(u32, Aabb)], leaf_size: usize) -> Option<Bvh> {
        let leaf_size = leaf_size.max(1);
        let mut work = prepare(items)?;
        let nodes = build_top_down(&mut work, |w, _, _| book_split(w, leaf_size));
        Some(Bvh::finish(nodes, &work, 0, "bvh-book"))
    }

    /// Top-down surface-area-heuristic builder, 16 bins per axis, costs
    /// [`SAH_TRAVERSAL_COST`] and [`SAH_INTERSECTION_COST`]; leaves hold at most `leaf_size`
    /// objects (0 counts as 1) and may hold fewer when splitting is cheaper. `None` as for
    /// [`Bvh::top_down`].
    pub fn top_down_sah(items: &[(u32, Aabb)], leaf_size: usize) -> Option<Bvh> {
        let leaf_size = leaf_size.max(1);
        let mut work = prepare(items)?;
        let nodes = build_top_down(&mut work, |w, b, d| sah_split(w, b, d, leaf_size));
        Some(Bvh::finish(nodes, &work, 0, "bvh-sah"))
    }

    /// The book's bottom-up builder. Objects are sorted by the 30-bit Morton code of their box
    /// centre (10 bits per axis over the centres' bounds; ties by id), cut into leaves of
    /// `leaf_size` consecutive objects (0 counts as 1), and each level is grouped into runs of
    /// 2 consecutive nodes (the last run takes 3 when the count is odd) until one node is left.
    /// Neighbours on the curve are mostly neighbours in space, so groups stay compact.
    /// `None` as for [`Bvh::top_down`].
    pub fn bottom_up(items: &[(u32, Aabb)], leaf_size: usize) -> Option<Bvh> {
        let leaf_size = leaf_size.max(1);
        let mut work = prepare(items)?;
        if work.is_empty() {
            return Some(Bvh::finish(Vec::new(), &work, 0, "bvh-bottom-up"));
        }
        let (lo, hi) = centre_bounds(&work);
        let morton = |w: &Work| -> u32 {
            let q = |a: usize| -> u32 {
                let ext = hi[a] - lo[a];
                if ext > 0.0 {
                    (((w.c[a] - lo[a]) / ext * 1023.0) as u32).min(1023)
                } else {
                    0
                }
            };
            spread_bits(q(0)) | (spread_bits(q(1)) << 1) | (spread_bits(q(2)) << 2)
        };
        let mut keyed: Vec<(u32, Work)> = work.iter().map(|w| (morton(w), *w)).collect();
        keyed.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.id.cmp(&b.1.id)));
        work = keyed.into_iter().map(|(_, w)| w).collect();

        let mut nodes: Vec<Node> = work
            .chunks(leaf_size)
            .enumerate()
            .map(|(k, c)| Node::leaf(union(c), k * leaf_size, c.len()))
            .collect();
        let mut level = 0..nodes.len();
        while level.len() > 1 {
            let next_start = nodes.len();
            let mut s = level.start;
            while s < level.end {
                let run = if level.end - s == 3 {
                    3
                } else {
                    2.min(level.end - s)
                };
                let bounds = nodes[s..s + run]
                    .iter()
                    .fold(Aabb::EMPTY, |acc, n| acc.merge(n.bounds));
                nodes.push(Node::internal(bounds, s, run));
                s += run;
            }
            level = next_start..nodes.len();
        }
        let root = level.start as u32;
        Some(Bvh::finish(nodes, &work, root, "bvh-bottom-up"))
    }

    pub(crate) fn view(&self) -> View<'_> {
        View {
            nodes: &self.nodes,
            items: &self.items,
        }
    }

    /// The node array, the reordered items and the root index (`u32::MAX` when empty).
    pub(crate) fn into_parts(self) -> (Vec<Node>, Vec<(u32, Aabb)>, u32) {
        (self.nodes, self.items, self.root)
    }

    pub(crate) fn root(&self) -> u32 {
        self.root
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The box of everything, `None` when empty.
    pub fn bounds(&self) -> Option<Aabb> {
        self.nodes.get(self.root as usize).map(|n| n.bounds)
    }

    /// Levels from the root to the deepest leaf (1 for a single leaf, 0 when empty).
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut todo = vec![(self.root, 1usize)];
        while let Some((n, d)) = todo.pop() {
            let Some(node) = self.nodes.get(n as usize) else {
                continue;
            };
            deepest = deepest.max(d);
            if !node.is_leaf() {
                todo.extend(node.range().map(|c| (c as u32, d + 1)));
            }
        }
        deepest
    }

    /// Verifies the layout (tests only): every node's box is the union of its children's or items' boxes,
    /// every item sits in exactly one leaf, leaves hold `1..=leaf_size` items and internal
    /// nodes `2..=max_children` children.
    #[cfg(test)]
    pub(crate) fn check_structure(
        &self,
        leaf_size: usize,
        max_children: usize,
    ) -> Result<(), String> {
        if self.items.is_empty() {
            return match (self.nodes.is_empty(), self.root) {
                (true, NO_ROOT) => Ok(()),
                _ => Err("empty tree with nodes".into()),
            };
        }
        let mut seen = vec![0u32; self.items.len()];
        let mut visited = 0;
        let mut todo = vec![self.root];
        while let Some(n) = todo.pop() {
            visited += 1;
            if visited > self.nodes.len() {
                return Err("cycle".into());
            }
            let node = self.nodes.get(n as usize).ok_or("bad node index")?;
            let r = node.range();
            let union = if node.is_leaf() {
                if !(1..=leaf_size).contains(&r.len()) {
                    return Err(format!("leaf {n} holds {}", r.len()));
                }
                let items = self.items.get(r.clone()).ok_or("bad item range")?;
                for k in r {
                    seen[k] += 1;
                }
                items.iter().fold(Aabb::EMPTY, |acc, it| acc.merge(it.1))
            } else {
                if !(2..=max_children).contains(&r.len()) {
                    return Err(format!("node {n} has {} children", r.len()));
                }
                let ch = self.nodes.get(r.clone()).ok_or("bad child range")?;
                todo.extend(r.map(|c| c as u32));
                ch.iter().fold(Aabb::EMPTY, |acc, c| acc.merge(c.bounds))
            };
            if union != node.bounds {
                return Err(format!("node {n}: box {:?} != {:?}", node.bounds, union));
            }
        }
        if visited != self.nodes.len() {
            return Err(format!(
                "{} of {} nodes reachable",
                visited,
                self.nodes.len()
            ));
        }
        if seen.iter().any(|&s| s != 1) {
            return Err("an item is in no leaf or in several".into());
        }
        Ok(())
    }
}

impl SpatialIndex for Bvh {
    fn name(&self) -> &'static str {
        self.name
    }
    fn len(&self) -> usize {
        self.items.len()
    }
    fn query_box(&self, b: &Aabb, out: &mut Vec<u32>) {
        self.view()
            .visit(self.root, |o| o.overlaps(b), |&(id, _)| out.push(id));
    }
    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        let r2 = r * r;
        self.view().visit(
            self.root,
            |o| o.distance_sq(p) <= r2,
            |&(id, _)| out.push(id),
        );
    }
    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        self.view().first_hit(self.root, ray, t_max, None, exact)
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{
        assert_matches_brute_force, items, probes, queries, random_scene, sanity,
        teapot_in_stadium, INVERTED,
    };
    use super::super::query::box_hit;
    use super::*;
    use proptest::prelude::*;

    type Builder = fn(&[(u32, Aabb)], usize) -> Option<Bvh>;
    const BUILDERS: [(Builder, usize); 3] = [
        (Bvh::top_down, 2),
        (Bvh::top_down_sah, 2),
        (Bvh::bottom_up, MAX_CHILDREN),
    ];

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn book_builder_matches_brute_force(items in items(200), q in queries(), leaf in 1usize..6) {
            let bvh = Bvh::top_down(&items, leaf).unwrap();
            bvh.check_structure(leaf, 2).unwrap();
            assert_matches_brute_force(&bvh, &items, &q);
        }

        #[test]
        fn sah_builder_matches_brute_force(items in items(200), q in queries(), leaf in 1usize..6) {
            let bvh = Bvh::top_down_sah(&items, leaf).unwrap();
            bvh.check_structure(leaf, 2).unwrap();
            assert_matches_brute_force(&bvh, &items, &q);
        }

        #[test]
        fn bottom_up_builder_matches_brute_force(items in items(200), q in queries(), leaf in 1usize..6) {
            let bvh = Bvh::bottom_up(&items, leaf).unwrap();
            bvh.check_structure(leaf, MAX_CHILDREN).unwrap();
            assert_matches_brute_force(&bvh, &items, &q);
        }
    }

    fn cube(c: Vec3) -> Aabb {
        Aabb::new(c - Vec3::splat(0.5), c + Vec3::splat(0.5))
    }

    fn root_children(bvh: &Bvh) -> Vec<Aabb> {
        let root = bvh.nodes[bvh.root as usize];
        assert!(!root.is_leaf());
        bvh.nodes[root.range()].iter().map(|n| n.bounds).collect()
    }

    #[test]
    fn book_split_picks_axis_of_least_volume_sum() {
        // Cut along x: two 1×2.5×1 boxes (volume sum 5); along y: two 11×1×1 boxes (22).
        let c = [(0.0, 0.0), (0.0, 1.5), (10.0, 0.0), (10.0, 1.5)];
        let items: Vec<(u32, Aabb)> = c
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| (i as u32, cube(Vec3::new(x, y, 0.0))))
            .collect();
        let bvh = Bvh::top_down(&items, 1).unwrap();
        let mut kids = root_children(&bvh);
        kids.sort_by(|a, b| a.min.x.total_cmp(&b.min.x));
        assert_eq!(kids[0], items[0].1.merge(items[1].1));
        assert_eq!(kids[1], items[2].1.merge(items[3].1));
    }

    #[test]
    fn book_split_falls_back_to_margin_for_zero_volume_boxes() {
        // Points in a line pair: every cut has zero volume and zero area; the margin sums are
        // 2 (cut along y: two unit segments) against 20 (along x: two length-10 segments).
        let pts = [(0.0, 0.0), (1.0, 0.0), (0.0, 10.0), (1.0, 10.0)];
        let items: Vec<(u32, Aabb)> = pts
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| (i as u32, Aabb::from_point(Vec3::new(x, y, 0.0))))
            .collect();
        let bvh = Bvh::top_down(&items, 1).unwrap();
        let mut kids = root_children(&bvh);
        kids.sort_by(|a, b| a.min.y.total_cmp(&b.min.y));
        assert_eq!(kids[0], items[0].1.merge(items[1].1));
        assert_eq!(kids[1], items[2].1.merge(items[3].1));
    }

    #[test]
    fn every_builder_separates_two_distant_clusters() {
        let mut items = Vec::new();
        for i in 0..16u32 {
            let base = if i < 8 {
                Vec3::ZERO
            } else {
                Vec3::splat(100.0)
            };
            let c = base + Vec3::new((i % 2) as f32, (i / 2 % 2) as f32, (i / 4 % 2) as f32);
            items.push((i, cube(c)));
        }
        let a = items[..8]
            .iter()
            .fold(Aabb::EMPTY, |acc, it| acc.merge(it.1));
        let b = items[8..]
            .iter()
            .fold(Aabb::EMPTY, |acc, it| acc.merge(it.1));
        for (build, children) in BUILDERS {
            let bvh = build(&items, 1).unwrap();
            bvh.check_structure(1, children).unwrap();
            let mut kids = root_children(&bvh);
            kids.sort_by(|x, y| x.min.x.total_cmp(&y.min.x));
            assert_eq!(kids, vec![a, b], "{}", bvh.name());
        }
    }

    #[test]
    fn ray_visits_front_to_back_and_stops_early() {
        // 1024 unit cubes in a row along x; a ray along +x hits the first one.
        let items: Vec<(u32, Aabb)> = (0..1024u32)
            .map(|i| (i, cube(Vec3::new(2.0 * i as f32, 0.0, 0.0))))
            .collect();
        let ray = Ray::new(Vec3::new(-10.0, 0.1, 0.1), Vec3::X).unwrap();
        for (build, _) in BUILDERS {
            let bvh = build(&items, 4).unwrap();
            let mut calls = 0;
            let hit = bvh.first_hit(&ray, f32::INFINITY, &mut |id| {
                calls += 1;
                box_hit(&ray, &items[id as usize].1, f32::INFINITY)
            });
            assert_eq!(hit, Some((0, 9.5)), "{}", bvh.name());
            assert!(calls <= 4, "{}: {calls} exact tests", bvh.name());
        }
    }

    #[test]
    fn degenerate_inputs() {
        let q = Aabb::new(Vec3::splat(-1e9), Vec3::splat(1e9));
        let ray = Ray::new(Vec3::ZERO, Vec3::X).unwrap();
        let same: Vec<(u32, Aabb)> = (0..500).map(|i| (i, cube(Vec3::ONE))).collect();
        let points: Vec<(u32, Aabb)> = (0..500)
            .map(|i| (i, Aabb::from_point(Vec3::new((i % 7) as f32, 0.0, 0.0))))
            .collect();
        let nan = [(0, Aabb::new(Vec3::ZERO, Vec3::new(f32::NAN, 1.0, 1.0)))];
        let inf = [(0, Aabb::new(Vec3::ZERO, Vec3::new(f32::INFINITY, 1.0, 1.0)))];
        let inverted = [(0, INVERTED)];
        for (build, children) in BUILDERS {
            let empty = build(&[], 4).unwrap();
            assert!(empty.is_empty() && empty.bounds().is_none() && empty.depth() == 0);
            let mut out = Vec::new();
            empty.query_box(&q, &mut out);
            empty.query_radius(Vec3::ZERO, 1e9, &mut out);
            assert!(out.is_empty());
            assert_eq!(
                empty.first_hit(&ray, f32::INFINITY, &mut |_| Some(0.0)),
                None
            );
            for scene in [&same, &points] {
                let bvh = build(scene, 0).unwrap();
                bvh.check_structure(1, children).unwrap();
                bvh.query_box(&q, &mut out);
                assert_eq!(out.len(), scene.len());
                out.clear();
            }
            let bvh = build(&same, 4).unwrap();
            let through = Ray::new(Vec3::new(0.0, 1.0, 1.0), Vec3::X).unwrap();
            let hit = bvh.first_hit(&through, f32::INFINITY, &mut |id| {
                box_hit(&through, &same[id as usize].1, f32::INFINITY)
            });
            assert_eq!(hit, Some((0, 0.5)), "smallest id among equal hits");
            assert!(build(&nan, 4).is_none());
            assert!(build(&inf, 4).is_none());
            assert!(build(&inverted, 4).is_none());
        }
    }

    #[test]
    fn bottom_up_groups_two_or_three_neighbours() {
        for n in [1usize, 2, 3, 5, 7, 100, 333] {
            let items = random_scene(n, n as u64);
            let bvh = Bvh::bottom_up(&items, 1).unwrap();
            bvh.check_structure(1, 3).unwrap();
            assert!(bvh.depth() <= 2 + (n as f64).log2().ceil() as usize);
        }
    }

    #[test]
    fn teapot_in_a_stadium() {
        let items = teapot_in_stadium();
        let probes = probes(&items, 40);
        for (build, children) in BUILDERS {
            let bvh = build(&items, 4).unwrap();
            bvh.check_structure(4, children).unwrap();
            sanity(&bvh, &items, &probes);
            assert!(bvh.depth() <= 48, "{}: depth {}", bvh.name(), bvh.depth());
        }
    }

    #[test]
    fn scene_of_4096_objects() {
        let items = random_scene(4096, 3);
        let probes = probes(&items, 60);
        for (build, children) in BUILDERS {
            let bvh = build(&items, DEFAULT_LEAF_SIZE).unwrap();
            bvh.check_structure(DEFAULT_LEAF_SIZE, children).unwrap();
            sanity(&bvh, &items, &probes);
            // Balanced enough: the book's median cuts give exactly ⌈log2(4096/4)⌉ + 1 levels.
            assert!(bvh.depth() <= 24, "{}: depth {}", bvh.name(), bvh.depth());
        }
        assert_eq!(Bvh::top_down(&items, 4).unwrap().depth(), 11);
    }

    #[test]
    fn stack_spills_without_losing_order() {
        let mut s = Stack::<u32, 2>::new(0);
        for v in 0..5 {
            s.push(v);
        }
        assert_eq!(s.pop(), Some(4));
        s.push(9);
        let rest: Vec<u32> = std::iter::from_fn(|| s.pop()).collect();
        assert_eq!(rest, vec![9, 3, 2, 1, 0]);
    }
}
