//! Quad-trees and oct-trees (10.4): one implementation, [`SpaceTree`], parameterised by the
//! number of split axes — [`QuadTree`] splits x and y only (for scenes flat in z; its queries
//! still test full 3D boxes), [`Octree`] splits all three.
//!
//! A node splits at its box's centre into 4 or 8 equal children numbered as in the book: child
//! `i` takes the upper half along x iff `i & 1`, along y iff `i & 2`, along z iff `i & 4`
//! ([`SpaceTree::child_box`]); each child lists the objects whose closed box meets its own.
//! Queries match brute force exactly: children share the parent's centre value, so they tile it
//! with no gaps in floating point, and an object stored in several leaves is reported only by the
//! leaf owning a canonical point of it (points on a centre plane belong to the lower child).
use glam::Vec3;

use super::aabb::{Aabb, Ray};
use super::query::{Hits, SpatialIndex};

/// Deepest a tree may grow (below this a centre split no longer halves an f32 extent).
pub const MAX_TREE_DEPTH: u32 = 24;

/// Build parameters of a [`SpaceTree`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TreeParams {
    /// A node with fewer objects than this is a leaf; default 8 (at least 1).
    pub threshold: usize,
    /// Nodes at this depth (root = 0) are leaves; default 12, at most [`MAX_TREE_DEPTH`].
    pub max_depth: u32,
    /// A node is split only if its children together list at most this many times its
    /// objects (objects straddling a centre plane are copied); default 2 (at least 1). Stops
    /// the exponential blow-up along faces and edges where boxes touch or overlap.
    pub max_copies: u32,
}

impl Default for TreeParams {
    fn default() -> Self {
        TreeParams {
            threshold: 8,
            max_depth: 12,
            max_copies: 2,
        }
    }
}

/// A quad-tree (`AXES = 2`) or oct-tree (`AXES = 3`) in flat arrays: the children of a node are
/// contiguous, leaves list object slots in `refs`.
///
/// A node becomes a leaf when it holds fewer than `threshold` objects, at `max_depth`, when
/// its objects' boxes clipped to it are all the same (no split could ever separate them: all
/// identical boxes, say), when no child would get fewer objects than the node, or when the
/// children would together list more than `max_copies` times its objects. Along an axis
/// where a node has no extent both halves are the same box, and only the lower one gets objects
/// (a flat scene is not copied into both z halves at every level).
#[derive(Clone, Debug)]
pub struct SpaceTree<const AXES: usize> {
    nodes: Vec<Node>,
    refs: Vec<u32>,
    items: Vec<(u32, Aabb)>,
}

/// Splits x and y only.
pub type QuadTree = SpaceTree<2>;
/// Splits x, y and z.
pub type Octree = SpaceTree<3>;

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Leaf: first slot in `refs`; inner node: first child.
    first: u32,
    /// Leaf: slots; inner node: children.
    count: u32,
    leaf: bool,
    /// Bit `a` set if the node lies in the upper half along axis `a` at some ancestor: then it
    /// owns only points strictly above its min there.
    open: u8,
}

impl<const AXES: usize> SpaceTree<AXES> {
    /// Children per inner node: 4 or 8.
    pub const CHILDREN: usize = 1 << AXES;
    const AXIS_MASK: u8 = (1 << AXES) - 1;

    /// With the default parameters; `None` as for [`SpaceTree::build`].
    pub fn new(items: &[(u32, Aabb)]) -> Option<Self> {
        Self::build(items, TreeParams::default())
    }

    /// `None` if `AXES` is not 2 or 3, or if a box is not finite or has `min > max`.
    pub fn build(items: &[(u32, Aabb)], params: TreeParams) -> Option<Self> {
        if !(AXES == 2 || AXES == 3) || !items.iter().all(|(_, b)| b.is_valid()) {
            return None;
        }
        let bounds = Aabb::of_items(items);
        let params = TreeParams {
            threshold: params.threshold.max(1),
            max_depth: params.max_depth.min(MAX_TREE_DEPTH),
            max_copies: params.max_copies.max(1),
        };
        let mut t = SpaceTree {
            nodes: vec![Node {
                bounds,
                first: 0,
                count: 0,
                leaf: true,
                open: 0,
            }],
            refs: Vec::new(),
            items: items.to_vec(),
        };
        t.split(0, (0..items.len() as u32).collect(), 0, &params);
        Some(t)
    }

