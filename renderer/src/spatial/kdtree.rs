//! kD-tree (10.5): a binary tree whose nodes split their box by one axis-aligned plane.
//!
//! Split rules ([`KdSplit`]): the book's usual one — the axis of largest extent, at the middle —
//! and its optimised variant, the best of k candidate planes along that axis by child-count
//! balance (the book's simplest criterion), plus a surface-area-heuristic score of the same
//! candidates. Objects straddling a plane go to both children; an object stored in several
//! leaves is reported only by the leaf owning a canonical point of it (points on a plane belong
//! to the lower child), so queries match brute force exactly. Rays walk front to back and stop
//! once the next node is entered after the best hit; box and radius queries prune by the plane.
use glam::Vec3;

use super::aabb::{Aabb, Ray};
use super::query::{Hits, SpatialIndex};

/// Deepest a tree may grow.
pub const MAX_KD_DEPTH: u32 = 64;
/// A plane is used only if the two children together list at most this many times the node's
/// objects: beyond that most objects straddle it (they are about the node's size), and
/// splitting on would mostly copy them (and blows up where many boxes meet at a point).
pub const KD_MAX_COPIES: f32 = 1.5;
/// Bounds of the candidate count of [`KdSplit::BestOfCandidates`] and [`KdSplit::Sah`].
pub const MIN_CANDIDATES: u8 = 2;
pub const MAX_CANDIDATES: u8 = 10;

/// How a node chooses its plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KdSplit {
    /// The node box's longest axis, at its middle (halves that extent).
    Middle,
    /// `k` (clamped to 2..=10) candidate planes across the longest axis, at the centres of k
    /// evenly spaced objects of the node's list (see [`candidates`]); the one whose children's
    /// object counts are the most equal wins (ties: fewer objects in both children, then the
    /// earlier candidate).
    BestOfCandidates(u8),
    /// The same candidates scored by surface area × object count of the two children (lowest
    /// wins; ties: the earlier candidate).
    Sah(u8),
}

/// Build parameters of a [`KdTree`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KdParams {
    /// Default [`KdSplit::Middle`].
    pub split: KdSplit,
    /// A node with fewer objects than this is a leaf; default 4 (at least 1).
    pub threshold: usize,
    /// Nodes at this depth (root = 0) are leaves; default 32, at most [`MAX_KD_DEPTH`].
    pub max_depth: u32,
}

impl Default for KdParams {
    fn default() -> Self {
        KdParams {
            split: KdSplit::Middle,
            threshold: 4,
            max_depth: 32,
        }
    }
}

const LEAF: u8 = 3;

#[derive(Clone, Copy, Debug)]
struct KdNode {
    split: f32,
    /// 0..=2, or `LEAF`.
    axis: u8,
    /// Inner node: the lower child (the upper one is `b`); leaf: first slot in `refs`.
    a: u32,
    /// Inner node: the upper child; leaf: slots.
    b: u32,
}

/// A kD-tree in a flat array (nodes in depth-first order).
///
/// A node becomes a leaf when it holds fewer than `threshold` objects, at `max_depth`, when
/// its objects' boxes clipped to it are all the same (no plane could separate them), or when
/// the chosen plane separates nothing (a child keeps every object although the other is not
/// empty) or copies too many ([`KD_MAX_COPIES`]).
#[derive(Clone, Debug)]
pub struct KdTree {
    nodes: Vec<KdNode>,
    refs: Vec<u32>,
    items: Vec<(u32, Aabb)>,
    bounds: Aabb,
    split: KdSplit,
}

/// The book's usual plane: the longest axis of `b`, at its middle.
pub fn split_middle(b: &Aabb) -> (usize, f32) {
    let a = b.longest_axis();
    (a, b.center()[a])
}

/// The candidate planes of [`KdSplit::BestOfCandidates`] / [`KdSplit::Sah`] for a node with box
/// `b` holding `boxes` (in list order): along `b`'s longest axis, at the centres of the objects
/// at positions `i·n/(k+1)`, i = 1..=k (k clamped to 2..=10), clamped into `b`. None for no
/// objects.
pub fn candidates<'a>(
    b: &Aabb,
    boxes: &'a [Aabb],
    k: u8,
) -> impl Iterator<Item = (usize, f32)> + 'a {
    let k = usize::from(k.clamp(MIN_CANDIDATES, MAX_CANDIDATES));
    let a = b.longest_axis();
    let (lo, hi) = (b.min[a], b.max[a]);
    let n = boxes.len();
    (1..=k)
        .filter_map(move |i| boxes.get(i * n / (k + 1)))
        .map(move |o| (a, o.center()[a].max(lo).min(hi)))
}

