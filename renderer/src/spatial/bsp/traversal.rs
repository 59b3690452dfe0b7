//! Walks of the BSP tree (8.5.2, 10.6), without recursion or a stack: back-to-front (painter's)
//! and front-to-back order from an eye point, the nearest ray hit, and box queries.
use glam::Vec3;

use super::super::aabb::{Aabb, Ray};
use super::polygon::{ray_hit, Polygon};
use super::tree::{BspTree, Node, Piece};
use super::NONE;

/// Relative slack of the ray query's pruning tests, so that rounding never prunes a real hit.
const T_SLACK: f32 = 1e-5;

/// Traversal order relative to an eye point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Painter's order: farther polygons first.
    BackToFront,
    /// The exact reverse of [`Order::BackToFront`].
    FrontToBack,
}

/// A ray query's answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    /// The input polygon's id.
    pub id: u32,
    /// The index of the piece hit (see [`BspTree::piece`]).
    pub piece: u32,
}

impl BspTree {
    /// Visits every stored polygon once, with its piece index, in the given order relative to
    /// `eye`. False (and nothing visited) for a non-finite eye.
    pub fn for_each_piece<'a>(
        &'a self,
        eye: Vec3,
        order: Order,
        visit: impl FnMut(u32, &'a Polygon),
    ) -> bool {
        if !eye.is_finite() {
            return false;
        }
        self.walk(&mut Painter {
            eye,
            front_to_back: order == Order::FrontToBack,
            visit,
        });
        true
    }

    /// Painter's order for an observer at `eye` (farther first); false for a non-finite eye.
    pub fn back_to_front<'a>(&'a self, eye: Vec3, mut visit: impl FnMut(&'a Polygon)) -> bool {
        self.for_each_piece(eye, Order::BackToFront, |_, p| visit(p))
    }

    /// Nearer first; the exact reverse of [`BspTree::back_to_front`].
    pub fn front_to_back<'a>(&'a self, eye: Vec3, mut visit: impl FnMut(&'a Polygon)) -> bool {
        self.for_each_piece(eye, Order::FrontToBack, |_, p| visit(p))
    }

    /// [`BspTree::back_to_front`] collected; `None` for a non-finite eye.
    pub fn back_to_front_vec(&self, eye: Vec3) -> Option<Vec<&Polygon>> {
        let mut out = Vec::with_capacity(self.pieces.len());
        self.back_to_front(eye, |p| out.push(p)).then_some(out)
    }

    /// [`BspTree::front_to_back`] collected; `None` for a non-finite eye.
    pub fn front_to_back_vec(&self, eye: Vec3) -> Option<Vec<&Polygon>> {
        let mut out = Vec::with_capacity(self.pieces.len());
        self.front_to_back(eye, |p| out.push(p)).then_some(out)
    }