    /// Child `i` (0..CHILDREN) of a node with box `parent`, split at its centre: the upper half
    /// along x iff `i & 1`, y iff `i & 2`, z iff `i & 4` (z only for the oct-tree; quad-tree
    /// children keep the parent's z range).
    pub fn child_box(parent: &Aabb, i: usize) -> Aabb {
        let c = parent.center();
        let (mut min, mut max) = (parent.min, parent.max);
        for a in 0..AXES.min(3) {
            if i >> a & 1 == 1 {
                min[a] = c[a];
            } else {
                max[a] = c[a];
            }
        }
        Aabb { min, max }
    }

    fn split(&mut self, node: usize, list: Vec<u32>, depth: u32, p: &TreeParams) {
        let Node { bounds, open, .. } = self.nodes[node];
        if list.len() >= p.threshold && depth < p.max_depth && !self.inseparable(&list, &bounds) {
            let lists: Vec<Vec<u32>> = (0..Self::CHILDREN)
                .map(|i| {
                    let flat_upper =
                        (0..AXES.min(3)).any(|a| i >> a & 1 == 1 && bounds.min[a] == bounds.max[a]);
                    if flat_upper {
                        return Vec::new();
                    }
                    let cb = Self::child_box(&bounds, i);
                    list.iter()
                        .copied()
                        .filter(|&s| self.items[s as usize].1.overlaps(&cb))
                        .collect()
                })
                .collect();
            let copies: usize = lists.iter().map(Vec::len).sum();
            if lists.iter().any(|l| l.len() < list.len())
                && copies <= p.max_copies as usize * list.len()
            {
                let first = self.nodes.len();
                for i in 0..Self::CHILDREN {
                    self.nodes.push(Node {
                        bounds: Self::child_box(&bounds, i),
                        first: 0,
                        count: 0,
                        leaf: true,
                        open: open | (i as u8 & Self::AXIS_MASK),
                    });
                }
                let n = &mut self.nodes[node];
                n.first = first as u32;
                n.count = Self::CHILDREN as u32;
                n.leaf = false;
                drop(list);
                for (i, l) in lists.into_iter().enumerate() {
                    self.split(first + i, l, depth + 1, p);
                }
                return;
            }
        }
        let n = &mut self.nodes[node];
        n.first = self.refs.len() as u32;
        n.count = list.len() as u32;
        self.refs.extend_from_slice(&list);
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

    /// Nodes, inner ones included.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Object entries over all leaves (≥ `len()`; more where objects straddle leaves).
    pub fn ref_count(&self) -> usize {
        self.refs.len()
    }

    /// Depth of the deepest leaf (0 for a single leaf).
    pub fn depth(&self) -> u32 {
        fn rec<const A: usize>(t: &SpaceTree<A>, n: usize) -> u32 {
            let node = t.nodes[n];
            if node.leaf {
                0
            } else {
                1 + (node.first..node.first + node.count)
                    .map(|c| rec(t, c as usize))
                    .max()
                    .unwrap_or(0)
            }
        }
        rec(self, 0)
    }

    /// The root's box (the items' bounding box).
    pub fn bounds(&self) -> Aabb {
        self.nodes[0].bounds
    }

    fn slots(&self, node: &Node) -> &[u32] {
        &self.refs[node.first as usize..(node.first + node.count) as usize]
    }

    fn children(node: &Node) -> std::ops::Range<usize> {
        node.first as usize..(node.first + node.count) as usize
    }

    /// Whether leaf `node` owns point `x` of an object it stores (the one leaf reached by
    /// descending with "on the centre → lower child").
    fn owns(node: &Node, x: Vec3) -> bool {
        (0..3).all(|a| {
            x[a] <= node.bounds.max[a] && (node.open >> a & 1 == 0 || x[a] > node.bounds.min[a])
        })
    }

    fn box_rec(&self, n: usize, q: &Aabb, out: &mut Vec<u32>) {
        let node = &self.nodes[n];
        if !node.bounds.overlaps(q) {
            return;
        }
        if node.leaf {
            for &s in self.slots(node) {
                let (id, b) = self.items[s as usize];
                if b.overlaps(q) && Self::owns(node, q.min.max(b.min).min(b.max)) {
                    out.push(id);
                }
            }
        } else {
            for c in Self::children(node) {
                self.box_rec(c, q, out);
            }
        }
    }

    fn radius_rec(&self, n: usize, p: Vec3, r2: f32, out: &mut Vec<u32>) {
        let node = &self.nodes[n];
        let near = node.bounds.distance_sq(p) <= r2;
        if !near {
            return;
        }
        if node.leaf {
            for &s in self.slots(node) {
                let (id, b) = self.items[s as usize];
                if b.distance_sq(p) <= r2 && Self::owns(node, p.max(b.min).min(b.max)) {
                    out.push(id);
                }
            }
        } else {
            for c in Self::children(node) {
                self.radius_rec(c, p, r2, out);
            }
        }
    }

    /// Visits the children the ray enters, nearest entry first, while the entry is not after
    /// the best hit.
    fn ray_rec(&self, n: usize, ray: &Ray, hits: &mut Hits) {
        let node = &self.nodes[n];
        if node.leaf {
            for &s in self.slots(node) {
                hits.test(s, ray, self.items[s as usize]);
            }
            return;
        }
        let mut order = [(0.0f32, 0usize); 8];
        let mut k = 0;
        for c in Self::children(node) {
            if let Some((t0, _)) = self.nodes[c].bounds.ray_interval(ray, hits.limit()) {
                if let Some(e) = order.get_mut(k) {
                    *e = (t0, c);
                    k += 1;
                }
            }
        }
        let order = &mut order[..k];
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for &(t0, c) in order.iter() {
            if t0 > hits.limit() {
                break;
            }
            self.ray_rec(c, ray, hits);
        }
    }
}

impl<const AXES: usize> SpatialIndex for SpaceTree<AXES> {
    fn name(&self) -> &'static str {
        if AXES == 2 {
            "quadtree"
        } else {
            "octree"
        }
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    fn query_box(&self, q: &Aabb, out: &mut Vec<u32>) {
        self.box_rec(0, q, out);
    }

    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        self.radius_rec(0, p, r * r, out);
    }

    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut hits = Hits::new(t_max, exact);
        if self.nodes[0].bounds.ray_interval(ray, t_max).is_some() {
            self.ray_rec(0, ray, &mut hits);
        }
        hits.best
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{
        self, assert_matches_brute_force, assert_queries_find_something, b, coincident_points,
        degenerate_scenes, identical_boxes, items, lattice_4096, lattice_4096_queries, lcg,
        meeting_boxes, queries, teapot_among_blocks, teapot_queries, Queries, INVERTED,
    };
    use super::*;
    use proptest::prelude::*;