/// The two halves of `b` cut by the plane `x[axis] = s`.
pub fn halves(b: &Aabb, axis: usize, s: f32) -> (Aabb, Aabb) {
    let (mut lower, mut upper) = (*b, *b);
    lower.max[axis] = s;
    upper.min[axis] = s;
    (lower, upper)
}

/// Whether a leaf with box `bx` (open below along the axes in `open`) owns point `x`.
fn owns(bx: &Aabb, open: u8, x: Vec3) -> bool {
    (0..3).all(|a| x[a] <= bx.max[a] && (open >> a & 1 == 0 || x[a] > bx.min[a]))
}

impl KdTree {
    /// With the default parameters; `None` as for [`KdTree::build`].
    pub fn new(items: &[(u32, Aabb)]) -> Option<KdTree> {
        KdTree::build(items, KdParams::default())
    }

    /// `None` if a box is not finite or has `min > max`.
    pub fn build(items: &[(u32, Aabb)], params: KdParams) -> Option<KdTree> {
        if !items.iter().all(|(_, b)| b.is_valid()) {
            return None;
        }
        let bounds = Aabb::of_items(items);
        let params = KdParams {
            threshold: params.threshold.max(1),
            max_depth: params.max_depth.min(MAX_KD_DEPTH),
            ..params
        };
        let mut t = KdTree {
            nodes: Vec::new(),
            refs: Vec::new(),
            items: items.to_vec(),
            bounds,
            split: params.split,
        };
        t.build_node(bounds, (0..items.len() as u32).collect(), 0, &params);
        Some(t)
    }

    fn build_node(&mut self, bx: Aabb, list: Vec<u32>, depth: u32, p: &KdParams) -> u32 {
        let idx = self.nodes.len();
        self.nodes.push(KdNode {
            split: 0.0,
            axis: LEAF,
            a: 0,
            b: 0,
        });
        if list.len() >= p.threshold && depth < p.max_depth && !self.inseparable(&list, &bx) {
            let (axis, s) = self.choose(&bx, &list, p.split);
            let lower: Vec<u32> = list
                .iter()
                .copied()
                .filter(|&i| self.items[i as usize].1.min[axis] <= s)
                .collect();
            let upper: Vec<u32> = list
                .iter()
                .copied()
                .filter(|&i| self.items[i as usize].1.max[axis] >= s)
                .collect();
            let n = list.len();
            let copies = (lower.len() + upper.len()) as f32;
            // A child may keep every object only when the plane just cuts off empty space.
            let separates = (lower.len() < n || upper.is_empty())
                && (upper.len() < n || lower.is_empty())
                && !(lower.len() == n && upper.len() == n);
            if separates && copies <= KD_MAX_COPIES * n as f32 {
                drop(list);
                let (lb, ub) = halves(&bx, axis, s);
                let a = self.build_node(lb, lower, depth + 1, p);
                let b = self.build_node(ub, upper, depth + 1, p);
                self.nodes[idx] = KdNode {
                    split: s,
                    axis: axis as u8,
                    a,
                    b,
                };
                return idx as u32;
            }
        }
        self.nodes[idx].a = self.refs.len() as u32;
        self.nodes[idx].b = list.len() as u32;
        self.refs.extend_from_slice(&list);
        idx as u32
    }

    /// Objects of `list` in the lower and upper child of plane `x[axis] = s`.
    fn counts(&self, list: &[u32], axis: usize, s: f32) -> (usize, usize) {
        list.iter().fold((0, 0), |(l, u), &i| {
            let b = &self.items[i as usize].1;
            (
                l + usize::from(b.min[axis] <= s),
                u + usize::from(b.max[axis] >= s),
            )
        })
    }

    fn choose(&self, bx: &Aabb, list: &[u32], rule: KdSplit) -> (usize, f32) {
        match rule {
            KdSplit::Middle => split_middle(bx),
            KdSplit::BestOfCandidates(k) => {
                let boxes: Vec<Aabb> = list.iter().map(|&i| self.items[i as usize].1).collect();
                let mut best = (split_middle(bx), (usize::MAX, usize::MAX));
                for (a, s) in candidates(bx, &boxes, k) {
                    let (l, u) = self.counts(list, a, s);
                    let score = (l.abs_diff(u), l + u);
                    if score < best.1 {
                        best = ((a, s), score);
                    }
                }
                best.0
            }
            KdSplit::Sah(k) => {
                let boxes: Vec<Aabb> = list.iter().map(|&i| self.items[i as usize].1).collect();
                let mut best = (split_middle(bx), f32::INFINITY);
                for (a, s) in candidates(bx, &boxes, k) {
                    let (l, u) = self.counts(list, a, s);
                    let (lb, ub) = halves(bx, a, s);
                    let cost = lb.surface_area() * l as f32 + ub.surface_area() * u as f32;
                    if cost < best.1 {
                        best = ((a, s), cost);
                    }
                }
                best.0
            }
        }
    }