    /// The nearest polygon the ray hits at `t ≤ t_max` (exact ray–polygon test; on equal `t`
    /// the smaller id, then the smaller piece index), as [`SpatialIndex::first_hit`] defines
    /// it. Walks front to back from the ray origin, skipping subtrees whose box the ray misses
    /// before the best hit and far half-spaces that begin beyond it. `None` for a negative or
    /// NaN `t_max`.
    ///
    /// [`SpatialIndex::first_hit`]: super::super::query::SpatialIndex::first_hit
    pub fn first_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        if t_max.is_nan() || t_max < 0.0 {
            return None;
        }
        let mut w = RayWalk {
            ray,
            t_max,
            best: None,
            margin: self.margin,
            cut: 2.0 * self.eps + self.margin,
        };
        self.walk(&mut w);
        w.best
    }

    /// Appends the ids of the input polygons with a stored piece whose box overlaps `b`
    /// (closed intervals), each once, sorted.
    pub fn query_box(&self, b: &Aabb, out: &mut Vec<u32>) {
        let start = out.len();
        self.walk(&mut BoxWalk {
            b,
            visit: |_: u32, p: &Polygon| out.push(p.id),
        });
        let Some(tail) = out.get_mut(start..) else {
            return;
        };
        tail.sort_unstable();
        let mut kept = 0;
        for r in 0..tail.len() {
            let v = tail[r];
            if kept == 0 || tail[kept - 1] != v {
                tail[kept] = v;
                kept += 1;
            }
        }
        out.truncate(start + kept);
    }

    /// Appends the indices of the stored pieces whose box overlaps `b`, each once.
    pub fn query_box_pieces(&self, b: &Aabb, out: &mut Vec<u32>) {
        self.walk(&mut BoxWalk {
            b,
            visit: |i: u32, _: &Polygon| out.push(i),
        });
    }

    /// In-order walk without recursion or stack, following parent links. At each node the
    /// walker picks which child comes first and may skip either child.
    // ERRATUM (10.6): the book's traverseBspTree recurses without passing the observer and
    // visitor and never checks for empty children; here empty children are skipped.
    fn walk<'a, W: Walker<'a>>(&'a self, w: &mut W) {
        let Some(root) = self.nodes.first() else {
            return;
        };
        if !w.enter(None, root, false) {
            return;
        }
        let (mut cur, mut from) = (0u32, NONE);
        // Each node is reached at most three times: from its parent and from each child.
        let mut budget = self.nodes.len().saturating_mul(3).saturating_add(3);
        while let Some(node) = self.nodes.get(cur as usize) {
            if budget == 0 {
                return;
            }
            budget -= 1;
            let (first, second) = if w.positive_first(node) {
                (node.pos, node.neg)
            } else {
                (node.neg, node.pos)
            };
            let back_from_first = from != NONE && from == first;
            let back_from_second = from != NONE && from == second;
            let mut next = NONE;
            if !back_from_first && !back_from_second {
                if let Some(c) = self.nodes.get(first as usize) {
                    if w.enter(Some(node), c, false) {
                        next = first;
                    }
                }
            }
            if next == NONE && !back_from_second {
                w.visit(node.first, self.node_pieces(node));
                if let Some(c) = self.nodes.get(second as usize) {
                    if w.enter(Some(node), c, true) {
                        next = second;
                    }
                }
            }
            from = cur;
            cur = if next == NONE { node.parent } else { next };
        }
    }
}

/// The per-query part of [`BspTree::walk`].
trait Walker<'a> {
    /// Whether the positive child of `node` is walked before the negative one.
    fn positive_first(&mut self, node: &Node) -> bool;
    /// Whether to descend into `child` (the root has no parent; `second`: walked after the
    /// parent's own polygons).
    fn enter(&mut self, parent: Option<&Node>, child: &Node, second: bool) -> bool;
    /// A node's own polygons; `first` is the piece index of `pieces[0]`.
    fn visit(&mut self, first: u32, pieces: &'a [Piece]);
}

struct Painter<F> {
    eye: Vec3,
    front_to_back: bool,
    visit: F,
}

impl<'a, F: FnMut(u32, &'a Polygon)> Walker<'a> for Painter<F> {
    fn positive_first(&mut self, node: &Node) -> bool {
        // Back to front: the half-space without the eye first.
        let eye_positive = node.plane.signed_distance(self.eye) > 0.0;
        eye_positive == self.front_to_back
    }
    fn enter(&mut self, _: Option<&Node>, _: &Node, _: bool) -> bool {
        true
    }
    fn visit(&mut self, first: u32, pieces: &'a [Piece]) {
        let index = |k: usize| first.wrapping_add(k as u32);
        if self.front_to_back {
            for (k, p) in pieces.iter().enumerate().rev() {
                (self.visit)(index(k), &p.poly);
            }
        } else {
            for (k, p) in pieces.iter().enumerate() {
                (self.visit)(index(k), &p.poly);
            }
        }
    }
}

struct BoxWalk<'b, F> {
    b: &'b Aabb,
    visit: F,
}

impl<'a, F: FnMut(u32, &'a Polygon)> Walker<'a> for BoxWalk<'_, F> {
    fn positive_first(&mut self, _: &Node) -> bool {
        true
    }
    fn enter(&mut self, _: Option<&Node>, child: &Node, _: bool) -> bool {
        child.bbox.overlaps(self.b)
    }
    fn visit(&mut self, first: u32, pieces: &'a [Piece]) {
        for (i, p) in (first..).zip(pieces) {
            if p.bbox.overlaps(self.b) {
                (self.visit)(i, &p.poly);
            }
        }
    }
}