    fn param_sets() -> [TreeParams; 3] {
        [
            TreeParams::default(),
            TreeParams {
                threshold: 1,
                max_depth: 6,
                max_copies: 8,
            },
            TreeParams {
                threshold: 3,
                max_depth: MAX_TREE_DEPTH,
                ..Default::default()
            },
        ]
    }

    fn check_all(items: &[(u32, Aabb)], q: &Queries) {
        for p in param_sets() {
            assert_matches_brute_force(&QuadTree::build(items, p).unwrap(), items, q);
            assert_matches_brute_force(&Octree::build(items, p).unwrap(), items, q);
        }
    }

    /// Fact 35 for a tree with `A` split axes.
    fn children_follow_the_bit_rule_and_tile<const A: usize>(parent: Aabb, p: Vec3) {
        let c = parent.center();
        let kids: Vec<Aabb> = (0..SpaceTree::<A>::CHILDREN)
            .map(|i| SpaceTree::<A>::child_box(&parent, i))
            .collect();
        for (i, k) in kids.iter().enumerate() {
            for a in 0..3 {
                if a < A && i >> a & 1 == 1 {
                    assert_eq!((k.min[a], k.max[a]), (c[a], parent.max[a]));
                } else if a < A {
                    assert_eq!((k.min[a], k.max[a]), (parent.min[a], c[a]));
                } else {
                    assert_eq!((k.min[a], k.max[a]), (parent.min[a], parent.max[a]));
                }
            }
            // Child i holds the parent's corner i (corner numbering uses the same bits).
            if A == 3 {
                assert!(k.contains_point(parent.corners()[i]));
            }
            assert!(parent.contains(k));
        }
        // Tiling: the volumes add up, and a point of the parent lies in at least one child and
        // in the interior of at most one.
        let sum: f64 = kids.iter().map(|k| k.volume() as f64).sum();
        let vol = parent.volume() as f64;
        assert!((sum - vol).abs() <= 1e-4 * vol.max(1e-30), "{sum} vs {vol}");
        let p = parent.min + (parent.max - parent.min) * p;
        if parent.contains_point(p) {
            assert!(kids.iter().any(|k| k.contains_point(p)));
            let inside = |k: &Aabb| (0..A).all(|a| k.min[a] < p[a] && p[a] < k.max[a]);
            assert!(kids.iter().filter(|k| inside(k)).count() <= 1);
        }
    }