    /// True if every object's box clipped to `b` is the same box.
    fn inseparable(&self, list: &[u32], b: &Aabb) -> bool {
        let mut clipped = list
            .iter()
            .map(|&s| self.items[s as usize].1.intersection(*b));
        match clipped.next() {
            None => true,
            Some(first) => clipped.all(|c| c == first),
        }
    }

    /// The root's plane `(axis, position)`, `None` if the root is a leaf.
    pub fn root_split(&self) -> Option<(usize, f32)> {
        self.nodes
            .first()
            .filter(|n| n.axis != LEAF)
            .map(|n| (n.axis as usize, n.split))
    }

    /// Objects in the root's lower and upper child (`None` if the root is a leaf).
    pub fn root_counts(&self) -> Option<(usize, usize)> {
        let n = self.nodes.first().filter(|n| n.axis != LEAF)?;
        let count = |i: u32| {
            let mut ids = Vec::new();
            self.collect(i as usize, &mut ids);
            ids.sort_unstable();
            ids.dedup();
            ids.len()
        };
        Some((count(n.a), count(n.b)))
    }

    fn collect(&self, n: usize, out: &mut Vec<u32>) {
        let node = self.nodes[n];
        if node.axis == LEAF {
            out.extend_from_slice(self.slots(&node));
        } else {
            self.collect(node.a as usize, out);
            self.collect(node.b as usize, out);
        }
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Depth of the deepest leaf (0 for a single leaf).
    pub fn depth(&self) -> u32 {
        fn rec(t: &KdTree, n: usize) -> u32 {
            let node = t.nodes[n];
            if node.axis == LEAF {
                0
            } else {
                1 + rec(t, node.a as usize).max(rec(t, node.b as usize))
            }
        }
        rec(self, 0)
    }

    /// The root's box (the items' bounding box).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn slots(&self, node: &KdNode) -> &[u32] {
        &self.refs[node.a as usize..(node.a + node.b) as usize]
    }

    fn box_rec(&self, n: usize, bx: Aabb, open: u8, q: &Aabb, out: &mut Vec<u32>) {
        let node = self.nodes[n];
        if node.axis == LEAF {
            for &s in self.slots(&node) {
                let (id, b) = self.items[s as usize];
                if b.overlaps(q) && owns(&bx, open, q.min.max(b.min).min(b.max)) {
                    out.push(id);
                }
            }
            return;
        }
        let (a, s) = (node.axis as usize, node.split);
        let (lb, ub) = halves(&bx, a, s);
        if q.min[a] <= s {
            self.box_rec(node.a as usize, lb, open, q, out);
        }
        if q.max[a] >= s {
            self.box_rec(node.b as usize, ub, open | 1 << a, q, out);
        }
    }

    fn radius_rec(&self, n: usize, bx: Aabb, open: u8, p: Vec3, r2: f32, out: &mut Vec<u32>) {
        let near = bx.distance_sq(p) <= r2;
        if !near {
            return;
        }
        let node = self.nodes[n];
        if node.axis == LEAF {
            for &s in self.slots(&node) {
                let (id, b) = self.items[s as usize];
                if b.distance_sq(p) <= r2 && owns(&bx, open, p.max(b.min).min(b.max)) {
                    out.push(id);
                }
            }
            return;
        }
        let (a, s) = (node.axis as usize, node.split);
        let (lb, ub) = halves(&bx, a, s);
        self.radius_rec(node.a as usize, lb, open, p, r2, out);
        self.radius_rec(node.b as usize, ub, open | 1 << a, p, r2, out);
    }