struct RayWalk<'r> {
    ray: &'r Ray,
    t_max: f32,
    best: Option<Hit>,
    margin: f32,
    /// Pieces of a far subtree lie within this distance of their half-space.
    cut: f32,
}

impl RayWalk<'_> {
    /// The pruning limit: the best `t` so far, with slack for rounding.
    fn limit(&self) -> f32 {
        let t = self.best.map_or(self.t_max, |h| h.t);
        t + t.abs() * T_SLACK
    }

    fn box_entered(&self, b: &Aabb) -> bool {
        let m = Vec3::splat(self.margin);
        let grown = Aabb {
            min: b.min - m,
            max: b.max + m,
        };
        grown.ray_interval(self.ray, self.limit()).is_some()
    }
}

impl<'a> Walker<'a> for RayWalk<'_> {
    fn positive_first(&mut self, node: &Node) -> bool {
        node.plane.signed_distance(self.ray.origin) >= 0.0
    }

    fn enter(&mut self, parent: Option<&Node>, child: &Node, second: bool) -> bool {
        if !self.box_entered(&child.bbox) {
            return false;
        }
        let (true, Some(p)) = (second, parent) else {
            return true;
        };
        // The far half-space: reachable only if the ray heads into it, and only from t_far on.
        let (s0, k) = (
            p.plane.signed_distance(self.ray.origin),
            p.plane.n.dot(self.ray.dir),
        );
        let t_far = if s0 > self.cut {
            if k.is_nan() || k >= 0.0 {
                return false;
            }
            (s0 - self.cut) / -k
        } else if s0 < -self.cut {
            if k.is_nan() || k <= 0.0 {
                return false;
            }
            (-self.cut - s0) / k
        } else {
            return true;
        };
        self.best.is_none() || self.limit() >= t_far
    }

    fn visit(&mut self, first: u32, pieces: &'a [Piece]) {
        for (i, p) in (first..).zip(pieces) {
            if !self.box_entered(&p.bbox) {
                continue;
            }
            let Some(t) = ray_hit(&p.poly.vertices, &p.plane, self.ray, self.t_max) else {
                continue;
            };
            let cand = Hit {
                t,
                id: p.poly.id,
                piece: i,
            };
            let better = match self.best {
                None => true,
                Some(b) => t < b.t || (t == b.t && (cand.id, cand.piece) < (b.id, b.piece)),
            };
            if better {
                self.best = Some(cand);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{build, directions, eye, ids, scene, splitter, square, v, vec3};
    use super::super::{BuildOptions, Splitter, DEFAULT_EPS};
    use super::*;
    use proptest::prelude::*;

    /// Independent ray test: Möller–Trumbore over the polygon's triangle fan.
    fn mt_hit(p: &Polygon, o: Vec3, d: Vec3) -> Option<f32> {
        let &a = p.vertices.first()?;
        let mut best: Option<f32> = None;
        for w in p.vertices.windows(2).skip(1) {
            let (e1, e2) = (w[0] - a, w[1] - a);
            let q = d.cross(e2);
            let det = e1.dot(q);
            if det.abs() < 1e-12 {
                continue;
            }
            let s = o - a;
            let u = s.dot(q) / det;
            let r = s.cross(e1);
            let vv = d.dot(r) / det;
            let t = e2.dot(r) / det;
            if u >= 0.0 && vv >= 0.0 && u + vv <= 1.0 && t >= 0.0 {
                best = Some(best.map_or(t, |b: f32| b.min(t)));
            }
        }
        best
    }

    fn position(order: &[&Polygon], id: u32) -> usize {
        order.iter().position(|p| p.id == id).unwrap()
    }

    // ---- fact 37 (ch. 8) ----

    #[test]
    fn fact37_eye_half_space_is_drawn_last() {
        for flip in [false, true] {
            for with_splitter in [true, false] {
                let mut polys = Vec::new();
                if with_splitter {
                    polys.push(square(v(0.0, 0.0, 0.0), 0, 1.0, flip, 9));
                }
                polys.push(square(v(-1.0, 0.0, 0.0), 0, 1.0, flip, 0)); // A
                polys.push(square(v(1.0, 0.0, 0.0), 0, 1.0, flip, 1)); // B
                let tree = BspTree::new(polys);
                let o = tree.back_to_front_vec(v(5.0, 0.0, 0.0)).unwrap();
                assert!(position(&o, 0) < position(&o, 1), "eye +5: A then B");
                let o = tree.back_to_front_vec(v(-5.0, 0.0, 0.0)).unwrap();
                assert!(position(&o, 1) < position(&o, 0), "eye −5: B then A");
                if with_splitter {
                    let o = tree.back_to_front_vec(v(5.0, 0.3, 0.1)).unwrap();
                    assert_eq!(ids(&o), vec![0, 9, 1]);
                }
            }
        }
    }

    #[test]
    fn eye_on_splitter_takes_positive_subtree_first_and_front_to_back_reverses() {
        let polys = vec![
            square(Vec3::ZERO, 0, 1.0, false, 9), // normal +x
            square(v(-1.0, 0.0, 0.0), 0, 1.0, false, 0),
            square(v(1.0, 0.0, 0.0), 0, 1.0, false, 1),
        ];
        let tree = BspTree::new(polys);
        let o = tree.back_to_front_vec(v(0.0, 3.0, 0.0)).unwrap();
        assert_eq!(ids(&o), vec![1, 9, 0]);
        for eye in [v(0.0, 3.0, 0.0), v(5.0, 0.0, 0.0), v(-2.0, 1.0, 1.0)] {
            let mut b = tree.back_to_front_vec(eye).unwrap();
            b.reverse();
            assert_eq!(ids(&b), ids(&tree.front_to_back_vec(eye).unwrap()));
        }
    }

    // ---- degenerate input ----

    #[test]
    fn non_finite_queries_give_explicit_answers() {
        let tree = BspTree::new([square(Vec3::ZERO, 2, 1.0, false, 0)]);
        assert_eq!(tree.back_to_front_vec(Vec3::NAN), None);
        assert_eq!(tree.front_to_back_vec(v(f32::INFINITY, 0.0, 0.0)), None);
        assert!(!tree.back_to_front(Vec3::NAN, |_| panic!("visited")));
        let r = Ray::new(v(0.0, 0.0, 2.0), -Vec3::Z).unwrap();
        assert_eq!(tree.first_hit(&r, f32::NAN), None);
        assert_eq!(tree.first_hit(&r, -1.0), None);
        assert!(tree.first_hit(&r, 2.0).is_some());
        let mut out = vec![];
        tree.query_box(&Aabb::EMPTY, &mut out);
        tree.query_box(&Aabb::new(Vec3::NAN, Vec3::ONE), &mut out);
        assert!(out.is_empty());
        // Bad options fall back to the defaults.
        let opts = BuildOptions {
            splitter: Splitter::Scored {
                candidates: 0,
                split_weight: f32::NAN,
                seed: 1,
            },
            eps: f32::NAN,
        };
        let tree = BspTree::build([square(Vec3::ZERO, 2, 1.0, false, 0)], &opts);
        assert_eq!((tree.eps(), tree.len()), (DEFAULT_EPS, 1));
    }

    #[test]
    fn deep_degenerate_tree_is_walked_without_recursion() {
        // Parallel squares in input order: the first-polygon splitter makes a chain.
        let n = 3000;
        let polys: Vec<Polygon> = (0..n)
            .map(|i| square(v(0.0, 0.0, i as f32), 2, 1.0, false, i))
            .collect();
        let tree = BspTree::new(polys);
        assert_eq!(tree.stats().depth, n as usize);
        let o = tree.back_to_front_vec(v(0.0, 0.0, -10.0)).unwrap();
        assert_eq!(ids(&o), (0..n).rev().collect::<Vec<_>>());
        let r = Ray::new(v(0.1, 0.1, 1e4), -Vec3::Z).unwrap();
        assert_eq!(tree.first_hit(&r, f32::INFINITY).unwrap().id, n - 1);
    }

    // ---- testable fact 36 (ch. 10) as properties ----

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Fact 36, part 1, and (b): the back-to-front order is a painter's order, checked by
        /// independent ray casts from the eye: a piece hit nearer along some ray is emitted
        /// after the farther one.
        #[test]
        fn fact36_back_to_front_is_a_painters_order(
            polys in scene(), sp in splitter(), e in eye(), seed in any::<u64>()
        ) {
            let tree = build(&polys, sp);
            let mut rank = vec![usize::MAX; tree.len()];
            let mut k = 0;
            tree.for_each_piece(e, Order::BackToFront, |i, _| { rank[i as usize] = k; k += 1; });
            let mut ftb = vec![];
            tree.for_each_piece(e, Order::FrontToBack, |i, _| ftb.push(i));
            prop_assert!(ftb.iter().rev().enumerate().all(|(k, &i)| rank[i as usize] == k));
            let margin = 1e-3;
            let mut hits: Vec<(f32, usize)> = vec![];
            for d in directions(seed, 64) {
                hits.clear();
                hits.extend(tree.pieces().enumerate().filter_map(|(i, p)| {
                    mt_hit(p, e, d).filter(|&t| t > margin).map(|t| (t, i))
                }));
                hits.sort_by(|a, b| a.0.total_cmp(&b.0));
                for (j, &(tn, near)) in hits.iter().enumerate() {
                    for &(tf, far) in &hits[j + 1..] {
                        if tf - tn > margin {
                            prop_assert!(rank[near] > rank[far],
                                "piece {} (t {}) occludes {} (t {}) but is drawn first",
                                near, tn, far, tf);
                        }
                    }
                }
            }
        }

        /// (c): the ray query equals a brute-force nearest hit over the input polygons
        /// (independent Möller–Trumbore test), and the box queries equal brute force.
        #[test]
        fn ray_and_box_queries_equal_brute_force(
            polys in scene(), sp in splitter(), seed in any::<u64>(),
            origins in prop::collection::vec(vec3(20.0), 16),
            t_max in prop_oneof![Just(f32::INFINITY), 0.0f32..30.0],
            boxes in prop::collection::vec((vec3(15.0), vec3(6.0)), 8),
        ) {
            let tree = build(&polys, sp);
            let valid: Vec<&Polygon> = polys.iter()
                .filter(|p| !tree.skipped().iter().any(|s| s.id == p.id)).collect();
            for (o, d) in origins.iter().zip(directions(seed, origins.len())) {
                let ray = Ray::new(*o, d).unwrap();
                let hit_of = |p: &Polygon| mt_hit(p, *o, d).filter(|&t| t <= t_max);
                let want = valid.iter()
                    .filter_map(|p| hit_of(p).map(|t| (t, p.id)))
                    .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let got = tree.first_hit(&ray, t_max);
                match (got, want) {
                    (None, None) => {}
                    (Some(g), Some((t, _))) => {
                        let tol = 1e-3 * (1.0 + t);
                        prop_assert!((g.t - t).abs() <= tol, "t {} vs brute force {}", g.t, t);
                        // On (near) ties the id may differ; it must be hit there too.
                        let own = hit_of(&polys[g.id as usize]);
                        prop_assert!(own.is_some_and(|ot| (ot - g.t).abs() <= tol));
                        prop_assert_eq!(tree.piece(g.piece).map(|p| p.id), Some(g.id));
                    }
                    (g, w) => prop_assert!(false, "bsp {:?} vs brute force {:?}", g, w),
                }
            }
            for (c, e) in boxes {
                let b = Aabb::new(c, c + e);
                let mut want_pieces: Vec<u32> = tree.pieces.iter().enumerate()
                    .filter(|(_, p)| p.bbox.overlaps(&b)).map(|(i, _)| i as u32).collect();
                let mut want_ids: Vec<u32> = want_pieces.iter()
                    .map(|&i| tree.pieces[i as usize].poly.id).collect();
                want_ids.sort_unstable();
                want_ids.dedup();
                let mut got = vec![99];
                tree.query_box(&b, &mut got);
                prop_assert_eq!(got.remove(0), 99);
                prop_assert_eq!(got, want_ids);
                let mut got = vec![];
                tree.query_box_pieces(&b, &mut got);
                got.sort_unstable();
                want_pieces.sort_unstable();
                prop_assert_eq!(got, want_pieces);
            }
        }
    }
}