    #[test]
    fn octree_child_numbering_matches_the_book() {
        // Fact 35 on one box, spelled out: child 5 = upper x, lower y, upper z.
        let parent = b([0.0; 3], [2.0, 4.0, 8.0]);
        assert_eq!(
            Octree::child_box(&parent, 5),
            b([1.0, 0.0, 4.0], [2.0, 2.0, 8.0])
        );
        assert_eq!(Octree::child_box(&parent, 0), b([0.0; 3], [1.0, 2.0, 4.0]));
        assert_eq!(
            QuadTree::child_box(&parent, 2),
            b([0.0, 2.0, 0.0], [1.0, 4.0, 8.0])
        );
        assert_eq!(Octree::CHILDREN, 8);
        assert_eq!(QuadTree::CHILDREN, 4);
    }

    #[test]
    fn builders_reject_non_finite_or_inverted_boxes() {
        let nan = b([0.0; 3], [f32::NAN, 1.0, 1.0]);
        for bad in [nan, INVERTED, b([0.0; 3], [f32::INFINITY; 3])] {
            let items = [(0, b([0.0; 3], [1.0; 3])), (1, bad)];
            assert!(Octree::new(&items).is_none());
            assert!(QuadTree::new(&items).is_none());
        }
        assert!(SpaceTree::<4>::new(&[]).is_none());
    }

    #[test]
    fn identical_boxes_stay_in_one_leaf() {
        let t = Octree::new(&identical_boxes(100)).unwrap();
        assert_eq!((t.node_count(), t.ref_count()), (1, 100));
        let points = coincident_points(100, 3.0);
        assert_eq!(QuadTree::new(&points).unwrap().node_count(), 1);
    }

    #[test]
    fn flat_scene_is_not_copied_into_both_z_halves() {
        let mut s = 3;
        let flat: Vec<(u32, Aabb)> = (0..2000)
            .map(|i| {
                let p = Vec3::new(lcg(&mut s) * 100.0, lcg(&mut s) * 100.0, 5.0);
                (i, Aabb::new(p, p + Vec3::new(0.1, 0.1, 0.0)))
            })
            .collect();
        let (o, q) = (Octree::new(&flat).unwrap(), QuadTree::new(&flat).unwrap());
        for (refs, depth) in [(o.ref_count(), o.depth()), (q.ref_count(), q.depth())] {
            assert!(refs < 2 * flat.len(), "{refs} refs");
            assert!(depth >= 3);
        }
    }

    #[test]
    fn boxes_meeting_at_a_point_or_face_do_not_blow_up() {
        let q = teapot_queries();
        let deep = TreeParams {
            threshold: 1,
            max_depth: MAX_TREE_DEPTH,
            ..Default::default()
        };
        for items in meeting_boxes() {
            let (o, t) = (
                Octree::build(&items, deep).unwrap(),
                QuadTree::build(&items, deep).unwrap(),
            );
            assert!(o.node_count() <= 1 + 8 * 8 && t.node_count() <= 1 + 4 * 8);
            assert_matches_brute_force(&o, &items, &q);
            assert_matches_brute_force(&t, &items, &q);
        }
    }

    #[test]
    fn degenerate_scenes_answer_like_brute_force() {
        let q = teapot_queries();
        for items in degenerate_scenes() {
            check_all(&items, &q);
        }
    }

    #[test]
    fn teapot_in_a_stadium_answers_like_brute_force() {
        let items = teapot_among_blocks();
        let q = teapot_queries();
        assert_queries_find_something(&items, &q);
        check_all(&items, &q);
        // The cluster is resolved by depth, not left in one big leaf.
        assert!(Octree::new(&items).unwrap().depth() >= 8);
    }

    #[test]
    fn scene_of_4096_objects_answers_like_brute_force() {
        let items = lattice_4096();
        let q = lattice_4096_queries();
        let (o, t) = (Octree::new(&items).unwrap(), QuadTree::new(&items).unwrap());
        assert!(o.depth() >= 3 && t.depth() >= 3);
        assert_matches_brute_force(&o, &items, &q);
        assert_matches_brute_force(&t, &items, &q);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn octree_children_tile_the_parent(
            parent in check::aabb(),
            p in (0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0),
        ) {
            children_follow_the_bit_rule_and_tile::<3>(parent, Vec3::new(p.0, p.1, p.2));
        }

        #[test]
        fn quadtree_children_tile_the_parent_in_x_and_y(
            parent in check::aabb(),
            p in (0.0f32..=1.0, 0.0f32..=1.0, 0.0f32..=1.0),
        ) {
            children_follow_the_bit_rule_and_tile::<2>(parent, Vec3::new(p.0, p.1, p.2));
        }

        #[test]
        fn trees_match_brute_force(items in items(200), q in queries()) {
            check_all(&items, &q);
        }
    }
}