    /// `[t0, t1]` is the ray's interval in this node's box (as `Aabb::ray_interval` computes it,
    /// clipped to an earlier limit); children's intervals are cut at the plane's parameter.
    fn ray_rec(&self, n: usize, ray: &Ray, t0: f32, t1: f32, hits: &mut Hits) {
        let node = self.nodes[n];
        if node.axis == LEAF {
            for &s in self.slots(&node) {
                hits.test(s, ray, self.items[s as usize]);
            }
            return;
        }
        let (a, s) = (node.axis as usize, node.split);
        let d = ray.dir[a];
        if d == 0.0 {
            let o = ray.origin[a];
            if o <= s {
                self.ray_rec(node.a as usize, ray, t0, t1, hits);
            }
            if o >= s && t0 <= hits.limit() {
                self.ray_rec(node.b as usize, ray, t0, t1, hits);
            }
            return;
        }
        let ts = (s - ray.origin[a]) * ray.inv_dir[a];
        let (near, far) = if d > 0.0 {
            (node.a, node.b)
        } else {
            (node.b, node.a)
        };
        let (n0, n1) = (t0, t1.min(ts));
        if n0 <= n1 && n0 <= hits.limit() {
            self.ray_rec(near as usize, ray, n0, n1, hits);
        }
        let (f0, f1) = (t0.max(ts), t1);
        if f0 <= f1 && f0 <= hits.limit() {
            self.ray_rec(far as usize, ray, f0, f1, hits);
        }
    }
}

impl SpatialIndex for KdTree {
    fn name(&self) -> &'static str {
        match self.split {
            KdSplit::Middle => "kd-middle",
            KdSplit::BestOfCandidates(_) => "kd-best-of-k",
            KdSplit::Sah(_) => "kd-sah",
        }
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    fn query_box(&self, q: &Aabb, out: &mut Vec<u32>) {
        if self.bounds.overlaps(q) {
            self.box_rec(0, self.bounds, 0, q, out);
        }
    }

    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        self.radius_rec(0, self.bounds, 0, p, r * r, out);
    }

    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut hits = Hits::new(t_max, exact);
        if let Some((t0, t1)) = self.bounds.ray_interval(ray, t_max) {
            self.ray_rec(0, ray, t0, t1, &mut hits);
        }
        hits.best
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{
        self, assert_matches_brute_force, assert_queries_find_something, b, degenerate_scenes,
        identical_boxes, items, lattice_4096, lattice_4096_queries, lcg, meeting_boxes, queries,
        teapot_among_blocks, teapot_queries, INVERTED,
    };
    use super::*;
    use proptest::prelude::*;

    const RULES: [KdSplit; 4] = [
        KdSplit::Middle,
        KdSplit::BestOfCandidates(5),
        KdSplit::BestOfCandidates(2),
        KdSplit::Sah(8),
    ];

    fn trees(items: &[(u32, Aabb)]) -> Vec<KdTree> {
        let mut v = Vec::new();
        for split in RULES {
            v.push(
                KdTree::build(
                    items,
                    KdParams {
                        split,
                        ..Default::default()
                    },
                )
                .unwrap(),
            );
            v.push(
                KdTree::build(
                    items,
                    KdParams {
                        split,
                        threshold: 1,
                        max_depth: MAX_KD_DEPTH,
                    },
                )
                .unwrap(),
            );
        }
        v
    }

    #[test]
    fn middle_split_halves_the_longest_extent() {
        // Fact 35 on lattice values (exact in f32).
        let bx = b([-2.0, 1.0, 0.0], [6.0, 4.0, 7.5]);
        assert_eq!(split_middle(&bx), (0, 2.0));
        let (lo, hi) = halves(&bx, 0, 2.0);
        assert_eq!(lo.extent().x, 4.0);
        assert_eq!(hi.extent().x, 4.0);
        assert_eq!((lo.extent().y, lo.extent().z), (3.0, 7.5));
        // And in a built tree: the root splits its box's longest axis at the middle.
        let items = [
            (0, bx),
            (1, b([0.0; 3], [0.5; 3])),
            (2, b([5.0; 3], [5.5; 3])),
        ];
        let t = KdTree::build(
            &items,
            KdParams {
                threshold: 1,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(t.root_split(), Some((0, 2.0)));
    }

    #[test]
    fn best_of_candidates_picks_the_most_balanced_plane() {
        // 90 boxes in x ∈ [0, 1], 10 in [9, 10]: the middle plane (x = 5) splits 90 : 10.
        let mut s = 1;
        let items: Vec<(u32, Aabb)> = (0..100)
            .map(|i| {
                let x = if i < 90 {
                    lcg(&mut s) * 0.9
                } else {
                    9.0 + lcg(&mut s) * 0.9
                };
                let p = Vec3::new(x, lcg(&mut s), lcg(&mut s));
                (i, Aabb::new(p, p + 0.05))
            })
            .collect();
        let middle = KdTree::new(&items).unwrap();
        assert_eq!(middle.root_counts(), Some((90, 10)));
        for k in [2u8, 5, 10] {
            let t = KdTree::build(
                &items,
                KdParams {
                    split: KdSplit::BestOfCandidates(k),
                    ..Default::default()
                },
            )
            .unwrap();
            // Independent check: the least |lower − upper| over the documented candidates (the
            // centres of objects i·n/(k+1) along x, the longest axis).
            let n = items.len();
            let k = k as usize;
            let want = (1..=k)
                .map(|i| (0, items[i * n / (k + 1)].1.center().x))
                .map(|(a, s)| {
                    let l = items.iter().filter(|(_, b)| b.min[a] <= s).count();
                    let u = items.iter().filter(|(_, b)| b.max[a] >= s).count();
                    l.abs_diff(u)
                })
                .min()
                .unwrap();
            let (l, u) = t.root_counts().unwrap();
            assert_eq!(l.abs_diff(u), want, "k = {k}");
            assert!(l.abs_diff(u) < 40, "k = {k}: {l} : {u}");
        }
        // k is clamped to 2..=10; candidates lie in the box, on its longest axis.
        let bx = b([0.0; 3], [11.0, 1.0, 1.0]);
        let boxes: Vec<Aabb> = (0..22)
            .map(|i| b([i as f32 - 5.0; 3], [i as f32; 3]))
            .collect();
        assert_eq!(candidates(&bx, &boxes, 0).count(), 2);
        assert_eq!(candidates(&bx, &boxes, 200).count(), 10);
        assert!(candidates(&bx, &boxes, 10).all(|(a, s)| a == 0 && (0.0..=11.0).contains(&s)));
        assert_eq!(candidates(&bx, &[], 5).count(), 0);
    }

    #[test]
    fn names_follow_the_split_rule() {
        let name = |split| {
            KdTree::build(
                &[],
                KdParams {
                    split,
                    ..Default::default()
                },
            )
            .unwrap()
            .name()
        };
        assert_eq!(name(KdSplit::Middle), "kd-middle");
        assert_eq!(name(KdSplit::BestOfCandidates(4)), "kd-best-of-k");
        assert_eq!(name(KdSplit::Sah(4)), "kd-sah");
    }

    #[test]
    fn builders_reject_non_finite_or_inverted_boxes() {
        let nan = b([0.0; 3], [f32::NAN, 1.0, 1.0]);
        for bad in [nan, INVERTED, b([0.0; 3], [f32::INFINITY; 3])] {
            assert!(KdTree::new(&[(0, b([0.0; 3], [1.0; 3])), (1, bad)]).is_none());
        }
    }

    #[test]
    fn identical_boxes_stay_in_one_leaf() {
        for t in trees(&identical_boxes(100)) {
            assert_eq!(t.node_count(), 1, "{}", t.name());
        }
    }

    #[test]
    fn boxes_meeting_at_a_point_or_face_do_not_blow_up() {
        let q = teapot_queries();
        for items in meeting_boxes() {
            for t in trees(&items) {
                assert!(
                    t.node_count() <= 64,
                    "{}: {} nodes",
                    t.name(),
                    t.node_count()
                );
                assert_matches_brute_force(&t, &items, &q);
            }
        }
    }

    #[test]
    fn degenerate_scenes_answer_like_brute_force() {
        let q = teapot_queries();
        for items in degenerate_scenes() {
            for t in trees(&items) {
                assert_matches_brute_force(&t, &items, &q);
            }
        }
    }

    #[test]
    fn teapot_in_a_stadium_answers_like_brute_force() {
        let items = teapot_among_blocks();
        let q = teapot_queries();
        assert_queries_find_something(&items, &q);
        for t in trees(&items) {
            assert_matches_brute_force(&t, &items, &q);
        }
    }

    #[test]
    fn scene_of_4096_objects_answers_like_brute_force() {
        let items = lattice_4096();
        let q = lattice_4096_queries();
        for split in RULES {
            let t = KdTree::build(
                &items,
                KdParams {
                    split,
                    ..Default::default()
                },
            )
            .unwrap();
            assert!(t.depth() >= 8, "{}: depth {}", t.name(), t.depth());
            assert_matches_brute_force(&t, &items, &q);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn middle_split_halves_the_longest_extent_of_any_box(bx in check::aabb()) {
            let (a, s) = split_middle(&bx);
            prop_assert_eq!(a, bx.longest_axis());
            let (lo, hi) = halves(&bx, a, s);
            let e = bx.extent()[a];
            let tol = 1e-6 * (bx.min[a].abs() + bx.max[a].abs());
            prop_assert!((lo.extent()[a] - e / 2.0).abs() <= tol);
            prop_assert!((hi.extent()[a] - e / 2.0).abs() <= tol);
        }

        #[test]
        fn kd_trees_match_brute_force(items in items(200), q in queries()) {
            for t in trees(&items) {
                assert_matches_brute_force(&t, &items, &q);
            }
        }
    }
}
